//! One point of a parameter sweep: a list of `name=value` settings and one condition through
//! the same closed loop as `sealdrag assess` (issue 15, the Python package in `python/` calls
//! this from its Dask workers). Nothing here is physics: it builds the CLI's [`Setup`] and
//! calls [`super::run_one`].

use super::{
    AssessError, Backend, ConditionRun, ConditionSpec, PaperTorque, ProfileRule, RunOptions,
    SettleParams, Setup, VehicleParams, VerdictLimits, run_one_with,
};
use crate::cosim::fmu::FmuLoader;
use crate::cosim::{AdaptiveParams, CosimParams};
use crate::hydraulics::HydraulicParams;
use crate::seal::SealParams;
use crate::units::KELVIN_OFFSET;
use std::path::PathBuf;

/// The seal temperature held by the master [°C], settable in a sweep like a parameter (it is
/// `sealdrag assess --temperature`, not an FMU parameter: the seal FMU's temperature input,
/// which sets the seal modulus and the fluid's viscosity in the film).
pub const TEMPERATURE_PARAM: &str = "temperature_c";

/// The options of `sealdrag assess` a sweep point needs besides the parameters; the defaults
/// are the CLI's but for the backend: in-process by default, because a library loaded into
/// Python has no executable beside the packaged FMUs to find or repackage them; it runs the
/// same physics as the FMUs (the Python tests check each point against the CLI's FMU run).
#[derive(Debug, Clone)]
pub struct PointOptions {
    pub step_s: f64,
    pub max_settle_s: f64,
    pub temperature_c: f64,
    pub backend: Backend,
    pub fmu_dir: PathBuf,
    /// The variable-step master (docs/cosim.md), with the hydraulics' error-controlled
    /// sub-steps it comes with; None: every step is `step_s`.
    pub adaptive: Option<AdaptiveParams>,
}

/// The one home of the run defaults the command line, the bench and the Python binding
/// show: the step and the seal temperature are the master's ([`CosimParams`]), the settle
/// limit is the steady-state test's ([`SettleParams`]).
impl Default for PointOptions {
    fn default() -> Self {
        let cosim = CosimParams::default();
        Self {
            step_s: cosim.step_s,
            max_settle_s: SettleParams::default().max_settle_s,
            temperature_c: cosim.seal_temperature_k - KELVIN_OFFSET,
            backend: Backend::InProcess,
            fmu_dir: PathBuf::from("target/fmu"),
            adaptive: None,
        }
    }
}

/// The setup `sealdrag assess` builds from these options with no `--set` (see its `run`).
pub fn setup_of(o: &PointOptions) -> Setup {
    let hydraulics = HydraulicParams {
        substep_tolerance: o
            .adaptive
            .as_ref()
            .map_or(0.0, |a| a.hydraulics_substep_tolerance_m),
        ..HydraulicParams::default()
    };
    Setup {
        seal: SealParams::default(),
        cosim: CosimParams {
            step_s: o.step_s,
            seal_temperature_k: o.temperature_c + KELVIN_OFFSET,
            adaptive: o.adaptive.clone(),
            ..CosimParams::default()
        },
        vehicle: VehicleParams::default(),
        rule: ProfileRule::default(),
        run: RunOptions {
            settle: SettleParams {
                max_settle_s: o.max_settle_s,
                min_settle_s: SettleParams::default().min_settle_s.min(o.max_settle_s),
                ..SettleParams::default()
            },
            limits: VerdictLimits {
                single_side_clearance_m: hydraulics.pad_clearance,
                ..VerdictLimits::default()
            },
            paper_torque: PaperTorque::of(&hydraulics),
            ..RunOptions::default()
        },
        hydraulics,
        backend: o.backend,
        fmu_dir: o.fmu_dir.clone(),
        jobs: 1,
    }
}

/// Every name a sweep may set: the seal's, the hydraulics', the vehicle's, and
/// [`TEMPERATURE_PARAM`].
pub fn param_names() -> Vec<&'static str> {
    let mut v: Vec<&'static str> = [
        SealParams::infos(),
        HydraulicParams::infos(),
        VehicleParams::infos(),
    ]
    .iter()
    .flat_map(|i| i.iter().map(|p| p.name))
    .collect();
    v.push(TEMPERATURE_PARAM);
    v
}

/// The setup of `settings` applied in order on the CLI's: an unknown name is an error with
/// the close matches, a value outside a model's declared range an error that states it.
pub fn setup_with(o: &PointOptions, settings: &[(String, f64)]) -> Result<Setup, AssessError> {
    let mut setup = setup_of(o);
    for (name, value) in settings {
        setup = setup.with(name, *value)?;
    }
    Ok(setup)
}

/// Run `spec` with `settings` applied in order on the CLI's setup: the same numbers as
/// `sealdrag assess --conditions ... --set NAME=V ...` for that condition.
pub fn run_point(
    o: &PointOptions,
    settings: &[(String, f64)],
    spec: &ConditionSpec,
) -> Result<ConditionRun, AssessError> {
    run_point_with(&mut FmuLoader::default(), o, settings, spec)
}

/// [`run_point`] on `loader`: with the FMU backend, a caller that runs many points (a sweep's
/// worker) loads the FMUs once and instantiates them per point.
pub fn run_point_with(
    loader: &mut FmuLoader,
    o: &PointOptions,
    settings: &[(String, f64)],
    spec: &ConditionSpec,
) -> Result<ConditionRun, AssessError> {
    run_one_with(loader, &setup_with(o, settings)?, spec, &mut |_| {})
}
