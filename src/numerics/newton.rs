//! Globalised Newton iteration with pseudo-transient continuation (PTC) for a nonlinear
//! system `F(x) = 0` that knows how to compute its own Newton direction (e.g. a semi-smooth
//! step of a complementarity problem, or a block solve that is exact in some couplings and
//! lagged in others).
//!
//! Each iteration ([`step`]):
//! 1. the undamped Newton step at the current iterate decides convergence: every scaled
//!    component below [`Params::tolerance`] (the step, not the residual, so neither damping
//!    nor the pseudo-time term can fake it);
//! 2. plain Newton (ρ = 0): a backtracking (Armijo) line search on the merit ½‖F‖² from the
//!    step length the system trusts, optionally first trying the step with the lagged part
//!    of the system already updated ([`System::lagged_trial`]); a trial whose own undamped
//!    step meets the tolerance is accepted whatever its merit;
//! 3. if the line search finds no descent, PTC (Kelley & Keyes 1998): ρ > 0 regularises the
//!    system (its meaning is the system's: a pseudo-time step Δτ ∝ 1/ρ), the step is taken
//!    without the Armijo test and ρ follows the residual (switched evolution relaxation, SER),
//!    back to plain Newton once ρ < [`Params::ptc_off`]. From a non-zero local minimum of the
//!    merit, where Newton stalls, this walks on towards a root;
//! 4. the lagged part is updated and the system evaluated at the new iterate.
//!
//! [`solve`] is the loop around [`step`]; it gives up early when the iteration does not make
//! progress (the caller may then try another start), with a typed [`NewtonError`].

/// A nonlinear system as the iteration sees it. The system owns its iterate, its Newton
/// direction and one saved copy of both (the base of the trials along the direction).
pub trait System {
    /// Evaluate at the current iterate: compute and keep the Newton direction there, and
    /// return the merit ½‖F‖². `None` if it cannot be evaluated (singular Jacobian, a value
    /// that is not finite).
    fn evaluate(&mut self) -> Option<f64>;
    /// The size of the direction of the last evaluation; `None` if it is not finite.
    fn step_size(&self) -> Option<StepSize>;
    /// Keep the current iterate and its direction as the base of the trials.
    fn save(&mut self);
    /// Set the iterate to base + s·direction (projected onto the system's bounds).
    fn set_trial(&mut self, s: f64);
    /// Set the iterate back to the base.
    fn restore(&mut self);
    /// The PTC regularisation ρ ≥ 0 of the next evaluations (0 = plain Newton).
    fn set_regularisation(&mut self, rho: f64);
    /// Update the part of the system that the Newton direction holds fixed (lagged) from the
    /// current iterate; once per iteration, before the evaluation of the new iterate.
    fn update_lagged(&mut self) {}
    /// Optional shortcut: set the trial at `s` *and* update the lagged part from it, so that
    /// the trial's evaluation is also the next iterate's (one evaluation per iteration near a
    /// solution instead of two). Return false if not offered.
    fn lagged_trial(&mut self, _s: f64) -> bool {
        false
    }
    /// Undo the lagged update of a rejected [`System::lagged_trial`].
    fn undo_lagged_trial(&mut self) {}
    /// Called after every iteration that did not converge (tracing).
    fn observe(&mut self, _it: &Iteration) {}
}

/// Size of the undamped Newton step, as the system measures it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSize {
    /// Largest component of the step in the primary unknowns, scaled (reported as
    /// [`Info::residual`]).
    pub norm: f64,
    /// The same in the other unknowns, with their own scale.
    pub secondary_norm: f64,
    /// Longest step along the direction the system trusts (a trust cap, ≤ 1).
    pub trust: f64,
}

/// Settings of the iteration. The defaults are those of the seal's coupled film problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Converged when both scaled norms of the undamped step are below this.
    pub tolerance: f64,
    pub max_iterations: u32,
    /// The start itself is accepted only if its step is below this (≤ `tolerance`). An
    /// implicit time step whose whole change is below the tolerance must still take it:
    /// accepting its start would return the old level, and a slow transient would freeze.
    pub start_tolerance: f64,
    /// Factor on the trusted step length (under-relaxation, ≤ 1).
    pub damping: f64,
    /// Armijo constant c₁: accept when merit ≤ (1 − c₁·s)·merit₀.
    pub armijo: f64,
    /// Line search: at most this many trials, the step multiplied by `backtrack` after each.
    pub max_backtracks: u32,
    pub backtrack: f64,
    /// Progress window, in iterations: plain Newton must reduce the merit by `stagnation_gain`
    /// over each window, PTC by `ptc_gain`.
    pub window: u32,
    pub stagnation_gain: f64,
    pub ptc_gain: f64,
    /// PTC: ρ on entry, ρ below which it returns to plain Newton, largest ρ.
    pub ptc_start: f64,
    pub ptc_off: f64,
    pub ptc_max: f64,
    /// PTC: at most this many PTC iterations in one solve ...
    pub ptc_budget: u32,
    /// ... and the merit may not climb above this factor times the merit at the first entry.
    pub ptc_climb: f64,
    /// SER: ρ changes by at most this factor per iteration (either way).
    pub ser_max_change: f64,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            tolerance: 1e-4,
            max_iterations: 300,
            start_tolerance: 1e-4,
            damping: 1.0,
            armijo: 1e-4,
            max_backtracks: 30,
            backtrack: 0.5,
            window: 25,
            // A healthy globalised run gains orders of magnitude within a few tens of steps.
            stagnation_gain: 0.1,
            ptc_gain: 0.5,
            ptc_start: 1.0,
            ptc_off: 1e-3,
            ptc_max: 1e4,
            ptc_budget: 120,
            ptc_climb: 100.0,
            ser_max_change: 4.0,
        }
    }
}

/// What a converged solve reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Info {
    /// Iterations, counting the one whose step met the tolerance.
    pub iterations: u32,
    /// [`StepSize::norm`] of the final (undamped) step.
    pub residual: f64,
    /// Merit ½‖F‖² at the solution.
    pub merit: f64,
    /// Updates of the lagged part ([`System::update_lagged`] or an accepted lagged trial).
    pub lagged_updates: u32,
    /// Iterations taken in pseudo-time.
    pub ptc_iterations: u32,
    /// Calls of [`System::evaluate`].
    pub evaluations: u32,
}

/// Why a solve failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    /// The system could not be evaluated at an iterate or trial.
    Evaluation,
    /// The Newton direction is not finite.
    NonFiniteStep,
    /// Plain Newton did not reduce the merit enough over a window.
    Stagnated,
    /// PTC ran out of its budget, or the merit climbed (the pseudo-time walk runs away).
    PtcDiverged,
    /// PTC did not reduce the merit enough over a window (it wanders).
    PtcStagnated,
    /// No convergence within [`Params::max_iterations`].
    MaxIterations,
}

/// A failed solve: why, after how many iterations, and the last step norm (∞ when the
/// failure was an evaluation or a non-finite step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonError {
    pub failure: Failure,
    pub iterations: u32,
    pub residual: f64,
}

impl std::fmt::Display for NewtonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Newton iteration failed ({:?}) after {} iterations, step norm {:e}",
            self.failure, self.iterations, self.residual
        )
    }
}
impl std::error::Error for NewtonError {}

/// One iteration as reported to [`System::observe`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iteration {
    pub iteration: u32,
    /// Step length taken along the direction (0 when the line search failed).
    pub step: f64,
    /// The undamped step's norms at the start of the iteration.
    pub norm: f64,
    pub secondary_norm: f64,
    /// Merit at the new iterate.
    pub merit: f64,
    /// ρ for the next iteration.
    pub regularisation: f64,
    /// The lagged trial was accepted (no separate evaluation after the update).
    pub lagged_trial: bool,
}

/// The iteration's state between steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    pub iteration: u32,
    /// Merit at the current iterate.
    pub merit: f64,
    /// Step norm of the last iteration (∞ before the first).
    pub residual: f64,
    /// PTC regularisation ρ (0 = plain Newton).
    pub rho: f64,
    pub lagged_updates: u32,
    pub ptc_iterations: u32,
    pub evaluations: u32,
    /// Merit at the start of the current progress window.
    merit_mark: f64,
    /// Smallest merit on entering PTC, and the merit at the start of the PTC window.
    ptc_entry_merit: f64,
    ptc_mark: f64,
}

/// Outcome of one [`step`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Converged,
    Running,
}

fn fail(failure: Failure, iterations: u32, residual: f64) -> NewtonError {
    NewtonError {
        failure,
        iterations,
        residual,
    }
}

fn evaluate<S: System + ?Sized>(sys: &mut S, st: &mut State) -> Option<f64> {
    st.evaluations += 1;
    sys.evaluate()
}

/// The state at the start: plain Newton, the system evaluated at its initial iterate.
pub fn start<S: System + ?Sized>(sys: &mut S) -> Result<State, NewtonError> {
    let mut st = State {
        iteration: 0,
        merit: f64::INFINITY,
        residual: f64::INFINITY,
        rho: 0.0,
        lagged_updates: 0,
        ptc_iterations: 0,
        evaluations: 0,
        merit_mark: f64::INFINITY,
        ptc_entry_merit: f64::INFINITY,
        ptc_mark: f64::INFINITY,
    };
    sys.set_regularisation(0.0);
    st.merit = evaluate(sys, &mut st).ok_or(fail(Failure::Evaluation, 0, f64::INFINITY))?;
    st.merit_mark = st.merit;
    Ok(st)
}

/// How the line search of a plain Newton iteration ended.
enum Search {
    /// The lagged trial passed: the iterate is updated and evaluated.
    LaggedTrial,
    /// A trial at this step length passed.
    Accepted(f64),
    NoDescent,
}

/// Backtracking (Armijo) line search from the trusted step `s` (module docs, 2). A trial whose
/// own undamped step already meets the tolerance is accepted whatever its merit: it is an
/// iterate that the convergence test accepts (with a lagged part, once that is updated: the
/// iteration goes on from it if the update moves the step). Near a kink of the merit (the
/// flow-gap floor, the cavitation set) the full step can overshoot a root that lies a
/// fraction of the way along it; Armijo alone then halves past that root to a point just
/// short of the kink.
fn line_search<S: System + ?Sized>(sys: &mut S, p: &Params, st: &mut State, mut s: f64) -> Search {
    let merit0 = st.merit;
    let accepts =
        |sys: &S, m: f64, s: f64| m <= (1.0 - p.armijo * s) * merit0 || meets_tolerance(sys, p);
    if sys.lagged_trial(s) {
        if let Some(m) = evaluate(sys, st)
            && accepts(sys, m, s)
        {
            st.merit = m;
            return Search::LaggedTrial;
        }
        sys.undo_lagged_trial();
    }
    for _ in 0..p.max_backtracks {
        sys.set_trial(s);
        if let Some(m) = evaluate(sys, st)
            && accepts(sys, m, s)
        {
            return Search::Accepted(s);
        }
        s *= p.backtrack;
    }
    Search::NoDescent
}

/// The undamped step at the iterate just evaluated meets the tolerance in both norms.
fn meets_tolerance<S: System + ?Sized>(sys: &S, p: &Params) -> bool {
    sys.step_size()
        .is_some_and(|t| t.norm < p.tolerance && t.secondary_norm < p.tolerance)
}

/// One PTC iteration from the saved iterate (module docs, 3): the full trusted step, then ρ
/// by SER.
fn ptc_step<S: System + ?Sized>(
    sys: &mut S,
    p: &Params,
    st: &mut State,
    s: f64,
) -> Result<(), NewtonError> {
    let it = st.iteration;
    st.ptc_iterations += 1;
    // A pseudo-time walk that only climbs (e.g. the relaxation running away) finds nothing.
    if st.ptc_iterations > p.ptc_budget || st.merit > p.ptc_climb * st.ptc_entry_merit {
        return Err(fail(Failure::PtcDiverged, it, st.residual));
    }
    // ... nor one that wanders.
    if st.ptc_iterations % p.window == 0 {
        if st.merit > p.ptc_gain * st.ptc_mark {
            return Err(fail(Failure::PtcStagnated, it, st.residual));
        }
        st.ptc_mark = st.merit;
    }
    sys.set_trial(s);
    let m1 = evaluate(sys, st).ok_or(fail(Failure::Evaluation, it, f64::INFINITY))?;
    // SER: Δτ ∝ 1/‖F‖, so ρ ∝ ‖F‖ (merit = ½‖F‖²), limited per step.
    let f = (m1 / st.merit.max(1e-300))
        .sqrt()
        .clamp(1.0 / p.ser_max_change, p.ser_max_change);
    let next = (st.rho * f).min(p.ptc_max);
    st.rho = if next < p.ptc_off { 0.0 } else { next };
    sys.set_regularisation(st.rho);
    Ok(())
}

/// One iteration (module docs): Converged if the step at the current iterate met the
/// tolerance (the iterate is left as it is), else the iterate is advanced.
pub fn step<S: System + ?Sized>(
    sys: &mut S,
    p: &Params,
    st: &mut State,
) -> Result<Status, NewtonError> {
    st.iteration += 1;
    let it = st.iteration;
    let rho = st.rho;
    if it % p.window == 0 {
        if rho == 0.0 && st.ptc_iterations == 0 && st.merit > p.stagnation_gain * st.merit_mark {
            return Err(fail(Failure::Stagnated, it, st.residual));
        }
        st.merit_mark = st.merit;
    }
    let size = sys
        .step_size()
        .ok_or(fail(Failure::NonFiniteStep, it, f64::INFINITY))?;
    st.residual = size.norm;
    let tol = if it == 1 {
        p.start_tolerance.min(p.tolerance)
    } else {
        p.tolerance
    };
    if rho == 0.0 && size.norm < tol && size.secondary_norm < tol {
        return Ok(Status::Converged);
    }
    // What the observer sees of this iteration, after its step `s` (one place for both exits).
    let record = |s: f64, lagged_trial: bool, st: &State| Iteration {
        iteration: it,
        step: s,
        norm: size.norm,
        secondary_norm: size.secondary_norm,
        merit: st.merit,
        regularisation: st.rho,
        lagged_trial,
    };
    sys.save();
    let mut s = size.trust * p.damping;
    if rho > 0.0 {
        ptc_step(sys, p, st, s)?;
    } else {
        match line_search(sys, p, st, s) {
            Search::LaggedTrial => {
                st.lagged_updates += 1;
                sys.observe(&record(s, true, st));
                return Ok(Status::Running);
            }
            Search::Accepted(sa) => s = sa,
            Search::NoDescent => {
                // Back to the accepted iterate and on in pseudo-time from there.
                sys.restore();
                st.rho = p.ptc_start;
                sys.set_regularisation(st.rho);
                st.ptc_entry_merit = st.ptc_entry_merit.min(st.merit);
                st.ptc_mark = st.ptc_mark.min(st.merit);
                s = 0.0;
            }
        }
    }
    st.lagged_updates += 1;
    sys.update_lagged();
    st.merit = evaluate(sys, st).ok_or(fail(Failure::Evaluation, it, f64::INFINITY))?;
    sys.observe(&record(s, false, st));
    Ok(Status::Running)
}

/// Iterate [`step`] from the system's current iterate to convergence. On return (either
/// way) the system's regularisation is 0 and its iterate is the last one reached.
pub fn solve<S: System + ?Sized>(sys: &mut S, p: &Params) -> Result<Info, NewtonError> {
    let r = run(sys, p);
    sys.set_regularisation(0.0);
    r
}

fn run<S: System + ?Sized>(sys: &mut S, p: &Params) -> Result<Info, NewtonError> {
    let mut st = start(sys)?;
    while st.iteration < p.max_iterations {
        if step(sys, p, &mut st)? == Status::Converged {
            return Ok(Info {
                iterations: st.iteration,
                residual: st.residual,
                merit: st.merit,
                lagged_updates: st.lagged_updates,
                ptc_iterations: st.ptc_iterations,
                evaluations: st.evaluations,
            });
        }
    }
    Err(fail(Failure::MaxIterations, st.iteration, st.residual))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dense system of n ≤ 2 unknowns with an analytic Jacobian: the iterate, its Newton
    /// direction and the saved copies. Regularisation ρ adds ρ to the Jacobian's diagonal,
    /// i.e. the pseudo-dynamics ẋ = −F (stable where F′ > 0, as for the test functions).
    struct Dense<F: Fn(&[f64; 2]) -> ([f64; 2], [[f64; 2]; 2])> {
        f: F,
        n: usize,
        x: [f64; 2],
        dx: [f64; 2],
        x_save: [f64; 2],
        dx_save: [f64; 2],
        rho: f64,
        /// Largest step component (trust cap).
        max_step: f64,
    }

    impl<F: Fn(&[f64; 2]) -> ([f64; 2], [[f64; 2]; 2])> Dense<F> {
        fn new(f: F, n: usize, x0: [f64; 2], max_step: f64) -> Self {
            Self {
                f,
                n,
                x: x0,
                dx: [0.0; 2],
                x_save: x0,
                dx_save: [0.0; 2],
                rho: 0.0,
                max_step,
            }
        }
    }

    impl<F: Fn(&[f64; 2]) -> ([f64; 2], [[f64; 2]; 2])> System for Dense<F> {
        fn evaluate(&mut self) -> Option<f64> {
            let (r, mut j) = (self.f)(&self.x);
            for (i, row) in j.iter_mut().enumerate().take(self.n) {
                row[i] += self.rho;
            }
            if self.n == 1 {
                self.dx = [-r[0] / j[0][0], 0.0];
            } else {
                // Cramer's rule for J·δ = −F.
                let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
                self.dx = [
                    -(r[0] * j[1][1] - j[0][1] * r[1]) / det,
                    -(j[0][0] * r[1] - r[0] * j[1][0]) / det,
                ];
            }
            let merit = 0.5 * r.iter().map(|v| v * v).sum::<f64>();
            (merit.is_finite() && self.dx.iter().all(|d| d.is_finite())).then_some(merit)
        }
        fn step_size(&self) -> Option<StepSize> {
            let m = self.dx.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            m.is_finite().then(|| StepSize {
                norm: m,
                secondary_norm: 0.0,
                trust: (self.max_step / m.max(1e-300)).min(1.0),
            })
        }
        fn save(&mut self) {
            self.x_save = self.x;
            self.dx_save = self.dx;
        }
        fn set_trial(&mut self, s: f64) {
            for i in 0..2 {
                self.x[i] = self.x_save[i] + s * self.dx_save[i];
            }
        }
        fn restore(&mut self) {
            self.x = self.x_save;
        }
        fn set_regularisation(&mut self, rho: f64) {
            self.rho = rho;
        }
    }

    /// Manufactured root (1, 2): F = (x² + y² − 5, e^{x−1} − y/2).
    fn circle_exp(v: &[f64; 2]) -> ([f64; 2], [[f64; 2]; 2]) {
        let (x, y) = (v[0], v[1]);
        let e = (x - 1.0).exp();
        (
            [x * x + y * y - 5.0, e - 0.5 * y],
            [[2.0 * x, 2.0 * y], [e, -0.5]],
        )
    }

    #[test]
    fn converges_to_the_manufactured_root() {
        let mut sys = Dense::new(circle_exp, 2, [3.0, 3.0], 1.0);
        let p = Params {
            tolerance: 1e-10,
            ..Params::default()
        };
        let info = solve(&mut sys, &p).expect("converges");
        assert!((sys.x[0] - 1.0).abs() < 1e-12, "x = {:?}", sys.x);
        assert!((sys.x[1] - 2.0).abs() < 1e-12, "x = {:?}", sys.x);
        // Info: the step that met the tolerance is counted, the merit is at the root, plain
        // Newton did it (no PTC), one lagged update per iteration that moved the iterate,
        // and at least one evaluation per iteration.
        assert!(info.residual < 1e-10, "{info:?}");
        assert!(info.merit < 1e-24, "{info:?}");
        assert!((3..=12).contains(&info.iterations), "{info:?}");
        assert_eq!(info.ptc_iterations, 0, "{info:?}");
        assert_eq!(info.lagged_updates, info.iterations - 1, "{info:?}");
        assert!(info.evaluations >= info.iterations, "{info:?}");
        assert_eq!(sys.rho, 0.0);
    }

    /// A kink just short of the root, as the flow-gap floor makes one: F = x on the shallow
    /// side (x ≤ −0.52), F = −0.52 + 1000·(x + 0.52) beyond, root at x* = −0.51948. From
    /// x₀ = −1 the Newton step is +1 (slope 1) and overshoots into the steep part. By hand:
    /// the trial s = 1 (x = 0) has F = 519.5, s = 0.5 (x = −0.5) has F = 19.48, merit 190
    /// against 0.5 at the start, so Armijo rejects it; its own step is −19.48/1000 = −0.0195,
    /// within the tolerance 0.05. It is accepted as an iterate the convergence test accepts:
    /// four evaluations (start, two trials, the accepted iterate), converged at the second
    /// check, 0.0195 from x*. Armijo alone would go on to s = 0.25 (x = −0.75, merit 0.28),
    /// on the shallow side again.
    #[test]
    fn a_trial_within_the_tolerance_is_accepted_whatever_its_merit() {
        let kinked = |v: &[f64; 2]| {
            let x = v[0];
            let (f, d) = if x <= -0.52 {
                (x, 1.0)
            } else {
                (-0.52 + 1000.0 * (x + 0.52), 1000.0)
            };
            ([f, 0.0], [[d, 0.0], [0.0, 1.0]])
        };
        let mut sys = Dense::new(kinked, 1, [-1.0, 0.0], 10.0);
        let p = Params {
            tolerance: 0.05,
            ..Params::default()
        };
        let info = solve(&mut sys, &p).expect("converges");
        assert_eq!(sys.x[0], -0.5, "{info:?}");
        assert_eq!((info.iterations, info.evaluations), (2, 4), "{info:?}");
        assert!((sys.x[0] - (-0.52 + 0.52e-3)).abs() < p.tolerance);
    }

    /// Near the root the step norm falls quadratically (exact Jacobian): driving [`step`] by
    /// hand, each undamped step is at most ~ the square of the previous one.
    #[test]
    fn the_step_converges_quadratically() {
        let mut sys = Dense::new(circle_exp, 2, [1.3, 2.4], 1.0);
        let p = Params {
            tolerance: 1e-14,
            ..Params::default()
        };
        let mut st = start(&mut sys).unwrap();
        let mut norms = vec![];
        while step(&mut sys, &p, &mut st).unwrap() == Status::Running {
            norms.push(st.residual);
            assert!(st.iteration < 20);
        }
        norms.push(st.residual);
        for w in norms.windows(2).filter(|w| w[0] < 1e-2 && w[1] > 1e-15) {
            assert!(w[1] < 10.0 * w[0] * w[0], "{norms:?}");
        }
    }

    /// A start whose first step is below the tolerance: with the start tolerance equal to
    /// the tolerance the solve returns the start as it is; with a start tolerance below that
    /// step it takes the step, so the iterate lands on the root to the square of the start's
    /// error (Newton's quadratic convergence), the property that keeps a slow implicit
    /// transient from freezing.
    #[test]
    fn start_tolerance_moves_a_start_within_tolerance() {
        let x0 = [1.0 + 1e-6, 2.0 - 1e-6];
        let p0 = Params {
            tolerance: 1e-4,
            ..Params::default()
        };
        let mut frozen = Dense::new(circle_exp, 2, x0, 1.0);
        let info = solve(&mut frozen, &p0).expect("converges");
        assert_eq!(frozen.x, x0, "{info:?}");
        assert_eq!(info.iterations, 1, "{info:?}");
        let p1 = Params {
            start_tolerance: 1e-8,
            ..p0
        };
        let mut moved = Dense::new(circle_exp, 2, x0, 1.0);
        let info = solve(&mut moved, &p1).expect("converges");
        assert_eq!(info.iterations, 2, "{info:?}");
        assert!((moved.x[0] - 1.0).abs() < 1e-10, "x = {:?}", moved.x);
        assert!((moved.x[1] - 2.0).abs() < 1e-10, "x = {:?}", moved.x);
    }

    /// F = x³ − 2x + 2 from x = 1: Newton's iterates approach the non-zero local minimum of
    /// the merit at x = √(2/3) (F′ = 0, F ≈ 0.91), where no step along the Newton direction
    /// descends; PTC walks on (ẋ = −F) to the root x* ≈ −1.7693 and hands back to Newton.
    #[test]
    fn ptc_leaves_a_local_minimum_of_the_merit() {
        let f = |v: &[f64; 2]| {
            let x = v[0];
            (
                [x * x * x - 2.0 * x + 2.0, 0.0],
                [[3.0 * x * x - 2.0, 0.0], [0.0, 1.0]],
            )
        };
        let mut sys = Dense::new(f, 1, [1.0, 0.0], 0.5);
        // Along a Newton direction the merit always descends for a short enough step; a
        // short line search makes "no descent" what it is in practice: none within reach.
        // The pseudo-time walk is stable only while ρ + F′ > 0: ρ on entry above the
        // steepest descent of F on the way (F′ ≥ −2).
        let p = Params {
            tolerance: 1e-12,
            max_backtracks: 4,
            ptc_start: 3.0,
            ..Params::default()
        };
        let info = solve(&mut sys, &p).expect("converges");
        let x = sys.x[0];
        assert!(
            (x * x * x - 2.0 * x + 2.0).abs() < 1e-10,
            "x = {x}, {info:?}"
        );
        assert!(x < -1.7, "x = {x}");
        assert!(info.ptc_iterations > 0, "{info:?}");
        assert!(info.residual < 1e-12, "{info:?}");
    }

    /// F = x² + 1 has no root: the solve fails with a typed error, within the iteration cap,
    /// and leaves the regularisation off.
    #[test]
    fn no_root_is_a_typed_error() {
        let f = |v: &[f64; 2]| ([v[0] * v[0] + 1.0, 0.0], [[2.0 * v[0], 0.0], [0.0, 1.0]]);
        let mut sys = Dense::new(f, 1, [2.0, 0.0], 0.5);
        let p = Params::default();
        let e = solve(&mut sys, &p).expect_err("no root");
        assert!(e.iterations <= p.max_iterations, "{e:?}");
        assert_ne!(e.failure, Failure::MaxIterations, "gave up early: {e:?}");
        assert_eq!(sys.rho, 0.0);
        assert!(!e.to_string().is_empty());
    }
}
