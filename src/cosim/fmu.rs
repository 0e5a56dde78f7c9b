//! (b) The two units through the packaged FMUs and the FMI 2.0 C ABI.
//!
//! The adapters [`FmuHydraulics`] and [`FmuSeal`] are written against [`RealSlave`], the four
//! calls a co-simulation master needs of an initialised FMI 2.0 slave (value reference by
//! name, set/get real, do step). The importer `crate::fmi2::import::Fmu2Slave` implements it
//! (see [`load`]); each adapter resolves the variable names of `modelDescription/*.xml` once
//! and then only copies numbers, so the FMU loop computes exactly what the in-process loop
//! computes (the models behind the C ABI are the same library structs).

use super::{CosimError, HydraulicsUnit, SealUnit, SealUnitInput};
use crate::hydraulics::{HydraulicInput, HydraulicOutput};
use crate::seal::StepOutput;

/// The master's view of an instantiated, initialised FMI 2.0 co-simulation slave.
pub trait RealSlave {
    /// Value reference of the Real variable `name`, if the model declares one.
    fn real_vr(&self, name: &str) -> Option<u32>;
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CosimError>;
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), CosimError>;
    /// `fmi2DoStep(currentCommunicationPoint = t_s, communicationStepSize = h_s, noSetFMUStatePriorToCurrentPoint = true)`.
    fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), CosimError>;
}

fn vr<F: RealSlave + ?Sized>(s: &F, model: &str, name: &str) -> Result<u32, CosimError> {
    s.real_vr(name).ok_or_else(|| {
        CosimError::Fmu(format!(
            "{model}: modelDescription has no Real variable '{name}'"
        ))
    })
}

/// Hydraulic variable names, inputs then outputs, as in `modelDescription/BrakeHydraulics.xml`.
const HYD_INPUTS: [&str; 2] = ["pedal_travel", "seal_force"];
const HYD_OUTPUTS: [&str; 8] = [
    "piston_velocity",
    "piston_displacement",
    "caliper_pressure",
    "brake_clearance",
    "pad_contact_force",
    "braking_torque",
    "drag_torque",
    "residual_pressure",
];

/// Seal variable names as in `modelDescription/SealDrag.xml`.
const SEAL_INPUTS: [&str; 3] = ["piston_velocity", "seal_pressure", "seal_temperature"];
const SEAL_OUTPUTS: [&str; 8] = [
    "friction_force",
    "retraction",
    "restoring_force",
    "sliding_resistance",
    "film_ratio_min",
    "film_ratio_mean",
    "asperity_load_share",
    "wear_depth_max",
];

/// Outputs of `BrakeHydraulics` the adapter reads when the FMU declares them (newer than the
/// eight the loop needs); absent ones stay at their default, except the double-sided
/// clearance, which is NaN when neither it nor the outer gap is declared (so a missing
/// variable cannot pass for a clearance of zero).
type Setter = fn(&mut HydraulicOutput, f64);
const HYD_OPTIONAL: [(&str, Setter); 7] = [
    ("brake_clearance_double", |o, v| {
        o.brake_clearance_double_m = v
    }),
    ("outer_clearance", |o, v| o.outer_clearance_m = v),
    ("drag_torque_eq2", |o, v| o.drag_torque_eq2_nm = v),
    ("outer_pad_contact_force", |o, v| {
        o.outer_pad_contact_force_n = v
    }),
    ("master_pressure", |o, v| o.master_pressure_pa = v),
    ("caliper_displacement", |o, v| o.caliper_displacement_m = v),
    ("master_piston_travel", |o, v| o.master_piston_travel_m = v),
];

/// The hydraulics FMU as a [`HydraulicsUnit`].
pub struct FmuHydraulics<F> {
    slave: F,
    inputs: [u32; 2],
    /// `pressure_demand`, where the FMU declares it (pressure drive).
    demand: Option<u32>,
    /// The eight required outputs, then the optional ones the FMU has.
    outputs: Vec<u32>,
    optional: Vec<Setter>,
    has_double: bool,
    has_outer: bool,
}

impl<F: RealSlave> FmuHydraulics<F> {
    pub fn new(slave: F) -> Result<Self, CosimError> {
        let mut inputs = [0; 2];
        for (v, n) in inputs.iter_mut().zip(HYD_INPUTS) {
            *v = vr(&slave, "BrakeHydraulics", n)?;
        }
        let mut outputs = Vec::new();
        for n in HYD_OUTPUTS {
            outputs.push(vr(&slave, "BrakeHydraulics", n)?);
        }
        let mut optional = Vec::new();
        let (mut has_double, mut has_outer) = (false, false);
        for (n, set) in HYD_OPTIONAL {
            if let Some(r) = slave.real_vr(n) {
                outputs.push(r);
                optional.push(set);
                has_double |= n == "brake_clearance_double";
                has_outer |= n == "outer_clearance";
            }
        }
        let demand = slave.real_vr("pressure_demand");
        Ok(Self {
            slave,
            inputs,
            demand,
            outputs,
            optional,
            has_double,
            has_outer,
        })
    }
    pub fn into_inner(self) -> F {
        self.slave
    }
}

impl<F: RealSlave> HydraulicsUnit for FmuHydraulics<F> {
    fn do_step(
        &mut self,
        t_s: f64,
        h_s: f64,
        input: &HydraulicInput,
    ) -> Result<HydraulicOutput, CosimError> {
        self.slave
            .set_reals(&self.inputs, &[input.pedal_travel_m, input.seal_force_n])?;
        match self.demand {
            Some(vr) => self.slave.set_reals(&[vr], &[input.pressure_demand_pa])?,
            None if input.pressure_demand_pa != 0.0 => {
                return Err(CosimError::Fmu(
                    "BrakeHydraulics: this FMU declares no pressure_demand input".into(),
                ));
            }
            None => {}
        }
        self.slave
            .do_step(t_s, h_s)
            .map_err(|e| CosimError::Hydraulics {
                t_s,
                message: e.to_string(),
            })?;
        // On the stack: no heap allocation per step (8 required + at most 7 optional).
        let mut buf = [0.0; HYD_OUTPUTS.len() + HYD_OPTIONAL.len()];
        let y = &mut buf[..self.outputs.len()];
        self.slave.get_reals(&self.outputs, y)?;
        let mut o = HydraulicOutput {
            piston_velocity_mps: y[0],
            piston_displacement_m: y[1],
            caliper_pressure_pa: y[2],
            brake_clearance_m: y[3],
            pad_contact_force_n: y[4],
            braking_torque_nm: y[5],
            drag_torque_nm: y[6],
            residual_pressure_pa: y[7],
            seal_force_n: input.seal_force_n,
            ..HydraulicOutput::default()
        };
        for (set, v) in self.optional.iter().zip(&y[8..]) {
            set(&mut o, *v);
        }
        if !self.has_double {
            o.brake_clearance_double_m = if self.has_outer {
                o.brake_clearance_m + o.outer_clearance_m
            } else {
                f64::NAN
            };
        }
        Ok(o)
    }
}

/// The seal FMU as a [`SealUnit`]. `stuck` and `solver_iterations` (Boolean and Integer
/// outputs) are not read: the loop does not need them.
pub struct FmuSeal<F> {
    slave: F,
    inputs: [u32; 3],
    outputs: [u32; 8],
}

impl<F: RealSlave> FmuSeal<F> {
    pub fn new(slave: F) -> Result<Self, CosimError> {
        let mut inputs = [0; 3];
        for (v, n) in inputs.iter_mut().zip(SEAL_INPUTS) {
            *v = vr(&slave, "SealDrag", n)?;
        }
        let mut outputs = [0; 8];
        for (v, n) in outputs.iter_mut().zip(SEAL_OUTPUTS) {
            *v = vr(&slave, "SealDrag", n)?;
        }
        Ok(Self {
            slave,
            inputs,
            outputs,
        })
    }
    pub fn into_inner(self) -> F {
        self.slave
    }
}

impl<F: RealSlave> SealUnit for FmuSeal<F> {
    fn do_step(
        &mut self,
        t_s: f64,
        h_s: f64,
        input: &SealUnitInput,
    ) -> Result<StepOutput, CosimError> {
        self.slave.set_reals(
            &self.inputs,
            &[input.velocity_mps, input.pressure_pa, input.temperature_k],
        )?;
        self.slave.do_step(t_s, h_s).map_err(|e| CosimError::Seal {
            t_s,
            message: e.to_string(),
        })?;
        let mut y = [0.0; 8];
        self.slave.get_reals(&self.outputs, &mut y)?;
        Ok(StepOutput {
            friction_force_n: y[0],
            retraction_m: y[1],
            restoring_force_n: y[2],
            sliding_resistance_n: y[3],
            film_ratio_min: y[4],
            film_ratio_mean: y[5],
            asperity_load_share: y[6],
            wear_depth_max_m: y[7],
            ..StepOutput::default()
        })
    }
}

/// Where `sealdrag package` writes the FMUs: `target/fmu/` beside the executable's
/// `target/<profile>/` (as `sealdrag package` does), else `target/fmu` of this checkout.
pub fn default_fmu_dir() -> std::path::PathBuf {
    std::env::current_exe()
        .ok()
        .and_then(|e| e.parent()?.parent().map(|p| p.join("fmu")))
        .unwrap_or_else(|| {
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("target")
                .join("fmu")
        })
}

/// The FMU files the loop loads.
pub const FMU_FILES: [&str; 2] = ["BrakeHydraulics.fmu", "SealDrag.fmu"];

/// True when an FMU in `dir` is missing or older than the running executable.
pub fn needs_packaging(dir: &std::path::Path) -> bool {
    let exe_time = std::env::current_exe()
        .and_then(std::fs::metadata)
        .and_then(|m| m.modified())
        .ok();
    FMU_FILES.iter().any(|f| {
        let t = std::fs::metadata(dir.join(f)).and_then(|m| m.modified());
        match (t, exe_time) {
            (Err(_), _) => true,
            (Ok(t), Some(e)) => t < e,
            (Ok(_), None) => false,
        }
    })
}

mod import;
pub use import::{FmuCoSimulation, ensure_packaged, load};
