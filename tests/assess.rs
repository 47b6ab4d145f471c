//! `wbv assess`: JSON contract, numbers against closed forms and `wbv
//! analyze`, sampling uncertainty of synthetic logs with known segment
//! variability, the report (HTML in headless Chromium, PDF through poppler)
//! and every format agreeing cell by cell, and clear errors for bad files.

mod common;

use common::{browser_or_skip, expect_error, render_in_chromium, tool_or_skip, wbv};
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/assessment.toml");
const LOG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/profiles/logs/tractor-field.csv"
);

fn json_of(args: &[&str]) -> Value {
    let out = wbv(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-12)
}

const HEAD: &str = r#"
[assessment]
site = "Test site"
client = "Test client"
assessor = "T. Tester"
date = 2026-12-15

[worker]
name = "W. Orker"

[instrument]
meter = "M1"
meter_serial = "S1"
transducer = "P1"
transducer_serial = "S2"
iso8041_conformity = true
calibration_date = 2026-01-10
field_check_before = { pass = true }
field_check_after = { pass = true }
"#;

fn write_file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn json_contract_and_closed_forms() {
    let j = json_of(&["assess", EXAMPLE, "--format", "json"]);
    for k in [
        "assessment",
        "operations",
        "daily",
        "uncertainty",
        "decision",
    ] {
        assert!(j.get(k).is_some(), "key {k}");
    }
    let m = &j["assessment"];
    assert_eq!(m["site"], "Home Farm, Field 7 and farm lanes");
    assert_eq!(m["worker"]["id"], "W-17");
    assert_eq!(m["machines"][0]["type"], "agricultural tractor");
    assert_eq!(m["instrument"]["iso8041_conformity"], true);
    let ops = j["operations"].as_array().unwrap();
    assert_eq!(ops.len(), 3);
    for o in ops {
        for k in [
            "name",
            "source",
            "duration_h",
            "duration_source",
            "axes",
            "partial_a8",
            "points",
            "quality",
            "advisories",
        ] {
            assert!(o.get(k).is_some(), "operation key {k}");
        }
        for ax in ["x", "y", "z"] {
            assert!(o["partial_a8"].get(ax).is_some());
        }
    }
    assert_eq!(ops[0]["source"], "log");
    assert_eq!(ops[1]["source"], "declared");
    assert_eq!(ops[2]["duration_source"], "interviewed");
    // declared road transport: partial A(8)_z = a_w sqrt(T/8 h), x with k = 1.4
    let p = &ops[1]["partial_a8"];
    assert!(close(
        p["z"].as_f64().unwrap(),
        0.45 * (1.5f64 / 8.0).sqrt(),
        1e-12
    ));
    assert!(close(
        p["x"].as_f64().unwrap(),
        1.4 * 0.28 * (1.5f64 / 8.0).sqrt(),
        1e-12
    ));
    // eVDV of typed-in values: 1.4 a_w T^1/4 over the daily duration
    let v = ops[1]["axes"]["z"]["vdv"].as_f64().unwrap();
    assert!(close(v, 1.4 * 0.45 * (1.5f64 * 3600.0).powf(0.25), 1e-12));
    // the logged operation equals `wbv analyze` of the log for its duration
    let an = json_of(&[
        "analyze",
        LOG,
        "--units",
        "g",
        "--exposure-time",
        "4h30min",
        "--format",
        "json",
    ]);
    for (j_ax, ax) in ["x", "y", "z"].iter().enumerate() {
        let a = ops[0]["partial_a8"][ax].as_f64().unwrap();
        let b = an["exposure"]["a8_per_axis"][j_ax].as_f64().unwrap();
        assert!(close(a, b, 1e-12), "{ax}: {a} vs {b}");
        let aw = ops[0]["axes"][ax]["aw"].as_f64().unwrap();
        assert!(close(aw, an["axes"][ax]["aw"].as_f64().unwrap(), 1e-12));
    }
    // day: per-axis root sum of squares, then the highest axis
    let d = &j["daily"];
    let mut best = 0.0f64;
    for ax in ["x", "y", "z"] {
        let s: f64 = ops
            .iter()
            .map(|o| o["partial_a8"][ax].as_f64().unwrap().powi(2))
            .sum();
        best = best.max(s.sqrt());
    }
    let a8 = d["a8"].as_f64().unwrap();
    assert!(close(a8, best, 1e-12));
    assert!(close(
        d["points"].as_f64().unwrap(),
        100.0 * (a8 / 0.5).powi(2),
        1e-12
    ));
    assert_eq!(d["hgcz_b1"], "caution_zone");
    // time to EAV of the same mix: 7 h (0.5/A8)^2
    assert!(close(
        d["time_to_eav_h"]["a8"].as_f64().unwrap(),
        7.0 * (0.5 / a8).powi(2),
        1e-12
    ));
    // uncertainty object and a decision consistent with its bounds
    let u = &j["uncertainty"]["a8"];
    for k in ["combined_rel", "expanded", "coverage_factor", "components"] {
        assert!(u.get(k).is_some(), "uncertainty key {k}");
    }
    let comps = u["components"].as_object().unwrap();
    let rss: f64 = comps
        .values()
        .map(|c| c["rel"].as_f64().unwrap().powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(close(u["combined_rel"].as_f64().unwrap(), rss, 1e-12));
    assert!(close(
        u["expanded"].as_f64().unwrap(),
        u["coverage_factor"].as_f64().unwrap() * rss * a8,
        1e-12
    ));
    let lower = u["lower_95"].as_f64().unwrap();
    let outcome = j["decision"]["eav"]["a8"]["outcome"].as_str().unwrap();
    assert_eq!(
        outcome,
        if lower > 0.5 {
            "exceeds"
        } else {
            "cannot_be_shown_below"
        }
    );
    assert!(j["decision"]["eav"]["statement"]
        .as_str()
        .unwrap()
        .contains("EAV"));
    // the 2-minute log is flagged as not representative (criterion 30 min: advisories fire)
    assert_eq!(ops[0]["quality"]["representative"]["met"], false);
    assert_eq!(ops[0]["quality"]["representative"]["required_s"], 1800.0);
}

/// A z-only CSV: a 4 Hz sine whose amplitude alternates between `a` and `b`
/// every `seg` seconds (switching at zero crossings), `n` segments, 200 Hz.
fn alternating_log(path: &Path, a: f64, b: f64, seg: f64, n: usize) {
    let fs = 200.0;
    let mut s = String::from("time,acc_z\n");
    let total = (seg * fs) as usize * n;
    for i in 0..total {
        let t = i as f64 / fs;
        let amp = if ((t / seg) as usize).is_multiple_of(2) {
            a
        } else {
            b
        };
        let _ = writeln!(
            s,
            "{t:.3},{:.6}",
            amp * (2.0 * std::f64::consts::PI * 4.0 * t).sin()
        );
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn sampling_uncertainty_from_known_segment_variability() {
    let dir = tempfile::tempdir().unwrap();
    // segment mean squares alternate 1 : 4, doses 1 : 16 (r1 < 0, clamped to 0)
    let sem = |v: [f64; 2], n: usize| {
        let m = (v[0] + v[1]) / 2.0;
        let ss = n as f64 * ((v[0] - m).powi(2));
        (ss / (n as f64 - 1.0)).sqrt() / (n as f64).sqrt() / m
    };
    let mut prev = 0.0;
    for n in [20usize, 10] {
        let log = dir.path().join(format!("alt{n}.csv"));
        alternating_log(&log, 1.0, 2.0, 10.0, n);
        let toml = format!(
            "{HEAD}\n[[operation]]\nname = \"alt\"\nlog = \"alt{n}.csv\"\nduration = \"4h\"\nduration_source = \"observed\"\n"
        );
        let f = write_file(dir.path(), &format!("alt{n}.toml"), &toml);
        let j = json_of(&["assess", f.to_str().unwrap(), "--format", "json"]);
        let ax = &j["operations"][0]["axes"]["z"];
        let s = &ax["sampling"];
        assert_eq!(s["segments"], n as u64);
        let want = sem([1.0, 4.0], n);
        let got = s["rel_sem"].as_f64().unwrap();
        assert!(close(got, want, 0.03), "n = {n}: SEM {got} vs {want}");
        assert_eq!(s["dof"].as_f64().unwrap(), n as f64 - 1.0);
        let wantv = sem([1.0, 16.0], n);
        let gotv = ax["sampling_vdv"]["rel_sem"].as_f64().unwrap();
        assert!(
            close(gotv, wantv, 0.05),
            "n = {n}: VDV SEM {gotv} vs {wantv}"
        );
        // A(8) budget: sampling = SEM(a_w^2)/2; the rest closed form (4 %, 5 %, 5 % / 2)
        let u = &j["uncertainty"]["a8"];
        let us = u["components"]["sampling"]["rel"].as_f64().unwrap();
        assert!(close(us, got / 2.0, 1e-9));
        let expect =
            ((got / 2.0).powi(2) + 0.04f64.powi(2) + 0.05f64.powi(2) + 0.025f64.powi(2)).sqrt();
        assert!(close(u["combined_rel"].as_f64().unwrap(), expect, 1e-9));
        let uv = &j["uncertainty"]["vdv"]["components"]["sampling"]["rel"];
        assert!(close(uv.as_f64().unwrap(), gotv / 4.0, 1e-9));
        // shorter log -> larger sampling component
        assert!(us > prev);
        prev = us;
    }
    // a steady sine has (almost) no sampling uncertainty: negative control
    let log = dir.path().join("steady.csv");
    alternating_log(&log, 1.0, 1.0, 10.0, 20);
    let toml = format!("{HEAD}\n[[operation]]\nname = \"s\"\nlog = \"steady.csv\"\nduration = \"4h\"\nduration_source = \"observed\"\n");
    let f = write_file(dir.path(), "steady.toml", &toml);
    let j = json_of(&["assess", f.to_str().unwrap(), "--format", "json"]);
    assert!(
        j["uncertainty"]["a8"]["components"]["sampling"]["rel"]
            .as_f64()
            .unwrap()
            < 0.005
    );
}

#[test]
fn bad_assessment_files_get_file_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let good = format!("{HEAD}\n[[operation]]\nname = \"a\"\nduration = \"2h\"\nduration_source = \"observed\"\n[operation.declared]\nz = 0.5\nsource = \"handbook\"\n");
    let f = write_file(dir.path(), "ok.toml", &good);
    assert!(wbv(&["assess", f.to_str().unwrap()]).status.success());
    // a misspelt key: TOML line and column, the key named
    let bad = good.replace("meter = \"M1\"", "metre = \"M1\"");
    let f = write_file(dir.path(), "bad1.toml", &bad);
    expect_error(
        &wbv(&["assess", f.to_str().unwrap()]),
        &["bad1.toml:12:1", "metre"],
    );
    // several semantic problems reported together, each with its line
    let bad = good
        .replace("duration = \"2h\"", "duration = \"2 weeks\"")
        .replace(
            "duration_source = \"observed\"\n[operation.declared]",
            "duration_source = \"observed\"\nmachine = \"loader\"\n[operation.declared]",
        )
        .replace("z = 0.5", "z = 99.0");
    let f = write_file(dir.path(), "bad2.toml", &bad);
    expect_error(
        &wbv(&["assess", f.to_str().unwrap()]),
        &[
            "3 problems",
            "bad2.toml:23:12",
            "weeks",
            "machine `loader`",
            "z = 99",
        ],
    );
    // a missing log, with the path resolved relative to the file
    let bad = good.replace(
        "[operation.declared]\nz = 0.5\nsource = \"handbook\"\n",
        "log = \"nope.csv\"\n",
    );
    let f = write_file(dir.path(), "bad3.toml", &bad);
    expect_error(
        &wbv(&["assess", f.to_str().unwrap()]),
        &["bad3.toml:25:7", "nope.csv not found"],
    );
    // a wrong type and a bad enum value
    let bad = good.replace(
        "duration_source = \"observed\"",
        "duration_source = \"guessed\"",
    );
    let f = write_file(dir.path(), "bad4.toml", &bad);
    expect_error(
        &wbv(&["assess", f.to_str().unwrap()]),
        &["bad4.toml:24:", "guessed", "observed"],
    );
    expect_error(
        &wbv(&["assess", "/nonexistent/day.toml"]),
        &["/nonexistent/day.toml"],
    );
}

/// Cells of `<table id="t-ID">` as text rows (header first).
fn html_table(html: &str, id: &str) -> Vec<Vec<String>> {
    let start = html
        .find(&format!("<table id=\"t-{id}\">"))
        .unwrap_or_else(|| panic!("table {id}"));
    let body = &html[start..start + html[start..].find("</table>").unwrap()];
    body.split("<tr>")
        .skip(1)
        .map(|row| {
            let mut cells = Vec::new();
            let mut rest = row;
            while let Some(i) = rest.find("<t") {
                let after = &rest[i..];
                let open_end = after.find('>').unwrap() + 1;
                let close = after.find("</t").unwrap();
                let c = &after[open_end..close];
                cells.push(
                    c.replace("&amp;", "&")
                        .replace("&lt;", "<")
                        .replace("&gt;", ">")
                        .replace("&quot;", "\""),
                );
                rest = &after[close + 3..];
            }
            cells
        })
        .collect()
}

fn csv_rows(text: &str) -> Vec<Vec<String>> {
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(text.as_bytes());
    rd.records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect()
}

#[test]
fn report_formats_agree_and_render() {
    let dir = tempfile::tempdir().unwrap();
    let rep = dir.path().join("rep");
    let j = json_of(&[
        "assess",
        EXAMPLE,
        "--report",
        rep.to_str().unwrap(),
        "--format",
        "json",
    ]);
    for f in [
        "report.html",
        "report.pdf",
        "assessment.json",
        "operations.csv",
        "axes.csv",
        "daily.csv",
        "summary.csv",
        "uncertainty.csv",
        "decision.csv",
    ] {
        assert!(rep.join(f).is_file(), "{f}");
    }
    let saved: Value =
        serde_json::from_str(&std::fs::read_to_string(rep.join("assessment.json")).unwrap())
            .unwrap();
    assert_eq!(saved, j, "assessment.json equals --format json");
    let html = std::fs::read_to_string(rep.join("report.html")).unwrap();
    for pat in ["src=\"http", "href=\"http", "url(http", "<link", "@import"] {
        assert!(!html.contains(pat), "no network resources: {pat}");
    }
    assert!(html.contains("@page { size: A4"));
    // HTML cells == CSV cells (numbers rounded to the HTML's decimals)
    let mut numbers = Vec::new();
    for id in [
        "operations",
        "axes",
        "daily",
        "summary",
        "uncertainty",
        "decision",
    ] {
        let h = html_table(&html, id);
        let c = csv_rows(&std::fs::read_to_string(rep.join(format!("{id}.csv"))).unwrap());
        assert_eq!(h.len(), c.len(), "{id}: rows");
        assert_eq!(h[0], c[0], "{id}: header");
        for (hr, cr) in h.iter().zip(&c).skip(1) {
            assert_eq!(hr.len(), cr.len(), "{id}: columns");
            for (hc, cc) in hr.iter().zip(cr) {
                let num = hc.trim_end_matches(" %").trim_end_matches(" h");
                match (num.parse::<f64>(), cc.parse::<f64>()) {
                    (Ok(_), Ok(v)) => {
                        let dp = num.split('.').nth(1).map(str::len).unwrap_or(0);
                        let v = if hc.ends_with(" %") { 100.0 * v } else { v };
                        assert_eq!(format!("{v:.dp$}"), num, "{id}: {hc} vs {cc}");
                        numbers.push(hc.clone());
                    }
                    _ if hc == "-" => assert_eq!(cc, "", "{id}"),
                    _ if cc.parse::<f64>().is_ok() => {} // fmt_hours text such as "24.5 min"
                    _ => assert_eq!(hc, cc, "{id}"),
                }
            }
        }
    }
    // CSV == JSON for the day's values (to the last bit but one: serde_json's
    // default float parser may differ from Rust's by one ulp)
    let daily = csv_rows(&std::fs::read_to_string(rep.join("daily.csv")).unwrap());
    assert!(close(
        daily[1][1].parse::<f64>().unwrap(),
        j["daily"]["a8"].as_f64().unwrap(),
        1e-15
    ));
    assert!(close(
        daily[2][1].parse::<f64>().unwrap(),
        j["daily"]["vdv"].as_f64().unwrap(),
        1e-15
    ));
    let unc = csv_rows(&std::fs::read_to_string(rep.join("uncertainty.csv")).unwrap());
    let row = unc.iter().find(|r| r[0].starts_with("combined")).unwrap();
    assert!(close(
        row[1].parse::<f64>().unwrap(),
        j["uncertainty"]["a8"]["combined_rel"].as_f64().unwrap(),
        1e-15
    ));
    let ops = csv_rows(&std::fs::read_to_string(rep.join("operations.csv")).unwrap());
    assert!(close(
        ops[1][9].parse::<f64>().unwrap(),
        j["operations"][0]["partial_a8"]["z"].as_f64().unwrap(),
        1e-15
    ));

    // the PDF: opens, renders, and its text holds the numbers, status and metadata
    if tool_or_skip(
        "pdftotext",
        "poppler-utils",
        "report_formats_agree_and_render",
    )
    .is_some()
    {
        let pdf = rep.join("report.pdf");
        let png = dir.path().join("page");
        let out = Command::new("pdftoppm")
            .args(["-r", "30", "-f", "1", "-l", "1", "-png"])
            .arg(&pdf)
            .arg(&png)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "pdftoppm: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(std::fs::read_dir(dir.path()).unwrap().any(|e| e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .starts_with("page")));
        let out = Command::new("pdftotext")
            .arg(&pdf)
            .arg("-")
            .output()
            .unwrap();
        assert!(out.status.success());
        let text = String::from_utf8_lossy(&out.stdout);
        let flat: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
        let a8 = format!("{:.3}", j["daily"]["a8"].as_f64().unwrap());
        let vdv = format!("{:.2}", j["daily"]["vdv"].as_f64().unwrap());
        assert!(
            flat.contains(&format!("A(8) = {a8} m/s²")),
            "A(8) {a8} in the PDF"
        );
        assert!(
            flat.contains(&format!("VDV = {vdv} m/s^1.75")),
            "VDV {vdv} in the PDF"
        );
        assert!(
            flat.contains("at or above the EAV, below the ELV"),
            "status in the PDF"
        );
        assert!(flat.contains("exceeds the EAV with 95 % confidence"));
        let m = &j["assessment"];
        let mut fields: Vec<String> = ["site", "client", "assessor", "date", "reference"]
            .iter()
            .map(|k| m[k].as_str().unwrap().to_string())
            .collect();
        fields.push(m["worker"]["name"].as_str().unwrap().into());
        fields.push(m["worker"]["id"].as_str().unwrap().into());
        for mc in m["machines"].as_array().unwrap() {
            for k in ["id", "type", "make_model", "tyres", "seat", "seat_setting"] {
                if let Some(s) = mc[k].as_str() {
                    fields.push(s.into());
                }
            }
        }
        for k in [
            "meter",
            "meter_serial",
            "transducer",
            "transducer_serial",
            "calibration_date",
        ] {
            fields.push(m["instrument"][k].as_str().unwrap().into());
        }
        for f in &fields {
            let f: String = f.split_whitespace().collect::<Vec<_>>().join(" ");
            assert!(flat.contains(&f), "metadata `{f}` in the PDF text");
        }
        // every number of the HTML tables appears in the PDF text
        for n in &numbers {
            assert!(flat.contains(n.as_str()), "number {n} in the PDF");
        }
    }

    // HTML in headless Chromium: every chart drawn, no console errors
    let Some(chrome) = browser_or_skip("report_formats_agree_and_render") else {
        return;
    };
    let figures = html.matches("<figure class=\"chart\"").count();
    assert_eq!(
        figures, 4,
        "partials, daily, running r.m.s. and spectra of the one log"
    );
    render_in_chromium(&chrome, &rep, &html, figures, dir.path());
}

#[test]
fn typed_in_magnitudes_and_quick_reports() {
    // the HSE calculator case: 0.3, 0.2, 0.6 m/s^2 for 4 h -> A(8) = max(1.4*0.3, 1.4*0.2, 0.6) sqrt(4/8)
    let j = json_of(&["daily", "--aw", "0.3,0.2,0.6@4h", "--format", "json"]);
    let a8 = j["exposure"]["a8"].as_f64().unwrap();
    assert!(close(a8, 0.6 * 0.5f64.sqrt(), 1e-12), "{a8}");
    assert!(close(
        j["exposure"]["points"].as_f64().unwrap(),
        100.0 * (a8 / 0.5).powi(2),
        1e-12
    ));
    // with a log: the typed-in operation adds in quadrature to the log's
    let both = json_of(&[
        "daily",
        "--aw",
        "-,-,0.6@4h",
        &format!("{LOG}=2h"),
        "--units",
        "g",
        "--format",
        "json",
    ]);
    let log = json_of(&[
        "daily",
        &format!("{LOG}=2h"),
        "--units",
        "g",
        "--format",
        "json",
    ]);
    let z_log = log["exposure"]["a8_per_axis"][2].as_f64().unwrap();
    let z = both["exposure"]["a8_per_axis"][2].as_f64().unwrap();
    assert!(close(z, (z_log.powi(2) + 0.18).sqrt(), 1e-12));
    for (args, needle) in [
        (vec!["daily", "--aw", "0.3,0.2@4h"], "x, y and z"),
        (vec!["daily", "--aw", "0.3,0.2,abc@4h"], "abc"),
        (vec!["daily", "--aw", "0.3,0.2,0.6"], "X,Y,Z@DURATION"),
        (vec!["daily", "--aw", "-,-,-@1h"], "at least one axis"),
    ] {
        expect_error(&wbv(&args), &[needle]);
    }
    // quick reports of analyze and daily: the same files as wbv assess
    let log_op = format!("{LOG}=2h");
    let dir = tempfile::tempdir().unwrap();
    for (name, args) in [
        (
            "an",
            vec!["analyze", LOG, "--units", "g", "--exposure-time", "3h"],
        ),
        (
            "da",
            vec!["daily", "--aw", "0.3,0.2,0.6@4h", "--units", "g"],
        ),
    ] {
        let rep = dir.path().join(name);
        let mut a = args.clone();
        a.push(if name == "da" {
            log_op.as_str()
        } else {
            "--spectrum"
        });
        let rep_s = rep.to_str().unwrap().to_string();
        a.extend(["--report", rep_s.as_str()]);
        let out = wbv(&a);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        for f in ["report.html", "report.pdf", "assessment.json", "daily.csv"] {
            assert!(rep.join(f).is_file(), "{name}: {f}");
        }
        let j: Value =
            serde_json::from_str(&std::fs::read_to_string(rep.join("assessment.json")).unwrap())
                .unwrap();
        assert_eq!(j["assessment"]["site"], "not stated");
        assert_eq!(j["operations"][0]["duration_source"], "stated");
        if name == "an" {
            let an = json_of(&[
                "analyze",
                LOG,
                "--units",
                "g",
                "--exposure-time",
                "3h",
                "--format",
                "json",
            ]);
            assert!(close(
                j["daily"]["a8"].as_f64().unwrap(),
                an["exposure"]["a8"].as_f64().unwrap(),
                1e-12
            ));
        }
    }
    expect_error(
        &wbv(&[
            "analyze",
            LOG,
            "--units",
            "g",
            "--k",
            "x=1",
            "--report",
            dir.path().join("k").to_str().unwrap(),
        ]),
        &["--report uses the standard health evaluation"],
    );
}
