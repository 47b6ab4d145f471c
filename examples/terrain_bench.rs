//! Benchmark: an 8-hour 500 Hz tractor cab signal (farm-track preset, default
//! tractor), pulled block by block through `wbv::signal::Source`.
//!
//! Prints wall times as ratios against a baseline measured in the same
//! process (drawing the same number of N(0,1) samples from the generator's
//! own noise source), and the resident memory (Linux `/proc/self/status`
//! VmRSS / VmHWM) at several points of the run to show it stays constant.
//! Also times streaming 1 hour of the signal to CSV (`write_cab_csv`).
//!
//! Run: `cargo run --release --example terrain_bench [-- HOURS_OF_CSV]`

use std::time::Instant;
use wbv::signal::{Block, Source};
use wbv::terrain::synth::GaussianNoise;
use wbv::terrain::{cab_source, TerrainSpec, Vehicle};

fn status_kb(key: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines()
        .find(|l| l.starts_with(key))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

fn mib(kb: Option<u64>) -> String {
    kb.map_or("n/a".into(), |k| format!("{:.1} MiB", k as f64 / 1024.0))
}

fn main() -> wbv::Result<()> {
    let csv_hours: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1.0);
    let fs = 500.0;
    let hours = 8.0;
    let n = (hours * 3600.0 * fs) as u64;
    println!("terrain_bench: {hours} h at {fs} Hz = {n} samples per axis (x, y, z)");
    println!("RSS at start: {}", mib(status_kb("VmRSS:")));

    // Baseline: the cost of drawing n Gaussian samples (one noise stream).
    let t0 = Instant::now();
    let mut g = GaussianNoise::new(1);
    let mut s = 0.0;
    for _ in 0..n {
        s += g.sample();
    }
    let base = t0.elapsed().as_secs_f64();
    println!(
        "baseline: {n} N(0,1) samples in {base:.3} s (checksum {:.3})",
        s / n as f64
    );

    // Generation: pull the whole 8 h source, accumulating the r.m.s.
    let spec = TerrainSpec::preset("farm-track")?;
    let veh = Vehicle::default_tractor();
    let t1 = Instant::now();
    let mut src = cab_source(&spec, &veh, hours * 3600.0, fs, 1)?;
    let setup = t1.elapsed().as_secs_f64();
    let analytic = src.analytic_rms();
    let t2 = Instant::now();
    let mut block = Block::new(src.axes());
    let mut sq = [0.0f64; 3];
    let mut count = 0u64;
    let mut next_report = 0.0;
    let mut rss = Vec::new();
    while src.next_block(&mut block)? {
        for (a, acc) in sq.iter_mut().enumerate() {
            if let Some(ch) = block.axis(wbv::signal::Axis::ALL[a]) {
                *acc += ch.iter().map(|v| v * v).sum::<f64>();
            }
        }
        count += block.len() as u64;
        let h = count as f64 / fs / 3600.0;
        if h >= next_report {
            rss.push((h, status_kb("VmRSS:")));
            next_report += 2.0;
        }
    }
    let gen = t2.elapsed().as_secs_f64();
    rss.push((count as f64 / fs / 3600.0, status_kb("VmRSS:")));
    println!(
        "generation: setup {setup:.3} s (kernel length {}), pull {gen:.3} s = {:.2} x baseline, {:.1} M samples/s per axis",
        src.kernel_len(),
        gen / base,
        count as f64 / gen / 1e6
    );
    for (h, r) in &rss {
        println!("  RSS after {h:.1} h of signal: {}", mib(*r));
    }
    println!("peak RSS (VmHWM): {}", mib(status_kb("VmHWM:")));
    let rms = sq.map(|v| (v / count as f64).sqrt());
    println!(
        "r.m.s. x {:.4} y {:.4} z {:.4} m/s^2; analytic {:.4} {:.4} {:.4} (ratio z {:.4})",
        rms[0],
        rms[1],
        rms[2],
        analytic[0],
        analytic[1],
        analytic[2],
        rms[2] / analytic[2]
    );

    drop(src);
    // CSV streaming of `csv_hours` hours.
    if csv_hours > 0.0 {
        let dir = std::env::temp_dir().join(format!("wbv-terrain-bench-{}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(|e| wbv::Error::io(&dir, e))?;
        let path = dir.join("cab.csv");
        let mut src = cab_source(&spec, &veh, csv_hours * 3600.0, fs, 1)?;
        let meta = src.metadata();
        let t3 = Instant::now();
        wbv::terrain::write_cab_csv(&mut src, &path, &meta, &mut |_| {})?;
        let w = t3.elapsed().as_secs_f64();
        let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        let rows = csv_hours * 3600.0 * fs;
        println!(
            "csv: {csv_hours} h ({rows} rows, {:.1} MB) in {w:.3} s = {:.2} x baseline-per-sample; {:.2} M rows/s; 8 h would take ~{:.1} s and {:.0} MB",
            bytes as f64 / 1e6,
            w / (base * rows / n as f64),
            rows / w / 1e6,
            w * hours / csv_hours,
            bytes as f64 / 1e6 * hours / csv_hours
        );
        println!("peak RSS after csv (VmHWM): {}", mib(status_kb("VmHWM:")));
        let _ = std::fs::remove_dir_all(&dir);
    }
    Ok(())
}
