//! ISO 2631-5:2018 (Clause 5, Annex C, Annex D): validation against the
//! standard's worked example, its example digital filter, closed forms and
//! a second method (exact analog response by FFT).

use std::f64::consts::PI;
use wbv::metrics::iso2631_5::{
    self as shock, combine_daily, daily_dose, dose_from_peaks, positive_peaks, spinal_response_fft,
    transfer_function, AnnexC, Condition, Regime, Sex, SpinePlan,
};
use wbv::weighting::Complex64;

/// Round half away from zero to `d` decimals, as the standard prints.
fn printed(v: f64, d: i32) -> f64 {
    let s = 10f64.powi(d);
    (v * s).round() / s
}

#[test]
fn annex_c_worked_example_male() {
    // ISO 2631-5:2018 Annex C: five peaks of 40 m/s^2 a day, male
    // reference, from age 20, 20 years, 120 days a year.
    let dz = dose_from_peaks(&[40.0; 5]);
    assert_eq!(printed(dz, 2), 55.97, "{dz}");
    let c = AnnexC::for_sex(Sex::Male);
    let e = c.assess(dz, true).unwrap();
    assert_eq!(printed(e.sd_mpa, 2), 1.62, "{}", e.sd_mpa);
    assert_eq!(printed(e.r_factor, 2), 1.22, "{}", e.r_factor);
    assert_eq!(printed(100.0 * e.probability, 0), 37.0, "{}", e.probability);
    // negative control: the 2004 edition's constant 0.25 MPa for the static
    // stress would print R 1.21, so the test can tell the constants apart
    let c04 = AnnexC {
        gravity: 0.25 / c.m_z,
        ..c
    };
    assert_eq!(printed(c04.r_factor(e.sd_mpa).unwrap(), 2), 1.21);
}

#[test]
fn annex_c_table_c2_r_values_from_the_weibull_constants() {
    // ISO 2631-5:2018 Annex C Table C.2: the R of 10, 50 and 90 % risk of
    // injury, male 0.72, 1.42, 2.17 and female 0.52, 0.87, 1.20, follow from
    // the Table C.1 Weibull constants (C.5) to the printed digits; and back.
    for (sex, want) in [
        (Sex::Male, [0.72, 1.42, 2.17]),
        (Sex::Female, [0.52, 0.87, 1.20]),
    ] {
        let c = AnnexC::for_sex(sex);
        for (p, r) in [0.1, 0.5, 0.9].into_iter().zip(want) {
            let got = c.r_at_probability(p);
            assert_eq!(printed(got, 2), r, "{sex:?} {p}: {got}");
            assert!((c.probability(got) - p).abs() < 1e-12);
            // the printed R gives the tabulated probability to 1 %
            assert!((c.probability(r) - p).abs() < 0.01, "{sex:?} {r}");
        }
        // the rule-out bound is the 50 % value
        assert_eq!(c.rule_out_r(), c.r_at_probability(0.5));
    }
    // negative control: the 2004 reading R >= 1.2 is the female 90 % value,
    // not a common risk level
    let f = AnnexC::for_sex(Sex::Female);
    assert!((f.probability(1.2) - 0.9).abs() < 0.01);
    assert!((AnnexC::for_sex(Sex::Male).probability(1.2) - 0.35).abs() < 0.01);
}

#[test]
fn annex_c_female_note() {
    // Annex C NOTE: the same exposure for the female reference,
    // m_z = 0.025: S_d = 1.40 MPa. (The note prints R 0.97; the formulas
    // with S_age = 0.039 give 0.962. Checked to 0.01.)
    let dz = dose_from_peaks(&[40.0; 5]);
    let e = AnnexC::for_sex(Sex::Female).assess(dz, true).unwrap();
    assert_eq!(printed(e.sd_mpa, 2), 1.40);
    assert!((e.r_factor - 0.97).abs() <= 0.01, "{}", e.r_factor);
}

#[test]
fn weibull_probability_closed_form() {
    let c = AnnexC::for_sex(Sex::Male);
    assert_eq!(c.probability(0.0), 0.0);
    // at R = alpha the probability is 1 - 1/e for any beta
    let p = c.probability(1.613);
    assert!((p - (1.0 - (-1.0f64).exp())).abs() < 1e-12, "{p}");
    // R for 10 % risk (ISO 2631-5:2018 Table C.2 prints 0.72 for the male)
    let r10 = 1.613 * (-(0.9f64).ln()).powf(1.0 / 2.799);
    assert_eq!(printed(r10, 2), 0.72);
}

#[test]
fn daily_and_combined_doses() {
    // Formula (4): sixfold exposure time raises the dose by 6^(1/6)
    assert!((daily_dose(10.0, 6.0, 1.0) - 10.0 * 6f64.powf(1.0 / 6.0)).abs() < 1e-12);
    // Formula (5) of one condition is Formula (4)
    let one = Condition {
        dz: 30.0,
        tm_s: 600.0,
        td_s: 7200.0,
    };
    assert!((combine_daily(&[one]) - daily_dose(30.0, 7200.0, 600.0)).abs() < 1e-12);
    // two equal conditions of half the day each equal one of the whole day
    let half = Condition {
        td_s: 3600.0,
        ..one
    };
    assert!((combine_daily(&[half, half]) - combine_daily(&[one])).abs() < 1e-9);
}

fn deviation_db(plan: &SpinePlan, f: f64) -> f64 {
    let a = shock::conditioning_response(f) * transfer_function(f);
    20.0 * (plan.response(f).norm() / a.norm()).log10()
}

#[test]
fn digital_filter_matches_formula_1() {
    // Issue acceptance: within 0.1 dB up to 80 Hz for fs >= 500 Hz.
    for fs in [500.0, 1000.0, 2000.0, 5000.0] {
        let plan = SpinePlan::design(fs).unwrap();
        let worst = plan.worst_deviation_db(80.0);
        eprintln!("fs {fs}: worst {worst:.4} dB to 80 Hz");
        assert!(worst < 0.1, "fs {fs}: {worst} dB");
        // the spine part alone against Formula (1)
        for f in [0.5, 1.0, 4.93, 10.0, 40.0, 80.0] {
            let d = 20.0 * (plan.spine_response(f).norm() / transfer_function(f).norm()).log10();
            assert!(d.abs() < 0.1, "fs {fs} f {f}: {d} dB");
        }
    }
    // negative control: a plan at another rate evaluated as if at 500 Hz
    // is far off, so the comparison can fail
    let wrong = SpinePlan::design(400.0).unwrap();
    let right = SpinePlan::design(500.0).unwrap();
    let f = 60.0;
    let d_wrong = 20.0
        * (wrong.response(f * 400.0 / 500.0).norm()
            / (shock::conditioning_response(f) * transfer_function(f)).norm())
        .log10();
    assert!(d_wrong.abs() > 0.5, "{d_wrong}");
    assert!(deviation_db(&right, f).abs() < 0.1);
}

/// ISO 2631-5:2018 Annex D, Table D.1: example digital realisation of
/// Formula (1) at fs = 256 Hz (direct form, b and a).
const ANNEX_D_B: [f64; 12] = [
    -0.000005710,
    0.000020010,
    0.001373900,
    0.014541920,
    0.025152310,
    -0.014242050,
    -0.044262840,
    -0.008888510,
    0.017715720,
    0.010216420,
    0.002030740,
    0.000055980,
];
const ANNEX_D_A: [f64; 12] = [
    1.000000000,
    -3.323217600,
    4.256126150,
    -1.980417270,
    -1.488735470,
    3.329511290,
    -2.949072140,
    1.653403410,
    -0.635677800,
    0.167519420,
    -0.028076980,
    0.002348730,
];

fn annex_d_response(f: f64) -> Complex64 {
    let zi = Complex64::from_polar(1.0, -2.0 * PI * f / 256.0);
    let poly = |c: &[f64]| {
        c.iter()
            .rev()
            .fold(Complex64::new(0.0, 0.0), |acc, &v| acc * zi + v)
    };
    poly(&ANNEX_D_B) / poly(&ANNEX_D_A)
}

#[test]
fn annex_d_example_filter_agrees_with_formula_1() {
    // An independent check of the Formula (1) coefficients used here: the
    // standard's own example filter follows |H| within the 5.2 tolerance
    // (0.04 up to 40 Hz, 0.08 up to 80 Hz, absolute), and so does wbv's
    // design at the same rate.
    let plan = SpinePlan::design(256.0).unwrap();
    let mut worst_d: f64 = 0.0;
    let mut worst_w: f64 = 0.0;
    for i in 0..=400 {
        let f = 0.5 * (80.0f64 / 0.5).powf(i as f64 / 400.0);
        let h = transfer_function(f).norm();
        let tol = if f <= 40.0 { 0.04 } else { 0.08 };
        let d = (annex_d_response(f).norm() - h).abs();
        let w = (plan.spine_response(f).norm() - h).abs();
        worst_d = worst_d.max(d / tol);
        worst_w = worst_w.max(w / tol);
    }
    eprintln!("Annex D filter: {worst_d:.3} of tolerance; wbv at 256 Hz: {worst_w:.3}");
    assert!(worst_d <= 1.0, "{worst_d}");
    assert!(worst_w <= 1.0, "{worst_w}");
    // negative control: Formula (1) with the damping of the first pole
    // pair at 0.30 instead of 0.21 leaves the Annex D filter's tolerance
    let q = |s: Complex64, w: f64, z: f64| {
        Complex64::new(1.0, 0.0) + s * (2.0 * z / w) + (s / w).powi(2)
    };
    let mut worst_alt: f64 = 0.0;
    for i in 0..=400 {
        let f = 0.5 * (80.0f64 / 0.5).powf(i as f64 / 400.0);
        let s = Complex64::new(0.0, 2.0 * PI * f);
        let alt = transfer_function(f) * q(s, 31.0, 0.21) / q(s, 31.0, 0.30);
        let tol = if f <= 40.0 { 0.04 } else { 0.08 };
        worst_alt = worst_alt.max((annex_d_response(f).norm() - alt.norm()).abs() / tol);
    }
    assert!(worst_alt > 1.0, "{worst_alt}");
}

fn run(plan: &SpinePlan, x: &[f64], prime: f64, block: usize) -> shock::ShockDose {
    let mut acc = plan.accumulator();
    acc.prime(prime);
    for c in x.chunks(block) {
        acc.push(c);
    }
    acc.finish()
}

#[test]
fn sine_closed_form_peaks_and_dose() {
    // A sine of amplitude A at f through the conditioning and H is a sine of
    // amplitude A |G(f)| with one positive half-wave per cycle:
    // D_z = 1.07 N^(1/6) A |G(f)| for N cycles.
    let fs = 1000.0;
    let plan = SpinePlan::design(fs).unwrap();
    for (f, amp) in [(2.0, 5.0), (5.0, 12.0), (10.0, 3.0)] {
        let secs = 60.0;
        let x: Vec<f64> = (0..(fs * secs) as usize)
            .map(|i| amp * (2.0 * PI * f * i as f64 / fs).sin() + 9.81)
            .collect();
        let d = run(&plan, &x, 9.81, 4096);
        let cycles = (f * secs) as u64;
        assert!(
            d.peaks == cycles || d.peaks == cycles + 1,
            "f {f}: {} peaks for {cycles} cycles",
            d.peaks
        );
        let g = (shock::conditioning_response(f) * transfer_function(f)).norm();
        let expect = 1.07 * (cycles as f64).powf(1.0 / 6.0) * amp * g;
        assert!(
            (d.dz / expect - 1.0).abs() < 0.01,
            "f {f}: {} vs {expect}",
            d.dz
        );
        // the largest peak includes the start transient of the 31 rad/s pole
        let r = d.peak_max / (amp * g);
        assert!((0.99..1.3).contains(&r), "f {f}: peak_max ratio {r}");
        // amplitude 12 at 5 Hz exceeds 1 g: Clause 5 applies; the others do not
        assert_eq!(d.applicable, amp > 9.81, "f {f}: seat peak {}", d.seat_peak);
        assert_eq!(d.note.is_some(), !d.applicable);
        assert!((d.duration_s - secs).abs() < 1e-9);
    }
}

/// Positive half-sine pulses of amplitude `amp` and duration `tau`, one
/// every `period` seconds.
fn half_sines(fs: f64, amp: f64, tau: f64, period: f64, count: usize) -> Vec<f64> {
    let n = (fs * period) as usize;
    (0..n * count)
        .map(|i| {
            let t = (i % n) as f64 / fs;
            if t < tau {
                amp * (PI * t / tau).sin()
            } else {
                0.0
            }
        })
        .collect()
}

#[test]
fn half_sine_shocks_closed_form_counts_and_fft_agreement() {
    // After the offset removal the train sits at minus its mean between
    // pulses, so each pulse is exactly one positive half-wave: peak count =
    // pulse count. For slow pulses (tau = 1 s, content below 2 Hz, |H| ~ 1)
    // each peak is close to amp - mean.
    let fs = 500.0;
    let plan = SpinePlan::design(fs).unwrap();
    let (amp, tau, period, count) = (20.0, 1.0, 5.0, 60);
    let x = half_sines(fs, amp, tau, period, count);
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let d = run(&plan, &x, mean, 1000);
    assert_eq!(d.peaks, count as u64);
    let quasi_static = 1.07 * (count as f64).powf(1.0 / 6.0) * (amp - mean);
    assert!(
        (d.dz / quasi_static - 1.0).abs() < 0.05,
        "{} vs {quasi_static}",
        d.dz
    );
    assert_eq!(d.regime, Regime::Clause5);

    // Short shocks (tau = 50 ms) excite H: second method, exact analog
    // response by FFT, peaks taken the same way. Agreement of D_z within 1 %.
    let x = half_sines(fs, 30.0, 0.05, 2.0, 100);
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let d = run(&plan, &x, mean, 777);
    let fft = spinal_response_fft(fs, &x);
    let dz_fft = dose_from_peaks(&positive_peaks(&fft));
    eprintln!(
        "short shocks: IIR D_z {:.3} ({} peaks), FFT {dz_fft:.3}",
        d.dz, d.peaks
    );
    assert!((d.dz / dz_fft - 1.0).abs() < 0.01, "{} vs {dz_fft}", d.dz);
}

#[test]
fn block_size_invariance_and_no_offset() {
    let fs = 500.0;
    let plan = SpinePlan::design(fs).unwrap();
    let x = half_sines(fs, 15.0, 0.1, 1.3, 40);
    let a = run(&plan, &x, 0.0, x.len());
    let b = run(&plan, &x, 0.0, 37);
    assert_eq!(a, b);
    // a record at rest at 1 g reads (well within) 0 +- 0.1 m/s^2 (5.1.3)
    let rest = vec![9.81; 20_000];
    let d = run(&plan, &rest, 9.81, 512);
    assert!(d.seat_peak < 1e-9, "{}", d.seat_peak);
    assert_eq!(d.dz, 0.0);
}

/// The FFT reference pads the record with 10 s of zeros, so the response to
/// a shock at the very end does not wrap round onto the start: on a record
/// of exactly 2^14 samples (no padding from rounding up) the first second,
/// before any shock, carries only the small step response to the removed
/// mean, while the response to the final shock reaches tens of m/s^2.
#[test]
fn fft_reference_does_not_wrap_a_final_shock_onto_the_start() {
    let fs = 500.0;
    let n = 1 << 14;
    let mut x = vec![0.0; n];
    let tau = 0.05;
    let start = n - (0.06 * fs) as usize;
    for (k, v) in x[start..].iter_mut().enumerate() {
        let t = k as f64 / fs;
        if t < tau {
            *v = 30.0 * (PI * t / tau).sin();
        }
    }
    let a = spinal_response_fft(fs, &x);
    assert_eq!(a.len(), n);
    let peak = a[start..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let head = a[..fs as usize].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(peak > 10.0, "the shock's response: {peak}");
    assert!(
        head < 0.02 * peak,
        "start {head} vs shock {peak}: wrapped round"
    );
}

/// `AnnexC::validate` bounds the exposure days per year to 1-366.
#[test]
fn annex_c_days_per_year_out_of_range_are_refused() {
    for d in [0.0, -5.0, 367.0, 400.0, f64::NAN, f64::INFINITY] {
        let c = AnnexC {
            days_per_year: d,
            ..AnnexC::default()
        };
        let e = c.validate().expect_err(&d.to_string()).to_string();
        assert!(e.contains("days per year"), "{d}: {e}");
    }
    for d in [1.0, 120.0, 366.0] {
        AnnexC {
            days_per_year: d,
            ..AnnexC::default()
        }
        .validate()
        .unwrap();
    }
}
