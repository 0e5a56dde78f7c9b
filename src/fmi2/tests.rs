//! State machine and misuse tests, calling the exported C functions directly (the same entry
//! points a master resolves with dlsym). They live here because they need `unsafe`, which the
//! crate allows only in src/fmi2/.

use std::ffi::{CStr, CString, c_void};
use std::sync::Mutex;

use super::exports::*;
use super::instance::{self, Instance};
use super::model::*;
use super::types::*;
use crate::fmi2Instantiate;
use crate::models::seal_drag::vars as sd;
use crate::units::KELVIN_OFFSET;

/// Raw messages as the host logger receives them: (status, category or None, text).
pub(super) type Sink = Mutex<Vec<(fmi2Status, Option<String>, String)>>;

/// The log sink of a test host, at a fixed address that the instance keeps as its
/// componentEnvironment. Owned through a raw pointer, not a `Box`: moving a `Box` asserts
/// unique access (Stacked Borrows), which invalidates the pointer the instance holds (Miri
/// reported exactly that for `Host { sink, c }`).
pub(super) struct SinkPtr(*mut Sink);

impl SinkPtr {
    pub(super) fn new() -> Self {
        Self(Box::into_raw(Box::new(Mutex::new(Vec::new()))))
    }
}

impl std::ops::Deref for SinkPtr {
    type Target = Sink;
    fn deref(&self) -> &Sink {
        // SAFETY: from Box::into_raw in `new`, freed only in `drop`.
        unsafe { &*self.0 }
    }
}

impl Drop for SinkPtr {
    fn drop(&mut self) {
        // SAFETY: from Box::into_raw in `new`, dropped once.
        drop(unsafe { Box::from_raw(self.0) });
    }
}

// Non-variadic definition of the variadic logger type: see import.rs `collect_log` for why this
// is sound on linux x86_64/aarch64 when no variadic arguments are passed (ours never are).
unsafe extern "C" fn raw_logger(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    let sink = unsafe { &*(env as *const Sink) };
    let cat = (!category.is_null()).then(|| {
        unsafe { CStr::from_ptr(category) }
            .to_string_lossy()
            .into_owned()
    });
    let msg = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    sink.lock().unwrap().push((status, cat, msg));
}

/// Under Miri (always nightly) the logger is defined C-variadic, as the type says: Miri
/// rightly reports the non-variadic definition above as a caller/callee mismatch.
#[cfg(miri)]
unsafe extern "C" fn variadic_logger(
    env: fmi2ComponentEnvironment,
    name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    _args: ...
) {
    unsafe { raw_logger(env, name, status, category, message) }
}

#[cfg(miri)]
pub(super) fn callbacks(sink: &Sink) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(variadic_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: sink as *const Sink as *mut c_void,
    }
}

#[cfg(not(miri))]
pub(super) fn callbacks(sink: &Sink) -> fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
    );
    let f: Fixed = raw_logger;
    fmi2CallbackFunctions {
        logger: Some(unsafe { std::mem::transmute::<Fixed, fmi2CallbackLoggerFn>(f) }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: sink as *const Sink as *mut c_void,
    }
}

struct Host {
    // Host::drop frees the instance before its fields (the sink) are dropped.
    sink: SinkPtr,
    c: fmi2Component,
}

impl Host {
    fn new(guid: &str) -> Self {
        let sink = SinkPtr::new();
        let cb = callbacks(&sink);
        let name = CString::new("test").unwrap();
        let g = CString::new(guid).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                g.as_ptr(),
                c"file:///nonexistent".as_ptr(),
                &cb,
                fmi2False,
                fmi2False,
            )
        };
        Self { sink, c }
    }
    fn seal() -> Self {
        Self::new(sd::GUID)
    }
    fn messages(&self) -> Vec<(fmi2Status, Option<String>, String)> {
        std::mem::take(&mut *self.sink.lock().unwrap())
    }
    fn last_message(&self) -> String {
        self.messages()
            .last()
            .map(|m| m.2.clone())
            .unwrap_or_default()
    }
    fn init(&self) {
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(self.c), fmi2OK);
        }
    }
    fn set_real(&self, vr: u32, v: f64) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, &vr, 1, &v) }
    }
    fn set_integer(&self, vr: u32, v: i32) -> fmi2Status {
        unsafe { fmi2SetInteger(self.c, &vr, 1, &v) }
    }
    fn get_real(&self, vr: u32) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        let s = unsafe { fmi2GetReal(self.c, &vr, 1, &mut v) };
        (s, v)
    }
    fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }
    fn outputs(&self) -> Vec<u64> {
        sd::VARIABLES
            .iter()
            .filter(|v| v.ty == VarType::Real)
            .map(|v| self.get_real(v.vr).1.to_bits())
            .collect()
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

#[test]
fn platform_and_version_strings() {
    let p = unsafe { CStr::from_ptr(fmi2GetTypesPlatform()) };
    let v = unsafe { CStr::from_ptr(fmi2GetVersion()) };
    assert_eq!(p.to_str().unwrap(), "default");
    assert_eq!(v.to_str().unwrap(), "2.0");
}

#[test]
fn wrong_guid_or_fmu_type_returns_null_and_logs() {
    let h = Host::new("{00000000-0000-0000-0000-000000000000}");
    assert!(h.c.is_null());
    let m = h.messages();
    assert_eq!(m.len(), 1);
    assert_eq!(m[0].0, fmi2Error);
    assert!(m[0].2.contains("GUID"), "{m:?}");

    let sink = SinkPtr::new();
    let cb = callbacks(&sink);
    let g = CString::new(sd::GUID).unwrap();
    let c = unsafe {
        fmi2Instantiate(
            c"me".as_ptr(),
            fmi2ModelExchange,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
    assert!(sink.lock().unwrap()[0].2.contains("fmuType"));
    // NULL GUID and NULL name: NULL, no crash.
    let c = unsafe {
        fmi2Instantiate(
            c"x".as_ptr(),
            fmi2CoSimulation,
            std::ptr::null(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
    let c = unsafe {
        fmi2Instantiate(
            std::ptr::null(),
            fmi2CoSimulation,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
}

#[test]
fn null_logger_and_null_callbacks_work_and_free_null_is_noop() {
    unsafe { fmi2FreeInstance(std::ptr::null_mut()) };
    let g = CString::new(sd::GUID).unwrap();
    let cb = fmi2CallbackFunctions::default();
    for functions in [&cb as *const _, std::ptr::null()] {
        let c = unsafe {
            fmi2Instantiate(
                c"n".as_ptr(),
                fmi2CoSimulation,
                g.as_ptr(),
                std::ptr::null(),
                functions,
                0,
                1,
            )
        };
        assert!(!c.is_null());
        unsafe {
            // An error with nowhere to log must still just return fmi2Error.
            assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), fmi2Error);
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            fmi2FreeInstance(c);
        }
    }
}

#[test]
fn calls_out_of_sequence_are_illegal() {
    let h = Host::seal();
    assert_eq!(h.do_step(0.0, 1e-3), fmi2Error);
    assert!(h.last_message().contains("illegal call sequence"));
    // Getters are not allowed before initialisation mode (spec §4.2.4).
    assert_eq!(h.get_real(sd::VR_FRICTION_FORCE).0, fmi2Error);
    assert_eq!(unsafe { fmi2ExitInitializationMode(h.c) }, fmi2Error);
    assert_eq!(unsafe { fmi2Terminate(h.c) }, fmi2Error);
    assert_eq!(unsafe { fmi2CancelStep(h.c) }, fmi2Error);
    h.init();
    assert_eq!(
        unsafe { fmi2SetupExperiment(h.c, 0, 0.0, 0.0, 0, 0.0) },
        fmi2Error
    );
    assert_eq!(unsafe { fmi2EnterInitializationMode(h.c) }, fmi2Error);
    assert_eq!(h.do_step(0.0, 1e-3), fmi2OK);
    assert_eq!(unsafe { fmi2Terminate(h.c) }, fmi2OK);
    assert_eq!(h.do_step(1e-3, 1e-3), fmi2Error);
    assert!(h.last_message().contains("illegal call sequence"));
    // Values stay readable after termination; reset returns to Instantiated.
    assert_eq!(h.get_real(sd::VR_FRICTION_FORCE).0, fmi2OK);
    assert_eq!(unsafe { fmi2Reset(h.c) }, fmi2OK);
    h.init();
    assert_eq!(h.do_step(0.0, 1e-3), fmi2OK);
}

/// Issue 14: counts are Integer, choices Enumerations (set through fmi2SetInteger, FMI 2.0
/// §2.2.7) and switches Boolean; a value outside the range or not an item is refused naming
/// the variable and what is allowed, and nothing changes.
#[test]
fn typed_parameters_go_through_their_own_functions() {
    use crate::models::brake_hydraulics::vars as bh;
    // Gets are allowed from InitializationMode on (FMI 2.0 §4.2.4), sets of fixed parameters
    // up to it.
    let enter = |c: fmi2Component| unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
    };
    let get_int = |c: fmi2Component, vr: u32| {
        let mut i = -7;
        let s = unsafe { fmi2GetInteger(c, &vr, 1, &mut i) };
        (s, i)
    };
    let h = Host::seal();
    enter(h.c);
    assert_eq!(get_int(h.c, sd::VR_GRID_NX), (fmi2OK, 40));
    assert_eq!(h.set_integer(sd::VR_GRID_NX, 8), fmi2OK);
    assert_eq!(get_int(h.c, sd::VR_GRID_NX), (fmi2OK, 8));
    assert_eq!(h.set_integer(sd::VR_GRID_NX, 0), fmi2Error);
    let m = h.last_message();
    assert!(
        m.contains("grid_nx = 0 rejected: allowed range [1, 2048]"),
        "{m}"
    );
    assert_eq!(get_int(h.c, sd::VR_GRID_NX), (fmi2OK, 8));
    // Not a Real any more: fmi2SetReal names its type.
    assert_eq!(h.set_real(sd::VR_GRID_NX, 8.0), fmi2Error);
    assert!(h.last_message().contains("Integer variable 'grid_nx'"));
    assert_eq!(get_int(h.c, sd::VR_SOLVER), (fmi2OK, 0));
    assert_eq!(h.set_integer(sd::VR_SOLVER, 2), fmi2Error);
    let m = h.last_message();
    let items = "solver = 2 rejected: allowed range one of 0 (fast), 1 (reference_sor)";
    assert!(m.contains(items), "{m}");
    assert_eq!(h.set_integer(sd::VR_SOLVER, 1), fmi2OK);
    assert_eq!(get_int(h.c, sd::VR_SOLVER), (fmi2OK, 1));

    let b = Host::new(bh::GUID);
    enter(b.c);
    let get_bool = |vr: u32| {
        let mut v = 7;
        let s = unsafe { fmi2GetBoolean(b.c, &vr, 1, &mut v) };
        (s, v)
    };
    let port = bh::VR_COMPENSATING_PORT_CLOSED;
    assert_eq!(get_bool(port), (fmi2OK, fmi2False));
    assert_eq!(unsafe { fmi2SetBoolean(b.c, &port, 1, &fmi2True) }, fmi2OK);
    assert_eq!(get_bool(port), (fmi2OK, fmi2True));
    assert_eq!(
        unsafe { fmi2SetInteger(b.c, &bh::VR_CALIPER_LAYOUT, 1, &1) },
        fmi2OK
    );
    assert_eq!(get_int(b.c, bh::VR_CALIPER_LAYOUT), (fmi2OK, 1));
    assert_eq!(
        unsafe { fmi2SetInteger(b.c, &bh::VR_FRICTION_FACES, 1, &3) },
        fmi2Error
    );
    assert_eq!(get_int(b.c, bh::VR_FRICTION_FACES), (fmi2OK, 2));
    unsafe { assert_eq!(fmi2ExitInitializationMode(b.c), fmi2OK) };
}

#[test]
fn unknown_value_references_and_wrong_types_are_errors() {
    let h = Host::seal();
    h.init();
    assert_eq!(h.get_real(9999).0, fmi2Error);
    assert!(h.last_message().contains("unknown value reference 9999"));
    assert_eq!(h.set_real(9999, 1.0), fmi2Error);
    // `stuck` is Boolean: asking for it as Real names it.
    assert_eq!(h.get_real(sd::VR_STUCK).0, fmi2Error);
    assert!(h.last_message().contains("'stuck'"));
    let mut i = 0;
    assert_eq!(
        unsafe { fmi2GetInteger(h.c, &sd::VR_SOLVER_ITERATIONS, 1, &mut i) },
        fmi2OK
    );
    let mut b = 7;
    assert_eq!(
        unsafe { fmi2GetBoolean(h.c, &sd::VR_STUCK, 1, &mut b) },
        fmi2OK
    );
    assert!(b == fmi2True || b == fmi2False);
    let mut s: fmi2String = std::ptr::null();
    assert_eq!(unsafe { fmi2GetString(h.c, &0, 1, &mut s) }, fmi2Error);
    assert_eq!(
        unsafe { fmi2GetString(h.c, std::ptr::null(), 0, std::ptr::null_mut()) },
        fmi2OK
    );
    // NULL arrays with n > 0.
    assert_eq!(
        unsafe { fmi2GetReal(h.c, std::ptr::null(), 1, std::ptr::null_mut()) },
        fmi2Error
    );
    assert_eq!(
        unsafe { fmi2SetReal(h.c, &sd::VR_SEAL_PRESSURE, 1, std::ptr::null()) },
        fmi2Error
    );
    // Outputs cannot be set.
    assert_eq!(h.set_real(sd::VR_FRICTION_FORCE, 1.0), fmi2Error);
    assert!(h.last_message().contains("friction_force"));
}

#[test]
fn invalid_values_are_rejected_and_previous_value_kept() {
    let h = Host::seal();
    h.init();
    assert_eq!(h.set_real(sd::VR_SEAL_PRESSURE, 2e5), fmi2OK);
    for bad in [f64::NAN, f64::INFINITY, 1e9, -1e9] {
        assert_eq!(h.set_real(sd::VR_SEAL_PRESSURE, bad), fmi2Error);
        let m = h.last_message();
        assert!(
            m.contains("seal_pressure") && m.contains("[-101325, 30000000] Pa"),
            "{m}"
        );
        assert!(m.contains("previous value 200000 kept"), "{m}");
        assert_eq!(h.get_real(sd::VR_SEAL_PRESSURE), (fmi2OK, 2e5));
    }
    // A multi-value call with one bad value changes nothing.
    let vrs = [sd::VR_PISTON_VELOCITY, sd::VR_SEAL_PRESSURE];
    let vals = [0.002, f64::NAN];
    assert_eq!(
        unsafe { fmi2SetReal(h.c, vrs.as_ptr(), 2, vals.as_ptr()) },
        fmi2Error
    );
    assert_eq!(h.get_real(sd::VR_PISTON_VELOCITY), (fmi2OK, 0.0));
    // The instance is still usable.
    assert_eq!(h.do_step(0.0, 1e-3), fmi2OK);
}

#[test]
fn step_size_and_communication_point_are_checked() {
    let h = Host::seal();
    h.init();
    for bad_h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert_eq!(h.do_step(0.0, bad_h), fmi2Error);
        assert!(h.last_message().contains("communicationStepSize"));
    }
    assert_eq!(h.do_step(0.5, 1e-3), fmi2Error);
    assert!(h.last_message().contains("expected 0"));
    let mut t = 0.0;
    for k in 0..10 {
        // A master computing t as k*h (not a running sum) is within the rounding allowance.
        let tk = if k % 2 == 0 { t } else { k as f64 * 1e-3 };
        assert_eq!(h.do_step(tk, 1e-3), fmi2OK, "step {k}");
        t += 1e-3;
    }
    let mut last = 0.0;
    assert_eq!(
        unsafe { fmi2GetRealStatus(h.c, fmi2LastSuccessfulTime, &mut last) },
        fmi2OK
    );
    assert!((last - 0.01).abs() < 1e-12);
}

#[test]
fn stop_time_is_enforced() {
    let h = Host::seal();
    unsafe {
        assert_eq!(fmi2SetupExperiment(h.c, 0, 0.0, 0.0, 1, 2e-3), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(h.c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(h.c), fmi2OK);
    }
    assert_eq!(h.do_step(0.0, 1e-3), fmi2OK);
    assert_eq!(h.do_step(1e-3, 1e-3), fmi2OK);
    assert_eq!(h.do_step(2e-3, 1e-3), fmi2Error);
    assert!(h.last_message().contains("stopTime"));
}

#[test]
fn fixed_parameters_only_before_initialisation_inputs_always() {
    let vr = sd::VARIABLES
        .iter()
        .find(|v| v.causality == Causality::Parameter && v.ty == VarType::Real)
        .unwrap();
    let Some(Start::Real(start)) = vr.start else {
        panic!()
    };
    let other = vr.min.unwrap_or(start) + 0.5 * (vr.max.unwrap_or(start) - vr.min.unwrap_or(start));
    let h = Host::seal();
    assert_eq!(h.set_real(vr.vr, other), fmi2OK, "{}", h.last_message());
    unsafe {
        assert_eq!(fmi2SetupExperiment(h.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(h.c), fmi2OK);
    }
    assert_eq!(h.set_real(vr.vr, start), fmi2OK);
    assert_eq!(unsafe { fmi2ExitInitializationMode(h.c) }, fmi2OK);
    assert_eq!(h.set_real(vr.vr, other), fmi2Error);
    let m = h.last_message();
    assert!(m.contains(vr.name) && m.contains("Fixed"), "{m}");
    assert_eq!(h.get_real(vr.vr), (fmi2OK, start));
    assert_eq!(h.set_real(sd::VR_PISTON_VELOCITY, -0.003), fmi2OK);
}

#[test]
fn temperature_outside_validity_warns() {
    let h = Host::seal();
    h.init();
    assert_eq!(
        h.set_real(sd::VR_SEAL_TEMPERATURE, KELVIN_OFFSET + 150.0),
        fmi2Warning
    );
    let m = h.messages();
    let w = m.iter().find(|x| x.0 == fmi2Warning).expect("a warning");
    assert_eq!(w.1.as_deref(), Some("logStatusWarning"));
    assert!(
        w.2.contains("seal_temperature") && w.2.contains("23-135 degC"),
        "{w:?}"
    );
    assert_eq!(h.get_real(sd::VR_SEAL_TEMPERATURE).1, KELVIN_OFFSET + 150.0);
    // Re-sending the same value does not warn again; an in-range value is OK.
    assert_eq!(
        h.set_real(sd::VR_SEAL_TEMPERATURE, KELVIN_OFFSET + 150.0),
        fmi2OK
    );
    assert_eq!(
        h.set_real(sd::VR_SEAL_TEMPERATURE, KELVIN_OFFSET + 80.0),
        fmi2OK
    );
    // Outside the declared min/max (233.15-473.15 K) it is an error, not a warning.
    assert_eq!(h.set_real(sd::VR_SEAL_TEMPERATURE, 10.0), fmi2Error);
}

/// Status and every Real output after each of `steps`: what a replay must reproduce.
type Trace = Vec<(fmi2Status, Vec<u64>)>;

#[test]
fn fmu_state_round_trip_restores_outputs_bitwise() {
    let h = Host::seal();
    // Coarse grid: the point is the state, not the resolution.
    for (name, v) in [("grid_nx", 8), ("grid_ny", 4)] {
        let vr = sd::VARIABLES.iter().find(|x| x.name == name).unwrap().vr;
        assert_eq!(h.set_integer(vr, v), fmi2OK);
    }
    h.init();
    let drive = |k: usize| -> (fmi2Status, Vec<u64>) {
        let t = k as f64 * 1e-4;
        h.set_real(sd::VR_PISTON_VELOCITY, 2e-3 * (120.0 * t).sin());
        h.set_real(sd::VR_SEAL_PRESSURE, 1e5 * (1.0 - (400.0 * t).cos()));
        (h.do_step(t, 1e-4), h.outputs())
    };
    let first20: Trace = (0..20).map(drive).collect();
    assert!(first20.iter().all(|s| s.0 == fmi2OK), "{first20:?}");
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(h.c, &mut st) }, fmi2OK);
    assert!(!st.is_null());
    let at_save = h.outputs();
    let first: Trace = (20..40).map(drive).collect();
    assert_ne!(
        first.last().unwrap().1,
        at_save,
        "the state must have moved on"
    );
    assert_eq!(unsafe { fmi2SetFMUstate(h.c, st) }, fmi2OK);
    assert_eq!(h.outputs(), at_save);
    let replay: Trace = (20..40).map(drive).collect();
    assert_eq!(replay, first);

    // Serialize / deserialize, then restore from the copy.
    let mut size = 0usize;
    assert_eq!(
        unsafe { fmi2SerializedFMUstateSize(h.c, st, &mut size) },
        fmi2OK
    );
    let mut buf = vec![0 as fmi2Byte; size];
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(h.c, st, buf.as_mut_ptr(), size) },
        fmi2OK
    );
    let mut st2: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(h.c, buf.as_ptr(), size, &mut st2) },
        fmi2OK
    );
    assert_eq!(unsafe { fmi2SetFMUstate(h.c, st2) }, fmi2OK);
    assert_eq!(h.outputs(), at_save);
    let replay2: Trace = (20..40).map(drive).collect();
    assert_eq!(replay2, first);

    // Bad buffers: wrong size, truncated, corrupted, foreign pointer.
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(h.c, st, buf.as_mut_ptr(), size - 1) },
        fmi2Error
    );
    let mut st3: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(h.c, buf.as_ptr(), size - 1, &mut st3) },
        fmi2Error
    );
    let mut bad = buf.clone();
    bad[30] ^= 0x55;
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(h.c, bad.as_ptr(), size, &mut st3) },
        fmi2Error
    );
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(h.c, buf.as_ptr(), 5, &mut st3) },
        fmi2Error
    );
    assert!(st3.is_null());
    let mut x = 0u64;
    let foreign = &mut x as *mut u64 as fmi2FMUstate;
    assert_eq!(unsafe { fmi2SetFMUstate(h.c, foreign) }, fmi2Error);
    assert!(h.last_message().contains("not an FMU state"));

    // Free: pointer cleared, double free is an error, NULL is fine.
    assert_eq!(unsafe { fmi2FreeFMUstate(h.c, &mut st) }, fmi2OK);
    assert!(st.is_null());
    assert_eq!(unsafe { fmi2FreeFMUstate(h.c, &mut st) }, fmi2OK);
    let mut stale = st2;
    assert_eq!(unsafe { fmi2FreeFMUstate(h.c, &mut st2) }, fmi2OK);
    assert_eq!(unsafe { fmi2FreeFMUstate(h.c, &mut stale) }, fmi2Error);
}

#[test]
fn state_of_one_model_is_refused_by_the_other() {
    let a = Host::seal();
    let b = Host::new(crate::models::brake_hydraulics::vars::GUID);
    a.init();
    b.init();
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(a.c, &mut st) }, fmi2OK);
    let mut size = 0;
    assert_eq!(
        unsafe { fmi2SerializedFMUstateSize(a.c, st, &mut size) },
        fmi2OK
    );
    let mut buf = vec![0 as fmi2Byte; size];
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(a.c, st, buf.as_mut_ptr(), size) },
        fmi2OK
    );
    let mut st_b: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(b.c, buf.as_ptr(), size, &mut st_b) },
        fmi2Error
    );
    assert!(b.last_message().contains("GUID"));
    // A state pointer of instance a means nothing to b.
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, st) }, fmi2Error);
}

#[test]
fn instances_are_independent() {
    let a = Host::seal();
    let b = Host::seal();
    a.init();
    b.init();
    assert_eq!(a.set_real(sd::VR_SEAL_PRESSURE, 1e5), fmi2OK);
    assert_eq!(b.set_real(sd::VR_SEAL_PRESSURE, 2e5), fmi2OK);
    assert_eq!(a.get_real(sd::VR_SEAL_PRESSURE).1, 1e5);
    assert_eq!(b.get_real(sd::VR_SEAL_PRESSURE).1, 2e5);
    assert_eq!(a.do_step(0.0, 1e-3), fmi2OK);
    // b has not stepped: its first step still starts at 0.
    assert_eq!(b.do_step(0.0, 1e-3), fmi2OK);
}

#[test]
fn status_queries_follow_the_spec() {
    let h = Host::seal();
    let mut b = 5;
    // Not allowed before the first step state.
    assert_eq!(
        unsafe { fmi2GetBooleanStatus(h.c, fmi2Terminated, &mut b) },
        fmi2Error
    );
    h.init();
    assert_eq!(
        unsafe { fmi2GetBooleanStatus(h.c, fmi2Terminated, &mut b) },
        fmi2OK
    );
    assert_eq!(b, fmi2False);
    let mut s = 0;
    assert_eq!(
        unsafe { fmi2GetStatus(h.c, fmi2DoStepStatus, &mut s) },
        fmi2Discard
    );
    let mut i = 0;
    assert_eq!(
        unsafe { fmi2GetIntegerStatus(h.c, fmi2DoStepStatus, &mut i) },
        fmi2Error
    );
    let mut r = 0.0;
    assert_eq!(
        unsafe { fmi2GetRealStatus(h.c, fmi2Terminated, &mut r) },
        fmi2Error
    );
    assert_eq!(
        unsafe { fmi2GetRealStatus(h.c, fmi2LastSuccessfulTime, std::ptr::null_mut()) },
        fmi2Error
    );
    let mut st: fmi2String = std::ptr::null();
    assert_eq!(
        unsafe { fmi2GetStringStatus(h.c, fmi2PendingStatus, &mut st) },
        fmi2Discard
    );
}

#[test]
fn unsupported_functions_log_and_return_error() {
    let h = Host::seal();
    h.init();
    let vr = sd::VR_PISTON_VELOCITY;
    let order = 1;
    let v = 1.0;
    let mut out = 0.0;
    unsafe {
        assert_eq!(
            fmi2SetRealInputDerivatives(h.c, &vr, 1, &order, &v),
            fmi2Error
        );
        assert_eq!(
            fmi2GetRealOutputDerivatives(h.c, &vr, 1, &order, &mut out),
            fmi2Error
        );
        assert_eq!(
            fmi2GetDirectionalDerivative(h.c, &vr, 1, &vr, 1, &v, &mut out),
            fmi2Error
        );
    }
    let m = h.messages();
    assert_eq!(m.len(), 3);
    assert!(
        m.iter()
            .all(|x| x.0 == fmi2Error && x.2.contains("not supported"))
    );
}

#[test]
fn logging_escapes_and_honours_categories() {
    let h = Host::seal();
    h.init();
    // '%' and '#' in a message reach the host escaped; the category is declared.
    let inst = unsafe { &*(h.c as *const Instance) };
    inst.log(fmi2Warning, "logStatusWarning", "100% at #3");
    let m = h.messages();
    assert_eq!(m[0].2, "100%% at ##3");
    assert_eq!(m[0].1.as_deref(), Some("logStatusWarning"));

    let cats = [c"logNoSuch".as_ptr()];
    assert_eq!(
        unsafe { fmi2SetDebugLogging(h.c, 1, 1, cats.as_ptr()) },
        fmi2Error
    );
    assert_eq!(
        unsafe { fmi2SetDebugLogging(h.c, 1, 1, std::ptr::null()) },
        fmi2Error
    );
    // Debug logging of the solver only: a step logs a logSolver message and nothing else.
    let cats = [c"logSolver".as_ptr()];
    h.messages();
    assert_eq!(
        unsafe { fmi2SetDebugLogging(h.c, 1, 1, cats.as_ptr()) },
        fmi2OK
    );
    assert_eq!(h.do_step(0.0, 1e-3), fmi2OK);
    let m = h.messages();
    assert_eq!(m.len(), 1, "{m:?}");
    assert_eq!(m[0].1.as_deref(), Some("logSolver"));
    // Logging off: a debug message is not sent, an error still is.
    assert_eq!(
        unsafe { fmi2SetDebugLogging(h.c, 0, 0, std::ptr::null()) },
        fmi2OK
    );
    assert_eq!(h.do_step(1e-3, 1e-3), fmi2OK);
    assert!(h.messages().is_empty());
    assert_eq!(h.do_step(1.0, 1e-3), fmi2Error);
    assert_eq!(h.messages().len(), 1);
}

// ---- the generic layer with a test model: Discard and panics ------------------------------

#[derive(Clone)]
struct Flaky {
    x: f64,
    fail_at_or_above: f64,
    panic: bool,
}

// By hand, not through FmuModel: its reset keeps the failure it was built with.
impl Model for Flaky {
    fn get_real(&self, _vr: u32) -> Result<f64, String> {
        Ok(self.x)
    }
    fn get_integer(&self, vr: u32) -> Result<i32, String> {
        Err(format!("no Integer {vr}"))
    }
    fn get_boolean(&self, vr: u32) -> Result<bool, String> {
        Err(format!("no Boolean {vr}"))
    }
    fn set_integer(&mut self, vr: u32, _v: i32, _d: &mut Diagnostics) -> Result<(), String> {
        Err(format!("no Integer {vr}"))
    }
    fn set_boolean(&mut self, vr: u32, _v: bool, _d: &mut Diagnostics) -> Result<(), String> {
        Err(format!("no Boolean {vr}"))
    }
    fn set_real(&mut self, _vr: u32, v: f64, _d: &mut Diagnostics) -> Result<(), String> {
        self.fail_at_or_above = v;
        Ok(())
    }
    fn exit_initialization(&mut self, _d: &mut Diagnostics) -> Result<(), ModelError> {
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64, _d: &mut Diagnostics) -> Result<(), ModelError> {
        if self.panic {
            panic!("model bug");
        }
        if t + h >= self.fail_at_or_above {
            return Err(ModelError::Discard("did not converge".into()));
        }
        self.x += h;
        Ok(())
    }
    fn reset(&mut self) {}
    fn clone_box(&self) -> Box<dyn Model> {
        Box::new(self.clone())
    }
    fn save_state(&self) -> Result<serde_json::Value, String> {
        Ok(serde_json::json!(self.x))
    }
    fn load_state(&mut self, s: serde_json::Value) -> Result<(), String> {
        self.x = s.as_f64().ok_or("bad")?;
        Ok(())
    }
    fn validate_state(&self, _initialized: Option<bool>) -> Result<(), String> {
        Ok(())
    }
}

static FLAKY_VARS: &[VarInfo] = &[
    VarInfo {
        name: "x",
        vr: 0,
        ty: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        initial: None,
        start: None,
        min: None,
        max: None,
        unit: None,
        display_unit: None,
        description: "",
        declared_type: None,
        items: &[],
    },
    VarInfo {
        name: "limit",
        vr: 1,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
        start: Some(Start::Real(0.0)),
        min: None,
        max: None,
        unit: None,
        display_unit: None,
        description: "",
        declared_type: None,
        items: &[],
    },
];

/// The flaky model's descriptors: statics, not leaked boxes (Miri's leak check).
static FLAKY_DISCARD: ModelDescriptor = flaky_descriptor(|| {
    Box::new(Flaky {
        x: 0.0,
        fail_at_or_above: 1.0,
        panic: false,
    })
});
static FLAKY_PANIC: ModelDescriptor = flaky_descriptor(|| {
    Box::new(Flaky {
        x: 0.0,
        fail_at_or_above: 1.0,
        panic: true,
    })
});

const fn flaky_descriptor(create: fn() -> Box<dyn Model>) -> ModelDescriptor {
    ModelDescriptor {
        guid: "flaky",
        model_identifier: "Flaky",
        description: "",
        model_description_xml: "",
        variables: FLAKY_VARS,
        log_categories: &[],
        documentation_html: "",
        create,
    }
}

fn flaky_desc(panic: bool) -> &'static ModelDescriptor {
    if panic { &FLAKY_PANIC } else { &FLAKY_DISCARD }
}

fn flaky_host(panic: bool) -> Host {
    let sink = SinkPtr::new();
    let inst = Instance::new(
        CString::new("f").unwrap(),
        callbacks(&sink),
        false,
        flaky_desc(panic),
    );
    let c = super::exports::register(Box::into_raw(Box::new(inst)) as fmi2Component);
    Host { sink, c }
}

#[test]
fn model_failure_is_discard_with_last_successful_time() {
    let h = flaky_host(false);
    h.init();
    assert_eq!(h.set_real(1, 0.35), fmi2OK);
    let mut t = 0.0;
    while h.do_step(t, 0.1) == fmi2OK {
        t += 0.1;
    }
    let m = h.messages();
    let last = m.last().unwrap();
    assert_eq!(last.0, fmi2Discard);
    // No log categories declared: category must be NULL.
    assert_eq!(last.1, None);
    assert!(last.2.contains("did not converge"));
    let mut lst = f64::NAN;
    assert_eq!(
        unsafe { fmi2GetRealStatus(h.c, fmi2LastSuccessfulTime, &mut lst) },
        fmi2OK
    );
    assert!((lst - 0.3).abs() < 1e-12, "{lst}");
    // A solver failure a smaller step may cure: the slave does not ask to terminate.
    let mut term = fmi2True;
    assert_eq!(
        unsafe { fmi2GetBooleanStatus(h.c, fmi2Terminated, &mut term) },
        fmi2OK
    );
    assert_eq!(term, fmi2False);
    // The output is that of the last successful step; further steps are illegal.
    assert!((h.get_real(0).1 - 0.3).abs() < 1e-12);
    assert_eq!(h.do_step(0.3, 0.1), fmi2Error);
    // From StepFailed: terminate is allowed.
    assert_eq!(unsafe { fmi2Terminate(h.c) }, fmi2OK);
}

#[test]
fn a_panicking_model_returns_error_not_abort() {
    let h = flaky_host(true);
    h.init();
    assert_eq!(h.do_step(0.0, 0.1), fmi2Error);
    assert!(h.last_message().contains("internal error: model bug"));
    let inst = unsafe { &*(h.c as *const Instance) };
    assert_eq!(inst_state(inst), instance::ERROR);
    assert_eq!(h.do_step(0.0, 0.1), fmi2Error);
    assert_eq!(unsafe { fmi2Reset(h.c) }, fmi2OK);
}

fn inst_state(inst: &Instance) -> u32 {
    inst.state_for_tests()
}

#[test]
fn freed_stale_and_foreign_component_pointers_are_refused_without_being_read() {
    let g = CString::new(sd::GUID).unwrap();
    let c = unsafe {
        fmi2Instantiate(
            c"stale".as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(!c.is_null());
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        fmi2FreeInstance(c);
        // The registry no longer holds `c`: every call refuses it (under valgrind or Miri a
        // read of the freed box would be reported), and a second free is a no-op.
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Error);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), fmi2Error);
        fmi2FreeInstance(c);
    }
    // A pointer to something that is not an instance at all (aligned, non-NULL).
    let mut foreign = [0u64; 64];
    let f = foreign.as_mut_ptr() as fmi2Component;
    assert_eq!(
        unsafe { fmi2SetupExperiment(f, 0, 0.0, 0.0, 0, 0.0) },
        fmi2Error
    );
    unsafe { fmi2FreeInstance(f) };
    assert!(
        foreign.iter().all(|&w| w == 0),
        "a foreign pointer was written to"
    );
}
