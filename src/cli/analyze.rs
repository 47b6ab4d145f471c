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
  wbv analyze quad-bike.csv --shocks --sex female --start-age 25 --years 30 --days-per-year 200
  wbv analyze ferry.csv --msdv --exposure-time 2h
  wbv analyze seat.csv --comfort --comfort-with seat-back=back.csv --comfort-with feet=floor.csv")]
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
    #[command(flatten)]
    pub shocks: ShockArgs,
    /// Motion sickness dose value MSDV_z with Wf (ISO 2631-1 Annex D) and the
    /// percentage who may vomit (K_m = 1/3), for the exposure time.
    #[arg(long)]
    pub msdv: bool,
    /// Comfort (ISO 2631-1 8.2): vector sum with the comfort factors and the
    /// Annex C reactions. The log is taken as measured at POINT: seat-surface
    /// (default), seat-back (Wc, Wd, Wd; k 0.8, 0.5, 0.4), feet (Wk; k 0.25,
    /// 0.25, 0.4) or floor (standing); the point's weightings are applied.
    #[arg(long, value_name = "POINT", num_args = 0..=1, default_missing_value = "seat-surface")]
    pub comfort: Option<wbv::metrics::comfort::Point>,
    /// With --comfort: another point measured in its own log, POINT=FILE
    /// (same reader flags); the overall value is the root-sum-square (8.2.3). Repeatable.
    #[arg(long, value_name = "POINT=FILE", requires = "comfort")]
    pub comfort_with: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the report to PATH (atomically) instead of stdout.
    #[arg(short, long, value_name = "PATH")]
    pub output: Option<PathBuf>,
}

/// ISO 2631-5:2018 flags (`--shocks` and its Annex C scenario).
#[derive(Debug, Clone, clap::Args)]
pub struct ShockArgs {
    /// ISO 2631-5:2018 on z: Clause 5 dose D_z (axes.z.iso2631_5) and the
    /// daily D_zd, S_d, R factor and probability of Annex C (exposure.iso2631_5).
    #[arg(long)]
    pub shocks: bool,
    /// Annex C reference occupant: male (m_z 0.029) or female (m_z 0.025).
    #[arg(long, value_name = "SEX", default_value = "male")]
    pub sex: wbv::metrics::iso2631_5::Sex,
    /// Annex C: age at the start of exposure, years.
    #[arg(long, value_name = "YEARS", default_value_t = 20.0)]
    pub start_age: f64,
    /// Annex C: years of exposure.
    #[arg(long, value_name = "N", default_value_t = 20)]
    pub years: u32,
    /// Annex C: exposure days per year.
    #[arg(long, value_name = "DAYS", default_value_t = 120.0)]
    pub days_per_year: f64,
}

impl ShockArgs {
    /// The Annex C scenario when `--shocks` is given.
    pub fn annex_c(&self) -> Option<wbv::metrics::iso2631_5::AnnexC> {
        self.shocks.then(|| wbv::metrics::iso2631_5::AnnexC {
            start_age: self.start_age,
            years: self.years,
            days_per_year: self.days_per_year,
            ..wbv::metrics::iso2631_5::AnnexC::for_sex(self.sex)
        })
    }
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
    opts.shocks = args.shocks.annex_c();
    opts.msdv = args.msdv;
    opts.comfort = args.comfort;
    if let Some(p) = args.comfort {
        comfort_weightings(&mut opts, p, args.eval.weighting.is_some())?;
    }
    let mut a = analyze_path(&args.input, &args.read, &opts)?;
    if let (Some(p), false) = (args.comfort, args.comfort_with.is_empty()) {
        let mut points = vec![(p, comfort_aw(&a))];
        for spec in &args.comfort_with {
            let (name, file) = spec
                .split_once('=')
                .with_context(|| format!("--comfort-with: expected POINT=FILE, got `{spec}`"))?;
            let point: wbv::metrics::comfort::Point = name.parse()?;
            let mut o = args.eval.options(exposure_s)?;
            o.weightings = point.weightings();
            let other = analyze_path(std::path::Path::new(file), &args.read, &o)
                .with_context(|| format!("--comfort-with {spec}"))?;
            points.push((point, comfort_aw(&other)));
        }
        a.comfort = Some(wbv::metrics::comfort::Comfort::from_points(&points));
    }
    if let Some(p) = args.comfort {
        if p.weightings() != AnalysisOptions::default().weightings {
            a.input.notes.push(format!(
                "log weighted as the {} comfort point (ISO 2631-1 8.2.2.2); the A(8)/VDV health values assume a seat surface or floor",
                p.name()
            ));
        }
    }
    let text = match args.format {
        Format::Table => wbv::report::analysis_table(&a),
        Format::Json => wbv::report::to_json(&a)?,
        Format::Csv => wbv::report::analysis_csv(&a),
    };
    emit(args.output.as_deref(), &text)
}

/// The point's weightings for `--comfort` (an explicit `--weighting` must agree).
fn comfort_weightings(
    opts: &mut AnalysisOptions,
    point: wbv::metrics::comfort::Point,
    explicit: bool,
) -> anyhow::Result<()> {
    let w = point.weightings();
    if explicit && opts.weightings != w {
        anyhow::bail!(
            "--comfort {}: ISO 2631-1 8.2.2.2 weights this point with {}, {}, {} (x, y, z); drop --weighting or make it agree",
            point.name(),
            w[0],
            w[1],
            w[2]
        );
    }
    opts.weightings = w;
    Ok(())
}

/// Weighted r.m.s. per axis of an analysis (for a comfort point).
fn comfort_aw(a: &wbv::analysis::Analysis) -> [Option<f64>; 3] {
    wbv::signal::Axis::ALL.map(|ax| a.axis(ax).map(|r| r.metrics.aw))
}
