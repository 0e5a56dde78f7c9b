//! Newton step of the coupled film problem (Reynolds + seal layer eq. 20 + GW), exact in the
//! axial direction y and lagged in x: for each circumferential column the 2·ny unknowns
//! (p_j, u_j) are solved together from the full Jacobian of the y-couplings, with the x
//! neighbours (periodic) taken from the current iterate (block-line Jacobi). The x coupling is
//! weak ((dy/dx)² ≈ 2e-3 on the default grid), and the residuals are the full 2-D discrete
//! ones, so a converged iterate satisfies the 2-D equations exactly.
//!
//! Why: the soft seal makes the film stiffly coupled to the hydrodynamic pressure
//! (p_f ∝ 1/h²): an update that ignores dp_f/dh has a gain of ~100 and diverges.

use super::reynolds::ReynoldsSystem;
use crate::numerics::banded::BandedLu;

/// Inputs of one Newton step (all cell fields row-major, x fastest).
pub struct LineNewton<'a> {
    pub nx: usize,
    pub ny: usize,
    pub dx: f64,
    pub dy: f64,
    pub p_low: f64,
    pub p_high: f64,
    pub v_paper: f64,
    /// Seal layer stiffness G·b [N/m].
    pub k_layer: f64,
    pub reyn: &'a ReynoldsSystem,
    /// Flow gap [m] and its derivative with respect to the separation (0 on the floor).
    pub gap: &'a [f64],
    pub dgap: &'a [f64],
    pub p: &'a [f64],
    pub u: &'a [f64],
    pub q: &'a [f64],
    pub pc: &'a [f64],
    /// −dp_c/dh [Pa/m].
    pub c: &'a [f64],
    /// dρ/dp [kg/m³/Pa] per cell and the pressure–viscosity coefficient α [1/Pa]: the
    /// pressure derivatives of the flow coefficient ρg³/(12η) and of the source ρg.
    pub drho: &'a [f64],
    pub alpha: f64,
    /// Cavitation pressure: a cell at it whose Reynolds residual asks for a lower pressure is
    /// held there (row replaced by δp = 0), the complementarity condition of Christopherson.
    pub p_cav: f64,
}

/// Dense Gaussian elimination with partial pivoting, in place (a: m×m row-major, b: m).
/// Returns false for a singular or non-finite system.
fn dense_solve(a: &mut [f64], b: &mut [f64], m: usize) -> bool {
    for col in 0..m {
        let mut piv = col;
        let mut best = a[col * m + col].abs();
        for r in col + 1..m {
            let v = a[r * m + col].abs();
            if v > best {
                best = v;
                piv = r;
            }
        }
        if best.is_nan() || best == 0.0 {
            return false;
        }
        if piv != col {
            for c in 0..m {
                a.swap(col * m + c, piv * m + c);
            }
            b.swap(col, piv);
        }
        let d = a[col * m + col];
        for r in col + 1..m {
            let f = a[r * m + col] / d;
            if f != 0.0 {
                for c in col..m {
                    a[r * m + c] -= f * a[col * m + c];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for r in (0..m).rev() {
        let mut s = b[r];
        for c in r + 1..m {
            s -= a[r * m + c] * b[c];
        }
        b[r] = s / a[r * m + r];
        if !b[r].is_finite() {
            return false;
        }
    }
    true
}

/// Buffers of the column systems.
#[derive(Debug, Clone, Default)]
pub struct LineBuffers {
    a: Vec<f64>,
    b: Vec<f64>,
    /// Diagnostics (docs/physics.md, convergence): when set, [`newton_step`] also estimates
    /// the smallest singular value of every row-scaled column Jacobian (costly; tracing only).
    pub diagnose: bool,
    /// Pseudo-transient regularisation ρ ≥ 0 of the balance rows (0 = Newton): the diagonal
    /// ∂B/∂u (< 0) is scaled by 1 + ρ, i.e. the seal layer relaxes as ζ·u̇ = B with the
    /// Reynolds equation a constraint, pseudo-time step Δτ = ζ/(ρ·|∂B/∂u|).
    pub regularisation: f64,
    diag_a: Vec<f64>,
    /// The column matrix as a band (kl = 2, ku = 3 in the interleaved (p_j, u_j) order).
    band: Option<BandedLu>,
}

/// Band widths of a column system: row 2j (Reynolds) couples to 2j−2 … 2j+3, row 2j+1
/// (balance) to 2j−1 … 2j+3.
const KL: usize = 2;
const KU: usize = 3;

/// Solve the (row-scaled) dense column system `a x = b` in place by banded LU with partial
/// pivoting (LAPACK dgbtf2/dgbtrs, `numerics::banded`): O(m) instead of the O(m²) of the
/// dense elimination. The dense matrix is checked to be zero outside the band; if it is
/// not, the dense elimination is used. Returns false for a singular or non-finite system.
fn column_solve(a: &mut [f64], b: &mut [f64], m: usize, band: &mut Option<BandedLu>) -> bool {
    let outside = (0..m).any(|r| {
        let row = &a[r * m..r * m + m];
        let lo = r.saturating_sub(KL);
        let hi = (r + KU + 1).min(m);
        row[..lo].iter().chain(&row[hi..]).any(|&v| v != 0.0)
    });
    if outside {
        return dense_solve(a, b, m);
    }
    if band.as_ref().is_none_or(|lu| lu.n() != m) {
        *band = Some(BandedLu::new(m, KL, KU));
    }
    let Some(lu) = band.as_mut() else {
        return false;
    };
    lu.clear();
    for r in 0..m {
        for c in r.saturating_sub(KL)..(r + KU + 1).min(m) {
            let v = a[r * m + c];
            if v != 0.0 && lu.add(r, c, v).is_err() {
                return false;
            }
        }
    }
    lu.factor().is_ok() && lu.solve(b).is_ok() && b.iter().all(|v| v.is_finite())
}

/// Residual norms of the iterate at which a Newton step was computed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Residuals {
    /// Largest |Reynolds residual| (flow units) over the non-cavitated cells.
    pub reynolds_max: f64,
    /// Largest |balance residual| [Pa].
    pub balance_max: f64,
    /// Merit function ½Σ(φ_k² + B_k²) [Pa²]: φ_k = min(p_k − p_cav, −F_k/d_k) is the
    /// natural (min) complementarity function of the cavitation condition with the Reynolds
    /// residual F_k scaled to pressure by its diagonal d_k, B_k the balance residual (eq. 20).
    pub merit: f64,
    /// sign · log10|det| of the row-scaled column Jacobian with the smallest |det| (rows
    /// scaled to unit largest entry), only when [`LineBuffers::diagnose`] is set, else 0.
    pub min_singular: f64,
}

/// log10|det a| with its sign (LU with partial pivoting of a copy in `work`): along a
/// solution branch the determinant changes sign at a fold (a simple limit point).
fn log_det(a: &[f64], m: usize, work: &mut Vec<f64>) -> (f64, f64) {
    work.clear();
    work.extend_from_slice(a);
    let (mut lg, mut sign) = (0.0f64, 1.0f64);
    for col in 0..m {
        let mut piv = col;
        for r in col + 1..m {
            if work[r * m + col].abs() > work[piv * m + col].abs() {
                piv = r;
            }
        }
        let d = work[piv * m + col];
        if d == 0.0 || !d.is_finite() {
            return (f64::NEG_INFINITY, 0.0);
        }
        if piv != col {
            for c in 0..m {
                work.swap(col * m + c, piv * m + c);
            }
            sign = -sign;
        }
        sign *= d.signum();
        lg += d.abs().log10();
        for r in col + 1..m {
            let f = work[r * m + col] / d;
            for c in col..m {
                work[r * m + c] -= f * work[col * m + c];
            }
        }
    }
    (lg, sign)
}

/// Compute the semi-smooth Newton step (δp, δu) for all cells of the complementarity system
/// `min(p − p_cav, −F/d) = 0`, `B = 0`; returns the residuals of the iterate, or None if a
/// column system is singular.
pub fn newton_step(
    s: &LineNewton,
    buf: &mut LineBuffers,
    dp: &mut [f64],
    du: &mut [f64],
) -> Option<Residuals> {
    let (nx, ny) = (s.nx, s.ny);
    let m = 2 * ny;
    buf.a.resize(m * m, 0.0);
    buf.b.resize(m, 0.0);
    let (idx2, idy2) = (1.0 / (s.dx * s.dx), 1.0 / (s.dy * s.dy));
    let xon = if nx > 1 { 1.0 } else { 0.0 };
    let r = s.reyn;
    let dflow = |k: usize| 3.0 * r.rho[k] * s.gap[k] * s.gap[k] * s.dgap[k] / (12.0 * r.eta[k]);
    // ∂(ρg³/12η)/∂p = flow·(ρ'/ρ − α) (η = η0·exp(αp), eq. 5).
    let dflow_p = |k: usize| r.flow[k] * (s.drho[k] / r.rho[k] - s.alpha);
    let (mut fmax, mut bmax, mut merit): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut min_sing = f64::INFINITY;
    let ptc = 1.0 + buf.regularisation.max(0.0);
    for i in 0..nx {
        buf.a.fill(0.0);
        let a = &mut buf.a;
        let b = &mut buf.b;
        let ie = (i + 1) % nx;
        let iw = (i + nx - 1) % nx;
        for j in 0..ny {
            let k = j * nx + i;
            let (e, w) = (j * nx + ie, j * nx + iw);
            let (rp, ru) = (2 * j, 2 * j + 1);
            let top = j + 1 == ny;
            let bot = j == 0;
            // ---- Reynolds row ----
            let kn = r.ky[k + nx];
            let ks = r.ky[k];
            let (an, asf) = (if top { 2.0 } else { 1.0 }, if bot { 2.0 } else { 1.0 });
            let pn = if top { s.p_high } else { s.p[k + nx] };
            let ps = if bot { s.p_low } else { s.p[k - nx] };
            let fx = xon * (r.kx[k] * (s.p[e] - s.p[k]) - r.kx[w] * (s.p[k] - s.p[w])) * idx2;
            let fy = (an * kn * (pn - s.p[k]) - asf * ks * (s.p[k] - ps)) * idy2;
            let f = fx + fy - r.rhs[k];
            let diag = xon * (r.kx[k] + r.kx[w]) * idx2 + (an * kn + asf * ks) * idy2;
            let fs = if diag > 0.0 { f / diag } else { 0.0 };
            let gap_cav = s.p[k] - s.p_cav;
            if gap_cav < -fs {
                // Cavitated (active) cell: the min function is p − p_cav.
                merit += 0.5 * gap_cav * gap_cav;
                a[rp * m + rp] = 1.0;
                b[rp] = -gap_cav;
            } else {
                merit += 0.5 * fs * fs;
                fmax = fmax.max(f.abs());
                b[rp] = -f;
                a[rp * m + rp] = -diag;
                if !top {
                    a[rp * m + 2 * (j + 1)] = kn * idy2;
                }
                if !bot {
                    a[rp * m + 2 * (j - 1)] = ks * idy2;
                }
                // d/dh_j through the cell's own flow coefficient and the source.
                let dfj = dflow(k);
                let dkn = if top { 1.0 } else { 0.5 };
                let dks = if bot { 1.0 } else { 0.5 };
                let flux_own = xon * 0.5 * ((s.p[e] - s.p[k]) - (s.p[k] - s.p[w])) * idx2
                    + (an * dkn * (pn - s.p[k]) - asf * dks * (s.p[k] - ps)) * idy2;
                let mut dj = dfj * flux_own;
                // rhs_j = (V/2)(ρh_n − ρh_s)/dy with face averages (own-cell terms cancel
                // inside; at the edges the boundary face takes the cell value).
                let mut drhs_j = 0.0;
                if bot {
                    drhs_j -= 0.5;
                }
                if top {
                    drhs_j += 0.5;
                }
                let src = 0.5 * s.v_paper * drhs_j / s.dy;
                dj -= src * r.rho[k] * s.dgap[k];
                a[rp * m + ru] = dj;
                // ∂/∂p_j through ρ(p), η(p) of the own cell (flow and source).
                a[rp * m + rp] += dflow_p(k) * flux_own - src * s.drho[k] * s.gap[k];
                if !top {
                    let kk = k + nx;
                    let flux = 0.5 * (s.p[kk] - s.p[k]) * idy2;
                    let srck = 0.5 * s.v_paper * 0.5 / s.dy;
                    a[rp * m + 2 * (j + 1) + 1] = dflow(kk) * flux - srck * r.rho[kk] * s.dgap[kk];
                    a[rp * m + 2 * (j + 1)] += dflow_p(kk) * flux - srck * s.drho[kk] * s.gap[kk];
                }
                if !bot {
                    let kk = k - nx;
                    let flux = -0.5 * (s.p[k] - s.p[kk]) * idy2;
                    let srck = -0.5 * s.v_paper * 0.5 / s.dy;
                    a[rp * m + 2 * (j - 1) + 1] = dflow(kk) * flux - srck * r.rho[kk] * s.dgap[kk];
                    a[rp * m + 2 * (j - 1)] += dflow_p(kk) * flux - srck * s.drho[kk] * s.gap[kk];
                }
            }
            // ---- balance row (eq. 20): k_l ∇²u − q + p + p_c = 0 ----
            let (bn, bs) = (if top { 2.0 } else { 1.0 }, if bot { 2.0 } else { 1.0 });
            let un = if top { 0.0 } else { s.u[k + nx] };
            let us = if bot { 0.0 } else { s.u[k - nx] };
            let lap = xon * (s.u[e] - 2.0 * s.u[k] + s.u[w]) * idx2
                + (bn * (un - s.u[k]) - bs * (s.u[k] - us)) * idy2;
            let res = s.k_layer * lap - s.q[k] + s.p[k] + s.pc[k];
            bmax = bmax.max(res.abs());
            merit += 0.5 * res * res;
            b[ru] = -res;
            a[ru * m + ru] = (s.k_layer * (-xon * 2.0 * idx2 - (bn + bs) * idy2) - s.c[k]) * ptc;
            a[ru * m + rp] = 1.0;
            if !top {
                a[ru * m + 2 * (j + 1) + 1] = s.k_layer * idy2;
            }
            if !bot {
                a[ru * m + 2 * (j - 1) + 1] = s.k_layer * idy2;
            }
        }
        // Row scaling: each row by its diagonal magnitude (conditioning of mixed units).
        for row in 0..m {
            let d = a[row * m..row * m + m]
                .iter()
                .fold(0.0f64, |x, v| x.max(v.abs()));
            if d > 0.0 {
                for c in 0..m {
                    a[row * m + c] /= d;
                }
                b[row] /= d;
            }
        }
        if buf.diagnose {
            let (lg, sg) = log_det(a, m, &mut buf.diag_a);
            if lg < min_sing.abs() {
                min_sing = sg * lg;
            }
        }
        let (a, b) = (&mut buf.a, &mut buf.b);
        if !column_solve(a, b, m, &mut buf.band) {
            return None;
        }
        for j in 0..ny {
            let k = j * nx + i;
            dp[k] = b[2 * j];
            du[k] = b[2 * j + 1];
        }
    }
    Some(Residuals {
        reynolds_max: fmax,
        balance_max: bmax,
        merit,
        min_singular: if buf.diagnose { min_sing } else { 0.0 },
    })
}
