//! The coupled contact solve (paper §4.1, Fig. 13): static pressure → film → Reynolds →
//! asperity contact → deformation → film update, iterated to a converged film.
//!
//! **Sign convention — the one place that converts.** At the API, velocity > 0 is extension
//! (towards the disc) and forces > 0 push the piston towards the disc. The paper's V (piston
//! surface velocity along +y, from the air side towards the fluid side) is positive on
//! retraction: `V = −velocity` ([`paper_velocity`]); a force along +y on the piston is a force
//! away from the disc: `F_api = −F_y` ([`api_force`]).
//!
//! **Unknowns and balance.** u (seal surface deflection, > 0 opens the gap) and the fluid
//! pressure p_f on the cell grid. The mean-plane separation is
//! `h = h_ref + u + (w_rod − w_rod^{p0}) + wear + δ` (eq. 28 with eq. 6's δ), where
//! `h_ref = σ·F_{3/2}⁻¹(p_sc/k_gw)` is the installed state in which the asperities alone carry
//! the static pressure (what eqs. 23–24 approximate). The equations: Reynolds (eqs. 3–5, 29,
//! with the cavitation complementarity and, for a time step, the time term of eqs. 4–5), the
//! layer equation eq. 20 `G·b·∇²u = p_sc − (p_f + p_c)`, and GW (eqs. 7–11).
//!
//! **Method** (both solver kinds, docs/physics.md): semi-smooth Newton on the whole coupled
//! system, one column at a time (`linenewton`; exact for the default axisymmetric seal, solved
//! on one column), globalised by an Armijo line search on the merit ½‖(φ, B)‖², with
//! pseudo-transient continuation when the line search finds no descent; the piston deformation
//! (eqs. 12–14) lagged one iteration. `ReferenceSor` also re-solves the Reynolds pressure by
//! the paper's projected point SOR (β_h = 1.59) at every evaluated film. Converged when the
//! undamped Newton step is below `tolerance` (ε_h) in film (σ) and pressure (relative).
//!
//! Entry points: [`solve_transient_into`] (one implicit time step from a film level, the
//! product's path through `SealDrag`), and the steady equations [`solve_contact_from`] /
//! [`solve_point`] with their continuation fallbacks (`sealdrag solve --direct`, tests).

use crate::numerics::diffusion::LinearSolveError;
use crate::numerics::sor::{self, SorParams};

use super::contact::{self, Asperity};
use super::elastic::PistonKernel;
use super::friction::{self, FrictionFields};
use super::linenewton::{self, LineBuffers, LineNewton};
use super::reynolds::ReynoldsSystem;
use super::static_pressure::{self, StaticContact, T_ACCEPT_MAX_C, T_ACCEPT_MIN_C};
use super::{SealInput, SealParams, SolveError, SolverKind, film, fluid};

/// The paper's V from the API velocity (the single conversion of velocities).
pub fn paper_velocity(velocity_mps: f64) -> f64 {
    -velocity_mps
}

/// API force (towards the disc) from a force along the paper's +y (the single conversion).
pub fn api_force(force_y_n: f64) -> f64 {
    -force_y_n
}

/// A converged point of the contact.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ContactSolution {
    /// Total friction on the piston [N], > 0 towards the disc (opposes the motion). At zero
    /// velocity the direction is undefined and the breakaway magnitude is reported.
    pub friction_n: f64,
    /// Viscous part (Couette + Poiseuille, eq. 31) [N], API sign.
    pub friction_viscous_n: f64,
    /// Asperity part (eq. 32) [N], API sign.
    pub friction_asperity_n: f64,
    /// Breakaway (maximum static) friction f_c·∫p_c dA [N], magnitude.
    pub breakaway_friction_n: f64,
    /// ∫p_sc dA over the contact band [N].
    pub static_contact_force_n: f64,
    /// ∫p_c dA [N] and ∫p_f dA [N].
    pub asperity_load_n: f64,
    pub fluid_load_n: f64,
    /// Film ratio λ = expected gap / σ: minimum and mean over the band.
    pub film_ratio_min: f64,
    pub film_ratio_mean: f64,
    /// ∫p_c / (∫p_c + ∫p_f).
    pub asperity_load_share: f64,
    /// Real contact width W_c (eq. 33) [m].
    pub contact_width_m: f64,
    /// Coupled (outer) iterations, final film change / σ, convergence flag.
    pub iterations: u32,
    pub residual: f64,
    pub converged: bool,
    /// SOR sweeps spent in the Reynolds and in the deflection solves.
    pub reynolds_sweeps: u64,
    pub deflection_sweeps: u64,
    /// Temperature outside the E(T) fit (23–135 °C): E evaluated at the nearest end.
    pub temperature_clamped: bool,
    /// Velocity-continuation steps that were needed (0 = the direct solve converged): the
    /// solve was continued from the V = 0 solution at the same pressure (the physically
    /// connected branch), see docs/physics.md.
    #[serde(default)]
    pub continuation_steps: u32,
    /// Grid and fields (row-major, x fastest: cell (i, j) at j*nx + i; y = 0 air side).
    pub nx: usize,
    pub ny: usize,
    pub fluid_pressure_pa: Vec<f64>,
    pub asperity_pressure_pa: Vec<f64>,
    pub static_pressure_pa: Vec<f64>,
    /// Mean-plane separation h [m] (may be negative: asperities flattened).
    pub separation_m: Vec<f64>,
    /// Film thickness = expected gap σ·F_1(−h/σ) [m] (> 0).
    pub film_m: Vec<f64>,
    pub seal_deflection_m: Vec<f64>,
    pub piston_deflection_m: Vec<f64>,
}

/// Reusable buffers of the solve (not part of any state).
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    reyn: ReynoldsSystem,
    q: Vec<f64>,
    h_ref: Vec<f64>,
    offset: Vec<f64>,
    u: Vec<f64>,
    du: Vec<f64>,
    t: Vec<f64>,
    gap: Vec<f64>,
    pf: Vec<f64>,
    pf_new: Vec<f64>,
    pc: Vec<f64>,
    c: Vec<f64>,
    r: Vec<f64>,
    w: Vec<f64>,
    tmp: Vec<f64>,
    eta: Vec<f64>,
    layer_kx: Vec<f64>,
    layer_ky: Vec<f64>,
    dgap: Vec<f64>,
    dpv: Vec<f64>,
    drho: Vec<f64>,
    // line search: the accepted iterate and its Newton direction
    u_save: Vec<f64>,
    p_save: Vec<f64>,
    du_save: Vec<f64>,
    dp_save: Vec<f64>,
    w_save: Vec<f64>,
    // continuation: the last converged (u, p_f, w)
    cont: Vec<f64>,
    // the previous time level's fluid content ρg_s on the solve's grid [kg/m²], and the
    // stored gap g_s = σF_1(−t) with its derivative at the iterate
    mass_old: Vec<f64>,
    gs: Vec<f64>,
    dgs: Vec<f64>,
    lines: LineBuffers,
    // Per-(params, grid, pressure, temperature) data, rebuilt in place (no allocation once
    // sized): the static contact, the piston kernel and what it was built for, the roughness
    // realisation and its key.
    stat: Option<StaticContact>,
    stat_edge: Vec<f64>,
    kernel: Option<PistonKernel>,
    kernel_key: Option<KernelKey>,
    rough: Vec<f64>,
    rough_key: Option<(f64, f64, f64, f64, usize)>,
    /// The solution buffers: filled by the solve, swapped with the caller's in
    /// [`solve_contact_into`] (ping-pong, so neither side allocates after the first solves).
    sol: ContactSolution,
    /// The last solve ran on one circumferential column (x-invariant inputs).
    reduced: bool,
}

/// (columns applied, full grid columns, rows, dx, dy, E, ν) of the cached piston kernel.
type KernelKey = (usize, usize, usize, f64, f64, f64, f64);

/// How the coupled solve starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// From the installed state (u = 0, linear p_f; the reference solver: eq. 23).
    Cold,
    /// From the seal deflection, fluid pressure and piston deflection left in the workspace
    /// by the previous solve on the same grid (falls back to cold if there is none).
    Warm,
}

impl Workspace {
    /// The converged seal deflection u, fluid pressure p_f and piston deflection w of the last
    /// solve, packed as [u | p_f | w] (3·n values), for a warm start kept as state.
    pub fn warm_state(&self, out: &mut Vec<f64>) {
        // (n is the solve's cell count: nx·ny, or ny for a one-column axisymmetric solve)
        out.clear();
        out.extend_from_slice(&self.u);
        out.extend_from_slice(&self.pf);
        out.extend_from_slice(&self.w);
    }
    /// Load a warm state packed by [`Workspace::warm_state`]; false if it does not fit `n`
    /// cells (the solve itself falls back to cold if `n` is not its grid, e.g. a one-column
    /// state offered to a 2-D solve).
    pub fn load_warm_state(&mut self, s: &[f64], n: usize) -> bool {
        if n == 0 || s.len() != 3 * n {
            return false;
        }
        for (v, part) in [&mut self.u, &mut self.pf, &mut self.w]
            .into_iter()
            .zip(s.chunks_exact(n))
        {
            v.clear();
            v.extend_from_slice(part);
        }
        true
    }
}

fn resize(v: &mut Vec<f64>, n: usize) {
    v.clear();
    v.resize(n, 0.0);
}

/// A film prescribed by the caller instead of the coupled balance (tests of the limits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Film<'a> {
    /// Solve the coupled balance (the product).
    Coupled,
    /// Uniform mean-plane separation [m] everywhere; no deformation.
    Uniform(f64),
    /// Per-cell separation [m].
    Field(&'a [f64]),
}

/// One implicit (backward Euler) time step of the film: the time terms ∂(ρg)/∂t of
/// eqs. 4–5 from the previous time level (the seal's film state, full nx·ny grid).
#[derive(Debug, Clone, Copy)]
pub struct TimeStep<'a> {
    /// Step length Δt [s] (> 0).
    pub dt_s: f64,
    /// Fluid content ρ·g of each cell at the previous time level [kg/m²].
    pub mass_old_kg_m2: &'a [f64],
    /// Mean-plane separation of each cell at the previous time level [m]: the Newton start
    /// (the film cannot jump in a short step, so the old film is the close guess).
    pub separation_old_m: &'a [f64],
}

/// The Reynolds flow gap [m] and its derivative d/dh: the expected gap g = σ·F_1(−t) joined
/// smoothly to the floor f (`film_gap_floor_ratio`·σ) as (g⁴ + f⁴)^{1/4}. A hard max(g, f)
/// has a kink that the Newton iteration of the coupled system cannot cross when many cells
/// sit near it (no descent direction); the blend equals g for g ≫ f and f for g ≪ f.
pub fn flow_gap(sigma: f64, t: f64, floor: f64) -> (f64, f64) {
    let g = contact::expected_gap_m(sigma, t);
    if floor <= 0.0 {
        return (g, contact::open_fraction(t));
    }
    let (r, rf) = (g / floor, 1.0);
    let s4 = r.powi(4) + rf;
    // Fourth root as two square roots: correctly rounded each, ~1 ulp from powf(0.25) and
    // several times cheaper (this runs for every cell at every merit evaluation).
    let ge = floor * s4.sqrt().sqrt();
    // d ge/dg = (g/ge)³
    let d = (g / ge).powi(3) * contact::open_fraction(t);
    (ge, d)
}

/// Validate an input; pressures below the cavitation pressure are raised to it.
fn checked_input(_p: &SealParams, input: &SealInput) -> Result<SealInput, SolveError> {
    if !input.velocity_mps.is_finite() || input.velocity_mps.abs() > 100.0 {
        return Err(SolveError::InvalidInput(format!(
            "velocity_mps = {} outside [-100, 100] m/s",
            input.velocity_mps
        )));
    }
    if !input.pressure_pa.is_finite() || input.pressure_pa > 1e9 {
        return Err(SolveError::InvalidInput(format!(
            "pressure_pa = {} outside [{}, 1e9] Pa",
            input.pressure_pa, -101_325.0
        )));
    }
    if !input.temperature_c.is_finite()
        || !(T_ACCEPT_MIN_C..=T_ACCEPT_MAX_C).contains(&input.temperature_c)
    {
        return Err(SolveError::InvalidInput(format!(
            "temperature_c = {} outside [{T_ACCEPT_MIN_C}, {T_ACCEPT_MAX_C}] degC",
            input.temperature_c
        )));
    }
    Ok(SealInput {
        pressure_pa: input.pressure_pa.max(-101_325.0),
        ..*input
    })
}

/// One converged point of the contact with no wear (fresh seal).
pub fn solve_point(params: &SealParams, input: &SealInput) -> Result<ContactSolution, SolveError> {
    let mut ws = Workspace::default();
    solve_contact(params, input, None, Film::Coupled, &mut ws)
}

/// The coupled solve with an optional per-cell wear depth [m] (state of [`super::SealDrag`]),
/// cold start; see [`solve_contact_from`].
pub fn solve_contact(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    film_mode: Film,
    ws: &mut Workspace,
) -> Result<ContactSolution, SolveError> {
    solve_contact_from(params, input, wear, film_mode, ws, Start::Cold)
}

/// The coupled solve from a cold or warm start (both solver kinds). If the direct solve does
/// not converge:
/// 1. it is continued in velocity from the converged V = 0 state at the same pressure (the
///    branch connected to rest);
/// 2. if that branch ends before the target velocity — a fold (limit point) of the solution
///    branch, where the Jacobian's determinant changes sign and no solution of that branch
///    exists beyond (docs/physics.md, convergence) — the solve is continued in pressure
///    from the converged state at the cavitation-free pressure 0 Pa at the target velocity
///    (the branch the contact is on when it is pressurised while moving).
///
/// [`ContactSolution::continuation_steps`] counts the continuation solves (0 = the direct
/// solve converged) and `iterations` all Newton iterations spent; only if both continuations
/// fail is the result `NotConverged`.
pub fn solve_contact_from(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    film_mode: Film,
    ws: &mut Workspace,
    start: Start,
) -> Result<ContactSolution, SolveError> {
    let direct = solve_once(params, input, wear, film_mode, ws, start);
    let first_err = match direct {
        Err(SolveError::NotConverged { .. })
            if matches!(film_mode, Film::Coupled)
                && input.velocity_mps.is_finite()
                && input.pressure_pa.is_finite() =>
        {
            direct.unwrap_err()
        }
        other => return other,
    };
    let mut total = match &first_err {
        SolveError::NotConverged { iterations, .. } => *iterations,
        _ => 0,
    };
    let mut steps = 0u32;
    let not_converged = |total: u32| match &first_err {
        SolveError::NotConverged { residual, .. } => SolveError::NotConverged {
            iterations: total,
            residual: *residual,
        },
        e => e.clone(),
    };
    // 1. Velocity continuation from rest at the same pressure.
    if let Some(sol) = from_rest(params, input, wear, film_mode, ws, &mut total, &mut steps)? {
        return Ok(sol);
    }
    trace(|| "velocity continuation stalled: fold".into());
    // 2. Pressure continuation at the target velocity from 0 Pa (itself solved directly or,
    // failing that, from rest).
    if input.pressure_pa != 0.0 {
        let at = |lam: f64| SealInput {
            pressure_pa: input.pressure_pa * lam,
            ..*input
        };
        let started = match solve_once(params, &at(0.0), wear, film_mode, ws, Start::Cold) {
            Ok(s0) => {
                total += s0.iterations;
                // Its buffers back into the workspace (the next solve fills them).
                ws.sol = s0;
                true
            }
            Err(SolveError::NotConverged { iterations, .. }) => {
                total += iterations;
                from_rest(
                    params,
                    &at(0.0),
                    wear,
                    film_mode,
                    ws,
                    &mut total,
                    &mut steps,
                )?
                .is_some()
            }
            Err(e) => return Err(e),
        };
        if started {
            if let Some(sol) =
                continue_to(params, wear, film_mode, ws, &at, &mut total, &mut steps)?
            {
                return Ok(sol);
            }
            trace(|| "pressure continuation stalled".into());
        }
    }
    Err(not_converged(total))
}

/// Velocity continuation from the V = 0 solution at the input's pressure (Ok(None) if the
/// rest state does not converge or the branch folds before the target velocity).
fn from_rest(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    film_mode: Film,
    ws: &mut Workspace,
    total: &mut u32,
    steps: &mut u32,
) -> Result<Option<ContactSolution>, SolveError> {
    if input.velocity_mps == 0.0 {
        return Ok(None);
    }
    let at = |lam: f64| SealInput {
        velocity_mps: input.velocity_mps * lam,
        ..*input
    };
    match solve_once(params, &at(0.0), wear, film_mode, ws, Start::Cold) {
        Ok(s0) => {
            *total += s0.iterations;
            // Only its state in `ws` is needed: the buffers go back for the next solve, so a
            // continued step does not allocate.
            ws.sol = s0;
            continue_to(params, wear, film_mode, ws, &at, total, steps)
        }
        Err(SolveError::NotConverged { iterations, .. }) => {
            *total += iterations;
            Ok(None)
        }
        Err(e) => Err(e),
    }
}

fn trace(msg: impl FnOnce() -> String) {
    if std::env::var_os("SEALDRAG_TRACE").is_some() {
        eprintln!("{}", msg());
    }
}

/// Natural-parameter continuation from the converged state in `ws` at λ = 0 to λ = 1 along
/// `at(λ)`: each step warm-starts from the last converged state, doubles Δλ (≤ 0.5) on
/// success and quarters it on failure; stalls (Ok(None)) when Δλ < 1e-3 or after 64 steps.
/// On success the solution carries the iterations of the whole solve and the step count.
fn continue_to(
    params: &SealParams,
    wear: Option<&[f64]>,
    film_mode: Film,
    ws: &mut Workspace,
    at: &dyn Fn(f64) -> SealInput,
    total: &mut u32,
    steps: &mut u32,
) -> Result<Option<ContactSolution>, SolveError> {
    let (mut lam, mut dl, mut taken) = (0.0f64, 0.125f64, 0u32);
    while taken < 64 {
        let mut c = std::mem::take(&mut ws.cont);
        ws.warm_state(&mut c);
        ws.cont = c;
        let next = (lam + dl).min(1.0);
        taken += 1;
        *steps += 1;
        let r = solve_once(params, &at(next), wear, film_mode, ws, Start::Warm);
        trace(|| {
            format!(
                "continuation lambda {next:.5}: {}",
                if r.is_ok() { "ok" } else { "failed" }
            )
        });
        match r {
            Ok(mut sol) => {
                *total += sol.iterations;
                lam = next;
                if lam >= 1.0 {
                    sol.iterations = *total;
                    sol.continuation_steps = *steps;
                    return Ok(Some(sol));
                }
                dl = (dl * 2.0).min(0.5);
                // An intermediate solution: its buffers back for the next solve.
                ws.sol = sol;
            }
            Err(SolveError::NotConverged { iterations, .. }) => {
                *total += iterations;
                let c = std::mem::take(&mut ws.cont);
                let n = c.len() / 3;
                ws.load_warm_state(&c, n);
                ws.cont = c;
                dl *= 0.25;
                if dl < 1e-3 {
                    break;
                }
            }
            Err(e) => return Err(e),
        }
    }
    Ok(None)
}

fn solve_once(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    film_mode: Film,
    ws: &mut Workspace,
    start: Start,
) -> Result<ContactSolution, SolveError> {
    solve_once_at(params, input, wear, film_mode, ws, start, None)
}

/// [`solve_once`] with an optional time step (None = the steady equations).
fn solve_once_at(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    film_mode: Film,
    ws: &mut Workspace,
    start: Start,
    time: Option<TimeStep>,
) -> Result<ContactSolution, SolveError> {
    // The kernel lives in the workspace but is borrowed beside it for the solve; it goes back
    // on every path, so a failed solve does not cost a rebuild (or an allocation) later.
    let mut kernel = match ws.kernel.take() {
        Some(k) => k,
        None => {
            ws.kernel_key = None;
            PistonKernel::new(1, 0, 1.0, 1.0, 1.0, 0.0)
        }
    };
    let r = solve_once_with(params, input, wear, film_mode, ws, start, time, &mut kernel);
    ws.kernel = Some(kernel);
    r
}

#[allow(clippy::too_many_arguments)]
fn solve_once_with(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    film_mode: Film,
    ws: &mut Workspace,
    start: Start,
    time: Option<TimeStep>,
    kernel: &mut PistonKernel,
) -> Result<ContactSolution, SolveError> {
    params
        .validate()
        .map_err(|e| SolveError::InvalidInput(e.0))?;
    let input = checked_input(params, input)?;
    let (nx, ny) = (params.nx(), params.ny());
    let n = nx * ny;
    if wear.is_some_and(|w| w.len() != n) {
        return Err(SolveError::InvalidInput(
            "wear field does not match the grid".into(),
        ));
    }
    if let Some(ts) = time
        && (!(ts.dt_s.is_finite() && ts.dt_s > 0.0)
            || ts.mass_old_kg_m2.len() != n
            || ts.separation_old_m.len() != n
            || !ts.mass_old_kg_m2.iter().all(|m| m.is_finite() && *m >= 0.0)
            || !ts.separation_old_m.iter().all(|h| h.is_finite()))
    {
        return Err(SolveError::InvalidInput(
            "time step: dt_s must be finite and > 0, and the film state (fluid content >= 0, \
             separation, finite) must match the grid"
                .into(),
        ));
    }
    if let Film::Field(h) = film_mode
        && h.len() != n
    {
        return Err(SolveError::InvalidInput(
            "film field does not match the grid".into(),
        ));
    }
    let p_cyl = input.pressure_pa;
    let v = paper_velocity(input.velocity_mps);
    // Static contact (eq. 19, 33, 34) into the workspace's buffers.
    let stat = ws.stat.get_or_insert_with(StaticContact::default);
    static_pressure::static_contact_into(
        params,
        p_cyl,
        input.temperature_c,
        ny,
        stat,
        &mut ws.stat_edge,
    );
    let (wc, e_seal, u_rod, t_clamped) = (
        stat.contact_width_m,
        stat.seal_modulus_pa,
        stat.piston_expansion_m,
        stat.temperature_clamped,
    );
    let p_sc_max = stat.profile_pa.iter().cloned().fold(0.0, f64::max);
    let nx_full = nx;
    let dx_full = std::f64::consts::PI * params.piston_diameter_m / nx_full as f64;
    let dy = wc / ny as f64;
    // Roughness realisation (eq. 6): depends on the parameters and the grid only.
    let rough_key = (
        params.roughness_seed,
        params.roughness_realisation_scale,
        params.seal_roughness_m,
        params.piston_roughness_m,
        n,
    );
    if ws.rough_key != Some(rough_key) {
        ws.rough = film::roughness_realisation(params, n);
        ws.rough_key = Some(rough_key);
    }
    // Axisymmetric reduction (Fast, coupled): if the film offset (roughness + wear) is the
    // same in every column, every input of the discrete 2-D problem is x-invariant, so is its
    // solution, and it is the solution of the one-column problem with the x terms dropped and
    // the piston kernel summed over the periodic row (PistonKernel::reduced: the full grid's
    // x-uniform kernel, to rounding). Detected exactly (bitwise equal columns); else 2-D.
    let rough = &ws.rough;
    let x_invariant = (0..ny).all(|j| {
        let row = j * nx_full;
        let (r0, w0) = (rough[row], wear.map_or(0.0, |w| w[row]));
        (1..nx_full).all(|i| rough[row + i] == r0 && wear.is_none_or(|w| w[row + i] == w0))
    });
    let reduce = nx_full > 1
        && x_invariant
        && matches!(film_mode, Film::Coupled)
        && params.solver_kind() == SolverKind::Fast;
    ws.reduced = reduce;
    // The solve's grid: one column of the full circumference (dx = π·D, so cell areas and
    // the integrals are those of the full band), or the full grid.
    let (nx, dx) = if reduce {
        (1, dx_full * nx_full as f64)
    } else {
        (nx_full, dx_full)
    };
    let n = nx * ny;
    let sigma = params.composite_roughness_m();
    let e_comp = Asperity::composite_modulus_pa(
        params.piston_youngs_modulus_pa,
        params.piston_poisson_ratio,
        e_seal,
        params.seal_poisson_ratio,
    );
    let asp = Asperity::new(
        params.asperity_density_radius_roughness,
        e_comp,
        sigma,
        params.asperity_radius_m,
    );
    let eta0 = fluid::viscosity0_pas(params, input.temperature_c);
    let g_seal = static_pressure::seal_shear_modulus_pa(params, e_seal);
    // Eq. 20's layer thickness b + ū_rod − u − S − h: the µm terms are dropped against b.
    let k_layer = g_seal * (params.radial_section_m() + u_rod);
    // Piston influence kernel (eqs. 12–14) for this cell size, rebuilt in place only when
    // the contact width (so dy) or the grid changed.
    let key: KernelKey = (
        nx,
        nx_full,
        ny,
        dx_full,
        dy,
        params.piston_youngs_modulus_pa,
        params.piston_poisson_ratio,
    );
    if ws.kernel_key != Some(key) {
        kernel.rebuild(
            nx,
            nx_full,
            ny,
            dx_full,
            dy,
            params.piston_youngs_modulus_pa,
            params.piston_poisson_ratio,
        );
        ws.kernel_key = Some(key);
    }
    let kernel = &*kernel;
    let floor = params.film_gap_floor_ratio * sigma;
    let p_cav = params.cavitation_pressure_pa;
    let pscale = p_cyl.abs().max(p_sc_max).max(1.0);

    let warm = start == Start::Warm
        && matches!(film_mode, Film::Coupled)
        && ws.u.len() == n
        && ws.pf.len() == n
        && ws.w.len() == n
        && ws
            .u
            .iter()
            .chain(&ws.pf)
            .chain(&ws.w)
            .all(|x| x.is_finite());
    if !warm {
        for v in [&mut ws.u, &mut ws.pf, &mut ws.w] {
            resize(v, n);
        }
    }
    for v in [
        &mut ws.q,
        &mut ws.h_ref,
        &mut ws.offset,
        &mut ws.du,
        &mut ws.t,
        &mut ws.gap,
        &mut ws.pf_new,
        &mut ws.pc,
        &mut ws.c,
        &mut ws.r,
        &mut ws.tmp,
        &mut ws.eta,
        &mut ws.layer_kx,
        &mut ws.dgap,
        &mut ws.dpv,
        &mut ws.drho,
        &mut ws.u_save,
        &mut ws.p_save,
        &mut ws.du_save,
        &mut ws.dp_save,
        &mut ws.w_save,
    ] {
        resize(v, n);
    }
    resize(&mut ws.layer_ky, nx * (ny + 1));
    ws.layer_kx.fill(k_layer);
    ws.layer_ky.fill(k_layer);
    let profile = match ws.stat.as_ref() {
        Some(st) => &st.profile_pa,
        None => &ws.stat_edge, // unreachable: filled above
    };
    for (j, &q) in profile.iter().enumerate().take(ny) {
        // p_sc varies only across the width: one GW inversion per row.
        let h_ref = sigma * asp.invert(q);
        for i in 0..nx {
            let k = j * nx + i;
            // Cell (i, j) of the full grid; column 0 stands for all in the reduced solve.
            let kf = j * nx_full + i;
            ws.q[k] = q;
            ws.h_ref[k] = h_ref;
            ws.offset[k] = ws.rough[kf] + wear.map_or(0.0, |w| w[kf]);
            if !warm {
                ws.pf[k] = p_cyl * (j as f64 + 0.5) / ny as f64;
            }
        }
    }
    match film_mode {
        Film::Coupled => {
            if params.solver_kind() == SolverKind::ReferenceSor && !warm {
                for k in 0..n {
                    let i = film::eq24_index(ws.q[k], e_seal, params.seal_poisson_ratio, sigma);
                    if let Ok(hs) = film::initial_film_ratio(i) {
                        ws.u[k] = (hs * sigma - ws.h_ref[k]).clamp(-10.0 * sigma, 10.0 * sigma);
                    }
                }
            }
        }
        Film::Uniform(h) => {
            for k in 0..n {
                ws.h_ref[k] = h;
                ws.offset[k] = 0.0;
            }
        }
        Film::Field(h) => {
            ws.h_ref.copy_from_slice(h);
            ws.offset.fill(0.0);
        }
    }
    // The previous time level on the solve's grid (column 0 stands for all in the reduced
    // solve: its inputs are x-invariant, so is the state it continues), and the Newton start
    // at the old separation.
    let inv_dt = match time {
        Some(ts) if matches!(film_mode, Film::Coupled) => {
            resize(&mut ws.mass_old, n);
            resize(&mut ws.gs, n);
            resize(&mut ws.dgs, n);
            for j in 0..ny {
                for i in 0..nx {
                    let (k, kf) = (j * nx + i, j * nx_full + i);
                    ws.mass_old[k] = ts.mass_old_kg_m2[kf];
                    ws.u[k] = ts.separation_old_m[kf] - ws.h_ref[k] - ws.w[k] - ws.offset[k];
                }
            }
            1.0 / ts.dt_s
        }
        _ => {
            ws.mass_old.clear();
            0.0
        }
    };
    let coupled = matches!(film_mode, Film::Coupled);
    let lin_tol = params.linear_tolerance;
    let rey_sp = SorParams {
        omega: params.reynolds_sor_factor,
        tolerance: lin_tol,
        abs_floor: pscale,
        max_sweeps: params.linear_max_sweeps as usize,
        lower_bound: p_cav,
    };
    let max_it = if coupled {
        params.max_iterations as u32
    } else {
        50
    };
    let tol = params.tolerance;
    let (mut rey_sweeps, mut def_sweeps) = (0u64, 0u64);
    let mut converged = false;
    let mut iterations = 0;
    let mut residual = f64::INFINITY;
    let lin_err = |e: LinearSolveError, it: u32| match e {
        LinearSolveError::NotConverged { residual, .. } => SolveError::NotConverged {
            iterations: it,
            residual,
        },
        other => SolveError::InvalidInput(format!("linear solve failed: {other:?}")),
    };

    // Both coupled solvers: semi-smooth Newton on the whole coupled system (Reynolds with the
    // cavitation complementarity, eq. 20, GW), globalised by a backtracking (Armijo) line
    // search on the merit ½‖(φ, B)‖² (docs/physics.md). The reference solver in addition
    // re-solves the Reynolds equation by the paper's projected point SOR (β_h) at every
    // evaluated film, so its pressure is the SOR solution of the current film.
    let fast = coupled;
    let reference_sor = params.solver_kind() == SolverKind::ReferenceSor;
    let sor_sweeps = std::cell::Cell::new(0u64);
    let evaluate = |ws: &mut Workspace| -> Option<linenewton::Residuals> {
        for k in 0..n {
            let t = (ws.h_ref[k] + ws.u[k] + ws.w[k] + ws.offset[k]) / sigma;
            ws.t[k] = t;
            ws.pc[k] = asp.pressure(t);
            ws.c[k] = asp.stiffness(t);
            (ws.gap[k], ws.dgap[k]) = flow_gap(sigma, t, floor);
            ws.drho[k] = fluid::density_derivative(params, ws.pf[k]);
            if inv_dt > 0.0 {
                ws.gs[k] = contact::expected_gap_m(sigma, t);
                ws.dgs[k] = contact::open_fraction(t);
            }
        }
        ws.reyn
            .assemble(params, nx, ny, dy, eta0, v, &ws.gap, &ws.pf);
        if reference_sor {
            let prob = ws.reyn.problem(nx, ny, dx, dy, p_cyl);
            let info = sor::solve(&prob, None, &mut ws.pf, &rey_sp).ok()?;
            sor_sweeps.set(sor_sweeps.get() + info.iterations as u64);
            // ρ(p), η(p) at the SOR pressure: the Newton step then sees the true residual
            // (not the one of the coefficients lagged at the pre-SOR pressure).
            for k in 0..n {
                ws.drho[k] = fluid::density_derivative(params, ws.pf[k]);
            }
            ws.reyn
                .assemble(params, nx, ny, dy, eta0, v, &ws.gap, &ws.pf);
        }
        linenewton::newton_step(
            &LineNewton {
                nx,
                ny,
                dx,
                dy,
                p_low: 0.0,
                p_high: p_cyl,
                v_paper: v,
                k_layer,
                reyn: &ws.reyn,
                gap: &ws.gap,
                dgap: &ws.dgap,
                p: &ws.pf,
                u: &ws.u,
                q: &ws.q,
                pc: &ws.pc,
                c: &ws.c,
                drho: &ws.drho,
                alpha: params.pressure_viscosity_coefficient_per_pa,
                p_cav,
                inv_dt,
                mass_old: &ws.mass_old,
                store: &ws.gs,
                dstore: &ws.dgs,
            },
            &mut ws.lines,
            &mut ws.dpv,
            &mut ws.du,
        )
        .filter(|r| r.merit.is_finite())
    };
    if fast {
        let nc = |it: u32, r: f64| SolveError::NotConverged {
            iterations: it,
            residual: r,
        };
        let tracing = std::env::var_os("SEALDRAG_TRACE").is_some();
        ws.lines.diagnose = std::env::var("SEALDRAG_TRACE").is_ok_and(|v| v == "2");
        // Pseudo-transient continuation (PTC, Kelley & Keyes 1998) when the line search finds
        // no descent: ρ > 0 regularises the balance rows (linenewton::LineBuffers), the step
        // is taken without the Armijo test and ρ follows the residual (switched evolution
        // relaxation), back to plain Newton when ρ < PTC_OFF. The pseudo-dynamics ζ·u̇ = B is
        // the seal layer relaxing under its force balance (stable: ∂B/∂u < 0), so from a
        // non-zero local minimum of the merit (the ghost of a fold, docs/physics.md) it walks
        // towards a stable solution instead of stalling.
        const PTC_START: f64 = 1.0;
        const PTC_OFF: f64 = 1e-3;
        const PTC_MAX: f64 = 1e4;
        const PTC_BUDGET: u32 = 120;
        ws.lines.regularisation = 0.0;
        let mut res0 = evaluate(ws).ok_or(nc(0, f64::INFINITY))?;
        let mut merit_mark = res0.merit;
        let mut ptc_iterations = 0u32;
        let mut ptc_entry_merit = f64::INFINITY;
        let mut ptc_mark = f64::INFINITY;
        for it in 1..=max_it {
            iterations = it;
            let ptc = ws.lines.regularisation;
            // Stagnation of plain Newton: a healthy globalised run gains orders of magnitude
            // in the merit within a few tens of steps; give up early (the caller continues).
            if it % 25 == 0 {
                if ptc == 0.0 && ptc_iterations == 0 && res0.merit > 0.1 * merit_mark {
                    return Err(nc(it, residual));
                }
                merit_mark = res0.merit;
            }
            let max_du = ws.du.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            let max_dp = ws.dpv.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            if !(max_du.is_finite() && max_dp.is_finite()) {
                return Err(nc(it, f64::INFINITY));
            }
            // Convergence: the undamped, unregularised Newton step (so neither damping nor
            // the pseudo-time term can fake it).
            residual = max_du / sigma;
            if ptc == 0.0 && residual < tol && max_dp / pscale < tol {
                converged = true;
                break;
            }
            ws.u_save.copy_from_slice(&ws.u);
            ws.p_save.copy_from_slice(&ws.pf);
            ws.du_save.copy_from_slice(&ws.du);
            ws.dp_save.copy_from_slice(&ws.dpv);
            // Trust cap (GW is exponential in the film: one σ of film at most per step).
            let mut s = (sigma / max_du.max(1e-300))
                .min(0.5 * pscale / max_dp.max(1e-300))
                .min(1.0)
                * params.film_relaxation;
            if ptc > 0.0 {
                ptc_iterations += 1;
                // A pseudo-time walk that only climbs (the relaxation runs away, e.g. the seal
                // lifting off) finds nothing: give up early, the caller continues.
                if ptc_iterations > PTC_BUDGET || res0.merit > 100.0 * ptc_entry_merit {
                    return Err(nc(it, residual));
                }
                // ... or one that wanders: it must halve the merit every 25 steps.
                if ptc_iterations % 25 == 0 {
                    if res0.merit > 0.5 * ptc_mark {
                        return Err(nc(it, residual));
                    }
                    ptc_mark = res0.merit;
                }
                for k in 0..n {
                    ws.u[k] = ws.u_save[k] + s * ws.du_save[k];
                    ws.pf[k] = (ws.p_save[k] + s * ws.dp_save[k]).max(p_cav);
                }
                let m1 = evaluate(ws).ok_or(nc(it, f64::INFINITY))?.merit;
                // SER: Δτ ∝ 1/‖F‖, so ρ ∝ ‖F‖ (merit = ½‖F‖²), limited to ×/÷ 4 per step.
                let f = (m1 / res0.merit.max(1e-300)).sqrt().clamp(0.25, 4.0);
                let next = (ptc * f).min(PTC_MAX);
                ws.lines.regularisation = if next < PTC_OFF { 0.0 } else { next };
            } else {
                // Fast path (default solver only; the reference re-solves the Reynolds
                // equation inside `evaluate`, so its piston load must follow that): the first trial with the (lagged) piston deformation already
                // updated from it, so its one evaluation is also the next iterate's Newton
                // step. Accepted on the same Armijo test (merit at the updated deformation);
                // otherwise the deformation goes back and the plain line search runs from the
                // same trial, as without the fast path. (Near a solution the deformation
                // update is tiny and the full step passes: one evaluation per Newton step
                // instead of two on a warm start.)
                if !reference_sor {
                    for k in 0..n {
                        ws.u[k] = ws.u_save[k] + s * ws.du_save[k];
                        ws.pf[k] = (ws.p_save[k] + s * ws.dp_save[k]).max(p_cav);
                        // p_c at the trial exactly as `evaluate` computes it (the piston load).
                        let t = (ws.h_ref[k] + ws.u[k] + ws.w[k] + ws.offset[k]) / sigma;
                        ws.tmp[k] = ws.pf[k] + asp.pressure(t) - ws.q[k];
                    }
                    ws.w_save.copy_from_slice(&ws.w);
                    kernel.apply(&ws.tmp, &mut ws.w);
                    if let Some(r) = evaluate(ws)
                        && r.merit <= (1.0 - 1e-4 * s) * res0.merit
                    {
                        res0 = r;
                        def_sweeps += 1;
                        if tracing {
                            eprintln!(
                                "it {it}: step {s:.3e} (fast path) film change {residual:.3e} sigma, dp {:.3e}, merit {:.3e}",
                                max_dp / pscale,
                                res0.merit
                            );
                        }
                        continue;
                    }
                    ws.w.copy_from_slice(&ws.w_save);
                }
                let mut accepted = false;
                for _ in 0..30 {
                    for k in 0..n {
                        ws.u[k] = ws.u_save[k] + s * ws.du_save[k];
                        ws.pf[k] = (ws.p_save[k] + s * ws.dp_save[k]).max(p_cav);
                    }
                    if let Some(r) = evaluate(ws)
                        && r.merit <= (1.0 - 1e-4 * s) * res0.merit
                    {
                        accepted = true;
                        break;
                    }
                    s *= 0.5;
                }
                if !accepted {
                    // No descent along the Newton direction: back to the accepted iterate and
                    // on in pseudo-time from there.
                    ws.u.copy_from_slice(&ws.u_save);
                    ws.pf.copy_from_slice(&ws.p_save);
                    ws.lines.regularisation = PTC_START;
                    ptc_entry_merit = ptc_entry_merit.min(res0.merit);
                    ptc_mark = ptc_mark.min(res0.merit);
                    s = 0.0;
                }
            }
            def_sweeps += 1;
            // Piston deformation relative to the installed state (eqs. 12–14, 28), lagged
            // one iteration (it is ~1e-3 of the seal compliance).
            for k in 0..n {
                ws.tmp[k] = ws.pf[k] + ws.pc[k] - ws.q[k];
            }
            kernel.apply(&ws.tmp, &mut ws.w);
            res0 = evaluate(ws).ok_or(nc(it, f64::INFINITY))?;
            if tracing {
                eprintln!(
                    "it {it}: step {s:.3e} film change {residual:.3e} sigma, dp {:.3e}, merit {:.3e}, F {:.2e} B {:.2e} ptc {:.2e} det {:.3e}",
                    max_dp / pscale,
                    res0.merit,
                    res0.reynolds_max,
                    res0.balance_max,
                    ws.lines.regularisation,
                    res0.min_singular
                );
            }
        }
        ws.lines.regularisation = 0.0;
    }

    rey_sweeps += sor_sweeps.get();
    // A prescribed film (Film::Uniform/Field, the tests of the limits): only the Reynolds
    // equation is solved, by the paper's projected point SOR (β_h), Picard-iterated on the
    // pressure dependence of ρ and η.
    for it in 1..=max_it {
        if coupled {
            break;
        }
        iterations = it;
        for k in 0..n {
            let t = (ws.h_ref[k] + ws.u[k] + ws.w[k] + ws.offset[k]) / sigma;
            ws.t[k] = t;
            (ws.gap[k], ws.dgap[k]) = flow_gap(sigma, t, floor);
        }
        // Reynolds (eqs. 3–5, 29) coefficients at the current film and pressure.
        ws.reyn
            .assemble(params, nx, ny, dy, eta0, v, &ws.gap, &ws.pf);
        ws.pf_new.copy_from_slice(&ws.pf);
        let info = sor::solve(
            &ws.reyn.problem(nx, ny, dx, dy, p_cyl),
            None,
            &mut ws.pf_new,
            &rey_sp,
        )
        .map_err(|e| lin_err(e, it))?;
        rey_sweeps += info.iterations as u64;
        let mut dp: f64 = 0.0;
        for k in 0..n {
            dp = dp.max((ws.pf_new[k] - ws.pf[k]).abs());
        }
        ws.pf.copy_from_slice(&ws.pf_new);
        residual = dp / pscale;
        if residual < tol {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(SolveError::NotConverged {
            iterations,
            residual,
        });
    }
    // Final fields from the converged film.
    for k in 0..n {
        let h = ws.h_ref[k] + ws.u[k] + ws.w[k] + ws.offset[k];
        ws.t[k] = h / sigma;
        ws.pc[k] = asp.pressure(ws.t[k]);
        ws.gap[k] = flow_gap(sigma, ws.t[k], floor).0;
        ws.eta[k] = fluid::viscosity_pas(params, eta0, ws.pf[k]);
    }
    let fr = friction::integrate(
        &FrictionFields {
            nx,
            ny,
            dx,
            dy,
            t: &ws.t,
            gap: &ws.gap,
            p_f: &ws.pf,
            p_low: 0.0,
            p_high: p_cyl,
            p_c: &ws.pc,
            eta: &ws.eta,
        },
        v,
        params.dry_friction_coefficient,
    );
    let da = dx * dy;
    let sum = |x: &[f64]| x.iter().sum::<f64>() * da;
    let (fc_load, ff_load, fsc) = (sum(&ws.pc), sum(&ws.pf), sum(&ws.q));
    let (mut lam_min, mut lam_sum) = (f64::INFINITY, 0.0);
    for g in &ws.gap {
        let lam = g / sigma;
        lam_min = lam_min.min(lam);
        lam_sum += lam;
    }
    let viscous = api_force(fr.couette_n + fr.poiseuille_n);
    let asperity = api_force(fr.asperity_n);
    let friction = if v == 0.0 {
        fr.breakaway_n + viscous
    } else {
        viscous + asperity
    };
    // Into the workspace's solution buffers (no allocation once sized); a one-column solve
    // is broadcast to the full grid.
    let sol = &mut ws.sol;
    sol.friction_n = friction;
    sol.friction_viscous_n = viscous;
    sol.friction_asperity_n = asperity;
    sol.breakaway_friction_n = fr.breakaway_n;
    sol.static_contact_force_n = fsc;
    sol.asperity_load_n = fc_load;
    sol.fluid_load_n = ff_load;
    sol.film_ratio_min = lam_min;
    sol.film_ratio_mean = lam_sum / n as f64;
    sol.asperity_load_share = if fc_load + ff_load > 0.0 {
        fc_load / (fc_load + ff_load.max(0.0))
    } else {
        0.0
    };
    sol.contact_width_m = wc;
    sol.iterations = iterations;
    sol.residual = residual;
    sol.converged = converged;
    sol.reynolds_sweeps = rey_sweeps;
    sol.deflection_sweeps = def_sweeps;
    sol.temperature_clamped = t_clamped;
    sol.continuation_steps = 0;
    sol.nx = nx_full;
    sol.ny = ny;
    let fill = |dst: &mut Vec<f64>, src: &[f64], scale: f64| {
        dst.clear();
        if nx == nx_full {
            dst.extend(src.iter().map(|v| v * scale));
        } else {
            // One-column solve: each row's value over the full circumference.
            dst.resize(nx_full * ny, 0.0);
            for (row, v) in dst.chunks_exact_mut(nx_full).zip(src) {
                row.fill(v * scale);
            }
        }
    };
    fill(&mut sol.fluid_pressure_pa, &ws.pf, 1.0);
    fill(&mut sol.asperity_pressure_pa, &ws.pc, 1.0);
    fill(&mut sol.static_pressure_pa, &ws.q, 1.0);
    fill(&mut sol.separation_m, &ws.t, sigma);
    fill(&mut sol.film_m, &ws.gap, 1.0);
    fill(&mut sol.seal_deflection_m, &ws.u, 1.0);
    fill(&mut sol.piston_deflection_m, &ws.w, 1.0);
    check_finite(sol)?;
    Ok(std::mem::take(sol))
}

/// The coupled solve into `out`, whose buffers are reused (swapped with the workspace's):
/// after the first two solves on a grid, neither allocates. Same result as
/// [`solve_contact_from`].
pub fn solve_contact_into(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    film_mode: Film,
    ws: &mut Workspace,
    start: Start,
    out: &mut ContactSolution,
) -> Result<(), SolveError> {
    let mut sol = solve_contact_from(params, input, wear, film_mode, ws, start)?;
    std::mem::swap(out, &mut sol);
    // `sol` now holds the caller's previous buffers: the next solve fills them.
    ws.sol = sol;
    Ok(())
}

/// One implicit time step of the coupled contact (eqs. 4–5 with their time terms) from the
/// previous time level `time`, into `out` (buffers reused as in [`solve_contact_into`]).
/// No continuation: a step that does not converge is an error, and the caller shortens it
/// (for a short enough step the storage terms dominate the Jacobian, which is then regular:
/// docs/physics.md, "Time terms").
pub fn solve_transient_into(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    ws: &mut Workspace,
    start: Start,
    time: TimeStep,
    out: &mut ContactSolution,
) -> Result<(), SolveError> {
    let mut sol = solve_once_at(params, input, wear, Film::Coupled, ws, start, Some(time))?;
    std::mem::swap(out, &mut sol);
    ws.sol = sol;
    Ok(())
}

/// The fluid content ρ(p_f)·g_s of every cell of a solution [kg/m²], g_s = σ·F_1(−h/σ) the
/// real mean gap (the storage of the time term): the film state of the next step.
pub fn fluid_content_into(params: &SealParams, sol: &ContactSolution, out: &mut Vec<f64>) {
    let sigma = params.composite_roughness_m();
    out.clear();
    out.extend(
        sol.fluid_pressure_pa
            .iter()
            .zip(&sol.separation_m)
            .map(|(&p, &h)| {
                fluid::density_kg_m3(params, p) * contact::expected_gap_m(sigma, h / sigma)
            }),
    );
}

impl Workspace {
    /// Whether the last solve ran on one column (x-invariant inputs, see `solve_once_with`).
    pub fn last_solve_reduced(&self) -> bool {
        self.reduced
    }
}

/// No NaN/inf may leave the solver.
fn check_finite(s: &ContactSolution) -> Result<(), SolveError> {
    let scalars = [
        s.friction_n,
        s.friction_viscous_n,
        s.friction_asperity_n,
        s.breakaway_friction_n,
        s.static_contact_force_n,
        s.film_ratio_min,
        s.film_ratio_mean,
        s.asperity_load_share,
        s.contact_width_m,
        s.residual,
    ];
    let fields = [
        &s.fluid_pressure_pa,
        &s.asperity_pressure_pa,
        &s.separation_m,
        &s.film_m,
    ];
    if scalars.iter().all(|v| v.is_finite())
        && fields.iter().all(|f| f.iter().all(|v| v.is_finite()))
    {
        Ok(())
    } else {
        Err(SolveError::NotConverged {
            iterations: s.iterations,
            residual: f64::NAN.max(f64::INFINITY),
        })
    }
}
