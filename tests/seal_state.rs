//! The seal's state survives the FMU state paths: `Clone`/`clone_from` (fmi2Get/SetFMUstate)
//! and the JSON of fmi2SerializeFMUstate. A restored copy continues bit-for-bit like the
//! original (the doc of `seal::SealDrag`: "a restored copy continues bit-for-bit");
//! these are identities, no physics numbers.

use sealdrag::seal::{SealDrag, SealInput, SealParams, StepOutput};

fn input(v: f64, p: f64) -> SealInput {
    SealInput {
        velocity_mps: v,
        pressure_pa: p,
        temperature_c: 60.0,
    }
}

/// Extension at 10 mm/s under a pressure ramp (stuck, then sliding), 0.1 ms steps, as
/// tests/numerics_step.rs `stroke`, but with the velocity changing slightly every step (as
/// in a closed loop), so no friction–pressure slope is measured (a NaN in the state).
fn history(k: usize) -> SealInput {
    input(1e-2 * (1.0 + 1e-6 * k as f64), 0.5e6 + 1.5e3 * k as f64)
}

fn assert_same(a: &StepOutput, b: &StepOutput, what: &str) {
    // Bitwise (NaN-free outputs): `==` on every field.
    assert_eq!(a, b, "{what}");
}

/// Slide, then take the state (clone, clone_from into a used instance, JSON); every copy
/// then steps exactly like the original.
#[test]
fn sliding_state_round_trips_through_clone_and_json() {
    let mut seal = SealDrag::new(SealParams::default()).unwrap();
    let mut k = 0;
    // Until it has slid for a few steps.
    let mut slid = 0;
    while slid < 3 {
        let o = seal.step(&history(k), 1e-4).unwrap();
        if !o.stuck {
            slid += 1;
        }
        k += 1;
        assert!(k < 2000, "the seal never slides");
    }
    // A used instance (other state, warm buffers) overwritten with clone_from.
    let mut reused = SealDrag::new(SealParams::default()).unwrap();
    reused.step(&input(-1e-3, 3e6), 1e-3).unwrap();
    reused.clone_from(&seal);
    let mut cloned = seal.clone();
    let json = serde_json::to_vec(&seal).unwrap();
    let mut restored: SealDrag = serde_json::from_slice(&json)
        .unwrap_or_else(|e| panic!("the JSON state does not load back: {e}"));
    assert_eq!(restored.output(), seal.output());
    for s in k..k + 20 {
        let o = seal.step(&history(s), 1e-4).unwrap();
        assert_same(&cloned.step(&history(s), 1e-4).unwrap(), &o, "clone");
        assert_same(&reused.step(&history(s), 1e-4).unwrap(), &o, "clone_from");
        assert_same(&restored.step(&history(s), 1e-4).unwrap(), &o, "json");
        assert_eq!(restored.wear_depth_m(), seal.wear_depth_m());
    }
}

/// An extension at 10 mm/s under a pressure ramp 0.5→2 MPa in 0.1 s.
fn ramp(k: usize) -> SealInput {
    input(1e-2, 0.5e6 + 1.5e3 * k as f64)
}

/// Slide until the seal has slipped for 5 steps: the seal then and the next step's index.
fn sliding_seal() -> (SealDrag, usize) {
    let mut seal = SealDrag::new(SealParams::default()).unwrap();
    let mut slid = 0;
    for k in 0..1000 {
        if !seal.step(&ramp(k), 1e-4).unwrap().stuck {
            slid += 1;
            if slid == 5 {
                return (seal, k + 1);
            }
        }
    }
    panic!("the seal did not slide");
}

/// A sliding state (film state, slip direction) round-trips through JSON bit for bit.
#[test]
fn sliding_state_round_trips_through_json() {
    let (mut seal, k) = sliding_seal();
    let json = serde_json::to_vec(&seal).unwrap();
    let mut restored: SealDrag = serde_json::from_slice(&json).unwrap();
    assert!(restored.check_state().is_ok());
    for s in k..k + 20 {
        let o = seal.step(&ramp(s), 1e-4).unwrap();
        assert_same(&restored.step(&ramp(s), 1e-4).unwrap(), &o, "json");
    }
}

/// fmi2DeSerializeFMUstate takes bytes from the host: a state whose film state has fields of
/// the wrong length or non-finite values is refused by `check_state` (what the FMU's
/// load_state calls), and a step on it gives an error, never a panic.
#[test]
fn inconsistent_film_state_is_refused_and_does_not_panic() {
    let (seal, k) = sliding_seal();
    // The film's time level, and the multi-rate stepping's lag (seal::multirate): the time,
    // the wear per metre of slip, the trend.
    let bad_film = [
        (&["film", "mass_kg_m2"][..], serde_json::json!([])),
        (&["film", "separation_m"][..], serde_json::json!([1.0])),
        (&["film", "warm"][..], serde_json::json!([])),
        (&["film", "breakaway_n"][..], serde_json::json!(-1.0)),
        (&["lag", "wear_per_m"][..], serde_json::json!([1.0, 2.0])),
        (&["lag", "time_s"][..], serde_json::json!(5.0)),
        (&["lag", "trend", "mode"][..], serde_json::json!(7)),
        (&["lag", "trend", "allowed_s"][..], serde_json::json!(-1.0)),
        (&["lag", "trend", "solves"][..], serde_json::json!(9)),
    ];
    for (path, value) in bad_film {
        let mut v = serde_json::to_value(&seal).unwrap();
        let mut at = &mut v;
        for key in path {
            at = &mut at[*key];
        }
        assert!(!at.is_null(), "{path:?} is not in the state");
        *at = value;
        let Ok(mut bad) = serde_json::from_value::<SealDrag>(v) else {
            continue; // refused at load: fine
        };
        assert!(bad.check_state().is_err(), "{path:?} accepted");
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            bad.step(&ramp(k), 1e-4).map(|_| ())
        }));
        assert!(r.is_ok(), "a step on a state with a bad {path:?} panics");
    }
    let mut v = serde_json::to_value(&seal).unwrap();
    v["state"]["deflection_m"] = serde_json::json!(1.0);
    let bad: SealDrag = serde_json::from_value(v).unwrap();
    assert!(
        bad.check_state().is_err(),
        "a 1 m deflection on a 5 mm section accepted"
    );
}

/// A state of the layout before the film's level and lag were one type each (a `film` of
/// `level`, `breakaway_n`, `lag_s`, `lag_input`, `lag_film_speed_mps`, `trend`, `wear_per_m`;
/// no `lag`) is refused at load, not read with a film or lag of defaults.
#[test]
fn state_of_the_previous_film_layout_is_refused() {
    let (seal, _) = sliding_seal();
    let mut v = serde_json::to_value(&seal).unwrap();
    let lag = v["lag"].take();
    let mut level = v["film"].take();
    let breakaway = level["breakaway_n"].take();
    level.as_object_mut().unwrap().remove("breakaway_n");
    v.as_object_mut().unwrap().remove("lag");
    v["film"] = serde_json::json!({
        "level": level,
        "breakaway_n": breakaway,
        "lag_s": lag["time_s"],
        "lag_input": lag["input"],
        "lag_film_speed_mps": lag["film_speed_mps"],
        "trend": lag["trend"],
        "wear_per_m": lag["wear_per_m"],
    });
    let e = serde_json::from_value::<SealDrag>(v)
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing field"), "{e}");
}

/// The FMU binding's state (what fmi2SerializeFMUstate writes: `Model::save_state`, as JSON
/// bytes) of a sliding seal loads into a fresh instance (`Model::load_state`, what
/// fmi2DeSerializeFMUstate does) and both then step alike.
#[test]
fn fmu_model_state_of_a_sliding_seal_deserializes() {
    use sealdrag::fmi2::{Diagnostics, Model};
    use sealdrag::models::seal_drag::{SealDragModel, vars};
    let mut diag = Diagnostics::new(false);
    let mut m = SealDragModel::new();
    m.set_real(vars::VR_SEAL_TEMPERATURE, 333.15, &mut diag)
        .unwrap();
    m.exit_initialization(&mut diag).unwrap();
    let step = |m: &mut SealDragModel, k: usize, diag: &mut Diagnostics| {
        let i = history(k);
        m.set_real(vars::VR_PISTON_VELOCITY, i.velocity_mps, diag)
            .unwrap();
        m.set_real(vars::VR_SEAL_PRESSURE, i.pressure_pa, diag)
            .unwrap();
        m.do_step(k as f64 * 1e-4, 1e-4, diag).unwrap();
        m.output()
    };
    let mut k = 0;
    while step(&mut m, k, &mut diag).stuck {
        k += 1;
        assert!(k < 2000, "the seal never slides");
    }
    k += 1;
    let bytes = serde_json::to_vec(&m.save_state().unwrap()).unwrap();
    let mut restored = SealDragModel::new();
    restored
        .load_state(serde_json::from_slice(&bytes).unwrap())
        .unwrap_or_else(|e| panic!("the FMU state of a sliding seal does not load: {e}"));
    for s in k..k + 10 {
        let o = step(&mut m, s, &mut diag);
        assert_same(&step(&mut restored, s, &mut diag), &o, "FMU state");
    }
}

/// `Model::load_state` must reject an inconsistent state without changing the instance
/// (src/fmi2/model.rs): a wear field that does not fit the grid, or seal parameters that
/// differ from the FMU's (fixed after initialisation), are refused at load, not left to make
/// every later step fail.
#[test]
fn fmu_model_refuses_an_inconsistent_seal_state() {
    use sealdrag::fmi2::{Diagnostics, Model};
    use sealdrag::models::seal_drag::SealDragModel;
    let mut diag = Diagnostics::new(false);
    let mut m = SealDragModel::new();
    m.exit_initialization(&mut diag).unwrap();
    let good = m.save_state().unwrap();
    assert!(SealDragModel::new().load_state(good.clone()).is_ok());
    let mut short_wear = good.clone();
    short_wear["seal"]["wear_m"] = serde_json::json!([0.0]);
    let mut neg_wear = good.clone();
    neg_wear["seal"]["wear_m"][0] = serde_json::json!(-1.0);
    let mut other_params = good.clone();
    other_params["seal"]["params"]["dry_friction_coefficient"] = serde_json::json!(0.5);
    for (what, v) in [
        ("short wear", short_wear),
        ("negative wear", neg_wear),
        ("other params", other_params),
    ] {
        let mut fresh = SealDragModel::new();
        assert!(fresh.load_state(v).is_err(), "{what} accepted");
    }
}
