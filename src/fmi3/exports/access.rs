//! The typed accessors of the declared types and the FMU-state functions.
//!
//! FMI 3.0 types the accessors (§2.2.6.2): Float64 for Real variables, Int32 for Integer ones,
//! Int64 for Enumerations, Boolean for Boolean ones, UInt64 for the structural parameters
//! (Integer parameters of the shared table, set only in Configuration Mode); a value
//! reference of another type is refused here, with the FMI 3.0 type of the variable it
//! belongs to, before the shared instance checks range, causality and state. The Float64
//! array outputs (`modelDescription/fmi3/`) are read by fmi3GetFloat64, whose `nValues` counts
//! each array's elements (its structural parameter's value now); for every other accessor
//! `nValues` must equal `nValueReferences`.

use libc::size_t;

use super::call;
use crate::fmi2::exports::{slice, slice_mut};
use crate::fmi2::instance::*;
use crate::fmi2::{VarInfo, VarType};
use crate::fmi3::Fmi3Array;
use crate::fmi3::types::*;

/// The FMI 3.0 name of a declared type.
pub(crate) fn fmi3_type(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
        VarType::Enumeration => "Enumeration",
    }
}

/// A structural parameter of the FMI 3.0 description (UInt64).
fn structural(inst: &Instance, vr: u32) -> bool {
    inst.fmi3.desc.is_some_and(|d| d.structural.contains(&vr))
}

/// The array output of value reference `vr`, if it is one.
fn array(inst: &Instance, vr: u32) -> Option<&'static Fmi3Array> {
    inst.fmi3.desc.and_then(|d| d.array(vr))
}

/// Refuse a value reference that is no variable of `ty` (`what` names the accessor's type).
pub(crate) fn unknown_vr(inst: &Instance, fname: &str, vr: u32, what: &str) -> fmi3Status {
    let known = inst
        .desc
        .variables
        .iter()
        .find(|v| v.vr == vr)
        .map(|v| {
            let ty = if structural(inst, vr) {
                "UInt64"
            } else {
                fmi3_type(v.ty)
            };
            format!(" (value reference {vr} is the {ty} variable '{}')", v.name)
        })
        .or_else(|| {
            array(inst, vr).map(|a| {
                format!(
                    " (value reference {vr} is the Float64 array output '{}')",
                    a.name
                )
            })
        })
        .or_else(|| {
            (inst.fmi3.time_vr == Some(vr))
                .then(|| format!(" (value reference {vr} is the Float64 variable 'time')"))
        })
        .unwrap_or_default();
    inst.error(&format!(
        "{fname}: unknown value reference {vr}: no {what} variable has it{known}"
    ))
}

/// Every value reference is a variable of exactly `ty` (the independent `time` is not).
fn check_types(inst: &Instance, fname: &str, vrs: &[u32], ty: VarType) -> Result<(), fmi3Status> {
    for &vr in vrs {
        let ok = inst
            .desc
            .variables
            .iter()
            .any(|v: &VarInfo| v.vr == vr && v.ty == ty && !structural(inst, vr));
        if !ok {
            let what = if ty == VarType::Enumeration {
                "Enumeration (fmi3Get/SetInt64)"
            } else {
                fmi3_type(ty)
            };
            return Err(unknown_vr(inst, fname, vr, what));
        }
    }
    Ok(())
}

/// `nValues` of a scalar accessor must equal `nValueReferences` (else logged, false).
fn scalars(inst: &Instance, fname: &str, nvr: size_t, n_values: size_t) -> bool {
    if n_values != nvr {
        inst.error(&format!(
            "{fname}: nValues = {n_values} but nValueReferences = {nvr}: each variable this call reaches is a scalar"
        ));
        return false;
    }
    true
}

/// The value references and the values to fill of a getter, or None after logging.
///
/// # Safety
/// As [`slice`]: `vr` holds `nvr` elements and `values` `nValues`.
unsafe fn arrays_out<'a, T>(
    inst: &Instance,
    fname: &str,
    vr: *const fmi3ValueReference,
    nvr: size_t,
    values: *mut T,
    n_values: size_t,
) -> Option<(&'a [u32], &'a mut [T])> {
    if !scalars(inst, fname, nvr, n_values) {
        return None;
    }
    // SAFETY: host contract.
    let vrs = unsafe { slice(inst, fname, "valueReferences", vr, nvr) }?;
    // SAFETY: host contract.
    let vals = unsafe { slice_mut(inst, fname, "values", values, nvr) }?;
    Some((vrs, vals))
}

/// The value references and values of a setter, or None after logging.
///
/// # Safety
/// As [`slice`]: `vr` holds `nvr` elements and `values` `nValues`.
unsafe fn arrays_in<'a, T>(
    inst: &Instance,
    fname: &str,
    vr: *const fmi3ValueReference,
    nvr: size_t,
    values: *const T,
    n_values: size_t,
) -> Option<(&'a [u32], &'a [T])> {
    if !scalars(inst, fname, nvr, n_values) {
        return None;
    }
    // SAFETY: host contract.
    let vrs = unsafe { slice(inst, fname, "valueReferences", vr, nvr) }?;
    // SAFETY: host contract.
    let vals = unsafe { slice(inst, fname, "values", values, nvr) }?;
    Some((vrs, vals))
}

fn get_float64(inst: &mut Instance, fname: &str, vrs: &[u32], out: &mut [f64]) -> fmi3Status {
    for (vr, o) in vrs.iter().zip(out.iter_mut()) {
        if inst.fmi3.time_vr == Some(*vr) {
            *o = inst.time();
            continue;
        }
        if let Err(s) = check_types(inst, fname, std::slice::from_ref(vr), VarType::Real) {
            return s;
        }
        let s = inst.get_real(fname, std::slice::from_ref(vr), std::slice::from_mut(o));
        if s != fmi3OK {
            return s;
        }
    }
    fmi3OK
}

/// fmi3GetFloat64 over scalars and arrays: `values` holds `n_values`, which must be the
/// number of scalars plus every array's length.
fn get_float64_arrays(
    inst: &mut Instance,
    fname: &str,
    vrs: &[u32],
    values: *mut f64,
    n_values: size_t,
) -> fmi3Status {
    let mut total = 0usize;
    for &vr in vrs {
        total += match array(inst, vr) {
            Some(a) => match inst.array_len(fname, a) {
                Ok(n) => n,
                Err(s) => return s,
            },
            None => 1,
        };
    }
    if total != n_values {
        return inst.error(&format!(
            "{fname}: nValues = {n_values} but the {} value references hold {total} values (an array holds as many as its structural parameter says now)",
            vrs.len()
        ));
    }
    // SAFETY: host contract: `values` holds nValues (= total) elements.
    let Some(out) = (unsafe { slice_mut(inst, fname, "values", values, total) }) else {
        return fmi3Error;
    };
    let mut k = 0;
    for &vr in vrs {
        let Some(a) = array(inst, vr) else {
            let s = get_float64(inst, fname, &[vr], &mut out[k..k + 1]);
            if s != fmi3OK {
                return s;
            }
            k += 1;
            continue;
        };
        match inst.get_array(fname, a) {
            Ok(v) => {
                out[k..k + v.len()].copy_from_slice(&v);
                k += v.len();
            }
            Err(s) => return s,
        }
    }
    fmi3OK
}

/// # Safety
/// FMI 3.0 contract: `valueReferences` holds `nValueReferences` elements, `values` `nValues`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Float64,
    nValues: size_t,
) -> fmi3Status {
    const NAME: &str = "fmi3GetFloat64";
    call(instance, NAME, MASK_GET, |inst| {
        // SAFETY: host contract.
        let Some(vrs) = (unsafe {
            slice(
                inst,
                NAME,
                "valueReferences",
                valueReferences,
                nValueReferences,
            )
        }) else {
            return fmi3Error;
        };
        get_float64_arrays(inst, NAME, vrs, values, nValues)
    })
}

fn set_float64(inst: &mut Instance, fname: &str, vrs: &[u32], vals: &[f64]) -> fmi3Status {
    if let Some(a) = vrs.iter().find_map(|vr| array(inst, *vr)) {
        return inst.error(&format!(
            "{fname}: '{}' (value reference {}) is an array output: it cannot be set",
            a.name, a.vr
        ));
    }
    if let Some(vr) = vrs.iter().find(|vr| inst.fmi3.time_vr == Some(**vr)) {
        return inst.error(&format!(
            "{fname}: value reference {vr} is the independent variable 'time': the FMU's time advances only by fmi3DoStep"
        ));
    }
    if let Err(s) = check_types(inst, fname, vrs, VarType::Real) {
        return s;
    }
    inst.set_real(fname, vrs, vals)
}

fn get_int32(inst: &mut Instance, fname: &str, vrs: &[u32], out: &mut [i32]) -> fmi3Status {
    if let Err(s) = check_types(inst, fname, vrs, VarType::Integer) {
        return s;
    }
    inst.get_integer(fname, vrs, out)
}

fn set_int32(inst: &mut Instance, fname: &str, vrs: &[u32], vals: &[i32]) -> fmi3Status {
    if let Err(s) = check_types(inst, fname, vrs, VarType::Integer) {
        return s;
    }
    inst.set_integer(fname, vrs, vals)
}

/// Enumerations (FMI 3.0 reads and writes them as Int64; their items here fit 32 bits).
fn get_int64(inst: &mut Instance, fname: &str, vrs: &[u32], out: &mut [i64]) -> fmi3Status {
    if let Err(s) = check_types(inst, fname, vrs, VarType::Enumeration) {
        return s;
    }
    let mut narrow = vec![0i32; vrs.len()];
    let s = inst.get_integer(fname, vrs, &mut narrow);
    for (o, x) in out.iter_mut().zip(narrow) {
        *o = i64::from(x);
    }
    s
}

fn set_int64(inst: &mut Instance, fname: &str, vrs: &[u32], vals: &[i64]) -> fmi3Status {
    if let Err(s) = check_types(inst, fname, vrs, VarType::Enumeration) {
        return s;
    }
    match narrow(inst, fname, vrs, vals) {
        Ok(narrow) => inst.set_integer(fname, vrs, &narrow),
        Err(s) => s,
    }
}

/// `vals` as the layer's 32-bit integers; a value outside them is refused with the variable's
/// name and range (the previous value kept).
fn narrow<T>(inst: &Instance, fname: &str, vrs: &[u32], vals: &[T]) -> Result<Vec<i32>, fmi3Status>
where
    T: Copy + std::fmt::Display + TryInto<i32>,
{
    let mut narrow = Vec::with_capacity(vals.len());
    for (vr, x) in vrs.iter().zip(vals) {
        match (*x).try_into() {
            Ok(v) => narrow.push(v),
            Err(_) => {
                let v = inst.desc.variables.iter().find(|v| v.vr == *vr);
                let (name, range) = v.map_or(("?".into(), String::new()), |v| {
                    (v.name.to_string(), v.range_text())
                });
                return Err(inst.error(&format!(
                    "{fname}: {name} = {x} rejected: allowed range {range}; previous value kept"
                )));
            }
        }
    }
    Ok(narrow)
}

/// Every value reference is a structural parameter.
fn check_structural(inst: &Instance, fname: &str, vrs: &[u32]) -> Result<(), fmi3Status> {
    match vrs.iter().find(|vr| !structural(inst, **vr)) {
        Some(&vr) => Err(unknown_vr(inst, fname, vr, "UInt64")),
        None => Ok(()),
    }
}

fn get_uint64(inst: &mut Instance, fname: &str, vrs: &[u32], out: &mut [u64]) -> fmi3Status {
    if let Err(s) = check_structural(inst, fname, vrs) {
        return s;
    }
    let mut narrow = vec![0i32; vrs.len()];
    let s = inst.get_integer(fname, vrs, &mut narrow);
    for (o, x) in out.iter_mut().zip(narrow) {
        *o = u64::try_from(x).unwrap_or(0);
    }
    s
}

/// The structural parameters, before initialisation: in Configuration Mode (FMI 3.0: a
/// structural parameter "can only be changed in Configuration Mode or Reconfiguration Mode"),
/// and in Instantiated, where FMI 3.0 §3.2 lets any variable of initial="exact" be set and
/// fmpy 0.3 sets them (the arrays they size exist from fmi3EnterInitializationMode on).
fn set_uint64(inst: &mut Instance, fname: &str, vrs: &[u32], vals: &[u64]) -> fmi3Status {
    if let Err(s) = check_structural(inst, fname, vrs) {
        return s;
    }
    if !inst.fmi3.configuration && inst.state() != INSTANTIATED && !vrs.is_empty() {
        return inst.error(&format!(
            "{fname}: value reference {} is a structural parameter: it is set in Configuration Mode (fmi3EnterConfigurationMode) or Instantiated, before fmi3EnterInitializationMode",
            vrs[0]
        ));
    }
    match narrow(inst, fname, vrs, vals) {
        Ok(narrow) => inst.set_integer(fname, vrs, &narrow),
        Err(s) => s,
    }
}

fn get_boolean(inst: &mut Instance, fname: &str, vrs: &[u32], out: &mut [u8]) -> fmi3Status {
    if let Err(s) = check_types(inst, fname, vrs, VarType::Boolean) {
        return s;
    }
    let mut wide = vec![0; vrs.len()];
    let s = inst.get_boolean(fname, vrs, &mut wide);
    for (o, x) in out.iter_mut().zip(wide) {
        *o = u8::from(x != 0);
    }
    s
}

fn set_boolean(inst: &mut Instance, fname: &str, vrs: &[u32], vals: &[u8]) -> fmi3Status {
    if let Err(s) = check_types(inst, fname, vrs, VarType::Boolean) {
        return s;
    }
    let wide: Vec<i32> = vals.iter().map(|b| i32::from(*b != 0)).collect();
    inst.set_boolean(fname, vrs, &wide)
}

macro_rules! getter {
    ($fn:ident, $ty:ty, $imp:ident) => {
        getter!($fn, $ty, MASK_GET, $imp);
    };
    ($fn:ident, $ty:ty, $mask:expr, $imp:ident) => {
        /// # Safety
        /// FMI 3.0 contract: `valueReferences` holds `nValueReferences` elements, `values`
        /// `nValues`.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $fn(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: size_t,
            values: *mut $ty,
            nValues: size_t,
        ) -> fmi3Status {
            const NAME: &str = stringify!($fn);
            call(instance, NAME, $mask, |inst| {
                // SAFETY: host contract.
                let Some((vrs, out)) = (unsafe {
                    arrays_out(
                        inst,
                        NAME,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }) else {
                    return fmi3Error;
                };
                $imp(inst, NAME, vrs, out)
            })
        }
    };
}

macro_rules! setter {
    ($fn:ident, $ty:ty, $mask:expr, $imp:ident) => {
        /// # Safety
        /// FMI 3.0 contract: `valueReferences` holds `nValueReferences` elements, `values`
        /// `nValues`.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $fn(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: size_t,
            values: *const $ty,
            nValues: size_t,
        ) -> fmi3Status {
            const NAME: &str = stringify!($fn);
            call(instance, NAME, $mask, |inst| {
                // SAFETY: host contract.
                let Some((vrs, vals)) = (unsafe {
                    arrays_in(
                        inst,
                        NAME,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }) else {
                    return fmi3Error;
                };
                $imp(inst, NAME, vrs, vals)
            })
        }
    };
}

getter!(fmi3GetInt32, fmi3Int32, get_int32);
getter!(fmi3GetInt64, fmi3Int64, get_int64);
// Structural parameters are read back where they are set, Instantiated (and Configuration
// Mode) included.
getter!(
    fmi3GetUInt64,
    fmi3UInt64,
    MASK_GET | INSTANTIATED,
    get_uint64
);
getter!(fmi3GetBoolean, fmi3Boolean, get_boolean);
setter!(fmi3SetFloat64, fmi3Float64, MASK_SET_REAL, set_float64);
setter!(fmi3SetInt32, fmi3Int32, MASK_SET_OTHER, set_int32);
setter!(fmi3SetInt64, fmi3Int64, MASK_SET_OTHER, set_int64);
setter!(fmi3SetUInt64, fmi3UInt64, MASK_SET_OTHER, set_uint64);
setter!(fmi3SetBoolean, fmi3Boolean, MASK_SET_OTHER, set_boolean);

/// # Safety
/// `FMUState` points to a writable fmi3FMUState.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    call(instance, "fmi3GetFMUState", MASK_FMU_STATE, |inst| {
        if FMUState.is_null() {
            return inst.error("fmi3GetFMUState: FMUState is NULL");
        }
        // SAFETY: non-NULL writable pointer by contract; the old value is only a lookup key.
        let current = unsafe { *FMUState } as usize;
        let key = inst.get_fmu_state(current);
        // SAFETY: as above.
        unsafe { *FMUState = key as fmi3FMUState };
        fmi3OK
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    call(instance, "fmi3SetFMUState", MASK_FMU_STATE, |inst| {
        inst.set_fmu_state("fmi3SetFMUState", FMUState as usize)
    })
}

/// # Safety
/// `FMUState` points to a writable fmi3FMUState.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    call(instance, "fmi3FreeFMUState", MASK_FMU_STATE, |inst| {
        if FMUState.is_null() {
            return inst.error("fmi3FreeFMUState: FMUState is NULL");
        }
        // SAFETY: non-NULL by the check above.
        let key = unsafe { *FMUState } as usize;
        if key == 0 {
            return fmi3OK;
        }
        let s = inst.free_fmu_state("fmi3FreeFMUState", key);
        if s == fmi3OK {
            // SAFETY: as above.
            unsafe { *FMUState = std::ptr::null_mut() };
        }
        s
    })
}

/// # Safety
/// `size` points to a writable size_t.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut size_t,
) -> fmi3Status {
    const NAME: &str = "fmi3SerializedFMUStateSize";
    call(instance, NAME, MASK_FMU_STATE, |inst| {
        if size.is_null() {
            return inst.error(&format!("{NAME}: size is NULL"));
        }
        match inst.serialized_size(NAME, FMUState as usize) {
            Ok(n) => {
                // SAFETY: non-NULL writable by contract.
                unsafe { *size = n };
                fmi3OK
            }
            Err(s) => s,
        }
    })
}

/// # Safety
/// `serializedState` holds `size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: size_t,
) -> fmi3Status {
    const NAME: &str = "fmi3SerializeFMUState";
    call(instance, NAME, MASK_FMU_STATE, |inst| {
        // SAFETY: host contract.
        let Some(out) =
            (unsafe { slice_mut(inst, NAME, "serializedState", serializedState, size) })
        else {
            return fmi3Error;
        };
        inst.serialize(NAME, FMUState as usize, out)
    })
}

/// # Safety
/// `serializedState` holds `size` bytes; `FMUState` points to a writable fmi3FMUState.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: size_t,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    const NAME: &str = "fmi3DeserializeFMUState";
    call(instance, NAME, MASK_FMU_STATE, |inst| {
        if FMUState.is_null() {
            return inst.error(&format!("{NAME}: FMUState is NULL"));
        }
        // SAFETY: host contract.
        let Some(bytes) = (unsafe { slice(inst, NAME, "serializedState", serializedState, size) })
        else {
            return fmi3Error;
        };
        // SAFETY: non-NULL writable by the check above; the old value is only a lookup key.
        let current = unsafe { *FMUState } as usize;
        match inst.deserialize(NAME, bytes, current) {
            Ok(key) => {
                // SAFETY: as above.
                unsafe { *FMUState = key as fmi3FMUState };
                fmi3OK
            }
            Err(s) => s,
        }
    })
}
