//! Newton's method on a small fixed-size dense system `R(y) = 0` (stack-allocated, no heap),
//! undamped, with the Jacobian equilibrated and factored here: the implicit-Euler sub-step of
//! the hydraulics (`hydraulics`, six unknowns). It is not [`super::newton`]: that one
//! globalises a system which computes its own direction (line search, pseudo-transient
//! continuation); this one forms and solves the whole Jacobian, and a step that does not
//! converge is shortened by its caller instead.

use nalgebra::{SMatrix, SVector};

/// Outcome of a converged Newton solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonInfo {
    pub iterations: usize,
}

/// Why a Newton solve failed; the caller shortens its step or reports the error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NewtonError {
    /// The Jacobian had a zero row/column or the LU factorisation failed.
    Singular,
    /// A residual, Jacobian entry or update was NaN or infinite.
    NonFinite,
    /// No convergence within the iteration limit.
    NotConverged,
}

/// Settings of [`newton`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonParams {
    pub max_iterations: usize,
    pub rel_tolerance: f64,
}

impl Default for NewtonParams {
    fn default() -> Self {
        Self {
            max_iterations: 25,
            rel_tolerance: 1e-10,
        }
    }
}

/// Solve `R(y) = 0` by Newton's method starting from `y`. `eval(y, r, j)` writes the residual
/// and its Jacobian. Converged when every update component satisfies
/// `|dy_i| <= abs_tol_i + rel_tolerance * |y_i|`. The linear system is row- and column-
/// equilibrated before the partially pivoted LU (the unknowns mix m/s, Pa and m³/s).
/// The model's residual is piecewise linear (contacts, stick/slip clamps): this is a
/// semi-smooth Newton step; it converges once the active set settles.
pub fn newton<const N: usize, F>(
    mut eval: F,
    y: &mut SVector<f64, N>,
    abs_tol: &SVector<f64, N>,
    params: &NewtonParams,
) -> Result<NewtonInfo, NewtonError>
where
    F: FnMut(&SVector<f64, N>, &mut SVector<f64, N>, &mut SMatrix<f64, N, N>),
{
    let mut r = SVector::<f64, N>::zeros();
    let mut jac = SMatrix::<f64, N, N>::zeros();
    for it in 1..=params.max_iterations {
        eval(y, &mut r, &mut jac);
        // A fold without early exit: it vectorises (this runs in every iteration).
        let finite = |v: &[f64]| v.iter().fold(true, |ok, x| ok & x.is_finite());
        if !(finite(r.as_slice()) && finite(jac.as_slice())) {
            return Err(NewtonError::NonFinite);
        }
        let col = equilibrate::<N>(jac.as_mut_slice(), r.as_mut_slice())?;
        let z = solve_in_place(&mut jac, r)?;
        let mut converged = true;
        for i in 0..N {
            let dy = -z[i] * col[i];
            if !dy.is_finite() {
                return Err(NewtonError::NonFinite);
            }
            if dy.abs() > abs_tol[i] + params.rel_tolerance * y[i].abs() {
                converged = false;
            }
            y[i] += dy;
        }
        if converged {
            return Ok(NewtonInfo { iterations: it });
        }
    }
    Err(NewtonError::NotConverged)
}

/// Scale the rows of `a` (N×N, column-major) and `r` by their largest entries, then the
/// columns of `a` by theirs; return the column factors c, so that the solve gives z = dy / c.
/// The entries are finite here; plain loops over the slice, as this runs in every Newton
/// iteration of every hydraulics sub-step.
fn equilibrate<const N: usize>(a: &mut [f64], r: &mut [f64]) -> Result<[f64; N], NewtonError> {
    // The rows' largest entries, gathered column by column (contiguous in column-major
    // storage; a maximum does not depend on the order it is taken in).
    let mut row_max = [0.0_f64; N];
    for column in a.chunks_exact(N) {
        for (m, x) in row_max.iter_mut().zip(column) {
            *m = m.max(x.abs());
        }
    }
    if row_max.contains(&0.0) {
        return Err(NewtonError::Singular);
    }
    let inv = row_max.map(|s| 1.0 / s);
    for column in a.chunks_exact_mut(N) {
        for (x, f) in column.iter_mut().zip(&inv) {
            *x *= f;
        }
    }
    for (x, f) in r.iter_mut().zip(&inv) {
        *x *= f;
    }
    let mut col = [0.0; N];
    for (j, c) in col.iter_mut().enumerate() {
        let column = &mut a[j * N..(j + 1) * N];
        let s = column.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if s == 0.0 {
            return Err(NewtonError::Singular);
        }
        *c = 1.0 / s;
        for x in column {
            *x *= *c;
        }
    }
    Ok(col)
}

/// Gaussian elimination with partial pivoting on a small fixed-size system (stack only).
fn solve_in_place<const N: usize>(
    m: &mut SMatrix<f64, N, N>,
    mut b: SVector<f64, N>,
) -> Result<SVector<f64, N>, NewtonError> {
    // Column-major: entry (i, j) at j·N + i.
    let a = m.as_mut_slice();
    for k in 0..N {
        let mut piv = k;
        for i in k + 1..N {
            if a[k * N + i].abs() > a[k * N + piv].abs() {
                piv = i;
            }
        }
        if a[k * N + piv].abs() < 1e-300 {
            return Err(NewtonError::Singular);
        }
        if piv != k {
            for j in 0..N {
                a.swap(j * N + k, j * N + piv);
            }
            b.swap_rows(k, piv);
        }
        let inv = 1.0 / a[k * N + k];
        for i in k + 1..N {
            let f = a[k * N + i] * inv;
            if f != 0.0 {
                for j in k..N {
                    a[j * N + i] -= f * a[j * N + k];
                }
                b[i] -= f * b[k];
            }
        }
    }
    for k in (0..N).rev() {
        let mut s = b[k];
        for j in k + 1..N {
            s -= a[j * N + k] * b[j];
        }
        b[k] = s / a[k * N + k];
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn solves_badly_scaled_nonlinear_system() {
        // x^2 = 4 (x = 2), 1e-12 * y = 3e-12 + 1e-12 x  (y = 5): exact solution by hand.
        let mut y = Vector2::new(1.0, 0.0);
        let tol = Vector2::new(1e-12, 1e-12);
        let info = newton(
            |v: &Vector2<f64>, r: &mut Vector2<f64>, j: &mut Matrix2<f64>| {
                r[0] = v[0] * v[0] - 4.0;
                r[1] = 1e-12 * v[1] - 3e-12 - 1e-12 * v[0];
                *j = Matrix2::new(2.0 * v[0], 0.0, -1e-12, 1e-12);
            },
            &mut y,
            &tol,
            &NewtonParams::default(),
        )
        .unwrap();
        assert!((y[0] - 2.0).abs() < 1e-10 && (y[1] - 5.0).abs() < 1e-9);
        assert!(info.iterations < 10);
    }

    #[test]
    fn singular_is_an_error() {
        let mut y = Vector2::new(1.0, 1.0);
        let tol = Vector2::new(1e-12, 1e-12);
        let e = newton(
            |_: &Vector2<f64>, r: &mut Vector2<f64>, j: &mut Matrix2<f64>| {
                *r = Vector2::new(1.0, 1.0);
                *j = Matrix2::new(1.0, 0.0, 0.0, 0.0);
            },
            &mut y,
            &tol,
            &NewtonParams::default(),
        );
        assert_eq!(e, Err(NewtonError::Singular));
    }
}
