//! What a solve is about, fixed before it iterates ([`Setup`]), and the fields it starts
//! from: the static contact (eqs. 19, 33–34), the roughness (eq. 6), the axisymmetric
//! reduction to one column when every input is x-invariant, the piston kernel (eqs. 12–14),
//! the installed separation and the start (cold, warm or eq. 24), and the previous time level
//! of a time step.

use super::contact::Asperity;
use super::elastic::PistonKernel;
use super::request::{SolveRequest, Start, TimeStep};
use super::solution::paper_velocity;
use super::static_pressure::{self, StaticContact};
use super::workspace::{KernelKey, Workspace, resize};
use super::{FlowModel, P_VACUUM_PA, SealParams, SolverKind, film, fluid};

/// What one solve is about, fixed before it iterates: the solve's grid (one column in the
/// axisymmetric reduction), the inputs in the paper's convention and the material constants.
#[derive(Debug, Clone, Copy)]
pub(super) struct Setup {
    /// The solve's grid: `nx` columns (1 when reduced) of the full `nx_full`, `ny` rows,
    /// `n = nx·ny` cells of `dx × dy` (in the reduced solve dx = π·D, the full circumference,
    /// so cell areas and the integrals are those of the full band).
    pub(super) nx: usize,
    pub(super) ny: usize,
    pub(super) nx_full: usize,
    pub(super) n: usize,
    pub(super) dx: f64,
    pub(super) dy: f64,
    /// Cylinder pressure (fluid side) [Pa] and the paper's V [m/s].
    pub(super) p_cyl: f64,
    pub(super) v: f64,
    /// Static contact (eqs. 19, 33, 34): contact width W_c, seal modulus E(T), whether E was
    /// clamped to its fit range.
    pub(super) wc: f64,
    pub(super) e_seal: f64,
    pub(super) t_clamped: bool,
    /// Composite roughness σ, the GW asperity model (eqs. 7–11), η0(T), the seal layer
    /// stiffness G·b (eq. 20), the flow-gap floor and the cavitation pressure.
    pub(super) sigma: f64,
    pub(super) asp: Asperity,
    pub(super) eta0: f64,
    pub(super) k_layer: f64,
    pub(super) floor: f64,
    /// How the flow gap follows from the rough gap (`flow_model`).
    pub(super) flow_model: FlowModel,
    pub(super) p_cav: f64,
    /// Pressure scale of the convergence test (relative pressure change).
    pub(super) pscale: f64,
    /// 1/Δt of the implicit time step (0 = the steady equations).
    pub(super) inv_dt: f64,
}

impl Setup {
    /// Cell (i, j) of the full grid for cell (i, j) of the solve's grid.
    pub(super) fn full(&self, i: usize, j: usize) -> usize {
        j * self.nx_full + i
    }
    /// Mean-plane separation of cell k over σ (eq. 28 with eq. 6's δ, module docs).
    pub(super) fn film_ratio(&self, ws: &Workspace, k: usize) -> f64 {
        (ws.h_ref[k] + ws.u[k] + ws.w[k] + ws.offset[k]) / self.sigma
    }
}

/// The static contact, the roughness, the solve's grid and the piston kernel for this input
/// (each rebuilt in the workspace only when what it depends on changed).
pub(super) fn setup(req: &SolveRequest, ws: &mut Workspace, kernel: &mut PistonKernel) -> Setup {
    let (params, input, wear) = (req.params, &req.input, req.wear_m);
    let (nx_full, ny) = (params.nx(), params.ny());
    // Below the cavitation pressure the fluid side is at it.
    let p_cyl = input.pressure_pa.max(P_VACUUM_PA);
    // Static contact (eq. 19, 33, 34) into the workspace's buffers.
    let stat = ws.stat.get_or_insert_with(StaticContact::default);
    static_pressure::static_contact_into(
        params,
        p_cyl,
        input.temperature_c,
        ny,
        stat,
        &mut ws.stat_edge,
    );
    let (wc, e_seal, u_rod, t_clamped) = (
        stat.contact_width_m,
        stat.seal_modulus_pa,
        stat.piston_expansion_m,
        stat.temperature_clamped,
    );
    let p_sc_max = stat.profile_pa.iter().cloned().fold(0.0, f64::max);
    let dx_full = std::f64::consts::PI * params.piston_diameter_m / nx_full as f64;
    let dy = wc / ny as f64;
    ensure_roughness(params, (nx_full, ny), ws);
    let reduce = nx_full > 1
        && params.solver_kind() == SolverKind::Fast
        && ws.rough_x_invariant
        && wear.is_none_or(|w| x_invariant(w, nx_full));
    ws.reduced = reduce;
    let (nx, dx) = if reduce {
        (1, dx_full * nx_full as f64)
    } else {
        (nx_full, dx_full)
    };
    ensure_kernel(params, (nx, nx_full, ny, dx_full, dy), ws, kernel);
    let sigma = params.composite_roughness_m();
    let e_comp = Asperity::composite_modulus_pa(
        params.piston_youngs_modulus_pa,
        params.piston_poisson_ratio,
        e_seal,
        params.seal_poisson_ratio,
    );
    let asp = Asperity::new(
        params.asperity_density_radius_roughness,
        e_comp,
        sigma,
        params.asperity_radius_m,
    );
    let g_seal = static_pressure::seal_shear_modulus_pa(params, e_seal);
    Setup {
        nx,
        ny,
        nx_full,
        n: nx * ny,
        dx,
        dy,
        p_cyl,
        v: paper_velocity(input.velocity_mps),
        wc,
        e_seal,
        t_clamped,
        sigma,
        asp,
        eta0: fluid::viscosity0_pas(params, input.temperature_c),
        // Eq. 20's layer thickness b + ū_rod − u − S − h: the µm terms are dropped against b.
        k_layer: g_seal * (params.radial_section_m() + u_rod),
        floor: params.film_gap_floor_ratio * sigma,
        flow_model: params.flow_model(),
        p_cav: params.cavitation_pressure_pa,
        pscale: p_cyl.abs().max(p_sc_max).max(1.0),
        inv_dt: 0.0,
    }
}

/// The roughness realisation (eq. 6) and whether it is x-invariant: they depend on the
/// parameters and the grid only.
fn ensure_roughness(params: &SealParams, (nx_full, ny): (usize, usize), ws: &mut Workspace) {
    let n = nx_full * ny;
    let rough_key = (
        params.roughness_seed,
        params.roughness_realisation_scale,
        params.seal_roughness_m,
        params.piston_roughness_m,
        n,
    );
    if ws.rough_key != Some(rough_key) {
        ws.rough = film::roughness_realisation(params, n);
        ws.rough_x_invariant = x_invariant(&ws.rough, nx_full);
        ws.rough_key = Some(rough_key);
    }
}

/// Axisymmetric reduction: if the film offset (roughness + wear) is the same in every column,
/// every input of the discrete 2-D problem is x-invariant, so is its solution, and it is the
/// solution of the one-column problem with the x terms dropped and the piston kernel summed
/// over the periodic row (PistonKernel::reduced: the full grid's x-uniform kernel, to
/// rounding). Detected exactly (equal columns of the row-major `field`, rows of `nx_full`);
/// else the solve is 2-D.
fn x_invariant(field: &[f64], nx_full: usize) -> bool {
    // A fold without early exit: it vectorises, and a solve asks it of the wear every time.
    field.chunks_exact(nx_full).all(|row| {
        let v0 = row[0];
        row.iter().fold(true, |same, &v| same & (v == v0))
    })
}

/// The piston influence kernel (eqs. 12–14) for this cell size, rebuilt in place only when
/// the contact width (so dy) or the grid changed.
fn ensure_kernel(
    params: &SealParams,
    (nx, nx_full, ny, dx_full, dy): (usize, usize, usize, f64, f64),
    ws: &mut Workspace,
    kernel: &mut PistonKernel,
) {
    let (e, nu) = (params.piston_youngs_modulus_pa, params.piston_poisson_ratio);
    let key: KernelKey = (nx, nx_full, ny, dx_full, dy, e, nu);
    if ws.kernel_key != Some(key) {
        kernel.rebuild(nx, nx_full, ny, dx_full, dy, e, nu);
        ws.kernel_key = Some(key);
    }
}

/// The fields at the start of the iteration: static pressure and installed separation per
/// cell, the film offset, and (unless warm) u = 0 with a linear fluid pressure (eq. 23's
/// state); the reference solver starts its film from eq. 24.
pub(super) fn init_fields(req: &SolveRequest, su: &Setup, ws: &mut Workspace) {
    let (params, wear) = (req.params, req.wear_m);
    let (nx, ny, n, sigma) = (su.nx, su.ny, su.n, su.sigma);
    let warm = req.start == Start::Warm
        && ws.u.len() == n
        && ws.pf.len() == n
        && ws.w.len() == n
        && ws
            .u
            .iter()
            .chain(&ws.pf)
            .chain(&ws.w)
            .all(|x| x.is_finite());
    if !warm {
        for v in [&mut ws.u, &mut ws.pf, &mut ws.w] {
            resize(v, n);
        }
    }
    for v in [
        &mut ws.q,
        &mut ws.h_ref,
        &mut ws.offset,
        &mut ws.du,
        &mut ws.t,
        &mut ws.gap,
        &mut ws.pf_new,
        &mut ws.pc,
        &mut ws.c,
        &mut ws.tmp,
        &mut ws.eta,
        &mut ws.dgap,
        &mut ws.dpv,
        &mut ws.drho,
        &mut ws.u_save,
        &mut ws.p_save,
        &mut ws.du_save,
        &mut ws.dp_save,
        &mut ws.w_save,
    ] {
        resize(v, n);
    }
    let profile = match ws.stat.as_ref() {
        Some(st) => &st.profile_pa,
        None => &ws.stat_edge, // unreachable: filled by `setup`
    };
    for (j, &q) in profile.iter().enumerate().take(ny) {
        // p_sc varies only across the width: one GW inversion per row (h_ref, module docs).
        let h_ref = sigma * su.asp.invert(q);
        for i in 0..nx {
            let k = j * nx + i;
            // Column 0 stands for all in the reduced solve.
            let kf = su.full(i, j);
            ws.q[k] = q;
            ws.h_ref[k] = h_ref;
            ws.offset[k] = ws.rough[kf] + wear.map_or(0.0, |w| w[kf]);
            if !warm {
                ws.pf[k] = su.p_cyl * (j as f64 + 0.5) / ny as f64;
            }
        }
    }
    if params.solver_kind() == SolverKind::ReferenceSor && !warm {
        for k in 0..n {
            let i = film::eq24_index(ws.q[k], su.e_seal, params.seal_poisson_ratio, sigma);
            if let Ok(hs) = film::initial_film_ratio(i) {
                ws.u[k] = (hs * sigma - ws.h_ref[k]).clamp(-10.0 * sigma, 10.0 * sigma);
            }
        }
    }
}

/// The previous time level on the solve's grid (column 0 stands for all in the reduced
/// solve: its inputs are x-invariant, so is the state it continues), and the Newton start at
/// the old separation (the film cannot jump in a short step). Returns 1/Δt (0 = steady).
pub(super) fn load_time_level(su: &Setup, time: Option<TimeStep>, ws: &mut Workspace) -> f64 {
    match time {
        Some(ts) => {
            for v in [&mut ws.mass_old, &mut ws.gs, &mut ws.dgs] {
                resize(v, su.n);
            }
            for j in 0..su.ny {
                for i in 0..su.nx {
                    let (k, kf) = (j * su.nx + i, su.full(i, j));
                    ws.mass_old[k] = ts.mass_old_kg_m2[kf];
                    ws.u[k] = ts.separation_old_m[kf] - ws.h_ref[k] - ws.w[k] - ws.offset[k];
                }
            }
            1.0 / ts.dt_s
        }
        None => {
            ws.mass_old.clear();
            0.0
        }
    }
}
