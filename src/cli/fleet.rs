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
[[operators]] (name, mass_kg, machine). See examples/fleet.toml. A log is a path or a
table with the reader options of `wbv analyze`:
  log = { path = \"cab.txt\", rate_hz = 500, units = \"g\", z = \"-acc_z\", delimiter = \"whitespace\" }
(keys path, rate_hz, units, x, y, z, time, time_units, no_time, resample, delimiter,
no_unit_check, max_accel_m_s2). Every log is opened and its rate checked before any
task is simulated.

Examples:
  wbv fleet examples/fleet.toml
  wbv fleet examples/fleet.toml --report fleet-report/ --format json -o fleet.json

Map/reduce on a batch engine (docs/scale.md): --plan lists the jobs, --task N runs one
and writes its JSON, --from-results DIR reduces DIR/task-N.json without simulating:
  wbv fleet fleet.toml --plan
  wbv fleet fleet.toml --task 3 -o results/task-3.json
  wbv fleet fleet.toml --from-results results/ --format json -o fleet.json
A task may also give `result = \"task.json\"` (a stored --task output) instead of simulating."
)]
pub struct Args {
    /// Fleet description (TOML).
    pub fleet: PathBuf,
    #[command(flatten)]
    pub eval: EvalArgs,
    #[command(flatten)]
    pub out: ReportArgs,
    #[command(flatten)]
    pub batch: super::fleet_batch::BatchArgs,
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
    if args.batch.active() || wbv::fleet_batch::has_stored(&fleet) {
        return super::fleet_batch::run(
            &fleet,
            &args.batch,
            &args.eval,
            args.out.report.as_deref(),
            args.out.format,
            args.out.output.as_deref(),
        );
    }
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
