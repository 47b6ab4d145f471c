//! `wbv analyze`: ISO 2631-1 evaluation of one acceleration log.

use super::common::cli_error;
use super::common::{emit, progress_bar, with_progress, Format};
use anyhow::Context;
use std::path::PathBuf;
use wbv::analysis::{AnalysisOptions, Method};
use wbv::metrics::RunningMethod;
use wbv::signal::{ColumnSpec, CsvOptions, CsvSource, Delimiter, TimeUnit, Units};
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
    /// Interpolate irregular time stamps onto a uniform grid (at --rate, or the mean rate); every gap filled is listed in the notes.
    #[arg(long)]
    pub resample: bool,
    /// Column delimiter: comma, semicolon, tab, pipe or whitespace (default: detected).
    #[arg(long, value_name = "DELIM")]
    pub delimiter: Option<Delimiter>,
    /// Units of a numeric time column: s, ms, us, ns (default: from the header, else s).
    #[arg(long, value_name = "UNITS")]
    pub time_units: Option<TimeUnit>,
    /// Skip the check of the units against gravity (mean |a| of about 1 g).
    #[arg(long)]
    pub no_unit_check: bool,
    /// Plausibility bound of |acceleration| with its unit, e.g. 50g or 500m/s2 (default 50g); a sample beyond it is an error.
    #[arg(long, value_name = "ACCEL")]
    pub max_accel: Option<String>,
}

impl ReadArgs {
    /// Library options for the CSV reader.
    pub fn csv_options(&self) -> anyhow::Result<CsvOptions> {
        let max_accel_m_s2 = match &self.max_accel {
            None => None,
            Some(s) => Some(parse_accel(s)?),
        };
        Ok(CsvOptions {
            rate: self.rate,
            axes: [self.x.clone(), self.y.clone(), self.z.clone()],
            units: self.units,
            time_column: self.time.clone(),
            time_units: self.time_units,
            ignore_time: self.no_time,
            delimiter: self.delimiter,
            resample: self.resample,
            no_unit_check: self.no_unit_check,
            max_accel_m_s2,
            block_len: None,
        })
    }
}

/// `50g`, `490m/s2`, `490 m/s^2`: an acceleration with its unit, in m/s^2.
fn parse_accel(s: &str) -> anyhow::Result<f64> {
    let t = s.trim().replace(',', ".");
    let split = t
        .find(|c: char| {
            !(c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-')
        })
        .unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let v: f64 = num
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite() && *v > 0.0)
        .with_context(|| {
            format!("--max-accel `{s}`: expected a positive number with a unit, e.g. 50g")
        })?;
    if unit.trim().is_empty() {
        anyhow::bail!("--max-accel `{s}`: give the unit, e.g. {v}g or {v}m/s2");
    }
    let u: Units = unit
        .parse()
        .with_context(|| format!("in --max-accel `{s}`"))?;
    Ok(v * u.to_m_s2())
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
  wbv analyze a.csv b.txt logs/ --rate 500 --format json    (one result per file, in parallel)
  cat log.txt | wbv analyze - --rate 500
  wbv analyze field.csv --units g --exposure-time 4h --report field-report/   (HTML + PDF)")]
pub struct Args {
    /// Text logs (or directories of them, or `-` for stdin): optional header row, optional time column, axis columns.
    #[arg(required = true, num_args = 1..)]
    pub input: Vec<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
    #[command(flatten)]
    pub eval: EvalArgs,
    /// Daily exposure duration with its unit: 8h, 2.5h, 6,5h, 150min, 28800s, 6:30 (a bare number is refused).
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

/// Open a log with the reader flags; `-` reads standard input.
pub fn open_log(path: &std::path::Path, read: &ReadArgs) -> anyhow::Result<CsvSource> {
    let opts = read.csv_options()?;
    let r = if path.as_os_str() == "-" {
        CsvSource::from_reader(
            std::path::Path::new("<stdin>"),
            Box::new(std::io::stdin()),
            &opts,
        )
    } else {
        CsvSource::open(path, &opts)
    };
    r.map_err(cli_error)
}

/// Analyse one log path with the given flags (shared with `daily`).
pub fn analyze_path(
    path: &std::path::Path,
    read: &ReadArgs,
    opts: &AnalysisOptions,
) -> anyhow::Result<wbv::analysis::Analysis> {
    let mut src = open_log(path, read)?;
    let pb = progress_bar(None, &path.display().to_string());
    with_progress(&pb, |cb| wbv::analysis::analyze_csv(&mut src, opts, Some(cb)))
        .map_err(cli_error)
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let exposure_s = wbv::exposure::parse_duration(&args.exposure_time)?;
    let mut opts = args.eval.options(exposure_s)?;
    opts.spectrum = args.spectrum;
    let render = |a: &wbv::analysis::Analysis| -> anyhow::Result<String> {
        Ok(match args.format {
            Format::Table => wbv::report::analysis_table(a),
            Format::Json => wbv::report::to_json(a)?,
            Format::Csv => wbv::report::analysis_csv(a)?,
        })
    };
    let single = args.input.len() == 1 && !args.input[0].is_dir();
    if let Some(dir) = &args.report {
        if !single || args.input[0].as_os_str() == "-" {
            anyhow::bail!("--report takes one log file (for several operations use `wbv daily ... --report` or `wbv assess`)");
        }
        let input = &args.input[0];
        let spec = wbv::assess::file::OperationSpec::log(
            &input.display().to_string(),
            input,
            args.read.csv_options()?,
            exposure_s,
        );
        super::assess::quick_report(dir, vec![spec], &args.eval, "wbv analyze")?;
    }
    if single {
        let a = analyze_path(&args.input[0], &args.read, &opts)?;
        return emit(args.output.as_deref(), &render(&a)?);
    }
    let mut paths = Vec::new();
    for p in &args.input {
        if p.as_os_str() == "-" {
            anyhow::bail!("`-` (stdin) can only be analysed on its own");
        }
        if p.is_dir() {
            let found = wbv::signal::log_files_in(p).map_err(cli_error)?;
            if found.is_empty() {
                anyhow::bail!(
                    "{}: no log files (*.csv, *.txt, *.tsv, *.dat, *.log)",
                    p.display()
                );
            }
            paths.extend(found);
        } else {
            paths.push(p.clone());
        }
    }
    let csv = args.read.csv_options()?;
    let results = wbv::analysis::analyze_logs(&paths, &csv, &opts);
    let failed = results.iter().filter(|r| r.is_err()).count();
    let text = match args.format {
        Format::Json => {
            let items: Vec<serde_json::Value> = paths
                .iter()
                .zip(&results)
                .map(|(p, r)| match r {
                    Ok(a) => serde_json::to_value(a).map_err(anyhow::Error::from),
                    Err(e) => Ok(serde_json::json!({
                        "input": {"path": p.display().to_string()},
                        "error": e.render(&super::common::cli_fix),
                    })),
                })
                .collect::<anyhow::Result<_>>()?;
            serde_json::to_string_pretty(&items)? + "\n"
        }
        Format::Table | Format::Csv => {
            let mut out = String::new();
            for (p, r) in paths.iter().zip(&results) {
                if args.format == Format::Csv {
                    out.push_str(&format!("# file: {}\n", p.display()));
                } else {
                    out.push_str(&format!("== {}\n", p.display()));
                }
                match r {
                    Ok(a) => out.push_str(&render(a)?),
                    Err(e) => out.push_str(&format!(
                        "{}error: {}\n",
                        if args.format == Format::Csv { "# " } else { "" },
                        e.render(&super::common::cli_fix)
                    )),
                }
                out.push('\n');
            }
            out
        }
    };
    emit(args.output.as_deref(), &text)?;
    if failed > 0 {
        anyhow::bail!(
            "{failed} of {} logs failed (reported in place)",
            paths.len()
        );
    }
    Ok(())
}
