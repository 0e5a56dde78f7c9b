//! `sealdrag assess`: its arguments, and the run they ask for: the conditions (or a trace),
//! then the sensitivity study, the Monte Carlo and the verdict maps, the report directory
//! and the summary or JSON on stdout. Each closed loop, the map, the Monte Carlo and the
//! report are the library's (`sealdrag::assess`); this module only sequences them, with
//! progress bars ([`progress`]).

mod progress;
mod sensitivity;

use sealdrag::assess::map::{self, VerdictMap};
use sealdrag::assess::montecarlo::{self, McParams, MonteCarlo};
use sealdrag::assess::point::{self, PointOptions};
use sealdrag::assess::{
    AssessError, ConditionRun, ConditionSpec, Criterion, Setup, Trace, VerdictLimits, apply_sets,
    builtin_conditions, conditions_from_json, fields, json_of, read_trace, report, tolerance,
    write_outputs,
};
use std::path::{Path, PathBuf};

/// Command-line arguments of `sealdrag assess`.
#[derive(Debug, clap::Args)]
pub struct AssessArgs {
    /// Print only `{"conditions": [...]}` as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// A conditions file (the format `sealdrag conditions` writes); default: the paper's Table 5.
    #[arg(long, value_name = "FILE.json")]
    pub conditions: Option<PathBuf>,
    /// Replay a measured trace instead of conditions: a CSV with `time_s` and `pedal_mm` or
    /// `pressure_mpa` (the master-cylinder pressure drives the hydraulics); named by its stem.
    #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["conditions", "sensitivity", "map"])]
    pub trace: Option<PathBuf>,
    /// Parameters of the seal, the hydraulics and the vehicle from the `[seal]`, `[hydraulics]`
    /// and `[vehicle]` tables of a TOML file (`sealdrag params --toml` writes one with every
    /// default); `--set` overrides it.
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// Set a seal or hydraulic parameter by name (repeatable), e.g. `--set dry_friction_coefficient=0.07`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Also run seal modulus, dry friction and viscosity at ±20 % and report verdict changes.
    #[arg(long)]
    pub sensitivity: bool,
    /// A verdict-map axis `NAME=v1,v2,...` (repeatable; the grid is their product), e.g.
    /// `--map seal_squeeze=0.10,0.15,0.20,0.25`. Without it, the built-in conditions get the
    /// default map (squeeze 10–25 % × vehicle mass) unless `--no-map`.
    #[arg(long = "map", value_name = "NAME=V1,V2,...")]
    pub map: Vec<String>,
    /// Skip the default verdict map.
    #[arg(long)]
    pub no_map: bool,
    /// Output directory (default out/assess).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Interval of the rows of the history files [s] of simulated time, rounded to whole
    /// steps; 0: every communication step [default: 0.001 for a condition, 0.01 for a trace].
    #[arg(long, value_name = "S")]
    pub history_every: Option<f64>,
    /// Formats of the history files, written while each loop runs (comma separated):
    /// `csv`, `parquet` (the `parquet` feature, on by default).
    #[arg(
        long,
        value_name = "FORMATS",
        value_enum,
        value_delimiter = ',',
        default_value = "csv"
    )]
    pub history_format: Vec<HistoryFormat>,
    /// Most samples of the history the figures are drawn from: past it, every other one is
    /// dropped and the interval doubled (the history files are never thinned).
    #[arg(long, value_name = "N", default_value_t = sealdrag::assess::RunOptions::default().history_cap)]
    pub history_cap: usize,
    /// Communication step [s]; with --adaptive the shortest step (h_min).
    #[arg(long, value_name = "S", default_value_t = PointOptions::default().step_s)]
    pub step: f64,
    /// Variable-step master: steps from --step up to --max-step, error-controlled, with
    /// rollback at stick/slip, pad contact and the port opening (docs/cosim.md). Default:
    /// every step is --step.
    #[arg(long)]
    pub adaptive: bool,
    /// Longest step of --adaptive [s].
    #[arg(long, value_name = "S", requires = "adaptive",
          default_value_t = sealdrag::cosim::AdaptiveParams::default().h_max_s)]
    pub max_step: f64,
    /// Longest settle time after the last release [s].
    #[arg(long, value_name = "S", default_value_t = PointOptions::default().max_settle_s)]
    pub max_settle: f64,
    /// Seal temperature [°C].
    #[arg(long, value_name = "C", default_value_t = PointOptions::default().temperature_c)]
    pub temperature: f64,
    /// Runs in parallel (conditions, map points, Monte Carlo samples); default: the number of
    /// cores.
    #[arg(long, value_name = "N", default_value_t = default_jobs())]
    pub jobs: usize,
    /// The reading of the drag criterion that decides: `paper` (the advance exceeds the
    /// clearance, or the torque reaches 5 N·m; §5.2 after QC/T 592-2013), `torque`, `runout`
    /// (a pad nearer the disc than its runout), `contact` (the inner pad loaded).
    #[arg(long, value_name = "READING", default_value = "paper", value_parser = parse_criterion)]
    pub criterion: Criterion,
    /// The disc's lateral runout for the runout reading [m] (default 0.05 mm, a common service
    /// limit).
    #[arg(long, value_name = "M", default_value_t = VerdictLimits::default().disc_runout_m)]
    pub disc_runout: f64,
    /// Latin-hypercube samples of the tolerances for P(drag) (each runs every condition); 0
    /// skips the Monte Carlo.
    #[arg(long, value_name = "N", default_value_t = McParams::default().samples)]
    pub samples: usize,
    /// Seed of the Monte Carlo design (the same seed, the same samples).
    #[arg(long, value_name = "S", default_value_t = McParams::default().seed)]
    pub seed: u64,
    /// On a seal step that does not converge: fail (default), or, as a diagnostic with
    /// `--backend in-process` only, hold the seal's last outputs and count the held steps.
    #[arg(long, value_enum, default_value_t = SealFailure::Fail)]
    pub seal_failure: SealFailure,
    /// Run the models through the FMUs (default) or in-process.
    #[arg(long, value_enum, default_value_t = Backend::Fmu)]
    pub backend: Backend,
    /// The condition whose contact fields (paper Figs. 22–23) are drawn at the paper's
    /// instants, from an in-process rerun; `none` skips them.
    #[arg(long, value_name = "CONDITION", default_value = "condition 2")]
    pub fields: String,
}

/// `--backend`: the library's `assess::Backend` as a clap value (the library has no clap); the
/// variants' docs are the help text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// The packaged FMUs through the FMI 2.0 C ABI (the product).
    Fmu,
    /// The library models called directly (same physics, no FMI layer).
    InProcess,
}

impl From<Backend> for sealdrag::assess::Backend {
    fn from(b: Backend) -> Self {
        match b {
            Backend::Fmu => Self::Fmu,
            Backend::InProcess => Self::InProcess,
        }
    }
}

/// `--history-format`: the library's `assess::HistoryFormat` as a clap value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum HistoryFormat {
    /// Comma-separated text, 7 significant digits.
    Csv,
    /// Apache Parquet, one DOUBLE column per CSV column, Snappy-compressed.
    Parquet,
}

impl From<HistoryFormat> for sealdrag::assess::HistoryFormat {
    fn from(f: HistoryFormat) -> Self {
        match f {
            HistoryFormat::Csv => Self::Csv,
            HistoryFormat::Parquet => Self::Parquet,
        }
    }
}

/// `--seal-failure`: the library's `cosim::SealFailure` as a clap value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SealFailure {
    /// Stop the loop with the seal's error (default: no number is made up).
    Fail,
    /// Diagnostic only: keep the seal's outputs of the last good step for this step and count
    /// it (`CoSimulation::held_seal_steps`). The seal's own state does not advance over a
    /// held step, so its stroke bookkeeping lags the piston by the held travel. Needs a unit
    /// that survives a failed step (the in-process seal; an FMU is terminated by a discard).
    Hold,
}

impl From<SealFailure> for sealdrag::cosim::SealFailure {
    fn from(f: SealFailure) -> Self {
        match f {
            SealFailure::Fail => Self::Fail,
            SealFailure::Hold => Self::Hold,
        }
    }
}

fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

fn parse_criterion(s: &str) -> Result<Criterion, String> {
    Criterion::parse(s).map_err(|e| e.to_string())
}

/// The setup of `sealdrag assess` from its arguments, checked: the sweep point's setup
/// ([`point::setup_of`], one home for how the options become a setup) with `--config` and
/// `--set`.
fn setup_of(args: &AssessArgs) -> anyhow::Result<Setup> {
    let o = PointOptions {
        step_s: args.step,
        max_settle_s: args.max_settle,
        temperature_c: args.temperature,
        backend: args.backend.into(),
        fmu_dir: sealdrag::cosim::fmu::default_fmu_dir(),
        adaptive: args.adaptive.then(|| sealdrag::cosim::AdaptiveParams {
            h_max_s: args.max_step,
            ..Default::default()
        }),
    };
    let mut setup = point::setup_of(&o);
    setup.cosim.seal_failure = args.seal_failure.into();
    setup.jobs = args.jobs;
    if let Some(path) = &args.config {
        let mut file = sealdrag::config::ParamSet {
            seal: setup.seal.clone(),
            hydraulics: setup.hydraulics.clone(),
            vehicle: setup.vehicle.clone(),
        };
        file.apply_file(path)?;
        (setup.seal, setup.hydraulics, setup.vehicle) = (file.seal, file.hydraulics, file.vehicle);
    }
    apply_sets(
        &args.set,
        &mut setup.seal,
        &mut setup.hydraulics,
        &mut setup.vehicle,
    )?;
    setup.follow_hydraulics();
    setup.run.limits.criterion = args.criterion;
    setup.run.limits.disc_runout_m = args.disc_runout;
    setup.run.history_cap = args.history_cap;
    let mut formats: Vec<sealdrag::assess::HistoryFormat> =
        args.history_format.iter().map(|&f| f.into()).collect();
    formats.sort_by_key(|f| *f as u8);
    formats.dedup();
    setup.run.history_out = sealdrag::assess::HistoryOut {
        every_s: args.history_every,
        formats,
    };
    setup.run.history_out.validate()?;
    if setup.run.history_cap < 2 {
        anyhow::bail!(
            "--history-cap {}: expected at least 2",
            setup.run.history_cap
        );
    }
    setup.cosim.validate()?;
    if setup.cosim.seal_failure == sealdrag::cosim::SealFailure::Hold
        && setup.backend == sealdrag::assess::Backend::Fmu
    {
        anyhow::bail!(
            "--seal-failure hold needs --backend in-process (an FMU is terminated by a discarded step)"
        );
    }
    Ok(setup)
}

/// The conditions to run: the file's, none beside a trace, or the built-in ones.
fn conditions_of(args: &AssessArgs, has_trace: bool) -> anyhow::Result<Vec<ConditionSpec>> {
    Ok(match &args.conditions {
        Some(p) => {
            let text =
                std::fs::read_to_string(p).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
            conditions_from_json(&text)?
        }
        None if has_trace => Vec::new(),
        None => builtin_conditions(),
    })
}

/// The verdict maps of a run: `--map`'s grid or the default one, and the rollback map beside
/// the default one.
struct Maps {
    grid: Option<VerdictMap>,
    rollback: Option<VerdictMap>,
}

const VERDICT_MAP: (&str, &str) = ("Verdict map", "verdict_map.svg");
const ROLLBACK_MAP: (&str, &str) = (
    "Rollback map: seal shear stiffness × pad stiffness",
    "rollback_map.svg",
);

impl Maps {
    fn run(
        args: &AssessArgs,
        setup: &Setup,
        specs: &[ConditionSpec],
        has_trace: bool,
    ) -> anyhow::Result<Self> {
        // The default maps go with the built-in conditions only.
        let defaults = args.conditions.is_none() && !has_trace && !args.no_map;
        let axes: Vec<map::Axis> = if !args.map.is_empty() {
            args.map
                .iter()
                .map(|a| map::parse_axis(a))
                .collect::<Result<_, _>>()?
        } else if defaults {
            map::default_axes(setup)
        } else {
            Vec::new()
        };
        let run = |axes: &[map::Axis]| {
            map::run_map(setup, specs, axes, |tasks| {
                progress::run_tasks(setup.jobs, tasks, "verdict map ", None)
            })
        };
        let grid = if axes.is_empty() {
            None
        } else {
            Some(run(&axes)?)
        };
        let rollback = if args.map.is_empty() && defaults {
            Some(run(&map::rollback_axes(setup))?)
        } else {
            None
        };
        Ok(Self { grid, rollback })
    }

    /// Each map that ran with its report title and figure file, in report order.
    fn titled(&self) -> Vec<(&VerdictMap, &'static str, &'static str)> {
        [(&self.grid, VERDICT_MAP), (&self.rollback, ROLLBACK_MAP)]
            .into_iter()
            .filter_map(|(m, (title, file))| m.as_ref().map(|m| (m, title, file)))
            .collect()
    }
}

/// Everything a run produced.
struct Outcome {
    /// One result per condition (or the trace) that ran.
    attempted: usize,
    runs: Vec<ConditionRun>,
    failures: Vec<String>,
    sensitivity: Option<String>,
    monte_carlo: Option<MonteCarlo>,
    maps: Maps,
}

impl Outcome {
    /// Run the conditions (or the trace), their history files streamed into `out`, then what
    /// builds on them: the sensitivity study, the Monte Carlo and the maps.
    fn run(
        args: &AssessArgs,
        setup: &Setup,
        specs: &[ConditionSpec],
        trace: Option<&Trace>,
        out: &Path,
    ) -> anyhow::Result<Self> {
        let results = match trace {
            Some(t) => vec![progress::run_trace(setup, t, out)],
            None => progress::run_all(setup, specs, "", Some(out))?,
        };
        let attempted = results.len();
        let (mut runs, mut failures) = (Vec::new(), Vec::new());
        for r in results {
            match r {
                Ok(r) => runs.push(r),
                Err(e) => failures.push(e.to_string()),
            }
        }
        // Only the conditions whose base run succeeded, so rows line up with `runs`.
        let ok: Vec<ConditionSpec> = specs
            .iter()
            .filter(|s| runs.iter().any(|r| r.name == s.condition.name))
            .cloned()
            .collect();
        let sensitivity = if args.sensitivity {
            Some(sensitivity::study(setup, &ok, &runs)?)
        } else {
            None
        };
        let monte_carlo = if args.samples > 0 && trace.is_none() && !specs.is_empty() {
            let p = McParams {
                samples: args.samples,
                seed: args.seed,
            };
            Some(montecarlo::run(
                setup,
                &ok,
                &tolerance::DEFAULT_TOLERANCES,
                &p,
                |tasks| progress::run_tasks(setup.jobs, tasks, "Monte Carlo ", None),
            )?)
        } else {
            None
        };
        let maps = Maps::run(args, setup, specs, trace.is_some())?;
        Ok(Self {
            attempted,
            runs,
            failures,
            sensitivity,
            monte_carlo,
            maps,
        })
    }

    /// What the report gets beside the library's sections: the maps' figures and tables, the
    /// contact fields of `--fields`, the sensitivity study and the conditions that failed.
    fn extra_sections(
        &self,
        out: &Path,
        setup: &Setup,
        specs: &[ConditionSpec],
        fields_of: &str,
    ) -> Result<String, AssessError> {
        let mut extra = String::new();
        for (m, title, file) in self.maps.titled() {
            create_dir(out)?;
            let svg = map::svg(m, title, setup.run.limits.drag_torque_nm);
            sealdrag::assess::output::write(&out.join(file), &svg)?;
            extra.push_str(&map::markdown(m, title, file));
        }
        let drawn = specs
            .iter()
            .find(|s| s.condition.name == fields_of)
            .and_then(|s| {
                let run = self.runs.iter().find(|r| r.name == s.condition.name);
                run.map(|r| (s, r))
            });
        if let Some((spec, run)) = drawn {
            create_dir(out)?;
            extra.push_str(&fields::write(out, setup, spec, run)?);
        }
        extra.push_str(self.sensitivity.as_deref().unwrap_or_default());
        if !self.failures.is_empty() {
            extra.push_str("## Conditions that failed\n\n");
            for f in &self.failures {
                extra.push_str(&format!("- {f}\n"));
            }
            extra.push('\n');
        }
        Ok(extra)
    }

    /// The console summary (without `--json`).
    fn print_summary(&self, setup: &Setup, out: &Path, elapsed: f64) {
        let runs = &self.runs;
        println!("{}", report::table_markdown(runs));
        println!("{}", report::verdict_markdown(runs, &setup.run.limits));
        println!(
            "{}",
            report::mechanism_markdown(runs, setup.run.limits.mechanism_tolerance_n)
        );
        if let Some(m) = &self.monte_carlo {
            println!("{}", montecarlo::markdown(m, runs));
        }
        for (m, title, file) in self.maps.titled() {
            println!("{}", map::markdown(m, title, file));
        }
        if let Some(s) = &self.sensitivity {
            println!("{s}");
        }
        for r in runs.iter().filter(|r| !r.steady) {
            eprintln!(
                "warning: {} did not reach steady state within {} s after release",
                r.name, setup.run.settle.max_settle_s
            );
        }
        println!(
            "Wrote {} (report.md, history files, SVG). Whole assessment: {:.1} s.",
            out.display(),
            elapsed
        );
    }
}

fn create_dir(out: &Path) -> Result<(), AssessError> {
    std::fs::create_dir_all(out).map_err(|e| AssessError::Io(format!("{}: {e}", out.display())))
}

/// `sealdrag assess`: run the conditions (or the trace), write the report directory and
/// print the summary (or the JSON).
pub fn run(args: AssessArgs) -> anyhow::Result<()> {
    let started = std::time::Instant::now();
    // A trace is read first: a malformed file fails before any loop is built.
    let trace = args.trace.as_deref().map(read_trace).transpose()?;
    let specs = conditions_of(&args, trace.is_some())?;
    let setup = setup_of(&args)?;
    if setup.backend == sealdrag::assess::Backend::Fmu {
        sealdrag::package::ensure_packaged(&setup.fmu_dir)?;
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/assess"));
    // The history files are written while the loops run.
    create_dir(&out)?;
    let o = Outcome::run(&args, &setup, &specs, trace.as_ref(), &out)?;
    let elapsed = started.elapsed().as_secs_f64();
    let extra = o.extra_sections(&out, &setup, &specs, &args.fields)?;
    let mc = o.monte_carlo.as_ref();
    write_outputs(
        &out,
        &o.runs,
        &setup,
        trace.as_ref(),
        mc,
        Some(&extra),
        elapsed,
    )?;
    if args.json {
        // serde_json writes NaN as null, which keeps the document valid.
        let doc = json_of(&o.runs, o.maps.grid.as_ref(), o.maps.rollback.as_ref(), mc);
        let text =
            serde_json::to_string(&doc).map_err(|e| AssessError::Io(format!("JSON: {e}")))?;
        println!("{text}");
    } else {
        o.print_summary(&setup, &out, elapsed);
    }
    if !o.failures.is_empty() {
        for f in &o.failures {
            eprintln!("error: {f}");
        }
        anyhow::bail!(
            "{} of {} conditions failed (the others are in {})",
            o.failures.len(),
            o.attempted,
            out.display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::ValueEnum;

    // The matches are exhaustive: a backend or failure policy added to the library fails to
    // compile here until the option has a value for it.
    #[test]
    fn every_library_value_has_an_option_value() {
        use sealdrag::assess::Backend as B;
        use sealdrag::cosim::SealFailure as F;
        let backend = |b: B| match b {
            B::Fmu => Backend::Fmu,
            B::InProcess => Backend::InProcess,
        };
        for b in Backend::value_variants() {
            assert_eq!(backend(B::from(*b)), *b);
        }
        let failure = |f: F| match f {
            F::Fail => SealFailure::Fail,
            F::Hold => SealFailure::Hold,
        };
        for f in SealFailure::value_variants() {
            assert_eq!(failure(F::from(*f)), *f);
        }
        use sealdrag::assess::HistoryFormat as H;
        let format = |f: H| match f {
            H::Csv => HistoryFormat::Csv,
            H::Parquet => HistoryFormat::Parquet,
        };
        for f in HistoryFormat::value_variants() {
            assert_eq!(format(H::from(*f)), *f);
        }
    }
}
