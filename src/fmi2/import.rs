//! A small safe FMI 2.0 Co-Simulation importer, used by our own co-simulation master and the
//! benchmark: unzip a `.fmu`, `dlopen` its `binaries/linux64/<modelIdentifier>.so`
//! (RTLD_LOCAL: two FMUs carrying the same binary from two paths get two independent
//! copies), resolve the fmi2 functions, and drive one instance through [`Fmu2Slave`].
//!
//! Variables are looked up by name in the FMU's own `modelDescription.xml`. Messages the FMU
//! logs are collected and attached to errors ([`ImportError::message`]) and available through
//! [`Fmu2Slave::take_messages`].

use std::collections::HashMap;
#[cfg(unix)]
use std::ffi::CStr;
use std::ffi::{CString, c_void};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::logger::LogSink;
use super::model::VarType;
use super::types::*;

/// An import or call failure: the FMI status (if a call returned one) and a message that
/// includes what the FMU logged.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportError {
    pub status: Option<fmi2Status>,
    pub message: String,
}

impl std::fmt::Display for ImportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.status {
            Some(s) => write!(f, "{} ({})", self.message, status_name(s)),
            None => f.write_str(&self.message),
        }
    }
}
impl std::error::Error for ImportError {}

pub(crate) fn err(msg: impl Into<String>) -> ImportError {
    ImportError {
        status: None,
        message: msg.into(),
    }
}

/// One message logged by the FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct LogMessage {
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// A variable of the FMU's modelDescription.xml.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedVariable {
    pub name: String,
    pub vr: u32,
    pub ty: VarType,
    pub causality: String,
}

/// What the importer reads from modelDescription.xml.
#[derive(Debug, Clone)]
pub struct ImportedDescription {
    pub guid: String,
    pub model_identifier: String,
    pub variables: Vec<ImportedVariable>,
}

impl ImportedDescription {
    pub fn parse(xml: &str) -> Result<Self, ImportError> {
        let doc = roxmltree::Document::parse(xml)
            .map_err(|e| err(format!("modelDescription.xml: {e}")))?;
        let root = doc.root_element();
        if root.attribute("fmiVersion") != Some("2.0") {
            return Err(err("modelDescription.xml: fmiVersion is not 2.0"));
        }
        let guid = root
            .attribute("guid")
            .ok_or_else(|| err("modelDescription.xml: no guid"))?
            .to_string();
        let cs = root
            .children()
            .find(|n| n.has_tag_name("CoSimulation"))
            .ok_or_else(|| err("modelDescription.xml: not a Co-Simulation FMU"))?;
        let model_identifier = cs
            .attribute("modelIdentifier")
            .ok_or_else(|| err("modelDescription.xml: no modelIdentifier"))?
            .to_string();
        let mut variables = Vec::new();
        if let Some(mv) = root.children().find(|n| n.has_tag_name("ModelVariables")) {
            for sv in mv.children().filter(|n| n.has_tag_name("ScalarVariable")) {
                let name = sv.attribute("name").unwrap_or_default().to_string();
                let vr = sv
                    .attribute("valueReference")
                    .and_then(|v| v.parse().ok())
                    .ok_or_else(|| err(format!("variable {name}: bad valueReference")))?;
                let ty = match sv
                    .children()
                    .find(|n| n.is_element())
                    .map(|n| n.tag_name().name())
                {
                    Some("Real") => VarType::Real,
                    Some("Integer") | Some("Enumeration") => VarType::Integer,
                    Some("Boolean") => VarType::Boolean,
                    _ => VarType::String,
                };
                let causality = sv.attribute("causality").unwrap_or("local").to_string();
                variables.push(ImportedVariable {
                    name,
                    vr,
                    ty,
                    causality,
                });
            }
        }
        Ok(Self {
            guid,
            model_identifier,
            variables,
        })
    }
}

type FnInstantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
type FnComponent = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
type FnFree = unsafe extern "C" fn(fmi2Component);
type FnSetup = unsafe extern "C" fn(
    fmi2Component,
    fmi2Boolean,
    fmi2Real,
    fmi2Real,
    fmi2Boolean,
    fmi2Real,
) -> fmi2Status;
type FnGetReal = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Real,
) -> fmi2Status;
type FnSetReal = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Real,
) -> fmi2Status;
type FnGetInt = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Integer,
) -> fmi2Status;
type FnSetInt = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
) -> fmi2Status;
type FnDoStep = unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
type FnRealStatus =
    unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status;
type FnGetState = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
type FnSetState = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status;

/// fmi2GetFMUstate, fmi2SetFMUstate and fmi2FreeFMUstate, where the FMU exports all three.
#[derive(Clone, Copy)]
struct StateFunctions {
    get: FnGetState,
    set: FnSetState,
    free: FnGetState,
}

/// Every function of the FMI 2.0 common + Co-Simulation API; a conforming FMU exports all.
pub const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

struct Functions {
    instantiate: FnInstantiate,
    free_instance: FnFree,
    setup_experiment: FnSetup,
    enter_init: FnComponent,
    exit_init: FnComponent,
    terminate: FnComponent,
    reset: FnComponent,
    get_real: FnGetReal,
    set_real: FnSetReal,
    get_integer: FnGetInt,
    get_boolean: FnGetInt,
    set_integer: FnSetInt,
    set_boolean: FnSetInt,
    do_step: FnDoStep,
    get_real_status: FnRealStatus,
    state: Option<StateFunctions>,
}

/// A dlopen'ed shared library, closed on drop.
pub(crate) struct Library(*mut c_void);

#[cfg(unix)]
impl Library {
    pub(crate) fn open(path: &Path) -> Result<Self, ImportError> {
        let c = CString::new(path.as_os_str().as_encoded_bytes())
            .map_err(|_| err("library path contains NUL"))?;
        // SAFETY: valid C string; RTLD_LOCAL keeps the FMU's symbols out of the global scope.
        let h = unsafe { libc::dlopen(c.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if h.is_null() {
            return Err(err(format!("dlopen {}: {}", path.display(), dlerror())));
        }
        Ok(Self(h))
    }

    pub(crate) fn sym(&self, name: &str) -> Result<*mut c_void, ImportError> {
        let c = CString::new(name).map_err(|_| err("symbol contains NUL"))?;
        // SAFETY: valid handle and C string.
        let p = unsafe { libc::dlsym(self.0, c.as_ptr()) };
        if p.is_null() {
            Err(err(format!("the FMU binary does not export {name}")))
        } else {
            Ok(p)
        }
    }
}

#[cfg(unix)]
impl Drop for Library {
    fn drop(&mut self) {
        // SAFETY: handle from dlopen, closed once.
        unsafe { libc::dlclose(self.0) };
    }
}

// The win64 build of this crate is the FMU binary (issue 14); the importer, a host-side tool
// for our master and tests, loads FMU binaries on linux only and says so on Windows.
#[cfg(windows)]
impl Library {
    pub(crate) fn open(path: &Path) -> Result<Self, ImportError> {
        Err(err(format!(
            "{}: this importer loads FMU binaries on linux only",
            path.display()
        )))
    }

    pub(crate) fn sym(&self, name: &str) -> Result<*mut c_void, ImportError> {
        Err(err(format!("{name}: no library loaded ({:p})", self.0)))
    }
}

#[cfg(unix)]
fn dlerror() -> String {
    // SAFETY: dlerror returns NULL or a valid C string.
    let e = unsafe { libc::dlerror() };
    if e.is_null() {
        "unknown error".into()
    } else {
        // SAFETY: non-NULL C string from dlerror.
        unsafe { CStr::from_ptr(e) }.to_string_lossy().into_owned()
    }
}

static UNZIP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh temporary directory for one unzipped FMU (`sealdrag-<kind>-<pid>-<n>-<stem>`): each
/// load gets its own, so instances of one FMU never share a binary's copy.
pub(crate) fn fresh_unzip_dir(fmu: &Path, kind: &str) -> PathBuf {
    let n = UNZIP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let stem = fmu.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
    std::env::temp_dir().join(format!("sealdrag-{kind}-{}-{n}-{stem}", std::process::id()))
}

/// Unzip `fmu` into `dir` and read its modelDescription.xml.
pub(crate) fn unzip_model_description(fmu: &Path, dir: &Path) -> Result<String, ImportError> {
    let file = std::fs::File::open(fmu).map_err(|e| err(format!("{}: {e}", fmu.display())))?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| err(format!("{}: not a zip: {e}", fmu.display())))?;
    zip.extract(dir)
        .map_err(|e| err(format!("unzip {}: {e}", fmu.display())))?;
    std::fs::read_to_string(dir.join("modelDescription.xml"))
        .map_err(|e| err(format!("{}: modelDescription.xml: {e}", fmu.display())))
}

/// A Co-Simulation FMU unzipped into its own temporary directory with its binary loaded:
/// instances made from it ([`Fmu2Slave::instantiate`]) share the one copy, so a sweep loads
/// an FMU once and instantiates it per run (as fmpy's parameter variation reuses a loaded
/// FMU). The directory is removed and the library closed when the last instance is dropped.
pub struct LoadedFmu2 {
    fns: Functions,
    // Field order matters for drop: the library is closed, then `dir` (removed in Drop).
    _lib: Library,
    dir: PathBuf,
    description: ImportedDescription,
    by_name: HashMap<String, usize>,
}

// The loaded library and its function table are read-only after loading; an instance is
// used through &mut self of its own `Fmu2Slave`, and our FMUs share no state between
// instances, so a loaded FMU may be shared between threads.
unsafe impl Send for LoadedFmu2 {}
unsafe impl Sync for LoadedFmu2 {}

impl Drop for LoadedFmu2 {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

impl LoadedFmu2 {
    /// Unzip `fmu` into a fresh temporary directory and load its binary.
    pub fn load(fmu: &Path) -> Result<std::sync::Arc<Self>, ImportError> {
        let dir = fresh_unzip_dir(fmu, "fmu");
        let result = Self::load_into(fmu, &dir);
        if result.is_err() {
            let _ = std::fs::remove_dir_all(&dir);
        }
        result.map(std::sync::Arc::new)
    }

    pub fn description(&self) -> &ImportedDescription {
        &self.description
    }

    /// The directory the FMU is unzipped into (its `resources/` are there): removed when the
    /// last instance and handle are dropped.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn load_into(fmu: &Path, dir: &Path) -> Result<Self, ImportError> {
        let description = ImportedDescription::parse(&unzip_model_description(fmu, dir)?)?;
        let so = dir
            .join("binaries/linux64")
            .join(format!("{}.so", description.model_identifier));
        let lib = Library::open(&so)?;
        for f in FMI2_CS_FUNCTIONS {
            lib.sym(f)?;
        }
        // SAFETY: each symbol has the FMI 2.0 signature of its name (checked present above).
        let fns = unsafe {
            Functions {
                instantiate: std::mem::transmute::<*mut c_void, FnInstantiate>(
                    lib.sym("fmi2Instantiate")?,
                ),
                free_instance: std::mem::transmute::<*mut c_void, FnFree>(
                    lib.sym("fmi2FreeInstance")?,
                ),
                setup_experiment: std::mem::transmute::<*mut c_void, FnSetup>(
                    lib.sym("fmi2SetupExperiment")?,
                ),
                enter_init: std::mem::transmute::<*mut c_void, FnComponent>(
                    lib.sym("fmi2EnterInitializationMode")?,
                ),
                exit_init: std::mem::transmute::<*mut c_void, FnComponent>(
                    lib.sym("fmi2ExitInitializationMode")?,
                ),
                terminate: std::mem::transmute::<*mut c_void, FnComponent>(
                    lib.sym("fmi2Terminate")?,
                ),
                reset: std::mem::transmute::<*mut c_void, FnComponent>(lib.sym("fmi2Reset")?),
                get_real: std::mem::transmute::<*mut c_void, FnGetReal>(lib.sym("fmi2GetReal")?),
                set_real: std::mem::transmute::<*mut c_void, FnSetReal>(lib.sym("fmi2SetReal")?),
                get_integer: std::mem::transmute::<*mut c_void, FnGetInt>(
                    lib.sym("fmi2GetInteger")?,
                ),
                get_boolean: std::mem::transmute::<*mut c_void, FnGetInt>(
                    lib.sym("fmi2GetBoolean")?,
                ),
                set_integer: std::mem::transmute::<*mut c_void, FnSetInt>(
                    lib.sym("fmi2SetInteger")?,
                ),
                set_boolean: std::mem::transmute::<*mut c_void, FnSetInt>(
                    lib.sym("fmi2SetBoolean")?,
                ),
                do_step: std::mem::transmute::<*mut c_void, FnDoStep>(lib.sym("fmi2DoStep")?),
                get_real_status: std::mem::transmute::<*mut c_void, FnRealStatus>(
                    lib.sym("fmi2GetRealStatus")?,
                ),
                state: match (
                    lib.sym("fmi2GetFMUstate"),
                    lib.sym("fmi2SetFMUstate"),
                    lib.sym("fmi2FreeFMUstate"),
                ) {
                    (Ok(g), Ok(st), Ok(f)) => Some(StateFunctions {
                        get: std::mem::transmute::<*mut c_void, FnGetState>(g),
                        set: std::mem::transmute::<*mut c_void, FnSetState>(st),
                        free: std::mem::transmute::<*mut c_void, FnGetState>(f),
                    }),
                    _ => None,
                },
            }
        };
        let by_name = description
            .variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.clone(), i))
            .collect();
        Ok(Self {
            fns,
            _lib: lib,
            dir: dir.to_path_buf(),
            description,
            by_name,
        })
    }
}

/// One instance of a Co-Simulation FMU.
pub struct Fmu2Slave {
    component: fmi2Component,
    // Dropped after the instance is freed in Drop: the library outlives its instances.
    unit: std::sync::Arc<LoadedFmu2>,
    log: LogSink,
    time: f64,
    /// The one saved state ([`Self::save_state`]) and the communication point it was saved
    /// at; null when none is held.
    saved: fmi2FMUstate,
    saved_time: f64,
}

// The instance is only ever used through &mut self, and our FMUs share no state between
// instances, so moving a slave to another thread is fine.
unsafe impl Send for Fmu2Slave {}

impl Fmu2Slave {
    /// Unzip `fmu` into a fresh temporary directory, load its binary and instantiate it.
    pub fn load(fmu: &Path, instance_name: &str) -> Result<Self, ImportError> {
        Self::instantiate(&LoadedFmu2::load(fmu)?, instance_name)
    }

    /// A new instance of an FMU loaded before.
    pub fn instantiate(
        unit: &std::sync::Arc<LoadedFmu2>,
        instance_name: &str,
    ) -> Result<Self, ImportError> {
        let (fns, description, dir) = (&unit.fns, &unit.description, &unit.dir);
        let log = LogSink::new();
        let callbacks = log.callbacks();
        let name = CString::new(instance_name).map_err(|_| err("instance name contains NUL"))?;
        let guid = CString::new(description.guid.as_str()).map_err(|_| err("GUID contains NUL"))?;
        let resources = CString::new(format!("file://{}", dir.join("resources").display()))
            .map_err(|_| err("path contains NUL"))?;
        // SAFETY: all strings are valid for the call; callbacks are copied by the FMU.
        let component = unsafe {
            (fns.instantiate)(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                &callbacks,
                fmi2False,
                fmi2False,
            )
        };
        let mut slave = Self {
            component,
            unit: unit.clone(),
            log,
            time: 0.0,
            saved: std::ptr::null_mut(),
            saved_time: 0.0,
        };
        if component.is_null() {
            let m = slave.drain_text();
            slave.component = std::ptr::null_mut();
            return Err(err(format!("fmi2Instantiate returned NULL: {m}")));
        }
        Ok(slave)
    }

    pub fn description(&self) -> &ImportedDescription {
        &self.unit.description
    }

    /// Messages the FMU logged since the last call.
    pub fn take_messages(&mut self) -> Vec<LogMessage> {
        self.log
            .take()
            .into_iter()
            .map(|m| LogMessage {
                status: m.status,
                message: m.unescaped(),
                category: m.category.unwrap_or_default(),
            })
            .collect()
    }

    fn drain_text(&mut self) -> String {
        self.take_messages()
            .into_iter()
            .map(|m| m.message)
            .collect::<Vec<_>>()
            .join("; ")
    }

    fn check(&mut self, what: &str, s: fmi2Status) -> Result<fmi2Status, ImportError> {
        if s == fmi2OK || s == fmi2Warning {
            Ok(s)
        } else {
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
    }

    /// Value reference and type of a variable by name.
    pub fn variable(&self, name: &str) -> Result<&ImportedVariable, ImportError> {
        self.unit
            .by_name
            .get(name)
            .map(|&i| &self.unit.description.variables[i])
            .ok_or_else(|| {
                err(format!(
                    "{} has no variable '{name}'",
                    self.unit.description.model_identifier
                ))
            })
    }

    pub fn vr(&self, name: &str) -> Result<u32, ImportError> {
        self.variable(name).map(|v| v.vr)
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), ImportError> {
        // SAFETY: live component from fmi2Instantiate.
        let s = unsafe {
            (self.unit.fns.setup_experiment)(
                self.component,
                fmi2False,
                0.0,
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        };
        self.time = start;
        self.check("fmi2SetupExperiment", s).map(drop)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), ImportError> {
        // SAFETY: live component.
        let s = unsafe { (self.unit.fns.enter_init)(self.component) };
        self.check("fmi2EnterInitializationMode", s).map(drop)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), ImportError> {
        // SAFETY: live component.
        let s = unsafe { (self.unit.fns.exit_init)(self.component) };
        self.check("fmi2ExitInitializationMode", s).map(drop)
    }

    /// setup_experiment(start, None) + enter + exit initialisation.
    pub fn initialize(&mut self, start: f64) -> Result<(), ImportError> {
        self.setup_experiment(start, None)?;
        self.enter_initialization_mode()?;
        self.exit_initialization_mode()
    }

    /// One communication step from the current time; Err carries fmi2Discard or fmi2Error.
    pub fn do_step(&mut self, h: f64) -> Result<fmi2Status, ImportError> {
        // A held saved state may be set again: the master may go back before this point.
        let no_set_prior = if self.saved.is_null() {
            fmi2True
        } else {
            fmi2False
        };
        // SAFETY: live component.
        let s = unsafe { (self.unit.fns.do_step)(self.component, self.time, h, no_set_prior) };
        let r = self.check("fmi2DoStep", s)?;
        self.time += h;
        Ok(r)
    }

    /// Save the instance's state and communication point in its one slot (overwriting the
    /// last save); false when the FMU has no fmi2GetFMUstate.
    pub fn save_state(&mut self) -> Result<bool, ImportError> {
        let Some(f) = self.unit.fns.state else {
            return Ok(false);
        };
        // SAFETY: live component; `saved` is null or a state this instance got from the FMU,
        // which fmi2GetFMUstate then updates in place.
        let s = unsafe { (f.get)(self.component, &mut self.saved) };
        self.check("fmi2GetFMUstate", s)?;
        self.saved_time = self.time;
        Ok(true)
    }

    /// Go back to the last [`Self::save_state`].
    pub fn restore_state(&mut self) -> Result<(), ImportError> {
        let (Some(f), false) = (self.unit.fns.state, self.saved.is_null()) else {
            return Err(err("no saved FMU state to restore"));
        };
        // SAFETY: live component and a state it returned.
        let s = unsafe { (f.set)(self.component, self.saved) };
        self.check("fmi2SetFMUstate", s)?;
        self.time = self.saved_time;
        Ok(())
    }

    /// Current communication point (start + sum of successful steps).
    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn last_successful_time(&mut self) -> Result<f64, ImportError> {
        let mut t = 0.0;
        // SAFETY: live component, valid out pointer.
        let s = unsafe {
            (self.unit.fns.get_real_status)(self.component, fmi2LastSuccessfulTime, &mut t)
        };
        self.check("fmi2GetRealStatus", s)?;
        Ok(t)
    }

    pub fn terminate(&mut self) -> Result<(), ImportError> {
        // SAFETY: live component.
        let s = unsafe { (self.unit.fns.terminate)(self.component) };
        self.check("fmi2Terminate", s).map(drop)
    }

    pub fn reset(&mut self) -> Result<(), ImportError> {
        // SAFETY: live component.
        let s = unsafe { (self.unit.fns.reset)(self.component) };
        self.time = 0.0;
        self.check("fmi2Reset", s).map(drop)
    }

    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<fmi2Status, ImportError> {
        if vrs.len() != values.len() {
            return Err(err("set_reals: vrs and values differ in length"));
        }
        // SAFETY: live component; both arrays hold vrs.len() elements.
        let s = unsafe {
            (self.unit.fns.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetReal", s)
    }

    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ImportError> {
        if vrs.len() != out.len() {
            return Err(err("get_reals: vrs and out differ in length"));
        }
        // SAFETY: live component; both arrays hold vrs.len() elements.
        let s = unsafe {
            (self.unit.fns.get_real)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        self.check("fmi2GetReal", s).map(drop)
    }

    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<fmi2Status, ImportError> {
        self.set_reals(&[vr], &[value])
    }

    pub fn get_real(&mut self, vr: u32) -> Result<f64, ImportError> {
        let mut v = [0.0];
        self.get_reals(&[vr], &mut v)?;
        Ok(v[0])
    }

    pub fn set_real_by_name(&mut self, name: &str, value: f64) -> Result<fmi2Status, ImportError> {
        let vr = self.typed_vr(name, VarType::Real)?;
        self.set_real(vr, value)
    }

    pub fn get_real_by_name(&mut self, name: &str) -> Result<f64, ImportError> {
        let vr = self.typed_vr(name, VarType::Real)?;
        self.get_real(vr)
    }

    pub fn get_integer(&mut self, vr: u32) -> Result<i32, ImportError> {
        let mut v = [0];
        // SAFETY: live component; one element each.
        let s = unsafe { (self.unit.fns.get_integer)(self.component, &vr, 1, v.as_mut_ptr()) };
        self.check("fmi2GetInteger", s)?;
        Ok(v[0])
    }

    pub fn get_integer_by_name(&mut self, name: &str) -> Result<i32, ImportError> {
        let vr = self.typed_vr(name, VarType::Integer)?;
        self.get_integer(vr)
    }

    pub fn set_integer(&mut self, vr: u32, value: i32) -> Result<fmi2Status, ImportError> {
        let v = [value];
        // SAFETY: live component; one element each.
        let s = unsafe { (self.unit.fns.set_integer)(self.component, &vr, 1, v.as_ptr()) };
        self.check("fmi2SetInteger", s)
    }

    /// Set an Integer or Enumeration variable (FMI 2.0: both through fmi2SetInteger).
    pub fn set_integer_by_name(
        &mut self,
        name: &str,
        value: i32,
    ) -> Result<fmi2Status, ImportError> {
        let vr = self.typed_vr(name, VarType::Integer)?;
        self.set_integer(vr, value)
    }

    pub fn get_boolean(&mut self, vr: u32) -> Result<bool, ImportError> {
        let mut v = [0];
        // SAFETY: live component; one element each.
        let s = unsafe { (self.unit.fns.get_boolean)(self.component, &vr, 1, v.as_mut_ptr()) };
        self.check("fmi2GetBoolean", s)?;
        Ok(v[0] != fmi2False)
    }

    pub fn get_boolean_by_name(&mut self, name: &str) -> Result<bool, ImportError> {
        let vr = self.typed_vr(name, VarType::Boolean)?;
        self.get_boolean(vr)
    }

    pub fn set_boolean(&mut self, vr: u32, value: bool) -> Result<fmi2Status, ImportError> {
        let v = [if value { fmi2True } else { fmi2False }];
        // SAFETY: live component; one element each.
        let s = unsafe { (self.unit.fns.set_boolean)(self.component, &vr, 1, v.as_ptr()) };
        self.check("fmi2SetBoolean", s)
    }

    pub fn set_boolean_by_name(
        &mut self,
        name: &str,
        value: bool,
    ) -> Result<fmi2Status, ImportError> {
        let vr = self.typed_vr(name, VarType::Boolean)?;
        self.set_boolean(vr, value)
    }

    fn typed_vr(&self, name: &str, ty: VarType) -> Result<u32, ImportError> {
        let v = self.variable(name)?;
        if v.ty != ty {
            return Err(err(format!("variable '{name}' is {:?}, not {ty:?}", v.ty)));
        }
        Ok(v.vr)
    }
}

impl Drop for Fmu2Slave {
    fn drop(&mut self) {
        if !self.component.is_null() {
            if let (Some(f), false) = (self.unit.fns.state, self.saved.is_null()) {
                // SAFETY: live component and the state it returned, freed once.
                unsafe { (f.free)(self.component, &mut self.saved) };
            }
            // SAFETY: live component, freed once.
            unsafe { (self.unit.fns.free_instance)(self.component) };
            self.component = std::ptr::null_mut();
        }
        // `unit` is released after this body runs (fields drop after Drop::drop): the last
        // instance closes the library and removes the directory.
    }
}
