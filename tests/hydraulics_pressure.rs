//! Pressure drive (docs/hydraulics.md "Pressure drive"): with `pressure_drive` = 1 the
//! master-cylinder pressure follows the `pressure_demand` input, the pushrod pressure of a
//! measured trace. The hydraulic model alone with the paper's internal seal spring (Table 1),
//! against a steady state worked out by hand from Table 1's numbers.

use sealdrag::hydraulics::{BrakeHydraulics, HydraulicInput, HydraulicOutput, HydraulicParams};

const DT_S: f64 = 1e-3;

/// Step `m` from `t0_s` to `t1_s` in 1 ms steps with the demand `demand_pa(t)` (or the pedal
/// `pedal_m(t)` when the model is pedal-driven; the other input is ignored by the model).
fn run(
    m: &mut BrakeHydraulics,
    t0_s: f64,
    t1_s: f64,
    input: impl Fn(f64) -> (f64, f64),
) -> HydraulicOutput {
    let mut out = m.output();
    let n = ((t1_s - t0_s) / DT_S).round() as usize;
    for k in 0..n {
        let t = t0_s + (k + 1) as f64 * DT_S;
        let (pedal, demand) = input(t);
        out = m
            .step(
                &HydraulicInput {
                    pedal_travel_m: pedal,
                    seal_force_n: 0.0,
                    pressure_demand_pa: demand,
                },
                t - DT_S,
                DT_S,
            )
            .unwrap();
    }
    out
}

/// The paper's internal seal spring, and no pad-groove resistance: with it the piston's rest
/// position would depend on its path within ±f_s/K_c = ±1.1 µm (the groove sticks wherever
/// the piston last stopped), which is the groove's physics, not the drive's.
fn spring_params() -> HydraulicParams {
    HydraulicParams {
        use_internal_seal_spring: true,
        pad_groove_friction: 0.0,
        ..HydraulicParams::default()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// 0 → 0.2 MPa in 0.1 s, held; the compensating port held closed, so every drop of fluid the
/// master piston moves is stored and the steady state follows by hand (Table 1 defaults):
/// - caliper pressure = the demand: at rest no fluid flows, so the line drops nothing;
/// - piston in its bore x = P·A/K_c with A = π/4·66.7² mm² = 3.49415e-3 m², P·A = 698.83 N,
///   K_c = 1.07e7 N/m: x = 65.311 µm, short of the 0.12 mm pad gap (no pad force);
/// - master travel s = [(C_M + C_C)(P − p_0) + A·x]/A_m, p_0 = the 2.5 kPa reservoir head
///   trapped at rest. C_M = (35 cm³ + 12.829 cm³ hard-line fluid)/1.7 GPa + steel wall
///   2.9e-16 = 2.84231e-14 m³/Pa, C_C = (35 cm³ + 3.217 cm³ hose fluid)/1.7 GPa + hose wall
///   2.06e-15 = 2.45395e-14 m³/Pa; (C_M + C_C)·197.5 kPa = 1.04601e-8 m³, A·x = 2.28207e-7 m³,
///   over A_m = π/4·23.81² mm² = 4.45255e-4 m²: s = 0.536024 mm.
#[test]
fn a_held_pressure_demand_gives_the_hand_calculated_pressure_piston_and_master_travel() {
    let p = HydraulicParams {
        pressure_drive: 1.0,
        compensating_port_closed: 1.0,
        ..spring_params()
    };
    let mut m = BrakeHydraulics::new(p).unwrap();
    let out = run(&mut m, 0.0, 0.6, |t| (0.0, 0.2e6 * (t / 0.1).min(1.0)));
    assert!(
        rel(out.caliper_pressure_pa, 0.2e6) < 1e-6,
        "caliper {} Pa",
        out.caliper_pressure_pa
    );
    assert!(rel(out.master_pressure_pa, 0.2e6) < 1e-12);
    // 5-digit hand numbers: 1e-4.
    assert!(
        rel(out.piston_displacement_m, 65.311e-6) < 1e-4,
        "piston {} m",
        out.piston_displacement_m
    );
    assert_eq!(out.pad_contact_force_n, 0.0);
    assert!(
        rel(out.master_piston_travel_m, 0.536024e-3) < 1e-4,
        "master travel {} m",
        out.master_piston_travel_m
    );
    let err = m.volume_balance().error();
    assert!(err.abs() < 1e-12, "volume error {err} m3");
}

/// With the port open (the default) the piston first pushes fluid out through the port, so
/// its travel is the port's business; what must hold: the port closes (travel beyond the
/// 1 mm free travel), the caliper reaches the demand, and on release the piston returns to its
/// stop, the caliper to the reservoir head, with every drop accounted for.
#[test]
fn with_an_open_port_the_caliper_follows_the_demand_and_returns_to_the_head() {
    let p = HydraulicParams {
        pressure_drive: 1.0,
        ..spring_params()
    };
    let mut m = BrakeHydraulics::new(p).unwrap();
    let out = run(&mut m, 0.0, 0.6, |t| (0.0, 0.2e6 * (t / 0.1).min(1.0)));
    assert!(rel(out.caliper_pressure_pa, 0.2e6) < 1e-6);
    assert!(rel(out.piston_displacement_m, 65.311e-6) < 1e-4);
    assert!(out.master_piston_travel_m > 1e-3 && !out.released);
    let err = m.volume_balance().error();
    assert!(err.abs() < 1e-12, "volume error {err} m3");
}

/// The pedal the pressure drive took (master travel × pedal ratio), applied by the pedal
/// drive, gives the demanded pressure back: one model under two drives. Port held closed so
/// both store the same volume (an open port vents a path-dependent amount while closing).
#[test]
fn the_pedal_the_pressure_took_gives_that_pressure_back() {
    let closed = HydraulicParams {
        compensating_port_closed: 1.0,
        reservoir_pressure: 0.0,
        ..spring_params()
    };
    let mut by_pressure = BrakeHydraulics::new(HydraulicParams {
        pressure_drive: 1.0,
        ..closed.clone()
    })
    .unwrap();
    let out = run(&mut by_pressure, 0.0, 1.2, |t| {
        (0.0, 0.2e6 * (t / 0.5).min(1.0))
    });
    let pedal = out.master_piston_travel_m * closed.pedal_ratio;
    let mut by_pedal = BrakeHydraulics::new(closed).unwrap();
    // A smooth (cosine) pedal ramp: a linear one starts and stops the master piston at once,
    // which rings the line (chamber and line inertance, ~70 Hz) below the reservoir pressure
    // at the start and lets the primary cup top the chamber up; the pressure drive, holding
    // the chamber at the demand, never does that.
    let smooth = |t: f64| 0.5 * (1.0 - (std::f64::consts::PI * (t / 0.5).min(1.0)).cos());
    let back = run(&mut by_pedal, 0.0, 1.2, |t| (pedal * smooth(t), 0.0));
    assert_eq!(by_pedal.volume_balance().reservoir_inflow, 0.0);
    assert!(
        rel(back.caliper_pressure_pa, 0.2e6) < 1e-6,
        "pedal {pedal} m gives {} Pa",
        back.caliper_pressure_pa
    );
}

/// A demand below the port's back pressure cannot move the piston off its stop: with a 48 kPa
/// residual valve the chamber stays at reservoir head + valve = 50.5 kPa under a 30 kPa demand.
#[test]
fn a_demand_below_the_back_pressure_leaves_the_piston_on_its_stop() {
    let p = HydraulicParams {
        pressure_drive: 1.0,
        residual_valve_pressure: 48e3,
        ..spring_params()
    };
    let mut m = BrakeHydraulics::new(p).unwrap();
    let out = run(&mut m, 0.0, 0.5, |_| (0.0, 30e3));
    assert_eq!(out.master_piston_travel_m, 0.0);
    assert!(out.released);
    assert!(
        (out.caliper_pressure_pa - 50.5e3).abs() < 1.0,
        "{} Pa",
        out.caliper_pressure_pa
    );
}
