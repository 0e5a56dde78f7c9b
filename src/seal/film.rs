//! Film thickness: the paper's initial film (eqs. 22–24), the rough film (eq. 6) from a
//! seeded Gaussian roughness realisation, and the Reynolds flow gap of a rough gap
//! ([`flow_gap`], `flow_model`).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::{FlowModel, SealParams, contact, percolation};

/// Largest I of eq. 24 for which eq. 23 has a real root: 3.6305 − 5.0684·log10(I) ≥ 0.
pub const EQ23_I_MAX: f64 = 5.203_6;

/// Eq. 23 has no real root for this I.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoRealRoot {
    pub i: f64,
}

/// Eq. 23: initial film `h_s/σ = −1.0641 + sqrt(3.6305 − 5.0684·log10(I))` (h_s in units of σ).
/// Errors for I > 5.2036 (negative radicand) and I ≤ 0.
pub fn initial_film_ratio(i: f64) -> Result<f64, NoRealRoot> {
    let rad = 3.6305 - 5.0684 * i.log10();
    if i.is_nan() || i <= 0.0 || rad.is_nan() || rad < 0.0 {
        return Err(NoRealRoot { i });
    }
    Ok(-1.0641 + rad.sqrt())
}

/// Eq. 24: `I = p_sc / ((4/3)·E_s/(1−ν_s²)·σ^{3/2})`. As printed it is not dimensionless;
/// we read σ in µm (so I is dimensionless with p_sc and E_s in the same unit).
pub fn eq24_index(p_sc: f64, e_seal: f64, nu_seal: f64, sigma_m: f64) -> f64 {
    p_sc / (4.0 / 3.0 * e_seal / (1.0 - nu_seal * nu_seal) * (sigma_m * 1e6).powf(1.5))
}

/// Node heights δ1 + δ2 of eq. 6 \[m\]: seal and piston heights drawn from N(0, σ1²), N(0, σ2²)
/// with a ChaCha8 generator seeded by `roughness_seed`, scaled by `roughness_realisation_scale`
/// (0 → all zero, the default; see docs/physics.md). Deterministic for a given seed and grid.
pub fn roughness_realisation(p: &SealParams, n: usize) -> Vec<f64> {
    let s = p.roughness_realisation_scale;
    if s == 0.0 {
        return vec![0.0; n];
    }
    let mut rng = ChaCha8Rng::seed_from_u64(p.roughness_seed as u64);
    let (Ok(n1), Ok(n2)) = (
        Normal::new(0.0, p.seal_roughness_m),
        Normal::new(0.0, p.piston_roughness_m),
    ) else {
        return vec![0.0; n];
    };
    (0..n)
        .map(|_| s * (n1.sample(&mut rng) + n2.sample(&mut rng)))
        .collect()
}

/// The Reynolds flow gap \[m\] and its derivative d/dh.
///
/// `ExpectedGap`: the expected gap g = σ·F_1(−t) joined smoothly to the floor f
/// (`film_gap_floor_ratio`·σ) as (g⁴ + f⁴)^{1/4}. A hard max(g, f) has a kink that the Newton
/// iteration of the coupled system cannot cross when many cells sit near it (no descent
/// direction); the blend equals g for g ≫ f and f for g ≪ f.
///
/// `Percolation`: the gap whose cube is the effective-medium conductance of the rough gap plus
/// the floor's, g³ = σ³·c_e(t) + f³ (conductances of parallel paths add): f alone below the
/// percolation threshold t = 0, where the open area does not connect.
pub fn flow_gap(sigma: f64, t: f64, floor: f64, model: FlowModel) -> (f64, f64) {
    flow_gap_with(sigma, t, floor, model, || {
        contact::gap_and_open_fraction(sigma, t)
    })
}

/// [`flow_gap`] with the expected gap and the open fraction at t
/// ([`contact::gap_and_open_fraction`]) from `stored`, for a caller that has them already
/// (the percolation model does not ask for them).
pub fn flow_gap_with(
    sigma: f64,
    t: f64,
    floor: f64,
    model: FlowModel,
    stored: impl FnOnce() -> (f64, f64),
) -> (f64, f64) {
    if model == FlowModel::Percolation {
        let (c, dc) = percolation::conductance(t);
        let g3 = sigma * sigma * sigma * c + floor * floor * floor;
        let g = g3.cbrt();
        // d g/dh = σ²·c_e'(t) / (3 g²) (t = h/σ)
        return (g, sigma * sigma * dc / (3.0 * g * g));
    }
    let (g, open) = stored();
    if floor <= 0.0 {
        return (g, open);
    }
    let (r, rf) = (g / floor, 1.0);
    let s4 = r.powi(4) + rf;
    // Fourth root as two square roots: correctly rounded each, ~1 ulp from powf(0.25) and
    // several times cheaper (this runs for every cell at every merit evaluation).
    let ge = floor * s4.sqrt().sqrt();
    // d ge/dg = (g/ge)³
    let d = (g / ge).powi(3) * open;
    (ge, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 2's values of eq. 23 (evaluated by hand from the formula), 1e-4.
    #[test]
    fn eq23_values_and_no_root() {
        for (i, v) in [(1.0, 0.8413), (0.1, 1.8853), (0.01, 2.6463), (1e-3, 3.2759)] {
            let h = initial_film_ratio(i).unwrap();
            assert!((h - v).abs() < 1e-4, "I={i}: {h}");
        }
        assert!(initial_film_ratio(5.2035).is_ok());
        assert!(initial_film_ratio(5.21).is_err());
        assert!(initial_film_ratio(0.0).is_err());
        assert!(initial_film_ratio(f64::NAN).is_err());
    }

    #[test]
    fn realisation_deterministic() {
        let mut p = SealParams::default();
        assert!(roughness_realisation(&p, 10).iter().all(|&v| v == 0.0));
        p.roughness_realisation_scale = 1.0;
        let a = roughness_realisation(&p, 1000);
        let b = roughness_realisation(&p, 1000);
        assert_eq!(a, b);
        let rms = (a.iter().map(|v| v * v).sum::<f64>() / 1000.0).sqrt();
        // composite σ = 1.686 µm; 1000 samples → ±~5 %
        assert!((rms / p.composite_roughness_m() - 1.0).abs() < 0.1, "{rms}");
    }
}
