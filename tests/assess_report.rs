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
            residual_pressure_pa: 2e5,
            clearance_double_m: 1e-4,
            piston_displacement_m: 2e-5,
            restoring_force_n: 60.0,
            sliding_resistance_n: 61.0,
            restoring_below_sliding: true,
            verdict: Verdict {
                drag: false,
                by_displacement: false,
                by_torque: false,
            },
        },
        steady: true,
        t_end_s: 1.0,
        reference_displacement_m: 0.0,
        history: vec![],
        steps: 1,
        held_seal_steps: 0,
    };
    let text = serde_json::to_string(&json_of(&[run])).unwrap();
    assert_eq!(
        text,
        r#"{"conditions":[{"name":"c","drag_torque_nm":1.5,"residual_pressure_mpa":0.19999999999999998,"clearance_double_mm":0.1,"piston_displacement_mm":0.02,"restoring_force_n":60.0,"sliding_resistance_n":61.0,"drag":false}]}"#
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
            residual_pressure_pa: 2500.0,
            clearance_double_m: -1e-6,
            piston_displacement_m: 0.241e-3,
            restoring_force_n: 20.0,
            sliding_resistance_n: 21.0,
            restoring_below_sliding: true,
            verdict: Verdict {
                drag: true,
                by_displacement: true,
                by_torque: false,
            },
        },
        steady: true,
        t_end_s: 8.0,
        reference_displacement_m: 1e-5,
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
}
