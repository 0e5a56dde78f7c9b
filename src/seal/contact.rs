//! Greenwood–Williamson asperity contact (eqs. 7–11).
//!
//! With t = h/σ (mean-plane separation over composite roughness) the Gaussian integrals
//! `F_n(t) = ∫_t^∞ (s − t)^n φ(s) ds` (φ the standard normal density) give
//! `p_c = (4/3)·ηβσ·E'·sqrt(σ/R)·F_{3/2}(t)` (eq. 10 with η = ηβσ/(βσ)). They are defined for
//! any real t, including t < 0 (asperities flattened beyond the mean plane).
//!
//! `F_n` is the Gaussian integral itself, by quadrature ([`gw_integral_quadrature`], in
//! `numerics::gaussian`). [`GwTable`] interpolates it (cubic Hermite with the exact derivative
//! `F_n' = −n F_{n−1}`) from node values that the build script computes with that quadrature
//! (build/tables.rs), and is proven against the quadrature to 1e-4 relative in the tests.

pub use crate::numerics::gaussian::{
    ASYMPTOTIC_T_MAX, gw_integral_deep, gw_integral_quadrature, phi,
};
use crate::numerics::gaussian::{GW_NODES, GW_STEP, GW_T_MAX, GW_T_MIN};

/// The node values of [`GwTable`]: `GW_F32`, `GW_F12`, `GW_FM12`, `GW_F1`, `GW_F0`, `GW_PHI`.
mod nodes {
    include!(concat!(env!("OUT_DIR"), "/gw_table.rs"));
}

/// `F_n(t)` for t ≫ 0 (almost no asperity reaches the other surface): with Z − t = u,
/// E[(Z − t)ⁿ₊] = φ(t)·∫ uⁿ e^{−tu} e^{−u²/2} du = φ(t)/t^{n+1}·Σ_k (−1)^k Γ(n+2k+1)/(2^k k! t^{2k}),
/// an asymptotic series truncated after k = 3 (the next term is < 3e-5 relative for n ≤ 2.5,
/// t ≥ 12). It replaces the quadrature above the table, where an evaluation integrated 700
/// points per cell: a contact pressed 12σ deep (e.g. sparse asperities, ηβσ = 1e-4) spent
/// seconds per step in it.
pub fn gw_integral_tail(n: f64, t: f64) -> f64 {
    let inv2 = 1.0 / (t * t);
    // Γ(n+2k+1)/Γ(n+1) / (2^k k!) t^{-2k}, term by term.
    let mut term = 1.0;
    let mut sum = 1.0;
    for k in 1..=3 {
        let m = n + 2.0 * k as f64;
        term *= -(m - 1.0) * m * inv2 / (2.0 * k as f64);
        sum += term;
    }
    phi(t) * gamma_of_order(n + 1.0) / t.powf(n + 1.0) * sum
}

/// Γ(n + 1) for the four orders the table serves (n ∈ {0, 1/2, 1, 3/2}): exact values, no
/// general gamma function needed; NaN for any other.
fn gamma_of_order(x: f64) -> f64 {
    let sqrt_pi = std::f64::consts::PI.sqrt();
    match x {
        1.0 => 1.0,
        1.5 => 0.5 * sqrt_pi,
        2.0 => 1.0,
        2.5 => 0.75 * sqrt_pi,
        _ => f64::NAN,
    }
}

/// Range of the interpolation table in t.
pub const TABLE_T_MIN: f64 = GW_T_MIN;
/// See [`TABLE_T_MIN`].
pub const TABLE_T_MAX: f64 = GW_T_MAX;
const TABLE_STEP: f64 = GW_STEP;

/// Tabulated F_{3/2}, F_{1/2}, F_{−1/2}, F_1, F_0 on [−40, 12], and φ at the same nodes
/// (the slope of F_0: an exp per F_0 lookup was a measurable part of a sliding step).
/// Static data of the binary: nothing is built or allocated when the library is loaded.
pub struct GwTable {
    f32: &'static [f64; GW_NODES],
    f12: &'static [f64; GW_NODES],
    fm12: &'static [f64; GW_NODES],
    f1: &'static [f64; GW_NODES],
    f0: &'static [f64; GW_NODES],
    phi: &'static [f64; GW_NODES],
}

static TABLE: GwTable = GwTable {
    f32: &nodes::GW_F32,
    f12: &nodes::GW_F12,
    fm12: &nodes::GW_FM12,
    f1: &nodes::GW_F1,
    f0: &nodes::GW_F0,
    phi: &nodes::GW_PHI,
};

impl GwTable {
    /// The table (2601 nodes).
    pub fn get() -> &'static GwTable {
        &TABLE
    }

    /// The node k below t and the cubic Hermite weights (h00, h10, h01, h11) at t.
    fn weights(t: f64, nodes: usize) -> (usize, [f64; 4]) {
        let x = (t - TABLE_T_MIN) / TABLE_STEP;
        // x ≥ 0 inside the table, where truncation is floor (and no libm call).
        let k = (x as usize).min(nodes - 2);
        let s = x - k as f64;
        let s2 = s * s;
        let s3 = s2 * s;
        let w = [
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        ];
        (k, w)
    }

    /// The interpolant between nodes k and k + 1 with weights `w`, from the node values and
    /// slopes.
    fn interpolate(k: usize, w: &[f64; 4], vals: &[f64], ders: impl Fn(usize) -> f64) -> f64 {
        let (d0, d1) = (ders(k) * TABLE_STEP, ders(k + 1) * TABLE_STEP);
        w[0] * vals[k] + w[1] * d0 + w[2] * vals[k + 1] + w[3] * d1
    }

    fn hermite(vals: &[f64], ders: impl Fn(usize) -> f64, t: f64) -> f64 {
        let (k, w) = Self::weights(t, vals.len());
        Self::interpolate(k, &w, vals, ders)
    }

    /// Two interpolants at one t, sharing the node and the weights.
    fn hermite2(
        (va, da): (&[f64], impl Fn(usize) -> f64),
        (vb, db): (&[f64], impl Fn(usize) -> f64),
        t: f64,
    ) -> (f64, f64) {
        let (k, w) = Self::weights(t, va.len());
        (
            Self::interpolate(k, &w, va, da),
            Self::interpolate(k, &w, vb, db),
        )
    }

    fn inside(t: f64) -> bool {
        (TABLE_T_MIN..TABLE_T_MAX).contains(&t)
    }

    /// The table nodes t_k < t_{k+1} with F_{3/2}(t_k) ≥ q > F_{3/2}(t_{k+1}), and the linear
    /// interpolation of q between them; None when q is not within the table's values.
    fn bracket_f32(&self, q: f64) -> Option<(f64, f64, f64)> {
        // F_{3/2} is decreasing in t: the first node below q.
        let k1 = self.f32.partition_point(|&v| v >= q);
        if k1 == 0 || k1 == self.f32.len() {
            return None;
        }
        let node = |k: usize| TABLE_T_MIN + k as f64 * TABLE_STEP;
        let (y0, y1) = (self.f32[k1 - 1], self.f32[k1]);
        let s = ((y0 - q) / (y0 - y1)).clamp(0.0, 1.0);
        Some((node(k1 - 1), node(k1), node(k1 - 1) + s * TABLE_STEP))
    }

    /// F_{3/2}(t).
    pub fn f32(&self, t: f64) -> f64 {
        if t >= TABLE_T_MAX {
            return gw_integral_tail(1.5, t);
        }
        if !Self::inside(t) {
            return gw_integral_quadrature(1.5, t);
        }
        Self::hermite(self.f32, |k| -1.5 * self.f12[k], t)
    }
    /// F_{1/2}(t) (so dF_{3/2}/dt = −1.5·F_{1/2}).
    pub fn f12(&self, t: f64) -> f64 {
        if t >= TABLE_T_MAX {
            return gw_integral_tail(0.5, t);
        }
        if !Self::inside(t) {
            return gw_integral_quadrature(0.5, t);
        }
        Self::hermite(self.f12, |k| -0.5 * self.fm12[k], t)
    }
    /// F_1(t) = E[(Z − t)⁺].
    pub fn f1(&self, t: f64) -> f64 {
        if t >= TABLE_T_MAX {
            return gw_integral_tail(1.0, t);
        }
        if !Self::inside(t) {
            return gw_integral_quadrature(1.0, t);
        }
        Self::hermite(self.f1, |k| -self.f0[k], t)
    }
    /// (F_{3/2}(t), F_{1/2}(t)) in one lookup: [`Self::f32`] and [`Self::f12`] to the bit.
    pub fn f32_f12(&self, t: f64) -> (f64, f64) {
        self.pair(
            (1.5, self.f32, |k| -1.5 * self.f12[k]),
            (0.5, self.f12, |k| -0.5 * self.fm12[k]),
            t,
        )
    }
    /// (F_1(t), F_0(t)) in one lookup: [`Self::f1`] and [`Self::f0`] to the bit.
    pub fn f1_f0(&self, t: f64) -> (f64, f64) {
        self.pair(
            (1.0, self.f1, |k| -self.f0[k]),
            (0.0, self.f0, |k| -self.phi[k]),
            t,
        )
    }
    /// F_a(t) and F_b(t) of orders a, b from their node values and slopes: the tail above
    /// the table, the quadrature below it, one shared lookup inside it.
    fn pair(
        &self,
        (na, va, da): (f64, &[f64], impl Fn(usize) -> f64),
        (nb, vb, db): (f64, &[f64], impl Fn(usize) -> f64),
        t: f64,
    ) -> (f64, f64) {
        if t >= TABLE_T_MAX {
            return (gw_integral_tail(na, t), gw_integral_tail(nb, t));
        }
        if !Self::inside(t) {
            return (gw_integral_quadrature(na, t), gw_integral_quadrature(nb, t));
        }
        Self::hermite2((va, da), (vb, db), t)
    }
    /// F_0(t) = P(Z > t).
    pub fn f0(&self, t: f64) -> f64 {
        if t >= TABLE_T_MAX {
            return gw_integral_tail(0.0, t);
        }
        if !Self::inside(t) {
            return gw_integral_quadrature(0.0, t);
        }
        Self::hermite(self.f0, |k| -self.phi[k], t)
    }
}

/// GW asperity model of one contact: `p_c = k_gw·F_{3/2}(h/σ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Asperity {
    /// (4/3)·ηβσ·E'·sqrt(σ/R) \[Pa\] (eqs. 8–10).
    pub k_gw_pa: f64,
    /// Composite roughness σ \[m\].
    pub sigma_m: f64,
}

/// Largest separation used \[σ\]: above it p_c < 1e-16·k_gw; the reference film is capped here.
pub const T_MAX: f64 = 8.0;

impl Asperity {
    /// Eq. 9: 1/E' = (1−ν_R²)/E_R + (1−ν_S²)/E_S.
    pub fn composite_modulus_pa(e_r: f64, nu_r: f64, e_s: f64, nu_s: f64) -> f64 {
        1.0 / ((1.0 - nu_r * nu_r) / e_r + (1.0 - nu_s * nu_s) / e_s)
    }

    pub fn new(eta_beta_sigma: f64, e_comp: f64, sigma: f64, radius: f64) -> Self {
        Self {
            k_gw_pa: 4.0 / 3.0 * eta_beta_sigma * e_comp * (sigma / radius).sqrt(),
            sigma_m: sigma,
        }
    }

    /// Asperity pressure p_c \[Pa\] at separation t = h/σ (eq. 10).
    pub fn pressure(&self, t: f64) -> f64 {
        self.k_gw_pa * GwTable::get().f32(t)
    }

    /// −dp_c/dh [Pa/m] ≥ 0.
    pub fn stiffness(&self, t: f64) -> f64 {
        self.k_gw_pa * 1.5 * GwTable::get().f12(t) / self.sigma_m
    }

    /// ([`Self::pressure`], [`Self::stiffness`]) in one table lookup.
    pub fn pressure_and_stiffness(&self, t: f64) -> (f64, f64) {
        let (f32, f12) = GwTable::get().f32_f12(t);
        (self.k_gw_pa * f32, self.k_gw_pa * 1.5 * f12 / self.sigma_m)
    }

    /// The separation t (in σ) at which p_c = `p` (inverse of eq. 10), capped at [`T_MAX`].
    /// Safeguarded Newton in a bracket: inside the table the two nodes around `p` (F_{3/2} is
    /// decreasing, and the interpolant equals the node values there), starting between them,
    /// so it converges in a few steps; below the table [−(p/k)^{2/3}, T_MAX]
    /// (F_{3/2}(t) ≥ (−t)^{3/2} for t < 0 by Jensen's inequality, so the lower end carries
    /// at least p).
    pub fn invert(&self, p: f64) -> f64 {
        let tab = GwTable::get();
        let q = p / self.k_gw_pa;
        if q.is_nan() || q <= tab.f32(T_MAX) {
            return T_MAX;
        }
        let (mut lo, mut hi, mut t) = match tab.bracket_f32(q) {
            Some((lo, hi, t)) => (lo, hi.min(T_MAX), t.min(T_MAX)),
            None => {
                let lo = -(q.powf(2.0 / 3.0)) - 1e-9;
                let t = if q > 1.0 { lo + 0.5 + 1e-9 } else { 0.0 };
                (lo, T_MAX, t)
            }
        };
        for _ in 0..200 {
            let (f32, f12) = tab.f32_f12(t);
            let f = f32 - q;
            if f > 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            let d = -1.5 * f12;
            let mut tn = if d < 0.0 { t - f / d } else { f64::NAN };
            if !(tn > lo && tn < hi) {
                tn = 0.5 * (lo + hi);
            }
            if (tn - t).abs() < 1e-13 * (1.0 + t.abs()) {
                return tn;
            }
            t = tn;
        }
        t
    }
}

/// Expected local gap E[(h − z)⁺] = σ·F_1(−t) \[m\] of a Gaussian rough surface at separation
/// t = h/σ (always > 0): the flow film of the Reynolds equation.
pub fn expected_gap_m(sigma: f64, t: f64) -> f64 {
    sigma * GwTable::get().f1(-t)
}

/// Fraction of the nominal area where the surfaces are apart, P(z < h) = F_0(−t).
pub fn open_fraction(t: f64) -> f64 {
    GwTable::get().f0(-t)
}

/// ([`expected_gap_m`], [`open_fraction`]) in one table lookup: the stored gap and its
/// derivative d/dh.
pub fn gap_and_open_fraction(sigma: f64, t: f64) -> (f64, f64) {
    let (f1, f0) = GwTable::get().f1_f0(-t);
    (sigma * f1, f0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 2's reference values of the exact Gaussian integrals (relative 1e-4).
    #[test]
    fn gw_integrals_reference_values() {
        let f32 = [0.430020, 0.0756682, 6.64818e-3, 2.63968e-4];
        let f52 = [0.616634, 0.0805623, 5.42371e-3, 1.70873e-4];
        for (k, t) in [0.0, 1.0, 2.0, 3.0].iter().enumerate() {
            let a = gw_integral_quadrature(1.5, *t);
            let b = gw_integral_quadrature(2.5, *t);
            assert!((a / f32[k] - 1.0).abs() < 1e-4, "F3/2({t}) = {a}");
            assert!((b / f52[k] - 1.0).abs() < 1e-4, "F5/2({t}) = {b}");
            let tab = GwTable::get().f32(*t);
            assert!((tab / f32[k] - 1.0).abs() < 1e-4, "table F3/2({t}) = {tab}");
        }
    }

    /// Closed forms: F_0(t) = 1 − Φ(t), F_1(0) = φ(0) = 0.398942..., and for t → −∞
    /// F_{3/2}(t) → (−t)^{3/2}(1 + 3/(8 t²)) (moment expansion of E[(Z − t)^{3/2}]).
    #[test]
    fn gw_deep_expansion_matches_the_quadrature_and_ends_for_any_t() {
        // The quadrature itself (forced below −40 here) is the reference: the two must agree
        // where both are cheap; then an extreme argument must give a finite, monotone value.
        for n in [0.0, 0.5, 1.0, 1.5, 2.5] {
            for t in [-40.0, -41.0, -60.0, -200.0] {
                let w_max = (12.0f64 - t).sqrt();
                let panels = (w_max / 0.08).ceil() as usize + 2;
                let q = crate::numerics::quadrature::GaussLegendre::new(16).integrate(
                    |w| 2.0 * w.powf(2.0 * n + 1.0) * phi(t + w * w),
                    0.0,
                    w_max,
                    panels,
                );
                let d = gw_integral_deep(n, t);
                assert!((d / q - 1.0).abs() < 1e-10, "n={n} t={t}: {d} vs {q}");
            }
        }
        // F_1(t) = −t exactly for t ≪ 0 (E[Z] = 0), F_0 = 1, F_2 = t² + 1.
        assert_eq!(gw_integral_quadrature(1.0, -1e60), 1e60);
        assert_eq!(gw_integral_quadrature(0.0, -1e60), 1.0);
        let f2 = gw_integral_quadrature(2.0, -1e3);
        assert!((f2 - 1e6 - 1.0).abs() < 1e-6, "{f2}");
        let big = gw_integral_quadrature(1.5, -1.75e60);
        assert!(big.is_finite() && big > gw_integral_quadrature(1.5, -1e59));
    }

    #[test]
    fn gw_integrals_closed_forms_and_negative_t() {
        assert!((gw_integral_quadrature(0.0, 0.0) - 0.5).abs() < 1e-12);
        assert!((gw_integral_quadrature(1.0, 0.0) - 0.398_942_280_401_432_7).abs() < 1e-12);
        let t: f64 = -30.0;
        let approx = (-t).powf(1.5) * (1.0 + 3.0 / (8.0 * t * t));
        assert!((gw_integral_quadrature(1.5, t) / approx - 1.0).abs() < 1e-6);
    }

    /// Above the table the asymptotic tail agrees with the quadrature (the reference) to
    /// 1e-4 relative, for every order the table serves, and joins the table at its end.
    #[test]
    fn tail_matches_quadrature_above_the_table() {
        for n in [0.0, 0.5, 1.0, 1.5] {
            for t in [12.0, 13.0, 15.0, 20.0, 30.0] {
                let (a, q) = (gw_integral_tail(n, t), gw_integral_quadrature(n, t));
                assert!(
                    (a / q - 1.0).abs() < 1e-4,
                    "F_{n}({t}): tail {a}, quadrature {q}"
                );
            }
        }
        let tab = GwTable::get();
        let below = tab.f32(TABLE_T_MAX - 1e-9);
        let above = tab.f32(TABLE_T_MAX);
        assert!((above / below - 1.0).abs() < 1e-4, "{below} vs {above}");
    }

    /// Every node value of the build-time table is the quadrature of its order at that node
    /// (the table is data of the binary: this is what ties it to the integral). The build
    /// script and this test run the same code, so they agree to the last bits; 1e-13
    /// relative leaves room for a compiler that evaluates a libm call differently.
    #[test]
    fn table_nodes_are_the_quadrature() {
        use crate::numerics::gaussian::{GW_ORDERS, gw_node};
        let tab = GwTable::get();
        let columns = [tab.f32, tab.f12, tab.fm12, tab.f1, tab.f0];
        for (col, n) in columns.iter().zip(GW_ORDERS) {
            for (k, &v) in col.iter().enumerate() {
                let q = gw_integral_quadrature(n, gw_node(k));
                assert!((v / q - 1.0).abs() < 1e-13, "F_{n} at node {k}: {v} vs {q}");
            }
        }
        for (k, &v) in tab.phi.iter().enumerate() {
            assert_eq!(v, phi(gw_node(k)), "φ at node {k}");
        }
    }

    /// The table agrees with the quadrature to 1e-4 relative everywhere it is used.
    #[test]
    fn table_matches_quadrature() {
        let tab = GwTable::get();
        let mut t = -39.987;
        while t < 8.0 {
            let pairs = [
                (tab.f32(t), gw_integral_quadrature(1.5, t)),
                (tab.f12(t), gw_integral_quadrature(0.5, t)),
                (tab.f1(t), gw_integral_quadrature(1.0, t)),
                (tab.f0(t), gw_integral_quadrature(0.0, t)),
            ];
            for (a, b) in pairs {
                assert!((a / b - 1.0).abs() < 1e-4, "t={t}: {a} vs {b}");
            }
            t += 0.0737;
        }
    }

    #[test]
    fn inversion_round_trip() {
        let a = Asperity::new(0.05, 9e6, 1.7e-6, 1e-5);
        for p in [1.0, 1e3, 1e5, 1e6, 5e6, 2e7] {
            let t = a.invert(p);
            assert!((a.pressure(t) / p - 1.0).abs() < 1e-9, "p={p}, t={t}");
        }
        assert_eq!(a.invert(0.0), T_MAX);
        assert_eq!(a.invert(-5.0), T_MAX);
        // Across the table (bracketed by its nodes), at its nodes, and below it (t < −40,
        // the Jensen bracket): q = p/k_gw from F_{3/2}(7.9) to F_{3/2}(−60).
        let tab = GwTable::get();
        let (q_lo, q_hi) = (tab.f32(7.9), tab.f32(-60.0));
        for i in 0..=400 {
            let q = q_lo * (q_hi / q_lo).powf(i as f64 / 400.0);
            let t = a.invert(q * a.k_gw_pa);
            assert!((tab.f32(t) / q - 1.0).abs() < 1e-9, "q={q}, t={t}");
        }
        for k in [0usize, 1, 1000, 2399] {
            let tk = TABLE_T_MIN + k as f64 * TABLE_STEP;
            let t = a.invert(tab.f32[k] * a.k_gw_pa);
            assert!(
                (t - tk).abs() < 1e-9 * (1.0 + tk.abs()),
                "node {k}: {t} vs {tk}"
            );
        }
    }

    /// The paired lookups are the single ones to the bit, below the table (quadrature), in
    /// it (on and between nodes), at its ends and above it (the tail): the coupled film uses
    /// the pairs, the rest of the seal the singles, and the two must not tell different stories.
    #[test]
    fn paired_lookups_are_the_single_ones_to_the_bit() {
        let tab = GwTable::get();
        let a = Asperity::new(0.05, 9e6, 1.7e-6, 1e-5);
        let sigma = 1.686e-6;
        let mut ts = vec![-55.0, TABLE_T_MIN, TABLE_T_MAX, 12.5, 30.0];
        ts.extend((0..=2000).map(|i| -41.0 + i as f64 * 0.0263));
        ts.extend((0..50).map(|k| TABLE_T_MIN + (k * 37) as f64 * TABLE_STEP));
        for t in ts {
            let bits = |(x, y): (f64, f64)| (x.to_bits(), y.to_bits());
            assert_eq!(
                bits(tab.f32_f12(t)),
                bits((tab.f32(t), tab.f12(t))),
                "t={t}"
            );
            assert_eq!(bits(tab.f1_f0(t)), bits((tab.f1(t), tab.f0(t))), "t={t}");
            assert_eq!(
                bits(a.pressure_and_stiffness(t)),
                bits((a.pressure(t), a.stiffness(t))),
                "t={t}"
            );
            assert_eq!(
                bits(gap_and_open_fraction(sigma, t)),
                bits((expected_gap_m(sigma, t), open_fraction(t))),
                "t={t}"
            );
        }
    }
}
