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
