//! The FMU adapters (`sealdrag::cosim::fmu`) map names and units the way the FMU binding does:
//! driven through a `RealSlave` that hosts the library models behind the modelDescription's
//! variable names, the loop must reproduce the in-process loop bit for bit (same arithmetic,
//! only copied through value references). The real packaged-FMU comparison is in
//! `tests/cosim_fmu.rs`.

use sealdrag::cosim::fmu::{FmuHydraulics, FmuSeal, RealSlave};
use sealdrag::cosim::{CoSimulation, CosimError, CosimParams, in_process};
use sealdrag::hydraulics::{BrakeHydraulics, HydraulicInput, HydraulicParams};
use sealdrag::seal::{SealDrag, SealInput};
use sealdrag::units::KELVIN_OFFSET;

use crate::common::{self, coarse_params};

/// Value references as in modelDescription/BrakeHydraulics.xml.
/// Plus two optional outputs at made-up references (10, 11).
const HYD: [(&str, u32); 12] = [
    ("pedal_travel", 0),
    ("seal_force", 1),
    ("piston_velocity", 2),
    ("piston_displacement", 3),
    ("caliper_pressure", 4),
    ("brake_clearance", 5),
    ("pad_contact_force", 6),
    ("braking_torque", 7),
    ("drag_torque", 8),
    ("residual_pressure", 9),
    ("brake_clearance_double", 10),
    ("outer_clearance", 11),
];
const SEAL: [(&str, u32); 11] = [
    ("piston_velocity", 0),
    ("seal_pressure", 1),
    ("seal_temperature", 2),
    ("friction_force", 3),
    ("retraction", 4),
    ("restoring_force", 5),
    ("sliding_resistance", 6),
    ("film_ratio_min", 7),
    ("film_ratio_mean", 8),
    ("asperity_load_share", 9),
    ("wear_depth_max", 11),
];

struct MockHyd {
    m: BrakeHydraulics,
    u: [f64; 2],
    y: [f64; 12],
}
impl RealSlave for MockHyd {
    fn real_vr(&self, name: &str) -> Option<u32> {
        HYD.iter().find(|(n, _)| *n == name).map(|p| p.1)
    }
    fn set_reals(&mut self, vrs: &[u32], v: &[f64]) -> Result<(), CosimError> {
        for (r, x) in vrs.iter().zip(v) {
            match r {
                0 | 1 => self.u[*r as usize] = *x,
                _ => return Err(CosimError::Fmu(format!("vr {r} is not an input"))),
            }
        }
        Ok(())
    }
    fn get_reals(&mut self, vrs: &[u32], v: &mut [f64]) -> Result<(), CosimError> {
        for (r, x) in vrs.iter().zip(v.iter_mut()) {
            *x = *self
                .y
                .get(*r as usize)
                .ok_or(CosimError::Fmu("bad vr".into()))?;
        }
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), CosimError> {
        let o = self
            .m
            .step(
                &HydraulicInput {
                    pedal_travel_m: self.u[0],
                    seal_force_n: self.u[1],
                    ..Default::default()
                },
                t,
                h,
            )
            .map_err(|e| CosimError::Fmu(e.to_string()))?;
        self.y[2..].copy_from_slice(&[
            o.piston_velocity_mps,
            o.piston_displacement_m,
            o.caliper_pressure_pa,
            o.brake_clearance_m,
            o.pad_contact_force_n,
            o.braking_torque_nm,
            o.drag_torque_nm,
            o.residual_pressure_pa,
            o.brake_clearance_double_m,
            o.outer_clearance_m,
        ]);
        Ok(())
    }
}

struct MockSeal {
    m: SealDrag,
    u: [f64; 3],
    y: [f64; 12],
}
impl RealSlave for MockSeal {
    fn real_vr(&self, name: &str) -> Option<u32> {
        SEAL.iter().find(|(n, _)| *n == name).map(|p| p.1)
    }
    fn set_reals(&mut self, vrs: &[u32], v: &[f64]) -> Result<(), CosimError> {
        for (r, x) in vrs.iter().zip(v) {
            match r {
                0..=2 => self.u[*r as usize] = *x,
                _ => return Err(CosimError::Fmu(format!("vr {r} is not an input"))),
            }
        }
        Ok(())
    }
    fn get_reals(&mut self, vrs: &[u32], v: &mut [f64]) -> Result<(), CosimError> {
        for (r, x) in vrs.iter().zip(v.iter_mut()) {
            *x = *self
                .y
                .get(*r as usize)
                .ok_or(CosimError::Fmu("bad vr".into()))?;
        }
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), CosimError> {
        let o = self
            .m
            .step(
                &SealInput {
                    velocity_mps: self.u[0],
                    pressure_pa: self.u[1],
                    temperature_c: self.u[2] - KELVIN_OFFSET,
                },
                h,
            )
            .map_err(|e| CosimError::Fmu(e.to_string()))?;
        self.y[3..10].copy_from_slice(&[
            o.friction_force_n,
            o.retraction_m,
            o.restoring_force_n,
            o.sliding_resistance_n,
            o.film_ratio_min,
            o.film_ratio_mean,
            o.asperity_load_share,
        ]);
        self.y[11] = o.wear_depth_max_m;
        Ok(())
    }
}

#[test]
fn adapter_loop_reproduces_in_process_loop_bitwise() {
    let params = CosimParams::default();
    let mut a = in_process(coarse_params(), HydraulicParams::default(), params.clone()).unwrap();
    let hyd = FmuHydraulics::new(MockHyd {
        m: BrakeHydraulics::new(HydraulicParams::default()).unwrap(),
        u: [0.0; 2],
        y: [0.0; 12],
    })
    .unwrap();
    let seal = FmuSeal::new(MockSeal {
        m: SealDrag::new(coarse_params()).unwrap(),
        u: [0.0; 3],
        y: [0.0; 12],
    })
    .unwrap();
    let mut b = CoSimulation::new(hyd, seal, params).unwrap();
    // 0.3 s: a 15 mm pedal ramp over 0.15 s and back.
    let compared = common::compare_bitwise(&mut a, &mut b, 3000, 0.15, |sa, sb| {
        // The optional outputs the mock declares come through too.
        assert_eq!(
            sa.hydraulics.brake_clearance_double_m,
            sb.hydraulics.brake_clearance_double_m
        );
        assert_eq!(
            sa.hydraulics.outer_clearance_m,
            sb.hydraulics.outer_clearance_m
        );
    });
    // At least the apply and the first stick/slip transitions (30 ms) were compared.
    assert!(compared >= 300, "only {compared} steps compared");
}

#[test]
fn adapter_refuses_a_model_without_a_connected_variable() {
    struct Empty;
    impl RealSlave for Empty {
        fn real_vr(&self, _: &str) -> Option<u32> {
            None
        }
        fn set_reals(&mut self, _: &[u32], _: &[f64]) -> Result<(), CosimError> {
            Ok(())
        }
        fn get_reals(&mut self, _: &[u32], _: &mut [f64]) -> Result<(), CosimError> {
            Ok(())
        }
        fn do_step(&mut self, _: f64, _: f64) -> Result<(), CosimError> {
            Ok(())
        }
    }
    let e = FmuSeal::new(Empty).err().expect("must fail");
    assert!(e.to_string().contains("piston_velocity"), "{e}");
    let e = FmuHydraulics::new(Empty).err().expect("must fail");
    assert!(e.to_string().contains("pedal_travel"), "{e}");
}
