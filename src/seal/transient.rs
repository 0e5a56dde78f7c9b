//! The steady contact as the limit of the time-dependent one (issue 11): march the implicit
//! film steps of eqs. 4–5 at constant inputs, from rest or from a given film state, with
//! growing steps until nothing changes. Where the steady problem has several solutions this
//! returns the one the transient reaches from where it started; where the branch it started
//! on has none (a fold), it returns where the transient goes.

use super::films::{FilmLevel, rest_level_into, try_step};
use super::solver::{ContactSolution, SolveRequest, Workspace};
use super::{SealInput, SealParams, SolveError};

/// Step control of [`march_to_steady`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarchParams {
    /// First step \[s\].
    pub dt_first_s: f64,
    /// Step growth after an accepted step.
    pub growth: f64,
    /// Largest step \[s\]: there the time terms weigh ~1/dt_max against the steady ones.
    pub dt_max_s: f64,
    /// Steady when a step of dt_max changes the friction by less than this (relative) and
    /// the separation by less than this times σ.
    pub steady_tolerance: f64,
    /// Step count cap (accepted + rejected).
    pub max_steps: u32,
    /// A rejected step is retried with the step divided by this.
    pub cut: f64,
    /// Smallest step before giving up \[s\].
    pub dt_min_s: f64,
}

impl Default for MarchParams {
    fn default() -> Self {
        Self {
            dt_first_s: 1e-5,
            growth: 2.0,
            dt_max_s: 1e6,
            steady_tolerance: 1e-7,
            max_steps: 600,
            cut: 4.0,
            dt_min_s: 1e-12,
        }
    }
}

/// How the march went.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct MarchInfo {
    /// "rest" (the steady contact at zero velocity at the same pressure) or "given state".
    pub started_from: &'static str,
    pub accepted_steps: u32,
    pub rejected_steps: u32,
    /// Newton iterations of all steps.
    pub iterations: u32,
    /// Physical time marched \[s\].
    pub marched_s: f64,
    /// Friction after the first step \[N\] and at the end \[N\].
    pub friction_first_n: f64,
    pub friction_steady_n: f64,
    /// Time at which the friction has covered 1 − 1/e of its change from the first step to
    /// the steady value \[s\] (0 when it did not change).
    pub relaxation_time_s: f64,
    /// Time after which the friction stays within 1 % of its steady value \[s\]: the slow tail
    /// that the 1/e time does not show (the flow into the flattened core, bounded below by
    /// the flow-gap floor).
    pub settling_time_s: f64,
}

/// March at constant `input` from `from` (None = from rest) until steady (module docs). If
/// that does not converge, march again with the inputs ramped (see `march`).
pub fn march_to_steady(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    from: Option<&FilmLevel>,
    mp: &MarchParams,
) -> Result<(ContactSolution, MarchInfo), SolveError> {
    // The march solves checked levels (`solver::solve_level_into`): the request and the
    // given level are checked here, once.
    SolveRequest::steady(params, input)
        .with_wear(wear)
        .check()?;
    if let Some(l) = from {
        l.check(params.nx() * params.ny(), params.ny())
            .map_err(SolveError::InvalidInput)?;
    }
    let mut ws = Workspace::default();
    let level = match from {
        Some(l) => l.clone(),
        None => {
            let mut level = FilmLevel::default();
            let mut sol = ContactSolution::default();
            rest_level_into(params, input, wear, &mut ws, &mut sol, &mut level)?;
            level
        }
    };
    let started_from = if from.is_some() {
        "given state"
    } else {
        "rest"
    };
    match march(params, input, wear, &level, mp, false, &mut ws) {
        Err(SolveError::NotConverged { iterations, .. }) => {
            let (sol, mut info) = march(params, input, wear, &level, mp, true, &mut ws)?;
            info.iterations += iterations;
            info.started_from = if from.is_some() {
                "given state, inputs ramped"
            } else {
                "rest, brought up to speed"
            };
            Ok((sol, info))
        }
        Ok((sol, mut info)) => {
            info.started_from = started_from;
            Ok((sol, info))
        }
        Err(e) => Err(e),
    }
}

/// The march itself. With `ramp`, each step goes a fraction of the way from the level's
/// inputs to `input`, halved with every rejected step and doubled with every accepted one:
/// from rest to a fast slide in one step can be a change the Newton iteration does not cross
/// (−40 °C, 10 mm/s, 5 MPa), and the piston is then brought up to speed over a few steps, as
/// a real one is. Steady only once at `input` itself.
fn march(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    from: &FilmLevel,
    mp: &MarchParams,
    ramp: bool,
    ws: &mut Workspace,
) -> Result<(ContactSolution, MarchInfo), SolveError> {
    let mut info = MarchInfo::default();
    let mut level = from.clone();
    let sigma = params.composite_roughness_m();
    let (mut dt, mut t) = (mp.dt_first_s, 0.0);
    let mut frac = if ramp { MIN_RAMP_FRACTION } else { 1.0 };
    let mut out = ContactSolution::default();
    let mut history: Vec<(f64, f64)> = Vec::new();
    while info.accepted_steps + info.rejected_steps < mp.max_steps {
        let step_in = toward(&level, input, frac);
        if !try_step(params, &step_in, wear, ws, &level, dt, &mut out)? {
            info.rejected_steps += 1;
            dt /= mp.cut;
            if ramp {
                frac = (0.5 * frac).max(MIN_RAMP_FRACTION);
            }
            if dt < mp.dt_min_s {
                break;
            }
            continue;
        }
        info.accepted_steps += 1;
        info.iterations += out.iterations;
        t += dt;
        let f = out.friction_n;
        let f_prev = history.last().map(|h| h.1);
        history.push((t, f));
        let dh = out
            .separation_m
            .iter()
            .zip(&level.separation_m)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        level.set_from(params, &step_in, &out, ws);
        let steady = frac == 1.0
            && dt >= mp.dt_max_s
            && f_prev.is_some_and(|fp| (f - fp).abs() <= mp.steady_tolerance * f.abs().max(1.0))
            && dh <= mp.steady_tolerance * sigma;
        if steady {
            info.marched_s = t;
            info.friction_first_n = history[0].1;
            info.friction_steady_n = f;
            info.relaxation_time_s = relaxation_time_s(&history);
            info.settling_time_s = settling_time_s(&history, 0.01);
            return Ok((out, info));
        }
        dt = (dt * mp.growth).min(mp.dt_max_s);
        frac = (2.0 * frac).min(1.0);
    }
    Err(SolveError::NotConverged {
        iterations: info.iterations,
        residual: f64::INFINITY,
    })
}

/// Smallest fraction of the remaining input change that one march step goes.
const MIN_RAMP_FRACTION: f64 = 1.0 / 4096.0;

/// The inputs `frac` of the way from those `level` was solved at to `target` (exactly
/// `target` at 1).
fn toward(level: &FilmLevel, target: &SealInput, frac: f64) -> SealInput {
    if frac >= 1.0 {
        return *target;
    }
    let lerp = |a: f64, b: f64| a + frac * (b - a);
    SealInput {
        velocity_mps: lerp(level.velocity_mps, target.velocity_mps),
        pressure_pa: lerp(level.pressure_pa, target.pressure_pa),
        temperature_c: lerp(level.temperature_c, target.temperature_c),
    }
}

/// The time at which |F − F_∞| first falls to 1/e of |F_first − F_∞| (linear between the
/// samples); 0 if the friction did not change.
pub fn relaxation_time_s(history: &[(f64, f64)]) -> f64 {
    let (Some(&(_, f0)), Some(&(_, f_inf))) = (history.first(), history.last()) else {
        return 0.0;
    };
    let target = (f0 - f_inf).abs() / std::f64::consts::E;
    if target == 0.0 {
        return 0.0;
    }
    for w in history.windows(2) {
        let ((t1, f1), (t2, f2)) = (w[0], w[1]);
        let (e1, e2) = ((f1 - f_inf).abs(), (f2 - f_inf).abs());
        if e2 <= target {
            if e1 <= target || e1 == e2 {
                return t1;
            }
            return t1 + (t2 - t1) * (e1 - target) / (e1 - e2);
        }
    }
    history.last().map_or(0.0, |h| h.0)
}

/// The first sample time after which |F − F_∞| stays within `fraction`·|F_∞| (F_∞ the last
/// sample); 0 if it always did.
pub fn settling_time_s(history: &[(f64, f64)], fraction: f64) -> f64 {
    let Some(&(_, f_inf)) = history.last() else {
        return 0.0;
    };
    let band = fraction * f_inf.abs();
    match history.iter().rposition(|&(_, f)| (f - f_inf).abs() > band) {
        Some(k) => history.get(k + 1).map_or(history[k].0, |h| h.0),
        None => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// F = 10 + 5·e^(−t): within 1 % of 10 (0.1) once 5·e^(−t) ≤ 0.1, t ≥ ln 50 = 3.912; on
    /// integer samples the first one after the last outside the band is t = 4.
    #[test]
    fn settling_time_of_an_exponential_by_hand() {
        let mut h: Vec<(f64, f64)> = (0..30)
            .map(|k| (k as f64, 10.0 + 5.0 * (-(k as f64)).exp()))
            .collect();
        h.push((1e6, 10.0));
        assert_eq!(settling_time_s(&h, 0.01), 4.0);
        assert_eq!(settling_time_s(&[(0.0, 1.0), (1.0, 1.0)], 0.01), 0.0);
    }

    /// A first-order decay F = F∞ + (F0 − F∞)·e^(−t/τ), sampled finely: the 1/e time is τ.
    #[test]
    fn relaxation_time_of_an_exponential_is_its_time_constant() {
        let tau = 0.3;
        let h: Vec<(f64, f64)> = (0..=4000)
            .map(|i| {
                let t = 1e-4 + i as f64 * 1e-3;
                (t, 10.0 + 5.0 * (-(t - 1e-4) / tau).exp())
            })
            .collect();
        let r = relaxation_time_s(&h);
        assert!((r - (tau + 1e-4)).abs() < 1e-3, "{r}");
        assert_eq!(relaxation_time_s(&[(1.0, 2.0), (2.0, 2.0)]), 0.0);
    }
}
