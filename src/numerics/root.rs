//! A scalar root g(x) = 0 on an interval where g changes sign, for a g that is costly to
//! evaluate (each evaluation may be a whole film solve): the Illinois variant of regula falsi
//! (Dowell & Jarratt 1971), which keeps a bracket and converges superlinearly.
//!
//! The caller knows g at the lower end (g(lo) < 0) and that g ≥ 0 at the upper end without
//! having evaluated it there, and offers a first guess inside. While no point with g > 0 is
//! known, the next point is the secant through the last two (clamped into the interval), or
//! twice as far out where the secant does not rise; once one is, regula falsi on the
//! bracket, halving the weight of an end that stays twice (Illinois), so that neither end
//! sticks. [`solve`] evaluates g itself; [`Search`] is the same search for a caller that
//! evaluates g between the points it asks for.

/// Controls of the root search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// |g| at or below this counts as a root (in g's units).
    pub tolerance: f64,
    /// A bracket narrower than this counts as a root (in x's units).
    pub x_tolerance: f64,
    /// Evaluations of g at most (the guess included).
    pub max_evaluations: u32,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            x_tolerance: 0.0,
            max_evaluations: 50,
        }
    }
}

/// A point of g.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub x: f64,
    pub g: f64,
}

/// The outcome: the point that met the tolerances (the last one evaluated, or the lower end
/// itself if its |g| is within the tolerance: then no evaluation), or, when the evaluations
/// ran out (`converged` false), the best one (smallest |g|), and how many evaluations it
/// took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Info {
    pub best: Point,
    pub evaluations: u32,
    pub converged: bool,
}

/// The next point of the search: regula falsi on the bracket [lo, hi] once an upper end is
/// known, else from the last point `last` and the lower end before it, `below`.
fn next_x(lo: Point, hi: Option<Point>, below: Point, last: Point, hi_x: f64) -> f64 {
    match hi {
        Some(h) => lo.x - lo.g * (h.x - lo.x) / (h.g - lo.g),
        None => {
            // The secant through the two points below the root if it rises, else twice as far
            // out (not straight to the upper end, where g may be costly or fail to evaluate).
            let slope = (last.g - below.g) / (last.x - below.x);
            let x = if last.x != below.x && slope > 0.0 {
                last.x - last.g / slope
            } else {
                last.x + (last.x - below.x).abs().max(f64::MIN_POSITIVE)
            };
            x.min(hi_x)
        }
    }
}

/// What a [`Search`] wants next: g at `x`, or nothing more (its outcome).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Probe {
    Evaluate(f64),
    Done(Info),
}

/// The root search of [`solve`], driven from outside: it names each point to evaluate
/// ([`Probe::Evaluate`]) and is told g there ([`Search::tell`]), so a caller whose g is a
/// request to someone else (a film solve) can run it between the points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    par: Params,
    hi_x: f64,
    lo: Point,
    hi: Option<Point>,
    /// Which end moved last (−1 lo, +1 hi): an end that stays twice gets its g halved.
    moved: i8,
    best: Point,
    /// The point asked for, and the evaluations so far.
    x: f64,
    evaluations: u32,
}

impl Search {
    /// The search for the root of g in [lo.x, hi_x] (module docs): `lo` with lo.g < 0 is
    /// known, g(hi_x) ≥ 0 is promised, `guess` is the first point asked for. Returns the
    /// search and its first probe.
    pub fn new(lo: Point, hi_x: f64, guess: f64, par: &Params) -> (Self, Probe) {
        let s = Self {
            par: *par,
            hi_x,
            lo,
            hi: None,
            moved: 0,
            best: lo,
            x: guess.clamp(lo.x, hi_x),
            evaluations: 0,
        };
        let probe = if lo.g.abs() <= par.tolerance {
            Probe::Done(Info {
                best: lo,
                evaluations: 0,
                converged: true,
            })
        } else {
            s.next_probe()
        };
        (s, probe)
    }

    /// g at the point last asked for: the next probe.
    pub fn tell(&mut self, g: f64) -> Probe {
        let p = Point { x: self.x, g };
        self.evaluations += 1;
        if p.g.abs() < self.best.g.abs() {
            self.best = p;
        }
        let (lo, hi) = (self.lo, self.hi);
        let width = hi.map_or(self.hi_x, |h| h.x) - lo.x;
        if p.g.abs() <= self.par.tolerance || width <= self.par.x_tolerance {
            return Probe::Done(Info {
                best: p,
                evaluations: self.evaluations,
                converged: true,
            });
        }
        let below = lo;
        if p.g < 0.0 {
            if self.moved == -1 {
                if let Some(h) = self.hi.as_mut() {
                    h.g *= 0.5;
                }
            }
            self.lo = p;
            self.moved = -1;
        } else {
            if self.moved == 1 {
                self.lo.g *= 0.5;
            }
            self.hi = Some(p);
            self.moved = 1;
        }
        self.x = next_x(self.lo, self.hi, below, p, self.hi_x);
        self.next_probe()
    }

    /// The point asked for, or the best point once the evaluations have run out.
    fn next_probe(&self) -> Probe {
        if self.evaluations < self.par.max_evaluations {
            Probe::Evaluate(self.x)
        } else {
            Probe::Done(Info {
                best: self.best,
                evaluations: self.par.max_evaluations,
                converged: false,
            })
        }
    }
}

/// The root of `g` in [lo.x, hi_x] (module docs): `lo` with lo.g < 0 is known, g(hi_x) ≥ 0
/// is promised, `guess` is the first point evaluated. An error of `g` ends the search.
pub fn solve<E>(
    mut g: impl FnMut(f64) -> Result<f64, E>,
    lo: Point,
    hi_x: f64,
    guess: f64,
    par: &Params,
) -> Result<Info, E> {
    let (mut search, mut probe) = Search::new(lo, hi_x, guess, par);
    loop {
        match probe {
            Probe::Evaluate(x) => probe = search.tell(g(x)?),
            Probe::Done(info) => return Ok(info),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root(g: impl Fn(f64) -> f64, lo: f64, hi: f64, guess: f64, tol: f64) -> Info {
        let lo = Point { x: lo, g: g(lo) };
        let par = Params {
            tolerance: tol,
            ..Default::default()
        };
        solve(|x| Ok::<_, ()>(g(x)), lo, hi, guess, &par).unwrap()
    }

    /// A straight line is found at the second evaluation at the latest (its secant is exact).
    #[test]
    fn a_line_takes_two_evaluations() {
        let info = root(|x| 3.0 * x - 1.0, 0.0, 10.0, 5.0, 1e-12);
        assert!(info.converged && info.evaluations <= 2, "{info:?}");
        assert!((info.best.x - 1.0 / 3.0).abs() < 1e-12);
    }

    /// Manufactured: g = x³ − 2 (root 2^(1/3)) on [0, 4], guesses on either side of the root;
    /// from 0.1 the secant is nearly flat and jumps to the upper end, and Illinois still
    /// converges within 16 evaluations, where plain regula falsi on this convex g would crawl
    /// from the upper end.
    #[test]
    fn a_convex_root_from_either_side() {
        let exact = 2f64.powf(1.0 / 3.0);
        for guess in [0.1, 1.0, 1.5, 3.9] {
            let info = root(|x| x * x * x - 2.0, 0.0, 4.0, guess, 1e-12);
            assert!(info.converged, "guess {guess}: {info:?}");
            assert!(
                (info.best.x - exact).abs() < 1e-10,
                "guess {guess}: {info:?}"
            );
            assert!(info.evaluations <= 16, "guess {guess}: {info:?}");
        }
    }

    /// A g that is flat below the root (the secant does not rise) doubles its way out, and a
    /// search that runs out of evaluations returns its best point, not converged.
    #[test]
    fn a_flat_start_and_a_short_budget() {
        let g = |x: f64| if x < 1.0 { -1.0 } else { x - 1.5 };
        let info = root(g, 0.0, 2.0, 0.5, 1e-12);
        assert!(
            info.converged && (info.best.x - 1.5).abs() < 1e-10,
            "{info:?}"
        );
        let lo = Point { x: 0.0, g: -2.0 };
        let par = Params {
            tolerance: 1e-12,
            max_evaluations: 2,
            ..Default::default()
        };
        let short = solve(|x: f64| Ok::<_, ()>(x.exp() - 3.0), lo, 3.0, 2.0, &par).unwrap();
        assert!(!short.converged && short.evaluations == 2, "{short:?}");
        assert!(short.best.g.abs() < (2f64.exp() - 3.0).abs(), "{short:?}");
    }

    /// A lower end already within the tolerance is the root, without an evaluation; a g with a
    /// jump at the root (no zero) ends once the bracket is narrower than `x_tolerance`.
    #[test]
    fn a_root_at_the_lower_end_and_a_jump() {
        let lo = Point { x: 0.0, g: -1e-4 };
        let par = Params {
            tolerance: 1e-3,
            x_tolerance: 1e-3,
            max_evaluations: 50,
        };
        let mut calls = 0;
        let at_lo = solve(
            |x: f64| {
                calls += 1;
                Ok::<_, ()>(x)
            },
            lo,
            1.0,
            0.5,
            &par,
        )
        .unwrap();
        assert!(
            at_lo.converged && at_lo.evaluations == 0 && at_lo.best == lo,
            "{at_lo:?}"
        );
        assert_eq!(calls, 0);
        let jump = |x: f64| Ok::<_, ()>(if x > 0.3 { 1.0 } else { -1.0 });
        let lo = Point { x: 0.0, g: -1.0 };
        let info = solve(jump, lo, 1.0, 0.9, &par).unwrap();
        assert!(
            info.converged && (info.best.x - 0.3).abs() <= 2e-3,
            "{info:?}"
        );
        assert!(info.evaluations <= 20, "{info:?}");
    }

    /// An error of g ends the search with that error.
    #[test]
    fn an_error_of_g_is_returned() {
        let lo = Point { x: 0.0, g: -1.0 };
        let r = solve(
            |_| Err::<f64, _>("no film"),
            lo,
            1.0,
            0.5,
            &Params::default(),
        );
        assert_eq!(r, Err("no film"));
    }
}
