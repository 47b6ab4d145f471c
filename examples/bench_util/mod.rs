//! Helpers shared by the `*_bench` examples.
#![allow(dead_code)] // each bench uses its own subset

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
