//! Seat-simulation throughput: simulated seconds per wall-clock second for
//! each preset at the automatic step (the step the convergence study in
//! tests/seat.rs validates), streaming 500 Hz cab-floor acceleration through
//! `SeatSim::process_block` in 8192-sample blocks.
//!
//! Not a timed test: figures are printed, and also as ratios against a
//! baseline measured in the same process (one pass of the same input through
//! a scalar IIR-style loop of similar arithmetic per sample), so they can be
//! compared across machines.
//!
//! Run: `cargo run --release --example seat_bench [-- HOURS]` (default 1 h
//! for `qzs`, 10 min for the other models).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;
use wbv::seat::{Preload, SeatModel};
use wbv::sim::SeatSim;

const FS_HZ: f64 = 500.0;
const SEED: u64 = 0x5EA7_2631;
const BLOCK: usize = 8192;

/// Band-limited random cab-floor acceleration (about 1-10 Hz, 0.8 m/s^2
/// r.m.s.): white noise through two cascaded resonators at 2.5 and 6 Hz.
fn cab_input(n: usize, rms_target: f64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let dt = 1.0 / FS_HZ;
    let mut out = Vec::with_capacity(n);
    let (mut x1, mut v1, mut x2, mut v2) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (w1, w2, z) = (
        2.0 * std::f64::consts::PI * 2.5,
        2.0 * std::f64::consts::PI * 6.0,
        0.3,
    );
    for _ in 0..n {
        let u: f64 = rng.gen_range(-1.0..1.0);
        let a1 = u * 400.0 - 2.0 * z * w1 * v1 - w1 * w1 * x1;
        v1 += a1 * dt;
        x1 += v1 * dt;
        let a2 = x1 * w1 * w1 - 2.0 * z * w2 * v2 - w2 * w2 * x2;
        v2 += a2 * dt;
        x2 += v2 * dt;
        out.push(a2);
    }
    let rms = (out.iter().map(|a| a * a).sum::<f64>() / n as f64).sqrt();
    for a in &mut out {
        *a *= rms_target / rms;
    }
    out
}

fn baseline(input: &[f64]) -> f64 {
    // 4 multiply-adds and one sqrt per sample: a cheap reference loop.
    let t = Instant::now();
    let (mut s, mut p) = (0.0f64, 0.0f64);
    for &a in input {
        p = 0.999 * p + 0.001 * a;
        s += (p * p + 1e-9).sqrt() * 0.5 + a * 1e-6;
    }
    std::hint::black_box(s);
    input.len() as f64 / FS_HZ / t.elapsed().as_secs_f64()
}

fn main() {
    let hours: f64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let n_long = (hours * 3600.0 * FS_HZ) as usize;
    let input = cab_input(n_long, 0.8);
    let base = baseline(&input);
    println!(
        "input: {:.2} h at {FS_HZ} Hz ({} samples), 0.8 m/s^2 rms",
        hours,
        input.len()
    );
    println!("baseline loop: {:.3e} simulated s / wall s", base);
    println!(
        "{:<12} {:>9} {:>9} {:>14} {:>12} {:>10} {:>8} {:>9}",
        "model",
        "sim_s",
        "steps/smp",
        "sim_s/wall_s",
        "vs_baseline",
        "wall_s/1h",
        "impacts",
        "stuck"
    );
    let mut out = vec![0.0; BLOCK];
    for name in SeatModel::preset_names() {
        let model = SeatModel::preset(name).expect("preset");
        let n = if name == "qzs" {
            n_long
        } else {
            n_long.min((600.0 * FS_HZ) as usize)
        };
        let mut sim = SeatSim::new(&model, 81.9, Preload::Tuned, FS_HZ).expect("sim");
        let t = Instant::now();
        for chunk in input[..n].chunks(BLOCK) {
            sim.process_block(chunk, &mut out[..chunk.len()])
                .expect("simulation");
        }
        let wall = t.elapsed().as_secs_f64();
        let sim_s = n as f64 / FS_HZ;
        let rate = sim_s / wall;
        let st = sim.stats();
        println!(
            "{:<12} {:>9.0} {:>9.2} {:>14.0} {:>12.4} {:>10.3} {:>8} {:>9.3}",
            name,
            sim_s,
            sim.stats().steps as f64 / n as f64,
            rate,
            rate / base,
            3600.0 / rate,
            sim.endstop_impacts(),
            st.stuck_fraction()
        );
    }
    // Rough input: 2.5 m/s^2 r.m.s. makes the suspension slip and the cushion
    // hit its stops, exercising the event location.
    let rough = cab_input(n_long, 2.5);
    let model = SeatModel::preset("qzs").expect("preset");
    let mut sim = SeatSim::new(&model, 81.9, Preload::Tuned, FS_HZ).expect("sim");
    let t = Instant::now();
    for chunk in rough.chunks(BLOCK) {
        sim.process_block(chunk, &mut out[..chunk.len()])
            .expect("simulation");
    }
    let wall = t.elapsed().as_secs_f64();
    let rate = rough.len() as f64 / FS_HZ / wall;
    let st = sim.stats();
    println!(
        "{:<12} {:>9.0} {:>9.2} {:>14.0} {:>12.4} {:>10.3} {:>8} {:>9.3}   (2.5 m/s^2 rms, {} friction events)",
        "qzs-rough",
        rough.len() as f64 / FS_HZ,
        sim.stats().steps as f64 / rough.len() as f64,
        rate,
        rate / base,
        3600.0 / rate,
        sim.endstop_impacts(),
        st.stuck_fraction(),
        st.friction_events
    );
}
