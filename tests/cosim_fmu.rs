//! The product path: the closed loop through the two packaged FMUs (FMI 2.0 C ABI, our
//! importer `sealdrag::fmi2::import::Fmu2Slave`) reproduces the in-process loop. Both run the
//! same library code with the same inputs in the same order, so they must agree bit for bit;
//! any difference means the FMU binding or the adapter changes a number.

use sealdrag::assess::run_condition;
use sealdrag::cosim::{CosimError, CosimParams, fmu, in_process};
use std::path::PathBuf;

use crate::common::{self, coarse_params, fmus};

/// The FMUs of this test build, in a directory of this test's own.
fn fmu_dir() -> PathBuf {
    fmus::packaged_into("fmu-cosim-test")
}

#[test]
fn fmu_loop_matches_in_process_loop_bitwise() {
    let dir = fmu_dir();
    let params = CosimParams::default();
    let mut a = in_process(coarse_params(), Default::default(), params.clone()).unwrap();
    let mut b = fmu::load(&dir, &coarse_params(), &Default::default(), params).unwrap();
    // 0.4 s: a 15 mm pedal ramp up over 0.2 s and back (apply, stick, slide, release).
    let compared = common::compare_bitwise(&mut a, &mut b, 4000, 0.2, |_, _| {});
    // At least the apply and the first stick/slip transitions (30 ms) were compared.
    assert!(compared >= 300, "only {compared} steps compared");
}

#[test]
fn fmu_assessment_indices_match_in_process() {
    let dir = fmu_dir();
    let (profile, opts) = common::short_case();
    let params = CosimParams::default();
    let mut a = in_process(coarse_params(), Default::default(), params.clone()).unwrap();
    let mut b = fmu::load(&dir, &coarse_params(), &Default::default(), params).unwrap();
    let (ra, rb) = match (
        run_condition(&mut a, &profile, &opts, |_| {}),
        run_condition(&mut b, &profile, &opts, |_| {}),
    ) {
        (Ok(ra), Ok(rb)) => (ra, rb),
        // A seal solve that does not converge stops both at the same communication point.
        (Err(ea), Err(eb)) => {
            let t = |e: &sealdrag::assess::AssessError| match e {
                sealdrag::assess::AssessError::Cosim(CosimError::Seal { t_s, .. }) => Some(*t_s),
                _ => None,
            };
            assert!(t(&ea).is_some(), "{ea}");
            assert_eq!(t(&ea), t(&eb), "in-process: {ea}\nFMU: {eb}");
            eprintln!("both runs stopped by the seal solver: {ea}");
            return;
        }
        (ra, rb) => panic!("in-process {:?} vs FMU {:?}", ra.err(), rb.err()),
    };
    // Bitwise, except where the FMU does not declare the double-sided clearance: then the
    // adapter reports NaN rather than a made-up number.
    let mut ib = rb.indices;
    if ib.clearance_double_m.is_nan() {
        eprintln!("BrakeHydraulics.fmu declares no brake_clearance_double / outer_clearance");
        ib.clearance_double_m = ra.indices.clearance_double_m;
    }
    assert_eq!(ra.indices, ib);
    assert_eq!(ra.steps, rb.steps);
}

#[test]
#[allow(clippy::field_reassign_with_default)]
fn fmu_parameters_set_by_name_reach_the_model() {
    // A dry friction coefficient outside [0, 1] is refused by the FMU's parameter check, so a
    // refusal proves the value got through to the model (and a valid one is accepted).
    let dir = fmu_dir();
    let mut seal = sealdrag::seal::SealParams::default();
    seal.set("dry_friction_coefficient", 0.08).unwrap();
    assert!(fmu::load(&dir, &seal, &Default::default(), CosimParams::default()).is_ok());
    // Bypass `set`'s own range check to see the FMU's.
    seal.dry_friction_coefficient = 2.0;
    let e = fmu::load(&dir, &seal, &Default::default(), CosimParams::default())
        .err()
        .expect("out-of-range parameter must be refused");
    assert!(e.to_string().contains("dry_friction_coefficient"), "{e}");
}

/// A sweep's worker loads the FMUs once (issue 23, item 4): one `FmuLoader` runs four
/// points, unzipping and loading the pair once and instantiating it per run, and each run
/// equals a loop of freshly loaded FMUs bit for bit (an instance of a loaded library starts
/// from nothing of the previous run). The loader holds the loaded pair, whose unzipped copies go
/// with the last handle (`fmi_import_own::a_loaded_fmu_removes_its_unzipped_copy_with_its_last_instance`).
#[test]
fn a_worker_loads_the_fmus_once_for_many_points() {
    let dir = fmu_dir();
    let params = CosimParams::default();
    let (profile, opts) = common::short_case();
    let mut loader = fmu::FmuLoader::default();
    for friction in [0.05, 0.07, 0.09, 0.07] {
        let seal = sealdrag::seal::SealParams {
            dry_friction_coefficient: friction,
            ..coarse_params()
        };
        let mut reused = loader
            .load(&dir, &seal, &Default::default(), params.clone())
            .unwrap();
        let a = run_condition(&mut reused, &profile, &opts, |_| {}).unwrap();
        let mut fresh = fmu::load(&dir, &seal, &Default::default(), params.clone()).unwrap();
        let b = run_condition(&mut fresh, &profile, &opts, |_| {}).unwrap();
        assert_eq!(
            format!("{:?}", a.indices),
            format!("{:?}", b.indices),
            "μ = {friction}"
        );
        assert_eq!(a.steps, b.steps);
    }
    assert_eq!(loader.loads(), 1);
}

/// The variable-step master rolls the FMUs back with fmi2GetFMUstate/fmi2SetFMUstate as it
/// rolls the in-process models back with a copy, so the two loops agree bit for bit and no
/// event goes unlocated (issue 23, item 1).
#[test]
fn the_adaptive_master_rolls_the_fmus_back_as_the_models() {
    let dir = fmu_dir();
    let (params, profile, opts) = common::short_adaptive_case();
    let mut a = in_process(coarse_params(), Default::default(), params.clone()).unwrap();
    let ra = run_condition(&mut a, &profile, &opts, |_| {}).unwrap();
    let mut b = fmu::load(&dir, &coarse_params(), &Default::default(), params).unwrap();
    let rb = run_condition(&mut b, &profile, &opts, |_| {}).unwrap();
    assert!(
        ra.rejected_steps > 0,
        "no step was rolled back: the test shows nothing"
    );
    assert_eq!((ra.steps, ra.rejected_steps), (rb.steps, rb.rejected_steps));
    assert_eq!(b.unlocated_events(), 0);
    assert_eq!(format!("{:?}", ra.indices), format!("{:?}", rb.indices));
}
