//! The 1/3-octave band spectrum (`--spectrum`) against the time domain:
//! ISO 2631-1 6.4.2 band-method a_w vs the weighted r.m.s. of the whole
//! record (issue #9 item 6), and the Wf bands below 0.5 Hz against the
//! time-domain a_wf of MSDV_z (ISO 2631-1 Annex D, issue #13).

use rand::{Rng, SeedableRng};
use std::f64::consts::PI;
use wbv::analysis::{analyze_source, Analysis, AnalysisOptions};
use wbv::signal::Record;

/// Random-phase multisine with `count` components log-spaced at random in
/// `[f_lo, f_hi]`, unit-ish amplitude, times `env(t)`.
fn multisine(
    fs: f64,
    secs: f64,
    (f_lo, f_hi): (f64, f64),
    count: usize,
    seed: u64,
    env: impl Fn(f64) -> f64,
) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let comps: Vec<(f64, f64, f64)> = (0..count)
        .map(|_| {
            let f = f_lo * (f_hi / f_lo).powf(rng.gen::<f64>());
            (f, rng.gen::<f64>() * 2.0 * PI, 0.5 + rng.gen::<f64>())
        })
        .collect();
    let norm = (count as f64 / 2.0).sqrt();
    (0..(fs * secs) as usize)
        .map(|i| {
            let t = i as f64 / fs;
            env(t)
                * comps
                    .iter()
                    .map(|(f, p, a)| a * (2.0 * PI * f * t + p).sin())
                    .sum::<f64>()
                / norm
        })
        .collect()
}

/// Intensity envelope of a test record, a function of time in s.
type Envelope = Box<dyn Fn(f64) -> f64>;

/// Smooth 1 -> `gain` step over 0.5 s at `t0`.
fn step(t: f64, t0: f64, gain: f64) -> f64 {
    let u = ((t - t0) / 0.5).clamp(0.0, 1.0);
    1.0 + (gain - 1.0) * (0.5 - 0.5 * (PI * u).cos())
}

fn analyse_z(fs: f64, z: Vec<f64>, msdv: bool) -> Analysis {
    let opts = AnalysisOptions {
        spectrum: true,
        msdv,
        ..AnalysisOptions::default()
    };
    let mut rec = Record::z_only(fs, z);
    analyze_source(&mut rec, &opts, None).unwrap()
}

/// The samples the former estimate used: full 50 % overlap segments of the
/// power of two >= 40 s, nothing after the last one.
fn formerly_covered(fs: f64, n: usize) -> usize {
    let l = ((40.0 * fs).ceil() as usize).next_power_of_two();
    if n < l {
        return n;
    }
    l + (n - l) / (l / 2) * (l / 2)
}

#[test]
fn band_method_covers_the_whole_record() {
    // Requirement: band-method a_w within 2 % of the time-domain a_w on
    // non-stationary records (2.4x intensity step part-way, and the loud
    // part in the tail that the former estimate dropped), plus a
    // stationary control. 500 Hz, 157.3 s (not a multiple of the hop),
    // broadband 0.6-70 Hz on top of gravity.
    // Negative control: the same spectrum of only the samples the former
    // estimate used (16.7 % dropped) misses the tail event by far more.
    let fs = 500.0;
    let secs = 157.3;
    let cases: [(&str, Envelope); 3] = [
        ("stationary", Box::new(|_| 1.0)),
        ("step at 60 s", Box::new(|t| step(t, 60.0, 2.4))),
        (
            "step in the tail at 145 s",
            Box::new(|t| step(t, 145.0, 2.4)),
        ),
    ];
    for (k, (name, env)) in cases.iter().enumerate() {
        let v = multisine(fs, secs, (0.6, 70.0), 300, 0x5bec + k as u64, env);
        let z: Vec<f64> = v.iter().map(|a| 9.81 + a).collect();
        let n = z.len();
        let a = analyse_z(fs, z.clone(), false);
        let r = &a.axes["z"];
        let sp = r.spectrum.as_ref().unwrap();
        let d = sp.aw_band_method / r.metrics.aw - 1.0;
        let cut = formerly_covered(fs, n);
        let old = analyse_z(fs, z[..cut].to_vec(), false);
        let d_old = old.axes["z"].spectrum.as_ref().unwrap().aw_band_method / r.metrics.aw - 1.0;
        eprintln!(
            "{name}: a_w {:.4}, band method {:.4} ({:+.2} %), {} segments, analysed {:.2} of {:.2} s; \
             former coverage {:.1} s: {:+.1} %",
            r.metrics.aw,
            sp.aw_band_method,
            100.0 * d,
            sp.segments,
            sp.analysed_s,
            a.input.duration_s,
            cut as f64 / fs,
            100.0 * d_old
        );
        assert!(d.abs() < 0.02, "{name}: {d}");
        assert!((sp.analysed_s - a.input.duration_s).abs() < 1e-9, "{name}");
        assert!((sp.analysed_s - n as f64 / fs).abs() < 1e-9);
        if k == 2 {
            assert!(cut < n * 9 / 10, "the former estimate dropped the tail");
            assert!(d_old < -0.1, "negative control: {d_old}");
        }
    }
}

#[test]
fn short_record_and_json_key() {
    // A record shorter than one segment is covered too (zero-padded on
    // both sides), and `analysed_s` is in the JSON.
    let fs = 250.0;
    let v = multisine(fs, 23.7, (0.6, 70.0), 200, 7, |_| 1.0);
    let a = analyse_z(fs, v, false);
    let r = &a.axes["z"];
    let sp = r.spectrum.as_ref().unwrap();
    let d = sp.aw_band_method / r.metrics.aw - 1.0;
    eprintln!(
        "23.7 s: band {:.4} vs {:.4} ({:+.2} %)",
        sp.aw_band_method,
        r.metrics.aw,
        100.0 * d
    );
    assert!(d.abs() < 0.03, "{d}");
    let j = serde_json::to_value(&a).unwrap();
    let analysed = j["axes"]["z"]["spectrum"]["analysed_s"].as_f64().unwrap();
    assert!((analysed - j["input"]["duration_s"].as_f64().unwrap()).abs() < 1e-9);
    assert!(j["axes"]["z"]["spectrum"]
        .get("aw_wf_band_method")
        .is_none());
}

#[test]
fn wf_bands_below_half_a_hertz_match_msdv() {
    // ISO 2631-1 Annex D: with MSDV the z spectrum reaches the 0.08 Hz band
    // (Wf band limit f1 = 0.08 Hz); the Wf-weighted band r.m.s. is the band
    // estimate of the time-domain a_wf (msdv.aw_wf). Ship-like heave
    // 0.1-0.5 Hz (2.4x step part-way) plus vehicle vibration 1-60 Hz, on
    // gravity; 900 s at 200 Hz. Tolerance 3 %: Wf changes by up to 25 %
    // across one band (factor at the band centre). The health band-method
    // a_w (0.5-80 Hz bands) is the same with and without the low bands
    // within 2 % [1.4 %]: the heave reaches into the 0.5 Hz band (lower
    // edge 0.447 Hz), whose edge the 41 s segments without MSDV resolve to
    // half a bin (0.012 Hz), the 328 s segments with it to 0.0015 Hz. (It is not
    // compared with the time-domain Wk a_w here: Wk passes part of the
    // heave below the 0.5 Hz band, which the band method leaves out by
    // definition.)
    // Negative control: the Wf estimate from the 0.5-80 Hz bands alone
    // (what the spectrum had before) misses most of a_wf.
    let fs = 200.0;
    let secs = 900.0;
    let heave = multisine(fs, secs, (0.1, 0.5), 60, 0x5ea, |t| step(t, 400.0, 2.4));
    let vib = multisine(fs, secs, (1.0, 60.0), 200, 0x5eb, |_| 0.5);
    let z: Vec<f64> = heave.iter().zip(&vib).map(|(h, v)| 9.81 + h + v).collect();
    let plain = analyse_z(fs, z.clone(), false);
    let a = analyse_z(fs, z, true);
    let r = &a.axes["z"];
    let sp = r.spectrum.as_ref().unwrap();
    let m = r.msdv.as_ref().unwrap();
    assert_eq!(sp.bands.first().unwrap().nominal_hz, 0.08);
    assert_eq!(sp.bands.last().unwrap().nominal_hz, 80.0);
    let wf = sp.aw_wf_band_method.unwrap();
    let d = wf / m.aw_wf - 1.0;
    let sp0 = plain.axes["z"].spectrum.as_ref().unwrap();
    assert_eq!(sp0.bands.first().unwrap().nominal_hz, 0.5);
    assert!(sp0.aw_wf_band_method.is_none());
    let d_aw = sp.aw_band_method / sp0.aw_band_method - 1.0;
    let from_health_bands = sp
        .bands
        .iter()
        .filter(|b| b.nominal_hz >= 0.5)
        .map(|b| (wbv::weighting::Weighting::Wf.factor(b.exact_hz) * b.rms).powi(2))
        .sum::<f64>()
        .sqrt();
    eprintln!(
        "a_wf time {:.4}, bands {wf:.4} ({:+.2} %); band a_w {:.4} vs {:.4} without MSDV ({:+.2} %); \
         from 0.5-80 Hz bands only {from_health_bands:.4}; df {:.5} Hz",
        m.aw_wf,
        100.0 * d,
        sp.aw_band_method,
        sp0.aw_band_method,
        100.0 * d_aw,
        sp.resolution_hz
    );
    assert!(d.abs() < 0.03, "{d}");
    assert!(d_aw.abs() < 0.02, "{d_aw}");
    assert!(from_health_bands < 0.5 * m.aw_wf);
    // MSDV_z = a_wf T^(1/2) (eq. (D.2)) from the bands too
    let msdv_bands = wf * a.input.duration_s.sqrt();
    assert!((msdv_bands / m.msdv - 1.0).abs() < 0.03);
}
