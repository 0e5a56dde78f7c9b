//! Residual pressure from mechanisms (issue 12), never a fixed value: with the compensating
//! port open a released caliper returns to the reservoir head (0 here); with the port held
//! closed (no pushrod free play) the trapped fluid's thermal expansion leaves a pressure that
//! rises with the fluid temperature; a residual check valve holds its setting. The hydraulic
//! model alone, with the paper's internal seal spring (Table 1), a 1 s apply to 20 mm of
//! pedal, 0.5 s hold, 0.5 s release, 1 s settle.

use sealdrag::hydraulics::{BrakeHydraulics, HydraulicInput, HydraulicParams};

fn residual(port_closed: f64, fluid_dt_k: f64, valve_pa: f64) -> (f64, f64) {
    let mut p = HydraulicParams {
        use_internal_seal_spring: true,
        reservoir_pressure: 0.0,
        ..HydraulicParams::default()
    };
    p.set("compensating_port_closed", port_closed).unwrap();
    p.set("fluid_temperature_rise", fluid_dt_k).unwrap();
    p.set("fluid_heating_time", 1.0).unwrap();
    p.set("residual_valve_pressure", valve_pa).unwrap();
    let mut m = BrakeHydraulics::new(p).unwrap();
    let dt = 1e-3;
    let pedal = |t: f64| {
        let x = 0.020;
        if t < 1.0 {
            x * t
        } else if t < 1.5 {
            x
        } else if t < 2.0 {
            x * (2.0 - t) / 0.5
        } else {
            0.0
        }
    };
    let mut out = m.output();
    for k in 0..3000 {
        let t = (k + 1) as f64 * dt;
        out = m
            .step(
                &HydraulicInput {
                    pedal_travel_m: pedal(t),
                    seal_force_n: 0.0,
                    ..Default::default()
                },
                k as f64 * dt,
                dt,
            )
            .unwrap();
    }
    assert!(out.released, "the pedal is back");
    // The volume bookkeeping closes with the thermal source included.
    let err = m.volume_balance().error();
    assert!(err.abs() < 1e-12, "volume error {err} m3");
    (out.residual_pressure_pa, m.state().fluid_dt)
}

#[test]
fn an_open_port_leaves_no_residual_pressure_even_with_hot_fluid() {
    for dt in [0.0, 10.0, 30.0] {
        let (p, _) = residual(0.0, dt, 0.0);
        assert!(p.abs() < 1.0, "fluid +{dt} K, open port: {p} Pa");
    }
}

#[test]
fn a_closed_port_leaves_a_pressure_that_rises_with_fluid_temperature() {
    // No heating: what is left is what the primary cup let in while the chamber dipped below
    // the reservoir during the quick release (the closed port then traps it): a few tens of
    // kPa, far below the heated cases.
    let (p0, _) = residual(1.0, 0.0, 0.0);
    assert!(p0.abs() < 0.1e6, "closed port, no heating: {p0} Pa");
    let mut last = p0;
    for dt in [2.0, 5.0, 10.0] {
        let (p, reached) = residual(1.0, dt, 0.0);
        assert!(
            (reached - dt).abs() < 1e-9,
            "fluid heated by {reached} K of {dt}"
        );
        assert!(p > last + 1e3, "+{dt} K: {p} Pa not above {last} Pa");
        eprintln!("closed port, fluid +{dt} K: residual {:.4} MPa", p * 1e-6);
        last = p;
    }
}

/// The check valve's setting is the pressure a released, open-port caliper keeps (drum
/// practice 7 psi = 48.26 kPa).
#[test]
fn a_residual_valve_holds_its_setting() {
    let (p, _) = residual(0.0, 0.0, 48.26e3);
    assert!((p - 48.26e3).abs() < 10.0, "{p} Pa");
}
