//! Table 5's typical conditions → pedal-travel profiles (paper §5.1–5.2, Fig. 17).
//!
//! Rule (documented in `docs/assessment.md`), for a condition with maximum pedal travel X,
//! average pedal rate r, braking time T and n apply/release cycles:
//! - a lead-in of `lead_in_s` at zero travel (the loop settles at rest; the piston position at
//!   its end is the reference of the "piston relative displacement");
//! - n equal cycles of length T/n, each: apply at the constant rate r from 0 to X
//!   (t_a = X/r; the data engineer's "average pedal rate" is the mean rate while the pedal moves
//!   down, so a linear ramp at r matches it), hold at X, release to 0 at the release rate;
//! - release rate: the condition's own `release_rate_mmps` if given, otherwise
//!   `release_rate_factor · r` (default 1: symmetric, "slow application/release" as the paper
//!   says of condition 1);
//! - if apply and release do not fit in T/n, the release is shortened so the cycle ends at T/n
//!   (the braking segment is over at T: the pedal must be back at zero), with no hold;
//! - if the apply alone leaves less than `min_release_s` of the cycle, the condition is
//!   refused (an error naming it): the pedal could not reach X at rate r within T.

use super::AssessError;

/// How conditions become profiles.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileRule {
    /// Zero-travel time before the first apply \[s\].
    pub lead_in_s: f64,
    /// Release rate as a multiple of the apply rate, when the condition gives none.
    pub release_rate_factor: f64,
    /// Shortest release allowed when the release has to be shortened to fit T/n \[s\].
    pub min_release_s: f64,
}

impl Default for ProfileRule {
    fn default() -> Self {
        Self {
            lead_in_s: 0.05,
            release_rate_factor: 1.0,
            min_release_s: 0.2,
        }
    }
}

/// The numbers of one condition the profile needs (a subset of Table 5).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileSpec {
    pub name: String,
    /// Maximum pedal travel X \[mm\].
    pub max_pedal_mm: f64,
    /// Average pedal application rate r [mm/s].
    pub avg_pedal_rate_mmps: f64,
    /// Braking time T \[s\].
    pub braking_time_s: f64,
    /// Apply/release cycles n.
    pub apply_cycles: u32,
    /// Release rate [mm/s]; `None` → `ProfileRule::release_rate_factor · r`.
    pub release_rate_mmps: Option<f64>,
    /// Pedal travel kept after the last release \[mm\] (0: the pedal returns to rest; > 0: a
    /// driver holding the vehicle at standstill).
    pub final_hold_mm: f64,
}

/// A piecewise-linear pedal-travel history (or, for a pressure trace, of the master-cylinder
/// pressure: `RunOptions::input` says which).
#[derive(Debug, Clone, PartialEq)]
pub struct PedalProfile {
    pub name: String,
    /// Knots (t \[s\], travel \[m\] or pressure \[Pa\]), times strictly increasing, first at t = 0.
    pub knots: Vec<(f64, f64)>,
    /// Start of the first apply \[s\] (= lead-in).
    pub braking_start_s: f64,
    /// End of the last release \[s\] (= lead-in + T).
    pub braking_end_s: f64,
    /// The release rate actually used [mm/s] (after shortening to fit).
    pub release_rate_mmps: f64,
    /// Hold at X in each cycle \[s\].
    pub hold_s: f64,
}

impl PedalProfile {
    /// True when the profile is at or below 0 somewhere in [t0_s, t1_s]: at either end or at a
    /// knot between (it is linear between knots, so its minimum over the interval is there).
    pub fn touches_zero(&self, t0_s: f64, t1_s: f64) -> bool {
        let k = &self.knots;
        let inside = k.partition_point(|p| p.0 <= t0_s)..k.partition_point(|p| p.0 < t1_s);
        self.travel_m(t0_s) <= 0.0
            || self.travel_m(t1_s) <= 0.0
            || k.get(inside).is_some_and(|s| s.iter().any(|p| p.1 <= 0.0))
    }

    /// Pedal travel at `t_s` \[m\]: linear between knots, 0 outside.
    pub fn travel_m(&self, t_s: f64) -> f64 {
        let k = &self.knots;
        if k.is_empty() || t_s <= k[0].0 {
            return k.first().map_or(0.0, |p| p.1);
        }
        // The segment ending at the first knot at or after t (a trace has many knots, and this
        // is read every step: a binary search).
        let i = k.partition_point(|p| p.0 < t_s);
        if i == k.len() {
            return k[i - 1].1;
        }
        let ((t0, x0), (t1, x1)) = (k[i - 1], k[i]);
        let s = if t1 > t0 { (t_s - t0) / (t1 - t0) } else { 1.0 };
        x0 + s * (x1 - x0)
    }

    /// Start of the last release: the last knot at the peak travel \[s\].
    pub fn last_release_start_s(&self) -> f64 {
        let peak = self.peak_m();
        self.knots
            .iter()
            .rev()
            .find(|p| p.1 >= peak)
            .map_or(0.0, |p| p.0)
    }

    /// Start of the first release: the first knot at the peak travel that is followed by a
    /// lower one \[s\].
    pub fn first_release_start_s(&self) -> f64 {
        let peak = self.peak_m();
        self.knots
            .windows(2)
            .find(|w| w[0].1 >= peak && w[1].1 < w[0].1)
            .map_or_else(|| self.last_release_start_s(), |w| w[0].0)
    }

    /// Largest travel \[m\].
    pub fn peak_m(&self) -> f64 {
        self.knots.iter().fold(0.0_f64, |m, p| m.max(p.1))
    }
}

fn positive(name: &str, field: &str, v: f64) -> Result<f64, AssessError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(AssessError::Condition(format!(
            "condition '{name}': {field} = {v} must be finite and > 0"
        )))
    }
}

/// Build the profile of one condition by the rule of the module doc.
pub fn build_profile(spec: &ProfileSpec, rule: &ProfileRule) -> Result<PedalProfile, AssessError> {
    let n = &spec.name;
    let x_mm = positive(n, "max_pedal_mm", spec.max_pedal_mm)?;
    let r = positive(n, "avg_pedal_rate_mmps", spec.avg_pedal_rate_mmps)?;
    let t_total = positive(n, "braking_time_s", spec.braking_time_s)?;
    if spec.apply_cycles == 0 {
        return Err(AssessError::Condition(format!(
            "condition '{n}': apply_cycles must be >= 1"
        )));
    }
    if !(rule.lead_in_s.is_finite() && rule.lead_in_s >= 0.0) {
        return Err(AssessError::Condition(format!(
            "profile rule: lead_in_s = {} must be >= 0",
            rule.lead_in_s
        )));
    }
    let min_release = positive(n, "min_release_s (rule)", rule.min_release_s)?;
    let r_rel_wanted = match spec.release_rate_mmps {
        Some(v) => positive(n, "release_rate_mmps", v)?,
        None => r * positive(n, "release_rate_factor (rule)", rule.release_rate_factor)?,
    };
    let cycle = t_total / f64::from(spec.apply_cycles);
    let t_apply = x_mm / r;
    let room = cycle - t_apply;
    if room < min_release {
        return Err(AssessError::Condition(format!(
            "condition '{n}': applying {x_mm} mm at {r} mm/s takes {t_apply:.3} s, leaving \
             {room:.3} s of the {cycle:.3} s cycle for the release (at least {min_release} s needed)"
        )));
    }
    let t_release = (x_mm / r_rel_wanted).min(room);
    let hold = room - t_release;
    let x_m = x_mm * 1e-3;
    let mut knots = vec![(0.0, 0.0)];
    let mut t = rule.lead_in_s;
    if t > 0.0 {
        knots.push((t, 0.0));
    }
    for _ in 0..spec.apply_cycles {
        let t_start = t;
        knots.push((t_start + t_apply, x_m));
        if hold > 0.0 {
            knots.push((t_start + t_apply + hold, x_m));
        }
        // End each cycle exactly at its nominal time so rounding cannot accumulate.
        t = t_start + cycle;
        knots.push((t, 0.0));
    }
    if spec.final_hold_mm > 0.0 {
        // The last release stops at the held travel (a hold above the peak is refused).
        if spec.final_hold_mm >= x_mm {
            return Err(AssessError::Condition(format!(
                "condition '{n}': final hold {} mm must be below the peak travel {x_mm} mm",
                spec.final_hold_mm
            )));
        }
        if let Some(k) = knots.last_mut() {
            k.1 = spec.final_hold_mm * 1e-3;
        }
    }
    Ok(PedalProfile {
        name: spec.name.clone(),
        knots,
        braking_start_s: rule.lead_in_s,
        braking_end_s: t,
        release_rate_mmps: x_mm / t_release,
        hold_s: hold,
    })
}
