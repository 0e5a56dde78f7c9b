//! Three coverage-guided fuzz drivers on the safe in-process [`Host`]: [`fmi_sequence`],
//! [`state_blob`] and [`set_inputs`], generic over the models they are given (the crate's
//! list and its work bounds are in `crate::models::fuzz`, which `fuzz/fuzz_targets/*.rs` call;
//! a unit test there replays the committed corpus in `fuzz/seeds/`, so every `cargo test`
//! re-checks it without nightly).
//!
//! Every driver panics (a fuzzer finding) when the FMU breaks a host-facing promise:
//! a status outside OK/Warning/Discard/Error, a non-finite Real read back in a state where
//! reading is allowed, a rejected call that changed a value, a discarded step that changed
//! the state, an accepted input or restored state outside its declared range.
//!
//! The one thing the drivers bound is the work per input: each [`Subject`] names Integer
//! parameters (grid sizes, iteration limits) that are set small before initialisation (a
//! legal but huge grid takes minutes per step, which a fuzzer would report as a hang, not a
//! bug), and at most 12 successful steps are taken per input.
#![allow(non_upper_case_globals)]

use super::host::Host;
use super::model::{Causality, ModelDescriptor, VarInfo};
use super::types::*;

/// A model the drivers fuzz, and the Integer parameters that bound its work per input
/// (name, value), set before initialisation and after each reset.
#[derive(Clone, Copy)]
pub struct Subject {
    pub desc: &'static ModelDescriptor,
    pub caps: &'static [(&'static str, i32)],
}

impl Subject {
    fn host(&self) -> Host {
        Host::new(self.desc)
    }
    fn cap(&self, h: &mut Host) {
        h.set_integers_by_name(self.caps);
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

pub(crate) fn legal(s: fmi2Status, what: &str) {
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

/// The model an input drives: its first byte, modulo the number of subjects.
fn pick_model(subjects: &[Subject], b: &mut Bytes) -> Subject {
    subjects[b.u8() as usize % subjects.len()]
}

/// Fuzz target `fmi_sequence`: any order of calls on any of the models.
pub fn fmi_sequence(subjects: &[Subject], data: &[u8]) {
    let mut b = Bytes::new(data);
    let subject = pick_model(subjects, &mut b);
    let mut h = subject.host();
    subject.cap(&mut h);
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
                subject.cap(&mut h);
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
pub fn state_blob(subjects: &[Subject], data: &[u8]) {
    let mut b = Bytes::new(data);
    let mode = b.u8() % 4;
    let subject = pick_model(subjects, &mut b);
    let mut h = subject.host();
    subject.cap(&mut h);
    let blob = match mode {
        0 => b.rest().to_vec(),
        1 => super::blob::encode(h.desc.guid, b.rest()),
        _ => {
            let good = stepped_blob(&mut h);
            if mode == 3 {
                edited_payload(h.desc.guid, &good, &mut b)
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
pub(crate) fn edited_payload(guid: &str, good: &[u8], b: &mut Bytes) -> Vec<u8> {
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
    super::blob::encode(guid, &payload)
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
pub fn set_inputs(subjects: &[Subject], data: &[u8]) {
    let mut b = Bytes::new(data);
    let subject = pick_model(subjects, &mut b);
    let mut h = subject.host();
    let vars: Vec<&VarInfo> = h
        .real_vars()
        .into_iter()
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter))
        .collect();
    let n_params = b.u8() % 8;
    for _ in 0..n_params {
        set_one(&mut h, &mut b, &vars);
    }
    subject.cap(&mut h);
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
