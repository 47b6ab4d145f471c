//! Frequency weightings of ISO 2631-1:1997 Annex A / ISO 8041-1:2017 Table 3
//! (and ISO 2631-4:2001 for `Wb`), each including its band limiting.
//!
//! # Analog definition
//!
//! ISO 8041-1:2017 formulae (1)-(5) (the same definition as ISO 2631-1:1997 Annex A),
//! with `s = j 2 pi f` and `w_i = 2 pi f_i`:
//!
//! * band limiting, high pass (1): `Hh = 1 / (1 + w1/(Q1 s) + (w1/s)^2)`
//! * band limiting, low pass (2): `Hl = 1 / (1 + s/(Q2 w2) + (s/w2)^2)`
//! * acceleration-velocity transition (3):
//!   `Ht = K (1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)^2)`
//! * upward step (4):
//!   `Hs = (1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2) * (w5/w6)^2`
//! * overall (5): `H = Hh Hl Ht Hs`.
//!
//! `Q1 = Q2 = 1/sqrt(2)`. A corner given as infinite in Table 3 drops its
//! factor (`f3 = inf`: no zero in `Ht`; `f4 = inf`: no `Ht` at all; no
//! `f5`/`f6`: no `Hs`). The `(w5/w6)^2` factor makes `Hs` go from
//! `(f5/f6)^2` at low frequency to 1 at high frequency; writing the step with
//! an additional `(f6/f5)^2` ("doubling") would give `Wk(1 Hz) = 0.96` instead
//! of the tabulated 0.482 (see `docs/ERRATA.md`).
//!
//! # Digital design ([`SosPlan`])
//!
//! Each analog factor is one second-order section; the cascade is never
//! multiplied out into a single polynomial (an order-8 polynomial in `z^-1`
//! with several poles within 1e-3 of `z = 1`, as at fs = 1 kHz, is so
//! ill-conditioned that coefficient rounding moves those poles by far more
//! than in the second-order form).
//! Per section:
//!
//! * poles: matched (impulse-invariant) pole mapping `z = exp(p / fs)`,
//!   which places every pole exactly (no frequency warping, unlike the
//!   bilinear transform, whose `tan` warping compresses the 100 Hz low-pass
//!   and the `1/f` slope of `Ht` by ~2 % at 80 Hz for fs = 1 kHz, i.e. up to
//!   0.2 dB);
//! * zeros: the analog double zero at DC of `Hh` is kept exactly
//!   (`(1 - z^-1)^2`, so the weighting has exactly zero DC gain, which makes
//!   gravity offsets vanish); every other numerator is fitted in magnitude:
//!   `|B(e^jw)|^2 = c0 + c1 S + c2 S^2` with `S = sin^2(w/2)` is linear in
//!   `c`, so it is a linear least-squares fit of the relative error against
//!   `|H_analog|^2 |A(e^jw)|^2` on a log grid up to Nyquist, followed by a
//!   minimum-phase spectral factorisation (a generalisation of M. Vicanek,
//!   "Matched second order digital filters", 2016, from three matching
//!   points to least squares). The sine basis keeps the fit well conditioned
//!   even when `w` is tiny (poles at 0.06 Hz with fs = 5 kHz).
//!   Should the fit ever produce a non-factorisable magnitude, the section
//!   falls back to the bilinear transform pre-warped at the section corner.
//!
//! Phase: a minimum-phase fit cannot reproduce the phase lag the analog
//! factors keep accumulating above Nyquist; the digital cascade would lead
//! the analog weighting by about one sample (1.07 samples for Wk at 1 kHz).
//! The plan appends a delay `D + d` (integer delay line `D` <= 2 and a
//! first-order Thiran all-pass for the fraction `d`, magnitude exactly 1),
//! chosen to minimise the `|W|`-weighted phase error over the bands of the
//! range: residual <= 0.2 deg over 0.5-80 Hz at 1 kHz for all weightings
//! (0.8 deg at 500 Hz; 7-23 deg at the 80 Hz band for fs = 180-200 Hz).
//! So the IIR output matches the frequency-domain result ([`weight_fft`]) sample by
//! sample (0.1-0.5 % r.m.s. difference on white noise; Wj 2.6 %, see
//! tests).
//!
//! Measured accuracy (tests/weighting.rs, `band_deviation_db`): worst
//! band deviation over the weighting's range ([`Weighting::band_range`]),
//! all weightings: 0.006 dB at fs = 1 kHz, 0.0045 dB at 2 kHz, 0.001 dB at
//! 5 kHz, 0.010 dB at 500 Hz, 0.042 dB at 400 Hz, 0.041 dB at 300 Hz,
//! 0.095 dB at 256 Hz, 0.195 dB at 200 Hz, 0.28 dB at 180 Hz (always the
//! 63-80 Hz bands, when the 100 Hz band-limiting pole is near or above
//! Nyquist; below about 400 Hz a joint refinement of the sections is used,
//! see `refine_jointly` in design.rs). Over the whole ISO 2631-1 table range
//! (0.1-400 Hz bands below 0.45 fs): <= 0.44 dB at 1 kHz (Wj at 400 Hz;
//! <= 0.2 dB for the others), <= 0.21 dB at 2 kHz, <= 0.033 dB at 5 kHz.
//! Off the bands, the Wk deviation grows towards 0.45 fs: 0.85 dB at
//! 445 Hz for fs = 1 kHz, 0.55 dB around 700 Hz for fs = 2 kHz, 0.4 dB at
//! 185 Hz and 1.8 dB at 225 Hz for fs = 500 Hz, where the weighting is
//! below 0.02; use [`weight_fft`] if those frequencies matter.
//!
//! # Minimum sample rate
//!
//! [`SosPlan::design`] refuses (`Error::SampleRate`) a rate whose Nyquist
//! frequency does not exceed the upper edge of the highest 1/3-octave band of
//! the weighting's range: for the 0.5-80 Hz weightings the 80 Hz band ends at
//! 89.1 Hz, so fs must exceed 178.25 Hz ([`Weighting::min_sample_rate`]);
//! for `Wf` (0.1-0.5 Hz) the limit is 1.12 Hz. Between the minimum and
//! about 500 Hz the top bands deviate by up to 0.28 dB (see above): check
//! [`worst_deviation_db`] and report. The frequency-domain mode
//! [`weight_fft`] (analog response applied by FFT) has no minimum rate.
//!
//! # Speed
//!
//! `examples/weighting_kernel.rs` (interleaved best-of-7 timings, fs = 1 kHz):
//! Wk, Wb, Wf (4 biquads + all-pass) about 188 M samples/s, Wc, Wd, We, Wj
//! about 222 M samples/s on one core of the development machine; that is
//! 0.13 / 0.155 x a plain copy loop and 1.19 / 1.25 x a naive DF2T loop
//! over `plan.sections()` measured in the same process. The high-pass gain
//! is folded into the next section and the all-pass runs in first-order
//! form. `SosPlan::design` takes about 1.5-2 ms.
//!
//! # Filtering ([`SosFilter`])
//!
//! Transposed direct form II per section, state `[f64; 2]` per section,
//! sections fixed in an array (no heap, no per-sample allocation).
//! [`SosFilter::prime`] sets the steady state for a constant input so a log
//! that carries gravity produces no start transient.

mod accuracy;
pub mod bands;
mod design;
mod fft;
mod filter;

pub use accuracy::{band_deviation_db, worst_deviation_db, BandDeviation};
pub use bands::{third_octave_bands, ThirdOctave};
pub(crate) use design::design_section;
pub use design::{Sos, SosPlan, MAX_SECTIONS};
pub use fft::{weight_fft, weight_fft_held, HOLD_SECONDS};
pub(crate) use filter::SectionPair;
pub use filter::{process_pair, SosFilter};

use crate::error::{Error, Result};
pub use rustfft::num_complex::Complex64;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// A frequency weighting of ISO 2631-1:1997 / ISO 2631-4:2001, with the
/// parameters of ISO 8041-1:2017 Table 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Weighting {
    /// Vertical, rail vehicles (ISO 2631-4:2001 Annex A; ISO 8041-1 Table 3, K = 1.024).
    Wb,
    /// Seat back, x axis (ISO 2631-1 Table 2).
    Wc,
    /// Horizontal x/y, seated, standing, recumbent (ISO 2631-1 Table 1).
    Wd,
    /// Rotational (ISO 2631-1 Table 2).
    We,
    /// Motion sickness, vertical (ISO 2631-1 Table 1).
    Wf,
    /// Vertical under the head, recumbent (ISO 2631-1 Table 2).
    Wj,
    /// Vertical z, seated, standing, recumbent (ISO 2631-1 Table 1).
    Wk,
}

/// The parameters of one weighting, ISO 8041-1:2017 Table 3 (frequencies in
/// Hz). `None` means the corner is infinite / the factor is absent.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WeightingParams {
    /// Band-limiting high-pass corner f1 (Q1 = 1/sqrt(2)).
    pub f1: f64,
    /// Band-limiting low-pass corner f2 (Q2 = 1/sqrt(2)).
    pub f2: f64,
    /// Butterworth quality factor of the band limiting, 1/sqrt(2).
    pub q1: f64,
    /// See `q1`.
    pub q2: f64,
    /// a-v transition zero f3 (`None` = infinite).
    pub f3: Option<f64>,
    /// a-v transition pole f4 (`None` = no a-v transition at all).
    pub f4: Option<f64>,
    /// Quality factor Q4 of the a-v transition pole.
    pub q4: f64,
    /// Upward step zero f5 (`None` = no upward step).
    pub f5: Option<f64>,
    /// Quality factor Q5.
    pub q5: f64,
    /// Upward step pole f6 (`None` = no upward step).
    pub f6: Option<f64>,
    /// Quality factor Q6.
    pub q6: f64,
    /// Overall gain K.
    pub k: f64,
}

impl Weighting {
    /// All weightings, alphabetical (ISO 8041-1 Table 3 order without Wh, Wm).
    pub const ALL: [Weighting; 7] = [
        Weighting::Wb,
        Weighting::Wc,
        Weighting::Wd,
        Weighting::We,
        Weighting::Wf,
        Weighting::Wj,
        Weighting::Wk,
    ];

    /// Name as printed in the standards (`"Wk"`).
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wb => "Wb",
            Weighting::Wc => "Wc",
            Weighting::Wd => "Wd",
            Weighting::We => "We",
            Weighting::Wf => "Wf",
            Weighting::Wj => "Wj",
            Weighting::Wk => "Wk",
        }
    }

    /// ISO 8041-1:2017 Table 3 parameters (Wb: ISO 2631-4:2001 Table A.1
    /// values as given by ISO 8041-1 Table 3, K = 1.024).
    pub fn params(self) -> WeightingParams {
        let base = WeightingParams {
            f1: 0.4,
            f2: 100.0,
            q1: FRAC_1_SQRT_2,
            q2: FRAC_1_SQRT_2,
            f3: None,
            f4: None,
            q4: 1.0,
            f5: None,
            q5: 1.0,
            f6: None,
            q6: 1.0,
            k: 1.0,
        };
        match self {
            Weighting::Wk => WeightingParams {
                f3: Some(12.5),
                f4: Some(12.5),
                q4: 0.63,
                f5: Some(2.37),
                q5: 0.91,
                f6: Some(3.35),
                q6: 0.91,
                ..base
            },
            Weighting::Wd => WeightingParams {
                f3: Some(2.0),
                f4: Some(2.0),
                q4: 0.63,
                ..base
            },
            Weighting::Wc => WeightingParams {
                f3: Some(8.0),
                f4: Some(8.0),
                q4: 0.63,
                ..base
            },
            Weighting::We => WeightingParams {
                f3: Some(1.0),
                f4: Some(1.0),
                q4: 0.63,
                ..base
            },
            Weighting::Wj => WeightingParams {
                f5: Some(3.75),
                q5: 0.91,
                f6: Some(5.32),
                q6: 0.91,
                ..base
            },
            Weighting::Wf => WeightingParams {
                f1: 0.08,
                f2: 0.63,
                f3: None,
                f4: Some(0.25),
                q4: 0.86,
                f5: Some(0.0625),
                q5: 0.80,
                f6: Some(0.1),
                q6: 0.80,
                ..base
            },
            Weighting::Wb => WeightingParams {
                f3: Some(16.0),
                f4: Some(16.0),
                q4: 0.55,
                f5: Some(2.5),
                q5: 0.9,
                f6: Some(4.0),
                q6: 0.95,
                k: 1.024,
                ..base
            },
        }
    }

    /// Nominal 1/3-octave range over which the weighting is specified for
    /// assessment: 0.5-80 Hz (ISO 2631-1 clause 6.4.1 health/comfort/
    /// perception; ISO 2631-4 for Wb), 0.1-0.5 Hz for Wf (clause 9.2,
    /// motion sickness). Returns the band indices `(n_lo, n_hi)` with
    /// centre `10^(n/10)` Hz.
    pub fn band_range(self) -> (i32, i32) {
        match self {
            Weighting::Wf => (-10, -3),
            _ => (-3, 19),
        }
    }

    /// The lowest sample rate [`SosPlan::design`] accepts: twice the upper
    /// edge of the highest band of [`Weighting::band_range`] (178.25 Hz for
    /// the 0.5-80 Hz weightings, 1.125 Hz for Wf).
    pub fn min_sample_rate(self) -> f64 {
        let (_, n_hi) = self.band_range();
        2.0 * ThirdOctave::from_index(n_hi).upper_hz()
    }

    /// Analog complex response `H(j 2 pi f)`, ISO 8041-1:2017 formula (5)
    /// (band limiting x a-v transition x upward step, gain K included).
    /// `f_hz <= 0` or non-finite gives 0 (the band-limiting high pass blocks
    /// DC).
    pub fn analog_response(self, f_hz: f64) -> Complex64 {
        cascade_response(&analog_sections(self), f_hz)
    }

    /// Weighting factor `|H(j 2 pi f)|` (ISO 2631-1 Tables 3/4 tabulate it
    /// at nominal band frequencies, ISO 8041-1 Annex B at exact ones).
    pub fn factor(self, f_hz: f64) -> f64 {
        self.analog_response(f_hz).norm()
    }
}

/// One analog factor `(n0 + n1 s + n2 s^2) / (d0 + d1 s + d2 s^2)` of the
/// ISO 8041-1 cascade, kept in the normalised form of formulae (1)-(4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AnalogSection {
    pub(crate) num: [f64; 3],
    pub(crate) den: [f64; 3],
    /// Numerator is the exact double zero at DC of the band-limiting high pass.
    pub(crate) dc_double_zero: bool,
}

impl AnalogSection {
    pub(crate) fn eval(&self, s: Complex64) -> Complex64 {
        let n = self.num[0] + s * (self.num[1] + s * self.num[2]);
        let d = self.den[0] + s * (self.den[1] + s * self.den[2]);
        n / d
    }
}

/// `H(j 2 pi f)` of a cascade of analog sections (their product, in
/// order); `f_hz <= 0` or non-finite gives 0. Build the sections once
/// ([`analog_sections`]) when evaluating many frequencies.
pub(crate) fn cascade_response(sections: &[AnalogSection], f_hz: f64) -> Complex64 {
    if !(f_hz > 0.0 && f_hz.is_finite()) {
        return Complex64::new(0.0, 0.0);
    }
    let s = Complex64::new(0.0, 2.0 * PI * f_hz);
    sections
        .iter()
        .fold(Complex64::new(1.0, 0.0), |acc, sec| acc * sec.eval(s))
}

/// The analog factors of `w`, high pass first (so that in the digital
/// cascade the DC-blocking section sees the raw signal and every later
/// section sees a zero-mean one).
pub(crate) fn analog_sections(w: Weighting) -> Vec<AnalogSection> {
    let p = w.params();
    let om = |f: f64| 2.0 * PI * f;
    let mut out = Vec::with_capacity(4);
    // (1) high pass: s^2 / (w1^2 + w1/Q1 s + s^2)  (multiplied by s^2/w1^2)
    let w1 = om(p.f1);
    out.push(AnalogSection {
        num: [0.0, 0.0, 1.0 / (w1 * w1)],
        den: [1.0, 1.0 / (p.q1 * w1), 1.0 / (w1 * w1)],
        dc_double_zero: true,
    });
    // (2) low pass
    let w2 = om(p.f2);
    out.push(AnalogSection {
        num: [1.0, 0.0, 0.0],
        den: [1.0, 1.0 / (p.q2 * w2), 1.0 / (w2 * w2)],
        dc_double_zero: false,
    });
    // (3) a-v transition, gain K
    if let Some(f4) = p.f4 {
        let w4 = om(f4);
        let n1 = p.f3.map(|f3| 1.0 / om(f3)).unwrap_or(0.0);
        out.push(AnalogSection {
            num: [p.k, p.k * n1, 0.0],
            den: [1.0, 1.0 / (p.q4 * w4), 1.0 / (w4 * w4)],
            dc_double_zero: false,
        });
    } else if p.k != 1.0 {
        // K without an a-v transition: fold into the low pass.
        out[1].num[0] *= p.k;
    }
    // (4) upward step
    if let (Some(f5), Some(f6)) = (p.f5, p.f6) {
        let (w5, w6) = (om(f5), om(f6));
        let g = (w5 / w6) * (w5 / w6);
        out.push(AnalogSection {
            num: [g, g / (p.q5 * w5), g / (w5 * w5)],
            den: [1.0, 1.0 / (p.q6 * w6), 1.0 / (w6 * w6)],
            dc_double_zero: false,
        });
    }
    out
}

impl std::fmt::Display for Weighting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Weighting {
    type Err = Error;
    /// Case-insensitive: `"wk"`, `"Wk"`, `"WK"`.
    fn from_str(s: &str) -> Result<Self> {
        let t = s.trim();
        Weighting::ALL
            .iter()
            .copied()
            .find(|w| w.name().eq_ignore_ascii_case(t))
            .ok_or_else(|| Error::Unknown {
                what: "weighting".into(),
                name: s.into(),
                valid: Weighting::ALL
                    .iter()
                    .map(|w| w.name().to_string())
                    .collect(),
            })
    }
}

impl serde::Serialize for Weighting {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> std::result::Result<S::Ok, S::Error> {
        ser.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for Weighting {
    fn deserialize<D: serde::Deserializer<'de>>(de: D) -> std::result::Result<Self, D::Error> {
        let s = String::deserialize(de)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_display_roundtrip() {
        for w in Weighting::ALL {
            assert_eq!(w.to_string().parse::<Weighting>().unwrap(), w);
            assert_eq!(w.name().to_lowercase().parse::<Weighting>().unwrap(), w);
            assert_eq!(w.name().to_uppercase().parse::<Weighting>().unwrap(), w);
        }
        let e = "Wz".parse::<Weighting>().unwrap_err();
        assert!(matches!(e, Error::Unknown { .. }), "{e}");
    }

    #[test]
    fn serde_as_name() {
        let j = serde_json::to_string(&Weighting::Wk).unwrap();
        assert_eq!(j, "\"Wk\"");
        let w: Weighting = serde_json::from_str("\"wd\"").unwrap();
        assert_eq!(w, Weighting::Wd);
        assert!(serde_json::from_str::<Weighting>("\"Wx\"").is_err());
    }

    #[test]
    fn upward_step_asymptotes() {
        // ISO 8041-1 formula (4): |Hs| -> (f5/f6)^2 at low, -> 1 at high f.
        let secs = analog_sections(Weighting::Wk);
        let hs = secs[3];
        let lo = hs.eval(Complex64::new(0.0, 1e-6)).norm();
        let hi = hs.eval(Complex64::new(0.0, 1e7)).norm();
        assert!((lo - (2.37f64 / 3.35).powi(2)).abs() < 1e-9, "{lo}");
        assert!((hi - 1.0).abs() < 1e-9, "{hi}");
    }

    #[test]
    fn zero_and_negative_frequency() {
        assert_eq!(Weighting::Wk.factor(0.0), 0.0);
        assert_eq!(Weighting::Wk.factor(-1.0), 0.0);
        assert_eq!(Weighting::Wk.factor(f64::NAN), 0.0);
    }

    #[test]
    fn min_rates() {
        let m = Weighting::Wk.min_sample_rate();
        assert!((m - 178.25).abs() < 0.05, "{m}");
        let m = Weighting::Wf.min_sample_rate();
        assert!((m - 1.1247).abs() < 0.01, "{m}");
    }
}
