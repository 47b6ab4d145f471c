//! Rendering of ISO 2631-5 (shocks), MSDV and comfort results: only reads
//! the typed results (`axes.z.iso2631_5`, `exposure.iso2631_5`,
//! `axes.z.msdv`, `comfort`).

use crate::analysis::{Analysis, Axis};
use crate::compare::{Comparison, SeatShock};
use crate::metrics::iso2631_5::{ShockDose, ShockExposure};
use std::fmt::Write as _;

/// Table lines for `wbv analyze --shocks/--msdv/--comfort` (nothing when
/// none was requested).
pub fn analysis_extras_table(a: &Analysis, s: &mut String) {
    let z = a.axis(Axis::Z);
    if let Some(d) = z.and_then(|r| r.iso2631_5.as_ref()) {
        shock_dose_lines(d, a.exposure.iso2631_5.as_ref(), s);
    }
    if let Some(m) = z.and_then(|r| r.msdv.as_ref()) {
        let _ = writeln!(
            s,
            "\nmotion sickness (ISO 2631-1 Annex D, Wf): a_wf {:.4} m/s^2, MSDV_z {:.3} m/s^1.5 over {:.1} s, {:.3} m/s^1.5 over {:.2} h; about {:.1} % may vomit (K_m = 1/3)",
            m.aw_wf,
            m.msdv,
            m.duration_s,
            m.msdv_exposure,
            m.exposure_s / 3600.0,
            m.illness_percent
        );
    }
    if let Some(c) = &a.comfort {
        let _ = writeln!(s, "\ncomfort (ISO 2631-1 8.2, Annex C):");
        for p in &c.points {
            let aw: Vec<String> =
                p.aw.iter()
                    .map(|v| v.map_or("-".into(), |v| format!("{v:.4}")))
                    .collect();
            let _ = writeln!(
                s,
                "  {:<13} W {}/{}/{}  k {}/{}/{}  a_w {}  a_v {:.4} m/s^2",
                p.point.name(),
                p.weightings[0],
                p.weightings[1],
                p.weightings[2],
                p.k[0],
                p.k[1],
                p.k[2],
                aw.join("/"),
                p.av
            );
        }
        let _ = writeln!(
            s,
            "  overall {:.4} m/s^2: {}",
            c.overall,
            if c.reaction.is_empty() {
                "-"
            } else {
                &c.reaction
            }
        );
    }
}

fn shock_dose_lines(d: &ShockDose, e: Option<&ShockExposure>, s: &mut String) {
    let _ = writeln!(
        s,
        "\nshocks (ISO 2631-5:2018 Clause 5, z): D_z {:.2} m/s^2 from {} peaks (largest {:.2} m/s^2) over {:.1} s; seat peak {:.2} m/s^2: {}",
        d.dz,
        d.peaks,
        d.peak_max,
        d.duration_s,
        d.seat_peak,
        d.regime.describe()
    );
    if let Some(e) = e {
        let c = &e.scenario;
        let _ = writeln!(
            s,
            "  daily D_zd {:.2} m/s^2, S_d {:.3} MPa; Annex C ({}, from age {}, {} years, {} days/year): R {:.3}, probability {:.1} %",
            e.dzd,
            e.sd_mpa,
            c.sex.name(),
            c.start_age,
            c.years,
            c.days_per_year,
            e.r_factor,
            100.0 * e.probability
        );
    }
    if let Some(n) = &d.note {
        let _ = writeln!(s, "  {n}");
    }
}

/// Extra CSV header columns (appended when any extra was computed).
pub fn csv_header(a: &Analysis) -> String {
    let mut h = String::new();
    let z = a.axis(Axis::Z);
    if z.is_some_and(|r| r.iso2631_5.is_some()) {
        h.push_str(
            ",dz,peaks,peak_max,seat_peak,applicable,regime,dzd,sd_mpa,r_factor,probability",
        );
    }
    if z.is_some_and(|r| r.msdv.is_some()) {
        h.push_str(",msdv,msdv_exposure,illness_percent");
    }
    if a.comfort.is_some() {
        h.push_str(",comfort_av,comfort_reaction");
    }
    h
}

/// Extra CSV cells of one row: `axis` = Some(axis) for an axis row, None for
/// the daily row (per-record values on the z row, daily ones on the daily row).
pub fn csv_cells(a: &Analysis, axis: Option<Axis>) -> String {
    let mut c = String::new();
    let zr = a.axis(Axis::Z);
    let is_z = axis == Some(Axis::Z);
    if let Some(d) = zr.and_then(|r| r.iso2631_5.as_ref()) {
        if is_z {
            let _ = write!(
                c,
                ",{},{},{},{},{},{}",
                d.dz,
                d.peaks,
                d.peak_max,
                d.seat_peak,
                d.applicable,
                d.regime.key()
            );
        } else {
            c.push_str(",,,,,,");
        }
        match (axis, a.exposure.iso2631_5.as_ref()) {
            (None, Some(e)) => {
                let _ = write!(
                    c,
                    ",{},{},{},{}",
                    e.dzd, e.sd_mpa, e.r_factor, e.probability
                );
            }
            _ => c.push_str(",,,,"),
        }
    }
    if let Some(m) = zr.and_then(|r| r.msdv.as_ref()) {
        if is_z {
            let _ = write!(c, ",{},{},{}", m.msdv, m.msdv_exposure, m.illness_percent);
        } else {
            c.push_str(",,,");
        }
    }
    if let Some(cm) = &a.comfort {
        if axis.is_none() {
            let _ = write!(c, ",{},{}", cm.overall, super::csv_field(&cm.reaction));
        } else {
            c.push_str(",,");
        }
    }
    c
}

/// CSV cells of a seat result (`dz,...,ruled_out`, no leading comma).
pub fn seat_csv_cells(x: &SeatShock) -> String {
    let d = &x.dose;
    format!(
        "{},{},{},{},{},{},{},{},{},{}",
        d.dz,
        d.peaks,
        d.peak_max,
        d.applicable,
        d.regime.key(),
        x.dzd,
        x.sd_mpa,
        x.r_factor,
        x.probability,
        x.ruled_out
    )
}

/// The lines saying which options the shocks rule out.
pub fn compare_verdict(c: &Comparison, s: &mut String) {
    let v = &c.shocks;
    let _ = writeln!(
        s,
        "shocks (ISO 2631-5:2018, seat top): D_zd daily dose m/s^2, S_d MPa, R factor; * = {}",
        crate::metrics::iso2631_5::INDICATIVE
    );
    if v.ruled_out.is_empty() {
        let _ = writeln!(s, "shocks rule out no option; criterion: {}", v.criterion);
    }
    for r in &v.ruled_out {
        let masses: Vec<String> = r.masses_kg.iter().map(|m| format!("{m}")).collect();
        let _ = writeln!(
            s,
            "shocks rule out {} at {} kg{}; criterion: {}",
            r.seat,
            masses.join(", "),
            if r.applicable {
                String::new()
            } else {
                format!(" ({})", crate::metrics::iso2631_5::INDICATIVE)
            },
            v.criterion
        );
    }
}
