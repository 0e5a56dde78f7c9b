//! The seal solver converges along input histories (issue 2's bounded, honest solver; issue 5's
//! closed loop needs every step): the point that used to fail (step 96 of the python FMU table,
//! −0.9 mm/s, 2.664 MPa, 40 °C, where the branch connected to rest folds, docs/physics.md
//! "Convergence"), the python table itself and ramps through retraction stepped with
//! `SealDrag::step` without a single failed step.

use sealdrag::seal::solver::{self, SolveRequest, Start, Workspace};
use sealdrag::seal::{SealDrag, SealInput, SealParams, solve_point};

// The installation the fold point was found at (the 4 % squeeze): at the issue-12 default
// this point converges directly and the table's step 96 sticks.
use crate::common::table3_installation;

/// The python table's step 96 (python_tests/fmuhelp.py `seal_input_table` at t = 0.096 s:
/// v = −3 mm/s·0.006/0.02, p = 3 MPa − 2.8 MPa·0.006/0.05).
const REPRO: SealInput = SealInput {
    velocity_mps: -0.0009,
    pressure_pa: 2_664_000.0,
    temperature_c: 40.0,
};

#[test]
fn the_fold_point_converges_cold_with_a_consistent_friction() {
    let s = solve_point(&table3_installation(), &REPRO).expect("the reproducer converges");
    assert!(s.converged);
    // Issue 2's sign convention: on retraction (velocity < 0) the seal's force on the piston
    // points towards the disc (> 0).
    assert!(s.friction_n > 0.0, "friction {} N", s.friction_n);
    // Below the dry limit (eq. 32 with the whole static contact force ∫p_sc on the
    // asperities, f_c = 0.06 of Table 3: 0.06·1561 N = 93.7 N here): the fluid at 2.664 MPa
    // carries part of the load. By hand, a linear film pressure across the band (eq. 3 with a
    // uniform gap, eq. 29) carries p_cyl·π·D·W_c/2 = 713 N, which leaves f_c·(1561 − 713) N =
    // 51 N; the fold branch carries more fluid (1248 N) and so less friction (25 N).
    let dry = 0.06 * s.static_contact_force_n;
    let area = std::f64::consts::PI * table3_installation().piston_diameter_m * s.contact_width_m;
    let smooth = 0.06 * (s.static_contact_force_n - REPRO.pressure_pa * area / 2.0);
    assert!(
        s.friction_n < smooth && smooth < dry,
        "{} vs {smooth}, {dry} N",
        s.friction_n
    );
    assert!(s.fluid_load_n > REPRO.pressure_pa * area / 2.0, "{s:?}");
    // The direct solve cannot reach it (the V = 0 branch folds at ~0.64 of the velocity):
    // the answer came from the continuation, and the report says so.
    assert!(s.continuation_steps > 0);
}

#[test]
fn the_fold_point_is_the_branch_reached_by_a_fine_pressure_ramp() {
    // Independent route to the same point: warm-started steps of 0.1332 MPa from 0 Pa at the
    // same velocity (no continuation needed in any step). The continuation's answer must be
    // this solution to within the solver tolerance (1e-4 of the film in σ → friction 1e-3).
    let p = table3_installation();
    let mut ws = Workspace::default();
    let mut start = Start::Cold;
    let mut last = None;
    for k in 0..=20 {
        let inp = SealInput {
            pressure_pa: REPRO.pressure_pa * k as f64 / 20.0,
            ..REPRO
        };
        let req = SolveRequest::steady(&p, &inp).with_start(start);
        let s =
            solver::solve_contact(&req, &mut ws).unwrap_or_else(|e| panic!("ramp step {k}: {e:?}"));
        assert_eq!(
            s.continuation_steps, 0,
            "ramp step {k} needed a continuation"
        );
        start = Start::Warm;
        last = Some(s);
    }
    let ramp = last.unwrap().friction_n;
    let cold = solve_point(&p, &REPRO).unwrap().friction_n;
    assert!(
        (cold - ramp).abs() <= 1e-3 * ramp.abs(),
        "cold {cold} N vs ramp {ramp} N"
    );
}

/// Step a history of (input, step) through `SealDrag::step`; every step must succeed.
fn run_history(
    params: SealParams,
    inputs: impl Iterator<Item = (SealInput, f64)>,
) -> Vec<(SealInput, sealdrag::seal::StepOutput)> {
    let mut seal = SealDrag::new(params).unwrap();
    inputs
        .enumerate()
        .map(|(k, (inp, dt))| {
            let out = seal
                .step(&inp, dt)
                .unwrap_or_else(|e| panic!("step {k} at {inp:?} failed: {e:?}"));
            assert!(out.friction_force_n.is_finite());
            (inp, out)
        })
        .collect()
}

fn interp(t: f64, xs: &[f64], ys: &[f64]) -> f64 {
    for w in 0..xs.len() - 1 {
        if t <= xs[w + 1] {
            let a = (t - xs[w]) / (xs[w + 1] - xs[w]);
            return ys[w] + a * (ys[w + 1] - ys[w]);
        }
    }
    ys[ys.len() - 1]
}

#[test]
fn the_python_fmu_table_runs_to_the_end() {
    // python_tests/fmuhelp.py `seal_input_table`, h = 1 ms, 200 steps, 40 °C: the input of
    // python_tests/test_seal_fmpy.py::test_seal_table_runs_to_the_end. Step k uses the input
    // at t_k (the FMU's inputs are set before the step from t_k).
    let t_end = 0.2;
    let tv = [0.0, 0.1, 0.35, 0.45, 0.55, 0.8, 0.9, 1.0].map(|f| f * t_end);
    let vv = [0.0, 5e-3, 5e-3, 0.0, -3e-3, -3e-3, 0.0, 0.0];
    let tp = [0.0, 0.3, 0.45, 0.7, 1.0].map(|f| f * t_end);
    let pv = [0.0, 3e6, 3e6, 0.2e6, 0.2e6];
    let inputs = (0..200).map(|k| {
        let t = k as f64 * 1e-3;
        let inp = SealInput {
            velocity_mps: interp(t, &tv, &vv),
            pressure_pa: interp(t, &tp, &pv),
            temperature_c: 40.0,
        };
        (inp, 1e-3)
    });
    let h = run_history(table3_installation(), inputs);
    // The history did cross the former failure: sliding back at −0.9 mm/s and 2.664 MPa.
    let (i96, o96) = &h[96];
    assert!((i96.velocity_mps - REPRO.velocity_mps).abs() < 1e-12);
    assert!((i96.pressure_pa - REPRO.pressure_pa).abs() < 1e-3);
    // 6 ms after the reversal the piston has moved back ~3 µm, far less than the 2·F_b/k_t it
    // takes to carry the seal's deflection over to the other side: the seal still grips
    // (the stick/slip of issue 11; before, it slipped with the sign of the velocity here).
    assert!(o96.stuck, "step 96: {o96:?}");
    // Pulled back by 3 mm/s over ~0.06 s after the release: the piston has retracted.
    assert!(h[199].1.retraction_m > 0.0);
}

#[test]
fn retraction_ramps_at_23_and_80_degc_never_fail_a_step() {
    // Apply: 40 steps of 1 ms at +5 mm/s while the pressure ramps 0.1 → 3 MPa (0.2 mm out);
    // retract 0.6 mm at the speeds of the brief (0.5, 1, 2, 5 mm/s) in 100 steps while the
    // pressure falls back to 0.1 MPa: the retraction band of the closed loop (DESIGN §5), on
    // the grid of the closed-loop tests (8 × 4) to stay fast, at 23 and 80 °C.
    let mut grid = SealParams::default();
    grid.set("grid_nx", 8.0).unwrap();
    grid.set("grid_ny", 4.0).unwrap();
    for t_c in [23.0, 80.0] {
        for v_back in [0.5e-3, 1e-3, 2e-3, 5e-3] {
            let dt_back = 0.6e-3 / v_back / 100.0;
            let apply = (0..40).map(move |k| {
                let inp = SealInput {
                    velocity_mps: 5e-3,
                    pressure_pa: 0.1e6 + 2.9e6 * k as f64 / 39.0,
                    temperature_c: t_c,
                };
                (inp, 1e-3)
            });
            let back = (0..100).map(move |k| {
                let inp = SealInput {
                    velocity_mps: -v_back,
                    pressure_pa: 3e6 - 2.9e6 * k as f64 / 99.0,
                    temperature_c: t_c,
                };
                (inp, dt_back)
            });
            let h = run_history(grid.clone(), apply.chain(back));
            // The seal's stick range is breakaway/k_t ≈ 50 N / 3.6e5 N/m ≈ 0.14 mm (k_t = G·A/b,
            // G = E/(2(1+ν)) ≈ 2.3 MPa, A = π·50 mm·3.5 mm, docs/physics.md): reversing through
            // twice that, 0.28 mm, is done well before the 0.6 mm of the retraction, so the last
            // step slides back with the friction towards the disc (issue 2's sign convention).
            let last = &h[h.len() - 1].1;
            assert!(
                !last.stuck && last.friction_force_n > 0.0,
                "T {t_c}, v {v_back}: {last:?}"
            );
            assert!(last.retraction_m > 0.0);
        }
    }
}

/// Found in review (2026-12-13): extension at 10 mm/s under a 5 MPa/s pressure ramp at 60 °C
/// (0.1 ms steps of 500 Pa from 0.5 MPa) folds the sliding branch near 0.5915 MPa (friction
/// −17.55, −17.60, −17.67 N over the last three steps) and no route converges there: the
/// cold solve fails too for 0.592–0.594 MPa (`sealdrag solve --velocity 0.01 --pressure
/// 593000 --temperature 60`), while 0.591 MPa (−17.67 N) and 0.595 MPa (−21.07 N, another
/// branch) converge. The FMU returned fmi2Discard at step 183, with or without skipping.
///
/// The former hole of the steady solver (review2: +10 mm/s, 0.592–0.594 MPa, 60 °C at the
/// 4 % installation of the time): a 5 MPa/s extension ramp through it, stepped as the FMU
/// does, never fails a step now that every step is an implicit film step (issue 11), at that
/// installation and at the 20 % default.
#[test]
fn extension_ramp_at_10_mm_s_and_60_degc_never_fails_a_step() {
    for p in [table3_installation(), SealParams::default()] {
        let mut s = SealDrag::new(p).unwrap();
        for k in 0..400usize {
            let inp = SealInput {
                velocity_mps: 1e-2,
                pressure_pa: 0.5e6 + 500.0 * k as f64,
                temperature_c: 60.0,
            };
            s.step(&inp, 1e-4)
                .unwrap_or_else(|e| panic!("step {k} at {inp:?}: {e}"));
        }
    }
}
