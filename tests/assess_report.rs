//! Report output: SVG charts and CSV histories are well formed.

use crate::common;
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

/// The keys of one `--json` row, in the documented order (docs/assessment.md), and the
/// margins in µm and N·m.
#[test]
fn json_has_exactly_the_documented_keys_in_order() {
    use sealdrag::assess::{EndState, VerdictLimits, json_of};
    let end = EndState {
        advance_m: 0.1192e-3,
        inner_gap_m: -0.04e-6,
        outer_gap_m: 10e-6,
        inner_pad_force_n: 1.4,
        outer_pad_force_n: 0.0,
        drag_torque_nm: 0.5,
    };
    let run = common::run_of("c", end, &VerdictLimits::default(), vec![]);
    let text = serde_json::to_string(&json_of(&[run], None, None, None)).unwrap();
    let keys: Vec<&str> = text
        .split('"')
        .collect::<Vec<_>>()
        .windows(2)
        .filter(|w| w[1].starts_with(':'))
        .map(|w| w[0])
        .collect();
    assert_eq!(
        keys,
        [
            "conditions",
            "name",
            "drag",
            "drag_reason",
            "drag_torque_nm",
            "drag_torque_paper_eq12_nm",
            "residual_pressure_mpa",
            "clearance_double_mm",
            "piston_displacement_mm",
            "piston_advance_mm",
            "inner_pad_force_n",
            "peak_pressure_mpa",
            "peak_pedal_mm",
            "restoring_force_first_n",
            "restoring_force_n",
            "sliding_resistance_n",
            "mechanism",
            "retraction_mm",
            "piston_return_mm",
            "criterion",
            "inner_gap_um",
            "outer_gap_um",
            "outer_pad_force_n",
            "margins",
            "advance_um",
            "torque_nm",
            "runout_um",
            "contact_um",
            "pad_loaded_diagnostic"
        ]
    );
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let row = &v["conditions"][0];
    // 0.12 − 0.1192 mm = 0.8 µm clear; 5 − 0.5 = 4.5 N·m; the nearer pad −0.04 µm − 50 µm.
    assert!((row["margins"]["advance_um"].as_f64().unwrap() - 0.8).abs() < 1e-9);
    assert!((row["margins"]["torque_nm"].as_f64().unwrap() - 4.5).abs() < 1e-12);
    assert!((row["margins"]["runout_um"].as_f64().unwrap() + 50.04).abs() < 1e-9);
    assert_eq!(row["criterion"], "paper");
    assert_eq!(row["mechanism"], "no_slide");
    assert_eq!(row["pad_loaded_diagnostic"], true);
    assert_eq!(row["drag"], false);
}

/// The rollback budget on a constructed history, numbers by hand (defaults at 23 °C):
/// k_t = G·π·D·W/b = (6.85798/2.98 MPa)·π·50·3.5/5 mm = 2.301336 MPa·0.1099557 m =
/// 2.53045e5 N/m; the chamfer
/// s(1 MPa) = p·w·tan 20°/E* = 1e6·0.4e-3·0.36397/9.024845e6 = 16.13 µm. At the release
/// start the seal slides at −60 N (shear 60/2.53045e5 = 0.237112 mm), the pads are 50 µm into
/// the disc each with 3400 N (the caliper stretched 3400/1.25e8 = 27.2 µm): stored 0.253244
/// mm, rebound 0.1272 mm (by hand A·p·(1/K_t + 2/K_p) = 3494.15 N·6.6824e-8 m/N = 0.2335 mm),
/// left 0.126044 mm, pull 2.53045e5·0.126044e-3 = 31.895 N; the apply travelled 0.35 mm from
/// rest, so the seal slid 0.35 − 0.253244 = 0.096756 mm.
#[test]
fn rollback_budget_by_hand() {
    use sealdrag::assess::VerdictLimits;
    use sealdrag::assess::budget::budget;
    use sealdrag::assess::point::{PointOptions, setup_of};
    use sealdrag::assess::report::last_release_start;
    let pedal_mm = [0.0, 5.0, 10.0, 10.0, 5.0, 0.0, 0.0];
    let p_mpa = [0.0, 0.5, 1.0, 1.0, 0.5, 0.0025, 0.0025];
    let disp_mm = [0.0, 0.15, 0.35, 0.35, 0.25, 0.2, 0.2];
    let force_n = [0.0, -40.0, -60.0, -60.0, -30.0, -20.0, -20.0];
    let history: Vec<Sample> = (0..pedal_mm.len())
        .map(|k| {
            let mut s = Sample {
                t_s: k as f64,
                pedal_travel_m: pedal_mm[k] * 1e-3,
                ..Sample::default()
            };
            let h = &mut s.hydraulics;
            h.caliper_pressure_pa = p_mpa[k] * 1e6;
            h.piston_displacement_m = disp_mm[k] * 1e-3;
            if (2..=3).contains(&k) {
                h.brake_clearance_m = -0.05e-3;
                h.outer_clearance_m = -0.05e-3;
                h.pad_contact_force_n = 3400.0;
                h.outer_pad_contact_force_n = 3400.0;
            } else {
                h.brake_clearance_m = 5e-6;
                h.outer_clearance_m = 0.0;
            }
            s.seal.friction_force_n = force_n[k];
            s
        })
        .collect();
    assert_eq!(last_release_start(&history), Some(3));
    let setup = setup_of(&PointOptions::default());
    let end = sealdrag::assess::EndState {
        advance_m: 0.115e-3,
        inner_gap_m: 5e-6,
        outer_gap_m: 0.0,
        inner_pad_force_n: 0.0,
        outer_pad_force_n: 0.0,
        drag_torque_nm: 0.2,
    };
    let run = common::run_of("constructed", end, &VerdictLimits::default(), history);
    let b = budget(&run, &setup).unwrap().unwrap();
    let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol;
    assert!(close(b.shear_stiffness_n_per_m, 2.53045e5, 1.0), "{b:?}");
    assert!(close(b.shear_m, 0.237112e-3, 0.000002e-3), "{b:?}");
    assert!(close(b.chamfer_m, 16.13e-6, 0.01e-6), "{b:?}");
    assert!(close(b.stored_m, 0.253244e-3, 0.000002e-3), "{b:?}");
    assert!(close(b.rebound_m, 0.1272e-3, 1e-12), "{b:?}");
    assert!(close(b.rebound_hand_m, 0.2335e-3, 0.0001e-3), "{b:?}");
    assert!(close(b.left_m, 0.126044e-3, 0.000002e-3), "{b:?}");
    assert!(close(b.pull_at_contact_n, 31.895, 0.002), "{b:?}");
    assert!(close(b.slip_m, 0.096756e-3, 0.000002e-3), "{b:?}");
    assert!(close(b.came_back_m, 0.15e-3, 1e-15), "{b:?}");
    assert_eq!(b.pad_resistances_n, 20.0, "f_s + f_x = 12 + 8 N (Table 2)");
    assert!(
        close(b.pressure_force_end_n, 2500.0 * 3.49415e-3, 1e-4),
        "{b:?}"
    );
}

/// The verdict map's `--json` shape (issue 12): `{"conditions": [...], "map": [{"params":
/// {...}, "is_default", "conditions": [{"name", "drag", "drag_reason", "drag_torque_nm",
/// ...}]}]}`, a failed run as `{"name", "error"}`; and its SVG has one cell per (point,
/// condition).
#[test]
fn verdict_map_json_shape_and_svg_cells() {
    use sealdrag::assess::map::{Axis, Point, VerdictMap, svg};
    use sealdrag::assess::{EndState, VerdictLimits, json_of};
    let run = |torque: f64, drag: bool| {
        let end = EndState {
            advance_m: if drag { 0.121e-3 } else { 0.1e-3 },
            inner_gap_m: if drag { -1.5e-6 } else { 1e-6 },
            outer_gap_m: 0.0,
            inner_pad_force_n: if drag { 50.0 } else { 0.0 },
            outer_pad_force_n: 0.0,
            drag_torque_nm: torque,
        };
        let mut r = common::run_of("condition 2", end, &VerdictLimits::default(), vec![]);
        r.indices.peak_pressure_pa = 1.8e6;
        r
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
    let v: serde_json::Value = serde_json::to_value(json_of(&[], Some(&m), None, None)).unwrap();
    let pts = v["map"].as_array().unwrap();
    assert_eq!(pts.len(), 2);
    assert_eq!(pts[0]["params"]["seal_squeeze"], 0.1);
    assert_eq!(pts[1]["is_default"], true);
    let c = &pts[0]["conditions"][0];
    assert_eq!(c["name"], "condition 2");
    assert_eq!(c["drag"], true);
    assert_eq!(c["drag_reason"], "torque+piston_advance");
    assert_eq!(c["drag_torque_nm"], 12.0);
    assert_eq!(pts[1]["conditions"][0]["error"], "seal step failed");
    assert!(v["conditions"].as_array().unwrap().is_empty());
    let s = svg(&m, "Rollback map: k_t × pad", 5.0);
    assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
    assert!(
        s.contains(">Rollback map: k_t × pad (drag: thick frame"),
        "its own title"
    );
    assert_eq!(
        s.matches("<rect class=\"cell\"").count(),
        2,
        "one cell per point and condition"
    );
    // The colour bar marks the threshold.
    assert!(s.contains("class=\"threshold\" data-value=\"5\""));
    assert!(s.contains("DRAG") && s.contains("failed") && s.contains("(defaults)"));
}
