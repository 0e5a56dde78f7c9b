//! The error-controlled variable-step master (docs/cosim.md, "Variable step").
//!
//! Steps are whole multiples m of `CosimParams::step_s` (h_min), m ≤ h_max / h_min.
//! - Error estimate: the master's only coupling approximation is that each input is held
//!   over the step (the seal force at its start, the piston velocity and caliper pressure at
//!   its end). Its local error is proportional to how far the held value moves over the step,
//!   so `err = max(|ΔF_seal| / tol_F, |Δv| / tol_v, |Δp| / tol_p)` over the step just taken.
//!   A step with err > 1 is redone shorter (m·0.8/err); after one with err < 0.8 the next
//!   grows by up to 2× (the estimate is first order in h).
//! - Events: a step of m > 1 that changes the seal's `stuck`, whether either pad touches the
//!   disc, or whether the master cylinder's port is open, is rolled back and redone at h_min;
//!   the master stays at h_min for the step after an event.
//! - Rollback: each unit saves its state before a step of m > 1 ([`super::HydraulicsUnit::save`]:
//!   a copy in-process, fmi2GetFMUstate through an FMU). A unit that cannot (an FMU without
//!   the state functions) makes the master accept the step and drop to h_min after it; such
//!   steps are counted (`unlocated_events`).

use super::{CoSimulation, CosimError, Demand, HydraulicsUnit, Sample, SealUnit};

/// Settings of the variable-step master.
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptiveParams {
    /// Largest step \[s\]. Default 2 ms: the seal force is the loop's one explicit (lagged)
    /// coupling; on the seal's shear stiffness 2.53e5 N/m with the 0.75 kg piston (ω ≈ 581
    /// rad/s, an 11 ms period) a one-step lag of a spring is stable for h·ω < 2 (3.4 ms), and
    /// 2 ms keeps h·ω ≈ 1.2. The stiff pads (3.4e7 N/m, 0.93 ms period) are integrated inside
    /// the hydraulics on its own sub-steps (`max_substep`) and do not bound h.
    pub h_max_s: f64,
    /// Change of the seal force over one step that counts as err = 1 \[N\].
    pub tol_seal_force_n: f64,
    /// Change of the piston velocity over one step that counts as err = 1 \[m/s\].
    pub tol_velocity_mps: f64,
    /// Change of the caliper pressure over one step that counts as err = 1 \[Pa\].
    pub tol_pressure_pa: f64,
    /// The hydraulics' `substep_tolerance` \[m\] that goes with this master (set by
    /// [`crate::assess::point::setup_of`]): its sub-steps then grow with the master's steps
    /// where the motion is quiet. 3e-11 m per sub-step keeps the end pad forces of the
    /// built-in conditions within 0.06 N (2 nm of pad compression) of fixed sub-steps
    /// (tests/cosim_adaptive.rs).
    pub hydraulics_substep_tolerance_m: f64,
}

impl Default for AdaptiveParams {
    fn default() -> Self {
        Self {
            h_max_s: 2e-3,
            tol_seal_force_n: 0.5,
            tol_velocity_mps: 1e-4,
            tol_pressure_pa: 1e4,
            hydraulics_substep_tolerance_m: 3e-11,
        }
    }
}

impl AdaptiveParams {
    pub(super) fn validate(&self, h_min_s: f64) -> Result<(), CosimError> {
        if !(self.h_max_s.is_finite() && self.h_max_s >= h_min_s && self.h_max_s <= 0.1) {
            return Err(CosimError::InvalidParams(format!(
                "h_max_s = {} s must be in [step_s = {h_min_s}, 0.1]",
                self.h_max_s
            )));
        }
        for (name, v) in [
            ("tol_seal_force_n", self.tol_seal_force_n),
            ("tol_velocity_mps", self.tol_velocity_mps),
            ("tol_pressure_pa", self.tol_pressure_pa),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CosimError::InvalidParams(format!(
                    "{name} = {v} must be finite and > 0"
                )));
            }
        }
        Ok(())
    }

    /// The estimate of the module doc for the step from `a` to `b`.
    fn error(&self, a: &Sample, b: &Sample) -> f64 {
        let (ha, hb) = (&a.hydraulics, &b.hydraulics);
        ((b.seal.friction_force_n - a.seal.friction_force_n).abs() / self.tol_seal_force_n)
            .max((hb.piston_velocity_mps - ha.piston_velocity_mps).abs() / self.tol_velocity_mps)
            .max((hb.caliper_pressure_pa - ha.caliper_pressure_pa).abs() / self.tol_pressure_pa)
    }
}

/// Stick ↔ slip, a pad touching or leaving the disc, or the port opening or closing.
fn crossed(a: &Sample, b: &Sample) -> bool {
    let (ha, hb) = (&a.hydraulics, &b.hydraulics);
    a.seal.stuck != b.seal.stuck
        || (ha.pad_contact_force_n > 0.0) != (hb.pad_contact_force_n > 0.0)
        || (ha.outer_pad_contact_force_n > 0.0) != (hb.outer_pad_contact_force_n > 0.0)
        || ha.released != hb.released
}

/// The controller's bookkeeping.
#[derive(Debug, Clone, Default)]
pub(super) struct Control {
    /// The next step's proposed ticks (0 before the first step: start at h_min).
    next_ticks: u64,
    rejected: u64,
    unlocated: u64,
}

impl<H: HydraulicsUnit, S: SealUnit> CoSimulation<H, S> {
    /// One communication step of the master's choosing, of at most `max_ticks` ticks (≥ 1),
    /// so that a caller can land on times it must see. `demand(t)` is the demand at the end
    /// `t` \[s\] of the step (asked again if the step is redone). At a fixed step (no
    /// `CosimParams::adaptive`) this is [`Self::step_demand`] at `t_k + step_s`.
    pub fn advance(
        &mut self,
        demand: impl Fn(f64) -> Demand,
        max_ticks: u64,
    ) -> Result<Sample, CosimError> {
        let h = self.params.step_s;
        let Some(a) = self.params.adaptive.clone() else {
            return self.step_ticks(demand((self.ticks + 1) as f64 * h), 1);
        };
        let m_max = ((a.h_max_s / h) * (1.0 + 1e-9)).floor().max(1.0) as u64;
        let mut m = self
            .control
            .next_ticks
            .clamp(1, m_max)
            .min(max_ticks.max(1));
        loop {
            let before = (self.ticks, self.steps, self.seal_force_n, self.last);
            let can_back = m > 1 && {
                let hb = self.hydraulics.save()?;
                self.seal.save()? && hb
            };
            let result = self.step_ticks(demand((self.ticks + m) as f64 * h), m);
            let rollback = |sim: &mut Self| -> Result<(), CosimError> {
                sim.hydraulics.restore()?;
                sim.seal.restore()?;
                (sim.ticks, sim.steps, sim.seal_force_n, sim.last) = before;
                sim.control.rejected += 1;
                Ok(())
            };
            let s = match result {
                // A long step the units could not take: redo it at h_min.
                Err(_) if can_back => {
                    rollback(self)?;
                    m = 1;
                    continue;
                }
                r => r?,
            };
            let event = crossed(&before.3, &s);
            let err = a.error(&before.3, &s);
            if m > 1 && (event || err > 1.0) {
                if can_back {
                    rollback(self)?;
                    m = if event {
                        1
                    } else {
                        ((m as f64 * 0.8 / err).floor() as u64).clamp(1, m - 1)
                    };
                    continue;
                }
                self.control.unlocated += u64::from(event);
            }
            self.control.next_ticks = if event { 1 } else { grow(m, err, m_max) };
            return Ok(s);
        }
    }

    /// Steps the adaptive master took and then rolled back (not counted in [`Self::steps`]).
    pub fn rejected_steps(&self) -> u64 {
        self.control.rejected
    }

    /// Steps of more than h_min that crossed an event and were kept because a unit cannot
    /// roll back.
    pub fn unlocated_events(&self) -> u64 {
        self.control.unlocated
    }
}

/// The next step after an accepted one of `m` ticks with estimate `err`: ×0.8/err, at most
/// ×2, and at least one tick longer when err < 0.8 (so that h_min can grow).
fn grow(m: u64, err: f64, m_max: u64) -> u64 {
    let f = if err > 0.0 { (0.8 / err).min(2.0) } else { 2.0 };
    let n = (m as f64 * f).floor() as u64;
    let n = if f > 1.0 { n.max(m + 1) } else { n };
    n.clamp(1, m_max)
}

#[cfg(test)]
mod tests {
    use super::grow;

    #[test]
    fn the_step_grows_at_most_twofold_and_shrinks_with_the_error() {
        assert_eq!(grow(1, 0.0, 20), 2);
        assert_eq!(grow(8, 0.1, 20), 16);
        assert_eq!(grow(16, 0.1, 20), 20);
        // err 0.7: ×8/7 rounds down to m, so one tick more.
        assert_eq!(grow(4, 0.7, 20), 5);
        assert_eq!(grow(10, 1.6, 20), 5);
        assert_eq!(grow(1, 100.0, 20), 1);
    }
}
