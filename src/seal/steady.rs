//! The steady equations with their fallbacks. If the direct solve does not converge:
//! 1. it is continued in velocity from the converged V = 0 state at the same pressure (the
//!    branch connected to rest);
//! 2. if that branch ends before the target velocity — a fold (limit point) of the solution
//!    branch, where the Jacobian's determinant changes sign and no solution of that branch
//!    exists beyond (docs/physics.md, convergence) — the solve is continued in pressure
//!    from the converged state at the cavitation-free pressure 0 Pa at the target velocity
//!    (the branch the contact is on when it is pressurised while moving).
//!
//! Each continuation is [`crate::numerics::continuation`] along the seal's inputs, warm
//! started from the last converged (u, p_f, w). [`ContactSolution::continuation_steps`]
//! counts the continuation solves (0 = the direct solve converged) and `iterations` all
//! Newton iterations spent; only if both continuations fail is the result `NotConverged`.

use crate::numerics::continuation::{self, Path};

use super::pipeline::solve_once;
use super::request::{SolveRequest, Start};
use super::solution::ContactSolution;
use super::trace::trace;
use super::workspace::Workspace;
use super::{SealInput, SolveError};

/// The steady solve of a checked request, with the fallbacks of the module docs.
pub(super) fn solve(req: &SolveRequest, ws: &mut Workspace) -> Result<ContactSolution, SolveError> {
    let (mut total, residual) = match solve_once(req, ws) {
        Err(SolveError::NotConverged {
            iterations,
            residual,
        }) => (iterations, residual),
        other => return other,
    };
    let mut steps = 0u32;
    // 1. Velocity continuation from rest at the same pressure.
    if let Some(sol) = from_rest(req, ws, &mut total, &mut steps)? {
        return Ok(sol);
    }
    trace(|| "velocity continuation stalled: fold".into());
    // 2. Pressure continuation at the target velocity from 0 Pa (itself solved directly or,
    // failing that, from rest).
    let input = req.input;
    if input.pressure_pa != 0.0 {
        let at = |lam: f64| SealInput {
            pressure_pa: input.pressure_pa * lam,
            ..input
        };
        let at_zero = req.at(at(0.0), Start::Cold);
        let started = match solve_once(&at_zero, ws) {
            Ok(s0) => {
                total += s0.iterations;
                // Its buffers back into the workspace (the next solve fills them).
                ws.sol = s0;
                true
            }
            Err(SolveError::NotConverged { iterations, .. }) => {
                total += iterations;
                from_rest(&at_zero, ws, &mut total, &mut steps)?.is_some()
            }
            Err(e) => return Err(e),
        };
        if started {
            if let Some(sol) = continue_to(req, ws, &at, &mut total, &mut steps)? {
                return Ok(sol);
            }
            trace(|| "pressure continuation stalled".into());
        }
    }
    Err(SolveError::NotConverged {
        iterations: total,
        residual,
    })
}

/// Velocity continuation from the V = 0 solution at the request's pressure (Ok(None) if the
/// rest state does not converge or the branch folds before the target velocity).
fn from_rest(
    req: &SolveRequest,
    ws: &mut Workspace,
    total: &mut u32,
    steps: &mut u32,
) -> Result<Option<ContactSolution>, SolveError> {
    let input = req.input;
    if input.velocity_mps == 0.0 {
        return Ok(None);
    }
    let at = |lam: f64| SealInput {
        velocity_mps: input.velocity_mps * lam,
        ..input
    };
    match solve_once(&req.at(at(0.0), Start::Cold), ws) {
        Ok(s0) => {
            *total += s0.iterations;
            // Only its state in `ws` is needed: the buffers go back for the next solve, so a
            // continued step does not allocate.
            ws.sol = s0;
            continue_to(req, ws, &at, total, steps)
        }
        Err(SolveError::NotConverged { iterations, .. }) => {
            *total += iterations;
            Ok(None)
        }
        Err(e) => Err(e),
    }
}

/// Continue from the converged state in `ws` at λ = 0 to λ = 1 along `at(λ)`
/// ([`continuation::solve`] with its default step control: Δλ from 1/8, doubled up to 1/2
/// on success, quartered on failure, stalled below 1e-3 or after 64 steps). On success the
/// solution carries the iterations of the whole solve and the step count.
fn continue_to(
    req: &SolveRequest,
    ws: &mut Workspace,
    at: &dyn Fn(f64) -> SealInput,
    total: &mut u32,
    steps: &mut u32,
) -> Result<Option<ContactSolution>, SolveError> {
    let mut branch = Branch { req, ws, at, total };
    match continuation::solve(&mut branch, &continuation::Params::default()) {
        Ok((mut sol, info)) => {
            *steps += info.steps;
            sol.iterations = *total;
            sol.continuation_steps = *steps;
            Ok(Some(sol))
        }
        Err(continuation::Error::Stalled { steps: taken }) => {
            *steps += taken;
            Ok(None)
        }
        Err(continuation::Error::Path(e)) => Err(e),
    }
}

/// The steady contact along `at(λ)`, warm started from the last converged state, whose
/// Newton iterations are summed into `total`.
struct Branch<'a, 'r> {
    req: &'a SolveRequest<'r>,
    ws: &'a mut Workspace,
    at: &'a dyn Fn(f64) -> SealInput,
    total: &'a mut u32,
}

impl Path for Branch<'_, '_> {
    type Point = ContactSolution;
    type Error = SolveError;

    /// The last converged (u, p_f, w), kept in the workspace.
    fn save(&mut self) {
        let mut c = std::mem::take(&mut self.ws.cont);
        self.ws.warm_state(&mut c);
        self.ws.cont = c;
    }

    fn restore(&mut self) {
        let c = std::mem::take(&mut self.ws.cont);
        let n = c.len() / 3;
        self.ws.load_warm_state(&c, n);
        self.ws.cont = c;
    }

    fn solve_at(&mut self, lambda: f64) -> Result<Option<ContactSolution>, SolveError> {
        let r = solve_once(&self.req.at((self.at)(lambda), Start::Warm), self.ws);
        trace(|| {
            format!(
                "continuation lambda {lambda:.5}: {}",
                if r.is_ok() { "ok" } else { "failed" }
            )
        });
        match r {
            Ok(sol) => {
                *self.total += sol.iterations;
                Ok(Some(sol))
            }
            Err(SolveError::NotConverged { iterations, .. }) => {
                *self.total += iterations;
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }

    /// An intermediate solution: its buffers back for the next solve.
    fn passed(&mut self, sol: ContactSolution) {
        self.ws.sol = sol;
    }
}
