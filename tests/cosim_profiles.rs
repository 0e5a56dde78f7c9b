//! Closed loops of the two packaged FMUs in the project's master (`sealdrag::cosim`, Gauss–Seidel,
//! hydraulics first) over the pedal profiles of issue 11 item 3b: apply rates 2–50 mm/s,
//! releases 0.1–5 s, maximum travel 10–60 mm, pedal ratio 2–6, seal at 23 and 80 °C, h = 0.1 ms.
//!
//! The profiles are `tests/data/pedal_profiles.json`, the same file the Python masters read
//! (`python_tests/test_closed_loop_profiles.py`: fmpy Gauss–Seidel and Jacobi, libcosim). Each
//! loop must reach its end time with no step refused (a seal discard is a `CosimError::Seal`
//! naming the seal's inputs). Three full-length profiles the Python loops leave out
//! (`long_profiles`): the slow-apply/long-travel corner (2 mm/s to 60 mm, 30 s of apply,
//! `#[ignore]`d: run it with `-- --ignored`), issue 11's reported run (6 mm/s to 30 mm, hold
//! 3 s, release in 1 s) unreduced, and the 60 mm / ratio 2 apply at 80 °C released in 5 s from
//! 14 MPa (above ~12 MPa at 80 °C the seal's steps cost 5–8 ms each).
//! Run with `--nocapture` for the table row of each (peak pressure, final retraction and
//! clearance).

use sealdrag::assess::PedalProfile;
use sealdrag::cosim::{CosimParams, fmu};
use sealdrag::hydraulics::HydraulicParams;
use sealdrag::seal::SealParams;
use sealdrag::units::KELVIN_OFFSET;
use std::path::PathBuf;

use crate::common::fmus;

const SPEC: &str = include_str!("data/pedal_profiles.json");

/// The FMUs of this test build, packaged into a directory of this test's own (the Python
/// tests use target/fmu; a repackaging under their feet must not happen).
fn fmu_dir() -> PathBuf {
    fmus::packaged_into("fmu-profiles-test")
}

struct Profile {
    name: String,
    apply_rate_mmps: f64,
    max_travel_mm: f64,
    hold_s: f64,
    release_s: f64,
    pedal_ratio: f64,
    temperature_c: f64,
    settle_s: f64,
    /// False in the free-play corner (10 mm at ratio 6: 1.7 mm of master travel).
    builds_pressure: bool,
}

fn spec() -> serde_json::Value {
    serde_json::from_str(SPEC).expect("tests/data/pedal_profiles.json")
}

fn profile(name: &str) -> (Profile, f64, f64) {
    let j = spec();
    let h = j["step_s"].as_f64().unwrap();
    let lead_in = j["lead_in_s"].as_f64().unwrap();
    let all = j["profiles"]
        .as_array()
        .unwrap()
        .iter()
        .chain(j["long_profiles"].as_array().unwrap());
    let p = all
        .into_iter()
        .find(|p| p["name"] == name)
        .unwrap_or_else(|| panic!("no profile {name}"));
    let f = |k: &str| p[k].as_f64().unwrap_or_else(|| panic!("{name}: {k}"));
    (
        Profile {
            name: name.into(),
            apply_rate_mmps: f("apply_rate_mmps"),
            max_travel_mm: f("max_travel_mm"),
            hold_s: f("hold_s"),
            release_s: f("release_s"),
            pedal_ratio: f("pedal_ratio"),
            temperature_c: f("temperature_c"),
            settle_s: f("settle_s"),
            builds_pressure: p["builds_pressure"].as_bool().expect("builds_pressure"),
        },
        h,
        lead_in,
    )
}

/// Pedal travel: 0 until the lead-in, linear to the peak at the apply rate, held, linear back
/// to 0 over the release, 0 while settling (as `knots` in the Python module).
fn pedal(p: &Profile, lead_in: f64) -> (PedalProfile, f64) {
    let x = p.max_travel_mm * 1e-3;
    let t1 = lead_in + p.max_travel_mm / p.apply_rate_mmps;
    let t2 = t1 + p.hold_s;
    let t3 = t2 + p.release_s;
    let prof = PedalProfile {
        name: p.name.clone(),
        knots: vec![(0.0, 0.0), (lead_in, 0.0), (t1, x), (t2, x), (t3, 0.0)],
        braking_start_s: lead_in,
        braking_end_s: t3,
        release_rate_mmps: p.max_travel_mm / p.release_s,
        hold_s: p.hold_s,
    };
    (prof, t3 + p.settle_s)
}

/// Run one profile through both FMUs in the project's master; panic on any refused step.
fn run(name: &str) {
    let (p, h, lead_in) = profile(name);
    let (prof, t_end) = pedal(&p, lead_in);
    let hyd = HydraulicParams {
        pedal_ratio: p.pedal_ratio,
        ..HydraulicParams::default()
    };
    let params = CosimParams {
        step_s: h,
        seal_temperature_k: p.temperature_c + KELVIN_OFFSET,
        ..CosimParams::default()
    };
    let mut sim = fmu::load(&fmu_dir(), &SealParams::default(), &hyd, params).unwrap();
    let n = (t_end / h).round() as u64;
    let mut peak = f64::NEG_INFINITY;
    let mut x_max = f64::NEG_INFINITY;
    let mut last = *sim.last();
    for k in 0..n {
        let t = (k + 1) as f64 * h;
        last = sim.step(prof.travel_m(t)).unwrap_or_else(|e| {
            panic!(
                "{name}: the loop stopped at step {k} (t = {:.4} s): {e}",
                k as f64 * h
            )
        });
        peak = peak.max(last.hydraulics.caliper_pressure_pa);
        x_max = x_max.max(last.hydraulics.piston_displacement_m);
    }
    // Reached the end time, every step accepted.
    assert!(
        (sim.time_s() - t_end).abs() < 1e-9,
        "{name}: {}",
        sim.time_s()
    );
    assert!((last.t_s - t_end).abs() < 1e-9);
    assert!(
        last.seal.friction_force_n.is_finite() && last.hydraulics.brake_clearance_m.is_finite()
    );
    // The loop closed: the pedal built pressure (not in the free-play corner).
    if p.builds_pressure {
        assert!(peak > 1e5, "{name}: peak pressure {peak} Pa");
    }
    // As the Python module prints it: how far the piston came back from its furthest
    // extension (hydraulics), the seal's own retraction output, the inner pad clearance.
    println!(
        "{:<26} {:<17} completed true  steps {n:>6}/{n:<6} peak {:7.3} MPa  piston back {:8.2} um  seal retraction {:7.2} um  clearance {:8.2} um",
        name,
        "rust-master",
        peak / 1e6,
        (x_max - last.hydraulics.piston_displacement_m) * 1e6,
        last.seal.retraction_m * 1e6,
        last.hydraulics.brake_clearance_m * 1e6
    );
}

#[test]
fn the_profiles_are_the_python_ones_and_cover_the_envelope() {
    let j = spec();
    let ps = j["profiles"].as_array().unwrap();
    for (key, lo, hi) in [
        ("apply_rate_mmps", 2.0, 50.0),
        ("release_s", 0.1, 5.0),
        ("max_travel_mm", 10.0, 60.0),
        ("pedal_ratio", 2.0, 6.0),
    ] {
        let v: Vec<f64> = ps.iter().map(|p| p[key].as_f64().unwrap()).collect();
        let (min, max) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        assert_eq!((min, max), (lo, hi), "{key}");
    }
    let temps: Vec<f64> = ps
        .iter()
        .map(|p| p["temperature_c"].as_f64().unwrap())
        .collect();
    assert!(temps.contains(&23.0) && temps.contains(&80.0));
    // One test below per profile (a profile added to the file needs its test).
    let names: Vec<&str> = ps
        .iter()
        .chain(j["long_profiles"].as_array().unwrap())
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, TESTED);
}

const TESTED: [&str; 9] = [
    "slow-apply-slow-release",
    "fast-long-snap",
    "fast-long-slow-release",
    "fast-short-snap",
    "issue-11-interior",
    "stiff-map-release",
    "slow-apply-long-travel-full",
    "issue-11-reported-full",
    "fast-long-slow-release-full",
];

#[test]
fn slow_apply_slow_release() {
    run(TESTED[0]);
}

#[test]
fn fast_long_snap() {
    run(TESTED[1]);
}

#[test]
fn fast_long_slow_release() {
    run(TESTED[2]);
}

#[test]
fn fast_short_snap() {
    run(TESTED[3]);
}

#[test]
fn issue_11_interior() {
    run(TESTED[4]);
}

#[test]
fn stiff_map_release() {
    run(TESTED[5]);
}

#[test]
#[ignore = "30 s of slow apply, 365 500 steps: cargo test --release --test cosim_profiles -- --ignored"]
fn slow_apply_long_travel_full() {
    run(TESTED[6]);
}

#[test]
fn issue_11_reported_full() {
    run(TESTED[7]);
}

#[test]
fn fast_long_slow_release_full() {
    run(TESTED[8]);
}
