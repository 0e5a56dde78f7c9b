//! The elasto-plastic return mapping of one step of the seal deflection (paper §5.2; the
//! rules are in the docs of [`super::stickslip`]), as pure functions: the step's inputs, the
//! slip state and what the film says in, the mapped step out ([`Mapped`], not yet
//! committed). The film solves a mapping needs are asked of a [`FilmSolves`]; between film
//! solves the film's trend ([`super::multirate`]) stands in for them.

use serde::{Deserialize, Serialize};

use super::multirate::{Ask, Between, Skip, Trend};
use super::solution::ContactSolution;
use super::stroke::Strokes;
use super::{SealInput, SealParams, SolveError, groove};
use crate::numerics::root;

/// The consistent slip speed of a slip the piston does not drive
/// (`consistent_slip_speed`): the kinetic friction within this share of the shear plus
/// [`SLIP_FORCE_ABS_TOL_N`] of it, after at most [`SLIP_MAX_SOLVES`] film solves (then the
/// best of them).
pub const SLIP_FORCE_REL_TOL: f64 = 1e-4;
pub const SLIP_FORCE_ABS_TOL_N: f64 = 1e-3;
pub const SLIP_MAX_SOLVES: u32 = 6;

/// The stick/slip state of the seal body.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub(super) struct SlipState {
    /// Axial deflection d of the contact band [m], > 0 towards the disc.
    pub(super) deflection_m: f64,
    /// Neutral shift s(p) of the last step [m] (`groove.rs`): the seal's shear is d − s.
    #[serde(default)]
    pub(super) shift_m: f64,
    pub(super) position_m: f64,
    /// Slip direction of the last step (+1/−1, the sign of the deflection); 0 = stuck.
    pub(super) slip_dir: i8,
    pub(super) strokes: Strokes,
}

/// One step as the mapping sees it.
pub(super) struct Step<'a> {
    pub(super) params: &'a SealParams,
    pub(super) state: &'a SlipState,
    pub(super) input: &'a SealInput,
    /// Step length [s].
    pub(super) dt_s: f64,
    /// Shear stiffness k_t [N/m] at the step's temperature.
    pub(super) kt_n_per_m: f64,
}

/// The film the step starts from, as the mapping reads it.
#[derive(Debug, Clone, Copy)]
pub(super) struct FilmStart {
    /// Breakaway friction f_c·∫p_c of its last solve [N].
    pub(super) breakaway_n: f64,
    /// Time since its last solve [s] (`multirate.rs`).
    pub(super) lag_s: f64,
    pub(super) trend: Trend,
}

/// The film solves of a step (implemented over the seal's film by `films::Films`).
pub(super) trait FilmSolves {
    /// The film the step starts from (after a catch-up: the caught-up film).
    fn start(&self) -> FilmStart;
    /// Bring the film up to the start of the step (one solve over its lag, `multirate.rs`).
    fn catch_up(&mut self) -> Result<(), SolveError>;
    /// Undo [`FilmSolves::catch_up`] (the step failed).
    fn undo_catch_up(&mut self);
    /// Solve the film over `dt_film_s` at zero sliding speed: its breakaway [N].
    fn at_rest(&mut self, dt_film_s: f64) -> Result<f64, SolveError>;
    /// Solve the film over `dt_film_s` at the sliding speed `v_mps`: |F_k| [N].
    fn sliding(&mut self, v_mps: f64, dt_film_s: f64) -> Result<f64, SolveError>;
    /// The last film solved at rest (`slipped` false) or sliding.
    fn solution(&self, slipped: bool) -> &ContactSolution;
}

/// The return mapping of one step (module docs): the new slip state, whether the seal
/// slipped, the slip speed [m/s] and the force on the piston [N]. A step between film
/// solves (`multirate.rs`) extrapolates the film; one that leaves the film's trend first
/// brings the film up to the start of the step (a catch-up). The film solution of a solved
/// step is the film's [`FilmSolves::solution`] (a mapping between solves reads none); only the catch-up changes the film, and it is
/// undone if the step fails.
pub(super) fn map_step(st: &Step, film: &mut impl FilmSolves) -> Result<Mapped, SolveError> {
    let tr = Trial::new(st.params, st.state, st.input, st.dt_s);
    let start = film.start();
    // A step between film solves (`multirate.rs`): skip the solve when the film's trend
    // allows it, else solve the lag whole if it is due, or the step on its own.
    let ask = Ask {
        shear_n: st.kt_n_per_m * tr.e_trial,
        driven: Slip::driven(&tr),
        drive_mps: tr.relative_speed_mps,
        lag_s: st.dt_s + start.lag_s,
        pressure_pa: st.input.pressure_pa,
        temperature_c: st.input.temperature_c,
    };
    let (fb_pred, catch_up) = match start.trend.between_solves(&ask, &st.params.lag_params()) {
        Between::Skip(skip) => {
            let m = skipped(st, &tr, skip);
            return admissible(st.params, &m, None).map(|()| m);
        }
        Between::Due(fb_hat) => (Some(fb_hat), false),
        Between::Break => (None, start.lag_s > 0.0),
    };
    if catch_up {
        film.catch_up()?;
    }
    let r = solved_mapping(st, &tr, fb_pred, film)
        .and_then(|m| admissible(st.params, &m, Some(film.solution(m.slipped))).map(|()| m));
    if r.is_err() && catch_up {
        film.undo_catch_up();
    }
    r
}

/// A mapped step inside the seal's domain, checked before it is committed (so a refused
/// step leaves the state as it was, and the FMU needs no copy of it): a deflection
/// within the radial section (a shear strain of 1 of the seal body, far outside its
/// linear shear law), finite forces and slip speed, and the finite outputs of the film
/// `solved` this step (None: the film was extrapolated).
fn admissible(
    params: &SealParams,
    m: &Mapped,
    solved: Option<&ContactSolution>,
) -> Result<(), SolveError> {
    (params)
        .check_deflection(m.s.deflection_m)
        .map_err(SolveError::OutOfDomain)?;
    let film_finite = |sol: &ContactSolution| {
        let film = [
            sol.film_ratio_min,
            sol.film_ratio_mean,
            sol.asperity_load_share,
            sol.breakaway_friction_n,
        ];
        film.iter().all(|x| x.is_finite())
    };
    let finite = [m.friction, m.q_n, m.v_slip].iter().all(|x| x.is_finite())
        && solved.is_none_or(film_finite);
    if !finite {
        return Err(SolveError::OutOfDomain(format!(
            "the step gives a friction of {} N at a slip speed of {} m/s, or a film output that is not finite",
            m.friction, m.v_slip
        )));
    }
    Ok(())
}

/// The step mapped with the film extrapolated, as the trend allows ([`Skip`]).
fn skipped(st: &Step, tr: &Trial, skip: Skip) -> Mapped {
    let (state, kt, dt) = (st.state, st.kt_n_per_m, st.dt_s);
    match skip {
        Skip::Stuck(fb_hat) => Mapped::stuck(state, tr, kt, false, fb_hat),
        Skip::Slip(q) => {
            let sl = Slip::new(state, tr, dt, q, kt);
            Mapped::slip(state, tr, &sl, kt, q, false)
        }
        Skip::Creep(q) => {
            let sl = Slip::new(state, tr, dt, q, kt);
            Mapped::creep(state, tr, &sl, kt, dt, q, false)
        }
    }
}

/// The return mapping with the film solved: stuck if the trial is within `fb_pred` (the
/// extrapolated breakaway; None: that of the last film) and within the breakaway of the
/// film solved at zero sliding speed, else slipping with the film solved at the slip
/// speed.
fn solved_mapping(
    st: &Step,
    tr: &Trial,
    fb_pred: Option<f64>,
    film: &mut impl FilmSolves,
) -> Result<Mapped, SolveError> {
    let (state, kt, dt) = (st.state, st.kt_n_per_m, st.dt_s);
    let from = film.start();
    // The film's step: this one and the ones since the last solve.
    let dt_film = dt + from.lag_s;
    let mut fb = fb_pred.unwrap_or(from.breakaway_n);
    let mut slip = (kt * tr.e_trial).abs() > fb;
    if !slip {
        fb = film.at_rest(dt_film)?;
        slip = (kt * tr.e_trial).abs() > fb;
    }
    if !slip {
        return Ok(Mapped::stuck(state, tr, kt, true, fb));
    }
    let driven = Slip::driven(tr);
    let sl = if driven {
        let sl = Slip::new(state, tr, dt, fb, kt);
        film.sliding(sl.v_slip, dt_film)?;
        sl
    } else {
        // A slip the piston does not drive: the slip speed at which the film's kinetic
        // friction is the shear that is left, from the trend's friction of a vanishing
        // slip speed if the film was at rest, else from the breakaway.
        let dir = tr.e_trial.signum();
        let q_ref = (from.trend.creep_q_ahead(dir as i8, dt_film))
            .filter(|q| *q < (kt * tr.e_trial).abs())
            .unwrap_or(fb);
        let guess = Slip::new(state, tr, dt, q_ref, kt).v_slip.abs();
        let mut kinetic = |v: f64| film.sliding(dir * v, dt_film);
        let e_abs = tr.e_trial.abs();
        let speed = consistent_slip_speed(&mut kinetic, e_abs, kt, dt, fb, guess)?;
        Slip {
            dir,
            v_slip: dir * speed,
        }
    };
    let sol_slip = film.solution(true);
    let q_n = sol_slip.friction_n.abs();
    if !q_n.is_finite() {
        return Err(SolveError::NotConverged {
            iterations: sol_slip.iterations,
            residual: f64::INFINITY,
        });
    }
    Ok(if driven {
        Mapped::slip(state, tr, &sl, kt, q_n, true)
    } else {
        Mapped::creep(state, tr, &sl, kt, dt, q_n, true)
    })
}

/// The consistent slip speed of a slip the piston does not drive [m/s, ≥ 0]: the root v of
/// F_k(v) = k_t·(|e_trial| − v·Δt), the film's kinetic friction at the slip speed equal to the
/// shear the slip leaves (numerics/root.rs, from `guess`). F_k(0) is taken as the breakaway
/// `fb_n` that made the step slip, and at v = |e_trial|/Δt the shear is gone, so a root lies
/// between. `kinetic(v)` solves the film at the slip speed v ≥ 0 (into the slip solution) and
/// returns |F_k| [N]; after this returns, the slip solution is the film at the returned speed.
fn consistent_slip_speed(
    kinetic: &mut impl FnMut(f64) -> Result<f64, SolveError>,
    e_abs_m: f64,
    kt: f64,
    dt: f64,
    fb_n: f64,
    guess: f64,
) -> Result<f64, SolveError> {
    let shear_n = kt * e_abs_m;
    let tolerance = SLIP_FORCE_REL_TOL * shear_n + SLIP_FORCE_ABS_TOL_N;
    let par = root::Params {
        tolerance,
        // A bracket of speeds whose spring terms k_t·v·Δt differ by less than the tolerance:
        // the kinetic friction may jump at v = 0+ (its viscous part), and then no speed meets
        // the tolerance.
        x_tolerance: tolerance / (kt * dt),
        max_evaluations: SLIP_MAX_SOLVES,
    };
    let lo = root::Point {
        x: 0.0,
        g: fb_n - shear_n,
    };
    let last = std::cell::Cell::new(f64::NAN);
    let mut g = |v: f64| -> Result<f64, SolveError> {
        last.set(v);
        Ok(kinetic(v)? - kt * (e_abs_m - v * dt))
    };
    let info = root::solve(&mut g, lo, e_abs_m / dt, guess, &par)?;
    if info.best.x != last.get() {
        g(info.best.x)?;
    }
    Ok(info.best.x)
}

/// The elastic predictor of a step (module docs).
pub(super) struct Trial {
    /// d + v·Δt [m].
    pub(super) d_trial: f64,
    /// The neutral shift s(p) at this step's pressure [m].
    pub(super) shift: f64,
    /// The body's shear d_trial − s: the yield test and the force are on it, not on d.
    pub(super) e_trial: f64,
    /// The piston's speed relative to the neutral position over the step, v − ṡ [m/s]: what
    /// drives a slip from outside (the multi-rate trend checks it, not the slip speed).
    pub(super) relative_speed_mps: f64,
}

impl Trial {
    pub(super) fn new(params: &SealParams, s: &SlipState, input: &SealInput, dt: f64) -> Self {
        let d_trial = s.deflection_m + input.velocity_mps * dt;
        let shift = groove::neutral_shift_at_m(params, input.pressure_pa, input.temperature_c);
        Self {
            d_trial,
            shift,
            e_trial: d_trial - shift,
            relative_speed_mps: input.velocity_mps - (shift - s.shift_m) / dt,
        }
    }
}

/// A slipping step: its direction and slip speed.
pub(super) struct Slip {
    /// The sign of the trial shear.
    pub(super) dir: f64,
    /// [m/s]
    pub(super) v_slip: f64,
}

impl Slip {
    /// The seal was already slipping this way and the piston still moves that way relative to
    /// the neutral position: the slip rate is then v − ṡ − ė with ė ≈ 0.
    fn continuing(s: &SlipState, tr: &Trial) -> bool {
        s.slip_dir as f64 == tr.e_trial.signum() && Self::driven(tr)
    }

    /// The piston moves the way of the shear relative to the neutral position: it drives the
    /// slip (else the slip is a creep under a held shear, or against the piston's motion).
    fn driven(tr: &Trial) -> bool {
        tr.relative_speed_mps * tr.e_trial.signum() > 0.0
    }

    /// The slip that returns the shear to the last one when the slip goes on
    /// ([`Self::continuing`]), else to `q_ref`/k_t, where `q_ref` [N] is the friction the step
    /// is expected to end at (a first slip, or the creep of a seal whose breakaway fell under
    /// its held shear: only the excess of the trial slips; none if `q_ref` holds it all).
    fn new(s: &SlipState, tr: &Trial, dt: f64, q_ref: f64, kt: f64) -> Self {
        let dir = tr.e_trial.signum();
        let limit = if Self::continuing(s, tr) {
            (s.deflection_m - s.shift_m).abs()
        } else {
            q_ref / kt
        };
        Self {
            dir,
            v_slip: dir * ((tr.e_trial.abs() - limit) / dt).max(0.0),
        }
    }
}

/// A film solve as the trend records it (`multirate.rs`): the trend's mode (0 at rest:
/// stuck, held at the limit or creeping; ±1 a slip the piston drives) and the drive v − ṡ
/// [m/s] (0 at rest).
#[derive(Clone, Copy)]
pub(super) struct Solved {
    pub(super) mode: i8,
    pub(super) drive_mps: f64,
}

/// The outcome of one return mapping (not yet committed).
pub(super) struct Mapped {
    pub(super) s: SlipState,
    pub(super) slipped: bool,
    /// The film was solved this step (false: extrapolated, `multirate.rs`).
    pub(super) solved: bool,
    /// The film's `q` of this step [N] (`multirate.rs`): the breakaway when stuck, the
    /// kinetic friction (before the cap at the trial shear) when slipping.
    pub(super) q_n: f64,
    /// Slip speed [m/s] (0 when stuck).
    pub(super) v_slip: f64,
    /// The multi-rate trend's mode of the step: ±1 a slip the piston drives that way
    /// ([`Slip::driven`]), 0 at rest (stuck, held at the limit, creeping).
    pub(super) mode: i8,
    /// What drives a slip from outside, v − ṡ [m/s] (`Trial::relative_speed_mps`; 0 at
    /// rest): the multi-rate trend's input.
    pub(super) drive_mps: f64,
    /// Force of the seal on the piston [N].
    pub(super) friction: f64,
}

impl Mapped {
    /// Stuck: the seal tip moves with the piston, the force is the elastic one.
    fn stuck(s0: &SlipState, tr: &Trial, kt: f64, solved: bool, fb: f64) -> Self {
        let mut s = *s0;
        s.deflection_m = tr.d_trial;
        s.shift_m = tr.shift;
        s.slip_dir = 0;
        Self {
            s,
            slipped: false,
            solved,
            q_n: fb,
            v_slip: 0.0,
            mode: 0,
            drive_mps: 0.0,
            friction: -kt * tr.e_trial,
        }
    }

    /// A slip the piston does not drive, at the consistent slip speed of `sl`: the shear it
    /// leaves is the trial's less the slip, k_t·(|e_trial| − |v_slip|·Δt), which is the
    /// kinetic friction `q_n` within the root's tolerance (and the trial's shear itself when
    /// the seal is held at its limit, v_slip = 0).
    fn creep(
        s0: &SlipState,
        tr: &Trial,
        sl: &Slip,
        kt: f64,
        dt: f64,
        q_n: f64,
        solved: bool,
    ) -> Self {
        let left = (tr.e_trial.abs() - sl.v_slip.abs() * dt).max(0.0);
        let mut m = Self::slip(s0, tr, sl, kt, kt * left, solved);
        m.q_n = q_n;
        m.mode = 0;
        m.drive_mps = 0.0;
        m
    }

    /// Slipping with the kinetic friction `q_n` of the film, capped at k_t·|e_trial| (a slip
    /// only relaxes the shear).
    fn slip(s0: &SlipState, tr: &Trial, sl: &Slip, kt: f64, q_n: f64, solved: bool) -> Self {
        let fk = q_n.min(kt * tr.e_trial.abs());
        let mut s = *s0;
        s.deflection_m = tr.shift + sl.dir * fk / kt;
        s.shift_m = tr.shift;
        s.slip_dir = sl.dir as i8;
        Self {
            s,
            slipped: true,
            solved,
            q_n,
            v_slip: sl.v_slip,
            mode: sl.dir as i8,
            drive_mps: tr.relative_speed_mps,
            friction: -sl.dir * fk,
        }
    }
}
