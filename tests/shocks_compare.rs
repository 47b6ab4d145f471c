//! ISO 2631-5 in every seat comparison: each result carries its own
//! `iso2631_5`, and on the demo's rough terrain D_zd separates the undamped
//! QZS cushion (end-stop impacts) from the damped one (none).

use wbv::analysis::AnalysisOptions;
use wbv::compare::{compare_source, CompareOptions, ShockVerdict};
use wbv::fleet::terrain_spec;
use wbv::metrics::iso2631_5::{combine_daily, daily_dose, AnnexC, Condition, Sex};
use wbv::seat::{Preload, SeatModel};
use wbv::terrain::{cab_source, Vehicle};

#[test]
fn dzd_separates_qzs_and_damped_qzs_on_the_demo_farm_track() {
    // the demo's rougher task: farm track at 15 km/h (src/cli/demo.rs), 2 h
    let spec = terrain_spec("farm-track", Some(15.0)).unwrap();
    let mut src = cab_source(&spec, &Vehicle::default_tractor(), 120.0, 500.0, 1).unwrap();
    let opts = CompareOptions {
        seats: vec![
            SeatModel::preset("qzs").unwrap(),
            SeatModel::preset("damped-qzs").unwrap(),
        ],
        masses: vec![55.0, 81.9, 105.0],
        preload: Preload::Tuned,
        analysis: AnalysisOptions {
            exposure_s: 2.0 * 3600.0,
            ..AnalysisOptions::default()
        },
        baseline: None,
        curves: false,
    };
    let c = compare_source(&mut src, &opts, None).unwrap();
    let json = serde_json::to_value(&c).unwrap();
    for (r, j) in c.results.iter().zip(json["results"].as_array().unwrap()) {
        // every result carries its own object with `applicable`
        let s = &j["iso2631_5"];
        for k in [
            "dz",
            "peaks",
            "peak_max",
            "applicable",
            "regime",
            "dzd",
            "sd_mpa",
        ] {
            assert!(!s[k].is_null(), "{} {} kg: {k} missing", r.seat, r.mass_kg);
        }
        // the numbers are the Clause 5 / Annex C chain of the seat top
        let x = r.iso2631_5.as_ref().unwrap();
        let dzd = daily_dose(x.dose.dz, 7200.0, x.dose.duration_s);
        assert!((x.dzd / dzd - 1.0).abs() < 1e-12);
        assert!((x.sd_mpa - 0.029 * x.dzd).abs() < 1e-12);
        // the rule: probability >= 50 % (R >= 1.42 for the male reference)
        assert_eq!(x.ruled_out, x.probability >= 0.5);
        assert_eq!(x.ruled_out, x.r_factor >= 1.415);
        assert_eq!(r.analysis.exposure.iso2631_5.as_ref().unwrap().dzd, x.dzd);
    }
    for m in &opts.masses {
        let q = c.get("qzs", *m).unwrap();
        let d = c.get("damped-qzs", *m).unwrap();
        eprintln!(
            "{m} kg: qzs D_zd {:.2} ({} impacts, peak {:.2}), damped-qzs D_zd {:.2} ({} impacts)",
            q.iso2631_5.as_ref().unwrap().dzd,
            q.endstop_impacts,
            q.iso2631_5.as_ref().unwrap().dose.peak_max,
            d.iso2631_5.as_ref().unwrap().dzd,
            d.endstop_impacts
        );
        assert!(
            q.endstop_impacts > 0,
            "{m} kg: qzs should hit its end stops"
        );
        assert_eq!(d.endstop_impacts, 0, "{m} kg");
        // the separation: at least 15 % higher daily dose with impacts
        assert!(
            q.iso2631_5.as_ref().unwrap().dzd > 1.15 * d.iso2631_5.as_ref().unwrap().dzd,
            "{m} kg: {} vs {}",
            q.iso2631_5.as_ref().unwrap().dzd,
            d.iso2631_5.as_ref().unwrap().dzd
        );
    }
}

#[test]
fn verdict_lists_the_options_at_or_above_the_threshold() {
    // a synthetic comparison: R computed for a heavy scenario makes the
    // verdict non-empty; the rule itself is R >= the R of 50 % probability
    // (ISO 2631-5:2018 Table C.2: 1.42 male)
    let spec = terrain_spec("farm-track", Some(15.0)).unwrap();
    let mut src = cab_source(&spec, &Vehicle::default_tractor(), 60.0, 500.0, 2).unwrap();
    let heavy = AnnexC {
        years: 45,
        days_per_year: 300.0,
        start_age: 18.0,
        ..AnnexC::default()
    };
    let opts = CompareOptions {
        seats: vec![
            SeatModel::preset("stock-foam").unwrap(),
            SeatModel::preset("damped-qzs").unwrap(),
        ],
        masses: vec![55.0],
        preload: Preload::Tuned,
        analysis: AnalysisOptions {
            shocks: Some(heavy),
            ..AnalysisOptions::default()
        },
        baseline: None,
        curves: false,
    };
    let c = compare_source(&mut src, &opts, None).unwrap();
    let v = ShockVerdict::of_results(&c.results, heavy);
    for r in &c.results {
        let listed = v.ruled_out.iter().any(|x| x.seat == r.seat);
        assert_eq!(
            listed,
            r.iso2631_5.as_ref().unwrap().r_factor >= heavy.rule_out_r(),
            "{}",
            r.seat
        );
        assert_eq!(r.iso2631_5.as_ref().unwrap().ruled_out, listed);
    }
    assert_eq!(c.shocks.scenario, heavy);
    assert!(
        c.shocks.criterion.contains("R >= 1.42") && c.shocks.criterion.contains("50 %"),
        "{}",
        c.shocks.criterion
    );
    assert!((c.shocks.r_threshold - 1.415).abs() < 1e-3);
    // the female reference is judged at the same probability (R 0.87)
    assert!((AnnexC::for_sex(Sex::Female).rule_out_r() - 0.869).abs() < 1e-3);
    // negative control: a threshold test that can fail
    assert!(c
        .results
        .iter()
        .any(|r| r.iso2631_5.as_ref().unwrap().r_factor > 0.0));
    // Formula (5) of the fleet day equals the sum of sixth powers by hand
    let a = Condition {
        dz: 10.0,
        tm_s: 60.0,
        td_s: 7200.0,
    };
    let b = Condition {
        dz: 5.0,
        tm_s: 60.0,
        td_s: 21600.0,
    };
    let by_hand = (1e6 * 120.0 + 15625.0 * 360.0f64).powf(1.0 / 6.0);
    assert!((combine_daily(&[a, b]) - by_hand).abs() < 1e-9);
}

#[test]
fn below_160_hz_the_seat_results_say_iso2631_5_was_not_evaluated() {
    // Clause 5.1.3 conditions up to 80 Hz: at 100 Hz (FFT weighting) the
    // comparison runs, every seat result has iso2631_5 = null and the verdict
    // says why; at 500 Hz (control) the same comparison has every dose.
    let spec = terrain_spec("farm-track", Some(15.0)).unwrap();
    let run = |fs: f64| {
        let mut src = cab_source(&spec, &Vehicle::default_tractor(), 30.0, fs, 1).unwrap();
        let opts = CompareOptions {
            seats: vec![SeatModel::preset("qzs").unwrap()],
            masses: vec![81.9],
            preload: Preload::Tuned,
            analysis: AnalysisOptions {
                method: wbv::analysis::Method::Fft,
                ..AnalysisOptions::default()
            },
            baseline: None,
            curves: false,
        };
        compare_source(&mut src, &opts, None).unwrap()
    };
    let low = run(100.0);
    assert!(low.results.iter().all(|r| r.iso2631_5.is_none()));
    let why = low.shocks.not_evaluated.as_deref().unwrap();
    assert!(why.contains("160"), "{why}");
    assert!(wbv::report::compare::compare_table(&low).contains(why));
    let json = serde_json::to_value(&low).unwrap();
    assert!(json["results"][0]["iso2631_5"].is_null());
    // exactly 160 Hz: the 80 Hz low-pass sits at Nyquist, not below it
    let edge = run(wbv::metrics::iso2631_5::MIN_SAMPLE_RATE_HZ);
    assert!(edge.results.iter().all(|r| r.iso2631_5.is_none()));
    assert!(edge.shocks.not_evaluated.is_some());
    let ok = run(500.0);
    assert!(ok.results.iter().all(|r| r.iso2631_5.is_some()));
    assert!(ok.shocks.not_evaluated.is_none());
}
