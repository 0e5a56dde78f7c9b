//! SealDrag.fmu loaded by an independent importer (the `fmi` crate, 0.8): 1,000 steps of a
//! pressure/velocity input, every output compared bitwise with `seal::SealDrag` called
//! directly with the same inputs. Bitwise because the FMU runs the same code on the same
//! inputs: any difference means the binding changed an input or an output. A step the
//! physics cannot solve must come back from the FMU as fmi2Discard at the same step.

use crate::common::{self, fmus};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;
use sealdrag::models::seal_drag::vars as sd;
use sealdrag::seal::{SealDrag, SealInput};
use sealdrag::units::KELVIN_OFFSET;

fn sd_vr(name: &str) -> u32 {
    sd::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name} not declared"))
        .vr
}

#[test]
fn thousand_steps_match_the_physics_bitwise() {
    let fmu = fmus::seal_fmu();
    let import: Fmi2Import = fmi::import::from_path(&fmu).expect("fmi crate loads SealDrag.fmu");
    assert_eq!(import.model_description().fmi_version, "2.0");
    assert_eq!(import.model_description().guid, sd::GUID);
    let mut inst = import
        .instantiate_cs("seal", false, false)
        .expect("instantiate");
    assert_eq!(inst.get_version(), "2.0");
    assert_eq!(inst.get_types_platform(), "default");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let t_k = KELVIN_OFFSET + 60.0;
    inst.set_real(&[sd::VR_SEAL_TEMPERATURE], &[t_k]).unwrap();
    // Parameters through the FMU: the coarse grid, also given to the direct model.
    let grid = fmus::COARSE_GRID;
    let vrs: Vec<u32> = grid.iter().map(|(n, _)| sd_vr(n)).collect();
    let vals: Vec<i32> = grid.iter().map(|(_, v)| *v).collect();
    inst.set_integer(&vrs, &vals).unwrap();
    inst.exit_initialization_mode().unwrap();

    let mut direct = SealDrag::new(common::coarse_params()).unwrap();
    let h = 1e-4;
    let reals = [
        sd::VR_FRICTION_FORCE,
        sd::VR_RETRACTION,
        sd::VR_RESTORING_FORCE,
        sd::VR_SLIDING_RESISTANCE,
        sd::VR_FILM_RATIO_MIN,
        sd::VR_FILM_RATIO_MEAN,
        sd::VR_ASPERITY_LOAD_SHARE,
        sd::VR_WEAR_DEPTH_MAX,
    ];
    let mut t = 0.0;
    for k in 0..1000 {
        let (v, p) = fmus::input_profile(k);
        inst.set_real(&[sd::VR_PISTON_VELOCITY, sd::VR_SEAL_PRESSURE], &[v, p])
            .unwrap();
        let fmu_status = inst.do_step(t, h, true);
        t += h;
        let want = direct.step(
            &SealInput {
                velocity_mps: v,
                pressure_pa: p,
                temperature_c: t_k - KELVIN_OFFSET,
            },
            h,
        );
        let want = match want {
            Ok(w) => {
                assert!(
                    fmu_status.is_ok(),
                    "step {k}: FMU {fmu_status:?}, physics Ok"
                );
                w
            }
            Err(e) => {
                assert!(
                    matches!(fmu_status, Err(fmi::fmi2::Fmi2Error::Discard)),
                    "step {k}: physics failed ({e}) but the FMU returned {fmu_status:?}"
                );
                panic!(
                    "the physics could not solve step {k} ({e}); the FMU returned fmi2Discard \
                     there as it must, but the 1,000-step comparison is incomplete"
                );
            }
        };
        let mut got = [0.0; 8];
        inst.get_real(&reals, &mut got).unwrap();
        let want_r = [
            want.friction_force_n,
            want.retraction_m,
            want.restoring_force_n,
            want.sliding_resistance_n,
            want.film_ratio_min,
            want.film_ratio_mean,
            want.asperity_load_share,
            want.wear_depth_max_m,
        ];
        for (i, (g, w)) in got.iter().zip(&want_r).enumerate() {
            assert_eq!(
                g.to_bits(),
                w.to_bits(),
                "step {k}, vr {}: {g} vs {w}",
                reals[i]
            );
        }
        let mut stuck = [0];
        inst.get_boolean(&[sd::VR_STUCK], &mut stuck).unwrap();
        assert_eq!(stuck[0] != 0, want.stuck, "step {k}: stuck");
        let mut it = [0];
        inst.get_integer(&[sd::VR_SOLVER_ITERATIONS], &mut it)
            .unwrap();
        assert_eq!(it[0] as u32, want.solver_iterations, "step {k}: iterations");
    }
    inst.terminate().unwrap();
}
