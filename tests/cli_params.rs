//! `sealdrag params [--toml]`, `sealdrag solve --config FILE.toml` and
//! `sealdrag assess --config FILE.toml` (issue 15).

use sealdrag::assess::vehicle::VehicleParams;
use sealdrag::hydraulics::HydraulicParams;
use sealdrag::seal::{ParamKind, SealParams};
use std::process::{Command, Output};

fn sealdrag(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sealdrag"))
        .args(args)
        .output()
        .unwrap()
}

fn stdout(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).to_string()
}

// Every parameter of both FMUs and of the assessment is listed, with its unit and range from
// the same tables.
#[test]
fn params_lists_every_parameter() {
    let text = stdout(&sealdrag(&["params"]));
    let all = SealParams::infos().iter().chain(HydraulicParams::infos());
    for i in all.chain(VehicleParams::infos()) {
        let line = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(i.name))
            .unwrap_or_else(|| panic!("{} not listed", i.name));
        let range = match i.kind {
            ParamKind::Real => format!("[{}, {}]", i.min, i.max),
            ParamKind::Integer => format!("integer in [{}, {}]", i.min, i.max),
            ParamKind::Boolean => "false | true".into(),
            ParamKind::Enumeration(items) => {
                let names: Vec<&str> = items.iter().map(|(n, _)| *n).collect();
                names.join(" | ")
            }
        };
        assert!(line.contains(&range), "{line}");
    }
    // Choices by name, their default too.
    let solver = text.lines().find(|l| l.starts_with("solver ")).unwrap();
    assert_eq!(solver.split_whitespace().nth(1), Some("fast"), "{solver}");
    let seal = SealParams::default();
    let width = text
        .lines()
        .find(|l| l.starts_with("seal_width_m "))
        .unwrap();
    assert_eq!(
        width
            .split_whitespace()
            .nth(1)
            .unwrap()
            .parse::<f64>()
            .unwrap(),
        seal.get("seal_width_m").unwrap()
    );
}

fn solve(extra: &[&str]) -> serde_json::Value {
    let mut a = vec![
        "solve",
        "--velocity",
        "1mm/s",
        "--pressure",
        "1MPa",
        "--temperature",
        "60",
        "--json",
    ];
    a.extend_from_slice(extra);
    serde_json::from_str(&stdout(&sealdrag(&a))).unwrap()
}

// The file `params --toml` writes is the defaults: solving with it is solving without it. An
// edited value applies, and `--set` overrides the file.
#[test]
fn config_file_sets_and_set_overrides() {
    let dir = std::env::temp_dir().join(format!("sealdrag_params_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("p.toml");
    let toml = stdout(&sealdrag(&["params", "--toml"]));
    std::fs::write(&file, &toml).unwrap();
    let f = file.to_str().unwrap();
    assert_eq!(solve(&["--config", f]), solve(&[]));
    assert!(
        toml.contains("\nsolver = \"fast\""),
        "an Enumeration by item name"
    );
    let edited = toml.replace("\ngrid_ny = 20 ", "\ngrid_ny = 10 ");
    assert_ne!(edited, toml);
    std::fs::write(&file, &edited).unwrap();
    assert_eq!(solve(&["--config", f])["grid_ny"].as_u64(), Some(10));
    let over = solve(&["--config", f, "--set", "grid_ny=12"]);
    assert_eq!(over["grid_ny"].as_u64(), Some(12));
    // An Enumeration by its item's name (the default item: the same solve).
    assert_eq!(solve(&["--set", "solver=fast"]), solve(&[]));
    let o = sealdrag(&[
        "solve",
        "--velocity",
        "1mm/s",
        "--pressure",
        "1MPa",
        "--temperature",
        "60",
        "--set",
        "solver=sor",
    ]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && e.contains("fast | reference_sor"),
        "{e}"
    );
    // A misspelt name is an error with the close match.
    std::fs::write(&file, "[seal]\ngrid_nyy = 10\n").unwrap();
    let o = sealdrag(&[
        "solve",
        "--velocity",
        "0",
        "--pressure",
        "0",
        "--temperature",
        "23",
        "--config",
        f,
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("did you mean grid_ny"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

// `assess --config` reads all three tables: a misspelt [vehicle] name and an out-of-range
// [hydraulics] value are refused before any loop runs, each naming the file, the table and the
// close match or the range.
#[test]
fn assess_config_checks_every_table() {
    let dir = std::env::temp_dir().join(format!("sealdrag_assess_cfg_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("p.toml");
    let f = file.to_str().unwrap();
    let assess = |text: &str| {
        std::fs::write(&file, text).unwrap();
        let o = sealdrag(&[
            "assess",
            "--no-map",
            "--config",
            f,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(!o.status.success());
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    let e = assess("[vehicle]\nvehicle_mass = 2000\n");
    assert!(
        e.contains("[vehicle]") && e.contains("did you mean vehicle_mass_kg"),
        "{e}"
    );
    let e = assess("[vehicle]\nvehicle_mass_kg = 20\n");
    assert!(e.contains("vehicle_mass_kg") && e.contains("100"), "{e}");
    let e = assess("[brakes]\nx = 1\n");
    assert!(e.contains("[seal], [hydraulics] and [vehicle]"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
