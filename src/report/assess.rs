//! Tables of an exposure assessment (`wbv assess`), built once from
//! [`Assessment`] and read by every renderer: the text table, the CSV files,
//! the HTML report and the PDF. A cell holds its display text (fixed decimals
//! per column) and the exact value written to CSV, so every format shows the
//! same numbers.

use super::{csv_field, fmt_hours};
use crate::assess::uncertainty::Outcome;
use crate::assess::Assessment;
use crate::exposure::{HealthZone, Status};
use std::fmt::Write;

/// One cell: display text, and the exact number behind it (CSV, checks).
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    pub text: String,
    pub value: Option<f64>,
}

impl Cell {
    /// Text cell.
    pub fn text(s: impl Into<String>) -> Cell {
        Cell {
            text: s.into(),
            value: None,
        }
    }

    /// Number shown with `dp` decimals ("-" when absent).
    pub fn num(v: Option<f64>, dp: usize) -> Cell {
        match v {
            Some(v) if v.is_finite() => Cell {
                text: format!("{v:.dp$}"),
                value: Some(v),
            },
            _ => Cell::text("-"),
        }
    }

    /// A fraction shown as a percentage with one decimal; the value stays the fraction.
    pub fn pct(v: f64) -> Cell {
        Cell {
            text: format!("{:.1} %", 100.0 * v),
            value: Some(v),
        }
    }

    /// CSV field: the exact value when numeric, else the text.
    pub fn csv(&self) -> String {
        match self.value {
            Some(v) => v.to_string(),
            None if self.text == "-" => String::new(),
            None => csv_field(&self.text),
        }
    }
}

/// A table with an id (file name of its CSV, HTML id), title and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub id: &'static str,
    pub title: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    /// CSV text with a header row.
    pub fn to_csv(&self) -> String {
        let mut s = self
            .header
            .iter()
            .map(|h| csv_field(h))
            .collect::<Vec<_>>()
            .join(",");
        s.push('\n');
        for r in &self.rows {
            s.push_str(&r.iter().map(Cell::csv).collect::<Vec<_>>().join(","));
            s.push('\n');
        }
        s
    }

    /// Aligned plain-text table.
    pub fn to_text(&self) -> String {
        let n = self.header.len();
        let mut w: Vec<usize> = self.header.iter().map(|h| h.chars().count()).collect();
        for r in &self.rows {
            for (i, c) in r.iter().enumerate().take(n) {
                w[i] = w[i].max(c.text.chars().count());
            }
        }
        let mut s = format!("{}\n", self.title);
        let line = |cells: Vec<&str>| {
            let mut l = String::from(" ");
            for (i, c) in cells.iter().enumerate() {
                let pad = w[i] - c.chars().count();
                if i == 0 {
                    let _ = write!(l, " {c}{}", " ".repeat(pad));
                } else {
                    let _ = write!(l, "  {}{c}", " ".repeat(pad));
                }
            }
            l.trim_end().to_string()
        };
        s.push_str(&line(self.header.iter().map(String::as_str).collect()));
        s.push('\n');
        for r in &self.rows {
            s.push_str(&line(r.iter().map(|c| c.text.as_str()).collect()));
            s.push('\n');
        }
        s
    }
}

/// Status in plain words.
pub fn status_text(s: Status) -> &'static str {
    match s {
        Status::BelowEav => "below the EAV",
        Status::EavToElv => "at or above the EAV, below the ELV",
        Status::AboveElv => "at or above the ELV",
    }
}

/// Annex B zone in plain words.
pub fn zone_text(z: HealthZone) -> &'static str {
    match z {
        HealthZone::BelowZone => "below the caution zone",
        HealthZone::CautionZone => "in the caution zone",
        HealthZone::AboveZone => "above the caution zone",
    }
}

/// Outcome in plain words.
pub fn outcome_text(o: Outcome) -> &'static str {
    match o {
        Outcome::Exceeds => "exceeds (95 %)",
        Outcome::CannotBeShownBelow => "cannot be shown below",
        Outcome::Below => "below (95 %)",
    }
}

fn hours(h: Option<f64>) -> Cell {
    Cell {
        text: fmt_hours(h),
        value: h,
    }
}

/// The metadata as (field, value) pairs, in report order.
pub fn metadata_pairs(a: &Assessment) -> Vec<(String, String)> {
    let m = &a.assessment;
    let mut v = vec![
        ("Site".to_string(), m.site.clone()),
        ("Client".into(), m.client.clone()),
        ("Assessor".into(), m.assessor.clone()),
        ("Date".into(), m.date.clone()),
    ];
    if let Some(r) = &m.reference {
        v.push(("Reference".into(), r.clone()));
    }
    v.push(("Worker".into(), m.worker.name.clone().unwrap_or("-".into())));
    v.push((
        "Worker id".into(),
        m.worker.id.clone().unwrap_or("-".into()),
    ));
    if let Some(kg) = m.worker.mass_kg {
        v.push(("Worker mass".into(), format!("{kg} kg")));
    }
    for mc in &m.machines {
        let mut d = format!("{}, {}", mc.kind, mc.make_model);
        if let Some(y) = mc.year {
            let _ = write!(d, " ({y})");
        }
        if let Some(t) = &mc.tyres {
            let _ = write!(d, "; tyres {t}");
        }
        if let Some(s) = &mc.seat {
            let _ = write!(d, "; seat {s}");
        }
        if let Some(s) = &mc.seat_setting {
            let _ = write!(d, " set to {s}");
        }
        v.push((format!("Machine {}", mc.id), d));
    }
    if let Some(i) = &m.instrument {
        v.push((
            "Meter".into(),
            format!("{} (serial {})", i.meter, i.meter_serial),
        ));
        v.push((
            "Transducer".into(),
            format!("{} (serial {})", i.transducer, i.transducer_serial),
        ));
        v.push((
            "ISO 8041-1 conformity".into(),
            if i.iso8041_conformity { "yes" } else { "no" }.into(),
        ));
        v.push(("Calibration date".into(), i.calibration_date.clone()));
        let fc = |c: &crate::assess::file::FieldCheck| {
            format!(
                "{}{}",
                if c.pass { "pass" } else { "FAIL" },
                if c.note.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", c.note)
                }
            )
        };
        v.push(("Field check before".into(), fc(&i.field_check_before)));
        v.push(("Field check after".into(), fc(&i.field_check_after)));
    }
    v
}

/// Every table of the assessment, in report order.
pub fn tables(a: &Assessment) -> Vec<Table> {
    let e = &a.daily;
    let mut ops = Table {
        id: "operations",
        title: "Operations and partial exposures".into(),
        header: [
            "operation",
            "source",
            "machine",
            "hours",
            "duration from",
            "measured min",
            "representative",
            "A8 x",
            "A8 y",
            "A8 z",
            "VDV x",
            "VDV y",
            "VDV z",
            "points",
            "A8 share",
        ]
        .map(String::from)
        .to_vec(),
        rows: Vec::new(),
    };
    for o in &a.operations {
        let r = &o.quality.representative;
        ops.rows.push(vec![
            Cell::text(&o.name),
            Cell::text(&o.source),
            Cell::text(o.machine.clone().unwrap_or("-".into())),
            Cell::num(Some(o.duration_h), 2),
            Cell::text(o.duration_source.label()),
            Cell::num(r.measured_s.map(|s| s / 60.0), 1),
            Cell::text(match r.met {
                Some(true) => "yes",
                Some(false) => "no",
                None => "-",
            }),
            Cell::num(o.partial_a8.x, 3),
            Cell::num(o.partial_a8.y, 3),
            Cell::num(o.partial_a8.z, 3),
            Cell::num(o.partial_vdv.x, 2),
            Cell::num(o.partial_vdv.y, 2),
            Cell::num(o.partial_vdv.z, 2),
            Cell::num(Some(o.points), 0),
            Cell::pct(o.share_a8),
        ]);
    }
    let mut axes = Table {
        id: "axes",
        title: "Magnitudes per operation and axis (ISO 2631-1 clause 6)".into(),
        header: [
            "operation",
            "axis",
            "W",
            "k",
            "a_w",
            "crest",
            "MTVV",
            "VDV",
            "MTVV/a_w",
            "VDV ratio",
            "eVDV used",
        ]
        .map(String::from)
        .to_vec(),
        rows: Vec::new(),
    };
    for o in &a.operations {
        for (ax, r) in &o.axes {
            axes.rows.push(vec![
                Cell::text(&o.name),
                Cell::text(ax),
                Cell::text(r.weighting.clone().unwrap_or("-".into())),
                Cell::num(Some(r.k), 1),
                Cell::num(Some(r.aw), 3),
                Cell::num(r.crest_factor, 1),
                Cell::num(r.mtvv, 3),
                Cell::num(Some(r.vdv), 2),
                Cell::num(r.mtvv_ratio, 2),
                Cell::num(r.vdv_ratio, 2),
                Cell::text(if r.vdv_estimated { "yes" } else { "no" }),
            ]);
        }
    }
    let l = &e.limits;
    let daily = Table {
        id: "daily",
        title: format!("Daily exposure ({:.2} h)", e.exposure_time_h),
        header: [
            "quantity",
            "value",
            "unit",
            "axis",
            "EAV",
            "ELV",
            "status",
            "time to EAV",
            "time to ELV",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![
            vec![
                Cell::text("A(8)"),
                Cell::num(Some(e.a8), 3),
                Cell::text("m/s²"),
                Cell::text(crate::assess::axis_name(e.a8_axis)),
                Cell::num(Some(l.eav_a8), 2),
                Cell::num(Some(l.elv_a8), 2),
                Cell::text(status_text(e.a8_status)),
                hours(e.time_to_eav_h.a8),
                hours(e.time_to_elv_h.a8),
            ],
            vec![
                Cell::text("VDV"),
                Cell::num(Some(e.vdv), 2),
                Cell::text("m/s^1.75"),
                Cell::text(crate::assess::axis_name(e.vdv_axis)),
                Cell::num(Some(l.eav_vdv), 1),
                Cell::num(Some(l.elv_vdv), 1),
                Cell::text(status_text(e.vdv_status)),
                hours(e.time_to_eav_h.vdv),
                hours(e.time_to_elv_h.vdv),
            ],
        ],
    };
    let summary = Table {
        id: "summary",
        title: "Summary".into(),
        header: ["item", "value"].map(String::from).to_vec(),
        rows: vec![
            vec![Cell::text("status"), Cell::text(status_text(e.status))],
            vec![
                Cell::text("HSE exposure points"),
                Cell::num(Some(e.points), 0),
            ],
            vec![
                Cell::text("ISO 2631-1 Annex B, eq. (B.1)"),
                Cell::text(zone_text(e.hgcz_b1)),
            ],
            vec![
                Cell::text("ISO 2631-1 Annex B, eq. (B.2)"),
                Cell::text(zone_text(e.hgcz_b2)),
            ],
        ],
    };
    let ua = &a.uncertainty.a8;
    let uv = &a.uncertainty.vdv;
    let mut unc = Table {
        id: "uncertainty",
        title: "Uncertainty budget (relative standard uncertainties)".into(),
        header: ["component", "A(8)", "VDV"].map(String::from).to_vec(),
        rows: Vec::new(),
    };
    for (name, label) in [
        ("sampling", "sampling of the work (from the logs)"),
        ("instrument", "instrument chain"),
        ("position", "transducer position and coupling"),
        ("declared", "typed-in (declared) values"),
        ("time", "daily durations"),
    ] {
        unc.rows.push(vec![
            Cell::text(label),
            Cell::pct(ua.components[name].rel),
            Cell::pct(uv.components[name].rel),
        ]);
    }
    unc.rows.push(vec![
        Cell::text("combined u_c"),
        Cell::pct(ua.combined_rel),
        Cell::pct(uv.combined_rel),
    ]);
    unc.rows.push(vec![
        Cell::text("effective degrees of freedom"),
        Cell::num(ua.effective_dof, 0),
        Cell::num(uv.effective_dof, 0),
    ]);
    unc.rows.push(vec![
        Cell::text("coverage factor k (95.45 %)"),
        Cell::num(Some(ua.coverage_factor), 2),
        Cell::num(Some(uv.coverage_factor), 2),
    ]);
    unc.rows.push(vec![
        Cell::text("expanded uncertainty U = k u_c"),
        Cell::num(Some(ua.expanded), 3),
        Cell::num(Some(uv.expanded), 2),
    ]);
    unc.rows.push(vec![
        Cell::text("one-sided 95 % lower bound"),
        Cell::num(Some(ua.lower_95), 3),
        Cell::num(Some(uv.lower_95), 2),
    ]);
    unc.rows.push(vec![
        Cell::text("one-sided 95 % upper bound"),
        Cell::num(Some(ua.upper_95), 3),
        Cell::num(Some(uv.upper_95), 2),
    ]);
    let mut dec = Table {
        id: "decision",
        title: "Decision against the action and limit values".into(),
        header: [
            "limit",
            "quantity",
            "limit value",
            "value",
            "lower 95 %",
            "upper 95 %",
            "outcome",
        ]
        .map(String::from)
        .to_vec(),
        rows: Vec::new(),
    };
    for (name, d) in [("EAV", &a.decision.eav), ("ELV", &a.decision.elv)] {
        for (q, v, dp) in [("A(8)", &d.a8, 3), ("VDV", &d.vdv, 2)] {
            dec.rows.push(vec![
                Cell::text(name),
                Cell::text(q),
                Cell::num(Some(v.limit), 2),
                Cell::num(Some(v.value), dp),
                Cell::num(Some(v.lower_95), dp),
                Cell::num(Some(v.upper_95), dp),
                Cell::text(outcome_text(v.outcome)),
            ]);
        }
    }
    vec![ops, axes, daily, summary, unc, dec]
}

/// `wbv assess --format table`.
pub fn assessment_text(a: &Assessment) -> String {
    let mut s = String::new();
    let m = &a.assessment;
    let _ = writeln!(
        s,
        "Whole-body vibration exposure assessment: {} ({}), {}, worker {}",
        m.site,
        m.client,
        m.date,
        m.worker.label()
    );
    let _ = writeln!(s, "assessor {}; file {}\n", m.assessor, m.file);
    for t in tables(a) {
        s.push_str(&t.to_text());
        s.push('\n');
    }
    let _ = writeln!(s, "Decision");
    let _ = writeln!(s, "  EAV: {}", a.decision.eav.statement);
    let _ = writeln!(s, "  ELV: {}", a.decision.elv.statement);
    let notes: Vec<String> = a
        .flags
        .iter()
        .cloned()
        .chain(a.operations.iter().flat_map(|o| {
            o.quality
                .flags
                .iter()
                .chain(&o.advisories)
                .map(move |f| format!("{}: {f}", o.name))
        }))
        .collect();
    if !notes.is_empty() {
        let _ = writeln!(s, "\nData quality and advisories");
        for n in notes {
            let _ = writeln!(s, "  - {n}");
        }
    }
    s
}

/// `wbv assess --format csv`: every table, each after a `# id` line.
pub fn assessment_csv(a: &Assessment) -> String {
    let mut s = String::new();
    for (i, t) in tables(a).iter().enumerate() {
        if i > 0 {
            s.push('\n');
        }
        let _ = writeln!(s, "# {}", t.id);
        s.push_str(&t.to_csv());
    }
    s
}
