//! The progress bars of `sealdrag assess` (stderr): each batch of closed loops runs on the
//! library's work queue with one bar over the steps it may take.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sealdrag::assess::runner::max_steps;
use sealdrag::assess::{
    AssessError, ConditionRun, ConditionSpec, Setup, Task, Trace, build_profile, run_parallel_with,
    run_task,
};
use sealdrag::cosim::fmu::FmuLoader;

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

/// [`sealdrag::assess::run_trace`] with a progress bar.
pub fn run_trace(setup: &Setup, trace: &Trace) -> Result<ConditionRun, AssessError> {
    let total = max_steps(&trace.profile(), &setup.run.settle, setup.cosim.step_s);
    let pb = bar(total);
    pb.set_message(trace.name.clone());
    let r = sealdrag::assess::run_trace(setup, trace, &mut |n| pb.inc(n))
        .map_err(|e| AssessError::Condition(format!("{}: {e}", trace.name)));
    pb.finish_and_clear();
    r
}

/// Run all conditions of one setup with one progress bar; one result per condition, in
/// order (a failed condition does not stop the others).
pub fn run_all(setup: &Setup, specs: &[ConditionSpec], label: &str) -> Result<Runs, AssessError> {
    let tasks: Vec<Task> = specs.iter().map(|s| (setup, s)).collect();
    let names: Vec<&str> = specs.iter().map(|s| s.condition.name.as_str()).collect();
    run_tasks(setup.jobs, &tasks, &format!("{label}{}", names.join(", ")))
}

/// Run independent (setup, condition) loops on `jobs` threads with one progress bar; results
/// in task order.
pub fn run_tasks(jobs: usize, tasks: &[Task], label: &str) -> Result<Runs, AssessError> {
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
        let r = run_task(fmus, t, &mut |n| {
            done += n;
            pb.inc(n);
        })?;
        // A run that settled early: count the steps it did not need.
        pb.inc(budget.saturating_sub(done));
        Ok(r)
    });
    pb.finish_and_clear();
    Ok(results)
}
