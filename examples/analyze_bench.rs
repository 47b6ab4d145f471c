//! Benchmark of the `wbv analyze` path (issue #2, item 8). Not a test.
//!
//! ```text
//! cargo build --release && cargo run --release --example analyze_bench -- [HOURS] [RATE_HZ]
//! ```
//! 1. writes an HOURS-long (default 8) tri-axial log at RATE_HZ (default 1000)
//!    to a temp directory (about 1 GB for 8 h at 1 kHz);
//! 2. runs the real `wbv analyze` binary on it and reports wall time, rows/s
//!    and peak RSS (VmHWM, polled from /proc);
//! 3. times, in this process, CSV parsing alone (comma-separated, then the
//!    same rows blank-separated, with the ratio) and the weighting+metrics
//!    kernel alone (in-memory), each against a baseline measured here: reading
//!    the file's bytes, and a plain sum-of-squares loop over the same samples.

#[path = "bench_util/mod.rs"]
mod bench_util;
use bench_util::vm_hwm_kb;
use std::io::Write;
use std::path::Path;
use std::time::Instant;
use wbv::analysis::{analyze_source, AnalysisOptions};
use wbv::signal::{Block, CsvOptions, CsvSource, Record, Source};

fn noise(state: &mut u64) -> f64 {
    // xorshift64*: deterministic, fast; sum of 4 uniforms ~ Gaussian-ish
    let mut s = 0.0;
    for _ in 0..4 {
        *state ^= *state >> 12;
        *state ^= *state << 25;
        *state ^= *state >> 27;
        let v = state.wrapping_mul(0x2545_F491_4F6C_DD1D);
        s += (v >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
    }
    s
}

fn write_log(path: &Path, hours: f64, fs: f64) -> std::io::Result<u64> {
    let n = (hours * 3600.0 * fs) as u64;
    let f = std::fs::File::create(path)?;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, f);
    writeln!(w, "# wbv benchmark log, {hours} h at {fs} Hz")?;
    writeln!(w, "time,x,y,z")?;
    let mut st = 0x9E37_79B9_7F4A_7C15u64;
    let (mut lx, mut ly, mut lz) = (0.0, 0.0, 0.0);
    for i in 0..n {
        // first-order low-pass noise (~5 Hz) + gravity on z
        lx += 0.03 * (noise(&mut st) - lx);
        ly += 0.03 * (noise(&mut st) - ly);
        lz += 0.03 * (noise(&mut st) - lz);
        writeln!(
            w,
            "{:.3},{:.5},{:.5},{:.5}",
            i as f64 / fs,
            4.0 * lx,
            4.0 * ly,
            9.81 + 6.0 * lz
        )?;
    }
    w.flush()?;
    Ok(n)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let hours: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(8.0);
    let fs: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000.0);
    let dir = tempfile::tempdir().expect("temp dir");
    let log = dir.path().join("bench.csv");

    let t = Instant::now();
    let rows = write_log(&log, hours, fs).expect("write log");
    let bytes = std::fs::metadata(&log).map(|m| m.len()).unwrap_or(0);
    println!(
        "log: {rows} rows, {:.0} MB, written in {:.1} s",
        bytes as f64 / 1e6,
        t.elapsed().as_secs_f64()
    );

    // Baseline: read the bytes (page cache) in this process.
    let t = Instant::now();
    let mut f = std::fs::File::open(&log).unwrap();
    let mut buf = vec![0u8; 1 << 20];
    let mut total = 0usize;
    loop {
        let n = std::io::Read::read(&mut f, &mut buf).unwrap();
        if n == 0 {
            break;
        }
        total += n;
    }
    let t_read = t.elapsed().as_secs_f64();
    println!(
        "baseline: read {:.0} MB in {t_read:.2} s ({:.0} MB/s)",
        total as f64 / 1e6,
        total as f64 / 1e6 / t_read
    );

    // 1. Whole path: the real binary.
    let exe = std::env::current_exe().unwrap();
    let wbv = exe.parent().unwrap().parent().unwrap().join("wbv");
    let t_whole = if wbv.exists() {
        let wall = whole_path(&wbv, &log);
        println!(
            "whole path `wbv analyze`: {wall:.2} s, {:.2} M rows/s, {:.1}x the raw read time",
            rows as f64 / wall / 1e6,
            wall / t_read
        );
        Some(wall)
    } else {
        println!("(build the binary first: cargo build --release; skipping the whole-path run)");
        None
    };

    // 2. Parsing alone.
    let t = Instant::now();
    let mut src = CsvSource::open(&log, &CsvOptions::default()).expect("open");
    let mut b = Block::default();
    let mut n = 0u64;
    while src.next_block(&mut b).expect("parse") {
        n += b.len() as u64;
    }
    let t_parse = t.elapsed().as_secs_f64();
    println!(
        "CSV parsing alone: {t_parse:.2} s, {:.2} M rows/s",
        n as f64 / t_parse / 1e6
    );

    // 2b. The same rows separated by blanks (numpy savetxt / tram-log style):
    // the issue-9 target is the comma speed within 10 %.
    let ws = dir.path().join("bench_ws.txt");
    {
        let text = std::fs::File::open(&log).unwrap();
        let mut r = std::io::BufReader::with_capacity(1 << 20, text);
        let mut w = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(&ws).unwrap());
        let mut chunk = vec![0u8; 1 << 20];
        loop {
            let k = std::io::Read::read(&mut r, &mut chunk).unwrap();
            if k == 0 {
                break;
            }
            for c in &mut chunk[..k] {
                if *c == b',' {
                    *c = b' ';
                }
            }
            w.write_all(&chunk[..k]).unwrap();
        }
        w.flush().unwrap();
    }
    let t = Instant::now();
    let mut src = CsvSource::open(&ws, &CsvOptions::default()).expect("open ws");
    let mut m_ws = 0u64;
    while src.next_block(&mut b).expect("parse ws") {
        m_ws += b.len() as u64;
    }
    let t_ws = t.elapsed().as_secs_f64();
    assert_eq!(m_ws, n, "same rows");
    println!(
        "blank-separated parsing alone: {t_ws:.2} s, {:.2} M rows/s, {:.2}x the comma time",
        m_ws as f64 / t_ws / 1e6,
        t_ws / t_parse
    );
    if let Some(t_comma) = t_whole {
        let wall = whole_path(&wbv, &ws);
        println!(
            "whole path `wbv analyze` on the blank-separated log: {wall:.2} s, {:.2} M rows/s, {:.2}x the comma time",
            rows as f64 / wall / 1e6,
            wall / t_comma
        );
    }
    let _ = std::fs::remove_file(&ws);

    // 3. Kernel alone: 3 axes x 10 M samples in memory.
    let m = 10_000_000usize;
    let mut st = 1u64;
    let mk = |st: &mut u64| (0..m).map(|_| noise(st)).collect::<Vec<f64>>();
    let (x, y, z) = (mk(&mut st), mk(&mut st), mk(&mut st));
    let t = Instant::now();
    let mut s = 0.0;
    for v in [&x, &y, &z] {
        s += v.iter().map(|a| a * a).sum::<f64>();
    }
    let t_base = t.elapsed().as_secs_f64();
    std::hint::black_box(s);
    let mut rec = Record::new(fs, Some(x), Some(y), Some(z));
    let t = Instant::now();
    let a = analyze_source(&mut rec, &AnalysisOptions::default(), None).expect("analyze");
    let t_kernel = t.elapsed().as_secs_f64();
    std::hint::black_box(a);
    // the same without the data-quality checks (peak, spikes, runs)
    rec.rewind();
    let bare = AnalysisOptions {
        quality: None,
        ..AnalysisOptions::default()
    };
    let t = Instant::now();
    let a = analyze_source(&mut rec, &bare, None).expect("analyze");
    let t_bare = t.elapsed().as_secs_f64();
    std::hint::black_box(a);
    println!(
        "data-quality checks: kernel {:.2}x the time without them ({t_kernel:.2} s vs {t_bare:.2} s)",
        t_kernel / t_bare
    );
    let axis_samples = 3.0 * m as f64;
    println!(
        "weighting+metrics kernel (1 thread): {:.1} M axis-samples/s ({:.1}x the time of a plain sum of squares, which runs {:.0} M/s)",
        axis_samples / t_kernel / 1e6,
        t_kernel / t_base,
        axis_samples / t_base / 1e6
    );
}

/// Run the real `wbv analyze` on `log`; wall time, s (peak RSS printed).
fn whole_path(wbv: &Path, log: &Path) -> f64 {
    let t = Instant::now();
    let mut child = std::process::Command::new(wbv)
        .args(["analyze", log.to_str().unwrap(), "--format", "json"])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("spawn wbv");
    let pid = child.id();
    let mut hwm = 0;
    loop {
        if let Some(v) = vm_hwm_kb(pid) {
            hwm = hwm.max(v);
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    let wall = t.elapsed().as_secs_f64();
    assert!(
        out.status.success(),
        "wbv analyze failed on {}",
        log.display()
    );
    println!(
        "  ({}: peak RSS {:.1} MB, polled VmHWM)",
        log.display(),
        hwm as f64 / 1024.0
    );
    wall
}
