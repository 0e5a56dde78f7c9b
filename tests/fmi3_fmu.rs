//! The FMI 3.0 FMUs (`<out>/fmi3/`, issue 24): their layout and description, generated from
//! the same declaration as the FMI 2.0 ones; the closed loop of the two FMI 3.0 FMUs in our
//! master through our FMI 3.0 importer against the FMI 2.0 loop; FMU states and discards;
//! SealDrag's early return at the stick/slip event and its contact-field arrays.

use std::io::Read;

use sealdrag::cosim::{CosimParams, fmu};
use sealdrag::fmi3::import::{Description3, Fmu3Slave};

use crate::common::{self, coarse_params, fmus};

fn fmi3_dir() -> std::path::PathBuf {
    fmus::packaged_into("fmu-fmi3-test")
}

/// The closed loop of the FMI 3.0 FMUs packaged under `dir`, on the coarse seal.
fn load3(dir: &std::path::Path, params: CosimParams) -> fmu::Fmu3CoSimulation {
    fmu::load3(
        &dir.join(sealdrag::package::FMI3_DIR),
        &coarse_params(),
        &Default::default(),
        params,
    )
    .unwrap()
}

fn entry(fmu: &std::path::Path, name: &str) -> Option<Vec<u8>> {
    let f = std::fs::File::open(fmu).unwrap();
    let mut z = zip::ZipArchive::new(f).unwrap();
    let mut e = z.by_name(name).ok()?;
    let mut data = Vec::new();
    e.read_to_end(&mut data).unwrap();
    Some(data)
}

#[test]
fn fmi3_fmus_carry_the_generated_description_and_the_linux_binary() {
    let dir = fmi3_dir().join(sealdrag::package::FMI3_DIR);
    for d3 in sealdrag::models::FMI3_DESCRIPTORS {
        let desc = d3.model;
        let fmu = dir.join(format!("{}.fmu", desc.model_identifier));
        let xml = String::from_utf8(entry(&fmu, "modelDescription.xml").unwrap()).unwrap();
        assert_eq!(xml, d3.model_description_xml);
        // The token is the content hash of the description with the placeholder.
        let token = &d3.instantiation_token;
        let source = xml.replacen(token, "@CONTENT_GUID@", 1);
        let (hashed, _) =
            sealdrag::content_guid::content_hash_attr(&source, "instantiationToken").unwrap();
        assert_eq!(&hashed, token);
        assert_ne!(*token, desc.guid, "FMI 3.0 token equal to the FMI 2.0 GUID");
        let bin = format!("binaries/x86_64-linux/{}.so", desc.model_identifier);
        assert!(
            entry(&fmu, &bin).is_some_and(|b| b.starts_with(b"\x7fELF")),
            "{bin}"
        );
        assert!(entry(&fmu, "binaries/linux64/SealDrag.so").is_none());
        // Every FMI 2.0 variable is there with its value reference, its FMI 3.0 type and unit,
        // and besides them only the independent variable `time` and the arrays of
        // modelDescription/fmi3/ (SealDrag's three contact fields, sized by grid_ny).
        let d = Description3::parse(&xml).unwrap();
        assert_eq!(
            d.variables.len(),
            desc.variables.len() + 1 + d3.arrays.len()
        );
        assert_eq!(d.might_return_early, d3.might_return_early);
        let sd = desc.model_identifier == "SealDrag";
        assert_eq!(d3.might_return_early, sd, "{}", desc.model_identifier);
        assert_eq!(d3.arrays.len(), if sd { 3 } else { 0 });
        for a in d3.arrays {
            let v = d.variables.iter().find(|v| v.name == a.name).unwrap();
            assert_eq!(
                (v.vr, v.dimensions.as_slice()),
                (a.vr, &[a.dimension_vr][..])
            );
            let dim = desc
                .variables
                .iter()
                .find(|v| v.vr == a.dimension_vr)
                .unwrap();
            assert_eq!(dim.name, "grid_ny");
        }
        assert_eq!(
            (d.variables[0].name.as_str(), d.variables[0].vr),
            ("time", d3.time_vr)
        );
        let doc = roxmltree::Document::parse(&xml).unwrap();
        for v in desc.variables {
            let e = doc
                .descendants()
                .find(|n| n.attribute("name") == Some(v.name))
                .unwrap_or_else(|| panic!("{} missing", v.name));
            let want = match v.ty {
                _ if d3.structural.contains(&v.vr) => "UInt64",
                sealdrag::fmi2::VarType::Real => "Float64",
                sealdrag::fmi2::VarType::Integer => "Int32",
                sealdrag::fmi2::VarType::Boolean => "Boolean",
                sealdrag::fmi2::VarType::Enumeration => "Enumeration",
                sealdrag::fmi2::VarType::String => "String",
            };
            assert_eq!(e.tag_name().name(), want, "{}", v.name);
            assert_eq!(
                e.attribute("valueReference"),
                Some(v.vr.to_string().as_str())
            );
            assert_eq!(e.attribute("unit"), v.unit, "{}", v.name);
            assert_eq!(e.attribute("displayUnit"), v.display_unit, "{}", v.name);
        }
    }
}

/// The largest difference of the two loops' declared outputs over the run, relative to each
/// output's range over the run (a constant output: relative to 1).
#[test]
fn fmi3_loop_equals_the_fmi2_loop() {
    let dir = fmi3_dir();
    let params = CosimParams::default();
    let mut a = fmu::load(&dir, &coarse_params(), &Default::default(), params.clone()).unwrap();
    let mut b = load3(&dir, params);
    let (mut ra, mut rb) = (Vec::new(), Vec::new());
    // 0.4 s of the 15 mm pedal triangle (apply, stick, slide, release), 0.1 ms steps.
    for k in 1..=4000 {
        let pedal = common::pedal_triangle(k as f64 * 1e-4, 0.2);
        match (a.step(pedal), b.step(pedal)) {
            (Ok(sa), Ok(sb)) => {
                let row = |s: &sealdrag::cosim::Sample| {
                    let mut r = common::hyd_key(&s.hydraulics).to_vec();
                    r.extend(common::seal_key(&s.seal));
                    r
                };
                ra.push(row(&sa));
                rb.push(row(&sb));
            }
            (Err(ea), Err(eb)) => {
                eprintln!("both loops stopped at step {k}: {ea} / {eb}");
                break;
            }
            (x, y) => panic!("step {k}: FMI 2.0 {x:?} vs FMI 3.0 {y:?}"),
        }
    }
    assert!(ra.len() >= 300, "only {} steps compared", ra.len());
    let mut worst = (0.0f64, 0usize);
    for j in 0..ra[0].len() {
        let col = |r: &Vec<Vec<f64>>| r.iter().map(|x| x[j]).collect::<Vec<_>>();
        let (ca, cb) = (col(&ra), col(&rb));
        let lo = ca.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ca.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let range = if hi > lo { hi - lo } else { 1.0 };
        let d = ca
            .iter()
            .zip(&cb)
            .map(|(x, y)| (x - y).abs() / range)
            .fold(0.0, f64::max);
        if d >= worst.0 {
            worst = (d, j);
        }
    }
    eprintln!(
        "FMI 3.0 vs FMI 2.0 loop: {} steps, 16 outputs, largest difference {:e} of the range (output {})",
        ra.len(),
        worst.0,
        worst.1
    );
    assert!(worst.0 <= 1e-12, "{worst:?}");
}

/// SealDrag alone through the FMI 3.0 importer, initialised at t = 0 with its defaults on the
/// coarse grid, extending at 2 mm/s under 2 MPa.
fn seal3() -> Fmu3Slave {
    let mut s = seal3_instantiated("seal3", false);
    s.enter_initialization_mode(0.0, None).unwrap();
    s.exit_initialization_mode().unwrap();
    s.set_float64("piston_velocity", 2e-3).unwrap();
    s.set_float64("seal_pressure", 2e6).unwrap();
    s
}

/// SealDrag instantiated on the coarse grid (grid_ny, a structural parameter, through
/// Configuration Mode), not yet initialised.
fn seal3_instantiated(name: &str, early_return_allowed: bool) -> Fmu3Slave {
    let dir = fmi3_dir().join(sealdrag::package::FMI3_DIR);
    let mut s = Fmu3Slave::load(&dir.join("SealDrag.fmu"), name, early_return_allowed).unwrap();
    for (n, v) in fmus::COARSE_GRID {
        if n == "grid_ny" {
            s.set_structural(n, v as u64).unwrap();
        } else {
            s.set_int32(n, v).unwrap();
        }
    }
    s
}

#[test]
fn fmi3_state_round_trip_and_variable_steps() {
    let mut s = seal3();
    // Variable communication steps (canHandleVariableCommunicationStepSize): 1, 2 and 0.5 ms
    // land on 3.5 ms, the FMU's own `time` says so.
    for h in [1e-3, 2e-3, 0.5e-3] {
        let r = s.do_step(h).unwrap();
        assert_eq!((r.status, r.early_return), (0, false));
        assert_eq!(r.last_successful_time, s.time());
    }
    assert!((s.time() - 3.5e-3).abs() < 1e-15);
    assert_eq!(s.get_float64("time").unwrap(), s.time());
    // A state saved here, serialized and deserialized, gives the same next step as the
    // instance itself.
    let saved = s.get_state().unwrap();
    let blob = s.serialize(&saved).unwrap();
    let t0 = s.time();
    s.do_step(1e-3).unwrap();
    let direct = s.get_float64("friction_force").unwrap();
    let restored = s.deserialize(&blob).unwrap();
    s.set_state(&restored, t0).unwrap();
    assert_eq!(s.get_float64("time").unwrap(), t0);
    s.do_step(1e-3).unwrap();
    assert_eq!(s.get_float64("friction_force").unwrap(), direct);
    // The same checked blob: one flipped payload byte is refused.
    let mut bad = blob.clone();
    let last = bad.len() - 1;
    bad[last] ^= 1;
    assert!(s.deserialize(&bad).is_err());
    s.free_state(saved).unwrap();
    s.free_state(restored).unwrap();
}

#[test]
fn fmi3_discarded_step_leaves_the_state_as_before() {
    let mut s = seal3();
    s.do_step(1e-3).unwrap();
    let before: Vec<f64> = ["friction_force", "seal_deflection", "retraction"]
        .iter()
        .map(|n| s.get_float64(n).unwrap())
        .collect();
    let t = s.time();
    // A step longer than the piston's stroke allows at this speed is discarded (the model's
    // domain, see the SealDrag documentation): 0.2 m/s for 1 s is 0.2 m.
    s.set_float64("piston_velocity", 0.2).unwrap();
    let r = s.do_step(1.0).unwrap();
    assert_eq!(r.status, 2, "expected fmi3Discard, got {r:?}");
    assert!(
        !r.terminate_simulation,
        "a retryable discard asks to terminate"
    );
    // Still in Step Mode, time and outputs as before the call.
    assert_eq!(r.last_successful_time, t);
    assert_eq!(s.time(), t);
    assert_eq!(s.get_float64("time").unwrap(), t);
    let after: Vec<f64> = ["friction_force", "seal_deflection", "retraction"]
        .iter()
        .map(|n| s.get_float64(n).unwrap())
        .collect();
    assert_eq!(before, after);
    // And it goes on from there without restoring anything.
    s.set_float64("piston_velocity", 2e-3).unwrap();
    assert_eq!(s.do_step(1e-3).unwrap().status, 0);
    assert!(s.time() > t);
}

/// The seal shear stiffness k_t of the early-return test [N/m] (given, not derived from G(T)).
const KT: f64 = 2e5;
/// Its piston velocity once driven [m/s].
const DRIVE: f64 = 10e-3;

/// SealDrag on the coarse grid with k_t = [`KT`], held at rest under 2 MPa for 5 ms (stuck),
/// then driven at [`DRIVE`]: `early` may return early, `plain` and `fine` may not.
fn stuck_then_driven(name: &str, early: bool) -> Fmu3Slave {
    let mut s = seal3_instantiated(name, early);
    s.set_float64("seal_shear_stiffness_n_per_m", KT).unwrap();
    s.enter_initialization_mode(0.0, None).unwrap();
    s.exit_initialization_mode().unwrap();
    s.set_float64("seal_pressure", 2e6).unwrap();
    for _ in 0..5 {
        let r = s.do_step(1e-3).unwrap();
        // No stick/slip change at rest: no early return, whatever the master allows.
        assert_eq!((r.status, r.early_return), (0, false), "{name}");
    }
    assert!(s.get_boolean("stuck").unwrap(), "{name}: not stuck at rest");
    s.set_float64("piston_velocity", DRIVE).unwrap();
    s
}

fn seal_outputs(s: &mut Fmu3Slave) -> Vec<f64> {
    [
        "friction_force",
        "seal_deflection",
        "retraction",
        "breakaway_force",
    ]
    .iter()
    .map(|n| s.get_float64(n).unwrap())
    .collect()
}

/// Early return (mightReturnEarlyFromDoStep, issue 24): one long communication step H that
/// starts stuck and slips inside returns at the stick -> slip event. The FMU's internal step is
/// H / EARLY_RETURN_SUBSTEPS (64); a run in fixed steps of that size without early return
/// sees `stuck` flip at t_f, and the returned time must be within one internal step of it.
/// The instance is then in the state of that time: stepping on in internal steps reaches the
/// fixed-step run's outputs at H. Without earlyReturnAllowed the same step runs to its end.
/// A hand check of the time: the seal sticks while k_t·|e| <= F_b (the return mapping,
/// src/seal/stickslip.rs), its shear e grows by v·t from e0 = −F(t0)/k_t, so it slips at
/// t0 + (F_b + F(t0))/(k_t·v), with F_b the breakaway output (constant while stuck at rest
/// pressure, to 1e-6 N here).
#[test]
fn fmi3_early_return_stops_at_the_stick_slip_event_within_one_internal_step() {
    let h = 80e-3;
    let n = sealdrag::fmi3::EARLY_RETURN_SUBSTEPS;
    let dt = h / f64::from(n);
    let mut early = stuck_then_driven("early", true);
    let mut plain = stuck_then_driven("plain", false);
    let mut fine = stuck_then_driven("fine", false);
    let t0 = early.time();
    let start = seal_outputs(&mut early);
    assert_eq!(start, seal_outputs(&mut fine));
    let (f0, fb) = (start[0], start[3]);
    let t_hand = t0 + (fb + f0) / (KT * DRIVE);

    let r = early.do_step(h).unwrap();
    assert_eq!(r.status, 0, "{r:?}");
    assert!(
        r.early_return,
        "no early return over {h} s from stuck at 2 mm/s: {r:?}"
    );
    let t_r = r.last_successful_time;
    assert_eq!(early.time(), t_r);
    assert_eq!(early.get_float64("time").unwrap(), t_r);
    assert!(t0 < t_r && t_r < t0 + h, "{t0} < {t_r} < {}", t0 + h);
    assert!(
        !early.get_boolean("stuck").unwrap(),
        "returned at {t_r} s still stuck"
    );

    // The fixed-step run at the internal step: where does `stuck` flip?
    let mut t_f = None;
    let mut fine_at_event = Vec::new();
    for _ in 0..n {
        assert_eq!(fine.do_step(dt).unwrap().status, 0);
        if t_f.is_none() && !fine.get_boolean("stuck").unwrap() {
            t_f = Some(fine.time());
            fine_at_event = seal_outputs(&mut fine);
            break;
        }
    }
    let t_f = t_f.expect("the fixed-step run never slipped");
    let diff = (t_r - t_f).abs();
    eprintln!(
        "early return: event (fixed steps of {dt:e} s) at t = {t_f} s, returned lastSuccessfulTime = {t_r} s, internal step {dt:e} s (H = {h} s / {n}), difference {diff:e} s; hand estimate t0 + (F_b + F0)/(k_t v) = {t_hand} s (F_b = {fb} N, F0 = {f0} N)"
    );
    assert!(diff <= dt * (1.0 + 1e-9), "{diff} > {dt}");
    // The first internal step that ends past the hand estimate is the one that slips.
    assert!(
        t_hand <= t_r + 1e-12 && t_r - t_hand <= dt,
        "{t_hand} vs {t_r}"
    );
    // At the event both are in the same state.
    let at_event = seal_outputs(&mut early);
    for (a, b) in at_event.iter().zip(&fine_at_event) {
        assert!(
            (a - b).abs() <= 1e-12 * b.abs().max(1.0),
            "{at_event:?} vs {fine_at_event:?}"
        );
    }

    // The master continues from lastSuccessfulTime to the original end, in internal steps
    // (it may: canHandleVariableCommunicationStepSize); so does the fixed-step run.
    let end = t0 + h;
    for s in [&mut early, &mut fine] {
        while s.time() < end - 0.5 * dt {
            let r = s.do_step(dt).unwrap();
            assert_eq!(r.status, 0);
        }
        assert!((s.time() - end).abs() < 1e-12, "{} vs {end}", s.time());
    }
    let (a, b) = (seal_outputs(&mut early), seal_outputs(&mut fine));
    assert!(a.iter().all(|x| x.is_finite()), "{a:?}");
    for (x, y) in a.iter().zip(&b) {
        assert!(
            (x - y).abs() <= 1e-12 * y.abs().max(1.0),
            "at H: {a:?} vs {b:?}"
        );
    }

    // Without earlyReturnAllowed: the whole step, as before early return existed.
    let r = plain.do_step(h).unwrap();
    assert_eq!((r.status, r.early_return), (0, false), "{r:?}");
    assert_eq!(r.last_successful_time, t0 + h);
    assert!(!plain.get_boolean("stuck").unwrap());
}

/// The contact fields as FMI 3.0 arrays (issue 24): one value per axial cell, grid_ny of them,
/// grid_ny set in Configuration Mode. Physics (analytical): at rest (V = 0) and in steady
/// state the Reynolds equation of the film is ∂y(k ∂y p) = 0 with p = 0 on the air side and
/// p = p_cyl on the fluid side (eq. 29, src/seal/reynolds.rs). With a constant flow
/// coefficient k = ρh³/(12η) (incompressible fluid: bulk modulus 1e18 Pa, c_b = 0; no
/// pressure-viscosity, α = 0; a uniform film) its solution is linear, so the cell-centre
/// values are p_cyl·(j + ½)/ny and the outer two cells extrapolate to the boundary pressures.
#[test]
fn fmi3_arrays_are_the_contact_fields_across_the_seal_width() {
    let dir = fmi3_dir().join(sealdrag::package::FMI3_DIR);
    let mut s = Fmu3Slave::load(&dir.join("SealDrag.fmu"), "fields", false).unwrap();
    let ny = 10;
    s.set_int32("grid_nx", 8).unwrap();
    s.set_structural("grid_ny", ny as u64).unwrap();
    assert_eq!(s.get_uint64("grid_ny").unwrap(), ny as u64);
    // grid_ny is UInt64 in FMI 3.0: the Int32 accessor does not reach it.
    assert!(s.set_int32("grid_ny", 4).is_err());
    for (name, v) in [
        ("fluid_bulk_modulus_pa", 1e18),
        ("fluid_density_cb_per_pa", 0.0),
        ("pressure_viscosity_coefficient_per_pa", 0.0),
        // A film solve in every step, so the fields are those of the step's outputs.
        ("film_lag_max_s", 0.0),
    ] {
        s.set_float64(name, v).unwrap();
    }
    s.enter_initialization_mode(0.0, None).unwrap();
    s.exit_initialization_mode().unwrap();
    // Configuration Mode is entered from Instantiated only: the grid is fixed from here on.
    let e = s.set_structural("grid_ny", 4).unwrap_err();
    assert!(e.message.contains("fmi3EnterConfigurationMode"), "{e:?}");
    assert_eq!(s.get_uint64("grid_ny").unwrap(), ny as u64);
    // No film solved yet: zeros, but of the configured length.
    assert_eq!(s.get_float64_array("film_pressure").unwrap(), vec![0.0; ny]);
    let p_cyl = 2e6;
    s.set_float64("seal_pressure", p_cyl).unwrap();
    for _ in 0..50 {
        assert_eq!(s.do_step(1e-3).unwrap().status, 0);
    }
    let pf = s.get_float64_array("film_pressure").unwrap();
    let pc = s.get_float64_array("asperity_pressure").unwrap();
    let h = s.get_float64_array("film_thickness").unwrap();
    assert_eq!((pf.len(), pc.len(), h.len()), (ny, ny, ny));
    // Film thickness: the expected gap σ·F1(−h/σ) > 0 everywhere, uniform at rest.
    assert!(h.iter().all(|x| *x > 0.0 && x.is_finite()), "{h:?}");
    let (hmin, hmax) = h
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
    let worst = (0..ny)
        .map(|j| (pf[j] - p_cyl * (j as f64 + 0.5) / ny as f64).abs())
        .fold(0.0, f64::max);
    let p_air = 1.5 * pf[0] - 0.5 * pf[1];
    let p_fluid = 1.5 * pf[ny - 1] - 0.5 * pf[ny - 2];
    eprintln!(
        "arrays: film thickness {hmin:e}..{hmax:e} m; film pressure vs p_cyl (j+1/2)/ny: largest difference {worst:e} Pa; boundaries extrapolated {p_air:e} Pa (air, 0) and {p_fluid:e} Pa (fluid, {p_cyl:e})"
    );
    // The film is uniform to 1e-14 of itself, so is k; what is left (0.4 Pa) is the film's
    // approach to steady state and the solver's tolerance: 1e-6 of p_cyl.
    assert!(worst <= 1e-6 * p_cyl, "{pf:?}");
    assert!(p_air.abs() <= 1e-6 * p_cyl && (p_fluid - p_cyl).abs() <= 1e-6 * p_cyl);
    // The arrays are the fields of the scalar outputs' solution: equal cells, so the
    // asperity share of the load is the share of the row sums.
    let share = pc.iter().sum::<f64>() / (pc.iter().sum::<f64>() + pf.iter().sum::<f64>());
    let out = s.get_float64("asperity_load_share").unwrap();
    assert!((share - out).abs() <= 1e-9, "{share} vs {out}");
    // nValues must count the array's elements.
    let vr = s.variable("film_pressure").unwrap().vr;
    let mut one = [0.0];
    assert!(s.get_float64s(&[vr], &mut one).is_err());
}

/// The variable-step master rolls the FMI 3.0 FMUs back with fmi3GetFMUState/SetFMUState
/// (one slot per instance, updated in place) as it rolls the FMI 2.0 ones back: the same
/// steps, the same rollbacks, no unlocated event and the same indices.
#[test]
fn the_adaptive_master_rolls_the_fmi3_fmus_back_as_the_fmi2_ones() {
    use sealdrag::assess::run_condition;
    let dir = fmi3_dir();
    let (params, profile, opts) = common::short_adaptive_case();
    let mut a = fmu::load(&dir, &coarse_params(), &Default::default(), params.clone()).unwrap();
    let ra = run_condition(&mut a, &profile, &opts, |_| {}).unwrap();
    let mut b = load3(&dir, params);
    let rb = run_condition(&mut b, &profile, &opts, |_| {}).unwrap();
    assert!(
        ra.rejected_steps > 0,
        "no step was rolled back: the test shows nothing"
    );
    assert_eq!((ra.steps, ra.rejected_steps), (rb.steps, rb.rejected_steps));
    assert_eq!((a.unlocated_events(), b.unlocated_events()), (0, 0));
    assert_eq!(format!("{:?}", ra.indices), format!("{:?}", rb.indices));
}
