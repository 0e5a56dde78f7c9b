//! `sealdrag bench` as a user runs it (issue 15): from any working directory it finds (or
//! packages) the FMUs beside the executable, and it prints only the items it ran.

use std::process::Command;

use crate::common::fmus;

#[test]
fn bench_from_another_directory_prints_only_what_ran() {
    // The FMUs `sealdrag package` would write, from this test build's cdylib (cargo test does
    // not put libsealdrag.so where `sealdrag package` looks for it).
    let dir = fmus::packaged();
    // ... which is where bench looks: target/fmu beside the binary's target/<profile>/.
    let exe = std::path::PathBuf::from(env!("CARGO_BIN_EXE_sealdrag"));
    assert_eq!(dir, exe.parent().unwrap().parent().unwrap().join("fmu"));
    let cwd = std::env::temp_dir().join(format!("sealdrag_bench_{}", std::process::id()));
    std::fs::create_dir_all(&cwd).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_sealdrag"))
        .current_dir(&cwd)
        .args(["bench", "--items", "4", "--duration-s", "0.01"])
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&cwd);
    let (out, err) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert!(o.status.success(), "{err}");
    // Item 4 went through the packaged FMU, not the in-process fallback.
    assert!(out.contains("4. condition-2-like input"), "{out}");
    assert!(
        out.contains("packaged SealDrag.fmu through its C ABI"),
        "{out}\n{err}"
    );
    // Items 1-3 did not run: no tables of NaN for them.
    for absent in ["1.", "2.", "3.", "axisymmetric", "NaN"] {
        assert!(
            !out.lines()
                .any(|l| l.trim_start().starts_with(absent) || l.contains("NaN")),
            "`{absent}` in:\n{out}"
        );
    }
    // An item that does not exist is an error, not an empty run.
    let o = Command::new(env!("CARGO_BIN_EXE_sealdrag"))
        .args(["bench", "--items", "9"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("no item 9"));
}

/// Item 6 (the Monte Carlo's cost, issue 23) at 2 samples: its keys with their targets, and
/// `mc_wall_s_200x3` only when the sweep has the 200 samples its target is for.
#[test]
fn bench_item_6_reports_the_monte_carlo_keys() {
    let o = Command::new(env!("CARGO_BIN_EXE_sealdrag"))
        .args(["bench", "--items", "6", "--mc-samples", "2", "--json"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let targets = &v["targets"];
    for key in ["loop_cpu_s_condition_2", "mc_scaling_2_over_1"] {
        let t = &targets[key];
        assert!(t["value"].as_f64().is_some_and(|x| x > 0.0), "{key}: {t}");
        assert!(t["pass"].is_boolean(), "{key}: {t}");
    }
    assert_eq!(targets["loop_cpu_s_condition_2"]["target"], "<= 0.1");
    assert!(targets.get("mc_wall_s_200x3").is_none(), "{targets}");
    let mc = &v["monte_carlo"];
    assert_eq!(mc["samples"], 2);
    assert!(
        mc["wall_s_2_workers"].as_f64().is_some_and(|x| x > 0.0),
        "{mc}"
    );
    assert!(
        mc["loop_cpu_s_condition_2_fixed_step"]
            .as_f64()
            .is_some_and(|x| x > 0.0)
    );
    assert_eq!(v["items_run"], serde_json::json!([6]));
}

/// Item 7 (a long trace's wall time and peak memory, issue 23) on a 60 s trace: its figures
/// from the child process, and no targets, which are for the hour only.
#[test]
fn bench_item_7_reports_the_long_traces_figures() {
    let o = Command::new(env!("CARGO_BIN_EXE_sealdrag"))
        .args(["bench", "--items", "7", "--trace-s", "60", "--json"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let t = &v["long_trace"];
    assert_eq!(t["trace_s"], 60.0);
    // 198 events an hour, in proportion.
    assert_eq!(t["events"], 3);
    for key in ["wall_s", "peak_rss_mb"] {
        assert!(t[key].as_f64().is_some_and(|x| x > 0.0), "{key}: {t}");
    }
    // A 60 s CSV at 10 ms: 6000 rows and more of settling, ~200 B each.
    assert!(
        t["csv_bytes"].as_u64().is_some_and(|b| b > 6000 * 150),
        "{t}"
    );
    assert!(v["targets"].get("trace_hour_wall_s").is_none(), "{v}");
    assert_eq!(v["items_run"], serde_json::json!([7]));
}
