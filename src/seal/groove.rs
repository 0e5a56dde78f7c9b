//! The groove's roll-back chamfer and the pressure load on the seal's fluid-side flank
//! (issue 12; the groove-design lever of Anwana, Cai & Chang, SAE 2002-01-0927, and Cai &
//! Anwana, SAE 2002-01-2588, the paper's ref. [9]): fluid pressure on the seal's fluid-side
//! flank pushes its inner corner axially into the chamfer cut at the air-side edge of the
//! groove, so the seal's unloaded (neutral) position at the piston moves towards the disc as
//! the pressure rises; on release it moves back and, while the seal grips the piston, pulls
//! the piston back with it. Rollback then grows with pressure, capped by the chamfer.
//!
//! Plain functions, not yet wired into the stick/slip (the lead owns `stickslip.rs`). The
//! interface for the return mapping is [`neutral_shift_m`] and [`elastic_force_n`]: the
//! seal's elastic force on the piston is `k_t·(shift(p) − d)` (d the contact band's
//! deflection state, > 0 towards the disc), the seal sticks while its magnitude is at most
//! the breakaway, and |d| stays within [`deflection_cap_m`].
//!
//! Model (stated, order-of-magnitude): the chamfer of axial width `w` and angle θ to the
//! bore leaves the seal unsupported over a radial band of height `b_c = w·tan θ` next to the
//! piston. Pressure p on that band bulges the seal's corner into the gap like an elastic
//! layer loaded on a strip of width `b_c`: shift = p·b_c/E*, E* = E/(1 − ν²) (plane strain,
//! shape factor 1 — an assumption, not a fit). The corner cannot move further than the
//! chamfer's axial width at the bore: the shift is capped at `w`.

/// Roll-back chamfer geometry of the groove (air-side edge, at the bore).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrooveChamfer {
    /// Axial width of the chamfer at the bore [m] (0 = square groove, no chamfer).
    pub width_m: f64,
    /// Chamfer angle to the bore axis [deg], in (0, 90).
    pub angle_deg: f64,
}

impl Default for GrooveChamfer {
    /// 0.4 mm × 20°: assumed, a chamfer of the order shown for caliper grooves in the SAE
    /// papers above; not from the source paper, which gives no groove geometry.
    fn default() -> Self {
        Self {
            width_m: 0.4e-3,
            angle_deg: 20.0,
        }
    }
}

impl GrooveChamfer {
    /// Check the geometry (width ≥ 0 and finite, angle in (0°, 90°)).
    pub fn validate(&self) -> Result<(), String> {
        if !(self.width_m.is_finite() && self.width_m >= 0.0) {
            return Err(format!("chamfer width {} m must be >= 0", self.width_m));
        }
        if !(self.angle_deg > 0.0 && self.angle_deg < 90.0) {
            return Err(format!(
                "chamfer angle {} deg must be in (0, 90)",
                self.angle_deg
            ));
        }
        Ok(())
    }
    /// Radial height of the unsupported band, `w·tan θ` [m].
    pub fn radial_height_m(&self) -> f64 {
        self.width_m * self.angle_deg.to_radians().tan()
    }
}

/// Largest axial deflection of the seal's corner into the chamfer [m]: its width at the bore.
pub fn deflection_cap_m(g: &GrooveChamfer) -> f64 {
    g.width_m
}

/// Pressure-driven shift of the seal's neutral position towards the disc [m]:
/// `min(p⁺·b_c/E*, w)` with E* = E/(1 − ν²) (module doc). 0 at p ≤ 0 (a vacuum does not pull
/// the seal out of the chamfer beyond its installed position).
pub fn neutral_shift_m(g: &GrooveChamfer, pressure_pa: f64, e_seal_pa: f64, nu: f64) -> f64 {
    let e_star = e_seal_pa / (1.0 - nu * nu);
    (pressure_pa.max(0.0) * g.radial_height_m() / e_star).min(deflection_cap_m(g))
}

/// The seal's elastic force on the piston [N], > 0 towards the disc, for contact deflection
/// `d` (> 0 towards the disc) and neutral shift `shift`: `k_t·(shift − d)`.
pub fn elastic_force_n(k_t: f64, d: f64, shift: f64) -> f64 {
    k_t * (shift - d)
}

/// Rollback the seal stores at pressure p [m]: the breakaway's shear deflection F_b/k_t plus
/// the neutral shift, both towards the disc, within the chamfer cap — except that the body
/// shear the breakaway alone stores is never cut (a square groove still rolls back F_b/k_t).
pub fn rollback_m(
    g: &GrooveChamfer,
    breakaway_n: f64,
    k_t: f64,
    pressure_pa: f64,
    e_seal_pa: f64,
    nu: f64,
) -> f64 {
    let shear = breakaway_n / k_t;
    let total = shear + neutral_shift_m(g, pressure_pa, e_seal_pa, nu);
    total.min(deflection_cap_m(g).max(shear))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// E(23 °C) = 6.85798 MPa (the paper's fit), ν = 0.49 (Table 3): E* = 9.024845 MPa.
    const E: f64 = 6.85798e6;
    const NU: f64 = 0.49;

    /// By hand: w = 0.4 mm, θ = 20°: b_c = 0.4·tan 20° = 0.145588 mm; at 2 MPa the shift is
    /// 2·0.145588/9.024845 = 0.032264 mm, linear in p.
    #[test]
    fn shift_by_hand_and_linear_in_pressure() {
        let g = GrooveChamfer::default();
        assert!((g.radial_height_m() - 0.145588e-3).abs() < 1e-9);
        let s2 = neutral_shift_m(&g, 2e6, E, NU);
        assert!((s2 - 0.032264e-3).abs() < 1e-9, "{s2}");
        let s1 = neutral_shift_m(&g, 1e6, E, NU);
        assert!((s2 - 2.0 * s1).abs() < 1e-15);
        assert_eq!(neutral_shift_m(&g, -0.05e6, E, NU), 0.0);
    }

    /// The chamfer caps the shift at its width: at 100 MPa the unbounded formula would give
    /// 1.61 mm; the corner stops at 0.4 mm.
    #[test]
    fn shift_is_capped_by_the_chamfer_width() {
        let g = GrooveChamfer::default();
        assert_eq!(neutral_shift_m(&g, 100e6, E, NU), 0.4e-3);
        let steep = GrooveChamfer {
            width_m: 0.4e-3,
            angle_deg: 60.0,
        };
        assert!(neutral_shift_m(&steep, 2e6, E, NU) > neutral_shift_m(&g, 2e6, E, NU));
    }

    /// Rollback: a square groove (w = 0) keeps the shear part F_b/k_t (58.7 N on 2.53e5 N/m =
    /// 0.232 mm) at every pressure; with the chamfer it grows with pressure up to the cap.
    #[test]
    fn rollback_grows_with_pressure_and_a_square_groove_keeps_the_shear_part() {
        let (fb, kt) = (58.7, 2.53e5);
        let square = GrooveChamfer {
            width_m: 0.0,
            angle_deg: 20.0,
        };
        for p in [0.0, 1e6, 5e6] {
            assert!((rollback_m(&square, fb, kt, p, E, NU) - fb / kt).abs() < 1e-15);
        }
        let g = GrooveChamfer::default();
        let (r0, r1, r2) = (
            rollback_m(&g, 30.0, kt, 0.0, E, NU),
            rollback_m(&g, 30.0, kt, 1e6, E, NU),
            rollback_m(&g, 30.0, kt, 2e6, E, NU),
        );
        assert!(r0 < r1 && r1 < r2, "{r0} {r1} {r2}");
        assert!((r0 - 30.0 / kt).abs() < 1e-15);
        assert_eq!(rollback_m(&g, 30.0, kt, 1e9, E, NU), 0.4e-3);
    }

    #[test]
    fn elastic_force_sign_and_geometry_checks() {
        // Deflected towards the disc beyond the neutral position: the seal pulls back (< 0).
        assert!((elastic_force_n(2.5e5, 0.1e-3, 0.02e-3) + 20.0).abs() < 1e-9);
        assert!(GrooveChamfer::default().validate().is_ok());
        let bad = GrooveChamfer {
            width_m: 0.4e-3,
            angle_deg: 90.0,
        };
        assert!(bad.validate().is_err());
        assert!(
            GrooveChamfer {
                width_m: -1.0,
                angle_deg: 20.0
            }
            .validate()
            .is_err()
        );
    }
}
