//! The FMUs packaged from the cdylib of this very test build, and the inputs of the FMU
//! comparison tests.

use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

/// target/<profile>/ of the running test binary (target/<profile>/deps/<test>).
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .and_then(|d| d.parent())
        .expect("test binary in target/<profile>/deps")
        .to_path_buf()
}

/// The cdylib cargo built for this test run. `cargo test` builds the lib's cdylib into
/// target/<profile>/deps/ but does not copy it up to target/<profile>/ (only `cargo build`
/// does), so take whichever of the two is newer.
pub fn cdylib() -> PathBuf {
    let name = sealdrag::package::LIB_FILE;
    let candidates = [
        profile_dir().join("deps").join(name),
        profile_dir().join(name),
    ];
    let newest = candidates
        .iter()
        .filter_map(|p| Some((std::fs::metadata(p).ok()?.modified().ok()?, p.clone())))
        .max();
    match newest {
        Some((_, p)) => p,
        None => panic!(
            "no {name} in {}: build the cdylib first (`cargo build --release --lib`; scripts/test.sh does)",
            profile_dir().display()
        ),
    }
}

/// Package once per test binary into target/fmu and return that directory.
pub fn packaged() -> PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let out = profile_dir().parent().expect("target dir").join("fmu");
        sealdrag::package::package_all(&cdylib(), &out).expect("packaging");
        out
    })
    .clone()
}

/// Package once per test binary into target/<profile>/`name`: for tests that must not share
/// target/fmu (the Python tests use it; a repackaging under their feet must not happen).
pub fn packaged_into(name: &str) -> PathBuf {
    static DIRS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
    let out = profile_dir().join(name);
    let mut done = DIRS.lock().unwrap_or_else(|e| e.into_inner());
    if !done.contains(&out) {
        sealdrag::package::package_all(&cdylib(), &out).expect("packaging");
        done.push(out.clone());
    }
    out
}

pub fn seal_fmu() -> PathBuf {
    packaged().join("SealDrag.fmu")
}

pub fn hydraulics_fmu() -> PathBuf {
    packaged().join("BrakeHydraulics.fmu")
}

/// The input profile of the comparison tests at step k (h = 1e-4 s): a 20 Hz velocity
/// oscillation of 2 mm/s (the piston reverses every 25 ms) under a pressure pulse up to
/// 4 MPa over 0.1 s (inside the 1-5 MPa range of the DESIGN §3 estimates).
pub fn input_profile(k: usize) -> (f64, f64) {
    let t = k as f64 * 1e-4;
    let v = 2e-3 * (2.0 * std::f64::consts::PI * 20.0 * t).sin();
    let p = 4e6 * (std::f64::consts::PI * t / 0.1).sin().max(0.0);
    (v, p)
}

/// A coarse contact grid (8 x 4) keeps 1,000 solver steps cheap; the comparison is about
/// the binding, not the resolution. (name, value) pairs set on both sides (Integer
/// parameters of the FMU).
pub const COARSE_GRID: [(&str, i32); 2] = [("grid_nx", 8), ("grid_ny", 4)];
