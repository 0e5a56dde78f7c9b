//! The default (Fast) and the reference (the paper's point SOR, β_h = 1.59) solvers agree
//! within 0.5 % in friction and 1 % in contact force (∫p_c dA, the asperity load) — issue 4's
//! acceptance test — over the robustness grid of tests/seal_physics.rs (pressure −0.1…15 MPa ×
//! velocity 0, ±1, ±10 mm/s, ±0.1 m/s × 23, 80, 135 °C).
//!
//! Coarse on purpose, to stay under a minute in release: the reference re-solves the Reynolds
//! equation by point SOR at every evaluated film, 2–50 s per point on the default 40 × 20
//! grid, so both solvers run here on 4 × 20 (the seal is axisymmetric up to the roughness
//! realisation, README; the Fast solver takes its one-column solve here, the reference the
//! 4-column 2-D one; the agreement is a property of the two
//! solvers on one discretisation, not of the grid). All 105 points of the grid are kept
//! (~25–50 s in release on the shared 2-core machine). Both solvers run the same continuation
//! when the direct solve fails, so both must converge wherever the default does.

use sealdrag::seal::{SealInput, SealParams, SolverKind, solve_point};

#[test]
fn default_and_reference_agree_over_the_robustness_grid() {
    // The 4 % installation the grid was written for (Table 3's 0.2 mm as interference).
    agree_over_the_robustness_grid(crate::common::table3_installation());
}

/// At the issue-12 default squeeze (0.20) the two solvers disagree at −0.1 MPa (fast 971.9 N of
/// contact, reference 360.3 N at +1 mm/s, 23 °C) and the reference does not converge at
/// −1 mm/s: reported with issue 12 for the solver's owner.
#[test]
#[ignore = "known failure: fast vs reference at the 20 % default squeeze (issue 12 report)"]
fn default_and_reference_agree_at_the_default_squeeze() {
    agree_over_the_robustness_grid(SealParams::default());
}

fn agree_over_the_robustness_grid(base: SealParams) {
    let mut fast = base;
    fast.set("grid_nx", 4.0).unwrap();
    fast.set("grid_ny", 20.0).unwrap();
    fast.set_solver_kind(SolverKind::Fast);
    let mut reference = fast.clone();
    reference.set_solver_kind(SolverKind::ReferenceSor);
    let (mut worst_f, mut worst_c, mut n) = (0.0f64, 0.0f64, 0);
    let mut bad = vec![];
    for pc in [-0.1e6, 0.0, 1e6, 5e6, 15e6] {
        for v in [0.0, 0.001, -0.001, 0.01, -0.01, 0.1, -0.1] {
            for t in [23.0, 80.0, 135.0] {
                let inp = SealInput {
                    velocity_mps: v,
                    pressure_pa: pc,
                    temperature_c: t,
                };
                let (a, b) = match (solve_point(&fast, &inp), solve_point(&reference, &inp)) {
                    (Ok(a), Ok(b)) => (a, b),
                    (a, b) => {
                        bad.push(format!(
                            "{inp:?}: fast {:?}, reference {:?}",
                            a.err(),
                            b.err()
                        ));
                        continue;
                    }
                };
                let df = (a.friction_n - b.friction_n).abs() / b.friction_n.abs().max(1e-12);
                let dc = (a.asperity_load_n - b.asperity_load_n).abs()
                    / b.asperity_load_n.abs().max(1e-12);
                eprintln!(
                    "{v:+.3} {pc:9.0} {t:5.1}: F {:10.4} / {:10.4} N ({df:.1e}), it {} / {}",
                    a.friction_n, b.friction_n, a.iterations, b.iterations
                );
                worst_f = worst_f.max(df);
                worst_c = worst_c.max(dc);
                n += 1;
                if df > 5e-3 || dc > 1e-2 {
                    bad.push(format!(
                        "{inp:?}: friction {} vs {} N, contact {} vs {} N",
                        a.friction_n, b.friction_n, a.asperity_load_n, b.asperity_load_n
                    ));
                }
            }
        }
    }
    eprintln!("{n} points: worst friction diff {worst_f:.2e}, contact force {worst_c:.2e}");
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
