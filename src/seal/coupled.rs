//! The coupled film problem of one solve as a [`newton::System`] ([`CoupledFilm`]), and its
//! solve by globalised Newton with pseudo-transient continuation ([`solve_coupled`]).
//!
//! The coupled system (docs/physics.md, "Coupled solve"): its direction is the semi-smooth
//! Newton step of [`super::linenewton`] (exact in y, x neighbours lagged; exact for the
//! one-column solve), its lagged part the piston deformation; [`newton::solve`] globalises it
//! (Armijo line search on ½‖(φ, B)‖², pseudo-transient continuation where that finds no
//! descent). Converged when the undamped Newton step is below `tolerance` (ε_h) in film (σ)
//! and in pressure (relative). `ReferenceSor` in addition re-solves the Reynolds pressure by
//! the paper's projected point SOR (β_h = 1.59) at every evaluated film.

use crate::numerics::newton;
use crate::numerics::sor::{self, SorParams};

use super::elastic::PistonKernel;
use super::linenewton::{self, LineNewton};
use super::setup::Setup;
use super::trace::trace_level;
use super::workspace::Workspace;
use super::{SealParams, SolveError, SolverKind, contact, film, fluid};

/// The converged iteration, as the solution reports it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Outcome {
    pub(super) iterations: u32,
    pub(super) residual: f64,
    pub(super) reynolds_sweeps: u64,
    pub(super) deflection_sweeps: u64,
}

/// The coupled film problem — Reynolds with the cavitation complementarity (eqs. 3–5, 29,
/// with the time term for a time step), the seal layer eq. 20 and GW (eqs. 7–11) — as a
/// [`newton::System`]: the iterate is (u, p_f), the direction the block-line semi-smooth
/// Newton step of [`linenewton`], the lagged part the piston deformation w (eqs. 12–14,
/// ~1e-3 of the seal compliance). The PTC regularisation relaxes the seal layer as ζ·u̇ = B
/// (stable: ∂B/∂u < 0), so from the ghost of a fold (docs/physics.md) it walks towards a
/// stable solution instead of stalling.
struct CoupledFilm<'a> {
    params: &'a SealParams,
    su: &'a Setup,
    ws: &'a mut Workspace,
    kernel: &'a PistonKernel,
    /// The reference solver re-solves the Reynolds pressure by the paper's projected point
    /// SOR (β_h) at every evaluated film, with these settings; its sweeps are counted.
    reference_sor: bool,
    sor: SorParams,
    sor_sweeps: u64,
    /// Residuals of the last evaluation (tracing).
    last: linenewton::Residuals,
    tracing: bool,
}

/// The paper's point-SOR settings for the Reynolds equation (β_h, linear tolerance).
pub(super) fn reynolds_sor(params: &SealParams, su: &Setup) -> SorParams {
    SorParams {
        omega: params.reynolds_sor_factor,
        tolerance: params.linear_tolerance,
        abs_floor: su.pscale,
        max_sweeps: params.linear_max_sweeps as usize,
        lower_bound: su.p_cav,
    }
}

impl CoupledFilm<'_> {
    /// The film-dependent fields of every cell at the current iterate (GW pressure and
    /// stiffness, the flow gap, dρ/dp; the stored gap for the time term).
    fn cell_fields(&mut self) {
        let (su, ws) = (self.su, &mut *self.ws);
        for k in 0..su.n {
            let t = su.film_ratio(ws, k);
            ws.t[k] = t;
            (ws.pc[k], ws.c[k]) = su.asp.pressure_and_stiffness(t);
            let stored = contact::gap_and_open_fraction(su.sigma, t);
            (ws.gap[k], ws.dgap[k]) =
                film::flow_gap_with(su.sigma, t, su.floor, su.flow_model, || stored);
            ws.drho[k] = fluid::density_derivative(self.params, ws.pf[k]);
            if su.inv_dt > 0.0 {
                (ws.gs[k], ws.dgs[k]) = stored;
            }
        }
    }

    /// The reference solver's pressure: the projected point-SOR solution of the Reynolds
    /// equation at the current film, with ρ(p), η(p) then re-evaluated at it (so the Newton
    /// step sees the true residual, not that of coefficients lagged at the pre-SOR pressure).
    fn reference_pressure(&mut self) -> Option<()> {
        let (su, ws) = (self.su, &mut *self.ws);
        let prob = ws.reyn.problem(su.nx, su.ny, su.dx, su.dy, su.p_cyl);
        let info = sor::solve(&prob, &mut ws.pf, &self.sor).ok()?;
        self.sor_sweeps += info.iterations as u64;
        for k in 0..su.n {
            ws.drho[k] = fluid::density_derivative(self.params, ws.pf[k]);
        }
        ws.reyn.assemble(
            self.params,
            su.nx,
            su.ny,
            su.dy,
            su.eta0,
            su.v,
            &ws.gap,
            &ws.pf,
        );
        Some(())
    }
}

impl newton::System for CoupledFilm<'_> {
    fn evaluate(&mut self) -> Option<f64> {
        self.cell_fields();
        let (su, params) = (self.su, self.params);
        self.ws.reyn.assemble(
            params,
            su.nx,
            su.ny,
            su.dy,
            su.eta0,
            su.v,
            &self.ws.gap,
            &self.ws.pf,
        );
        if self.reference_sor {
            self.reference_pressure()?;
        }
        let ws = &mut *self.ws;
        let r = linenewton::newton_step(
            &LineNewton {
                nx: su.nx,
                ny: su.ny,
                dx: su.dx,
                dy: su.dy,
                p_low: 0.0,
                p_high: su.p_cyl,
                v_paper: su.v,
                k_layer: su.k_layer,
                reyn: &ws.reyn,
                gap: &ws.gap,
                dgap: &ws.dgap,
                p: &ws.pf,
                u: &ws.u,
                q: &ws.q,
                pc: &ws.pc,
                c: &ws.c,
                drho: &ws.drho,
                alpha: params.pressure_viscosity_coefficient_per_pa,
                p_cav: su.p_cav,
                inv_dt: su.inv_dt,
                mass_old: &ws.mass_old,
                store: &ws.gs,
                dstore: &ws.dgs,
            },
            &mut ws.lines,
            &mut ws.dpv,
            &mut ws.du,
        )
        .filter(|r| r.merit.is_finite())?;
        self.last = r;
        Some(r.merit)
    }

    fn step_size(&self) -> Option<newton::StepSize> {
        let (su, ws) = (self.su, &*self.ws);
        let max_du = ws.du.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let max_dp = ws.dpv.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        if !(max_du.is_finite() && max_dp.is_finite()) {
            return None;
        }
        Some(newton::StepSize {
            // The film in σ (ε_h, the paper's measure) and the pressure relative to its scale.
            norm: max_du / su.sigma,
            secondary_norm: max_dp / su.pscale,
            // GW is exponential in the film: one σ of film at most per step.
            trust: (su.sigma / max_du.max(1e-300))
                .min(0.5 * su.pscale / max_dp.max(1e-300))
                .min(1.0),
        })
    }

    fn save(&mut self) {
        let ws = &mut *self.ws;
        ws.u_save.copy_from_slice(&ws.u);
        ws.p_save.copy_from_slice(&ws.pf);
        ws.du_save.copy_from_slice(&ws.du);
        ws.dp_save.copy_from_slice(&ws.dpv);
    }

    fn set_trial(&mut self, s: f64) {
        let (p_cav, ws) = (self.su.p_cav, &mut *self.ws);
        for k in 0..self.su.n {
            ws.u[k] = ws.u_save[k] + s * ws.du_save[k];
            ws.pf[k] = (ws.p_save[k] + s * ws.dp_save[k]).max(p_cav);
        }
    }

    fn restore(&mut self) {
        let ws = &mut *self.ws;
        ws.u.copy_from_slice(&ws.u_save);
        ws.pf.copy_from_slice(&ws.p_save);
    }

    fn set_regularisation(&mut self, rho: f64) {
        self.ws.lines.regularisation = rho;
    }

    /// The piston deformation relative to the installed state (eqs. 12–14, 28) under the
    /// contact load p_f + p_c − p_sc of the last evaluation.
    fn update_lagged(&mut self) {
        let ws = &mut *self.ws;
        for k in 0..self.su.n {
            ws.tmp[k] = ws.pf[k] + ws.pc[k] - ws.q[k];
        }
        self.kernel.apply(&ws.tmp, &mut ws.w);
    }

    /// The fast solver's trial with the piston deformation already updated from it. Not for
    /// the reference solver: it re-solves the pressure inside `evaluate`, so its piston load
    /// must follow that.
    fn lagged_trial(&mut self, s: f64) -> bool {
        if self.reference_sor {
            return false;
        }
        let (su, ws) = (self.su, &mut *self.ws);
        for k in 0..su.n {
            ws.u[k] = ws.u_save[k] + s * ws.du_save[k];
            ws.pf[k] = (ws.p_save[k] + s * ws.dp_save[k]).max(su.p_cav);
            // p_c at the trial exactly as `evaluate` computes it (the piston load).
            let t = su.film_ratio(ws, k);
            ws.tmp[k] = ws.pf[k] + su.asp.pressure(t) - ws.q[k];
        }
        ws.w_save.copy_from_slice(&ws.w);
        self.kernel.apply(&ws.tmp, &mut ws.w);
        true
    }

    fn undo_lagged_trial(&mut self) {
        let ws = &mut *self.ws;
        ws.w.copy_from_slice(&ws.w_save);
    }

    fn observe(&mut self, it: &newton::Iteration) {
        if !self.tracing {
            return;
        }
        let r = &self.last;
        if it.lagged_trial {
            eprintln!(
                "it {}: step {:.3e} (fast path) film change {:.3e} sigma, dp {:.3e}, merit {:.3e}",
                it.iteration, it.step, it.norm, it.secondary_norm, it.merit
            );
        } else {
            eprintln!(
                "it {}: step {:.3e} film change {:.3e} sigma, dp {:.3e}, merit {:.3e}, F {:.2e} B {:.2e} ptc {:.2e} det {:.3e}",
                it.iteration,
                it.step,
                it.norm,
                it.secondary_norm,
                it.merit,
                r.reynolds_max,
                r.balance_max,
                it.regularisation,
                r.min_singular
            );
        }
    }
}

/// Factor on ε_h below which an implicit time step accepts its start (see `solve_coupled`).
pub const START_TOLERANCE_FACTOR: f64 = 1e-3;

/// The coupled film problem by globalised Newton with PTC ([`newton::solve`], settings from
/// the seal's parameters: ε_h, the iteration cap, the film relaxation of eq. 36).
pub(super) fn solve_coupled(
    params: &SealParams,
    su: &Setup,
    ws: &mut Workspace,
    kernel: &PistonKernel,
) -> Result<Outcome, SolveError> {
    ws.lines.diagnose = trace_level() == 2;
    let mut sys = CoupledFilm {
        params,
        su,
        ws,
        kernel,
        reference_sor: params.solver_kind() == SolverKind::ReferenceSor,
        sor: reynolds_sor(params, su),
        sor_sweeps: 0,
        last: linenewton::Residuals::default(),
        tracing: trace_level() > 0,
    };
    // A time step's own change can be smaller than ε_h·σ: a step that stopped at ε_h before
    // moving would return its start, and the film would freeze short of its steady state (at
    // 10 mm/s, 2 MPa, 23 °C an FMU sliding at 1 ms steps stopped at −74.15 N against the
    // steady −72.20 N). A time step accepts its start only within ε_h·START_TOLERANCE_FACTOR
    // (a held film costs one evaluation); otherwise it takes at least one Newton step, after
    // which what is left is of the order of its square (tests/seal_transient.rs).
    let np = newton::Params {
        tolerance: params.tolerance,
        start_tolerance: if su.inv_dt > 0.0 {
            params.tolerance * START_TOLERANCE_FACTOR
        } else {
            params.tolerance
        },
        max_iterations: params.max_iterations as u32,
        damping: params.film_relaxation,
        ..newton::Params::default()
    };
    let info = newton::solve(&mut sys, &np).map_err(|e| SolveError::NotConverged {
        iterations: e.iterations,
        residual: e.residual,
    })?;
    Ok(Outcome {
        iterations: info.iterations,
        residual: info.residual,
        reynolds_sweeps: sys.sor_sweeps,
        deflection_sweeps: info.lagged_updates as u64,
    })
}
