//! Calibration of a seat model to a measured floor + seat-pad pair.
//!
//! The model (a preset topology or a seat TOML whose `[fit] free` list
//! names the parameters) is driven by the measured floor z through the
//! streaming FBFM friction simulation ([`crate::sim::SeatSim`], paper eqs.
//! (6)-(9)) and its seat-top acceleration is compared with the measured one.
//!
//! # Objective: time domain, with the recorder delay profiled out
//!
//! `J(theta) = min_d sum (y[n] - yhat_theta[n - d])^2 / sum y[n]^2`
//! over the fit segments, `d` the recorder delay in samples (parabolic
//! interpolation between the integer lags gives the fractional delay and a
//! `J` continuous in `theta`). Why the time domain and not the measured
//! transmissibility: a friction seat is not linear. Its H1 is the best
//! *linear* fit and hides where the suspension sticks; the stick-slip
//! sequence, the amplitude dependence and the end-stop contacts are all in
//! the time history, and a_w/VDV predictions are functionals of that
//! history. The transmissibility of the fitted model is reported against the
//! measured one over the coherent band as a check.
//!
//! The recorder delay is estimated jointly with the model: the plain
//! floor-seat cross-correlation peak contains the seat's own dynamic delay
//! and is never used as the recorder lag.
//!
//! # Segments
//!
//! The RK4 step of the simulation is set by the end-stop contact stiffness,
//! not by the sample rate, so decimating the input would not reduce the work;
//! the record is instead *segmented*: up to `max_fit_s` seconds in segments of
//! `segment_s`, evenly spread over the record, each simulated from rest after
//! a pre-roll of `preroll_s` (transient discarded). The rest of the record is
//! the hold-out on which the fitted model is scored (`nrmse_holdout`).
//!
//! # Optimiser
//!
//! Nelder-Mead simplex (`argmin`), bounded through the parameterisation:
//! stiffness and damping in log space inside physical bounds (stage natural
//! frequency 0.3-10 Hz, cushion 1-40 Hz on two-stage seats, damping ratio
//! 0.01-3), the friction capacity as `F = 10 N u^2` (so zero is reachable)
//! up to the supported weight; a quadratic penalty outside the bounds.
//! Restarts from several starting points run in parallel (rayon); the best
//! is polished by one more simplex started at it.
//!
//! # Uncertainty
//!
//! From the curvature of the objective: Gauss-Newton covariance
//! `s^2 (J^T J)^-1` with the Jacobian of the predicted seat signal by
//! central differences (2 % steps), `s^2 = SSE / (N - p)`, inflated by
//! `N / N_eff` where `N_eff = N / (1 + 2 sum rho_k)` from the residual
//! autocorrelation (Bartlett), since the residual samples are correlated.

use super::cross_spectrum::{CrossSpectra, SpectralOptions};
use super::pair::Pair;
use crate::analysis::{analyze_source, AnalysisOptions};
use crate::compare::{DcBlock, DC_BLOCK_HZ};
use crate::error::{Error, Result};
use crate::seat::{Friction, Preload, SeatModel, Spring, Stage, STANDARD_GRAVITY_M_S2};
use crate::signal::{Axis, Record};
use crate::sim::SeatSim;
use argmin::core::{CostFunction, Executor, State, TerminationReason};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::atomic::{AtomicI64, AtomicU64, Ordering};

/// Scale of the friction parameterisation `F = FRICTION_SCALE_N u^2`.
const FRICTION_SCALE_N: f64 = 10.0;
/// Karnopp window v0 for a friction stage created by the fit (paper Fig. 9).
const DEFAULT_V0_M_S: f64 = 0.001;
/// Cost of a parameter set the simulation cannot integrate.
const FAILED_COST: f64 = 1e3;
/// NRMSE above which the topology is reported as not explaining the data.
pub const POOR_FIT_NRMSE: f64 = 0.3;

/// Name given to the calibrated model: the file stem of the TOML it is
/// saved to (`my-seat.toml` -> `my-seat`), else `my-seat`.
pub fn model_name_for(out: Option<&std::path::Path>) -> String {
    out.and_then(|p| p.file_stem())
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "my-seat".into())
}

/// Options of a calibration.
#[derive(Debug, Clone)]
pub struct FitOptions {
    /// Operator mass on the seat during the measurement, kg.
    pub mass_kg: f64,
    /// Seconds of the record used by the objective.
    pub max_fit_s: f64,
    /// Length of one fit segment, s.
    pub segment_s: f64,
    /// Pre-roll simulated before each segment and discarded, s.
    pub preroll_s: f64,
    /// Largest recorder delay searched, s (either sign).
    pub max_lag_s: f64,
    /// Parallel restarts of the simplex.
    pub restarts: usize,
    /// Simplex iterations per restart.
    pub max_iters: u64,
    /// Free parameters; `None`: the model's `[fit] free` list, else every
    /// stiffness, damping and friction capacity of the topology.
    pub free: Option<Vec<String>>,
    /// Name of the calibrated model.
    pub name: String,
    /// Spectral settings of the predicted-vs-measured transmissibility.
    pub spectral: SpectralOptions,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            mass_kg: 81.9,
            max_fit_s: 120.0,
            segment_s: 20.0,
            preroll_s: 3.0,
            max_lag_s: 0.1,
            restarts: 4,
            max_iters: 400,
            free: None,
            name: "my-seat".into(),
            spectral: SpectralOptions::default(),
        }
    }
}

/// Stage of a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum StageSel {
    Cushion,
    Suspension,
}

/// Quantity of a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    Stiffness,
    Damping,
    Friction,
}

/// One free parameter of a model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Param {
    stage: StageSel,
    q: Quantity,
}

impl Param {
    fn name(self) -> String {
        let s = match self.stage {
            StageSel::Cushion => "cushion",
            StageSel::Suspension => "suspension",
        };
        let q = match self.q {
            Quantity::Stiffness => "k_n_m",
            Quantity::Damping => "damping_ns_m",
            Quantity::Friction => "friction.force_n",
        };
        format!("{s}.{q}")
    }

    fn unit(self) -> &'static str {
        match self.q {
            Quantity::Stiffness => "N/m",
            Quantity::Damping => "N s/m",
            Quantity::Friction => "N",
        }
    }

    fn parse(s: &str) -> Option<Param> {
        let (st, q) = s.trim().split_once('.')?;
        let stage = match st {
            "cushion" => StageSel::Cushion,
            "suspension" => StageSel::Suspension,
            _ => return None,
        };
        let q = match q {
            "k_n_m" | "spring.k_n_m" | "k1_n_m" | "spring.k1_n_m" => Quantity::Stiffness,
            "damping_ns_m" => Quantity::Damping,
            "friction.force_n" => Quantity::Friction,
            _ => return None,
        };
        Some(Param { stage, q })
    }

    fn stage(self, m: &SeatModel) -> Option<&Stage> {
        match self.stage {
            StageSel::Cushion => m.cushion.as_ref(),
            StageSel::Suspension => m.suspension.as_ref(),
        }
    }

    fn stage_mut(self, m: &mut SeatModel) -> Option<&mut Stage> {
        match self.stage {
            StageSel::Cushion => m.cushion.as_mut(),
            StageSel::Suspension => m.suspension.as_mut(),
        }
    }

    fn get(self, m: &SeatModel, mass: f64) -> f64 {
        let Some(s) = self.stage(m) else { return 0.0 };
        match self.q {
            Quantity::Stiffness => s.spring.reference_stiffness(),
            Quantity::Damping => s.damping_coefficient(mass),
            Quantity::Friction => s.friction_force().unwrap_or(0.0),
        }
    }

    fn set(self, m: &mut SeatModel, v: f64) {
        let Some(s) = self.stage_mut(m) else { return };
        match self.q {
            Quantity::Stiffness => match &mut s.spring {
                Spring::Linear { k_n_m } => *k_n_m = v,
                Spring::Polynomial { k1_n_m, .. } => *k1_n_m = v,
                Spring::Qzs { .. } => {}
            },
            Quantity::Damping => {
                s.damping_ns_m = Some(v);
                s.damping_ratio = None;
            }
            Quantity::Friction => {
                let v0 = s.friction.as_ref().map_or(DEFAULT_V0_M_S, |f| f.v0_m_s);
                s.friction = Some(Friction {
                    force_n: Some(v),
                    sticking_range_m: None,
                    v0_m_s: v0,
                    enabled: v > 1e-3,
                });
            }
        }
    }
}

/// A fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitParam {
    pub name: String,
    pub value: f64,
    pub unit: String,
    /// One standard deviation (objective curvature), same unit; `None` if
    /// the parameter is not identifiable from this record.
    pub uncertainty: Option<f64>,
    pub lower: f64,
    pub upper: f64,
    /// Within 1 % (log) of a bound: the data push it there.
    pub at_bound: bool,
    /// Starting value of the best restart.
    pub start: f64,
}

/// Seat-top metrics, measured and predicted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeatTopMetrics {
    /// a_w,z (Wk), m/s^2.
    pub aw_z: f64,
    /// VDV_z (Wk), m/s^1.75.
    pub vdv_z: f64,
    /// SEAT z.
    pub seat_factor_z: f64,
}

/// Measured vs predicted transmissibility at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrCompare {
    pub freq_hz: f64,
    pub h1_measured: f64,
    pub h1_predicted: f64,
    pub coherence: f64,
}

/// One simplex restart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Restart {
    pub start: Vec<f64>,
    pub cost: f64,
    pub evaluations: u64,
    pub converged: bool,
}

/// Result of a calibration.
#[derive(Debug, Clone, Serialize)]
pub struct Fit {
    /// The calibrated seat (write it with [`Fit::to_toml`]).
    pub model: SeatModel,
    /// Template topology it was fitted from.
    pub template: String,
    pub mass_kg: f64,
    pub objective: String,
    pub parameters: Vec<FitParam>,
    /// Recorder delay of the seat log behind the floor log, s.
    pub lag_s: f64,
    pub lag_samples: f64,
    /// Root of the normalised objective on the fit segments.
    pub nrmse: f64,
    /// The same on the part of the record not used by the fit.
    pub nrmse_holdout: Option<f64>,
    pub fit_duration_s: f64,
    pub segments: usize,
    pub evaluations: u64,
    pub restarts: Vec<Restart>,
    pub converged: bool,
    pub measured: SeatTopMetrics,
    pub predicted: SeatTopMetrics,
    /// (predicted / measured - 1) x 100 for a_w,z.
    pub aw_error_pct: f64,
    pub vdv_error_pct: f64,
    /// Predicted vs measured |H1| over the reported band.
    pub transmissibility: Vec<TrCompare>,
    /// r.m.s. relative |H1| difference where measured coherence >= min, %.
    pub transmissibility_error_pct: Option<f64>,
    pub warnings: Vec<String>,
}

impl Fit {
    /// The calibrated model as seat TOML text (accepted by every command).
    ///
    /// # Errors
    /// [`Error::Input`] if serialisation fails (not expected).
    pub fn to_toml(&self) -> Result<String> {
        let mut m = self.model.clone();
        m.fit = None;
        let body = toml::to_string(&m)
            .map_err(|e| Error::input(format!("seat TOML serialisation: {e}")))?;
        let mut head = format!(
            "# Calibrated by `wbv seat-test --fit {}` (time-domain fit, ISO 10326-1 pair).\n\
             # Operator mass {:.1} kg; recorder delay {:.4} s; NRMSE {:.3}",
            self.template, self.mass_kg, self.lag_s, self.nrmse
        );
        if let Some(h) = self.nrmse_holdout {
            head.push_str(&format!(" (hold-out {h:.3})"));
        }
        head.push('\n');
        for p in &self.parameters {
            head.push_str(&format!(
                "# {} = {:.4} {}{}\n",
                p.name,
                p.value,
                p.unit,
                p.uncertainty
                    .map(|u| format!(" +/- {u:.3}"))
                    .unwrap_or_else(|| " (not identifiable)".into())
            ));
        }
        let nl = if body.ends_with('\n') { "" } else { "\n" };
        Ok(format!("{head}{body}{nl}"))
    }
}

/// Prepared signals and segments.
struct Data {
    fs: f64,
    /// DC-blocked floor z.
    u: Vec<f64>,
    /// DC-blocked seat z.
    y: Vec<f64>,
    /// `(sim_start, start, end)` sample indices per segment.
    segs: Vec<(usize, usize, usize)>,
    max_lag: i64,
    /// Sum of y^2 over the scored samples.
    energy: f64,
    /// Scored samples.
    n: usize,
}

impl Data {
    fn new(pair: &Pair, o: &FitOptions) -> Result<Data> {
        let (f, s) = pair
            .axis(Axis::Z)
            .ok_or_else(|| Error::input("fit: no z axis"))?;
        let fs = pair.fs;
        let mut u = Vec::new();
        let mut y = Vec::new();
        DcBlock::new(fs, DC_BLOCK_HZ).process(f, &mut u);
        DcBlock::new(fs, DC_BLOCK_HZ).process(s, &mut y);
        let n = u.len();
        let max_lag = (o.max_lag_s * fs).round().max(1.0) as i64;
        let pre = (o.preroll_s * fs).round() as usize + max_lag as usize;
        let seg = ((o.segment_s * fs).round() as usize).max(1);
        let usable = n.saturating_sub(pre + max_lag as usize);
        if usable < seg.min((5.0 * fs) as usize).max(1) {
            return Err(Error::input(format!(
                "fit: the record ({:.1} s) is too short for a segment of {} s plus {} s pre-roll \
                 (use a longer record or a shorter --fit-segment)",
                n as f64 / fs,
                o.segment_s,
                o.preroll_s
            )));
        }
        let seg = seg.min(usable);
        let slots = usable / seg;
        let want = ((o.max_fit_s * fs / seg as f64).round() as usize).clamp(1, slots);
        let segs: Vec<(usize, usize, usize)> = (0..want)
            .map(|i| {
                let slot = if want == 1 {
                    0
                } else {
                    i * (slots - 1) / (want - 1)
                };
                let start = pre + slot * seg;
                (start - pre, start, start + seg)
            })
            .collect();
        let energy: f64 = segs
            .iter()
            .map(|&(_, a, b)| y[a..b].iter().map(|v| v * v).sum::<f64>())
            .sum();
        if energy.is_nan() || energy <= 0.0 {
            return Err(Error::input(
                "fit: the seat signal is zero on the fit segments",
            ));
        }
        Ok(Data {
            fs,
            segs,
            n: want * seg,
            u,
            y,
            max_lag,
            energy,
        })
    }

    /// Simulated seat top per segment, from `sim_start` to `end + max_lag`.
    fn simulate(&self, model: &SeatModel, mass: f64) -> Result<Vec<Vec<f64>>> {
        self.segs
            .iter()
            .map(|&(s0, _, e)| {
                let e = (e + self.max_lag as usize).min(self.u.len());
                let mut sim = SeatSim::new(model, mass, Preload::Tuned, self.fs)?;
                let mut out = vec![0.0; e - s0];
                sim.process_block(&self.u[s0..e], &mut out)?;
                Ok(out)
            })
            .collect()
    }

    /// Sum of squared errors at integer lag `d` (seat later by d samples).
    fn sse(&self, yhat: &[Vec<f64>], d: i64) -> f64 {
        self.segs
            .iter()
            .zip(yhat)
            .map(|(&(s0, a, b), p)| {
                (a..b)
                    .map(|n| {
                        let k = (n as i64 - d - s0 as i64).clamp(0, p.len() as i64 - 1) as usize;
                        let e = self.y[n] - p[k];
                        e * e
                    })
                    .sum::<f64>()
            })
            .sum()
    }

    /// Best lag near `hint` (hill climb within +/- max_lag) and the
    /// parabola-interpolated minimum: `(lag, sse_min)`.
    fn profile_lag(&self, yhat: &[Vec<f64>], hint: i64) -> (f64, f64) {
        let m = self.max_lag;
        let at = |d: i64| self.sse(yhat, d.clamp(-m, m));
        let mut d = hint.clamp(-m, m);
        let mut e0 = at(d);
        loop {
            let (el, er) = (at(d - 1), at(d + 1));
            if el < e0 && d > -m {
                d -= 1;
                e0 = el;
            } else if er < e0 && d < m {
                d += 1;
                e0 = er;
            } else {
                let den = el - 2.0 * e0 + er;
                if den > 0.0 && d > -m && d < m {
                    let off = (0.5 * (el - er) / den).clamp(-0.5, 0.5);
                    let emin = e0 - 0.25 * (el - er) * off;
                    return (d as f64 + off, emin.max(0.0));
                }
                return (d as f64, e0);
            }
        }
    }

    /// Full search over every lag (for the start).
    fn search_lag(&self, yhat: &[Vec<f64>]) -> i64 {
        (-self.max_lag..=self.max_lag)
            .min_by(|a, b| self.sse(yhat, *a).total_cmp(&self.sse(yhat, *b)))
            .unwrap_or(0)
    }
}

/// Bounds and transform of one parameter.
#[derive(Debug, Clone, Copy)]
struct Bound {
    p: Param,
    lo: f64,
    hi: f64,
}

impl Bound {
    fn to_x(self, v: f64) -> f64 {
        match self.p.q {
            Quantity::Friction => (v.max(0.0) / FRICTION_SCALE_N).sqrt(),
            _ => v.clamp(self.lo, self.hi).ln(),
        }
    }

    /// Value and the out-of-bounds distance (transformed units).
    fn value_at(self, x: f64) -> (f64, f64) {
        match self.p.q {
            Quantity::Friction => {
                let xh = (self.hi / FRICTION_SCALE_N).sqrt();
                let xc = x.abs().min(xh);
                (FRICTION_SCALE_N * xc * xc, (x.abs() - xh).max(0.0))
            }
            _ => {
                let (a, b) = (self.lo.ln(), self.hi.ln());
                let xc = x.clamp(a, b);
                (xc.exp(), (x - xc).abs())
            }
        }
    }
}

struct Problem<'a> {
    data: &'a Data,
    template: &'a SeatModel,
    bounds: &'a [Bound],
    mass: f64,
    lag_hint: AtomicI64,
    evals: &'a AtomicU64,
}

impl Problem<'_> {
    fn model(&self, x: &[f64]) -> (SeatModel, f64) {
        let mut m = self.template.clone();
        let mut pen = 0.0;
        for (b, &xi) in self.bounds.iter().zip(x) {
            let (v, d) = b.value_at(xi);
            b.p.set(&mut m, v);
            pen += d * d;
        }
        (m, pen)
    }

    fn eval(&self, x: &[f64]) -> (f64, f64) {
        self.evals.fetch_add(1, Ordering::Relaxed);
        let (m, pen) = self.model(x);
        match self.data.simulate(&m, self.mass) {
            Ok(yhat) => {
                let (lag, sse) = self
                    .data
                    .profile_lag(&yhat, self.lag_hint.load(Ordering::Relaxed));
                self.lag_hint.store(lag.round() as i64, Ordering::Relaxed);
                (sse / self.data.energy + 10.0 * pen, lag)
            }
            Err(_) => (FAILED_COST + pen, 0.0),
        }
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Self::Param) -> std::result::Result<f64, argmin::core::Error> {
        Ok(self.eval(x).0)
    }
}

/// Free parameters of a template (explicit list, `[fit] free`, or all).
fn free_params(template: &SeatModel, o: &FitOptions) -> Result<Vec<Param>> {
    let names: Option<Vec<String>> = o
        .free
        .clone()
        .or_else(|| template.fit.as_ref().map(|f| f.free.clone()));
    let src = template.name();
    let list: Vec<Param> = match names {
        Some(n) => n
            .iter()
            .map(|s| {
                Param::parse(s).ok_or_else(|| {
                    Error::config(
                        src,
                        "fit.free",
                        format!(
                            "unknown free parameter `{s}`; valid: suspension.k_n_m, \
                             suspension.damping_ns_m, suspension.friction.force_n, \
                             cushion.k_n_m, cushion.damping_ns_m"
                        ),
                    )
                })
            })
            .collect::<Result<_>>()?,
        None => {
            let mut v = Vec::new();
            for (stage, st) in [
                (StageSel::Suspension, &template.suspension),
                (StageSel::Cushion, &template.cushion),
            ] {
                if st.is_some() {
                    v.push(Param {
                        stage,
                        q: Quantity::Stiffness,
                    });
                    v.push(Param {
                        stage,
                        q: Quantity::Damping,
                    });
                }
            }
            // Friction on the lower stage (or the single stage), paper eq. (6).
            let fr = if template.suspension.is_some() {
                StageSel::Suspension
            } else {
                StageSel::Cushion
            };
            v.push(Param {
                stage: fr,
                q: Quantity::Friction,
            });
            v
        }
    };
    for p in &list {
        let Some(st) = p.stage(template) else {
            return Err(Error::config(
                src,
                "fit.free",
                format!("`{}`: the model has no such stage", p.name()),
            ));
        };
        if p.q == Quantity::Stiffness && matches!(st.spring, Spring::Qzs { .. }) {
            return Err(Error::config(
                src,
                "fit.free",
                format!(
                    "`{}`: a QZS spring is fixed by its geometry (Table 1); fit a linear or \
                     polynomial stage",
                    p.name()
                ),
            ));
        }
        if p.q == Quantity::Friction && template.is_two_dof() && p.stage == StageSel::Cushion {
            return Err(Error::config(
                src,
                "fit.free",
                "friction is supported on the lower stage (suspension) only, paper eq. (6)",
            ));
        }
    }
    if list.is_empty() {
        return Err(Error::config(src, "fit.free", "no free parameters"));
    }
    Ok(list)
}

/// Physical bounds (see the module docs).
fn bounds(template: &SeatModel, params: &[Param], mass: f64) -> Vec<Bound> {
    let m2 = template.suspension_mass_kg.unwrap_or(0.0);
    let two = template.is_two_dof();
    let w = |f: f64| (2.0 * std::f64::consts::PI * f).powi(2);
    params
        .iter()
        .map(|&p| {
            let (m_eff, flo, fhi) = match (p.stage, two) {
                (StageSel::Cushion, true) => (mass, 1.0, 40.0),
                (StageSel::Suspension, true) => (mass + m2, 0.3, 10.0),
                _ => (mass, 0.3, 10.0),
            };
            let (klo, khi) = (m_eff * w(flo), m_eff * w(fhi));
            let (lo, hi) = match p.q {
                Quantity::Stiffness => (klo, khi),
                Quantity::Damping => (
                    2.0 * 0.01 * (klo * m_eff).sqrt(),
                    2.0 * 3.0 * (khi * m_eff).sqrt(),
                ),
                Quantity::Friction => (0.0, m_eff * STANDARD_GRAVITY_M_S2),
            };
            Bound { p, lo, hi }
        })
        .collect()
}

/// Starting points: the template, one from the measured resonance, and
/// variations of friction and stiffness.
fn starts(
    template: &SeatModel,
    bounds: &[Bound],
    mass: f64,
    resonance: Option<(f64, f64)>,
    n: usize,
) -> Vec<Vec<f64>> {
    let base: Vec<f64> = bounds
        .iter()
        .map(|b| {
            let v = b.p.get(template, mass);
            let v = if b.p.q == Quantity::Friction {
                v
            } else {
                v.clamp(b.lo, b.hi)
            };
            b.to_x(v)
        })
        .collect();
    let mut out = vec![base.clone()];
    // From the measured resonance: k = m (2 pi f_r)^2, zeta ~ 1 / (2 peak).
    if let Some((fr, peak)) = resonance {
        let m2 = template.suspension_mass_kg.unwrap_or(0.0);
        let m_eff = if template.is_two_dof() {
            mass + m2
        } else {
            mass
        };
        let k = m_eff * (2.0 * std::f64::consts::PI * fr).powi(2);
        let zeta = (0.5 / peak.max(1.05)).clamp(0.05, 1.0);
        let mut x = base.clone();
        for (i, b) in bounds.iter().enumerate() {
            let lower_stage = b.p.stage == StageSel::Suspension || !template.is_two_dof();
            match b.p.q {
                Quantity::Stiffness if lower_stage => x[i] = b.to_x(k),
                Quantity::Damping if lower_stage => x[i] = b.to_x(2.0 * zeta * (k * m_eff).sqrt()),
                Quantity::Friction => x[i] = b.to_x(0.25 * b.p.get(template, mass)),
                _ => {}
            }
        }
        out.push(x);
    }
    let variants: [(f64, f64, f64); 4] = [
        (1.0, 1.0, 0.3),
        (0.6, 1.5, 1.8),
        (1.5, 0.6, 0.0),
        (0.8, 1.0, 3.0),
    ];
    for (ks, cs, fsc) in variants {
        let x = bounds
            .iter()
            .zip(&base)
            .map(|(b, &xb)| match b.p.q {
                Quantity::Stiffness => xb + ks.ln(),
                Quantity::Damping => xb + cs.ln(),
                Quantity::Friction => {
                    let f0 = b.p.get(template, mass).max(20.0);
                    b.to_x(f0 * fsc)
                }
            })
            .collect();
        out.push(x);
    }
    out.truncate(n.max(1));
    out
}

fn simplex(x0: &[f64], step: f64) -> Vec<Vec<f64>> {
    let mut s = vec![x0.to_vec()];
    for i in 0..x0.len() {
        let mut v = x0.to_vec();
        v[i] += if v[i].abs() < 1e-9 { 0.5 } else { step };
        s.push(v);
    }
    s
}

/// Run one simplex from `x0`.
fn run_simplex(p: Problem<'_>, x0: &[f64], step: f64, iters: u64) -> Result<SimplexOut> {
    let c0 = p.eval(x0).0;
    let tol = (1e-6 * c0).max(1e-12);
    let solver = NelderMead::new(simplex(x0, step))
        .with_sd_tolerance(tol)
        .map_err(|e| Error::input(format!("fit: optimiser setup: {e}")))?;
    let res = Executor::new(p, solver)
        .configure(|s| s.max_iters(iters))
        .run()
        .map_err(|e| Error::input(format!("fit: optimiser failed: {e}")))?;
    let st = res.state();
    let best = st.get_best_param().cloned().unwrap_or_else(|| x0.to_vec());
    let converged = matches!(
        st.get_termination_reason(),
        Some(TerminationReason::SolverConverged)
    );
    let evaluations = st.get_func_counts().get("cost_count").copied().unwrap_or(0);
    let lag = res
        .problem
        .problem
        .as_ref()
        .map_or(0, |p| p.lag_hint.load(Ordering::Relaxed));
    Ok(SimplexOut {
        x: best,
        cost: st.get_best_cost(),
        converged,
        lag,
        evaluations,
    })
}

/// Outcome of one simplex run.
struct SimplexOut {
    x: Vec<f64>,
    cost: f64,
    converged: bool,
    lag: i64,
    evaluations: u64,
}

/// Calibrate `template` to the pair (z axis).
///
/// # Errors
/// Bad free-parameter lists ([`Error::Config`]), records too short for a
/// segment, a template that cannot be simulated at the mass.
pub fn fit(pair: &Pair, template: &SeatModel, o: &FitOptions) -> Result<Fit> {
    let mass = o.mass_kg;
    if !(mass.is_finite() && mass > 0.0) {
        return Err(Error::Argument {
            what: "operator mass".into(),
            value: mass.to_string(),
            message: "must be a positive number of kg".into(),
        });
    }
    let data = Data::new(pair, o)?;
    let params = free_params(template, o)?;
    let bounds = bounds(template, &params, mass);
    let mut warnings = Vec::new();

    // Measured transmissibility: resonance for a start, comparison later.
    let (f, s) = pair.axis(Axis::Z).unwrap_or((&[], &[]));
    let measured_cs = CrossSpectra::estimate(pair.fs, &[(f, s)], &o.spectral)?;
    let measured_tr = measured_cs.transmissibility(&o.spectral);
    let resonance = measured_tr.resonance_hz.zip(measured_tr.peak);

    let evals = AtomicU64::new(0);
    let problem = |hint: i64| Problem {
        data: &data,
        template,
        bounds: &bounds,
        mass,
        lag_hint: AtomicI64::new(hint),
        evals: &evals,
    };
    // Initial recorder delay: full search with the template's prediction.
    let yhat0 = data.simulate(template, mass)?;
    let lag0 = data.search_lag(&yhat0);

    let x_starts = starts(template, &bounds, mass, resonance, o.restarts);
    let results: Vec<Result<SimplexOut>> = x_starts
        .par_iter()
        .map(|x0| run_simplex(problem(lag0), x0, 0.3, o.max_iters))
        .collect();
    let mut restarts = Vec::new();
    let mut best: Option<SimplexOut> = None;
    for (x0, r) in x_starts.iter().zip(results) {
        let r = r?;
        restarts.push(Restart {
            start: bounds
                .iter()
                .zip(x0)
                .map(|(b, &x)| b.value_at(x).0)
                .collect(),
            cost: r.cost,
            evaluations: r.evaluations,
            converged: r.converged,
        });
        if best.as_ref().is_none_or(|b| r.cost < b.cost) {
            best = Some(r);
        }
    }
    let b = best.ok_or_else(|| Error::input("fit: no restart ran"))?;
    // Polish: one more simplex started at the best point with a small step.
    let p = run_simplex(problem(b.lag), &b.x, 0.05, o.max_iters)?;
    let improved = (b.cost - p.cost) / b.cost.max(1e-300);
    let any_conv = b.converged || p.converged;
    let (x, cost, lag_i) = if p.cost <= b.cost {
        (p.x, p.cost, p.lag)
    } else {
        (b.x, b.cost, b.lag)
    };
    let converged = any_conv && improved < 1e-2 && cost < FAILED_COST;
    let best_start = restarts
        .iter()
        .min_by(|a, b| a.cost.total_cmp(&b.cost))
        .map(|r| r.start.clone())
        .unwrap_or_default();

    let pr = problem(lag_i);
    let (mut model, _) = pr.model(&x);
    let (_, lag) = pr.eval(&x);
    model.name = o.name.clone();
    model.reference_mass_kg = mass;
    model.fit = None;
    model.description = format!(
        "{} calibrated by wbv seat-test to `{}` ({} kg operator; time-domain fit)",
        template.name(),
        pair.label,
        mass
    );
    model
        .validate(&o.name)
        .map_err(|e| Error::input(format!("fit produced an invalid model: {e}")))?;
    let nrmse = cost.max(0.0).sqrt();

    // Uncertainty from the objective curvature (Gauss-Newton).
    let unc = uncertainty(&data, &model, &params, &bounds, mass, lag.round() as i64)?;

    let mut parameters = Vec::new();
    for (i, b) in bounds.iter().enumerate() {
        let v = b.p.get(&model, mass);
        let at_bound = match b.p.q {
            Quantity::Friction => v >= 0.99 * b.hi,
            _ => (v / b.lo).ln() < 0.01 || (b.hi / v).ln() < 0.01,
        };
        if at_bound {
            warnings.push(format!(
                "{} = {v:.4} {} is at its physical bound [{:.4}, {:.4}]: the topology cannot \
                 explain the data with a value inside",
                b.p.name(),
                b.p.unit(),
                b.lo,
                b.hi
            ));
        }
        let u = unc.get(i).copied().flatten();
        if u.is_none() {
            warnings.push(format!(
                "{} is not identifiable from this record (flat objective)",
                b.p.name()
            ));
        }
        parameters.push(FitParam {
            name: b.p.name(),
            value: v,
            unit: b.p.unit().into(),
            uncertainty: u,
            lower: b.lo,
            upper: b.hi,
            at_bound,
            start: best_start.get(i).copied().unwrap_or(f64::NAN),
        });
    }
    if !converged {
        warnings.push(format!(
            "fit did not converge in {} simplex iterations per restart (best NRMSE {nrmse:.3}); \
             raise --max-iters or fix some parameters",
            o.max_iters
        ));
    }
    if nrmse > POOR_FIT_NRMSE {
        warnings.push(format!(
            "the fitted `{}` explains only {:.0} % of the seat signal energy (NRMSE {nrmse:.2}): \
             the topology does not describe this seat (try a two-stage model, or check the pair)",
            template.name(),
            100.0 * (1.0 - nrmse * nrmse).max(0.0)
        ));
    }

    // Whole-record prediction: metrics, hold-out score, transmissibility.
    let full = predict(&data.u, &model, mass, pair.fs)?;
    let holdout = holdout_nrmse(&data, &full, lag, o.preroll_s);
    let aopts = AnalysisOptions::default();
    let metrics = |sig: &[f64], floor_aw: f64| -> Result<SeatTopMetrics> {
        let a = analyze_source(&mut Record::z_only(pair.fs, sig.to_vec()), &aopts, None)?;
        let z = &a.axes[&Axis::Z].metrics;
        Ok(SeatTopMetrics {
            aw_z: z.aw,
            vdv_z: z.vdv,
            seat_factor_z: z.aw / floor_aw,
        })
    };
    let floor_a = analyze_source(&mut Record::z_only(pair.fs, f.to_vec()), &aopts, None)?;
    let floor_aw = floor_a.axes[&Axis::Z].metrics.aw;
    let measured = metrics(s, floor_aw)?;
    let predicted = metrics(&full, floor_aw)?;
    let pred_cs = CrossSpectra::estimate(pair.fs, &[(&data.u, &full)], &o.spectral)?;
    let pred_tr = pred_cs.transmissibility(&o.spectral);
    let transmissibility: Vec<TrCompare> = measured_tr
        .points
        .iter()
        .zip(&pred_tr.points)
        .map(|(m, p)| TrCompare {
            freq_hz: m.freq_hz,
            h1_measured: m.h1,
            h1_predicted: p.h1,
            coherence: m.coherence,
        })
        .collect();
    let coherent: Vec<f64> = transmissibility
        .iter()
        .filter(|t| t.coherence >= o.spectral.min_coherence && t.h1_measured > 0.0)
        .map(|t| (t.h1_predicted / t.h1_measured - 1.0).powi(2))
        .collect();
    let transmissibility_error_pct = (!coherent.is_empty())
        .then(|| 100.0 * (coherent.iter().sum::<f64>() / coherent.len() as f64).sqrt());

    Ok(Fit {
        model,
        template: template.name().to_string(),
        mass_kg: mass,
        objective: "time domain: min over recorder delay d of sum (y_seat[n] - y_model[n-d])^2 \
                    / sum y_seat^2 on the fit segments (DC-blocked at 0.05 Hz)"
            .into(),
        parameters,
        lag_s: lag / pair.fs,
        lag_samples: lag,
        nrmse,
        nrmse_holdout: holdout,
        fit_duration_s: data.n as f64 / pair.fs,
        segments: data.segs.len(),
        evaluations: evals.load(Ordering::Relaxed),
        restarts,
        converged,
        aw_error_pct: (predicted.aw_z / measured.aw_z - 1.0) * 100.0,
        vdv_error_pct: (predicted.vdv_z / measured.vdv_z - 1.0) * 100.0,
        measured,
        predicted,
        transmissibility,
        transmissibility_error_pct,
        warnings,
    })
}

/// Seat-top prediction over a whole (DC-blocked) floor record.
fn predict(u: &[f64], model: &SeatModel, mass: f64, fs: f64) -> Result<Vec<f64>> {
    let mut sim = SeatSim::new(model, mass, Preload::Tuned, fs)?;
    let mut out = vec![0.0; u.len()];
    sim.process_block(u, &mut out)?;
    Ok(out)
}

/// NRMSE over the samples outside the fit segments (after the pre-roll).
fn holdout_nrmse(d: &Data, full: &[f64], lag: f64, preroll_s: f64) -> Option<f64> {
    let lag = lag.round() as i64;
    let start = (preroll_s * d.fs) as usize + d.max_lag as usize;
    let mut used = vec![false; d.y.len()];
    for &(_, a, b) in &d.segs {
        used[a..b].iter_mut().for_each(|v| *v = true);
    }
    let (mut se, mut e) = (0.0, 0.0);
    let mut count = 0usize;
    for n in start..d.y.len().saturating_sub(d.max_lag as usize) {
        if used[n] {
            continue;
        }
        let k = (n as i64 - lag).clamp(0, full.len() as i64 - 1) as usize;
        se += (d.y[n] - full[k]).powi(2);
        e += d.y[n] * d.y[n];
        count += 1;
    }
    (count as f64 > 5.0 * d.fs && e > 0.0).then(|| (se / e).sqrt())
}

/// One-sigma uncertainties (parameter units) by Gauss-Newton; `None` where
/// the information matrix is singular.
fn uncertainty(
    data: &Data,
    model: &SeatModel,
    params: &[Param],
    bounds: &[Bound],
    mass: f64,
    lag: i64,
) -> Result<Vec<Option<f64>>> {
    let flat = |yh: &[Vec<f64>]| -> Vec<f64> {
        data.segs
            .iter()
            .zip(yh)
            .flat_map(|(&(s0, a, b), p)| {
                (a..b).map(move |n| {
                    p[(n as i64 - lag - s0 as i64).clamp(0, p.len() as i64 - 1) as usize]
                })
            })
            .collect()
    };
    let y0 = flat(&data.simulate(model, mass)?);
    let meas: Vec<f64> = data
        .segs
        .iter()
        .flat_map(|&(_, a, b)| data.y[a..b].iter().copied())
        .collect();
    let resid: Vec<f64> = meas.iter().zip(&y0).map(|(a, b)| a - b).collect();
    let np = params.len();
    let cols: Vec<Option<Vec<f64>>> = params
        .par_iter()
        .zip(bounds)
        .map(|(&p, b)| {
            let v = p.get(model, mass);
            let h = match p.q {
                Quantity::Friction => (0.02 * v).max(0.5),
                _ => 0.02 * v,
            };
            let run = |val: f64| {
                let mut m = model.clone();
                p.set(&mut m, val);
                data.simulate(&m, mass).ok().map(|y| flat(&y))
            };
            let lo = (v - h).max(if p.q == Quantity::Friction {
                0.0
            } else {
                b.lo * 0.5
            });
            let hi = v + h;
            let (yl, yh) = (run(lo)?, run(hi)?);
            Some(
                yh.iter()
                    .zip(&yl)
                    .map(|(a, c)| (a - c) / (hi - lo))
                    .collect(),
            )
        })
        .collect();
    if cols.iter().any(Option::is_none) {
        return Ok(vec![None; np]);
    }
    let cols: Vec<Vec<f64>> = cols.into_iter().flatten().collect();
    let n = resid.len();
    let mut jtj = nalgebra::DMatrix::<f64>::zeros(np, np);
    for i in 0..np {
        for j in i..np {
            let v: f64 = cols[i].iter().zip(&cols[j]).map(|(a, b)| a * b).sum();
            jtj[(i, j)] = v;
            jtj[(j, i)] = v;
        }
    }
    let sse: f64 = resid.iter().map(|r| r * r).sum();
    let s2 = sse / (n.saturating_sub(np).max(1)) as f64;
    // Residual autocorrelation: N / N_eff = 1 + 2 sum rho_k (until rho < 0.05).
    let mut factor = 1.0;
    let r0 = sse / n as f64;
    if r0 > 0.0 {
        for k in 1..(n / 4).min(20_000) {
            let rk: f64 = resid[..n - k]
                .iter()
                .zip(&resid[k..])
                .map(|(a, b)| a * b)
                .sum::<f64>()
                / n as f64
                / r0;
            if rk < 0.05 {
                break;
            }
            factor += 2.0 * rk;
        }
    }
    let Some(inv) = jtj.clone().try_inverse() else {
        return Ok(vec![None; np]);
    };
    Ok((0..np)
        .map(|i| {
            let var = inv[(i, i)] * s2 * factor;
            (var.is_finite() && var >= 0.0 && jtj[(i, i)] > 0.0).then(|| var.sqrt())
        })
        .collect())
}

#[cfg(test)]
mod name_tests {
    use super::model_name_for;
    use std::path::Path;

    #[test]
    fn model_name_is_the_file_stem_of_the_output() {
        assert_eq!(
            model_name_for(Some(Path::new("out/tractor-7.toml"))),
            "tractor-7"
        );
        assert_eq!(model_name_for(Some(Path::new("seat"))), "seat");
        assert_eq!(model_name_for(None), "my-seat");
        assert_eq!(model_name_for(Some(Path::new(""))), "my-seat");
    }
}
