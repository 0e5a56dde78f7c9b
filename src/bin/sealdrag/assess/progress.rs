//! The progress bars of `sealdrag assess` (stderr): each batch of closed loops runs on the
//! library's work queue with one bar over the steps it may take.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sealdrag::assess::runner::max_steps;
use sealdrag::assess::{
    AssessError, ConditionRun, ConditionSpec, HistoryWriter, Setup, Task, Trace, build_profile,
    report, run_parallel_with, run_task, run_task_into,
};
use sealdrag::cosim::fmu::FmuLoader;
use std::path::Path;

/// One closed loop's result per task, in task order.
pub type Runs = Vec<Result<ConditionRun, AssessError>>;

fn bar(total: u64) -> ProgressBar {
    let pb = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{msg:24} [{bar:40}] {percent:>3}% {elapsed_precise} eta {eta}",
    ) {
        pb.set_style(style.progress_chars("=> "));
    }
    pb
}

/// The history files of the run `name` of `setup` in `dir` (`trace`: a trace's interval).
fn history_writer(
    dir: &Path,
    setup: &Setup,
    name: &str,
    trace: bool,
) -> Result<HistoryWriter, AssessError> {
    let out = &setup.run.history_out;
    HistoryWriter::create(
        dir,
        &report::slug(name),
        out.every_ticks(trace, setup.cosim.step_s),
        &out.formats,
    )
}

/// [`sealdrag::assess::run_trace_into`] with a progress bar, its history files streamed into
/// `dir`.
pub fn run_trace(setup: &Setup, trace: &Trace, dir: &Path) -> Result<ConditionRun, AssessError> {
    let total = max_steps(&trace.profile(), &setup.run.settle, setup.cosim.step_s);
    let pb = bar(total);
    pb.set_message(trace.name.clone());
    let r = history_writer(dir, setup, &trace.name, true).and_then(|mut files| {
        let r = sealdrag::assess::run_trace_into(setup, trace, &mut files, &mut |n| pb.inc(n))?;
        files.finish()?;
        Ok(r)
    });
    pb.finish_and_clear();
    r.map_err(|e| AssessError::Condition(format!("{}: {e}", trace.name)))
}

/// Run all conditions of one setup with one progress bar; one result per condition, in
/// order (a failed condition does not stop the others). With `dir`, each run's history
/// files are streamed there.
pub fn run_all(
    setup: &Setup,
    specs: &[ConditionSpec],
    label: &str,
    dir: Option<&Path>,
) -> Result<Runs, AssessError> {
    let tasks: Vec<Task> = specs.iter().map(|s| (setup, s)).collect();
    let names: Vec<&str> = specs.iter().map(|s| s.condition.name.as_str()).collect();
    run_tasks(
        setup.jobs,
        &tasks,
        &format!("{label}{}", names.join(", ")),
        dir,
    )
}

/// Run independent (setup, condition) loops on `jobs` threads with one progress bar; results
/// in task order. With `dir`, each run's history files are streamed there.
pub fn run_tasks(
    jobs: usize,
    tasks: &[Task],
    label: &str,
    dir: Option<&Path>,
) -> Result<Runs, AssessError> {
    // The Table 5 profile's length bounds each task's steps (the vehicle route keeps its
    // times).
    let mut budgeted = Vec::with_capacity(tasks.len());
    for t in tasks {
        let (setup, s) = t;
        let p = build_profile(&s.profile_spec(), &setup.rule)?;
        budgeted.push((t, max_steps(&p, &setup.run.settle, setup.cosim.step_s)));
    }
    let pb = bar(budgeted.iter().map(|(_, b)| b).sum());
    pb.set_message(label.to_string());
    let results = run_parallel_with(jobs, &budgeted, FmuLoader::default, |fmus, (t, budget)| {
        let mut done = 0;
        let mut on_steps = |n| {
            done += n;
            pb.inc(n);
        };
        let r = match dir {
            Some(dir) => {
                let (setup, spec) = t;
                let mut files = history_writer(dir, setup, &spec.condition.name, false)
                    .map_err(|e| AssessError::Condition(format!("{}: {e}", spec.condition.name)))?;
                let r = run_task_into(fmus, t, &mut files, &mut on_steps)?;
                files.finish()?;
                r
            }
            None => run_task(fmus, t, &mut on_steps)?,
        };
        // A run that settled early: count the steps it did not need.
        pb.inc(budget.saturating_sub(done));
        Ok(r)
    });
    pb.finish_and_clear();
    Ok(results)
}
