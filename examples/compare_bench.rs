//! Benchmark of `wbv compare` (issue #5, item 5). Not a test.
//!
//! ```text
//! cargo run --release --example compare_bench -- [HOURS]
//! ```
//! An HOURS-long (default 8) 500 Hz tractor cab signal (farm-track preset,
//! built-in tractor, streamed, never held in memory) through 3 seats x 7
//! operator masses, once on 1 thread and once on 2, reporting wall time,
//! simulated seconds per wall second, the parallel speed-up and peak RSS.
//! Baseline in the same process: pulling the same source through the floor
//! analysis alone.

use std::time::Instant;
use wbv::analysis::{analyze_source, AnalysisOptions};
use wbv::compare::{compare_source, CompareOptions};
use wbv::seat::SeatModel;
use wbv::terrain::{cab_source, TerrainSpec, Vehicle};

fn vm_hwm_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| {
                l.split_whitespace()
                    .nth(1)
                    .and_then(|v| v.parse::<f64>().ok())
            })
        })
        .unwrap_or(0.0)
        / 1024.0
}

fn main() {
    let hours: f64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(8.0);
    let fs = 500.0;
    let dur = hours * 3600.0;
    let spec = TerrainSpec::preset("farm-track").unwrap();
    let vehicle = Vehicle::default_tractor();
    let seats: Vec<SeatModel> = ["stock-foam", "qzs", "damped-qzs"]
        .iter()
        .map(|s| SeatModel::preset(s).unwrap())
        .collect();
    // default masses, tuned preload, default evaluation
    let opts = CompareOptions::new(seats);
    println!(
        "input: {hours} h at {fs} Hz ({} samples per axis), 3 seats x {} masses",
        (dur * fs) as u64,
        opts.masses.len()
    );

    let t = Instant::now();
    let mut src = cab_source(&spec, &vehicle, dur, fs, 1).unwrap();
    let a = analyze_source(&mut src, &AnalysisOptions::default(), None).unwrap();
    let t_base = t.elapsed().as_secs_f64();
    println!(
        "baseline (generate + analyse the floor only): {t_base:.1} s; floor a_wz {:.3}",
        a.axes["z"].metrics.aw
    );

    let mut times = Vec::new();
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let t = Instant::now();
        let c = pool.install(|| {
            let mut src = cab_source(&spec, &vehicle, dur, fs, 1).unwrap();
            compare_source(&mut src, &opts, None).unwrap()
        });
        let wall = t.elapsed().as_secs_f64();
        times.push(wall);
        let sim_s = dur * c.results.len() as f64;
        println!(
            "{threads} thread(s): {wall:.1} s wall ({:.1}x the baseline), {:.0} simulated seat-seconds per wall second, peak RSS so far {:.0} MB",
            wall / t_base,
            sim_s / wall,
            vm_hwm_mb()
        );
    }
    println!(
        "parallel speed-up 2 vs 1 thread: {:.2}x",
        times[0] / times[1]
    );
}
