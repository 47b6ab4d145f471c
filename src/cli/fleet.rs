//! `wbv fleet FLEET.toml`: every operator x machine x seat option over a shift.

use super::analyze::EvalArgs;
use super::common::{emit, progress_bar, with_progress, Format, ReportArgs};
use std::fmt::Write;
use std::path::PathBuf;
use wbv::fleet::{run_fleet, Fleet, FleetResult};

/// Arguments of `wbv fleet`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "The fleet file lists [settings] (seats, preload, rate_hz, simulate_s, seed),
[[machines]] with [[machines.tasks]] (name, hours, and one of terrain/profile/log) and
[[operators]] (name, mass_kg, machine). See examples/fleet.toml.

Examples:
  wbv fleet examples/fleet.toml
  wbv fleet examples/fleet.toml --report fleet-report/ --format json -o fleet.json"
)]
pub struct Args {
    /// Fleet description (TOML).
    pub fleet: PathBuf,
    #[command(flatten)]
    pub eval: EvalArgs,
    #[command(flatten)]
    pub out: ReportArgs,
}

/// Run a fleet with progress and optional report (shared with `demo`).
pub fn run_with_report(
    fleet: &Fleet,
    eval: &EvalArgs,
    report: Option<&std::path::Path>,
    title: &str,
) -> anyhow::Result<FleetResult> {
    let mut analysis = eval.options(8.0 * 3600.0)?;
    analysis.spectrum = report.is_some();
    analysis.history = report.is_some();
    let pb = progress_bar(None, "fleet");
    let on_task = |m: &str, t: &str| {
        if let Some(pb) = &pb {
            pb.set_message(format!("{m}: {t}"));
        }
    };
    let result = with_progress(&pb, |cb| run_fleet(fleet, &analysis, &on_task, Some(cb)))?;
    if let Some(dir) = report {
        let seats = fleet.seat_models()?;
        let masses: Vec<f64> = fleet.operators.iter().map(|o| o.mass_kg).collect();
        let curves =
            wbv::report::html::transmissibility_curves(&seats, &masses, fleet.settings.preload)?;
        wbv::report::html::write_fleet_report(dir, &result, &curves, title)?;
    }
    Ok(result)
}

/// Short table of a fleet result.
pub fn fleet_table(f: &FleetResult) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<18} {:>6} {:<14} {:<12} {:>7} {:>4} {:>7} {:>4} {:>10} {:>7} {:>7} {:>7} {:>6} {:>5}",
        "operator",
        "kg",
        "machine",
        "seat",
        "A(8)",
        "ax",
        "VDV",
        "ax",
        "status",
        "dA(8)",
        "impacts",
        "D_zd",
        "S_d",
        "R"
    );
    for o in &f.operators {
        for d in &o.options {
            let _ = writeln!(
                s,
                "{:<18} {:>6.1} {:<14} {:<12} {:>7.3} {:>4} {:>7.2} {:>4} {:>10} {:>7} {:>7} {:>7.2} {:>6.3} {:>4.2}{}",
                o.operator,
                o.mass_kg,
                o.machine,
                d.seat,
                d.a8,
                wbv::report::axis_or_dash(d.a8_axis),
                d.vdv,
                wbv::report::axis_or_dash(d.vdv_axis),
                d.status.label(),
                d.a8_change_pct
                    .map(|v| format!("{v:+.0}%"))
                    .unwrap_or_else(|| "-".into()),
                d.endstop_impacts,
                d.iso2631_5.dzd,
                d.iso2631_5.sd_mpa,
                d.iso2631_5.r_factor,
                if d.iso2631_5.applicable { "" } else { "*" }
            );
        }
    }
    let horiz = f
        .operators
        .iter()
        .flat_map(|o| o.options.iter())
        .filter(|d| matches!(d.a8_axis, Some(wbv::signal::Axis::X | wbv::signal::Axis::Y)))
        .count();
    if horiz > 0 {
        let _ = writeln!(
            s,
            "\nnote: for {horiz} operator x option rows a horizontal axis (1.4 a_wx or 1.4 a_wy) sets the daily A(8): a vertical cushion cannot lower it further; seat-top x and y are the floor's"
        );
    }
    let _ = writeln!(s, "\nfleet summary (ranked by mean daily A(8)):");
    let mut sum: Vec<_> = f.summary.iter().collect();
    sum.sort_by_key(|x| x.rank);
    for x in sum {
        let _ = writeln!(
            s,
            "  {}. {:<12} mean A(8) {:.3} m/s^2 ({}), {} of {} operators at/above EAV, {} at/above ELV; mean D_zd {:.2} m/s^2 (max {:.2}), {} ruled out by shocks",
            x.rank,
            x.seat,
            x.mean_a8,
            x.mean_a8_change_pct.map(|v| format!("{v:+.1} % vs stock")).unwrap_or_else(|| "baseline".into()),
            x.at_or_above_eav,
            x.operators,
            x.at_or_above_elv,
            x.mean_dzd,
            x.max_dzd,
            x.ruled_out_by_shocks
        );
    }
    let _ = writeln!(
        s,
        "shocks (ISO 2631-5:2018, seat top, tasks combined by Formula (5)): D_zd m/s^2, S_d MPa, R factor; ruled out when R >= {} (ISO 2631-5:2004 Annex C high probability); * = {}",
        wbv::metrics::iso2631_5::R_RULE_OUT,
        wbv::metrics::iso2631_5::INDICATIVE
    );
    s
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let fleet = Fleet::from_file(&args.fleet)?;
    let result = run_with_report(
        &fleet,
        &args.eval,
        args.out.report.as_deref(),
        &format!("wbv fleet: {}", args.fleet.display()),
    )?;
    if let Some(dir) = &args.out.report {
        eprintln!("report: {}", dir.join("index.html").display());
    }
    let text = match args.out.format {
        Format::Table => fleet_table(&result),
        Format::Json => wbv::report::to_json(&result)?,
        Format::Csv => wbv::report::fleet_operators_csv(&result),
    };
    emit(args.out.output.as_deref(), &text)
}
