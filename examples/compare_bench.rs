//! Benchmark of `wbv compare` (issues #5 and #14). Not a test.
//!
//! ```text
//! cargo build --release && cargo run --release --example compare_bench -- [HOURS] [REPEATS]
//! WBV_BASELINE=/path/to/old/wbv cargo run --release --example compare_bench -- 8 3
//! ```
//! An HOURS-long (default 8) 500 Hz tractor cab signal (farm-track preset,
//! built-in tractor, streamed, never held in memory) through 3 seats x 7
//! operator masses with the real `wbv compare` binary on 2 rayon threads.
//! Baselines measured in the same run:
//!
//! * the floor alone: generating the same signal and analysing it (in this
//!   process, 1 thread) — the part of the work no seat model can remove;
//! * `$WBV_BASELINE`, if set: another build of `wbv` (e.g. built from commit
//!   1b91454 in a separate worktree), run interleaved with this build,
//!   REPEATS (default 3) times each; the minimum wall and CPU times are
//!   compared (the machine is shared, so the minimum is the fair figure) and
//!   the two builds' results are checked against each other.
//!
//! Peak RSS is polled from /proc (VmHWM) while each run is alive.

#[path = "bench_util/mod.rs"]
mod bench_util;
use bench_util::{children_cpu_s, vm_hwm_kb};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};
use wbv::analysis::{analyze_source, AnalysisOptions};
use wbv::terrain::{cab_source, TerrainSpec, Vehicle};

struct Run {
    wall_s: f64,
    cpu_s: f64,
    rss_mb: f64,
}

fn run(bin: &Path, hours: f64, out: &Path) -> Run {
    let cpu0 = children_cpu_s();
    let t = Instant::now();
    let mut child = Command::new(bin)
        .args(["compare", "--terrain", "farm-track", "--sample-rate", "500"])
        .args(["--duration", &format!("{}s", hours * 3600.0)])
        .args(["--format", "json", "-o"])
        .arg(out)
        .env("RAYON_NUM_THREADS", "2")
        .spawn()
        .unwrap_or_else(|e| panic!("{}: {e}", bin.display()));
    let mut hwm = 0;
    loop {
        if let Some(kb) = vm_hwm_kb(child.id()) {
            hwm = hwm.max(kb);
        }
        if let Some(st) = child.try_wait().expect("wait") {
            assert!(st.success(), "{} failed: {st}", bin.display());
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    Run {
        wall_s: t.elapsed().as_secs_f64(),
        cpu_s: children_cpu_s() - cpu0,
        rss_mb: hwm as f64 / 1024.0,
    }
}

/// (seat, mass, a_w z, VDV z, impacts) of every result.
fn results(path: &Path) -> Vec<(String, f64, f64, f64, u64)> {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("read json")).expect("json");
    v["results"]
        .as_array()
        .expect("results")
        .iter()
        .map(|r| {
            let z = &r["axes"]["z"];
            (
                r["seat"].as_str().unwrap_or("").to_string(),
                r["mass_kg"].as_f64().unwrap_or(f64::NAN),
                z["aw"].as_f64().unwrap_or(f64::NAN),
                z["vdv"].as_f64().unwrap_or(f64::NAN),
                r["endstop_impacts"].as_u64().unwrap_or(0),
            )
        })
        .collect()
}

fn min_by(runs: &[Run], f: impl Fn(&Run) -> f64) -> f64 {
    runs.iter().map(f).fold(f64::INFINITY, f64::min)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let hours: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(8.0);
    let repeats: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3);
    let fs = 500.0;
    let dur = hours * 3600.0;
    let this = std::env::var_os("WBV_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            let exe = std::env::current_exe().expect("exe");
            exe.parent()
                .and_then(|p| p.parent())
                .expect("target dir")
                .join("wbv")
        });
    let baseline = std::env::var_os("WBV_BASELINE").map(PathBuf::from);
    println!(
        "input: {hours} h farm-track at {fs} Hz ({} samples per axis), 3 seats x 7 masses, 2 threads",
        (dur * fs) as u64
    );

    let t = Instant::now();
    let spec = TerrainSpec::preset("farm-track").expect("preset");
    let mut src = cab_source(&spec, &Vehicle::default_tractor(), dur, fs, 1).expect("source");
    let a = analyze_source(&mut src, &AnalysisOptions::default(), None).expect("analysis");
    let t_floor = t.elapsed().as_secs_f64();
    println!(
        "baseline floor only (generate + analyse, 1 thread, in process): {t_floor:.2} s; floor a_wz {:.4}",
        a.axis(wbv::signal::Axis::Z).expect("z").metrics.aw
    );

    let dir = tempfile::tempdir().expect("temp dir");
    let (out_new, out_base) = (dir.path().join("new.json"), dir.path().join("base.json"));
    let (mut new, mut base) = (Vec::new(), Vec::new());
    for rep in 0..repeats {
        if let Some(b) = &baseline {
            let r = run(b, hours, &out_base);
            println!(
                "  run {rep} baseline: {:.2} s wall, {:.2} s CPU, {:.0} MB",
                r.wall_s, r.cpu_s, r.rss_mb
            );
            base.push(r);
        }
        let r = run(&this, hours, &out_new);
        println!(
            "  run {rep} this build: {:.2} s wall, {:.2} s CPU, {:.0} MB",
            r.wall_s, r.cpu_s, r.rss_mb
        );
        new.push(r);
    }
    let (w, c) = (min_by(&new, |r| r.wall_s), min_by(&new, |r| r.cpu_s));
    println!(
        "this build ({}): min {w:.2} s wall ({:.1}x the floor-only baseline), min {c:.2} s CPU, peak RSS {:.0} MB, {:.0} simulated seat-seconds per wall second",
        this.display(),
        w / t_floor,
        min_by(&new, |r| r.rss_mb),
        dur * 21.0 / w
    );
    if let Some(b) = &baseline {
        let (bw, bc) = (min_by(&base, |r| r.wall_s), min_by(&base, |r| r.cpu_s));
        println!(
            "baseline build ({}): min {bw:.2} s wall, min {bc:.2} s CPU, peak RSS {:.0} MB",
            b.display(),
            min_by(&base, |r| r.rss_mb)
        );
        println!(
            "speed-up vs the baseline build: {:.2}x wall, {:.2}x CPU",
            bw / w,
            bc / c
        );
        let (rn, rb) = (results(&out_new), results(&out_base));
        let mut worst: f64 = 0.0;
        let mut dimp = 0;
        for (n, b) in rn.iter().zip(&rb) {
            assert_eq!((&n.0, n.1), (&b.0, b.1), "result order differs");
            worst = worst
                .max((n.2 / b.2 - 1.0).abs())
                .max((n.3 / b.3 - 1.0).abs());
            dimp = dimp.max(n.4.abs_diff(b.4));
        }
        println!(
            "results vs the baseline build: a_w / VDV within {:.4} %, impacts within {dimp}",
            100.0 * worst
        );
    }
}
