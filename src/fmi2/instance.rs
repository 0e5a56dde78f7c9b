//! One FMU instance: state machine, checks, logging and FMU-state bookkeeping, all in safe
//! Rust except the logger call. The exported C functions in [`super::exports`] convert
//! pointers to slices and call the methods here.

use std::collections::HashMap;
use std::ffi::CString;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::model::{
    Category, Causality, Diagnostics, Level, Model, ModelDescriptor, ModelError, VarType,
};
use super::types::*;

// States of FMI 2.0 Co-Simulation (spec §4.2.4), one bit each so a function's allowed states
// are a mask.
pub const INSTANTIATED: u32 = 1 << 0;
pub const INIT_MODE: u32 = 1 << 1;
pub const STEP_COMPLETE: u32 = 1 << 2;
pub const STEP_IN_PROGRESS: u32 = 1 << 3;
pub const STEP_FAILED: u32 = 1 << 4;
pub const STEP_CANCELED: u32 = 1 << 5;
pub const TERMINATED: u32 = 1 << 6;
pub const ERROR: u32 = 1 << 7;
pub const FATAL: u32 = 1 << 8;

// Allowed-state masks, from the calling-sequence table of spec §4.2.4 (Co-Simulation).
pub const MASK_SET_DEBUG_LOGGING: u32 = INSTANTIATED
    | INIT_MODE
    | STEP_COMPLETE
    | STEP_IN_PROGRESS
    | STEP_FAILED
    | STEP_CANCELED
    | TERMINATED
    | ERROR;
pub const MASK_FREE_INSTANCE: u32 =
    INSTANTIATED | INIT_MODE | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
pub const MASK_SETUP_EXPERIMENT: u32 = INSTANTIATED;
pub const MASK_ENTER_INIT: u32 = INSTANTIATED;
pub const MASK_EXIT_INIT: u32 = INIT_MODE;
pub const MASK_TERMINATE: u32 = STEP_COMPLETE | STEP_FAILED;
pub const MASK_RESET: u32 = MASK_FREE_INSTANCE;
pub const MASK_GET: u32 =
    INIT_MODE | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
pub const MASK_SET_REAL: u32 = INSTANTIATED | INIT_MODE | STEP_COMPLETE;
pub const MASK_SET_OTHER: u32 = INSTANTIATED | INIT_MODE | STEP_COMPLETE;
pub const MASK_FMU_STATE: u32 = MASK_FREE_INSTANCE;
pub const MASK_DIRECTIONAL_DERIVATIVE: u32 = MASK_GET;
pub const MASK_SET_INPUT_DERIVATIVES: u32 = INSTANTIATED | INIT_MODE | STEP_COMPLETE;
pub const MASK_GET_OUTPUT_DERIVATIVES: u32 =
    STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
pub const MASK_DO_STEP: u32 = STEP_COMPLETE;
pub const MASK_CANCEL_STEP: u32 = STEP_IN_PROGRESS;
pub const MASK_GET_STATUS: u32 = STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | TERMINATED;

pub fn state_name(s: u32) -> &'static str {
    match s {
        INSTANTIATED => "Instantiated",
        INIT_MODE => "InitializationMode",
        STEP_COMPLETE => "StepComplete",
        STEP_IN_PROGRESS => "StepInProgress",
        STEP_FAILED => "StepFailed",
        STEP_CANCELED => "StepCanceled",
        TERMINATED => "Terminated",
        ERROR => "Error",
        FATAL => "Fatal",
        _ => "unknown",
    }
}

const MAGIC: u64 = 0x5EA1_D4A6_F0F0_2002;

/// Smallest spacing of f64 values at |x| (one unit in the last place).
fn ulp(x: f64) -> f64 {
    let a = x.abs();
    if !a.is_finite() {
        return f64::NAN;
    }
    f64::from_bits(a.to_bits() + 1) - a
}

/// How far a communication point may be from the expected one: rounding of a master that
/// computes t as n*h or as a running sum (a few ulp of t), plus 1e-9 of the step. Absolute in
/// ulp, so the same at any startTime (a relative 1e-9*|t| allowed 0.5 s at t = 1e9 s).
pub fn comm_point_tolerance(expected: f64, h: f64) -> f64 {
    4.0 * ulp(expected) + 1e-9 * h
}

/// What the layer itself keeps per instance besides the model (part of an FMU state).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
struct LayerSnapshot {
    state: u32,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    last_successful_time: f64,
    terminate_requested: bool,
}

/// The payload of a serialized FMU state (after the checked header of [`super::blob`]).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SerializedState {
    layer: LayerSnapshot,
    model: Value,
}

pub struct SavedState {
    layer: LayerSnapshot,
    model: Box<dyn Model>,
    serialized: Option<Vec<u8>>,
}

/// How an instance reaches its host's logger: FMI 2.0's C-variadic `fmi2CallbackLogger`
/// ([`Fmi2Logger`]) or FMI 3.0's `fmi3LogMessageCallback` (in `crate::fmi3`). The message is
/// final text; the status uses the numbering both versions share (OK 0 ... Fatal 4).
pub trait HostLogger {
    fn log(&self, status: fmi2Status, category: Option<&str>, msg: &str);
}

/// The FMI 2.0 host logger: the callbacks of fmi2Instantiate and the instance name.
pub struct Fmi2Logger {
    pub callbacks: fmi2CallbackFunctions,
    pub name: CString,
}

impl HostLogger for Fmi2Logger {
    fn log(&self, status: fmi2Status, category: Option<&str>, msg: &str) {
        log_raw(&self.callbacks, &self.name, status, category, msg);
    }
}

/// The FMI version an instance serves: it decides what a discarded step leaves behind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    /// A discarded step puts the instance in StepFailed (FMI 2.0 §4.2.4).
    Fmi2,
    /// A discarded step leaves the instance in Step Mode, as before the call (FMI 3.0 §2.2.3:
    /// "the FMU is in the same state as before the call").
    Fmi3,
}

/// What an FMI 3.0 instance knows besides what both versions share (default for FMI 2.0).
#[derive(Clone, Copy, Default)]
pub struct Fmi3Extra {
    /// Value reference of the independent variable `time`, read from the layer's clock.
    pub time_vr: Option<u32>,
    /// The model as FMI 3.0 declares it (structural parameters, arrays).
    pub desc: Option<&'static super::model::Fmi3Descriptor>,
    /// earlyReturnAllowed, for a model that declares mightReturnEarlyFromDoStep.
    pub early_return: bool,
    /// In Configuration Mode (entered from Instantiated): only structural parameters are set.
    pub configuration: bool,
}

mod fmi3;

pub struct Instance {
    magic: u64,
    pub fmi3: Fmi3Extra,
    logger: Box<dyn HostLogger>,
    version: Version,
    /// The identity a serialized FMU state carries in its header: the GUID (FMI 2.0) or the
    /// instantiationToken (FMI 3.0), so a state only goes back into the FMU that made it.
    token: &'static str,
    logging_on: bool,
    enabled: Vec<bool>,
    pub desc: &'static ModelDescriptor,
    model: Box<dyn Model>,
    layer: LayerSnapshot,
    /// FMU states handed out by this instance, keyed by the pointer the host holds, so a
    /// pointer from the host is only ever used as a key, never dereferenced.
    saved: HashMap<usize, Box<SavedState>>,
}

/// Log through a host logger with no instance (e.g. fmi2Instantiate failing).
pub fn log_raw(
    callbacks: &fmi2CallbackFunctions,
    instance_name: &CString,
    status: fmi2Status,
    category: Option<&str>,
    msg: &str,
) {
    let Some(logger) = callbacks.logger else {
        return;
    };
    // The message is the format string: escape printf's % and FMI's # (spec §2.1.5).
    let escaped = msg.replace('%', "%%").replace('#', "##").replace('\0', " ");
    let Ok(cmsg) = CString::new(escaped) else {
        return;
    };
    let ccat = category.and_then(|c| CString::new(c).ok());
    let cat_ptr = ccat.as_ref().map_or(std::ptr::null(), |c| c.as_ptr());
    // SAFETY: the host gave us this callback; all pointers are valid NUL-terminated strings
    // that outlive the call, and the format string has no conversion specifiers left.
    unsafe {
        logger(
            callbacks.componentEnvironment,
            instance_name.as_ptr(),
            status,
            cat_ptr,
            cmsg.as_ptr(),
        )
    };
}

impl Instance {
    /// An FMI 2.0 instance.
    pub fn new(
        name: CString,
        callbacks: fmi2CallbackFunctions,
        logging_on: bool,
        desc: &'static ModelDescriptor,
    ) -> Self {
        let logger = Box::new(Fmi2Logger { callbacks, name });
        Self::with_logger(logger, Version::Fmi2, desc.guid, logging_on, desc)
    }

    /// An instance of `desc` for `version`, logging through `logger`; `token` identifies its
    /// serialized FMU states.
    pub fn with_logger(
        logger: Box<dyn HostLogger>,
        version: Version,
        token: &'static str,
        logging_on: bool,
        desc: &'static ModelDescriptor,
    ) -> Self {
        Self {
            magic: MAGIC,
            fmi3: Fmi3Extra::default(),
            logger,
            version,
            token,
            logging_on,
            enabled: vec![true; desc.log_categories.len()],
            desc,
            model: (desc.create)(),
            layer: LayerSnapshot {
                state: INSTANTIATED,
                start_time: 0.0,
                stop_time: None,
                time: 0.0,
                last_successful_time: 0.0,
                terminate_requested: false,
            },
            saved: HashMap::new(),
        }
    }

    pub fn version(&self) -> Version {
        self.version
    }

    /// The current communication point (the FMI 3.0 independent variable `time`).
    pub fn time(&self) -> f64 {
        self.layer.time
    }

    pub fn is_valid(&self) -> bool {
        self.magic == MAGIC
    }

    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    #[cfg(test)]
    pub fn state_for_tests(&self) -> u32 {
        self.layer.state
    }

    pub fn set_state(&mut self, s: u32) {
        self.layer.state = s;
    }

    fn category_index(&self, name: &str) -> Option<usize> {
        self.desc.log_categories.iter().position(|c| *c == name)
    }

    /// Log a message. Status >= Warning is logged whenever its category (or logAll) is
    /// enabled; OK-level (debug) messages only with debug logging on as well.
    pub fn log(&self, status: fmi2Status, category: &str, msg: &str) {
        if self.desc.log_categories.is_empty() {
            // No categories declared: the category argument must be NULL (spec §2.1.5).
            if status >= fmi2Warning || self.logging_on {
                self.logger.log(status, None, msg);
            }
            return;
        }
        let cat = self
            .category_index(category)
            .or_else(|| self.category_index("logAll"));
        let all = self.category_index("logAll");
        let on = cat.is_some_and(|i| self.enabled[i]) || all.is_some_and(|i| self.enabled[i]);
        let cat_name = cat.map(|i| self.desc.log_categories[i]);
        if on && (status >= fmi2Warning || self.logging_on) {
            self.logger.log(status, cat_name, msg);
        }
    }

    pub fn error(&self, msg: &str) -> fmi2Status {
        self.log(fmi2Error, "logStatusError", msg);
        fmi2Error
    }

    pub fn debug(&self, msg: &str) {
        if self.logging_on {
            self.log(fmi2OK, "logAll", msg);
        }
    }

    /// Check the state machine; log "illegal call sequence" if `fname` is not allowed now.
    pub fn check_state(&self, fname: &str, mask: u32) -> bool {
        if self.layer.state & mask != 0 {
            if self.logging_on {
                self.debug(&format!(
                    "{fname} in state {}",
                    state_name(self.layer.state)
                ));
            }
            true
        } else {
            let allowed: Vec<&str> = (0..9)
                .map(|b| 1u32 << b)
                .filter(|b| mask & b != 0)
                .map(state_name)
                .collect();
            self.error(&format!(
                "{fname}: illegal call sequence: not allowed in state {} (allowed: {})",
                state_name(self.layer.state),
                allowed.join(", ")
            ));
            false
        }
    }

    fn forward(&self, diag: Diagnostics) -> fmi2Status {
        let mut status = fmi2OK;
        for (level, cat, msg) in &diag.messages {
            match level {
                Level::Warning => {
                    status = fmi2Warning;
                    self.log(fmi2Warning, "logStatusWarning", msg);
                }
                Level::Info => {
                    let c = match cat {
                        Category::Solver => "logSolver",
                        Category::Warning => "logStatusWarning",
                        Category::All => "logAll",
                    };
                    self.log(fmi2OK, c, msg);
                }
            }
        }
        status
    }

    pub fn set_debug_logging(
        &mut self,
        fname: &str,
        on: bool,
        categories: &[String],
    ) -> fmi2Status {
        for c in categories {
            if self.category_index(c).is_none() {
                return self.error(&format!(
                    "{fname}: unknown log category '{c}' (declared: {})",
                    self.desc.log_categories.join(", ")
                ));
            }
        }
        if categories.is_empty() {
            self.logging_on = on;
            self.enabled.iter_mut().for_each(|e| *e = true);
        } else if on {
            self.logging_on = true;
            for (i, e) in self.enabled.iter_mut().enumerate() {
                *e = categories.iter().any(|c| c == self.desc.log_categories[i]);
            }
        } else {
            for c in categories {
                if let Some(i) = self.category_index(c) {
                    self.enabled[i] = false;
                }
            }
        }
        fmi2OK
    }

    pub fn setup_experiment(
        &mut self,
        fname: &str,
        tol: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> fmi2Status {
        if !start.is_finite() {
            return self.error(&format!("{fname}: startTime {start} is not finite"));
        }
        if let Some(s) = stop {
            if !s.is_finite() || s < start {
                return self.error(&format!(
                    "{fname}: stopTime {s} must be finite and >= startTime {start}"
                ));
            }
        }
        if let Some(t) = tol {
            self.debug(&format!(
                "{fname}: tolerance {t} ignored (the solver tolerances are parameters)"
            ));
        }
        self.layer.start_time = start;
        self.layer.stop_time = stop;
        self.layer.time = start;
        self.layer.last_successful_time = start;
        fmi2OK
    }

    pub fn enter_initialization(&mut self) -> fmi2Status {
        self.layer.time = self.layer.start_time;
        self.layer.last_successful_time = self.layer.start_time;
        self.layer.state = INIT_MODE;
        fmi2OK
    }

    pub fn exit_initialization(&mut self, fname: &str) -> fmi2Status {
        let mut diag = Diagnostics::new(self.logging_on);
        match self.model.exit_initialization(&mut diag) {
            Ok(()) => {
                self.layer.state = STEP_COMPLETE;
                self.forward(diag)
            }
            Err(e) => {
                self.forward(diag);
                self.layer.state = ERROR;
                self.error(&format!("{fname}: {e}"))
            }
        }
    }

    pub fn terminate(&mut self) -> fmi2Status {
        self.layer.state = TERMINATED;
        fmi2OK
    }

    pub fn reset(&mut self) -> fmi2Status {
        self.model.reset();
        self.layer = LayerSnapshot {
            state: INSTANTIATED,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            last_successful_time: 0.0,
            terminate_requested: false,
        };
        fmi2OK
    }

    fn describe_vr(&self, vr: u32) -> String {
        match self.desc.variables.iter().find(|v| v.vr == vr) {
            Some(v) => format!(
                " (value reference {vr} is the {:?} variable '{}')",
                v.ty, v.name
            ),
            None => String::new(),
        }
    }

    fn lookup(
        &self,
        fname: &str,
        vr: u32,
        ty: VarType,
    ) -> Result<&'static super::VarInfo, fmi2Status> {
        self.desc.variable(vr, ty).ok_or_else(|| {
            self.error(&format!(
                "{fname}: unknown value reference {vr}: no {ty:?} variable has it{}",
                self.describe_vr(vr)
            ))
        })
    }

    pub fn get_real(&mut self, fname: &str, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Err(s) = self.lookup(fname, *vr, VarType::Real) {
                return s;
            }
            match self.model.get_real(*vr) {
                Ok(v) => *o = v,
                Err(e) => return self.error(&format!("{fname}: {e}")),
            }
        }
        fmi2OK
    }

    pub fn get_integer(&mut self, fname: &str, vrs: &[u32], out: &mut [i32]) -> fmi2Status {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Err(s) = self.lookup(fname, *vr, VarType::Integer) {
                return s;
            }
            match self.model.get_integer(*vr) {
                Ok(v) => *o = v,
                Err(e) => return self.error(&format!("{fname}: {e}")),
            }
        }
        fmi2OK
    }

    pub fn get_boolean(&mut self, fname: &str, vrs: &[u32], out: &mut [fmi2Boolean]) -> fmi2Status {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Err(s) = self.lookup(fname, *vr, VarType::Boolean) {
                return s;
            }
            match self.model.get_boolean(*vr) {
                Ok(v) => *o = if v { fmi2True } else { fmi2False },
                Err(e) => return self.error(&format!("{fname}: {e}")),
            }
        }
        fmi2OK
    }

    pub fn get_string(&mut self, fname: &str, vrs: &[u32]) -> fmi2Status {
        // No String variables are declared: any value reference is unknown.
        if let Some(vr) = vrs.first() {
            if let Err(s) = self.lookup(fname, *vr, VarType::String) {
                return s;
            }
        }
        fmi2OK
    }

    fn initialized(&self) -> bool {
        self.layer.state & (INSTANTIATED | INIT_MODE) == 0
    }

    /// Check every value before setting any, so a rejected call changes nothing.
    fn check_set(
        &self,
        fname: &str,
        vr: u32,
        ty: VarType,
        value: Option<f64>,
        shown: &str,
    ) -> Result<(), fmi2Status> {
        let v = self.lookup(fname, vr, ty)?;
        if !v.settable(self.initialized()) {
            return Err(self.error(&format!(
                "{fname}: '{}' ({:?}, {:?}) cannot be set in state {}{}",
                v.name,
                v.causality,
                v.variability,
                state_name(self.layer.state),
                if self.initialized() {
                    "; after initialisation only inputs and tunable parameters can"
                } else {
                    ""
                }
            )));
        }
        if let Some(x) = value {
            if !v.allows(x) {
                let prev = match ty {
                    VarType::Real => self.model.get_real(vr).map(|p| p.to_string()),
                    VarType::Integer => self.model.get_integer(vr).map(|p| p.to_string()),
                    _ => Err(String::new()),
                }
                .unwrap_or_else(|_| "?".into());
                return Err(self.error(&format!(
                    "{fname}: {} = {shown} rejected: allowed range {}; previous value {prev} kept",
                    v.name,
                    v.range_text()
                )));
            }
        }
        Ok(())
    }

    pub fn set_real(&mut self, fname: &str, vrs: &[u32], vals: &[f64]) -> fmi2Status {
        for (vr, x) in vrs.iter().zip(vals) {
            if let Err(s) = self.check_set(fname, *vr, VarType::Real, Some(*x), &x.to_string()) {
                return s;
            }
        }
        let mut diag = Diagnostics::new(self.logging_on);
        for (vr, x) in vrs.iter().zip(vals) {
            if let Err(e) = self.model.set_real(*vr, *x, &mut diag) {
                self.forward(diag);
                return self.error(&format!("{fname}: {e}"));
            }
        }
        self.forward(diag)
    }

    pub fn set_integer(&mut self, fname: &str, vrs: &[u32], vals: &[i32]) -> fmi2Status {
        for (vr, x) in vrs.iter().zip(vals) {
            if let Err(s) = self.check_set(
                fname,
                *vr,
                VarType::Integer,
                Some(f64::from(*x)),
                &x.to_string(),
            ) {
                return s;
            }
        }
        let mut diag = Diagnostics::new(self.logging_on);
        for (vr, x) in vrs.iter().zip(vals) {
            if let Err(e) = self.model.set_integer(*vr, *x, &mut diag) {
                self.forward(diag);
                return self.error(&format!("{fname}: {e}"));
            }
        }
        self.forward(diag)
    }

    pub fn set_boolean(&mut self, fname: &str, vrs: &[u32], vals: &[fmi2Boolean]) -> fmi2Status {
        for vr in vrs {
            if let Err(s) = self.check_set(fname, *vr, VarType::Boolean, None, "") {
                return s;
            }
        }
        let mut diag = Diagnostics::new(self.logging_on);
        for (vr, x) in vrs.iter().zip(vals) {
            if let Err(e) = self.model.set_boolean(*vr, *x != fmi2False, &mut diag) {
                self.forward(diag);
                return self.error(&format!("{fname}: {e}"));
            }
        }
        self.forward(diag)
    }

    pub fn set_string(&mut self, fname: &str, vrs: &[u32]) -> fmi2Status {
        if let Some(vr) = vrs.first() {
            if let Err(s) = self.check_set(fname, *vr, VarType::String, None, "") {
                return s;
            }
        }
        fmi2OK
    }

    /// Check the arguments of fmi2DoStep against the communication point and stopTime.
    fn check_step_args(&self, t: f64, h: f64) -> Result<(), String> {
        if !h.is_finite() || h <= 0.0 {
            return Err(format!(
                "communicationStepSize must be finite and > 0, got {h}"
            ));
        }
        let expected = self.layer.time;
        let tol = comm_point_tolerance(expected, h);
        if !t.is_finite() || (t - expected).abs() > tol {
            return Err(format!(
                "currentCommunicationPoint {t} does not continue the last step: expected {expected} (previous point plus its step), allowed deviation {tol:e} s (4 ulp of the time plus 1e-9 h)"
            ));
        }
        if !(t + h).is_finite() {
            return Err(format!(
                "currentCommunicationPoint {t} + communicationStepSize {h} overflows"
            ));
        }
        if let Some(stop) = self.layer.stop_time {
            if t + h > stop + comm_point_tolerance(stop, h) {
                return Err(format!(
                    "step to {} passes the stopTime {stop} given at the start of the experiment",
                    t + h
                ));
            }
        }
        Ok(())
    }

    pub fn do_step(&mut self, fname: &str, t: f64, h: f64) -> fmi2Status {
        if let Err(e) = self.check_step_args(t, h) {
            return self.error(&format!("{fname}: {e}"));
        }
        let mut diag = Diagnostics::new(self.logging_on);
        let (m, stop) = match self.model.do_step(t, h, &mut diag) {
            Ok(()) => {
                self.layer.time = t + h;
                self.layer.last_successful_time = t + h;
                self.layer.terminate_requested = false;
                return self.forward(diag);
            }
            Err(ModelError::Error(m)) => {
                self.forward(diag);
                self.layer.state = ERROR;
                return self.error(&format!("{fname}: {m}"));
            }
            Err(ModelError::Discard(m)) => (m, false),
            Err(ModelError::Stop(m)) => (m, true),
        };
        self.forward(diag);
        // The model is unchanged. FMI 2.0: StepFailed, where the master may read outputs and
        // status, and restore an FMU state saved before the step (fmi2SetFMUstate is allowed
        // in StepFailed) to retry with a smaller step. FMI 3.0: still Step Mode, so the master
        // may retry from here at once. fmi2Terminated / terminateSimulation asks it to stop
        // instead, only when no step size can pass (FMI 2.0 §4.2.3).
        if self.version == Version::Fmi2 {
            self.layer.state = STEP_FAILED;
        }
        // The time reached by the last successful step (t equals it within rounding).
        self.layer.last_successful_time = self.layer.time;
        self.layer.terminate_requested = stop;
        let advice = match (self.version, stop) {
            (Version::Fmi2, true) => {
                "no step size can pass from this state with these inputs: fmi2Terminated is now true"
            }
            (Version::Fmi2, false) => {
                "fmi2Terminated stays false: restore an FMU state saved before the step (fmi2SetFMUstate) and retry, e.g. with a smaller step"
            }
            (Version::Fmi3, true) => {
                "no step size can pass from this state with these inputs: terminateSimulation is true"
            }
            (Version::Fmi3, false) => {
                "the FMU is in Step Mode as before the call: retry, e.g. with a smaller step"
            }
        };
        self.log(
            fmi2Discard,
            "logStatusDiscard",
            &format!(
                "{fname}: step from t = {t} s with h = {h} s discarded: {m}; lastSuccessfulTime = {} s; {advice}",
                self.layer.time
            ),
        );
        fmi2Discard
    }

    pub fn last_successful_time(&self) -> f64 {
        self.layer.last_successful_time
    }

    pub fn terminate_requested(&self) -> bool {
        self.layer.terminate_requested
    }

    // ---- FMU states -------------------------------------------------------------------

    fn snapshot(&self) -> SavedState {
        SavedState {
            layer: self.layer,
            model: self.model.clone_box(),
            serialized: None,
        }
    }

    /// fmi2GetFMUstate: `current` is what the host passed in `*FMUstate`. Returns the key.
    pub fn get_fmu_state(&mut self, current: usize) -> usize {
        let snap = self.snapshot();
        if let Some(existing) = self.saved.get_mut(&current) {
            **existing = snap;
            return current;
        }
        let b = Box::new(snap);
        let key = &*b as *const SavedState as usize;
        self.saved.insert(key, b);
        key
    }

    pub fn set_fmu_state(&mut self, fname: &str, key: usize) -> fmi2Status {
        let Some(s) = self.saved.get(&key) else {
            return self.error(&format!(
                "{fname}: {key:#x} is not an FMU state of this instance (or was freed)"
            ));
        };
        self.layer = s.layer;
        self.model = s.model.clone_box();
        fmi2OK
    }

    pub fn free_fmu_state(&mut self, fname: &str, key: usize) -> fmi2Status {
        if self.saved.remove(&key).is_none() {
            return self.error(&format!(
                "{fname}: {key:#x} is not an FMU state of this instance (or was already freed)"
            ));
        }
        fmi2OK
    }

    fn serialized(&mut self, fname: &str, key: usize) -> Result<&[u8], fmi2Status> {
        let guid = self.token;
        let Some(s) = self.saved.get_mut(&key) else {
            return Err(self.error(&format!(
                "{fname}: {key:#x} is not an FMU state of this instance"
            )));
        };
        if s.serialized.is_none() {
            let model = match s.model.save_state() {
                Ok(m) => m,
                Err(e) => {
                    let msg = format!("{fname}: cannot serialize the model state: {e}");
                    return Err(self.error(&msg));
                }
            };
            let body = SerializedState {
                layer: s.layer,
                model,
            };
            let json = match serde_json::to_vec(&body) {
                Ok(j) => j,
                Err(e) => {
                    let msg = format!("{fname}: cannot serialize the FMU state: {e}");
                    return Err(self.error(&msg));
                }
            };
            s.serialized = Some(super::blob::encode(guid, &json));
        }
        // Just filled above.
        Ok(self
            .saved
            .get(&key)
            .and_then(|s| s.serialized.as_deref())
            .unwrap_or_default())
    }

    pub fn serialized_size(&mut self, fname: &str, key: usize) -> Result<usize, fmi2Status> {
        self.serialized(fname, key).map(<[u8]>::len)
    }

    pub fn serialize(&mut self, fname: &str, key: usize, out: &mut [u8]) -> fmi2Status {
        let bytes = match self.serialized(fname, key) {
            Ok(b) => b.to_vec(),
            Err(s) => return s,
        };
        if out.len() != bytes.len() {
            return self.error(&format!(
                "{fname}: buffer size {} differs from the serialized size {}",
                out.len(),
                bytes.len()
            ));
        }
        out.copy_from_slice(&bytes);
        fmi2OK
    }

    /// Parse and validate a serialized FMU state: header and checksum ([`super::blob`]), then
    /// every value by the rules the setters apply. Nothing is kept unless all of it passes.
    fn parse_state(&self, bytes: &[u8]) -> Result<SavedState, String> {
        let blob = super::blob::decode(bytes)?;
        if blob.guid != self.token {
            let what = match self.version {
                Version::Fmi2 => "GUID",
                Version::Fmi3 => "instantiationToken",
            };
            return Err(format!(
                "header field 'guid': the state belongs to {what} {} but this instance is {} ({})",
                blob.guid, self.token, self.desc.model_identifier
            ));
        }
        let body: SerializedState = serde_json::from_slice(blob.payload)
            .map_err(|e| format!("payload is not a state of this build: {e}"))?;
        validate_layer(&body.layer)?;
        let mut model = (self.desc.create)();
        model
            .load_state(body.model)
            .map_err(|e| format!("field 'model': {e}"))?;
        let st = body.layer.state;
        let initialized = (st != ERROR).then_some(st & (INSTANTIATED | INIT_MODE) == 0);
        self.validate_model_values(model.as_ref())?;
        model
            .validate_state(initialized)
            .map_err(|e| format!("field 'model': {e}"))?;
        Ok(SavedState {
            layer: body.layer,
            model,
            serialized: Some(bytes.to_vec()),
        })
    }

    /// Every variable of a restored model read back and checked as the setters and a step
    /// would: inputs and parameters finite and inside their declared range, outputs finite.
    fn validate_model_values(&self, model: &dyn Model) -> Result<(), String> {
        for v in self.desc.variables {
            let x = match v.ty {
                VarType::Real => model.get_real(v.vr),
                VarType::Integer | VarType::Enumeration => model.get_integer(v.vr).map(f64::from),
                VarType::Boolean => model.get_boolean(v.vr).map(|_| 0.0),
                VarType::String => continue,
            }
            .map_err(|e| format!("field 'model.{}': {e}", v.name))?;
            let ranged = matches!(v.causality, Causality::Input | Causality::Parameter);
            if !x.is_finite() || (ranged && !v.allows(x)) {
                return Err(format!(
                    "field 'model.{}' = {x} rejected: allowed range {} ({:?})",
                    v.name,
                    if ranged {
                        v.range_text()
                    } else {
                        "any finite value".into()
                    },
                    v.causality
                ));
            }
        }
        Ok(())
    }

    /// fmi2DeSerializeFMUstate: returns the key of the (new or overwritten) state.
    pub fn deserialize(
        &mut self,
        fname: &str,
        bytes: &[u8],
        current: usize,
    ) -> Result<usize, fmi2Status> {
        let s = self
            .parse_state(bytes)
            .map_err(|e| self.error(&format!("{fname}: {e}")))?;
        if let Some(existing) = self.saved.get_mut(&current) {
            **existing = s;
            return Ok(current);
        }
        let b = Box::new(s);
        let key = &*b as *const SavedState as usize;
        self.saved.insert(key, b);
        Ok(key)
    }
}

/// The layer's part of a restored state: a machine state the FMU can be in, and times the
/// setters and fmi2DoStep could have produced. Errors name the field.
fn validate_layer(l: &LayerSnapshot) -> Result<(), String> {
    let st = l.state;
    if st.count_ones() != 1 || st & MASK_FMU_STATE == 0 {
        return Err(format!(
            "field 'layer.state' = {st:#x} is not a state an FMU state can be saved in (one of Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error)"
        ));
    }
    let (t0, t, lst) = (l.start_time, l.time, l.last_successful_time);
    if !t0.is_finite() {
        return Err(format!("field 'layer.start_time' = {t0} must be finite"));
    }
    if !t.is_finite() || t < t0 {
        return Err(format!(
            "field 'layer.time' = {t} must be finite and >= start_time {t0}"
        ));
    }
    // Every transition sets both to the time reached (a discard does not advance either).
    if lst != t {
        return Err(format!(
            "field 'layer.last_successful_time' = {lst} must equal time {t} (the time reached by the last successful step)"
        ));
    }
    if let Some(stop) = l.stop_time {
        if !stop.is_finite() || stop < t0 || t > stop + comm_point_tolerance(stop, 0.0) {
            return Err(format!(
                "field 'layer.stop_time' = {stop} must be finite, >= start_time {t0} and >= time {t}"
            ));
        }
    }
    let before_init = st & (INSTANTIATED | INIT_MODE) != 0;
    if before_init && (t != t0 || lst != t0) {
        return Err(format!(
            "field 'layer.time' = {t} / 'layer.last_successful_time' = {lst}: in state {} both must equal start_time {t0}",
            state_name(st)
        ));
    }
    if before_init && l.terminate_requested {
        return Err(format!(
            "field 'layer.terminate_requested' is true in state {}, before any step",
            state_name(st)
        ));
    }
    Ok(())
}
