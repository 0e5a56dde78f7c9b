//! A small co-simulation master that closes the loop between the brake hydraulics and the seal
//! (paper §5.2, Fig. 15; DESIGN.md §5).
//!
//! Connections (fixed, the product's use case):
//! - `hydraulics.piston_velocity`  → `seal.piston_velocity`
//! - `hydraulics.caliper_pressure` → `seal.seal_pressure`
//! - `seal.friction_force`         → `hydraulics.seal_force`
//!
//! Coupling order (Gauss–Seidel, hydraulics first), for the communication step
//! `[t_k, t_k + h]` with `t_k = k·h`:
//! 1. step the hydraulics with the pedal travel at `t_k + h` and the seal force of the end of
//!    the previous step (the only lagged quantity: one communication step);
//! 2. pass its outputs at `t_k + h` (piston velocity, caliper pressure) to the seal;
//! 3. step the seal over the same interval; its friction at `t_k + h` is the seal force of the
//!    next hydraulics step.
//!
//! The loop is generic over two small traits, [`HydraulicsUnit`] and [`SealUnit`], with an
//! in-process implementation (the library structs called directly, [`InProcessHydraulics`],
//! [`InProcessSeal`]) and one through the packaged FMUs and the FMI 2.0 C ABI ([`fmu`]). Both
//! carry the library's own input/output structs, so the FMU adapter is a thin
//! set-real/do-step/get-real shim and the two masters can be compared bitwise.

mod adaptive;
pub mod fmu;
mod step_advice;

pub use adaptive::AdaptiveParams;
pub use step_advice::{StepAdvice, step_advice};

use crate::hydraulics::{BrakeHydraulics, HydraulicInput, HydraulicOutput};
use crate::seal::{SealDrag, SealInput, StepOutput};
use crate::units::KELVIN_OFFSET;
use serde::Serialize;

/// A failure of one unit or of the master itself.
#[derive(Debug, Clone, PartialEq)]
pub enum CosimError {
    /// The hydraulics could not complete the step starting at `t_s`.
    Hydraulics { t_s: f64, message: String },
    /// The seal could not complete the step starting at `t_s`.
    Seal { t_s: f64, message: String },
    /// Loading, instantiating or talking to an FMU failed.
    Fmu(String),
    /// A master parameter is out of range.
    InvalidParams(String),
}

impl std::fmt::Display for CosimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CosimError::Hydraulics { t_s, message } => {
                write!(f, "hydraulics step at t = {t_s} s failed: {message}")
            }
            CosimError::Seal { t_s, message } => {
                write!(f, "seal step at t = {t_s} s failed: {message}")
            }
            CosimError::Fmu(m) => write!(f, "FMU: {m}"),
            CosimError::InvalidParams(m) => write!(f, "co-simulation parameters: {m}"),
        }
    }
}
impl std::error::Error for CosimError {}

/// The hydraulic side of the loop: one communication step with inputs held.
pub trait HydraulicsUnit {
    /// Integrate `[t_s, t_s + h_s]` with `input` held; return the outputs at `t_s + h_s`.
    fn do_step(
        &mut self,
        t_s: f64,
        h_s: f64,
        input: &HydraulicInput,
    ) -> Result<HydraulicOutput, CosimError>;

    /// Keep a copy of the state to come back to with [`Self::restore`] (the adaptive master's
    /// rollback). False: this unit cannot roll back (the default), and the master accepts a
    /// step that crossed an event instead of redoing it.
    fn save(&mut self) -> Result<bool, CosimError> {
        Ok(false)
    }
    /// Return to the state of the last [`Self::save`] that returned true.
    fn restore(&mut self) -> Result<(), CosimError> {
        Err(CosimError::Fmu("this unit cannot roll back".into()))
    }
}

/// The seal side of the loop: one communication step with inputs held.
/// The seal's inputs as the FMU declares them (temperature in K, the FMI/SI convention).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct SealUnitInput {
    /// Piston velocity [m/s], > 0 towards the disc.
    pub velocity_mps: f64,
    /// Seal (caliper) pressure \[Pa\].
    pub pressure_pa: f64,
    /// Seal temperature \[K\].
    pub temperature_k: f64,
}

pub trait SealUnit {
    /// Advance `[t_s, t_s + h_s]` with `input` held; return the outputs at `t_s + h_s`.
    fn do_step(
        &mut self,
        t_s: f64,
        h_s: f64,
        input: &SealUnitInput,
    ) -> Result<StepOutput, CosimError>;

    /// As [`HydraulicsUnit::save`].
    fn save(&mut self) -> Result<bool, CosimError> {
        Ok(false)
    }
    /// As [`HydraulicsUnit::restore`].
    fn restore(&mut self) -> Result<(), CosimError> {
        Err(CosimError::Fmu("this unit cannot roll back".into()))
    }
}

/// (a) The hydraulic model called directly.
#[derive(Debug, Clone)]
pub struct InProcessHydraulics(pub BrakeHydraulics, Option<Box<BrakeHydraulics>>);

impl InProcessHydraulics {
    pub fn new(model: BrakeHydraulics) -> Self {
        Self(model, None)
    }
}

impl HydraulicsUnit for InProcessHydraulics {
    fn do_step(
        &mut self,
        t_s: f64,
        h_s: f64,
        input: &HydraulicInput,
    ) -> Result<HydraulicOutput, CosimError> {
        self.0
            .step(input, t_s, h_s)
            .map_err(|e| CosimError::Hydraulics {
                t_s,
                message: e.to_string(),
            })
    }
    fn save(&mut self) -> Result<bool, CosimError> {
        save_clone(&self.0, &mut self.1);
        Ok(true)
    }
    fn restore(&mut self) -> Result<(), CosimError> {
        restore_clone(&mut self.0, &self.1)
    }
}

/// The in-process rollback: a copy kept beside the model (`clone_from` reuses what it can).
fn save_clone<T: Clone>(model: &T, slot: &mut Option<Box<T>>) {
    match slot {
        Some(b) => b.as_mut().clone_from(model),
        None => *slot = Some(Box::new(model.clone())),
    }
}

fn restore_clone<T: Clone>(model: &mut T, slot: &Option<Box<T>>) -> Result<(), CosimError> {
    let saved = slot
        .as_deref()
        .ok_or_else(|| CosimError::InvalidParams("restore without a saved state".into()))?;
    model.clone_from(saved);
    Ok(())
}

/// (a) The seal model called directly.
#[derive(Debug, Clone)]
pub struct InProcessSeal(pub SealDrag, Option<Box<SealDrag>>);

impl InProcessSeal {
    pub fn new(model: SealDrag) -> Self {
        Self(model, None)
    }
}

impl SealUnit for InProcessSeal {
    fn do_step(
        &mut self,
        t_s: f64,
        h_s: f64,
        input: &SealUnitInput,
    ) -> Result<StepOutput, CosimError> {
        let input = SealInput {
            velocity_mps: input.velocity_mps,
            pressure_pa: input.pressure_pa,
            temperature_c: input.temperature_k - KELVIN_OFFSET,
        };
        self.0.step(&input, h_s).map_err(|e| CosimError::Seal {
            t_s,
            message: e.to_string(),
        })
    }
    fn save(&mut self) -> Result<bool, CosimError> {
        save_clone(&self.0, &mut self.1);
        Ok(true)
    }
    fn restore(&mut self) -> Result<(), CosimError> {
        restore_clone(&mut self.0, &self.1)
    }
}

/// What the master does when the seal cannot complete a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SealFailure {
    /// Stop the loop with the seal's error (default: no number is made up).
    #[default]
    Fail,
    /// Diagnostic only: keep the seal's outputs of the last good step for this step and count
    /// it (`CoSimulation::held_seal_steps`). The seal's own state does not advance over a
    /// held step, so its stroke bookkeeping lags the piston by the held travel. Needs a unit
    /// that survives a failed step (the in-process seal; an FMU is terminated by a discard).
    Hold,
}

/// Parameters of the master.
#[derive(Debug, Clone, PartialEq)]
pub struct CosimParams {
    /// Communication step \[s\]. DESIGN §5: the 0.75 kg piston on a stiff seal needs ≤ 0.1 ms;
    /// `tests/cosim_convergence.rs` shows the assessment indices are converged at this step.
    pub step_s: f64,
    /// Seal temperature \[K\], held constant. Default 296.15 K = 23 °C: the paper's "ambient
    /// temperature when the vehicle is in a non-braking state" (§3, after Table 3), the lower
    /// end of the validity range of E(T).
    pub seal_temperature_k: f64,
    /// Policy on a failed seal step.
    pub seal_failure: SealFailure,
    /// None: every step is `step_s` (the default). Some: the error-controlled variable step
    /// of [`adaptive`](AdaptiveParams), in whole multiples of `step_s` (its h_min).
    pub adaptive: Option<AdaptiveParams>,
}

impl Default for CosimParams {
    fn default() -> Self {
        Self {
            step_s: 1e-4,
            seal_temperature_k: 296.15,
            seal_failure: SealFailure::Fail,
            adaptive: None,
        }
    }
}

impl CosimParams {
    pub fn validate(&self) -> Result<(), CosimError> {
        if !(self.step_s.is_finite() && self.step_s > 0.0 && self.step_s <= 0.1) {
            return Err(CosimError::InvalidParams(format!(
                "step_s = {} s must be in (0, 0.1]",
                self.step_s
            )));
        }
        if !(self.seal_temperature_k.is_finite() && self.seal_temperature_k > 0.0) {
            return Err(CosimError::InvalidParams(format!(
                "seal_temperature_k = {} must be finite and > 0",
                self.seal_temperature_k
            )));
        }
        if let Some(a) = &self.adaptive {
            a.validate(self.step_s)?;
        }
        Ok(())
    }
}

/// What the master feeds the hydraulics in one step (the value at the end of the step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Demand {
    /// Pedal travel \[m\] (hydraulics with `pressure_drive` = 0).
    PedalTravel(f64),
    /// Pushrod pressure demand \[Pa\], gauge (hydraulics with `pressure_drive` = 1).
    Pressure(f64),
}

/// The state of the loop at the end of one communication step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Sample {
    /// Time at the end of the step \[s\].
    pub t_s: f64,
    /// Pedal travel applied over the step \[m\].
    pub pedal_travel_m: f64,
    pub hydraulics: HydraulicOutput,
    pub seal: StepOutput,
}

/// The closed loop of the two units.
#[derive(Debug)]
pub struct CoSimulation<H, S> {
    hydraulics: H,
    seal: S,
    params: CosimParams,
    /// Time at the end of the last step in units of `step_s` (the adaptive master's steps
    /// are whole multiples of it, so time stays `ticks·step_s` and does not drift).
    ticks: u64,
    /// Communication steps taken (accepted; equal to `ticks` at a fixed step).
    steps: u64,
    /// Seal force of the end of the last step, fed to the next hydraulics step.
    seal_force_n: f64,
    last: Sample,
    held_seal_steps: u64,
    control: adaptive::Control,
}

impl<H: HydraulicsUnit, S: SealUnit> CoSimulation<H, S> {
    /// A loop at t = 0 with zero seal force (the seal is undeflected before the first step).
    pub fn new(hydraulics: H, seal: S, params: CosimParams) -> Result<Self, CosimError> {
        params.validate()?;
        Ok(Self {
            hydraulics,
            seal,
            params,
            ticks: 0,
            steps: 0,
            seal_force_n: 0.0,
            last: Sample::default(),
            held_seal_steps: 0,
            control: adaptive::Control::default(),
        })
    }

    pub fn params(&self) -> &CosimParams {
        &self.params
    }

    /// Time at the end of the last step \[s\] (`k·step_s`, not a running sum, so it does not drift).
    pub fn time_s(&self) -> f64 {
        self.ticks as f64 * self.params.step_s
    }

    /// Time at the end of the last step in units of `step_s`.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Communication steps taken (rolled-back attempts not counted).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Steps in which the seal failed and its last outputs were held ([`SealFailure::Hold`]).
    pub fn held_seal_steps(&self) -> u64 {
        self.held_seal_steps
    }

    /// The last sample (all zeros before the first step).
    pub fn last(&self) -> &Sample {
        &self.last
    }

    /// One communication step in the Gauss–Seidel order of the module doc. `pedal_travel_m`
    /// is the pedal travel at the end of the step, held over it.
    pub fn step(&mut self, pedal_travel_m: f64) -> Result<Sample, CosimError> {
        self.step_demand(Demand::PedalTravel(pedal_travel_m))
    }

    /// [`Self::step`] with either drive of the hydraulics; the sample's `pedal_travel_m` is
    /// the pedal input (0 under pressure drive). Always one `step_s`, adaptive or not.
    pub fn step_demand(&mut self, demand: Demand) -> Result<Sample, CosimError> {
        self.step_ticks(demand, 1)
    }

    /// One step of `m` ticks (`m·step_s`).
    fn step_ticks(&mut self, demand: Demand, m: u64) -> Result<Sample, CosimError> {
        let h = m as f64 * self.params.step_s;
        let t0 = self.time_s();
        let (pedal_travel_m, pressure_demand_pa) = match demand {
            Demand::PedalTravel(x) => (x, 0.0),
            Demand::Pressure(p) => (0.0, p),
        };
        let hyd = self.hydraulics.do_step(
            t0,
            h,
            &HydraulicInput {
                pedal_travel_m,
                seal_force_n: self.seal_force_n,
                pressure_demand_pa,
            },
        )?;
        let seal_input = SealUnitInput {
            velocity_mps: hyd.piston_velocity_mps,
            pressure_pa: hyd.caliper_pressure_pa,
            temperature_k: self.params.seal_temperature_k,
        };
        let seal = match self.seal.do_step(t0, h, &seal_input) {
            Err(CosimError::Seal { .. }) if self.params.seal_failure == SealFailure::Hold => {
                self.held_seal_steps += 1;
                Ok(self.last.seal)
            }
            r => r,
        };
        let seal = seal.map_err(|e| match e {
            // Say what the seal was asked to solve: the numbers a user needs to reproduce it.
            CosimError::Seal { t_s, message } => CosimError::Seal {
                t_s,
                message: format!(
                    "{message} (piston velocity {} m/s, seal pressure {} Pa, {} K)",
                    seal_input.velocity_mps, seal_input.pressure_pa, seal_input.temperature_k
                ),
            },
            other => other,
        })?;
        if !seal.friction_force_n.is_finite() {
            return Err(CosimError::Seal {
                t_s: t0,
                message: format!("non-finite friction force {}", seal.friction_force_n),
            });
        }
        self.seal_force_n = seal.friction_force_n;
        self.ticks += m;
        self.steps += 1;
        self.last = Sample {
            t_s: self.time_s(),
            pedal_travel_m,
            hydraulics: hyd,
            seal,
        };
        Ok(self.last)
    }

    /// Take the units back out (e.g. to free FMU instances in a given order).
    pub fn into_units(self) -> (H, S) {
        (self.hydraulics, self.seal)
    }
}

/// A loop of the in-process models.
pub type InProcessCoSimulation = CoSimulation<InProcessHydraulics, InProcessSeal>;

/// Build the in-process loop from parameters.
pub fn in_process(
    seal_params: crate::seal::SealParams,
    hydraulic_params: crate::hydraulics::HydraulicParams,
    params: CosimParams,
) -> Result<InProcessCoSimulation, CosimError> {
    let seal = SealDrag::new(seal_params).map_err(|e| CosimError::InvalidParams(e.to_string()))?;
    let hyd = BrakeHydraulics::new(hydraulic_params)
        .map_err(|e| CosimError::InvalidParams(e.to_string()))?;
    CoSimulation::new(
        InProcessHydraulics::new(hyd),
        InProcessSeal::new(seal),
        params,
    )
}
