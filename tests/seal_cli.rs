//! `sealdrag solve` CLI contract (issue 2): JSON keys, and errors naming the parameter.

use std::process::Command;

fn sealdrag() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sealdrag"))
}

#[test]
fn solve_json_has_the_issue_keys() {
    let out = sealdrag()
        .args([
            "solve",
            "--velocity",
            "0",
            "--pressure",
            "0",
            "--temperature",
            "23",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "friction_n",
        "friction_viscous_n",
        "friction_asperity_n",
        "static_contact_force_n",
        "dry_friction_coefficient",
        "film_ratio_min",
        "film_ratio_mean",
        "asperity_load_share",
        "contact_width_m",
        "iterations",
        "converged",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    // Solver bookkeeping of `ContactSolution` (issue 2): counts are non-negative integers.
    for k in ["continuation_steps", "reynolds_sweeps", "deflection_sweeps"] {
        assert!(
            v[k].as_u64().is_some(),
            "{k} missing or not a count: {}",
            v[k]
        );
    }
    // At V = 0 and p = 0 neither continuation applies (the velocity continuation starts from
    // V = 0, the pressure continuation from 0 Pa): the direct solve is the answer.
    assert_eq!(v["continuation_steps"].as_u64(), Some(0));
    // V = 0, p = 0: friction = f_c × static contact force (analytical limit)
    let f = v["friction_n"].as_f64().unwrap();
    let fs = v["static_contact_force_n"].as_f64().unwrap();
    assert!((f / (0.06 * fs) - 1.0).abs() < 0.01);
}

#[test]
fn bad_set_names_parameter_and_range() {
    let out = sealdrag()
        .args([
            "solve",
            "--velocity",
            "0",
            "--pressure",
            "0",
            "--temperature",
            "23",
        ])
        .args(["--set", "dry_friction_coefficient=3"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("dry_friction_coefficient") && e.contains("[0, 1]"),
        "{e}"
    );
    let out = sealdrag()
        .args([
            "solve",
            "--velocity",
            "0",
            "--pressure",
            "0",
            "--temperature",
            "23",
        ])
        .args(["--set", "no_such_thing=1"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no_such_thing"));
}

/// `continuation_steps` is the solver's count, not a constant: at the fold point of
/// tests/seal_history.rs (step 96 of the python FMU table, −0.9 mm/s, 2.664 MPa, 40 °C) the
/// direct solve (`--direct`) cannot converge (the branch from rest folds, docs/physics.md "Convergence"),
/// so the JSON must report a continuation (> 0), and `iterations` includes its solves. The
/// fold was found with the installation of the time, a 4 % squeeze (Table 3's 0.2 mm read as
/// interference); at the 20 % default (issue 12) this point converges directly.
#[test]
fn solve_json_reports_the_continuation_at_the_fold_point() {
    let out = sealdrag()
        .args([
            "solve",
            "--direct",
            "--velocity",
            "-0.0009",
            "--pressure",
            "2664000",
            "--temperature",
            "40",
            "--set",
            "seal_squeeze=0.04",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let steps = v["continuation_steps"].as_u64().unwrap_or(0);
    assert!(
        steps > 0,
        "continuation_steps = {}",
        v["continuation_steps"]
    );
    let it = v["iterations"].as_u64().unwrap_or(0);
    assert!(it > steps, "iterations {it} vs continuation steps {steps}");
}

/// The default `solve` is the steady limit marched from rest, and says so: the method, the
/// march's steps and a relaxation time between the first step and the marched time.
#[test]
fn solve_reports_how_it_reached_the_steady_limit() {
    let out = sealdrag()
        .args([
            "solve",
            "--velocity",
            "-0.001",
            "--pressure",
            "3e6",
            "--temperature",
            "23",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["method"], "marched from rest");
    let m = &v["march"];
    let (tau, marched) = (
        m["relaxation_time_s"].as_f64().unwrap(),
        m["marched_s"].as_f64().unwrap(),
    );
    assert!(tau > 0.0 && tau < marched, "{m}");
    assert!(m["accepted_steps"].as_u64().unwrap() > 10);
    // On retraction the seal's force on the piston points towards the disc.
    assert!(v["friction_n"].as_f64().unwrap() > 0.0);
}

/// `solve --fields` (issue 15, the paper's Figs. 20–23 from the CLI): one CSV row per axial
/// cell whose pressures integrate over the band (× π D) to the loads the solve reports, and
/// a figure beside it with the two panels.
#[test]
fn solve_fields_integrate_to_the_reported_loads() {
    let dir = std::env::temp_dir().join(format!("sealdrag_fields_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv_path = dir.join("f.csv");
    let out = sealdrag()
        .args(["solve", "--velocity", "-2mm/s", "--pressure", "1MPa"])
        .args(["--temperature", "23", "--json", "--fields"])
        .arg(&csv_path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').skip(2).map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len() as u64, v["grid_ny"].as_u64().unwrap());
    let dy = v["contact_width_m"].as_f64().unwrap() / rows.len() as f64;
    let area = dy * std::f64::consts::PI * 0.05; // piston_diameter_m default
    for (field, load) in [
        ("static_pressure_pa", "static_contact_force_n"),
        ("asperity_pressure_pa", "asperity_load_n"),
        ("fluid_pressure_pa", "fluid_load_n"),
    ] {
        let k = col(field) - 2;
        let sum: f64 = rows.iter().map(|r| r[k]).sum::<f64>() * area;
        let want = v[load].as_f64().unwrap();
        assert!(
            (sum / want - 1.0).abs() < 1e-5,
            "{field}: {sum} vs {load} {want}"
        );
    }
    let svg_path = v["fields_svg"].as_str().unwrap();
    let svg = std::fs::read_to_string(svg_path).unwrap();
    assert_eq!(sealdrag::assess::chart::plot_boxes(&svg).len(), 2);
    let _ = std::fs::remove_dir_all(&dir);
}
