//! Retrofit comparison: one cab-floor record through every seat option for
//! every operator mass, evaluated per ISO 2631-1 and 2002/44/EC.
//!
//! One pass over the source: each block goes to the floor analysis and, in
//! parallel (rayon), to one job per (seat, mass). A job owns its simulator
//! ([`SeatSim`]), a DC-blocking high-pass, scratch buffers and a seat-top
//! [`AnalysisSink`], so memory is bounded by the block size times the number
//! of jobs and never by the record length. Results do not depend on the
//! thread count: each job is sequential in time and jobs are independent.
//!
//! The seat models are vertical. Seat-top x and y are taken from the floor
//! (stated in every result's notes); the daily A(8) is still the highest of
//! 1.4 a_wx, 1.4 a_wy and a_wz (2002/44/EC Annex B), so a cushion cannot lower
//! a daily value that a horizontal axis sets.
//!
//! SEAT value (ISO 10326-1:2016, 3.x "seat effective amplitude
//! transmissibility"): a_w of the seat-top z over a_w of the floor z, both Wk.

use crate::analysis::{Analysis, AnalysisOptions, AnalysisSink, Axis, AxisResult, InputInfo};
use crate::error::{Error, Result};
use crate::exposure::{Status, TimeTo};
use crate::metrics::iso2631_5::{AnnexC, ShockDose, ShockExposure, R_RULE_OUT};
use crate::seat::{Preload, SeatModel};
use crate::signal::{Block, Source};
use crate::sim::SeatSim;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

/// Name of the stock seat all others are compared against.
pub const STOCK_SEAT: &str = "stock-foam";

/// Corner of the DC-blocking high-pass applied to the floor z before the
/// seat models, Hz. The models take vibration about the static equilibrium;
/// a measured z carries gravity (and slow drift on a tilting machine). A
/// first-order high-pass at 0.05 Hz removes both and changes the amplitude at
/// 0.5 Hz, the lowest ISO 2631-1 band, by 0.5 %.
pub const DC_BLOCK_HZ: f64 = 0.05;

/// Default operator masses, kg: a spread over 55-105 kg (ISO 10326-1 seat
/// tests use a light 52-55 kg and a heavy 98 kg operator).
pub const DEFAULT_MASSES_KG: [f64; 7] = [55.0, 65.0, 75.0, 81.9, 85.0, 95.0, 105.0];

/// Options of a comparison.
#[derive(Debug, Clone)]
pub struct CompareOptions {
    /// Seat options (presets or files).
    pub seats: Vec<SeatModel>,
    /// Operator masses, kg.
    pub masses: Vec<f64>,
    /// Preload: tuned for each mass or fixed at the 81.9 kg setting.
    pub preload: Preload,
    /// Evaluation settings (weightings, k, exposure time, spectrum, history).
    pub analysis: AnalysisOptions,
}

/// First-order DC blocker y[n] = a (y[n-1] + x[n] - x[n-1]), primed so the
/// first sample gives zero output (no start transient from gravity).
#[derive(Debug, Clone)]
struct DcBlock {
    a: f64,
    x1: f64,
    y1: f64,
    primed: bool,
}

impl DcBlock {
    fn new(fs: f64, fc: f64) -> Self {
        let rc = 1.0 / (2.0 * std::f64::consts::PI * fc);
        let dt = 1.0 / fs;
        DcBlock {
            a: rc / (rc + dt),
            x1: 0.0,
            y1: 0.0,
            primed: false,
        }
    }

    fn process(&mut self, x: &[f64], out: &mut Vec<f64>) {
        out.clear();
        if !self.primed && !x.is_empty() {
            self.x1 = x[0];
            self.primed = true;
        }
        for &v in x {
            let y = self.a * (self.y1 + v - self.x1);
            self.x1 = v;
            self.y1 = y;
            out.push(y);
        }
    }
}

struct Job {
    seat: usize,
    mass_kg: f64,
    sim: SeatSim,
    dc: DcBlock,
    input: Vec<f64>,
    block: Block,
    sink: AnalysisSink,
}

impl Job {
    fn push(&mut self, floor: &Block) -> Result<()> {
        let z = &floor.channels[2];
        self.dc.process(z, &mut self.input);
        let out = &mut self.block.channels[2];
        out.clear();
        out.resize(self.input.len(), 0.0);
        self.sim.process_block(&self.input, out)?;
        self.block.start = floor.start;
        self.sink.push(&self.block);
        Ok(())
    }
}

/// A note on a comparison or one of its results. Serialised as its
/// [`Display`](std::fmt::Display) text.
#[derive(Debug, Clone, PartialEq)]
pub enum Note {
    /// Seat-top x and y are the floor's: the seat models are vertical.
    HorizontalFromFloor,
    /// A horizontal axis sets the daily A(8) of a seat result.
    HorizontalDominates { axis: Axis },
    /// The seat hit its end stops (counts per stage).
    EndStopImpacts {
        total: u64,
        cushion: u64,
        suspension: u64,
    },
    /// The floor z is high-passed before the seat models.
    DcBlock { corner_hz: f64 },
    /// The preload setting of the comparison.
    Preload(Preload),
    /// On the floor a horizontal axis sets the daily A(8).
    FloorHorizontalDominates { axis: Axis, a8: f64 },
}

impl std::fmt::Display for Note {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Note::HorizontalFromFloor => f.write_str(
                "seat-top x and y are the floor x and y: the seat models are vertical",
            ),
            Note::HorizontalDominates { axis } => write!(
                f,
                "the daily A(8) is set by the {axis} axis (1.4 a_w{axis} > a_wz): a vertical cushion cannot lower it"
            ),
            Note::EndStopImpacts {
                total,
                cushion,
                suspension,
            } => write!(
                f,
                "{total} end-stop impacts (cushion {cushion}, suspension {suspension}): the travel is used up"
            ),
            Note::DcBlock { corner_hz } => write!(
                f,
                "floor z is high-passed at {corner_hz} Hz (first order) before the seat models to remove gravity and drift"
            ),
            Note::Preload(p) => write!(f, "preload {p}: {}", p.describe()),
            Note::FloorHorizontalDominates { axis, a8 } => write!(
                f,
                "on the floor the {axis} axis sets the daily A(8): a vertical cushion cannot lower the daily value below {a8:.3} m/s^2"
            ),
        }
    }
}

impl Serialize for Note {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// Percentage changes against the stock seat at the same mass and preload.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Change {
    /// Change of the daily A(8), % (negative = lower exposure).
    pub a8_pct: f64,
    /// Change of the daily VDV, %.
    pub vdv_pct: f64,
    /// Change of the seat-top z a_w, %.
    pub aw_z_pct: f64,
}

/// One seat option at one operator mass.
#[derive(Debug, Clone, Serialize)]
pub struct SeatResult {
    pub seat: String,
    pub mass_kg: f64,
    pub preload: Preload,
    /// Seat-top axes: z simulated, x and y taken from the floor.
    pub axes: BTreeMap<Axis, AxisResult>,
    /// SEAT value: seat-top a_wz / floor a_wz (ISO 10326-1).
    pub seat_factor: f64,
    /// Seat-top VDV_z / floor VDV_z.
    pub vdv_ratio: f64,
    /// Daily A(8), m/s^2, and its axis.
    pub a8: f64,
    pub a8_axis: Option<Axis>,
    /// Daily VDV, m/s^1.75, and its axis.
    pub vdv: f64,
    pub vdv_axis: Option<Axis>,
    /// Hours of this exposure to reach the EAV / ELV (A(8), VDV).
    pub time_to_eav_h: TimeTo,
    pub time_to_elv_h: TimeTo,
    /// Worse of the A(8) and VDV statuses.
    pub status: Status,
    /// End-stop impacts over the record (all stages).
    pub endstop_impacts: u64,
    /// End-stop impacts per stage `[cushion, suspension]` (SDOF: second 0).
    pub endstop_impacts_per_stage: [u64; 2],
    /// Largest displacement about equilibrium per stage, m.
    pub max_rel_disp_m: [f64; 2],
    /// Fraction of time the friction stage was stuck.
    pub stuck_fraction: f64,
    /// Change against the stock seat at the same mass (null for the stock seat itself).
    pub change_vs_stock: Option<Change>,
    /// True when x or y sets the daily A(8): a vertical cushion cannot lower it.
    pub horizontal_dominates: bool,
    /// ISO 2631-5:2018 of the seat top (always computed): Clause 5 dose,
    /// daily dose and Annex C, with `applicable`.
    pub iso2631_5: SeatShock,
    /// The full seat-top analysis (exposure details).
    pub analysis: Analysis,
    pub notes: Vec<Note>,
}

/// ISO 2631-5:2018 of one seat option at one mass.
#[derive(Debug, Clone, Serialize)]
pub struct SeatShock {
    /// Clause 5 dose over the record (`dz`, `peaks`, `peak_max`,
    /// `seat_peak`, `applicable`, `regime`, `note`, `duration_s`).
    #[serde(flatten)]
    pub dose: ShockDose,
    /// Daily dose D_zd for the exposure time (Formula (4)), m/s^2.
    pub dzd: f64,
    /// Daily compressive stress S_d (Annex C, C.1), MPa.
    pub sd_mpa: f64,
    /// R factor (C.3) for the scenario of [`Comparison::shocks`].
    pub r_factor: f64,
    /// Probability of an adverse health effect (C.5), 0-1.
    pub probability: f64,
    /// `r_factor >= R_RULE_OUT`: the shocks rule this option out at this mass.
    pub ruled_out: bool,
}

impl SeatShock {
    fn new(dose: &ShockDose, e: &ShockExposure) -> SeatShock {
        SeatShock {
            dose: dose.clone(),
            dzd: e.dzd,
            sd_mpa: e.sd_mpa,
            r_factor: e.r_factor,
            probability: e.probability,
            ruled_out: e.r_factor >= R_RULE_OUT,
        }
    }
}

/// Which options the shocks rule out, and by which criterion.
#[derive(Debug, Clone, Serialize)]
pub struct ShockVerdict {
    /// The criterion in words, with its source.
    pub criterion: String,
    /// R factor at or above which an option is ruled out.
    pub r_threshold: f64,
    /// The Annex C scenario of every R factor.
    pub scenario: AnnexC,
    /// Options ruled out at one or more masses.
    pub ruled_out: Vec<RuledOut>,
}

/// One option the shocks rule out.
#[derive(Debug, Clone, Serialize)]
pub struct RuledOut {
    pub seat: String,
    /// Masses at which R >= the threshold, kg.
    pub masses_kg: Vec<f64>,
    /// False when Clause 5 does not strictly apply at one of those masses
    /// (the verdict is then indicative).
    pub applicable: bool,
}

impl ShockVerdict {
    /// Verdict over seat results computed with `scenario`.
    pub fn of_results(results: &[SeatResult], scenario: AnnexC) -> ShockVerdict {
        let mut ruled_out: Vec<RuledOut> = Vec::new();
        for r in results.iter().filter(|r| r.iso2631_5.ruled_out) {
            match ruled_out.iter_mut().find(|x| x.seat == r.seat) {
                Some(x) => {
                    x.masses_kg.push(r.mass_kg);
                    x.applicable &= r.iso2631_5.dose.applicable;
                }
                None => ruled_out.push(RuledOut {
                    seat: r.seat.clone(),
                    masses_kg: vec![r.mass_kg],
                    applicable: r.iso2631_5.dose.applicable,
                }),
            }
        }
        ShockVerdict {
            criterion: format!(
                "R >= {R_RULE_OUT} (ISO 2631-5:2004 Annex C: high probability of an adverse health effect; ISO 2631-5:2018 Annex C R factor for {}, from age {} over {} years at {} days/year)",
                scenario.sex.name(),
                scenario.start_age,
                scenario.years,
                scenario.days_per_year
            ),
            r_threshold: R_RULE_OUT,
            scenario,
            ruled_out,
        }
    }
}

/// Result of a comparison. Renderers only read this.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// Floor analysis (all axes, exposure without any seat).
    pub floor: Analysis,
    pub results: Vec<SeatResult>,
    pub seats: Vec<String>,
    pub masses_kg: Vec<f64>,
    pub preload: Preload,
    /// ISO 2631-5: which options the shocks rule out.
    pub shocks: ShockVerdict,
    pub notes: Vec<Note>,
}

impl Comparison {
    /// The result of `seat` at `mass_kg`, if computed.
    pub fn get(&self, seat: &str, mass_kg: f64) -> Option<&SeatResult> {
        self.results
            .iter()
            .find(|r| r.seat == seat && (r.mass_kg - mass_kg).abs() < 1e-9)
    }
}

/// Validate masses (positive, finite, plausible for a seated operator).
///
/// # Errors
/// [`Error::Argument`] naming the bad value.
pub fn validate_masses(masses: &[f64]) -> Result<()> {
    if masses.is_empty() {
        return Err(Error::Argument {
            what: "masses".into(),
            value: String::new(),
            message: "give at least one operator mass".into(),
        });
    }
    for &m in masses {
        if !(m.is_finite() && (30.0..=200.0).contains(&m)) {
            return Err(Error::Argument {
                what: "operator mass".into(),
                value: format!("{m}"),
                message: "must be between 30 and 200 kg".into(),
            });
        }
    }
    Ok(())
}

/// Parse a comma-separated mass list such as `65,75,85,95`.
///
/// # Errors
/// [`Error::Argument`] for a non-number or an implausible mass.
pub fn parse_masses(s: &str) -> Result<Vec<f64>> {
    let v = s
        .split(',')
        .map(|p| p.trim())
        .filter(|p| !p.is_empty())
        .map(|p| {
            p.trim_end_matches("kg")
                .trim()
                .parse::<f64>()
                .map_err(|_| Error::Argument {
                    what: "operator mass".into(),
                    value: p.into(),
                    message: "not a number (use e.g. 65,75,85,95)".into(),
                })
        })
        .collect::<Result<Vec<f64>>>()?;
    validate_masses(&v)?;
    Ok(v)
}

/// Run the comparison over a whole source.
///
/// `progress` is called after each block with the samples processed so far.
///
/// # Errors
/// [`Error::Input`] when the source has no z axis; model/mass errors before
/// any simulation starts; source errors; [`Error::Integration`] if a
/// simulation fails (named model, time, cause).
pub fn compare_source(
    source: &mut dyn Source,
    opts: &CompareOptions,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<Comparison> {
    let fs = source.sample_rate();
    let present = source.axes();
    if !present[2] {
        return Err(Error::Input {
            path: Some(source.label().into()),
            message: "the seat models are vertical: the input needs a z (vertical) axis".into(),
        });
    }
    if opts.seats.is_empty() {
        return Err(Error::input("no seat options to compare"));
    }
    validate_masses(&opts.masses)?;
    // ISO 2631-5 is always evaluated on the seat top
    let mut seat_opts = opts.analysis.clone();
    let scenario = *seat_opts.shocks.get_or_insert_with(AnnexC::default);
    let mut floor_sink = AnalysisSink::new(fs, present, &opts.analysis)?;
    let mut jobs = Vec::new();
    for (si, seat) in opts.seats.iter().enumerate() {
        for &m in &opts.masses {
            jobs.push(Job {
                seat: si,
                mass_kg: m,
                sim: SeatSim::new(seat, m, opts.preload, fs)?,
                dc: DcBlock::new(fs, DC_BLOCK_HZ),
                input: Vec::new(),
                block: Block::new([false, false, true]),
                sink: AnalysisSink::new(fs, [false, false, true], &seat_opts)?,
            });
        }
    }
    let mut block = Block::new(present);
    while source.next_block(&mut block)? {
        floor_sink.push(&block);
        jobs.par_iter_mut().try_for_each(|j| j.push(&block))?;
        if let Some(p) = progress {
            p(floor_sink.samples());
        }
    }
    let samples = floor_sink.samples();
    let label = source.label();
    let input = InputInfo::new(label.clone(), fs, samples);
    let floor = floor_sink.finish(input.clone())?;
    let floor_z = floor.axis(Axis::Z).map(|r| r.metrics.clone());
    let mut results = Vec::with_capacity(jobs.len());
    for job in jobs {
        let seat_name = opts.seats[job.seat].name().to_string();
        let stats = job.sim.stats();
        let impacts = job.sim.endstop_impacts();
        let z_only = job.sink.finish(InputInfo {
            path: format!("{label} through {seat_name} ({} kg)", job.mass_kg),
            ..input.clone()
        })?;
        let mut axes = BTreeMap::new();
        for a in [Axis::X, Axis::Y] {
            if let Some(r) = floor.axis(a) {
                axes.insert(a, r.clone());
            }
        }
        let z = z_only
            .axis(Axis::Z)
            .cloned()
            .ok_or_else(|| Error::input("seat-top z missing"))?;
        let seat_z = z.metrics.clone();
        axes.insert(Axis::Z, z);
        let analysis = Analysis::from_axes(z_only.input.clone(), axes.clone(), &seat_opts)?;
        let e = &analysis.exposure;
        let iso2631_5 = match (&axes[&Axis::Z].iso2631_5, &e.iso2631_5) {
            (Some(d), Some(x)) => SeatShock::new(d, x),
            _ => return Err(Error::input("seat-top ISO 2631-5 result missing")),
        };
        let (seat_factor, vdv_ratio) = match &floor_z {
            Some(f) if f.aw > 0.0 && f.vdv > 0.0 => (seat_z.aw / f.aw, seat_z.vdv / f.vdv),
            _ => (f64::NAN, f64::NAN),
        };
        let horizontal_dominates = matches!(e.a8_axis, Some(Axis::X | Axis::Y));
        let mut notes = vec![Note::HorizontalFromFloor];
        if let (true, Some(axis)) = (horizontal_dominates, e.a8_axis) {
            notes.push(Note::HorizontalDominates { axis });
        }
        if impacts > 0 {
            notes.push(Note::EndStopImpacts {
                total: impacts,
                cushion: stats.impacts[0],
                suspension: stats.impacts[1],
            });
        }
        results.push(SeatResult {
            seat: seat_name,
            mass_kg: job.mass_kg,
            preload: opts.preload,
            seat_factor,
            vdv_ratio,
            a8: e.a8,
            a8_axis: e.a8_axis,
            vdv: e.vdv,
            vdv_axis: e.vdv_axis,
            time_to_eav_h: e.time_to_eav_h,
            time_to_elv_h: e.time_to_elv_h,
            status: e.status,
            endstop_impacts: impacts,
            endstop_impacts_per_stage: stats.impacts,
            max_rel_disp_m: stats.max_rel_disp_m,
            stuck_fraction: stats.stuck_fraction(),
            change_vs_stock: None,
            horizontal_dominates,
            axes,
            iso2631_5,
            analysis,
            notes,
        });
    }
    // changes against the stock seat at the same mass
    let stock: Vec<(f64, f64, f64, f64)> = results
        .iter()
        .filter(|r| r.seat == STOCK_SEAT)
        .map(|r| (r.mass_kg, r.a8, r.vdv, r.axes[&Axis::Z].metrics.aw))
        .collect();
    for r in &mut results {
        if r.seat == STOCK_SEAT {
            continue;
        }
        if let Some(&(_, a8, vdv, aw)) = stock.iter().find(|s| (s.0 - r.mass_kg).abs() < 1e-9) {
            let pct = |new: f64, old: f64| {
                if old > 0.0 {
                    100.0 * (new / old - 1.0)
                } else {
                    0.0
                }
            };
            r.change_vs_stock = Some(Change {
                a8_pct: pct(r.a8, a8),
                vdv_pct: pct(r.vdv, vdv),
                aw_z_pct: pct(r.axes[&Axis::Z].metrics.aw, aw),
            });
        }
    }
    let mut notes = vec![
        Note::HorizontalFromFloor,
        Note::DcBlock {
            corner_hz: DC_BLOCK_HZ,
        },
        Note::Preload(opts.preload),
    ];
    if let Some(axis @ (Axis::X | Axis::Y)) = floor.exposure.a8_axis {
        notes.push(Note::FloorHorizontalDominates {
            axis,
            a8: floor.exposure.a8,
        });
    }
    Ok(Comparison {
        floor,
        shocks: ShockVerdict::of_results(&results, scenario),
        results,
        seats: opts.seats.iter().map(|s| s.name().to_string()).collect(),
        masses_kg: opts.masses.clone(),
        preload: opts.preload,
        notes,
    })
}
