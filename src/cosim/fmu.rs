//! (b) The two units through the packaged FMUs and the FMI 2.0 C ABI.
//!
//! The adapters [`FmuHydraulics`] and [`FmuSeal`] are written against [`RealSlave`], the four
//! calls a co-simulation master needs of an initialised FMI 2.0 slave (value reference by
//! name, set/get real, do step). The importer `crate::fmi2::import::Fmu2Slave` implements it
//! (see [`load`]); each adapter resolves the variable names of `modelDescription/*.xml` once
//! and then only copies numbers, so the FMU loop computes exactly what the in-process loop
//! computes (the models behind the C ABI are the same library structs).
//!
//! The names come from the code build.rs generates from that XML (`vars::input`,
//! `vars::output`): a renamed variable breaks the build here rather than the lookup at run
//! time. The value references are still looked up in the loaded FMU, which may be older.

use super::{CosimError, HydraulicsUnit, SealUnit, SealUnitInput};
use crate::hydraulics::{HydraulicInput, HydraulicOutput};
use crate::models::brake_hydraulics::vars as hyd;
use crate::models::seal_drag::vars as seal;
use crate::seal::StepOutput;

/// The master's view of an instantiated, initialised FMI 2.0 co-simulation slave.
pub trait RealSlave {
    /// Value reference of the Real variable `name`, if the model declares one.
    fn real_vr(&self, name: &str) -> Option<u32>;
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CosimError>;
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), CosimError>;
    /// `fmi2DoStep(currentCommunicationPoint = t_s, communicationStepSize = h_s, noSetFMUStatePriorToCurrentPoint = true)`.
    fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), CosimError>;
    /// The Boolean output `name`, None when the model declares none (the adaptive master
    /// reads the seal's `stuck` with it; an older FMU still loads).
    fn get_boolean_output(&mut self, name: &str) -> Result<Option<bool>, CosimError> {
        let _ = name;
        Ok(None)
    }
    /// Save the slave's state for the adaptive master's rollback; false: it cannot.
    fn save_state(&mut self) -> Result<bool, CosimError> {
        Ok(false)
    }
    /// Back to the last [`Self::save_state`] that returned true.
    fn restore_state(&mut self) -> Result<(), CosimError> {
        Err(CosimError::Fmu("this FMU cannot roll back".into()))
    }
}

fn vr<F: RealSlave + ?Sized>(s: &F, model: &str, name: &str) -> Result<u32, CosimError> {
    s.real_vr(name).ok_or_else(|| {
        CosimError::Fmu(format!(
            "{model}: modelDescription has no Real variable '{name}'"
        ))
    })
}

/// Value references of `names`, each of which the FMU must declare.
fn vrs<F: RealSlave, T, const N: usize>(
    s: &F,
    model: &str,
    names: &[(&str, T); N],
) -> Result<[u32; N], CosimError> {
    let mut r = [0; N];
    for (v, (n, _)) in r.iter_mut().zip(names) {
        *v = vr(s, model, n)?;
    }
    Ok(r)
}

/// Each table below pairs a variable name with the library field it carries.
type HydGetter = fn(&HydraulicInput) -> f64;
type HydSetter = fn(&mut HydraulicOutput, f64);
type SealGetter = fn(&SealUnitInput) -> f64;
type SealSetter = fn(&mut StepOutput, f64);

/// The hydraulic inputs the loop sets every step.
const HYD_INPUTS: [(&str, HydGetter); 2] = [
    (hyd::input::PEDAL_TRAVEL, |i| i.pedal_travel_m),
    (hyd::input::SEAL_FORCE, |i| i.seal_force_n),
];

/// The hydraulic outputs every BrakeHydraulics FMU declares (the adapter refuses one without).
const HYD_OUTPUTS: [(&str, HydSetter); 8] = [
    (hyd::output::PISTON_VELOCITY, |o, v| {
        o.piston_velocity_mps = v
    }),
    (hyd::output::PISTON_DISPLACEMENT, |o, v| {
        o.piston_displacement_m = v
    }),
    (hyd::output::CALIPER_PRESSURE, |o, v| {
        o.caliper_pressure_pa = v
    }),
    (hyd::output::BRAKE_CLEARANCE, |o, v| o.brake_clearance_m = v),
    (hyd::output::PAD_CONTACT_FORCE, |o, v| {
        o.pad_contact_force_n = v
    }),
    (hyd::output::BRAKING_TORQUE, |o, v| o.braking_torque_nm = v),
    (hyd::output::DRAG_TORQUE, |o, v| o.drag_torque_nm = v),
    (hyd::output::RESIDUAL_PRESSURE, |o, v| {
        o.residual_pressure_pa = v
    }),
];

/// Outputs newer than the eight the loop needs, read when the loaded FMU declares them (an
/// older FMU still loads); absent ones stay at their default, except the double-sided
/// clearance, which is NaN when neither it nor the outer gap is declared (so a missing
/// variable cannot pass for a clearance of zero).
const HYD_OPTIONAL: [(&str, HydSetter); 4] = [
    (hyd::output::BRAKE_CLEARANCE_DOUBLE, |o, v| {
        o.brake_clearance_double_m = v
    }),
    (hyd::output::OUTER_CLEARANCE, |o, v| o.outer_clearance_m = v),
    (hyd::output::MASTER_PISTON_TRAVEL, |o, v| {
        o.master_piston_travel_m = v
    }),
    (hyd::output::OUTER_PAD_CONTACT_FORCE, |o, v| {
        o.outer_pad_contact_force_n = v
    }),
];

/// The hydraulics FMU as a [`HydraulicsUnit`].
pub struct FmuHydraulics<F> {
    slave: F,
    inputs: [u32; 2],
    /// `pressure_demand`, where the FMU declares it (pressure drive).
    demand: Option<u32>,
    /// The required outputs, then the optional ones the FMU has; `setters` in the same order.
    outputs: Vec<u32>,
    setters: Vec<HydSetter>,
    has_double: bool,
    has_outer: bool,
    /// Master piston travel at or below which the compensating port is open (`released`),
    /// from the parameters the FMU was loaded with; None: `released` stays false.
    port_open_travel_m: Option<f64>,
}

impl<F: RealSlave> FmuHydraulics<F> {
    /// Report `released` from the master piston travel output (the FMU has no such output).
    pub fn with_port_open_travel(mut self, travel_m: f64) -> Self {
        self.port_open_travel_m = Some(travel_m);
        self
    }

    pub fn new(slave: F) -> Result<Self, CosimError> {
        let inputs = vrs(&slave, hyd::MODEL_IDENTIFIER, &HYD_INPUTS)?;
        let mut outputs = vrs(&slave, hyd::MODEL_IDENTIFIER, &HYD_OUTPUTS)?.to_vec();
        let mut setters: Vec<HydSetter> = HYD_OUTPUTS.iter().map(|(_, s)| *s).collect();
        let (mut has_double, mut has_outer) = (false, false);
        for (n, set) in HYD_OPTIONAL {
            if let Some(r) = slave.real_vr(n) {
                outputs.push(r);
                setters.push(set);
                has_double |= n == hyd::output::BRAKE_CLEARANCE_DOUBLE;
                has_outer |= n == hyd::output::OUTER_CLEARANCE;
            }
        }
        let demand = slave.real_vr(hyd::input::PRESSURE_DEMAND);
        Ok(Self {
            slave,
            inputs,
            demand,
            outputs,
            setters,
            has_double,
            has_outer,
            port_open_travel_m: None,
        })
    }
    pub fn into_inner(self) -> F {
        self.slave
    }
}

impl<F: RealSlave> HydraulicsUnit for FmuHydraulics<F> {
    fn save(&mut self) -> Result<bool, CosimError> {
        self.slave.save_state()
    }
    fn restore(&mut self) -> Result<(), CosimError> {
        self.slave.restore_state()
    }
    fn do_step(
        &mut self,
        t_s: f64,
        h_s: f64,
        input: &HydraulicInput,
    ) -> Result<HydraulicOutput, CosimError> {
        self.slave
            .set_reals(&self.inputs, &HYD_INPUTS.map(|(_, get)| get(input)))?;
        match self.demand {
            Some(vr) => self.slave.set_reals(&[vr], &[input.pressure_demand_pa])?,
            None if input.pressure_demand_pa != 0.0 => {
                return Err(CosimError::Fmu(format!(
                    "{}: this FMU declares no {} input",
                    hyd::MODEL_IDENTIFIER,
                    hyd::input::PRESSURE_DEMAND
                )));
            }
            None => {}
        }
        self.slave
            .do_step(t_s, h_s)
            .map_err(|e| CosimError::Hydraulics {
                t_s,
                message: e.to_string(),
            })?;
        // On the stack: no heap allocation per step.
        let mut buf = [0.0; HYD_OUTPUTS.len() + HYD_OPTIONAL.len()];
        let y = &mut buf[..self.outputs.len()];
        self.slave.get_reals(&self.outputs, y)?;
        let mut o = HydraulicOutput {
            seal_force_n: input.seal_force_n,
            ..HydraulicOutput::default()
        };
        for (set, v) in self.setters.iter().zip(y.iter()) {
            set(&mut o, *v);
        }
        if let Some(s0) = self.port_open_travel_m {
            o.released = o.master_piston_travel_m <= s0;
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

/// The seal inputs the loop sets every step.
const SEAL_INPUTS: [(&str, SealGetter); 3] = [
    (seal::input::PISTON_VELOCITY, |i| i.velocity_mps),
    (seal::input::SEAL_PRESSURE, |i| i.pressure_pa),
    (seal::input::SEAL_TEMPERATURE, |i| i.temperature_k),
];

/// The seal's Real outputs the loop reads; `stuck` (Boolean) is read beside them for the
/// adaptive master's events, `solver_iterations` (Integer) is not read.
const SEAL_OUTPUTS: [(&str, SealSetter); 8] = [
    (seal::output::FRICTION_FORCE, |o, v| o.friction_force_n = v),
    (seal::output::RETRACTION, |o, v| o.retraction_m = v),
    (seal::output::RESTORING_FORCE, |o, v| {
        o.restoring_force_n = v
    }),
    (seal::output::SLIDING_RESISTANCE, |o, v| {
        o.sliding_resistance_n = v
    }),
    (seal::output::FILM_RATIO_MIN, |o, v| o.film_ratio_min = v),
    (seal::output::FILM_RATIO_MEAN, |o, v| o.film_ratio_mean = v),
    (seal::output::ASPERITY_LOAD_SHARE, |o, v| {
        o.asperity_load_share = v
    }),
    (seal::output::WEAR_DEPTH_MAX, |o, v| o.wear_depth_max_m = v),
];

/// The seal FMU as a [`SealUnit`].
pub struct FmuSeal<F> {
    slave: F,
    inputs: [u32; 3],
    outputs: [u32; 8],
}

impl<F: RealSlave> FmuSeal<F> {
    pub fn new(slave: F) -> Result<Self, CosimError> {
        Ok(Self {
            inputs: vrs(&slave, seal::MODEL_IDENTIFIER, &SEAL_INPUTS)?,
            outputs: vrs(&slave, seal::MODEL_IDENTIFIER, &SEAL_OUTPUTS)?,
            slave,
        })
    }
    pub fn into_inner(self) -> F {
        self.slave
    }
}

impl<F: RealSlave> SealUnit for FmuSeal<F> {
    fn save(&mut self) -> Result<bool, CosimError> {
        self.slave.save_state()
    }
    fn restore(&mut self) -> Result<(), CosimError> {
        self.slave.restore_state()
    }
    fn do_step(
        &mut self,
        t_s: f64,
        h_s: f64,
        input: &SealUnitInput,
    ) -> Result<StepOutput, CosimError> {
        self.slave
            .set_reals(&self.inputs, &SEAL_INPUTS.map(|(_, get)| get(input)))?;
        self.slave.do_step(t_s, h_s).map_err(|e| CosimError::Seal {
            t_s,
            message: e.to_string(),
        })?;
        let mut y = [0.0; SEAL_OUTPUTS.len()];
        self.slave.get_reals(&self.outputs, &mut y)?;
        let mut o = StepOutput::default();
        for ((_, set), v) in SEAL_OUTPUTS.iter().zip(y) {
            set(&mut o, v);
        }
        o.stuck = self
            .slave
            .get_boolean_output(seal::output::STUCK)?
            .unwrap_or(false);
        Ok(o)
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

mod import;
mod import3;
pub use import::{FmuCoSimulation, FmuLoader, LoadSlave, load, load_with};
pub use import3::{Fmu3CoSimulation, load3};
