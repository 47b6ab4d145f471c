//! Time-domain simulation of base-excited seat models with stick-slip
//! friction (paper eqs. (1), (2), (6)-(8)).
//!
//! # Equations (relative coordinates)
//!
//! With floor acceleration `a_e`, stage coordinates `z1 = x1 - x2`,
//! `z2 = x2 - x_e` (2DOF) or `z = x1 - x_e` (SDOF) and stage forces
//! `G_i(z_i, z_i')` (spring about the static equilibrium + viscous damper +
//! end stops, see [`crate::seat`]):
//!
//! ```text
//! 2DOF:  m1 x1'' = -G1
//!        m2 x2'' =  G1 - G2 + F_f          (friction on the lower stage, eq. (6))
//!        z1'' = x1'' - x2'',  z2'' = x2'' - a_e
//! SDOF:  m1 x1'' = -G + F_f,  z'' = x1'' - a_e
//! ```
//!
//! Only the base *acceleration* enters, so gravity-free cab-floor vibration
//! can be streamed directly.
//!
//! # Friction (FBFM / Karnopp, eqs. (7), (8))
//!
//! The friction stage is either *stuck* (its relative velocity is held at
//! exactly zero, the friction force is whatever keeps it there) or *slipping*
//! with `F_f = -F_c sign(v)`. Switching is event-located inside the step
//! instead of being decided by a velocity window alone, which is what keeps
//! fixed-step schemes from chattering:
//!
//! * slip -> stick: the zero crossing of the relative velocity is found by
//!   regula falsi on re-integrated partial steps (to `1e-3 v0`); at the
//!   crossing the stage sticks if the force needed to hold it,
//!   `F_req = m2 a_e - G1 + G2` (SDOF: `m1 a_e + G`), is within the capacity
//!   `F_c` (eq. (7)); otherwise it reverses direction;
//! * stick -> slip: the instant `|F_req| = F_c` is located by linear
//!   interpolation and the step is split there.
//!
//! # Integrator
//!
//! Classical fixed-step RK4. Inside a step the floor acceleration is
//! evaluated exactly (sweeps) or piecewise linearly between input samples
//! (streaming). The step is chosen from the stiffest contact mode:
//! `h <= STEP_OMEGA / omega_max` with
//! `omega_max^2 = (k_tangent + k_stop) (1/m1 + 1/m2)` over the stages,
//! i.e. ~60 steps per period of the end-stop contact oscillation. The
//! convergence study (tests/seat.rs) shows that halving this step changes
//! every transmissibility by far less than 0.5 %.
//!
//! A state that becomes non-finite, a displacement beyond ten times the
//! stage's total travel, or a relative velocity above 100 m/s stops the run
//! with [`Error::Integration`].

pub mod analytic;
pub mod peak;
pub mod plot;
pub mod source;
pub mod sweep;

pub use source::SeatSource;
pub use sweep::{
    parse_freqs, summarize, transmissibility, transmissibility_with, Curve, Method, Point, Summary,
    SweepOptions, TABLE_A1_FREQS_HZ,
};

use crate::error::{Error, Result};
use crate::seat::{Preload, QzsForm, SeatModel, Spring, Stage, Topology};
use serde::Serialize;

/// Step criterion: h * omega_max <= STEP_OMEGA (~60 steps per period of the
/// stiffest contact mode; RK4 phase error per period ~ 1e-6 relative).
pub const STEP_OMEGA: f64 = 0.1;

/// Upper limit of RK4 sub-steps per input sample (a model needing more at the
/// given sample rate runs with this many and may then fail as unstable).
pub const MAX_SUBSTEPS: usize = 4096;

/// Maximum event-separated pieces per RK4 step (then the rest of the step is
/// integrated without event location).
const MAX_PIECES: usize = 8;

/// Relative velocity treated as runaway (m/s).
const RUNAWAY_VELOCITY_M_S: f64 = 100.0;

#[derive(Debug, Clone, Copy)]
enum SpringRt {
    Linear {
        k: f64,
    },
    QzsExact {
        kv: f64,
        kh2: f64,
        lmin2: f64,
        l0: f64,
    },
    Poly {
        k1: f64,
        k3: f64,
    },
}

impl SpringRt {
    fn from(s: &Spring) -> SpringRt {
        match *s {
            Spring::Linear { k_n_m } => SpringRt::Linear { k: k_n_m },
            Spring::Qzs {
                k_v_n_m,
                k_h_n_m,
                l_min_m,
                l_0_m,
                form: QzsForm::Exact,
            } => SpringRt::QzsExact {
                kv: k_v_n_m,
                kh2: 2.0 * k_h_n_m,
                lmin2: l_min_m * l_min_m,
                l0: l_0_m,
            },
            Spring::Qzs { .. } | Spring::Polynomial { .. } => SpringRt::Poly {
                k1: s.stiffness(0.0),
                k3: s.cubic_coefficient(0.0),
            },
        }
    }

    #[inline(always)]
    fn force(&self, z: f64) -> f64 {
        match *self {
            SpringRt::Linear { k } => k * z,
            SpringRt::QzsExact { kv, kh2, lmin2, l0 } => {
                let l = (z * z + lmin2).sqrt();
                kv * z + kh2 * (1.0 - l0 / l) * z
            }
            SpringRt::Poly { k1, k3 } => k1 * z + k3 * z * z * z,
        }
    }
}

/// Runtime form of one stage (forces about the static equilibrium).
#[derive(Debug, Clone)]
struct StageRt {
    spring: SpringRt,
    potential: Spring,
    zs: f64,
    fs: f64,
    c: f64,
    up: f64,
    down: f64,
    ks: f64,
    cs: f64,
    limit: f64,
}

impl StageRt {
    fn new(s: &Stage, zs: f64, m_ref: f64) -> StageRt {
        let spring = SpringRt::from(&s.spring);
        StageRt {
            spring,
            potential: s.spring.clone(),
            zs,
            fs: spring.force(zs),
            c: s.damping_coefficient(m_ref),
            up: s.travel.up_m,
            down: s.travel.down_m,
            ks: s.travel.stop_stiffness_n_m,
            cs: s.travel.stop_damping_ns_m,
            limit: 10.0 * (s.travel.up_m + s.travel.down_m),
        }
    }

    /// Stage force G(z, v) (N), z relative to the static equilibrium.
    #[inline(always)]
    fn force(&self, z: f64, v: f64) -> f64 {
        let zg = self.zs + z;
        let mut f = self.spring.force(zg) - self.fs + self.c * v;
        if zg > self.up {
            f += (self.ks * (zg - self.up) + self.cs * v).max(0.0);
        } else if zg < -self.down {
            f += (self.ks * (zg + self.down) + self.cs * v).min(0.0);
        }
        f
    }

    #[inline]
    fn in_contact(&self, z: f64) -> bool {
        let zg = self.zs + z;
        zg > self.up || zg < -self.down
    }

    /// Elastic energy relative to the equilibrium, including the stops (J).
    fn energy(&self, z: f64) -> f64 {
        let zg = self.zs + z;
        let mut e = self.potential.potential(zg) - self.potential.potential(self.zs) - self.fs * z;
        if zg > self.up {
            e += 0.5 * self.ks * (zg - self.up).powi(2);
        } else if zg < -self.down {
            e += 0.5 * self.ks * (zg + self.down).powi(2);
        }
        e
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    /// Friction stage slipping in direction `s` (+1/-1) or no friction.
    Slip(f64),
    /// Friction stage stuck.
    Stuck,
}

type State = [f64; 4];

/// The equations of motion of one model at one operator mass.
#[derive(Debug, Clone)]
pub(crate) struct Plant {
    two_dof: bool,
    m1: f64,
    m2: f64,
    inv_m1: f64,
    inv_m2: f64,
    s1: StageRt,
    s2: Option<StageRt>,
    /// Friction capacity (N) of the friction stage, if any.
    fc: Option<f64>,
    v0: f64,
    h_max: f64,
}

impl Plant {
    pub(crate) fn new(model: &SeatModel, m1: f64, preload: Preload) -> Result<Plant> {
        if !(m1.is_finite() && m1 > 0.0) {
            return Err(Error::Argument {
                what: "operator mass".into(),
                value: format!("{m1}"),
                message: "must be a positive finite number of kg".into(),
            });
        }
        model.validate(model.name())?;
        let [zs1, zs2] = model.static_offsets(m1, preload);
        let mref = m1; // damping ratios refer to the simulated operator mass
        let fric = |s: &Stage| {
            (
                s.friction_force(),
                s.friction.as_ref().map(|f| f.v0_m_s).unwrap_or(1e-3),
            )
        };
        let (two_dof, m2, s1, s2, (fc, v0), stages) = match model.topology() {
            Topology::Sdof(s) => (
                false,
                f64::INFINITY,
                StageRt::new(s, zs1, mref),
                None,
                fric(s),
                vec![s],
            ),
            Topology::TwoDof { upper, lower, m2 } => (
                true,
                m2,
                StageRt::new(upper, zs1, mref),
                Some(StageRt::new(lower, zs2, mref)),
                fric(lower),
                vec![upper, lower],
            ),
        };
        // Step size from the stiffest contact mode.
        let inv = 1.0 / m1 + if two_dof { 1.0 / m2 } else { 0.0 };
        let mut w2max: f64 = 0.0;
        let mut rate: f64 = 0.0;
        for (i, st) in stages.iter().enumerate() {
            let z = if i == 0 { zs1 } else { zs2 };
            let minv = if i == 0 { inv } else { 1.0 / m2 };
            let k = st.spring.stiffness(z).abs() + st.travel.stop_stiffness_n_m;
            w2max = w2max.max(k * minv);
            let c = st.damping_coefficient(mref) + st.travel.stop_damping_ns_m;
            rate = rate.max(c * minv);
        }
        let wmax = w2max.sqrt().max(rate);
        Ok(Plant {
            two_dof,
            m1,
            m2,
            inv_m1: 1.0 / m1,
            inv_m2: if two_dof { 1.0 / m2 } else { 0.0 },
            s1,
            s2,
            fc,
            v0,
            h_max: STEP_OMEGA / wmax,
        })
    }

    /// Maximum stable/accurate step (s).
    pub(crate) fn h_max(&self) -> f64 {
        self.h_max
    }

    pub(crate) fn is_two_dof(&self) -> bool {
        self.two_dof
    }

    #[inline(always)]
    fn vi(&self) -> usize {
        if self.two_dof {
            3
        } else {
            1
        }
    }

    #[inline(always)]
    fn s2(&self) -> &StageRt {
        // Only called when two_dof, where s2 is always Some.
        match &self.s2 {
            Some(s) => s,
            None => &self.s1,
        }
    }

    #[inline(always)]
    fn deriv(&self, y: &State, ae: f64, mode: Mode) -> State {
        if self.two_dof {
            let g1 = self.s1.force(y[0], y[1]);
            let a1 = -g1 * self.inv_m1;
            match mode {
                Mode::Stuck => [y[1], a1 - ae, 0.0, 0.0],
                Mode::Slip(s) => {
                    let ff = match self.fc {
                        Some(fc) => -fc * s,
                        None => 0.0,
                    };
                    let g2 = self.s2().force(y[2], y[3]);
                    let a2 = (g1 - g2 + ff) * self.inv_m2;
                    [y[1], a1 - a2, y[3], a2 - ae]
                }
            }
        } else {
            match mode {
                Mode::Stuck => [0.0, 0.0, 0.0, 0.0],
                Mode::Slip(s) => {
                    let ff = match self.fc {
                        Some(fc) => -fc * s,
                        None => 0.0,
                    };
                    let g = self.s1.force(y[0], y[1]);
                    [y[1], (ff - g) * self.inv_m1 - ae, 0.0, 0.0]
                }
            }
        }
    }

    /// Friction force needed to keep the friction stage stuck (v = 0).
    #[inline]
    fn required_friction(&self, y: &State, ae: f64) -> f64 {
        if self.two_dof {
            self.m2 * ae - self.s1.force(y[0], y[1]) + self.s2().force(y[2], 0.0)
        } else {
            self.m1 * ae + self.s1.force(y[0], 0.0)
        }
    }

    /// Absolute acceleration of the operator mass (m/s^2).
    #[inline]
    fn operator_acc(&self, y: &State, ae: f64, mode: Mode) -> f64 {
        if self.two_dof {
            -self.s1.force(y[0], y[1]) * self.inv_m1
        } else {
            match mode {
                Mode::Stuck => ae,
                Mode::Slip(s) => {
                    let ff = self.fc.map(|fc| -fc * s).unwrap_or(0.0);
                    (ff - self.s1.force(y[0], y[1])) * self.inv_m1
                }
            }
        }
    }

    /// Mechanical energy in the relative frame (J): kinetic energy of the
    /// absolute velocities minus the base velocity, plus elastic energy.
    /// Conserved for an undamped, frictionless model with a_e = 0.
    pub(crate) fn energy(&self, y: &State) -> f64 {
        if self.two_dof {
            let v2 = y[3];
            let v1 = y[1] + y[3];
            0.5 * self.m1 * v1 * v1
                + 0.5 * self.m2 * v2 * v2
                + self.s1.energy(y[0])
                + self.s2().energy(y[2])
        } else {
            0.5 * self.m1 * y[1] * y[1] + self.s1.energy(y[0])
        }
    }

    fn rk4<F: Fn(f64) -> f64>(&self, y: &State, mode: Mode, t0: f64, h: f64, acc: &F) -> State {
        let am = acc(t0 + 0.5 * h);
        let k1 = self.deriv(y, acc(t0), mode);
        let mut yt = [0.0; 4];
        for i in 0..4 {
            yt[i] = y[i] + 0.5 * h * k1[i];
        }
        let k2 = self.deriv(&yt, am, mode);
        for i in 0..4 {
            yt[i] = y[i] + 0.5 * h * k2[i];
        }
        let k3 = self.deriv(&yt, am, mode);
        for i in 0..4 {
            yt[i] = y[i] + h * k3[i];
        }
        let k4 = self.deriv(&yt, acc(t0 + h), mode);
        let mut out = [0.0; 4];
        for i in 0..4 {
            out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        if mode == Mode::Stuck {
            out[self.vi()] = 0.0;
        }
        out
    }

    /// Smallest fraction of the step from `y0` to `y1` at which a stage
    /// coordinate crosses an end-stop boundary (linear interpolation).
    #[inline]
    fn contact_fraction(&self, y0: &State, y1: &State) -> Option<f64> {
        let mut best: Option<f64> = None;
        let n = if self.two_dof { 2 } else { 1 };
        for i in 0..n {
            let st = if i == 0 { &self.s1 } else { self.s2() };
            let (a, b) = (st.zs + y0[2 * i], st.zs + y1[2 * i]);
            for bound in [st.up, -st.down] {
                let (da, db) = (a - bound, b - bound);
                if (da > 0.0) != (db > 0.0) && da != db {
                    let th = da / (da - db);
                    if th > 0.0 && th < 1.0 && best.is_none_or(|x| th < x) {
                        best = Some(th);
                    }
                }
            }
        }
        best
    }

    /// Update contact flags and count impacts (free -> contact transitions).
    #[inline]
    fn track_contact(&self, y: &State, contact: &mut [bool; 2], stats: &mut SimStats) {
        let n = if self.two_dof { 2 } else { 1 };
        for i in 0..n {
            let st = if i == 0 { &self.s1 } else { self.s2() };
            let c = st.in_contact(y[2 * i]);
            if c && !contact[i] {
                stats.impacts[i] += 1;
            }
            contact[i] = c;
        }
    }

    fn initial_mode(&self, y: &State, ae: f64) -> Mode {
        match self.fc {
            None => Mode::Slip(1.0),
            Some(fc) => {
                let f = self.required_friction(y, ae);
                if f.abs() <= fc {
                    Mode::Stuck
                } else {
                    Mode::Slip(-f.signum())
                }
            }
        }
    }
}

#[inline]
fn accept(y: &mut State, t: &mut f64, stats: &mut SimStats, mode: Mode, ynew: State, dt: f64) {
    if mode == Mode::Stuck {
        stats.stuck_time_s += dt;
    }
    *y = ynew;
    *t += dt;
    stats.sim_time_s += dt;
}

/// Statistics of a simulation run.
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct SimStats {
    /// RK4 steps taken (including re-integrated partial steps at events).
    pub steps: u64,
    /// Stick/slip switching events.
    pub friction_events: u64,
    /// Simulated time (s).
    pub sim_time_s: f64,
    /// Time the friction stage spent stuck (s).
    pub stuck_time_s: f64,
    /// Maximum |z| about the static equilibrium per stage (m):
    /// `[cushion or single stage, suspension]` (second is 0 for SDOF).
    pub max_rel_disp_m: [f64; 2],
    /// End-stop impacts per stage (same order).
    pub impacts: [u64; 2],
    /// Time spent in end-stop contact per stage (s).
    pub contact_time_s: [f64; 2],
}

impl SimStats {
    /// Fraction of the simulated time the friction stage was stuck.
    pub fn stuck_fraction(&self) -> f64 {
        if self.sim_time_s > 0.0 {
            self.stuck_time_s / self.sim_time_s
        } else {
            0.0
        }
    }
}

/// Integrator state for one run (shared by the streaming API and sweeps).
#[derive(Debug, Clone)]
pub(crate) struct Core {
    pub(crate) plant: Plant,
    y: State,
    mode: Mode,
    t: f64,
    contact: [bool; 2],
    pub(crate) stats: SimStats,
    model: String,
}

impl Core {
    pub(crate) fn new(plant: Plant, model: &str, ae0: f64) -> Core {
        let y = [0.0; 4];
        let mode = plant.initial_mode(&y, ae0);
        let contact = [
            plant.s1.in_contact(0.0),
            plant.two_dof && plant.s2().in_contact(0.0),
        ];
        Core {
            plant,
            y,
            mode,
            t: 0.0,
            contact,
            stats: SimStats::default(),
            model: model.to_string(),
        }
    }

    /// Relative state `[z1, z1', z2, z2']` (SDOF: `[z, z', 0, 0]`).
    pub(crate) fn state(&self) -> &State {
        &self.y
    }

    #[cfg(test)]
    pub(crate) fn set_state(&mut self, y: State) {
        self.y = y;
        self.mode = Mode::Slip(1.0);
    }

    pub(crate) fn is_stuck(&self) -> bool {
        self.mode == Mode::Stuck
    }

    pub(crate) fn operator_acc(&self, ae: f64) -> f64 {
        self.plant.operator_acc(&self.y, ae, self.mode)
    }

    /// Advance by `h` from local time `t0` (the frame of `acc`), with stick/
    /// slip and end-stop contact events located inside the step: the step is
    /// split at every event so RK4 only ever integrates smooth pieces.
    pub(crate) fn step<F: Fn(f64) -> f64>(&mut self, t0: f64, h: f64, acc: &F) -> Result<()> {
        let Core {
            plant: p,
            y: sy,
            mode: smode,
            t: st,
            stats,
            contact,
            ..
        } = self;
        let vi = p.vi();
        let mut tau = t0;
        let mut rem = h;
        let mut pieces = 0;
        loop {
            pieces += 1;
            let plain = pieces > MAX_PIECES;
            let mut piece = rem;
            let mut y_new = p.rk4(sy, *smode, tau, piece, acc);
            stats.steps += 1;
            if !plain {
                if let Some(th) = p.contact_fraction(sy, &y_new) {
                    if th * piece > 1e-9 * h {
                        piece *= th;
                        y_new = p.rk4(sy, *smode, tau, piece, acc);
                        stats.steps += 1;
                    }
                }
            }
            let fc = match p.fc {
                Some(fc) if !plain => fc,
                _ => {
                    accept(sy, st, stats, *smode, y_new, piece);
                    p.track_contact(sy, contact, stats);
                    tau += piece;
                    rem -= piece;
                    if rem <= 1e-12 * h || plain {
                        break;
                    }
                    continue;
                }
            };
            let advanced = match *smode {
                Mode::Slip(s) => {
                    let v_old = sy[vi];
                    let v_new = y_new[vi];
                    if v_new * s > 0.0 {
                        accept(sy, st, stats, *smode, y_new, piece);
                        piece
                    } else {
                        // Velocity reached zero inside the piece: regula falsi.
                        let (mut lo, mut vlo, mut hi, mut vhi) = (0.0, v_old, piece, v_new);
                        let mut yc = *sy;
                        let mut dt = 0.0;
                        for _ in 0..6 {
                            let th = if (vlo - vhi).abs() > 0.0 {
                                lo + (hi - lo) * vlo / (vlo - vhi)
                            } else {
                                lo
                            };
                            dt = th.clamp(lo, hi);
                            if dt <= 0.0 {
                                yc = *sy;
                                break;
                            }
                            yc = p.rk4(sy, *smode, tau, dt, acc);
                            stats.steps += 1;
                            let vc = yc[vi];
                            if vc.abs() <= 1e-3 * p.v0 {
                                break;
                            }
                            if vc * s > 0.0 {
                                lo = dt;
                                vlo = vc;
                            } else {
                                hi = dt;
                                vhi = vc;
                            }
                        }
                        yc[vi] = 0.0;
                        accept(sy, st, stats, *smode, yc, dt);
                        let f = p.required_friction(sy, acc(tau + dt));
                        *smode = if f.abs() <= fc {
                            Mode::Stuck
                        } else {
                            Mode::Slip(-f.signum())
                        };
                        stats.friction_events += 1;
                        dt
                    }
                }
                Mode::Stuck => {
                    let f1 = p.required_friction(&y_new, acc(tau + piece));
                    if f1.abs() <= fc {
                        accept(sy, st, stats, *smode, y_new, piece);
                        piece
                    } else {
                        let f0 = p.required_friction(sy, acc(tau));
                        let g0 = f0.abs() - fc;
                        let g1 = f1.abs() - fc;
                        let th = if g0 < 0.0 { -g0 / (g1 - g0) } else { 0.0 };
                        let dt = (th * piece).clamp(0.0, piece);
                        if dt > 0.0 {
                            let yc = p.rk4(sy, Mode::Stuck, tau, dt, acc);
                            stats.steps += 1;
                            accept(sy, st, stats, *smode, yc, dt);
                        }
                        *smode = Mode::Slip(-f1.signum());
                        stats.friction_events += 1;
                        dt
                    }
                }
            };
            p.track_contact(sy, contact, stats);
            tau += advanced;
            rem -= advanced;
            if rem <= 1e-12 * h {
                break;
            }
        }
        self.check()
    }

    fn check(&mut self) -> Result<()> {
        let p = &self.plant;
        let y = &self.y;
        let fail = |cause: String| Error::Integration {
            model: self.model.clone(),
            t: self.t,
            cause,
        };
        if !y.iter().all(|v| v.is_finite()) {
            return Err(fail(
                "state became non-finite (step too large for the stiffness, or invalid parameters)"
                    .into(),
            ));
        }
        let stages: [(usize, &StageRt); 2] = [(0, &p.s1), (1, p.s2())];
        let n = if p.two_dof { 2 } else { 1 };
        for &(i, st) in stages.iter().take(n) {
            let z = y[2 * i];
            let v = y[2 * i + 1];
            if z.abs() > st.limit || v.abs() > RUNAWAY_VELOCITY_M_S {
                return Err(fail(format!(
                    "runaway growth: stage {} displacement {z:.3e} m, velocity {v:.3e} m/s \
                     (limit {:.3} m, {RUNAWAY_VELOCITY_M_S} m/s); end-stop stiffness too high for the step?",
                    i + 1,
                    st.limit
                )));
            }
            let zabs = z.abs();
            if zabs > self.stats.max_rel_disp_m[i] {
                self.stats.max_rel_disp_m[i] = zabs;
            }
        }
        Ok(())
    }

    /// Record the contact time of the last interval `dt` (called per sample).
    #[inline]
    fn add_contact_time(&mut self, dt: f64) {
        for i in 0..2 {
            if self.contact[i] {
                self.stats.contact_time_s[i] += dt;
            }
        }
    }
}

/// Streaming base-excited seat simulation, one vertical channel.
///
/// Built once per (model, operator mass, preload, sample rate); then blocks
/// of cab-floor vertical acceleration are pushed through
/// [`SeatSim::process_block`]. Memory is constant (no allocation per sample
/// or per block), so an 8-hour 500 Hz record streams in bounded memory.
#[derive(Debug, Clone)]
pub struct SeatSim {
    core: Core,
    fs: f64,
    dt: f64,
    n_sub: usize,
    h: f64,
    last_a: Option<f64>,
}

impl SeatSim {
    /// Create a simulator at input sample rate `fs` (Hz).
    ///
    /// The solver sub-steps each input interval into
    /// `n = ceil((1/fs) / h_max)` RK4 steps (capped at [`MAX_SUBSTEPS`]),
    /// `h_max = STEP_OMEGA / omega_max` from the stiffest end-stop contact
    /// mode (about 0.36 ms for the 2DOF presets: 6 sub-steps at 500 Hz). The floor
    /// acceleration is linear between samples inside a sample interval.
    ///
    /// # Errors
    /// [`Error::SampleRate`] for a non-positive or non-finite `fs`;
    /// [`Error::Argument`] for an invalid operator mass; the model's
    /// validation errors.
    pub fn new(
        model: &SeatModel,
        operator_mass_kg: f64,
        preload: Preload,
        fs: f64,
    ) -> Result<SeatSim> {
        Self::with_step_scale(model, operator_mass_kg, preload, fs, 1.0)
    }

    /// As [`SeatSim::new`] with the automatic step divided by `refine`
    /// (>= 1; 2 halves it). For convergence checks.
    pub fn with_step_scale(
        model: &SeatModel,
        operator_mass_kg: f64,
        preload: Preload,
        fs: f64,
        refine: f64,
    ) -> Result<SeatSim> {
        if !(fs.is_finite() && fs > 0.0) {
            return Err(Error::SampleRate {
                fs,
                message: "must be a positive finite number".into(),
            });
        }
        if !(refine.is_finite() && refine >= 1.0) {
            return Err(Error::Argument {
                what: "step refinement".into(),
                value: format!("{refine}"),
                message: "must be >= 1".into(),
            });
        }
        let plant = Plant::new(model, operator_mass_kg, preload)?;
        let dt = 1.0 / fs;
        let n_sub = ((dt / (plant.h_max() / refine)).ceil() as usize).clamp(1, MAX_SUBSTEPS);
        let core = Core::new(plant, model.name(), 0.0);
        Ok(SeatSim {
            core,
            fs,
            dt,
            n_sub,
            h: dt / n_sub as f64,
            last_a: None,
        })
    }

    /// Input sample rate (Hz).
    pub fn sample_rate(&self) -> f64 {
        self.fs
    }

    /// RK4 sub-steps per input sample.
    pub fn substeps(&self) -> usize {
        self.n_sub
    }

    /// Feed cab-floor vertical acceleration (m/s^2, gravity removed) and get
    /// the operator-mass absolute vertical acceleration at the same instants.
    ///
    /// The first sample ever fed is the initial instant (system at rest in
    /// its static equilibrium); each later sample ends one interval `1/fs`.
    ///
    /// # Errors
    /// [`Error::Input`] if the lengths differ or an input sample is not
    /// finite; [`Error::Integration`] on numerical failure.
    pub fn process_block(&mut self, floor_acc: &[f64], out: &mut [f64]) -> Result<()> {
        if floor_acc.len() != out.len() {
            return Err(Error::input(format!(
                "seat simulation: input block has {} samples but output block {}",
                floor_acc.len(),
                out.len()
            )));
        }
        for (i, (&a, o)) in floor_acc.iter().zip(out.iter_mut()).enumerate() {
            if !a.is_finite() {
                return Err(Error::input(format!(
                    "seat simulation: non-finite floor acceleration at block sample {i}"
                )));
            }
            match self.last_a {
                None => {
                    let pl = &self.core.plant;
                    self.core.mode = pl.initial_mode(&self.core.y, a);
                }
                Some(a0) => {
                    let slope = (a - a0) / self.dt;
                    let acc = move |tau: f64| a0 + slope * tau;
                    for k in 0..self.n_sub {
                        self.core.step(k as f64 * self.h, self.h, &acc)?;
                    }
                    self.core.add_contact_time(self.dt);
                }
            }
            self.last_a = Some(a);
            *o = self.core.operator_acc(a);
        }
        Ok(())
    }

    /// Number of end-stop impacts so far (all stages).
    pub fn endstop_impacts(&self) -> u64 {
        self.core.stats.impacts.iter().sum()
    }

    /// Run statistics so far.
    pub fn stats(&self) -> SimStats {
        self.core.stats.clone()
    }

    /// Whether the friction stage is stuck now.
    pub fn is_stuck(&self) -> bool {
        self.core.is_stuck()
    }

    /// Mechanical energy in the frame moving with the floor (J): kinetic
    /// energy of the velocities relative to the floor plus the elastic
    /// energy of springs and stops about the static equilibrium. Conserved
    /// by the exact dynamics of an undamped, frictionless model without
    /// floor motion.
    pub fn mechanical_energy(&self) -> f64 {
        self.core.plant.energy(self.core.state())
    }

    /// Relative displacements about the static equilibrium `[z1, z2]` (m).
    pub fn relative_displacements(&self) -> [f64; 2] {
        let y = self.core.state();
        [y[0], y[2]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn undamped_qzs(travel: f64) -> SeatModel {
        let mut m = SeatModel::preset("qzs").unwrap().with_friction(false);
        for s in [&mut m.cushion, &mut m.suspension].into_iter().flatten() {
            s.damping_ratio = Some(0.0);
            s.travel.stop_damping_ns_m = 0.0;
            s.travel.up_m = travel;
            s.travel.down_m = travel;
        }
        m
    }

    /// Worst relative energy drift over 20 s of free vibration from
    /// z1 = 30 mm, z2 = -10 mm at the automatic step, and the impacts.
    fn drift(m: &SeatModel) -> (f64, u64) {
        let plant = Plant::new(m, 81.9, Preload::Tuned).unwrap();
        let h = plant.h_max();
        let mut core = Core::new(plant, "qzs", 0.0);
        core.set_state([0.03, 0.0, -0.01, 0.0]);
        let e0 = core.plant.energy(core.state());
        let zero = |_t: f64| 0.0;
        let mut worst: f64 = 0.0;
        for k in 0..(20.0 / h) as usize {
            core.step(k as f64 * h, h, &zero).unwrap();
            let e = core.plant.energy(core.state());
            worst = worst.max((e - e0).abs() / e0);
        }
        (worst, core.stats.impacts.iter().sum())
    }

    /// Energy of the undamped, frictionless 2DOF QZS model (exact eq. (1)).
    /// Without stop contact, RK4 (local error O(h^5)) at h = 0.36 ms keeps
    /// the drift over ~56 000 steps at ~4e-9: tolerance 1e-7.
    #[test]
    fn energy_conserved_undamped_frictionless() {
        let (d, imp) = drift(&undamped_qzs(1.0));
        assert_eq!(imp, 0);
        assert!(d < 1e-7, "energy drift {d:e}");
    }

    /// With 25 mm travel the same motion hits the (undamped) stops about 600
    /// times; contact onsets are event-located, and the drift measured is
    /// ~1e-3 (4th order: 1.3e-5 at h/4). Tolerance 3e-3.
    #[test]
    fn energy_conserved_with_stop_impacts() {
        let (d, imp) = drift(&undamped_qzs(0.025));
        assert!(imp > 100, "stops must be exercised ({imp})");
        assert!(d < 3e-3, "energy drift {d:e}");
    }

    /// Same with a damper: energy must decrease (a test that the check above
    /// can fail when dissipation is present).
    #[test]
    fn energy_decays_with_damping() {
        let m = SeatModel::preset("qzs").unwrap().with_friction(false);
        let plant = Plant::new(&m, 81.9, Preload::Tuned).unwrap();
        let h = plant.h_max();
        let mut core = Core::new(plant, "qzs", 0.0);
        core.set_state([0.01, 0.0, 0.0, 0.0]);
        let e0 = core.plant.energy(core.state());
        let zero = |_t: f64| 0.0;
        for k in 0..(5.0 / h) as usize {
            core.step(k as f64 * h, h, &zero).unwrap();
        }
        assert!(core.plant.energy(core.state()) < 0.5 * e0);
    }
}
