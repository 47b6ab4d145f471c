//! `wbv compare` renderers: the seat results table and CSV (schema
//! [`super::schema::seat_results`]) and the plain-language findings.

use super::schema::{self, Cell};
use super::{csv, text};
use crate::compare::{Comparison, OptionFindings, ENDSTOP_RATE_LIMIT_PER_MIN};
use crate::seat::Preload;
use crate::signal::Axis;
use std::fmt::Write;

/// Columns of the compare table (the CSV has them all).
const TABLE_KEYS: [&str; 21] = [
    "seat",
    "mass_kg",
    "seat_factor",
    "aw_z",
    "vdv_z",
    "mtvv_z",
    "crest_factor_z",
    "a8",
    "a8_axis",
    "vdv",
    "vdv_axis",
    "status",
    "time_to_eav_a8_h",
    "impacts_per_min",
    "endstop_flag",
    "a8_change_pct",
    "vdv_change_pct",
    "dzd",
    "sd_mpa",
    "r_factor",
    "applicable",
];

/// The seat results columns shown in the compare table.
pub fn table_columns() -> Vec<schema::Column<crate::compare::SeatResult>> {
    schema::seat_results()
        .into_iter()
        .filter(|c| TABLE_KEYS.contains(&c.key))
        .collect()
}

/// `wbv compare --format table`.
pub fn compare_table(c: &Comparison) -> String {
    let mut s = String::new();
    let f = &c.floor;
    let _ = writeln!(
        s,
        "floor: {} ({:.0} s at {} Hz); exposure {:.2} h",
        f.input.path, f.input.duration_s, f.input.sample_rate_hz, f.exposure.exposure_time_h
    );
    let aw = |a: Axis| Cell::opt(f.axis(a).map(|r| r.metrics.aw), 3).text();
    let _ = writeln!(
        s,
        "floor a_w x/y/z: {} / {} / {} m/s^2; floor A(8) {:.3} ({}), VDV {:.2} ({}) [{}]\n",
        aw(Axis::X),
        aw(Axis::Y),
        aw(Axis::Z),
        f.exposure.a8,
        f.exposure.a8_axis_label(),
        f.exposure.vdv,
        f.exposure.vdv_axis_label(),
        f.exposure.status
    );
    s.push_str(&text::table(&table_columns(), &c.results));
    s.push('\n');
    super::shocks::compare_verdict(c, &mut s);
    s.push_str(&ranking_text(c));
    for n in &c.notes {
        let _ = writeln!(s, "note: {n}");
    }
    if c.results.iter().any(|r| r.horizontal_dominates) {
        let _ = writeln!(
            s,
            "note: where A(8) axis is x or y, a vertical cushion cannot lower the daily A(8) (it is max(1.4 a_wx, 1.4 a_wy, a_wz))"
        );
    }
    let _ = writeln!(
        s,
        "units: SEAT = seat a_wz / floor a_wz; dA(8), dVDV vs {} at the same mass; end stops = more than {ENDSTOP_RATE_LIMIT_PER_MIN} impacts per minute",
        c.baseline.as_deref().unwrap_or("(no baseline)")
    );
    s
}

/// The options in rank order with their flags, and the rule.
fn ranking_text(c: &Comparison) -> String {
    let mut s = String::from("ranking (mean over the masses):\n");
    let mut opts: Vec<&OptionFindings> = c.options.iter().collect();
    opts.sort_by_key(|o| o.rank);
    for o in opts {
        let _ = writeln!(
            s,
            "  {}. {}  mean A(8) {:.3} m/s^2, mean VDV {:.2} m/s^1.75{}",
            o.rank,
            o.seat,
            o.mean_a8,
            o.mean_vdv,
            if o.endstop_flag {
                format!(
                    "  END STOPS: up to {:.1} impacts/min",
                    o.max_impacts_per_min
                )
            } else {
                String::new()
            }
        );
    }
    let _ = writeln!(s, "  rule: {}", c.ranking_rule);
    s
}

/// `wbv compare --format csv` and `results.csv`: one row per seat x mass.
///
/// # Errors
/// As [`csv::csv`].
pub fn compare_csv(c: &Comparison) -> crate::Result<String> {
    csv::csv(&schema::seat_results(), &c.results)
}

/// Plain-language findings of a comparison (HTML report, `wbv demo`), from
/// the per-option findings the comparison computed.
pub fn findings(c: &Comparison) -> Vec<String> {
    let mut out = Vec::new();
    let f = &c.floor.exposure;
    out.push(format!(
        "Without any seat (floor), the daily A(8) over {:.1} h is {:.2} m/s² ({} axis) and the daily VDV {:.1} m/s^1.75: {}.",
        f.exposure_time_h,
        f.a8,
        f.a8_axis_label(),
        f.vdv,
        f.status
    ));
    let (mlo, mhi) = c
        .masses_kg
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &m| {
            (l.min(m), h.max(m))
        });
    for o in &c.options {
        if o.masses == 0 {
            continue;
        }
        let mut line = format!(
            "{} (rank {}): A(8) {:.2}–{:.2} m/s² over {mlo}–{mhi} kg, SEAT {:.2}–{:.2}; {} of {} masses at or above an action value.",
            o.seat,
            o.rank,
            o.a8_range[0],
            o.a8_range[1],
            o.seat_factor_range[0],
            o.seat_factor_range[1],
            o.at_or_above_eav,
            o.masses
        );
        if let (Some(a8), Some(z)) = (o.mean_a8_change_pct, o.mean_aw_z_change_pct) {
            let _ = write!(
                line,
                " Against {} its seat-top a_wz changes by {z:+.0} % and its daily A(8) by {a8:+.0} % on average.",
                c.baseline.as_deref().unwrap_or("the baseline")
            );
        }
        if o.endstop_impacts > 0 {
            let plural = if o.endstop_impacts == 1 {
                "impact"
            } else {
                "impacts"
            };
            let worst = o.worst_mass_kg.unwrap_or(f64::NAN);
            if o.endstop_flag {
                let _ = write!(
                    line,
                    " It hits its end stops repeatedly ({} {plural} over the masses, {:.0} per hour, up to {:.1} per minute, most at {worst} kg): the travel is used up, and the shocks raise VDV and the crest factor. Flagged: ranked after every option without this.",
                    o.endstop_impacts, o.impacts_per_hour, o.max_impacts_per_min
                );
            } else {
                let _ = write!(
                    line,
                    " It touches its end stops occasionally ({} {plural} over the masses in {:.0} s each, {:.1} per hour, most at {worst} kg).",
                    o.endstop_impacts, c.floor.input.duration_s, o.impacts_per_hour
                );
            }
        }
        if o.horizontal_dominates > 0 {
            let _ = write!(
                line,
                " For {} masses a horizontal axis (1.4 a_wx or 1.4 a_wy) sets A(8): a vertical cushion cannot lower that daily value.",
                o.horizontal_dominates
            );
        }
        if c.preload == Preload::Fixed && o.masses > 1 {
            let _ = write!(
                line,
                " With the preload fixed at the 81.9 kg setting, masses away from 81.9 kg sit off the low-stiffness point."
            );
        }
        out.push(line);
    }
    out.push(format!("Ranking rule: {}.", c.ranking_rule));
    out
}
