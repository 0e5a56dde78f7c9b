//! Brake-fluid properties: viscosity vs temperature (ASTM D341 / Walther fit through two
//! documented points), pressure–viscosity (η = η0·exp(α p), eq. 5) and Dowson–Higginson
//! density (eq. 5's c_a, c_b).

use super::SealParams;
use crate::units::KELVIN_OFFSET;

/// Kinematic viscosity [m²/s] at `t_c` from the Walther equation
/// `log10 log10(ν[cSt] + 0.7) = A − B·log10(T[K])` through the −40 °C and 100 °C points.
pub fn kinematic_viscosity_m2ps(p: &SealParams, t_c: f64) -> f64 {
    let ll = |nu_m2s: f64| (nu_m2s * 1e6 + 0.7).log10().log10();
    let (t1, t2) = (
        (-40.0 + KELVIN_OFFSET).log10(),
        (100.0 + KELVIN_OFFSET).log10(),
    );
    let (y1, y2) = (
        ll(p.fluid_viscosity_m40_m2_per_s),
        ll(p.fluid_viscosity_100_m2_per_s),
    );
    let b = (y1 - y2) / (t2 - t1);
    let a = y1 + b * t1;
    let y = a - b * (t_c + KELVIN_OFFSET).log10();
    (10f64.powf(10f64.powf(y)) - 0.7).max(1e-3) * 1e-6
}

/// Dynamic viscosity at zero gauge pressure [Pa·s], including `fluid_viscosity_factor`.
pub fn viscosity0_pas(p: &SealParams, t_c: f64) -> f64 {
    p.fluid_density_kg_per_m3 * kinematic_viscosity_m2ps(p, t_c) * p.fluid_viscosity_factor
}

/// η(p) = η0·exp(α p) (eq. 5's pressure–viscosity law); the exponent is capped at 50.
pub fn viscosity_pas(p: &SealParams, eta0: f64, pressure: f64) -> f64 {
    eta0 * (p.pressure_viscosity_coefficient_per_pa * pressure)
        .min(50.0)
        .exp()
}

/// Dowson–Higginson density ρ = ρ0·(1 + c_a p/(1 + c_b p)) with c_a = 1/K (eq. 5's constants).
pub fn density_kg_m3(p: &SealParams, pressure: f64) -> f64 {
    let ca = 1.0 / p.fluid_bulk_modulus_pa;
    let den = (1.0 + p.fluid_density_cb_per_pa * pressure).max(1e-3);
    p.fluid_density_kg_per_m3 * (1.0 + ca * pressure / den)
}

/// dρ/dp of the Dowson–Higginson law [kg/m³/Pa]: ρ0·c_a/(1 + c_b p)².
pub fn density_derivative(p: &SealParams, pressure: f64) -> f64 {
    let ca = 1.0 / p.fluid_bulk_modulus_pa;
    let den = (1.0 + p.fluid_density_cb_per_pa * pressure).max(1e-3);
    p.fluid_density_kg_per_m3 * ca / (den * den)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fit passes through its anchors, and at 20 °C gives ≈ 15 mm²/s (DESIGN.md §3:
    /// "roughly 15 mm²/s at 20 °C" for DOT 4), monotone falling with temperature.
    #[test]
    fn walther_fit() {
        let p = SealParams::default();
        assert!((kinematic_viscosity_m2ps(&p, -40.0) / 1.5e-3 - 1.0).abs() < 1e-9);
        assert!((kinematic_viscosity_m2ps(&p, 100.0) / 2.0e-6 - 1.0).abs() < 1e-9);
        let n20 = kinematic_viscosity_m2ps(&p, 20.0) * 1e6;
        assert!((10.0..20.0).contains(&n20), "{n20}");
        assert!(kinematic_viscosity_m2ps(&p, 80.0) < kinematic_viscosity_m2ps(&p, 23.0));
    }

    /// Initial compressibility dρ/dp /ρ0 = c_a = 1/K at p = 0 (Dowson–Higginson).
    #[test]
    fn density_slope() {
        let p = SealParams::default();
        let d = (density_kg_m3(&p, 1e3) - density_kg_m3(&p, -1e3)) / 2e3 / 850.0;
        assert!((d * 1.7e9 - 1.0).abs() < 1e-6);
    }
}
