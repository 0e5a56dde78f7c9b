//! Report output: SVG charts and CSV histories are well formed.

use sealdrag::assess::report::{Series, history_csv, slug, svg_chart};
use sealdrag::cosim::Sample;

#[test]
fn svg_chart_has_one_polyline_per_series_and_escapes_text() {
    let s = svg_chart(
        "a < b & c",
        "t [s]",
        "y",
        &[
            Series {
                label: "one",
                color: "#000",
                points: (0..10).map(|k| (k as f64, (k * k) as f64)).collect(),
            },
            Series {
                label: "two",
                color: "#f00",
                points: vec![(0.0, 1.0), (f64::NAN, 2.0), (9.0, -3.0)],
            },
        ],
    );
    assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
    assert_eq!(s.matches("<polyline").count(), 2);
    assert!(s.contains("a &lt; b &amp; c"));
    assert!(!s.contains("NaN"), "non-finite points are skipped");
    // The first series has all 10 points.
    let first = s.split("<polyline").nth(1).unwrap();
    let pts = first
        .split("points=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    assert_eq!(pts.split_whitespace().count(), 10);
}

#[test]
fn svg_chart_of_constant_or_empty_data_is_still_valid() {
    let s = svg_chart(
        "flat",
        "x",
        "y",
        &[Series {
            label: "z",
            color: "#000",
            points: vec![(0.0, 0.0), (1.0, 0.0)],
        }],
    );
    assert!(!s.contains("NaN") && !s.contains("inf"));
    let e = svg_chart("empty", "x", "y", &[]);
    assert!(e.starts_with("<svg"));
}

#[test]
fn csv_has_a_header_and_one_row_per_sample() {
    let h = vec![Sample::default(); 3];
    let c = history_csv(&h);
    let lines: Vec<&str> = c.lines().collect();
    assert_eq!(lines.len(), 4);
    let cols = lines[0].split(',').count();
    assert!(lines.iter().all(|l| l.split(',').count() == cols));
    assert!(lines[0].starts_with("t_s,"));
}

#[test]
fn slugs_are_file_safe() {
    assert_eq!(slug("condition 2"), "condition_2");
    assert_eq!(slug("../x"), "___x");
}

#[test]
fn json_has_exactly_the_documented_keys_in_order() {
    use sealdrag::assess::{ConditionRun, Indices, Verdict, json_of};
    let run = ConditionRun {
        name: "c".into(),
        indices: Indices {
            drag_torque_nm: 1.5,
            drag_torque_paper_nm: 0.76,
            residual_pressure_pa: 2e5,
            clearance_double_m: 1e-4,
            piston_displacement_m: 2e-5,
            piston_advance_m: 1e-5,
            inner_pad_force_n: 0.0,
            peak_pressure_pa: 1.5e6,
            restoring_force_first_n: 59.0,
            restoring_force_n: 60.0,
            sliding_resistance_n: 61.0,
            restoring_below_sliding: true,
            verdict: Verdict {
                drag: false,
                by_inner_pad: false,
                by_advance: false,
                by_torque: false,
            },
        },
        steady: true,
        t_end_s: 1.0,
        reference_displacement_m: 0.0,
        peak_pedal_m: 0.02,
        target_pressure_pa: None,
        history: vec![],
        steps: 1,
        held_seal_steps: 0,
    };
    let text = serde_json::to_string(&json_of(&[run], None)).unwrap();
    assert_eq!(
        text,
        r#"{"conditions":[{"name":"c","drag":false,"drag_reason":"none","drag_torque_nm":1.5,"drag_torque_paper_eq12_nm":0.76,"residual_pressure_mpa":0.19999999999999998,"clearance_double_mm":0.1,"piston_displacement_mm":0.02,"piston_advance_mm":0.01,"inner_pad_force_n":0.0,"peak_pressure_mpa":1.5,"peak_pedal_mm":20.0,"restoring_force_first_n":59.0,"restoring_force_n":60.0,"sliding_resistance_n":61.0,"restoring_below_sliding":true}]}"#
    );
}

/// The retraction budget on a constructed history (numbers chosen by hand): pedal 0 → 10 mm
/// (apply), hold, → 0 (release). The release begins at the last hold sample; peak, end and the
/// seal deflections are read from the samples they belong to.
#[test]
fn retraction_budget_reads_release_start_peak_and_end() {
    use sealdrag::assess::report::{last_release_start, retraction_budget, retraction_markdown};
    use sealdrag::assess::{ConditionRun, Indices, Verdict};
    let pedal_mm = [0.0, 5.0, 10.0, 10.0, 10.0, 6.0, 2.0, 0.0, 0.0];
    let disp_mm = [0.0, 0.1, 0.3, 0.4, 0.4, 0.3, 0.25, 0.241, 0.241];
    let force_n = [0.0, -5.0, -10.0, -12.0, -12.5, 0.0, 4.0, 9.5, 9.5];
    let history: Vec<Sample> = (0..pedal_mm.len())
        .map(|k| {
            let mut s = Sample {
                t_s: k as f64,
                pedal_travel_m: pedal_mm[k] * 1e-3,
                ..Sample::default()
            };
            s.hydraulics.piston_displacement_m = disp_mm[k] * 1e-3 + 1e-5;
            s.hydraulics.pad_contact_force_n = 11.0;
            s.seal.friction_force_n = force_n[k];
            s
        })
        .collect();
    assert_eq!(last_release_start(&history), Some(4));
    assert_eq!(last_release_start(&history[..1]), None);
    let run = ConditionRun {
        name: "constructed".into(),
        indices: Indices {
            drag_torque_nm: 1.4,
            drag_torque_paper_nm: 1.18,
            residual_pressure_pa: 2500.0,
            clearance_double_m: -1e-6,
            piston_displacement_m: 0.241e-3,
            piston_advance_m: 0.121e-3,
            inner_pad_force_n: 11.0,
            peak_pressure_pa: 1e6,
            restoring_force_first_n: 20.0,
            restoring_force_n: 20.0,
            sliding_resistance_n: 21.0,
            restoring_below_sliding: true,
            verdict: Verdict {
                drag: true,
                by_inner_pad: true,
                by_advance: true,
                by_torque: false,
            },
        },
        steady: true,
        t_end_s: 8.0,
        reference_displacement_m: 1e-5,
        peak_pedal_m: 0.01,
        target_pressure_pa: None,
        history,
        steps: 9,
        held_seal_steps: 0,
    };
    let b = retraction_budget(&run).unwrap();
    assert!((b.peak_displacement_m - 0.4e-3).abs() < 1e-12);
    assert_eq!(b.end_displacement_m, 0.241e-3);
    assert_eq!(b.seal_force_release_n, -12.5);
    assert_eq!(b.seal_force_end_n, 9.5);
    assert_eq!(b.pad_contact_force_end_n, 11.0);
    // 20 N on k_t = 2.5e5 N/m stores 0.08 mm of rollback; 0.241 mm ≥ 0.99 × 0.24 mm with the
    // pads loaded: "ended with both pads on the disc".
    let md = retraction_markdown(&[run], 0.24e-3, 2.5e5);
    assert!(
        md.contains("| constructed | 0.4000 | 0.2410 | 0.1590 | 0.0800 | -12.50 | 9.50 | 11.00 |")
    );
    assert!(md.contains("Ended with both pads on the disc: constructed."));
    // the seal force at the end (+9.5 N) pushes towards the disc: the rollback ran out by a
    // slip back, which the report says rather than a fixed story
    assert!(md.contains("- constructed: the seal slid back with the piston and ends deflected the other way, pushing towards the disc with 9.50 N."), "{md}");
}

/// The verdict map's `--json` shape (issue 12): `{"conditions": [...], "map": [{"params":
/// {...}, "is_default", "conditions": [{"name", "drag", "drag_reason", "drag_torque_nm",
/// ...}]}]}`, a failed run as `{"name", "error"}`; and its SVG has one cell per (point,
/// condition).
#[test]
fn verdict_map_json_shape_and_svg_cells() {
    use sealdrag::assess::map::{Axis, Point, VerdictMap, svg};
    use sealdrag::assess::{ConditionRun, Indices, Verdict, json_of};
    let run = |torque: f64, drag: bool| ConditionRun {
        name: "condition 2".into(),
        indices: Indices {
            drag_torque_nm: torque,
            drag_torque_paper_nm: 0.0,
            residual_pressure_pa: 0.0,
            clearance_double_m: 0.0,
            piston_displacement_m: 0.0,
            piston_advance_m: 0.0,
            inner_pad_force_n: if drag { 50.0 } else { 0.0 },
            peak_pressure_pa: 1.8e6,
            restoring_force_first_n: 58.0,
            restoring_force_n: 58.0,
            sliding_resistance_n: 59.0,
            restoring_below_sliding: true,
            verdict: Verdict {
                drag,
                by_inner_pad: drag,
                by_advance: false,
                by_torque: torque >= 5.0,
            },
        },
        steady: true,
        t_end_s: 1.0,
        reference_displacement_m: 0.0,
        peak_pedal_m: 0.02,
        target_pressure_pa: Some(1.8e6),
        history: vec![],
        steps: 1,
        held_seal_steps: 0,
    };
    let m = VerdictMap {
        axes: vec![Axis {
            name: "seal_squeeze".into(),
            values: vec![0.1, 0.2],
        }],
        defaults: vec![0.2],
        conditions: vec!["condition 2".into()],
        points: vec![
            Point {
                params: vec![("seal_squeeze".into(), 0.1)],
                is_default: false,
                runs: vec![Ok(run(12.0, true))],
            },
            Point {
                params: vec![("seal_squeeze".into(), 0.2)],
                is_default: true,
                runs: vec![Err("seal step failed".into())],
            },
        ],
    };
    let v: serde_json::Value = serde_json::to_value(json_of(&[], Some(&m))).unwrap();
    let pts = v["map"].as_array().unwrap();
    assert_eq!(pts.len(), 2);
    assert_eq!(pts[0]["params"]["seal_squeeze"], 0.1);
    assert_eq!(pts[1]["is_default"], true);
    let c = &pts[0]["conditions"][0];
    assert_eq!(c["name"], "condition 2");
    assert_eq!(c["drag"], true);
    assert_eq!(c["drag_reason"], "torque+inner_pad_loaded");
    assert_eq!(c["drag_torque_nm"], 12.0);
    assert_eq!(pts[1]["conditions"][0]["error"], "seal step failed");
    assert!(v["conditions"].as_array().unwrap().is_empty());
    let s = svg(&m, 5.0);
    assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
    assert_eq!(
        s.matches("<rect class=\"cell\"").count(),
        2,
        "one cell per point and condition"
    );
    // The colour bar marks the threshold.
    assert!(s.contains("class=\"threshold\" data-value=\"5\""));
    assert!(s.contains("DRAG") && s.contains("failed") && s.contains("(defaults)"));
}
