//! Set-up shared by the integration tests (and, as `mod common`, by tests/numerics_alloc.rs):
//! the packaged FMUs of this build ([`fmus`]), seal inputs and installations, and the pieces
//! of the closed-loop comparisons of tests/cosim_*.rs. Each binary uses a part of it.
#![allow(dead_code)]

pub mod fmus;
pub mod prescribed;

use sealdrag::cosim::{CoSimulation, HydraulicsUnit, Sample, SealUnit};
use sealdrag::hydraulics::HydraulicOutput;
use sealdrag::seal::{SealInput, SealParams, StepOutput};

/// Steps of [`sliding_stroke`]'s cycle (0.24 s at 0.1 ms).
pub const STROKE_STEPS: usize = 2400;

/// Step `k` (0.1 ms steps) of the bench's sliding strokes (`sealdrag bench` item 4, its
/// `sliding_strokes`), repeating every [`STROKE_STEPS`]: extension at 10 mm/s under a pressure
/// ramp 0.5→2 MPa (stuck, then sliding), a hold, retraction at 10 mm/s with the pressure
/// falling, a rest, at 60 °C. (Speeds well above the condition-2 ones so the stroke slides
/// within a few hundred steps.)
pub fn sliding_stroke(k: usize) -> SealInput {
    let k = k % STROKE_STEPS;
    let (v, p) = match k {
        0..1000 => (1e-2, 0.5e6 + 1.5e6 * k as f64 / 1000.0),
        1000..1200 => (0.0, 2e6),
        1200..2200 => (-1e-2, 2e6 - 1.5e6 * (k - 1200) as f64 / 1000.0),
        _ => (0.0, 0.5e6),
    };
    input(v, p, 60.0)
}

pub fn input(v: f64, p: f64, t: f64) -> SealInput {
    SealInput {
        velocity_mps: v,
        pressure_pa: p,
        temperature_c: t,
    }
}

/// Table 3's 0.2 mm read as radial interference on the 5 mm section: a 4 % squeeze, the
/// default before issue 12 (now 0.20). Scenarios and hand numbers written for it use it and
/// say why.
pub fn table3_installation() -> SealParams {
    SealParams {
        seal_squeeze: 0.04,
        ..SealParams::default()
    }
}

/// An 8 × 4 contact grid ([`fmus::COARSE_GRID`]) instead of 40 × 20, for tests of the loop
/// or the binding, not of the grid: the seal solve dominates their time.
pub fn coarse_params() -> SealParams {
    let mut p = SealParams::default();
    for (n, v) in fmus::COARSE_GRID {
        p.set(n, f64::from(v)).expect("grid parameter");
    }
    p
}

/// A 15 mm pedal ramp up to `peak_s` and back down by 2 `peak_s` (apply, stick, slide,
/// release), 0 after [m].
pub fn pedal_triangle(t: f64, peak_s: f64) -> f64 {
    15e-3 * (1.0 - (t - peak_s).abs() / peak_s).max(0.0)
}

/// The hydraulic outputs every BrakeHydraulics FMU declares (the adapter's required eight).
pub fn hyd_key(o: &HydraulicOutput) -> [f64; 8] {
    [
        o.piston_velocity_mps,
        o.piston_displacement_m,
        o.caliper_pressure_pa,
        o.brake_clearance_m,
        o.pad_contact_force_n,
        o.braking_torque_nm,
        o.drag_torque_nm,
        o.residual_pressure_pa,
    ]
}

/// The seal's Real outputs every SealDrag FMU declares (what the adapter reads).
pub fn seal_key(o: &StepOutput) -> [f64; 8] {
    [
        o.friction_force_n,
        o.retraction_m,
        o.restoring_force_n,
        o.sliding_resistance_n,
        o.film_ratio_min,
        o.film_ratio_mean,
        o.asperity_load_share,
        o.wear_depth_max_m,
    ]
}

/// Step loops `a` (in-process) and `b` side by side over [`pedal_triangle`] peaking at
/// `peak_s`, `steps` steps of 0.1 ms, and require the declared outputs to be equal bit for
/// bit at every step (`also` checks more of each pair). Where the seal solver does not
/// converge both loops must fail at the same step (an FMU reports fmi2Discard); the
/// comparison stops there. Returns the steps compared.
pub fn compare_bitwise<H1, S1, H2, S2>(
    a: &mut CoSimulation<H1, S1>,
    b: &mut CoSimulation<H2, S2>,
    steps: usize,
    peak_s: f64,
    mut also: impl FnMut(&Sample, &Sample),
) -> usize
where
    H1: HydraulicsUnit,
    S1: SealUnit,
    H2: HydraulicsUnit,
    S2: SealUnit,
{
    let mut compared = 0;
    for k in 1..=steps {
        let pedal = pedal_triangle(k as f64 * 1e-4, peak_s);
        let (sa, sb) = match (a.step(pedal), b.step(pedal)) {
            (Ok(sa), Ok(sb)) => (sa, sb),
            (Err(_), Err(_)) => {
                eprintln!("both loops stopped by the seal solver at step {k}");
                break;
            }
            (ra, rb) => panic!("step {k}: in-process {ra:?} vs other {rb:?}"),
        };
        compared += 1;
        assert_eq!(
            hyd_key(&sa.hydraulics),
            hyd_key(&sb.hydraulics),
            "hydraulics differ at step {k}"
        );
        also(&sa, &sb);
        assert_eq!(
            seal_key(&sa.seal),
            seal_key(&sb.seal),
            "seal differs at step {k}"
        );
    }
    compared
}

/// A run named `name` whose end state is `end`, with its margins, verdict and mechanism from
/// the library's own functions under `lim`, and `history`; the other indices are plain
/// values a test overrides where it needs them.
pub fn run_of(
    name: &str,
    end: sealdrag::assess::EndState,
    lim: &sealdrag::assess::VerdictLimits,
    history: Vec<Sample>,
) -> sealdrag::assess::ConditionRun {
    use sealdrag::assess::{ConditionRun, Indices, Margins, Mechanism, verdict};
    ConditionRun {
        name: name.into(),
        indices: Indices {
            drag_torque_nm: end.drag_torque_nm,
            drag_torque_paper_nm: 0.0,
            residual_pressure_pa: 2500.0,
            clearance_double_m: end.inner_gap_m + end.outer_gap_m,
            piston_displacement_m: end.advance_m,
            piston_advance_m: end.advance_m,
            inner_pad_force_n: end.inner_pad_force_n,
            outer_pad_force_n: end.outer_pad_force_n,
            inner_gap_m: end.inner_gap_m,
            outer_gap_m: end.outer_gap_m,
            peak_pressure_pa: 1e6,
            restoring_force_first_n: 58.0,
            restoring_force_n: 58.0,
            sliding_resistance_n: 0.0,
            mechanism: Mechanism::of(58.0, 0.0, lim.mechanism_tolerance_n),
            retraction_m: 0.0,
            piston_return_m: 0.0,
            margins: Margins::of(&end, lim),
            verdict: verdict(&end, lim).expect("finite end state"),
        },
        steady: true,
        t_end_s: history.last().map_or(1.0, |s| s.t_s),
        reference_displacement_m: 0.0,
        peak_pedal_m: 0.02,
        target_pressure_pa: None,
        history,
        steps: 1,
        rejected_steps: 0,
        held_seal_steps: 0,
    }
}

/// A short braking: a 15 mm apply at 30 mm/s over 1 s, one cycle, then at most 0.5 s of
/// settling (the FMU-against-in-process assessment and the rollback tests).
pub fn short_case() -> (sealdrag::assess::PedalProfile, sealdrag::assess::RunOptions) {
    use sealdrag::assess::{ProfileRule, ProfileSpec, RunOptions, SettleParams, build_profile};
    let spec = ProfileSpec {
        name: "short".into(),
        max_pedal_mm: 15.0,
        avg_pedal_rate_mmps: 30.0,
        braking_time_s: 1.0,
        apply_cycles: 1,
        release_rate_mmps: None,
        final_hold_mm: 0.0,
    };
    let profile = build_profile(&spec, &ProfileRule::default()).expect("short profile");
    let opts = RunOptions {
        settle: SettleParams {
            min_settle_s: 0.2,
            max_settle_s: 0.5,
            ..SettleParams::default()
        },
        ..RunOptions::default()
    };
    (profile, opts)
}

/// [`short_case`] with the variable-step master's parameters: long enough for the master to
/// roll steps back at the stick/slip and pad events.
pub fn short_adaptive_case() -> (
    sealdrag::cosim::CosimParams,
    sealdrag::assess::PedalProfile,
    sealdrag::assess::RunOptions,
) {
    let params = sealdrag::cosim::CosimParams {
        adaptive: Some(sealdrag::cosim::AdaptiveParams::default()),
        ..Default::default()
    };
    let (profile, opts) = short_case();
    (params, profile, opts)
}
