//! Issue 2's physics tests of the seal contact (limits, trends, stick/slip, robustness,
//! determinism). Sub-model unit tests (GW integrals, eq. 23, Love's kernel, SOR manufactured
//! solution, eq. 19, eq. 26) live beside their code in src/seal/*.rs and src/numerics/*.rs.

use sealdrag::seal::groove;
use sealdrag::seal::transient::{MarchParams, march_to_steady};
use sealdrag::seal::{SealDrag, SealParams, SolveError, SolverKind, solve_point};

// The installation these scenarios and hand numbers were written for (the 4 % squeeze); see
// `steady_limit_sweep_at_the_default_squeeze` for the sweep at the issue-12 default.
use crate::common::prescribed::uniform_film;
use crate::common::{input, table3_installation};

/// Zero velocity and p_cyl = 0: the Reynolds problem has zero source and zero boundary values,
/// so p_f ≡ 0, the balance is solved by u = 0 (the asperities carry p_sc exactly) and the
/// breakaway friction is f_c × ∫p_sc (analytical limit; 1 %).

#[test]
fn zero_velocity_is_dry_friction_times_static_force() {
    let p = table3_installation();
    let s = solve_point(&p, &input(0.0, 0.0, 23.0)).unwrap();
    let dry = p.dry_friction_coefficient * s.static_contact_force_n;
    assert!(
        (s.friction_n / dry - 1.0).abs() < 0.01,
        "{} vs {dry}",
        s.friction_n
    );
    assert!((s.breakaway_friction_n / dry - 1.0).abs() < 1e-6);
    // hand estimate of ∫p_sc: eq. 19 mean 0.3168 MPa × π·50 mm × W_c (3.389 mm) = 168.6 N
    assert!((s.static_contact_force_n / 168.6 - 1.0).abs() < 0.01);
}

fn smooth_params() -> SealParams {
    SealParams {
        seal_roughness_m: 1e-9,
        piston_roughness_m: 0.0,
        pressure_viscosity_coefficient_per_pa: 0.0,
        fluid_bulk_modulus_pa: 1e18,
        linear_tolerance: 1e-13,
        tolerance: 1e-12,
        ..Default::default()
    }
}

/// Smooth surfaces, uniform thick film h, p_cyl = 0: the viscous friction is the Couette
/// shear π·D·W_c·η·V/h (eq. 31 analytical limit), opposing the motion (1 %). With p_cyl > 0 the
/// Poiseuille term h·Δp/(2 W_c) per unit area is added (pushing the piston towards the disc).
#[test]
fn couette_and_poiseuille_limits() {
    let p = smooth_params();
    let h = 5e-6;
    let v = 0.01;
    let s = uniform_film(&p, &input(v, 0.0, 23.0), h).unwrap();
    let eta = sealdrag::seal::fluid::viscosity0_pas(&p, 23.0);
    let area = std::f64::consts::PI * p.piston_diameter_m * s.contact_width_m;
    let couette = eta * v / h * area;
    assert!(
        (s.friction_viscous_n / -couette - 1.0).abs() < 0.01,
        "{} vs {}",
        s.friction_viscous_n,
        -couette
    );
    assert!(s.friction_asperity_n.abs() < 1e-12 * couette);
    let dp = 1e6;
    let s2 = uniform_film(&p, &input(v, dp, 23.0), h).unwrap();
    let pois = h * dp / (2.0 * s2.contact_width_m) * area;
    let area2 = std::f64::consts::PI * p.piston_diameter_m * s2.contact_width_m;
    let expect = -eta * v / h * area2 + pois;
    assert!(
        (s2.friction_viscous_n / expect - 1.0).abs() < 0.01,
        "{} vs {expect}",
        s2.friction_viscous_n
    );
}

/// Uniform film, no motion, constant properties: the Reynolds pressure is linear from 0 (air
/// side) to p_cyl (fluid side) (exact solution of ∂²p/∂y² = 0; 1e-9 relative).
#[test]
fn reynolds_linear_for_uniform_film() {
    let p = smooth_params();
    let pc = 2e6;
    let s = uniform_film(&p, &input(0.0, pc, 23.0), 3e-6).unwrap();
    let (nx, ny) = (s.nx, s.ny);
    for j in 0..ny {
        let exact = pc * (j as f64 + 0.5) / ny as f64;
        for i in 0..nx {
            let v = s.fluid_pressure_pa[j * nx + i];
            assert!((v - exact).abs() <= 1e-9 * pc, "({i},{j}): {v} vs {exact}");
        }
    }
}

/// Friction of the axisymmetric default seal on `ny` axial cells. The seal is axisymmetric
/// (`roughness_realisation_scale` = 0: every field is uniform in x), so the circumferential
/// count does not enter: nx = 1 gives the nx = 40 friction to ~5e-6 relative (40×20:
/// −55.599239 N, 4×20: −55.598974 N, 1×20: −55.599048 N at 3 MPa; checked below), and a
/// 1×ny grid is the cheap stand-in for ny/2 × ny.
fn friction_on(p0: &SealParams, nx: usize, ny: usize, v: f64, pr: f64) -> (f64, Vec<f64>) {
    let mut p = p0.clone();
    p.grid_nx = nx as f64;
    p.grid_ny = ny as f64;
    let s = solve_point(&p, &input(v, pr, 23.0)).unwrap();
    (s.friction_n, s.fluid_pressure_pa)
}

/// Observed order p = log(|f1 − f2| / |f2 − f3|) / log 2 of three grids refined by 2.
fn observed_order(f: &[f64]) -> f64 {
    ((f[0] - f[1]).abs() / (f[1] - f[2]).abs()).log2()
}

/// Grid convergence of the friction (issue 2) at (1 mm/s extension, 1 MPa, 23 °C), where the
/// edge layers are resolved from ny ≈ 80 on. Expected order 2: the scheme is cell-centred
/// finite volumes with central differences and midpoint quadrature (a second-order scheme;
/// the half-cell Dirichlet faces of eq. 29 and of eq. 20 are second order too).
/// Measured (tolerance 1e-7, docs/physics.md): ny = 20…1280: −28.92521, −29.59841, −29.66771,
/// −29.69043, −29.69505, −29.69644, −29.69676 N; observed orders 3.28 (pre-asymptotic), 1.61,
/// 2.30, 1.74, 2.10. Band asserted: 1.4 ≤ p ≤ 2.6 on the resolved triples, monotone from
/// ny = 20, and the Richardson value of (160, 320, 640) within 5e-4 N of the ny = 1280 value.
/// The iteration error is kept below the grid differences by tolerance = 1e-7 (at the default
/// 1e-4 it is up to 1.5e-4 N, comparable to the 640 → 1280 difference 3.2e-4 N).
#[test]
fn grid_convergence_order_at_1mpa() {
    let p = SealParams {
        tolerance: 1e-7,
        ..table3_installation()
    };
    let f: Vec<f64> = [20, 40, 80, 160, 320, 640, 1280]
        .iter()
        .map(|&ny| friction_on(&p, 1, ny, 0.001, 1e6).0)
        .collect();
    eprintln!("friction ny = 20..1280 at 1 MPa: {f:?}");
    // Monotone: |friction| grows with every refinement (the 40×20, 80×40, 160×80 are
    // the first three).
    for w in f.windows(2) {
        assert!(w[1] < w[0], "not monotone: {f:?}");
    }
    for i in 1..=4 {
        let order = observed_order(&f[i..i + 3]);
        assert!(
            (1.4..=2.6).contains(&order),
            "order {order} at triple {i}: {f:?}"
        );
    }
    let order = observed_order(&f[3..6]);
    let rich = f[5] + (f[5] - f[4]) / (2f64.powf(order) - 1.0);
    assert!(
        (rich - f[6]).abs() < 5e-4,
        "Richardson {rich} vs ny=1280 {}",
        f[6]
    );
    // nx does not matter for the axisymmetric seal (the reason for nx = 1 above).
    let (f4, _) = friction_on(&p, 4, 20, 0.001, 1e6);
    assert!(((f4 - f[0]) / f[0]).abs() < 1e-4, "{f4} vs {}", f[0]);
}

/// The non-monotone study at (1 mm/s extension, 3 MPa, 23 °C) that docs/physics.md used to
/// record, explained: at ≥ 3 MPa the film opens from the gap floor (0.01 σ) to ~σ only within
/// ~80 µm of the air-side edge (p_sc → 0 there, eq. 19 profile), and on extension that
/// diverging gap cavitates a ~30 µm strip at y ≈ 50–80 µm. 40×20 (dy = 170 µm) resolves
/// neither (no cell opens, no cell cavitates), 80×40 puts the whole layer into its first cell,
/// so the coarse grids are pre-asymptotic and the sequence is not monotone (measured, nx = 1:
/// ny = 20, 40, 80, 160, 320, 640, 1280: −55.599, −58.148, −57.910, −57.776, −57.596, −57.585,
/// −57.575 N). Asserted: the mechanism (no cavitated cell at ny = 20, cavitated cells within
/// 0.1 mm of the air edge at ny = 1280), the issue grids within 4 % of ny = 1280 (measured
/// 3.4 %, 1.0 %, 0.58 %) and ny = 320 within 0.1 % (measured 0.036 %).
#[test]
fn grid_study_3mpa_air_edge_layer() {
    let p = SealParams::default();
    let p_cav = p.cavitation_pressure_pa;
    let (f_ref, pf_ref) = friction_on(&p, 1, 1280, 0.001, 3e6);
    let (f20, pf20) = friction_on(&p, 1, 20, 0.001, 3e6);
    assert!(pf20.iter().all(|&x| x > p_cav + 1.0), "{pf20:?}");
    // Cells of the 1280 grid: dy = W_c/1280 ≈ 2.6 µm, so 0.1 mm ≈ 38 cells.
    let cav: Vec<usize> = (0..1280).filter(|&j| pf_ref[j] <= p_cav + 1.0).collect();
    assert!(
        !cav.is_empty() && cav.iter().all(|&j| j < 38),
        "cavitated cells {cav:?}"
    );
    for (ny, f) in [
        (20, f20),
        (40, friction_on(&p, 1, 40, 0.001, 3e6).0),
        (80, friction_on(&p, 1, 80, 0.001, 3e6).0),
    ] {
        assert!(
            ((f - f_ref) / f_ref).abs() < 0.04,
            "ny={ny}: {f} vs {f_ref}"
        );
    }
    let (f320, _) = friction_on(&p, 1, 320, 0.001, 3e6);
    assert!(((f320 - f_ref) / f_ref).abs() < 1e-3, "{f320} vs {f_ref}");
}

/// Paper trends (§5.2, Fig. 18 and 20): friction magnitude rises with seal pressure, and at
/// condition-2-like inputs (1–5 MPa, 1 mm/s) the asperities carry more of the load than the
/// film, a share that falls as the pressure rises. (The film ratio is at its floor here, so it
/// tests nothing; the load split does.)
///
/// Hand calculation of the split: the flow gap is uniform at its floor and the Couette term is
/// negligible at 1 mm/s, so eq. 3 across the band is ∂²p/∂y² = 0 with p = 0 on the air side
/// and p_cyl on the fluid side (eq. 29): p_f = p_cyl·y/W_c, a fluid load of p_cyl·A/2 with
/// A = π·D·W_c. The rest of the static contact force ∫p_sc (eq. 19: a pressure-independent
/// squeeze term plus ≈ 0.96·p_cyl) is the asperities'. So the share is 1 − p_cyl·A/(2·∫p_sc),
/// falling with p_cyl because the squeeze term does not grow; and |F| ≈ f_c·(∫p_sc − p_cyl·A/2)
/// (eq. 32). At 1 MPa: A = π·50 mm·3.535 mm = 5.553 cm², fluid 278 N of 1511 N, share 0.816;
/// at 5 MPa 1388 N of 3643 N, share 0.619.
#[test]
fn trends_pressure_and_mixed_regime() {
    let p = SealParams::default();
    let mut last_friction = 0.0;
    let mut last_share = 1.0;
    for pc in [1e6, 2e6, 3e6, 5e6] {
        let s = solve_point(&p, &input(0.001, pc, 23.0)).unwrap();
        assert!(s.friction_n < 0.0, "extension friction must oppose motion");
        assert!(
            s.friction_n.abs() > last_friction,
            "{pc}: {} <= {last_friction}",
            s.friction_n.abs()
        );
        last_friction = s.friction_n.abs();
        // Paper §5.2, Fig. 20: asperity contact pressure above the film pressure.
        assert!(s.asperity_load_share > 0.5, "{pc}: {s:?}");
        assert!(s.asperity_load_share < last_share, "{pc}: {s:?}");
        last_share = s.asperity_load_share;
        // The load the split divides, by hand (the split below takes it from the solution):
        // eq. 33 with the chamfer flattened, W_c = 1.01·3.5 mm = 3.535 mm; eq. 19 at 23 °C,
        // E/(1−ν²)·(s − ν ε_y) = 9.02484 MPa·(0.20 − 0.0049) = 1.760747 MPa plus ν/(1−ν) =
        // 0.960784 per Pa of p_cyl, over π·50 mm·W_c; within 0.5 % (eq. 21's piston shrinkage
        // takes < 0.2 % off the slope).
        assert!((s.contact_width_m - 3.535e-3).abs() < 1e-9, "{s:?}");
        let fsc_hand = (1.760747e6 + 0.960784 * pc) * std::f64::consts::PI * 0.05 * 3.535e-3;
        assert!(
            (s.static_contact_force_n / fsc_hand - 1.0).abs() < 5e-3,
            "{pc}: static contact force {} vs hand {fsc_hand} N",
            s.static_contact_force_n
        );
        // The hand calculation above, within 0.03 of the share and 6 % of the friction (the
        // layer of eq. 20 takes up a few % of the load; the film is not exactly uniform).
        let area = std::f64::consts::PI * p.piston_diameter_m * s.contact_width_m;
        let fluid_hand = pc * area / 2.0;
        let share_hand = 1.0 - fluid_hand / s.static_contact_force_n;
        assert!(
            (s.asperity_load_share - share_hand).abs() < 0.03,
            "{pc}: share {} vs hand {share_hand}",
            s.asperity_load_share
        );
        assert!(
            (s.fluid_load_n / fluid_hand - 1.0).abs() < 0.1,
            "{pc}: fluid load {} vs hand {fluid_hand}",
            s.fluid_load_n
        );
        let friction_hand = p.dry_friction_coefficient * (s.static_contact_force_n - fluid_hand);
        assert!(
            (s.friction_n.abs() / friction_hand - 1.0).abs() < 0.06,
            "{pc}: friction {} vs hand {friction_hand}",
            s.friction_n
        );
    }
    let r = solve_point(&p, &input(-0.001, 5e6, 23.0)).unwrap();
    assert!(
        r.friction_n > 0.0,
        "retraction friction pushes towards the disc"
    );
}

/// Reference (paper SOR) and Fast solvers reach the same converged answer (1e-3).
#[test]
fn reference_and_fast_agree() {
    let mut p = SealParams::default();
    for (v, pc) in [(0.001, 1e6), (0.001, 5e6)] {
        p.set_solver_kind(SolverKind::Fast);
        let a = solve_point(&p, &input(v, pc, 23.0)).unwrap();
        p.set_solver_kind(SolverKind::ReferenceSor);
        let b = solve_point(&p, &input(v, pc, 23.0)).unwrap();
        assert!(
            (a.friction_n / b.friction_n - 1.0).abs() < 1e-3,
            "{} vs {}",
            a.friction_n,
            b.friction_n
        );
        assert!(b.reynolds_sweeps > 0);
    }
}

/// Robustness sweep over issue 2's grid: pressure −0.1…15 MPa × velocity 0, ±1 mm/s,
/// ±10 mm/s, ±0.1 m/s × temperature 23, 80, 135 °C: every point converges (direct or by
/// velocity continuation from V = 0), no NaN, friction opposes the motion.
fn robustness_sweep(p: &SealParams) {
    let p = p.clone();
    let (mut ok, mut cont) = (0, 0);
    let mut failed = vec![];
    for pc in [-0.1e6, 0.0, 1e6, 5e6, 15e6] {
        for v in [0.0, 0.001, -0.001, 0.01, -0.01, 0.1, -0.1] {
            for t in [23.0, 80.0, 135.0] {
                match solve_point(&p, &input(v, pc, t)) {
                    Ok(s) => {
                        ok += 1;
                        if s.continuation_steps > 0 {
                            cont += 1;
                        }
                        assert!(s.converged && s.friction_n.is_finite() && s.residual.is_finite());
                        assert!(s.fluid_pressure_pa.iter().all(|x| x.is_finite()));
                        assert!(s.film_m.iter().all(|x| x.is_finite() && *x > 0.0));
                        if v != 0.0 {
                            assert!(
                                s.friction_n * v < 0.0,
                                "friction must oppose v at {v} {pc} {t}"
                            );
                        }
                        eprintln!(
                            "v {v:+.3} p {:5.1} MPa T {t:5.1}: F {:9.3} N, {:3} it, cont {}",
                            pc / 1e6,
                            s.friction_n,
                            s.iterations,
                            s.continuation_steps
                        );
                    }
                    Err(e) => failed.push(format!("{v} {pc} {t}: {e}")),
                }
            }
        }
    }
    eprintln!("robustness sweep: {ok} converged ({cont} by continuation), failed {failed:?}");
    assert!(failed.is_empty(), "{failed:?}");
    // invalid inputs are clear errors
    assert!(matches!(
        solve_point(&p, &input(f64::NAN, 1e6, 23.0)),
        Err(SolveError::InvalidInput(_))
    ));
    assert!(matches!(
        solve_point(&p, &input(0.0, 1e6, 500.0)),
        Err(SolveError::InvalidInput(_))
    ));
}

#[test]
fn robustness_sweep_full_grid() {
    robustness_sweep(&table3_installation());
}

/// The same grid at the default squeeze (0.20), answered as the product answers it: the
/// steady limit of the time-dependent contact, marched from rest (issue 11). The direct steady
/// solve does not converge at 14 of these 105 points (±10 and ±100 mm/s at −0.1, 0 and 1 MPa,
/// mostly 23 °C): at 20 % squeeze the steady equations have more than one branch there, and
/// the march settles on the one the history reaches.
#[test]
fn steady_limit_sweep_at_the_default_squeeze() {
    let p = SealParams::default();
    let mut failed = vec![];
    for pc in [-0.1e6, 0.0, 1e6, 5e6, 15e6] {
        for v in [0.0, 0.001, -0.001, 0.01, -0.01, 0.1, -0.1] {
            for t in [23.0, 80.0, 135.0] {
                match march_to_steady(&p, &input(v, pc, t), None, None, &MarchParams::default()) {
                    Ok((s, info)) => {
                        assert!(s.friction_n.is_finite() && info.relaxation_time_s.is_finite());
                        assert!(s.fluid_pressure_pa.iter().all(|x| x.is_finite()));
                        assert!(s.film_m.iter().all(|x| x.is_finite() && *x > 0.0));
                        if v != 0.0 {
                            assert!(
                                s.friction_n * v < 0.0,
                                "friction must oppose v at {v} {pc} {t}: {}",
                                s.friction_n
                            );
                        }
                    }
                    Err(e) => failed.push(format!("{v} {pc} {t}: {e}")),
                }
            }
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}

/// Same inputs → bitwise identical outputs (also with the seeded roughness realisation).
#[test]
fn bitwise_determinism() {
    let mut p = SealParams::default();
    let a = solve_point(&p, &input(0.001, 2e6, 40.0)).unwrap();
    let b = solve_point(&p, &input(0.001, 2e6, 40.0)).unwrap();
    assert_eq!(a, b);
    // The seeded roughness realisation: both solves must converge (a failed solve is not a
    // pass), to the same bits.
    p.roughness_realisation_scale = 0.1;
    let rough = |p: &SealParams| {
        solve_point(p, &input(0.0, 1e6, 40.0)).expect("the rough seal at rest converges")
    };
    let (a, b) = (rough(&p), rough(&p));
    assert_eq!(a, b);
    // ... and the realisation is in it: the fields vary around the circumference.
    let row = &a.separation_m[..a.nx];
    assert!(row.iter().any(|h| *h != row[0]), "{row:?}");
}

/// Stick/slip (§5.2): pressure ramp with the piston extending then released. While stuck the
/// force is the elastic −k_t·(d − s), s(p) the neutral shift into the groove's chamfer
/// (checked exactly); once |k_t (d − s)| would exceed the breakaway friction the seal slides
/// with the kinetic friction and d − s = −F/k_t; on reversal it re-sticks and the piston comes
/// back; retraction, restoring force and sliding resistance as defined.
#[test]
fn stick_slip_scenario() {
    let p = table3_installation();
    let mut seal = SealDrag::new(p.clone()).unwrap();
    let kt = seal.shear_stiffness_n_per_m(23.0);
    // k_t = G·π·D·W/section, G = 6.858/(2·1.49) MPa = 2.3013 MPa → 2.53e5 N/m (hand value)
    assert!((kt / 2.530e5 - 1.0).abs() < 0.01, "{kt}");
    let dt = 1e-3;
    let v = 0.001; // 1 mm/s extension
    let mut slipped_at = None;
    let mut prev_d = 0.0;
    for k in 0..400 {
        let pr = 1e6 + 1e4 * k as f64;
        let o = seal.step(&input(v, pr, 23.0), dt).unwrap();
        let shear = o.seal_deflection_m - groove::neutral_shift_at_m(&p, pr, 23.0);
        if o.stuck {
            assert!((o.friction_force_n + kt * shear).abs() < 1e-9);
            assert!((o.seal_deflection_m - prev_d - v * dt).abs() < 1e-15);
        } else {
            slipped_at.get_or_insert(k);
            assert!(o.friction_force_n < 0.0);
            assert!((shear + o.friction_force_n / kt).abs() < 1e-12);
        }
        prev_d = o.seal_deflection_m;
    }
    let k_slip = slipped_at.expect("the seal must break away");
    // breakaway ~ 28 N at 1 MPa → ~0.11 mm of deflection at 1 mm/s → ~110 steps
    assert!(k_slip > 50 && k_slip < 300, "{k_slip}");
    let o = seal.output();
    assert!(o.restoring_force_n > 20.0);
    assert_eq!(o.retraction_m, 0.0);
    // Release: piston driven back slowly at zero pressure. The sliding resistance is the
    // largest friction of the steps in which the seal slides (paper §5.2: the largest
    // friction while the piston slides back; the elastic unloading of a stuck seal does not
    // count).
    let mut o2 = o;
    let mut largest_sliding = 0.0_f64;
    for _ in 0..50 {
        o2 = seal.step(&input(-0.001, 0.0, 23.0), dt).unwrap();
        if !o2.stuck {
            largest_sliding = largest_sliding.max(o2.friction_force_n.abs());
        }
    }
    assert!(
        (o2.retraction_m - 0.05e-3).abs() < 1e-9,
        "{}",
        o2.retraction_m
    );
    assert_eq!(o2.sliding_resistance_n, largest_sliding);
    for _ in 0..2000 {
        o2 = seal.step(&input(-0.001, 0.0, 23.0), dt).unwrap();
        if !o2.stuck {
            largest_sliding = largest_sliding.max(o2.friction_force_n.abs());
        }
    }
    assert!(largest_sliding > 0.0, "the seal slides within 2 mm back");
    assert_eq!(o2.sliding_resistance_n, largest_sliding);
    assert!(
        (o2.retraction_m - 2.05e-3).abs() < 1e-9,
        "{}",
        o2.retraction_m
    );
    assert!(o2.wear_depth_max_m > 0.0);
}

/// SealDrag survives serialisation (the FMU's get/set state) with identical continuation.
#[test]
fn state_roundtrip_continues_identically() {
    let mut a = SealDrag::new(SealParams::default()).unwrap();
    for k in 0..5 {
        a.step(&input(0.001, 1e6 + 1e5 * k as f64, 23.0), 1e-3)
            .unwrap();
    }
    let json = serde_json::to_string(&a).unwrap();
    let mut b: SealDrag = serde_json::from_str(&json).unwrap();
    let oa = a.step(&input(0.001, 2e6, 23.0), 1e-3).unwrap();
    let ob = b.step(&input(0.001, 2e6, 23.0), 1e-3).unwrap();
    assert_eq!(oa, ob);
}

/// A failing step leaves the seal unchanged (transactional): same serialised state after.
#[test]
fn failed_step_leaves_state_unchanged() {
    let mut seal = SealDrag::new(SealParams::default()).unwrap();
    seal.step(&input(0.0, 0.0, 23.0), 1e-4).unwrap();
    let before = serde_json::to_string(&seal).unwrap();
    // One Newton iteration per solve cannot converge a 20 MPa step, nor any of its sub-steps.
    let mut seal_1 = SealDrag::new(SealParams {
        max_iterations: 1.0,
        ..Default::default()
    })
    .unwrap();
    seal_1.step(&input(0.0, 0.0, 23.0), 1e-4).unwrap();
    let before_1 = serde_json::to_string(&seal_1).unwrap();
    let r = seal_1.step(&input(0.01, 2e7, 23.0), 1e-4);
    assert!(matches!(r, Err(SolveError::NotConverged { .. })), "{r:?}");
    assert_eq!(serde_json::to_string(&seal_1).unwrap(), before_1);
    // An invalid input fails too, and leaves the state as it was.
    let r = seal.step(&input(0.01, f64::NAN, 23.0), 1e-4);
    assert!(matches!(r, Err(SolveError::InvalidInput(_))), "{r:?}");
    assert_eq!(serde_json::to_string(&seal).unwrap(), before);
}

/// Speed trend (docs/physics.md "Speed dependence"): the flow gap sits at the floor g_f over
/// the whole band, so the Reynolds source (V/2)∂(ρg)/∂y reduces to the compressibility
/// advection (V/2)·g·(ρ'/ρ)·ρ ∂p/∂y, Péclet number Pe = 6ηVW/(K g_f²) ≈ 5 at 10 mm/s. On
/// extension the Couette mass flux drags fluid-side pressure into the band (more fluid load,
/// less asperity load): friction falls with speed, the paper's trend (§5.2). With an
/// incompressible fluid (K → ∞, an analytic limit: the source vanishes with a uniform gap)
/// the mechanism vanishes and friction is speed-independent to < 1 %, in both directions.
///
/// On retraction the same advection sweeps the pressure out and friction rises with speed:
/// the opposite of the paper, set by the flow-gap floor. docs/physics.md lists it as a
/// deviation; it is printed here, not asserted as a property.
#[test]
fn speed_trend_follows_compressible_advection() {
    let p = SealParams::default();
    let f = |p: &SealParams, v: f64| solve_point(p, &input(v, 5e6, 23.0)).unwrap().friction_n;
    let (e1, e10) = (f(&p, 0.001), f(&p, 0.01));
    assert!(e10.abs() < e1.abs(), "extension: {e1} -> {e10}");
    let (r1, r10) = (f(&p, -0.001), f(&p, -0.01));
    eprintln!(
        "retraction (a documented deviation, not asserted): {r1} N at 1 mm/s, {r10} N at 10 mm/s"
    );
    let inc = SealParams {
        fluid_bulk_modulus_pa: 1e18,
        ..Default::default()
    };
    for (v1, v10) in [(-0.001, -0.01), (0.001, 0.01)] {
        let (i1, i10) = (f(&inc, v1), f(&inc, v10));
        assert!(
            (i10 / i1 - 1.0).abs() < 0.01,
            "incompressible at {v1} and {v10} m/s: {i1} vs {i10}"
        );
    }
}

/// Sliding history at 0.1 ms steps: pressure 0 → 5 MPa → 0 with the piston velocity
/// reversing through zero at ±50 mm/s amplitude (travel ±0.24 mm > the breakaway deflection,
/// so the seal sticks, slides, re-sticks): every step converges (the closed loop turns an
/// error into fmi2Discard), friction opposes the slip (which follows the seal's deflection,
/// not the piston velocity: just after a reversal the seal may still slip back).
#[test]
fn sliding_history_with_reversals_converges() {
    let p = table3_installation();
    let mut seal = SealDrag::new(p.clone()).unwrap();
    let n = 300;
    let (mut slid, mut stuck) = (0, 0);
    for k in 0..n {
        let t = k as f64 / n as f64;
        let pr = 5e6 * (3.0 * t).min(1.0).min(3.0 * (1.0 - t)).max(0.0);
        let v = 0.05 * (2.0 * std::f64::consts::PI * t).cos();
        let o = seal
            .step(&input(v, pr, 23.0), 1e-4)
            .unwrap_or_else(|e| panic!("step {k} (v {v}, p {pr}): {e}"));
        if o.stuck {
            stuck += 1;
        } else {
            slid += 1;
            // Opposes the slip; a slip at zero speed (the seal relaxing to a falling
            // breakaway during a stop) pulls against the shear d − s(p).
            assert!(
                o.friction_force_n * o.slip_speed_mps <= 0.0,
                "step {k}: {o:?}"
            );
            let shear = o.seal_deflection_m - groove::neutral_shift_at_m(&p, pr, 23.0);
            assert!(o.friction_force_n * shear < 0.0, "step {k}: {o:?}");
        }
    }
    eprintln!("sliding history: {slid} sliding, {stuck} stuck steps");
    assert!(slid > 0 && stuck > 0);
}
