//! Archard wear of the seal surface with the film-ratio-dependent coefficient (eqs. 25–27).

use super::{ContactSolution, SealParams};

/// Eq. 26: k_w(λ) = k0 for λ < 1/2, (2/7)·k0·(4 − λ) for 1/2 ≤ λ < 4, 0 for λ ≥ 4.
pub fn wear_coefficient(k0: f64, lambda: f64) -> f64 {
    if lambda < 0.5 {
        k0
    } else if lambda < 4.0 {
        2.0 / 7.0 * k0 * (4.0 - lambda)
    } else {
        0.0
    }
}

/// Eq. 25: wear depth increment h_i = k_w·p_c/H_m·|V|·Δt \[m\] (sliding distance |V|·Δt).
pub fn wear_increment_m(k0: f64, lambda: f64, p_c: f64, hardness: f64, sliding_m: f64) -> f64 {
    (wear_coefficient(k0, lambda) * p_c.max(0.0) / hardness * sliding_m.abs()).max(0.0)
}

/// Wear per metre of slip of every cell of a solution [m/m] (eq. 25 with a sliding distance
/// of 1 m, at the cell's film ratio h/σ and asperity pressure) into `out` (buffer reused).
pub fn per_metre_of_slip_into(params: &SealParams, sol: &ContactSolution, out: &mut Vec<f64>) {
    let sigma = params.composite_roughness_m();
    let rate = |h: f64, pc: f64| {
        wear_increment_m(
            params.wear_coefficient,
            h / sigma,
            pc,
            params.seal_hardness_pa,
            1.0,
        )
    };
    sol.per_cell_into((&sol.film_m, &sol.asperity_pressure_pa), rate, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. 26 is continuous at λ = 1/2 ((2/7)·3.5 = 1) and at λ = 4 (0).
    #[test]
    fn coefficient_piecewise_continuous() {
        assert_eq!(wear_coefficient(1.0, 0.2), 1.0);
        assert!((wear_coefficient(1.0, 0.5) - 1.0).abs() < 1e-15);
        assert!(wear_coefficient(1.0, 3.999_999) < 1e-6);
        assert_eq!(wear_coefficient(1.0, 5.0), 0.0);
        // hand value: k0 = 1e-5, λ = 0.1, p = 1 MPa, H = 10 MPa, 1 mm → 1e-5·0.1·1e-3 = 1e-9 m
        assert!((wear_increment_m(1e-5, 0.1, 1e6, 1e7, 1e-3) - 1e-9).abs() < 1e-24);
    }
}
