//! Natural-parameter continuation: follow the solutions of a family of problems `P(λ)` from
//! a solved `P(0)` to `P(1)`. Each step solves at λ + Δλ from the last converged state; Δλ
//! grows on success and shrinks on failure, and the walk stalls when Δλ falls below
//! [`Params::min_step`] or after [`Params::max_steps`] attempts (a fold of the branch: no
//! solution of it beyond some λ < 1).
//!
//! [`solve`] is the loop around [`step`]; the problem is a [`Path`].

/// A family of problems as the continuation sees it. The path owns its current converged
/// state, one saved copy of it, and how it solves at a given λ from that state.
pub trait Path {
    /// A converged solution at some λ.
    type Point;
    /// An error that ends the continuation (not a failed step).
    type Error;
    /// Keep the current converged state as the start of the next attempt.
    fn save(&mut self);
    /// Go back to the saved state after a failed attempt.
    fn restore(&mut self);
    /// Solve at `lambda` from the current state: `Ok(None)` if it did not converge (the step
    /// is shortened), `Err` to give up.
    fn solve_at(&mut self, lambda: f64) -> Result<Option<Self::Point>, Self::Error>;
    /// A converged point short of λ = 1: no longer needed (its buffers may be reused).
    fn passed(&mut self, _point: Self::Point) {}
}

/// Step control of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// First step Δλ.
    pub first_step: f64,
    /// After a converged step Δλ is multiplied by `growth`, up to `max_step`.
    pub growth: f64,
    pub max_step: f64,
    /// After a failed step Δλ is multiplied by `cut` (< 1) ...
    pub cut: f64,
    /// ... and the walk stalls once it is below this.
    pub min_step: f64,
    /// Attempts (converged or not) before the walk stalls.
    pub max_steps: u32,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            first_step: 0.125,
            growth: 2.0,
            max_step: 0.5,
            cut: 0.25,
            min_step: 1e-3,
            max_steps: 64,
        }
    }
}

/// A continuation that reached λ = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Info {
    /// Attempts made (converged or not).
    pub steps: u32,
}

/// Why a continuation did not reach λ = 1.
#[derive(Debug, Clone, PartialEq)]
pub enum Error<E> {
    /// Δλ fell below its minimum, or the attempts ran out, after `steps` attempts.
    Stalled { steps: u32 },
    /// The path gave up.
    Path(E),
}

/// Where a continuation stands between two attempts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// The λ of the current converged state.
    pub lambda: f64,
    /// The next step Δλ.
    pub step: f64,
    /// Attempts made.
    pub steps: u32,
}

/// What one attempt gave.
pub enum Advance<T> {
    /// Converged at λ = 1.
    Reached(T),
    /// Converged short of it, or failed and shortened: go on.
    Continue,
    /// Δλ fell below its minimum.
    Stalled,
}

/// One attempt from `st`: save, solve at min(λ + Δλ, 1), then grow Δλ or restore and cut it.
pub fn step<P: Path + ?Sized>(
    path: &mut P,
    st: &mut State,
    par: &Params,
) -> Result<Advance<P::Point>, P::Error> {
    path.save();
    let next = (st.lambda + st.step).min(1.0);
    st.steps += 1;
    match path.solve_at(next)? {
        Some(point) => {
            st.lambda = next;
            if st.lambda >= 1.0 {
                return Ok(Advance::Reached(point));
            }
            st.step = (st.step * par.growth).min(par.max_step);
            path.passed(point);
        }
        None => {
            path.restore();
            st.step *= par.cut;
            if st.step < par.min_step {
                return Ok(Advance::Stalled);
            }
        }
    }
    Ok(Advance::Continue)
}

/// Continue from the path's converged state at λ = 0 to λ = 1 (module docs).
pub fn solve<P: Path + ?Sized>(
    path: &mut P,
    par: &Params,
) -> Result<(P::Point, Info), Error<P::Error>> {
    let mut st = State {
        lambda: 0.0,
        step: par.first_step,
        steps: 0,
    };
    while st.steps < par.max_steps {
        match step(path, &mut st, par).map_err(Error::Path)? {
            Advance::Reached(point) => return Ok((point, Info { steps: st.steps })),
            Advance::Continue => {}
            Advance::Stalled => break,
        }
    }
    Err(Error::Stalled { steps: st.steps })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The root of x³ + x − c(λ) = 0 with c = 10λ by a few Newton steps from the last root,
    /// which fail (to force a cut) when the start is more than 0.5 away from the root: the
    /// walk reaches λ = 1 at the exact root x = 2 (2³ + 2 = 10).
    struct Cubic {
        x: f64,
        saved: f64,
    }

    impl Path for Cubic {
        type Point = f64;
        type Error = ();
        fn save(&mut self) {
            self.saved = self.x;
        }
        fn restore(&mut self) {
            self.x = self.saved;
        }
        fn solve_at(&mut self, lambda: f64) -> Result<Option<f64>, ()> {
            let c = 10.0 * lambda;
            let exact_far = {
                // The root of this λ, bisected, only to decide whether the start is close.
                let (mut lo, mut hi) = (0.0, 3.0);
                for _ in 0..100 {
                    let m = 0.5 * (lo + hi);
                    if m * m * m + m < c { lo = m } else { hi = m }
                }
                (lo - self.x).abs() > 0.5
            };
            if exact_far {
                return Ok(None);
            }
            for _ in 0..50 {
                self.x -= (self.x.powi(3) + self.x - c) / (3.0 * self.x * self.x + 1.0);
            }
            Ok(Some(self.x))
        }
    }

    #[test]
    fn follows_a_branch_to_its_end_with_cuts() {
        let mut path = Cubic { x: 0.0, saved: 0.0 };
        let (x, info) = solve(&mut path, &Params::default()).unwrap();
        assert!((x - 2.0).abs() < 1e-12, "{x}");
        // 1/8, then failed attempts cut and converged ones grow: more than the 5 plain steps.
        assert!(info.steps > 5 && info.steps < 64, "{info:?}");
    }

    /// A path that never converges stalls once Δλ = 0.125·0.25ⁿ < 1e-3: after 4 attempts.
    #[test]
    fn a_path_that_never_converges_stalls() {
        struct Never;
        impl Path for Never {
            type Point = ();
            type Error = ();
            fn save(&mut self) {}
            fn restore(&mut self) {}
            fn solve_at(&mut self, _: f64) -> Result<Option<()>, ()> {
                Ok(None)
            }
        }
        assert_eq!(
            solve(&mut Never, &Params::default()),
            Err(Error::Stalled { steps: 4 })
        );
    }
}
