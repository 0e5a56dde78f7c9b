//! Stick/slip of the seal and piston retraction (paper §5.2, Fig. 18; DESIGN.md §3).
//!
//! State: axial seal deflection d [m] (> 0 towards the disc), piston position x [m], stuck
//! flag, stroke bookkeeping, and the per-cell wear depth of the seal surface (eqs. 25–27).
//!
//! Each step (velocity v, pressure, temperature, Δt):
//! * **stuck**: the seal tip moves with the piston, d ← d + vΔt, and the force on the piston
//!   is the seal's elastic force −k_t·d, as long as |k_t·d| ≤ breakaway friction
//!   (f_c·∫p_c at zero sliding speed, from a contact solve at V = 0). If it would exceed it,
//!   the seal slips: the force becomes the kinetic friction F_k of the contact solve at v
//!   (opposing v) and d is held at the value consistent with it, d = −F_k/k_t.
//! * **sliding**: force = F_k(v), d = −F_k/k_t; the seal re-sticks when v reverses or stops.
//! * A stroke starts when the piston starts extending (v > 0 after v ≤ 0); `retraction_m`
//!   = furthest position in the stroke − current position (≥ 0). `restoring_force_n` = largest
//!   breakaway friction during the stuck phase at the start of the current/last extension;
//!   `sliding_resistance_n` = largest friction magnitude during the current/last retraction.
//! * k_t = `seal_shear_stiffness_n_per_m`, or if 0, G(T)·π·D·W/section (simple shear of the
//!   seal body over its radial section).

use serde::{Deserialize, Serialize};

use super::solver::{self, ContactSolution, Film, Start, Workspace};

use super::static_pressure;
use super::{ParamError, SealInput, SealParams, SolveError, StepOutput, wear};

/// Velocities below this magnitude count as zero (no sliding) [m/s].
pub const VELOCITY_EPS_MPS: f64 = 1e-9;

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
enum Phase {
    #[default]
    Idle,
    Extending,
    Retracting,
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct SlipState {
    deflection_m: f64,
    position_m: f64,
    /// Sliding direction when not stuck (+1/−1); 0 = stuck.
    slip_dir: i8,
    phase: Phase,
    stroke_max_m: f64,
    restoring_n: f64,
    /// The stuck phase at the start of the current extension has ended.
    restoring_locked: bool,
    sliding_resistance_n: f64,
}

/// The last breakaway (V = 0) solve, reused while the seal stays stuck and (pressure,
/// temperature) moved less than [`SealDrag::breakaway_reuse_tolerance_n`] allows.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct BreakawayCache {
    pressure_pa: f64,
    temperature_c: f64,
    breakaway_n: f64,
    film_ratio_min: f64,
    film_ratio_mean: f64,
    asperity_load_share: f64,
}

/// Default of [`SealDrag::breakaway_reuse_tolerance_n`] [N].
pub const DEFAULT_BREAKAWAY_REUSE_TOLERANCE_N: f64 = 0.05;

/// The inputs of the last sliding solve, kept (with its solution) to skip the solves of the
/// following steps while they change less than [`SealDrag::skip_tolerance_n`] allows.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct KineticCache {
    pressure_pa: f64,
    temperature_c: f64,
    velocity_mps: f64,
    /// Largest per-cell wear grown since the solve [m].
    wear_drift_m: f64,
    /// Friction of that solve [N] and the measured |dF/dp| between it and the sliding solve
    /// before it at the same velocity [N/Pa] (None: none yet, no skipping). An Option, not a
    /// NaN sentinel: the FMU state is JSON, where a NaN is written as null and does not
    /// load back as an f64.
    friction_n: f64,
    slope_n_per_pa: Option<f64>,
}

/// Default of [`SealDrag::skip_tolerance_n`] [N] (as the breakaway reuse).
pub const DEFAULT_SKIP_TOLERANCE_N: f64 = 0.05;
/// Safety factor on the measured friction–pressure slope of the skip test.
pub const SKIP_SLOPE_FACTOR: f64 = 2.0;
/// A skipped sliding step must keep the velocity within this relative change of the solved
/// one (the film's speed dependence is not covered by the force bound).
pub const SKIP_VELOCITY_REL: f64 = 1e-3;
/// ... and the wear grown since within this fraction of σ.
pub const SKIP_WEAR_SIGMA: f64 = 1e-3;

/// The stateful seal: parameters, stick/slip deflection, wear, the warm-start fields of the
/// last converged solves (state: a restored copy continues bit-for-bit), solver workspace.
#[derive(Debug, Serialize, Deserialize)]
pub struct SealDrag {
    params: SealParams,
    last: StepOutput,
    state: SlipState,
    wear_m: Vec<f64>,
    /// Warm start [u | p_f | w] of the last converged V = 0 and sliding solves (empty = none).
    #[serde(default)]
    warm_static: Vec<f64>,
    #[serde(default)]
    warm_kinetic: Vec<f64>,
    #[serde(default)]
    breakaway_cache: Option<BreakawayCache>,
    /// Reuse the breakaway solve while the bound on its change, f_c·A·(|Δp| + |Δp_sc(ΔT)|)
    /// (A = π·D·W, the nominal band; ∂p_c/∂p_cyl ≤ 1), stays below this force [N]; 0 = off.
    #[serde(default = "default_reuse")]
    pub breakaway_reuse_tolerance_n: f64,
    /// Skip the sliding solve of a step (reuse the last sliding solution, its fields feed the
    /// wear) while the velocity is within [`SKIP_VELOCITY_REL`] of the solved one (same
    /// sign), the wear grown since is below [`SKIP_WEAR_SIGMA`]·σ and the estimated friction
    /// change stays below this force [N]; 0 = solve every sliding step. The estimate is
    /// max(f_c·A, [`SKIP_SLOPE_FACTOR`]·|dF/dp|)·|Δp| + f_c·A·|∂p_sc/∂T|·|ΔT|, with |dF/dp|
    /// measured between the last two sliding solves at the same velocity (f_c·A alone is not
    /// a bound while sliding: the hydrodynamic lift falls as the pressure rises, so the
    /// asperities take more than the added load); no skip before a slope is measured.
    /// Default [`DEFAULT_SKIP_TOLERANCE_N`]; tests/numerics_step.rs checks the outputs.
    #[serde(default = "default_skip")]
    pub skip_tolerance_n: f64,
    #[serde(default)]
    kinetic_cache: Option<KineticCache>,
    /// The last sliding solution (state: skipped steps reuse it).
    #[serde(default)]
    kinetic: ContactSolution,
    #[serde(skip)]
    ws: Workspace,
    /// Solution buffers of the step in progress (scratch).
    #[serde(skip)]
    sol_static: ContactSolution,
    #[serde(skip)]
    sol_kinetic: ContactSolution,
    /// A solve of the last step needed velocity continuation (diagnostics).
    #[serde(skip)]
    continued: bool,
    /// max(wear_m), kept up to date (wear only grows) instead of a scan of every cell in
    /// every step; None = to be recomputed (after a restore).
    #[serde(skip)]
    wear_max_m: Option<f64>,
    /// Scratch for the new warm states of a step (committed only if the step succeeds).
    #[serde(skip)]
    scratch_static: Vec<f64>,
    #[serde(skip)]
    scratch_kinetic: Vec<f64>,
}

fn default_reuse() -> f64 {
    DEFAULT_BREAKAWAY_REUSE_TOLERANCE_N
}

fn default_skip() -> f64 {
    DEFAULT_SKIP_TOLERANCE_N
}

impl Clone for SealDrag {
    /// The state; the workspace and the scratch solutions are not copied (caches and scratch
    /// only: every cached item is keyed by what it was built for).
    fn clone(&self) -> Self {
        let mut c = Self {
            params: self.params.clone(),
            last: self.last,
            state: self.state,
            wear_m: Vec::new(),
            warm_static: Vec::new(),
            warm_kinetic: Vec::new(),
            breakaway_cache: None,
            breakaway_reuse_tolerance_n: 0.0,
            skip_tolerance_n: 0.0,
            kinetic_cache: None,
            kinetic: ContactSolution::default(),
            ws: Workspace::default(),
            sol_static: ContactSolution::default(),
            sol_kinetic: ContactSolution::default(),
            continued: false,
            wear_max_m: None,
            scratch_static: Vec::new(),
            scratch_kinetic: Vec::new(),
        };
        c.clone_from(self);
        c
    }

    /// Copy the state into this instance's buffers (no allocation once they are large
    /// enough: the FMU's per-step backup).
    fn clone_from(&mut self, src: &Self) {
        // Every field is named (no `..`), so a field added to SealDrag fails to compile here
        // until it is either copied or listed as scratch.
        let Self {
            params,
            last,
            state,
            wear_m,
            warm_static,
            warm_kinetic,
            breakaway_cache,
            breakaway_reuse_tolerance_n,
            skip_tolerance_n,
            kinetic_cache,
            kinetic,
            wear_max_m,
            // Caches keyed by what they were built for, scratch and diagnostics.
            ws: _,
            sol_static: _,
            sol_kinetic: _,
            continued: _,
            scratch_static: _,
            scratch_kinetic: _,
        } = src;
        self.params.clone_from(params);
        self.last = *last;
        self.state = *state;
        self.wear_m.clone_from(wear_m);
        self.warm_static.clone_from(warm_static);
        self.warm_kinetic.clone_from(warm_kinetic);
        self.breakaway_cache = *breakaway_cache;
        self.breakaway_reuse_tolerance_n = *breakaway_reuse_tolerance_n;
        self.skip_tolerance_n = *skip_tolerance_n;
        self.kinetic_cache = *kinetic_cache;
        self.wear_max_m = *wear_max_m;
        clone_solution_into(&mut self.kinetic, kinetic);
    }
}

/// `dst = src.clone()` reusing dst's buffers. Every field is named (no `..`), so a field
/// added to [`ContactSolution`] fails to compile here instead of being silently dropped.
fn clone_solution_into(dst: &mut ContactSolution, src: &ContactSolution) {
    let ContactSolution {
        friction_n,
        friction_viscous_n,
        friction_asperity_n,
        breakaway_friction_n,
        static_contact_force_n,
        asperity_load_n,
        fluid_load_n,
        film_ratio_min,
        film_ratio_mean,
        asperity_load_share,
        contact_width_m,
        iterations,
        residual,
        converged,
        reynolds_sweeps,
        deflection_sweeps,
        temperature_clamped,
        continuation_steps,
        nx,
        ny,
        fluid_pressure_pa,
        asperity_pressure_pa,
        static_pressure_pa,
        separation_m,
        film_m,
        seal_deflection_m,
        piston_deflection_m,
    } = src;
    dst.friction_n = *friction_n;
    dst.friction_viscous_n = *friction_viscous_n;
    dst.friction_asperity_n = *friction_asperity_n;
    dst.breakaway_friction_n = *breakaway_friction_n;
    dst.static_contact_force_n = *static_contact_force_n;
    dst.asperity_load_n = *asperity_load_n;
    dst.fluid_load_n = *fluid_load_n;
    dst.film_ratio_min = *film_ratio_min;
    dst.film_ratio_mean = *film_ratio_mean;
    dst.asperity_load_share = *asperity_load_share;
    dst.contact_width_m = *contact_width_m;
    dst.iterations = *iterations;
    dst.residual = *residual;
    dst.converged = *converged;
    dst.reynolds_sweeps = *reynolds_sweeps;
    dst.deflection_sweeps = *deflection_sweeps;
    dst.temperature_clamped = *temperature_clamped;
    dst.continuation_steps = *continuation_steps;
    dst.nx = *nx;
    dst.ny = *ny;
    dst.fluid_pressure_pa.clone_from(fluid_pressure_pa);
    dst.asperity_pressure_pa.clone_from(asperity_pressure_pa);
    dst.static_pressure_pa.clone_from(static_pressure_pa);
    dst.separation_m.clone_from(separation_m);
    dst.film_m.clone_from(film_m);
    dst.seal_deflection_m.clone_from(seal_deflection_m);
    dst.piston_deflection_m.clone_from(piston_deflection_m);
}

impl SealDrag {
    pub fn new(params: SealParams) -> Result<Self, ParamError> {
        params.validate()?;
        let n = params.nx() * params.ny();
        Ok(Self {
            params,
            last: StepOutput::default(),
            state: SlipState::default(),
            wear_m: vec![0.0; n],
            warm_static: Vec::with_capacity(3 * n),
            warm_kinetic: Vec::with_capacity(3 * n),
            breakaway_cache: None,
            breakaway_reuse_tolerance_n: DEFAULT_BREAKAWAY_REUSE_TOLERANCE_N,
            skip_tolerance_n: DEFAULT_SKIP_TOLERANCE_N,
            kinetic_cache: None,
            kinetic: ContactSolution::default(),
            ws: Workspace::default(),
            sol_static: ContactSolution::default(),
            sol_kinetic: ContactSolution::default(),
            continued: false,
            wear_max_m: Some(0.0),
            scratch_static: Vec::with_capacity(3 * n),
            scratch_kinetic: Vec::with_capacity(3 * n),
        })
    }
    pub fn params(&self) -> &SealParams {
        &self.params
    }
    /// Outputs of the last step (the state at t = 0 before any step).
    pub fn output(&self) -> StepOutput {
        self.last
    }
    /// Per-cell wear depth of the seal surface [m] (row-major, x fastest).
    pub fn wear_depth_m(&self) -> &[f64] {
        &self.wear_m
    }

    /// Whether a contact solve of the last step needed velocity continuation (the direct
    /// solve did not converge). Such a step allocates: the continuation's intermediate
    /// solutions are dropped with their buffers (`solver::solve_contact_from`).
    pub fn last_step_continued(&self) -> bool {
        self.continued
    }

    /// Seal shear stiffness k_t [N/m] at temperature `t_c`.
    pub fn shear_stiffness_n_per_m(&self, t_c: f64) -> f64 {
        let p = &self.params;
        if p.seal_shear_stiffness_n_per_m > 0.0 {
            return p.seal_shear_stiffness_n_per_m;
        }
        let (e, _) = static_pressure::seal_modulus_pa(p, t_c);
        static_pressure::seal_shear_modulus_pa(p, e)
            * std::f64::consts::PI
            * p.piston_diameter_m
            * p.seal_width_m
            / p.radial_section_m()
    }

    /// Contact solve at velocity `v` into `out` (buffers reused), warm-started from the given
    /// packed state; the new converged state is written to `new_warm` (the caller commits it
    /// only on success).
    fn solve(
        &mut self,
        input: &SealInput,
        v: f64,
        warm: &[f64],
        new_warm: &mut Vec<f64>,
        out: &mut ContactSolution,
    ) -> Result<(), SolveError> {
        let inp = SealInput {
            velocity_mps: v,
            ..*input
        };
        // A warm state holds 3 values per solved cell: nx·ny, or ny for the one-column
        // (axisymmetric) solve; the solver starts cold if it does not fit its grid.
        let start = if self.ws.load_warm_state(warm, warm.len() / 3) {
            Start::Warm
        } else {
            Start::Cold
        };
        let mut r = solver::solve_contact_into(
            &self.params,
            &inp,
            Some(&self.wear_m),
            Film::Coupled,
            &mut self.ws,
            start,
            out,
        );
        if start == Start::Warm && matches!(r, Err(SolveError::NotConverged { .. })) {
            r = solver::solve_contact_into(
                &self.params,
                &inp,
                Some(&self.wear_m),
                Film::Coupled,
                &mut self.ws,
                Start::Cold,
                out,
            );
        }
        r?;
        self.continued |= out.continuation_steps > 0;
        self.ws.warm_state(new_warm);
        Ok(())
    }

    /// The sliding contact at velocity `v`: the last sliding solution if the step may skip
    /// (see [`SealDrag::skip_tolerance_n`]; `sliding` = Some(false)), else a solve into `out`
    /// (Some(true)). Returns (iterations, friction, breakaway friction).
    fn kinetic_solve(
        &mut self,
        input: &SealInput,
        v: f64,
        new_warm: &mut Vec<f64>,
        out: &mut ContactSolution,
        sliding: &mut Option<bool>,
    ) -> Result<(u32, f64, f64), SolveError> {
        let sigma = self.params.composite_roughness_m();
        if self.skip_tolerance_n > 0.0
            && let Some(c) = self.kinetic_cache
            && let Some(slope) = c.slope_n_per_pa.filter(|s| s.is_finite())
            && c.velocity_mps.signum() == v.signum()
            && (c.velocity_mps - v).abs() <= SKIP_VELOCITY_REL * c.velocity_mps.abs()
            && c.wear_drift_m <= SKIP_WEAR_SIGMA * sigma
            // The wear update of a skipped step reads these per cell (a restored state is
            // host input: never index past them).
            && self.kinetic.film_m.len() == self.wear_m.len()
            && self.kinetic.asperity_pressure_pa.len() == self.wear_m.len()
        {
            // The temperature part of the breakaway bound, plus the pressure part with the
            // larger of f_c·A and the measured slope.
            let t_only = BreakawayCache {
                pressure_pa: input.pressure_pa,
                temperature_c: c.temperature_c,
                ..Default::default()
            };
            let p = &self.params;
            let fa = p.dry_friction_coefficient
                * std::f64::consts::PI
                * p.piston_diameter_m
                * p.seal_width_m;
            let estimate = self.breakaway_change_bound_n(&t_only, input)
                + fa.max(SKIP_SLOPE_FACTOR * slope) * (input.pressure_pa - c.pressure_pa).abs();
            if estimate <= self.skip_tolerance_n {
                *sliding = Some(false);
                let k = &self.kinetic;
                return Ok((0, k.friction_n, k.breakaway_friction_n));
            }
        }
        let warm = std::mem::take(&mut self.warm_kinetic);
        let r = self.solve(input, v, &warm, new_warm, out);
        self.warm_kinetic = warm;
        r?;
        *sliding = Some(true);
        Ok((out.iterations, out.friction_n, out.breakaway_friction_n))
    }

    /// Bound on the change of the breakaway friction between the cached inputs and these.
    fn breakaway_change_bound_n(&self, c: &BreakawayCache, input: &SealInput) -> f64 {
        let p = &self.params;
        let area = std::f64::consts::PI * p.piston_diameter_m * p.seal_width_m;
        let m = |t: f64| {
            let (e, _) = static_pressure::seal_modulus_pa(p, t);
            let nu = p.seal_poisson_ratio;
            e / (1.0 - nu * nu) * (1.0 + nu) * p.seal_thermal_expansion_per_k
        };
        // |∂p_sc/∂T| ≤ E/(1−ν²)(1+ν)α_s + |dE/dT|/E·p_sc (eq. 19), p_sc ≤ p_cyl + 1e7 Pa.
        let dpsc_dt = m(input.temperature_c).max(m(c.temperature_c))
            + 0.01364e6 * p.seal_modulus_factor / 5e6 * (input.pressure_pa.abs() + 1e7);
        p.dry_friction_coefficient
            * area
            * ((input.pressure_pa - c.pressure_pa).abs()
                + dpsc_dt * (input.temperature_c - c.temperature_c).abs())
    }

    /// Advance the stick/slip state and solve the contact over a step of `dt_s` seconds.
    /// On error the state is left unchanged.
    pub fn step(&mut self, input: &SealInput, dt_s: f64) -> Result<StepOutput, SolveError> {
        if !(dt_s.is_finite() && dt_s >= 0.0) {
            return Err(SolveError::InvalidInput(format!(
                "dt_s = {dt_s} must be finite and >= 0"
            )));
        }
        if !input.temperature_c.is_finite() {
            return Err(SolveError::InvalidInput(
                "temperature_c is not finite".into(),
            ));
        }
        let v = input.velocity_mps;
        if !v.is_finite() {
            return Err(SolveError::InvalidInput(
                "velocity_mps is not finite".into(),
            ));
        }
        let kt = self.shear_stiffness_n_per_m(input.temperature_c);
        self.continued = false;
        let dir: i8 = if v > VELOCITY_EPS_MPS {
            1
        } else if v < -VELOCITY_EPS_MPS {
            -1
        } else {
            0
        };
        let mut s = self.state;
        // Stroke bookkeeping.
        if dir > 0 && s.phase != Phase::Extending {
            s.phase = Phase::Extending;
            s.stroke_max_m = s.position_m;
            s.restoring_n = 0.0;
            s.restoring_locked = false;
        } else if dir < 0 && s.phase != Phase::Retracting {
            s.phase = Phase::Retracting;
            s.sliding_resistance_n = 0.0;
        }
        s.position_m += v * dt_s;
        s.stroke_max_m = s.stroke_max_m.max(s.position_m);
        // Re-stick on stop or reversal.
        if s.slip_dir != 0 && dir != s.slip_dir {
            s.slip_dir = 0;
        }
        let mut iterations = 0u32;
        let mut film_outputs = (
            self.last.film_ratio_min,
            self.last.film_ratio_mean,
            self.last.asperity_load_share,
        );
        // New warm states go to scratch buffers; `self` changes only at the end (transactional).
        let mut new_static = std::mem::take(&mut self.scratch_static);
        let mut new_kinetic = std::mem::take(&mut self.scratch_kinetic);
        let mut static_solved = false;
        let mut kinetic_solved = false;
        let mut new_cache = self.breakaway_cache;
        // The step's solutions go to scratch buffers too (swapped in on commit).
        let mut sol_static = std::mem::take(&mut self.sol_static);
        let mut sol_kinetic = std::mem::take(&mut self.sol_kinetic);
        // Sliding this step: Some(true) = solved into `sol_kinetic`, Some(false) = the last
        // sliding solution (`self.kinetic`) reused within the skip tolerance.
        let mut sliding: Option<bool> = None;
        let result = (|| -> Result<(f64, f64), SolveError> {
            let friction;
            let breakaway;
            if s.slip_dir == 0 {
                let reuse = self.breakaway_cache.filter(|c| {
                    self.breakaway_reuse_tolerance_n > 0.0
                        && self.breakaway_change_bound_n(c, input)
                            <= self.breakaway_reuse_tolerance_n
                });
                let c = match reuse {
                    Some(c) => c,
                    None => {
                        let warm = std::mem::take(&mut self.warm_static);
                        let r = self.solve(input, 0.0, &warm, &mut new_static, &mut sol_static);
                        self.warm_static = warm;
                        r?;
                        let sol0 = &sol_static;
                        static_solved = true;
                        iterations += sol0.iterations;
                        let c = BreakawayCache {
                            pressure_pa: input.pressure_pa,
                            temperature_c: input.temperature_c,
                            breakaway_n: sol0.breakaway_friction_n,
                            film_ratio_min: sol0.film_ratio_min,
                            film_ratio_mean: sol0.film_ratio_mean,
                            asperity_load_share: sol0.asperity_load_share,
                        };
                        new_cache = Some(c);
                        c
                    }
                };
                film_outputs = (c.film_ratio_min, c.film_ratio_mean, c.asperity_load_share);
                breakaway = c.breakaway_n;
                let d_trial = s.deflection_m + v * dt_s;
                if (kt * d_trial).abs() <= breakaway {
                    s.deflection_m = d_trial;
                    friction = -kt * d_trial;
                } else if dir == 0 {
                    // Load dropped below the held deflection: the seal slides back to the limit.
                    s.deflection_m = d_trial.signum() * breakaway / kt;
                    friction = -kt * s.deflection_m;
                } else {
                    let sol = self.kinetic_solve(
                        input,
                        v,
                        &mut new_kinetic,
                        &mut sol_kinetic,
                        &mut sliding,
                    )?;
                    kinetic_solved = sliding == Some(true);
                    iterations += sol.0;
                    s.slip_dir = dir;
                    friction = sol.1;
                    s.deflection_m = -friction / kt;
                }
            } else {
                let sol =
                    self.kinetic_solve(input, v, &mut new_kinetic, &mut sol_kinetic, &mut sliding)?;
                kinetic_solved = sliding == Some(true);
                iterations += sol.0;
                breakaway = sol.2;
                friction = sol.1;
                s.deflection_m = -friction / kt;
            }
            Ok((friction, breakaway))
        })();
        let commit = |me: &mut Self, ok: bool, ns: Vec<f64>, nk: Vec<f64>| {
            let (mut ns, mut nk) = (ns, nk);
            if ok && static_solved {
                std::mem::swap(&mut me.warm_static, &mut ns);
            }
            if ok && kinetic_solved {
                std::mem::swap(&mut me.warm_kinetic, &mut nk);
            }
            me.scratch_static = ns;
            me.scratch_kinetic = nk;
        };
        self.sol_static = sol_static;
        let (friction, breakaway) = match result {
            Ok(x) => x,
            Err(e) => {
                self.sol_kinetic = sol_kinetic;
                commit(self, false, new_static, new_kinetic);
                return Err(e);
            }
        };
        if !(friction.is_finite() && s.deflection_m.is_finite()) {
            self.sol_kinetic = sol_kinetic;
            commit(self, false, new_static, new_kinetic);
            return Err(SolveError::NotConverged {
                iterations,
                residual: f64::INFINITY,
            });
        }
        commit(self, true, new_static, new_kinetic);
        if sliding == Some(true) {
            // The fresh sliding solution becomes the one later steps may reuse.
            std::mem::swap(&mut self.kinetic, &mut sol_kinetic);
            let f = self.kinetic.friction_n;
            // |dF/dp| from the previous sliding solve at the same velocity and temperature.
            let slope = match self.kinetic_cache {
                Some(c)
                    if c.velocity_mps == v
                        && c.temperature_c == input.temperature_c
                        && c.pressure_pa != input.pressure_pa =>
                {
                    Some((f - c.friction_n).abs() / (input.pressure_pa - c.pressure_pa).abs())
                }
                _ => None,
            };
            self.kinetic_cache = Some(KineticCache {
                pressure_pa: input.pressure_pa,
                temperature_c: input.temperature_c,
                velocity_mps: v,
                wear_drift_m: 0.0,
                friction_n: f,
                slope_n_per_pa: slope,
            });
        }
        self.sol_kinetic = sol_kinetic;
        self.breakaway_cache = new_cache;
        // Restoring force: breakaway during the stuck start of the extension.
        if s.phase == Phase::Extending && !s.restoring_locked {
            if s.slip_dir == 0 {
                s.restoring_n = s.restoring_n.max(breakaway);
            } else {
                s.restoring_locked = true;
                s.restoring_n = s.restoring_n.max(breakaway);
            }
        }
        if s.phase == Phase::Retracting {
            s.sliding_resistance_n = s.sliding_resistance_n.max(friction.abs());
        }
        // Wear (eqs. 25–27) only while sliding: sliding distance |v|·Δt.
        let (mut lam_min, mut lam_mean, mut share) = film_outputs;
        if sliding.is_some() {
            let sol = &self.kinetic;
            let sigma = self.params.composite_roughness_m();
            let mut grown: f64 = 0.0;
            let mut wmax = self.wear_max_m.unwrap_or(0.0);
            for (k, w) in self.wear_m.iter_mut().enumerate() {
                let lam = sol.film_m[k] / sigma;
                let inc = wear::wear_increment_m(
                    self.params.wear_coefficient,
                    lam,
                    sol.asperity_pressure_pa[k],
                    self.params.seal_hardness_pa,
                    v * dt_s,
                );
                *w += inc;
                grown = grown.max(inc.abs());
                wmax = wmax.max(*w);
            }
            if self.wear_max_m.is_some() {
                self.wear_max_m = Some(wmax);
            }
            if let Some(c) = self.kinetic_cache.as_mut() {
                c.wear_drift_m += grown;
            }
            lam_min = sol.film_ratio_min;
            lam_mean = sol.film_ratio_mean;
            share = sol.asperity_load_share;
            // Wear changed the film: the cached breakaway is stale.
            self.breakaway_cache = None;
        }
        let (_, clamped) = static_pressure::seal_modulus_pa(&self.params, input.temperature_c);
        self.state = s;
        self.last = StepOutput {
            friction_force_n: friction,
            retraction_m: (s.stroke_max_m - s.position_m).max(0.0),
            restoring_force_n: s.restoring_n,
            sliding_resistance_n: s.sliding_resistance_n,
            film_ratio_min: lam_min,
            film_ratio_mean: lam_mean,
            asperity_load_share: share,
            stuck: s.slip_dir == 0,
            wear_depth_max_m: match self.wear_max_m {
                Some(m) => m,
                None => {
                    let m = self.wear_m.iter().cloned().fold(0.0, f64::max);
                    self.wear_max_m = Some(m);
                    m
                }
            },
            solver_iterations: iterations,
            breakaway_friction_n: breakaway,
            seal_deflection_m: s.deflection_m,
            piston_position_m: s.position_m,
            temperature_clamped: clamped,
        };
        Ok(self.last)
    }
}
