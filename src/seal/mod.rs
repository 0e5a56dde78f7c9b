//! Seal-contact physics: the piston / rectangular-seal contact in mixed lubrication
//! (paper §3–4), with the time terms of eqs. 4–5, and the stick/slip seal deflection that
//! retracts the piston (paper §5.2).
//!
//! Plain Rust, no FFI. Sign convention (one place converts, see [`solver`]): at this API,
//! piston velocity and displacement are positive towards the disc (extension); the paper's
//! `V` (positive on retraction) is `-velocity`. Forces returned are the force the seal exerts
//! on the piston, positive towards the disc.
//!
//! How the product uses it: [`SealDrag`] ([`stickslip`]) is the FMU's state. Each step is an
//! elasto-plastic return mapping of the seal deflection (stick while |k_t·d_trial| ≤ F_b, else
//! slip in the direction of the deflection) around one implicit film step
//! ([`solver::solve_transient_into`] with a [`solver::TimeStep`]) from the film state of the
//! last step ([`films::FilmLevel`]: fluid content and separation per cell), or, between
//! film solves, around the film's extrapolated friction ([`multirate`]). The steady
//! contact (`sealdrag solve`) is the limit of those steps at constant inputs
//! ([`transient::march_to_steady`]), or with `--direct` the steady equations themselves
//! ([`solve_point`]).
//!
//! Sub-models, one file each with the paper's equation numbers: [`static_pressure`]
//! (eqs. 19, 21, 33–34), [`film`] (eqs. 6, 22–24), [`fluid`] (eq. 5: η(T, p), ρ(p)),
//! [`reynolds`] (eqs. 3–5, 29), [`percolation`] (the effective-medium flow of
//! `flow_model = percolation`), [`contact`] (GW, eqs. 7–11), [`elastic`] (eqs. 12–17, 20),
//! [`linenewton`] (the Newton step of the coupled system, eqs. 4–5, 20, 28), [`solver`] (one
//! coupled solve, steady or one time step; §4.1, eqs. 28, 36), [`films`] (film levels and
//! a step's film solves), [`transient`] (the steady limit), [`wear`] (eqs. 25–27), [`friction`] (eqs. 31–35), [`fields`] (the
//! contact fields across the seal, Figs. 20–23), [`stickslip`] (§5.2), [`stroke`] (strokes by
//! travel), [`groove`] (roll-back chamfer, flank load), [`multirate`] (when the film is
//! solved) and [`params`]; `sealdrag solve` (src/bin/) prints one point. The iteration is
//! generic: [`crate::numerics::newton`]. The physics and every parameter choice are
//! documented in `docs/physics.md`.

use serde::{Deserialize, Serialize};

/// `Clone` for a state type, field by field from one list: `clone_from` copies each field
/// listed under `copy` with its own `clone_from`, so buffers are reused (a step that copies a
/// state must not allocate), and leaves those under `keep` (scratch) as they are. Every field
/// is named in the destructuring, so a field added to the type fails to compile until it is
/// listed. `clone` starts from `new` (with `$src` the value cloned) and copies into it.
macro_rules! clone_by_fields {
    ($ty:ty, new: |$src:pat_param| $new:expr, copy: [$($f:ident),* $(,)?] $(, keep: [$($k:ident),* $(,)?])? $(,)?) => {
        impl Clone for $ty {
            fn clone(&self) -> Self {
                let $src = self;
                let mut c: Self = $new;
                c.clone_from(self);
                c
            }
            fn clone_from(&mut self, src: &Self) {
                let Self { $($f,)* $($($k: _,)*)? } = src;
                $(self.$f.clone_from($f);)*
            }
        }
    };
}

pub mod contact;
mod coupled;
pub mod elastic;
pub mod fields;
pub mod film;
pub mod films;
pub mod fluid;
pub mod friction;
pub mod groove;
pub mod linenewton;
mod mapping;
pub mod multirate;
mod output;
pub mod params;
pub mod percolation;
mod pipeline;
pub mod request;
pub mod reynolds;
mod setup;
pub mod solution;
pub mod solver;
pub mod static_pressure;
mod steady;
pub mod stickslip;
pub mod stroke;
mod trace;
pub mod transient;
pub mod wear;
pub mod workspace;

pub use params::SealParams;
pub use solution::ContactSolution;
pub use solver::solve_point;
pub use stickslip::SealDrag;

/// A parameter that was out of range or unknown; the message names it and its allowed range.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError(pub String);

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for ParamError {}

pub use crate::param_table::{ParamInfo, ParamKind};

/// Which coupled solver to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum SolverKind {
    /// The paper's point-SOR scheme (beta_h = 1.59, eps_h = 1e-4) for the Reynolds pressure
    /// at every evaluated film, inside the same Newton iteration: the reference.
    ReferenceSor,
    /// The default: the Newton iteration alone, on one column when the seal is axisymmetric.
    #[default]
    Fast,
}

/// How the Reynolds flow gap follows from the rough gap (`flow_model`; docs/physics.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlowModel {
    /// The expected gap E[(h − z)⁺], blended into the floor (the default).
    ExpectedGap,
    /// The effective-medium conductance of the rough gap ([`percolation`]): zero below the
    /// percolation threshold, plus the floor.
    Percolation,
}

/// Inputs of one point solve / time step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SealInput {
    /// Piston velocity [m/s], > 0 towards the disc (extension).
    pub velocity_mps: f64,
    /// Seal (caliper) fluid pressure \[Pa\].
    pub pressure_pa: f64,
    /// Seal temperature [°C].
    pub temperature_c: f64,
}

impl SealInput {
    /// The one check of the inputs of a step or a solve: finite, and within the range the
    /// solver accepts (|v| ≤ 100 m/s, p ≤ 1 GPa, the temperature range of E(T)'s use).
    /// Pressures below the cavitation pressure are valid: the solve raises them to it.
    pub fn check(&self) -> Result<(), SolveError> {
        use static_pressure::{T_ACCEPT_MAX_C, T_ACCEPT_MIN_C};
        if !self.velocity_mps.is_finite() || self.velocity_mps.abs() > 100.0 {
            return Err(SolveError::InvalidInput(format!(
                "velocity_mps = {} outside [-100, 100] m/s",
                self.velocity_mps
            )));
        }
        if !self.pressure_pa.is_finite() || self.pressure_pa > 1e9 {
            return Err(SolveError::InvalidInput(format!(
                "pressure_pa = {} outside [{}, 1e9] Pa",
                self.pressure_pa, P_VACUUM_PA
            )));
        }
        if !self.temperature_c.is_finite()
            || !(T_ACCEPT_MIN_C..=T_ACCEPT_MAX_C).contains(&self.temperature_c)
        {
            return Err(SolveError::InvalidInput(format!(
                "temperature_c = {} outside [{T_ACCEPT_MIN_C}, {T_ACCEPT_MAX_C}] degC",
                self.temperature_c
            )));
        }
        Ok(())
    }
}

/// The lowest gauge pressure a solve uses \[Pa\] (vacuum): a lower input is raised to it.
pub const P_VACUUM_PA: f64 = -101_325.0;

/// Outputs of one time step of [`SealDrag`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct StepOutput {
    /// Force of the seal on the piston \[N\], > 0 towards the disc.
    pub friction_force_n: f64,
    /// How far the piston has come back from its furthest extension in this stroke \[m\]
    /// (strokes by travel with hysteresis, [`stroke`]).
    pub retraction_m: f64,
    /// Largest breakaway friction while the seal is stuck at the start of the current/last
    /// extension \[N\].
    pub restoring_force_n: f64,
    /// The same of the first extension of the history \[N\] (0 until its stuck phase ended).
    pub first_restoring_force_n: f64,
    /// Largest friction magnitude while the seal slides during the current/last retraction
    /// \[N\] (the elastic unloading of a stuck seal does not count).
    pub sliding_resistance_n: f64,
    pub film_ratio_min: f64,
    pub film_ratio_mean: f64,
    /// Asperity share of the load carried by the contact [-].
    pub asperity_load_share: f64,
    pub stuck: bool,
    /// Largest wear depth on the seal surface \[m\].
    pub wear_depth_max_m: f64,
    /// Iterations of the coupled solver in this step (summed over the solves of the step).
    pub solver_iterations: u32,
    /// Breakaway (maximum static) friction at this step's conditions \[N\] (magnitude).
    pub breakaway_friction_n: f64,
    /// Axial seal deflection (stick/slip state) \[m\], > 0 towards the disc.
    pub seal_deflection_m: f64,
    /// Sliding speed of the piston relative to the seal tip in this step [m/s] (0 = stuck).
    pub slip_speed_mps: f64,
    /// Piston position integrated from the velocity input \[m\], > 0 towards the disc.
    pub piston_position_m: f64,
    /// Temperature outside the E(T) fit range 23–135 °C (E evaluated at the nearest end).
    pub temperature_clamped: bool,
}

/// A solve that did not converge, or inputs that cannot be solved.
#[derive(Debug, Clone, PartialEq)]
pub enum SolveError {
    NotConverged {
        iterations: u32,
        residual: f64,
    },
    InvalidInput(String),
    /// The step's result would leave the seal's domain (e.g. a deflection beyond the radial
    /// section): refused before it is committed, so the state is unchanged.
    OutOfDomain(String),
}

impl std::fmt::Display for SolveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolveError::NotConverged {
                iterations,
                residual,
            } => {
                write!(
                    f,
                    "seal solver did not converge: {iterations} iterations, residual {residual:e}"
                )
            }
            SolveError::InvalidInput(m) | SolveError::OutOfDomain(m) => f.write_str(m),
        }
    }
}
impl std::error::Error for SolveError {}
