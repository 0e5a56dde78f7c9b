//! A small FMI 3.0 Co-Simulation importer, the counterpart of `crate::fmi2::import` for our
//! own master and tests: unzip a `.fmu`, `dlopen` its `binaries/x86_64-linux/<id>.so`
//! (RTLD_LOCAL), check that it exports every FMI 3.0 function ([`super::FMI3_FUNCTIONS`]),
//! and drive one instance through [`Fmu3Slave`], by variable name from the FMU's own
//! modelDescription.xml. Messages the FMU logs are collected and attached to errors.

use std::collections::HashMap;
use std::ffi::{CStr, CString, c_void};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::types::*;
use crate::fmi2::import::{ImportError, Library, err, fresh_unzip_dir, unzip_model_description};

/// The FMI 3.0 type of a variable, as its element names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi3Type {
    Float64,
    Int32,
    Boolean,
    /// Read and written with fmi3Get/SetInt64.
    Enumeration,
    /// A structural parameter (set in Configuration Mode).
    UInt64,
    /// Any type these FMUs do not declare.
    Other,
}

/// A variable of the FMU's modelDescription.xml.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable3 {
    pub name: String,
    pub vr: u32,
    pub ty: Fmi3Type,
    pub causality: String,
    /// The value references of the structural parameters its Dimension elements name
    /// (empty: a scalar).
    pub dimensions: Vec<u32>,
}

/// What the importer reads from an FMI 3.0 modelDescription.xml.
#[derive(Debug, Clone)]
pub struct Description3 {
    pub instantiation_token: String,
    pub model_identifier: String,
    pub variables: Vec<Variable3>,
    /// The CoSimulation flag `mightReturnEarlyFromDoStep`.
    pub might_return_early: bool,
}

impl Description3 {
    pub fn parse(xml: &str) -> Result<Self, ImportError> {
        let doc = roxmltree::Document::parse(xml)
            .map_err(|e| err(format!("modelDescription.xml: {e}")))?;
        let root = doc.root_element();
        if root.attribute("fmiVersion") != Some("3.0") {
            return Err(err("modelDescription.xml: fmiVersion is not 3.0"));
        }
        let token = root
            .attribute("instantiationToken")
            .ok_or_else(|| err("modelDescription.xml: no instantiationToken"))?;
        let cs = root
            .children()
            .find(|n| n.has_tag_name("CoSimulation"))
            .ok_or_else(|| err("modelDescription.xml: not a Co-Simulation FMU"))?;
        let ident = cs
            .attribute("modelIdentifier")
            .ok_or_else(|| err("modelDescription.xml: no modelIdentifier"))?;
        let mut variables = Vec::new();
        if let Some(mv) = root.children().find(|n| n.has_tag_name("ModelVariables")) {
            for v in mv.children().filter(|n| n.is_element()) {
                let name = v.attribute("name").unwrap_or_default().to_string();
                let vr = v
                    .attribute("valueReference")
                    .and_then(|x| x.parse().ok())
                    .ok_or_else(|| err(format!("variable {name}: bad valueReference")))?;
                let ty = match v.tag_name().name() {
                    "Float64" => Fmi3Type::Float64,
                    "Int32" => Fmi3Type::Int32,
                    "Boolean" => Fmi3Type::Boolean,
                    "Enumeration" => Fmi3Type::Enumeration,
                    "UInt64" => Fmi3Type::UInt64,
                    _ => Fmi3Type::Other,
                };
                let dimensions = v
                    .children()
                    .filter(|d| d.has_tag_name("Dimension"))
                    .map(|d| d.attribute("valueReference").and_then(|x| x.parse().ok()))
                    .collect::<Option<Vec<u32>>>()
                    .ok_or_else(|| {
                        err(format!(
                            "variable {name}: a Dimension without valueReference"
                        ))
                    })?;
                let causality = v.attribute("causality").unwrap_or("local").to_string();
                variables.push(Variable3 {
                    name,
                    vr,
                    ty,
                    causality,
                    dimensions,
                });
            }
        }
        Ok(Self {
            instantiation_token: token.to_string(),
            model_identifier: ident.to_string(),
            variables,
            might_return_early: cs.attribute("mightReturnEarlyFromDoStep") == Some("true"),
        })
    }
}

/// One message the FMU logged.
#[derive(Debug, Clone, PartialEq)]
pub struct Message3 {
    pub status: fmi3Status,
    pub category: String,
    pub message: String,
}

/// The logMessage callback's environment: the messages so far.
type Sink = Mutex<Vec<Message3>>;

unsafe extern "C" fn log_message(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    let text = |p: fmi3String| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the FMU passes NUL-terminated strings valid for the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is the Box<Sink> of the slave that instantiated this instance.
    let sink = unsafe { &*(env as *const Sink) };
    let m = Message3 {
        status,
        category: text(category),
        message: text(message),
    };
    sink.lock().unwrap_or_else(|e| e.into_inner()).push(m);
}

type FnInstantiate = unsafe extern "C" fn(
    fmi3String,
    fmi3String,
    fmi3String,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    *const fmi3ValueReference,
    usize,
    fmi3InstanceEnvironment,
    fmi3LogMessageCallback,
    fmi3IntermediateUpdateCallback,
) -> fmi3Instance;
type FnInstance = unsafe extern "C" fn(fmi3Instance) -> fmi3Status;
type FnFree = unsafe extern "C" fn(fmi3Instance);
type FnEnterInit = unsafe extern "C" fn(
    fmi3Instance,
    fmi3Boolean,
    fmi3Float64,
    fmi3Float64,
    fmi3Boolean,
    fmi3Float64,
) -> fmi3Status;
type FnGet<T> = unsafe extern "C" fn(
    fmi3Instance,
    *const fmi3ValueReference,
    usize,
    *mut T,
    usize,
) -> fmi3Status;
type FnSet<T> = unsafe extern "C" fn(
    fmi3Instance,
    *const fmi3ValueReference,
    usize,
    *const T,
    usize,
) -> fmi3Status;
type FnDoStep = unsafe extern "C" fn(
    fmi3Instance,
    fmi3Float64,
    fmi3Float64,
    fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Float64,
) -> fmi3Status;
type FnState = unsafe extern "C" fn(fmi3Instance, *mut fmi3FMUState) -> fmi3Status;
type FnSetState = unsafe extern "C" fn(fmi3Instance, fmi3FMUState) -> fmi3Status;
type FnStateSize = unsafe extern "C" fn(fmi3Instance, fmi3FMUState, *mut usize) -> fmi3Status;
type FnSerialize = unsafe extern "C" fn(fmi3Instance, fmi3FMUState, *mut u8, usize) -> fmi3Status;
type FnDeserialize =
    unsafe extern "C" fn(fmi3Instance, *const u8, usize, *mut fmi3FMUState) -> fmi3Status;

struct Functions {
    instantiate: FnInstantiate,
    free_instance: FnFree,
    enter_init: FnEnterInit,
    exit_init: FnInstance,
    terminate: FnInstance,
    get_float64: FnGet<f64>,
    set_float64: FnSet<f64>,
    get_int32: FnGet<i32>,
    set_int32: FnSet<i32>,
    set_int64: FnSet<i64>,
    get_uint64: FnGet<u64>,
    set_uint64: FnSet<u64>,
    enter_config: FnInstance,
    exit_config: FnInstance,
    get_boolean: FnGet<u8>,
    set_boolean: FnSet<u8>,
    do_step: FnDoStep,
    get_state: FnState,
    set_state: FnSetState,
    free_state: FnState,
    state_size: FnStateSize,
    serialize: FnSerialize,
    deserialize: FnDeserialize,
}

impl Functions {
    fn resolve(lib: &Library) -> Result<Self, ImportError> {
        for f in super::FMI3_FUNCTIONS {
            lib.sym(f)?;
        }
        macro_rules! f {
            ($ty:ty, $name:literal) => {
                // SAFETY: the symbol has the FMI 3.0 signature of its name (fmi3FunctionTypes.h),
                // which the field's type spells out.
                unsafe { std::mem::transmute::<*mut c_void, $ty>(lib.sym($name)?) }
            };
        }
        Ok(Self {
            instantiate: f!(FnInstantiate, "fmi3InstantiateCoSimulation"),
            free_instance: f!(FnFree, "fmi3FreeInstance"),
            enter_init: f!(FnEnterInit, "fmi3EnterInitializationMode"),
            exit_init: f!(FnInstance, "fmi3ExitInitializationMode"),
            terminate: f!(FnInstance, "fmi3Terminate"),
            get_float64: f!(FnGet<f64>, "fmi3GetFloat64"),
            set_float64: f!(FnSet<f64>, "fmi3SetFloat64"),
            get_int32: f!(FnGet<i32>, "fmi3GetInt32"),
            set_int32: f!(FnSet<i32>, "fmi3SetInt32"),
            set_int64: f!(FnSet<i64>, "fmi3SetInt64"),
            get_uint64: f!(FnGet<u64>, "fmi3GetUInt64"),
            set_uint64: f!(FnSet<u64>, "fmi3SetUInt64"),
            enter_config: f!(FnInstance, "fmi3EnterConfigurationMode"),
            exit_config: f!(FnInstance, "fmi3ExitConfigurationMode"),
            get_boolean: f!(FnGet<u8>, "fmi3GetBoolean"),
            set_boolean: f!(FnSet<u8>, "fmi3SetBoolean"),
            do_step: f!(FnDoStep, "fmi3DoStep"),
            get_state: f!(FnState, "fmi3GetFMUState"),
            set_state: f!(FnSetState, "fmi3SetFMUState"),
            free_state: f!(FnState, "fmi3FreeFMUState"),
            state_size: f!(FnStateSize, "fmi3SerializedFMUStateSize"),
            serialize: f!(FnSerialize, "fmi3SerializeFMUState"),
            deserialize: f!(FnDeserialize, "fmi3DeserializeFMUState"),
        })
    }
}

/// What fmi3DoStep returned besides its status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepResult {
    pub status: fmi3Status,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// One instance of an FMI 3.0 Co-Simulation FMU, loaded from a `.fmu` file.
pub struct Fmu3Slave {
    instance: fmi3Instance,
    fns: Functions,
    // Drop order: the instance is freed in Drop, then the library closed, the sink (which
    // the instance logs into) dropped, and the directory removed.
    _lib: Library,
    sink: Box<Sink>,
    dir: PathBuf,
    description: Description3,
    by_name: HashMap<String, usize>,
    time: f64,
    /// The one state slot of [`Fmu3Slave::save_state`] (null until the first save) and the
    /// communication point it was taken at.
    saved: fmi3FMUState,
    saved_time: f64,
}

// Used only through &mut self; our FMUs share no state between instances.
unsafe impl Send for Fmu3Slave {}

impl Fmu3Slave {
    /// Unzip `fmu` into a fresh temporary directory, load its binary and instantiate it;
    /// `early_return_allowed` is passed to fmi3InstantiateCoSimulation.
    pub fn load(
        fmu: &Path,
        instance_name: &str,
        early_return_allowed: bool,
    ) -> Result<Self, ImportError> {
        let dir = fresh_unzip_dir(fmu, "fmu3");
        let result = Self::load_into(fmu, &dir, instance_name, early_return_allowed);
        if result.is_err() {
            let _ = std::fs::remove_dir_all(&dir);
        }
        result
    }

    fn load_into(
        fmu: &Path,
        dir: &Path,
        instance_name: &str,
        early_return_allowed: bool,
    ) -> Result<Self, ImportError> {
        let description = Description3::parse(&unzip_model_description(fmu, dir)?)?;
        let so = dir
            .join("binaries/x86_64-linux")
            .join(format!("{}.so", description.model_identifier));
        let lib = Library::open(&so)?;
        let fns = Functions::resolve(&lib)?;
        let sink: Box<Sink> = Box::new(Mutex::new(Vec::new()));
        let name = CString::new(instance_name).map_err(|_| err("instance name contains NUL"))?;
        let token = CString::new(description.instantiation_token.as_str())
            .map_err(|_| err("instantiationToken contains NUL"))?;
        let resources = CString::new(format!("{}/", dir.join("resources").display()))
            .map_err(|_| err("path contains NUL"))?;
        // SAFETY: valid strings for the call; the sink outlives the instance (field order).
        let instance = unsafe {
            (fns.instantiate)(
                name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                fmi3False,
                fmi3False,
                fmi3False,
                u8::from(early_return_allowed),
                std::ptr::null(),
                0,
                &*sink as *const Sink as fmi3InstanceEnvironment,
                Some(log_message),
                None,
            )
        };
        let by_name = description
            .variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.clone(), i))
            .collect();
        let mut slave = Self {
            instance,
            fns,
            _lib: lib,
            sink,
            dir: dir.to_path_buf(),
            description,
            by_name,
            time: 0.0,
            saved: std::ptr::null_mut(),
            saved_time: 0.0,
        };
        if instance.is_null() {
            let m = slave.drain_text();
            return Err(err(format!(
                "fmi3InstantiateCoSimulation returned NULL: {m}"
            )));
        }
        Ok(slave)
    }

    pub fn description(&self) -> &Description3 {
        &self.description
    }

    /// Messages the FMU logged since the last call.
    pub fn take_messages(&mut self) -> Vec<Message3> {
        std::mem::take(&mut *self.sink.lock().unwrap_or_else(|e| e.into_inner()))
    }

    fn drain_text(&mut self) -> String {
        let m: Vec<String> = self
            .take_messages()
            .into_iter()
            .map(|m| m.message)
            .collect();
        m.join("; ")
    }

    fn check(&mut self, what: &str, s: fmi3Status) -> Result<fmi3Status, ImportError> {
        if s == fmi3OK || s == 1 {
            return Ok(s);
        }
        let m = self.drain_text();
        Err(ImportError {
            status: Some(s),
            message: if m.is_empty() {
                format!("{what} failed")
            } else {
                format!("{what} failed: {m}")
            },
        })
    }

    pub fn variable(&self, name: &str) -> Result<&Variable3, ImportError> {
        self.by_name
            .get(name)
            .map(|&i| &self.description.variables[i])
            .ok_or_else(|| {
                err(format!(
                    "{} has no variable '{name}'",
                    self.description.model_identifier
                ))
            })
    }

    fn typed_vr(&self, name: &str, ty: Fmi3Type) -> Result<u32, ImportError> {
        let v = self.variable(name)?;
        if v.ty != ty {
            return Err(err(format!("variable '{name}' is {:?}, not {ty:?}", v.ty)));
        }
        Ok(v.vr)
    }

    /// fmi3EnterInitializationMode at `start` (no tolerance), with `stop` if given.
    pub fn enter_initialization_mode(
        &mut self,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), ImportError> {
        // SAFETY: live instance.
        let s = unsafe {
            (self.fns.enter_init)(
                self.instance,
                fmi3False,
                0.0,
                start,
                u8::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi3EnterInitializationMode", s)?;
        // only once the FMU took it: a refused call leaves the instance at its time
        self.time = start;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), ImportError> {
        // SAFETY: live instance.
        let s = unsafe { (self.fns.exit_init)(self.instance) };
        self.check("fmi3ExitInitializationMode", s).map(drop)
    }

    pub fn terminate(&mut self) -> Result<(), ImportError> {
        // SAFETY: live instance.
        let s = unsafe { (self.fns.terminate)(self.instance) };
        self.check("fmi3Terminate", s).map(drop)
    }

    /// One step of `h` from the current time. OK/Warning: the time advances (to the end of
    /// the step, or to `lastSuccessfulTime` on an early return). Discard is a result too
    /// (`status` 2), and the time stays, as the FMU's own; Error and Fatal are an `Err`.
    pub fn do_step(&mut self, h: f64) -> Result<StepResult, ImportError> {
        let (mut ev, mut term, mut early, mut last) = (0u8, 0u8, 0u8, f64::NAN);
        // SAFETY: live instance; the out-pointers are locals.
        let s = unsafe {
            (self.fns.do_step)(
                self.instance,
                self.time,
                h,
                fmi3True,
                &mut ev,
                &mut term,
                &mut early,
                &mut last,
            )
        };
        let r = StepResult {
            status: s,
            terminate_simulation: term != 0,
            early_return: early != 0,
            last_successful_time: last,
        };
        if s == 2 {
            return Ok(r);
        }
        self.check("fmi3DoStep", s)?;
        self.time = if r.early_return { last } else { self.time + h };
        Ok(r)
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn set_float64s(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ImportError> {
        if vrs.len() != values.len() {
            return Err(err("set_float64s: vrs and values differ in length"));
        }
        // SAFETY: live instance; both arrays hold vrs.len() elements.
        let s = unsafe {
            (self.fns.set_float64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                vrs.len(),
            )
        };
        self.check("fmi3SetFloat64", s).map(drop)
    }

    pub fn get_float64s(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ImportError> {
        if vrs.len() != out.len() {
            return Err(err("get_float64s: vrs and out differ in length"));
        }
        // SAFETY: live instance; both arrays hold vrs.len() elements.
        let s = unsafe {
            (self.fns.get_float64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                vrs.len(),
            )
        };
        self.check("fmi3GetFloat64", s).map(drop)
    }

    pub fn get_float64(&mut self, name: &str) -> Result<f64, ImportError> {
        let vr = self.typed_vr(name, Fmi3Type::Float64)?;
        let mut v = [0.0];
        self.get_float64s(&[vr], &mut v)?;
        Ok(v[0])
    }

    pub fn set_float64(&mut self, name: &str, value: f64) -> Result<(), ImportError> {
        let vr = self.typed_vr(name, Fmi3Type::Float64)?;
        self.set_float64s(&[vr], &[value])
    }

    /// A Float64 array: as many values as its structural parameter says now.
    pub fn get_float64_array(&mut self, name: &str) -> Result<Vec<f64>, ImportError> {
        let v = self.variable(name)?.clone();
        if v.ty != Fmi3Type::Float64 || v.dimensions.len() != 1 {
            return Err(err(format!(
                "variable '{name}' is not a Float64 array of one dimension"
            )));
        }
        let n = self.get_uint64s(&v.dimensions)?[0] as usize;
        let mut out = vec![f64::NAN; n];
        // SAFETY: live instance; one value reference, `out` holds n elements.
        let s = unsafe { (self.fns.get_float64)(self.instance, &v.vr, 1, out.as_mut_ptr(), n) };
        self.check("fmi3GetFloat64", s)?;
        Ok(out)
    }

    fn get_uint64s(&mut self, vrs: &[u32]) -> Result<Vec<u64>, ImportError> {
        let mut out = vec![0u64; vrs.len()];
        // SAFETY: live instance; both arrays hold vrs.len() elements.
        let s = unsafe {
            (self.fns.get_uint64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                vrs.len(),
            )
        };
        self.check("fmi3GetUInt64", s)?;
        Ok(out)
    }

    /// A structural parameter (UInt64).
    pub fn get_uint64(&mut self, name: &str) -> Result<u64, ImportError> {
        let vr = self.typed_vr(name, Fmi3Type::UInt64)?;
        Ok(self.get_uint64s(&[vr])?[0])
    }

    /// Set a structural parameter: fmi3EnterConfigurationMode, fmi3SetUInt64,
    /// fmi3ExitConfigurationMode (from Instantiated, before fmi3EnterInitializationMode).
    pub fn set_structural(&mut self, name: &str, value: u64) -> Result<(), ImportError> {
        let vr = self.typed_vr(name, Fmi3Type::UInt64)?;
        // SAFETY: live instance.
        let s = unsafe { (self.fns.enter_config)(self.instance) };
        self.check("fmi3EnterConfigurationMode", s)?;
        // SAFETY: live instance; one element each.
        let s = unsafe { (self.fns.set_uint64)(self.instance, &vr, 1, &value, 1) };
        let set = self.check("fmi3SetUInt64", s);
        // SAFETY: live instance.
        let s = unsafe { (self.fns.exit_config)(self.instance) };
        set?;
        self.check("fmi3ExitConfigurationMode", s).map(drop)
    }

    pub fn get_int32(&mut self, name: &str) -> Result<i32, ImportError> {
        let vr = self.typed_vr(name, Fmi3Type::Int32)?;
        let mut v = [0];
        // SAFETY: live instance; one element each.
        let s = unsafe { (self.fns.get_int32)(self.instance, &vr, 1, v.as_mut_ptr(), 1) };
        self.check("fmi3GetInt32", s)?;
        Ok(v[0])
    }

    pub fn set_int32(&mut self, name: &str, value: i32) -> Result<(), ImportError> {
        let vr = self.typed_vr(name, Fmi3Type::Int32)?;
        // SAFETY: live instance; one element each.
        let s = unsafe { (self.fns.set_int32)(self.instance, &vr, 1, &value, 1) };
        self.check("fmi3SetInt32", s).map(drop)
    }

    /// Set an Enumeration (fmi3SetInt64).
    pub fn set_enumeration(&mut self, name: &str, value: i64) -> Result<(), ImportError> {
        let vr = self.typed_vr(name, Fmi3Type::Enumeration)?;
        // SAFETY: live instance; one element each.
        let s = unsafe { (self.fns.set_int64)(self.instance, &vr, 1, &value, 1) };
        self.check("fmi3SetInt64", s).map(drop)
    }

    pub fn get_boolean(&mut self, name: &str) -> Result<bool, ImportError> {
        let vr = self.typed_vr(name, Fmi3Type::Boolean)?;
        let mut v = [0u8];
        // SAFETY: live instance; one element each.
        let s = unsafe { (self.fns.get_boolean)(self.instance, &vr, 1, v.as_mut_ptr(), 1) };
        self.check("fmi3GetBoolean", s)?;
        Ok(v[0] != 0)
    }

    pub fn set_boolean(&mut self, name: &str, value: bool) -> Result<(), ImportError> {
        let vr = self.typed_vr(name, Fmi3Type::Boolean)?;
        let v = u8::from(value);
        // SAFETY: live instance; one element each.
        let s = unsafe { (self.fns.set_boolean)(self.instance, &vr, 1, &v, 1) };
        self.check("fmi3SetBoolean", s).map(drop)
    }

    /// Save the instance's state and communication point in its one slot, overwriting the
    /// last save (the master's rollback, as `Fmu2Slave::save_state`).
    pub fn save_state(&mut self) -> Result<(), ImportError> {
        // SAFETY: live instance; `saved` is null or a state this instance got from the FMU,
        // which fmi3GetFMUState then updates in place.
        let s = unsafe { (self.fns.get_state)(self.instance, &mut self.saved) };
        self.check("fmi3GetFMUState", s)?;
        self.saved_time = self.time;
        Ok(())
    }

    /// Go back to the last [`Self::save_state`].
    pub fn restore_state(&mut self) -> Result<(), ImportError> {
        if self.saved.is_null() {
            return Err(err("no saved FMU state to restore"));
        }
        // SAFETY: live instance and a state it returned.
        let s = unsafe { (self.fns.set_state)(self.instance, self.saved) };
        self.check("fmi3SetFMUState", s)?;
        self.time = self.saved_time;
        Ok(())
    }

    /// fmi3GetFMUState into a new state (the FMU owns it until [`Fmu3Slave::free_state`]).
    pub fn get_state(&mut self) -> Result<FmuState3, ImportError> {
        let mut st: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: live instance; a NULL state asks for a new one.
        let s = unsafe { (self.fns.get_state)(self.instance, &mut st) };
        self.check("fmi3GetFMUState", s)?;
        Ok(FmuState3(st))
    }

    /// fmi3SetFMUState; the time follows the restored state.
    pub fn set_state(&mut self, st: &FmuState3, time: f64) -> Result<(), ImportError> {
        // SAFETY: live instance; the state came from this instance.
        let s = unsafe { (self.fns.set_state)(self.instance, st.0) };
        self.check("fmi3SetFMUState", s)?;
        self.time = time;
        Ok(())
    }

    pub fn free_state(&mut self, mut st: FmuState3) -> Result<(), ImportError> {
        // SAFETY: live instance; the state came from this instance.
        let s = unsafe { (self.fns.free_state)(self.instance, &mut st.0) };
        self.check("fmi3FreeFMUState", s).map(drop)
    }

    /// fmi3SerializedFMUStateSize + fmi3SerializeFMUState.
    pub fn serialize(&mut self, st: &FmuState3) -> Result<Vec<u8>, ImportError> {
        let mut n = 0usize;
        // SAFETY: live instance; valid out pointer.
        let s = unsafe { (self.fns.state_size)(self.instance, st.0, &mut n) };
        self.check("fmi3SerializedFMUStateSize", s)?;
        let mut buf = vec![0u8; n];
        // SAFETY: buf holds n bytes.
        let s = unsafe { (self.fns.serialize)(self.instance, st.0, buf.as_mut_ptr(), n) };
        self.check("fmi3SerializeFMUState", s)?;
        Ok(buf)
    }

    /// fmi3DeserializeFMUState into a new state.
    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<FmuState3, ImportError> {
        let mut st: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: bytes holds bytes.len() bytes; a NULL state asks for a new one.
        let s =
            unsafe { (self.fns.deserialize)(self.instance, bytes.as_ptr(), bytes.len(), &mut st) };
        self.check("fmi3DeserializeFMUState", s)?;
        Ok(FmuState3(st))
    }
}

/// An FMU state handed out by the FMU (an opaque key of its own).
pub struct FmuState3(fmi3FMUState);

impl Drop for Fmu3Slave {
    fn drop(&mut self) {
        if !self.instance.is_null() {
            if !self.saved.is_null() {
                // SAFETY: live instance and the state it returned, freed once.
                unsafe { (self.fns.free_state)(self.instance, &mut self.saved) };
            }
            // SAFETY: live instance, freed once.
            unsafe { (self.fns.free_instance)(self.instance) };
            self.instance = std::ptr::null_mut();
        }
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}
