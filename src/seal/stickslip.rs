//! Stick/slip of the seal and piston retraction (paper §5.2, Fig. 18; DESIGN.md §3), with the
//! film carried as state and advanced implicitly in time (eqs. 4–5 with their time terms).
//!
//! State: axial seal deflection d \[m\] (> 0 towards the disc), piston position x \[m\], stroke
//! bookkeeping, the per-cell wear depth of the seal surface (eqs. 25–27), the film of the
//! last time level ([`FilmLevel`]: fluid content ρ·g and separation per cell, the solver's
//! Newton start, the breakaway f_c·∫p_c of that state) and the film's [`Lag`] (`multirate.rs`).
//!
//! Each step (velocity v, pressure, temperature, Δt) is an **elasto-plastic return mapping**
//! on the shear of the seal body e = d − s(p), where s(p) is the pressure-driven shift of
//! the seal's neutral position into the groove's roll-back chamfer (`groove.rs`; 0 for a
//! square groove):
//! * elastic predictor: the seal tip moves with the piston, d_trial = d + v·Δt, and the
//!   neutral position moves with the pressure, e_trial = d_trial − s(p);
//! * if |k_t·e_trial| ≤ F_b (the breakaway of the film at zero sliding speed, from a time
//!   step of the film at V = 0) the seal sticks: d = d_trial, force on the piston −k_t·e. A
//!   slip that goes on keeps slipping down to F_b less the slip solve's force resolution
//!   (`mapping::stick_margin_n`), so a kinetic friction just under the breakaway does not
//!   stick and slip on alternate steps;
//! * else it slips **in the direction of its shear**, never of the piston velocity, and
//!   the force is the kinetic friction F_k of the film step at the slip speed, opposing the
//!   slip: e = sign(e_trial)·F_k/k_t (F_k capped at k_t·|e_trial|: a slip only relaxes the
//!   shear). While the piston drives the slip (v − ṡ the way of the shear), the slip speed
//!   is that motion while the slip goes on, and the overshoot e_trial − sign(e_trial)·F_b/k_t
//!   over Δt on its first step. A slip the piston does not drive (the creep of a seal whose
//!   breakaway fell under its held shear, or the piston moving against the shear) slips at
//!   the **consistent** speed: the root v of F_k(v) = k_t·(|e_trial| − v·Δt), the film's
//!   kinetic friction at the slip speed equal to the shear the slip leaves
//!   (a bracketed root over film solves, `numerics/root.rs`). So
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
//! * A film step that does not converge is retried as 2, 4, … 2^[`MAX_HALVINGS`](super::films::MAX_HALVINGS) sub-steps
//!   from the same state (for a short enough step the storage terms make the Jacobian
//!   regular: docs/physics.md, "Time terms").
//! * Strokes (what `retraction`, `restoring_force` and `sliding_resistance` refer to) are
//!   told apart by travel with hysteresis, never by the sign of the velocity
//!   ([`stroke`](super::stroke)).
//! * k_t = `seal_shear_stiffness_factor` × (`seal_shear_stiffness_n_per_m`, or if 0,
//!   G(T)·π·D·W/section: simple shear of the seal body over its radial section).

use serde::{Deserialize, Serialize};

use super::films::{FilmLevel, FilmOut, Films, Scratch};
use super::mapping::{Answer, Machine, Mapped, Next, SlipState, Step};
use super::multirate::Lag;
use super::solver::ContactSolution;
use super::stroke::StepEvent;
use crate::numerics;

use super::static_pressure;
use super::{ParamError, SealInput, SealParams, SolveError, StepOutput};

/// The stateful seal: parameters, stick/slip deflection, wear, the film of the last time
/// level and its lag (a restored copy continues bit-for-bit), the film solves' scratch.
#[derive(Debug, Serialize, Deserialize)]
pub struct SealDrag {
    params: SealParams,
    last: StepOutput,
    state: SlipState,
    wear_m: Vec<f64>,
    film: FilmLevel,
    lag: Lag,
    /// The workspace, the step's solutions and scratch film levels.
    #[serde(skip)]
    scratch: Scratch,
    /// max(wear_m), kept up to date (wear only grows) instead of a scan of every cell in
    /// every step; None = to be recomputed (after a restore).
    #[serde(skip)]
    wear_max_m: Option<f64>,
}

// A copy is the state; the scratch is not copied (no allocation once the buffers are large
// enough).
clone_by_fields!(SealDrag, new: |s| Self::empty(s.params.clone()),
    copy: [params, last, state, wear_m, film, lag, wear_max_m],
    keep: [scratch],
);

impl SealDrag {
    fn empty(params: SealParams) -> Self {
        Self {
            params,
            last: StepOutput::default(),
            state: SlipState::default(),
            wear_m: Vec::new(),
            film: FilmLevel::default(),
            lag: Lag::default(),
            scratch: Scratch::default(),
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
            &self.scratch.sol_stick
        } else {
            &self.scratch.sol_slip
        }
    }

    /// Whether the seal has taken a step (its film carries a time level; kept in FMU states).
    pub fn has_stepped(&self) -> bool {
        !self.film.is_empty()
    }

    /// Sub-steps the film solves of the last step took (1 per solve when none was split;
    /// 0 for a step of length 0).
    pub fn last_step_substeps(&self) -> u32 {
        self.scratch.substeps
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
        self.lag.check(n)?;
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
        let (e, _) = static_pressure::seal_modulus_pa(&self.params, t_c);
        static_pressure::seal_shear_stiffness_n_per_m(&self.params, e)
    }

    /// Advance the stick/slip state and the film over a step of `dt_s` seconds (module docs):
    /// the return mapping (`mapping.rs`), whose requests the step's film (`films.rs`)
    /// answers, then the commit. On error the state is left unchanged. A step of length 0
    /// changes nothing.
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
        // E(T), once: the shear stiffness of this step and the clamp flag of its output.
        let (e_pa, clamped) = static_pressure::seal_modulus_pa(&self.params, input.temperature_c);
        let kt = static_pressure::seal_shear_stiffness_n_per_m(&self.params, e_pa);
        let s0 = self.state;
        let Self {
            params,
            state,
            wear_m,
            film,
            lag,
            scratch,
            ..
        } = self;
        let mut films = Films::new(params, wear_m, film, lag, scratch);
        let mut mapping = Machine::new(Step {
            params,
            state,
            input,
            dt_s,
            kt_n_per_m: kt,
        });
        // The mapping asks, the film answers, until the step is mapped.
        let mut answer = Answer::Begin;
        let m = loop {
            answer = match mapping.next(answer)? {
                Next::Solve(request) => films.solve(request)?,
                Next::Done(m) => break m,
            };
        };
        let film_out = films.commit(input, &m, dt_s);
        self.commit(input, dt_s, s0, m, film_out, clamped);
        Ok(self.last)
    }

    /// Commit a mapped step whose film is committed (`film_out`: its outputs if it was
    /// solved): wear (while slipping, over the slip distance), stroke bookkeeping and outputs.
    fn commit(
        &mut self,
        input: &SealInput,
        dt: f64,
        s0: SlipState,
        m: Mapped,
        film_out: Option<FilmOut>,
        clamped: bool,
    ) {
        let Mapped {
            mut s,
            slipped,
            solved,
            q_n,
            v_slip,
            friction,
            ..
        } = m;
        // (film ratio min, mean, asperity share, iterations) of this step's film.
        let l = &self.last;
        let film_out = film_out.unwrap_or((
            l.film_ratio_min,
            l.film_ratio_mean,
            l.asperity_load_share,
            0,
        ));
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
            for (w, rate) in self.wear_m.iter_mut().zip(&self.lag.wear_per_m) {
                *w += rate * dist;
            }
            if let Some(m) = self.wear_max_m {
                self.wear_max_m = Some(numerics::largest(&self.wear_m, m));
            }
        }
        let wear_max = match self.wear_max_m {
            Some(m) => m,
            None => {
                let m = numerics::largest(&self.wear_m, 0.0);
                self.wear_max_m = Some(m);
                m
            }
        };
        s.position_m = s0.position_m + input.velocity_mps * dt;
        let event = StepEvent {
            position_m: s.position_m,
            pressure_pa: input.pressure_pa,
            breakaway_n: fb,
            friction_n: friction,
            slipped,
        };
        s.strokes.update(&self.params.stroke_limits(), &event);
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
