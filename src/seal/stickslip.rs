//! Stick/slip of the seal and piston retraction (paper §5.2, Fig. 18; DESIGN.md §3), with the
//! film carried as state and advanced implicitly in time (eqs. 4–5 with their time terms).
//!
//! State: axial seal deflection d \[m\] (> 0 towards the disc), piston position x \[m\], stroke
//! bookkeeping, the per-cell wear depth of the seal surface (eqs. 25–27), and the film state
//! of the last time level (fluid content ρ·g and separation per cell, the solver's Newton
//! start, the breakaway f_c·∫p_c of that state).
//!
//! Each step (velocity v, pressure, temperature, Δt) is an **elasto-plastic return mapping**
//! on the shear of the seal body e = d − s(p), where s(p) is the pressure-driven shift of
//! the seal's neutral position into the groove's roll-back chamfer (`groove.rs`; 0 for a
//! square groove):
//! * elastic predictor: the seal tip moves with the piston, d_trial = d + v·Δt, and the
//!   neutral position moves with the pressure, e_trial = d_trial − s(p);
//! * if |k_t·e_trial| ≤ F_b (the breakaway of the film at zero sliding speed, from a time
//!   step of the film at V = 0) the seal sticks: d = d_trial, force on the piston −k_t·e;
//! * else it slips **in the direction of its shear**, never of the piston velocity, and
//!   the force is the kinetic friction F_k of the film step at the slip speed, opposing the
//!   slip: e = sign(e_trial)·F_k/k_t (F_k capped at k_t·|e_trial|: a slip only relaxes the
//!   shear). While the piston drives the slip (v − ṡ the way of the shear), the slip speed
//!   is that motion while the slip goes on, and the overshoot e_trial − sign(e_trial)·F_b/k_t
//!   over Δt on its first step. A slip the piston does not drive (the creep of a seal whose
//!   breakaway fell under its held shear, or the piston moving against the shear) slips at
//!   the **consistent** speed: the root v of F_k(v) = k_t·(|e_trial| − v·Δt), the film's
//!   kinetic friction at the slip speed equal to the shear the slip leaves
//!   (`consistent_slip_speed`, a bracketed root over film solves, `numerics/root.rs`). So
//!   the force changes sign only after the piston has moved 2·F_b/k_t relative to the seal's
//!   neutral position, whatever the pressure does; what the chamfer stored during the apply
//!   (s at the peak pressure) comes back as rollback on release.
//! * The predictor first tests d_trial against the breakaway of the *previous* film state
//!   (the film cannot change much in one step: that is what the time terms say); a step
//!   that predicts slip solves the film at the slip speed (once while the piston drives the
//!   slip, a few times for the root of a creep).
//! * The film is not solved in every step (`multirate.rs`, `film_lag_max_s`): between two
//!   solves the breakaway and the kinetic friction are extrapolated from the last ones under
//!   an error control, the next solve integrates the time since the last one, and a step
//!   that leaves the film's trend first solves the lag at the inputs it had (a catch-up).
//! * A film step that does not converge is retried as 2, 4, … 2^[`MAX_HALVINGS`] sub-steps
//!   from the same state (for a short enough step the storage terms make the Jacobian
//!   regular: docs/physics.md, "Time terms").
//! * Strokes (what `retraction`, `restoring_force` and `sliding_resistance` refer to) are
//!   told apart by travel with hysteresis, never by the sign of the velocity
//!   ([`stroke`](super::stroke)).
//! * k_t = `seal_shear_stiffness_factor` × (`seal_shear_stiffness_n_per_m`, or if 0,
//!   G(T)·π·D·W/section: simple shear of the seal body over its radial section).

use serde::{Deserialize, Serialize};

use super::multirate::{Sample, Trend, Verdict};
use super::solver::{self, ContactSolution, Film, Start, Workspace};
use super::stroke::{StepEvent, Strokes};
use super::transient::{self, FilmLevel};
use crate::numerics::{self, root};

use super::{ParamError, SealInput, SealParams, SolveError, StepOutput, wear};
use super::{groove, static_pressure};

/// A film step that does not converge is retried with up to 2^MAX_HALVINGS sub-steps.
pub const MAX_HALVINGS: u32 = 12;
/// The consistent slip speed of a slip the piston does not drive
/// (`consistent_slip_speed`): the kinetic friction within this share of the shear plus
/// [`SLIP_FORCE_ABS_TOL_N`] of it, after at most [`SLIP_MAX_SOLVES`] film solves (then the
/// best of them).
pub const SLIP_FORCE_REL_TOL: f64 = 1e-4;
pub const SLIP_FORCE_ABS_TOL_N: f64 = 1e-3;
pub const SLIP_MAX_SOLVES: u32 = 6;
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct SlipState {
    /// Axial deflection d of the contact band [m], > 0 towards the disc.
    deflection_m: f64,
    /// Neutral shift s(p) of the last step [m] (`groove.rs`): the seal's shear is d − s.
    #[serde(default)]
    shift_m: f64,
    position_m: f64,
    /// Slip direction of the last step (+1/−1, the sign of the deflection); 0 = stuck.
    slip_dir: i8,
    strokes: Strokes,
}

/// The film at the last time level: what the next implicit step starts from.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct FilmState {
    /// Fluid content, separation (full nx·ny grid) and Newton start; empty before the first
    /// step.
    level: FilmLevel,
    /// Breakaway friction f_c·∫p_c of this state [N]: tested by the next step's predictor.
    breakaway_n: f64,
    /// Time by which the film lags the seal [s]: the steps since the last film solve
    /// (`multirate.rs`), integrated by the next one.
    #[serde(default)]
    lag_s: f64,
    /// The inputs (piston velocity, pressure, temperature) and the film's sliding speed
    /// [m/s] of the last step since the last solve: what a catch-up solves the lag at
    /// (`multirate.rs`); meaningless at zero lag.
    #[serde(default = "no_input")]
    lag_input: SealInput,
    #[serde(default)]
    lag_film_speed_mps: f64,
    /// What the last solves say about the film's rate (`multirate.rs`).
    #[serde(default)]
    trend: Trend,
    /// Wear per metre of slip of each cell [m/m] (eq. 25) at the film of the last solve:
    /// the slipping steps between solves wear by it.
    #[serde(default)]
    wear_per_m: Vec<f64>,
}

fn no_input() -> SealInput {
    SealInput {
        velocity_mps: 0.0,
        pressure_pa: 0.0,
        temperature_c: 0.0,
    }
}

impl Default for FilmState {
    fn default() -> Self {
        Self {
            level: FilmLevel::default(),
            breakaway_n: 0.0,
            lag_s: 0.0,
            lag_input: no_input(),
            lag_film_speed_mps: 0.0,
            trend: Trend::default(),
            wear_per_m: Vec::new(),
        }
    }
}

impl Clone for FilmState {
    fn clone(&self) -> Self {
        let mut c = Self::default();
        c.clone_from(self);
        c
    }
    /// Field-wise, reusing the buffers (a step's catch-up copies the film state and must not
    /// allocate).
    fn clone_from(&mut self, src: &Self) {
        let Self {
            level,
            breakaway_n,
            lag_s,
            lag_input,
            lag_film_speed_mps,
            trend,
            wear_per_m,
        } = src;
        self.lag_input = *lag_input;
        self.lag_film_speed_mps = *lag_film_speed_mps;
        self.level.clone_from(level);
        self.breakaway_n = *breakaway_n;
        self.lag_s = *lag_s;
        self.trend = *trend;
        self.wear_per_m.clone_from(wear_per_m);
    }
}

impl FilmState {
    fn is_empty(&self) -> bool {
        self.level.mass_kg_m2.is_empty()
    }

    /// This state := the end of a converged solve at `input` (buffers reused).
    fn set_from(
        &mut self,
        params: &SealParams,
        input: &SealInput,
        sol: &ContactSolution,
        ws: &Workspace,
    ) {
        self.level.set_from(params, input, sol, ws);
        self.breakaway_n = sol.breakaway_friction_n;
        self.lag_s = 0.0;
    }

    /// This state := the film `sol` that a solve over `dt_film` s at `input` reached, as
    /// the trend sees it (`solved`): the time level, the trend, and the wear per metre of
    /// slip (eq. 25).
    fn advance(
        &mut self,
        params: &SealParams,
        input: &SealInput,
        sol: &ContactSolution,
        ws: &Workspace,
        dt_film: f64,
        solved: Solved,
    ) {
        // The trend's q: the breakaway at rest, the kinetic friction of a driven slip.
        let q_n = if solved.mode == 0 {
            sol.breakaway_friction_n
        } else {
            sol.friction_n.abs()
        };
        let sample = Sample {
            mode: solved.mode,
            q_n,
            breakaway_n: sol.breakaway_friction_n,
            poiseuille_n: sol.friction_poiseuille_n,
            pressure_pa: input.pressure_pa,
            temperature_c: input.temperature_c,
            drive_mps: solved.drive_mps,
        };
        self.trend = self
            .trend
            .after_solve(&sample, dt_film, &params.lag_params());
        self.set_from(params, input, sol, ws);
        let sigma = params.composite_roughness_m();
        let rate = |(h, pc): (&f64, &f64)| {
            wear::wear_increment_m(
                params.wear_coefficient,
                h / sigma,
                *pc,
                params.seal_hardness_pa,
                1.0,
            )
        };
        let cells = sol.film_m.iter().zip(&sol.asperity_pressure_pa);
        self.wear_per_m.clear();
        self.wear_per_m.extend(cells.map(rate));
    }

    /// Sizes and values a restored state must have (a restored state is host input).
    fn check(&self, n: usize, ny: usize) -> Result<(), String> {
        let l = &self.level;
        if self.is_empty() {
            // Before the first step: nothing else may be there either.
            return if l.separation_m.is_empty() && l.warm.is_empty() {
                Ok(())
            } else {
                Err("film state: no fluid content but a separation or warm start".into())
            };
        }
        if l.mass_kg_m2.len() != n || l.separation_m.len() != n {
            return Err(format!("film state: {n} cells expected"));
        }
        if l.warm.len() != 3 * n && l.warm.len() != 3 * ny {
            return Err(format!(
                "film state: warm start of 3*{n} or 3*{ny} values expected"
            ));
        }
        if !l.mass_kg_m2.iter().all(|m| m.is_finite() && *m >= 0.0) {
            return Err("film state: fluid content must be finite and >= 0".into());
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&l.separation_m) && finite(&l.warm)) {
            return Err("film state: separation and warm start must be finite".into());
        }
        if !(l.velocity_mps.is_finite() && l.pressure_pa.is_finite() && l.temperature_c.is_finite())
        {
            return Err("film state: velocity, pressure and temperature must be finite".into());
        }
        if !(self.lag_s.is_finite() && (0.0..=1.0).contains(&self.lag_s)) {
            return Err("film state: lag must be in [0, 1] s".into());
        }
        let li = &self.lag_input;
        if !(li.velocity_mps.is_finite()
            && li.pressure_pa.is_finite()
            && li.temperature_c.is_finite())
        {
            return Err("film state: inputs of the lag must be finite".into());
        }
        if !(self.breakaway_n.is_finite() && self.breakaway_n >= 0.0) {
            return Err("film state: breakaway must be finite and >= 0".into());
        }
        let w = &self.wear_per_m;
        if !(w.is_empty() || w.len() == n) || !w.iter().all(|x| x.is_finite() && *x >= 0.0) {
            return Err(format!(
                "film state: wear per metre of slip: none or {n} finite values >= 0 expected"
            ));
        }
        self.trend.check()
    }
}

/// The stateful seal: parameters, stick/slip deflection, wear, the film state of the last
/// time level (a restored copy continues bit-for-bit), solver workspace.
#[derive(Debug, Serialize, Deserialize)]
pub struct SealDrag {
    params: SealParams,
    last: StepOutput,
    state: SlipState,
    wear_m: Vec<f64>,
    film: FilmState,
    #[serde(skip)]
    ws: Workspace,
    /// Solutions of the step in progress: the stuck hypothesis and the slip (scratch).
    #[serde(skip)]
    sol_stick: ContactSolution,
    #[serde(skip)]
    sol_slip: ContactSolution,
    /// Scratch film states: the march's intermediate sub-steps, the rest state of a first step.
    #[serde(skip)]
    film_tmp: FilmLevel,
    #[serde(skip)]
    film_rest: FilmState,
    /// The film before a catch-up of the step in progress (`multirate.rs`; scratch).
    #[serde(skip)]
    film_caught: FilmState,
    /// Sub-steps of the film solves of the last step (1 per solve when none was split).
    #[serde(skip)]
    substeps: u32,
    /// max(wear_m), kept up to date (wear only grows) instead of a scan of every cell in
    /// every step; None = to be recomputed (after a restore).
    #[serde(skip)]
    wear_max_m: Option<f64>,
}

impl Clone for SealDrag {
    /// The state; the workspace and the scratch are not copied.
    fn clone(&self) -> Self {
        let mut c = Self::empty(self.params.clone());
        c.clone_from(self);
        c
    }

    /// Copy the state into this instance's buffers (no allocation once they are large
    /// enough).
    fn clone_from(&mut self, src: &Self) {
        // Every field is named (no `..`), so a field added to SealDrag fails to compile here
        // until it is either copied or listed as scratch.
        let Self {
            params,
            last,
            state,
            wear_m,
            film,
            wear_max_m,
            ws: _,
            sol_stick: _,
            sol_slip: _,
            film_tmp: _,
            film_rest: _,
            film_caught: _,
            substeps: _,
        } = src;
        self.params.clone_from(params);
        self.last = *last;
        self.state = *state;
        self.wear_m.clone_from(wear_m);
        self.film.clone_from(film);
        self.wear_max_m = *wear_max_m;
    }
}

/// Advance the film from `from` over `dt` at the sliding speed of `input` into `out`, as one
/// implicit step or, if that does not converge, as 2, 4, … equal sub-steps along which the
/// sliding speed, pressure and temperature move linearly from those of `from` to the
/// input's (each sub-step then is a small change of a converged state; the end of the step
/// is at the input). Returns the number of sub-steps.
#[allow(clippy::too_many_arguments)]
fn march(
    params: &SealParams,
    input: &SealInput,
    wear: &[f64],
    ws: &mut Workspace,
    from: &FilmLevel,
    dt: f64,
    tmp: &mut FilmLevel,
    out: &mut ContactSolution,
) -> Result<u32, SolveError> {
    for halvings in 0..=MAX_HALVINGS {
        let m = 1u32 << halvings;
        let h = dt / m as f64;
        let mut ok = true;
        for sub in 0..m {
            let level = if sub == 0 { from } else { &*tmp };
            let frac = (sub + 1) as f64 / m as f64;
            let lerp = |a: f64, b: f64| if m == 1 { b } else { a + (b - a) * frac };
            let at = SealInput {
                velocity_mps: lerp(from.velocity_mps, input.velocity_mps),
                pressure_pa: lerp(from.pressure_pa, input.pressure_pa),
                temperature_c: lerp(from.temperature_c, input.temperature_c),
            };
            if !transient::try_step(params, &at, Some(wear), ws, level, h, out)? {
                ok = false;
                break;
            }
            if sub + 1 < m {
                tmp.set_from(params, &at, out, ws);
            }
        }
        if ok {
            return Ok(m);
        }
    }
    Err(SolveError::NotConverged {
        iterations: out.iterations,
        residual: f64::INFINITY,
    })
}

/// The consistent slip speed of a slip the piston does not drive [m/s, ≥ 0]: the root v of
/// F_k(v) = k_t·(|e_trial| − v·Δt), the film's kinetic friction at the slip speed equal to the
/// shear the slip leaves (numerics/root.rs, from `guess`). F_k(0) is taken as the breakaway
/// `fb_n` that made the step slip, and at v = |e_trial|/Δt the shear is gone, so a root lies
/// between. `kinetic(v)` solves the film at the slip speed v ≥ 0 (into the slip solution) and
/// returns |F_k| [N]; after this returns, the slip solution is the film at the returned speed.
fn consistent_slip_speed(
    kinetic: &mut impl FnMut(f64) -> Result<f64, SolveError>,
    e_abs_m: f64,
    kt: f64,
    dt: f64,
    fb_n: f64,
    guess: f64,
) -> Result<f64, SolveError> {
    let shear_n = kt * e_abs_m;
    let tolerance = SLIP_FORCE_REL_TOL * shear_n + SLIP_FORCE_ABS_TOL_N;
    let par = root::Params {
        tolerance,
        // A bracket of speeds whose spring terms k_t·v·Δt differ by less than the tolerance:
        // the kinetic friction may jump at v = 0+ (its viscous part), and then no speed meets
        // the tolerance.
        x_tolerance: tolerance / (kt * dt),
        max_evaluations: SLIP_MAX_SOLVES,
    };
    let lo = root::Point {
        x: 0.0,
        g: fb_n - shear_n,
    };
    let last = std::cell::Cell::new(f64::NAN);
    let mut g = |v: f64| -> Result<f64, SolveError> {
        last.set(v);
        Ok(kinetic(v)? - kt * (e_abs_m - v * dt))
    };
    let info = root::solve(&mut g, lo, e_abs_m / dt, guess, &par)?;
    if info.best.x != last.get() {
        g(info.best.x)?;
    }
    Ok(info.best.x)
}

/// The elastic predictor of a step (module docs).
struct Trial {
    /// d + v·Δt [m].
    d_trial: f64,
    /// The neutral shift s(p) at this step's pressure [m].
    shift: f64,
    /// The body's shear d_trial − s: the yield test and the force are on it, not on d.
    e_trial: f64,
    /// The piston's speed relative to the neutral position over the step, v − ṡ [m/s]: what
    /// drives a slip from outside (the multi-rate trend checks it, not the slip speed).
    relative_speed_mps: f64,
}

impl Trial {
    fn new(params: &SealParams, s: &SlipState, input: &SealInput, dt: f64) -> Self {
        let d_trial = s.deflection_m + input.velocity_mps * dt;
        let shift = groove::neutral_shift_at_m(params, input.pressure_pa, input.temperature_c);
        Self {
            d_trial,
            shift,
            e_trial: d_trial - shift,
            relative_speed_mps: input.velocity_mps - (shift - s.shift_m) / dt,
        }
    }
}

/// A slipping step: its direction and slip speed.
struct Slip {
    /// The sign of the trial shear.
    dir: f64,
    /// [m/s]
    v_slip: f64,
}

impl Slip {
    /// The seal was already slipping this way and the piston still moves that way relative to
    /// the neutral position: the slip rate is then v − ṡ − ė with ė ≈ 0.
    fn continuing(s: &SlipState, tr: &Trial) -> bool {
        s.slip_dir as f64 == tr.e_trial.signum() && Self::driven(tr)
    }

    /// The piston moves the way of the shear relative to the neutral position: it drives the
    /// slip (else the slip is a creep under a held shear, or against the piston's motion).
    fn driven(tr: &Trial) -> bool {
        tr.relative_speed_mps * tr.e_trial.signum() > 0.0
    }

    /// The slip that returns the shear to the last one when the slip goes on
    /// ([`Self::continuing`]), else to `q_ref`/k_t, where `q_ref` [N] is the friction the step
    /// is expected to end at (a first slip, or the creep of a seal whose breakaway fell under
    /// its held shear: only the excess of the trial slips; none if `q_ref` holds it all).
    fn new(s: &SlipState, tr: &Trial, dt: f64, q_ref: f64, kt: f64) -> Self {
        let dir = tr.e_trial.signum();
        let limit = if Self::continuing(s, tr) {
            (s.deflection_m - s.shift_m).abs()
        } else {
            q_ref / kt
        };
        Self {
            dir,
            v_slip: dir * ((tr.e_trial.abs() - limit) / dt).max(0.0),
        }
    }
}

/// A film solve as the trend records it (`multirate.rs`): the trend's mode (0 at rest:
/// stuck, held at the limit or creeping; ±1 a slip the piston drives) and the drive v − ṡ
/// [m/s] (0 at rest).
#[derive(Clone, Copy)]
struct Solved {
    mode: i8,
    drive_mps: f64,
}

/// What the film's trend lets a step do (`multirate.rs`).
enum Between {
    /// No solve: the step's mapping with the film extrapolated.
    Skip(Mapped),
    /// Solve over the whole lag; the extrapolated breakaway [N] decides the stick test.
    Due(f64),
    /// Solve the step on its own (after a catch-up of any lag).
    Break,
}

/// The outcome of one return mapping (not yet committed).
struct Mapped {
    s: SlipState,
    slipped: bool,
    /// The film was solved this step (false: extrapolated, `multirate.rs`).
    solved: bool,
    /// The film's `q` of this step [N] (`multirate.rs`): the breakaway when stuck, the
    /// kinetic friction (before the cap at the trial shear) when slipping.
    q_n: f64,
    /// Slip speed [m/s] (0 when stuck).
    v_slip: f64,
    /// The multi-rate trend's mode of the step: ±1 a slip the piston drives that way
    /// ([`Slip::driven`]), 0 at rest (stuck, held at the limit, creeping).
    mode: i8,
    /// What drives a slip from outside, v − ṡ [m/s] (`Trial::relative_speed_mps`; 0 at
    /// rest): the multi-rate trend's input.
    drive_mps: f64,
    /// Force of the seal on the piston [N].
    friction: f64,
}

impl Mapped {
    /// Stuck: the seal tip moves with the piston, the force is the elastic one.
    fn stuck(s0: &SlipState, tr: &Trial, kt: f64, solved: bool, fb: f64) -> Self {
        let mut s = *s0;
        s.deflection_m = tr.d_trial;
        s.shift_m = tr.shift;
        s.slip_dir = 0;
        Self {
            s,
            slipped: false,
            solved,
            q_n: fb,
            v_slip: 0.0,
            mode: 0,
            drive_mps: 0.0,
            friction: -kt * tr.e_trial,
        }
    }

    /// A slip the piston does not drive, at the consistent slip speed of `sl`: the shear it
    /// leaves is the trial's less the slip, k_t·(|e_trial| − |v_slip|·Δt), which is the
    /// kinetic friction `q_n` within the root's tolerance (and the trial's shear itself when
    /// the seal is held at its limit, v_slip = 0).
    fn creep(
        s0: &SlipState,
        tr: &Trial,
        sl: &Slip,
        kt: f64,
        dt: f64,
        q_n: f64,
        solved: bool,
    ) -> Self {
        let left = (tr.e_trial.abs() - sl.v_slip.abs() * dt).max(0.0);
        let mut m = Self::slip(s0, tr, sl, kt, kt * left, solved);
        m.q_n = q_n;
        m.mode = 0;
        m.drive_mps = 0.0;
        m
    }

    /// Slipping with the kinetic friction `q_n` of the film, capped at k_t·|e_trial| (a slip
    /// only relaxes the shear).
    fn slip(s0: &SlipState, tr: &Trial, sl: &Slip, kt: f64, q_n: f64, solved: bool) -> Self {
        let fk = q_n.min(kt * tr.e_trial.abs());
        let mut s = *s0;
        s.deflection_m = tr.shift + sl.dir * fk / kt;
        s.shift_m = tr.shift;
        s.slip_dir = sl.dir as i8;
        Self {
            s,
            slipped: true,
            solved,
            q_n,
            v_slip: sl.v_slip,
            mode: sl.dir as i8,
            drive_mps: tr.relative_speed_mps,
            friction: -sl.dir * fk,
        }
    }
}

impl SealDrag {
    fn empty(params: SealParams) -> Self {
        Self {
            params,
            last: StepOutput::default(),
            state: SlipState::default(),
            wear_m: Vec::new(),
            film: FilmState::default(),
            ws: Workspace::default(),
            sol_stick: ContactSolution::default(),
            sol_slip: ContactSolution::default(),
            film_tmp: FilmLevel::default(),
            film_rest: FilmState::default(),
            film_caught: FilmState::default(),
            substeps: 0,
            wear_max_m: None,
        }
    }

    pub fn new(params: SealParams) -> Result<Self, ParamError> {
        params.validate()?;
        let n = params.nx() * params.ny();
        let mut s = Self::empty(params);
        s.wear_m = vec![0.0; n];
        s.wear_max_m = Some(0.0);
        Ok(s)
    }
    pub fn params(&self) -> &SealParams {
        &self.params
    }
    /// Outputs of the last step (the state at t = 0 before any step).
    pub fn output(&self) -> StepOutput {
        self.last
    }
    /// Per-cell wear depth of the seal surface \[m\] (row-major, x fastest).
    pub fn wear_depth_m(&self) -> &[f64] {
        &self.wear_m
    }
    /// The contact solution of the last solved film step (read-only, for plots of the
    /// fields: film and asperity pressure, film thickness). After a stuck step whose film
    /// solve was skipped (`multirate.rs`) it is the last solved film (at most `film_lag_max_s` behind);
    /// before the first step, an empty solution.
    pub fn last_contact(&self) -> &ContactSolution {
        if self.last.stuck {
            &self.sol_stick
        } else {
            &self.sol_slip
        }
    }

    /// Whether the seal has taken a step (its film carries a time level; kept in FMU states).
    pub fn has_stepped(&self) -> bool {
        !self.film.is_empty()
    }

    /// Sub-steps the film solves of the last step took (1 per solve when none was split;
    /// 0 for a step of length 0).
    pub fn last_step_substeps(&self) -> u32 {
        self.substeps
    }

    /// Check a restored state against the parameters: grid sizes, finite values, the
    /// deflection within the seal's radial section, the neutral shift within the chamfer.
    /// A restored state is host input.
    pub fn check_state(&self) -> Result<(), String> {
        self.params.validate().map_err(|e| e.0)?;
        let (n, ny) = (self.params.nx() * self.params.ny(), self.params.ny());
        if self.wear_m.len() != n || !self.wear_m.iter().all(|w| w.is_finite() && *w >= 0.0) {
            return Err(format!("wear: {n} finite values >= 0 expected"));
        }
        self.film.check(n, ny)?;
        let s = &self.state;
        self.params.check_deflection(s.deflection_m)?;
        let cap = self.params.groove_chamfer_width_m;
        if !(s.shift_m.is_finite() && (0.0..=cap).contains(&s.shift_m)) {
            return Err(format!(
                "seal neutral shift {} m outside [0, {cap}] m (the chamfer width)",
                s.shift_m
            ));
        }
        if !s.position_m.is_finite() || s.slip_dir.abs() > 1 {
            return Err(
                "stick/slip state: non-finite position or slip direction not -1/0/1".into(),
            );
        }
        s.strokes.check()
    }

    /// Seal shear stiffness k_t [N/m] at temperature `t_c`.
    pub fn shear_stiffness_n_per_m(&self, t_c: f64) -> f64 {
        let p = &self.params;
        let base = if p.seal_shear_stiffness_n_per_m > 0.0 {
            p.seal_shear_stiffness_n_per_m
        } else {
            let (e, _) = static_pressure::seal_modulus_pa(p, t_c);
            static_pressure::seal_shear_modulus_pa(p, e)
                * std::f64::consts::PI
                * p.piston_diameter_m
                * p.seal_width_m
                / p.radial_section_m()
        };
        p.seal_shear_stiffness_factor * base
    }

    /// Advance the stick/slip state and the film over a step of `dt_s` seconds (module docs).
    /// On error the state is left unchanged. A step of length 0 changes nothing.
    pub fn step(&mut self, input: &SealInput, dt_s: f64) -> Result<StepOutput, SolveError> {
        if !(dt_s.is_finite() && dt_s >= 0.0) {
            return Err(SolveError::InvalidInput(format!(
                "dt_s = {dt_s} must be finite and >= 0"
            )));
        }
        for (name, x) in [
            ("temperature_c", input.temperature_c),
            ("velocity_mps", input.velocity_mps),
            ("pressure_pa", input.pressure_pa),
        ] {
            if !x.is_finite() {
                return Err(SolveError::InvalidInput(format!("{name} is not finite")));
            }
        }
        if dt_s == 0.0 {
            return Ok(self.last);
        }
        let kt = self.shear_stiffness_n_per_m(input.temperature_c);
        self.substeps = 0;
        // The film the step starts from: the last time level, or on the first step the
        // steady contact at rest at this step's inputs (the seal installed and held there).
        if self.film.is_empty() {
            let rest = SealInput {
                velocity_mps: 0.0,
                ..*input
            };
            solver::solve_contact_into(
                &self.params,
                &rest,
                Some(&self.wear_m),
                Film::Coupled,
                &mut self.ws,
                Start::Cold,
                &mut self.sol_stick,
            )?;
            self.film_rest
                .set_from(&self.params, &rest, &self.sol_stick, &self.ws);
        }
        let s0 = self.state;
        let m = self.return_mapping(input, dt_s, kt)?;
        self.commit(input, dt_s, s0, m);
        Ok(self.last)
    }

    /// The return mapping of one step (module docs): the new slip state, whether the seal
    /// slipped, the slip speed [m/s] and the force on the piston [N]. A step between film
    /// solves (`multirate.rs`) extrapolates the film; one that leaves the film's trend first
    /// brings the film up to the start of the step ([`Self::catch_up`]). The film solution of
    /// a solved step is left in `sol_slip` (slipped) or `sol_stick`; only the catch-up is
    /// committed, and undone if the step fails.
    fn return_mapping(
        &mut self,
        input: &SealInput,
        dt: f64,
        kt: f64,
    ) -> Result<Mapped, SolveError> {
        let tr = Trial::new(&self.params, &self.state, input, dt);
        let (fb_pred, catch_up) = match self.between_solves(input, dt, kt, &tr) {
            Between::Skip(m) => return self.admissible(&m).map(|()| m),
            Between::Due(fb_hat) => (Some(fb_hat), false),
            Between::Break => (None, self.film.lag_s > 0.0),
        };
        if catch_up {
            self.catch_up()?;
        }
        let r = (self.solved_mapping(input, dt, kt, &tr, fb_pred))
            .and_then(|m| self.admissible(&m).map(|()| m));
        if r.is_err() && catch_up {
            std::mem::swap(&mut self.film, &mut self.film_caught);
        }
        r
    }

    /// A mapped step inside the seal's domain, checked before it is committed (so a refused
    /// step leaves the state as it was, and the FMU needs no copy of it): a deflection
    /// within the radial section (a shear strain of 1 of the seal body, far outside its
    /// linear shear law), finite forces and slip speed, and a solved film's finite outputs.
    fn admissible(&self, m: &Mapped) -> Result<(), SolveError> {
        (self.params)
            .check_deflection(m.s.deflection_m)
            .map_err(SolveError::OutOfDomain)?;
        let sol = if m.slipped {
            &self.sol_slip
        } else {
            &self.sol_stick
        };
        let film = [
            sol.film_ratio_min,
            sol.film_ratio_mean,
            sol.asperity_load_share,
            sol.breakaway_friction_n,
        ];
        let finite = [m.friction, m.q_n, m.v_slip].iter().all(|x| x.is_finite())
            && (!m.solved || film.iter().all(|x| x.is_finite()));
        if !finite {
            return Err(SolveError::OutOfDomain(format!(
                "the step gives a friction of {} N at a slip speed of {} m/s, or a film output that is not finite",
                m.friction, m.v_slip
            )));
        }
        Ok(())
    }

    /// A step between film solves (`multirate.rs`): skip the solve when the film's trend
    /// allows it, else say whether the step follows the trend (the lag is due) or breaks it.
    fn between_solves(&self, input: &SealInput, dt: f64, kt: f64, tr: &Trial) -> Between {
        let film = &self.film;
        let dt_film = dt + film.lag_s;
        let Some(fb_hat) = film.trend.breakaway_ahead(dt_film) else {
            return Between::Break;
        };
        let par = self.params.lag_params();
        let (p, t_c) = (input.pressure_pa, input.temperature_c);
        if (kt * tr.e_trial).abs() <= fb_hat {
            return match film.trend.classify(0, dt_film, p, t_c, 0.0, &par) {
                Verdict::Extrapolate(_) => {
                    Between::Skip(Mapped::stuck(&self.state, tr, kt, false, fb_hat))
                }
                Verdict::Due => Between::Due(fb_hat),
                Verdict::Break => Between::Break,
            };
        }
        let dir = tr.e_trial.signum() as i8;
        if !Slip::driven(tr) {
            return self.creep_between_solves(input, dt, kt, tr, dir, fb_hat);
        }
        // A slip the piston drives, in the mode of the last three solves. What drives it, v − ṡ,
        // is checked against its trend like any input.
        let Some(q_hat) = film.trend.q_ahead(dir, dt_film) else {
            return Between::Break;
        };
        let sl = Slip::new(&self.state, tr, dt, q_hat, kt);
        let drive = tr.relative_speed_mps;
        match film.trend.classify(dir, dt_film, p, t_c, drive, &par) {
            Verdict::Extrapolate(q) => {
                Between::Skip(Mapped::slip(&self.state, tr, &sl, kt, q, false))
            }
            Verdict::Due => Between::Due(fb_hat),
            Verdict::Break => Between::Break,
        }
    }

    /// A slip the piston does not drive, between film solves: held at its limit or creeping,
    /// it belongs to the trend at rest (`multirate.rs`), whose kinetic friction at a vanishing
    /// slip speed it ends at. Only near that limit, within the tolerance on `q`: a faster creep
    /// has a Couette part that the trend does not know, and is solved for its consistent speed.
    fn creep_between_solves(
        &self,
        input: &SealInput,
        dt: f64,
        kt: f64,
        tr: &Trial,
        dir: i8,
        fb_hat: f64,
    ) -> Between {
        let film = &self.film;
        let dt_film = dt + film.lag_s;
        let par = self.params.lag_params();
        let Some(q_hat) = film.trend.creep_q_ahead(dir, dt_film) else {
            return Between::Break;
        };
        let near_limit = (kt * tr.e_trial).abs() - q_hat <= par.tolerance_n(q_hat);
        let (p, t_c) = (input.pressure_pa, input.temperature_c);
        match film.trend.classify(0, dt_film, p, t_c, 0.0, &par) {
            Verdict::Extrapolate(_) if near_limit => {
                let sl = Slip::new(&self.state, tr, dt, q_hat, kt);
                Between::Skip(Mapped::creep(&self.state, tr, &sl, kt, dt, q_hat, false))
            }
            // Beyond that limit a due lag is not solved at this step's creep speed either: it
            // would integrate time at a speed that did not hold during it.
            Verdict::Due if near_limit => Between::Due(fb_hat),
            Verdict::Extrapolate(_) | Verdict::Due | Verdict::Break => Between::Break,
        }
    }

    /// Bring the film up to the start of the step: one solve over the time it lags, at the
    /// sliding speed, pressure and temperature of the steps it skipped, in their mode. The
    /// film before is kept in `film_caught` (swapped back if the step then fails).
    fn catch_up(&mut self) -> Result<(), SolveError> {
        let Self {
            params,
            wear_m,
            film,
            ws,
            sol_stick,
            sol_slip,
            film_tmp,
            film_caught,
            substeps,
            ..
        } = self;
        let mode = film.trend.mode();
        let sol = if mode == 0 { sol_stick } else { sol_slip };
        let (input, film_speed) = (film.lag_input, film.lag_film_speed_mps);
        let at = SealInput {
            velocity_mps: film_speed,
            ..input
        };
        *substeps += march(
            params,
            &at,
            wear_m,
            ws,
            &film.level,
            film.lag_s,
            film_tmp,
            sol,
        )?;
        // The skipped steps followed the trend of their drive (module docs of multirate.rs).
        let solved = Solved {
            mode,
            drive_mps: film.trend.drive_ahead(film.lag_s),
        };
        film_caught.clone_from(film);
        film_caught.advance(params, &input, sol, ws, film.lag_s, solved);
        std::mem::swap(film, film_caught);
        Ok(())
    }

    /// The return mapping with the film solved: stuck if the trial is within `fb_pred` (the
    /// extrapolated breakaway; None: that of the last film) and within the breakaway of the
    /// film solved at zero sliding speed, else slipping with the film solved at the slip
    /// speed.
    fn solved_mapping(
        &mut self,
        input: &SealInput,
        dt: f64,
        kt: f64,
        tr: &Trial,
        fb_pred: Option<f64>,
    ) -> Result<Mapped, SolveError> {
        let Self {
            params,
            state,
            wear_m,
            film,
            ws,
            sol_stick,
            sol_slip,
            film_tmp,
            film_rest,
            substeps,
            ..
        } = self;
        let from: &FilmState = if film.is_empty() { film_rest } else { film };
        let at = |v: f64| SealInput {
            velocity_mps: v,
            ..*input
        };
        // The film's step: this one and the ones since the last solve.
        let dt_film = dt + from.lag_s;
        let mut fb = fb_pred.unwrap_or(from.breakaway_n);
        let mut slip = (kt * tr.e_trial).abs() > fb;
        if !slip {
            *substeps += march(
                params,
                &at(0.0),
                wear_m,
                ws,
                &from.level,
                dt_film,
                film_tmp,
                sol_stick,
            )?;
            fb = sol_stick.breakaway_friction_n;
            slip = (kt * tr.e_trial).abs() > fb;
        }
        if !slip {
            return Ok(Mapped::stuck(state, tr, kt, true, fb));
        }
        let mut slip_film = |v: f64| -> Result<f64, SolveError> {
            *substeps += march(
                params,
                &at(v),
                wear_m,
                ws,
                &from.level,
                dt_film,
                film_tmp,
                sol_slip,
            )?;
            Ok(sol_slip.friction_n.abs())
        };
        let driven = Slip::driven(tr);
        let sl = if driven {
            let sl = Slip::new(state, tr, dt, fb, kt);
            slip_film(sl.v_slip)?;
            sl
        } else {
            // A slip the piston does not drive: the slip speed at which the film's kinetic
            // friction is the shear that is left, from the trend's friction of a vanishing
            // slip speed if the film was at rest, else from the breakaway.
            let dir = tr.e_trial.signum();
            let q_ref = (from.trend.creep_q_ahead(dir as i8, dt_film))
                .filter(|q| *q < (kt * tr.e_trial).abs())
                .unwrap_or(fb);
            let guess = Slip::new(state, tr, dt, q_ref, kt).v_slip.abs();
            let mut kinetic = |v: f64| slip_film(dir * v);
            let e_abs = tr.e_trial.abs();
            let speed = consistent_slip_speed(&mut kinetic, e_abs, kt, dt, fb, guess)?;
            Slip {
                dir,
                v_slip: dir * speed,
            }
        };
        let q_n = sol_slip.friction_n.abs();
        if !q_n.is_finite() {
            return Err(SolveError::NotConverged {
                iterations: sol_slip.iterations,
                residual: f64::INFINITY,
            });
        }
        Ok(if driven {
            Mapped::slip(state, tr, &sl, kt, q_n, true)
        } else {
            Mapped::creep(state, tr, &sl, kt, dt, q_n, true)
        })
    }

    /// Commit a step: film state, wear (while slipping, over the slip distance), stroke
    /// bookkeeping and outputs.
    fn commit(&mut self, input: &SealInput, dt: f64, s0: SlipState, m: Mapped) {
        let Mapped {
            mut s,
            slipped,
            solved,
            q_n,
            v_slip,
            mode,
            drive_mps,
            friction,
        } = m;
        // (film ratio min, mean, asperity share, iterations) of this step's film.
        let film_out = if solved {
            let sol = if slipped {
                &self.sol_slip
            } else {
                &self.sol_stick
            };
            let dt_film = dt + self.film.lag_s;
            let p = &self.params;
            let solved_as = Solved { mode, drive_mps };
            self.film
                .advance(p, input, sol, &self.ws, dt_film, solved_as);
            (
                sol.film_ratio_min,
                sol.film_ratio_mean,
                sol.asperity_load_share,
                sol.iterations,
            )
        } else {
            self.film.lag_s += dt;
            self.film.lag_input = *input;
            self.film.lag_film_speed_mps = v_slip;
            let l = &self.last;
            (
                l.film_ratio_min,
                l.film_ratio_mean,
                l.asperity_load_share,
                0,
            )
        };
        // The breakaway of this step: of its film, or extrapolated while stuck between solves.
        let fb = if solved || slipped {
            self.film.breakaway_n
        } else {
            q_n
        };
        let dist = (v_slip * dt).abs();
        if slipped && dist > 0.0 {
            // Wear (eqs. 25–27) over the slip distance |v_slip|·Δt, at the last solved film.
            // Two plain loops, not one with a running max: they vectorise (the max of
            // non-negative finite depths needs no NaN rule).
            for (w, rate) in self.wear_m.iter_mut().zip(&self.film.wear_per_m) {
                *w += rate * dist;
            }
            if let Some(m) = self.wear_max_m {
                self.wear_max_m = Some(numerics::largest(&self.wear_m, m));
            }
        }
        s.position_m = s0.position_m + input.velocity_mps * dt;
        let event = StepEvent {
            position_m: s.position_m,
            pressure_pa: input.pressure_pa,
            breakaway_n: fb,
            friction_n: friction,
            slipped,
        };
        s.strokes.update(&self.params.stroke_limits(), &event);
        let (_, clamped) = static_pressure::seal_modulus_pa(&self.params, input.temperature_c);
        let wear_max = match self.wear_max_m {
            Some(m) => m,
            None => {
                let m = numerics::largest(&self.wear_m, 0.0);
                self.wear_max_m = Some(m);
                m
            }
        };
        self.state = s;
        self.last = StepOutput {
            friction_force_n: friction,
            retraction_m: s.strokes.retraction_m(s.position_m),
            restoring_force_n: s.strokes.restoring_n(),
            first_restoring_force_n: s.strokes.first_restoring_n(),
            sliding_resistance_n: s.strokes.sliding_resistance_n(),
            film_ratio_min: film_out.0,
            film_ratio_mean: film_out.1,
            asperity_load_share: film_out.2,
            stuck: !slipped,
            wear_depth_max_m: wear_max,
            solver_iterations: film_out.3,
            breakaway_friction_n: fb,
            seal_deflection_m: s.deflection_m,
            slip_speed_mps: v_slip,
            piston_position_m: s.position_m,
            temperature_clamped: clamped,
        };
    }
}
