//! The product path: the closed loop through the two packaged FMUs (FMI 2.0 C ABI, our
//! importer `sealdrag::fmi2::import::Fmu2Slave`) reproduces the in-process loop. Both run the
//! same library code with the same inputs in the same order, so they must agree bit for bit;
//! any difference means the FMU binding or the adapter changes a number.

use sealdrag::assess::{
    ProfileRule, ProfileSpec, RunOptions, SettleParams, build_profile, run_condition,
};
use sealdrag::cosim::{CosimError, CosimParams, fmu, in_process};
use std::path::PathBuf;

/// Package the FMUs from this test build's cdylib into a directory of our own.
fn fmu_dir() -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(package).clone()
}

fn package() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile = exe.parent().and_then(|d| d.parent()).unwrap().to_path_buf();
    let lib = profile.join(sealdrag::package::LIB_FILE);
    assert!(
        lib.exists(),
        "{} missing: cargo build --release --lib first",
        lib.display()
    );
    let out = profile.join("fmu-cosim-test");
    sealdrag::package::package_all(&lib, &out).expect("packaging");
    out
}

#[test]
fn fmu_loop_matches_in_process_loop_bitwise() {
    let dir = fmu_dir();
    let params = CosimParams::default();
    let mut a = in_process(coarse(), Default::default(), params.clone()).unwrap();
    let mut b = fmu::load(&dir, &coarse(), &Default::default(), params).unwrap();
    // 0.4 s: a 15 mm pedal ramp up over 0.2 s and back (apply, stick, slide, release).
    let mut compared = 0;
    for k in 1..=4000 {
        let t = k as f64 * 1e-4;
        let pedal = 15e-3 * (1.0 - (t - 0.2).abs() / 0.2).max(0.0);
        // Where the seal solver does not converge both loops must fail at the same step (the
        // FMU reports fmi2Discard); the comparison stops there.
        let (sa, sb) = match (a.step(pedal), b.step(pedal)) {
            (Ok(sa), Ok(sb)) => (sa, sb),
            (Err(_), Err(_)) => {
                eprintln!("both loops stopped by the seal solver at step {k}");
                break;
            }
            (ra, rb) => panic!("step {k}: in-process {ra:?} vs other {rb:?}"),
        };
        compared += 1;
        assert_eq!(
            hyd_key(&sa.hydraulics),
            hyd_key(&sb.hydraulics),
            "hydraulics differ at step {k}"
        );
        assert_eq!(
            seal_key(&sa.seal),
            seal_key(&sb.seal),
            "seal differs at step {k}"
        );
    }
    // At least the apply and the first stick/slip transitions (30 ms) were compared.
    assert!(compared >= 300, "only {compared} steps compared");
}

#[test]
fn fmu_assessment_indices_match_in_process() {
    let dir = fmu_dir();
    let spec = ProfileSpec {
        name: "short".into(),
        max_pedal_mm: 15.0,
        avg_pedal_rate_mmps: 30.0,
        braking_time_s: 1.0,
        apply_cycles: 1,
        release_rate_mmps: None,
        final_hold_mm: 0.0,
    };
    let profile = build_profile(&spec, &ProfileRule::default()).unwrap();
    let opts = RunOptions {
        settle: SettleParams {
            min_settle_s: 0.2,
            max_settle_s: 0.5,
            ..SettleParams::default()
        },
        ..RunOptions::default()
    };
    let params = CosimParams::default();
    let mut a = in_process(coarse(), Default::default(), params.clone()).unwrap();
    let mut b = fmu::load(&dir, &coarse(), &Default::default(), params).unwrap();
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

/// The hydraulic outputs every BrakeHydraulics FMU declares (the adapter's required eight).
fn hyd_key(o: &sealdrag::hydraulics::HydraulicOutput) -> [f64; 8] {
    [
        o.piston_velocity_mps,
        o.piston_displacement_m,
        o.caliper_pressure_pa,
        o.brake_clearance_m,
        o.pad_contact_force_n,
        o.braking_torque_nm,
        o.drag_torque_nm,
        o.residual_pressure_pa,
    ]
}

/// An 8 × 4 contact grid instead of 40 × 20: the loop, not the grid, is under test here, and
/// the seal solve dominates the test time.
fn coarse() -> sealdrag::seal::SealParams {
    let mut p = sealdrag::seal::SealParams::default();
    p.set("grid_nx", 8.0).unwrap();
    p.set("grid_ny", 4.0).unwrap();
    p
}

/// The seal's Real outputs every SealDrag FMU declares (what the adapter reads).
fn seal_key(o: &sealdrag::seal::StepOutput) -> [f64; 8] {
    [
        o.friction_force_n,
        o.retraction_m,
        o.restoring_force_n,
        o.sliding_resistance_n,
        o.film_ratio_min,
        o.film_ratio_mean,
        o.asperity_load_share,
        o.wear_depth_max_m,
    ]
}
