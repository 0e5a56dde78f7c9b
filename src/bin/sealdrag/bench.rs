//! `sealdrag bench`: speed figures of the seal solver and the FMU, measured in one run on the
//! current machine (issue 4). Benchmarks, not tests: nothing here asserts a time.
//!
//! 1. Cold point solves at 20 fixed (velocity, pressure, temperature) points spanning the
//!    operating range, reference point-SOR solver vs the default solver: median time of each,
//!    their ratio, and the largest relative friction difference.
//! 2. A warm communication step (small input change from the previous step) vs a cold solve.
//! 3. Default-solver time per cold solve on 40×20, 80×40, 160×80 and the growth factor.
//! 4. The packaged SealDrag.fmu through its C ABI over 22 s at 0.1 ms steps: wall time and
//!    real-time factor (simulated seconds per wall second), on a sliding-heavy history (strokes
//!    at 10 mm/s: `fmu_real_time_factor`, issue 11) and on the condition-2-like input, which
//!    never leaves the stuck phase (`fmu_real_time_factor_stuck`, the figure issue 4 had);
//!    4s: the sliding history in-process, without the FMI layer.
//! 5. Condition 2 of the drag assessment (as `sealdrag assess` runs it, settle included)
//!    through both packaged FMUs in the project's master (`sealdrag::cosim`) at h = 0.1 ms:
//!    `closed_loop_real_time_factor`.
//!
//! 6. The Monte Carlo's cost (bench/montecarlo.rs): one condition-2 loop's CPU time in a
//!    ready process, and `--mc-samples` Latin-hypercube samples × the three conditions on 2
//!    workers and on 1 (`loop_cpu_s_condition_2`, `mc_wall_s_200x3`, `mc_scaling_2_over_1`).
//!
//! 7. A long measured trace (bench/trace.rs): an hour of pressure with 198 brake events,
//!    replayed as `sealdrag assess --trace --adaptive --backend in-process` in a child process:
//!    its wall time and peak memory (`trace_hour_wall_s`, `trace_hour_peak_rss_mb`).
//!
//! Each headline figure is printed with its target and pass/fail (`targets` in the JSON);
//! the bench reports them, it asserts none.
//!
//! Times are wall-clock medians (the machine is shared; the load average is printed with
//! the figures so a reader can judge them).

use std::time::Instant;

use anyhow::Context;

mod montecarlo;
mod trace;

use sealdrag::seal::{SealDrag, SealInput, SealParams, SolverKind, solve_point};

/// Command-line arguments of `sealdrag bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Repetitions per point for the default solver (the median is reported).
    #[arg(long, default_value_t = 5)]
    pub repeats: usize,
    /// Simulated seconds of the condition-2-like run (item 4).
    #[arg(long, default_value_t = 22.0)]
    pub duration_s: f64,
    /// The packaged FMU driven through its C ABI in item 4 [default: SealDrag.fmu where
    /// `sealdrag package` writes it, beside this executable's target/<profile>/, packaged first
    /// if missing or older than the executable, so any working directory will do; if that
    /// fails, SealDrag is driven in-process and the output says so]. Item 5 loads
    /// BrakeHydraulics.fmu from the same directory.
    #[arg(long)]
    pub fmu: Option<std::path::PathBuf>,
    /// Run only these items (comma separated, e.g. `1,4`; for profiling); default all.
    #[arg(long, value_delimiter = ',')]
    pub items: Vec<u32>,
    /// Wall-time budget of one reference (SOR) point solve [s]: each runs in a child process
    /// (`--reference-point`), killed and reported as unfinished past the budget (at some
    /// points the reference's iterate leaves the GW table and each evaluation integrates).
    #[arg(long, default_value_t = 30.0)]
    pub reference_budget_s: f64,
    /// Latin-hypercube samples of item 6's Monte Carlo (each runs the three conditions);
    /// `mc_wall_s_200x3` has its target at 200.
    #[arg(long, default_value_t = 200)]
    pub mc_samples: usize,
    /// Seconds of item 7's pressure trace (its brake events in proportion: 198 in an hour);
    /// `trace_hour_wall_s` and `trace_hour_peak_rss_mb` have their targets at 3600.
    #[arg(long, value_name = "S", default_value_t = trace::HOUR_S)]
    pub trace_s: f64,
    /// Internal: replay this trace as item 7's child and print its peak memory.
    #[arg(
        long,
        hide = true,
        value_name = "FILE.csv",
        requires = "trace_child_out"
    )]
    pub trace_child: Option<std::path::PathBuf>,
    /// Internal, with `--trace-child`: the child's output directory.
    #[arg(long, hide = true, value_name = "DIR")]
    pub trace_child_out: Option<std::path::PathBuf>,
    /// Internal: time one reference cold solve of BENCH_POINTS[i] in this process and print
    /// `{"s": seconds, "friction_n": F}` (or `{"error": ...}`).
    #[arg(long, hide = true)]
    pub reference_point: Option<usize>,
    /// Internal, with `--reference-point`: roughness_realisation_scale.
    #[arg(long, hide = true, default_value_t = 0.0)]
    pub roughness: f64,
}

/// The 20 operating points of item 1: velocity [m/s] (> 0 extension), pressure [Pa],
/// temperature [°C]; both directions, 0.1–10 MPa, 23–135 °C.
const BENCH_POINTS: [(f64, f64, f64); 20] = [
    (0.001, 1e6, 23.0),
    (0.001, 5e6, 23.0),
    (0.01, 5e6, 80.0),
    (-0.001, 1e6, 23.0),
    (-0.01, 3e6, 23.0),
    (0.0001, 0.1e6, 23.0),
    (-0.0001, 0.1e6, 60.0),
    (0.005, 2e6, 60.0),
    (-0.005, 2e6, 100.0),
    (0.02, 8e6, 23.0),
    (-0.02, 8e6, 80.0),
    (0.05, 10e6, 135.0),
    (-0.05, 10e6, 23.0),
    (0.001, 0.5e6, 135.0),
    (-0.001, 0.5e6, 100.0),
    (0.1, 4e6, 60.0),
    (-0.1, 4e6, 23.0),
    (0.0005, 6e6, 120.0),
    (-0.002, 1.5e6, 40.0),
    (0.003, 3e6, 135.0),
];

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn params_with(kind: SolverKind, nx: usize, ny: usize) -> anyhow::Result<SealParams> {
    params_rough(kind, nx, ny, 0.0)
}

/// Parameters with a roughness realisation amplitude (0 = the axisymmetric default, whose
/// solve is reduced to one column; 1 = the paper's node-level roughness of eq. 6, a 2-D solve).
fn params_rough(
    kind: SolverKind,
    nx: usize,
    ny: usize,
    roughness_scale: f64,
) -> anyhow::Result<SealParams> {
    let mut p = SealParams::default();
    p.set("roughness_realisation_scale", roughness_scale)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    p.set_solver_kind(kind);
    p.set("grid_nx", nx as f64)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    p.set("grid_ny", ny as f64)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(p)
}

fn input(point: (f64, f64, f64)) -> SealInput {
    SealInput {
        velocity_mps: point.0,
        pressure_pa: point.1,
        temperature_c: point.2,
    }
}

/// Median wall time [s] of `repeats` cold solves and the friction of the last one.
fn time_cold(params: &SealParams, inp: &SealInput, repeats: usize) -> anyhow::Result<(f64, f64)> {
    let mut times = Vec::with_capacity(repeats);
    let mut friction = f64::NAN;
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        let sol = solve_point(params, inp)
            .map_err(|e| anyhow::anyhow!("solve at {inp:?} failed: {e}"))?;
        times.push(t.elapsed().as_secs_f64());
        friction = sol.friction_n;
    }
    Ok((median(&mut times), friction))
}

/// Item 1.
struct PointFigures {
    /// Points where the default solver converged, and its median time over them.
    default_converged: usize,
    default_median_all_s: f64,
    /// Points where a solver did not converge (not in the figures), and why.
    failed: Vec<((f64, f64, f64), String)>,
    reference_median_s: f64,
    default_median_s: f64,
    ratio: f64,
    max_friction_rel_diff: f64,
}

/// One reference cold solve in a child process with a wall-time budget: Ok(Some((s, F))),
/// Ok(None) if it did not converge, Err if it ran out of budget or the child failed.
fn reference_in_child(
    i: usize,
    roughness_scale: f64,
    budget_s: f64,
) -> anyhow::Result<Option<(f64, f64)>> {
    use std::io::Read;
    let exe = std::env::current_exe().context("own executable")?;
    let mut child = std::process::Command::new(exe)
        .args([
            "bench",
            "--reference-point",
            &i.to_string(),
            "--roughness",
            &roughness_scale.to_string(),
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .context("spawn the reference child")?;
    let t0 = Instant::now();
    loop {
        if child.try_wait()?.is_some() {
            break;
        }
        if t0.elapsed().as_secs_f64() > budget_s {
            let _ = child.kill();
            let _ = child.wait();
            anyhow::bail!("reference solve not finished within {budget_s} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let mut out = String::new();
    if let Some(mut so) = child.stdout.take() {
        so.read_to_string(&mut out)?;
    }
    let v: serde_json::Value = serde_json::from_str(out.trim()).context("child output")?;
    match (v["s"].as_f64(), v["friction_n"].as_f64()) {
        (Some(s), Some(f)) => Ok(Some((s, f))),
        _ => Ok(None),
    }
}

/// The child side of [`reference_in_child`].
fn reference_point_child(i: usize, roughness_scale: f64) -> anyhow::Result<()> {
    let pt = *BENCH_POINTS.get(i).context("point index")?;
    let params = params_rough(SolverKind::ReferenceSor, 40, 20, roughness_scale)?;
    let j = match time_cold(&params, &input(pt), 1) {
        Ok((s, f)) => serde_json::json!({"s": s, "friction_n": f}),
        Err(e) => serde_json::json!({"error": format!("{e:#}")}),
    };
    println!("{j}");
    Ok(())
}

fn point_solves(
    repeats: usize,
    roughness_scale: f64,
    budget_s: f64,
) -> anyhow::Result<PointFigures> {
    let default = params_rough(SolverKind::Fast, 40, 20, roughness_scale)?;
    let (mut tr, mut tf, mut tf_all) = (Vec::new(), Vec::new(), Vec::new());
    let mut max_rel: f64 = f64::NAN;
    let mut failed = Vec::new();
    for (i, &pt) in BENCH_POINTS.iter().enumerate() {
        let inp = input(pt);
        let fast = time_cold(&default, &inp, repeats);
        if let Ok((t, _)) = &fast {
            tf_all.push(*t);
        }
        let reference = reference_in_child(i, roughness_scale, budget_s);
        // A point where either solver does not converge (or the reference runs out of its
        // budget) is reported, not timed.
        let (Ok(Some((t_ref, f_ref))), Ok((t_fast, f_fast))) = (&reference, &fast) else {
            let why = |r: String| r.chars().take(60).collect::<String>();
            failed.push((
                pt,
                match (&reference, &fast) {
                    (Err(e), _) => why(format!("reference: {e}")),
                    (Ok(None), _) => "reference: not converged".into(),
                    (_, Err(e)) => why(format!("default: {e}")),
                    _ => String::new(),
                },
            ));
            continue;
        };
        tr.push(*t_ref);
        tf.push(*t_fast);
        let rel = (f_fast - f_ref).abs() / f_ref.abs().max(1e-12);
        max_rel = if max_rel.is_nan() {
            rel
        } else {
            max_rel.max(rel)
        };
    }
    let (mr, mf) = (median(&mut tr), median(&mut tf));
    Ok(PointFigures {
        default_converged: tf_all.len(),
        default_median_all_s: median(&mut tf_all),
        failed,
        reference_median_s: mr,
        default_median_s: mf,
        ratio: mr / mf,
        max_friction_rel_diff: max_rel,
    })
}

/// Item 2: a sliding communication step after a small input change, vs a cold solve there.
struct WarmFigures {
    /// Mean communication step of the ramp (each one implicit film step, warm).
    warm_step_s: f64,
    /// Its median.
    warm_solve_s: f64,
    cold_solve_s: f64,
    ratio: f64,
}

fn warm_vs_cold(repeats: usize, roughness_scale: f64) -> anyhow::Result<WarmFigures> {
    let params = params_rough(SolverKind::Fast, 40, 20, roughness_scale)?;
    let dt = 1e-4;
    // Sliding at 5 mm/s under 2 MPa, 60 °C (the rough seal: 1 mm/s, 5 MPa, 23 °C, where its
    // 2-D solve converges), then 0.1 ms steps of a 5 MPa/s ramp (500 Pa per step).
    let base = if roughness_scale == 0.0 {
        (0.005, 2e6, 60.0)
    } else {
        (0.001, 5e6, 23.0)
    };
    let (mut warm, mut cold) = (Vec::new(), Vec::new());
    let mut seal = SealDrag::new(params.clone()).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut inp = input(base);
    // Until the seal has broken away and slides (then a few steady steps).
    let mut sliding_for = 0;
    for _ in 0..20_000 {
        let out = seal.step(&inp, dt).map_err(|e| anyhow::anyhow!("{e}"))?;
        if !out.stuck {
            sliding_for += 1;
            if sliding_for >= 5 {
                break;
            }
        }
    }
    anyhow::ensure!(sliding_for >= 5, "the seal did not break away");
    for _ in 0..(10 * repeats.max(3)) {
        inp.pressure_pa += 500.0;
        let t = Instant::now();
        seal.step(&inp, dt).map_err(|e| anyhow::anyhow!("{e}"))?;
        warm.push(t.elapsed().as_secs_f64());
    }
    for _ in 0..repeats.max(3) {
        let t = Instant::now();
        solve_point(&params, &inp).map_err(|e| anyhow::anyhow!("{e}"))?;
        cold.push(t.elapsed().as_secs_f64());
    }
    // Every sliding step is one implicit film step (no skipping since the time terms): the
    // step's mean and its median; the cold solve: median.
    let w = warm.iter().sum::<f64>() / warm.len().max(1) as f64;
    let (ws, c) = (median(&mut warm), median(&mut cold));
    Ok(WarmFigures {
        warm_step_s: w,
        warm_solve_s: ws,
        cold_solve_s: c,
        ratio: w / c,
    })
}

/// Item 3.
fn grid_growth(repeats: usize, roughness_scale: f64) -> anyhow::Result<Vec<(usize, usize, f64)>> {
    // (The rough seal's 2-D solve does not converge at 1 MPa: 5 MPa there.)
    let inp = input(if roughness_scale == 0.0 {
        (0.001, 1e6, 23.0)
    } else {
        (0.001, 5e6, 23.0)
    });
    let mut out = Vec::new();
    for (nx, ny) in [(40, 20), (80, 40), (160, 80)] {
        let params = params_rough(SolverKind::Fast, nx, ny, roughness_scale)?;
        let reps = if nx >= 160 { repeats.min(3) } else { repeats };
        // A grid where the solve does not converge is reported (NaN), not fatal.
        let t = match time_cold(&params, &inp, reps) {
            Ok((t, _)) => t,
            Err(e) => {
                eprintln!("item 3 ({nx}x{ny}, roughness {roughness_scale}): {e:#}");
                f64::NAN
            }
        };
        out.push((nx, ny, t));
    }
    Ok(out)
}

/// Condition-2-like input (paper Fig. 17, two apply/release cycles): pressure ramps to 5 MPa
/// in 1 s, holds, releases in 0.5 s, rests; the piston velocity follows the fluid volume
/// pushed past the seal (extension while pressure rises, retraction on release), a few
/// tenths of a mm/s.
fn condition2_like(t: f64) -> SealInput {
    let period = 11.0;
    let tc = t % period;
    let p_max = 5e6;
    let (p, v) = if tc < 1.0 {
        (p_max * tc, 1.2e-4)
    } else if tc < 6.0 {
        (p_max, 0.0)
    } else if tc < 6.5 {
        (p_max * (1.0 - (tc - 6.0) / 0.5), -2.4e-4)
    } else {
        (0.0, 0.0)
    };
    SealInput {
        velocity_mps: v,
        pressure_pa: p,
        temperature_c: 60.0,
    }
}

/// Item 4 (in-process: the FMU's C ABI importer is used when available, see `run`).
struct LoopFigures {
    steps: usize,
    /// Steps that ran a contact solve (solver_iterations > 0); the others reused the
    /// breakaway solve while stuck or skipped within the tolerance.
    solved_steps: usize,
    wall_s: f64,
    real_time_factor: f64,
    via: &'static str,
}

/// Item 4 through the FMU's C ABI: our own importer (`fmi2::import`) loads the packaged
/// `.fmu` (unzips, dlopens the binary) and a Rust loop steps it over `input` (at 60 °C, the
/// temperature of both histories, set once before initialisation).
fn fmu_run(
    fmu: &std::path::Path,
    duration_s: f64,
    input: fn(f64) -> SealInput,
    via: &'static str,
) -> anyhow::Result<LoopFigures> {
    use sealdrag::fmi2::import::Fmu2Slave;
    let mut s = Fmu2Slave::load(fmu, "bench").map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let vv = s
        .vr("piston_velocity")
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let vp = s
        .vr("seal_pressure")
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let vt = s
        .vr("seal_temperature")
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    s.set_real(
        vt,
        input(0.0).temperature_c + sealdrag::units::KELVIN_OFFSET,
    )
    .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let vi = s
        .vr("solver_iterations")
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    s.initialize(0.0).map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let dt = 1e-4;
    let steps = (duration_s / dt).round() as usize;
    let mut solved_steps = 0;
    let t0 = Instant::now();
    for k in 0..steps {
        let inp = input(k as f64 * dt);
        s.set_reals(&[vv, vp], &[inp.velocity_mps, inp.pressure_pa])
            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        let st = s.do_step(dt).map_err(|e| anyhow::anyhow!("{e:?}"))?;
        if st != sealdrag::fmi2::types::fmi2OK {
            anyhow::bail!("fmi2DoStep returned {st} at step {k}");
        }
        if s.get_integer(vi).map_err(|e| anyhow::anyhow!("{e:?}"))? > 0 {
            solved_steps += 1;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let _ = s.terminate();
    Ok(LoopFigures {
        steps,
        solved_steps,
        wall_s: wall,
        real_time_factor: duration_s / wall,
        via,
    })
}

const VIA_FMU: &str = "packaged SealDrag.fmu through its C ABI (fmi2::import)";

/// Item 5: the closed loop of the assessment.
struct ClosedLoopFigures {
    /// Simulated time of the run (profile, then settle until steady or `max_settle_s`) [s].
    simulated_s: f64,
    steps: u64,
    wall_s: f64,
    real_time_factor: f64,
    peak_pressure_pa: f64,
    steady: bool,
}

/// The setup `sealdrag assess` runs with its default arguments (FMU backend, the library's
/// default step, temperature and settle limit, the built-in parameters), FMUs from `fmu_dir`.
fn assessment_setup(fmu_dir: &std::path::Path) -> sealdrag::assess::Setup {
    use sealdrag::assess::point::{PointOptions, setup_of};
    setup_of(&PointOptions {
        backend: sealdrag::assess::Backend::Fmu,
        fmu_dir: fmu_dir.to_path_buf(),
        ..PointOptions::default()
    })
}

/// Item 5: condition 2 (two apply/release cycles over 22 s, then the settle) through both
/// packaged FMUs in the project's master, h = 0.1 ms. Loading and initialising the FMUs is
/// not timed; the run is `run_condition` exactly as `sealdrag assess` calls it.
fn closed_loop_run(fmu_dir: &std::path::Path) -> anyhow::Result<ClosedLoopFigures> {
    let setup = assessment_setup(fmu_dir);
    anyhow::ensure!(
        setup.cosim.step_s == 1e-4,
        "the master's default step is not 0.1 ms"
    );
    let spec = sealdrag::assess::builtin_conditions()
        .into_iter()
        .find(|c| c.condition.name == "condition 2")
        .context("no built-in condition 2")?;
    let drive = sealdrag::assess::drive_of(&setup, &spec)?;
    let opts = sealdrag::assess::RunOptions {
        target_pressure_pa: drive.target_pressure_pa,
        ..setup.run.clone()
    };
    let mut sim = sealdrag::cosim::fmu::load(
        &setup.fmu_dir,
        &setup.seal,
        &drive.hydraulics,
        setup.cosim.clone(),
    )?;
    let t0 = Instant::now();
    let run = sealdrag::assess::run_condition(&mut sim, &drive.profile, &opts, |_| {})?;
    let wall = t0.elapsed().as_secs_f64();
    Ok(ClosedLoopFigures {
        simulated_s: run.t_end_s,
        steps: run.steps,
        wall_s: wall,
        real_time_factor: run.t_end_s / wall,
        peak_pressure_pa: run.indices.peak_pressure_pa,
        steady: run.steady,
    })
}

fn closed_input_run(duration_s: f64) -> anyhow::Result<LoopFigures> {
    let params = params_with(SolverKind::Fast, 40, 20)?;
    let dt = 1e-4;
    let steps = (duration_s / dt).round() as usize;
    let mut seal = SealDrag::new(params).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut solved_steps = 0;
    let t0 = Instant::now();
    for k in 0..steps {
        let inp = condition2_like(k as f64 * dt);
        let out = seal
            .step(&inp, dt)
            .map_err(|e| anyhow::anyhow!("step {k} at t = {} s: {e}", k as f64 * dt))?;
        if out.solver_iterations > 0 {
            solved_steps += 1;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    Ok(LoopFigures {
        steps,
        solved_steps,
        wall_s: wall,
        real_time_factor: duration_s / wall,
        via: "in-process SealDrag (no packaged FMU found; run `sealdrag package` first)",
    })
}

/// A sliding-heavy history (the condition-2-like one never leaves the stuck phase: 0.12 mm
/// of travel is below the breakaway deflection): strokes of 0.24 s, extension at 10 mm/s
/// under a pressure ramp 0.5→2 MPa, hold, retraction at 10 mm/s, rest, at 60 °C (as in
/// tests/common's `sliding_stroke`, which the tests use).
fn sliding_strokes(t: f64) -> SealInput {
    let k = ((t / 1e-4).round() as usize) % 2400;
    let (v, p) = match k {
        0..1000 => (1e-2, 0.5e6 + 1.5e6 * k as f64 / 1000.0),
        1000..1200 => (0.0, 2e6),
        1200..2200 => (-1e-2, 2e6 - 1.5e6 * (k - 1200) as f64 / 1000.0),
        _ => (0.0, 0.5e6),
    };
    SealInput {
        velocity_mps: v,
        pressure_pa: p,
        temperature_c: 60.0,
    }
}

/// Item 4s: SealDrag in-process over `duration_s` of [`sliding_strokes`].
fn sliding_run(duration_s: f64) -> anyhow::Result<LoopFigures> {
    let params = params_with(SolverKind::Fast, 40, 20)?;
    let dt = 1e-4;
    let steps = (duration_s / dt).round() as usize;
    let mut seal = SealDrag::new(params).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut solved_steps = 0;
    let t0 = Instant::now();
    for k in 0..steps {
        let out = seal
            .step(&sliding_strokes(k as f64 * dt), dt)
            .map_err(|e| anyhow::anyhow!("step {k}: {e}"))?;
        if out.solver_iterations > 0 {
            solved_steps += 1;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    Ok(LoopFigures {
        steps,
        solved_steps,
        wall_s: wall,
        real_time_factor: duration_s / wall,
        via: "in-process SealDrag, sliding strokes at 10 mm/s",
    })
}

/// A figure's target (issue 4, issue 11).
#[derive(Debug, Clone, Copy)]
enum Target {
    AtLeast(f64),
    AtMost(f64),
}

impl Target {
    fn met(self, v: f64) -> bool {
        match self {
            Target::AtLeast(t) => v >= t,
            Target::AtMost(t) => v <= t,
        }
    }
}

impl std::fmt::Display for Target {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Target::AtLeast(t) => write!(f, ">= {t}"),
            Target::AtMost(t) => write!(f, "<= {t}"),
        }
    }
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

fn nan_points() -> PointFigures {
    PointFigures {
        default_converged: 0,
        default_median_all_s: f64::NAN,
        failed: Vec::new(),
        reference_median_s: f64::NAN,
        default_median_s: f64::NAN,
        ratio: f64::NAN,
        max_friction_rel_diff: f64::NAN,
    }
}

fn nan_warm() -> WarmFigures {
    WarmFigures {
        warm_step_s: f64::NAN,
        warm_solve_s: f64::NAN,
        cold_solve_s: f64::NAN,
        ratio: f64::NAN,
    }
}

fn nan_grids() -> Vec<(usize, usize, f64)> {
    vec![(40, 20, f64::NAN), (80, 40, f64::NAN), (160, 80, f64::NAN)]
}

fn report<T>(item: &str, r: anyhow::Result<T>, fallback: impl FnOnce() -> T) -> T {
    r.unwrap_or_else(|e| {
        eprintln!("{item} failed: {e:#}");
        fallback()
    })
}

fn points_json(p: &PointFigures) -> serde_json::Value {
    serde_json::json!({
        "sor_over_default_ratio": p.ratio,
        "max_friction_rel_diff": p.max_friction_rel_diff,
        "reference_median_s": p.reference_median_s,
        "default_median_s": p.default_median_s,
        "points_not_converged": p.failed.len(),
        "default_converged": p.default_converged,
        "default_median_all_s": p.default_median_all_s,
    })
}

fn grids_json(g: &[(usize, usize, f64)]) -> serde_json::Value {
    serde_json::json!(
        g.iter()
            .map(|g| serde_json::json!({"nx": g.0, "ny": g.1, "s": g.2}))
            .collect::<Vec<_>>()
    )
}

fn print_points(title: &str, pts: &PointFigures) {
    println!(
        "{title}: cold point solves, 40x20, {} points, {} compared ({} left out: a solver did not converge)",
        BENCH_POINTS.len(),
        BENCH_POINTS.len() - pts.failed.len(),
        pts.failed.len(),
    );
    for ((v, p, t), why) in &pts.failed {
        println!("   left out: v = {v} m/s, p = {p} Pa, T = {t} degC: {why}");
    }
    println!(
        "   reference SOR median {:>10.3} ms",
        pts.reference_median_s * 1e3
    );
    println!(
        "   default      median {:>10.3} ms",
        pts.default_median_s * 1e3
    );
    println!("   ratio SOR/default     {:>10.1}", pts.ratio);
    println!(
        "   default alone: converged at {} of {} points, median {:.3} ms",
        pts.default_converged,
        BENCH_POINTS.len(),
        pts.default_median_all_s * 1e3
    );
    println!(
        "   max friction rel. diff {:>9.2e}",
        pts.max_friction_rel_diff
    );
}

fn print_warm(title: &str, w: &WarmFigures) {
    println!(
        "{title}: warm communication steps (0.1 ms of a 5 MPa/s ramp while sliding) vs cold solve (40x20)"
    );
    println!(
        "   warm step  {:>10.4} ms (mean, default skip tolerance)",
        w.warm_step_s * 1e3
    );
    println!(
        "   warm solve {:>10.4} ms (median, skipping off: warm-started solve every step; {:.3} of cold)",
        w.warm_solve_s * 1e3,
        w.warm_solve_s / w.cold_solve_s
    );
    println!("   cold solve {:>10.4} ms", w.cold_solve_s * 1e3);
    println!("   warm/cold  {:>10.4}", w.ratio);
}

fn print_items(
    want: &impl Fn(u32) -> bool,
    titles: [&str; 3],
    pts: &PointFigures,
    warm: &WarmFigures,
    grids: &[(usize, usize, f64)],
) {
    if want(1) {
        print_points(titles[0], pts);
    }
    if want(2) {
        print_warm(titles[1], warm);
    }
    if want(3) {
        print_grids(titles[2], grids);
    }
}

fn print_loop(title: &str, lp: &LoopFigures) {
    println!("{title} {}", lp.via);
    println!(
        "   wall {:.3} s ({:.2} us per step), real-time factor {:.1}; {} steps ran a contact solve",
        lp.wall_s,
        lp.wall_s / lp.steps.max(1) as f64 * 1e6,
        lp.real_time_factor,
        lp.solved_steps
    );
}

fn print_grids(title: &str, g: &[(usize, usize, f64)]) {
    println!("{title}: default solver per cold solve");
    for (nx, ny, t) in g {
        println!("   {nx:>4}x{ny:<4} {:>10.3} ms", t * 1e3);
    }
    println!(
        "   growth 160x80 / 40x20 = {:.1} (16x the nodes; NaN: a grid did not converge)",
        g[2].2 / g[0].2
    );
}

/// The SealDrag.fmu of item 4: `explicit` if given (an error if it does not exist), else the
/// default package directory (beside the executable, not the working directory), packaged
/// first if needed; None (with a note) if that fails, and item 4 runs in-process.
fn packaged_fmu(explicit: Option<&std::path::Path>) -> anyhow::Result<Option<std::path::PathBuf>> {
    if let Some(f) = explicit {
        anyhow::ensure!(f.is_file(), "--fmu {}: no such file", f.display());
        return Ok(Some(f.to_path_buf()));
    }
    let dir = sealdrag::cosim::fmu::default_fmu_dir();
    match sealdrag::package::ensure_packaged(&dir) {
        Ok(()) => Ok(Some(dir.join("SealDrag.fmu"))),
        Err(e) => {
            eprintln!("item 4: no packaged FMU ({e}); SealDrag runs in-process");
            Ok(None)
        }
    }
}

/// Every figure of one run; an item left out by `--items` (or failed) holds NaNs.
struct Figures {
    pts: PointFigures,
    pts_r: PointFigures,
    warm: WarmFigures,
    warm_r: WarmFigures,
    grids: Vec<(usize, usize, f64)>,
    grids_r: Vec<(usize, usize, f64)>,
    /// Item 4: the sliding-heavy history (the headline), the stuck path, and 4s in-process.
    lp: LoopFigures,
    lp_stuck: LoopFigures,
    lps: LoopFigures,
    closed: ClosedLoopFigures,
    mc: montecarlo::McFigures,
    trace: trace::TraceFigures,
}

impl Figures {
    fn growth(&self) -> f64 {
        self.grids[2].2 / self.grids[0].2
    }
}

fn nan_loop() -> LoopFigures {
    LoopFigures {
        steps: 0,
        solved_steps: 0,
        wall_s: f64::NAN,
        real_time_factor: f64::NAN,
        via: "not run",
    }
}

fn nan_closed() -> ClosedLoopFigures {
    ClosedLoopFigures {
        simulated_s: f64::NAN,
        steps: 0,
        wall_s: f64::NAN,
        real_time_factor: f64::NAN,
        peak_pressure_pa: f64::NAN,
        steady: false,
    }
}

/// Run the items `want` selects.
fn measure(args: &BenchArgs, want: &impl Fn(u32) -> bool) -> anyhow::Result<Figures> {
    let budget = args.reference_budget_s;
    let reps = args.repeats;
    // Axisymmetric default (roughness_realisation_scale = 0: the one-column solve) and the
    // non-axisymmetric case (scale 1: the full 2-D solve), so neither figure misleads.
    let (pts, pts_r) = if want(1) {
        (
            report("item 1", point_solves(reps, 0.0, budget), nan_points),
            report(
                "item 1 (rough)",
                point_solves(reps, 1.0, budget),
                nan_points,
            ),
        )
    } else {
        (nan_points(), nan_points())
    };
    let (warm, warm_r) = if want(2) {
        (
            report("item 2", warm_vs_cold(reps, 0.0), nan_warm),
            report("item 2 (rough)", warm_vs_cold(reps, 1.0), nan_warm),
        )
    } else {
        (nan_warm(), nan_warm())
    };
    let (grids, grids_r) = if want(3) {
        (
            report("item 3", grid_growth(reps, 0.0), nan_grids),
            report("item 3 (rough)", grid_growth(reps.min(3), 1.0), nan_grids),
        )
    } else {
        (nan_grids(), nan_grids())
    };
    let fmu = if want(4) || want(5) {
        packaged_fmu(args.fmu.as_deref())?
    } else {
        None
    };
    // Item 4: the sliding-heavy history (the headline figure) and the stuck-path one, through
    // the packaged FMU's C ABI; in-process if there is no FMU (the output says so).
    let (lp, lp_stuck) = if want(4) {
        let (r, r_stuck) = match &fmu {
            Some(f) => (
                fmu_run(f, args.duration_s, sliding_strokes, VIA_FMU).context("item 4 (FMU loop)"),
                fmu_run(f, args.duration_s, condition2_like, VIA_FMU)
                    .context("item 4 (FMU loop, stuck path)"),
            ),
            None => (
                sliding_run(args.duration_s).context("item 4 (time loop)"),
                closed_input_run(args.duration_s).context("item 4 (time loop, stuck path)"),
            ),
        };
        (
            report("item 4", r, nan_loop),
            report("item 4", r_stuck, nan_loop),
        )
    } else {
        (nan_loop(), nan_loop())
    };
    let lps = if want(4) {
        report("item 4s", sliding_run(args.duration_s), nan_loop)
    } else {
        nan_loop()
    };
    let closed = if want(5) {
        let r = match &fmu {
            Some(f) => closed_loop_run(f.parent().unwrap_or(std::path::Path::new("."))),
            None => Err(anyhow::anyhow!(
                "no packaged FMUs: the closed loop runs only through them"
            )),
        };
        report("item 5", r.context("item 5 (closed loop)"), nan_closed)
    } else {
        nan_closed()
    };
    let mc = if want(6) {
        report(
            "item 6",
            montecarlo::measure(args.mc_samples).context("item 6 (Monte Carlo)"),
            || montecarlo::McFigures::nan(args.mc_samples),
        )
    } else {
        montecarlo::McFigures::nan(args.mc_samples)
    };
    let trace = if want(7) {
        report(
            "item 7",
            trace::measure(args.trace_s).context("item 7 (long trace)"),
            || trace::TraceFigures::nan(args.trace_s),
        )
    } else {
        trace::TraceFigures::nan(args.trace_s)
    };
    Ok(Figures {
        pts,
        pts_r,
        warm,
        warm_r,
        grids,
        grids_r,
        lp,
        lp_stuck,
        lps,
        closed,
        mc,
        trace,
    })
}

/// A figure with a target: (key, value, target, pass); pass is None for an item that failed
/// (NaN).
type TargetRow = (&'static str, f64, Target, Option<bool>);

/// The targets of the items that ran.
fn targets(f: &Figures, want: &impl Fn(u32) -> bool) -> Vec<TargetRow> {
    [
        (
            "sor_over_default_ratio",
            f.pts.ratio,
            Target::AtLeast(100.0),
            want(1),
        ),
        (
            "max_friction_rel_diff",
            f.pts.max_friction_rel_diff,
            Target::AtMost(0.005),
            want(1),
        ),
        (
            "warm_over_cold_ratio",
            f.warm.ratio,
            Target::AtMost(1.0 / 20.0),
            want(2),
        ),
        (
            "growth_160x80_over_40x20",
            f.growth(),
            Target::AtMost(25.0),
            want(3),
        ),
        (
            "fmu_real_time_factor",
            f.lp.real_time_factor,
            Target::AtLeast(20.0),
            want(4),
        ),
        (
            "closed_loop_real_time_factor",
            f.closed.real_time_factor,
            Target::AtLeast(10.0),
            want(5),
        ),
        (
            "loop_cpu_s_condition_2",
            f.mc.loop_cpu_s,
            Target::AtMost(0.1),
            want(6),
        ),
        (
            "mc_wall_s_200x3",
            f.mc.wall_s_2,
            Target::AtMost(60.0),
            want(6) && f.mc.samples == 200,
        ),
        (
            "mc_scaling_2_over_1",
            f.mc.scaling(),
            Target::AtLeast(1.8),
            want(6),
        ),
        (
            "trace_hour_wall_s",
            f.trace.wall_s,
            Target::AtMost(60.0),
            want(7) && f.trace.trace_s == trace::HOUR_S,
        ),
        (
            "trace_hour_peak_rss_mb",
            f.trace.peak_rss_mb,
            Target::AtMost(200.0),
            want(7) && f.trace.trace_s == trace::HOUR_S,
        ),
    ]
    .into_iter()
    .filter(|t| t.3)
    .map(|(k, v, t, _)| (k, v, t, (!v.is_nan()).then(|| t.met(v))))
    .collect()
}

fn loop_json(l: &LoopFigures) -> serde_json::Value {
    serde_json::json!({
        "real_time_factor": l.real_time_factor,
        "steps": l.steps,
        "solved_steps": l.solved_steps,
        "wall_s": l.wall_s,
        "via": l.via,
    })
}

/// The `--json` object.
fn figures_json(
    f: &Figures,
    targets: &[TargetRow],
    items_run: Vec<u32>,
    cores: usize,
    load_before: &str,
) -> serde_json::Value {
    let targets_json: serde_json::Map<String, serde_json::Value> = targets
        .iter()
        .map(|(k, v, t, pass)| {
            (
                (*k).to_string(),
                serde_json::json!({"value": v, "target": t.to_string(), "pass": pass}),
            )
        })
        .collect();
    let (pts, warm, lp, closed) = (&f.pts, &f.warm, &f.lp, &f.closed);
    serde_json::json!({
        "sor_over_default_ratio": pts.ratio,
        "max_friction_rel_diff": pts.max_friction_rel_diff,
        "warm_over_cold_ratio": warm.ratio,
        "growth_160x80_over_40x20": f.growth(),
        "fmu_real_time_factor": lp.real_time_factor,
        "fmu_real_time_factor_stuck": f.lp_stuck.real_time_factor,
        "closed_loop_real_time_factor": closed.real_time_factor,
        "reference_median_s": pts.reference_median_s,
        "default_median_s": pts.default_median_s,
        "points_not_converged": pts.failed.len(),
        "warm_step_s": warm.warm_step_s,
        "warm_solve_s": warm.warm_solve_s,
        "cold_solve_s": warm.cold_solve_s,
        "grid_times_s": grids_json(&f.grids),
        "non_axisymmetric": {
            "points": points_json(&f.pts_r),
            "warm_over_cold_ratio": f.warm_r.ratio,
            "warm_step_s": f.warm_r.warm_step_s,
            "warm_solve_s": f.warm_r.warm_solve_s,
            "cold_solve_s": f.warm_r.cold_solve_s,
            "grid_times_s": grids_json(&f.grids_r),
            "growth_160x80_over_40x20": f.grids_r[2].2 / f.grids_r[0].2,
        },
        "loop_steps": lp.steps,
        "loop_solved_steps": lp.solved_steps,
        "loop_wall_s": lp.wall_s,
        "loop_via": lp.via,
        "loop_history": "sliding strokes at 10 mm/s, 60 degC",
        "stuck_history": loop_json(&f.lp_stuck),
        "sliding_history": loop_json(&f.lps),
        "closed_loop": {
            "condition": "condition 2",
            "step_s": 1e-4,
            "simulated_s": closed.simulated_s,
            "steps": closed.steps,
            "wall_s": closed.wall_s,
            "peak_pressure_pa": closed.peak_pressure_pa,
            "steady": closed.steady,
            "via": "both packaged FMUs (fmi2::import) in crate::cosim, as `sealdrag assess`",
        },
        "monte_carlo": {
            "loop_cpu_s_condition_2": f.mc.loop_cpu_s,
            "loop_cpu_s_condition_2_fixed_step": f.mc.loop_cpu_s_fixed,
            "samples": f.mc.samples,
            "conditions": 3,
            "wall_s_2_workers": f.mc.wall_s_2,
            "wall_s_1_worker": f.mc.wall_s_1,
            "scaling_2_over_1": f.mc.scaling(),
            "via": format!(
                "in-process, variable-step master (AdaptiveParams::default), the default \
                 tolerances, seed 22; a loop's CPU time: the median of {} loops after an \
                 untimed one",
                montecarlo::TIMED_LOOPS
            ),
        },
        "long_trace": {
            "trace_s": f.trace.trace_s,
            "events": f.trace.events,
            "wall_s": f.trace.wall_s,
            "peak_rss_mb": f.trace.peak_rss_mb,
            "csv_bytes": f.trace.csv_bytes,
            "via": "`sealdrag assess --trace --adaptive --backend in-process` in a child process, \
                    pressure trace at 0.01 s rows, history CSV at its default 10 ms",
        },
        "targets": targets_json,
        "items_run": items_run,
        "cores": cores,
        "load_average": load_before,
        "load_average_after": load_average(),
    })
}

/// The text table of the items that ran (without `--json`).
fn print_text(
    f: &Figures,
    targets: &[TargetRow],
    want: &impl Fn(u32) -> bool,
    duration_s: f64,
    cores: usize,
    load_before: &str,
) {
    println!("sealdrag bench ({cores} cores, load average {load_before})");
    // Only the items that ran: a table of NaNs for an item left out by --items says nothing.
    if want(1) || want(2) || want(3) {
        println!("axisymmetric default seal (roughness_realisation_scale = 0, one-column solve):");
        print_items(want, ["1.", "2.", "3."], &f.pts, &f.warm, &f.grids);
        println!("non-axisymmetric seal (roughness_realisation_scale = 1, full 2-D solve):");
        print_items(want, ["1r.", "2r.", "3r."], &f.pts_r, &f.warm_r, &f.grids_r);
    }
    if want(4) {
        print_loop(
            &format!(
                "4. sliding-heavy history (strokes at 10 mm/s), {} s at 0.1 ms ({} steps),",
                duration_s, f.lp.steps
            ),
            &f.lp,
        );
        print_loop(
            &format!(
                "4. condition-2-like input (stuck path), {} s at 0.1 ms ({} steps),",
                duration_s, f.lp_stuck.steps
            ),
            &f.lp_stuck,
        );
        print_loop(
            &format!(
                "4s. sliding-heavy history (strokes at 10 mm/s), {} s at 0.1 ms,",
                duration_s
            ),
            &f.lps,
        );
    }
    if want(5) {
        let closed = &f.closed;
        println!(
            "5. condition 2 of the assessment, both packaged FMUs in the project's master, 0.1 ms:"
        );
        println!(
            "   {:.2} s simulated ({} steps, settled: {}) in {:.3} s wall ({:.2} us per step), \
             real-time factor {:.2}; peak pressure {:.3} MPa",
            closed.simulated_s,
            closed.steps,
            closed.steady,
            closed.wall_s,
            closed.wall_s / closed.steps.max(1) as f64 * 1e6,
            closed.real_time_factor,
            closed.peak_pressure_pa / 1e6
        );
    }
    if want(6) {
        let mc = &f.mc;
        println!(
            "6. condition 2 in-process, CPU per loop: {:.3} s variable step, {:.3} s fixed \
             0.1 ms; Monte Carlo {} samples x 3 conditions: {:.1} s wall on 2 workers, {:.1} s \
             on 1 ({:.2}x)",
            mc.loop_cpu_s,
            mc.loop_cpu_s_fixed,
            mc.samples,
            mc.wall_s_2,
            mc.wall_s_1,
            mc.scaling()
        );
    }
    if want(7) {
        let t = &f.trace;
        println!(
            "7. a {} s pressure trace, {} brake events, `sealdrag assess --trace --adaptive \
             --backend in-process`: {:.1} s wall, peak memory {:.1} MB, history CSV {:.1} MB",
            t.trace_s,
            t.events,
            t.wall_s,
            t.peak_rss_mb,
            t.csv_bytes as f64 / 1e6
        );
    }
    if !targets.is_empty() {
        println!("targets:");
        for (k, v, t, pass) in targets {
            let verdict = match pass {
                Some(true) => "pass",
                Some(false) => "MISS",
                None => "not measured",
            };
            // Small figures (a friction difference of 1e-5) in scientific notation.
            let value = if *v != 0.0 && v.abs() < 0.01 {
                format!("{v:.3e}")
            } else {
                format!("{v:.4}")
            };
            println!(
                "   {k:<30} {value:>12} target {:<8} {verdict}",
                t.to_string()
            );
        }
    }
    let summary = serde_json::json!({
        "sor_over_default_ratio": f.pts.ratio,
        "max_friction_rel_diff": f.pts.max_friction_rel_diff,
        "warm_over_cold_ratio": f.warm.ratio,
        "growth_160x80_over_40x20": f.growth(),
        "fmu_real_time_factor": f.lp.real_time_factor,
        "closed_loop_real_time_factor": f.closed.real_time_factor,
    });
    println!("load average after: {}", load_average());
    println!("summary (the --json keys): {summary}");
}

pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    if let Some(i) = args.reference_point {
        return reference_point_child(i, args.roughness);
    }
    if let (Some(t), Some(out)) = (&args.trace_child, &args.trace_child_out) {
        return trace::child(t, out);
    }
    if let Some(i) = args.items.iter().find(|i| !(1..=7).contains(*i)) {
        anyhow::bail!("--items: there is no item {i} (items are 1, 2, 3, 4, 5, 6, 7)");
    }
    let want = |i: u32| args.items.is_empty() || args.items.contains(&i);
    let load_before = load_average();
    let f = measure(&args, &want)?;
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let targets = targets(&f, &want);
    if args.json {
        let items_run = (1..=7).filter(|&i| want(i)).collect();
        println!(
            "{}",
            figures_json(&f, &targets, items_run, cores, &load_before)
        );
        return Ok(());
    }
    print_text(&f, &targets, &want, args.duration_s, cores, &load_before);
    Ok(())
}
