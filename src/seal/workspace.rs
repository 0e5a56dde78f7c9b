//! The buffers of the coupled solve, reused from solve to solve (no allocation once sized):
//! the fields of the iteration, the line-search copies, the previous time level, the data
//! cached per parameters and grid, and the solution buffers. Not part of any state, except
//! the warm start that [`Workspace::warm_state`] packs.

use super::elastic::PistonKernel;
use super::linenewton::LineBuffers;
use super::reynolds::ReynoldsSystem;
use super::solution::ContactSolution;
use super::static_pressure::StaticContact;

/// Reusable buffers of the solve (not part of any state).
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    pub(super) reyn: ReynoldsSystem,
    pub(super) q: Vec<f64>,
    pub(super) h_ref: Vec<f64>,
    pub(super) offset: Vec<f64>,
    pub(super) u: Vec<f64>,
    pub(super) du: Vec<f64>,
    pub(super) t: Vec<f64>,
    pub(super) gap: Vec<f64>,
    pub(super) pf: Vec<f64>,
    pub(super) pf_new: Vec<f64>,
    pub(super) pc: Vec<f64>,
    pub(super) c: Vec<f64>,
    pub(super) w: Vec<f64>,
    pub(super) tmp: Vec<f64>,
    pub(super) eta: Vec<f64>,
    pub(super) dgap: Vec<f64>,
    pub(super) dpv: Vec<f64>,
    pub(super) drho: Vec<f64>,
    // line search: the accepted iterate and its Newton direction
    pub(super) u_save: Vec<f64>,
    pub(super) p_save: Vec<f64>,
    pub(super) du_save: Vec<f64>,
    pub(super) dp_save: Vec<f64>,
    pub(super) w_save: Vec<f64>,
    // continuation: the last converged (u, p_f, w)
    pub(super) cont: Vec<f64>,
    // the previous time level's fluid content ρg_s on the solve's grid [kg/m²], and the
    // stored gap g_s = σF_1(−t) with its derivative at the iterate
    pub(super) mass_old: Vec<f64>,
    pub(super) gs: Vec<f64>,
    pub(super) dgs: Vec<f64>,
    pub(super) lines: LineBuffers,
    // Per-(params, grid, pressure, temperature) data, rebuilt in place (no allocation once
    // sized): the static contact, the piston kernel and what it was built for, the roughness
    // realisation and its key.
    pub(super) stat: Option<StaticContact>,
    pub(super) stat_edge: Vec<f64>,
    pub(super) kernel: Option<PistonKernel>,
    pub(super) kernel_key: Option<KernelKey>,
    pub(super) rough: Vec<f64>,
    pub(super) rough_key: Option<(f64, f64, f64, f64, usize)>,
    /// The roughness is the same in every column of each row (checked once per realisation).
    pub(super) rough_x_invariant: bool,
    /// The solution buffers: filled by the solve, swapped with the caller's in
    /// [`solve_contact_into`] (ping-pong, so neither side allocates after the first solves).
    pub(super) sol: ContactSolution,
    /// The last solve ran on one circumferential column (x-invariant inputs).
    pub(super) reduced: bool,
}

/// (columns applied, full grid columns, rows, dx, dy, E, ν) of the cached piston kernel.
pub(super) type KernelKey = (usize, usize, usize, f64, f64, f64, f64);

impl Workspace {
    /// The converged seal deflection u, fluid pressure p_f and piston deflection w of the last
    /// solve, packed as [u | p_f | w] (3·n values), for a warm start kept as state.
    pub fn warm_state(&self, out: &mut Vec<f64>) {
        // (n is the solve's cell count: nx·ny, or ny for a one-column axisymmetric solve)
        out.clear();
        out.extend_from_slice(&self.u);
        out.extend_from_slice(&self.pf);
        out.extend_from_slice(&self.w);
    }
    /// Load a warm state packed by [`Workspace::warm_state`]; false if it does not fit `n`
    /// cells (the solve itself falls back to cold if `n` is not its grid, e.g. a one-column
    /// state offered to a 2-D solve).
    pub fn load_warm_state(&mut self, s: &[f64], n: usize) -> bool {
        if n == 0 || s.len() != 3 * n {
            return false;
        }
        for (v, part) in [&mut self.u, &mut self.pf, &mut self.w]
            .into_iter()
            .zip(s.chunks_exact(n))
        {
            v.clear();
            v.extend_from_slice(part);
        }
        true
    }
}

impl Workspace {
    /// Whether the last solve ran on one column (x-invariant inputs, see `setup::setup`).
    pub fn last_solve_reduced(&self) -> bool {
        self.reduced
    }
}

pub(super) fn resize(v: &mut Vec<f64>, n: usize) {
    v.clear();
    v.resize(n, 0.0);
}
