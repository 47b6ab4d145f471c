//! `wbv fleet --plan | --task N | --from-results DIR`: the fleet as map/reduce
//! for batch engines (Slurm/Kubernetes array jobs, see docs/scale.md), and
//! fleet files whose tasks give a stored `result`.

use super::analyze::EvalArgs;
use super::common::{emit, progress_bar, with_progress, Format};
use anyhow::Context;
use std::path::PathBuf;
use wbv::fleet::Fleet;
use wbv::fleet_batch;

/// Map/reduce flags of `wbv fleet`.
#[derive(Debug, Clone, clap::Args)]
pub struct BatchArgs {
    /// List the map jobs (one per task of a machine somebody drives): index, machine, task, hours, masses.
    #[arg(long, conflicts_with_all = ["task", "from_results"])]
    pub plan: bool,
    /// Map: run only job N (0-based, see --plan) and write its result as JSON (for --from-results).
    #[arg(long, value_name = "N", conflicts_with = "from_results")]
    pub task: Option<usize>,
    /// Reduce: operators' days and the summary from DIR/task-N.json of every job, without simulating.
    #[arg(long, value_name = "DIR")]
    pub from_results: Option<PathBuf>,
}

impl BatchArgs {
    /// Whether one of the flags was given.
    pub fn active(&self) -> bool {
        self.plan || self.task.is_some() || self.from_results.is_some()
    }
}

/// Run the batch modes, or a fleet with stored task results.
pub fn run(
    fleet: &Fleet,
    batch: &BatchArgs,
    eval: &EvalArgs,
    report: Option<&std::path::Path>,
    format: Format,
    output: Option<&std::path::Path>,
) -> anyhow::Result<()> {
    if report.is_some() {
        anyhow::bail!(
            "--report needs the simulated signals: run `wbv fleet` without --plan/--task/--from-results \
             and without stored task results"
        );
    }
    let analysis = eval.options(8.0 * 3600.0)?;
    if batch.plan {
        let jobs = fleet_batch::plan(fleet);
        let text = match format {
            Format::Json => wbv::report::to_json(&jobs)?,
            Format::Table => wbv::report::fleet_plan_table(&jobs),
            Format::Csv => wbv::report::fleet_plan_csv(&jobs)?,
        };
        return emit(output, &text);
    }
    if let Some(n) = batch.task {
        let pb = progress_bar(None, &format!("task {n}"));
        let outcome = with_progress(&pb, |cb| {
            fleet_batch::run_planned(fleet, n, &analysis, Some(cb))
        })?;
        return emit(output, &wbv::report::to_json(&outcome)?);
    }
    let (result, json) = match &batch.from_results {
        Some(dir) => fleet_batch::reduce_dir(fleet, dir, analysis.limits)?,
        None => {
            let pb = progress_bar(None, "fleet");
            let on_task = |m: &str, t: &str| {
                if let Some(pb) = &pb {
                    pb.set_message(format!("{m}: {t}"));
                }
            };
            with_progress(&pb, |cb| {
                fleet_batch::run_with_stored(fleet, &analysis, &on_task, Some(cb))
            })?
        }
    };
    let text = match format {
        Format::Table => wbv::report::fleet_table(&result),
        Format::Json => {
            let mut s = serde_json::to_string_pretty(&json).context("serialising JSON")?;
            s.push('\n');
            s
        }
        Format::Csv => wbv::report::fleet_operators_csv(&result)?,
    };
    emit(output, &text)
}
