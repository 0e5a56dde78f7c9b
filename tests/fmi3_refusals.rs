//! The FMI 3.0 refusal paths through the real .so of the packaged FMI 3.0 FMUs, driven by our
//! FMI 3.0 importer (`sealdrag::fmi3::import::Fmu3Slave`): every misuse answers `fmi3Error`
//! (never a crash), logs a message that names the function and the variable or value
//! reference (and, for a value, the allowed range), changes nothing, and leaves the instance
//! usable. The FMI 2.0 counterparts: src/models/fmi2_tests/ and python_tests/test_misuse.py.
//! A NULL instance and an `nValues` that differs from `nValueReferences` cannot be passed
//! through the importer (it checks both itself): python_tests/test_fmi3_refusals_raw.py calls
//! the binary with them.

use sealdrag::fmi2::import::ImportError;
use sealdrag::fmi3::import::Fmu3Slave;
use sealdrag::fmi3::types::fmi3Error;

use crate::common::fmus;

const H: f64 = 1e-4;

fn fmu3(model: &str) -> std::path::PathBuf {
    fmus::packaged_into("fmu-fmi3-refusals")
        .join(sealdrag::package::FMI3_DIR)
        .join(format!("{model}.fmu"))
}

fn load(model: &str) -> Fmu3Slave {
    Fmu3Slave::load(&fmu3(model), "refusals", false).unwrap()
}

/// An instance in Step Mode at t = 0.
fn stepping(model: &str) -> Fmu3Slave {
    let mut s = load(model);
    s.enter_initialization_mode(0.0, None).unwrap();
    s.exit_initialization_mode().unwrap();
    s
}

/// The call failed with fmi3Error and a message holding every one of `parts`.
fn refused<T>(r: Result<T, ImportError>, parts: &[&str]) {
    let Err(e) = r else {
        panic!("the call should be refused: {parts:?}")
    };
    assert_eq!(e.status, Some(fmi3Error), "{e}");
    for p in parts {
        assert!(e.message.contains(p), "'{p}' not in: {}", e.message);
    }
}

fn vr(s: &Fmu3Slave, name: &str) -> u32 {
    s.variable(name).unwrap().vr
}

#[test]
fn unknown_value_references_are_named() {
    for model in ["SealDrag", "BrakeHydraulics"] {
        let mut s = stepping(model);
        refused(
            s.set_float64s(&[99_999], &[1.0]),
            &[
                "fmi3SetFloat64",
                "unknown value reference 99999",
                "no Float64 variable has it",
            ],
        );
        let mut out = [0.0];
        refused(
            s.get_float64s(&[99_999], &mut out),
            &["fmi3GetFloat64", "unknown value reference 99999"],
        );
        // a real value reference of another type: the refusal names that variable
        let t = s.description().variables.iter().find(|v| {
            v.ty == sealdrag::fmi3::import::Fmi3Type::Int32 && v.causality == "parameter"
        });
        if let Some(v) = t.cloned() {
            refused(
                s.get_float64s(&[v.vr], &mut out),
                &[&format!("is the Int32 variable '{}'", v.name)],
            );
        }
        // still usable
        s.do_step(H).unwrap();
    }
}

#[test]
fn calls_out_of_the_state_machine_are_refused() {
    // fmi3DoStep in Instantiated and in Initialization Mode (FMI 3.0 §4.2.4: Step Mode only)
    let mut s = load("SealDrag");
    refused(
        s.do_step(H),
        &["fmi3DoStep", "illegal call sequence", "allowed:"],
    );
    refused(
        s.exit_initialization_mode(),
        &["fmi3ExitInitializationMode", "illegal call sequence"],
    );
    s.enter_initialization_mode(0.0, None).unwrap();
    refused(s.do_step(H), &["fmi3DoStep", "illegal call sequence"]);
    s.exit_initialization_mode().unwrap();
    s.do_step(H).unwrap();
    // a second initialisation of a running instance
    refused(
        s.enter_initialization_mode(0.0, None),
        &["fmi3EnterInitializationMode", "illegal call sequence"],
    );
    s.do_step(H).unwrap();
}

#[test]
fn fixed_parameters_and_time_cannot_be_set_after_initialisation() {
    let mut s = stepping("SealDrag");
    let before = s.get_int32("grid_nx").unwrap();
    refused(
        s.set_int32("grid_nx", before + 1),
        &["fmi3SetInt32", "'grid_nx'", "cannot be set in state"],
    );
    assert_eq!(s.get_int32("grid_nx").unwrap(), before);
    // the independent variable is never settable
    let t = vr(&s, "time");
    refused(s.set_float64s(&[t], &[1.0]), &["fmi3SetFloat64", "time"]);
    // an output is not an input
    refused(
        s.set_float64("friction_force", 1.0),
        &["fmi3SetFloat64", "'friction_force'"],
    );
    s.do_step(H).unwrap();
    let mut b = stepping("BrakeHydraulics");
    refused(
        b.set_float64("max_substep", 1e-6),
        &["fmi3SetFloat64", "'max_substep'", "cannot be set in state"],
    );
}

#[test]
fn out_of_range_and_non_finite_values_are_refused_and_the_previous_kept() {
    let mut s = stepping("SealDrag");
    s.set_float64("piston_velocity", 0.01).unwrap();
    refused(
        s.set_float64("piston_velocity", 1.0),
        &[
            "fmi3SetFloat64",
            "piston_velocity = 1 rejected: allowed range [-0.2, 0.2]",
            "previous value 0.01 kept",
        ],
    );
    refused(
        s.set_float64("seal_temperature", f64::NAN),
        &["fmi3SetFloat64", "seal_temperature", "allowed range"],
    );
    assert_eq!(s.get_float64("piston_velocity").unwrap(), 0.01);
    s.do_step(H).unwrap();
    // an Enumeration outside its items, before initialisation (where it may be set)
    let mut p = load("SealDrag");
    p.enter_initialization_mode(0.0, None).unwrap();
    refused(
        p.set_enumeration("solver", 7),
        &[
            "fmi3SetInt64",
            "solver = 7 rejected: allowed range one of 0 (fast)",
        ],
    );
    refused(
        p.set_int32("grid_nx", 0),
        &["grid_nx = 0 rejected: allowed range [1, 2048]"],
    );
    p.exit_initialization_mode().unwrap();
    p.do_step(H).unwrap();
}

#[test]
fn truncated_tampered_and_foreign_states_are_refused() {
    let mut s = stepping("SealDrag");
    s.set_float64("piston_velocity", 0.01).unwrap();
    s.do_step(H).unwrap();
    let st = s.get_state().unwrap();
    let blob = s.serialize(&st).unwrap();
    // cut anywhere: in the header, and in the payload
    for n in [0, 7, 20, blob.len() / 2, blob.len() - 1] {
        refused(s.deserialize(&blob[..n]), &["fmi3DeserializeFMUState"]);
    }
    refused(s.deserialize(&blob[..7]), &["is cut off"]);
    // one payload byte flipped: the checksum says so
    let mut bad = blob.clone();
    let last = bad.len() - 1;
    bad[last] ^= 0x20;
    refused(
        s.deserialize(&bad),
        &["fmi3DeserializeFMUState", "crc32", "the state is corrupt"],
    );
    // not a state of ours at all
    let mut junk = blob.clone();
    junk[..8].copy_from_slice(b"GARBAGE!");
    refused(
        s.deserialize(&junk),
        &["magic", "not a serialized FMU state"],
    );
    // a state of the other model (another instantiationToken) goes back only where it came from
    let mut h = stepping("BrakeHydraulics");
    let token = s.description().instantiation_token.clone();
    refused(h.deserialize(&blob), &["fmi3DeserializeFMUState", &token]);
    h.do_step(H).unwrap();
    // the good blob still restores, and the instance steps on
    let back = s.deserialize(&blob).unwrap();
    s.set_state(&back, H).unwrap();
    s.do_step(H).unwrap();
    s.free_state(back).unwrap();
    s.free_state(st).unwrap();
}

#[test]
fn calls_after_terminate_are_refused() {
    for model in ["SealDrag", "BrakeHydraulics"] {
        let mut s = stepping(model);
        s.do_step(H).unwrap();
        s.terminate().unwrap();
        refused(s.do_step(H), &["fmi3DoStep", "illegal call sequence"]);
        refused(s.terminate(), &["fmi3Terminate", "illegal call sequence"]);
        refused(
            s.enter_initialization_mode(0.0, None),
            &["fmi3EnterInitializationMode", "illegal call sequence"],
        );
        let input = s
            .description()
            .variables
            .iter()
            .find(|v| v.causality == "input")
            .cloned()
            .unwrap();
        refused(
            s.set_float64s(&[input.vr], &[0.0]),
            &["fmi3SetFloat64", "illegal call sequence"],
        );
    }
}
