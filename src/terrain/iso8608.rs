//! ISO 8608:2016 road and terrain roughness: displacement PSD, classes A-H,
//! and the [`TerrainSpec`] (roughness + travel speed + spatial band) presets.
//!
//! ```text
//! Gd(n) = Gd(n0) (n / n0)^-w        ISO 8608:2016, eq. (6) form; n0 = 0.1 cycles/m
//! Gt(f) = Gd(f / v) / v             one-sided temporal PSD at speed v (m/s)
//! ```
//!
//! Classes are identified by the *geometric mean* of their band, `Gd(n0) =
//! 16e-6 * 4^i` m^3 for classes A (i = 0) to H (i = 7); the class *upper
//! limits* are twice these values. Using the upper limit as the class value is
//! a common mistake in public generators: it makes every road 3 dB too rough.

use crate::error::{toml_parse_error, Error, Result};
use crate::presets::{Presets, Resolved};
use serde::Deserialize;
use std::path::Path;

/// Reference spatial frequency n0 = 0.1 cycles/m (ISO 8608:2016, 5.3).
pub const N0_CYCLES_PER_M: f64 = 0.1;
/// Default waviness exponent w = 2 (ISO 8608:2016, 5.3).
pub const DEFAULT_WAVINESS: f64 = 2.0;
/// Default lower bound of the synthesis band: 0.011 cycles/m (wavelength
/// about 90 m), the lower end of the ISO 8608 classification band.
pub const DEFAULT_N_MIN_CYCLES_PER_M: f64 = 0.011;

/// ISO 8608 road class A (very good) to H (very poor).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RoadClass {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

impl RoadClass {
    /// All classes, A to H.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// Geometric-mean Gd(n0) of the class in m^3 (ISO 8608:2016, Table 1):
    /// 16e-6 * 4^i for A..H.
    pub fn gd_n0(self) -> f64 {
        16e-6 * 4f64.powi(self as i32)
    }

    /// Upper limit of the class band, twice [`RoadClass::gd_n0`] (Table 1).
    pub fn upper_limit(self) -> f64 {
        2.0 * self.gd_n0()
    }

    /// Class letter.
    pub fn letter(self) -> char {
        (b'A' + self as u8) as char
    }
}

impl std::fmt::Display for RoadClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.letter())
    }
}

impl std::str::FromStr for RoadClass {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let t = s.trim().to_ascii_uppercase();
        RoadClass::ALL
            .iter()
            .copied()
            .find(|c| t.len() == 1 && t.starts_with(c.letter()))
            .ok_or_else(|| Error::Unknown {
                what: "ISO 8608 road class".into(),
                name: s.into(),
                valid: RoadClass::ALL.iter().map(|c| c.to_string()).collect(),
            })
    }
}

/// Roughness: an ISO 8608 class (w = 2) or a custom Gd(n0) and waviness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Roughness {
    /// A class with its geometric-mean Gd(n0) and w = 2.
    Class(RoadClass),
    /// Custom `Gd(n0)` in m^3 and waviness `w`.
    Custom { gd_n0: f64, waviness: f64 },
}

impl Roughness {
    /// Gd(n0) in m^3.
    pub fn gd_n0(&self) -> f64 {
        match *self {
            Roughness::Class(c) => c.gd_n0(),
            Roughness::Custom { gd_n0, .. } => gd_n0,
        }
    }

    /// Waviness exponent w.
    pub fn waviness(&self) -> f64 {
        match *self {
            Roughness::Class(_) => DEFAULT_WAVINESS,
            Roughness::Custom { waviness, .. } => waviness,
        }
    }

    /// Displacement PSD Gd(n) in m^3 (ISO 8608:2016): `Gd(n0) (n/n0)^-w`.
    pub fn gd(&self, n: f64) -> f64 {
        self.gd_n0() * (n / N0_CYCLES_PER_M).powf(-self.waviness())
    }

    /// Short description, e.g. `class C` or `Gd(n0)=1.0e-4 m^3, w=2.3`.
    pub fn describe(&self) -> String {
        match *self {
            Roughness::Class(c) => format!("ISO 8608 class {c}"),
            Roughness::Custom { gd_n0, waviness } => {
                format!("Gd(n0)={gd_n0:.3e} m^3, w={waviness}")
            }
        }
    }
}

/// A terrain to drive over: roughness, speed and the spatial synthesis band.
#[derive(Debug, Clone, PartialEq)]
pub struct TerrainSpec {
    /// Preset name or a generated label.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Displacement PSD.
    pub roughness: Roughness,
    /// Travel speed in km/h.
    pub speed_kmh: f64,
    /// Lower end of the synthesised spatial band, cycles/m.
    pub n_min: f64,
    /// Upper end of the band, cycles/m; `None` = spatial Nyquist `fs / (2 v)`
    /// (the tyre contact-patch filter of the vehicle model does the roll-off).
    pub n_max: Option<f64>,
    /// Where the numbers came from.
    pub source: String,
}

/// The built-in terrain presets (`terrain/*.toml`).
pub const PRESETS: Presets = Presets::new(
    "terrain preset",
    "terrain",
    &[
        ("asphalt", include_str!("../../terrain/asphalt.toml")),
        (
            "gravel-road",
            include_str!("../../terrain/gravel-road.toml"),
        ),
        ("farm-track", include_str!("../../terrain/farm-track.toml")),
        (
            "grass-field",
            include_str!("../../terrain/grass-field.toml"),
        ),
        (
            "stubble-field",
            include_str!("../../terrain/stubble-field.toml"),
        ),
        (
            "ploughed-field",
            include_str!("../../terrain/ploughed-field.toml"),
        ),
    ],
);

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetFile {
    name: String,
    #[serde(default)]
    description: String,
    class: Option<String>,
    gd_n0_m3: Option<f64>,
    waviness: Option<f64>,
    speed_kmh: f64,
    n_min_cycles_per_m: Option<f64>,
    n_max_cycles_per_m: Option<f64>,
    #[serde(default)]
    source: String,
}

impl TerrainSpec {
    /// A terrain of ISO 8608 class `class` ("A".."H") at `speed_kmh`, default band.
    ///
    /// # Errors
    /// [`Error::Unknown`] for an unknown class; [`Error::Config`] for a speed
    /// that is not positive and finite.
    pub fn from_class(class: &str, speed_kmh: f64) -> Result<TerrainSpec> {
        let c: RoadClass = class.parse()?;
        let spec = TerrainSpec {
            name: format!("class-{c}"),
            description: format!("ISO 8608 class {c} (geometric mean Gd(n0))"),
            roughness: Roughness::Class(c),
            speed_kmh,
            n_min: DEFAULT_N_MIN_CYCLES_PER_M,
            n_max: None,
            source: "ISO 8608:2016 Table 1 (class geometric mean)".into(),
        };
        spec.validate(&format!("ISO 8608 class {c}"))?;
        Ok(spec)
    }

    /// A custom roughness `Gd(n0)` (m^3) and waviness `w` at `speed_kmh`.
    ///
    /// # Errors
    /// [`Error::Config`] if a value is not positive and finite.
    pub fn custom(gd_n0: f64, waviness: f64, speed_kmh: f64) -> Result<TerrainSpec> {
        let spec = TerrainSpec {
            name: "custom".into(),
            description: format!("custom Gd(n0)={gd_n0:.3e} m^3, w={waviness}"),
            roughness: Roughness::Custom { gd_n0, waviness },
            speed_kmh,
            n_min: DEFAULT_N_MIN_CYCLES_PER_M,
            n_max: None,
            source: "user".into(),
        };
        spec.validate("custom terrain")?;
        Ok(spec)
    }

    /// Names of the built-in presets (files `terrain/*.toml`).
    pub fn preset_names() -> Vec<String> {
        PRESETS.names().iter().map(|n| n.to_string()).collect()
    }

    /// A built-in preset by name (case-insensitive), or a preset TOML file if
    /// `name` is a path to an existing file.
    ///
    /// # Errors
    /// [`Error::Unknown`] listing the valid names; errors of
    /// [`TerrainSpec::from_toml_file`] for a path.
    pub fn preset(name: &str) -> Result<TerrainSpec> {
        match PRESETS.resolve(name)? {
            Resolved::Builtin { name, text } => {
                Self::from_toml_str(text, Path::new(&PRESETS.origin(name)))
            }
            Resolved::File(p) => Self::from_toml_file(p),
        }
    }

    /// Load a terrain preset TOML file (format of `terrain/*.toml`).
    ///
    /// # Errors
    /// [`Error::Io`], [`Error::Parse`] (unknown key, bad type: with line and
    /// column), [`Error::Config`] naming the file and field.
    pub fn from_toml_file(path: &Path) -> Result<TerrainSpec> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::from_toml_str(&text, path)
    }

    /// Parse preset TOML text; `path` names it in errors.
    ///
    /// # Errors
    /// As [`TerrainSpec::from_toml_file`].
    pub fn from_toml_str(text: &str, path: &Path) -> Result<TerrainSpec> {
        let f: PresetFile = toml::from_str(text).map_err(|e| toml_parse_error(&e, text, path))?;
        let src = path.display().to_string();
        let roughness = match (&f.class, f.gd_n0_m3) {
            (Some(c), None) => {
                if f.waviness.is_some_and(|w| w != DEFAULT_WAVINESS) {
                    return Err(Error::config(
                        &src,
                        "waviness",
                        "an ISO 8608 class implies w = 2; give gd_n0_m3 for another waviness",
                    ));
                }
                Roughness::Class(
                    c.parse()
                        .map_err(|e: Error| Error::config(&src, "class", e.to_string()))?,
                )
            }
            (None, Some(g)) => Roughness::Custom {
                gd_n0: g,
                waviness: f.waviness.unwrap_or(DEFAULT_WAVINESS),
            },
            _ => {
                return Err(Error::config(
                    &src,
                    "class",
                    "give exactly one of `class` or `gd_n0_m3`",
                ))
            }
        };
        let spec = TerrainSpec {
            name: f.name,
            description: f.description,
            roughness,
            speed_kmh: f.speed_kmh,
            n_min: f.n_min_cycles_per_m.unwrap_or(DEFAULT_N_MIN_CYCLES_PER_M),
            n_max: f.n_max_cycles_per_m,
            source: f.source,
        };
        spec.validate(&src)?;
        Ok(spec)
    }

    /// Same terrain at another speed.
    ///
    /// # Errors
    /// [`Error::Config`] if the speed is not positive and finite.
    pub fn with_speed(mut self, speed_kmh: f64) -> Result<TerrainSpec> {
        self.speed_kmh = speed_kmh;
        let src = format!("terrain `{}` at {} km/h", self.name, self.speed_kmh);
        self.validate(&src)?;
        Ok(self)
    }

    /// Check every field; `src` names the origin in errors.
    ///
    /// # Errors
    /// [`Error::Config`] naming the bad field.
    pub fn validate(&self, src: &str) -> Result<()> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !pos(self.speed_kmh) || self.speed_kmh > 200.0 {
            return Err(Error::config(
                src,
                "speed_kmh",
                format!("must be in (0, 200] km/h, got {}", self.speed_kmh),
            ));
        }
        if !pos(self.roughness.gd_n0()) {
            return Err(Error::config(
                src,
                "gd_n0_m3",
                format!("must be positive, got {}", self.roughness.gd_n0()),
            ));
        }
        let w = self.roughness.waviness();
        if !(w.is_finite() && (0.5..=4.0).contains(&w)) {
            return Err(Error::config(
                src,
                "waviness",
                format!("must be in [0.5, 4], got {w}"),
            ));
        }
        if !pos(self.n_min) {
            return Err(Error::config(
                src,
                "n_min_cycles_per_m",
                format!("must be positive, got {}", self.n_min),
            ));
        }
        if let Some(nm) = self.n_max {
            if !pos(nm) || nm <= self.n_min {
                return Err(Error::config(
                    src,
                    "n_max_cycles_per_m",
                    format!("must exceed n_min ({}), got {nm}", self.n_min),
                ));
            }
        }
        Ok(())
    }

    /// Speed in m/s.
    pub fn speed_m_s(&self) -> f64 {
        self.speed_kmh / 3.6
    }

    /// Upper band edge at sample rate `fs` (cycles/m): `n_max` capped at the
    /// spatial Nyquist frequency `fs / (2 v)`.
    pub fn n_max_at(&self, fs: f64) -> f64 {
        let nyq = fs / (2.0 * self.speed_m_s());
        self.n_max.map_or(nyq, |n| n.min(nyq))
    }

    /// One-sided temporal elevation PSD (m^2/Hz) at `f` Hz for sample rate
    /// `fs`: `Gd(f/v)/v` inside the band, 0 outside.
    pub fn temporal_psd(&self, f: f64, fs: f64) -> f64 {
        let v = self.speed_m_s();
        let n = f / v;
        if n < self.n_min || n > self.n_max_at(fs) || f <= 0.0 {
            0.0
        } else {
            self.roughness.gd(n) / v
        }
    }

    /// Variance of the band-limited elevation (m^2): the closed-form integral
    /// of `Gd(n)` over `[n_min, n_max]`.
    pub fn elevation_variance(&self, fs: f64) -> f64 {
        let (a, b) = (self.n_min, self.n_max_at(fs));
        let w = self.roughness.waviness();
        let c = self.roughness.gd_n0() * N0_CYCLES_PER_M.powf(w);
        if (w - 1.0).abs() < 1e-12 {
            c * (b / a).ln()
        } else {
            c * (a.powf(1.0 - w) - b.powf(1.0 - w)) / (w - 1.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_values_are_geometric_means() {
        // ISO 8608 Table 1: A 16, B 64, C 256, ..., H 262144 (x1e-6 m^3).
        let expect = [
            16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0,
        ];
        for (c, e) in RoadClass::ALL.iter().zip(expect) {
            assert!((c.gd_n0() / (e * 1e-6) - 1.0).abs() < 1e-12);
            assert!((c.upper_limit() / (2.0 * e * 1e-6) - 1.0).abs() < 1e-12);
        }
        assert_eq!("c".parse::<RoadClass>().unwrap(), RoadClass::C);
        assert!(matches!(
            "Z".parse::<RoadClass>(),
            Err(Error::Unknown { .. })
        ));
        assert!(matches!(
            "CC".parse::<RoadClass>(),
            Err(Error::Unknown { .. })
        ));
    }

    #[test]
    fn all_presets_load() {
        for n in TerrainSpec::preset_names() {
            let p = TerrainSpec::preset(&n).unwrap();
            assert_eq!(p.name, n);
            assert!(!p.source.is_empty(), "{n} has no source");
        }
        let e = TerrainSpec::preset("moon").unwrap_err();
        match e {
            Error::Unknown { valid, .. } => assert!(valid.contains(&"farm-track".to_string())),
            other => panic!("{other}"),
        }
    }

    #[test]
    fn unknown_key_is_a_parse_error_with_line() {
        let text = "name = \"x\"\nclass = \"C\"\nspeed_kmh = 10\nspeeed = 3\n";
        match TerrainSpec::from_toml_str(text, Path::new("t.toml")) {
            Err(Error::Parse { line, message, .. }) => {
                assert_eq!(line, 4);
                assert!(message.contains("speeed"), "{message}");
            }
            other => panic!("{other:?}"),
        }
        let bad = "name = \"x\"\nclass = \"C\"\nspeed_kmh = -3\n";
        match TerrainSpec::from_toml_str(bad, Path::new("t.toml")) {
            Err(Error::Config { field, .. }) => assert_eq!(field, "speed_kmh"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn variance_closed_form_matches_quadrature() {
        // Midpoint rule on a log grid (1e5 points): relative error < 1e-6.
        let s = TerrainSpec::custom(3e-4, 2.4, 12.0).unwrap();
        let fs = 200.0;
        let (a, b) = (s.n_min, s.n_max_at(fs));
        let k = 100_000;
        let r = (b / a).ln() / k as f64;
        let num: f64 = (0..k)
            .map(|i| {
                let n = a * ((i as f64 + 0.5) * r).exp();
                s.roughness.gd(n) * n * r
            })
            .sum();
        assert!((num / s.elevation_variance(fs) - 1.0).abs() < 1e-6);
    }
}
