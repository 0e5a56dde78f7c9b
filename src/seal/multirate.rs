//! Multi-rate film stepping (issue 11, item 5): the film is not solved in every step of the
//! seal, only when its last solves say that it must be.
//!
//! The seal's stick/slip needs one number from the film per step, `q`: the breakaway friction
//! f_c·∫p_c while the seal sticks, the kinetic friction while it slips. The film changes on
//! its own time scale (relaxation times of 0.01–100 s, docs/physics.md), usually far longer
//! than a communication step. So between two film solves `q` is extrapolated linearly from the
//! last two, and the next solve integrates the whole time since the last one as one implicit
//! (backward-Euler) step. Both errors are of the same order, ½·|q̈|·Δ² for a lag Δ; one
//! controller bounds them:
//! * after each solve, the error of the extrapolation that the previous two solves would have
//!   made (|q − q_pred|, measured, not modelled) sets the next lag by the usual step-size rule
//!   Δ_next = Δ·safety·√(tol/err), grown by at most `growth` per solve and capped at
//!   `max_lag_s` (`max_rest_lag_s` at rest, below), with tol = `rel_tol`·|q| + `abs_tol_n`;
//! * a step may skip the solve only in the mode of the last three solves, and only while the
//!   inputs stay within their tolerances of their own linear extrapolations: a jump of
//!   pressure, temperature or of the speed that drives a slip (the piston's speed relative to
//!   the seal's neutral position, v − ṡ) that `q`'s history cannot know of forces a solve
//!   ([`Verdict::Break`]). The film is then first brought up to the start of the step at the
//!   inputs the skipped steps had (the catch-up of `films.rs`), so that no implicit step
//!   integrates a stretch of time at inputs that did not hold during it.
//! * the modes are ±1, a slip the piston drives that way (`q` its kinetic friction), and 0,
//!   **at rest**: stuck, held at its limit, or creeping under a held shear (`q` the
//!   breakaway). A seal at rest alternates among these three every few steps as its breakaway
//!   drifts past the shear it holds, within hundredths of a newton; one trend follows them
//!   all. A creep between solves ends at the kinetic friction of a vanishing slip speed,
//!   |P − dir·F_b| from the trend's breakaway and Poiseuille friction P
//!   ([`Trend::creep_q_ahead`]), and only while its shear exceeds that by less than the
//!   tolerance on `q`: a faster creep has a Couette part the trend does not know, and is
//!   solved for its consistent speed (a step that would solve the lag at it breaks instead).
//! * the cap of a slip bounds backward Euler's global error, which the local control does not
//!   see (docs/physics.md, "Multi-rate film stepping"). At rest the film is forced only by
//!   the pressure (and the temperature). While they hold, it relaxes, and a lag of up to
//!   `max_rest_lag_s` keeps the answers of the every-step film; while they move, its error
//!   grows with the lag as in a slip, so the lag is capped at the time they take to move by
//!   their tolerances ([`LagParams::rest_cap_s`]).
//!
//! The first steps, every change of mode and every input jump solve the film in every step, so
//! a fast transient is resolved at the step of the host; a slow one is stepped at up to
//! `max_lag_s`. The physics is untouched: a skipped step is the film of the last solve,
//! extrapolated. The breakaway is extrapolated beside `q` in either mode: the stick test of a
//! step between solves needs it.

use serde::{Deserialize, Serialize};

use super::SealInput;

/// Relative margin of the test lag < allowed. A master's steps are often equal, so the lag
/// lands on multiples of h, and so does the allowed lag (doubled, or at the cap). Without a
/// margin, the last bits decide the test. They differ between masters: libcosim's step is
/// 1e6 ns converted to seconds, fmpy's a difference of floats. So the same history would
/// solve at different steps in different masters.
pub const LATTICE_SLACK: f64 = 1e-6;

/// Controls of the multi-rate stepping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LagParams {
    /// Longest time between two film solves \[s\]; 0 = solve the film in every step.
    pub max_lag_s: f64,
    /// Longest time between two film solves at rest (mode 0) while the pressure and
    /// temperature hold \[s\] ([`Self::rest_cap_s`]); 0 = solve the film in every step at
    /// rest. With `max_lag_s` = 0 every step solves, whatever this is.
    pub max_rest_lag_s: f64,
    /// Tolerance on the extrapolated `q`: `rel_tol`·|q| + `abs_tol_n` \[N\].
    pub rel_tol: f64,
    pub abs_tol_n: f64,
    /// Deviations of the inputs from their linear extrapolations that force a solve.
    pub pressure_tol_pa: f64,
    pub temperature_tol_k: f64,
    /// Of the drive v − ṡ: `velocity_rel_tol`·|v| + `velocity_abs_tol_mps`.
    pub velocity_rel_tol: f64,
    pub velocity_abs_tol_mps: f64,
    /// Step-size rule: safety factor and largest growth of the lag from one solve to the next.
    pub safety: f64,
    pub growth: f64,
}

impl LagParams {
    /// The cap of a lag at rest, at these rates of the pressure \[Pa/s\] and temperature
    /// \[K/s\]: `max_rest_lag_s` while the inputs hold, but no longer than they take to move
    /// by their tolerances, and never below a slip's cap. A film at rest is forced by the
    /// pressure alone (and the temperature); while they move, backward Euler's error grows with
    /// the lag as in a slip.
    pub fn rest_cap_s(&self, pressure_rate: f64, temperature_rate: f64) -> f64 {
        let steady_s = (self.pressure_tol_pa / pressure_rate.abs())
            .min(self.temperature_tol_k / temperature_rate.abs());
        self.max_rest_lag_s.min(self.max_lag_s.max(steady_s))
    }

    /// The tolerance on an extrapolated `q` of `q_n` \[N\].
    pub fn tolerance_n(&self, q_n: f64) -> f64 {
        self.rel_tol * q_n.abs() + self.abs_tol_n
    }
}

impl Default for LagParams {
    fn default() -> Self {
        Self {
            max_lag_s: 0.0,
            max_rest_lag_s: 0.0,
            rel_tol: 1e-3,
            abs_tol_n: 1e-2,
            pressure_tol_pa: 5e3,
            temperature_tol_k: 0.05,
            velocity_rel_tol: 1e-2,
            velocity_abs_tol_mps: 1e-5,
            safety: 0.8,
            growth: 2.0,
        }
    }
}

/// One film solve as the controller sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// 0 at rest: stuck, or a slip the piston does not drive (held at its limit, or a creep)
    /// (`q` = breakaway); ±1 a slip the piston drives that way (`q` = |kinetic friction|).
    pub mode: i8,
    /// \[N\]
    pub q_n: f64,
    /// The film's breakaway f_c·∫p_c \[N\] (= `q_n` at rest).
    pub breakaway_n: f64,
    /// The Poiseuille part of the film's friction, −(h/2)·∂p/∂y (eq. 31) [N, API sign].
    pub poiseuille_n: f64,
    /// Inputs of the solve: pressure \[Pa\], temperature [°C], and the drive of a slip v − ṡ
    /// [m/s] (0 at rest).
    pub pressure_pa: f64,
    pub temperature_c: f64,
    pub drive_mps: f64,
}

/// What a step may do with the film ([`Trend::classify`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// Skip the solve: `q` extrapolated \[N\].
    Extrapolate(f64),
    /// The step follows the trend, but the lag has reached what the controller allows: solve
    /// the film over the whole lag.
    Due,
    /// The step leaves the trend (mode or inputs, or no history yet): solve it on its own.
    Break,
}

/// A step between film solves as the trend is asked about it ([`Trend::between_solves`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ask {
    /// The trial shear force k_t·e_trial of the step's elastic predictor \[N\] (its sign is the
    /// direction a slip would take).
    pub shear_n: f64,
    /// How far below the breakaway the shear still slips \[N\]: the slip solve's force
    /// resolution for a slip that goes on, 0 otherwise (`mapping::stick_margin_n`).
    pub stick_margin_n: f64,
    /// Whether the piston drives a slip (moves the way of the shear relative to the seal's
    /// neutral position), and that drive v − ṡ [m/s].
    pub driven: bool,
    pub drive_mps: f64,
    /// Time from the last solve to the end of the step \[s\].
    pub lag_s: f64,
    /// The step's pressure \[Pa\] and temperature [°C].
    pub pressure_pa: f64,
    pub temperature_c: f64,
}

/// What the trend lets a step between solves do ([`Trend::between_solves`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Between {
    /// No solve: the step with the film extrapolated.
    Skip(Skip),
    /// Solve over the whole lag; the extrapolated breakaway \[N\] decides the stick test.
    Due(f64),
    /// Solve the step on its own (after a catch-up of any lag).
    Break,
}

/// A step that skips the solve, with the film's `q` extrapolated \[N\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Skip {
    /// Stuck within the breakaway (less [`Ask::stick_margin_n`]).
    Stuck(f64),
    /// A slip the piston drives, at the kinetic friction.
    Slip(f64),
    /// A slip the piston does not drive, held at its limit or creeping, ending at the kinetic
    /// friction of a vanishing slip speed ([`Trend::creep_q_ahead`]).
    Creep(f64),
}

/// A value at the last solve and its rate over the interval before it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Linear {
    pub at: f64,
    pub rate_per_s: f64,
}

impl Linear {
    fn after(self, x: f64, dt_s: f64) -> Self {
        Self {
            at: x,
            rate_per_s: (x - self.at) / dt_s,
        }
    }
    /// The extrapolation `dt_s` after the last solve.
    pub fn ahead(self, dt_s: f64) -> f64 {
        self.at + self.rate_per_s * dt_s
    }
    fn is_finite(self) -> bool {
        self.at.is_finite() && self.rate_per_s.is_finite()
    }
}

/// What the last film solves say about the film's rate: the controller's state (part of the
/// seal's state, so a restored copy continues bit-for-bit).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Trend {
    mode: i8,
    /// Consecutive solves in `mode` (saturates at 3; 0 = no history).
    solves: u8,
    q: Linear,
    breakaway: Linear,
    pressure: Linear,
    temperature: Linear,
    // A state of an older build named the drive `velocity` and had no Poiseuille trend (a
    // zero trend then: the next solve measures it).
    #[serde(alias = "velocity")]
    drive: Linear,
    #[serde(default)]
    poiseuille: Linear,
    /// The lag the controller allows before the next solve [s].
    allowed_s: f64,
}

impl Trend {
    /// The trend after a solve `s` that integrated `dt_s` since the last one.
    pub fn after_solve(&self, s: &Sample, dt_s: f64, par: &LagParams) -> Trend {
        let fresh = |x: f64| Linear {
            at: x,
            rate_per_s: 0.0,
        };
        if self.solves == 0 || s.mode != self.mode || dt_s.is_nan() || dt_s <= 0.0 {
            return Trend {
                mode: s.mode,
                solves: 1,
                q: fresh(s.q_n),
                breakaway: fresh(s.breakaway_n),
                pressure: fresh(s.pressure_pa),
                temperature: fresh(s.temperature_c),
                drive: fresh(s.drive_mps),
                poiseuille: fresh(s.poiseuille_n),
                allowed_s: 0.0,
            };
        }
        let pressure = self.pressure.after(s.pressure_pa, dt_s);
        let temperature = self.temperature.after(s.temperature_c, dt_s);
        let mut allowed_s = 0.0;
        if self.solves >= 2 && par.max_lag_s > 0.0 {
            let err = (s.q_n - self.q.ahead(dt_s)).abs();
            let tol = par.tolerance_n(s.q_n);
            let factor = if err > 0.0 {
                (par.safety * (tol / err).sqrt()).min(par.growth)
            } else {
                par.growth
            };
            let cap = if s.mode == 0 {
                par.rest_cap_s(pressure.rate_per_s, temperature.rate_per_s)
            } else {
                par.max_lag_s
            };
            allowed_s = (dt_s * factor).min(cap);
        }
        Trend {
            mode: s.mode,
            solves: (self.solves + 1).min(3),
            q: self.q.after(s.q_n, dt_s),
            breakaway: self.breakaway.after(s.breakaway_n, dt_s),
            pressure,
            temperature,
            drive: self.drive.after(s.drive_mps, dt_s),
            poiseuille: self.poiseuille.after(s.poiseuille_n, dt_s),
            allowed_s,
        }
    }

    /// The mode of the last solves: 0 at rest, ±1 a slip the piston drives that way.
    pub fn mode(&self) -> i8 {
        self.mode
    }

    /// The breakaway extrapolated to `lag_s` after the last solve (None before three solves
    /// in one mode).
    pub fn breakaway_ahead(&self, lag_s: f64) -> Option<f64> {
        (self.solves >= 3).then(|| self.breakaway.ahead(lag_s).max(0.0))
    }

    /// The kinetic friction \[N\] of a slip in direction `dir` (±1) that the piston does not
    /// drive, extrapolated to `lag_s` after the last solve, if the last three solves were at
    /// rest: the film's friction at a vanishing slip speed, |P − dir·F_b| with P the
    /// Poiseuille part (the asperity part of eq. 32 opposes the slip; the Couette part ∝ V
    /// vanishes).
    pub fn creep_q_ahead(&self, dir: i8, lag_s: f64) -> Option<f64> {
        (self.solves >= 3 && self.mode == 0).then(|| {
            let fb = self.breakaway.ahead(lag_s).max(0.0);
            (self.poiseuille.ahead(lag_s) - dir as f64 * fb).abs()
        })
    }

    /// `q` extrapolated to `lag_s` after the last solve, if the last three solves were in
    /// `mode`.
    pub fn q_ahead(&self, mode: i8, lag_s: f64) -> Option<f64> {
        (self.solves >= 3 && mode == self.mode).then(|| self.q.ahead(lag_s).max(0.0))
    }

    /// What a step ending `lag_s` after the last solve, in `mode` at these inputs, may do
    /// (module docs).
    pub fn classify(
        &self,
        mode: i8,
        lag_s: f64,
        pressure_pa: f64,
        temperature_c: f64,
        drive_mps: f64,
        par: &LagParams,
    ) -> Verdict {
        let v_tol = par.velocity_rel_tol * self.drive.at.abs() + par.velocity_abs_tol_mps;
        let follows = self.solves >= 3
            && par.max_lag_s > 0.0
            && mode == self.mode
            && (pressure_pa - self.pressure.ahead(lag_s)).abs() <= par.pressure_tol_pa
            && (temperature_c - self.temperature.ahead(lag_s)).abs() <= par.temperature_tol_k
            && (drive_mps - self.drive.ahead(lag_s)).abs() <= v_tol;
        if !follows {
            Verdict::Break
        } else if lag_s < self.allowed_s * (1.0 - LATTICE_SLACK) {
            Verdict::Extrapolate(self.q.ahead(lag_s).max(0.0))
        } else {
            Verdict::Due
        }
    }

    /// What a step between solves may do (module docs): stuck within the extrapolated
    /// breakaway, a driven slip in the mode of the last solves, or a slip the piston does not
    /// drive near its limit may skip the solve while the inputs follow the trend; a due lag is
    /// solved whole; anything else breaks the trend.
    pub fn between_solves(&self, ask: &Ask, par: &LagParams) -> Between {
        let (lag_s, p, t_c) = (ask.lag_s, ask.pressure_pa, ask.temperature_c);
        let Some(fb_hat) = self.breakaway_ahead(lag_s) else {
            return Between::Break;
        };
        if ask.shear_n.abs() <= fb_hat - ask.stick_margin_n {
            return match self.classify(0, lag_s, p, t_c, 0.0, par) {
                Verdict::Extrapolate(_) => Between::Skip(Skip::Stuck(fb_hat)),
                Verdict::Due => Between::Due(fb_hat),
                Verdict::Break => Between::Break,
            };
        }
        let dir = ask.shear_n.signum() as i8;
        if !ask.driven {
            // Only near its limit, within the tolerance on `q`: a faster creep has a Couette
            // part that the trend does not know, and is solved for its consistent speed.
            // Beyond that limit a due lag is not solved at this step's creep speed either: it
            // would integrate time at a speed that did not hold during it.
            let Some(q_hat) = self.creep_q_ahead(dir, lag_s) else {
                return Between::Break;
            };
            let near_limit = ask.shear_n.abs() - q_hat <= par.tolerance_n(q_hat);
            return match self.classify(0, lag_s, p, t_c, 0.0, par) {
                Verdict::Extrapolate(_) if near_limit => Between::Skip(Skip::Creep(q_hat)),
                Verdict::Due if near_limit => Between::Due(fb_hat),
                Verdict::Extrapolate(_) | Verdict::Due | Verdict::Break => Between::Break,
            };
        }
        // A slip the piston drives, in the mode of the last three solves. What drives it,
        // v − ṡ, is checked against its trend like any input.
        if self.q_ahead(dir, lag_s).is_none() {
            return Between::Break;
        }
        match self.classify(dir, lag_s, p, t_c, ask.drive_mps, par) {
            Verdict::Extrapolate(q) => Between::Skip(Skip::Slip(q)),
            Verdict::Due => Between::Due(fb_hat),
            Verdict::Break => Between::Break,
        }
    }

    /// A restored trend must hold finite values, a mode of −1/0/1 and a lag within [0, 1] s.
    pub fn check(&self) -> Result<(), String> {
        let lin = [
            self.q,
            self.breakaway,
            self.pressure,
            self.temperature,
            self.drive,
            self.poiseuille,
        ];
        if !(lin.iter().all(|l| l.is_finite())
            && self.mode.abs() <= 1
            && self.solves <= 3
            && (0.0..=1.0).contains(&self.allowed_s))
        {
            return Err(
                "film trend: non-finite value, mode not -1/0/1, or allowed lag outside [0, 1] s"
                    .into(),
            );
        }
        Ok(())
    }
}

/// What stands for the film between two solves: the time it lags the seal, the inputs the
/// lag is solved at, the trend of its friction and its wear rate (part of the seal's state,
/// so a restored copy continues bit-for-bit).
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Lag {
    /// Time by which the film lags the seal \[s\]: the steps since the last film solve,
    /// integrated by the next one.
    pub time_s: f64,
    /// The inputs (piston velocity, pressure, temperature), the film's sliding speed [m/s]
    /// and the drive of a slip v − ṡ [m/s] (0 at rest) of the last step since the last solve:
    /// what a catch-up solves the lag at and records in the trend; meaningless at zero lag.
    pub input: SealInput,
    pub film_speed_mps: f64,
    // A state of an older build has none: its catch-up records 0, and the next solve the
    // drive itself.
    #[serde(default)]
    pub drive_mps: f64,
    /// What the last solves say about the film's rate.
    pub trend: Trend,
    /// Wear per metre of slip of each cell [m/m] (eq. 25) at the film of the last solve:
    /// a slipping step wears by it, solved or not.
    pub wear_per_m: Vec<f64>,
}

impl Default for Lag {
    fn default() -> Self {
        Self {
            time_s: 0.0,
            input: SealInput {
                velocity_mps: 0.0,
                pressure_pa: 0.0,
                temperature_c: 0.0,
            },
            film_speed_mps: 0.0,
            drive_mps: 0.0,
            trend: Trend::default(),
            wear_per_m: Vec::new(),
        }
    }
}

clone_by_fields!(Lag, new: |_| Self::default(), copy: [
    time_s, input, film_speed_mps, drive_mps, trend, wear_per_m,
]);

impl Lag {
    /// Values a restored lag of an `n`-cell grid must have (a restored state is host input).
    pub fn check(&self, n: usize) -> Result<(), String> {
        if !(self.time_s.is_finite() && (0.0..=1.0).contains(&self.time_s)) {
            return Err("film state: lag must be in [0, 1] s".into());
        }
        let li = &self.input;
        let inputs = [li.velocity_mps, li.pressure_pa, li.temperature_c];
        let speeds = [self.film_speed_mps, self.drive_mps];
        if !(inputs.iter().all(|x| x.is_finite()) && speeds.iter().all(|x| x.is_finite())) {
            return Err("film state: inputs of the lag must be finite".into());
        }
        let w = &self.wear_per_m;
        if !(w.is_empty() || w.len() == n) || !w.iter().all(|x| x.is_finite() && *x >= 0.0) {
            return Err(format!(
                "film state: wear per metre of slip: none or {n} finite values >= 0 expected"
            ));
        }
        self.trend.check()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(q: f64, p: f64) -> Sample {
        Sample {
            mode: 1,
            q_n: q,
            breakaway_n: q,
            pressure_pa: p,
            temperature_c: 23.0,
            drive_mps: 1e-2,
            poiseuille_n: 0.0,
        }
    }

    /// Run the controller on a manufactured q(t) with the host step h: at each step either
    /// extrapolate or "solve" (take the exact q). Returns (largest extrapolation error over
    /// the tolerance at that q, solves).
    fn run(q: impl Fn(f64) -> f64, p: impl Fn(f64) -> f64, par: &LagParams) -> (f64, usize) {
        run_in(1, q, p, par)
    }

    /// [`run`] in `mode` (0 at rest: no drive; ±1 a driven slip at 10 mm/s).
    fn run_in(
        mode: i8,
        q: impl Fn(f64) -> f64,
        p: impl Fn(f64) -> f64,
        par: &LagParams,
    ) -> (f64, usize) {
        let h = 1e-4;
        let drive = 1e-2 * mode as f64;
        let at = |q, p| Sample {
            mode,
            drive_mps: drive,
            ..sample(q, p)
        };
        let mut trend = Trend::default();
        let (mut lag, mut worst, mut solves) = (0.0, 0.0f64, 0);
        for k in 1..=20_000 {
            let t = k as f64 * h;
            match trend.classify(mode, lag + h, p(t), 23.0, drive, par) {
                Verdict::Extrapolate(qe) => {
                    let tol = par.tolerance_n(q(t));
                    worst = worst.max((qe - q(t)).abs() / tol);
                    lag += h;
                }
                Verdict::Due | Verdict::Break => {
                    trend = trend.after_solve(&at(q(t), p(t)), lag + h, par);
                    lag = 0.0;
                    solves += 1;
                }
            }
        }
        (worst, solves)
    }

    /// A straight line is extrapolated exactly: after the three solves that start the
    /// history, the lag grows by `growth` per solve up to `max_lag_s`, so 2 s at a 5 ms cap
    /// take about 400 solves, not 20,000.
    #[test]
    fn a_linear_q_runs_at_the_longest_lag() {
        let par = LagParams {
            max_lag_s: 5e-3,
            ..Default::default()
        };
        let (worst, solves) = run(|t| 40.0 + 15.0 * t, |t| 1e6 + 1e6 * t, &par);
        assert!(worst < 1e-6, "{worst}");
        assert!((390..=420).contains(&solves), "{solves}");
    }

    /// At rest the lag grows to `max_rest_lag_s` while the pressure holds, to the time the
    /// pressure takes to move by its 5 kPa tolerance while it ramps (never below a slip's
    /// cap), and a slip's to `max_lag_s`. By hand, for the linear q of
    /// [`a_linear_q_runs_at_the_longest_lag`] over 2 s: three solves of one step each, then
    /// the lag doubling from 0.2 ms up to the cap and one solve per cap. At a held pressure
    /// (cap 50 ms): 9 solves to 0.1 s, then 38, about 50. At 0.25 MPa/s (cap 20 ms): 7 solves
    /// to 25 ms, then 99, about 110. In a slip (cap 5 ms): about 400.
    #[test]
    fn a_seal_at_rest_runs_at_the_rest_cap_while_the_pressure_holds() {
        let par = LagParams {
            max_lag_s: 5e-3,
            max_rest_lag_s: 5e-2,
            ..Default::default()
        };
        let q = |t| 40.0 + 15.0 * t;
        let held = |_| 1e6;
        let ramp = |t| 1e6 + 0.25e6 * t;
        let (worst, at_rest) = run_in(0, q, held, &par);
        assert!(worst < 1e-6, "{worst}");
        assert!((45..=60).contains(&at_rest), "{at_rest}");
        let (worst, ramping) = run_in(0, q, ramp, &par);
        assert!(worst < 1e-6, "{worst}");
        assert!((100..=120).contains(&ramping), "{ramping}");
        let (_, slip) = run_in(-1, q, held, &par);
        assert!((390..=420).contains(&slip), "{slip}");
    }

    /// A manufactured q with curvature, q = 40 + 30·sin(2π·t/0.5 s) N (|q̈| up to 4.7e3 N/s²):
    /// the error of every extrapolation stays within the tolerance 1e-3·|q| + 1e-2 N, and the
    /// lag follows the curvature (≈ √(2·tol/|q̈|) ≈ 2–3 ms at the bends, the 5 ms cap between).
    #[test]
    fn a_curved_q_stays_within_the_tolerance() {
        let par = LagParams {
            max_lag_s: 5e-3,
            ..Default::default()
        };
        let q = |t: f64| 40.0 + 30.0 * (2.0 * std::f64::consts::PI * t / 0.5).sin();
        let (worst, solves) = run(q, |_| 1e6, &par);
        eprintln!("worst error / tolerance {worst:.3}, {solves} solves");
        assert!(worst <= 1.0, "{worst}");
        assert!(solves < 20_000 / 15, "{solves}");
    }

    /// Two masters whose steps differ in the last bits (libcosim's integer nanoseconds, fmpy's
    /// float differences) make the same decision at a lag on the lattice of the steps: 50 steps
    /// of 0.1 ms reach the 5 ms cap as Due whether the lag is a sum, a product or 5 ms itself
    /// a few ulps off; 49 steps extrapolate.
    #[test]
    fn the_lag_decision_does_not_hang_on_the_last_bits() {
        let par = LagParams {
            max_lag_s: 5e-3,
            ..Default::default()
        };
        let mut trend = Trend::default();
        for _ in 0..3 {
            trend = trend.after_solve(&sample(40.0, 1e6), 4e-3, &par);
        }
        assert_eq!(trend.allowed_s, 5e-3, "at the cap");
        let summed: f64 = (0..50).map(|_| 1e-4).sum();
        let h_ns = 1e5 * 1e-9; // 100,000 ns in seconds, as libcosim converts
        for lag in [
            summed,
            50.0 * 1e-4,
            50.0 * h_ns,
            5e-3 * (1.0 + 4e-16),
            5e-3 * (1.0 - 4e-16),
        ] {
            let v = trend.classify(1, lag, 1e6, 23.0, 1e-2, &par);
            assert_eq!(v, Verdict::Due, "lag {lag:e}");
        }
        let summed49: f64 = (0..49).map(|_| 1e-4).sum();
        assert!(matches!(
            trend.classify(1, summed49, 1e6, 23.0, 1e-2, &par),
            Verdict::Extrapolate(_)
        ));
    }

    /// At rest the trend gives a creep's kinetic friction from the breakaway and the
    /// Poiseuille friction of the film: by hand, F_b = 70 N and a Poiseuille force of −0.2 N
    /// (API sign) give |−0.2 − 70| = 70.2 N for a creep towards the disc (dir +1: the
    /// asperity part −dir·F_b) and |−0.2 + 70| = 69.8 N the other way. A trend of driven
    /// slips has none; neither has one of fewer than three solves.
    #[test]
    fn a_creep_at_rest_ends_at_the_kinetic_friction_of_a_vanishing_speed() {
        let par = LagParams {
            max_lag_s: 5e-3,
            ..Default::default()
        };
        let at_rest = Sample {
            mode: 0,
            q_n: 70.0,
            breakaway_n: 70.0,
            poiseuille_n: -0.2,
            drive_mps: 0.0,
            ..sample(70.0, 1e6)
        };
        let mut trend = Trend::default();
        for k in 0..3 {
            assert_eq!(trend.creep_q_ahead(1, 1e-4), None, "{k} solves");
            trend = trend.after_solve(&at_rest, 1e-4, &par);
        }
        let q = |dir| trend.creep_q_ahead(dir, 1e-4).unwrap();
        assert!((q(1) - 70.2).abs() < 1e-12, "{}", q(1));
        assert!((q(-1) - 69.8).abs() < 1e-12, "{}", q(-1));
        let mut driven = Trend::default();
        for _ in 0..3 {
            driven = driven.after_solve(&sample(70.0, 1e6), 1e-4, &par);
        }
        assert_eq!(driven.creep_q_ahead(1, 1e-4), None);
    }

    /// A trend saved by aeb8579 (its drive named `velocity`, no Poiseuille trend) still
    /// loads: the drive keeps its value, the Poiseuille trend is zero.
    #[test]
    fn a_trend_of_an_older_build_loads() {
        let lin = |at: f64| format!(r#"{{"at":{at},"rate_per_s":0.0}}"#);
        let old = format!(
            r#"{{"mode":1,"solves":3,"q":{},"breakaway":{},"pressure":{},"temperature":{},"velocity":{},"allowed_s":0.001}}"#,
            lin(40.0),
            lin(41.0),
            lin(1e6),
            lin(23.0),
            lin(0.01)
        );
        let t: Trend = serde_json::from_str(&old).unwrap();
        assert_eq!(t.drive.at, 0.01);
        assert_eq!(t.poiseuille, Linear::default());
        assert!(t.check().is_ok());
    }

    /// A lag saved before it kept the drive of its last step loads with a drive of 0 (what a
    /// step at rest has; the next solve records the drive itself).
    #[test]
    fn a_lag_of_an_older_build_loads() {
        let mut v = serde_json::to_value(Lag::default()).unwrap();
        v.as_object_mut().unwrap().remove("drive_mps").unwrap();
        let lag: Lag = serde_json::from_value(v).unwrap();
        assert_eq!(lag, Lag::default());
        assert!(lag.check(0).is_ok());
    }

    /// An input jump that q's history cannot know of, or a change of mode, breaks the trend at
    /// once; a step past the allowed lag is due; with `max_lag_s` = 0 every step breaks.
    #[test]
    fn a_pressure_jump_forces_a_solve() {
        let par = LagParams {
            max_lag_s: 5e-3,
            ..Default::default()
        };
        let mut trend = Trend::default();
        for _ in 0..6 {
            trend = trend.after_solve(&sample(40.0, 1e6), 1e-4, &par);
        }
        let at = |mode, p, v| trend.classify(mode, 1e-4, p, 23.0, v, &par);
        assert_eq!(at(1, 1e6, 1e-2), Verdict::Extrapolate(40.0));
        assert_eq!(at(1, 1e6 + 1e4, 1e-2), Verdict::Break);
        assert_eq!(at(1, 1e6, 1.1e-2), Verdict::Break);
        assert_eq!(at(-1, 1e6, 1e-2), Verdict::Break);
        assert_eq!(
            trend.classify(1, 1.0, 1e6, 23.0, 1e-2, &par),
            Verdict::Due,
            "past the allowed lag"
        );
        let off = LagParams::default();
        let mut t2 = Trend::default();
        for _ in 0..6 {
            t2 = t2.after_solve(&sample(40.0, 1e6), 1e-4, &off);
        }
        assert_eq!(
            t2.classify(1, 1e-4, 1e6, 23.0, 1e-2, &off),
            Verdict::Break,
            "off"
        );
    }
}
