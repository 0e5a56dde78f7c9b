//! The film of the seal as time levels, and the film solves of one seal step (eqs. 4–5 with
//! their time terms).
//!
//! A [`FilmLevel`] is what the next implicit step starts from. `march` advances a level
//! over a step at the step's inputs, as one implicit step or, if that does not converge, as
//! 2, 4, … 2^[`MAX_HALVINGS`] sub-steps (for a short enough step the storage terms make the
//! Jacobian regular: docs/physics.md, "Time terms"). `Films` is the seal's film over one
//! step: it answers the requests of the return mapping (`mapping.rs`), and commits the film
//! once the step is mapped (the level, and the [`Lag`] of the multi-rate stepping).

use serde::{Deserialize, Serialize};

use super::mapping::{Answer, FilmStart, Mapped, Request, Solved};
use super::multirate::{Lag, Sample, Trend};
use super::solver::{self, ContactSolution, SolveRequest, Start, TimeStep, Workspace};
use super::{SealInput, SealParams, SolveError, contact, fluid, wear};

/// A film step that does not converge is retried with up to 2^MAX_HALVINGS sub-steps.
pub const MAX_HALVINGS: u32 = 12;

/// A film state: fluid content ρ·g_s and separation per cell (full grid), the Newton start,
/// the sliding speed, pressure and temperature it was solved at, and its breakaway.
#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FilmLevel {
    /// Empty before the seal's first step.
    pub mass_kg_m2: Vec<f64>,
    pub separation_m: Vec<f64>,
    pub warm: Vec<f64>,
    pub velocity_mps: f64,
    pub pressure_pa: f64,
    pub temperature_c: f64,
    /// Breakaway friction f_c·∫p_c of this state \[N\]: tested by the next step's predictor.
    pub breakaway_n: f64,
}

clone_by_fields!(FilmLevel, new: |_| Self::default(), copy: [
    mass_kg_m2, separation_m, warm, velocity_mps, pressure_pa, temperature_c, breakaway_n,
]);

impl FilmLevel {
    pub fn is_empty(&self) -> bool {
        self.mass_kg_m2.is_empty()
    }

    /// This level := the end of a converged solve at `input` (buffers reused).
    pub fn set_from(
        &mut self,
        params: &SealParams,
        input: &SealInput,
        sol: &ContactSolution,
        ws: &Workspace,
    ) {
        fluid_content_into(params, sol, &mut self.mass_kg_m2);
        self.separation_m.clone_from(&sol.separation_m);
        ws.warm_state(&mut self.warm);
        self.velocity_mps = input.velocity_mps;
        self.pressure_pa = input.pressure_pa;
        self.temperature_c = input.temperature_c;
        self.breakaway_n = sol.breakaway_friction_n;
    }

    /// Sizes and values a restored level of an `n`-cell grid with `ny` rows must have (a
    /// restored state is host input).
    pub fn check(&self, n: usize, ny: usize) -> Result<(), String> {
        if self.is_empty() {
            // Before the first step: nothing else may be there either.
            return if self.separation_m.is_empty() && self.warm.is_empty() {
                Ok(())
            } else {
                Err("film state: no fluid content but a separation or warm start".into())
            };
        }
        if self.mass_kg_m2.len() != n || self.separation_m.len() != n {
            return Err(format!("film state: {n} cells expected"));
        }
        if self.warm.len() != 3 * n && self.warm.len() != 3 * ny {
            return Err(format!(
                "film state: warm start of 3*{n} or 3*{ny} values expected"
            ));
        }
        if !self.mass_kg_m2.iter().all(|m| m.is_finite() && *m >= 0.0) {
            return Err("film state: fluid content must be finite and >= 0".into());
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&self.separation_m) && finite(&self.warm)) {
            return Err("film state: separation and warm start must be finite".into());
        }
        let inputs = [self.velocity_mps, self.pressure_pa, self.temperature_c];
        if !inputs.iter().all(|x| x.is_finite()) {
            return Err("film state: velocity, pressure and temperature must be finite".into());
        }
        if !(self.breakaway_n.is_finite() && self.breakaway_n >= 0.0) {
            return Err("film state: breakaway must be finite and >= 0".into());
        }
        Ok(())
    }
}

/// The fluid content ρ(p_f)·g_s of every cell of a solution [kg/m²], g_s = σ·F_1(−h/σ) the
/// real mean gap (the storage of the time term): the film state of the next step.
pub fn fluid_content_into(params: &SealParams, sol: &ContactSolution, out: &mut Vec<f64>) {
    let sigma = params.composite_roughness_m();
    let fields = (&sol.fluid_pressure_pa[..], &sol.separation_m[..]);
    sol.per_cell_into(
        fields,
        |p, h| fluid::density_kg_m3(params, p) * contact::expected_gap_m(sigma, h / sigma),
        out,
    );
}

/// The steady contact at rest (V = 0) at the input's pressure and temperature, solved into
/// `sol` and recorded as the level `out` to march from (the steady solve with its fallbacks;
/// at V = 0 it converges directly everywhere tried, docs/physics.md).
pub fn rest_level_into(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    ws: &mut Workspace,
    sol: &mut ContactSolution,
    out: &mut FilmLevel,
) -> Result<(), SolveError> {
    let rest = SealInput {
        velocity_mps: 0.0,
        ..*input
    };
    let req = SolveRequest::steady(params, &rest).with_wear(wear);
    solver::solve_contact_into(&req, ws, sol)?;
    out.set_from(params, &rest, sol, ws);
    Ok(())
}

/// One attempted implicit step from `level`: Ok(true) accepted (`out` holds the solution),
/// Ok(false) not converged.
pub(super) fn try_step(
    params: &SealParams,
    input: &SealInput,
    wear: Option<&[f64]>,
    ws: &mut Workspace,
    level: &FilmLevel,
    dt: f64,
    out: &mut ContactSolution,
) -> Result<bool, SolveError> {
    let start = if ws.load_warm_state(&level.warm, level.warm.len() / 3) {
        Start::Warm
    } else {
        Start::Cold
    };
    let ts = TimeStep {
        dt_s: dt,
        mass_old_kg_m2: &level.mass_kg_m2,
        separation_old_m: &level.separation_m,
    };
    let req = SolveRequest {
        params,
        input: *input,
        wear_m: wear,
        start,
        time: Some(ts),
    };
    match solver::solve_level_into(&req, ws, out) {
        Ok(()) => Ok(true),
        Err(SolveError::NotConverged { .. }) => Ok(false),
        Err(e) => Err(e),
    }
}

/// Advance the film from `from` over `dt` at the sliding speed of `input` into `out`, as one
/// implicit step or, if that does not converge, as 2, 4, … equal sub-steps along which the
/// sliding speed, pressure and temperature move linearly from those of `from` to the
/// input's (each sub-step then is a small change of a converged state; the end of the step
/// is at the input). The sub-steps' levels go through `tmp`. Returns the number of sub-steps.
#[allow(clippy::too_many_arguments)]
pub(super) fn march(
    params: &SealParams,
    input: &SealInput,
    wear: &[f64],
    ws: &mut Workspace,
    from: &FilmLevel,
    dt: f64,
    tmp: &mut FilmLevel,
    out: &mut ContactSolution,
) -> Result<u32, SolveError> {
    for halvings in 0..=MAX_HALVINGS {
        let m = 1u32 << halvings;
        let h = dt / m as f64;
        let mut ok = true;
        for sub in 0..m {
            let level = if sub == 0 { from } else { &*tmp };
            let frac = (sub + 1) as f64 / m as f64;
            let lerp = |a: f64, b: f64| if m == 1 { b } else { a + (b - a) * frac };
            let at = SealInput {
                velocity_mps: lerp(from.velocity_mps, input.velocity_mps),
                pressure_pa: lerp(from.pressure_pa, input.pressure_pa),
                temperature_c: lerp(from.temperature_c, input.temperature_c),
            };
            if !try_step(params, &at, Some(wear), ws, level, h, out)? {
                ok = false;
                break;
            }
            if sub + 1 < m {
                tmp.set_from(params, &at, out, ws);
            }
        }
        if ok {
            return Ok(m);
        }
    }
    Err(SolveError::NotConverged {
        iterations: out.iterations,
        residual: f64::INFINITY,
    })
}

/// The level and lag := after the film solve `sol` over `dt_film` s at `input`, as the trend
/// sees it (`solved`): the time level, the trend, and the wear per metre of slip (eq. 25).
#[allow(clippy::too_many_arguments)]
fn advance(
    level: &mut FilmLevel,
    lag: &mut Lag,
    params: &SealParams,
    input: &SealInput,
    sol: &ContactSolution,
    ws: &Workspace,
    dt_film: f64,
    solved: Solved,
) {
    // The trend's q: the breakaway at rest, the kinetic friction of a driven slip.
    let q_n = if solved.mode == 0 {
        sol.breakaway_friction_n
    } else {
        sol.friction_n.abs()
    };
    let sample = Sample {
        mode: solved.mode,
        q_n,
        breakaway_n: sol.breakaway_friction_n,
        poiseuille_n: sol.friction_poiseuille_n,
        pressure_pa: input.pressure_pa,
        temperature_c: input.temperature_c,
        drive_mps: solved.drive_mps,
    };
    level.set_from(params, input, sol, ws);
    wear::per_metre_of_slip_into(params, sol, &mut lag.wear_per_m);
    lag.trend = lag
        .trend
        .after_solve(&sample, dt_film, &params.lag_params());
    lag.time_s = 0.0;
}

/// What the film solves of a step write and do not keep: the workspace, the stuck and the
/// slip solutions, the march's sub-step level, the rest level of a first step, and the film
/// and lag caught up to the start of the step (the state's own until the commit).
#[derive(Debug, Default)]
pub(super) struct Scratch {
    pub(super) ws: Workspace,
    pub(super) sol_stick: ContactSolution,
    pub(super) sol_slip: ContactSolution,
    tmp: FilmLevel,
    rest: FilmLevel,
    caught: FilmLevel,
    caught_lag: Lag,
    /// Sub-steps of the film solves of the last step (1 per solve when none was split).
    pub(super) substeps: u32,
}

/// The seal's film over one step: it answers the return mapping's [`Request`]s, each solve
/// a [`march`] from the film the step starts from (the last time level, on a first step the
/// rest state, after a catch-up the caught-up film), and commits the film once the step is
/// mapped. Only the commit changes the film and its lag: a step that fails leaves them as
/// they were.
pub(super) struct Films<'a> {
    params: &'a SealParams,
    wear_m: &'a [f64],
    film: &'a mut FilmLevel,
    lag: &'a mut Lag,
    sc: &'a mut Scratch,
    /// The step caught the film up: it starts from the scratch's `caught`, `caught_lag`.
    caught_up: bool,
}

/// The film outputs of a solved step: film ratio min and mean, asperity share, iterations.
pub(super) type FilmOut = (f64, f64, f64, u32);

impl<'a> Films<'a> {
    /// The film of a step, from the seal's film level and lag.
    pub(super) fn new(
        params: &'a SealParams,
        wear_m: &'a [f64],
        film: &'a mut FilmLevel,
        lag: &'a mut Lag,
        sc: &'a mut Scratch,
    ) -> Self {
        sc.substeps = 0;
        Self {
            params,
            wear_m,
            film,
            lag,
            sc,
            caught_up: false,
        }
    }

    /// The answer to one request of the return mapping (`mapping.rs`).
    pub(super) fn solve(&mut self, req: Request) -> Result<Answer<'_>, SolveError> {
        match req {
            Request::Start(input) => {
                if self.film.is_empty() {
                    // A first step: the film starts from the steady contact at rest at this
                    // step's inputs (the seal installed and held there).
                    let (p, w, sc) = (self.params, self.wear_m, &mut *self.sc);
                    let (ws, sol, rest) = (&mut sc.ws, &mut sc.sol_stick, &mut sc.rest);
                    rest_level_into(p, &input, Some(w), ws, sol, rest)?;
                }
                Ok(Answer::Start(self.start()))
            }
            Request::CatchUp => {
                self.catch_up()?;
                Ok(Answer::Start(self.start()))
            }
            Request::AtRest { at, dt_film_s } => {
                self.solve_at(&at, dt_film_s, false)?;
                Ok(Answer::Film(&self.sc.sol_stick))
            }
            Request::Sliding { at, dt_film_s } => {
                self.solve_at(&at, dt_film_s, true)?;
                Ok(Answer::Film(&self.sc.sol_slip))
            }
        }
    }

    /// Commit the film of the step `m` of `dt` s at `input`: a caught-up film becomes the
    /// seal's, then a solved film becomes the time level (its outputs returned), else the
    /// step adds to the lag.
    pub(super) fn commit(self, input: &SealInput, m: &Mapped, dt: f64) -> Option<FilmOut> {
        let sc = &mut *self.sc;
        if self.caught_up {
            std::mem::swap(self.film, &mut sc.caught);
            std::mem::swap(self.lag, &mut sc.caught_lag);
        }
        if !m.solved {
            self.lag.time_s += dt;
            self.lag.input = *input;
            self.lag.film_speed_mps = m.v_slip;
            self.lag.drive_mps = m.drive_mps;
            return None;
        }
        let sol = if m.slipped {
            &sc.sol_slip
        } else {
            &sc.sol_stick
        };
        let dt_film = dt + self.lag.time_s;
        let solved = Solved {
            mode: m.mode,
            drive_mps: m.drive_mps,
        };
        advance(
            self.film,
            self.lag,
            self.params,
            input,
            sol,
            &sc.ws,
            dt_film,
            solved,
        );
        Some((
            sol.film_ratio_min,
            sol.film_ratio_mean,
            sol.asperity_load_share,
            sol.iterations,
        ))
    }

    /// The film the step starts from and its lag.
    fn from(&self) -> (&FilmLevel, &Lag) {
        if self.caught_up {
            (&self.sc.caught, &self.sc.caught_lag)
        } else {
            (self.film, self.lag)
        }
    }

    /// The film the step starts from, as the mapping reads it.
    fn start(&self) -> FilmStart {
        let (film, lag) = self.from();
        if film.is_empty() {
            // A first step: the rest state, with no lag and no trend yet.
            return FilmStart {
                breakaway_n: self.sc.rest.breakaway_n,
                lag_s: 0.0,
                trend: Trend::default(),
            };
        }
        FilmStart {
            breakaway_n: film.breakaway_n,
            lag_s: lag.time_s,
            trend: lag.trend,
        }
    }

    /// One film solve over `dt_film_s` at `at` (into the slip solution if `slipping`, else
    /// the stuck one), from the film the step starts from.
    fn solve_at(
        &mut self,
        at: &SealInput,
        dt_film_s: f64,
        slipping: bool,
    ) -> Result<(), SolveError> {
        let Scratch {
            ws,
            sol_stick,
            sol_slip,
            tmp,
            rest,
            caught,
            substeps,
            ..
        } = &mut *self.sc;
        let from = if self.caught_up {
            &*caught
        } else if self.film.is_empty() {
            &*rest
        } else {
            &*self.film
        };
        let out = if slipping { sol_slip } else { sol_stick };
        *substeps += march(self.params, at, self.wear_m, ws, from, dt_film_s, tmp, out)?;
        Ok(())
    }

    /// One solve over the time the film lags, at the sliding speed, pressure and temperature
    /// of the steps it skipped, in their mode: the caught-up film and lag go to the scratch.
    fn catch_up(&mut self) -> Result<(), SolveError> {
        let (lag, sc) = (&*self.lag, &mut *self.sc);
        let mode = lag.trend.mode();
        let sol = if mode == 0 {
            &mut sc.sol_stick
        } else {
            &mut sc.sol_slip
        };
        let input = lag.input;
        let at = SealInput {
            velocity_mps: lag.film_speed_mps,
            ..input
        };
        let (p, w, ws) = (self.params, self.wear_m, &mut sc.ws);
        sc.substeps += march(p, &at, w, ws, self.film, lag.time_s, &mut sc.tmp, sol)?;
        // The trend records the drive the last skipped step had, as it records its pressure
        // and temperature. Its extrapolation would do as an input (the skipped steps kept
        // within its tolerance), but not as a sample: over the short interval to the next
        // solve, that tolerance becomes a rate, and the trend's drive swings from one side
        // of the true one to the other at every solve.
        let solved = Solved {
            mode,
            drive_mps: lag.drive_mps,
        };
        let dt_film = lag.time_s;
        sc.caught.clone_from(self.film);
        sc.caught_lag.clone_from(lag);
        let (level, lag_after) = (&mut sc.caught, &mut sc.caught_lag);
        advance(level, lag_after, p, &input, sol, ws, dt_film, solved);
        self.caught_up = true;
        Ok(())
    }
}
