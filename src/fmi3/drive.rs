//! The state-blob fuzz driver on the FMI 3.0 entry points ([`fmi3_state_blob`]), with the
//! helpers of [`crate::fmi2::drive`] ([`Bytes`], the blob readings): a safe in-process FMI 3.0 host
//! ([`Host3`]) drives one instance of a model through the exported `fmi3*` functions, as the
//! FMI 2.0 [`crate::fmi2::host::Host`] does through `fmi2*`. It names no model: the caller hands it
//! the models' FMI 3.0 descriptors.
//!
//! Panics (a finding) when the FMU breaks a host-facing promise: a status outside
//! OK/Warning/Discard/Error, a mutated blob accepted, a rejected set that changed a value, a
//! restored state that cannot be set or reads back a non-finite Float64.
#![allow(non_upper_case_globals)]

use std::ffi::CString;

use super::Fmi3Descriptor;
use super::exports as x;
use super::types::*;
use crate::fmi2::drive::{Bytes, Subject, edited_payload, legal};
use crate::fmi2::model::{Causality, VarType};

/// One FMI 3.0 instance of one model (logging off, no callback), freed on drop.
pub struct Host3 {
    pub desc: &'static Fmi3Descriptor,
    c: fmi3Instance,
    states: Vec<fmi3FMUState>,
}

impl Host3 {
    /// fmi3InstantiateCoSimulation of `desc`. Panics if it returns NULL.
    pub fn new(desc: &'static Fmi3Descriptor) -> Self {
        let token = CString::new(desc.instantiation_token).unwrap_or_default();
        // SAFETY: valid strings; no callbacks, no required intermediate variables.
        let c = unsafe {
            x::instantiate(
                &[desc],
                c"drive3".as_ptr(),
                token.as_ptr(),
                c"/nonexistent/".as_ptr(),
                fmi3False,
                fmi3False,
                fmi3False,
                fmi3False,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                None,
                None,
            )
        };
        assert!(!c.is_null(), "fmi3InstantiateCoSimulation returned NULL");
        Self {
            desc,
            c,
            states: Vec::new(),
        }
    }

    fn set_int32(&mut self, vr: u32, v: i32) -> fmi3Status {
        // SAFETY: live instance; one element each.
        unsafe { x::fmi3SetInt32(self.c, &vr, 1, &v, 1) }
    }

    /// An Integer parameter as its FMI 3.0 type says: UInt64 for a structural parameter,
    /// Int32 otherwise.
    pub fn set_integer(&mut self, vr: u32, v: i32) -> fmi3Status {
        if self.desc.structural.contains(&vr) {
            let v = u64::try_from(v).unwrap_or(0);
            // SAFETY: live instance; one element each.
            unsafe { x::fmi3SetUInt64(self.c, &vr, 1, &v, 1) }
        } else {
            self.set_int32(vr, v)
        }
    }

    /// fmi3SetFloat64 with the counts and NULLs the caller chooses: `vrs`/`vals` may be
    /// shorter than the counts say only when the pointer passed is NULL (`null_*`).
    pub fn set_float64_raw(
        &mut self,
        vrs: &[u32],
        null_vrs: bool,
        vals: &[f64],
        null_vals: bool,
    ) -> fmi3Status {
        let vp = if null_vrs {
            std::ptr::null()
        } else {
            vrs.as_ptr()
        };
        let fp = if null_vals {
            std::ptr::null()
        } else {
            vals.as_ptr()
        };
        // SAFETY: each non-NULL pointer holds as many elements as its count.
        unsafe { x::fmi3SetFloat64(self.c, vp, vrs.len(), fp, vals.len()) }
    }

    /// fmi3GetFloat64 of `vrs` into a buffer of `n_values` (refused unless equal).
    pub fn get_float64_raw(&mut self, vrs: &[u32], n_values: usize) -> (fmi3Status, Vec<f64>) {
        let mut out = vec![0.0; n_values];
        // SAFETY: both arrays hold as many elements as their counts.
        let s = unsafe {
            x::fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n_values)
        };
        (s, out)
    }

    /// Every Float64 variable (bits), or None where reading is refused.
    pub fn reals(&mut self) -> Option<Vec<u64>> {
        let vrs: Vec<u32> = self
            .desc
            .model
            .variables
            .iter()
            .filter(|v| v.ty == VarType::Real)
            .map(|v| v.vr)
            .collect();
        let (s, out) = self.get_float64_raw(&vrs, vrs.len());
        (s <= fmi3Warning).then(|| out.iter().map(|x| x.to_bits()).collect())
    }

    pub fn init(&mut self, start: f64) -> fmi3Status {
        // SAFETY: live instance.
        let s = unsafe { x::fmi3EnterInitializationMode(self.c, 0, 0.0, start, 0, 0.0) };
        if s > fmi3Warning {
            return s;
        }
        // SAFETY: live instance.
        unsafe { x::fmi3ExitInitializationMode(self.c) }
    }

    /// fmi3DoStep; (status, lastSuccessfulTime).
    pub fn do_step(&mut self, t: f64, h: f64) -> (fmi3Status, f64) {
        let (mut ev, mut term, mut early, mut last) = (0u8, 0u8, 0u8, f64::NAN);
        // SAFETY: live instance; the out-pointers are locals.
        let s = unsafe {
            x::fmi3DoStep(
                self.c, t, h, fmi3True, &mut ev, &mut term, &mut early, &mut last,
            )
        };
        (s, last)
    }

    pub fn get_state(&mut self) -> Option<usize> {
        let mut st: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: live instance; writable out-pointer.
        let s = unsafe { x::fmi3GetFMUState(self.c, &mut st) };
        (s == fmi3OK && !st.is_null()).then(|| {
            self.states.push(st);
            self.states.len() - 1
        })
    }

    pub fn set_state(&mut self, i: usize) -> fmi3Status {
        // SAFETY: live instance; a state it handed out.
        unsafe { x::fmi3SetFMUState(self.c, self.states[i]) }
    }

    pub fn serialize(&mut self, i: usize) -> Option<Vec<u8>> {
        let mut n = 0;
        // SAFETY: live instance, own state, writable size.
        let s = unsafe { x::fmi3SerializedFMUStateSize(self.c, self.states[i], &mut n) };
        if s != fmi3OK {
            return None;
        }
        let mut buf = vec![0u8; n];
        // SAFETY: `buf` holds `n` bytes.
        let s = unsafe { x::fmi3SerializeFMUState(self.c, self.states[i], buf.as_mut_ptr(), n) };
        (s == fmi3OK).then_some(buf)
    }

    /// fmi3DeserializeFMUState of `bytes` into a new state; (status, its index).
    pub fn deserialize(&mut self, bytes: &[u8]) -> (fmi3Status, Option<usize>) {
        let mut st: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: `bytes` holds its length; writable out-pointer.
        let s = unsafe { x::fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut st) };
        if s == fmi3OK && !st.is_null() {
            self.states.push(st);
            (s, Some(self.states.len() - 1))
        } else {
            (s, None)
        }
    }
}

impl Drop for Host3 {
    fn drop(&mut self) {
        for st in &mut self.states {
            // SAFETY: live instance; states it handed out, each freed once.
            unsafe { x::fmi3FreeFMUState(self.c, st) };
        }
        // SAFETY: freed once; the pointer is not used after.
        unsafe { x::fmi3FreeInstance(self.c) };
    }
}

const fmi3Warning: fmi3Status = 1;
const fmi3Discard: fmi3Status = 2;

/// The FMI 3.0 descriptor of a subject's model.
fn fmi3_of(subject: &Subject, models: &[&'static Fmi3Descriptor]) -> &'static Fmi3Descriptor {
    models
        .iter()
        .copied()
        .find(|d| d.model.model_identifier == subject.desc.model_identifier)
        .expect("every fuzzed model has an FMI 3.0 descriptor")
}

/// Fuzz target `fmi3_state_blob`: the readings of [`super::drive::state_blob`] (raw bytes; a
/// payload in a valid header; a real blob with bytes XORed in, which must be refused; the
/// real payload with numbers replaced) given to fmi3DeserializeFMUState, the state set, then
/// hostile fmi3SetFloat64/fmi3GetFloat64 calls (any value reference, counts that differ, NULL
/// arrays, non-finite values) between up to 10 steps.
pub fn fmi3_state_blob(subjects: &[Subject], models: &[&'static Fmi3Descriptor], data: &[u8]) {
    let mut b = Bytes::new(data);
    let mode = b.u8() % 4;
    let subject = subjects[b.u8() as usize % subjects.len()];
    let mut h = Host3::new(fmi3_of(&subject, models));
    for (name, v) in subject.caps {
        if let Some(var) = subject.desc.by_name(name) {
            assert_eq!(h.set_integer(var.vr, *v), fmi3OK, "cap {name}");
        }
    }
    let token = h.desc.instantiation_token;
    let blob = match mode {
        0 => b.rest().to_vec(),
        1 => crate::fmi2::blob::encode(token, b.rest()),
        _ => {
            let good = stepped_blob(&mut h);
            if mode == 3 {
                edited_payload(token, &good, &mut b)
            } else {
                let mut blob = good.clone();
                let n = blob.len();
                for _ in 0..8 {
                    let at = b.u32() as usize % n;
                    blob[at] ^= b.u8();
                }
                if blob != good {
                    let (s, _) = h.deserialize(&blob);
                    assert_eq!(s, fmi3Error, "a mutated blob was accepted");
                    return;
                }
                blob
            }
        }
    };
    let (s, i) = h.deserialize(&blob);
    legal(s, "fmi3DeserializeFMUState");
    let Some(i) = i else {
        return;
    };
    assert_eq!(h.set_state(i), fmi3OK, "a deserialized state cannot be set");
    if let Some(r) = h.reals() {
        let bad = r.iter().any(|x| !f64::from_bits(*x).is_finite());
        assert!(!bad, "a restored state reads back a non-finite Float64");
    }
    // the restored time, from the independent variable
    let (_, tv) = h.get_float64_raw(&[h.desc.time_vr], 1);
    let mut t = tv[0];
    for _ in 0..10 {
        hostile_access(&mut h, &mut b);
        if !t.is_finite() {
            break;
        }
        let (s, _) = h.do_step(t, 1e-4);
        legal(s, "fmi3DoStep");
        if s > fmi3Warning {
            break;
        }
        t += 1e-4;
    }
}

/// The serialized state of an instance after one step with a small input.
fn stepped_blob(h: &mut Host3) -> Vec<u8> {
    assert!(h.init(0.0) <= fmi3Warning);
    if let Some(v) = h
        .desc
        .model
        .variables
        .iter()
        .find(|v| v.causality == Causality::Input)
    {
        let x = v.max.unwrap_or(1.0).min(1e-3);
        h.set_float64_raw(&[v.vr], false, &[x], false);
    }
    let _ = h.do_step(0.0, 1e-3);
    let i = h.get_state().expect("state");
    h.serialize(i).expect("serialize")
}

/// One hostile fmi3SetFloat64 or fmi3GetFloat64: a refused set changes no value.
fn hostile_access(h: &mut Host3, b: &mut Bytes) {
    let vars = h.desc.model.variables;
    let n = usize::from(b.u8() % 4);
    let vrs: Vec<u32> = (0..n)
        .map(|_| match b.u8() % 3 {
            0 => b.u32(),
            _ => vars[b.u32() as usize % vars.len()].vr,
        })
        .collect();
    let n_values = match b.u8() % 4 {
        0 => n + 1,
        1 if n > 0 => n - 1,
        _ => n,
    };
    if b.u8() % 2 == 0 {
        let (s, _) = h.get_float64_raw(&vrs, n_values);
        legal(s, "fmi3GetFloat64");
        return;
    }
    let vals: Vec<f64> = (0..n_values)
        .map(|_| match b.u8() % 4 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            _ => b.f64_raw(),
        })
        .collect();
    let (null_vrs, null_vals) = (b.u8() % 8 == 0, b.u8() % 8 == 0);
    let before = h.reals();
    let s = h.set_float64_raw(&vrs, null_vrs, &vals, null_vals);
    legal(s, "fmi3SetFloat64");
    if let (true, Some(before), Some(after)) = (s > fmi3Warning, before, h.reals()) {
        assert_eq!(after, before, "a refused fmi3SetFloat64 changed a value");
    }
    assert_ne!(s, fmi3Discard, "fmi3SetFloat64 returned Discard");
}
