//! ISO 2631-1 motion sickness (clause 9, Annex D) and comfort (clause 8,
//! Annex C): closed forms and the printed category boundaries.

use std::f64::consts::PI;
use wbv::metrics::comfort::{point_value, reactions, Comfort, Point};
use wbv::metrics::msdv::{MsdvAccumulator, K_M};
use wbv::weighting::Weighting;

fn sine(fs: f64, f: f64, amp: f64, secs: f64, offset: f64) -> Vec<f64> {
    (0..(fs * secs) as usize)
        .map(|i| offset + amp * (2.0 * PI * f * i as f64 / fs).sin())
        .collect()
}

#[test]
fn msdv_of_a_sine_closed_form() {
    // MSDV_z = (integral a_wf^2)^(1/2) = |Wf(f)| A (T/2)^(1/2) for a sine.
    let fs = 100.0;
    for (f, amp) in [(0.16, 1.0), (0.25, 2.0), (0.1, 0.5)] {
        let secs = 1200.0;
        let x = sine(fs, f, amp, secs, 9.81);
        let mut acc = MsdvAccumulator::new(fs).unwrap();
        acc.prime(9.81);
        for c in x.chunks(1000) {
            acc.push(c);
        }
        let m = acc.finish(secs);
        let expect = Weighting::Wf.factor(f) * amp * (secs / 2.0).sqrt();
        assert!(
            (m.msdv / expect - 1.0).abs() < 0.01,
            "f {f}: {} vs {expect}",
            m.msdv
        );
        // over the measured time eq. (D.2) is eq. (D.1)
        assert!((m.msdv_exposure / m.msdv - 1.0).abs() < 1e-12);
        assert!((m.illness_percent - m.msdv / 3.0).abs() < 1e-9);
        // 4x the time doubles the MSDV (eq. (D.2))
        assert!((acc.finish(4.0 * secs).msdv_exposure / m.msdv - 2.0).abs() < 1e-9);
    }
    assert!((K_M - 1.0 / 3.0).abs() < 1e-15);
    // negative control: a 4 Hz vibration is outside Wf (factor < 0.001)
    let x = sine(fs, 4.0, 1.0, 300.0, 0.0);
    let mut acc = MsdvAccumulator::new(fs).unwrap();
    acc.push(&x);
    assert!(acc.finish(300.0).msdv < 0.01 * (150.0f64).sqrt());
}

#[test]
fn reaction_boundaries_as_printed() {
    assert_eq!(reactions(0.0), ["not uncomfortable"]);
    assert_eq!(reactions(0.3149), ["not uncomfortable"]);
    assert_eq!(reactions(0.315), ["a little uncomfortable"]);
    assert_eq!(reactions(0.4999), ["a little uncomfortable"]);
    assert_eq!(
        reactions(0.5),
        ["a little uncomfortable", "fairly uncomfortable"]
    );
    assert_eq!(
        reactions(0.63),
        ["a little uncomfortable", "fairly uncomfortable"]
    );
    assert_eq!(reactions(0.6301), ["fairly uncomfortable"]);
    assert_eq!(reactions(0.8), ["fairly uncomfortable", "uncomfortable"]);
    assert_eq!(reactions(1.0), ["fairly uncomfortable", "uncomfortable"]);
    assert_eq!(reactions(1.0001), ["uncomfortable"]);
    assert_eq!(reactions(1.25), ["uncomfortable", "very uncomfortable"]);
    assert_eq!(reactions(1.6), ["uncomfortable", "very uncomfortable"]);
    assert_eq!(reactions(1.6001), ["very uncomfortable"]);
    assert_eq!(reactions(2.0), ["very uncomfortable"]);
    assert_eq!(
        reactions(2.0001),
        ["very uncomfortable", "extremely uncomfortable"]
    );
    assert_eq!(
        reactions(2.5),
        ["very uncomfortable", "extremely uncomfortable"]
    );
    assert_eq!(reactions(2.5001), ["extremely uncomfortable"]);
    assert!(reactions(f64::NAN).is_empty());
    assert!(reactions(-1.0).is_empty());
    // no value between 0 and 10 m/s^2 falls into no range
    for i in 0..10_000 {
        assert!(!reactions(i as f64 * 1e-3).is_empty(), "{i}");
    }
}

#[test]
fn comfort_factors_and_multi_point_sum() {
    // seat surface: k = 1: a_v is the plain vector sum
    let v = point_value(Point::SeatSurface, [Some(0.3), Some(0.4), None]);
    assert!((v - 0.5).abs() < 1e-12);
    // seat back: x Wc k = 0.8, y 0.5, z 0.4
    assert_eq!(
        Point::SeatBack.weightings(),
        [Weighting::Wc, Weighting::Wd, Weighting::Wd]
    );
    let v = point_value(Point::SeatBack, [Some(1.0), Some(1.0), Some(1.0)]);
    assert!((v - (0.64f64 + 0.25 + 0.16).sqrt()).abs() < 1e-12);
    // feet: Wk on all axes, k = 0.25, 0.25, 0.4
    let v = point_value(Point::Feet, [Some(1.0), Some(0.0), Some(1.0)]);
    assert!((v - (0.0625f64 + 0.16).sqrt()).abs() < 1e-12);
    // overall: root-sum-square of the point values (8.2.3)
    let c = Comfort::from_points(&[
        (Point::SeatSurface, [None, None, Some(0.6)]),
        (Point::SeatBack, [Some(1.0), None, None]),
    ]);
    assert!((c.overall - 1.0).abs() < 1e-12, "{}", c.overall);
    assert_eq!(c.reaction, "fairly uncomfortable / uncomfortable");
    assert_eq!("back".parse::<Point>().unwrap(), Point::SeatBack);
    assert!("knee".parse::<Point>().is_err());
}
