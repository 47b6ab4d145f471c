//! Writes the sample seat-test pair `profiles/logs/seat-pair.csv` (columns
//! `time,floor_z,seat_z`, m/s^2, 200 Hz, 120 s): ISO 8608 class-C terrain
//! through the built-in tractor at 10 km/h, seat top simulated with a
//! "mystery" friction seat (the universal topology with k = 4200 N/m,
//! c = 520 N s/m, F = 45 N, 78 kg operator), a 2-sample recorder delay and
//! 2 % noise on both channels, as a logger pair would record it. The README's
//! seat-test example fits this file and should recover those numbers.
//!
//! Run: `cargo run --release --example seat_pair [-- OUT.csv]`.

use wbv::fleet::SyntheticFloor;
use wbv::seat::{Friction, SeatModel, Spring};
use wbv::seat_test::synth::{pair_from_model, Degrade};
use wbv::seat_test::Channels;

fn main() -> anyhow::Result<()> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "profiles/logs/seat-pair.csv".into());
    let fs = 200.0;
    let mut src = SyntheticFloor::Terrain {
        name: "C",
        speed_kmh: Some(10.0),
        vehicle: None,
    }
    .source(120.0, fs, 3)?;
    let floor = Channels::from_source(&mut *src)?;
    let z = floor.axes[2].clone().unwrap_or_default();
    let mut seat = SeatModel::preset("universal")?;
    if let Some(s) = &mut seat.suspension {
        s.spring = Spring::Linear { k_n_m: 4200.0 };
        s.damping_ratio = None;
        s.damping_ns_m = Some(520.0);
        s.friction = Some(Friction {
            force_n: Some(45.0),
            sticking_range_m: None,
            v0_m_s: 0.001,
            enabled: true,
        });
    }
    let (f, s) = pair_from_model(
        &seat,
        78.0,
        fs,
        &z,
        Degrade {
            lag_samples: 2,
            noise_fraction: 0.02,
            seed: 5,
        },
    )?;
    let (fz, sz) = (
        f.axes[2].clone().unwrap_or_default(),
        s.axes[2].clone().unwrap_or_default(),
    );
    let mut text = String::from("time,floor_z,seat_z\n");
    for i in 0..fz.len() {
        text.push_str(&format!("{:.3},{:.5},{:.5}\n", i as f64 / fs, fz[i], sz[i]));
    }
    wbv::output::atomic_write_bytes(std::path::Path::new(&out), text.as_bytes())?;
    println!("wrote {out} ({} rows)", fz.len());
    Ok(())
}
