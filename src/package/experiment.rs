//! The experiments our own importers run the packaged FMUs over: one held input signal per
//! model ([`SEAL`], [`HYDRAULICS`]), its input table, and the run that records the outputs.
//! The cross-check export ([`super::cross_check`]) runs the first part of each signal
//! (`cross_check_stop_s`); the reference results inside each FMU ([`super::reference`]) run
//! the whole default experiment of the modelDescription, FMI 2.0 and FMI 3.0 alike.

use std::fmt::Write as _;

use anyhow::{Context, bail};

use crate::fmi2::import::Fmu2Slave;
use crate::fmi3::import::Fmu3Slave;

/// The held inputs of one segment: (input name, value).
pub type Inputs = &'static [(&'static str, f64)];

/// The input signal of one model as held segments `(from time, [(input, value)])`; each value
/// holds until the next segment. Times are on the grid of `step_s`.
pub struct Experiment {
    pub step_s: f64,
    /// Where the cross-check export stops.
    pub cross_check_stop_s: f64,
    pub segments: &'static [(f64, Inputs)],
}

/// SealDrag: 30 ms of extension at 12 mm/s then 30 ms of retraction, at 2 MPa and 60 degC (the
/// seal grips, breaks away and slides, grips again: the README's example); then the piston
/// held under the pressure to 0.5 s, and the pressure released with the piston still.
/// 12 mm/s, not 10: at 10 mm/s and 0.1 ms the piston crosses the 50 um stroke hysteresis
/// exactly at a communication point, so the step a host rounds decides the stroke.
pub const SEAL: Experiment = Experiment {
    step_s: 1e-4,
    cross_check_stop_s: 0.06,
    segments: &[
        (
            0.0,
            &[
                ("piston_velocity", 0.012),
                ("seal_pressure", 2e6),
                ("seal_temperature", 333.15),
            ],
        ),
        (
            0.03,
            &[
                ("piston_velocity", -0.012),
                ("seal_pressure", 2e6),
                ("seal_temperature", 333.15),
            ],
        ),
        (
            0.06,
            &[
                ("piston_velocity", 0.0),
                ("seal_pressure", 2e6),
                ("seal_temperature", 333.15),
            ],
        ),
        (
            0.5,
            &[
                ("piston_velocity", 0.0),
                ("seal_pressure", 0.0),
                ("seal_temperature", 333.15),
            ],
        ),
    ],
};

/// BrakeHydraulics alone (no seal force): 10 mm of pedal for 0.1 s, then released.
pub const HYDRAULICS: Experiment = Experiment {
    step_s: 1e-4,
    cross_check_stop_s: 0.2,
    segments: &[
        (0.0, &[("pedal_travel", 0.01), ("seal_force", 0.0)]),
        (0.1, &[("pedal_travel", 0.0), ("seal_force", 0.0)]),
    ],
};

pub fn experiment(model_id: &str) -> anyhow::Result<&'static Experiment> {
    match model_id {
        "SealDrag" => Ok(&SEAL),
        "BrakeHydraulics" => Ok(&HYDRAULICS),
        other => bail!("no experiment for {other}"),
    }
}

/// How a CSV names its columns: quoted (the cross-check rules) or bare (the reference FMUs'
/// FMI-LS-REF results, which fmusim and fmpy read).
#[derive(Clone, Copy)]
pub enum Header {
    Quoted,
    Bare,
}

fn header(names: &[&str], h: Header) -> String {
    let cols: Vec<String> = std::iter::once("time")
        .chain(names.iter().copied())
        .map(|n| match h {
            Header::Quoted => format!("\"{n}\""),
            Header::Bare => n.to_string(),
        })
        .collect();
    cols.join(",") + "\n"
}

fn csv_line(t: f64, values: &[f64]) -> String {
    let mut s = format!("{t:?}");
    for v in values {
        let _ = write!(s, ",{v:?}");
    }
    s + "\n"
}

/// The segments that start before `stop`, each with the time it ends (the next one's start,
/// or `stop`).
fn segments_until(e: &Experiment, stop: f64) -> Vec<(f64, f64, Inputs)> {
    let started: Vec<_> = e.segments.iter().filter(|s| s.0 < stop).collect();
    started
        .iter()
        .enumerate()
        .map(|(i, s)| (s.0, started.get(i + 1).map_or(stop, |n| n.0), s.1))
        .collect()
}

/// The input table up to `stop`: each segment as two rows (its start and, at its end, the
/// same values again), so an importer that interpolates linearly between rows still holds
/// each value, and one that sees two rows at one time takes the later at that time.
pub fn input_csv(e: &Experiment, stop: f64, h: Header) -> String {
    let names: Vec<&str> = e.segments[0].1.iter().map(|(n, _)| *n).collect();
    let mut s = header(&names, h);
    for (t0, t1, vals) in segments_until(e, stop) {
        let v: Vec<f64> = vals.iter().map(|(_, v)| *v).collect();
        s.push_str(&csv_line(t0, &v));
        s.push_str(&csv_line(t1, &v));
    }
    s
}

/// What [`run`] needs of an imported FMU, FMI 2.0 or FMI 3.0.
pub trait Stepper {
    fn vr(&self, name: &str) -> anyhow::Result<u32>;
    /// Instantiated to initialised, at `start`, with the stop time; the inputs valid at the
    /// start are set in Initialization Mode, as fmpy and fmusim set them.
    fn init(&mut self, start: f64, stop: f64, vrs: &[u32], values: &[f64]) -> anyhow::Result<()>;
    fn set(&mut self, vrs: &[u32], values: &[f64]) -> anyhow::Result<()>;
    fn get(&mut self, vrs: &[u32], out: &mut [f64]) -> anyhow::Result<()>;
    /// One full step; a discard or an early return is an error here (the experiments stay
    /// where the FMUs take every step).
    fn step(&mut self, h: f64) -> anyhow::Result<()>;
    fn terminate(&mut self) -> anyhow::Result<()>;
}

impl Stepper for Fmu2Slave {
    fn vr(&self, name: &str) -> anyhow::Result<u32> {
        Fmu2Slave::vr(self, name).map_err(anyhow::Error::msg)
    }
    fn init(&mut self, start: f64, stop: f64, vrs: &[u32], values: &[f64]) -> anyhow::Result<()> {
        let m = anyhow::Error::msg;
        self.setup_experiment(start, Some(stop)).map_err(m)?;
        self.enter_initialization_mode().map_err(m)?;
        self.set_reals(vrs, values).map_err(m)?;
        self.exit_initialization_mode().map_err(m)
    }
    fn set(&mut self, vrs: &[u32], values: &[f64]) -> anyhow::Result<()> {
        self.set_reals(vrs, values)
            .map(drop)
            .map_err(anyhow::Error::msg)
    }
    fn get(&mut self, vrs: &[u32], out: &mut [f64]) -> anyhow::Result<()> {
        self.get_reals(vrs, out).map_err(anyhow::Error::msg)
    }
    fn step(&mut self, h: f64) -> anyhow::Result<()> {
        self.do_step(h).map(drop).map_err(anyhow::Error::msg)
    }
    fn terminate(&mut self) -> anyhow::Result<()> {
        Fmu2Slave::terminate(self).map_err(anyhow::Error::msg)
    }
}

impl Stepper for Fmu3Slave {
    fn vr(&self, name: &str) -> anyhow::Result<u32> {
        Ok(self.variable(name).map_err(anyhow::Error::msg)?.vr)
    }
    fn init(&mut self, start: f64, stop: f64, vrs: &[u32], values: &[f64]) -> anyhow::Result<()> {
        let m = anyhow::Error::msg;
        self.enter_initialization_mode(start, Some(stop))
            .map_err(m)?;
        self.set_float64s(vrs, values).map_err(m)?;
        self.exit_initialization_mode().map_err(m)
    }
    fn set(&mut self, vrs: &[u32], values: &[f64]) -> anyhow::Result<()> {
        self.set_float64s(vrs, values).map_err(anyhow::Error::msg)
    }
    fn get(&mut self, vrs: &[u32], out: &mut [f64]) -> anyhow::Result<()> {
        self.get_float64s(vrs, out).map_err(anyhow::Error::msg)
    }
    fn step(&mut self, h: f64) -> anyhow::Result<()> {
        let r = self.do_step(h).map_err(anyhow::Error::msg)?;
        if r.status > 1 || r.early_return {
            bail!(
                "fmi3DoStep returned status {} (early return: {})",
                r.status,
                r.early_return
            );
        }
        Ok(())
    }
    fn terminate(&mut self) -> anyhow::Result<()> {
        Fmu3Slave::terminate(self).map_err(anyhow::Error::msg)
    }
}

/// The FMU run from 0 to `stop` in steps of `step`, the inputs of the first segment set in
/// Initialization Mode and those of the segment that holds at the start of each step before
/// it; the named outputs after initialisation and after every `every`-th step (and the last).
pub fn run(
    s: &mut dyn Stepper,
    e: &Experiment,
    step: f64,
    stop: f64,
    outputs: &[&str],
    every: usize,
    h: Header,
) -> anyhow::Result<String> {
    let ovr: Vec<u32> = outputs.iter().map(|n| s.vr(n)).collect::<Result<_, _>>()?;
    let mut csv = header(outputs, h);
    let mut out = vec![0.0; ovr.len()];
    let segments = segments_until(e, stop);
    let inputs: Vec<(Vec<u32>, Vec<f64>)> = segments
        .iter()
        .map(|(_, _, vals)| {
            let vrs = vals
                .iter()
                .map(|(n, _)| s.vr(n))
                .collect::<Result<_, _>>()?;
            Ok((vrs, vals.iter().map(|(_, v)| *v).collect()))
        })
        .collect::<anyhow::Result<_>>()?;
    s.init(0.0, stop, &inputs[0].0, &inputs[0].1)?;
    s.get(&ovr, &mut out)?;
    csv.push_str(&csv_line(0.0, &out));
    let n = (stop / step).round() as usize;
    for k in 0..n {
        let t = k as f64 * step;
        // the last segment that has started at t (within rounding of the step grid)
        let i = segments
            .iter()
            .rposition(|x| x.0 <= t + 0.5 * step)
            .context("no input segment at t = 0")?;
        s.set(&inputs[i].0, &inputs[i].1)?;
        s.step(step).with_context(|| format!("step at t = {t} s"))?;
        if (k + 1) % every == 0 || k + 1 == n {
            s.get(&ovr, &mut out)?;
            csv.push_str(&csv_line((k + 1) as f64 * step, &out));
        }
    }
    s.terminate()?;
    Ok(csv)
}
