//! Static contact pressure of the installed seal (eq. 19), the seal modulus E(T) (§3), the
//! piston radial expansion (eq. 21) and the real contact width (eqs. 33–34).

use super::SealParams;

/// The paper's fit of the seal modulus (§3): E(T) = E_FIT_INTERCEPT_MPA − E_FIT_SLOPE_MPA_PER_C·T
/// [MPa, T in °C]. The one home of the coefficients and of their range below.
pub const E_FIT_INTERCEPT_MPA: f64 = 7.1717;
/// See [`E_FIT_INTERCEPT_MPA`] [MPa/°C].
pub const E_FIT_SLOPE_MPA_PER_C: f64 = 0.01364;
/// Lower end of the validity range of the E(T) fit (§3) [°C].
pub const E_FIT_MIN_C: f64 = 23.0;
/// Upper end of the validity range of the E(T) fit (§3) [°C].
pub const E_FIT_MAX_C: f64 = 135.0;
/// Temperatures outside this range are refused (the fluid viscosity fit and the seal
/// material have no meaning there) [°C].
pub const T_ACCEPT_MIN_C: f64 = -40.0;
/// See [`T_ACCEPT_MIN_C`].
pub const T_ACCEPT_MAX_C: f64 = 200.0;

/// Seal Young's modulus \[Pa\] from the paper's fit E(T) ([`E_FIT_INTERCEPT_MPA`]), times
/// `seal_modulus_factor`. Outside [`E_FIT_MIN_C`]–[`E_FIT_MAX_C`] the fit is evaluated at the nearest end and the
/// second value is `true` (the caller flags it; the FMU warns).
pub fn seal_modulus_pa(p: &SealParams, t_c: f64) -> (f64, bool) {
    let tc = t_c.clamp(E_FIT_MIN_C, E_FIT_MAX_C);
    (
        (E_FIT_INTERCEPT_MPA - E_FIT_SLOPE_MPA_PER_C * tc) * 1e6 * p.seal_modulus_factor,
        tc != t_c,
    )
}

/// Seal shear modulus G = E/(2(1+ν)) \[Pa\] (isotropic elasticity; eq. 18's G_seal).
pub fn seal_shear_modulus_pa(p: &SealParams, e_seal: f64) -> f64 {
    e_seal / (2.0 * (1.0 + p.seal_poisson_ratio))
}

/// Shear stiffness k_t of the seal body [N/m] at the modulus `e_seal` \[Pa\]:
/// `seal_shear_stiffness_factor` × (`seal_shear_stiffness_n_per_m`, or if 0, G·π·D·W/section:
/// simple shear of the seal body over its radial section).
pub fn seal_shear_stiffness_n_per_m(p: &SealParams, e_seal: f64) -> f64 {
    let base = if p.seal_shear_stiffness_n_per_m > 0.0 {
        p.seal_shear_stiffness_n_per_m
    } else {
        seal_shear_modulus_pa(p, e_seal)
            * std::f64::consts::PI
            * p.piston_diameter_m
            * p.seal_width_m
            / p.radial_section_m()
    };
    p.seal_shear_stiffness_factor * base
}

/// Eq. 21: radial displacement of the hollow piston surface \[m\] under the seal pressure
/// (Lamé, external pressure) and temperature (positive = the piston grows).
pub fn piston_radial_expansion_m(p: &SealParams, p_cyl: f64, t_c: f64) -> f64 {
    let (d, di) = (p.piston_diameter_m, p.piston_inner_diameter_m);
    let lame = (d * d + di * di) / (d * d - di * di) - p.piston_poisson_ratio;
    0.5 * (-(p_cyl * d) / (4.0 * p.piston_youngs_modulus_pa) * lame)
        + 0.5 * d * p.piston_thermal_expansion_per_k * (t_c - p.reference_temperature_c)
}

/// The static (installation + fluid pressure) contact state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StaticContact {
    /// Seal modulus used \[Pa\] and whether T was outside the E(T) fit range.
    pub seal_modulus_pa: f64,
    pub temperature_clamped: bool,
    /// Radial strain ε_z = −s − ū_rod/h_groove (eq. 19 with the squeeze s, eq. 21 added).
    pub eps_z: f64,
    /// Mean static contact pressure of eq. 19 \[Pa\] (floored at 0).
    pub mean_pa: f64,
    /// Root y_c of eq. 34 \[m\] and contact width W_c of eq. 33 \[m\].
    pub y_c_m: f64,
    pub contact_width_m: f64,
    /// Piston radial expansion ū_rod of eq. 21 \[m\].
    pub piston_expansion_m: f64,
    /// p_sc at the `ny` cell centres of the contact band (y = 0 air side) \[Pa\].
    pub profile_pa: Vec<f64>,
}

/// Eq. 34 root: the chamfer `r − sqrt(r² − (y − r)²)` lifts off where it equals the radial
/// squeeze `c` of the seal body. Returns y_c in [0, r].
pub fn chamfer_contact_root_m(r: f64, c: f64) -> f64 {
    if c <= 0.0 {
        r
    } else if c >= r {
        0.0
    } else {
        r - (2.0 * r * c - c * c).sqrt()
    }
}

/// Edge fall-off of the static pressure: sin(π s/2) for s = distance/ℓ in [0, 1], 1 beyond.
fn ramp(s: f64) -> f64 {
    if s >= 1.0 {
        1.0
    } else if s <= 0.0 {
        0.0
    } else {
        (0.5 * std::f64::consts::PI * s).sin()
    }
}

/// Eq. 19 and the documented profile p_sc(y) on `ny` cells:
/// `p_sc(y) = A·(1 + τ(2y/W_c − 1))·ramp(y/ℓ)·ramp((W_c − y)/ℓ) + p_cyl⁺·(1 − ramp((W_c − y)/ℓ))`
/// with ℓ = chamfer radius and A chosen so that the band mean equals eq. 19 (the fluid-side
/// edge carries the fluid pressure, the air-side edge falls to 0).
pub fn static_contact(p: &SealParams, p_cyl: f64, t_c: f64, ny: usize) -> StaticContact {
    let mut out = StaticContact::default();
    static_contact_into(p, p_cyl, t_c, ny, &mut out, &mut Vec::new());
    out
}

/// [`static_contact`] into reused buffers (`edge` is scratch): no allocation once the
/// buffers hold `ny` values (the per-step path of the solver).
pub fn static_contact_into(
    p: &SealParams,
    p_cyl: f64,
    t_c: f64,
    ny: usize,
    out: &mut StaticContact,
    edge: &mut Vec<f64>,
) {
    let (e, clamped) = seal_modulus_pa(p, t_c);
    let nu = p.seal_poisson_ratio;
    let dth = t_c - p.reference_temperature_c;
    // Eq. 19's ε_z: the installation interference plus the piston's radial growth (eq. 21),
    // over the groove's radial section (ε_z = −s at rest).
    let b = p.radial_section_m();
    let h_free = p.free_radial_section_m();
    let u_rod = piston_radial_expansion_m(p, p_cyl, t_c);
    let eps_z = -p.seal_squeeze - u_rod / b;
    let eps_y = p.seal_circumferential_strain;
    // Eq. 19.
    let mean = (e / (1.0 - nu * nu)
        * ((1.0 + nu) * p.seal_thermal_expansion_per_k * dth - nu * eps_y - eps_z)
        + nu / (1.0 - nu) * p_cyl)
        .max(0.0);
    // Eq. 34: c = half the radial compression of the free section.
    let c = -(eps_z - p.seal_thermal_expansion_per_k * dth) * h_free / 2.0;
    let r = p.seal_chamfer_radius_m;
    let y_c = chamfer_contact_root_m(r, c);
    // Eq. 33.
    let w_c = ((1.0 + eps_y) * p.seal_width_m - 2.0 * y_c).max(1e-6);
    let ell = r;
    let dy = w_c / ny as f64;
    let pc_edge = p_cyl.max(0.0);
    let raw = &mut out.profile_pa;
    raw.clear();
    raw.resize(ny, 0.0);
    edge.clear();
    edge.resize(ny, 0.0);
    for j in 0..ny {
        let y = (j as f64 + 0.5) * dy;
        let tilt = 1.0 + p.contact_pressure_tilt * (2.0 * y / w_c - 1.0);
        raw[j] = tilt * ramp(y / ell) * ramp((w_c - y) / ell);
        edge[j] = pc_edge * (1.0 - ramp((w_c - y) / ell));
    }
    let sraw: f64 = raw.iter().sum();
    let sedge: f64 = edge.iter().sum();
    let a = if sraw > 0.0 {
        ((mean * ny as f64 - sedge) / sraw).max(0.0)
    } else {
        0.0
    };
    // The profile overwrites the raw shape in place (same arithmetic as before).
    for (r, e) in raw.iter_mut().zip(edge.iter()) {
        *r = a * *r + e;
    }
    out.seal_modulus_pa = e;
    out.temperature_clamped = clamped;
    out.eps_z = eps_z;
    out.mean_pa = mean;
    out.y_c_m = y_c;
    out.contact_width_m = w_c;
    out.piston_expansion_m = u_rod;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's fit (§3), E(T) = 7.1717 − 0.01364·T MPa on 23–135 °C, evaluated by hand:
    /// E(23 °C) = 7.1717 − 0.31372 = 6.85798 MPa; E(135 °C) = 7.1717 − 1.8414 = 5.3303 MPa,
    /// which 150 °C is clamped to. The numbers are the paper's, not the constants', so a
    /// changed constant fails here.
    #[test]
    fn modulus_fit_and_clamp() {
        let p = SealParams::default();
        let (e, c) = seal_modulus_pa(&p, 23.0);
        assert!((e - 6.85798e6).abs() < 1.0 && !c);
        let (e2, c2) = seal_modulus_pa(&p, 150.0);
        assert!((e2 - 5.3303e6).abs() < 1.0 && c2);
        assert_eq!((E_FIT_MIN_C, E_FIT_MAX_C), (23.0, 135.0));
    }

    /// At 23 °C, p_cyl = 0, squeeze 4 % (Table 3's 0.2 mm on the 5 mm section): eq. 19 by
    /// hand: E/(1−ν²) = 6.85798/0.7599 = 9.02484 MPa, ε_z = −0.04, ν ε_y = 0.0049 → mean =
    /// 9.02484·0.0351 = 0.316772 MPa; the discrete profile keeps this mean; the pressure term
    /// adds ν/(1−ν) = 0.960784 per Pa.
    #[test]
    fn eq19_mean_and_profile() {
        let mut p = SealParams::default();
        p.set("seal_squeeze", 0.04).unwrap();
        let s = static_contact(&p, 0.0, 23.0, 20);
        assert!((s.mean_pa - 0.316772e6).abs() < 5.0, "{}", s.mean_pa);
        let m: f64 = s.profile_pa.iter().sum::<f64>() / 20.0;
        assert!((m - s.mean_pa).abs() < 1e-6 * s.mean_pa);
        // higher on the fluid side than on the air side
        assert!(s.profile_pa[15] > s.profile_pa[5]);
        let s1 = static_contact(&p, 1e6, 23.0, 20);
        // piston shrinks by eq. 21 under pressure, so slightly less than ν/(1−ν)
        let slope = (s1.mean_pa - s.mean_pa) / 1e6;
        assert!((slope - 0.960784).abs() < 2e-3, "{slope}");
    }

    /// The default squeeze 0.20 by hand (eq. 19, 23 °C, p = 0): 9.02484·(0.20 − 0.0049) =
    /// 1.760747 MPa; over the contact band π·50 mm·W_c (W_c = 1.01·3.5 mm, the chamfer fully
    /// flattened since c = 0.2·6/2 mm > r) that is 977 N, ×f_c = 58.6 N of dry breakaway,
    /// the paper's 58–63 N restoring force (the identification of the default).
    #[test]
    fn default_squeeze_gives_the_identified_contact_force() {
        let p = SealParams::default();
        let s = static_contact(&p, 0.0, 23.0, 20);
        assert!((s.mean_pa - 1.760747e6).abs() < 50.0, "{}", s.mean_pa);
        assert!((s.contact_width_m - 1.01 * 3.5e-3).abs() < 1e-12);
        let force = s.mean_pa * std::f64::consts::PI * 0.05 * s.contact_width_m;
        assert!((force * 0.06 - 58.65).abs() < 0.1, "{}", force * 0.06);
    }

    /// Eq. 34 root by hand: r = 0.3 mm, c = 0.1 mm → y_c = 0.3 − sqrt(0.06 − 0.01) mm.
    #[test]
    fn chamfer_root() {
        let y = chamfer_contact_root_m(0.3e-3, 0.1e-3);
        assert!((y - (0.3e-3 - (0.05e-6f64).sqrt())).abs() < 1e-12);
        assert_eq!(chamfer_contact_root_m(0.3e-3, 1.0), 0.0);
    }
}
