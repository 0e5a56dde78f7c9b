//! The solution of a converged solve: friction (eqs. 31–32), loads, film ratios, and the
//! fields on the full grid (a one-column solve broadcast to every column), written into the
//! workspace's solution buffers (no allocation once sized). No NaN or infinity leaves here.

use super::coupled::Outcome;
use super::friction::{self, FrictionFields};
use super::setup::Setup;
use super::solution::{ContactSolution, api_force};
use super::workspace::Workspace;
use super::{SealParams, SolveError, film, fluid};

/// The solution from the converged fields: friction (eqs. 31–32), loads, film ratios, and
/// the fields (a one-column solve broadcast to the full grid), into the workspace's
/// solution buffers (no allocation once sized).
pub(super) fn write_solution(
    params: &SealParams,
    su: &Setup,
    out: &Outcome,
    ws: &mut Workspace,
) -> Result<ContactSolution, SolveError> {
    let (nx, ny, n, sigma) = (su.nx, su.ny, su.n, su.sigma);
    for k in 0..n {
        let t = su.film_ratio(ws, k);
        ws.t[k] = t;
        ws.pc[k] = su.asp.pressure(t);
        ws.gap[k] = film::flow_gap(sigma, t, su.floor, su.flow_model).0;
        ws.eta[k] = fluid::viscosity_pas(params, su.eta0, ws.pf[k]);
    }
    let fr = friction::integrate(
        &FrictionFields {
            nx,
            ny,
            dx: su.dx,
            dy: su.dy,
            t: &ws.t,
            gap: &ws.gap,
            p_f: &ws.pf,
            p_low: 0.0,
            p_high: su.p_cyl,
            p_c: &ws.pc,
            eta: &ws.eta,
        },
        su.v,
        params.dry_friction_coefficient,
    );
    let da = su.dx * su.dy;
    let sum = |x: &[f64]| x.iter().sum::<f64>() * da;
    let (fc_load, ff_load, fsc) = (sum(&ws.pc), sum(&ws.pf), sum(&ws.q));
    let (mut lam_min, mut lam_sum) = (f64::INFINITY, 0.0);
    for g in &ws.gap {
        let lam = g / sigma;
        lam_min = lam_min.min(lam);
        lam_sum += lam;
    }
    let viscous = api_force(fr.couette_n + fr.poiseuille_n);
    let asperity = api_force(fr.asperity_n);
    // At rest the direction is undefined: the breakaway magnitude (eq. 32 at its limit).
    let friction = if su.v == 0.0 {
        fr.breakaway_n + viscous
    } else {
        viscous + asperity
    };
    let sol = &mut ws.sol;
    sol.friction_n = friction;
    sol.friction_viscous_n = viscous;
    sol.friction_poiseuille_n = api_force(fr.poiseuille_n);
    sol.friction_asperity_n = asperity;
    sol.breakaway_friction_n = fr.breakaway_n;
    sol.static_contact_force_n = fsc;
    sol.asperity_load_n = fc_load;
    sol.fluid_load_n = ff_load;
    sol.film_ratio_min = lam_min;
    sol.film_ratio_mean = lam_sum / n as f64;
    sol.asperity_load_share = if fc_load + ff_load > 0.0 {
        fc_load / (fc_load + ff_load.max(0.0))
    } else {
        0.0
    };
    sol.contact_width_m = su.wc;
    sol.iterations = out.iterations;
    sol.residual = out.residual;
    sol.converged = true;
    sol.reynolds_sweeps = out.reynolds_sweeps;
    sol.deflection_sweeps = out.deflection_sweeps;
    sol.temperature_clamped = su.t_clamped;
    sol.continuation_steps = 0;
    sol.nx = su.nx_full;
    sol.ny = ny;
    // The solve grid's fields are checked before they are broadcast (the same values, nx_full
    // times fewer of them).
    check_finite(&ws.sol, &[&ws.pf, &ws.pc, &ws.gap], (&ws.t, sigma))?;
    broadcast_fields(su, ws);
    Ok(std::mem::take(&mut ws.sol))
}

/// The solve's fields into the solution's (full-grid) buffers: a one-column solve is
/// broadcast to every column.
fn broadcast_fields(su: &Setup, ws: &mut Workspace) {
    let (nx, ny, nx_full, sigma) = (su.nx, su.ny, su.nx_full, su.sigma);
    let sol = &mut ws.sol;
    let fill = |dst: &mut Vec<f64>, src: &[f64], scale: f64| {
        if nx == nx_full {
            dst.clear();
            dst.extend(src.iter().map(|v| v * scale));
        } else {
            // One-column solve: each row's value over the full circumference (every cell is
            // written below, so a buffer of the right length is not zeroed first).
            dst.resize(nx_full * ny, 0.0);
            for (row, v) in dst.chunks_exact_mut(nx_full).zip(src) {
                row.fill(v * scale);
            }
        }
    };
    fill(&mut sol.fluid_pressure_pa, &ws.pf, 1.0);
    fill(&mut sol.asperity_pressure_pa, &ws.pc, 1.0);
    fill(&mut sol.static_pressure_pa, &ws.q, 1.0);
    fill(&mut sol.separation_m, &ws.t, sigma);
    fill(&mut sol.film_m, &ws.gap, 1.0);
    fill(&mut sol.seal_deflection_m, &ws.u, 1.0);
    fill(&mut sol.piston_deflection_m, &ws.w, 1.0);
}

/// No NaN/inf may leave the solver: the scalars of `s`, the `fields` and the separation, the
/// film ratio times σ.
fn check_finite(
    s: &ContactSolution,
    fields: &[&[f64]],
    (ratio, sigma): (&[f64], f64),
) -> Result<(), SolveError> {
    let scalars = [
        s.friction_n,
        s.friction_viscous_n,
        s.friction_poiseuille_n,
        s.friction_asperity_n,
        s.breakaway_friction_n,
        s.static_contact_force_n,
        s.film_ratio_min,
        s.film_ratio_mean,
        s.asperity_load_share,
        s.contact_width_m,
        s.residual,
    ];
    if scalars.iter().all(|v| v.is_finite())
        && fields.iter().all(|f| f.iter().all(|v| v.is_finite()))
        && ratio.iter().all(|t| (t * sigma).is_finite())
    {
        Ok(())
    } else {
        Err(SolveError::NotConverged {
            iterations: s.iterations,
            residual: f64::NAN.max(f64::INFINITY),
        })
    }
}
