//! The groove's roll-back chamfer in the stick/slip (issue 12): the pressure on the seal's
//! fluid-side flank shifts its neutral position towards the disc by s(p) = p·w·tanθ/E*
//! (src/seal/groove.rs), and the return mapping works on the body's shear d − s(p).
//!
//! Hand numbers at 23 °C with the defaults (w = 0.4 mm, θ = 20°, E = 6.85798 MPa, ν = 0.49):
//! b_c = 0.4·tan 20° = 0.145588 mm, E* = E/(1 − ν²) = 9.024845 MPa, so s = 0.0161320 mm/MPa.

use sealdrag::seal::{SealDrag, SealInput, SealParams};

const SHIFT_PER_MPA_M: f64 = 0.0161320e-3;

fn input(v: f64, p: f64) -> SealInput {
    SealInput {
        velocity_mps: v,
        pressure_pa: p,
        temperature_c: 23.0,
    }
}

/// Piston held still while the pressure rises 0 → 1 MPa: the seal sticks (k_t·s ≈ 4 N is far
/// below the breakaway) and pushes the piston towards the disc with k_t·s(p), the contact band
/// not moving; a square groove (w = 0) gives no force at all.
#[test]
fn pressure_on_a_held_piston_loads_it_by_the_shift() {
    let mut seal = SealDrag::new(SealParams::default()).unwrap();
    let kt = seal.shear_stiffness_n_per_m(23.0);
    let mut out = seal.step(&input(0.0, 0.0), 1e-3).unwrap();
    for k in 1..=100 {
        out = seal.step(&input(0.0, 1e4 * k as f64), 1e-3).unwrap();
        assert!(out.stuck, "step {k}: {out:?}");
    }
    let want = kt * SHIFT_PER_MPA_M;
    assert!(
        (out.friction_force_n - want).abs() < 1e-5 * want,
        "force {} N, hand k_t*s = {want} N",
        out.friction_force_n
    );
    assert_eq!(out.seal_deflection_m, 0.0);

    let square = SealParams {
        groove_chamfer_width_m: 0.0,
        ..SealParams::default()
    };
    let mut seal = SealDrag::new(square).unwrap();
    let out = seal.step(&input(0.0, 1e6), 1e-3).unwrap();
    assert_eq!(out.friction_force_n, 0.0);
}

/// An extension under 2 MPa slips with the body's shear at F_k/k_t, so the contact band sits
/// at s(2 MPa) + F_k/k_t: the chamfer's share of the stored rollback is exactly the hand
/// shift. Releasing the pressure with the piston held then loads the seal further (the
/// neutral position moves back), and the force never changes sign while nothing moves.
#[test]
fn extension_under_pressure_stores_the_shift_as_rollback() {
    let mut seal = SealDrag::new(SealParams::default()).unwrap();
    let kt = seal.shear_stiffness_n_per_m(23.0);
    seal.step(&input(0.0, 0.0), 1e-3).unwrap();
    // pressure up to 2 MPa, then extension at 1 mm/s for 0.8 mm (well beyond 2 F_b/k_t)
    for k in 1..=200 {
        seal.step(&input(0.0, 1e4 * k as f64), 1e-3).unwrap();
    }
    let mut out = seal.output();
    for _ in 0..800 {
        out = seal.step(&input(1e-3, 2e6), 1e-3).unwrap();
    }
    assert!(!out.stuck, "{out:?}");
    let shift = out.seal_deflection_m + out.friction_force_n / kt;
    let want = 2.0 * SHIFT_PER_MPA_M;
    assert!(
        (shift - want).abs() < 1e-5 * want,
        "d - e = {shift} m, hand s(2 MPa) = {want} m"
    );
    let d_end = out.seal_deflection_m;
    // release with the piston held: |force| grows by k_t*s until the seal slips back, and the
    // seal keeps pulling the piston back (force < 0) throughout
    let mut last = out.friction_force_n;
    for k in (0..200).rev() {
        out = seal.step(&input(0.0, 1e4 * k as f64), 1e-3).unwrap();
        assert!(out.friction_force_n < 0.0, "p {} kPa: {out:?}", 10 * k);
        if out.stuck {
            assert!(out.friction_force_n <= last + 1e-9, "{out:?}");
        }
        last = out.friction_force_n;
    }
    assert!(out.seal_deflection_m <= d_end);
}
