//! Tests of the reference brake hydraulic model (src/hydraulics). Every expected number is a
//! hand calculation from the paper's Table 1/2 values and the documented defaults
//! (docs/hydraulics.md), written out in the comments.

use sealdrag::hydraulics::*;

const PI: f64 = std::f64::consts::PI;

/// Apply at `rate` [m/s] to `max` [m], hold `hold` [s], release at `rate`, then rest.
fn trapezoid(t: f64, rate: f64, max: f64, hold: f64) -> f64 {
    let ta = max / rate;
    if t < ta {
        rate * t
    } else if t < ta + hold {
        max
    } else {
        (max - rate * (t - ta - hold)).max(0.0)
    }
}

struct Run {
    outs: Vec<(f64, HydraulicOutput)>,
    model: BrakeHydraulics,
}

fn run(
    params: HydraulicParams,
    h: f64,
    t_end: f64,
    seal_force_n: f64,
    pedal: impl Fn(f64) -> f64,
) -> Run {
    run_with(params, h, t_end, |_| seal_force_n, pedal)
}

fn run_with(
    params: HydraulicParams,
    h: f64,
    t_end: f64,
    seal: impl Fn(f64) -> f64,
    pedal: impl Fn(f64) -> f64,
) -> Run {
    let mut m = BrakeHydraulics::new(params).unwrap();
    let n = (t_end / h).round() as usize;
    let mut outs = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * h;
        let input = HydraulicInput {
            pedal_travel_m: pedal(t + h),
            seal_force_n: seal(t),
            ..Default::default()
        };
        let o = m.step(&input, t, h).unwrap();
        outs.push((t + h, o));
    }
    Run { outs, model: m }
}

fn area(d: f64) -> f64 {
    0.25 * PI * d * d
}

/// Node compliances C_M + C_C [m³/Pa] by hand: fluid (V/β) plus thin-wall line expansion
/// (V·D/(E·e)). Defaults: C_M = 47.83e-6/1.7e9 + 12.83e-6·3.3e-3/(2.07e11·0.71e-3)
/// = 2.842e-14, C_C = 38.22e-6/1.7e9 + 3.217e-6·3.2e-3/(5e9·1e-3) = 2.454e-14.
fn hand_compliance(p: &HydraulicParams) -> f64 {
    let beta = p.fluid_bulk_modulus;
    let v_hard = area(p.hard_line_inner_diameter) * p.hard_line_length;
    let v_hose = area(p.hose_inner_diameter) * p.hose_length;
    let c_m = (p.master_cylinder_dead_volume + v_hard) / beta
        + v_hard * p.hard_line_inner_diameter
            / (p.hard_line_youngs_modulus * p.hard_line_wall_thickness);
    let c_c = (p.caliper_dead_volume + v_hose) / beta
        + v_hose * p.hose_inner_diameter / (p.hose_youngs_modulus * p.hose_wall_thickness);
    c_m + c_c
}

/// Hand calculation of the held-pedal pressure once the port has closed at free travel s0:
/// the swept volume A_m (s - s0), less the clearance volume still to be taken up
/// (`gap_volume`), goes into the piston stroke A_c² p (2/K_p + 1/K_t) and the compliances.
fn hand_pressure(p: &HydraulicParams, s: f64, gap_volume: f64) -> f64 {
    let a_c = area(p.caliper_piston_diameter);
    let series = 2.0 / p.pad_contact_stiffness + 1.0 / p.caliper_stiffness;
    let dv = area(p.master_cylinder_diameter) * (s - p.master_cylinder_free_travel);
    p.reservoir_pressure + (dv - gap_volume) / (a_c * a_c * series + hand_compliance(p))
}

#[test]
fn static_balance_frictionless_matches_hand_calculation() {
    let p = HydraulicParams {
        pad_groove_friction: 0.0,
        guide_pin_friction: 0.0,
        ..HydraulicParams::default()
    };
    // Without sliding resistances the reservoir head (2.5 kPa · A_c = 8.7 N) alone closes both
    // gaps during a 5 s rest (line-limited inflow 2.5 kPa / 8.6e9 Pa·s/m³ = 2.9e-7 m³/s fills
    // the 8.4e-7 m³ clearance volume in ~3 s); then the pedal goes to 20 mm.
    // Pedal 20 mm / ratio 4 = 5 mm master travel, 4 mm past the port (s0 = 1 mm):
    // dV = 4.4526e-4 m² · 4e-3 m = 1.7810e-6 m³; A_c² (2/K_p + 1/K_t) = 1.2209e-5 · 6.682e-8
    // = 8.158e-13 m³/Pa; + C_M + C_C = 5.296e-14 -> p = 2.5 kPa + 2.0500 MPa.
    let r = run(p.clone(), 1e-4, 10.0, 0.0, |t| {
        trapezoid((t - 5.0).max(0.0), 10e-3, 20e-3, 100.0)
    });
    let o = r.model.output();
    let expect = hand_pressure(&p, 5e-3, 0.0);
    assert!((expect - 2.0525e6).abs() < 2e3, "hand value {expect}");
    assert!(
        (o.caliper_pressure_pa - expect).abs() < 0.005 * expect,
        "p_c={} hand={expect}",
        o.caliper_pressure_pa
    );
    // No flow at rest: caliper pressure equals master pressure.
    assert!((o.caliper_pressure_pa - o.master_pressure_pa).abs() < 1e-6 * expect);
    // Piston balance: p A + F_seal = F_inner; caliper balance: F_outer = F_inner.
    let a = area(p.caliper_piston_diameter);
    let f = o.caliper_pressure_pa * a;
    assert!((f + o.seal_force_n - o.pad_contact_force_n).abs() < 1e-6 * f);
    assert!((o.outer_pad_contact_force_n - o.pad_contact_force_n).abs() < 1e-6 * f);
    // Eq. 1, two faces: T = mu R_e (F_in + F_out) = 0.38 · 0.1 · 2 p A.
    assert!((o.braking_torque_nm - 0.038 * 2.0 * f).abs() < 1e-6 * o.braking_torque_nm);
    assert_eq!(o.drag_torque_nm, 0.0, "pedal applied: no drag torque");
}

#[test]
fn static_balance_with_sliding_resistances_and_seal_force() {
    let p = HydraulicParams::default();
    // A seal holding the piston back with 60 N (sliding, opposing extension) once the pads
    // are loaded (t > 1.5 s); 0 before, as a stuck seal at rest would be.
    let seal = |t: f64| if t > 1.5 { -60.0 } else { 0.0 };
    let r = run_with(p.clone(), 1e-4, 6.0, seal, |t| {
        trapezoid(t, 10e-3, 20e-3, 100.0)
    });
    let o = r.model.output();
    let a = area(p.caliper_piston_diameter);
    assert!((o.caliper_pressure_pa - o.master_pressure_pa).abs() < 1.0);
    assert_eq!(o.seal_force_n, -60.0);
    // Piston: p A + F_seal - F_inner = groove resistance, |.| <= f_s = 12 N.
    let resid = o.caliper_pressure_pa * a + o.seal_force_n - o.pad_contact_force_n;
    assert!(
        resid.abs() <= p.pad_groove_friction + 1e-6,
        "piston residual {resid}"
    );
    // Whole caliper: p A + F_seal (reaction on the housing) - F_outer = pin + outer groove
    // resistances, |.| <= f_x + f_s = 20 N.
    let resid2 = o.caliper_pressure_pa * a + o.seal_force_n - o.outer_pad_contact_force_n;
    assert!(resid2.abs() <= p.pad_groove_friction + p.guide_pin_friction + 1e-6);
    // Here the resistances keep the pads off the disc until the port has closed, so both gaps
    // (2c A_c = 0.24e-3 · 3.4942e-3 = 8.386e-7 m³) come out of the swept volume:
    // p = 2.5 kPa + (1.7810e-6 - 8.386e-7) / 8.688e-13 = 1.0872 MPa. The resistances and the
    // seal force (<= 104 N in all, on 3.494e-3 m² · 6.68e-8 m/N / 8.688e-13 m³/Pa) shift it
    // by at most 0.028 MPa (2.6 %).
    let hand = hand_pressure(&p, 5e-3, 2.0 * p.pad_clearance * a);
    assert!((hand - 1.0872e6).abs() < 1e3, "{hand}");
    assert!(
        (o.caliper_pressure_pa - hand).abs() < 0.03 * hand,
        "p_c={} hand={hand}",
        o.caliper_pressure_pa
    );
}

#[test]
fn fluid_volume_is_conserved() {
    let p = HydraulicParams::default();
    let r = run(p, 1e-4, 14.0, -60.0, |t| {
        trapezoid(t, 6.04e-3, 36.39e-3, 2.0)
    });
    let vb = r.model.volume_balance();
    // Compare against the largest volume moved: piston 0.24 mm + pad/caliper compression
    // on 3.49e-3 m² is ~1e-6 m³; the Newton tolerances (1e-3 Pa on 5e-14 m³/Pa nodes,
    // 1e-10 m/s on 3.5e-3 m²) allow ~1e-16 m³ per sub-step.
    let peak = r
        .outs
        .iter()
        .map(|(_, o)| o.piston_displacement_m * 3.494e-3)
        .fold(0.0, f64::max);
    assert!(peak > 5e-7);
    assert!(
        vb.error().abs() < 1e-9 * peak,
        "volume error {:e}",
        vb.error()
    );
    // Mid-run check as well, while pressurised.
    let p2 = HydraulicParams {
        other_wheels_compliance: 2e-12,
        ..HydraulicParams::default()
    };
    let r2 = run(p2, 1e-4, 6.0, 0.0, |t| trapezoid(t, 6.04e-3, 36.39e-3, 2.0));
    let vb2 = r2.model.volume_balance();
    assert!(vb2.other_wheels > 1e-7 && vb2.fluid_compression > 1e-9 && vb2.line_expansion > 0.0);
    assert!(vb2.error().abs() < 1e-9 * vb2.master_swept, "{vb2:?}");
}

#[test]
fn clearance_closes_before_pressure_rises() {
    let p = HydraulicParams::default();
    let r = run(p.clone(), 1e-4, 4.0, 0.0, |t| {
        trapezoid(t, 6.04e-3, 36.39e-3, 100.0)
    });
    let first = |pred: &dyn Fn(&HydraulicOutput) -> bool| {
        r.outs.iter().find(|(_, o)| pred(o)).map(|(t, o)| (*t, *o))
    };
    let (t_in, o_in) = first(&|o| o.pad_contact_force_n > 0.0).expect("inner contact");
    let (t_out, o_out) = first(&|o| o.outer_pad_contact_force_n > 0.0).expect("outer contact");
    // Hand calculation: the piston moves once p A > f_s = 12 N -> 3.4 kPa; the housing once
    // p A > f_x + f_s = 20 N -> 5.7 kPa. Until both pads touch the pressure stays at that
    // level (plus the line loss 8.6e9 Pa·s/m³ · 6.7e-7 m³/s = 5.8 kPa at this pedal rate).
    assert!(
        o_in.caliper_pressure_pa < 15e3,
        "{}",
        o_in.caliper_pressure_pa
    );
    assert!(
        o_out.caliper_pressure_pa < 15e3,
        "{}",
        o_out.caliper_pressure_pa
    );
    // Both gaps closed need a piston stroke of 2c = 0.24 mm relative to the bore:
    // 0.24e-3 · 3.4942e-3 m² = 8.386e-7 m³ = 1.8834 mm of master travel = 7.53 mm pedal,
    // after the 4 mm pedal free travel: t = 11.53 mm / 6.04 mm/s = 1.91 s.
    let t_both = t_in.max(t_out);
    assert!((t_both - 1.91).abs() < 0.05, "both pads touch at {t_both}");
    // "Before": over the whole take-up stroke, not only at the contact instants, the pressure
    // stays below the 15 kPa bound above, and it first reaches 0.1 MPa only after both pads
    // touch (from then on the pads' 3.4e7 N/m turn swept volume into pressure).
    let p_before = r
        .outs
        .iter()
        .filter(|(t, _)| *t < t_both)
        .map(|(_, o)| o.caliper_pressure_pa)
        .fold(f64::MIN, f64::max);
    assert!(p_before < 15e3, "pressure before contact {p_before}");
    let (t_rise, _) = first(&|o| o.caliper_pressure_pa > 1e5).expect("pressure rises");
    assert!(
        t_rise > t_both,
        "0.1 MPa at {t_rise}, both pads at {t_both}"
    );
    // Then the pressure rises to MPa.
    let peak = r
        .outs
        .iter()
        .map(|(_, o)| o.caliper_pressure_pa)
        .fold(0.0, f64::max);
    assert!(peak > 1e6);
}

#[test]
fn internal_seal_spring_runs_alone_and_retracts() {
    let p = HydraulicParams {
        use_internal_seal_spring: true,
        ..HydraulicParams::default()
    };
    // Seal input is ignored in this mode: give a nonsense value to prove it.
    let r = run(p.clone(), 1e-4, 12.0, 1e4, |t| {
        trapezoid(t, 10e-3, 20e-3, 2.0)
    });
    let peak = r
        .outs
        .iter()
        .map(|(_, o)| o.caliper_pressure_pa)
        .fold(0.0, f64::max);
    assert!(peak > 5e5, "pressure built: {peak}");
    let o = r.model.output();
    assert!(o.released);
    // Returned: spring force 1.07e7 x balances p_res A = 8.7 N plus at most f_s = 12 N:
    // x <= 20.7 N / 1.07e7 N/m = 1.9 µm.
    assert!(
        o.piston_displacement_m.abs() < 2e-6,
        "{}",
        o.piston_displacement_m
    );
    assert!(o.pad_contact_force_n == 0.0 && o.brake_clearance_m > 0.1e-3);
    // Floating caliper: the outer pad can only stay loaded by what the pin and outer groove
    // resistances hold, <= f_x + f_s = 20 N -> drag <= 0.38 · 0.1 · 20 N = 0.76 N·m.
    assert!(o.drag_torque_nm <= 0.76 + 1e-9, "{}", o.drag_torque_nm);
    assert!(o.drag_torque_nm < 5.0, "no drag by QC/T 592");
    // Residual pressure: reservoir head 2.5 kPa.
    assert!((o.residual_pressure_pa - 2.5e3).abs() < 1.0);
}

fn summary(r: &Run) -> [f64; 5] {
    let peak = r
        .outs
        .iter()
        .map(|(_, o)| o.caliper_pressure_pa)
        .fold(0.0, f64::max);
    let peak_x = r
        .outs
        .iter()
        .map(|(_, o)| o.piston_displacement_m)
        .fold(0.0, f64::max);
    let o = r.model.output();
    [
        peak,
        peak_x,
        o.piston_displacement_m,
        o.brake_clearance_double_m,
        o.caliper_pressure_pa,
    ]
}

/// A seal holding back the piston with 60 N while the pads are loaded (apply and hold of the
/// 36.39 mm / 6.04 mm/s stroke: contact at 1.9 s, release starts at 8.02 s), 0 otherwise.
fn seal_while_applied(t: f64) -> f64 {
    if t > 2.0 && t < 8.0 { -60.0 } else { 0.0 }
}

#[test]
#[allow(clippy::needless_range_loop)]
fn halving_the_step_changes_outputs_by_less_than_one_percent() {
    for internal in [false, true] {
        let mut res = Vec::new();
        for h in [2e-4, 1e-4] {
            let p = HydraulicParams {
                use_internal_seal_spring: internal,
                max_substep: h, // integration step = communication step
                ..HydraulicParams::default()
            };
            res.push(summary(&run_with(p, h, 14.0, seal_while_applied, |t| {
                trapezoid(t, 6.04e-3, 36.39e-3, 2.0)
            })));
        }
        for k in 0..5 {
            let (a, b) = (res[0][k], res[1][k]);
            let scale = a.abs().max(b.abs()).max(if k == 4 { 1e3 } else { 1e-6 });
            println!(
                "internal={internal} k={k}: {a:e} vs {b:e} rel {:e}",
                (a - b).abs() / scale
            );
            assert!(
                (a - b).abs() < 0.01 * scale,
                "internal={internal} k={k}: {a} vs {b}"
            );
        }
    }
    // A host with 10 ms steps (sub-stepped internally) gives the same answer as 0.1 ms.
    let p = HydraulicParams::default();
    let a = summary(&run_with(p.clone(), 1e-4, 14.0, seal_while_applied, |t| {
        trapezoid(t, 6.04e-3, 36.39e-3, 2.0)
    }));
    let b = summary(&run_with(p, 1e-2, 14.0, seal_while_applied, |t| {
        trapezoid(t, 6.04e-3, 36.39e-3, 2.0)
    }));
    for k in 0..4 {
        assert!(
            (a[k] - b[k]).abs() <= 0.01 * a[k].abs().max(1e-6),
            "k={k}: {} vs {}",
            a[k],
            b[k]
        );
    }
}

/// Error-controlled sub-steps (`substep_tolerance`, docs/hydraulics.md) on 2 ms host steps:
/// each sub-step is still one implicit-Euler step, which conserves the fluid volume whatever
/// its length (the balance holds to the Newton tolerances, as in
/// `fluid_volume_is_conserved`); the answers approach the fixed sub-steps' as the tolerance
/// shrinks; and at the variable-step master's 3e-11 m they agree with them within the 1 % of
/// the step-halving test above.
#[test]
fn error_controlled_substeps_conserve_volume_and_approach_fixed_substeps() {
    let stroke = |t| trapezoid(t, 6.04e-3, 36.39e-3, 2.0);
    let with = |tol: f64| {
        let p = HydraulicParams {
            substep_tolerance: tol,
            ..HydraulicParams::default()
        };
        run_with(p, 2e-3, 14.0, seal_while_applied, stroke)
    };
    let fixed = summary(&with(0.0));
    // The largest difference from the fixed sub-steps, relative as in the halving test.
    let deviation = |r: &Run| {
        let s = summary(r);
        (0..5)
            .map(|k| {
                let floor = if k == 4 { 1e3 } else { 1e-6 };
                (s[k] - fixed[k]).abs() / fixed[k].abs().max(floor)
            })
            .fold(0.0, f64::max)
    };
    let (loose, tight) = (with(3e-9), with(3e-11));
    let (d_loose, d_tight) = (deviation(&loose), deviation(&tight));
    println!("deviation from fixed sub-steps: tol 3e-9 m {d_loose:e}, 3e-11 m {d_tight:e}");
    assert!(d_tight < d_loose, "{d_tight} vs {d_loose}");
    assert!(d_tight < 0.01, "{d_tight}");
    let peak = tight
        .outs
        .iter()
        .map(|(_, o)| o.piston_displacement_m * 3.494e-3)
        .fold(0.0, f64::max);
    let vb = tight.model.volume_balance();
    assert!(
        vb.error().abs() < 1e-9 * peak,
        "volume error {:e}",
        vb.error()
    );
}

#[test]
fn bitwise_deterministic_and_state_roundtrips() {
    let pedal = |t: f64| trapezoid(t, 6.04e-3, 36.39e-3, 1.0);
    let p = HydraulicParams::default();
    let a = run(p.clone(), 1e-4, 3.0, -55.0, pedal);
    let b = run(p.clone(), 1e-4, 3.0, -55.0, pedal);
    for ((_, x), (_, y)) in a.outs.iter().zip(&b.outs) {
        assert_eq!(format!("{x:?}"), format!("{y:?}"));
        assert_eq!(
            x.caliper_pressure_pa.to_bits(),
            y.caliper_pressure_pa.to_bits()
        );
    }
    // FMU state: serialise mid-run, continue both; identical bits.
    let json = serde_json::to_string(&a.model).unwrap();
    let mut c: BrakeHydraulics = serde_json::from_str(&json).unwrap();
    let mut d = a.model.clone();
    for k in 0..2000 {
        let t = 3.0 + k as f64 * 1e-4;
        let i = HydraulicInput {
            pedal_travel_m: pedal(t + 1e-4),
            seal_force_n: -55.0,
            ..Default::default()
        };
        let oc = c.step(&i, t, 1e-4).unwrap();
        let od = d.step(&i, t, 1e-4).unwrap();
        assert_eq!(
            oc.piston_displacement_m.to_bits(),
            od.piston_displacement_m.to_bits()
        );
        assert_eq!(
            oc.caliper_pressure_pa.to_bits(),
            od.caliper_pressure_pa.to_bits()
        );
    }
}

#[test]
fn bad_inputs_and_parameters_are_errors_not_panics() {
    let mut m = BrakeHydraulics::new(HydraulicParams::default()).unwrap();
    let ok = HydraulicInput {
        pedal_travel_m: 0.01,
        seal_force_n: 0.0,
        ..Default::default()
    };
    assert!(m.step(&ok, 0.0, 0.0).is_err());
    assert!(m.step(&ok, 0.0, -1e-4).is_err());
    assert!(m.step(&ok, 0.0, f64::NAN).is_err());
    // 1000 s at the 5e-5 s sub-step would be 2e7 sub-steps: refused (bounded work), state kept.
    assert!(m.step(&ok, 0.0, 1e3).is_err());
    // A 1 ps step is one tiny implicit-Euler sub-step (mass/h ~ 1e12 dominates): fine.
    assert!(m.step(&ok, 0.0, 1e-12).is_ok());
    let before = m.output();
    let nan = HydraulicInput {
        pedal_travel_m: f64::NAN,
        seal_force_n: 0.0,
        ..Default::default()
    };
    assert!(m.step(&nan, 0.0, 1e-4).is_err());
    assert_eq!(m.output(), before, "state unchanged after a refused step");
    // A huge seal force (1 MN) or a pedal far beyond the stroke still returns Ok or Err.
    let wild = HydraulicInput {
        pedal_travel_m: 0.2,
        seal_force_n: 1e6,
        ..Default::default()
    };
    let _ = m.step(&wild, 1e-4, 1e-3);

    let mut p = HydraulicParams::default();
    assert!(p.set("no_such_parameter", 1.0).is_err());
    assert!(p.set("pad_clearance", -1.0).is_err());
    assert!(p.set("pad_clearance", f64::INFINITY).is_err());
    assert!(p.set("friction_faces", 1.5).is_err());
    // Every declared parameter can be read and written, and its default is in range.
    let d = HydraulicParams::default();
    d.validate().unwrap();
    for info in HydraulicParams::infos() {
        let v = d.get(info.name).unwrap_or_else(|| panic!("{}", info.name));
        assert!(v >= info.min && v <= info.max, "{} default {v}", info.name);
        let mut q = d.clone();
        q.set(info.name, info.max).unwrap();
        assert_eq!(q.get(info.name), Some(info.max));
    }
}

/// Apply/hold/release runs at Table 5's pedal figures (max travel, average rate; hold 3 s);
/// prints the figures quoted in docs/hydraulics.md (`cargo test --release --test
/// hydraulics_model figures -- --nocapture`) and checks the peak pressure by hand.
#[test]
fn figures_for_table5_pedal_strokes() {
    let conds = [
        (14.52e-3, 2.90e-3),
        (36.39e-3, 6.04e-3),
        (16.71e-3, 4.47e-3),
    ];
    for internal in [false, true] {
        for (i, &(max, rate)) in conds.iter().enumerate() {
            let p = HydraulicParams {
                use_internal_seal_spring: internal,
                ..HydraulicParams::default()
            };
            let t_end = 2.0 * max / rate + 3.0 + 3.0;
            let r = run(p.clone(), 1e-4, t_end, 0.0, |t| {
                trapezoid(t, rate, max, 3.0)
            });
            let peak = r
                .outs
                .iter()
                .map(|(_, o)| o.caliper_pressure_pa)
                .fold(0.0, f64::max);
            let peak_x = r
                .outs
                .iter()
                .map(|(_, o)| o.piston_displacement_m)
                .fold(0.0, f64::max);
            let t_contact = r
                .outs
                .iter()
                .find(|(_, o)| o.pad_contact_force_n > 0.0 && o.outer_pad_contact_force_n > 0.0)
                .map(|(t, _)| *t)
                .unwrap_or(f64::NAN);
            let o = r.model.output();
            println!(
                "internal={internal} cond {}: pedal {:.2} mm @ {:.2} mm/s: peak p {:.4} MPa, \
                 peak piston {:.4} mm, both pads at {:.3} s, final: piston {:.4} mm, \
                 clearance {:.4} mm, double {:.4} mm, drag {:.3} N·m (eq.2 literal {:.3}), \
                 residual {:.4} MPa",
                i + 1,
                max * 1e3,
                rate * 1e3,
                peak * 1e-6,
                peak_x * 1e3,
                t_contact,
                o.piston_displacement_m * 1e3,
                o.brake_clearance_m * 1e3,
                o.brake_clearance_double_m * 1e3,
                o.drag_torque_nm,
                o.drag_torque_eq2_nm,
                o.residual_pressure_pa * 1e-6
            );
            if !internal {
                // Seal input 0: hand pressure with both gaps taken after the port closes,
                // within the 2.6 % bound of the sliding resistances (see static test).
                let a = area(p.caliper_piston_diameter);
                let hand = hand_pressure(&p, max / p.pedal_ratio, 2.0 * p.pad_clearance * a);
                assert!((peak - hand).abs() < 0.03 * hand, "peak {peak} hand {hand}");
            }
            assert!(o.released && o.drag_torque_nm < 5.0);
        }
    }
}

/// The seal-force input closes the loop like SealDrag will: a spring seal computed outside
/// from the last output (zero-order hold, one step lag, as a co-simulation master does) at
/// 0.1 ms must reproduce the internal spring (Table 1, 1.07e7 N/m). Expected agreement: the
/// explicit coupling lag acts on the piston-on-spring mode with ω·h = sqrt(1.07e7 / 0.75)
/// · 1e-4 = 0.38 — stable; the quasi-static states differ by O(h · slow rates), < 1 %.
#[test]
fn external_spring_through_the_input_matches_the_internal_spring() {
    let pedal = |t: f64| trapezoid(t, 6.04e-3, 36.39e-3, 2.0);
    let h = 1e-4;
    let internal = summary(&run(
        HydraulicParams {
            use_internal_seal_spring: true,
            ..HydraulicParams::default()
        },
        h,
        16.0,
        0.0,
        pedal,
    ));
    let p = HydraulicParams::default();
    let k = p.seal_stiffness;
    let mut m = BrakeHydraulics::new(p).unwrap();
    let mut outs = Vec::new();
    for i in 0..(16.0 / h) as usize {
        let t = i as f64 * h;
        let seal = -k * m.output().piston_displacement_m;
        let o = m
            .step(
                &HydraulicInput {
                    pedal_travel_m: pedal(t + h),
                    seal_force_n: seal,
                    ..Default::default()
                },
                t,
                h,
            )
            .unwrap();
        outs.push((t + h, o));
    }
    let external = summary(&Run { outs, model: m });
    // Peak pressure, peak piston, final piston, final double clearance, final pressure.
    for (i, (a, b)) in internal.iter().zip(&external).enumerate() {
        // Final piston displacement is ~1.5 µm: compare on a 1 µm floor.
        let scale = a.abs().max(b.abs()).max(if i == 2 { 1e-6 } else { 0.0 });
        assert!(
            (a - b).abs() < 0.01 * scale,
            "k={i}: internal {a} vs external {b}"
        );
    }
}

/// Every parameter at its declared minimum and maximum: a short apply/release run returns
/// Ok or a HydraulicError, never panics (DESIGN: no panics on any input).
#[test]
fn extreme_parameters_do_not_panic() {
    let mut failures = Vec::new();
    for info in HydraulicParams::infos() {
        for v in [info.min, info.max] {
            let mut p = HydraulicParams::default();
            p.set(info.name, v).unwrap();
            let Ok(mut m) = BrakeHydraulics::new(p) else {
                continue;
            };
            for k in 0..400 {
                let t = k as f64 * 1e-3;
                let i = HydraulicInput {
                    pedal_travel_m: trapezoid(t, 0.1, 0.03, 0.1),
                    seal_force_n: -50.0,
                    ..Default::default()
                };
                if let Err(e) = m.step(&i, t, 1e-3) {
                    failures.push(format!("{}={v}: {e}", info.name));
                    break;
                }
            }
        }
    }
    println!("refused: {failures:?}");
    // With the 1 ms step split into sub-steps the model copes with every corner.
    assert!(failures.is_empty(), "{failures:?}");
}
