//! Integration tests of the excitation library (terrain, vehicle, lab inputs).
//! Expected values come from closed forms (ISO 8608 PSD and its integral,
//! the lab PSD targets, sine r.m.s.), a second method (RK4 integration of the
//! vehicle equations of motion) or the paper's Table A1. Fixed seeds.

#![allow(clippy::needless_range_loop)] // per-axis loops index three parallel arrays

use rustfft::num_complex::Complex64;
use std::f64::consts::PI;
use wbv::signal::{Block, Source};
use wbv::spectral::{welch_csd, welch_psd};
use wbv::terrain::{
    cab_source, lab_source, sine_source, sweep_source, table_a1_source, CabSource, LabClass,
    TerrainSpec, Vehicle,
};
use wbv::Error;

const SEED: u64 = 20_240_601;

/// Pull a whole source into per-axis vectors.
fn collect(src: &mut dyn Source) -> [Vec<f64>; 3] {
    let mut out: [Vec<f64>; 3] = Default::default();
    let mut b = Block::new(src.axes());
    let mut expect_start = 0u64;
    while src.next_block(&mut b).unwrap() {
        assert_eq!(b.start, expect_start, "block.start must count samples");
        expect_start += b.len() as u64;
        for a in 0..3 {
            if b.present[a] {
                out[a].extend_from_slice(&b.channels[a]);
            }
        }
    }
    out
}

/// Pull the cab source and its road output (left track; right track).
fn collect_with_road(src: &mut CabSource) -> ([Vec<f64>; 3], Vec<f64>) {
    let (out, road, _) = collect_with_tracks(src);
    (out, road)
}

fn collect_with_tracks(src: &mut CabSource) -> ([Vec<f64>; 3], Vec<f64>, Vec<f64>) {
    let mut out: [Vec<f64>; 3] = Default::default();
    let mut road = Vec::new();
    let mut right = Vec::new();
    let mut b = Block::new(src.axes());
    while src.next_block(&mut b).unwrap() {
        for a in 0..3 {
            if b.present[a] {
                out[a].extend_from_slice(&b.channels[a]);
            }
        }
        road.extend_from_slice(src.road());
        right.extend_from_slice(src.road_right());
    }
    (out, road, right)
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

fn db(r: f64) -> f64 {
    10.0 * r.log10()
}

/// Octave-band comparison of an estimated PSD against a target: mean over
/// the bins of each full octave in [lo, hi), returns (band start, dB error).
fn octave_errors(
    f: &[f64],
    est: &[f64],
    target: impl Fn(f64) -> f64,
    lo: f64,
    hi: f64,
) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut a = lo;
    while 2.0 * a <= hi * (1.0 + 1e-9) {
        let (mut se, mut st) = (0.0, 0.0);
        for (fi, ei) in f.iter().zip(est) {
            if *fi >= a && *fi < 2.0 * a {
                se += ei;
                st += target(*fi);
            }
        }
        out.push((a, db(se / st)));
        a *= 2.0;
    }
    out
}

fn assert_send<T: Send>(_: &T) {}

#[test]
fn road_psd_matches_iso8608_per_octave_and_rms_matches_integral() {
    // Class C at 10 km/h, fs = 100 Hz: spatial step dx = 2.78 cm, band
    // 0.011 cycles/m to the spatial Nyquist 18 cycles/m (~10.7 octaves).
    // 4 h of travel (40 km, 1.44 M samples). Welch segment 2^15 (910 m,
    // 10 bins in the first octave), 87 segments at 50 %: the band means have
    // a relative standard error < 5 % (0.2 dB); tolerance 1 dB per the brief.
    let spec = TerrainSpec::from_class("C", 10.0).unwrap();
    let fs = 100.0;
    let mut src = CabSource::new(
        &spec,
        &Vehicle::default_tractor(),
        4.0 * 3600.0,
        fs,
        SEED,
        true,
    )
    .unwrap();
    let dx = src.distance_step_m();
    let (_, road) = collect_with_road(&mut src);
    let (n, g) = welch_psd(&road, 1.0 / dx, 1 << 15, 0.5).unwrap();
    let errs = octave_errors(
        &n,
        &g,
        |nn| spec.roughness.gd(nn),
        spec.n_min,
        spec.n_max_at(fs),
    );
    assert!(errs.len() >= 10, "{errs:?}");
    for (a, e) in &errs {
        assert!(
            e.abs() < 1.0,
            "octave from {a} cycles/m: {e:.2} dB ({errs:?})"
        );
    }
    // r.m.s. against the closed-form integral of Gd over the band. The
    // variance is dominated by the lowest octave (~440 cycles of the longest
    // wave in 40 km): relative std of the variance ~5 %, of the r.m.s. ~2.5 %;
    // tolerance 8 % (3 sigma).
    let expect = spec.elevation_variance(fs).sqrt();
    let got = rms(&road);
    assert!((got / expect - 1.0).abs() < 0.08, "rms {got} vs {expect}");
}

#[test]
fn road_rms_tight_for_short_band_and_custom_waviness() {
    // Custom Gd(n0) = 5e-4 m^3, w = 2.5, band 0.1-5 cycles/m at 12 km/h:
    // the longest wave (10 m) repeats 2000 times in 20 km, so the r.m.s. has
    // a relative std < 1 %; tolerance 3 %. The octave test covers w != 2.
    let mut spec = TerrainSpec::custom(5e-4, 2.5, 12.0).unwrap();
    spec.n_min = 0.1;
    spec.n_max = Some(5.0);
    let fs = 100.0;
    let mut src = CabSource::new(&spec, &Vehicle::default_tractor(), 6000.0, fs, 7, true).unwrap();
    let dx = src.distance_step_m();
    let (_, road) = collect_with_road(&mut src);
    let expect = spec.elevation_variance(fs).sqrt();
    let got = rms(&road);
    assert!((got / expect - 1.0).abs() < 0.03, "rms {got} vs {expect}");
    let (n, g) = welch_psd(&road, 1.0 / dx, 1 << 13, 0.5).unwrap();
    for (a, e) in octave_errors(&n, &g, |nn| spec.roughness.gd(nn), 0.1, 5.0) {
        assert!(e.abs() < 1.0, "octave from {a}: {e:.2} dB");
    }
}

/// RK4 integration of a four-tyre rigid body (bounce, pitch, roll; each
/// axle's stiffness and damping split over its two tyres at +-B/2): a second
/// method for the module's 2x2 + 1 frequency-domain equations. Left track
/// r(s) = sin(2 pi n s), right track `right_sign` times it; wheel inputs are
/// moving averages over the contact length (32-point midpoint quadrature, relative error < 5e-4).
/// Returns the complex seat responses (x, y, z) per unit road amplitude.
fn simulate_sine(v: &Vehicle, f: f64, speed: f64, right_sign: f64) -> [Complex64; 3] {
    let n = f / speed;
    let a = v.cg_behind_front_axle_m;
    let b = v.wheelbase_m - a;
    let hb = v.track_width_m / 2.0;
    let avg = |s: f64, len: f64| -> (f64, f64) {
        // (elevation, slope d/ds) averaged over [s - len/2, s + len/2]
        let k = 32;
        let (mut e, mut d) = (0.0, 0.0);
        for j in 0..k {
            let sj = s - len / 2.0 + (j as f64 + 0.5) * len / k as f64;
            let ph = 2.0 * PI * n * sj;
            e += ph.sin();
            d += 2.0 * PI * n * ph.cos();
        }
        (e / k as f64, d / k as f64)
    };
    // tyres: (x position, y position, k, c, contact length, road offset, sign)
    let tyres = [
        (
            a,
            hb,
            v.front_stiffness_n_m / 2.0,
            v.front_damping_n_s_m / 2.0,
            v.front_contact_length_m,
            0.0,
            1.0,
        ),
        (
            a,
            -hb,
            v.front_stiffness_n_m / 2.0,
            v.front_damping_n_s_m / 2.0,
            v.front_contact_length_m,
            0.0,
            right_sign,
        ),
        (
            -b,
            hb,
            v.rear_stiffness_n_m / 2.0,
            v.rear_damping_n_s_m / 2.0,
            v.rear_contact_length_m,
            v.wheelbase_m,
            1.0,
        ),
        (
            -b,
            -hb,
            v.rear_stiffness_n_m / 2.0,
            v.rear_damping_n_s_m / 2.0,
            v.rear_contact_length_m,
            v.wheelbase_m,
            right_sign,
        ),
    ];
    let deriv = |t: f64, y: [f64; 6]| -> [f64; 6] {
        let [z, th, phi, zd, thd, phid] = y;
        let (mut fz, mut mth, mut mphi) = (0.0, 0.0, 0.0);
        for &(xi, yi, k, c, len, off, sign) in &tyres {
            let (u, du) = avg(speed * t - off, len);
            let (u, ud) = (sign * u, sign * du * speed);
            let defl = z + xi * th + yi * phi;
            let defl_d = zd + xi * thd + yi * phid;
            let force = k * (u - defl) + c * (ud - defl_d);
            fz += force;
            mth += xi * force;
            mphi += yi * force;
        }
        [
            zd,
            thd,
            phid,
            fz / v.mass_kg,
            mth / v.pitch_inertia_kg_m2,
            mphi / v.roll_inertia_kg_m2,
        ]
    };
    let dt = 1.0 / (200.0 * f.max(1.0));
    let t_settle = 16.0; // > 15 time constants of the slowest mode (~1 s)
    let periods = (5.0 * f).ceil() / f; // whole periods for the lock-in
    let mut y = [0.0; 6];
    let mut t = 0.0;
    let mut acc = [Complex64::new(0.0, 0.0); 3];
    let steps_settle = (t_settle / dt).round() as usize;
    let steps_meas = (periods / dt).round() as usize;
    let g = if v.gravity_tilt { 9.80665 } else { 0.0 };
    let h = v.seat_height_above_cg_m;
    for i in 0..steps_settle + steps_meas {
        if i >= steps_settle {
            let d = deriv(t, y);
            let az = d[3] + v.seat_ahead_of_cg_m * d[4];
            let ax = -h * d[4] + g * y[1];
            let ay = -h * d[5] + g * y[2];
            // complex amplitude relative to the road sin(wt) = Re(-i e^{iwt}):
            // project on e^{-iwt} over whole periods.
            let e = Complex64::from_polar(1.0, -2.0 * PI * f * t);
            for (c, val) in acc.iter_mut().zip([ax, ay, az]) {
                *c += val * e;
            }
        }
        let k1 = deriv(t, y);
        let y2: [f64; 6] = std::array::from_fn(|j| y[j] + 0.5 * dt * k1[j]);
        let k2 = deriv(t + 0.5 * dt, y2);
        let y3: [f64; 6] = std::array::from_fn(|j| y[j] + 0.5 * dt * k2[j]);
        let k3 = deriv(t + 0.5 * dt, y3);
        let y4: [f64; 6] = std::array::from_fn(|j| y[j] + dt * k3[j]);
        let k4 = deriv(t + dt, y4);
        for j in 0..6 {
            y[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        t += dt;
    }
    // projection = (N/2) H (-i)  =>  H = 2 acc / (N (-i))
    let scale = 2.0 / steps_meas as f64;
    let road = Complex64::new(0.0, -1.0);
    acc.map(|c| c * scale / road)
}

#[test]
fn vehicle_transfer_function_matches_time_domain_integration() {
    // RK4 with >= 200 steps per period has a relative error < 1e-6; the lock-in
    // over whole periods and the midpoint contact-patch quadrature (32 pts)
    // add < 5e-4. Tolerance 0.5 % of |H| (plus 1e-6 absolute).
    // Same tracks (mean = r, difference 0) test x and z; opposite tracks
    // (mean 0, half difference = r) test y; the other outputs must vanish.
    let v = Vehicle::default_tractor();
    for (f, speed) in [(0.7, 2.0), (2.7, 3.0), (4.0, 4.2), (9.0, 8.0), (15.0, 11.1)] {
        let r = v.response(f, speed);
        let [hx, hy0, hz] = simulate_sine(&v, f, speed, 1.0);
        let [hx0, hy, hz0] = simulate_sine(&v, f, speed, -1.0);
        for (name, sim, an) in [("z", hz, r.z), ("x", hx, r.x), ("y", hy, r.y)] {
            assert!(
                (sim - an).norm() < 5e-3 * an.norm() + 1e-6,
                "{name} at {f} Hz {speed} m/s: sim {sim} vs analytic {an}"
            );
        }
        for (name, sim, scale) in [("y", hy0, r.y), ("x", hx0, r.x), ("z", hz0, r.z)] {
            assert!(
                sim.norm() < 1e-3 * scale.norm() + 1e-6,
                "{name} should vanish: {sim}"
            );
        }
    }
}

#[test]
fn cab_signal_follows_transfer_function_and_analytic_rms() {
    // 1 h at 100 Hz, farm-track preset (class D, 15 km/h). The road and cab
    // come from one noise stream, so H1 = G_road,z / G_road,road has
    // coherence 1: the estimate is biased only by Welch leakage (segment
    // 8192 samples, 82 s; |H| varies over ~1/tau = 1.6 Hz = 130 bins) and the
    // synthesis kernel window (< 0.1 %). Tolerance 3 % and 0.05 rad.
    let spec = TerrainSpec::preset("farm-track").unwrap();
    let v = Vehicle::default_tractor();
    let fs = 100.0;
    let mut src = CabSource::new(&spec, &v, 3600.0, fs, SEED, true).unwrap();
    assert_send(&src);
    let analytic = src.analytic_rms();
    let (xyz, left, right) = collect_with_tracks(&mut src);
    // Bounce/pitch see the mean track, roll the half difference.
    let mean: Vec<f64> = left
        .iter()
        .zip(&right)
        .map(|(l, r)| 0.5 * (l + r))
        .collect();
    let half: Vec<f64> = left
        .iter()
        .zip(&right)
        .map(|(l, r)| 0.5 * (l - r))
        .collect();
    let (f, grr) = welch_psd(&mean, fs, 8192, 0.5).unwrap();
    let (_, gdd) = welch_psd(&half, fs, 8192, 0.5).unwrap();
    let (_, grz) = welch_csd(&mean, &xyz[2], fs, 8192, 0.5).unwrap();
    let (_, grx) = welch_csd(&mean, &xyz[0], fs, 8192, 0.5).unwrap();
    let (_, gdy) = welch_csd(&half, &xyz[1], fs, 8192, 0.5).unwrap();
    let speed = spec.speed_m_s();
    let band: Vec<usize> = (0..f.len())
        .filter(|&k| (0.8..=12.0).contains(&f[k]))
        .collect();
    let max_z = band
        .iter()
        .map(|&k| v.response(f[k], speed).z.norm())
        .fold(0.0, f64::max);
    let max_y = band
        .iter()
        .map(|&k| v.response(f[k], speed).y.norm())
        .fold(0.0, f64::max);
    let max_x = band
        .iter()
        .map(|&k| v.response(f[k], speed).x.norm())
        .fold(0.0, f64::max);
    let mut checked = 0;
    for &k in &band {
        let r = v.response(f[k], speed);
        for (name, g, h, max, gin) in [
            ("z", grz[k], r.z, max_z, grr[k]),
            ("x", grx[k], r.x, max_x, grr[k]),
            ("y", gdy[k], r.y, max_y, gdd[k]),
        ] {
            // Skip bins near the contact-patch/wheelbase notches, where |H| is
            // below 10 % of its band maximum (relative error undefined there).
            if h.norm() < 0.1 * max {
                continue;
            }
            let est = g / gin;
            assert!(
                (est.norm() / h.norm() - 1.0).abs() < 0.03,
                "{name} |H| at {:.3} Hz: est {} vs {}",
                f[k],
                est.norm(),
                h.norm()
            );
            assert!(
                (est / h).arg().abs() < 0.05,
                "{name} phase at {:.3} Hz: {} (|H| {} of max {max})",
                f[k],
                (est / h).arg(),
                h.norm()
            );
            checked += 1;
        }
    }
    assert!(checked > 600, "checked {checked}");
    // Unweighted r.m.s. against the analytic variance (integral of Gt |H|^2).
    // The z response is a 2.7-2.9 Hz resonance with ~0.4 Hz bandwidth plus a
    // broadband tail: ~1500 independent samples in 1 h, relative std of the
    // r.m.s. ~1.5 %; tolerance 5 %.
    for (axis, i) in [("x", 0), ("y", 1), ("z", 2)] {
        let got = rms(&xyz[i]);
        assert!(
            (got / analytic[i] - 1.0).abs() < 0.05,
            "{axis} rms {got} vs analytic {}",
            analytic[i]
        );
    }
}

#[test]
fn same_seed_same_bytes_different_seed_differs_and_block_size_irrelevant() {
    let dir = tempfile::tempdir().unwrap();
    let spec = TerrainSpec::preset("grass-field").unwrap();
    let v = Vehicle::default_tractor();
    let write = |name: &str, seed: u64, block: usize| {
        let p = dir.path().join(name);
        let mut s = cab_source(&spec, &v, 120.0, 200.0, seed)
            .unwrap()
            .with_block_len(block);
        let meta = s.metadata();
        wbv::terrain::write_cab_csv(&mut s, &p, &meta, &mut |_| {}).unwrap();
        std::fs::read(&p).unwrap()
    };
    let a = write("a.csv", 1, 8192);
    let b = write("b.csv", 1, 8192);
    let c = write("c.csv", 1, 777); // other block size, same samples
    let d = write("d.csv", 2, 8192);
    assert_eq!(a, b, "same seed must give identical bytes");
    assert_eq!(a, c, "block size must not change the samples");
    assert_ne!(a, d, "different seeds must differ");
    let text = String::from_utf8(a).unwrap();
    let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
    assert_eq!(header, "time,x,y,z");
    assert_eq!(
        text.lines().filter(|l| !l.starts_with('#')).count(),
        1 + 24_000
    );
    // Different threads: same samples.
    let h = std::thread::spawn({
        let spec = spec.clone();
        let v = v.clone();
        move || collect(&mut cab_source(&spec, &v, 20.0, 200.0, 1).unwrap())
    });
    let other = h.join().unwrap();
    let here = collect(&mut cab_source(&spec, &v, 20.0, 200.0, 1).unwrap());
    assert_eq!(other, here);
}

#[test]
fn lab_classes_match_target_shape_and_band_rms() {
    // 1500 s at 100 Hz per class. Welch segment 2048 (0.049 Hz), ~145
    // segments: octave-band means have < 3 % standard error (0.13 dB);
    // tolerance 1 dB on every octave whose target mean exceeds 1 % of the
    // peak. Band r.m.s. (integral of the Welch PSD x |H_BP|^2) and the total
    // r.m.s. of the samples against the analytic targets: the spectra are
    // 0.5-5 Hz wide, >= 750 independent samples, std of the r.m.s. < 2 %;
    // tolerance 6 %.
    let fs = 100.0;
    for class in LabClass::ALL {
        let spec = class.spec();
        let s2 = spec.scale2();
        let target = |f: f64| s2 * spec.shape(f);
        assert!((target(2.0) / spec.target_psd(2.0) - 1.0).abs() < 1e-12);
        let mut src = lab_source(class, 1500.0, fs, SEED).unwrap();
        assert_send(&src);
        let z = collect(&mut src)[2].clone();
        let (f, p) = welch_psd(&z, fs, 2048, 0.5).unwrap();
        let peak = f.iter().map(|&x| target(x)).fold(0.0, f64::max);
        let mut a = 0.25;
        while a < 32.0 {
            let bins: Vec<usize> = (0..f.len())
                .filter(|&k| f[k] >= a && f[k] < 2.0 * a)
                .collect();
            let st: f64 = bins.iter().map(|&k| target(f[k])).sum();
            let se: f64 = bins.iter().map(|&k| p[k]).sum();
            if st / bins.len() as f64 > 0.01 * peak {
                let e = db(se / st);
                assert!(e.abs() < 1.0, "{class} octave from {a} Hz: {e:.2} dB");
            }
            a *= 2.0;
        }
        let df = f[1] - f[0];
        let band: f64 = f
            .iter()
            .zip(&p)
            .map(|(fi, pi)| pi * spec.band_weight(*fi))
            .sum::<f64>()
            * df;
        assert!(
            (band.sqrt() / spec.band_rms - 1.0).abs() < 0.06,
            "{class} band rms {} vs {}",
            band.sqrt(),
            spec.band_rms
        );
        let total: f64 = f.iter().map(|&x| target(x)).sum::<f64>() * df;
        assert!(
            (rms(&z) / total.sqrt() - 1.0).abs() < 0.06,
            "{class} rms {} vs {}",
            rms(&z),
            total.sqrt()
        );
    }
}

#[test]
fn table_a1_rms_values() {
    // r.m.s. of a^2 ... over whole cycles: A w^2 / sqrt 2 exactly (sampled
    // sin^2 over whole periods averages to 1/2). The paper prints 2
    // decimals: tolerance half a unit (0.005) plus 0.1 % (its 9 Hz / 5 mm
    // entry, 11.30, is 11.306 by the closed form).
    use wbv::terrain::lab::{TABLE_A1_FREQUENCIES_HZ, TABLE_A1_RMS_2_5MM, TABLE_A1_RMS_5MM};
    let fs = 1000.0;
    for (amp, table) in [(2.5e-3, TABLE_A1_RMS_2_5MM), (5e-3, TABLE_A1_RMS_5MM)] {
        for (f, printed) in TABLE_A1_FREQUENCIES_HZ.iter().zip(table) {
            let z = collect(&mut sine_source(*f, amp, 20.0, fs).unwrap())[2].clone();
            let got = rms(&z);
            assert!(
                (got - printed).abs() <= 0.005 + 1e-3 * printed,
                "{f} Hz {amp} m: {got} vs printed {printed}"
            );
        }
        // The stepped profile holds each frequency for whole cycles.
        let mut steps = table_a1_source(amp, 3.0, fs).unwrap();
        let bounds: Vec<(u64, f64)> = steps.steps().unwrap().to_vec();
        let z = collect(&mut steps)[2].clone();
        for (i, (s0, f)) in bounds.iter().enumerate() {
            let end = bounds.get(i + 1).map_or(z.len() as u64, |b| b.0);
            let seg = &z[*s0 as usize..end as usize];
            let expect = amp * (2.0 * PI * f).powi(2) / 2f64.sqrt();
            assert!((rms(seg) / expect - 1.0).abs() < 2e-3, "step {f} Hz");
        }
    }
}

#[test]
fn sweep_is_second_derivative_of_displacement() {
    // Central second difference of the closed-form displacement has error
    // ~ dt^2 w^4 / 12 relative: at 2 kHz and 10 Hz ~ 1e-4; tolerance 1e-3 of
    // the peak acceleration.
    let fs = 2000.0;
    let (f0, f1, amp, dur) = (0.5, 10.0, 2e-3, 20.0);
    for log in [false, true] {
        let z = collect(&mut sweep_source(f0, f1, amp, dur, fs, log).unwrap())[2].clone();
        let t_end = z.len() as f64 / fs;
        let disp = |t: f64| {
            let ph = if log {
                let lr = (f1 / f0).ln();
                2.0 * PI * f0 * t_end / lr * ((lr * t / t_end).exp() - 1.0)
            } else {
                2.0 * PI * (f0 * t + 0.5 * (f1 - f0) / t_end * t * t)
            };
            amp * ph.sin()
        };
        let peak = amp * (2.0 * PI * f1).powi(2);
        let dt = 1.0 / fs;
        for k in (1..z.len() - 1).step_by(97) {
            let t = k as f64 * dt;
            let d2 = (disp(t + dt) - 2.0 * disp(t) + disp(t - dt)) / (dt * dt);
            assert!(
                (z[k] - d2).abs() < 1e-3 * peak,
                "log={log} t={t}: {} vs {d2}",
                z[k]
            );
        }
    }
}

#[test]
fn invalid_parameters_give_typed_errors() {
    let v = Vehicle::default_tractor();
    assert!(matches!(
        TerrainSpec::from_class("C", -5.0),
        Err(Error::Config { ref field, .. }) if field == "speed_kmh"
    ));
    match TerrainSpec::from_class("X", 5.0) {
        Err(Error::Unknown { valid, .. }) => assert_eq!(valid.len(), 8),
        other => panic!("{other:?}"),
    }
    let spec = TerrainSpec::from_class("C", 10.0).unwrap();
    assert!(matches!(
        cab_source(&spec, &v, -1.0, 500.0, 1),
        Err(Error::Argument { .. })
    ));
    assert!(matches!(
        cab_source(&spec, &v, 10.0, 0.0, 1),
        Err(Error::SampleRate { .. })
    ));
    assert!(matches!(
        lab_source(LabClass::EM6, 10.0, 20.0, 1),
        Err(Error::SampleRate { .. })
    ));
    assert!(matches!(
        sine_source(300.0, 1e-3, 1.0, 500.0),
        Err(Error::SampleRate { .. })
    ));
    assert!(matches!(
        sine_source(3.0, -1e-3, 1.0, 500.0),
        Err(Error::Argument { .. })
    ));
    match "em10".parse::<LabClass>() {
        Err(Error::Unknown { valid, .. }) => assert!(valid.contains(&"AG2".to_string())),
        other => panic!("{other:?}"),
    }
    // Unknown key in a vehicle file: parse error naming the file and line.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("veh.toml");
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("terrain/vehicles/medium-tractor.toml"),
    )
    .unwrap();
    std::fs::write(
        &p,
        text.replace("[rear_tyres]", "[rear_tyres]\nstifness = 1.0"),
    )
    .unwrap();
    match Vehicle::from_toml_file(&p) {
        Err(Error::Parse {
            path,
            message,
            line,
            ..
        }) => {
            assert_eq!(path, p);
            assert!(message.contains("stifness"), "{message}");
            assert!(line > 1);
        }
        other => panic!("{other:?}"),
    }
    let e = Vehicle::from_toml_file(dir.path().join("missing.toml")).unwrap_err();
    assert!(matches!(e, Error::Io { .. }));
}

#[test]
fn vehicle_files_load_with_modes_in_range() {
    // Every shipped vehicle file loads and has bounce/pitch in 2-5 Hz.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("terrain/vehicles");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let v = Vehicle::from_toml_file(&p).unwrap();
            let (a, b) = v.natural_frequencies_hz();
            assert!(
                (2.0..=5.0).contains(&a) && (2.0..=5.0).contains(&b),
                "{}: {a} {b}",
                p.display()
            );
            n += 1;
        }
    }
    assert!(n >= 1);
}

/// |Wk(f)| or |Wd(f)| from the ISO 2631-1:1997 Annex A / ISO 8041-1 Table 3
/// analytic form (band limits 0.4-100 Hz), for the preset plausibility guard.
fn weighting_magnitude(f: f64, wk: bool) -> f64 {
    let s = Complex64::new(0.0, 2.0 * PI * f);
    let (w1, w2) = (2.0 * PI * 0.4, 2.0 * PI * 100.0);
    let q = std::f64::consts::FRAC_1_SQRT_2;
    let hh = s * s / (s * s + s * (w1 / q) + w1 * w1);
    let hl = Complex64::new(w2 * w2, 0.0) / (s * s + s * (w2 / q) + w2 * w2);
    let (f34, q4) = if wk { (12.5, 0.63) } else { (2.0, 0.63) };
    let w3 = 2.0 * PI * f34;
    let ht = (s / w3 + 1.0) / (s * s / (w3 * w3) + s / (q4 * w3) + 1.0);
    let hs = if wk {
        let (w5, w6) = (2.0 * PI * 2.37, 2.0 * PI * 3.35);
        (s * s + s * (w5 / 0.91) + w5 * w5) / (s * s + s * (w6 / 0.91) + w6 * w6)
    } else {
        Complex64::new(1.0, 0.0)
    };
    (hh * hl * ht * hs).norm()
}

#[test]
fn preset_levels_are_plausible_and_match_docs() {
    // The weighting is first checked against ISO 2631-1 Table 3 (Wk at 1, 4,
    // 8 Hz: 0.482, 0.967, 1.036; Wd at 1, 2 Hz: 1.011, 0.890; the table is
    // printed to 3 digits: tolerance 0.003). Then every preset's closed-form
    // cab-floor a_wz must lie in the plausible 0.3-2.0 m/s^2 band and equal
    // the value printed in docs/terrain.md to its 2 decimals (+-0.006).
    for (f, wk, t) in [
        (1.0, true, 0.482),
        (4.0, true, 0.967),
        (8.0, true, 1.036),
        (1.0, false, 1.011),
        (2.0, false, 0.890),
    ] {
        assert!(
            (weighting_magnitude(f, wk) - t).abs() < 0.003,
            "W({f}) {wk}"
        );
    }
    let documented = [
        ("asphalt", 0.67),
        ("gravel-road", 1.14),
        ("farm-track", 1.29),
        ("grass-field", 0.76),
        ("stubble-field", 0.93),
        ("ploughed-field", 1.03),
    ];
    let fs = 500.0;
    let veh = Vehicle::default_tractor();
    for (name, doc) in documented {
        let spec = TerrainSpec::preset(name).unwrap();
        let src = CabSource::new(&spec, &veh, 1.0, fs, 1, false).unwrap();
        let v = spec.speed_m_s();
        let (lo, hi) = (spec.n_min * v, spec.n_max_at(fs) * v);
        let n = 100_000;
        let h = (hi - lo) / n as f64;
        let aw2: f64 = (0..n)
            .map(|i| {
                let f = lo + (i as f64 + 0.5) * h;
                src.analytic_psd(f)[2] * weighting_magnitude(f, true).powi(2)
            })
            .sum::<f64>()
            * h;
        let aw = aw2.sqrt();
        assert!((0.3..=2.0).contains(&aw), "{name}: a_wz {aw}");
        assert!(
            (aw - doc).abs() < 0.006,
            "{name}: a_wz {aw:.3} vs documented {doc}"
        );
    }
}
