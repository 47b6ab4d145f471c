//! Renderers: turn result structs into text (table, CSV, JSON). Renderers only
//! read results; they compute nothing but formatting.

use crate::analysis::Analysis;
use crate::exposure::Exposure;
use std::fmt::Write;

/// Format an optional number of hours.
pub fn fmt_hours(h: Option<f64>) -> String {
    match h {
        None => "never".into(),
        Some(h) if h > 24.0 * 365.0 => ">1 year".into(),
        Some(h) if h >= 1.0 => format!("{h:.2} h"),
        Some(h) => format!("{:.1} min", h * 60.0),
    }
}

/// An axis name, or `-` for none.
pub fn axis_or_dash(a: Option<crate::signal::Axis>) -> String {
    a.map(|a| a.to_string()).unwrap_or_else(|| "-".into())
}

/// JSON text of any serializable result (pretty, trailing newline).
pub fn to_json<T: serde::Serialize>(v: &T) -> crate::Result<String> {
    let mut s = serde_json::to_string_pretty(v)
        .map_err(|e| crate::Error::input(format!("serialising JSON: {e}")))?;
    s.push('\n');
    Ok(s)
}

/// Quote a CSV field when needed.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Human-readable exposure block (shared by `analyze`, `daily`, `compare`).
pub fn exposure_table(e: &Exposure, out: &mut String) {
    let l = &e.limits;
    let _ = writeln!(out, "Daily exposure ({:.2} h)", e.exposure_time_h);
    let _ = writeln!(
        out,
        "  A(8)  {:>8.3} m/s^2     axis {}  [{}; EAV {} / ELV {}]  HSE points {:.0}",
        e.a8,
        e.a8_axis_label(),
        e.a8_status.label(),
        l.eav_a8,
        l.elv_a8,
        e.points
    );
    let _ = writeln!(
        out,
        "  VDV   {:>8.3} m/s^1.75  axis {}  [{}; EAV {} / ELV {}]",
        e.vdv,
        e.vdv_axis_label(),
        e.vdv_status.label(),
        l.eav_vdv,
        l.elv_vdv
    );
    let _ = writeln!(
        out,
        "  time to EAV: A(8) {}, VDV {};  time to ELV: A(8) {}, VDV {}",
        fmt_hours(e.time_to_eav_h.a8),
        fmt_hours(e.time_to_eav_h.vdv),
        fmt_hours(e.time_to_elv_h.a8),
        fmt_hours(e.time_to_elv_h.vdv)
    );
    let _ = writeln!(
        out,
        "  ISO 2631-1 Annex B caution zone: eq. (B.1) {}, eq. (B.2) {}",
        e.hgcz_b1, e.hgcz_b2
    );
    let _ = writeln!(out, "  combination: {}", e.combination_rule);
}

/// `wbv analyze --format table`.
pub fn analysis_table(a: &Analysis) -> String {
    let mut s = String::new();
    let i = &a.input;
    let _ = writeln!(
        s,
        "{}: {} samples at {} Hz ({:.1} s); weighting by {:?}, running r.m.s. {:?} tau = {} s",
        i.path, i.samples, i.sample_rate_hz, i.duration_s, a.method, a.running_rms, a.tau_s
    );
    for n in &i.notes {
        let _ = writeln!(s, "  note: {n}");
    }
    let _ = writeln!(
        s,
        "\n{:<4} {:<4} {:>4} {:>9} {:>9} {:>9} {:>7} {:>9} {:>9} {:>9} {:>8} {:>8}",
        "axis", "W", "k", "a_w", "VDV", "MTVV", "CF", "peak", "rms", "eVDV", "MTVV/aw", "VDVrat"
    );
    for (axis, r) in &a.axes {
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "{:<4} {:<4} {:>4} {:>9.4} {:>9.4} {:>9.4} {:>7.2} {:>9.4} {:>9.4} {:>9.4} {:>8.2} {:>8.2}",
            axis,
            r.weighting,
            r.k,
            m.aw,
            m.vdv,
            m.mtvv,
            m.crest_factor,
            m.peak,
            m.unweighted_rms,
            m.evdv,
            m.mtvv_ratio,
            m.vdv_ratio
        );
    }
    let _ = writeln!(
        s,
        "units: a_w, MTVV, peak, rms in m/s^2; VDV, eVDV in m/s^1.75; CF = weighted peak / a_w"
    );
    let _ = writeln!(
        s,
        "vector sum a_v: health (k 1.4,1.4,1) {:.4} m/s^2, comfort (k 1,1,1) {:.4} m/s^2; dominant axis {}\n",
        a.vector_sum.health,
        a.vector_sum.comfort,
        axis_or_dash(a.dominant_axis)
    );
    exposure_table(&a.exposure, &mut s);
    shocks::analysis_extras_table(a, &mut s);
    for (axis, adv) in a.advisories() {
        let _ = writeln!(s, "  advisory: {axis}: {adv}");
    }
    for (axis, r) in &a.axes {
        if r.weighting_max_deviation_db > 0.5 {
            let _ = writeln!(
                s,
                "  warning: {axis}: the digital {} deviates up to {:.2} dB from ISO 2631-1 Annex A at this rate; use --method fft",
                r.weighting, r.weighting_max_deviation_db
            );
        }
        if let Some(sp) = &r.spectrum {
            let _ = writeln!(
                s,
                "\n1/3-octave spectrum, {axis} ({} segments, df = {:.4} Hz); band-method a_w = {:.4}",
                sp.segments, sp.resolution_hz, sp.aw_band_method
            );
            let _ = writeln!(s, "{:>8} {:>11} {:>11}", "f [Hz]", "rms", "weighted");
            for b in &sp.bands {
                let _ = writeln!(
                    s,
                    "{:>8} {:>11.5} {:>11.5}",
                    b.nominal_hz, b.rms, b.weighted_rms
                );
            }
        }
    }
    s
}

/// `wbv analyze --format csv`: one row per axis, then one `daily` row.
pub fn analysis_csv(a: &Analysis) -> String {
    let mut s = format!(
        "input,axis,weighting,k,aw,vdv,mtvv,crest_factor,peak,unweighted_rms,evdv,mtvv_ratio,vdv_ratio,a8,vdv_exposure,status{}\n",
        shocks::csv_header(a)
    );
    let path = csv_field(&a.input.path);
    for (axis, r) in &a.axes {
        let m = &r.metrics;
        let idx = axis.index();
        let _ = writeln!(
            s,
            "{path},{axis},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.weighting,
            r.k,
            m.aw,
            m.vdv,
            m.mtvv,
            m.crest_factor,
            m.peak,
            m.unweighted_rms,
            m.evdv,
            m.mtvv_ratio,
            m.vdv_ratio,
            a.exposure.a8_per_axis[idx].unwrap_or(f64::NAN),
            a.exposure.vdv_per_axis[idx].unwrap_or(f64::NAN),
            shocks::csv_cells(a, Some(*axis)),
        );
    }
    let e = &a.exposure;
    let _ = writeln!(
        s,
        "{path},daily:{}/{},,,,,,,,,,,,{},{},{}{}",
        axis_or_dash(e.a8_axis),
        axis_or_dash(e.vdv_axis),
        e.a8,
        e.vdv,
        e.status.key(),
        shocks::csv_cells(a, None)
    );
    s
}

pub mod html;
pub mod shocks;

use crate::compare::Comparison;

fn pct(v: Option<f64>) -> String {
    v.map(|v| format!("{v:+.0}%")).unwrap_or_else(|| "-".into())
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
    let fz = f.axes.get("z").map(|r| r.metrics.aw).unwrap_or(f64::NAN);
    let _ = writeln!(
        s,
        "floor a_w x/y/z: {} / {} / {:.3} m/s^2; floor A(8) {:.3} ({}), VDV {:.2} ({}) [{}]\n",
        f.axes
            .get("x")
            .map(|r| format!("{:.3}", r.metrics.aw))
            .unwrap_or("-".into()),
        f.axes
            .get("y")
            .map(|r| format!("{:.3}", r.metrics.aw))
            .unwrap_or("-".into()),
        fz,
        f.exposure.a8,
        axis_or_dash(f.exposure.a8_axis),
        f.exposure.vdv,
        axis_or_dash(f.exposure.vdv_axis),
        f.exposure.status.label()
    );
    let _ = writeln!(
        s,
        "{:<12} {:>6} {:>6} {:>7} {:>7} {:>7} {:>5} {:>8} {:>8} {:>10} {:>9} {:>7} {:>7} {:>7} {:>7} {:>6} {:>5}",
        "seat",
        "kg",
        "SEAT",
        "a_wz",
        "VDVz",
        "MTVVz",
        "CF",
        "A(8)",
        "VDV",
        "status",
        "to EAV",
        "impacts",
        "dA(8)",
        "dVDV",
        "D_zd",
        "S_d",
        "R"
    );
    for r in &c.results {
        let z = &r.axes["z"].metrics;
        let _ = writeln!(
            s,
            "{:<12} {:>6.1} {:>6.2} {:>7.3} {:>7.2} {:>7.3} {:>5.1} {:>6.3} {} {:>6.2} {} {:>10} {:>9} {:>7} {:>7} {:>7} {:>7.2} {:>6.3} {:>4.2}{}",
            r.seat,
            r.mass_kg,
            r.seat_factor,
            z.aw,
            z.vdv,
            z.mtvv,
            z.crest_factor,
            r.a8,
            axis_or_dash(r.a8_axis),
            r.vdv,
            axis_or_dash(r.vdv_axis),
            r.status.label(),
            fmt_hours(r.time_to_eav_h.a8),
            r.endstop_impacts,
            pct(r.change_vs_stock.map(|c| c.a8_pct)),
            pct(r.change_vs_stock.map(|c| c.vdv_pct)),
            r.iso2631_5.dzd,
            r.iso2631_5.sd_mpa,
            r.iso2631_5.r_factor,
            if r.iso2631_5.dose.applicable { "" } else { "*" },
        );
    }
    s.push('\n');
    shocks::compare_verdict(c, &mut s);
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
        "units: a_w, MTVV, A(8) m/s^2; VDV m/s^1.75; SEAT = seat a_wz / floor a_wz; dA(8), dVDV vs {} at the same mass",
        crate::compare::STOCK_SEAT
    );
    s
}

/// `wbv compare --format csv`: one row per seat x mass.
pub fn compare_csv(c: &Comparison) -> String {
    let mut s = String::from(
        "seat,mass_kg,preload,seat_factor,vdv_ratio,aw_z,vdv_z,mtvv_z,crest_factor_z,a8,a8_axis,vdv,vdv_axis,status,time_to_eav_a8_h,time_to_elv_a8_h,time_to_eav_vdv_h,time_to_elv_vdv_h,endstop_impacts,a8_change_pct,vdv_change_pct,dz,peaks,peak_max,applicable,regime,dzd,sd_mpa,r_factor,probability,ruled_out\n",
    );
    let o = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for r in &c.results {
        let z = &r.axes["z"].metrics;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            csv_field(&r.seat),
            r.mass_kg,
            r.preload.key(),
            r.seat_factor,
            r.vdv_ratio,
            z.aw,
            z.vdv,
            z.mtvv,
            z.crest_factor,
            r.a8,
            axis_or_dash(r.a8_axis),
            r.vdv,
            axis_or_dash(r.vdv_axis),
            r.status.key(),
            o(r.time_to_eav_h.a8),
            o(r.time_to_elv_h.a8),
            o(r.time_to_eav_h.vdv),
            o(r.time_to_elv_h.vdv),
            r.endstop_impacts,
            o(r.change_vs_stock.map(|c| c.a8_pct)),
            o(r.change_vs_stock.map(|c| c.vdv_pct)),
            shocks::seat_csv_cells(&r.iso2631_5),
        );
    }
    s
}

/// One row per operator x seat option of a fleet (`wbv fleet --format csv`, `operators.csv`).
pub fn fleet_operators_csv(f: &crate::fleet::FleetResult) -> String {
    let mut s = String::from("operator,mass_kg,machine,seat,a8,a8_axis,vdv,vdv_axis,status,a8_change_pct,endstop_impacts,dzd,sd_mpa,r_factor,probability,iso2631_5_applicable,ruled_out_by_shocks\n");
    for o in &f.operators {
        for d in &o.options {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                csv_field(&o.operator),
                o.mass_kg,
                csv_field(&o.machine),
                csv_field(&d.seat),
                d.a8,
                axis_or_dash(d.a8_axis),
                d.vdv,
                axis_or_dash(d.vdv_axis),
                d.status.key(),
                d.a8_change_pct.map(|v| v.to_string()).unwrap_or_default(),
                d.endstop_impacts,
                d.iso2631_5.dzd,
                d.iso2631_5.sd_mpa,
                d.iso2631_5.r_factor,
                d.iso2631_5.probability,
                d.iso2631_5.applicable,
                d.ruled_out_by_shocks
            );
        }
    }
    s
}
