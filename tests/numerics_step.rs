//! Issue 4: warm-started and cold solves agree within the solver tolerance.

use sealdrag::seal::SealParams;
use sealdrag::seal::solver::{self, SolveRequest, Start, Workspace};

// The cases run at the product's default installation (the 20 % squeeze of issue 12) and at
// the 4 % one they were first written for (Table 3's 0.2 mm as interference).
use crate::common::{input, table3_installation};

/// A solve warm-started from the converged state at a neighbouring input (one 0.1 ms step
/// of a 5 MPa/s ramp is 500 Pa; here 1–5 % steps in pressure, a speed change, a temperature
/// change) equals the cold solve there within the solver tolerance: the Newton stops at an
/// undamped step below `tolerance` = 1e-4 (film/σ, pressure/p_scale), so both are within
/// ~that of the discrete solution: film 2e-4·σ, friction 1e-3 relative. Both the one-column
/// (default) and the 2-D (rough seal) solves. The 2-D step is block-line Jacobi in x
/// (src/seal/linenewton.rs), an inexact Newton that converges linearly: with a contraction of
/// at most 1/2 per iteration an iterate whose step is below the tolerance is within twice it
/// of the limit, so the two solves agree within 4e-4·σ there (at the default squeeze the rough
/// 5 MPa case differs by 2.02e-4·σ).
#[test]
fn warm_and_cold_solves_agree() {
    warm_and_cold_agree_at(SealParams::default());
    warm_and_cold_agree_at(table3_installation());
}

fn warm_and_cold_agree_at(installation: SealParams) {
    let rough = SealParams {
        roughness_realisation_scale: 1.0,
        ..installation.clone()
    };
    let cases = [
        (
            installation.clone(),
            input(0.001, 2e6, 60.0),
            input(0.001, 2.02e6, 60.0),
        ),
        (
            installation.clone(),
            input(-2.4e-4, 3e6, 60.0),
            input(-2.4e-4, 2.9e6, 60.0),
        ),
        (
            installation.clone(),
            input(0.0, 1e6, 60.0),
            input(0.0, 1.05e6, 62.0),
        ),
        (
            installation.clone(),
            input(0.002, 4e6, 40.0),
            input(0.0025, 4e6, 40.0),
        ),
        (rough, input(0.001, 5e6, 23.0), input(0.001, 5.05e6, 23.0)),
    ];
    for (k, (p, a, b)) in cases.into_iter().enumerate() {
        let film_bound = if k == 4 { 4e-4 } else { 2e-4 };
        let sigma = p.composite_roughness_m();
        let mut ws = Workspace::default();
        solver::solve_contact(&SolveRequest::steady(&p, &a), &mut ws).unwrap();
        let warm_req = SolveRequest::steady(&p, &b).with_start(Start::Warm);
        let warm = solver::solve_contact(&warm_req, &mut ws).unwrap();
        let cold = solver::solve_contact(&SolveRequest::steady(&p, &b), &mut Workspace::default())
            .unwrap();
        let rel = (warm.friction_n - cold.friction_n).abs() / cold.friction_n.abs();
        assert!(
            rel < 1e-3,
            "{b:?}: friction {} vs {}",
            warm.friction_n,
            cold.friction_n
        );
        let dh = warm
            .separation_m
            .iter()
            .zip(&cold.separation_m)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
            / sigma;
        assert!(dh < film_bound, "{b:?}: separation differs by {dh} sigma");
        // The warm start is a real shortcut.
        assert!(
            warm.iterations <= cold.iterations,
            "{b:?}: {} vs {}",
            warm.iterations,
            cold.iterations
        );
        eprintln!(
            "{b:?}: friction rel diff {rel:.1e}, film {dh:.1e} sigma, iterations warm {} cold {}",
            warm.iterations, cold.iterations
        );
    }
}
