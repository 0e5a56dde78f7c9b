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

use super::mapping::{self, FilmSolves, FilmStart, Mapped, SlipState, Solved, Step};
use super::multirate::{Sample, Trend};
use super::solver::{self, ContactSolution, SolveRequest, Workspace};
use super::stroke::StepEvent;
use super::transient::{self, FilmLevel};
use crate::numerics;

use super::static_pressure;
use super::{ParamError, SealInput, SealParams, SolveError, StepOutput, wear};

/// A film step that does not converge is retried with up to 2^MAX_HALVINGS sub-steps.
pub const MAX_HALVINGS: u32 = 12;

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

/// The film solves of one step ([`FilmSolves`]) over the seal's film state, scratch and
/// workspace: each a [`march`] from the film the step starts from (the last time level, or
/// on a first step the rest state).
struct Films<'a> {
    params: &'a SealParams,
    wear_m: &'a [f64],
    film: &'a mut FilmState,
    film_rest: &'a FilmState,
    /// The film before a catch-up (swapped back if the step fails).
    film_caught: &'a mut FilmState,
    ws: &'a mut Workspace,
    sol_stick: &'a mut ContactSolution,
    sol_slip: &'a mut ContactSolution,
    film_tmp: &'a mut FilmLevel,
    substeps: &'a mut u32,
    input: &'a SealInput,
}

impl Films<'_> {
    fn from(&self) -> &FilmState {
        if self.film.is_empty() {
            self.film_rest
        } else {
            self.film
        }
    }
}

impl FilmSolves for Films<'_> {
    fn start(&self) -> FilmStart {
        let f = self.from();
        FilmStart {
            breakaway_n: f.breakaway_n,
            lag_s: f.lag_s,
            trend: f.trend,
        }
    }

    /// One solve over the time the film lags, at the sliding speed, pressure and temperature
    /// of the steps it skipped, in their mode. The film before is kept in `film_caught`.
    fn catch_up(&mut self) -> Result<(), SolveError> {
        let film = &mut *self.film;
        let mode = film.trend.mode();
        let sol = if mode == 0 {
            &mut *self.sol_stick
        } else {
            &mut *self.sol_slip
        };
        let (input, film_speed) = (film.lag_input, film.lag_film_speed_mps);
        let at = SealInput {
            velocity_mps: film_speed,
            ..input
        };
        let (params, ws) = (self.params, &mut *self.ws);
        *self.substeps += march(
            params,
            &at,
            self.wear_m,
            ws,
            &film.level,
            film.lag_s,
            self.film_tmp,
            sol,
        )?;
        // The skipped steps followed the trend of their drive (module docs of multirate.rs).
        let solved = Solved {
            mode,
            drive_mps: film.trend.drive_ahead(film.lag_s),
        };
        self.film_caught.clone_from(film);
        (self.film_caught).advance(params, &input, sol, ws, film.lag_s, solved);
        std::mem::swap(film, self.film_caught);
        Ok(())
    }

    fn undo_catch_up(&mut self) {
        std::mem::swap(self.film, self.film_caught);
    }

    fn at_rest(&mut self, dt_film_s: f64) -> Result<f64, SolveError> {
        let at = SealInput {
            velocity_mps: 0.0,
            ..*self.input
        };
        let from = if self.film.is_empty() {
            &self.film_rest.level
        } else {
            &self.film.level
        };
        *self.substeps += march(
            self.params,
            &at,
            self.wear_m,
            self.ws,
            from,
            dt_film_s,
            self.film_tmp,
            self.sol_stick,
        )?;
        Ok(self.sol_stick.breakaway_friction_n)
    }

    fn sliding(&mut self, v_mps: f64, dt_film_s: f64) -> Result<f64, SolveError> {
        let at = SealInput {
            velocity_mps: v_mps,
            ..*self.input
        };
        let from = if self.film.is_empty() {
            &self.film_rest.level
        } else {
            &self.film.level
        };
        *self.substeps += march(
            self.params,
            &at,
            self.wear_m,
            self.ws,
            from,
            dt_film_s,
            self.film_tmp,
            self.sol_slip,
        )?;
        Ok(self.sol_slip.friction_n.abs())
    }

    fn solution(&self, slipped: bool) -> &ContactSolution {
        if slipped {
            self.sol_slip
        } else {
            self.sol_stick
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
        input.check()?;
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
            let req = SolveRequest::steady(&self.params, &rest).with_wear(Some(&self.wear_m));
            solver::solve_contact_into(&req, &mut self.ws, &mut self.sol_stick)?;
            self.film_rest
                .set_from(&self.params, &rest, &self.sol_stick, &self.ws);
        }
        let s0 = self.state;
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
            film_caught,
            substeps,
            ..
        } = self;
        let st = Step {
            params,
            state,
            input,
            dt_s,
            kt_n_per_m: kt,
        };
        let mut films = Films {
            params,
            wear_m,
            film,
            film_rest,
            film_caught,
            ws,
            sol_stick,
            sol_slip,
            film_tmp,
            substeps,
            input,
        };
        let m = mapping::map(&st, &mut films)?;
        self.commit(input, dt_s, s0, m);
        Ok(self.last)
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
