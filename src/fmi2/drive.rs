//! A safe in-process host for the exported fmi2 functions, and the three coverage-guided fuzz
//! drivers built on it (`fuzz/fuzz_targets/*.rs` call [`fmi_sequence`], [`state_blob`] and
//! [`set_inputs`]; the committed corpus in `fuzz/seeds/` is replayed by a unit test here, so
//! every `cargo test` re-checks it without nightly).
//!
//! Every driver panics (a fuzzer finding) when the FMU breaks a host-facing promise:
//! a status outside OK/Warning/Discard/Error, a non-finite Real read back in a state where
//! reading is allowed, a rejected call that changed a value, a discarded step that changed
//! the state, an accepted input or restored state outside its declared range.
//!
//! The one thing the drivers bound is the work per input: SealDrag runs on a 4 x 2 grid with
//! at most 60 coupled and 5000 linear iterations (a 2048 x 2048 grid is a legal parameter
//! value but takes minutes per step, which a fuzzer would report as a hang, not a bug), and at
//! most 12 successful steps are taken per input.
#![allow(non_upper_case_globals)]

use std::ffi::{CStr, CString, c_void};
use std::sync::Mutex;

use super::exports::*;
use super::model::{Causality, ModelDescriptor, VarInfo, VarType};
use super::types::*;
use crate::fmi2Instantiate;
use crate::models::{brake_hydraulics, seal_drag};

/// Messages the FMU logged: (status, text).
type Sink = Mutex<Vec<(fmi2Status, String)>>;

// A non-variadic definition of the variadic logger type: sound on linux x86_64/aarch64 when no
// variadic arguments are passed (ours never are; see import.rs `collect_log`).
unsafe extern "C" fn sink_logger(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    message: fmi2String,
) {
    if env.is_null() || message.is_null() {
        return;
    }
    // SAFETY: env is the Sink of the Host that instantiated this component (alive until the
    // instance is freed in Host::drop); message is a NUL-terminated string from the FMU.
    let sink = unsafe { &*(env as *const Sink) };
    let msg = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    if let Ok(mut s) = sink.lock() {
        s.push((status, msg));
    }
}

fn logger() -> fmi2CallbackLogger {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
    );
    let f: Fixed = sink_logger;
    // SAFETY: see sink_logger: called without variadic arguments.
    Some(unsafe { std::mem::transmute::<Fixed, fmi2CallbackLoggerFn>(f) })
}

/// One instance of one of our models, driven through the exported C functions.
pub struct Host {
    pub desc: &'static ModelDescriptor,
    c: fmi2Component,
    /// Boxed so its address (the componentEnvironment) stays put; dropped after the instance.
    sink: Box<Sink>,
    /// FMU states handed out and not freed.
    states: Vec<fmi2FMUstate>,
}

// The component is used only through &mut self; instances share nothing mutable.
unsafe impl Send for Host {}

impl Host {
    /// fmi2Instantiate (co-simulation, logging off). Panics if it returns NULL.
    pub fn new(desc: &'static ModelDescriptor) -> Self {
        let sink: Box<Sink> = Box::new(Mutex::new(Vec::new()));
        let cb = fmi2CallbackFunctions {
            logger: logger(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*sink as *const Sink as *mut c_void,
        };
        let name = c"drive";
        let guid = CString::new(desc.guid).unwrap_or_default();
        // SAFETY: valid strings for the call; the callbacks are copied by the FMU.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                c"file:///nonexistent".as_ptr(),
                &cb,
                fmi2False,
                fmi2False,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate returned NULL");
        Self {
            desc,
            c,
            sink,
            states: Vec::new(),
        }
    }

    pub fn seal() -> Self {
        Self::new(&seal_drag::DESCRIPTOR)
    }

    pub fn hydraulics() -> Self {
        Self::new(&brake_hydraulics::DESCRIPTOR)
    }

    /// Messages logged since the last call.
    pub fn take_messages(&self) -> Vec<(fmi2Status, String)> {
        self.sink
            .lock()
            .map(|mut s| std::mem::take(&mut *s))
            .unwrap_or_default()
    }

    /// The text of the last message logged (cleared).
    pub fn last_message(&self) -> String {
        self.take_messages().pop().map(|m| m.1).unwrap_or_default()
    }

    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        let (def, s) = match stop {
            Some(s) => (fmi2True, s),
            None => (fmi2False, 0.0),
        };
        // SAFETY: our component, plain values.
        unsafe { fmi2SetupExperiment(self.c, fmi2False, 0.0, start, def, s) }
    }

    pub fn enter_init(&mut self) -> fmi2Status {
        // SAFETY: our component.
        unsafe { fmi2EnterInitializationMode(self.c) }
    }

    pub fn exit_init(&mut self) -> fmi2Status {
        // SAFETY: our component.
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    /// setup(start) + enter + exit initialisation; the worst status.
    pub fn init(&mut self, start: f64) -> fmi2Status {
        let a = self.setup(start, None);
        let b = self.enter_init();
        let c = self.exit_init();
        a.max(b).max(c)
    }

    pub fn terminate(&mut self) -> fmi2Status {
        // SAFETY: our component.
        unsafe { fmi2Terminate(self.c) }
    }

    pub fn reset(&mut self) -> fmi2Status {
        // SAFETY: our component.
        unsafe { fmi2Reset(self.c) }
    }

    pub fn set_reals(&mut self, vrs: &[u32], vals: &[f64]) -> fmi2Status {
        let n = vrs.len().min(vals.len());
        // SAFETY: n readable elements in both arrays.
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), n, vals.as_ptr()) }
    }

    pub fn set_real(&mut self, vr: u32, v: f64) -> fmi2Status {
        self.set_reals(&[vr], &[v])
    }

    pub fn set_integer(&mut self, vr: u32, v: i32) -> fmi2Status {
        // SAFETY: one element each.
        unsafe { fmi2SetInteger(self.c, &vr, 1, &v) }
    }

    pub fn set_boolean(&mut self, vr: u32, v: bool) -> fmi2Status {
        let b = if v { fmi2True } else { fmi2False };
        // SAFETY: one element each.
        unsafe { fmi2SetBoolean(self.c, &vr, 1, &b) }
    }

    pub fn get_real(&mut self, vr: u32) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        // SAFETY: one element each.
        let s = unsafe { fmi2GetReal(self.c, &vr, 1, &mut v) };
        (s, v)
    }

    /// Every Real variable's bits, or None if reading is not allowed (Error status).
    pub fn reals(&mut self) -> Option<Vec<u64>> {
        let vrs: Vec<u32> = self.real_vars().iter().map(|v| v.vr).collect();
        let mut out = vec![0.0f64; vrs.len()];
        // SAFETY: vrs.len() elements each.
        let s = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s <= fmi2Warning).then(|| out.iter().map(|x| x.to_bits()).collect())
    }

    pub fn real_vars(&self) -> Vec<&'static VarInfo> {
        self.desc
            .variables
            .iter()
            .filter(|v| v.ty == VarType::Real)
            .collect()
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: our component, plain values.
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    pub fn last_successful_time(&mut self) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        // SAFETY: one writable f64.
        let s = unsafe { fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut v) };
        (s, v)
    }

    pub fn terminated(&mut self) -> (fmi2Status, bool) {
        let mut b = fmi2False;
        // SAFETY: one writable fmi2Boolean.
        let s = unsafe { fmi2GetBooleanStatus(self.c, fmi2Terminated, &mut b) };
        (s, b != fmi2False)
    }

    /// fmi2GetFMUstate into a new state; its index in this host.
    pub fn get_state(&mut self) -> Option<usize> {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: a writable state pointer.
        let s = unsafe { fmi2GetFMUstate(self.c, &mut st) };
        (s == fmi2OK && !st.is_null()).then(|| {
            self.states.push(st);
            self.states.len() - 1
        })
    }

    /// fmi2GetFMUstate overwriting state `i`.
    pub fn update_state(&mut self, i: usize) -> fmi2Status {
        let Some(st) = self.states.get_mut(i) else {
            return fmi2Error;
        };
        // SAFETY: a writable state pointer holding one of our states.
        unsafe { fmi2GetFMUstate(self.c, st) }
    }

    pub fn set_state(&mut self, i: usize) -> fmi2Status {
        let Some(st) = self.states.get(i) else {
            return fmi2Error;
        };
        // SAFETY: a state of this instance.
        unsafe { fmi2SetFMUstate(self.c, *st) }
    }

    pub fn free_state(&mut self, i: usize) -> fmi2Status {
        if i >= self.states.len() {
            return fmi2Error;
        }
        let mut st = self.states.swap_remove(i);
        // SAFETY: a state of this instance, removed from the list (freed once).
        unsafe { fmi2FreeFMUstate(self.c, &mut st) }
    }

    pub fn states(&self) -> usize {
        self.states.len()
    }

    /// fmi2SerializedFMUstateSize + fmi2SerializeFMUstate of state `i`.
    pub fn serialize(&mut self, i: usize) -> Option<Vec<u8>> {
        let st = *self.states.get(i)?;
        let mut n: libc::size_t = 0;
        // SAFETY: our state, a writable size.
        if unsafe { fmi2SerializedFMUstateSize(self.c, st, &mut n) } != fmi2OK {
            return None;
        }
        let mut buf = vec![0u8; n];
        // SAFETY: n writable bytes.
        let s = unsafe { fmi2SerializeFMUstate(self.c, st, buf.as_mut_ptr() as *mut fmi2Byte, n) };
        (s == fmi2OK).then_some(buf)
    }

    /// fmi2DeSerializeFMUstate into a new state: (status, index if accepted).
    pub fn deserialize(&mut self, bytes: &[u8]) -> (fmi2Status, Option<usize>) {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: bytes.len() readable bytes, a writable state pointer.
        let s = unsafe {
            fmi2DeSerializeFMUstate(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut st,
            )
        };
        if s == fmi2OK && !st.is_null() {
            self.states.push(st);
            (s, Some(self.states.len() - 1))
        } else {
            (s, None)
        }
    }

    /// Set SealDrag's grid and iteration limits small (no-op for other models): the bounded
    /// work of the fuzz drivers (module doc).
    pub fn small_seal(&mut self) {
        if self.desc.guid != seal_drag::DESCRIPTOR.guid {
            return;
        }
        for (name, cap) in SEAL_CAPS {
            if let Some(v) = self.desc.by_name(name) {
                self.set_integer(v.vr, *cap);
            }
        }
    }
}

/// SealDrag parameters the drivers cap (name, value).
const SEAL_CAPS: &[(&str, i32)] = &[
    ("grid_nx", 4),
    ("grid_ny", 2),
    ("max_iterations", 60),
    ("linear_max_sweeps", 5000),
];

impl Drop for Host {
    fn drop(&mut self) {
        while !self.states.is_empty() {
            self.free_state(0);
        }
        // SAFETY: our component, freed once; the sink outlives the call.
        unsafe { fmi2FreeInstance(self.c) };
    }
}

/// Reads fuzz bytes as choices and numbers; past the end it yields zeros.
pub struct Bytes<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, at: 0 }
    }
    pub fn done(&self) -> bool {
        self.at >= self.data.len()
    }
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub fn f64_raw(&mut self) -> f64 {
        let mut b = [0u8; 8];
        b.iter_mut().for_each(|x| *x = self.u8());
        f64::from_le_bytes(b)
    }
    /// A value for variable `v`: mostly inside its range, sometimes its bounds, special
    /// values or raw bits.
    pub fn value_for(&mut self, v: &VarInfo) -> f64 {
        let (lo, hi) = (v.min.unwrap_or(-1e6), v.max.unwrap_or(1e6));
        match self.u8() % 8 {
            0 => self.f64_raw(),
            1 => lo,
            2 => hi,
            3 => [f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300, -1e300, 0.0]
                [self.u8() as usize % 6],
            4 => hi + (hi - lo).abs().max(1.0) * f64::from(self.u8()),
            _ => lo + (hi - lo) * f64::from(self.u8()) / 255.0,
        }
    }
    /// One of the rest bytes as a fraction in [0, 1].
    pub fn unit(&mut self) -> f64 {
        f64::from(self.u8()) / 255.0
    }
    pub fn rest(&self) -> &'a [u8] {
        self.data.get(self.at..).unwrap_or(&[])
    }
}

fn legal(s: fmi2Status, what: &str) {
    assert!(
        (fmi2OK..=fmi2Error).contains(&s),
        "{what}: status {s} (a synchronous slave returns OK, Warning, Discard or Error)"
    );
}

/// Real values read back are finite (outputs, inputs, parameters alike).
fn finite(h: &mut Host, what: &str) -> Option<Vec<u64>> {
    let r = h.reals();
    if let Some(r) = &r {
        for (bits, v) in r.iter().zip(h.real_vars()) {
            let x = f64::from_bits(*bits);
            assert!(x.is_finite(), "{what}: {} = {x}", v.name);
        }
    }
    r
}

/// Inputs and parameters read back are inside their declared range.
fn in_range(h: &mut Host, what: &str) {
    for v in h.real_vars() {
        if !matches!(v.causality, Causality::Input | Causality::Parameter) {
            continue;
        }
        let (s, x) = h.get_real(v.vr);
        if s > fmi2Warning {
            continue;
        }
        let ok = x.is_finite() && v.min.is_none_or(|m| x >= m) && v.max.is_none_or(|m| x <= m);
        assert!(ok, "{what}: {} = {x} outside {}", v.name, v.range_text());
    }
}

/// A step through the layer with the invariants of a discard: the state is unchanged.
fn step_checked(h: &mut Host, t: f64, dt: f64, what: &str) -> fmi2Status {
    let before = h.reals();
    let s = h.do_step(t, dt);
    legal(s, what);
    match s {
        fmi2OK | fmi2Warning => {
            finite(h, what);
        }
        fmi2Discard => {
            assert_eq!(
                h.reals(),
                before,
                "{what}: a discarded step changed a value"
            );
            let (qs, lst) = h.last_successful_time();
            let tol = super::instance::comm_point_tolerance(t, dt);
            assert!(
                qs == fmi2OK && (lst - t).abs() <= tol,
                "{what}: lastSuccessfulTime {lst} after a discard at {t}"
            );
        }
        _ => {}
    }
    s
}

fn pick_model(b: &mut Bytes) -> Host {
    if b.u8() % 2 == 0 {
        Host::seal()
    } else {
        Host::hydraulics()
    }
}

/// Fuzz target `fmi_sequence`: any order of calls on either model.
pub fn fmi_sequence(data: &[u8]) {
    let mut b = Bytes::new(data);
    let mut h = pick_model(&mut b);
    h.small_seal();
    let mut t = 0.0f64;
    let mut steps = 0;
    let mut calls = 0;
    while !b.done() && calls < 64 {
        calls += 1;
        let op = b.u8() % 16;
        let s = match op {
            0 => {
                let start = [0.0, 1e9, -5.0, b.f64_raw()][b.u8() as usize % 4];
                let s = h.setup(start, None);
                if s == fmi2OK {
                    t = start;
                }
                s
            }
            1 => h.enter_init(),
            2 => h.exit_init(),
            3 | 4 if steps < 12 => {
                let dt = [1e-4, 1e-3, 1e-2, 1.0, 1e300, b.f64_raw()][b.u8() as usize % 6];
                let tc = [t, t + 1e-3, b.f64_raw()][(b.u8() % 3) as usize];
                let s = step_checked(&mut h, tc, dt, "fmi_sequence step");
                if s <= fmi2Warning {
                    t = tc + dt;
                    steps += 1;
                }
                s
            }
            5 => {
                let vars = h.real_vars();
                let v = vars[b.u8() as usize % vars.len()];
                let x = b.value_for(v);
                let before = h.reals();
                let s = h.set_real(v.vr, x);
                if s == fmi2Error {
                    assert_eq!(h.reals(), before, "a rejected fmi2SetReal changed a value");
                }
                s
            }
            6 => {
                finite(&mut h, "fmi_sequence get");
                fmi2OK
            }
            7 => h.get_state().map_or(fmi2Error, |_| fmi2OK),
            8 if h.states() > 0 => {
                let i = b.u8() as usize % h.states();
                let s = h.set_state(i);
                let (qs, lst) = h.last_successful_time();
                if s == fmi2OK && qs == fmi2OK {
                    t = lst;
                }
                s
            }
            9 if h.states() > 0 => {
                let i = b.u8() as usize % h.states();
                h.free_state(i)
            }
            10 if h.states() > 0 => {
                let i = b.u8() as usize % h.states();
                let bytes = h.serialize(i).expect("a state of ours serializes");
                let (s, j) = h.deserialize(&bytes);
                assert_eq!(
                    s,
                    fmi2OK,
                    "our own serialized state is refused: {}",
                    h.last_message()
                );
                assert_eq!(h.serialize(j.unwrap_or(0)).as_deref(), Some(&bytes[..]));
                s
            }
            11 => h.terminate(),
            12 => {
                let s = h.reset();
                h.small_seal();
                t = 0.0;
                s
            }
            13 => h.terminated().0,
            14 => h.set_boolean(b.u32() % 300, b.u8() % 2 == 0),
            _ => h.last_successful_time().0,
        };
        legal(s, "fmi_sequence");
    }
}

/// Fuzz target `state_blob`: bytes given to fmi2DeSerializeFMUstate, then fmi2SetFMUstate and
/// 10 steps. Four readings of the input (first byte): raw bytes; a payload wrapped in a valid
/// header with its CRC (a hostile host can compute one: the payload validation must hold on
/// its own); a real blob of a stepped instance with bytes of the input XORed in (must be
/// refused if anything changed); and that blob's payload with numbers replaced, re-wrapped
/// with a correct CRC.
pub fn state_blob(data: &[u8]) {
    let mut b = Bytes::new(data);
    let mode = b.u8() % 4;
    let mut h = pick_model(&mut b);
    h.small_seal();
    let blob = match mode {
        0 => b.rest().to_vec(),
        1 => super::blob::encode(h.desc.guid, b.rest()),
        _ => {
            let good = stepped_blob(&mut h);
            if mode == 3 {
                edited_payload(&mut h, &good, &mut b)
            } else {
                let mut blob = good.clone();
                let n = blob.len();
                while !b.done() {
                    let at = b.u32() as usize % n;
                    blob[at] ^= b.u8();
                }
                if blob != good {
                    // Every change of the bytes is refused (CRC-32 and the header checks).
                    let (s, _) = h.deserialize(&blob);
                    assert_eq!(s, fmi2Error, "a mutated blob was accepted");
                    return;
                }
                blob
            }
        }
    };
    let (s, i) = h.deserialize(&blob);
    legal(s, "fmi2DeSerializeFMUstate");
    let Some(i) = i else {
        return;
    };
    assert_eq!(h.set_state(i), fmi2OK, "a deserialized state cannot be set");
    in_range(&mut h, "restored state");
    finite(&mut h, "restored state");
    let (_, mut t) = h.last_successful_time();
    for _ in 0..10 {
        if !t.is_finite() {
            break;
        }
        let s = step_checked(&mut h, t, 1e-4, "step after restore");
        if s > fmi2Warning {
            // Refused (e.g. a restored state that is not StepComplete) or discarded.
            break;
        }
        t += 1e-4;
    }
}

/// The serialized state of an instance after one step with a small input.
fn stepped_blob(h: &mut Host) -> Vec<u8> {
    assert!(h.init(0.0) <= fmi2Warning);
    if let Some(v) = h
        .desc
        .variables
        .iter()
        .find(|v| v.causality == Causality::Input)
    {
        h.set_real(v.vr, v.max.unwrap_or(1.0).min(1e-3));
    }
    let _ = h.do_step(0.0, 1e-3);
    let i = h.get_state().expect("state");
    h.serialize(i).expect("serialize")
}

/// A hostile host's blob: the real payload with numbers replaced (chosen by the input), in a
/// valid header with a correct CRC.
fn edited_payload(h: &mut Host, good: &[u8], b: &mut Bytes) -> Vec<u8> {
    let Ok(p) = super::blob::decode(good) else {
        return good.to_vec();
    };
    let Ok(mut v) = serde_json::from_slice::<serde_json::Value>(p.payload) else {
        return good.to_vec();
    };
    let mut numbers = Vec::new();
    collect_numbers(&mut v, &mut numbers);
    while !b.done() && !numbers.is_empty() {
        let k = b.u32() as usize % numbers.len();
        let x = match b.u8() % 4 {
            0 => b.f64_raw(),
            1 => -numbers[k].as_f64().unwrap_or(0.0),
            2 => numbers[k].as_f64().unwrap_or(0.0) * (1.0 + b.unit()),
            _ => f64::from(b.u8()),
        };
        if let Some(n) = serde_json::Number::from_f64(x) {
            *numbers[k] = serde_json::Value::Number(n);
        }
    }
    let payload = serde_json::to_vec(&v).unwrap_or_default();
    super::blob::encode(h.desc.guid, &payload)
}

fn collect_numbers<'a>(v: &'a mut serde_json::Value, out: &mut Vec<&'a mut serde_json::Value>) {
    match v {
        serde_json::Value::Number(_) => out.push(v),
        serde_json::Value::Array(a) => a.iter_mut().for_each(|x| collect_numbers(x, out)),
        serde_json::Value::Object(o) => o.values_mut().for_each(|x| collect_numbers(x, out)),
        _ => {}
    }
}

/// Fuzz target `set_inputs`: arbitrary values for parameters (before initialisation) and
/// inputs (between steps), then steps. A value outside the declared range must be refused
/// with fmi2Error and change nothing; whatever is accepted must step or discard cleanly.
pub fn set_inputs(data: &[u8]) {
    let mut b = Bytes::new(data);
    let mut h = pick_model(&mut b);
    let vars: Vec<&VarInfo> = h
        .real_vars()
        .into_iter()
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter))
        .collect();
    let n_params = b.u8() % 8;
    for _ in 0..n_params {
        set_one(&mut h, &mut b, &vars);
    }
    h.small_seal();
    if h.init(0.0) > fmi2Warning {
        return; // inconsistent parameters: refused at exitInitializationMode
    }
    let inputs: Vec<&VarInfo> = vars
        .iter()
        .copied()
        .filter(|v| v.causality == Causality::Input)
        .collect();
    let mut t = 0.0;
    for _ in 0..12 {
        if b.done() {
            break;
        }
        set_one(&mut h, &mut b, &inputs);
        let dt = [1e-4, 1e-3, 1e-2][b.u8() as usize % 3];
        let s = step_checked(&mut h, t, dt, "set_inputs step");
        if s > fmi2Warning {
            break;
        }
        t += dt;
    }
}

fn set_one(h: &mut Host, b: &mut Bytes, vars: &[&VarInfo]) {
    let v = vars[b.u8() as usize % vars.len()];
    let x = b.value_for(v);
    let before = h.reals();
    let s = h.set_real(v.vr, x);
    legal(s, "fmi2SetReal");
    let out_of_range =
        !x.is_finite() || v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m);
    if out_of_range {
        assert_eq!(
            s,
            fmi2Error,
            "{} = {x} outside {} accepted",
            v.name,
            v.range_text()
        );
    }
    if s == fmi2Error {
        assert_eq!(h.reals(), before, "a rejected fmi2SetReal changed a value");
        h.take_messages();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed corpus of every fuzz target runs clean (no nightly needed).
    #[test]
    fn committed_fuzz_corpus_replays() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds");
        type Target = fn(&[u8]);
        let targets: [(&str, Target); 3] = [
            ("fmi_sequence", fmi_sequence),
            ("state_blob", state_blob),
            ("set_inputs", set_inputs),
        ];
        for (name, f) in targets {
            let dir = root.join(name);
            let mut n = 0;
            for e in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
                let p = e.unwrap().path();
                f(&std::fs::read(&p).unwrap());
                n += 1;
            }
            assert!(n > 0, "{}: empty corpus", dir.display());
        }
    }

    /// The drivers on a few hand-made inputs (what the corpus started from).
    #[test]
    fn drivers_run_on_simple_inputs() {
        for d in [
            &b""[..],
            b"\x00\x01\x02\x03\x03\x03",
            b"\x01\x01\x02\x03\x04\x07\x0a",
        ] {
            fmi_sequence(d);
            set_inputs(d);
        }
        state_blob(b"\x02\x00\x05\x00\x00\x00\x01");
        state_blob(b"\x01\x00{}");
        state_blob(b"\x00\x01garbage");
        state_blob(b"\x03\x00\x05\x00\x00\x00\x00");
        state_blob(b"\x03\x01\x07\x00\x00\x00\x03\x09");
    }
}
