//! The FMU backend's use of the importer `crate::fmi2::import::Fmu2Slave`. The FMUs it loads
//! are packaged beforehand (`sealdrag package`, or `crate::package::ensure_packaged`).

use super::{FMU_FILES, FmuHydraulics, FmuSeal, RealSlave};
use crate::cosim::CosimError;
use crate::fmi2::import::{Fmu2Slave, ImportError, LoadedFmu2};
use crate::fmi2::model::VarType;
use crate::param_table::{ParamInfo, ParamKind};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The closed loop through the two packaged FMUs.
pub type FmuCoSimulation = crate::cosim::CoSimulation<FmuHydraulics<Fmu2Slave>, FmuSeal<Fmu2Slave>>;

fn ie(e: ImportError) -> CosimError {
    CosimError::Fmu(e.to_string())
}

impl RealSlave for Fmu2Slave {
    fn real_vr(&self, name: &str) -> Option<u32> {
        self.variable(name)
            .ok()
            .filter(|v| v.ty == VarType::Real)
            .map(|v| v.vr)
    }
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CosimError> {
        Fmu2Slave::set_reals(self, vrs, values)
            .map(drop)
            .map_err(ie)
    }
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), CosimError> {
        Fmu2Slave::get_reals(self, vrs, values).map_err(ie)
    }
    fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), CosimError> {
        // The importer keeps its own communication point (start + sum of steps); the master's
        // `k·h` must agree with it to rounding, or the FMU would refuse the step anyway.
        let t_fmu = self.time();
        if (t_fmu - t_s).abs() > 1e-9 * h_s.max(t_s.abs()) + 1e-12 {
            return Err(CosimError::Fmu(format!(
                "master time {t_s} s and FMU time {t_fmu} s disagree"
            )));
        }
        Fmu2Slave::do_step(self, h_s).map(drop).map_err(ie)
    }
    fn save_state(&mut self) -> Result<bool, CosimError> {
        Fmu2Slave::save_state(self).map_err(ie)
    }
    fn restore_state(&mut self) -> Result<(), CosimError> {
        Fmu2Slave::restore_state(self).map_err(ie)
    }
    fn get_boolean_output(&mut self, name: &str) -> Result<Option<bool>, CosimError> {
        match self.variable(name) {
            Ok(v) if v.ty == VarType::Boolean => {
                let vr = v.vr;
                self.get_boolean(vr).map(Some).map_err(ie)
            }
            _ => Ok(None),
        }
    }
}

/// What loading a slave for the loop takes, the same in both FMI versions: instantiate at
/// t = 0 in initialisation mode, set parameters by name and type, leave initialisation.
pub trait LoadSlave: RealSlave + Sized {
    /// Load and instantiate `path`, then enter initialisation mode at t = 0.
    fn open(path: &std::path::Path, instance: &str) -> Result<Self, ImportError>;
    /// One parameter value as the FMU declares its type (see `param_table::ParamKind`).
    fn set_param(&mut self, info: &ParamInfo, v: f64) -> Result<(), ImportError>;
    fn set_boolean_param(&mut self, name: &str, v: bool) -> Result<(), ImportError>;
    fn exit_init(&mut self) -> Result<(), ImportError>;
}

impl LoadSlave for Fmu2Slave {
    fn open(path: &std::path::Path, instance: &str) -> Result<Self, ImportError> {
        Self::into_init(Fmu2Slave::load(path, instance)?)
    }
    fn set_param(&mut self, info: &ParamInfo, v: f64) -> Result<(), ImportError> {
        match info.kind {
            ParamKind::Real => self.set_real_by_name(info.name, v),
            // Whole numbers of 32 bits by the table's own check (its min/max fit fmi2Integer).
            ParamKind::Integer | ParamKind::Enumeration(_) => {
                self.set_integer_by_name(info.name, v as i32)
            }
            ParamKind::Boolean => self.set_boolean_by_name(info.name, v != 0.0),
        }
        .map(drop)
    }
    fn set_boolean_param(&mut self, name: &str, v: bool) -> Result<(), ImportError> {
        self.set_boolean_by_name(name, v).map(drop)
    }
    fn exit_init(&mut self) -> Result<(), ImportError> {
        self.exit_initialization_mode()
    }
}

impl Fmu2Slave {
    /// Set up the experiment at t = 0 and enter initialisation mode.
    fn into_init(mut s: Self) -> Result<Self, ImportError> {
        s.setup_experiment(0.0, None)?;
        s.enter_initialization_mode()?;
        Ok(s)
    }
}

/// An FMU opened by `open` in initialisation mode, with every parameter `params` lists set
/// by name, initialised at t = 0.
fn load_one<S: LoadSlave>(
    open: impl FnOnce() -> Result<S, ImportError>,
    instance: &str,
    params: &[(&ParamInfo, f64)],
    booleans: &[(&str, bool)],
) -> Result<S, CosimError> {
    let mut s = open().map_err(ie)?;
    for (info, v) in params {
        s.set_param(info, *v).map_err(|e| {
            CosimError::Fmu(format!("{instance}: parameter {} = {v}: {e}", info.name))
        })?;
    }
    for (name, v) in booleans {
        s.set_boolean_param(name, *v)
            .map_err(|e| CosimError::Fmu(format!("{instance}: parameter {name} = {v}: {e}")))?;
    }
    s.exit_init().map_err(ie)?;
    Ok(s)
}

/// Load both FMUs from `dir` (`BrakeHydraulics.fmu`, `SealDrag.fmu`), set the parameters of
/// `seal` and `hydraulics` on them by name, initialise them and close the loop.
pub fn load(
    dir: &std::path::Path,
    seal: &crate::seal::SealParams,
    hydraulics: &crate::hydraulics::HydraulicParams,
    params: crate::cosim::CosimParams,
) -> Result<FmuCoSimulation, CosimError> {
    load_with(dir, seal, hydraulics, params)
}

/// [`load`] for either importer (`Fmu2Slave`, or `Fmu3Slave` on the FMI 3.0 FMUs).
pub fn load_with<S: LoadSlave>(
    dir: &std::path::Path,
    seal: &crate::seal::SealParams,
    hydraulics: &crate::hydraulics::HydraulicParams,
    params: crate::cosim::CosimParams,
) -> Result<crate::cosim::CoSimulation<FmuHydraulics<S>, FmuSeal<S>>, CosimError> {
    let (h, s) = (dir.join(FMU_FILES[0]), dir.join(FMU_FILES[1]));
    close_loop(
        || S::open(&h, "hydraulics"),
        || S::open(&s, "seal"),
        seal,
        hydraulics,
        params,
    )
}

/// The loop of the two slaves `open_h` and `open_s` open, with the parameters set.
fn close_loop<S: LoadSlave>(
    open_h: impl FnOnce() -> Result<S, ImportError>,
    open_s: impl FnOnce() -> Result<S, ImportError>,
    seal: &crate::seal::SealParams,
    hydraulics: &crate::hydraulics::HydraulicParams,
    params: crate::cosim::CosimParams,
) -> Result<crate::cosim::CoSimulation<FmuHydraulics<S>, FmuSeal<S>>, CosimError> {
    let hyd_params: Vec<(&ParamInfo, f64)> = crate::hydraulics::HydraulicParams::infos()
        .iter()
        .filter_map(|i| hydraulics.get(i.name).map(|v| (i, v)))
        .collect();
    let seal_params: Vec<(&ParamInfo, f64)> = crate::seal::SealParams::infos()
        .iter()
        .filter_map(|i| seal.get(i.name).map(|v| (i, v)))
        .collect();
    let h = load_one::<S>(
        open_h,
        "hydraulics",
        &hyd_params,
        &[(
            "use_internal_seal_spring",
            hydraulics.use_internal_seal_spring,
        )],
    )?;
    let s = load_one::<S>(open_s, "seal", &seal_params, &[])?;
    let hyd = FmuHydraulics::new(h)?
        .with_port_open_travel(crate::hydraulics::model::port_open_travel_m(hydraulics));
    crate::cosim::CoSimulation::new(hyd, FmuSeal::new(s)?, params)
}

/// The two FMI 2.0 FMUs of a directory, each unzipped and loaded once, then instantiated for
/// every loop a worker runs (a sweep's worker holds one: `assess::run_parallel_with`). A new
/// directory, or FMUs packaged again into it, replaces the FMUs loaded before; dropping the
/// loader unloads them (and removes their unzipped copies) once their instances are gone.
#[derive(Default)]
pub struct FmuLoader {
    loaded: Option<(Packaged, [Arc<LoadedFmu2>; 2])>,
    loads: usize,
}

/// Which pair a loader holds: the directory and each file's length and modification time, so
/// that FMUs packaged again into the same directory are loaded again.
#[derive(PartialEq)]
struct Packaged(PathBuf, [Option<(u64, std::time::SystemTime)>; 2]);

impl Packaged {
    fn of(dir: &Path) -> Self {
        let stamp = |f: &str| {
            let m = std::fs::metadata(dir.join(f)).ok()?;
            Some((m.len(), m.modified().ok()?))
        };
        Packaged(
            dir.to_path_buf(),
            [stamp(FMU_FILES[0]), stamp(FMU_FILES[1])],
        )
    }
}

impl FmuLoader {
    /// How many times this loader unzipped and loaded the pair.
    pub fn loads(&self) -> usize {
        self.loads
    }

    /// A fresh loop of the FMUs in `dir`, as [`load`] builds it.
    pub fn load(
        &mut self,
        dir: &Path,
        seal: &crate::seal::SealParams,
        hydraulics: &crate::hydraulics::HydraulicParams,
        params: crate::cosim::CosimParams,
    ) -> Result<FmuCoSimulation, CosimError> {
        let key = Packaged::of(dir);
        let units = match &self.loaded {
            Some((k, units)) if *k == key => units.clone(),
            _ => {
                let open = |f: &str| LoadedFmu2::load(&dir.join(f)).map_err(ie);
                let units = [open(FMU_FILES[0])?, open(FMU_FILES[1])?];
                self.loaded = Some((key, units.clone()));
                self.loads += 1;
                units
            }
        };
        let [h, s] = &units;
        close_loop(
            || Fmu2Slave::into_init(Fmu2Slave::instantiate(h, "hydraulics")?),
            || Fmu2Slave::into_init(Fmu2Slave::instantiate(s, "seal")?),
            seal,
            hydraulics,
            params,
        )
    }
}
