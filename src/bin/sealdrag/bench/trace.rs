//! Item 7: a long measured trace replayed as `sealdrag assess --trace` replays it (issue 23,
//! item 6): an hour of master-cylinder pressure at 0.01 s rows with 198 brake events of
//! 0.3–3 MPa lasting 1.5–8 s (seeded), through the variable-step master in-process, the
//! history files at their default interval. The run is a child process of this executable
//! (`--trace-child`), so its wall time is the command's, start to report, and its peak
//! memory is its own high-water mark (`VmHWM` of /proc/self/status): `trace_hour_wall_s`,
//! `trace_hour_peak_rss_mb`.

use anyhow::Context;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::io::Write as _;
use std::path::Path;
use std::time::Instant;

/// The trace of the targets: an hour, 198 events (one per ~18 s), rows every 0.01 s.
pub const HOUR_S: f64 = 3600.0;
const EVENTS_PER_HOUR: f64 = 198.0;
const ROW_S: f64 = 0.01;
const SEED: u64 = 23;

/// The figures of item 7.
#[derive(Debug, Clone)]
pub struct TraceFigures {
    /// Seconds of the trace and its brake events.
    pub trace_s: f64,
    pub events: usize,
    /// Wall seconds of the child's `sealdrag assess --trace` and its peak resident memory.
    pub wall_s: f64,
    pub peak_rss_mb: f64,
    /// Bytes of the history CSV it wrote.
    pub csv_bytes: u64,
}

impl TraceFigures {
    pub fn nan(trace_s: f64) -> Self {
        Self {
            trace_s,
            events: 0,
            wall_s: f64::NAN,
            peak_rss_mb: f64::NAN,
            csv_bytes: 0,
        }
    }
}

/// One brake event: start \[s\], duration \[s\], pressure \[MPa\].
type Event = (f64, f64, f64);

/// `events` events, one in each equal slot of `seconds` at a random place in it (0.5 s clear
/// of its ends), 1.5–8 s long at 0.3–3 MPa; seeded.
fn events(seconds: f64, events: usize, seed: u64) -> Vec<Event> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let slot = seconds / events as f64;
    (0..events)
        .map(|k| {
            let d = rng.random_range(1.5..8.0_f64).min(slot - 1.5);
            let p = rng.random_range(0.3..3.0);
            let t0 = k as f64 * slot + 0.5 + rng.random::<f64>() * (slot - d - 1.0);
            (t0, d, p)
        })
        .collect()
}

/// The pressure \[MPa\] of `e` at `t`: a ramp up in min(0.4 s, d/4), held, a ramp down in
/// min(0.3 s, d/4); 0 outside.
fn pressure(e: &Event, t: f64) -> f64 {
    let (t0, d, p) = *e;
    let (up, down) = ((d / 4.0).min(0.4), (d / 4.0).min(0.3));
    if t < t0 || t > t0 + d {
        0.0
    } else if t < t0 + up {
        p * (t - t0) / up
    } else if t > t0 + d - down {
        p * (t0 + d - t) / down
    } else {
        p
    }
}

/// Write the trace of `seconds` (events in proportion to the hour's) to `path`; returns
/// the number of events.
pub fn write_trace(path: &Path, seconds: f64) -> anyhow::Result<usize> {
    let n = ((seconds / HOUR_S * EVENTS_PER_HOUR).round() as usize).max(1);
    anyhow::ensure!(
        seconds / n as f64 >= 10.0,
        "a trace of {seconds} s is too short for its events (10 s each at least)"
    );
    let ev = events(seconds, n, SEED);
    let slot = seconds / n as f64;
    let file = std::fs::File::create(path).with_context(|| path.display().to_string())?;
    let mut out = std::io::BufWriter::new(file);
    writeln!(out, "time_s,pressure_mpa")?;
    let rows = (seconds / ROW_S).round() as usize;
    for k in 0..=rows {
        let t = k as f64 * ROW_S;
        let e = &ev[((t / slot) as usize).min(n - 1)];
        writeln!(out, "{t:.2},{:.4}", pressure(e, t))?;
    }
    out.flush()?;
    Ok(n)
}

/// The child: `sealdrag assess --trace FILE --adaptive --backend in-process --out DIR`
/// (with `--json`, so the table is not printed), then its own peak memory as the last line
/// of stdout, `{"vm_hwm_kb": N}`.
pub fn child(trace: &Path, out: &Path) -> anyhow::Result<()> {
    #[derive(clap::Parser)]
    struct Assess {
        #[command(flatten)]
        args: crate::assess::AssessArgs,
    }
    let a = <Assess as clap::Parser>::try_parse_from([
        "assess".as_ref(),
        "--trace".as_ref(),
        trace.as_os_str(),
        "--adaptive".as_ref(),
        "--backend".as_ref(),
        "in-process".as_ref(),
        "--json".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ])?;
    crate::assess::run(a.args)?;
    let status = std::fs::read_to_string("/proc/self/status").context("/proc/self/status")?;
    let kb = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        .context("no VmHWM in /proc/self/status")?;
    println!("{}", serde_json::json!({ "vm_hwm_kb": kb }));
    Ok(())
}

/// Write the trace of `seconds`, replay it in a child and read its figures.
pub fn measure(seconds: f64) -> anyhow::Result<TraceFigures> {
    let dir = std::env::temp_dir().join(format!("sealdrag_bench_trace_{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| dir.display().to_string())?;
    let r = measure_in(&dir, seconds);
    let _ = std::fs::remove_dir_all(&dir);
    r
}

fn measure_in(dir: &Path, seconds: f64) -> anyhow::Result<TraceFigures> {
    let trace = dir.join("hour.csv");
    let events = write_trace(&trace, seconds)?;
    let out = dir.join("out");
    let exe = std::env::current_exe().context("own executable")?;
    let t0 = Instant::now();
    let o = std::process::Command::new(exe)
        .args(["bench", "--trace-child"])
        .arg(&trace)
        .arg("--trace-child-out")
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .output()
        .context("spawn the trace child")?;
    let wall_s = t0.elapsed().as_secs_f64();
    anyhow::ensure!(
        o.status.success(),
        "the trace child failed ({}): {}",
        o.status,
        String::from_utf8_lossy(&o.stderr).trim()
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    let last = stdout
        .lines()
        .last()
        .context("the trace child printed nothing")?;
    let v: serde_json::Value = serde_json::from_str(last).context("the trace child's memory")?;
    let kb = v["vm_hwm_kb"].as_f64().context("no vm_hwm_kb")?;
    let csv = out.join("hour.csv");
    let csv_bytes = std::fs::metadata(&csv)
        .with_context(|| csv.display().to_string())?
        .len();
    Ok(TraceFigures {
        trace_s: seconds,
        events,
        wall_s,
        peak_rss_mb: kb / 1024.0,
        csv_bytes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The events stay inside their slots and the stated ranges, so the trace has as many
    /// separate brake events as it says.
    #[test]
    fn events_are_separate_and_in_their_ranges() {
        let slot = HOUR_S / EVENTS_PER_HOUR;
        for (k, e) in events(HOUR_S, 198, SEED).iter().enumerate() {
            let (t0, d, p) = *e;
            assert!((1.5..8.0).contains(&d) && (0.3..3.0).contains(&p), "{e:?}");
            assert!(t0 >= k as f64 * slot + 0.5, "{e:?}");
            assert!(t0 + d <= (k + 1) as f64 * slot - 0.5 + 1e-9, "{e:?}");
        }
        let e = (10.0, 2.0, 1.0);
        assert_eq!(pressure(&e, 9.99), 0.0);
        assert!((pressure(&e, 10.2) - 0.5).abs() < 1e-12);
        assert_eq!(pressure(&e, 11.0), 1.0);
        assert!((pressure(&e, 11.85) - 0.5).abs() < 1e-12);
    }
}
