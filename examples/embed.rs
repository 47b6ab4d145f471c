//! Using wbv as a library: evaluate a signal, run it through a seat, combine a day.
//!
//! `cargo run --release --example embed`

use wbv::analysis::{analyze_source, AnalysisOptions};
use wbv::compare::{compare_source, CompareOptions};
use wbv::exposure::{daily, CombinationRule, Limits};
use wbv::seat::{Preload, SeatModel};
use wbv::signal::Record;
use wbv::terrain::{cab_source, TerrainSpec, Vehicle};

fn main() -> wbv::Result<()> {
    // 1. Any in-memory signal: a 4 Hz, 1 m/s^2 sine on z for 10 minutes at 500 Hz.
    let fs = 500.0;
    let z: Vec<f64> = (0..300_000)
        .map(|i| (2.0 * std::f64::consts::PI * 4.0 * i as f64 / fs).sin())
        .collect();
    let mut rec = Record::z_only(fs, z);
    let a = analyze_source(&mut rec, &AnalysisOptions::default(), None)?;
    println!(
        "sine: a_w = {:.3} m/s^2, A(8) = {:.3} m/s^2 ({:?})",
        a.axes["z"].metrics.aw, a.exposure.a8, a.exposure.status
    );

    // 2. Synthetic cab floor through two seat options for two operators.
    let spec = TerrainSpec::preset("farm-track")?;
    let mut floor = cab_source(&spec, &Vehicle::default_tractor(), 120.0, fs, 1)?;
    let opts = CompareOptions {
        seats: vec![
            SeatModel::preset("stock-foam")?,
            SeatModel::preset("damped-qzs")?,
        ],
        masses: vec![65.0, 95.0],
        preload: Preload::Tuned,
        analysis: AnalysisOptions::default(),
        baseline: None,
        curves: false,
    };
    let c = compare_source(&mut floor, &opts, None)?;
    for r in &c.results {
        println!(
            "{:<11} {:>5} kg: SEAT {:.2}, A(8) {:.3} ({} axis), impacts {}",
            r.seat,
            r.mass_kg,
            r.seat_factor,
            r.a8,
            wbv::report::axis_or_dash(r.a8_axis),
            r.endstop_impacts
        );
    }

    // 3. A day of two operations with the damped QZS cushion at 65 kg.
    let r = c.get("damped-qzs", 65.0).expect("computed");
    let ops = [
        r.analysis.operation("track", 2.0 * 3600.0),
        a.operation("sine rig", 1.0 * 3600.0),
    ];
    let d = daily(&ops, CombinationRule::PerAxis, Limits::default())?;
    println!(
        "day: A(8) {:.3} m/s^2, VDV {:.2} m/s^1.75",
        d.exposure.a8, d.exposure.vdv
    );
    Ok(())
}
