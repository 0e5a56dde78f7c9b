//! Point successive over-relaxation (SOR) for [`DiffusionProblem`]
//! (`∂x(kx ∂x p) + ∂y(ky ∂y p) = f`), optionally projected onto `p ≥ lower_bound`.
//!
//! This is the paper's "point SOR" scheme (§4.1, relaxation factor β = 1.59): the Reynolds
//! pressure of the reference solver (`solver = 1`) and of the prescribed films of the tests.
//!
//! Discretisation (finite volume, cell-centred, see `diffusion`): for cell (i, j)
//! `kx_e (p_E − p_P)/dx² − kx_w (p_P − p_W)/dx² + ky_n (p_N − p_P)/dy² − ky_s (p_P − p_S)/dy²
//!  = f_P`, where a Dirichlet face at distance dy/2 uses the ghost value
//! `2 p_b − p_P`, i.e. the face coefficient counts twice.

use super::diffusion::{DiffusionProblem, LinearSolveError, LinearSolveInfo};

/// Settings of the point-SOR iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SorParams {
    /// Over-relaxation factor ω in (0, 2). The paper uses 1.59.
    pub omega: f64,
    /// Stop when the largest update of one sweep is below `tolerance · scale`, where
    /// `scale = max(|p_low|, |p_high|, max |p|, abs_floor)`.
    pub tolerance: f64,
    /// Absolute floor of the update scale (so an all-zero solution can converge).
    pub abs_floor: f64,
    /// Sweep cap.
    pub max_sweeps: usize,
    /// Lower bound of the solution (projected SOR, e.g. Christopherson's cavitation
    /// condition); `f64::NEG_INFINITY` = unconstrained.
    pub lower_bound: f64,
}

impl Default for SorParams {
    fn default() -> Self {
        Self {
            omega: 1.59,
            tolerance: 1e-8,
            abs_floor: 1e-300,
            max_sweeps: 100_000,
            lower_bound: f64::NEG_INFINITY,
        }
    }
}

fn check_shape(pr: &DiffusionProblem, p: &[f64]) -> Result<(), LinearSolveError> {
    let n = pr.nx * pr.ny;
    if pr.nx == 0 || pr.ny == 0 {
        return Err(LinearSolveError::Shape("empty grid".into()));
    }
    if pr.kx.len() != n || pr.ky.len() != pr.nx * (pr.ny + 1) || pr.rhs.len() != n || p.len() != n {
        return Err(LinearSolveError::Shape(format!(
            "grid {}x{}: kx {}, ky {}, rhs {}, p {}",
            pr.nx,
            pr.ny,
            pr.kx.len(),
            pr.ky.len(),
            pr.rhs.len(),
            p.len()
        )));
    }
    if !(pr.dx > 0.0 && pr.dy > 0.0) {
        return Err(LinearSolveError::Shape("dx, dy must be > 0".into()));
    }
    Ok(())
}

/// Solve the problem by point SOR, starting from the values in `p` (warm start). The
/// returned residual is the last sweep's largest update divided by the scale (see
/// [`SorParams::tolerance`]).
pub fn solve(
    pr: &DiffusionProblem,
    p: &mut [f64],
    sp: &SorParams,
) -> Result<LinearSolveInfo, LinearSolveError> {
    check_shape(pr, p)?;
    let (nx, ny) = (pr.nx, pr.ny);
    let idx2 = 1.0 / (pr.dx * pr.dx);
    let idy2 = 1.0 / (pr.dy * pr.dy);
    let mut last = f64::INFINITY;
    for sweep in 1..=sp.max_sweeps {
        let mut max_du: f64 = 0.0;
        let mut max_p: f64 = pr.p_low.abs().max(pr.p_high.abs()).max(sp.abs_floor);
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                let iw = if i == 0 { nx - 1 } else { i - 1 };
                let ie = if i + 1 == nx { 0 } else { i + 1 };
                let kw = pr.kx[j * nx + iw] * idx2;
                let ke = pr.kx[k] * idx2;
                let ks = pr.ky[k] * idy2;
                let kn = pr.ky[k + nx] * idy2;
                let mut diag = kw + ke;
                let mut off = kw * p[j * nx + iw] + ke * p[j * nx + ie];
                if j == 0 {
                    diag += 2.0 * ks;
                    off += 2.0 * ks * pr.p_low;
                } else {
                    diag += ks;
                    off += ks * p[k - nx];
                }
                if j + 1 == ny {
                    diag += 2.0 * kn;
                    off += 2.0 * kn * pr.p_high;
                } else {
                    diag += kn;
                    off += kn * p[k + nx];
                }
                if diag.is_nan() || diag <= 0.0 {
                    return Err(LinearSolveError::NonFinite);
                }
                let gs = (off - pr.rhs[k]) / diag;
                let du = (p[k] + sp.omega * (gs - p[k])).max(sp.lower_bound) - p[k];
                p[k] += du;
                max_du = max_du.max(du.abs());
                max_p = max_p.max(p[k].abs());
            }
        }
        if !max_du.is_finite() {
            return Err(LinearSolveError::NonFinite);
        }
        last = max_du / max_p;
        if last <= sp.tolerance {
            return Ok(LinearSolveInfo {
                iterations: sweep,
                residual: last,
            });
        }
    }
    Err(LinearSolveError::NotConverged {
        iterations: sp.max_sweeps,
        residual: last,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Apply the discrete operator: `out = A p` (with the Dirichlet boundary values), for
    /// residual checks and manufactured-solution tests.
    fn apply(pr: &DiffusionProblem, p: &[f64], out: &mut [f64]) -> Result<(), LinearSolveError> {
        check_shape(pr, p)?;
        if out.len() != p.len() {
            return Err(LinearSolveError::Shape("out length".into()));
        }
        let (nx, ny) = (pr.nx, pr.ny);
        let idx2 = 1.0 / (pr.dx * pr.dx);
        let idy2 = 1.0 / (pr.dy * pr.dy);
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                let iw = if i == 0 { nx - 1 } else { i - 1 };
                let ie = if i + 1 == nx { 0 } else { i + 1 };
                let pw = p[j * nx + iw];
                let pe = p[j * nx + ie];
                let ps = if j == 0 {
                    2.0 * pr.p_low - p[k]
                } else {
                    p[k - nx]
                };
                let pn = if j + 1 == ny {
                    2.0 * pr.p_high - p[k]
                } else {
                    p[k + nx]
                };
                out[k] = pr.kx[k] * (pe - p[k]) * idx2 - pr.kx[j * nx + iw] * (p[k] - pw) * idx2
                    + pr.ky[k + nx] * (pn - p[k]) * idy2
                    - pr.ky[k] * (p[k] - ps) * idy2;
            }
        }
        Ok(())
    }

    /// Manufactured solution p = y/W·(p_high) + sin(2πx/L)·sin(πy/W) with unit coefficients:
    /// f = −((2π/L)² + (π/W)²)·sin·sin. The discrete error must fall ~4× per grid halving
    /// (second-order finite volumes).
    #[test]
    fn manufactured_solution_second_order() {
        let (lx, ly) = (1.0, 0.5);
        let mut errs = vec![];
        for &n in &[16usize, 32] {
            let (nx, ny) = (n, n / 2);
            let (dx, dy) = (lx / nx as f64, ly / ny as f64);
            let kx = vec![1.0; nx * ny];
            let ky = vec![1.0; nx * (ny + 1)];
            let kxx = 2.0 * std::f64::consts::PI / lx;
            let kyy = std::f64::consts::PI / ly;
            let exact = |x: f64, y: f64| 2.0 * y / ly + (kxx * x).sin() * (kyy * y).sin();
            let mut rhs = vec![0.0; nx * ny];
            for j in 0..ny {
                for i in 0..nx {
                    let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy);
                    rhs[j * nx + i] = -(kxx * kxx + kyy * kyy) * (kxx * x).sin() * (kyy * y).sin();
                }
            }
            let pr = DiffusionProblem {
                nx,
                ny,
                dx,
                dy,
                kx: &kx,
                ky: &ky,
                rhs: &rhs,
                p_low: 0.0,
                p_high: 2.0,
            };
            let mut p = vec![0.0; nx * ny];
            let sp = SorParams {
                omega: 1.7,
                tolerance: 1e-13,
                ..Default::default()
            };
            solve(&pr, &mut p, &sp).unwrap();
            let mut e: f64 = 0.0;
            for j in 0..ny {
                for i in 0..nx {
                    let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy);
                    e = e.max((p[j * nx + i] - exact(x, y)).abs());
                }
            }
            errs.push(e);
        }
        let order = (errs[0] / errs[1]).log2();
        assert!(order > 1.8 && order < 2.3, "order {order}, errors {errs:?}");
    }

    #[test]
    fn shape_errors_not_panics() {
        let pr = DiffusionProblem {
            nx: 2,
            ny: 2,
            dx: 1.0,
            dy: 1.0,
            kx: &[1.0; 3],
            ky: &[1.0; 6],
            rhs: &[0.0; 4],
            p_low: 0.0,
            p_high: 1.0,
        };
        let mut p = vec![0.0; 4];
        assert!(matches!(
            solve(&pr, &mut p, &SorParams::default()),
            Err(LinearSolveError::Shape(_))
        ));
    }

    /// With varying coefficients and two boundary values the residual of the converged
    /// solution is at round-off.
    #[test]
    fn converged_residual_small() {
        let (nx, ny) = (8, 6);
        let kx: Vec<f64> = (0..nx * ny)
            .map(|k| 2.0 + (k as f64 * 0.11).cos())
            .collect();
        let ky: Vec<f64> = (0..nx * (ny + 1))
            .map(|k| 3.0 + (k as f64 * 0.23).sin())
            .collect();
        let rhs: Vec<f64> = (0..nx * ny).map(|k| (k as f64 * 0.37).sin()).collect();
        let pr = DiffusionProblem {
            nx,
            ny,
            dx: 0.5,
            dy: 0.25,
            kx: &kx,
            ky: &ky,
            rhs: &rhs,
            p_low: 0.5,
            p_high: -1.0,
        };
        let mut p = vec![0.0; nx * ny];
        let sp = SorParams {
            tolerance: 1e-14,
            abs_floor: 1e-12,
            ..Default::default()
        };
        solve(&pr, &mut p, &sp).unwrap();
        let mut out = vec![0.0; nx * ny];
        apply(&pr, &p, &mut out).unwrap();
        for k in 0..nx * ny {
            assert!(
                (out[k] - rhs[k]).abs() < 1e-9,
                "{k}: {} vs {}",
                out[k],
                rhs[k]
            );
        }
    }
}
