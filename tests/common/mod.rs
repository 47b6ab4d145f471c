//! Helpers shared by the integration tests that run the real `wbv` binary.
#![allow(dead_code)] // each test binary uses its own subset

use std::path::Path;
use std::process::{Command, Output};

/// Run the `wbv` binary built for these tests.
pub fn wbv(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wbv"))
        .args(args)
        .output()
        .expect("run wbv")
}

/// The run failed with exit code 2, no panic, and stderr naming every needle.
#[track_caller]
pub fn expect_error(out: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "exit code; stderr: {err}");
    for n in needles {
        assert!(err.contains(n), "stderr should contain `{n}`:\n{err}");
    }
    assert!(!err.contains("panicked"), "panic: {err}");
}

/// Find a Chromium binary; None if there is none.
pub fn chromium() -> Option<String> {
    for c in ["chromium", "chromium-browser", "google-chrome"] {
        if let Ok(o) = Command::new("sh")
            .args(["-c", &format!("command -v {c}")])
            .output()
        {
            let p = String::from_utf8_lossy(&o.stdout).trim().to_string();
            if o.status.success() && !p.is_empty() {
                return Some(p);
            }
        }
    }
    None
}

/// The browser, or None with a SKIPPED message (never on CI).
pub fn browser_or_skip(test: &str) -> Option<String> {
    let c = chromium();
    if c.is_none() {
        if std::env::var("CI").is_ok() {
            panic!("CI must provide Chromium (.ci/run installs Debian's chromium package)");
        }
        eprintln!("SKIPPED {test}: no chromium found (apt-get install chromium)");
    }
    c
}

/// Open `html` (with a probe script) in headless Chromium: every
/// `figure.chart` must hold a drawn SVG, with no JS or console errors.
pub fn render_in_chromium(chrome: &str, dir: &Path, html: &str, figures: usize, tmp: &Path) {
    // Inject a check that runs after load: counts drawn charts and JS errors.
    let check = r#"<script>window.addEventListener('load', function () {
  var figs = document.querySelectorAll('figure.chart');
  var drawn = 0;
  figs.forEach(function (f) { var s = f.querySelector('svg'); if (s && s.getBBox().width > 10 && s.querySelectorAll('path,rect,polyline,line').length > 5) drawn++; });
  document.body.setAttribute('data-figures', figs.length);
  document.body.setAttribute('data-drawn', drawn);
  document.body.setAttribute('data-errors', window.wbvErrors.length);
});</script></body>"#;
    let probe = dir.join("probe.html");
    std::fs::write(&probe, html.replace("</body>", check)).unwrap();
    let profile = tmp.join("chrome-profile");
    let out = Command::new(chrome)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=5000",
            &format!("--user-data-dir={}", profile.display()),
            "--dump-dom",
            &format!("file://{}", probe.display()),
        ])
        .output()
        .expect("run chromium");
    std::fs::remove_file(&probe).unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(
        dom.contains(&format!("data-figures=\"{figures}\"")),
        "figures: {}",
        &dom[..dom.len().min(400)]
    );
    assert!(
        dom.contains(&format!("data-drawn=\"{figures}\"")),
        "not every chart was drawn"
    );
    assert!(dom.contains("data-errors=\"0\""), "JS errors in the report");
    let console_errors: Vec<&str> = log
        .lines()
        .filter(|l| l.contains("CONSOLE") && (l.contains("ERROR") || l.contains("Uncaught")))
        .collect();
    assert!(
        console_errors.is_empty(),
        "console errors: {console_errors:?}"
    );
}

/// Whether `tool` is on PATH; when it is not, None with a SKIPPED message,
/// or a panic under CI (`CI` set), where `.ci/run` installs it.
pub fn tool_or_skip(tool: &str, package: &str, test: &str) -> Option<()> {
    let found = Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if found {
        return Some(());
    }
    if std::env::var("CI").is_ok() {
        panic!("CI must provide {tool} (.ci/run installs Debian's {package} package)");
    }
    eprintln!("SKIPPED {test}: no {tool} found (apt-get install {package})");
    None
}

/// Undo the HTML escaping of a report cell.
pub fn html_unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&")
}

/// One report table (the text from its `<table` to its `</table>`): the
/// columns' `data-key`s and the rows' cells, unescaped.
pub fn html_data_table(t: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let t = &t[..t.find("</table>").expect("</table>")];
    let keys = t
        .split("data-key=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].to_string())
        .collect();
    let rows = t
        .split("<tr class=")
        .skip(1)
        .map(|r| {
            r.split("<td")
                .skip(1)
                .map(|c| {
                    let c = &c[c.find('>').unwrap() + 1..];
                    html_unescape(&c[..c.find("</td>").unwrap()])
                })
                .collect()
        })
        .collect();
    (keys, rows)
}

/// Every `<text>` anchor and `<polyline>` point of every inline SVG of
/// `html` that lies outside its `viewBox` (as "figure n: what (x, y) outside
/// W x H"); empty when every label and line is on its figure.
pub fn svg_outside_view(html: &str) -> Vec<String> {
    let num = |s: &str, key: &str| -> Option<f64> {
        let i = s.find(key)? + key.len();
        let e = s[i..].find('"')?;
        s[i..i + e].parse().ok()
    };
    let mut out = Vec::new();
    for (n, svg) in html.split("<svg ").skip(1).enumerate() {
        let svg = &svg[..svg.find("</svg>").expect("</svg>")];
        let vb = &svg[svg.find("viewBox=\"").expect("viewBox") + 9..];
        let vb: Vec<f64> = vb[..vb.find('"').unwrap()]
            .split(' ')
            .map(|v| v.parse().unwrap())
            .collect();
        let (w, h) = (vb[2], vb[3]);
        let inside =
            |x: f64, y: f64| (-0.5..=w + 0.5).contains(&x) && (-0.5..=h + 0.5).contains(&y);
        for t in svg.split("<text ").skip(1) {
            let (x, y) = (num(t, "x=\"").unwrap(), num(t, "y=\"").unwrap());
            if !inside(x, y) {
                let label = &t[t.find('>').unwrap() + 1..t.find("</text>").unwrap()];
                out.push(format!(
                    "figure {n}: text `{label}` at ({x}, {y}) outside {w} x {h}"
                ));
            }
        }
        for l in svg.split("<polyline ").skip(1) {
            let pts = &l[l.find("points=\"").unwrap() + 8..];
            for p in pts[..pts.find('"').unwrap()]
                .split(' ')
                .filter(|p| !p.is_empty())
            {
                let (x, y) = p.split_once(',').unwrap();
                let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
                if !inside(x, y) {
                    out.push(format!(
                        "figure {n}: line point ({x}, {y}) outside {w} x {h}"
                    ));
                }
            }
        }
    }
    out
}
