//! What an instance does only for FMI 3.0: the early return of fmi3DoStep at a change of the
//! model's event mode, and the array outputs. The layer names no model: the event is the
//! model's [`Model::event_mode`](crate::fmi2::Model::event_mode), the array its
//! [`Model::array`](crate::fmi2::Model::array).

use super::*;
use crate::fmi2::model::Fmi3Array;

impl Instance {
    /// The state-machine state (one of the state bits).
    pub fn state(&self) -> u32 {
        self.layer.state
    }

    /// fmi3DoStep with earlyReturnAllowed (FMI 3.0 §4.1 "Early Return"). The step is taken as
    /// without it; if the model's event mode differs at its end, it is taken again from the
    /// state before it in `n` equal internal steps, and stops after the first one that ends
    /// in another mode: the time reached is the event's within one internal step (h / n),
    /// and the instance is in the state of that internal step's end. Returns the status and
    /// whether it returned early. If the internal steps see no change (or one of them is
    /// discarded), the whole step stands, as without early return.
    pub fn do_step_early(&mut self, fname: &str, t: f64, h: f64, n: u32) -> (fmi2Status, bool) {
        let Some(mode) = self.model.event_mode() else {
            return (self.do_step(fname, t, h), false);
        };
        let (layer0, model0) = (self.layer, self.model.clone_box());
        let whole = self.do_step(fname, t, h);
        if whole > fmi2Warning || self.model.event_mode() == Some(mode) {
            return (whole, false);
        }
        // The whole step is kept as it is (moved, not copied) in case the search fails.
        let layer1 = self.layer;
        let model1 = std::mem::replace(&mut self.model, model0);
        self.layer = layer0;
        let (end, dt) = (t + h, h / f64::from(n.max(1)));
        let mut worst = fmi2OK;
        for k in 1..=n.max(1) {
            let now = self.layer.time;
            let hk = if k == n { end - now } else { dt };
            let s = self.do_step(fname, now, hk);
            if s == fmi2Error || s == fmi2Fatal {
                return (s, false);
            }
            if s == fmi2Discard {
                break;
            }
            worst = worst.max(s);
            if self.model.event_mode() != Some(mode) {
                self.debug(&format!(
                    "{fname}: the event mode changed in internal step {k} of {n} (h/{n} = {dt:e} s): returning at t = {} s",
                    self.layer.time
                ));
                return (worst, k < n);
            }
        }
        self.debug(&format!(
            "{fname}: the internal steps of h/{n} did not reproduce the event of the whole step: the whole step stands"
        ));
        self.layer = layer1;
        self.model = model1;
        (whole, false)
    }

    /// The length of array `a` now: the value of its structural parameter.
    pub fn array_len(&self, fname: &str, a: &Fmi3Array) -> Result<usize, fmi2Status> {
        match self.model.get_integer(a.dimension_vr) {
            Ok(n) if n >= 0 => Ok(n as usize),
            Ok(n) => Err(self.error(&format!("{fname}: '{}' has length {n}", a.name))),
            Err(e) => Err(self.error(&format!("{fname}: the length of '{}': {e}", a.name))),
        }
    }

    /// The values of array `a`, exactly [`Self::array_len`] of them.
    pub fn get_array(&self, fname: &str, a: &Fmi3Array) -> Result<Vec<f64>, fmi2Status> {
        let n = self.array_len(fname, a)?;
        match self.model.array(a.vr) {
            Some(v) if v.len() == n => Ok(v),
            Some(v) => Err(self.error(&format!(
                "{fname}: internal error: '{}' has {} values, its dimension says {n}",
                a.name,
                v.len()
            ))),
            None => Err(self.error(&format!(
                "{fname}: internal error: the model gives no values for the array '{}'",
                a.name
            ))),
        }
    }
}
