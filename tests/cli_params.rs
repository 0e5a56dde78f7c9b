//! `sealdrag params [--toml]` and `sealdrag solve --config FILE.toml` (issue 15).

use sealdrag::hydraulics::HydraulicParams;
use sealdrag::seal::SealParams;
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

// Every parameter of both FMUs is listed once, with its unit and range from the same tables.
#[test]
fn params_lists_every_parameter() {
    let text = stdout(&sealdrag(&["params"]));
    for i in SealParams::infos().iter().chain(HydraulicParams::infos()) {
        let line = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(i.name))
            .unwrap_or_else(|| panic!("{} not listed", i.name));
        assert!(line.contains(&format!("[{}, {}]", i.min, i.max)), "{line}");
    }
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
    let edited = toml.replace("\ngrid_ny = 20.0", "\ngrid_ny = 10.0");
    assert_ne!(edited, toml);
    std::fs::write(&file, &edited).unwrap();
    assert_eq!(solve(&["--config", f])["grid_ny"].as_u64(), Some(10));
    let over = solve(&["--config", f, "--set", "grid_ny=12"]);
    assert_eq!(over["grid_ny"].as_u64(), Some(12));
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
