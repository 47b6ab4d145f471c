//! `wbv analyze`: ISO 2631-1 evaluation of one acceleration log.

use super::common::{emit, progress_bar, with_progress, Format};
use anyhow::Context;
use std::path::PathBuf;
use wbv::analysis::{analyze_source_threaded, AnalysisOptions, Method};
use wbv::metrics::RunningMethod;
use wbv::signal::{ColumnSpec, CsvOptions, CsvSource, Units};
use wbv::weighting::Weighting;

/// Flags that say how to read a log (shared by `analyze`, `daily`, `compare`).
#[derive(Debug, Clone, clap::Args)]
pub struct ReadArgs {
    /// Sample rate in Hz (required without a time column; must agree with it otherwise).
    #[arg(long, value_name = "HZ")]
    pub rate: Option<f64>,
    /// x (fore-aft) column: header name or 1-based index; a leading '-' flips the sign.
    #[arg(long, value_name = "COL", allow_hyphen_values = true)]
    pub x: Option<ColumnSpec>,
    /// y (lateral) column.
    #[arg(long, value_name = "COL", allow_hyphen_values = true)]
    pub y: Option<ColumnSpec>,
    /// z (vertical) column.
    #[arg(long, value_name = "COL", allow_hyphen_values = true)]
    pub z: Option<ColumnSpec>,
    /// Time column (seconds); default: a column named time, t, time_s, timestamp.
    #[arg(long, value_name = "COL")]
    pub time: Option<ColumnSpec>,
    /// Ignore any time column and use --rate.
    #[arg(long)]
    pub no_time: bool,
    /// Units of the axis columns: m/s2, g (9.80665 m/s^2) or mm/s2 (default: from the header, else m/s2).
    #[arg(long, value_name = "UNITS")]
    pub units: Option<Units>,
    /// Interpolate irregular time stamps onto a uniform grid (at --rate, or the mean rate).
    #[arg(long)]
    pub resample: bool,
}

impl ReadArgs {
    /// Library options for the CSV reader.
    pub fn csv_options(&self) -> CsvOptions {
        CsvOptions {
            rate: self.rate,
            axes: [self.x.clone(), self.y.clone(), self.z.clone()],
            units: self.units,
            time_column: self.time.clone(),
            ignore_time: self.no_time,
            resample: self.resample,
            block_len: None,
        }
    }
}

/// Flags of the evaluation itself (shared by `analyze`, `daily`, `compare`).
#[derive(Debug, Clone, clap::Args)]
pub struct EvalArgs {
    /// Override weightings per axis, e.g. `z=wk,x=wd,y=wd` (default seated health: x,y Wd; z Wk).
    #[arg(long, value_name = "AXIS=W,...")]
    pub weighting: Option<String>,
    /// Override multiplying factors k per axis, e.g. `x=1,y=1` (default health: 1.4, 1.4, 1).
    #[arg(long, value_name = "AXIS=K,...")]
    pub k: Option<String>,
    /// Weighting method: streaming IIR (default) or exact FFT (record held in memory).
    #[arg(long, value_enum, default_value_t = Method::Iir)]
    pub method: Method,
    /// Running r.m.s. integration time tau for MTVV, s (ISO 2631-1 6.3.1).
    #[arg(long, value_name = "S", default_value_t = 1.0)]
    pub tau: f64,
    /// Running r.m.s. for MTVV: linear (eq. 2) or exponential (eq. 3).
    #[arg(long, value_enum, default_value_t = RunningArg::Linear)]
    pub running: RunningArg,
}

/// Running r.m.s. choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RunningArg {
    Linear,
    Exponential,
}

impl EvalArgs {
    /// Library options (exposure time set by the caller).
    pub fn options(&self, exposure_s: f64) -> anyhow::Result<AnalysisOptions> {
        let mut o = AnalysisOptions {
            method: self.method,
            tau_s: self.tau,
            running: match self.running {
                RunningArg::Linear => RunningMethod::Linear,
                RunningArg::Exponential => RunningMethod::Exponential,
            },
            exposure_s,
            ..Default::default()
        };
        if let Some(w) = &self.weighting {
            for (axis, v) in parse_axis_map(w, "--weighting")? {
                o.weightings[axis] = v
                    .parse::<Weighting>()
                    .with_context(|| format!("in --weighting `{w}`"))?;
            }
        }
        if let Some(k) = &self.k {
            for (axis, v) in parse_axis_map(k, "--k")? {
                let kv: f64 = v
                    .parse()
                    .ok()
                    .filter(|x: &f64| x.is_finite() && *x > 0.0)
                    .with_context(|| format!("--k: `{v}` is not a positive number"))?;
                o.k[axis] = kv;
            }
        }
        Ok(o)
    }
}

/// Parse `x=a,z=b` into (axis index, value) pairs.
pub fn parse_axis_map(s: &str, flag: &str) -> anyhow::Result<Vec<(usize, String)>> {
    s.split(',')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let (a, v) = p
                .split_once('=')
                .with_context(|| format!("{flag}: expected AXIS=VALUE, got `{p}`"))?;
            let axis: wbv::signal::Axis = a.parse().with_context(|| format!("in {flag}"))?;
            Ok((axis.index(), v.trim().to_string()))
        })
        .collect()
}

/// Arguments of `wbv analyze`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:
  wbv analyze profiles/logs/tractor-field.csv
  wbv analyze log.csv --rate 1000 --z acc_z --units g --exposure-time 5.5h --format json -o report.json
  wbv analyze seatpad.csv --z -4 --weighting z=wk --spectrum
  wbv analyze irregular.csv --resample --rate 500 --method fft
  wbv analyze field.csv --units g --exposure-time 4h --report field-report/   # HTML + PDF")]
pub struct Args {
    /// CSV log: header row, optional time column (s), axis columns.
    pub input: PathBuf,
    #[command(flatten)]
    pub read: ReadArgs,
    #[command(flatten)]
    pub eval: EvalArgs,
    /// Daily exposure duration: 8h, 2.5h, 150min or seconds.
    #[arg(long, value_name = "DURATION", default_value = "8h")]
    pub exposure_time: String,
    /// Also compute the 1/3-octave band spectrum 0.5-80 Hz (unweighted and weighted).
    #[arg(long)]
    pub spectrum: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the report to PATH (atomically) instead of stdout.
    #[arg(short, long, value_name = "PATH")]
    pub output: Option<PathBuf>,
    /// Also write the assessment report of this log (HTML, PDF, JSON, CSV; as `wbv assess`) into DIR.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
}

/// Open a log with the reader flags.
pub fn open_log(path: &std::path::Path, read: &ReadArgs) -> anyhow::Result<CsvSource> {
    CsvSource::open(path, &read.csv_options()).map_err(anyhow::Error::from)
}

/// Analyse one log path with the given flags (shared with `daily`).
pub fn analyze_path(
    path: &std::path::Path,
    read: &ReadArgs,
    opts: &AnalysisOptions,
) -> anyhow::Result<wbv::analysis::Analysis> {
    let mut src = open_log(path, read)?;
    let pb = progress_bar(None, &path.display().to_string());
    let mut a = with_progress(&pb, |cb| analyze_source_threaded(&mut src, opts, Some(cb)))?;
    a.input.notes.extend(src.reading_notes());
    Ok(a)
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let exposure_s = wbv::exposure::parse_duration(&args.exposure_time)?;
    let mut opts = args.eval.options(exposure_s)?;
    opts.spectrum = args.spectrum;
    let a = analyze_path(&args.input, &args.read, &opts)?;
    if let Some(dir) = &args.report {
        let name = args.input.display().to_string();
        let spec = wbv::assess::file::OperationSpec::log(
            &name,
            &args.input,
            args.read.csv_options(),
            exposure_s,
        );
        super::assess::quick_report(dir, vec![spec], &args.eval, "wbv analyze")?;
    }
    let text = match args.format {
        Format::Table => wbv::report::analysis_table(&a),
        Format::Json => wbv::report::to_json(&a)?,
        Format::Csv => wbv::report::analysis_csv(&a),
    };
    emit(args.output.as_deref(), &text)
}
