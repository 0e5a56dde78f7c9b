//! The communication step a host can use for the closed loop of the two FMUs, from the
//! models' own stiffnesses (the FMUs' documentation/index.html, docs/cosim.md).
//!
//! The one explicit coupling is the seal force, which reaches the hydraulics one step late.
//! What it couples is the caliper piston on the seal's shear stiffness k_t (the seal holds the
//! piston through its elastic deflection while stuck): ω = √(k_t / m). A one-step lag of a
//! spring force is stable for h·ω < 2; the step is advised at a tenth of the period, 2π/(10ω),
//! rounded down to one significant digit. The stiff pair, the pads on the piston, is inside
//! BrakeHydraulics and integrated there on its own sub-steps, so it does not bound h.

use super::CosimError;
use crate::hydraulics::HydraulicParams;
use crate::seal::{SealDrag, SealParams};

/// The step advice and the numbers it rests on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepAdvice {
    /// The seal's shear stiffness k_t at the temperature asked \[N/m\].
    pub seal_shear_stiffness_n_per_m: f64,
    /// The caliper piston's mass with the inner pad \[kg\].
    pub piston_mass_kg: f64,
    /// Period of the piston on k_t, 2π·√(m/k_t) \[s\].
    pub period_s: f64,
    /// The lagged coupling is stable below 2/ω \[s\].
    pub stable_below_s: f64,
    /// The longest advised step: a tenth of the period, rounded down to one significant digit
    /// \[s\].
    pub advised_max_s: f64,
    /// Period of the piston on one pad's contact stiffness \[s\] (inside BrakeHydraulics).
    pub pad_period_s: f64,
}

/// `x` rounded down to one significant digit (0.00108 → 0.001).
fn floor_one_digit(x: f64) -> f64 {
    let scale = 10f64.powf(x.log10().floor());
    (x / scale).floor() * scale
}

/// The advice for these parameters with the seal at `temperature_c` \[°C\].
pub fn step_advice(
    seal: &SealParams,
    hydraulics: &HydraulicParams,
    temperature_c: f64,
) -> Result<StepAdvice, CosimError> {
    let k_t = SealDrag::new(seal.clone())
        .map_err(|e| CosimError::InvalidParams(format!("seal: {e}")))?
        .shear_stiffness_n_per_m(temperature_c);
    let m = hydraulics.caliper_piston_mass;
    let omega = (k_t / m).sqrt();
    let period_s = std::f64::consts::TAU / omega;
    Ok(StepAdvice {
        seal_shear_stiffness_n_per_m: k_t,
        piston_mass_kg: m,
        period_s,
        stable_below_s: 2.0 / omega,
        advised_max_s: floor_one_digit(period_s / 10.0),
        pad_period_s: std::f64::consts::TAU * (m / hydraulics.pad_contact_stiffness).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_significant_digit_rounded_down() {
        assert_eq!(floor_one_digit(0.00108), 0.001);
        assert!((floor_one_digit(0.0347) - 0.03).abs() < 1e-15);
        assert!((floor_one_digit(7.9) - 7.0).abs() < 1e-15);
    }

    /// On the defaults at 23 °C: k_t ≈ 2.53e5 N/m (docs/physics.md) on the 0.75 kg piston
    /// (Table 1): ω = √(2.53e5 / 0.75) ≈ 581 rad/s, a 10.8 ms period, stable below 3.4 ms,
    /// advised 1 ms; the pads (3.4e7 N/m, Table 1) ring at 0.93 ms.
    #[test]
    fn the_defaults_by_hand() {
        let a = step_advice(&SealParams::default(), &HydraulicParams::default(), 23.0).unwrap();
        assert!(
            (a.seal_shear_stiffness_n_per_m / 2.53e5 - 1.0).abs() < 0.01,
            "{a:?}"
        );
        assert!((a.period_s - 10.8e-3).abs() < 0.1e-3, "{a:?}");
        assert!((a.stable_below_s - 3.44e-3).abs() < 0.05e-3, "{a:?}");
        assert_eq!(a.advised_max_s, 1e-3);
        assert!((a.pad_period_s - 0.93e-3).abs() < 0.01e-3, "{a:?}");
    }
}
