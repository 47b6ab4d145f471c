//! Self-contained HTML report of a retrofit comparison (`--report DIR`):
//! inline SVG charts drawn with plotters, no external resource, plus CSV and
//! JSON files of every number shown. Every file goes through
//! [`crate::output::atomic_write_bytes`], so a rerun replaces each file whole.
//!
//! The renderer reads [`Comparison`] and [`Curve`] values; the only numbers
//! it derives are for layout (axis ranges, decimation of the 1 s running
//! r.m.s. to at most [`MAX_TRACE_POINTS`] points by keeping each bin's maximum).

use super::{csv_field, fmt_hours, to_json};
use crate::compare::{Comparison, SeatResult, STOCK_SEAT};
use crate::error::{Error, Result};
use crate::exposure::{WBV_EAV_A8_M_S2, WBV_EAV_VDV, WBV_ELV_A8_M_S2, WBV_ELV_VDV};
use crate::output::atomic_write_bytes;
use crate::seat::{Preload, SeatModel};
use crate::sim::{transmissibility, Curve, Method, TABLE_A1_FREQS_HZ};
use plotters::prelude::*;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Most points drawn per running-r.m.s. trace.
pub const MAX_TRACE_POINTS: usize = 1500;
/// Reference operator mass of the paper (Table 1), kg.
pub const REFERENCE_MASS_KG: f64 = 81.9;
/// Base amplitude of the report's transmissibility curves (paper Table A1), m.
pub const CURVE_AMPLITUDE_M: f64 = 0.0025;

fn perr<E: std::fmt::Display>(e: E) -> Error {
    Error::input(format!("chart: {e}"))
}

/// Draw the series legend (upper right, framed) of a chart.
fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> Result<()> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(perr)
}

/// The mass of `masses` closest to the paper's 81.9 kg.
pub fn reference_mass(masses: &[f64]) -> f64 {
    masses
        .iter()
        .copied()
        .min_by(|a, b| {
            (a - REFERENCE_MASS_KG)
                .abs()
                .partial_cmp(&(b - REFERENCE_MASS_KG).abs())
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .unwrap_or(REFERENCE_MASS_KG)
}

/// Numerical transmissibility of each seat at the reference mass, 2.5 mm,
/// the paper's Table A1 frequencies (with friction and end stops).
///
/// # Errors
/// Simulation errors.
pub fn transmissibility_curves(
    seats: &[SeatModel],
    masses: &[f64],
    preload: Preload,
) -> Result<Vec<Curve>> {
    let m = reference_mass(masses);
    seats
        .iter()
        .map(|s| {
            transmissibility(
                s,
                m,
                preload,
                CURVE_AMPLITUDE_M,
                &TABLE_A1_FREQS_HZ,
                Method::Numerical,
            )
        })
        .collect()
}

fn color(i: usize) -> RGBColor {
    const C: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(23, 190, 207),
    ];
    C[i % C.len()]
}

/// Grouped bars: one group per label, one bar per series, with EAV/ELV lines.
/// `values[series][group]`.
#[allow(clippy::too_many_arguments)]
fn grouped_bars_svg(
    title: &str,
    x_desc: &str,
    y_desc: &str,
    groups: &[String],
    series: &[String],
    values: &[Vec<Option<f64>>],
    eav: f64,
    elv: f64,
) -> Result<String> {
    let ng = groups.len();
    let ns = series.len();
    let ymax = values
        .iter()
        .flatten()
        .flatten()
        .filter(|v| v.is_finite())
        .fold(elv * 1.1, |a, &b| a.max(b))
        * 1.08;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(-0.5f64..ng as f64 - 0.5, 0f64..ymax)
            .map_err(perr)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(ng + 1)
            .x_label_formatter(&|x| {
                if (x - x.round()).abs() > 1e-6 || *x < -0.01 {
                    return String::new();
                }
                groups.get(x.round() as usize).cloned().unwrap_or_default()
            })
            .x_desc(x_desc)
            .y_desc(y_desc)
            .draw()
            .map_err(perr)?;
        let w = 0.8 / ns.max(1) as f64;
        for (si, name) in series.iter().enumerate() {
            let col = color(si);
            let rects: Vec<Rectangle<(f64, f64)>> = (0..ng)
                .filter_map(|gi| {
                    let v = values.get(si)?.get(gi).copied().flatten()?;
                    let x0 = gi as f64 - 0.4 + si as f64 * w;
                    Some(Rectangle::new(
                        [(x0, 0.0), (x0 + w * 0.92, v)],
                        col.filled(),
                    ))
                })
                .collect();
            chart
                .draw_series(rects)
                .map_err(perr)?
                .label(name.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], col.filled()));
        }
        for (v, name, col) in [
            (eav, "EAV", RGBColor(230, 150, 0)),
            (elv, "ELV", RGBColor(200, 0, 0)),
        ] {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(-0.5, v), (ng as f64 - 0.5, v)],
                    6,
                    4,
                    col.stroke_width(2),
                ))
                .map_err(perr)?
                .label(format!("{name} {v}"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 14, y)], col.stroke_width(2))
                });
        }
        legend(&mut chart)?;
        root.present().map_err(perr)?;
    }
    Ok(svg)
}

/// Bars of one comparison: groups = masses, series = seats.
fn bars_svg(
    c: &Comparison,
    title: &str,
    y_desc: &str,
    value: &dyn Fn(&SeatResult) -> f64,
    eav: f64,
    elv: f64,
) -> Result<String> {
    let groups: Vec<String> = c.masses_kg.iter().map(|m| format!("{m} kg")).collect();
    let values: Vec<Vec<Option<f64>>> = c
        .seats
        .iter()
        .map(|s| {
            c.masses_kg
                .iter()
                .map(|&m| c.get(s, m).map(value))
                .collect()
        })
        .collect();
    grouped_bars_svg(
        title,
        "operator mass",
        y_desc,
        &groups,
        &c.seats,
        &values,
        eav,
        elv,
    )
}

/// Weighted 1/3-octave spectra of the floor z and each seat at the reference mass.
fn spectra_svg(c: &Comparison, mass: f64) -> Result<String> {
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let pts = |r: &crate::analysis::AxisResult| -> Vec<(f64, f64)> {
        r.spectrum
            .as_ref()
            .map(|s| {
                s.bands
                    .iter()
                    .map(|b| (b.exact_hz, b.weighted_rms.max(1e-6)))
                    .collect()
            })
            .unwrap_or_default()
    };
    if let Some(z) = c.floor.axes.get("z") {
        series.push(("floor z".into(), pts(z)));
    }
    for seat in &c.seats {
        if let Some(r) = c.get(seat, mass) {
            series.push((format!("{seat} seat top"), pts(&r.axes["z"])));
        }
    }
    let ymax = series
        .iter()
        .flat_map(|s| s.1.iter().map(|p| p.1))
        .fold(1e-3, f64::max)
        * 2.0;
    let ymin = (ymax * 1e-4).max(1e-5);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("Wk-weighted 1/3-octave spectra, z ({mass} kg)"),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d((0.4f64..100f64).log_scale(), (ymin..ymax).log_scale())
            .map_err(perr)?;
        chart
            .configure_mesh()
            .x_desc("frequency (Hz)")
            .y_desc("weighted band r.m.s. (m/s^2)")
            .draw()
            .map_err(perr)?;
        for (i, (name, p)) in series.into_iter().enumerate() {
            let col = if i == 0 { BLACK } else { color(i - 1) };
            let p: Vec<(f64, f64)> = p.into_iter().map(|(f, v)| (f, v.max(ymin))).collect();
            chart
                .draw_series(LineSeries::new(p.clone(), col.stroke_width(2)))
                .map_err(perr)?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 14, y)], col.stroke_width(2))
                });
            chart
                .draw_series(p.into_iter().map(|q| Circle::new(q, 2, col.filled())))
                .map_err(perr)?;
        }
        legend(&mut chart)?;
        root.present().map_err(perr)?;
    }
    Ok(svg)
}

/// Decimate a 1 s trace to at most `MAX_TRACE_POINTS` (max per bin).
fn decimate(h: &[f32]) -> Vec<(f64, f64)> {
    let bin = h.len().div_ceil(MAX_TRACE_POINTS).max(1);
    h.chunks(bin)
        .enumerate()
        .map(|(i, c)| {
            let t = ((i * bin) as f64 + 1.0) / 60.0;
            (t, c.iter().fold(0f32, |a, &b| a.max(b)) as f64)
        })
        .collect()
}

/// 1 s running r.m.s. (Wk, z) over time: floor and each seat at the reference mass.
fn running_svg(c: &Comparison, mass: f64) -> Result<String> {
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    if let Some(h) = c
        .floor
        .axes
        .get("z")
        .and_then(|r| r.running_rms_1s.as_ref())
    {
        series.push(("floor z".into(), decimate(h)));
    }
    for seat in &c.seats {
        if let Some(h) = c
            .get(seat, mass)
            .and_then(|r| r.axes["z"].running_rms_1s.as_ref())
        {
            series.push((format!("{seat} seat top"), decimate(h)));
        }
    }
    let tmax = series
        .iter()
        .flat_map(|s| s.1.last().map(|p| p.0))
        .fold(1.0 / 60.0, f64::max);
    let ymax = series
        .iter()
        .flat_map(|s| s.1.iter().map(|p| p.1))
        .fold(0.1, f64::max)
        * 1.1;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 380)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("running r.m.s. (linear, 1 s; Wk, z) over time ({mass} kg)"),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(0f64..tmax, 0f64..ymax)
            .map_err(perr)?;
        chart
            .configure_mesh()
            .x_desc("time (min)")
            .y_desc("a_w(t) (m/s^2)")
            .draw()
            .map_err(perr)?;
        for (i, (name, p)) in series.into_iter().enumerate() {
            let col = if i == 0 { BLACK } else { color(i - 1) };
            chart
                .draw_series(LineSeries::new(p, col.stroke_width(1)))
                .map_err(perr)?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 14, y)], col.stroke_width(2))
                });
        }
        legend(&mut chart)?;
        root.present().map_err(perr)?;
    }
    Ok(svg)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Plain-language findings of a comparison (also used by `wbv demo`).
pub fn summary_lines(c: &Comparison) -> Vec<String> {
    let mut out = Vec::new();
    let f = &c.floor.exposure;
    out.push(format!(
        "Without any seat (floor), the daily A(8) over {:.1} h is {:.2} m/s² ({} axis) and the daily VDV {:.1} m/s^1.75: {}.",
        f.exposure_time_h,
        f.a8,
        super::axis_or_dash(f.a8_axis),
        f.vdv,
        f.status.label()
    ));
    for seat in &c.seats {
        let rs: Vec<&SeatResult> = c.results.iter().filter(|r| &r.seat == seat).collect();
        if rs.is_empty() {
            continue;
        }
        let a8s: Vec<f64> = rs.iter().map(|r| r.a8).collect();
        let (lo, hi) = (
            a8s.iter().cloned().fold(f64::INFINITY, f64::min),
            a8s.iter().cloned().fold(0.0, f64::max),
        );
        let above = rs
            .iter()
            .filter(|r| r.a8 >= WBV_EAV_A8_M_S2 || r.vdv >= WBV_EAV_VDV)
            .count();
        let seat_lo = rs
            .iter()
            .map(|r| r.seat_factor)
            .fold(f64::INFINITY, f64::min);
        let seat_hi = rs.iter().map(|r| r.seat_factor).fold(0.0, f64::max);
        let mut line = format!(
            "{seat}: A(8) {lo:.2}–{hi:.2} m/s² over {}–{} kg, SEAT {seat_lo:.2}–{seat_hi:.2}; {above} of {} masses at or above an action value.",
            c.masses_kg.iter().cloned().fold(f64::INFINITY, f64::min),
            c.masses_kg.iter().cloned().fold(0.0, f64::max),
            rs.len()
        );
        if seat != STOCK_SEAT {
            let ch: Vec<f64> = rs
                .iter()
                .filter_map(|r| r.change_vs_stock.map(|c| c.a8_pct))
                .collect();
            if !ch.is_empty() {
                let mean = ch.iter().sum::<f64>() / ch.len() as f64;
                let zc: Vec<f64> = rs
                    .iter()
                    .filter_map(|r| r.change_vs_stock.map(|c| c.aw_z_pct))
                    .collect();
                let zmean = zc.iter().sum::<f64>() / zc.len().max(1) as f64;
                let _ = write!(
                    line,
                    " Against the stock seat its seat-top a_wz changes by {zmean:+.0} % and its daily A(8) by {mean:+.0} % on average."
                );
            }
        }
        let impacts: u64 = rs.iter().map(|r| r.endstop_impacts).sum();
        if impacts > 0 {
            let worst = rs
                .iter()
                .max_by_key(|r| r.endstop_impacts)
                .map(|r| r.mass_kg)
                .unwrap_or(0.0);
            let hours = c.floor.input.duration_s / 3600.0 * rs.len() as f64;
            let per_hour = impacts as f64 / hours.max(1e-9);
            let plural = if impacts == 1 { "impact" } else { "impacts" };
            if per_hour >= 60.0 {
                let _ = write!(
                    line,
                    " It hits its end stops repeatedly ({impacts} {plural} over the masses, {per_hour:.0} per hour, most at {worst} kg): the travel is used up, and the shocks raise VDV and the crest factor."
                );
            } else {
                let _ = write!(
                    line,
                    " It touches its end stops occasionally ({impacts} {plural} over the masses in {:.0} s each, most at {worst} kg).",
                    c.floor.input.duration_s
                );
            }
        }
        let horiz = rs.iter().filter(|r| r.horizontal_dominates).count();
        if horiz > 0 {
            let _ = write!(
                line,
                " For {horiz} masses a horizontal axis (1.4 a_wx or 1.4 a_wy) sets A(8): a vertical cushion cannot lower that daily value."
            );
        }
        if c.preload == Preload::Fixed && rs.len() > 1 {
            let _ = write!(
                line,
                " With the preload fixed at the 81.9 kg setting, masses away from 81.9 kg sit off the low-stiffness point."
            );
        }
        out.push(line);
    }
    out
}

fn spectra_csv(c: &Comparison) -> String {
    let mut s = String::from("signal,mass_kg,band_hz,exact_hz,rms,weighted_rms\n");
    let mut row = |name: &str, m: &str, r: &crate::analysis::AxisResult| {
        if let Some(sp) = &r.spectrum {
            for b in &sp.bands {
                let _ = writeln!(
                    s,
                    "{},{m},{},{},{},{}",
                    csv_field(name),
                    b.nominal_hz,
                    b.exact_hz,
                    b.rms,
                    b.weighted_rms
                );
            }
        }
    };
    if let Some(z) = c.floor.axes.get("z") {
        row("floor z", "", z);
    }
    for r in &c.results {
        row(&r.seat, &r.mass_kg.to_string(), &r.axes["z"]);
    }
    s
}

fn running_csv(c: &Comparison) -> String {
    let mut s = String::from("signal,mass_kg,time_s,running_rms_1s\n");
    let mut row = |name: &str, m: &str, h: &Option<Vec<f32>>| {
        if let Some(h) = h {
            for (i, v) in h.iter().enumerate() {
                let _ = writeln!(s, "{},{m},{},{}", csv_field(name), i + 1, v);
            }
        }
    };
    if let Some(z) = c.floor.axes.get("z") {
        row("floor z", "", &z.running_rms_1s);
    }
    for r in &c.results {
        row(&r.seat, &r.mass_kg.to_string(), &r.axes["z"].running_rms_1s);
    }
    s
}

fn curves_csv(curves: &[Curve]) -> String {
    let mut s = String::from("seat,mass_kg,amplitude_m,freq_hz,tr,tr_m2,impacts\n");
    for c in curves {
        for p in &c.points {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{}",
                csv_field(&c.seat),
                c.mass_kg,
                c.amplitude_m,
                p.freq_hz,
                p.tr,
                p.tr_m2.map(|v| v.to_string()).unwrap_or_default(),
                p.impacts
            );
        }
    }
    s
}

/// Names of the charts in the report, in order (tests check each is drawn).
pub const CHARTS: [&str; 5] = [
    "a8-bars",
    "vdv-bars",
    "spectra",
    "running-rms",
    "transmissibility",
];

const STYLE: &str = r#"<style>
body { font-family: sans-serif; max-width: 1000px; margin: 2em auto; color: #222; }
table { border-collapse: collapse; font-size: 13px; margin: 0.5em 0; } td, th { border: 1px solid #bbb; padding: 3px 6px; text-align: right; }
th { background: #eee; } td.l { text-align: left; } .above_elv { background: #f8c0c0; } .eav_to_elv { background: #fbe3b0; } .below_eav { background: #d6f0d0; }
figure { margin: 1.5em 0; } .note { color: #555; font-size: 13px; }
</style>
<script>window.wbvErrors = []; window.addEventListener('error', function (e) { window.wbvErrors.push(String(e.message)); });</script>"#;

fn page_head(title: &str) -> String {
    format!("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{t}</title>\n{STYLE}\n</head><body>\n<h1>{t}</h1>\n", t = esc(title))
}

fn status_class(s: crate::exposure::Status) -> String {
    serde_json::to_value(s)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}

/// The results table, charts and findings of one comparison; chart ids get `prefix`.
///
/// # Errors
/// Chart backend errors.
pub fn comparison_section(c: &Comparison, curves: &[Curve], prefix: &str) -> Result<String> {
    let mass = reference_mass(&c.masses_kg);
    let a8 = bars_svg(
        c,
        "Daily A(8) per seat option and operator mass",
        "A(8) (m/s^2)",
        &|r| r.a8,
        WBV_EAV_A8_M_S2,
        WBV_ELV_A8_M_S2,
    )?;
    let vdv = bars_svg(
        c,
        "Daily VDV per seat option and operator mass",
        "VDV (m/s^1.75)",
        &|r| r.vdv,
        WBV_EAV_VDV,
        WBV_ELV_VDV,
    )?;
    let spectra = spectra_svg(c, mass)?;
    let running = running_svg(c, mass)?;
    let tr = if curves.is_empty() {
        String::from("<p>no transmissibility curves</p>")
    } else {
        crate::sim::plot::curves_svg(
            curves,
            &format!("Transmissibility at {mass} kg, 2.5 mm (numerical, friction and end stops)"),
        )?
    };
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<p class=\"note\">Input: {} — {:.0} s at {} Hz, exposure {:.2} h, preload {:?}.</p>\n<h3>Findings</h3><ul>",
        esc(&c.floor.input.path),
        c.floor.input.duration_s,
        c.floor.input.sample_rate_hz,
        c.floor.exposure.exposure_time_h,
        c.preload
    );
    for l in summary_lines(c) {
        let _ = writeln!(h, "<li>{}</li>", esc(&l));
    }
    for n in &c.notes {
        let _ = writeln!(h, "<li class=\"note\">{}</li>", esc(&n.to_string()));
    }
    h.push_str("</ul>\n<table><tr><th>seat</th><th>mass kg</th><th>SEAT</th><th>a<sub>wz</sub></th><th>VDV<sub>z</sub></th><th>MTVV<sub>z</sub></th><th>CF</th><th>A(8)</th><th>axis</th><th>VDV</th><th>status</th><th>to EAV</th><th>impacts</th><th>ΔA(8) vs stock</th><th>D<sub>zd</sub></th><th>S<sub>d</sub> MPa</th><th>R</th></tr>\n");
    for r in &c.results {
        let z = &r.axes["z"].metrics;
        let _ = writeln!(
            h,
            "<tr class=\"{}\"><td class=\"l\">{}</td><td>{}</td><td>{:.2}</td><td>{:.3}</td><td>{:.2}</td><td>{:.3}</td><td>{:.1}</td><td>{:.3}</td><td>{}</td><td>{:.2}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2}</td><td>{:.3}</td><td>{:.2}{}</td></tr>",
            status_class(r.status),
            esc(&r.seat),
            r.mass_kg,
            r.seat_factor,
            z.aw,
            z.vdv,
            z.mtvv,
            z.crest_factor,
            r.a8,
            super::axis_or_dash(r.a8_axis),
            r.vdv,
            r.status.label(),
            fmt_hours(r.time_to_eav_h.a8),
            r.endstop_impacts,
            r.change_vs_stock.map(|c| format!("{:+.0} %", c.a8_pct)).unwrap_or_else(|| "-".into()),
            r.iso2631_5.dzd,
            r.iso2631_5.sd_mpa,
            r.iso2631_5.r_factor,
            if r.iso2631_5.dose.applicable { "" } else { "*" },
        );
    }
    h.push_str("</table>\n");
    let mut verdict = String::new();
    super::shocks::compare_verdict(c, &mut verdict);
    for l in verdict.lines() {
        let _ = writeln!(h, "<p class=\"note\">{}</p>", esc(l));
    }
    for (id, cap, svg) in [
        (CHARTS[0], "A(8) per option and mass, with the EAV (0.5) and ELV (1.15 m/s²) of 2002/44/EC.", &a8),
        (CHARTS[1], "VDV per option and mass, with the EAV (9.1) and ELV (21 m/s^1.75).", &vdv),
        (CHARTS[2], "Seat-top vs floor Wk-weighted 1/3-octave spectra (ISO 2631-1 band method).", &spectra),
        (CHARTS[3], "1 s running r.m.s. (ISO 2631-1 eq. (2)) of floor and seat top; each point is the maximum of its bin.", &running),
        (CHARTS[4], "Transmissibility of each seat option (paper Table A1 frequencies, 2.5 mm).", &tr),
    ] {
        let _ = writeln!(h, "<figure class=\"chart\" id=\"{prefix}{id}\">{svg}<figcaption class=\"note\">{}</figcaption></figure>", esc(cap));
    }
    Ok(h)
}

fn data_links(extra: &str) -> String {
    format!(
        "<p class=\"note\">Generated by wbv {}. Data files: {extra}<a href=\"results.csv\">results.csv</a>, <a href=\"results.json\">results.json</a>, <a href=\"spectra.csv\">spectra.csv</a>, <a href=\"running_rms.csv\">running_rms.csv</a>, <a href=\"transmissibility.csv\">transmissibility.csv</a>.</p>\n",
        env!("CARGO_PKG_VERSION")
    )
}

/// Render the HTML document of one comparison.
///
/// # Errors
/// Chart backend errors.
pub fn render_html(c: &Comparison, curves: &[Curve], title: &str) -> Result<String> {
    let mut h = page_head(title);
    h.push_str(&data_links(""));
    h.push_str("<h2>Results</h2>\n");
    h.push_str(&comparison_section(c, curves, "")?);
    h.push_str("</body></html>\n");
    Ok(h)
}

/// Write `index.html` and the data files into `dir` (created if needed).
/// Returns the path of `index.html`.
///
/// # Errors
/// [`Error::Io`] for directory or file errors; chart errors.
pub fn write_report(dir: &Path, c: &Comparison, curves: &[Curve], title: &str) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let html = render_html(c, curves, title)?;
    atomic_write_bytes(
        &dir.join("results.json"),
        to_json(&serde_json::json!({"comparison": c, "transmissibility": curves}))?.as_bytes(),
    )?;
    atomic_write_bytes(&dir.join("results.csv"), super::compare_csv(c).as_bytes())?;
    atomic_write_bytes(&dir.join("spectra.csv"), spectra_csv(c).as_bytes())?;
    atomic_write_bytes(&dir.join("running_rms.csv"), running_csv(c).as_bytes())?;
    atomic_write_bytes(
        &dir.join("transmissibility.csv"),
        curves_csv(curves).as_bytes(),
    )?;
    let index = dir.join("index.html");
    atomic_write_bytes(&index, html.as_bytes())?;
    Ok(index)
}

/// Names of the fleet-level charts.
pub const FLEET_CHARTS: [&str; 2] = ["fleet-a8", "fleet-vdv"];

/// Render the fleet report page.
///
/// # Errors
/// Chart backend errors.
pub fn render_fleet_html(
    f: &crate::fleet::FleetResult,
    curves: &[Curve],
    title: &str,
) -> Result<String> {
    let mut h = page_head(title);
    h.push_str(&data_links(
        "<a href=\"operators.csv\">operators.csv</a>, <a href=\"summary.csv\">summary.csv</a>, ",
    ));
    let _ = writeln!(h, "<p class=\"note\">Fleet file: {}. Daily values combine the tasks per axis, then take the highest axis: {}.</p>", esc(&f.source), esc(&f.combination_rule));
    h.push_str("<h2>Fleet summary</h2>\n<table><tr><th>rank</th><th>seat option</th><th>operators</th><th>at/above EAV</th><th>at/above ELV</th><th>mean A(8)</th><th>mean ΔA(8) vs stock</th></tr>\n");
    let mut summary: Vec<&crate::fleet::OptionSummary> = f.summary.iter().collect();
    summary.sort_by_key(|s| s.rank);
    for s in &summary {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.3}</td><td>{}</td></tr>",
            s.rank,
            esc(&s.seat),
            s.operators,
            s.at_or_above_eav,
            s.at_or_above_elv,
            s.mean_a8,
            s.mean_a8_change_pct.map(|v| format!("{v:+.1} %")).unwrap_or_else(|| "-".into())
        );
    }
    h.push_str("</table>\n<h2>Operators</h2>\n<table><tr><th>operator</th><th>kg</th><th>machine</th><th>seat option</th><th>A(8)</th><th>axis</th><th>VDV</th><th>axis</th><th>status</th><th>ΔA(8)</th><th>impacts</th><th>D<sub>zd</sub></th><th>S<sub>d</sub> MPa</th><th>R</th></tr>\n");
    for o in &f.operators {
        for d in &o.options {
            let _ = writeln!(
                h,
                "<tr class=\"{}\"><td class=\"l\">{}</td><td>{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{:.3}</td><td>{}</td><td>{:.2}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2}</td><td>{:.3}</td><td>{:.2}{}</td></tr>",
                status_class(d.status),
                esc(&o.operator),
                o.mass_kg,
                esc(&o.machine),
                esc(&d.seat),
                d.a8,
                super::axis_or_dash(d.a8_axis),
                d.vdv,
                super::axis_or_dash(d.vdv_axis),
                d.status.label(),
                d.a8_change_pct.map(|v| format!("{v:+.0} %")).unwrap_or_else(|| "-".into()),
                d.endstop_impacts,
                d.iso2631_5.dzd,
                d.iso2631_5.sd_mpa,
                d.iso2631_5.r_factor,
                if d.iso2631_5.applicable { "" } else { "*" }
            );
        }
    }
    h.push_str("</table>\n");
    let groups: Vec<String> = f
        .operators
        .iter()
        .map(|o| format!("{} ({} kg)", o.operator, o.mass_kg))
        .collect();
    let seats: Vec<String> = f.summary.iter().map(|s| s.seat.clone()).collect();
    let val = |pick: &dyn Fn(&crate::fleet::OptionDay) -> f64| -> Vec<Vec<Option<f64>>> {
        seats
            .iter()
            .map(|s| {
                f.operators
                    .iter()
                    .map(|o| o.options.iter().find(|d| &d.seat == s).map(pick))
                    .collect()
            })
            .collect()
    };
    let a8 = grouped_bars_svg(
        "Daily A(8) per operator and seat option",
        "operator",
        "A(8) (m/s^2)",
        &groups,
        &seats,
        &val(&|d| d.a8),
        WBV_EAV_A8_M_S2,
        WBV_ELV_A8_M_S2,
    )?;
    let vdv = grouped_bars_svg(
        "Daily VDV per operator and seat option",
        "operator",
        "VDV (m/s^1.75)",
        &groups,
        &seats,
        &val(&|d| d.vdv),
        WBV_EAV_VDV,
        WBV_ELV_VDV,
    )?;
    let _ = writeln!(h, "<figure class=\"chart\" id=\"{}\">{a8}<figcaption class=\"note\">Daily A(8) over the shift's tasks, with the EAV and ELV.</figcaption></figure>", FLEET_CHARTS[0]);
    let _ = writeln!(h, "<figure class=\"chart\" id=\"{}\">{vdv}<figcaption class=\"note\">Daily VDV over the shift's tasks, with the EAV and ELV.</figcaption></figure>", FLEET_CHARTS[1]);
    for (mi, m) in f.machines.iter().enumerate() {
        for (ti, t) in m.tasks.iter().enumerate() {
            let _ = writeln!(
                h,
                "<h2>{} — {} ({} h per shift)</h2>",
                esc(&m.name),
                esc(&t.name),
                t.hours
            );
            h.push_str(&comparison_section(
                &t.comparison,
                curves,
                &format!("m{mi}t{ti}-"),
            )?);
        }
    }
    h.push_str("</body></html>\n");
    Ok(h)
}

fn prefixed(prefix: &str, csv: &str, header_prefix: &str, first: bool) -> String {
    let mut out = String::new();
    for (i, line) in csv.lines().enumerate() {
        if i == 0 {
            if first {
                let _ = writeln!(out, "{header_prefix}{line}");
            }
        } else {
            let _ = writeln!(out, "{prefix}{line}");
        }
    }
    out
}

/// Write the fleet report into `dir`; returns the path of `index.html`.
///
/// # Errors
/// [`Error::Io`]; chart errors.
pub fn write_fleet_report(
    dir: &Path,
    f: &crate::fleet::FleetResult,
    curves: &[Curve],
    title: &str,
) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let html = render_fleet_html(f, curves, title)?;
    let (mut results, mut spectra, mut running) = (String::new(), String::new(), String::new());
    let mut first = true;
    for m in &f.machines {
        for t in &m.tasks {
            let p = format!("{},{},", csv_field(&m.name), csv_field(&t.name));
            results.push_str(&prefixed(
                &p,
                &super::compare_csv(&t.comparison),
                "machine,task,",
                first,
            ));
            spectra.push_str(&prefixed(
                &p,
                &spectra_csv(&t.comparison),
                "machine,task,",
                first,
            ));
            running.push_str(&prefixed(
                &p,
                &running_csv(&t.comparison),
                "machine,task,",
                first,
            ));
            first = false;
        }
    }
    let ops = super::fleet_operators_csv(f);
    let mut sum = String::from(
        "rank,seat,operators,at_or_above_eav,at_or_above_elv,mean_a8,mean_a8_change_pct\n",
    );
    for s in &f.summary {
        let _ = writeln!(
            sum,
            "{},{},{},{},{},{},{}",
            s.rank,
            csv_field(&s.seat),
            s.operators,
            s.at_or_above_eav,
            s.at_or_above_elv,
            s.mean_a8,
            s.mean_a8_change_pct
                .map(|v| v.to_string())
                .unwrap_or_default()
        );
    }
    atomic_write_bytes(
        &dir.join("results.json"),
        to_json(&serde_json::json!({"fleet": f, "transmissibility": curves}))?.as_bytes(),
    )?;
    atomic_write_bytes(&dir.join("results.csv"), results.as_bytes())?;
    atomic_write_bytes(&dir.join("spectra.csv"), spectra.as_bytes())?;
    atomic_write_bytes(&dir.join("running_rms.csv"), running.as_bytes())?;
    atomic_write_bytes(
        &dir.join("transmissibility.csv"),
        curves_csv(curves).as_bytes(),
    )?;
    atomic_write_bytes(&dir.join("operators.csv"), ops.as_bytes())?;
    atomic_write_bytes(&dir.join("summary.csv"), sum.as_bytes())?;
    let index = dir.join("index.html");
    atomic_write_bytes(&index, html.as_bytes())?;
    Ok(index)
}
