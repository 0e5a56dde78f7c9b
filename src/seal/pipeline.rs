//! One solve of the contact on the workspace's state, for a checked request: set up
//! ([`super::setup`]), iterate ([`super::coupled`]), write the solution ([`super::output`]).

use super::elastic::PistonKernel;
use super::request::SolveRequest;
use super::solution::ContactSolution;
use super::workspace::Workspace;
use super::{SolveError, coupled, output, setup};

/// One solve, no fallback.
pub(super) fn solve_once(
    req: &SolveRequest,
    ws: &mut Workspace,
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
    let r = solve_with(req, ws, &mut kernel);
    ws.kernel = Some(kernel);
    r
}

fn solve_with(
    req: &SolveRequest,
    ws: &mut Workspace,
    kernel: &mut PistonKernel,
) -> Result<ContactSolution, SolveError> {
    let mut su = setup::setup(req, ws, kernel);
    setup::init_fields(req, &su, ws);
    su.inv_dt = setup::load_time_level(&su, req.time, ws);
    let out = coupled::solve_coupled(req.params, &su, ws, kernel)?;
    output::write_solution(req.params, &su, &out, ws)
}
