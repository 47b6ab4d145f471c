//! `wbv fleet FLEET.toml`: every operator x machine x seat option over a shift.

use super::analyze::EvalArgs;
use super::common::{emit, progress_bar, with_progress, Format, ReportArgs};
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
    let result = with_progress(&pb, |cb| {
        run_fleet(fleet, &analysis, report.is_some(), &on_task, Some(cb))
    })?;
    if let Some(dir) = report {
        wbv::report::html::write_fleet_report(dir, &result, title)?;
    }
    Ok(result)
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
        Format::Table => wbv::report::fleet_table(&result),
        Format::Json => wbv::report::to_json(&result)?,
        Format::Csv => wbv::report::fleet_operators_csv(&result)?,
    };
    emit(args.out.output.as_deref(), &text)
}
