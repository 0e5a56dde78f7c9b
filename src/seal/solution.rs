//! What a solve returns, and the sign convention: the one place that converts between the
//! API and the paper.
//!
//! At the API, velocity > 0 is extension (towards the disc) and forces > 0 push the piston
//! towards the disc. The paper's V (piston surface velocity along +y, from the air side
//! towards the fluid side) is positive on retraction: `V = −velocity` ([`paper_velocity`]); a
//! force along +y on the piston is a force away from the disc: `F_api = −F_y` ([`api_force`]).

/// The paper's V from the API velocity (the single conversion of velocities).
pub fn paper_velocity(velocity_mps: f64) -> f64 {
    -velocity_mps
}

/// API force (towards the disc) from a force along the paper's +y (the single conversion).
pub fn api_force(force_y_n: f64) -> f64 {
    -force_y_n
}

/// A converged point of the contact.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ContactSolution {
    /// Total friction on the piston \[N\], > 0 towards the disc (opposes the motion). At zero
    /// velocity the direction is undefined and the breakaway magnitude is reported.
    pub friction_n: f64,
    /// Viscous part (Couette + Poiseuille, eq. 31) \[N\], API sign.
    pub friction_viscous_n: f64,
    /// Its Poiseuille part −(h/2)·∂p/∂y \[N\], API sign: with the asperity part, the friction
    /// of a slip at a vanishing speed (the Couette part ∝ V vanishes).
    #[serde(default)]
    pub friction_poiseuille_n: f64,
    /// Asperity part (eq. 32) \[N\], API sign.
    pub friction_asperity_n: f64,
    /// Breakaway (maximum static) friction f_c·∫p_c dA \[N\], magnitude.
    pub breakaway_friction_n: f64,
    /// ∫p_sc dA over the contact band \[N\].
    pub static_contact_force_n: f64,
    /// ∫p_c dA \[N\] and ∫p_f dA \[N\].
    pub asperity_load_n: f64,
    pub fluid_load_n: f64,
    /// Film ratio λ = expected gap / σ: minimum and mean over the band.
    pub film_ratio_min: f64,
    pub film_ratio_mean: f64,
    /// ∫p_c / (∫p_c + ∫p_f).
    pub asperity_load_share: f64,
    /// Real contact width W_c (eq. 33) \[m\].
    pub contact_width_m: f64,
    /// Newton iterations (summed over continuation solves), the final undamped film step / σ,
    /// and the convergence flag (always true: a solve that does not converge is an error).
    pub iterations: u32,
    pub residual: f64,
    pub converged: bool,
    /// Point-SOR sweeps of the Reynolds equation (reference solver; 0 for
    /// the fast solver), and updates of the piston deformation (eqs. 12–14).
    pub reynolds_sweeps: u64,
    pub deflection_sweeps: u64,
    /// Temperature outside the E(T) fit (23–135 °C): E evaluated at the nearest end.
    pub temperature_clamped: bool,
    /// Velocity-continuation steps that were needed (0 = the direct solve converged): the
    /// solve was continued from the V = 0 solution at the same pressure (the physically
    /// connected branch), see docs/physics.md.
    #[serde(default)]
    pub continuation_steps: u32,
    /// Grid and fields (row-major, x fastest: cell (i, j) at j*nx + i; y = 0 air side).
    pub nx: usize,
    pub ny: usize,
    pub fluid_pressure_pa: Vec<f64>,
    pub asperity_pressure_pa: Vec<f64>,
    pub static_pressure_pa: Vec<f64>,
    /// Mean-plane separation h \[m\] (may be negative: asperities flattened).
    pub separation_m: Vec<f64>,
    /// Film thickness = expected gap σ·F_1(−h/σ) \[m\] (> 0).
    pub film_m: Vec<f64>,
    pub seal_deflection_m: Vec<f64>,
    pub piston_deflection_m: Vec<f64>,
}

impl ContactSolution {
    /// `f(a, b)` of every cell into `out` (buffer reused), for two of this solution's fields.
    /// A row whose `a` and `b` are each the same in every column (every row of a one-column
    /// solve, which is broadcast) is evaluated once and filled: the same values, `nx` times
    /// fewer evaluations.
    pub(super) fn per_cell_into(
        &self,
        (a, b): (&[f64], &[f64]),
        f: impl Fn(f64, f64) -> f64,
        out: &mut Vec<f64>,
    ) {
        out.clear();
        let nx = self.nx.max(1);
        for (ra, rb) in a.chunks(nx).zip(b.chunks(nx)) {
            if ra.len() == rb.len() && uniform(ra) && uniform(rb) {
                let v = f(ra[0], rb[0]);
                out.extend(std::iter::repeat_n(v, ra.len()));
            } else {
                out.extend(ra.iter().zip(rb).map(|(&x, &y)| f(x, y)));
            }
        }
    }
}

/// Every value of `row` has the bits of its first. An OR of XORs without early exit: it
/// vectorises, and a solve asks it of every row of two fields twice.
fn uniform(row: &[f64]) -> bool {
    let b0 = row.first().map_or(0, |v| v.to_bits());
    row.iter().fold(0u64, |acc, v| acc | (v.to_bits() ^ b0)) == 0
}
