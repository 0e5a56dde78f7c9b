//! The axisymmetric reduction of the Fast solver (issue 4): with x-invariant inputs (the
//! default seal: roughness_realisation_scale = 0, uniform wear) the solve runs on one
//! circumferential column and is broadcast. It must agree with the full 2-D solve of the same
//! problem to the solver tolerance.
//!
//! The full 2-D solve of the same axisymmetric problem is forced by a wear field that differs
//! between columns by 1e-30 m: 1e-24 of σ = 1.686 µm, below the f64 resolution of the
//! separation h (~1e-22 m at h ~ µm), so the discrete equations are bitwise those of the
//! axisymmetric problem while the exact x-invariance test fails.

use sealdrag::seal::solver::{self, SolveRequest, Workspace};
use sealdrag::seal::{ContactSolution, SealInput, SealParams};

use crate::common::input;

fn solve(
    p: &SealParams,
    inp: &SealInput,
    wear: &[f64],
    ws: &mut Workspace,
) -> (ContactSolution, bool) {
    let s = solver::solve_contact(&SolveRequest::steady(p, inp).with_wear(Some(wear)), ws)
        .unwrap_or_else(|e| panic!("{inp:?}: {e}"));
    (s, ws.last_solve_reduced())
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// Reduced (one column) vs full 2-D at extension, retraction, rest and several pressures and
/// temperatures, with a uniform worn layer in one case. Tolerances: the Newton stops when the
/// undamped step is below `tolerance` (1e-4) in film/σ and in pressure/p_scale; the two runs
/// take different iterates (the one-column Jacobian has no lagged x terms), so each is
/// within ~that step of the common discrete solution: film 2e-4·σ, pressure 2e-4·p_scale,
/// friction and contact force 1e-3 relative.
#[test]
fn reduced_solve_equals_full_2d_solve() {
    let p = SealParams::default();
    let (nx, ny) = (p.nx(), p.ny());
    let sigma = p.composite_roughness_m();
    let uniform_wear = vec![0.0; nx * ny];
    let mut nudged = uniform_wear.clone();
    for j in 0..ny {
        nudged[j * nx + 1] = 1e-30;
    }
    // A worn seal (0.1 σ more wear towards the fluid side), still axisymmetric.
    let worn: Vec<f64> = (0..nx * ny)
        .map(|k| 0.1 * sigma * (k / nx) as f64 / ny as f64)
        .collect();
    let mut worn_nudged = worn.clone();
    for j in 0..ny {
        worn_nudged[j * nx + 2] += 1e-30;
    }
    let cases = [
        (input(0.001, 1e6, 23.0), &uniform_wear, &nudged),
        (input(-0.001, 1e6, 23.0), &uniform_wear, &nudged),
        (input(0.0, 3e6, 60.0), &uniform_wear, &nudged),
        (input(0.005, 5e6, 80.0), &uniform_wear, &nudged),
        (input(-2.4e-4, 2e6, 60.0), &worn, &worn_nudged),
    ];
    let (mut ws_r, mut ws_f) = (Workspace::default(), Workspace::default());
    for (inp, w_red, w_full) in cases {
        let (r, red) = solve(&p, &inp, w_red, &mut ws_r);
        let (f, full_red) = solve(&p, &inp, w_full, &mut ws_f);
        assert!(red, "x-invariant inputs must take the one-column solve");
        assert!(!full_red, "a column difference must take the 2-D solve");
        assert_eq!((r.nx, r.ny), (nx, ny));
        assert_eq!(r.film_m.len(), nx * ny);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-9);
        assert!(
            rel(r.friction_n, f.friction_n) < 1e-3,
            "{inp:?}: friction {} vs {}",
            r.friction_n,
            f.friction_n
        );
        assert!(
            rel(r.breakaway_friction_n, f.breakaway_friction_n) < 1e-3,
            "{inp:?}: breakaway"
        );
        assert!(
            rel(r.asperity_load_n, f.asperity_load_n) < 1e-3,
            "{inp:?}: contact force"
        );
        let pscale = inp
            .pressure_pa
            .max(f.static_pressure_pa.iter().cloned().fold(0.0, f64::max));
        let dh = max_abs_diff(&r.separation_m, &f.separation_m) / sigma;
        let dp = max_abs_diff(&r.fluid_pressure_pa, &f.fluid_pressure_pa) / pscale;
        let dc = max_abs_diff(&r.asperity_pressure_pa, &f.asperity_pressure_pa) / pscale;
        assert!(dh < 2e-4, "{inp:?}: separation differs by {dh} sigma");
        assert!(
            dp < 2e-4,
            "{inp:?}: fluid pressure differs by {dp} of p_scale"
        );
        assert!(
            dc < 2e-4,
            "{inp:?}: asperity pressure differs by {dc} of p_scale"
        );
        // The broadcast is x-invariant; the 2-D answer is too (to rounding).
        for j in 0..ny {
            let row = &f.film_m[j * nx..j * nx + nx];
            assert!(row.iter().all(|v| (v - row[0]).abs() <= 1e-9 * row[0]));
            assert!(
                r.film_m[j * nx..j * nx + nx]
                    .iter()
                    .all(|&v| v == r.film_m[j * nx])
            );
        }
        eprintln!(
            "{inp:?}: friction {:.6} vs {:.6} N, film {dh:.1e} sigma, p_f {dp:.1e}, iterations {} vs {}",
            r.friction_n, f.friction_n, r.iterations, f.iterations
        );
    }
}

/// A non-axisymmetric seal (the paper's node-level roughness, scale 1) is not reduced
/// (5 MPa: at 1 MPa the rough 2-D solve does not converge on main, robust's issue).
#[test]
fn rough_seal_takes_the_2d_solve() {
    let p = SealParams {
        roughness_realisation_scale: 1.0,
        ..Default::default()
    };
    let mut ws = Workspace::default();
    let req = SolveRequest::steady(&p, &input(0.001, 5e6, 23.0));
    let s = solver::solve_contact(&req, &mut ws).unwrap();
    assert!(!ws.last_solve_reduced());
    let (nx, ny) = (p.nx(), p.ny());
    // The roughness (σ-sized node heights) makes the separation vary along x.
    let sigma = p.composite_roughness_m();
    let row = &s.separation_m[(ny / 2) * nx..(ny / 2) * nx + nx];
    assert!(row.iter().any(|v| (v - row[0]).abs() > 0.1 * sigma));
}
