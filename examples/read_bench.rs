//! Reading alone (issue #14): `CsvSource` over existing log files with each
//! row parser, in this process, minimum CPU and wall time over N runs.
//! Not a test.
//!
//! ```text
//! cargo run --release --example read_bench -- N FILE...
//! ```
//! For every file: general parser, fused parser, fused parser with the
//! helper thread; rows/s and the ratio to the general parser in the same
//! run. The checksum (sum of z) must agree between the parsers.

#[path = "bench_util/mod.rs"]
mod bench_util;
use bench_util::parse_all;
use std::path::Path;
use wbv::signal::RowParser;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let reps: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(5);
    for f in &args[1..] {
        let path = Path::new(f);
        let parsers = [
            ("general", RowParser::General),
            ("fused", RowParser::Fused),
            ("fused+helper", RowParser::FusedParallel),
        ];
        // WBV_PARSER=fused: that parser alone (for profiling)
        let only = std::env::var("WBV_PARSER").ok();
        let parsers: Vec<_> = parsers
            .into_iter()
            .filter(|(name, _)| only.as_deref().is_none_or(|o| o == *name))
            .collect();
        let mut best = [(f64::INFINITY, f64::INFINITY); 3];
        let mut check = [0.0f64; 3];
        let mut rows = 0;
        for _ in 0..reps {
            for (k, &(_, p)) in parsers.iter().enumerate() {
                let (w, c, n, s) = parse_all(path, p);
                best[k] = (best[k].0.min(w), best[k].1.min(c));
                check[k] = s;
                rows = n;
            }
        }
        assert!(
            check[..parsers.len()]
                .iter()
                .all(|&s| s.to_bits() == check[0].to_bits()),
            "parsers disagree: {check:?}"
        );
        println!("{f}: {rows} rows, min of {reps}");
        for (k, (name, _)) in parsers.iter().enumerate() {
            println!(
                "  {name:<13} wall {:.3} s  CPU {:.3} s  {:.1} M rows/s (CPU)  general/this (CPU) {:.2}x",
                best[k].0,
                best[k].1,
                rows as f64 / best[k].1 / 1e6,
                best[0].1 / best[k].1
            );
        }
        if only.is_some() {
            continue;
        }
    }
}
