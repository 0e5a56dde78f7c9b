//! `sealdrag assess --trace FILE.csv`: a measured pedal or pressure trace replayed through the
//! closed loop (src/assess/trace.rs). A pedal trace of a built-in condition's own profile
//! gives that condition's result; a pressure trace drives the hydraulics by pressure; a
//! malformed file is a one-line error naming file, line and column.

use sealdrag::assess::{
    AssessError, Backend, ProfileRule, RunOptions, SettleParams, Setup, TraceKind, VehicleParams,
    builtin_conditions, drive_of, parse_trace, run_one, run_trace,
};
use sealdrag::cosim::CosimParams;
use sealdrag::hydraulics::HydraulicParams;
use std::process::Command;

fn err(text: &str) -> String {
    match parse_trace("t.csv", "t", text) {
        Err(AssessError::Trace(m)) => {
            let shown = AssessError::Trace(m.clone()).to_string();
            assert!(!shown.contains('\n'), "not one line: {shown}");
            m
        }
        other => panic!("expected a trace error, got {other:?}"),
    }
}

#[test]
fn malformed_traces_are_one_line_errors_naming_file_line_and_column() {
    let e = err("pedal_mm,speed_kmh\n0,1\n1,2\n");
    assert!(
        e.starts_with("t.csv:1: the header has no time_s column"),
        "{e}"
    );
    let e = err("time_s,pedal_mm\n0,0\n0.1,abc\n");
    assert_eq!(e, "t.csv:3:2: pedal_mm 'abc' is not a finite number");
    let e = err("time_s,pressure_mpa\n0,0\n\n0.2,1\n0.2,2\n");
    assert_eq!(
        e,
        "t.csv:5:1: time_s 0.2 s is not after the previous row's 0.2 s"
    );
    let e = err("time_s,pedal_mm\n0,0\n-1,2\n");
    assert!(e.starts_with("t.csv:3:1: time_s -1 s is not after"), "{e}");
    for empty in ["", "\n \n"] {
        assert!(err(empty).starts_with("t.csv: empty file"));
    }
    let e = err("time_s,pedal_mm,pressure_mpa\n0,0,0\n1,1,1\n");
    assert!(
        e.starts_with("t.csv:1:3: both pedal_mm (column 2) and pressure_mpa (column 3)"),
        "{e}"
    );
    let e = err("time_s,speed_kmh\n0,1\n1,2\n");
    assert!(
        e.starts_with("t.csv:1: the header has neither pedal_mm nor pressure_mpa"),
        "{e}"
    );
    // Also: a short row, a negative value, a single row.
    assert_eq!(
        err("time_s,pedal_mm\n0,0\n1\n"),
        "t.csv:3:2: 1 fields, the header has 2"
    );
    assert_eq!(
        err("time_s,pedal_mm\n0,0\n1,-2\n"),
        "t.csv:3:2: pedal_mm -2 is negative"
    );
    assert!(err("time_s,pedal_mm\n0,0\n").starts_with("t.csv: 1 data rows"));
}

#[test]
fn a_trace_reads_with_the_conditions_conventions() {
    // Any case and spacing in the header, extra columns ignored, blank lines skipped; times
    // are counted from the first row; mm → m, MPa → Pa.
    let t = parse_trace(
        "f",
        "run7",
        " Time_S , speed_kmh,PEDAL_mm\n\n100,50,0\n100.5,40,0\n101,30,12.5\n",
    )
    .unwrap();
    assert_eq!(t.kind, TraceKind::Pedal);
    assert_eq!(t.knots, vec![(0.0, 0.0), (0.5, 0.0), (1.0, 12.5 * 1e-3)]);
    let p = t.profile();
    assert_eq!(p.name, "run7");
    // Braking starts at the last row before the rise; the profile ends at the last row.
    assert_eq!((p.braking_start_s, p.braking_end_s), (0.5, 1.0));
    let t = parse_trace("f", "p", "time_s,pressure_mpa\n0,0\n1,2.5\n").unwrap();
    assert_eq!(t.kind, TraceKind::Pressure);
    assert_eq!(t.knots[1], (1.0, 2.5e6));
}

fn coarse_setup() -> Setup {
    let mut seal = sealdrag::seal::SealParams::default();
    // The loop, not the contact grid, is under test: 8 × 4 instead of 40 × 20.
    seal.set("grid_nx", 8.0).unwrap();
    seal.set("grid_ny", 4.0).unwrap();
    let mut vehicle = VehicleParams::default();
    // The pedal route: the built-in profile is then exactly Table 5's pedal travel.
    vehicle.set("pressure_from_vehicle", 0.0).unwrap();
    Setup {
        seal,
        hydraulics: HydraulicParams::default(),
        cosim: CosimParams::default(),
        vehicle,
        rule: ProfileRule::default(),
        run: RunOptions {
            settle: SettleParams {
                min_settle_s: 0.5,
                max_settle_s: 2.0,
                ..SettleParams::default()
            },
            ..RunOptions::default()
        },
        backend: Backend::InProcess,
        fmu_dir: sealdrag::cosim::fmu::default_fmu_dir(),
        jobs: 1,
    }
}

/// Condition 1's own pedal profile written as a trace (its knots, in mm, as a user would
/// write them) gives condition 1's result.
#[test]
fn a_pedal_trace_of_a_builtin_profile_gives_that_conditions_result() {
    let setup = coarse_setup();
    let spec = builtin_conditions().remove(0);
    let drive = drive_of(&setup, &spec).unwrap();
    let mut csv = String::from("time_s,pedal_mm\n");
    for (t, x) in &drive.profile.knots {
        csv.push_str(&format!("{t},{}\n", x * 1e3));
    }
    let trace = parse_trace("c1.csv", "c1", &csv).unwrap();
    let a = run_one(&setup, &spec, &mut |_| {}).unwrap();
    let b = run_trace(&setup, &trace, &mut |_| {}).unwrap();
    assert_eq!(b.name, "c1");
    assert_eq!(a.indices.verdict, b.indices.verdict);
    assert_eq!(a.steady, b.steady);
    assert_eq!(a.steps, b.steps);
    // The trace's travels are the profile's to 1 ulp (mm printed, read back, × 1e-3), and
    // the loop is continuous in its input: bounds far below what the verdict or a report
    // digit could see (0.1 nm, 1 µN·m, 1 mPa). Observed here: bitwise equal (the knots come
    // back as the same doubles).
    let (ia, ib) = (&a.indices, &b.indices);
    let close = |what: &str, x: f64, y: f64, tol: f64| {
        assert!((x - y).abs() <= tol, "{what}: condition {x} vs trace {y}");
    };
    close(
        "drag torque [N·m]",
        ia.drag_torque_nm,
        ib.drag_torque_nm,
        1e-6,
    );
    close(
        "piston displacement [m]",
        ia.piston_displacement_m,
        ib.piston_displacement_m,
        1e-10,
    );
    close(
        "piston advance [m]",
        ia.piston_advance_m,
        ib.piston_advance_m,
        1e-10,
    );
    close(
        "residual pressure [Pa]",
        ia.residual_pressure_pa,
        ib.residual_pressure_pa,
        1e-3,
    );
    close(
        "peak pressure [Pa]",
        ia.peak_pressure_pa,
        ib.peak_pressure_pa,
        1e-3,
    );
    close(
        "restoring force [N]",
        ia.restoring_force_n,
        ib.restoring_force_n,
        1e-6,
    );
}

fn sealdrag() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sealdrag"))
}

fn data(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// The example pressure trace through the CLI and both FMUs: named by its stem, the caliper
/// follows the trace's 2 MPa, the pedal column shows the travel the pressure took.
#[test]
fn a_pressure_trace_replays_through_the_cli_and_the_fmus() {
    let out = std::env::temp_dir().join(format!("sealdrag-trace-{}", std::process::id()));
    let o = sealdrag()
        .args(["assess", "--json", "--no-map", "--max-settle", "1"])
        .args(["--set", "grid_nx=8", "--set", "grid_ny=4", "--trace"])
        .arg(data("pressure_trace.csv"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = j["conditions"].as_array().unwrap();
    assert_eq!(rows.len(), 1);
    let r = &rows[0];
    assert_eq!(r["name"], "pressure_trace");
    // The caliper peak is the trace's 2 MPa plus the line's ring where the apply ramp stops
    // at once (fluid inertance on the caliper's compliance, damping ratio ~0.05): 1.7 % here.
    let peak = r["peak_pressure_mpa"].as_f64().unwrap();
    assert!(
        (peak - 2.0).abs() < 0.05,
        "peak caliper pressure {peak} MPa"
    );
    // Released at the end: the caliper back at the reservoir head.
    let residual = r["residual_pressure_mpa"].as_f64().unwrap();
    assert!(residual.abs() < 0.01, "residual {residual} MPa");
    let pedal = r["peak_pedal_mm"].as_f64().unwrap();
    assert!(pedal > 4.0 && pedal < 40.0, "peak pedal {pedal} mm");
    assert!(r["drag"].is_boolean());
    assert!(out.join("report.md").exists());
    assert!(out.join("pressure_trace.csv").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_cli_refuses_a_malformed_trace_in_one_line() {
    let dir = std::env::temp_dir().join(format!("sealdrag-badtrace-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("bad.csv");
    std::fs::write(&f, "time_s,pressure_mpa\n0,0\n0.1,1..2\n").unwrap();
    let o = sealdrag()
        .args(["assess", "--no-map", "--trace"])
        .arg(&f)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains(&format!(
            "{}:3:2: pressure_mpa '1..2' is not a finite number",
            f.display()
        )),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A long trace's history stays within `history_cap` rows whatever the trace's length
/// (issue 23, item 6): past the cap every other sample is dropped and the interval doubled,
/// so a trace twice as long keeps no more rows; the first and last samples stay, and the
/// indices (which read every step) are those of an uncapped run.
#[test]
fn a_long_traces_history_stays_within_its_cap() {
    // Brake events of 0.5 s at 1.5 MPa every 2 s, as a pressure trace of `events` events.
    let trace = |events: usize| {
        let mut csv = String::from("time_s,pressure_mpa\n0,0\n");
        for k in 0..events {
            let t = 2.0 * k as f64;
            for (dt, p) in [(0.5, 0.0), (0.6, 1.5), (1.1, 1.5), (1.2, 0.0)] {
                csv += &format!("{},{p}\n", t + dt);
            }
        }
        parse_trace("t.csv", "t", &csv).unwrap()
    };
    let capped = |cap: usize| {
        let mut s = coarse_setup();
        s.run.history_cap = cap;
        s
    };
    let (short, long) = (trace(2), trace(4));
    let full = run_trace(&capped(1_000_000), &long, &mut |_| {}).unwrap();
    let cap = 400;
    for tr in [&short, &long] {
        let r = run_trace(&capped(cap), tr, &mut |_| {}).unwrap();
        assert!(r.history.len() <= cap + 1, "{} rows", r.history.len());
        assert!(r.history.len() > cap / 2, "{} rows", r.history.len());
        assert!(r.history[0].t_s <= 0.011, "{}", r.history[0].t_s);
        assert_eq!(r.history.last().unwrap().t_s, r.t_end_s);
    }
    let r = run_trace(&capped(cap), &long, &mut |_| {}).unwrap();
    assert!(
        full.history.len() > 2 * cap,
        "{} rows uncapped",
        full.history.len()
    );
    assert_eq!(format!("{:?}", r.indices), format!("{:?}", full.indices));
}
