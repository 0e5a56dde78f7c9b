//! Item 6: what the Monte Carlo costs (issue 23). One condition-2 loop's CPU time in a ready
//! process, in-process, with the variable-step master (`loop_cpu_s_condition_2`) and with
//! the fixed step beside it; and the Monte Carlo of `sealdrag assess` (the default tolerances,
//! seed 22, the three built-in conditions, in-process, the variable-step master) on 2 local
//! workers (`mc_wall_s_200x3` at 200 samples) and on 1 (`mc_scaling_2_over_1`).

use anyhow::Context;
use sealdrag::assess::montecarlo::{self, McParams};
use sealdrag::assess::point::{PointOptions, setup_of};
use sealdrag::assess::tolerance::DEFAULT_TOLERANCES;
use sealdrag::assess::{Setup, builtin_conditions, run_one, run_parallel_with, run_task};
use sealdrag::cosim::AdaptiveParams;
use sealdrag::cosim::fmu::FmuLoader;
use std::time::Instant;

/// The figures of item 6.
#[derive(Debug, Clone, Copy)]
pub struct McFigures {
    /// CPU seconds of one condition-2 loop, variable-step master (median of [`TIMED_LOOPS`]).
    pub loop_cpu_s: f64,
    /// The same loop at the fixed step (no target; for comparison).
    pub loop_cpu_s_fixed: f64,
    /// Samples of the sweep (each runs the three conditions).
    pub samples: usize,
    /// Wall seconds of the sweep on 2 workers and on 1.
    pub wall_s_2: f64,
    pub wall_s_1: f64,
}

impl McFigures {
    pub fn scaling(&self) -> f64 {
        self.wall_s_1 / self.wall_s_2
    }

    pub fn nan(samples: usize) -> Self {
        Self {
            loop_cpu_s: f64::NAN,
            loop_cpu_s_fixed: f64::NAN,
            samples,
            wall_s_2: f64::NAN,
            wall_s_1: f64::NAN,
        }
    }
}

/// CPU time of the calling thread \[s\]: `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`, which
/// brings the running thread's account up to date (Linux's /proc/thread-self/schedstat is
/// updated only at scheduler ticks, 4 ms apart on a 250 Hz kernel: ±4 ms on a 0.1 s loop);
/// wall time where there is no such clock.
fn thread_cpu_s(wall: Instant) -> f64 {
    #[cfg(target_os = "linux")]
    if let Ok(t) = nix::time::clock_gettime(nix::time::ClockId::CLOCK_THREAD_CPUTIME_ID) {
        return t.tv_sec() as f64 + t.tv_nsec() as f64 * 1e-9;
    }
    wall.elapsed().as_secs_f64()
}

fn setup(adaptive: bool) -> Setup {
    setup_of(&PointOptions {
        adaptive: adaptive.then(AdaptiveParams::default),
        ..PointOptions::default()
    })
}

/// Timed loops of [`loop_cpu`], after one untimed loop.
pub const TIMED_LOOPS: usize = 5;

/// CPU seconds of one condition-2 loop in this thread: the median of [`TIMED_LOOPS`] loops
/// after a first one, which pays what a process builds once. The same loop costs the same
/// instructions every time, so the spread is the machine's (a shared host's neighbours).
fn loop_cpu(adaptive: bool) -> anyhow::Result<f64> {
    let setup = setup(adaptive);
    let spec = builtin_conditions()
        .into_iter()
        .find(|c| c.condition.name == "condition 2")
        .context("no built-in condition 2")?;
    run_one(&setup, &spec, &mut |_| {})?;
    let mut cpu = Vec::with_capacity(TIMED_LOOPS);
    for _ in 0..TIMED_LOOPS {
        let t0 = Instant::now();
        let c0 = thread_cpu_s(t0);
        run_one(&setup, &spec, &mut |_| {})?;
        cpu.push(thread_cpu_s(t0) - c0);
    }
    Ok(super::median(&mut cpu))
}

/// Wall seconds of the Monte Carlo of `samples` on `jobs` workers.
fn sweep(samples: usize, jobs: usize) -> anyhow::Result<f64> {
    let setup = setup(true);
    let p = McParams {
        samples,
        ..McParams::default()
    };
    let t0 = Instant::now();
    let mc = montecarlo::run(
        &setup,
        &builtin_conditions(),
        &DEFAULT_TOLERANCES,
        &p,
        |tasks| {
            Ok(run_parallel_with(
                jobs,
                tasks,
                FmuLoader::default,
                |f, t| run_task(f, t, &mut |_| {}),
            ))
        },
    )?;
    let wall = t0.elapsed().as_secs_f64();
    let failed: usize = mc.conditions.iter().map(|c| c.failed).sum();
    anyhow::ensure!(failed == 0, "{failed} Monte Carlo runs failed");
    Ok(wall)
}

pub fn measure(samples: usize) -> anyhow::Result<McFigures> {
    Ok(McFigures {
        loop_cpu_s: loop_cpu(true).context("condition-2 loop, variable step")?,
        loop_cpu_s_fixed: loop_cpu(false).context("condition-2 loop, fixed step")?,
        samples,
        wall_s_2: sweep(samples, 2).context("Monte Carlo on 2 workers")?,
        wall_s_1: sweep(samples, 1).context("Monte Carlo on 1 worker")?,
    })
}
