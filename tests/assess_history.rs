//! The history files of a run (src/assess/history.rs, docs/assessment.md "Time histories"):
//! written while the loop runs, one row per communication step at full rate, at the stated
//! interval by default, and the rows of the in-memory history where both keep the same
//! interval. The Parquet file against an independent reader is python_tests/test_history.py.

use sealdrag::assess::history::{CONDITION_EVERY_S, TRACE_EVERY_S};
use sealdrag::assess::report::{history_csv, history_csv_header};
use sealdrag::assess::{
    Backend, ConditionRun, HistoryFormat, HistoryOut, HistoryWriter, ProfileRule, RunOptions,
    SettleParams, Setup, Trace, VehicleParams, parse_trace, run_trace_into,
};
use sealdrag::cosim::{AdaptiveParams, CosimParams};
use sealdrag::hydraulics::HydraulicParams;
use std::path::{Path, PathBuf};

/// A coarse seal grid and a short settle: the rows, not the physics, are under test.
fn setup(adaptive: bool) -> Setup {
    let mut seal = sealdrag::seal::SealParams::default();
    seal.set("grid_nx", 8.0).unwrap();
    seal.set("grid_ny", 4.0).unwrap();
    Setup {
        seal,
        hydraulics: HydraulicParams::default(),
        cosim: CosimParams {
            adaptive: adaptive.then(AdaptiveParams::default),
            ..CosimParams::default()
        },
        vehicle: VehicleParams::default(),
        rule: ProfileRule::default(),
        run: RunOptions {
            settle: SettleParams {
                min_settle_s: 0.3,
                max_settle_s: 1.0,
                ..SettleParams::default()
            },
            ..RunOptions::default()
        },
        backend: Backend::InProcess,
        fmu_dir: sealdrag::cosim::fmu::default_fmu_dir(),
        jobs: 1,
    }
}

/// Two brake events of 0.5 s at 1.5 MPa, 2 s apart, as a pressure trace.
fn trace() -> Trace {
    let mut csv = String::from("time_s,pressure_mpa\n0,0\n");
    for t in [0.0, 2.0] {
        for (dt, p) in [(0.3, 0.0), (0.4, 1.5), (0.9, 1.5), (1.0, 0.0)] {
            csv += &format!("{},{p}\n", t + dt);
        }
    }
    parse_trace("t.csv", "t", &csv).unwrap()
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sealdrag_history_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The trace through `setup` with its history files in `dir` every `every` ticks.
fn run(setup: &Setup, dir: &Path, every: u64, formats: &[HistoryFormat]) -> ConditionRun {
    let mut files = HistoryWriter::create(dir, "t", every, formats).unwrap();
    let r = run_trace_into(setup, &trace(), &mut files, &mut |_| {}).unwrap();
    let written = files.finish().unwrap();
    assert_eq!(written.len(), formats.len());
    r
}

/// The times of a history CSV's rows, after checking its header.
fn csv_times(path: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let (header, rows) = text.split_once('\n').unwrap();
    assert_eq!(format!("{header}\n"), history_csv_header());
    rows.lines()
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect()
}

/// `--history-every 0`: a row for every communication step the master took, at the fixed
/// step (a step per 0.1 ms tick) and with the variable-step master (fewer steps than ticks),
/// the last at the end of the run.
#[test]
fn full_rate_has_one_row_per_communication_step() {
    let full = HistoryOut {
        every_s: Some(0.0),
        ..HistoryOut::default()
    };
    for adaptive in [false, true] {
        let s = setup(adaptive);
        let dir = temp_dir(&format!("full_{adaptive}"));
        let every = full.every_ticks(true, s.cosim.step_s);
        assert_eq!(every, 1);
        let r = run(&s, &dir, every, &[HistoryFormat::Csv]);
        let t = csv_times(&dir.join("t.csv"));
        assert_eq!(t.len() as u64, r.steps, "adaptive {adaptive}");
        assert!(t.windows(2).all(|w| w[1] > w[0]), "adaptive {adaptive}");
        assert!((t.last().unwrap() - r.t_end_s).abs() < 1e-9);
        let ticks = (r.t_end_s / s.cosim.step_s).round() as u64;
        if adaptive {
            assert!(r.steps < ticks / 2, "{} steps of {ticks} ticks", r.steps);
        } else {
            assert_eq!(r.steps, ticks);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// A trace's default interval, 10 ms: at the fixed step of 0.1 ms the rows are at exactly
/// 0.01, 0.02, ... s (the CSV's 6 decimals), then the last step.
#[test]
fn a_traces_default_interval_is_10_ms() {
    let s = setup(false);
    let dir = temp_dir("default");
    let every = HistoryOut::default().every_ticks(true, s.cosim.step_s);
    assert_eq!(every, 100);
    let r = run(&s, &dir, every, &[HistoryFormat::Csv]);
    let t = csv_times(&dir.join("t.csv"));
    let whole = (r.t_end_s / TRACE_EVERY_S + 1e-9).floor() as usize;
    let on_grid = t.len() - usize::from(whole as f64 * TRACE_EVERY_S < r.t_end_s - 1e-9);
    assert_eq!(on_grid, whole, "{} rows to {} s", t.len(), r.t_end_s);
    for (k, t) in t[..on_grid].iter().enumerate() {
        assert!(
            (t - (k + 1) as f64 * TRACE_EVERY_S).abs() < 1e-9,
            "row {k}: {t}"
        );
    }
    assert!((t.last().unwrap() - r.t_end_s).abs() < 1e-9);
    let _ = std::fs::remove_dir_all(&dir);
}

/// At the conditions' default interval (1 ms, the in-memory history's `record_every` of 10
/// steps) and below the cap, the streamed CSV is byte for byte the CSV of the run's own
/// history: the files keep the rows the report wrote before they were streamed.
#[test]
fn streamed_rows_at_1_ms_are_the_in_memory_history() {
    let s = setup(false);
    let dir = temp_dir("same");
    let every = HistoryOut::default().every_ticks(false, s.cosim.step_s);
    assert_eq!(every, s.run.record_every);
    assert!((every as f64 * s.cosim.step_s - CONDITION_EVERY_S).abs() < 1e-12);
    let r = run(&s, &dir, every, &[HistoryFormat::Csv]);
    assert!(r.history.len() < s.run.history_cap);
    let streamed = std::fs::read_to_string(dir.join("t.csv")).unwrap();
    assert_eq!(streamed, history_csv(&r.history));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A file is under `<name>.part` until the writer finishes: a run that stops leaves no file
/// that looks complete.
#[test]
fn an_unfinished_writer_leaves_only_part_files() {
    let dir = temp_dir("part");
    let w = HistoryWriter::create(&dir, "t", 1, &[HistoryFormat::Csv]).unwrap();
    drop(w);
    assert!(dir.join("t.csv.part").is_file());
    assert!(!dir.join("t.csv").exists());
    let w = HistoryWriter::create(&dir, "t", 1, &[HistoryFormat::Csv]).unwrap();
    w.finish().unwrap();
    assert!(dir.join("t.csv").is_file());
    assert!(!dir.join("t.csv.part").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Parquet file holds the CSV's columns and rows, in row groups of at most
/// `ROW_GROUP_ROWS` (this run has more rows than one group).
#[cfg(feature = "parquet")]
#[test]
fn the_parquet_file_has_the_csvs_columns_and_rows() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use sealdrag::assess::report::HISTORY_COLUMNS;
    let s = setup(false);
    let dir = temp_dir("parquet");
    let r = run(&s, &dir, 1, &[HistoryFormat::Csv, HistoryFormat::Parquet]);
    let rows = csv_times(&dir.join("t.csv")).len();
    assert!(rows > sealdrag::assess::history::ROW_GROUP_ROWS, "{rows}");
    let file = std::fs::File::open(dir.join("t.parquet")).unwrap();
    let reader = SerializedFileReader::new(file).unwrap();
    let meta = reader.metadata();
    assert_eq!(meta.file_metadata().num_rows() as u64, r.steps);
    assert_eq!(meta.file_metadata().num_rows() as usize, rows);
    assert!(meta.num_row_groups() >= 2);
    let names: Vec<&str> = meta
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name())
        .collect();
    assert_eq!(names, HISTORY_COLUMNS);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The command refuses a negative interval before running anything, naming the option.
#[test]
fn a_negative_interval_is_refused_by_name() {
    let dir = temp_dir("cli");
    let t = dir.join("t.csv");
    std::fs::write(&t, "time_s,pressure_mpa\n0,0\n1,1\n").unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_sealdrag"))
        .args(["assess", "--backend", "in-process", "--history-every=-1"])
        .arg("--trace")
        .arg(&t)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("--history-every -1: expected"), "{err}");
    assert!(!dir.join("out").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
