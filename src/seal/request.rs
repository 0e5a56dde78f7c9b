//! What one solve of the contact is asked: the parameters, the inputs, the wear of the seal
//! surface, how the iteration starts and, for one implicit time step, the previous time
//! level. Checked once, where a request enters the solver ([`SolveRequest::check`]).

use super::{SealInput, SealParams, SolveError};

/// How the coupled solve starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// From the installed state (u = 0, linear p_f; the reference solver: eq. 23).
    Cold,
    /// From the seal deflection, fluid pressure and piston deflection left in the workspace
    /// by the previous solve on the same grid (falls back to cold if there is none).
    Warm,
}

/// One implicit (backward Euler) time step of the film: the time terms ∂(ρg)/∂t of
/// eqs. 4–5 from the previous time level (the seal's film state, full nx·ny grid).
#[derive(Debug, Clone, Copy)]
pub struct TimeStep<'a> {
    /// Step length Δt \[s\] (> 0).
    pub dt_s: f64,
    /// Fluid content ρ·g of each cell at the previous time level [kg/m²].
    pub mass_old_kg_m2: &'a [f64],
    /// Mean-plane separation of each cell at the previous time level \[m\]: the Newton start
    /// (the film cannot jump in a short step, so the old film is the close guess).
    pub separation_old_m: &'a [f64],
}

/// One solve of the contact.
#[derive(Debug, Clone, Copy)]
pub struct SolveRequest<'a> {
    pub params: &'a SealParams,
    pub input: SealInput,
    /// Per-cell wear depth of the seal surface \[m\] (full grid; None: a fresh seal).
    pub wear_m: Option<&'a [f64]>,
    pub start: Start,
    /// One implicit time step from the previous time level (None: the steady equations).
    pub time: Option<TimeStep<'a>>,
}

impl<'a> SolveRequest<'a> {
    /// The steady equations at `input` for a fresh seal, from a cold start.
    pub fn steady(params: &'a SealParams, input: &SealInput) -> Self {
        Self {
            params,
            input: *input,
            wear_m: None,
            start: Start::Cold,
            time: None,
        }
    }

    /// The same request with this wear depth per cell \[m\].
    pub fn with_wear(self, wear_m: Option<&'a [f64]>) -> Self {
        Self { wear_m, ..self }
    }

    /// The same request from this start.
    pub fn with_start(self, start: Start) -> Self {
        Self { start, ..self }
    }

    /// The same request at other inputs and start (a step of a continuation).
    pub fn at(&self, input: SealInput, start: Start) -> Self {
        Self {
            input,
            start,
            ..*self
        }
    }

    /// The parameters, the inputs ([`SealInput::check`]) and the per-cell fields.
    pub fn check(&self) -> Result<(), SolveError> {
        (self.params.validate()).map_err(|e| SolveError::InvalidInput(e.0))?;
        self.input.check()?;
        let n = self.params.nx() * self.params.ny();
        check_fields(n, self.wear_m, self.time)
    }

    /// What a step of a checked film level derives: the inputs and, if any, the step length.
    pub(super) fn check_step(&self) -> Result<(), SolveError> {
        self.input.check()?;
        match self.time {
            Some(ts) if !(ts.dt_s.is_finite() && ts.dt_s > 0.0) => Err(SolveError::InvalidInput(
                format!("time step: dt_s = {} must be finite and > 0", ts.dt_s),
            )),
            _ => Ok(()),
        }
    }
}

/// The per-cell inputs must match the grid, and a time step must be a real one.
fn check_fields(n: usize, wear: Option<&[f64]>, time: Option<TimeStep>) -> Result<(), SolveError> {
    if wear.is_some_and(|w| w.len() != n) {
        return Err(SolveError::InvalidInput(
            "wear field does not match the grid".into(),
        ));
    }
    if let Some(ts) = time
        && (!(ts.dt_s.is_finite() && ts.dt_s > 0.0)
            || ts.mass_old_kg_m2.len() != n
            || ts.separation_old_m.len() != n
            || !ts.mass_old_kg_m2.iter().all(|m| m.is_finite() && *m >= 0.0)
            || !ts.separation_old_m.iter().all(|h| h.is_finite()))
    {
        return Err(SolveError::InvalidInput(
            "time step: dt_s must be finite and > 0, and the film state (fluid content >= 0, \
             separation, finite) must match the grid"
                .into(),
        ));
    }
    Ok(())
}
