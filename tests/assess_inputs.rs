//! Inputs of `sealdrag assess`: `--set name=value` routing and conditions files.

use sealdrag::assess::{VehicleParams, apply_sets, builtin_conditions, conditions_from_json};
use sealdrag::hydraulics::HydraulicParams;
use sealdrag::seal::SealParams;

/// A misspelt name in `--set` (or a sweep of the Python package, which uses the same
/// routing) gets the close matches from all three parameter tables.
#[test]
fn unknown_names_get_close_matches_from_every_table() {
    let (mut s, mut h) = (SealParams::default(), HydraulicParams::default());
    let mut v = VehicleParams::default();
    for (typo, want) in [
        ("seal_sqeeze", "seal_squeeze"),
        ("pad_contact_stifness", "pad_contact_stiffness"),
        ("vehicle_mas_kg", "vehicle_mass_kg"),
    ] {
        let e = apply_sets(&[format!("{typo}=1")], &mut s, &mut h, &mut v).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains(typo) && m.contains("did you mean") && m.contains(want),
            "{m}"
        );
    }
}

/// The Python package's sweep point applies `temperature_c` as `assess --temperature` and
/// every other name through the same routing as `--set`.
#[test]
fn a_sweep_point_sets_the_temperature_and_the_parameters() {
    use sealdrag::assess::point::{PointOptions, param_names, setup_with};
    let o = PointOptions::default();
    let st = setup_with(
        &o,
        &[
            ("temperature_c".into(), 60.0),
            ("seal_squeeze".into(), 0.25),
            ("pad_clearance".into(), 0.0002),
        ],
    )
    .unwrap();
    assert!((st.cosim.seal_temperature_k - 333.15).abs() < 1e-9);
    assert_eq!(st.seal.get("seal_squeeze"), Some(0.25));
    // the verdict's clearance follows pad_clearance, as with `assess --set`
    assert_eq!(st.run.limits.single_side_clearance_m, 0.0002);
    assert!(setup_with(&o, &[("seal_squeeze".into(), 0.9)]).is_err());
    assert!(param_names().contains(&"temperature_c"));
    assert!(param_names().contains(&"vehicle_mass_kg"));
}

#[test]
fn set_routes_seal_names_and_rejects_unknown_ones_by_name() {
    let (mut s, mut h) = (SealParams::default(), HydraulicParams::default());
    let mut v = VehicleParams::default();
    apply_sets(
        &["dry_friction_coefficient=0.072".into()],
        &mut s,
        &mut h,
        &mut v,
    )
    .unwrap();
    assert_eq!(s.get("dry_friction_coefficient"), Some(0.072));
    let e = apply_sets(&["no_such_knob=1".into()], &mut s, &mut h, &mut v).unwrap_err();
    assert!(e.to_string().contains("no_such_knob"), "{e}");
    assert!(apply_sets(&["dry_friction_coefficient".into()], &mut s, &mut h, &mut v).is_err());
    assert!(
        apply_sets(
            &["dry_friction_coefficient=abc".into()],
            &mut s,
            &mut h,
            &mut v
        )
        .is_err()
    );
    // Out of range for the seal: the seal's own error comes back.
    assert!(
        apply_sets(
            &["dry_friction_coefficient=-1".into()],
            &mut s,
            &mut h,
            &mut v
        )
        .is_err()
    );
    // Hydraulic and vehicle names, and the caliper layout by name.
    apply_sets(
        &[
            "caliper=lumped".into(),
            "vehicle_mass_kg=2000".into(),
            "seal_squeeze=0.15".into(),
        ],
        &mut s,
        &mut h,
        &mut v,
    )
    .unwrap();
    assert_eq!(h.caliper_layout, 1.0);
    assert_eq!(v.mass_kg, 2000.0);
    assert_eq!(s.seal_squeeze, 0.15);
    apply_sets(&["caliper=floating".into()], &mut s, &mut h, &mut v).unwrap();
    assert_eq!(h.caliper_layout, 0.0);
    assert!(apply_sets(&["caliper=sliding".into()], &mut s, &mut h, &mut v).is_err());
}

#[test]
fn builtin_conditions_are_table_5() {
    // Paper Table 5: max pedal 14.52/36.39/16.71 mm, rates 2.90/6.04/4.47 mm/s,
    // 9.48/22/12.74 s; condition 2 has two cycles (§5.2).
    let c = builtin_conditions();
    assert_eq!(c.len(), 3);
    let pedal: Vec<f64> = c.iter().map(|s| s.condition.max_pedal_mm).collect();
    assert_eq!(pedal, [14.52, 36.39, 16.71]);
    let cycles: Vec<u32> = c.iter().map(|s| s.condition.apply_cycles).collect();
    assert_eq!(cycles, [1, 2, 1]);
    // Only condition 3 ("slow application and fast release", §5.1) has a release rate.
    assert!(c[0].release_rate_mmps.is_none() && c[1].release_rate_mmps.is_none());
    assert!(c[2].release_rate_mmps.unwrap() > c[2].condition.avg_pedal_rate_mmps);
}

#[test]
fn conditions_file_with_optional_release_rate() {
    let text = r#"{"source": "test", "conditions": [
        {"name": "a", "initial_speed_kmh": 50, "final_speed_kmh": 0, "speed_range_kmh": 50,
         "max_decel_mps2": 1, "max_pedal_mm": 10, "avg_pedal_rate_mmps": 5, "braking_time_s": 6},
        {"name": "b", "initial_speed_kmh": 50, "final_speed_kmh": 0, "speed_range_kmh": 50,
         "max_decel_mps2": 1, "max_pedal_mm": 10, "avg_pedal_rate_mmps": 5, "braking_time_s": 6,
         "apply_cycles": 2, "release_rate_mmps": 20}]}"#;
    let c = conditions_from_json(text).unwrap();
    assert_eq!(c.len(), 2);
    assert_eq!(c[0].release_rate_mmps, None);
    assert_eq!(c[0].condition.apply_cycles, 1, "default one cycle");
    assert_eq!(c[1].release_rate_mmps, Some(20.0));
    assert_eq!(c[1].condition.apply_cycles, 2);
    assert!(conditions_from_json(r#"{"source": "x", "conditions": []}"#).is_err());
    assert!(conditions_from_json("not json").is_err());
}
