//! Helpers shared by the `*_bench` examples.
#![allow(dead_code)] // each bench uses its own subset

use std::io::Write;
use std::path::Path;

/// Peak resident set size (VmHWM, kB) of a live process, from /proc.
pub fn vm_hwm_kb(pid: u32) -> Option<u64> {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

/// Fields 14.. of /proc/self/stat (after the command name), as numbers.
fn self_stat() -> Vec<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let rest = s.rsplit(')').next().unwrap_or("");
    rest.split_whitespace()
        .map(|x| x.parse().unwrap_or(0.0))
        .collect()
}

/// CPU time (user + system) of all waited-for children so far, s: fields
/// cutime and cstime of /proc/self/stat, in clock ticks (USER_HZ = 100 on
/// Linux).
pub fn children_cpu_s() -> f64 {
    let f = self_stat();
    (f.get(13).copied().unwrap_or(0.0) + f.get(14).copied().unwrap_or(0.0)) / 100.0
}

/// CPU time (user + system) of this process so far, s (utime, stime).
pub fn self_cpu_s() -> f64 {
    let f = self_stat();
    (f.get(11).copied().unwrap_or(0.0) + f.get(12).copied().unwrap_or(0.0)) / 100.0
}

/// Deterministic noise (xorshift64*, sum of 4 uniforms: Gaussian-ish).
pub fn noise(state: &mut u64) -> f64 {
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

/// Write a `time,x,y,z` log of `seconds` at `fs` Hz (low-pass noise,
/// gravity on z, the layout of the analyze benchmarks); returns the rows.
pub fn write_log(path: &Path, seconds: f64, fs: f64) -> std::io::Result<u64> {
    let n = (seconds * fs) as u64;
    let f = std::fs::File::create(path)?;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, f);
    writeln!(w, "# wbv benchmark log, {seconds} s at {fs} Hz")?;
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

/// Read a whole log with one row parser, in this process: (wall s, CPU s,
/// rows, sum of z as a checksum).
pub fn parse_all(path: &Path, parser: wbv::signal::RowParser) -> (f64, f64, u64, f64) {
    use wbv::signal::{Block, CsvOptions, CsvSource, Source};
    let c0 = self_cpu_s();
    let t = std::time::Instant::now();
    let file = std::fs::File::open(path).expect("open log");
    let mut src = CsvSource::from_reader_with(path, Box::new(file), &CsvOptions::default(), parser)
        .expect("header");
    let mut b = Block::default();
    let (mut n, mut sum) = (0u64, 0.0);
    while src.next_block(&mut b).expect("parse") {
        n += b.len() as u64;
        sum += b.channels[2].iter().sum::<f64>();
    }
    (t.elapsed().as_secs_f64(), self_cpu_s() - c0, n, sum)
}
