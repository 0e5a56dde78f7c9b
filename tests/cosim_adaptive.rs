//! The variable-step master (`CosimParams::adaptive`, docs/cosim.md) gives the fixed 0.1 ms
//! step's answers on the three built-in conditions and over the default verdict map (issue
//! 23, item 2), in-process: equal
//! verdicts, drag torques within 1 % or 0.01 N·m, end clearances within 0.1 µm, the seal's
//! `retraction` and the pad forces at the end within 1 % (or 0.1 µm / 0.1 N where the fixed
//! answer is near zero: 1 % of zero is no tolerance; 0.1 N on the 3.4e7 N/m pad is 3 nm of
//! compression, a thirtieth of the clearance tolerance). The tolerances are the but
//! for those floors; the reference is the fixed-step loop itself, not a stored number.

use sealdrag::assess::map::{default_axes, run_map};
use sealdrag::assess::point::{PointOptions, setup_of};
use sealdrag::assess::{ConditionRun, builtin_conditions, run_one, run_parallel_with, run_task};
use sealdrag::cosim::AdaptiveParams;
use sealdrag::cosim::fmu::FmuLoader;

fn setup(adaptive: bool) -> sealdrag::assess::Setup {
    setup_of(&PointOptions {
        adaptive: adaptive.then(AdaptiveParams::default),
        ..PointOptions::default()
    })
}

/// A free pad's gap (the fixed answer has no pad force) \[m\]: where the piston stops on the
/// release is where the seal sticks again, and the numerics do not fix that point to 0.1 µm
/// (docs/cosim.md, "Where it is weaker"; `scripts/free_pad_gaps.sh` over the default map):
/// halving the fixed step moves this gap by up to 0.13 µm, solving the film at every step
/// (`film_lag_max_s = 0`) by up to 0.15 µm, the variable step by up to 0.18 µm. It is no
/// margin of a verdict (a free pad is micrometres from the disc), but it is over the issue's
/// 0.1 µm: the variable step stays opt-in.
const FREE_PAD_GAP_TOLERANCE_M: f64 = 0.3e-6;

/// `a` (variable step) gives `f`'s (fixed step) answers within the module's tolerances;
/// returns the free pads' gap differences \[m\].
fn agree(f: &ConditionRun, a: &ConditionRun, what: &str) -> Vec<f64> {
    let within = |a: f64, b: f64, rel: f64, abs: f64| (a - b).abs() <= (rel * b.abs()).max(abs);
    let (x, y) = (&f.indices, &a.indices);
    assert_eq!(x.verdict, y.verdict, "{what}");
    let gap_tolerance = |force_n: f64| {
        if force_n > 0.0 {
            0.1e-6
        } else {
            FREE_PAD_GAP_TOLERANCE_M
        }
    };
    let checks = [
        (
            "drag torque",
            y.drag_torque_nm,
            x.drag_torque_nm,
            0.01,
            0.01,
        ),
        (
            "inner gap",
            y.inner_gap_m,
            x.inner_gap_m,
            0.0,
            gap_tolerance(x.inner_pad_force_n),
        ),
        (
            "outer gap",
            y.outer_gap_m,
            x.outer_gap_m,
            0.0,
            gap_tolerance(x.outer_pad_force_n),
        ),
        ("retraction", y.retraction_m, x.retraction_m, 0.01, 0.1e-6),
        (
            "inner pad force",
            y.inner_pad_force_n,
            x.inner_pad_force_n,
            0.01,
            0.1,
        ),
        (
            "outer pad force",
            y.outer_pad_force_n,
            x.outer_pad_force_n,
            0.01,
            0.1,
        ),
    ];
    for (name, got, want, rel, abs) in checks {
        assert!(
            within(got, want, rel, abs),
            "{what}: {name} {got:e} vs {want:e}"
        );
    }
    [
        (x.inner_pad_force_n, y.inner_gap_m - x.inner_gap_m),
        (x.outer_pad_force_n, y.outer_gap_m - x.outer_gap_m),
    ]
    .into_iter()
    .filter(|(force, _)| *force <= 0.0)
    .map(|(_, d)| d)
    .collect()
}

fn run_all(adaptive: bool) -> (Vec<ConditionRun>, f64) {
    let setup = setup(adaptive);
    let t0 = std::time::Instant::now();
    let runs = builtin_conditions()
        .iter()
        .map(|c| run_one(&setup, c, &mut |_| {}).unwrap())
        .collect();
    (runs, t0.elapsed().as_secs_f64())
}

#[test]
fn the_adaptive_master_gives_the_fixed_step_answers_on_the_built_in_conditions() {
    let (fixed, t_fixed) = run_all(false);
    let (adapt, t_adapt) = run_all(true);
    for (f, a) in fixed.iter().zip(&adapt) {
        let (x, y) = (&f.indices, &a.indices);
        eprintln!(
            "{}: steps {} vs {} (+{} rolled back); torque {:.5} vs {:.5} N·m; \
             inner gap {:.4} vs {:.4} µm; outer gap {:.4} vs {:.4} µm; retraction {:.4} vs \
             {:.4} µm; pad forces {:.3}/{:.3} vs {:.3}/{:.3} N; end {:.3} vs {:.3} s",
            f.name,
            f.steps,
            a.steps,
            a.rejected_steps,
            x.drag_torque_nm,
            y.drag_torque_nm,
            x.inner_gap_m * 1e6,
            y.inner_gap_m * 1e6,
            x.outer_gap_m * 1e6,
            y.outer_gap_m * 1e6,
            x.retraction_m * 1e6,
            y.retraction_m * 1e6,
            x.inner_pad_force_n,
            x.outer_pad_force_n,
            y.inner_pad_force_n,
            y.outer_pad_force_n,
            f.t_end_s,
            a.t_end_s
        );
        eprintln!(
            "  peak pedal {:.4} vs {:.4} mm, peak pressure {:.4} vs {:.4} MPa, steady {} {}",
            f.peak_pedal_m * 1e3,
            a.peak_pedal_m * 1e3,
            x.peak_pressure_pa * 1e-6,
            y.peak_pressure_pa * 1e-6,
            f.steady,
            a.steady
        );
        let _ = agree(f, a, &f.name);
        // The point of the master: fewer steps than the fixed loop.
        assert!(
            a.steps * 2 < f.steps,
            "{}: {} vs {} steps",
            f.name,
            a.steps,
            f.steps
        );
    }
    eprintln!("CPU (wall, one thread): fixed {t_fixed:.3} s, adaptive {t_adapt:.3} s");
}

/// The same over the default verdict map (seal squeeze 10–25 % × vehicle mass 2000–3500 kg,
/// 12 points × 3 conditions), as `sealdrag assess` runs it.
#[test]
fn the_adaptive_master_gives_the_fixed_step_answers_over_the_default_verdict_map() {
    let map = |adaptive: bool| {
        let s = setup(adaptive);
        run_map(&s, &builtin_conditions(), &default_axes(&s), |tasks| {
            Ok(run_parallel_with(2, tasks, FmuLoader::default, |f, t| {
                run_task(f, t, &mut |_| {})
            }))
        })
        .unwrap()
    };
    let (fixed, adapt) = (map(false), map(true));
    assert_eq!(fixed.points.len(), 12);
    let (mut cells, mut steps_f, mut steps_a, mut free) = (0, 0, 0, Vec::new());
    for (pf, pa) in fixed.points.iter().zip(&adapt.points) {
        for (name, (f, a)) in fixed.conditions.iter().zip(pf.runs.iter().zip(&pa.runs)) {
            let what = format!("{name} at {:?}", pf.params);
            let (f, a) = (f.as_ref().expect(&what), a.as_ref().expect(&what));
            free.extend(agree(f, a, &what));
            (cells, steps_f, steps_a) = (cells + 1, steps_f + f.steps, steps_a + a.steps);
        }
    }
    let worst = free.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
    let over = free.iter().filter(|d| d.abs() > 0.1e-6).count();
    eprintln!(
        "{cells} cells agree; steps {steps_f} fixed, {steps_a} variable; free pads' gaps: \
         {} of them, largest difference {:.3} µm, {over} over 0.1 µm",
        free.len(),
        worst * 1e6
    );
}

/// The longest fixed step the FMUs' documentation advises (`cosim::step_advice`: a tenth of
/// the piston's period on the seal's shear stiffness, 1 ms on the defaults) gives the 0.1 ms
/// answers on the three built-in conditions within the same tolerances.
#[test]
fn the_advised_fixed_step_gives_the_fixed_step_answers() {
    let fine = setup(false);
    let advice = sealdrag::cosim::step_advice(
        &fine.seal,
        &fine.hydraulics,
        fine.cosim.seal_temperature_k - sealdrag::units::KELVIN_OFFSET,
    )
    .unwrap();
    let coarse = setup_of(&PointOptions {
        step_s: advice.advised_max_s,
        ..PointOptions::default()
    });
    assert!(coarse.cosim.step_s >= 5.0 * fine.cosim.step_s, "{advice:?}");
    for c in builtin_conditions() {
        let f = run_one(&fine, &c, &mut |_| {}).unwrap();
        let a = run_one(&coarse, &c, &mut |_| {}).unwrap();
        let _ = agree(
            &f,
            &a,
            &format!("{} at {} s", c.condition.name, coarse.cosim.step_s),
        );
    }
}
