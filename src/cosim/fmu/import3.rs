//! The FMU backend on the FMI 3.0 FMUs (`<dir>/fmi3/`, `sealdrag package`), through the
//! importer `crate::fmi3::import::Fmu3Slave`: the same adapters and master as FMI 2.0
//! ([`super::import`]), so both loops run the same sequence of calls.

use super::import::{LoadSlave, load_with};
use super::{FmuHydraulics, FmuSeal, RealSlave};
use crate::cosim::CosimError;
use crate::fmi2::import::ImportError;
use crate::fmi3::import::{Fmi3Type, Fmu3Slave};
use crate::param_table::{ParamInfo, ParamKind};

/// The closed loop through the two packaged FMI 3.0 FMUs.
pub type Fmu3CoSimulation =
    crate::cosim::CoSimulation<FmuHydraulics<Fmu3Slave>, FmuSeal<Fmu3Slave>>;

fn ie(e: ImportError) -> CosimError {
    CosimError::Fmu(e.to_string())
}

impl RealSlave for Fmu3Slave {
    fn real_vr(&self, name: &str) -> Option<u32> {
        self.variable(name)
            .ok()
            .filter(|v| v.ty == Fmi3Type::Float64)
            .map(|v| v.vr)
    }
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CosimError> {
        self.set_float64s(vrs, values).map_err(ie)
    }
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), CosimError> {
        self.get_float64s(vrs, values).map_err(ie)
    }
    fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), CosimError> {
        // As for FMI 2.0 (super::import): the importer's communication point must agree.
        let t_fmu = self.time();
        if (t_fmu - t_s).abs() > 1e-9 * h_s.max(t_s.abs()) + 1e-12 {
            return Err(CosimError::Fmu(format!(
                "master time {t_s} s and FMU time {t_fmu} s disagree"
            )));
        }
        let r = Fmu3Slave::do_step(self, h_s).map_err(ie)?;
        if r.status == 2 {
            let m: Vec<String> = self
                .take_messages()
                .into_iter()
                .map(|m| m.message)
                .collect();
            return Err(CosimError::Fmu(format!(
                "fmi3DoStep failed: {} (fmi3Discard)",
                m.join("; ")
            )));
        }
        Ok(())
    }
    fn save_state(&mut self) -> Result<bool, CosimError> {
        Fmu3Slave::save_state(self).map(|()| true).map_err(ie)
    }
    fn restore_state(&mut self) -> Result<(), CosimError> {
        Fmu3Slave::restore_state(self).map_err(ie)
    }
    fn get_boolean_output(&mut self, name: &str) -> Result<Option<bool>, CosimError> {
        match self.variable(name) {
            Ok(v) if v.ty == Fmi3Type::Boolean => self.get_boolean(name).map(Some).map_err(ie),
            _ => Ok(None),
        }
    }
}

impl LoadSlave for Fmu3Slave {
    /// Instantiated: the parameters are set there (the structural ones in Configuration
    /// Mode, which only Instantiated may enter), then [`LoadSlave::exit_init`] initialises.
    fn open(path: &std::path::Path, instance: &str) -> Result<Self, ImportError> {
        Fmu3Slave::load(path, instance, false)
    }
    fn set_param(&mut self, info: &ParamInfo, v: f64) -> Result<(), ImportError> {
        let structural = self.variable(info.name)?.ty == Fmi3Type::UInt64;
        match info.kind {
            ParamKind::Real => self.set_float64(info.name, v),
            // Whole numbers >= 1 by the table's own check (min of a structural parameter).
            ParamKind::Integer if structural => self.set_structural(info.name, v as u64),
            // Whole numbers of 32 bits by the table's own check.
            ParamKind::Integer => self.set_int32(info.name, v as i32),
            ParamKind::Enumeration(_) => self.set_enumeration(info.name, v as i64),
            ParamKind::Boolean => self.set_boolean(info.name, v != 0.0),
        }
    }
    fn set_boolean_param(&mut self, name: &str, v: bool) -> Result<(), ImportError> {
        self.set_boolean(name, v)
    }
    fn exit_init(&mut self) -> Result<(), ImportError> {
        self.enter_initialization_mode(0.0, None)?;
        self.exit_initialization_mode()
    }
}

/// Load both FMI 3.0 FMUs from `dir` (the `fmi3/` folder `sealdrag package` writes) and close
/// the loop, as [`super::load`] does with the FMI 2.0 ones.
pub fn load3(
    dir: &std::path::Path,
    seal: &crate::seal::SealParams,
    hydraulics: &crate::hydraulics::HydraulicParams,
    params: crate::cosim::CosimParams,
) -> Result<Fmu3CoSimulation, CosimError> {
    load_with(dir, seal, hydraulics, params)
}
