//! `LaneSim` (operator masses as SIMD lanes, src/sim/lanes.rs) against one
//! `SeatSim` per mass: outputs and run statistics bit for bit, over minutes
//! of farm-track cab-floor input, for every seat preset, tuned and fixed
//! preload, at the nominal level and with the input doubled (so the end
//! stops and the stick-slip events of every stage are exercised).

use wbv::seat::{Preload, SeatModel};
use wbv::signal::{Block, Source};
use wbv::sim::{LaneSim, SeatSim, LANES};
use wbv::terrain::{cab_source, TerrainSpec, Vehicle};

const FS: f64 = 500.0;

/// Farm-track cab-floor z (gravity removed by a first-order 0.05 Hz
/// high-pass, as `wbv compare` does), scaled by `gain`.
fn floor_z(seconds: f64, gain: f64) -> Vec<f64> {
    let spec = TerrainSpec::preset("farm-track").unwrap();
    let mut src = cab_source(&spec, &Vehicle::default_tractor(), seconds, FS, 7).unwrap();
    let mut b = Block::new(src.axes());
    let mut z = Vec::new();
    while src.next_block(&mut b).unwrap() {
        z.extend_from_slice(&b.channels[2]);
    }
    let rc = 1.0 / (2.0 * std::f64::consts::PI * 0.05);
    let a = rc / (rc + 1.0 / FS);
    let (mut x1, mut y1) = (z[0], 0.0);
    z.iter()
        .map(|&v| {
            let y = a * (y1 + v - x1);
            x1 = v;
            y1 = y;
            gain * y
        })
        .collect()
}

/// Run `masses` through lanes (in blocks of `block` samples) and through one
/// SeatSim each; assert equal bits; return the impacts and friction events.
fn check(seat: &str, masses: &[f64], preload: Preload, input: &[f64], block: usize) -> (u64, u64) {
    let m = SeatModel::preset(seat).unwrap();
    let mut lanes = LaneSim::new(&m, masses, preload, FS).unwrap();
    let k = masses.len();
    let mut outs = vec![Vec::with_capacity(input.len()); k];
    let mut buf = Vec::new();
    for c in input.chunks(block) {
        buf.resize(k * c.len(), 0.0);
        lanes.process_block(c, &mut buf).unwrap();
        for (l, o) in outs.iter_mut().enumerate() {
            o.extend_from_slice(&buf[l * c.len()..(l + 1) * c.len()]);
        }
    }
    let (mut impacts, mut events) = (0, 0);
    for (l, &mass) in masses.iter().enumerate() {
        let mut s = SeatSim::new(&m, mass, preload, FS).unwrap();
        let mut out = vec![0.0; input.len()];
        for (i, o) in input.chunks(8192).zip(out.chunks_mut(8192)) {
            s.process_block(i, o).unwrap();
        }
        let at = out
            .iter()
            .zip(&outs[l])
            .position(|(a, b)| a.to_bits() != b.to_bits());
        assert_eq!(at, None, "{seat} {mass} kg {preload:?}: output differs");
        assert_eq!(
            lanes.sim(l).stats(),
            s.stats(),
            "{seat} {mass} kg {preload:?}: stats differ"
        );
        assert_eq!(lanes.sim(l).is_stuck(), s.is_stuck());
        assert_eq!(
            lanes.sim(l).relative_displacements(),
            s.relative_displacements()
        );
        impacts += s.endstop_impacts();
        events += s.stats().friction_events;
    }
    (impacts, events)
}

const MASSES: [f64; 8] = [55.0, 62.0, 70.0, 78.0, 81.9, 90.0, 98.0, 105.0];

#[test]
fn lanes_bit_identical_to_scalar_every_preset() {
    let nominal = floor_z(180.0, 1.0);
    let hard = floor_z(180.0, 2.0);
    for seat in SeatModel::preset_names() {
        let m = SeatModel::preset(seat).unwrap();
        let friction = [&m.cushion, &m.suspension]
            .into_iter()
            .flatten()
            .any(|s| s.friction.is_some());
        for preload in [Preload::Tuned, Preload::Fixed] {
            for (input, level) in [(&nominal, "nominal"), (&hard, "doubled")] {
                let (impacts, events) = check(seat, &MASSES[..LANES], preload, input, 8192);
                eprintln!(
                    "{seat} {preload:?} {level}: {impacts} impacts, {events} friction events"
                );
                assert!(
                    events > 0 || !friction,
                    "{seat}: stick-slip must be exercised"
                );
                if level == "doubled" {
                    assert!(impacts > 0, "{seat} {preload:?}: stops must be exercised");
                }
            }
        }
    }
}

/// A group smaller than [`LANES`] (unused lanes), odd block lengths
/// including single samples, and one lane.
#[test]
fn lanes_partial_groups_and_odd_blocks() {
    let input = floor_z(60.0, 1.5);
    check("qzs", &MASSES[..3], Preload::Tuned, &input, 1000);
    check("stock-foam", &MASSES[5..], Preload::Tuned, &input, 1);
    check("damped-qzs", &MASSES[7..], Preload::Fixed, &input, 777);
}

#[test]
fn lanes_reject_bad_input_as_seat_sim() {
    let m = SeatModel::preset("qzs").unwrap();
    assert!(LaneSim::new(&m, &[], Preload::Tuned, FS).is_err());
    assert!(LaneSim::new(&m, &[80.0; LANES + 1], Preload::Tuned, FS).is_err());
    assert!(LaneSim::new(&m, &[80.0, -1.0], Preload::Tuned, FS).is_err());
    assert!(LaneSim::new(&m, &[80.0], Preload::Tuned, 0.0).is_err());
    let mut lanes = LaneSim::new(&m, &[60.0, 90.0], Preload::Tuned, FS).unwrap();
    let mut out = vec![0.0; 3];
    assert!(lanes.process_block(&[0.0, 0.1], &mut out).is_err());
    let mut out = vec![0.0; 6];
    let e = lanes
        .process_block(&[0.0, 0.1, f64::NAN], &mut out)
        .unwrap_err();
    let mut s = SeatSim::new(&m, 60.0, Preload::Tuned, FS).unwrap();
    let e1 = s
        .process_block(&[0.0, 0.1, f64::NAN], &mut [0.0; 3])
        .unwrap_err();
    assert_eq!(e.to_string(), e1.to_string());
    assert_eq!(lanes.lanes(), 2);
    assert_eq!(lanes.stats().len(), 2);
}
