//! The QC/T 592-2013 verdict as the paper words it (§5.2), applied in the frame of the disc
//! (issue 12): drag when the inner pad is still loaded at the end, the piston's advance
//! relative to the disc *exceeds* the single-side clearance (0.12 mm), or the drag torque
//! *reaches* 5 N·m; `drag_reason` names what fired. Inputs are constructed around the
//! thresholds.

use sealdrag::assess::{VerdictLimits, verdict};

fn v(advance_mm: f64, pad_n: f64, t_nm: f64) -> sealdrag::assess::Verdict {
    verdict(advance_mm * 1e-3, pad_n, t_nm, &VerdictLimits::default()).expect("finite inputs")
}

#[test]
fn advance_threshold_is_strict_at_0_12_mm() {
    assert!(!v(0.1199, 0.0, 0.0).drag, "0.1199 mm < 0.12 mm: no drag");
    assert!(v(0.1201, 0.0, 0.0).drag, "0.1201 mm > 0.12 mm: drag");
    assert_eq!(v(0.1201, 0.0, 0.0).reason(), "piston_advance");
    // "exceeds": exactly the clearance is not drag.
    assert!(!v(0.12, 0.0, 0.0).drag);
}

#[test]
fn torque_threshold_is_inclusive_at_5_nm() {
    assert!(!v(0.0, 0.0, 4.99).drag, "4.99 N·m < 5 N·m: no drag");
    assert!(v(0.0, 0.0, 5.00).drag, "5.00 N·m reaches 5 N·m: drag");
    assert_eq!(v(0.0, 0.0, 5.0).reason(), "torque");
}

#[test]
fn a_loaded_inner_pad_is_drag_even_below_the_torque_threshold() {
    // A pad left on the disc with 8 N (eq. 1: 0.38·0.1·8 = 0.30 N·m per face) drags by the
    // contact criterion, not by the torque one.
    let x = v(0.05, 8.0, 0.30);
    assert!(x.drag && x.by_inner_pad && !x.by_torque && !x.by_advance);
    assert_eq!(x.reason(), "inner_pad_loaded");
    // A clear pad (no contact force), small advance, small torque: no drag, reason "none".
    let c = v(0.05, 0.0, 0.30);
    assert!(!c.drag);
    assert_eq!(c.reason(), "none");
}

#[test]
fn every_criterion_that_fires_is_named_in_a_fixed_order() {
    let all = v(0.2, 500.0, 40.0);
    assert!(all.drag && all.by_inner_pad && all.by_advance && all.by_torque);
    assert_eq!(all.reason(), "torque+inner_pad_loaded+piston_advance");
    // A retracted piston (negative advance) with low torque and no contact does not drag.
    assert!(!v(-0.05, 0.0, 1.0).drag);
}

#[test]
fn the_clearance_limit_is_the_one_given() {
    let l = VerdictLimits {
        single_side_clearance_m: 0.2e-3,
        drag_torque_nm: 5.0,
    };
    assert!(!verdict(0.15e-3, 0.0, 0.0, &l).unwrap().drag);
    assert!(verdict(0.21e-3, 0.0, 0.0, &l).unwrap().drag);
}

#[test]
fn non_finite_indices_are_refused() {
    let l = VerdictLimits::default();
    assert!(verdict(f64::NAN, 0.0, 1.0, &l).is_err());
    assert!(verdict(0.0, f64::NAN, 1.0, &l).is_err());
    assert!(verdict(0.0, 0.0, f64::INFINITY, &l).is_err());
}
