//! The elasto-plastic return mapping of one step of the seal deflection (paper §5.2; the
//! rules are in the docs of [`super::stickslip`]), pure: the step's inputs, the slip state
//! and what the film says in, the mapped step out ([`Mapped`], not yet committed). The
//! mapping is a [`Machine`] that returns the film solves it needs as [`Request`]s to its
//! driver (`SealDrag::step`, which has `films::Films` answer them) and takes their
//! [`Answer`]s; between film solves the film's trend ([`super::multirate`]) stands in for
//! them.

use serde::{Deserialize, Serialize};

use super::multirate::{Ask, Between, Skip, Trend};
use super::solution::ContactSolution;
use super::stroke::Strokes;
use super::{SealInput, SealParams, SolveError, groove};
use crate::numerics::root;

/// The consistent slip speed of a slip the piston does not drive ([`Creep`]): the kinetic friction within this share of the shear plus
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

/// What the mapping asks of the film (`films::Films` answers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Request {
    /// The film the step starts from ([`Answer::Start`]): its last time level, or on a first
    /// step the steady contact at rest at the pressure and temperature of `SealInput`.
    Start(SealInput),
    /// Bring the film up to the start of the step (one solve over its lag, `multirate.rs`),
    /// answered with the caught-up film's start.
    CatchUp,
    /// Solve the film over `dt_film_s` at `at` (its velocity the sliding speed, 0 at rest),
    /// from the film the step starts from ([`Answer::Film`]).
    AtRest {
        at: SealInput,
        dt_film_s: f64,
    },
    Sliding {
        at: SealInput,
        dt_film_s: f64,
    },
}

/// What the film tells the mapping.
pub(super) enum Answer<'a> {
    /// Nothing yet: the first call of [`Machine::next`].
    Begin,
    /// To [`Request::Start`] and [`Request::CatchUp`].
    Start(FilmStart),
    /// To [`Request::AtRest`] and [`Request::Sliding`]: the film solved.
    Film(&'a ContactSolution),
}

/// What the mapping does next: ask the film, or hand over the mapped step.
pub(super) enum Next {
    Solve(Request),
    Done(Mapped),
}

/// The return mapping of one step (module docs) as a machine that asks for the film solves
/// it needs between its decisions: the driver calls [`Machine::next`] with
/// [`Answer::Begin`], runs each [`Next::Solve`] and hands back its answer, until
/// [`Next::Done`] gives the mapped step (not yet committed), or an error refuses the step.
/// The machine solves nothing and changes no state.
///
/// A step between film solves (`multirate.rs`) extrapolates the film when its trend allows;
/// one that leaves the trend first brings the film up to the start of the step (a
/// catch-up). Else the stick test is on the breakaway of the last film (or the extrapolated
/// one of a due lag), then on that of the film solved at rest; a slip solves the film at the
/// slip speed: once while the piston drives the slip, else for the consistent slip speed.
pub(super) struct Machine<'a> {
    st: Step<'a>,
    tr: Trial,
    /// The step's [`stick_margin_n`] \[N\]: one per step, whichever breakaway it is tested on.
    margin_n: f64,
    stage: Stage,
}

/// What the machine waits for.
enum Stage {
    Begin,
    /// The film the step starts from.
    Start,
    /// The film caught up to the start of the step.
    CaughtUp,
    /// The film solved at rest over `dt_film_s` (this step and the lag before it) from `from`.
    AtRest {
        from: FilmStart,
        dt_film_s: f64,
    },
    /// The film solved at the slip speed of a slip the piston drives.
    Driven(Slip),
    /// A film solved in the search for the consistent slip speed of a creep.
    Creep(Creep),
    /// The step is mapped.
    Done,
}

/// The consistent slip speed of a slip the piston does not drive [m/s, ≥ 0]: the root v of
/// F_k(v) = k_t·(|e_trial| − v·Δt), the film's kinetic friction at the slip speed equal to the
/// shear the slip leaves (numerics/root.rs). F_k(0) is taken as the breakaway that made the
/// step slip, and at v = |e_trial|/Δt the shear is gone, so a root lies between. Each point
/// is a film solve at the slip speed dir·v; the search's best point is solved again unless it
/// was the last, so the slip solution is the film at the speed returned.
#[derive(Clone, Copy)]
struct Creep {
    search: root::Search,
    dir: f64,
    dt_film_s: f64,
    /// The speed of the solve asked for (NaN before the first), and whether it is the best
    /// point solved again.
    asked: f64,
    settled: bool,
}

impl Creep {
    /// The slip at the speed asked for.
    fn slip(&self) -> Slip {
        Slip {
            dir: self.dir,
            v_slip: self.dir * self.asked,
        }
    }
}

impl<'a> Machine<'a> {
    pub(super) fn new(st: Step<'a>) -> Self {
        let tr = Trial::new(st.params, st.state, st.input, st.dt_s);
        let margin_n = stick_margin_n(&st, &tr);
        Self {
            st,
            tr,
            margin_n,
            stage: Stage::Begin,
        }
    }

    /// The answer to the last request (or [`Answer::Begin`]) in, what to do next out.
    pub(super) fn next(&mut self, answer: Answer<'_>) -> Result<Next, SolveError> {
        match (std::mem::replace(&mut self.stage, Stage::Done), answer) {
            (Stage::Begin, Answer::Begin) => {
                self.stage = Stage::Start;
                Ok(Next::Solve(Request::Start(*self.st.input)))
            }
            (Stage::Start, Answer::Start(start)) => self.between_solves(start),
            (Stage::CaughtUp, Answer::Start(start)) => self.stick_test(start, None),
            (Stage::AtRest { from, dt_film_s }, Answer::Film(sol)) => {
                self.at_rest(from, dt_film_s, sol)
            }
            (Stage::Driven(sl), Answer::Film(sol)) => self.slipped(sl, true, sol),
            (Stage::Creep(c), Answer::Film(sol)) => self.creep(c, sol),
            // A driver that answers something else than what was asked (a bug).
            _ => Err(SolveError::OutOfDomain(
                "the film answered the return mapping out of turn".into(),
            )),
        }
    }

    /// A step between film solves (`multirate.rs`): skip the solve when the film's trend
    /// allows it, else solve the lag whole if it is due, or the step on its own after a
    /// catch-up of the lag.
    fn between_solves(&mut self, start: FilmStart) -> Result<Next, SolveError> {
        let (st, tr) = (&self.st, &self.tr);
        let ask = Ask {
            shear_n: st.kt_n_per_m * tr.e_trial,
            stick_margin_n: self.margin_n,
            driven: Slip::driven(tr),
            drive_mps: tr.relative_speed_mps,
            lag_s: st.dt_s + start.lag_s,
            pressure_pa: st.input.pressure_pa,
            temperature_c: st.input.temperature_c,
        };
        match start.trend.between_solves(&ask, &st.params.lag_params()) {
            Between::Skip(skip) => {
                let m = skipped(st, tr, skip);
                self.done(m, None)
            }
            Between::Due(fb_hat) => self.stick_test(start, Some(fb_hat)),
            Between::Break if start.lag_s > 0.0 => {
                self.stage = Stage::CaughtUp;
                Ok(Next::Solve(Request::CatchUp))
            }
            Between::Break => self.stick_test(start, None),
        }
    }

    /// The stick test of a solved step on `fb_pred` (the extrapolated breakaway; None: that
    /// of the film `from`), then on the breakaway of the film solved at rest.
    fn stick_test(&mut self, from: FilmStart, fb_pred: Option<f64>) -> Result<Next, SolveError> {
        // The film's step: this one and the ones since the last solve.
        let dt_film_s = self.st.dt_s + from.lag_s;
        let fb = fb_pred.unwrap_or(from.breakaway_n);
        if self.slips(fb) {
            return self.slip(from, dt_film_s, fb);
        }
        self.stage = Stage::AtRest { from, dt_film_s };
        let at = self.at(0.0);
        Ok(Next::Solve(Request::AtRest { at, dt_film_s }))
    }

    /// The stick test on the breakaway of the film `sol` solved at rest.
    fn at_rest(
        &mut self,
        from: FilmStart,
        dt_film_s: f64,
        sol: &ContactSolution,
    ) -> Result<Next, SolveError> {
        let fb = sol.breakaway_friction_n;
        if self.slips(fb) {
            return self.slip(from, dt_film_s, fb);
        }
        let m = Mapped::stuck(self.st.state, &self.tr, self.st.kt_n_per_m, true, fb);
        self.done(m, Some(sol))
    }

    /// A slip past the breakaway `fb`: the film solved at the slip speed of a slip the piston
    /// drives, else the search for the consistent slip speed, from the slip speed at which
    /// the film's kinetic friction is the shear that is left: from the trend's friction of a
    /// vanishing slip speed if the film was at rest, else from the breakaway.
    fn slip(&mut self, from: FilmStart, dt_film_s: f64, fb: f64) -> Result<Next, SolveError> {
        let (st, tr, kt) = (&self.st, &self.tr, self.st.kt_n_per_m);
        if Slip::driven(tr) {
            let sl = Slip::new(st.state, tr, st.dt_s, fb, kt);
            let at = self.at(sl.v_slip);
            self.stage = Stage::Driven(sl);
            return Ok(Next::Solve(Request::Sliding { at, dt_film_s }));
        }
        let dir = tr.e_trial.signum();
        let q_ref = (from.trend.creep_q_ahead(dir as i8, dt_film_s))
            .filter(|q| *q < (kt * tr.e_trial).abs())
            .unwrap_or(fb);
        let guess = Slip::new(st.state, tr, st.dt_s, q_ref, kt).v_slip.abs();
        let (e_abs, dt) = (tr.e_trial.abs(), st.dt_s);
        let shear_n = kt * e_abs;
        let tolerance = SLIP_FORCE_REL_TOL * shear_n + SLIP_FORCE_ABS_TOL_N;
        let par = root::Params {
            tolerance,
            // A bracket of speeds whose spring terms k_t·v·Δt differ by less than the
            // tolerance: the kinetic friction may jump at v = 0+ (its viscous part), and then
            // no speed meets the tolerance.
            x_tolerance: tolerance / (kt * dt),
            max_evaluations: SLIP_MAX_SOLVES,
        };
        let lo = root::Point {
            x: 0.0,
            g: fb - shear_n,
        };
        let (search, probe) = root::Search::new(lo, e_abs / dt, guess, &par);
        let c = Creep {
            search,
            dir,
            dt_film_s,
            asked: f64::NAN,
            settled: false,
        };
        self.creep_probe(c, probe, None)
    }

    /// A film solved in the search for the consistent slip speed ([`Creep`]).
    fn creep(&mut self, mut c: Creep, sol: &ContactSolution) -> Result<Next, SolveError> {
        if c.settled {
            return self.slipped(c.slip(), false, sol);
        }
        let (kt, dt, e_abs) = (self.st.kt_n_per_m, self.st.dt_s, self.tr.e_trial.abs());
        let g = sol.friction_n.abs() - kt * (e_abs - c.asked * dt);
        let probe = c.search.tell(g);
        self.creep_probe(c, probe, Some(sol))
    }

    /// The next solve of the search, or at its end the slip at its best point, solved again
    /// unless `last` (the film just solved, if any) is at it.
    fn creep_probe(
        &mut self,
        mut c: Creep,
        probe: root::Probe,
        last: Option<&ContactSolution>,
    ) -> Result<Next, SolveError> {
        match probe {
            root::Probe::Evaluate(v) => {
                c.asked = v;
                self.ask_creep(c)
            }
            root::Probe::Done(info) => match last {
                Some(sol) if info.best.x == c.asked => self.slipped(c.slip(), false, sol),
                _ => {
                    c.asked = info.best.x;
                    c.settled = true;
                    self.ask_creep(c)
                }
            },
        }
    }

    /// The film solve at the creep speed `c.asked`.
    fn ask_creep(&mut self, c: Creep) -> Result<Next, SolveError> {
        let (at, dt_film_s) = (self.at(c.dir * c.asked), c.dt_film_s);
        self.stage = Stage::Creep(c);
        Ok(Next::Solve(Request::Sliding { at, dt_film_s }))
    }

    /// The slip `sl` with the film `sol` solved at its speed: a slip the piston drives, or a
    /// creep at its consistent speed.
    fn slipped(
        &mut self,
        sl: Slip,
        driven: bool,
        sol: &ContactSolution,
    ) -> Result<Next, SolveError> {
        let q_n = sol.friction_n.abs();
        if !q_n.is_finite() {
            return Err(SolveError::NotConverged {
                iterations: sol.iterations,
                residual: f64::INFINITY,
            });
        }
        let (s0, tr, kt, dt) = (self.st.state, &self.tr, self.st.kt_n_per_m, self.st.dt_s);
        let m = if driven {
            Mapped::slip(s0, tr, &sl, kt, q_n, true)
        } else {
            Mapped::creep(s0, tr, &sl, kt, dt, q_n, true)
        };
        self.done(m, Some(sol))
    }

    /// The mapped step, if admissible (`solved`: the film solved this step, None if it was
    /// extrapolated).
    fn done(&mut self, m: Mapped, solved: Option<&ContactSolution>) -> Result<Next, SolveError> {
        admissible(self.st.params, &m, solved)?;
        self.stage = Stage::Done;
        Ok(Next::Done(m))
    }

    /// The stick test of the step on the breakaway `fb` \[N\]: does its trial shear slip?
    fn slips(&self, fb: f64) -> bool {
        (self.st.kt_n_per_m * self.tr.e_trial).abs() > fb - self.margin_n
    }

    /// The film's inputs of a solve at the sliding speed `v_mps`: the step's pressure and
    /// temperature.
    fn at(&self, v_mps: f64) -> SealInput {
        SealInput {
            velocity_mps: v_mps,
            ..*self.st.input
        }
    }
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

/// How far below the breakaway the trial shear of this step still slips \[N\]: for a slip
/// that goes on ([`Slip::continuing`]) the force resolution of a slip solve
/// ([`SLIP_FORCE_REL_TOL`]·shear + [`SLIP_FORCE_ABS_TOL_N`]), else 0. A continuing slip
/// holds its shear at the kinetic friction, so its next trial exceeds that by k_t·v·Δt.
/// Where the kinetic friction lies within that resolution below the breakaway, a bare
/// comparison would stick and slip on alternate steps once k_t·v·Δt falls under the
/// difference, so the film would see a chatter set by Δt instead of the slip.
fn stick_margin_n(st: &Step, tr: &Trial) -> f64 {
    if Slip::continuing(st.state, tr) {
        SLIP_FORCE_REL_TOL * (st.kt_n_per_m * tr.e_trial).abs() + SLIP_FORCE_ABS_TOL_N
    } else {
        0.0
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
#[derive(Debug)]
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

#[cfg(test)]
mod tests {
    use super::*;

    /// k_t [N/m] and Δt [s] of the steps below; at zero pressure the neutral shift is 0, so
    /// the shear is the deflection: e = d + v·Δt.
    const KT: f64 = 1e6;
    const DT: f64 = 1e-3;

    fn input(v_mps: f64) -> SealInput {
        SealInput {
            velocity_mps: v_mps,
            pressure_pa: 0.0,
            temperature_c: 23.0,
        }
    }

    /// The film the step starts from: its breakaway, its lag, no trend yet.
    fn start(breakaway_n: f64, lag_s: f64) -> FilmStart {
        FilmStart {
            breakaway_n,
            lag_s,
            trend: Trend::default(),
        }
    }

    /// Run the machine of a step from `state` at `v_mps`, answering its requests: the start
    /// `starts[0]`, after a catch-up `starts[1]`, a solve with the film `film` makes of it.
    /// Returns the outcome and the requests.
    fn run(
        state: &SlipState,
        v_mps: f64,
        starts: [FilmStart; 2],
        mut film: impl FnMut(&Request) -> ContactSolution,
    ) -> (Result<Mapped, SolveError>, Vec<Request>) {
        let params = SealParams::default();
        let input = input(v_mps);
        let mut machine = Machine::new(Step {
            params: &params,
            state,
            input: &input,
            dt_s: DT,
            kt_n_per_m: KT,
        });
        let (mut asked, mut sol) = (Vec::new(), None);
        let mut answer = Answer::Begin;
        loop {
            let request = match machine.next(answer) {
                Ok(Next::Solve(request)) => request,
                Ok(Next::Done(m)) => return (Ok(m), asked),
                Err(e) => return (Err(e), asked),
            };
            asked.push(request);
            answer = match request {
                Request::Start(_) => Answer::Start(starts[0]),
                Request::CatchUp => Answer::Start(starts[1]),
                Request::AtRest { .. } | Request::Sliding { .. } => {
                    Answer::Film(sol.insert(film(&request)))
                }
            };
        }
    }

    /// A film of this breakaway and kinetic friction [N].
    fn solved(breakaway_n: f64, friction_n: f64) -> ContactSolution {
        ContactSolution {
            breakaway_friction_n: breakaway_n,
            friction_n,
            ..Default::default()
        }
    }

    fn speed(r: &Request) -> f64 {
        match r {
            Request::AtRest { at, .. } | Request::Sliding { at, .. } => at.velocity_mps,
            Request::Start(_) | Request::CatchUp => f64::NAN,
        }
    }

    /// By hand: v = 1 mm/s over 1 ms from d = 0 gives e = 1 µm, a shear of 1 N, within the
    /// last breakaway (50 N): the film is solved at rest over the step, and within its
    /// breakaway (40 N) the seal sticks with the elastic force −k_t·e = −1 N.
    #[test]
    fn a_shear_within_the_breakaway_sticks_on_the_film_at_rest() {
        let (m, asked) = run(&SlipState::default(), 1e-3, [start(50.0, 0.0); 2], |_| {
            solved(40.0, 0.0)
        });
        let m = m.unwrap();
        assert!(matches!(asked[0], Request::Start(_)));
        assert!(
            matches!(asked[1], Request::AtRest { at, dt_film_s } if at.velocity_mps == 0.0 && dt_film_s == DT)
        );
        assert_eq!(asked.len(), 2);
        assert!(!m.slipped && m.solved && m.q_n == 40.0 && m.v_slip == 0.0);
        assert!((m.friction + 1.0).abs() < 1e-9, "{}", m.friction);
        assert!((m.s.deflection_m - 1e-6).abs() < 1e-15);
    }

    /// By hand: v = 0.1 m/s over 1 ms gives a shear of 100 N past the last breakaway (50 N):
    /// a first slip the piston drives, at the overshoot (e − F_b/k_t)/Δt = (1e-4 − 5e-5)/1e-3
    /// = 0.05 m/s, with no solve at rest; the film's kinetic friction of 30 N is the force,
    /// and the deflection returns to F_k/k_t = 30 µm. A film whose friction is not finite
    /// refuses the step.
    #[test]
    fn a_driven_slip_solves_the_film_once_at_the_overshoot() {
        let (m, asked) = run(&SlipState::default(), 0.1, [start(50.0, 0.0); 2], |_| {
            solved(45.0, -30.0)
        });
        let m = m.unwrap();
        assert_eq!(asked.len(), 2);
        assert!(matches!(asked[1], Request::Sliding { .. }));
        assert!(
            (speed(&asked[1]) - 0.05).abs() < 1e-12,
            "{}",
            speed(&asked[1])
        );
        assert!(m.slipped && m.solved && m.mode == 1);
        assert!((m.v_slip - 0.05).abs() < 1e-12);
        assert!((m.friction + 30.0).abs() < 1e-12 && m.q_n == 30.0);
        assert!((m.s.deflection_m - 3e-5).abs() < 1e-15);
        let (r, _) = run(&SlipState::default(), 0.1, [start(50.0, 0.0); 2], |_| {
            solved(45.0, f64::NAN)
        });
        assert!(matches!(r, Err(SolveError::NotConverged { .. })), "{r:?}");
    }

    /// By hand: a seal that slipped towards the disc last step, its shear held at 49.990 N
    /// (d = 49.99 µm), is driven on at v = 1 µm/s. Over 1 ms the trial shear is
    /// k_t·(d + v·Δt) = 49.991 N, 9 mN under the breakaway of 50 N. The slip solve's force
    /// resolution is 1e-4·49.991 + 1e-3 ≈ 6.0 mN, so the seal sticks. From d = 49.996 µm the
    /// trial is 49.997 N, 3 mN under: within the resolution, the slip goes on at the drive
    /// speed (the shear returns to the last: 1 µm/s) and the film is solved sliding. The same
    /// 49.997 N from a stuck seal meets the bare breakaway and sticks.
    #[test]
    fn a_continuing_slip_goes_on_within_the_slip_resolution_under_the_breakaway() {
        let slipping = |d_m: f64| SlipState {
            deflection_m: d_m,
            slip_dir: 1,
            ..Default::default()
        };
        let at_rest_film = |_: &Request| solved(50.0, -49.99);
        // 9 mN under the breakaway: outside the resolution, stuck.
        let (m, asked) = run(
            &slipping(49.99e-6),
            1e-6,
            [start(50.0, 0.0); 2],
            at_rest_film,
        );
        let m = m.unwrap();
        assert!(!m.slipped, "{m:?}");
        assert!(matches!(asked[1], Request::AtRest { .. }));
        // 3 mN under: the slip goes on at the drive speed.
        let (m, asked) = run(&slipping(49.996e-6), 1e-6, [start(50.0, 0.0); 2], |_| {
            solved(50.0, -49.996)
        });
        let m = m.unwrap();
        assert!(m.slipped && m.mode == 1, "{m:?}");
        assert!(matches!(asked[1], Request::Sliding { .. }), "{asked:?}");
        assert!((m.v_slip - 1e-6).abs() < 1e-15, "{}", m.v_slip);
        assert!((m.s.deflection_m - 49.996e-6).abs() < 1e-15);
        // The same trial from a stuck seal: the bare breakaway, stuck.
        let stuck = SlipState {
            deflection_m: 49.996e-6,
            ..Default::default()
        };
        let (m, _) = run(&stuck, 1e-6, [start(50.0, 0.0); 2], |_| solved(50.0, 0.0));
        assert!(!m.unwrap().slipped);
    }

    /// By hand: a still piston and a held shear of 60 N (d = 60 µm) past a breakaway of
    /// 50 N: a creep the piston does not drive. With a film whose kinetic friction is
    /// F_k(v) = 40 N + 500 N·s/m·v, the consistent speed solves 40 + 500·v = k_t·(e − v·Δt)
    /// = 60 − 1000·v: v = 20/1500 m/s. The search starts at the overshoot over the
    /// breakaway, (60 − 50)/k_t/Δt = 0.01 m/s (g = 45 − 50 = −5 N), goes out along the secant
    /// from g(0) = F_b − 60 = −10 N to 0.02 m/s (g = +10 N), and regula falsi lands on the
    /// root: three solves, the last at the speed returned (so no solve again). The force is
    /// the spring's, −k_t·(e − v·Δt) = −F_k(v).
    #[test]
    fn a_creep_slips_at_the_consistent_speed() {
        let held = SlipState {
            deflection_m: 6e-5,
            ..Default::default()
        };
        let (m, asked) = run(&held, 0.0, [start(50.0, 0.0); 2], |r| {
            solved(50.0, -(40.0 + 500.0 * speed(r).abs()))
        });
        let m = m.unwrap();
        let tol = SLIP_FORCE_REL_TOL * 60.0 + SLIP_FORCE_ABS_TOL_N;
        assert!((speed(&asked[1]) - 0.01).abs() < 1e-12, "{asked:?}");
        assert_eq!(asked.len(), 4, "{asked:?}");
        assert!((speed(&asked[2]) - 0.02).abs() < 1e-12, "{asked:?}");
        assert!(m.slipped && m.mode == 0, "a creep is at rest for the trend");
        assert!(
            (m.v_slip - 20.0 / 1500.0).abs() <= tol / 1500.0,
            "{}",
            m.v_slip
        );
        assert_eq!(speed(asked.last().unwrap()), m.v_slip);
        let spring = KT * (6e-5 - m.v_slip * DT);
        assert!((m.friction + spring).abs() < 1e-9, "{}", m.friction);
        assert!((spring - (40.0 + 500.0 * m.v_slip)).abs() <= tol);
    }

    /// A film that lags the seal by 0.2 ms, with no trend to extrapolate it by, is first
    /// caught up; the stick test is then on the caught-up film (breakaway 50 N here, not
    /// the 1 N of the lagging film), whose solve at rest spans this step alone.
    #[test]
    fn a_lagging_film_without_a_trend_is_caught_up_first() {
        let (m, asked) = run(
            &SlipState::default(),
            1e-3,
            [start(1.0, 2e-4), start(50.0, 0.0)],
            |_| solved(40.0, 0.0),
        );
        assert!(!m.unwrap().slipped);
        assert!(matches!(asked[1], Request::CatchUp), "{asked:?}");
        assert!(
            matches!(asked[2], Request::AtRest { dt_film_s, .. } if dt_film_s == DT),
            "{asked:?}"
        );
    }

    /// An answer out of turn is an error, not a panic.
    #[test]
    fn an_answer_out_of_turn_is_refused() {
        let params = SealParams::default();
        let (state, input) = (SlipState::default(), input(0.0));
        let mut machine = Machine::new(Step {
            params: &params,
            state: &state,
            input: &input,
            dt_s: DT,
            kt_n_per_m: KT,
        });
        let sol = ContactSolution::default();
        assert!(machine.next(Answer::Film(&sol)).is_err());
    }
}
