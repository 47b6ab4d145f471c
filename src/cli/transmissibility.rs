//! `wbv transmissibility`: steady-state seat transmissibility sweep (paper
//! eq. (5), Table A1 frequencies by default). Builds library objects and
//! renders library results; no numerics here.

use super::common::{emit, stderr_is_tty, Format, OutPath};
use anyhow::Context;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use wbv::seat::{Preload, QzsForm, SeatModel};
use wbv::sim::{self, Curve, Method};

/// Solution method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Time-domain RK4 with stick-slip friction and end stops.
    Numerical,
    /// Closed form / harmonic balance (eq. (3)); requires --no-friction.
    Analytical,
}

/// Oblique-spring force law for QZS stages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FormArg {
    /// Exact geometry, eq. (1).
    Exact,
    /// Taylor/cubic form, eq. (3).
    Cubic,
}

/// Arguments of `wbv transmissibility`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:
  wbv transmissibility --seat qzs-cushion
  wbv transmissibility --seat qzs --no-friction --format json -o qzs.json
  wbv transmissibility --seat universal --amplitude-mm 2.5,5 --plot fig9.svg
  wbv transmissibility --seat qzs --masses 65,81.9,95 --fixed-preload --format csv
  wbv transmissibility --seat qzs-cushion --no-friction --method analytical --freqs 0.5:3:0.05
  wbv transmissibility --seat qzs --cushion-zeta 0.15 --plot fig14.svg
  wbv transmissibility --seat my-seat.toml --freqs 1,2,4,8")]
pub struct Args {
    /// Seat preset (universal, qzs-cushion, stock-foam, qzs, damped-qzs) or a TOML file.
    #[arg(long, default_value = "qzs")]
    pub seat: String,
    /// Base displacement amplitude(s) in mm, comma-separated (Table A1: 2.5 and 5).
    #[arg(long = "amplitude-mm", value_delimiter = ',', default_value = "2.5")]
    pub amplitude_mm: Vec<f64>,
    /// Operator mass(es) in kg, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "81.9")]
    pub masses: Vec<f64>,
    /// Frequencies in Hz: `0.5,1,2` or `LO:HI:STEP` (default: Table A1, 0.5-9 Hz).
    #[arg(long)]
    pub freqs: Option<String>,
    /// Disable friction in every stage.
    #[arg(long)]
    pub no_friction: bool,
    /// Keep the preload tuned for the reference mass (81.9 kg) instead of re-tuning per mass.
    #[arg(long)]
    pub fixed_preload: bool,
    /// Solution method.
    #[arg(long, value_enum, default_value_t = MethodArg::Numerical)]
    pub method: MethodArg,
    /// Force law of QZS stages for the numerical method (default: as in the model).
    #[arg(long, value_enum)]
    pub qzs_form: Option<FormArg>,
    /// Override the suspension moving mass m2 in kg (2DOF models).
    #[arg(long)]
    pub m2_kg: Option<f64>,
    /// Override the cushion damping ratio (QZS: referred to k_v), e.g. for paper Fig. 14.
    #[arg(long)]
    pub cushion_zeta: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the report to PATH (atomically) instead of stdout.
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Also draw the curves to an SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

fn load_seat(spec: &str) -> anyhow::Result<SeatModel> {
    let p = Path::new(spec);
    if spec.contains('@') {
        // CUSHION@SEAT retrofit (wbv::seat::retrofit)
        SeatModel::resolve(spec, Path::new(""))
            .with_context(|| format!("loading seat model {spec}"))
    } else if spec.ends_with(".toml") || p.exists() {
        SeatModel::from_toml_file(p).with_context(|| format!("loading seat model {spec}"))
    } else {
        Ok(SeatModel::preset(spec)?)
    }
}

/// Run `wbv transmissibility`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mut model = load_seat(&args.seat)?.with_friction(!args.no_friction);
    if let Some(f) = args.qzs_form {
        model = model.with_qzs_form(match f {
            FormArg::Exact => QzsForm::Exact,
            FormArg::Cubic => QzsForm::Cubic,
        });
    }
    if let Some(m2) = args.m2_kg {
        model = model.with_suspension_mass(m2)?;
    }
    if let Some(z) = args.cushion_zeta {
        model = model.with_cushion_damping_ratio(z)?;
    }
    let freqs = match &args.freqs {
        Some(s) => sim::parse_freqs(s)?,
        None => sim::TABLE_A1_FREQS_HZ.to_vec(),
    };
    let preload = if args.fixed_preload {
        Preload::Fixed
    } else {
        Preload::Tuned
    };
    let method = match args.method {
        MethodArg::Numerical => Method::Numerical,
        MethodArg::Analytical => Method::Analytical,
    };
    let mut curves = Vec::new();
    let total = args.masses.len() * args.amplitude_mm.len();
    let progress = stderr_is_tty() && total > 1;
    for &mass in &args.masses {
        for &amp in &args.amplitude_mm {
            if progress {
                eprint!("\rsweep {}/{total}", curves.len() + 1);
            }
            let c = sim::transmissibility(&model, mass, preload, amp * 1e-3, &freqs, method)
                .with_context(|| {
                    format!("sweeping seat `{}` at {mass} kg, {amp} mm", model.name())
                })?;
            curves.push(c);
        }
    }
    if progress {
        eprintln!();
    }
    let text = match args.format {
        Format::Json => {
            let mut s = serde_json::to_string_pretty(&serde_json::json!({ "curves": curves }))?;
            s.push('\n');
            s
        }
        Format::Csv => render_csv(&curves),
        Format::Table => render_table(&curves),
    };
    let out: OutPath = args.output;
    emit(out.as_deref(), &text)?;
    if let Some(p) = &args.plot {
        let title = format!("Transmissibility: {}", model.name());
        let svg = wbv::sim::plot::curves_svg(&curves, &title)?;
        wbv::output::atomic_write_bytes(p, svg.as_bytes())
            .with_context(|| format!("writing plot {}", p.display()))?;
    }
    Ok(())
}

fn opt(v: Option<f64>, prec: usize) -> String {
    v.map(|x| format!("{x:.prec$}"))
        .unwrap_or_else(|| "-".into())
}

fn render_table(curves: &[Curve]) -> String {
    let mut s = String::new();
    for c in curves {
        let _ = writeln!(
            s,
            "seat {}  mass {} kg  amplitude {} mm  friction {}  preload {:?}  method {:?}",
            c.seat,
            c.mass_kg,
            c.amplitude_m * 1e3,
            if c.friction { "on" } else { "off" },
            c.preload,
            c.method
        );
        let _ = writeln!(
            s,
            "{:>8} {:>10} {:>10} {:>8} {:>8}",
            "freq_hz", "tr", "tr_m2", "impacts", "stuck"
        );
        for p in &c.points {
            let _ = writeln!(
                s,
                "{:>8.2} {:>10.4} {:>10} {:>8} {:>8}",
                p.freq_hz,
                p.tr,
                opt(p.tr_m2, 4),
                p.impacts,
                opt(p.stuck_fraction, 2)
            );
        }
        let sm = &c.summary;
        let bands: Vec<String> = sm
            .attenuation_bands_hz
            .iter()
            .map(|b| format!("{:.2}-{:.2}", b[0], b[1]))
            .collect();
        let _ = writeln!(
            s,
            "resonance {:.2} Hz  peak {:.3}  cut-off {} Hz  attenuation bands [{}] Hz  end-stop impacts {}",
            sm.resonance_hz,
            sm.peak_tr,
            opt(sm.cutoff_hz, 3),
            bands.join(", "),
            sm.endstop_impacts
        );
        if !sm.multivalued_hz.is_empty() {
            let r: Vec<String> = sm
                .multivalued_hz
                .iter()
                .map(|b| format!("{:.3}-{:.3}", b[0], b[1]))
                .collect();
            let _ = writeln!(
                s,
                "multi-valued (jump-up to jump-down) [{}] Hz",
                r.join(", ")
            );
        }
        if sm.endstop_impacts > 0 {
            let _ = writeln!(
                s,
                "WARNING: the seat hits its end stops at this excitation ({} impacts in the measured cycles)",
                sm.endstop_impacts
            );
        }
        s.push('\n');
    }
    s
}

fn render_csv(curves: &[Curve]) -> String {
    let mut s = String::from(
        "seat,mass_kg,amplitude_m,friction,preload,method,freq_hz,tr,tr_m2,impacts,stuck_fraction\n",
    );
    for c in curves {
        for p in &c.points {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{}",
                c.seat,
                c.mass_kg,
                c.amplitude_m,
                c.friction,
                match c.preload {
                    Preload::Tuned => "tuned",
                    Preload::Fixed => "fixed",
                },
                match c.method {
                    Method::Numerical => "numerical",
                    Method::Analytical => "analytical",
                },
                p.freq_hz,
                p.tr,
                p.tr_m2.map(|v| v.to_string()).unwrap_or_default(),
                p.impacts,
                p.stuck_fraction.map(|v| v.to_string()).unwrap_or_default()
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct T {
        #[command(flatten)]
        a: Args,
    }

    #[test]
    fn parses_flags() {
        let t = T::parse_from([
            "t",
            "--seat",
            "universal",
            "--amplitude-mm",
            "2.5,5",
            "--masses",
            "65,81.9",
            "--no-friction",
            "--fixed-preload",
            "--method",
            "analytical",
            "--format",
            "json",
            "-o",
            "x.json",
        ]);
        assert_eq!(t.a.amplitude_mm, vec![2.5, 5.0]);
        assert_eq!(t.a.masses, vec![65.0, 81.9]);
        assert!(t.a.no_friction && t.a.fixed_preload);
        assert_eq!(t.a.method, MethodArg::Analytical);
        assert_eq!(t.a.format, Format::Json);
    }

    #[test]
    fn defaults() {
        let t = T::parse_from(["t"]);
        assert_eq!(t.a.seat, "qzs");
        assert_eq!(t.a.amplitude_mm, vec![2.5]);
        assert_eq!(t.a.method, MethodArg::Numerical);
    }
}
