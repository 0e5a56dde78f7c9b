//! Our own importer (`sealdrag::fmi2::import::Fmu2Slave`, used by src/cosim): SealDrag.fmu
//! stepped through it matches the physics bitwise; both FMUs load side by side (same binary,
//! two dlopen handles); errors carry the FMU's message.

use crate::common::{self, fmus};

use sealdrag::fmi2::import::{Fmu2Slave, LoadedFmu2};
use sealdrag::fmi2::types::{fmi2Discard, fmi2Error};
use sealdrag::seal::{SealDrag, SealInput};
use sealdrag::units::KELVIN_OFFSET;

#[test]
fn seal_fmu_through_own_importer_matches_physics() {
    let mut s = Fmu2Slave::load(&fmus::seal_fmu(), "seal").unwrap();
    for (n, v) in fmus::COARSE_GRID {
        s.set_integer_by_name(n, v).unwrap();
    }
    s.initialize(0.0).unwrap();
    let vv = s.vr("piston_velocity").unwrap();
    let vp = s.vr("seal_pressure").unwrap();
    let vf = s.vr("friction_force").unwrap();
    let vret = s.vr("retraction").unwrap();
    let t_k = s.get_real_by_name("seal_temperature").unwrap();
    let mut direct = SealDrag::new(common::coarse_params()).unwrap();
    for k in 0..200 {
        let (v, p) = fmus::input_profile(k);
        s.set_reals(&[vv, vp], &[v, p]).unwrap();
        s.do_step(1e-4).unwrap();
        let want = direct
            .step(
                &SealInput {
                    velocity_mps: v,
                    pressure_pa: p,
                    temperature_c: t_k - KELVIN_OFFSET,
                },
                1e-4,
            )
            .unwrap();
        assert_eq!(
            s.get_real(vf).unwrap().to_bits(),
            want.friction_force_n.to_bits()
        );
        assert_eq!(
            s.get_real(vret).unwrap().to_bits(),
            want.retraction_m.to_bits()
        );
        assert_eq!(s.get_boolean_by_name("stuck").unwrap(), want.stuck);
        assert_eq!(
            s.get_integer_by_name("solver_iterations").unwrap() as u32,
            want.solver_iterations
        );
    }
    assert!((s.time() - 0.02).abs() < 1e-12);
    assert!((s.last_successful_time().unwrap() - 0.02).abs() < 1e-12);
    s.terminate().unwrap();
}

/// A loaded FMU's unzipped copy lives while a handle or an instance does, and is removed
/// with the last of them: a sweep that loads once per worker leaves nothing in the temporary
/// directory. (Each load has a directory of its own, so this holds whatever other tests of
/// the process unzip meanwhile.)
#[test]
fn a_loaded_fmu_removes_its_unzipped_copy_with_its_last_instance() {
    let unit = LoadedFmu2::load(&fmus::seal_fmu()).unwrap();
    let dir = unit.dir().to_path_buf();
    assert!(
        dir.join("modelDescription.xml").is_file(),
        "{}",
        dir.display()
    );
    let a = Fmu2Slave::instantiate(&unit, "a").unwrap();
    let b = Fmu2Slave::instantiate(&unit, "b").unwrap();
    drop(unit);
    drop(a);
    assert!(dir.is_dir(), "removed while an instance still uses it");
    drop(b);
    assert!(
        !dir.exists(),
        "unzipped copy left behind: {}",
        dir.display()
    );
}

#[test]
fn both_fmus_load_side_by_side_and_errors_carry_messages() {
    let mut seal = Fmu2Slave::load(&fmus::seal_fmu(), "seal").unwrap();
    for (n, v) in fmus::COARSE_GRID {
        seal.set_integer_by_name(n, v).unwrap();
    }
    let mut hyd = Fmu2Slave::load(&fmus::hydraulics_fmu(), "hyd").unwrap();
    assert_eq!(hyd.description().model_identifier, "BrakeHydraulics");
    hyd.set_boolean_by_name("use_internal_seal_spring", true)
        .unwrap();
    seal.initialize(0.0).unwrap();
    hyd.initialize(0.0).unwrap();
    assert!(hyd.get_boolean_by_name("use_internal_seal_spring").unwrap());
    // A rejected value: fmi2Error, message names the variable and its range, value kept.
    seal.set_real_by_name("seal_pressure", 1.5e6).unwrap();
    let e = seal
        .set_real_by_name("seal_pressure", f64::NAN)
        .unwrap_err();
    assert_eq!(e.status, Some(fmi2Error));
    assert!(
        e.message.contains("seal_pressure") && e.message.contains("[-101325, 30000000] Pa"),
        "{e}"
    );
    assert_eq!(seal.get_real_by_name("seal_pressure").unwrap(), 1.5e6);
    seal.set_real_by_name("seal_pressure", 0.0).unwrap();
    assert!(seal.set_real_by_name("no_such_variable", 1.0).is_err());
    // The step status is visible to the caller (fmi2Error for h <= 0, never a crash).
    let e = seal.do_step(0.0).unwrap_err();
    assert_eq!(e.status, Some(fmi2Error));
    assert_ne!(e.status, Some(fmi2Discard));
    // Closed loop for 10 steps of 0.1 ms after a 10 mm pedal step: every seal step succeeds
    // (DESIGN.md §9: no fmi2Discard within the declared ranges), and what moves is bounded by
    // hand. The master piston travels pedal / pedal ratio (docs/hydraulics.md); the seal holds
    // the piston while its force is below the breakaway, so its force is the elastic
    // −k_t·deflection, and the deflection is the piston's travel since the seal started with
    // it (stick/slip of DESIGN.md §3), until it first slips.
    let ratio = hyd.get_real_by_name("pedal_ratio").unwrap();
    let (mut x_piston, mut slipped) = (0.0, false);
    for k in 0..10 {
        hyd.set_real_by_name("pedal_travel", 0.01).unwrap();
        hyd.do_step(1e-4).unwrap();
        let v = hyd.get_real_by_name("piston_velocity").unwrap();
        let p = hyd.get_real_by_name("caliper_pressure").unwrap();
        seal.set_real_by_name("piston_velocity", v).unwrap();
        seal.set_real_by_name("seal_pressure", p).unwrap();
        seal.do_step(1e-4)
            .unwrap_or_else(|e| panic!("seal step {k} at v {v} m/s, p {p} Pa: {e}"));
        x_piston += v * 1e-4;
        let f = seal.get_real_by_name("friction_force").unwrap();
        hyd.set_real_by_name("seal_force", f).unwrap();
        slipped |= !seal.get_boolean_by_name("stuck").unwrap();
        if !slipped {
            let d = seal.get_real_by_name("seal_deflection").unwrap();
            assert!(
                (d - x_piston).abs() <= 1e-12 + 1e-9 * x_piston.abs(),
                "step {k}: {d} vs {x_piston} m"
            );
        }
    }
    let s = hyd.get_real_by_name("master_piston_travel").unwrap();
    assert!((s - 0.01 / ratio).abs() < 1e-12, "{s} vs {}", 0.01 / ratio);
    assert!(
        x_piston > 0.0,
        "the pedal step pushed the piston out: {x_piston} m"
    );
}
