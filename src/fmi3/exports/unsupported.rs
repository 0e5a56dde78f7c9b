//! The FMI 3.0 functions of what these FMUs do not declare: accessors of types no variable
//! has (an empty call is fine, any value reference is unknown), and the functions of clocks,
//! event mode, dependencies at run time, derivatives and output derivatives. Each checks the instance like any other call, then refuses with the reason.

use libc::size_t;

use super::access::unknown_vr;
use super::call;
use crate::fmi2::exports::slice;
use crate::fmi2::instance::*;
use crate::fmi3::types::*;

/// An accessor of a type no variable has: OK for no value references, else the first one is
/// unknown.
///
/// # Safety
/// `vr` holds `nvr` elements.
unsafe fn absent(
    inst: &Instance,
    fname: &str,
    ty: &str,
    vr: *const fmi3ValueReference,
    nvr: size_t,
) -> fmi3Status {
    // SAFETY: host contract.
    let Some(vrs) = (unsafe { slice(inst, fname, "valueReferences", vr, nvr) }) else {
        return fmi3Error;
    };
    match vrs.first() {
        None => fmi3OK,
        Some(&v) => unknown_vr(inst, fname, v, ty),
    }
}

macro_rules! absent_type {
    ($fn:ident, $ty:literal, $mask:expr, ($($arg:ident : $t:ty),*)) => {
        /// # Safety
        /// FMI 3.0 contract: `valueReferences` holds `nValueReferences` elements.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $fn(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: size_t,
            $($arg: $t),*
        ) -> fmi3Status {
            const NAME: &str = stringify!($fn);
            call(instance, NAME, $mask, |inst| {
                // SAFETY: host contract.
                unsafe { absent(inst, NAME, $ty, valueReferences, nValueReferences) }
            })
        }
    };
}

absent_type!(fmi3GetFloat32, "Float32", MASK_GET, (_v: *mut fmi3Float32, _n: size_t));
absent_type!(fmi3GetInt8, "Int8", MASK_GET, (_v: *mut fmi3Int8, _n: size_t));
absent_type!(fmi3GetUInt8, "UInt8", MASK_GET, (_v: *mut fmi3UInt8, _n: size_t));
absent_type!(fmi3GetInt16, "Int16", MASK_GET, (_v: *mut fmi3Int16, _n: size_t));
absent_type!(fmi3GetUInt16, "UInt16", MASK_GET, (_v: *mut fmi3UInt16, _n: size_t));
absent_type!(fmi3GetUInt32, "UInt32", MASK_GET, (_v: *mut fmi3UInt32, _n: size_t));
absent_type!(fmi3GetString, "String", MASK_GET, (_v: *mut fmi3String, _n: size_t));
absent_type!(
    fmi3GetBinary,
    "Binary",
    MASK_GET,
    (_sizes: *mut size_t, _v: *mut fmi3Binary, _n: size_t)
);
absent_type!(fmi3GetClock, "Clock", MASK_GET, (_v: *mut fmi3Clock));
absent_type!(fmi3SetFloat32, "Float32", MASK_SET_OTHER, (_v: *const fmi3Float32, _n: size_t));
absent_type!(fmi3SetInt8, "Int8", MASK_SET_OTHER, (_v: *const fmi3Int8, _n: size_t));
absent_type!(fmi3SetUInt8, "UInt8", MASK_SET_OTHER, (_v: *const fmi3UInt8, _n: size_t));
absent_type!(fmi3SetInt16, "Int16", MASK_SET_OTHER, (_v: *const fmi3Int16, _n: size_t));
absent_type!(fmi3SetUInt16, "UInt16", MASK_SET_OTHER, (_v: *const fmi3UInt16, _n: size_t));
absent_type!(fmi3SetUInt32, "UInt32", MASK_SET_OTHER, (_v: *const fmi3UInt32, _n: size_t));
absent_type!(fmi3SetString, "String", MASK_SET_OTHER, (_v: *const fmi3String, _n: size_t));
absent_type!(
    fmi3SetBinary,
    "Binary",
    MASK_SET_OTHER,
    (_sizes: *const size_t, _v: *const fmi3Binary, _n: size_t)
);
absent_type!(fmi3SetClock, "Clock", MASK_SET_OTHER, (_v: *const fmi3Clock));

/// A function of a feature the FMU does not declare: after the instance and state checks,
/// fmi3Error with `why`.
macro_rules! refuse {
    ($fn:ident, $why:literal, ($($arg:ident : $t:ty),*)) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $fn(instance: fmi3Instance, $($arg: $t),*) -> fmi3Status {
            const NAME: &str = stringify!($fn);
            call(instance, NAME, MASK_SET_DEBUG_LOGGING, |inst| {
                inst.error(&format!("{NAME}: not supported: {}", $why))
            })
        }
    };
}

refuse!(
    fmi3EnterEventMode,
    "the FMU has no event mode (hasEventMode=\"false\")",
    ()
);
refuse!(
    fmi3EnterStepMode,
    "without event mode the instance is in Step Mode right after fmi3ExitInitializationMode",
    ()
);
refuse!(
    fmi3EvaluateDiscreteStates,
    "the FMU has no event mode (hasEventMode=\"false\")",
    ()
);
refuse!(
    fmi3UpdateDiscreteStates,
    "the FMU has no event mode (hasEventMode=\"false\")",
    (
        _a: *mut fmi3Boolean,
        _b: *mut fmi3Boolean,
        _c: *mut fmi3Boolean,
        _d: *mut fmi3Boolean,
        _e: *mut fmi3Boolean,
        _f: *mut fmi3Float64
    )
);
refuse!(
    fmi3GetNumberOfVariableDependencies,
    "the dependencies are those of the modelDescription's ModelStructure",
    (_vr: fmi3ValueReference, _n: *mut size_t)
);
refuse!(
    fmi3GetVariableDependencies,
    "the dependencies are those of the modelDescription's ModelStructure",
    (
        _dependent: fmi3ValueReference,
        _ei: *mut size_t,
        _independents: *mut fmi3ValueReference,
        _eii: *mut size_t,
        _kinds: *mut fmi3DependencyKind,
        _n: size_t
    )
);
refuse!(
    fmi3GetDirectionalDerivative,
    "providesDirectionalDerivatives=\"false\"",
    (
        _u: *const fmi3ValueReference,
        _nu: size_t,
        _k: *const fmi3ValueReference,
        _nk: size_t,
        _seed: *const fmi3Float64,
        _ns: size_t,
        _sens: *mut fmi3Float64,
        _nsens: size_t
    )
);
refuse!(
    fmi3GetAdjointDerivative,
    "providesAdjointDerivatives=\"false\"",
    (
        _u: *const fmi3ValueReference,
        _nu: size_t,
        _k: *const fmi3ValueReference,
        _nk: size_t,
        _seed: *const fmi3Float64,
        _ns: size_t,
        _sens: *mut fmi3Float64,
        _nsens: size_t
    )
);
refuse!(
    fmi3GetOutputDerivatives,
    "maxOutputDerivativeOrder=\"0\"",
    (
        _vr: *const fmi3ValueReference,
        _nvr: size_t,
        _orders: *const fmi3Int32,
        _v: *mut fmi3Float64,
        _n: size_t
    )
);
refuse!(
    fmi3GetIntervalDecimal,
    "the FMU has no clocks",
    (
        _vr: *const fmi3ValueReference,
        _nvr: size_t,
        _i: *mut fmi3Float64,
        _q: *mut fmi3IntervalQualifier
    )
);
refuse!(
    fmi3GetIntervalFraction,
    "the FMU has no clocks",
    (
        _vr: *const fmi3ValueReference,
        _nvr: size_t,
        _c: *mut fmi3UInt64,
        _r: *mut fmi3UInt64,
        _q: *mut fmi3IntervalQualifier
    )
);
refuse!(
    fmi3GetShiftDecimal,
    "the FMU has no clocks",
    (_vr: *const fmi3ValueReference, _nvr: size_t, _s: *mut fmi3Float64)
);
refuse!(
    fmi3GetShiftFraction,
    "the FMU has no clocks",
    (
        _vr: *const fmi3ValueReference,
        _nvr: size_t,
        _c: *mut fmi3UInt64,
        _r: *mut fmi3UInt64
    )
);
refuse!(
    fmi3SetIntervalDecimal,
    "the FMU has no clocks",
    (_vr: *const fmi3ValueReference, _nvr: size_t, _i: *const fmi3Float64)
);
refuse!(
    fmi3SetIntervalFraction,
    "the FMU has no clocks",
    (
        _vr: *const fmi3ValueReference,
        _nvr: size_t,
        _c: *const fmi3UInt64,
        _r: *const fmi3UInt64
    )
);
refuse!(
    fmi3SetShiftDecimal,
    "the FMU has no clocks",
    (_vr: *const fmi3ValueReference, _nvr: size_t, _s: *const fmi3Float64)
);
refuse!(
    fmi3SetShiftFraction,
    "the FMU has no clocks",
    (
        _vr: *const fmi3ValueReference,
        _nvr: size_t,
        _c: *const fmi3UInt64,
        _r: *const fmi3UInt64
    )
);

// Model Exchange and Scheduled Execution: no instance of ours is of these interface types
// (their instantiation functions refuse), but importers resolve every function of the
// standard's headers when they load a binary, so all of them exist.
const NOT_ME: &str = "this FMU implements only Co-Simulation";

macro_rules! refuse_interface {
    ($fn:ident, ($($arg:ident : $t:ty),*)) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $fn(instance: fmi3Instance, $($arg: $t),*) -> fmi3Status {
            const NAME: &str = stringify!($fn);
            call(instance, NAME, MASK_SET_DEBUG_LOGGING, |inst| {
                inst.error(&format!("{NAME}: not supported: {NOT_ME}"))
            })
        }
    };
}

refuse_interface!(fmi3EnterContinuousTimeMode, ());
refuse_interface!(
    fmi3CompletedIntegratorStep,
    (
        _no_set: fmi3Boolean,
        _enter_event_mode: *mut fmi3Boolean,
        _terminate: *mut fmi3Boolean
    )
);
refuse_interface!(fmi3SetTime, (_time: fmi3Float64));
refuse_interface!(fmi3SetContinuousStates, (_x: *const fmi3Float64, _n: size_t));
refuse_interface!(fmi3GetContinuousStateDerivatives, (_dx: *mut fmi3Float64, _n: size_t));
refuse_interface!(fmi3GetEventIndicators, (_z: *mut fmi3Float64, _n: size_t));
refuse_interface!(fmi3GetContinuousStates, (_x: *mut fmi3Float64, _n: size_t));
refuse_interface!(fmi3GetNominalsOfContinuousStates, (_x: *mut fmi3Float64, _n: size_t));
refuse_interface!(fmi3GetNumberOfEventIndicators, (_n: *mut size_t));
refuse_interface!(fmi3GetNumberOfContinuousStates, (_n: *mut size_t));
refuse_interface!(
    fmi3ActivateModelPartition,
    (_clock: fmi3ValueReference, _time: fmi3Float64)
);
