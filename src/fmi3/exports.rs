//! The FMI 3.0 functions, exported unmangled from the same cdylib as the FMI 2.0 ones: the
//! common and Co-Simulation ones, and those of Model Exchange and Scheduled Execution, which
//! refuse.
//!
//! Each function runs on the instance of [`crate::fmi2`] (one state machine, one set of
//! checks, one FMU-state store for both versions) through `guarded_as`: the panic guard, the
//! pointer check against the live instances and the state check, refusing an FMI 2.0
//! instance. What FMI 3.0 adds is here: the typed accessors (Float64, Int32, Int64 for
//! Enumerations, 1-byte Boolean), `nValues`, the independent variable `time`, and
//! fmi3DoStep's out-arguments. Functions of features the FMUs do not declare (clocks, event
//! mode, configuration mode, derivatives, other types) check the instance and refuse with a
//! message. The safety contract of every function is that of the FMI 3.0 standard.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::{CStr, CString};
use std::panic::catch_unwind;

use libc::{c_char, size_t};

use super::Fmi3Descriptor;
use super::types::*;
use crate::fmi2::exports::{guarded_as, register, slice, string};
use crate::fmi2::instance::*;

fn call(
    c: fmi3Instance,
    fname: &str,
    mask: u32,
    f: impl FnOnce(&mut Instance) -> fmi3Status,
) -> fmi3Status {
    guarded_as(c, Version::Fmi3, fname, mask, |inst| {
        if inst.fmi3.configuration && !IN_CONFIGURATION.contains(&fname) {
            return inst.error(&format!(
                "{fname}: illegal call sequence: not allowed in Configuration Mode (allowed: {}; leave it with fmi3ExitConfigurationMode)",
                IN_CONFIGURATION.join(", ")
            ));
        }
        f(inst)
    })
}

/// What Configuration Mode allows (FMI 3.0 §3.2, "Configuration Mode"): setting the structural
/// parameters (reading them back), logging, leaving it, and a reset.
const IN_CONFIGURATION: [&str; 5] = [
    "fmi3SetUInt64",
    "fmi3GetUInt64",
    "fmi3SetDebugLogging",
    "fmi3ExitConfigurationMode",
    "fmi3Reset",
];

/// The host's `fmi3LogMessageCallback` and environment.
struct Fmi3Logger {
    env: fmi3InstanceEnvironment,
    cb: fmi3LogMessageCallback,
}

impl HostLogger for Fmi3Logger {
    fn log(&self, status: fmi3Status, category: Option<&str>, msg: &str) {
        let Some(cb) = self.cb else { return };
        // Not printf-like in FMI 3.0: the text goes as it is (a NUL would end it early).
        let Ok(m) = CString::new(msg.replace('\0', " ")) else {
            return;
        };
        let cat = category.and_then(|c| CString::new(c).ok());
        let cat_ptr = cat.as_ref().map_or(std::ptr::null(), |c| c.as_ptr());
        // SAFETY: the host's callback with its own environment; both strings outlive the call.
        unsafe { cb(self.env, status, cat_ptr, m.as_ptr()) };
    }
}

static VERSION: &CStr = c"3.0";

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

/// Exports `fmi3InstantiateCoSimulation` for the models a binary serves (as `export_fmi2!`):
/// the instance is of the model whose instantiationToken the host passes.
#[macro_export]
macro_rules! export_fmi3 {
    ($models:expr) => {
        /// # Safety
        /// FMI 3.0 contract for fmi3InstantiateCoSimulation.
        #[allow(unsafe_code, non_snake_case, clippy::too_many_arguments)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
            instanceName: $crate::fmi3::types::fmi3String,
            instantiationToken: $crate::fmi3::types::fmi3String,
            resourcePath: $crate::fmi3::types::fmi3String,
            visible: $crate::fmi3::types::fmi3Boolean,
            loggingOn: $crate::fmi3::types::fmi3Boolean,
            eventModeUsed: $crate::fmi3::types::fmi3Boolean,
            earlyReturnAllowed: $crate::fmi3::types::fmi3Boolean,
            requiredIntermediateVariables: *const $crate::fmi3::types::fmi3ValueReference,
            nRequiredIntermediateVariables: usize,
            instanceEnvironment: $crate::fmi3::types::fmi3InstanceEnvironment,
            logMessage: $crate::fmi3::types::fmi3LogMessageCallback,
            intermediateUpdate: $crate::fmi3::types::fmi3IntermediateUpdateCallback,
        ) -> $crate::fmi3::types::fmi3Instance {
            let models: &'static [&'static $crate::fmi3::Fmi3Descriptor] = $models;
            // SAFETY: the host's arguments, passed on under the same contract.
            unsafe {
                $crate::fmi3::exports::instantiate(
                    models,
                    instanceName,
                    instantiationToken,
                    resourcePath,
                    visible,
                    loggingOn,
                    eventModeUsed,
                    earlyReturnAllowed,
                    requiredIntermediateVariables,
                    nRequiredIntermediateVariables,
                    instanceEnvironment,
                    logMessage,
                    intermediateUpdate,
                )
            }
        }
    };
}

/// fmi3InstantiateCoSimulation over the model list `models` (see [`export_fmi3!`]).
///
/// # Safety
/// FMI 3.0 contract for fmi3InstantiateCoSimulation.
pub unsafe fn instantiate(
    models: &[&'static Fmi3Descriptor],
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    _eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: size_t,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let r = catch_unwind(|| {
        let logger = Fmi3Logger {
            env: instanceEnvironment,
            cb: logMessage,
        };
        let fail = |msg: String| {
            logger.log(fmi3Error, Some("logStatusError"), &msg);
            std::ptr::null_mut()
        };
        // SAFETY: NUL-terminated or NULL by contract.
        let Some(name) = (unsafe { string(instanceName) }).filter(|n| !n.trim().is_empty()) else {
            return fail("fmi3InstantiateCoSimulation: instanceName is NULL or empty".into());
        };
        // SAFETY: as above.
        let Some(token) = (unsafe { string(instantiationToken) }) else {
            return fail(format!(
                "fmi3InstantiateCoSimulation: '{name}': instantiationToken is NULL"
            ));
        };
        let Some(desc) = models
            .iter()
            .copied()
            .find(|d| d.instantiation_token == token)
        else {
            let known: Vec<String> = models
                .iter()
                .map(|d| format!("{} {}", d.model.model_identifier, d.instantiation_token))
                .collect();
            return fail(format!(
                "fmi3InstantiateCoSimulation: '{name}': instantiationToken {token} does not match this binary (known: {})",
                known.join(", ")
            ));
        };
        if nRequiredIntermediateVariables > 0 {
            return fail(format!(
                "fmi3InstantiateCoSimulation: '{name}': {nRequiredIntermediateVariables} intermediate variables requested, but the FMU declares providesIntermediateUpdate=\"false\""
            ));
        }
        let mut inst = Box::new(Instance::with_logger(
            Box::new(logger),
            Version::Fmi3,
            desc.instantiation_token,
            loggingOn != fmi3False,
            desc.model,
        ));
        inst.fmi3 = Fmi3Extra {
            time_vr: Some(desc.time_vr),
            desc: Some(desc),
            // Only a model that declares it returns early (FMI 3.0 §4.2.1).
            early_return: earlyReturnAllowed != fmi3False && desc.might_return_early,
            configuration: false,
        };
        inst.debug(&format!(
            "fmi3InstantiateCoSimulation: '{name}' as {}",
            desc.model.model_identifier
        ));
        register(Box::into_raw(inst) as fmi3Instance)
    });
    r.unwrap_or(std::ptr::null_mut())
}

/// Log through the host's callback that an interface type is not provided; NULL.
fn refuse_instantiate(env: fmi3InstanceEnvironment, cb: fmi3LogMessageCallback, what: &str) {
    let _ = catch_unwind(|| {
        Fmi3Logger { env, cb }.log(
            fmi3Error,
            Some("logStatusError"),
            &format!(
                "{what}: this FMU implements only Co-Simulation (fmi3InstantiateCoSimulation)"
            ),
        )
    });
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    refuse_instantiate(
        instanceEnvironment,
        logMessage,
        "fmi3InstantiateModelExchange",
    );
    std::ptr::null_mut()
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    refuse_instantiate(
        instanceEnvironment,
        logMessage,
        "fmi3InstantiateScheduledExecution",
    );
    std::ptr::null_mut()
}

/// # Safety
/// `instance` is NULL or from fmi3InstantiateCoSimulation and not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: same contract; the FMI 2.0 layer frees the instances of both versions.
    unsafe { crate::fmi2::exports::free_instance(instance, Version::Fmi3, "fmi3FreeInstance") }
}

/// # Safety
/// FMI 3.0 contract: `categories` holds `nCategories` strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: size_t,
    categories: *const fmi3String,
) -> fmi3Status {
    const NAME: &str = "fmi3SetDebugLogging";
    call(instance, NAME, MASK_SET_DEBUG_LOGGING, |inst| {
        // SAFETY: host contract.
        let Some(cats) = (unsafe { slice(inst, NAME, "categories", categories, nCategories) })
        else {
            return fmi3Error;
        };
        let mut names = Vec::with_capacity(cats.len());
        for (i, p) in cats.iter().enumerate() {
            // SAFETY: host contract.
            match unsafe { string(*p) } {
                Some(s) => names.push(s),
                None => return inst.error(&format!("{NAME}: categories[{i}] is NULL")),
            }
        }
        inst.set_debug_logging(NAME, loggingOn != fmi3False, &names)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    const NAME: &str = "fmi3EnterInitializationMode";
    call(instance, NAME, MASK_ENTER_INIT, |inst| {
        let s = inst.setup_experiment(
            NAME,
            (toleranceDefined != fmi3False).then_some(tolerance),
            startTime,
            (stopTimeDefined != fmi3False).then_some(stopTime),
        );
        if s != fmi3OK {
            return s;
        }
        inst.enter_initialization()
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    // Without event mode (hasEventMode="false") the instance goes straight to Step Mode.
    call(
        instance,
        "fmi3ExitInitializationMode",
        MASK_EXIT_INIT,
        |inst| inst.exit_initialization("fmi3ExitInitializationMode"),
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    call(
        instance,
        "fmi3Terminate",
        MASK_TERMINATE,
        Instance::terminate,
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    call(instance, "fmi3Reset", MASK_RESET, |inst| {
        inst.fmi3.configuration = false;
        inst.reset()
    })
}

/// Configuration Mode, from Instantiated: where the structural parameters are set (the
/// arrays' lengths, read at every fmi3GetFloat64).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    const NAME: &str = "fmi3EnterConfigurationMode";
    call(instance, NAME, INSTANTIATED, |inst| {
        if inst.fmi3.desc.is_none_or(|d| d.structural.is_empty()) {
            return inst.error(&format!(
                "{NAME}: not supported: the FMU has no structural parameters"
            ));
        }
        inst.fmi3.configuration = true;
        fmi3OK
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    const NAME: &str = "fmi3ExitConfigurationMode";
    call(instance, NAME, INSTANTIATED, |inst| {
        if !inst.fmi3.configuration {
            return inst.error(&format!(
                "{NAME}: illegal call sequence: the instance is not in Configuration Mode"
            ));
        }
        inst.fmi3.configuration = false;
        fmi3OK
    })
}

mod access;
mod unsupported;
pub use access::*;
pub use unsupported::*;

/// # Safety
/// The out-pointers are writable (FMI 3.0 contract of fmi3DoStep).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    const NAME: &str = "fmi3DoStep";
    call(instance, NAME, MASK_DO_STEP, |inst| {
        for (what, null) in [
            ("eventHandlingNeeded", eventHandlingNeeded.is_null()),
            ("terminateSimulation", terminateSimulation.is_null()),
            ("earlyReturn", earlyReturn.is_null()),
            ("lastSuccessfulTime", lastSuccessfulTime.is_null()),
        ] {
            if null {
                return inst.error(&format!("{NAME}: {what} is NULL"));
            }
        }
        let (t, h) = (currentCommunicationPoint, communicationStepSize);
        let (s, early) = if inst.fmi3.early_return {
            inst.do_step_early(NAME, t, h, crate::fmi3::EARLY_RETURN_SUBSTEPS)
        } else {
            (inst.do_step(NAME, t, h), false)
        };
        let terminate = inst.terminate_requested();
        // SAFETY: all four checked non-NULL above; writable by contract.
        unsafe {
            *eventHandlingNeeded = fmi3False;
            *terminateSimulation = if terminate { fmi3True } else { fmi3False };
            // An early return is a communication point the FMU asks for at the event (no
            // event mode: eventHandlingNeeded stays false).
            *earlyReturn = if early { fmi3True } else { fmi3False };
            *lastSuccessfulTime = inst.last_successful_time();
        }
        s
    })
}
