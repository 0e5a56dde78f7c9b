//! Issue 4: warm-started and cold solves agree within the solver tolerance.

use sealdrag::seal::SealParams;
use sealdrag::seal::solver::{self, Film, Start, Workspace};

// The 4 % installation these cases were written for: at the 0.20 default of issue 12 the
// rough 5 MPa case differs by 2.007e-4 σ against the 2e-4 σ bound and the skip stroke's
// −10 mm/s step does not converge (reported with issue 12).
use crate::common::{input, table3_installation};

/// A solve warm-started from the converged state at a neighbouring input (one 0.1 ms step
/// of a 5 MPa/s ramp is 500 Pa; here 1–5 % steps in pressure, a speed change, a temperature
/// change) equals the cold solve there within the solver tolerance: the Newton stops at an
/// undamped step below `tolerance` = 1e-4 (film/σ, pressure/p_scale), so both are within
/// ~that of the discrete solution: film 2e-4·σ, friction 1e-3 relative. Both the one-column
/// (default) and the 2-D (rough seal) solves.
#[test]
fn warm_and_cold_solves_agree() {
    let rough = SealParams {
        roughness_realisation_scale: 1.0,
        ..table3_installation()
    };
    let cases = [
        (
            table3_installation(),
            input(0.001, 2e6, 60.0),
            input(0.001, 2.02e6, 60.0),
        ),
        (
            table3_installation(),
            input(-2.4e-4, 3e6, 60.0),
            input(-2.4e-4, 2.9e6, 60.0),
        ),
        (
            table3_installation(),
            input(0.0, 1e6, 60.0),
            input(0.0, 1.05e6, 62.0),
        ),
        (
            table3_installation(),
            input(0.002, 4e6, 40.0),
            input(0.0025, 4e6, 40.0),
        ),
        (rough, input(0.001, 5e6, 23.0), input(0.001, 5.05e6, 23.0)),
    ];
    for (p, a, b) in cases {
        let sigma = p.composite_roughness_m();
        let mut ws = Workspace::default();
        solver::solve_contact_from(&p, &a, None, Film::Coupled, &mut ws, Start::Cold).unwrap();
        let warm =
            solver::solve_contact_from(&p, &b, None, Film::Coupled, &mut ws, Start::Warm).unwrap();
        let cold =
            solver::solve_contact(&p, &b, None, Film::Coupled, &mut Workspace::default()).unwrap();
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
        assert!(dh < 2e-4, "{b:?}: separation differs by {dh} sigma");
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
