//! Drag assessment (paper §5, issue 5): typical conditions (Table 5) → pedal profiles → the
//! closed loop of the two FMUs → Table 6's indices → the QC/T 592-2013 verdict.
//!
//! - [`condition`]: the conditions (Table 5 or a file) and how each is driven on a setup;
//! - [`setup`]: what a run needs besides the conditions, and parameters set by name;
//! - [`profile`]: the pedal-travel rule;
//! - [`runner`]: one condition through a [`crate::cosim::CoSimulation`], settled to steady state;
//! - [`parallel`]: independent closed loops on a work queue (conditions, map, Monte Carlo);
//! - [`point`]: one sweep point, and the run defaults ([`point::PointOptions`]);
//! - [`indices`]: Table 6's indices, the verdict function and the steady-state test;
//! - [`vehicle`]: the caliper pressure from a condition's deceleration and a stated vehicle;
//! - [`trace`]: a measured pedal or pressure trace replayed instead of a condition;
//! - [`map`]: the verdict map over parameters the paper leaves open; [`montecarlo`]: P(drag)
//!   over the stated [`tolerance`]s;
//! - [`history`]: the time-history files (CSV, Parquet), streamed while a loop runs;
//! - [`report`]: console table, CSV, `report.md`; [`figures`] (Figs. 17–19, the verdict
//!   summary, the stick/slip loop) drawn by [`chart`]; [`output`]: the `--json` document and
//!   the report directory.
//!
//! The command (`sealdrag assess`, src/bin/sealdrag/assess.rs) parses the options, shows
//! progress and sequences these parts; the sensitivity study is its own.
//!
//! See `docs/assessment.md` for the definitions and the reasons behind them.

pub mod budget;
pub mod chart;
pub mod condition;
pub mod fields;
pub mod figures;
pub mod history;
pub mod indices;
pub mod map;
pub mod montecarlo;
pub mod output;
pub mod parallel;
pub mod point;
pub mod profile;
pub mod report;
pub mod runner;
pub mod setup;
pub mod tolerance;
pub mod trace;
pub mod vehicle;

pub use crate::conditions::{ConditionsFile, TypicalCondition, paper_table5};
pub use condition::{
    ConditionSpec, Drive, FAST_RELEASE_FACTOR, STANDSTILL_KMH, builtin_conditions,
    conditions_from_json, drive_of,
};
pub use history::{HistoryFormat, HistoryOut, HistorySink, HistoryWriter, NoHistory};
pub use indices::{
    Criterion, EndState, Indices, Margins, Mechanism, PaperTorque, SettleParams, Verdict,
    VerdictLimits, verdict,
};
pub use output::{COMPARISON_NOTES, JsonMargins, JsonOut, JsonRow, json_of, write_outputs};
pub use parallel::{Task, run_parallel, run_parallel_with, run_task, run_task_into};
pub use profile::{PedalProfile, ProfileRule, ProfileSpec, build_profile};
pub use runner::{ConditionRun, ProfileInput, RunOptions, run_condition, run_condition_with};
pub use setup::{Backend, Setup, apply_sets, parse_setting, set_param};
pub use trace::{Trace, TraceKind, parse_trace, read_trace};
pub use vehicle::VehicleParams;

use crate::cosim::fmu::FmuLoader;
use crate::cosim::{CoSimulation, CosimError, HydraulicsUnit, SealUnit};
use crate::hydraulics::HydraulicParams;

/// Errors of the assessment.
#[derive(Debug)]
pub enum AssessError {
    /// A condition or profile setting that cannot be run (the message names it).
    Condition(String),
    /// A `--set` name that neither model knows, or a value it refuses.
    Parameter(String),
    Cosim(CosimError),
    /// Indices that cannot be judged (non-finite).
    Result(String),
    Io(String),
    /// A trace file that cannot be replayed (`file:line:column: what`).
    Trace(String),
}

impl std::fmt::Display for AssessError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AssessError::Condition(m) => write!(f, "condition: {m}"),
            AssessError::Parameter(m) => write!(f, "parameter: {m}"),
            AssessError::Cosim(e) => write!(f, "closed loop: {e}"),
            AssessError::Result(m) => write!(f, "result: {m}"),
            AssessError::Io(m) => write!(f, "output: {m}"),
            AssessError::Trace(m) => write!(f, "trace {m}"),
        }
    }
}
impl std::error::Error for AssessError {}

fn run_generic<H: HydraulicsUnit, S: SealUnit>(
    mut sim: CoSimulation<H, S>,
    profile: &PedalProfile,
    opts: &RunOptions,
    sink: &mut dyn HistorySink,
    on_steps: &mut dyn FnMut(u64),
) -> Result<ConditionRun, AssessError> {
    run_condition_with(&mut sim, profile, opts, sink, on_steps)
}

/// Run one condition on a fresh loop of the chosen backend.
pub fn run_one(
    setup: &Setup,
    spec: &ConditionSpec,
    on_steps: &mut dyn FnMut(u64),
) -> Result<ConditionRun, AssessError> {
    run_one_with(&mut FmuLoader::default(), setup, spec, on_steps)
}

/// [`run_one`] with the FMUs (FMU backend) from `loader`, which loads them once.
pub fn run_one_with(
    loader: &mut FmuLoader,
    setup: &Setup,
    spec: &ConditionSpec,
    on_steps: &mut dyn FnMut(u64),
) -> Result<ConditionRun, AssessError> {
    run_one_into(loader, setup, spec, &mut NoHistory, on_steps)
}

/// [`run_one_with`] writing the history rows to `sink` while the loop runs.
pub fn run_one_into(
    loader: &mut FmuLoader,
    setup: &Setup,
    spec: &ConditionSpec,
    sink: &mut dyn HistorySink,
    on_steps: &mut dyn FnMut(u64),
) -> Result<ConditionRun, AssessError> {
    let drive = drive_of(setup, spec)?;
    let opts = RunOptions {
        target_pressure_pa: drive.target_pressure_pa,
        ..setup.run.clone()
    };
    let mut run = run_loop(
        loader,
        setup,
        &drive.hydraulics,
        &drive.profile,
        &opts,
        sink,
        on_steps,
    )?;
    run.target_pressure_pa = drive.target_pressure_pa;
    Ok(run)
}

/// Replay a measured trace on a fresh loop of the chosen backend, with the setup's
/// parameters as they are: a trace has no speeds or deceleration, so nothing of the vehicle
/// route applies (no pressure target, no braking-energy heating of a closed port's fluid;
/// set `fluid_temperature_rise` for that). A pressure trace runs the hydraulics with
/// `pressure_drive` = 1.
pub fn run_trace(
    setup: &Setup,
    trace: &Trace,
    on_steps: &mut dyn FnMut(u64),
) -> Result<ConditionRun, AssessError> {
    run_trace_into(setup, trace, &mut NoHistory, on_steps)
}

/// [`run_trace`] writing the history rows to `sink` while the loop runs.
pub fn run_trace_into(
    setup: &Setup,
    trace: &Trace,
    sink: &mut dyn HistorySink,
    on_steps: &mut dyn FnMut(u64),
) -> Result<ConditionRun, AssessError> {
    let mut hyd = setup.hydraulics.clone();
    let input = match trace.kind {
        TraceKind::Pedal => ProfileInput::PedalTravel,
        TraceKind::Pressure => {
            hyd.pressure_drive = 1.0;
            ProfileInput::Pressure {
                pedal_ratio: hyd.pedal_ratio,
            }
        }
    };
    let opts = RunOptions {
        target_pressure_pa: None,
        input,
        ..setup.run.clone()
    };
    let loader = &mut FmuLoader::default();
    run_loop(loader, setup, &hyd, &trace.profile(), &opts, sink, on_steps)
}

/// One profile through a fresh loop of the setup's backend with hydraulics `hyd`.
fn run_loop(
    loader: &mut FmuLoader,
    setup: &Setup,
    hyd: &HydraulicParams,
    profile: &PedalProfile,
    opts: &RunOptions,
    sink: &mut dyn HistorySink,
    on_steps: &mut dyn FnMut(u64),
) -> Result<ConditionRun, AssessError> {
    match setup.backend {
        Backend::InProcess => {
            let sim =
                crate::cosim::in_process(setup.seal.clone(), hyd.clone(), setup.cosim.clone())
                    .map_err(AssessError::Cosim)?;
            run_generic(sim, profile, opts, sink, on_steps)
        }
        Backend::Fmu => {
            let sim = loader
                .load(&setup.fmu_dir, &setup.seal, hyd, setup.cosim.clone())
                .map_err(AssessError::Cosim)?;
            run_generic(sim, profile, opts, sink, on_steps)
        }
    }
}
