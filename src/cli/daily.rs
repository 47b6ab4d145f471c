//! `wbv daily`: combine the operations of one working day.

use super::analyze::{analyze_path, EvalArgs, ReadArgs};
use super::common::{emit, Format};
use anyhow::Context;
use std::path::PathBuf;
use wbv::analysis::Analysis;
use wbv::exposure::{self, CombinationRule};

/// Arguments of `wbv daily`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Each OPERATION is PATH=DURATION: a CSV log (analysed with the flags below) or the JSON
of a previous `wbv analyze --format json`, and how long that operation lasts in the day.

Examples:
  wbv daily ploughing.csv=5h transport.csv=2.5h
  wbv daily field.json=4h road.json=150min --format json -o day.json
  wbv daily a.csv=3h b.csv=4h --rule dominant-per-operation"
)]
pub struct Args {
    /// Operations as PATH=DURATION, the duration with its unit (8h, 2.5h, 150min, 28800s, 6:30).
    #[arg(required = true, value_name = "OPERATION")]
    pub operations: Vec<String>,
    #[command(flatten)]
    pub read: ReadArgs,
    #[command(flatten)]
    pub eval: EvalArgs,
    /// Combination rule: per-axis then highest axis (2002/44/EC, CVWR), or dominant axis per operation.
    #[arg(long, value_enum, default_value_t = CombinationRule::PerAxis)]
    pub rule: CombinationRule,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the report to PATH (atomically) instead of stdout.
    #[arg(short, long, value_name = "PATH")]
    pub output: Option<PathBuf>,
}

fn load_operation(spec: &str, args: &Args) -> anyhow::Result<wbv::exposure::Operation> {
    let (path, dur) = spec.rsplit_once('=').with_context(|| {
        format!("operation `{spec}`: expected PATH=DURATION, e.g. field.csv=4h")
    })?;
    let duration_s =
        exposure::parse_duration(dur).with_context(|| format!("operation `{spec}`"))?;
    let path = PathBuf::from(path);
    let analysis: Analysis = if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
    {
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        serde_json::from_str(&text).with_context(|| {
            format!(
                "{}: not the JSON of `wbv analyze --format json`",
                path.display()
            )
        })?
    } else {
        let opts = args.eval.options(duration_s)?;
        analyze_path(&path, &args.read, &opts)?
    };
    Ok(analysis.operation(&path.display().to_string(), duration_s))
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let ops = args
        .operations
        .iter()
        .map(|s| load_operation(s, &args))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let limits = args.eval.options(8.0 * 3600.0)?.limits;
    let day = exposure::daily(&ops, args.rule, limits)?;
    let text = match args.format {
        Format::Json => wbv::report::to_json(&day)?,
        Format::Table => wbv::report::daily_table(&day),
        Format::Csv => wbv::report::daily_csv(&day)?,
    };
    emit(args.output.as_deref(), &text)
}
