//! Independent closed loops on a work queue: the map, the Monte Carlo and the command's
//! conditions all run their (setup, condition) pairs through [`run_parallel_with`], each pair
//! on its own pair of instances (FMU instances share nothing). Each worker holds an
//! [`FmuLoader`]: it unzips and loads the FMUs once and instantiates them per run.

use super::{
    AssessError, ConditionRun, ConditionSpec, HistorySink, NoHistory, Setup, run_one_into,
};
use crate::cosim::fmu::FmuLoader;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One closed loop to run: a setup and a condition.
pub type Task<'a> = (&'a Setup, &'a ConditionSpec);

/// `f` of every item on a work queue of `jobs` threads (1: in the calling thread); results in
/// item order. A panic in `f` is raised again in the caller.
pub fn run_parallel<T: Sync, R: Send>(
    jobs: usize,
    items: &[T],
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    run_parallel_with(jobs, items, || (), |_, item| f(item))
}

/// [`run_parallel`] with a state per worker, made by `init` when the worker starts and
/// passed to each of its calls of `f` (an [`FmuLoader`]: one load per worker).
pub fn run_parallel_with<W, T: Sync, R: Send>(
    jobs: usize,
    items: &[T],
    init: impl Fn() -> W + Sync,
    f: impl Fn(&mut W, &T) -> R + Sync,
) -> Vec<R> {
    let jobs = jobs.clamp(1, items.len().max(1));
    if jobs == 1 {
        let mut w = init();
        return items.iter().map(|item| f(&mut w, item)).collect();
    }
    let next = AtomicUsize::new(0);
    let mut indexed: Vec<(usize, R)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..jobs)
            .map(|_| {
                scope.spawn(|| {
                    let (mut w, mut done) = (init(), Vec::new());
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some(item) = items.get(k) else { break };
                        done.push((k, f(&mut w, item)));
                    }
                    done
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            .collect()
    });
    indexed.sort_by_key(|(k, _)| *k);
    indexed.into_iter().map(|(_, r)| r).collect()
}

/// One task on a fresh loop of its setup's backend (FMUs through the worker's `loader`); an
/// error names the condition.
pub fn run_task(
    loader: &mut FmuLoader,
    task: &Task,
    on_steps: &mut dyn FnMut(u64),
) -> Result<ConditionRun, AssessError> {
    run_task_into(loader, task, &mut NoHistory, on_steps)
}

/// [`run_task`] writing the history rows to `sink` while the loop runs.
pub fn run_task_into(
    loader: &mut FmuLoader,
    (setup, spec): &Task,
    sink: &mut dyn HistorySink,
    on_steps: &mut dyn FnMut(u64),
) -> Result<ConditionRun, AssessError> {
    run_one_into(loader, setup, spec, sink, on_steps)
        .map_err(|e| AssessError::Condition(format!("{}: {e}", spec.condition.name)))
}

#[cfg(test)]
mod tests {
    use super::run_parallel;

    /// Results come back in item order whatever thread ran them, and each item runs once.
    #[test]
    fn results_in_item_order_each_once() {
        let items: Vec<u64> = (0..97).collect();
        let calls = std::sync::atomic::AtomicUsize::new(0);
        for jobs in [1, 2, 5, 200] {
            calls.store(0, std::sync::atomic::Ordering::Relaxed);
            let out = run_parallel(jobs, &items, |&x| {
                calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                x * x
            });
            assert_eq!(out, items.iter().map(|x| x * x).collect::<Vec<_>>());
            assert_eq!(
                calls.load(std::sync::atomic::Ordering::Relaxed),
                items.len()
            );
        }
        assert!(run_parallel(4, &[] as &[u64], |&x| x).is_empty());
    }
}
