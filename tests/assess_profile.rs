//! Pedal profiles from Table 5 (rule in src/assess/profile.rs and docs/assessment.md).
//! Every expected number is a hand calculation from the rule and the paper's Table 5.

use sealdrag::assess::{ProfileRule, ProfileSpec, build_profile, builtin_conditions};

fn spec(x: f64, r: f64, t: f64, n: u32, rel: Option<f64>) -> ProfileSpec {
    ProfileSpec {
        name: "test".into(),
        max_pedal_mm: x,
        avg_pedal_rate_mmps: r,
        braking_time_s: t,
        apply_cycles: n,
        release_rate_mmps: rel,
        final_hold_mm: 0.0,
    }
}

fn rule0() -> ProfileRule {
    ProfileRule {
        lead_in_s: 0.0,
        ..ProfileRule::default()
    }
}

#[test]
fn ramp_slope_peak_and_duration() {
    // 10 mm at 5 mm/s: apply 2 s; symmetric release 2 s; T = 6 s → hold 2 s.
    let p = build_profile(&spec(10.0, 5.0, 6.0, 1, None), &rule0()).unwrap();
    let slope = (p.travel_m(1.0) - p.travel_m(0.5)) / 0.5;
    assert!(
        (slope - 5e-3).abs() < 1e-12,
        "apply slope {slope} m/s = 5 mm/s"
    );
    assert!((p.peak_m() - 10e-3).abs() < 1e-15);
    assert!(
        (p.travel_m(2.0) - 10e-3).abs() < 1e-15,
        "peak reached at X/r = 2 s"
    );
    assert!((p.travel_m(3.9) - 10e-3).abs() < 1e-15, "held until 4 s");
    assert!((p.hold_s - 2.0).abs() < 1e-12);
    assert!(
        (p.last_release_start_s() - 4.0).abs() < 1e-12,
        "release starts after the hold"
    );
    assert!(
        (p.travel_m(5.0) - 5e-3).abs() < 1e-12,
        "half released at 5 s"
    );
    assert!((p.braking_end_s - 6.0).abs() < 1e-12);
    assert_eq!(p.travel_m(6.0), 0.0);
    assert_eq!(p.travel_m(100.0), 0.0, "zero after the braking time");
    assert!((p.release_rate_mmps - 5.0).abs() < 1e-12);
}

#[test]
fn lead_in_shifts_the_profile() {
    let rule = ProfileRule {
        lead_in_s: 0.5,
        ..ProfileRule::default()
    };
    let p = build_profile(&spec(10.0, 5.0, 6.0, 1, None), &rule).unwrap();
    assert_eq!(p.travel_m(0.4), 0.0);
    assert!(
        (p.travel_m(1.5) - 5e-3).abs() < 1e-12,
        "1 s into the apply: 5 mm"
    );
    assert!((p.braking_end_s - 6.5).abs() < 1e-12);
}

#[test]
fn release_is_shortened_to_fit_the_braking_time() {
    // Table 5 condition 1: 14.52 mm at 2.90 mm/s → apply 5.0069 s; T = 9.48 s leaves
    // 4.4731 s < 5.0069 s, so the release takes 4.4731 s (3.2461 mm/s) with no hold.
    let p = build_profile(&spec(14.52, 2.90, 9.48, 1, None), &rule0()).unwrap();
    assert_eq!(p.hold_s, 0.0);
    let t_apply = 14.52 / 2.90;
    assert!((p.release_rate_mmps - 14.52 / (9.48 - t_apply)).abs() < 1e-9);
    assert!((p.travel_m(t_apply) - 14.52e-3).abs() < 1e-15);
    assert!((p.braking_end_s - 9.48).abs() < 1e-12);
}

#[test]
fn condition_2_has_two_cycles() {
    // 36.39 mm at 6.04 mm/s, 22 s, two cycles of 11 s: apply 6.0248 s, release 4.9752 s.
    let p = build_profile(&spec(36.39, 6.04, 22.0, 2, None), &rule0()).unwrap();
    let t_apply = 36.39 / 6.04;
    let peaks = [t_apply, 11.0 + t_apply];
    for t in peaks {
        assert!((p.travel_m(t) - 36.39e-3).abs() < 1e-12, "peak at {t} s");
    }
    assert!(
        p.travel_m(11.0).abs() < 1e-15,
        "back at zero between the cycles"
    );
    // Count local maxima of the sampled profile: two.
    let xs: Vec<f64> = (0..2200).map(|k| p.travel_m(k as f64 * 0.01)).collect();
    let maxima = xs
        .windows(3)
        .filter(|w| w[1] > w[0] && w[1] >= w[2])
        .count();
    assert_eq!(maxima, 2);
    assert!((p.braking_end_s - 22.0).abs() < 1e-12);
}

#[test]
fn explicit_release_rate_is_used_when_it_fits() {
    // Condition 3 of the built-in table: 16.71 mm at 4.47 mm/s, released at 3 × 4.47 mm/s:
    // apply 3.7383 s, release 1.2461 s, hold 12.74 − 4.9844 = 7.7556 s.
    let c3 = builtin_conditions()
        .into_iter()
        .find(|c| c.condition.name == "condition 3")
        .unwrap();
    let p = build_profile(&c3.profile_spec(), &rule0()).unwrap();
    assert!((p.release_rate_mmps - 3.0 * 4.47).abs() < 1e-9);
    let hold = 12.74 - 16.71 / 4.47 - 16.71 / (3.0 * 4.47);
    assert!((p.hold_s - hold).abs() < 1e-9);
}

#[test]
fn infeasible_and_invalid_conditions_are_errors() {
    // 30 mm at 5 mm/s needs 6 s of a 5 s braking time.
    assert!(build_profile(&spec(30.0, 5.0, 5.0, 1, None), &rule0()).is_err());
    assert!(build_profile(&spec(10.0, 0.0, 5.0, 1, None), &rule0()).is_err());
    assert!(build_profile(&spec(f64::NAN, 5.0, 5.0, 1, None), &rule0()).is_err());
    assert!(build_profile(&spec(10.0, 5.0, 5.0, 0, None), &rule0()).is_err());
    assert!(build_profile(&spec(10.0, 5.0, 5.0, 1, Some(-1.0)), &rule0()).is_err());
}

/// `touches_zero` finds the profile's return to 0 between two cycles inside an interval that
/// straddles it (the profile is linear between knots, so the knot is the minimum).
#[test]
fn touches_zero_inside_an_interval() {
    let p = build_profile(&spec(20.0, 10.0, 10.0, 2, None), &rule0()).unwrap();
    let (t_zero, _) = *p
        .knots
        .iter()
        .find(|&&(t, x)| t > 0.0 && x <= 0.0)
        .expect("two cycles return to 0 between them");
    assert!(p.touches_zero(t_zero - 1e-4, t_zero + 1e-4));
    assert!(p.travel_m(t_zero - 1e-4) > 0.0 && p.travel_m(t_zero + 1e-4) > 0.0);
    assert!(!p.touches_zero(t_zero + 1e-4, t_zero + 2e-4));
}

/// Condition 2 (two cycles, vehicle route) at a fixed step that does not land on the knot
/// between its cycles: the driver's hold of the first cycle ends at that knot, so the second
/// cycle is held at the same target pressure, as at 0.1 ms (the peak pressure is the target
/// plus the overshoot of one step; a hold carried over reached 2.77 MPa against 1.80).
#[test]
fn the_drivers_hold_ends_between_cycles_at_any_step() {
    use sealdrag::assess::point::{PointOptions, setup_of};
    let spec = builtin_conditions()
        .into_iter()
        .find(|c| c.condition.name == "condition 2")
        .unwrap();
    let peak = |step_s: f64| {
        let setup = setup_of(&PointOptions {
            step_s,
            ..PointOptions::default()
        });
        let r = sealdrag::assess::run_one(&setup, &spec, &mut |_| {}).unwrap();
        (r.indices.peak_pressure_pa, r.target_pressure_pa.unwrap())
    };
    let (fine, target) = peak(1e-4);
    let (coarse, _) = peak(3e-4);
    assert!((fine - target).abs() < 0.01 * target, "{fine} vs {target}");
    assert!((coarse - fine).abs() < 0.01 * fine, "{coarse} vs {fine}");
}
