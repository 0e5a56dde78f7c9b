//! One condition through the closed loop: profile, release, settle to steady state, indices.

use super::AssessError;
use super::history::{HistoryOut, HistorySink, NoHistory, crosses};
use super::indices::{
    EndState, Indices, Margins, Mechanism, PaperTorque, SettleParams, VerdictLimits, Window,
    verdict,
};
use super::profile::PedalProfile;
use crate::cosim::{CoSimulation, Demand, HydraulicsUnit, Sample, SealUnit};

/// What a profile's values are and how they reach the hydraulics.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ProfileInput {
    /// Pedal travel \[m\] (the built-in conditions, a `pedal_mm` trace).
    #[default]
    PedalTravel,
    /// Master-cylinder (pushrod) pressure \[Pa\] for a hydraulics with `pressure_drive` = 1 (a
    /// `pressure_mpa` trace). The samples' pedal travel is then the travel the pressure took,
    /// master piston travel × `pedal_ratio` \[1\], so the report reads it as for a pedal run.
    Pressure { pedal_ratio: f64 },
}

/// Options of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    pub settle: SettleParams,
    pub limits: VerdictLimits,
    /// Constants of the paper's eq. 1/2 torque reported beside ours.
    pub paper_torque: PaperTorque,
    /// Keep every n-th sample in the history (1 = all); the indices use every step.
    pub record_every: u64,
    /// Most samples the history holds: past it, every other sample is dropped and the
    /// interval doubled, so a long trace's history (its figures) stays within this many rows
    /// whatever its length. The default holds 100 s at 1 ms. The history files are streamed
    /// and never thinned ([`super::history`]).
    pub history_cap: usize,
    /// How the history files are written (the caller opens the sink, [`run_condition_with`]
    /// writes to it).
    pub history_out: HistoryOut,
    /// The driver's target caliper pressure \[Pa\] (vehicle route): once the caliper pressure
    /// reaches it in a cycle, the pedal is held where it is until the profile's release comes
    /// down to it (a driver brakes to a deceleration, not to a travel: in a second cycle the
    /// piston may start nearer the disc). None: the profile's travel as it is.
    pub target_pressure_pa: Option<f64>,
    /// What the profile's values are.
    pub input: ProfileInput,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            settle: SettleParams::default(),
            limits: VerdictLimits::default(),
            paper_torque: PaperTorque::default(),
            // 1 ms at the default 0.1 ms step: smooth plots, CSVs of ~30k rows.
            record_every: 10,
            history_cap: 100_000,
            history_out: HistoryOut::default(),
            target_pressure_pa: None,
            input: ProfileInput::PedalTravel,
        }
    }
}

/// The result of one condition.
#[derive(Debug, Clone)]
pub struct ConditionRun {
    pub name: String,
    pub indices: Indices,
    /// True when the settle window met its tolerances before `max_settle_s`.
    pub steady: bool,
    /// End of the run \[s\].
    pub t_end_s: f64,
    /// Piston displacement at the start of the first apply \[m\].
    pub reference_displacement_m: f64,
    /// Largest pedal travel of the profile run \[m\].
    pub peak_pedal_m: f64,
    /// The caliper pressure the vehicle asks for (vehicle route), None on the pedal route.
    pub target_pressure_pa: Option<f64>,
    /// Decimated history (always including the last sample).
    pub history: Vec<Sample>,
    /// Communication steps taken (at a fixed step: run time / step).
    pub steps: u64,
    /// Steps the variable-step master took and rolled back (0 at a fixed step).
    pub rejected_steps: u64,
    /// Steps in which the seal failed and its last outputs were held (diagnostic policy).
    pub held_seal_steps: u64,
}

/// Upper bound of the steps a run takes (for a progress bar).
pub fn max_steps(profile: &PedalProfile, settle: &SettleParams, step_s: f64) -> u64 {
    ((profile.braking_end_s + settle.max_settle_s) / step_s).ceil() as u64
}

/// What a run remembers besides its end state: the first extension's restoring force (the
/// seal's output when the first release begins), the peaks, and the furthest piston
/// displacement since the last apply began (the pedal rising from zero), against which the
/// seal's `retraction` output is checked.
struct StrokeTracker {
    h: f64,
    t_first_release: f64,
    restoring_first: Option<f64>,
    peak_pressure_pa: f64,
    peak_pedal_m: f64,
    furthest_m: f64,
    pedal_m: f64,
}

impl StrokeTracker {
    fn new(profile: &PedalProfile, h: f64) -> Self {
        StrokeTracker {
            h,
            t_first_release: profile.first_release_start_s(),
            restoring_first: None,
            peak_pressure_pa: f64::NEG_INFINITY,
            peak_pedal_m: 0.0,
            furthest_m: f64::NEG_INFINITY,
            pedal_m: 0.0,
        }
    }

    fn track(&mut self, s: &Sample) {
        self.peak_pressure_pa = self.peak_pressure_pa.max(s.hydraulics.caliper_pressure_pa);
        self.peak_pedal_m = self.peak_pedal_m.max(s.pedal_travel_m);
        if self.restoring_first.is_none() && s.t_s >= self.t_first_release - 0.5 * self.h {
            self.restoring_first = Some(s.seal.restoring_force_n);
        }
        if self.pedal_m <= 0.0 && s.pedal_travel_m > 0.0 {
            self.furthest_m = f64::NEG_INFINITY;
        }
        self.pedal_m = s.pedal_travel_m;
        self.furthest_m = self.furthest_m.max(s.hydraulics.piston_displacement_m);
    }

    /// The indices of the end state `last`, with `(piston displacement, inner pad gap)` at the
    /// start of the first apply as the reference.
    fn indices_at(
        &self,
        last: &Sample,
        (reference, reference_gap): (f64, f64),
        opts: &RunOptions,
    ) -> Result<Indices, AssessError> {
        let hy = &last.hydraulics;
        let piston_displacement_m = hy.piston_displacement_m - reference;
        let restoring = last.seal.restoring_force_n;
        let sliding = last.seal.sliding_resistance_n;
        let end = EndState {
            advance_m: reference_gap - hy.brake_clearance_m,
            inner_gap_m: hy.brake_clearance_m,
            outer_gap_m: hy.outer_clearance_m,
            inner_pad_force_n: hy.pad_contact_force_n,
            outer_pad_force_n: hy.outer_pad_contact_force_n,
            // The braking torque at the end: equal to the hydraulics' drag torque once the
            // pedal is released, and the torque of a pedal still held at standstill otherwise.
            drag_torque_nm: hy.braking_torque_nm,
        };
        let lim = &opts.limits;
        Ok(Indices {
            drag_torque_nm: end.drag_torque_nm,
            drag_torque_paper_nm: opts
                .paper_torque
                .torque_nm(end.inner_pad_force_n, hy.outer_clearance_m),
            residual_pressure_pa: hy.caliper_pressure_pa,
            clearance_double_m: hy.brake_clearance_double_m,
            piston_displacement_m,
            piston_advance_m: end.advance_m,
            inner_pad_force_n: end.inner_pad_force_n,
            outer_pad_force_n: end.outer_pad_force_n,
            inner_gap_m: end.inner_gap_m,
            outer_gap_m: end.outer_gap_m,
            peak_pressure_pa: self.peak_pressure_pa,
            restoring_force_first_n: self.restoring_first.unwrap_or(restoring),
            restoring_force_n: restoring,
            sliding_resistance_n: sliding,
            mechanism: Mechanism::of(restoring, sliding, lim.mechanism_tolerance_n),
            retraction_m: last.seal.retraction_m,
            piston_return_m: self.furthest_m - hy.piston_displacement_m,
            margins: Margins::of(&end, lim),
            verdict: verdict(&end, lim)?,
        })
    }
}

/// Emits progress in ticks of h_min, in blocks of 1000 as the fixed-step loop always did.
struct Progress<F> {
    pending: u64,
    f: F,
}

impl<F: FnMut(u64)> Progress<F> {
    fn add(&mut self, ticks: u64) {
        self.pending += ticks;
        while self.pending >= 1000 {
            (self.f)(1000);
            self.pending -= 1000;
        }
    }
    fn flush(&mut self) {
        (self.f)(self.pending);
        self.pending = 0;
    }
}

/// Ticks (units of h_min) of the times a run must land on: the profile's knots (so that a
/// long step does not cut a corner of the pedal), the start of braking and of the first
/// release (the reference and the first restoring force are read there).
fn stops(profile: &PedalProfile, h: f64) -> Vec<u64> {
    let tick = |t: f64| (t / h - 1e-6).ceil().max(0.0) as u64;
    let mut v: Vec<u64> = profile.knots.iter().map(|k| tick(k.0)).collect();
    v.push(tick(profile.braking_start_s));
    v.push(tick(profile.first_release_start_s()));
    v.sort_unstable();
    v.dedup();
    v
}

/// The ticks to the next of `stops` after `now`, or to `end`, whichever is first.
fn room(stops: &[u64], now: u64, end: u64) -> u64 {
    // `stops` is sorted, and a trace has one per row: a binary search.
    let next = stops
        .get(stops.partition_point(|&k| k <= now))
        .copied()
        .unwrap_or(u64::MAX);
    next.min(end).saturating_sub(now).max(1)
}

/// Drop every other sample of `history`, keeping the first and the last.
fn thin(history: &mut Vec<Sample>) {
    let n = history.len();
    let mut k = 0;
    history.retain(|_| {
        k += 1;
        (k - 1) % 2 == 0 || k == n
    });
}

/// The two histories of a run: the capped one in memory (the figures') and the rows streamed
/// to the sink (the files'), each keeping the step that reaches or passes each multiple of
/// its interval ([`crosses`]) and the last sample.
struct Histories<'a> {
    kept: Vec<Sample>,
    every: u64,
    cap: usize,
    sink: &'a mut dyn HistorySink,
    sink_every: u64,
    /// The time of the last row written to the sink.
    streamed_t: Option<f64>,
}

impl<'a> Histories<'a> {
    fn new(opts: &RunOptions, sink: &'a mut dyn HistorySink) -> Self {
        let sink_every = sink.every_ticks().max(1);
        Self {
            kept: Vec::new(),
            every: opts.record_every,
            cap: opts.history_cap,
            sink,
            sink_every,
            streamed_t: None,
        }
    }

    /// The sample `s` of a step from tick `before` to tick `after`.
    fn step(&mut self, before: u64, after: u64, s: &Sample) -> Result<(), AssessError> {
        if crosses(before, after, self.sink_every) {
            self.sink.write(s)?;
            self.streamed_t = Some(s.t_s);
        }
        if crosses(before, after, self.every) {
            self.kept.push(*s);
            if self.kept.len() > self.cap {
                thin(&mut self.kept);
                self.every = self.every.saturating_mul(2);
            }
        }
        Ok(())
    }

    /// Both histories with the run's last sample; the kept one.
    fn end(mut self, last: &Sample) -> Result<Vec<Sample>, AssessError> {
        if self.kept.last().map(|s| s.t_s) != Some(last.t_s) {
            self.kept.push(*last);
        }
        if self.streamed_t != Some(last.t_s) {
            self.sink.write(last)?;
        }
        Ok(self.kept)
    }
}

/// Run `profile` through `sim` (a fresh loop at t = 0), settle, and compute the indices.
/// `on_steps(n)` is called with the number of h_min ticks done since its last call.
pub fn run_condition<H: HydraulicsUnit, S: SealUnit>(
    sim: &mut CoSimulation<H, S>,
    profile: &PedalProfile,
    opts: &RunOptions,
    on_steps: impl FnMut(u64),
) -> Result<ConditionRun, AssessError> {
    run_condition_with(sim, profile, opts, &mut NoHistory, on_steps)
}

/// [`run_condition`] that also writes the history rows to `sink` as the loop produces them:
/// the sample that reaches or passes each multiple of the sink's interval, and the last one.
pub fn run_condition_with<H: HydraulicsUnit, S: SealUnit>(
    sim: &mut CoSimulation<H, S>,
    profile: &PedalProfile,
    opts: &RunOptions,
    sink: &mut dyn HistorySink,
    on_steps: impl FnMut(u64),
) -> Result<ConditionRun, AssessError> {
    opts.settle.validate()?;
    if opts.record_every == 0 || opts.history_cap < 2 {
        return Err(AssessError::Condition(
            "record_every must be >= 1 and history_cap >= 2".into(),
        ));
    }
    let h = sim.params().step_s;
    let mut histories = Histories::new(opts, sink);
    let mut progress = Progress {
        pending: 0,
        f: on_steps,
    };
    let mut reference = None;
    // The driver's hold (see `RunOptions::target_pressure_pa`): the travel at which the
    // pressure reached the target in the current cycle, cleared when the profile is back at 0.
    let mut hold: Option<f64> = None;
    let mut take = |sim: &mut CoSimulation<H, S>, max_ticks: u64| -> Result<Sample, AssessError> {
        let t_next = (sim.ticks() + 1) as f64 * h;
        let last = sim.last();
        let t_before = last.t_s;
        if profile.travel_m(t_next) <= 0.0 {
            hold = None;
        } else if let Some(p) = opts.target_pressure_pa {
            if hold.is_none() && last.hydraulics.caliper_pressure_pa >= p {
                hold = Some(last.pedal_travel_m);
            }
        }
        let held = hold;
        let demand = |t: f64| {
            let wanted = profile.travel_m(t);
            match opts.input {
                ProfileInput::PedalTravel => {
                    Demand::PedalTravel(held.map_or(wanted, |x| wanted.min(x)))
                }
                ProfileInput::Pressure { .. } => Demand::Pressure(wanted),
            }
        };
        let before = sim.ticks();
        let mut s = sim.advance(demand, max_ticks).map_err(AssessError::Cosim)?;
        // The profile may be back at 0 inside the step (a step that does not land on the knot
        // between two cycles): the driver's hold ends there too, or the next cycle would be
        // held at this cycle's travel.
        if profile.touches_zero(t_before, s.t_s) {
            hold = None;
        }
        if let ProfileInput::Pressure { pedal_ratio } = opts.input {
            s.pedal_travel_m = s.hydraulics.master_piston_travel_m * pedal_ratio;
        }
        histories.step(before, sim.ticks(), &s)?;
        progress.add(sim.ticks() - before);
        Ok(s)
    };
    let mut stroke = StrokeTracker::new(profile, h);
    let stops = stops(profile, h);
    // Apply/hold/release phase.
    let n_profile = (profile.braking_end_s / h).ceil() as u64;
    let mut last = *sim.last();
    // (piston displacement in the bore, inner pad gap) at the start of the first apply.
    let refs = |s: &Sample| {
        (
            s.hydraulics.piston_displacement_m,
            s.hydraulics.brake_clearance_m,
        )
    };
    if profile.braking_start_s <= 0.0 {
        reference = Some(refs(&last));
    }
    while sim.ticks() < n_profile {
        last = take(sim, room(&stops, sim.ticks(), n_profile))?;
        stroke.track(&last);
        if reference.is_none() && last.t_s >= profile.braking_start_s - 0.5 * h {
            reference = Some(refs(&last));
        }
    }
    let (reference, reference_gap) = reference.unwrap_or((0.0, 0.0));
    // Settle phase: pedal at zero (the profile is 0 past its end); stop when one window meets
    // the tolerances after at least min_settle_s.
    let watch = |s: &Sample| {
        [
            s.hydraulics.piston_displacement_m,
            s.hydraulics.drag_torque_nm,
            s.hydraulics.caliper_pressure_pa,
        ]
    };
    let t_release = last.t_s;
    let mut window = Window::new(t_release, watch(&last));
    let mut window_start = sim.ticks();
    let window_ticks = ((opts.settle.window_s / h - 0.5).ceil() as u64).max(1);
    let mut steady = false;
    let settle_start = sim.ticks();
    let settle_end = settle_start + (opts.settle.max_settle_s / h).ceil() as u64;
    while sim.ticks() < settle_end {
        let end = settle_end.min(window_start + window_ticks);
        last = take(sim, end - sim.ticks())?;
        stroke.track(&last);
        window.push(watch(&last));
        if window.elapsed(last.t_s) >= opts.settle.window_s - 0.5 * h {
            if window.steady(&opts.settle)
                && last.t_s - t_release >= opts.settle.min_settle_s - 0.5 * h
            {
                steady = true;
                break;
            }
            window = Window::new(last.t_s, watch(&last));
            window_start = sim.ticks();
        }
    }
    progress.flush();
    let history = histories.end(&last)?;
    let indices = stroke.indices_at(&last, (reference, reference_gap), opts)?;
    Ok(ConditionRun {
        name: profile.name.clone(),
        indices,
        steady,
        t_end_s: last.t_s,
        reference_displacement_m: reference,
        peak_pedal_m: stroke.peak_pedal_m,
        target_pressure_pa: None,
        history,
        steps: sim.steps(),
        rejected_steps: sim.rejected_steps(),
        held_seal_steps: sim.held_seal_steps(),
    })
}
