//! `wbv transmissibility` renderers (schema
//! [`super::schema::transmissibility_points`]).

use super::{csv, schema, text};
use crate::sim::Curve;
use std::fmt::Write;

/// `wbv transmissibility --format table`: per curve, its points and summary.
pub fn transmissibility_table(curves: &[Curve]) -> String {
    let cols: Vec<_> = schema::transmissibility_points()
        .into_iter()
        .filter(|c| ["freq_hz", "tr", "tr_m2", "impacts", "stuck_fraction"].contains(&c.key))
        .collect();
    let mut s = String::new();
    for c in curves {
        let _ = writeln!(
            s,
            "seat {}  mass {} kg  amplitude {} mm  friction {}  preload {}  method {}",
            c.seat,
            c.mass_kg,
            c.amplitude_m * 1e3,
            if c.friction { "on" } else { "off" },
            c.preload,
            match c.method {
                crate::sim::Method::Numerical => "numerical",
                crate::sim::Method::Analytical => "analytical",
            }
        );
        let rows: Vec<_> = c.points.iter().map(|p| (c, p)).collect();
        s.push_str(&text::table(&cols, &rows));
        let sm = &c.summary;
        let bands: Vec<String> = sm
            .attenuation_bands_hz
            .iter()
            .map(|b| format!("{:.2}-{:.2}", b[0], b[1]))
            .collect();
        let _ = writeln!(
            s,
            "{}  cut-off {} Hz  attenuation bands [{}] Hz  end-stop impacts {}",
            c.peak(),
            schema::Cell::opt(sm.cutoff_hz, 3).text(),
            bands.join(", "),
            sm.endstop_impacts
        );
        if !sm.multivalued_hz.is_empty() {
            let r: Vec<String> = sm
                .multivalued_hz
                .iter()
                .map(|b| format!("{:.3}-{:.3}", b[0], b[1]))
                .collect();
            let _ = writeln!(
                s,
                "multi-valued (jump-up to jump-down) [{}] Hz",
                r.join(", ")
            );
        }
        if sm.endstop_impacts > 0 {
            let _ = writeln!(
                s,
                "WARNING: the seat hits its end stops at this excitation ({} impacts in the measured cycles)",
                sm.endstop_impacts
            );
        }
        s.push('\n');
    }
    s
}

/// `wbv transmissibility --format csv` and the reports' `transmissibility.csv`.
///
/// # Errors
/// As [`csv::csv`].
pub fn transmissibility_csv(curves: &[Curve]) -> crate::Result<String> {
    csv::csv(
        &schema::transmissibility_points(),
        &schema::point_rows(curves),
    )
}
