//! End to end on a synthetic CSV log with a logged pedal channel and two planted kinds of
//! braking event: the pipeline must separate them, report the planted characteristics, and not
//! flag logged pedal data as estimated.

use sealdrag::conditions::read::{LogFormat, parse_log};
use sealdrag::conditions::{ConditionsError, Log, Params, analyse};

/// 1 Hz CSV: cruise at 50 km/h, brake at `a` m/s² for 6 s with the pedal at `pedal` mm (ramped
/// over the first 2 s), re-accelerate at 1 m/s², repeat. Light events (0.5 m/s², 15 mm) and hard
/// events (2.0 m/s², 50 mm) alternate, each with a ±2 % deterministic spread.
fn synthetic_csv() -> String {
    synthetic_csv_with(16, true, false)
}

/// `events` braking events as above; `jitter` = the ±2 % spread (else exact repeats); `zero_pressure`
/// adds a logged `pressure_mpa` column that is 0 throughout (two zero-variance features).
fn synthetic_csv_with(events: usize, jitter: bool, zero_pressure: bool) -> String {
    let mut s = String::from("time_s,speed_kmh,accel_mps2,pedal_mm");
    s.push_str(if zero_pressure {
        ",pressure_mpa\n"
    } else {
        "\n"
    });
    let mut t = 0.0;
    let mut v = 50.0_f64;
    let row = |s: &mut String, t: &mut f64, v: f64, a: f64, p: f64| {
        s.push_str(&format!("{t},{v:.4},{a:.4},{p:.4}"));
        s.push_str(if zero_pressure { ",0\n" } else { "\n" });
        *t += 1.0;
    };
    for i in 0..events {
        let jitter = if jitter {
            1.0 + 0.02 * ((i * 7 % 5) as f64 - 2.0) / 2.0
        } else {
            1.0
        };
        let (a, pedal) = if i % 2 == 0 { (0.5, 15.0) } else { (2.0, 50.0) };
        let (a, pedal) = (a * jitter, pedal * jitter);
        for _ in 0..20 {
            row(&mut s, &mut t, v, 0.0, 0.0);
        }
        for k in 0..6 {
            let p = pedal * ((k + 1) as f64 / 2.0).min(1.0);
            row(&mut s, &mut t, v, -a, p);
            v -= a * 3.6;
        }
        while v < 50.0 {
            row(&mut s, &mut t, v, 1.0, 0.0);
            v = (v + 3.6).min(50.0);
        }
    }
    s
}

#[test]
fn planted_events_with_logged_pedal() {
    let (mut trips, warnings) =
        parse_log("synthetic.csv", &synthetic_csv(), LogFormat::Auto).unwrap();
    assert!(warnings.is_empty());
    let log = trips.pop().unwrap();
    assert!(log.pedal_mm.is_some());
    let p = Params {
        k_min: 2,
        k_max: 2,
        ..Params::default()
    };
    let a = analyse(&[log], &p, |_, _| {}).unwrap();
    assert_eq!(a.segments_total, 16);
    assert!(!a.pedal_estimated && a.pressure_estimated);
    // Logged pedal features enter the PCA, the estimated pressure features do not.
    assert_eq!(a.pca_columns, (0..13).collect::<Vec<_>>());
    assert_eq!(a.cluster_sizes.iter().copied().max(), Some(8));
    // Ordered by initial speed they tie (50 km/h), so look them up by deceleration.
    let mut c = a.conditions.clone();
    c.sort_by(|x, y| x.max_decel_mps2.total_cmp(&y.max_decel_mps2));
    let (light, hard) = (&c[0], &c[1]);
    assert!(!light.estimated && !hard.estimated);
    assert_eq!((light.segments, hard.segments), (8, 8));
    // Planted values within the ±2 % spread plus smoothing/resampling at the segment edges:
    // max deceleration 0.5 / 2.0 m/s², max pedal 15 / 50 mm (logged, smoothed), initial speed
    // ~50 km/h, a single apply per event.
    assert!((light.max_decel_mps2 - 0.5).abs() < 0.05, "{light:?}");
    assert!((hard.max_decel_mps2 - 2.0).abs() < 0.1, "{hard:?}");
    assert!((light.max_pedal_mm - 15.0).abs() < 1.0, "{light:?}");
    assert!((hard.max_pedal_mm - 50.0).abs() < 2.5, "{hard:?}");
    assert!((light.initial_speed_kmh - 50.0).abs() < 3.0, "{light:?}");
    assert_eq!((light.apply_cycles, hard.apply_cycles), (1, 1));
    // Hard events shed 6 s × 2 m/s² × 3.6 = 43 km/h, light ones 10.8 km/h.
    assert!(
        hard.speed_range_kmh > 35.0 && light.speed_range_kmh < 15.0,
        "{c:?}"
    );
}

fn log_of(csv: &str) -> Log {
    let (mut trips, _) = parse_log("synthetic.csv", csv, LogFormat::Auto).unwrap();
    assert_eq!(trips.len(), 1);
    trips.pop().unwrap()
}

/// The rows of a synthetic CSV (header dropped) with `dt` added to every time.
fn shifted_rows(csv: &str, dt: f64) -> String {
    csv.lines()
        .skip(1)
        .map(|l| {
            let (t, rest) = l.split_once(',').unwrap();
            format!("{},{rest}\n", t.parse::<f64>().unwrap() + dt)
        })
        .collect()
}

// A file holding several trips: the 16-event log, then the same log again with its clock
// restarted at 0, then a third copy whose clock jumps back to 100 s (inside the first trip's
// time span, not to zero). Three trips, no row skipped, three times the segments of one.
#[test]
fn restarted_and_backward_time_are_new_trips() {
    let one = synthetic_csv();
    let rows_per_trip = one.lines().count() - 1;
    let mut text = one.clone();
    text.push_str(&shifted_rows(&one, 0.0));
    text.push_str(&shifted_rows(&one, 100.0));
    let (trips, warnings) = parse_log("trips.csv", &text, LogFormat::Auto).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(trips.len(), 3);
    assert!(trips.iter().all(|t| t.len() == rows_per_trip));
    assert_eq!(trips[2].t_s[0], 100.0);
    let p = Params {
        k_min: 2,
        k_max: 2,
        ..Params::default()
    };
    let a = analyse(&trips, &p, |_, _| {}).unwrap();
    assert_eq!((a.trips, a.stats.raw_samples), (3, 3 * rows_per_trip));
    assert_eq!(a.segments_total, 48);
    assert_eq!(a.cluster_sizes, vec![24, 24]);
}

// A recording gap longer than a few samples splits a trip: at 1 Hz, three missing rows (a 4 s
// step) make two pieces, two missing rows (3 s, e.g. dropped outliers) are interpolated over.
// The hole is cut in the middle of a 20 s cruise (a = 0, no pedal), so the 16 events remain.
#[test]
fn gap_of_a_few_samples_splits_the_trip() {
    let p = Params {
        k_min: 2,
        k_max: 2,
        ..Params::default()
    };
    let csv = synthetic_csv();
    let lines: Vec<&str> = csv.lines().collect();
    let cruise = |l: &str| l.ends_with(",0.0000,0.0000");
    // first row past the middle with 8 cruise rows on either side
    let from = (lines.len() / 2..lines.len() - 8)
        .find(|&i| lines[i - 8..i + 8].iter().all(|l| cruise(l)))
        .unwrap();
    let without = |missing: usize| {
        let mut s: Vec<&str> = lines[..from].to_vec();
        s.extend_from_slice(&lines[from + missing..]);
        s.join("\n") + "\n"
    };
    for (missing, pieces) in [(0, 1), (2, 1), (3, 2)] {
        let a = analyse(&[log_of(&without(missing))], &p, |_, _| {}).unwrap();
        assert_eq!(a.stats.pieces, pieces, "{missing} rows missing");
        assert_eq!(a.segments_total, 16, "{missing} rows missing");
    }
}

// A log with a pedal channel and one without: the pedal features are estimated for some
// segments, so none enter the PCA (a column is measured or it is left out); each condition is
// labelled estimated by its own representative segment.
#[test]
fn partly_estimated_pedal_stays_out_of_the_pca() {
    let logged = log_of(&synthetic_csv());
    let unlogged = Log {
        name: "no pedal".into(),
        pedal_mm: None,
        ..logged.clone()
    };
    let p = Params {
        k_min: 2,
        k_max: 2,
        ..Params::default()
    };
    let a = analyse(&[logged, unlogged], &p, |_, _| {}).unwrap();
    assert!(a.pedal_estimated);
    assert_eq!(a.pca_columns, (0..10).collect::<Vec<_>>());
    assert_eq!(a.features.iter().filter(|f| f.pedal_estimated).count(), 16);
    for (c, &l) in a.conditions.iter().zip(&a.order) {
        assert_eq!(
            c.estimated,
            a.features[a.representatives[l]].pedal_estimated
        );
    }
}

fn cruise(seconds: usize) -> Log {
    Log {
        name: "cruise".into(),
        t_s: (0..seconds).map(|i| i as f64).collect(),
        v_kmh: vec![50.0; seconds],
        ..Log::default()
    }
}

// Nothing to cluster is a typed error, not a panic: no logs, a log without braking (constant
// 50 km/h: a = 0 everywhere), a log with one braking event (clustering k ≥ 2 needs ≥ 3).
#[test]
fn too_little_braking_is_an_error() {
    let p = Params::default();
    let found = |logs: &[Log]| match analyse(logs, &p, |_, _| {}) {
        Err(ConditionsError::TooFewSegments { found, needed }) => {
            assert_eq!(needed, 3);
            found
        }
        other => panic!("expected TooFewSegments, got {other:?}"),
    };
    assert_eq!(found(&[]), 0);
    assert_eq!(found(&[cruise(600)]), 0);
    assert_eq!(found(&[log_of(&synthetic_csv_with(1, true, false))]), 1);
}

// Logs built in code bypass the reader's row checks: unequal channel lengths, NaN, time going
// backwards and a negative speed are input errors naming the log, never an index panic or a
// NaN handed to the eigen-solver.
#[test]
fn malformed_logs_are_errors() {
    let p = Params::default();
    let is_input_err = |log: Log| {
        let r = analyse(&[log], &p, |_, _| {});
        assert!(
            matches!(&r, Err(ConditionsError::Input(m)) if m.starts_with("bad")),
            "{r:?}"
        );
    };
    let base = || Log {
        name: "bad".into(),
        ..log_of(&synthetic_csv())
    };
    let mut l = base();
    l.v_kmh.pop();
    is_input_err(l);
    let mut l = base();
    l.a_mps2.as_mut().unwrap().truncate(10);
    is_input_err(l);
    let mut l = base();
    l.pedal_mm.as_mut().unwrap()[100] = f64::NAN;
    is_input_err(l);
    let mut l = base();
    l.t_s[50] = l.t_s[49];
    is_input_err(l);
    let mut l = base();
    l.v_kmh[7] = -1.0;
    is_input_err(l);
    // Out-of-range preprocessing parameters are refused too (a 1e9 Hz grid would not fit in
    // memory).
    let mut q = Params::default();
    q.preprocess.rate_hz = 1e9;
    assert!(matches!(
        analyse(&[log_of(&synthetic_csv())], &q, |_, _| {}),
        Err(ConditionsError::Input(_))
    ));
}

// Zero-variance features: a logged pressure of 0 throughout makes max/mean pressure constant.
// Standardisation maps them to 0 (no division by a zero std), they get zero eigenvalues, and the
// two planted kinds of event are still found.
#[test]
fn constant_features_are_standardised_to_zero() {
    let p = Params {
        k_min: 2,
        k_max: 2,
        ..Params::default()
    };
    let a = analyse(
        &[log_of(&synthetic_csv_with(16, true, true))],
        &p,
        |_, _| {},
    )
    .unwrap();
    assert!(!a.pressure_estimated);
    // columns 13, 14 = max_pressure_mpa, mean_pressure_mpa (features::FEATURE_NAMES)
    assert_eq!((a.pca.std[13], a.pca.std[14]), (0.0, 0.0));
    assert!(a.pca.explained.iter().all(|e| e.is_finite()));
    assert!(a.pca.eigenvalues[13].abs() < 1e-9 && a.pca.eigenvalues[14].abs() < 1e-9);
    assert_eq!(a.cluster_sizes, vec![8, 8]);
}

// Exactly repeated events of two kinds: every cluster is (up to rounding) a single point. The
// CH index of the perfect partition is huge or, with W = 0 exactly, its limit +∞; it must be
// chosen, not skipped (k = 2 from the range 2..8), and the result carries the two kinds.
#[test]
fn exactly_repeated_events_cluster_without_error() {
    let a = analyse(
        &[log_of(&synthetic_csv_with(16, false, false))],
        &Params::default(),
        |_, _| {},
    )
    .unwrap();
    assert_eq!(a.k, 2, "{:?}", a.ch_index);
    assert_eq!(a.cluster_sizes, vec![8, 8]);
    let mut d: Vec<f64> = a.conditions.iter().map(|c| c.max_decel_mps2).collect();
    d.sort_by(f64::total_cmp);
    assert!(
        (d[0] - 0.5).abs() < 0.05 && (d[1] - 2.0).abs() < 0.1,
        "{d:?}"
    );
}
