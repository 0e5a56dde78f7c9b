//! The solver of the coupled contact on the cell grid: one request ([`SolveRequest`]) in, one
//! [`ContactSolution`] out, for the steady equations or one implicit (backward Euler) time
//! step of them from the previous film level.
//!
//! **Unknowns and equations.** u (seal surface deflection, > 0 opens the gap) and the fluid
//! pressure p_f per cell. The mean-plane separation is
//! `h = h_ref + u + (w_rod − w_rod^{p0}) + wear + δ` (eq. 28 with eq. 6's δ), where
//! `h_ref = σ·F_{3/2}⁻¹(p_sc/k_gw)` is the installed state in which the asperities alone carry
//! the static pressure (what eqs. 23–24 approximate). The equations: Reynolds (eqs. 3–5, 29)
//! with the cavitation complementarity, the layer equation eq. 20 `G·b·∇²u = p_sc − (p_f + p_c)`
//! and GW (eqs. 7–11). For a time step ([`TimeStep`]) the Reynolds row carries the time term
//! of eqs. 4–5, `(ρg_s − (ρg_s)_old)/Δt`, from the fluid content of the previous level (the
//! film state that [`super::transient`] keeps and [`super::stickslip`] carries between steps).
//! Signs at this API: [`super::solution`].
//!
//! **A solve, file by file:** the request is checked once ([`SolveRequest::check`]); then
//! `setup.rs` (static contact, eqs. 19, 33–34; roughness; the axisymmetric reduction to
//! one column when every input is x-invariant; the piston kernel, eqs. 12–14; the start and
//! the previous time level) → `coupled.rs` (the Newton system and its globalised solve)
//! → `output.rs` (friction, eqs. 31–32; loads; the fields broadcast to the full grid),
//! in `pipeline.rs`; the buffers are the [`Workspace`]'s.
//!
//! **Entry points.** [`solve_transient_into`]: one implicit time step, no fallback (the
//! caller shortens the step), the product's path through `SealDrag`. The steady equations:
//! [`solve_contact`] / [`solve_point`], with continuation in velocity and then pressure when
//! the direct solve fails (`steady.rs`; `sealdrag solve --direct`, tests); `sealdrag
//! solve` without `--direct` marches the time steps to the steady limit instead
//! ([`super::transient`]).

pub use super::request::{SolveRequest, Start, TimeStep};
pub use super::solution::ContactSolution;
pub use super::workspace::Workspace;

use super::{SealInput, SealParams, SolveError, pipeline, steady};

/// One converged point of the contact with no wear (fresh seal).
pub fn solve_point(params: &SealParams, input: &SealInput) -> Result<ContactSolution, SolveError> {
    solve_contact(
        &SolveRequest::steady(params, input),
        &mut Workspace::default(),
    )
}

/// The steady contact of `req` (its time step, if any, is ignored), with the continuation
/// fallbacks of `steady.rs`.
pub fn solve_contact(
    req: &SolveRequest,
    ws: &mut Workspace,
) -> Result<ContactSolution, SolveError> {
    req.check()?;
    steady::solve(&SolveRequest { time: None, ..*req }, ws)
}

/// [`solve_contact`] into `out`, whose buffers are reused (swapped with the workspace's):
/// after the first two solves on a grid, neither allocates.
pub fn solve_contact_into(
    req: &SolveRequest,
    ws: &mut Workspace,
    out: &mut ContactSolution,
) -> Result<(), SolveError> {
    let mut sol = solve_contact(req, ws)?;
    std::mem::swap(out, &mut sol);
    // `sol` now holds the caller's previous buffers: the next solve fills them.
    ws.sol = sol;
    Ok(())
}

/// One implicit time step of the coupled contact (eqs. 4–5 with their time terms) from the
/// previous time level `req.time`, into `out` (buffers reused as in [`solve_contact_into`]).
/// No continuation: a step that does not converge is an error, and the caller shortens it
/// (for a short enough step the storage terms dominate the Jacobian, which is then regular:
/// docs/physics.md, "Time terms").
pub fn solve_transient_into(
    req: &SolveRequest,
    ws: &mut Workspace,
    out: &mut ContactSolution,
) -> Result<(), SolveError> {
    req.check()?;
    step_into(req, ws, out)
}

/// [`solve_transient_into`] for a film level the seal holds: its parameters and its level
/// were checked where they entered (`SealDrag::new`, `SealDrag::check_state`,
/// [`super::transient::march_to_steady`]), so only what the step derives is checked here:
/// the inputs (a sub-step's or a slip's speed can leave its range) and the step length.
/// A solve costs about 30 µs; checking the whole request every time cost a tenth of it.
pub(super) fn solve_level_into(
    req: &SolveRequest,
    ws: &mut Workspace,
    out: &mut ContactSolution,
) -> Result<(), SolveError> {
    req.check_step()?;
    step_into(req, ws, out)
}

fn step_into(
    req: &SolveRequest,
    ws: &mut Workspace,
    out: &mut ContactSolution,
) -> Result<(), SolveError> {
    let mut sol = pipeline::solve_once(req, ws)?;
    std::mem::swap(out, &mut sol);
    ws.sol = sol;
    Ok(())
}
