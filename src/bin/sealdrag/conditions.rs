//! `sealdrag conditions`: the command line over the library's `conditions::pipeline::analyse`.

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use sealdrag::conditions::features::{FEATURE_NAMES, RoadLoad};
use sealdrag::conditions::kmeans::KMeansParams;
use sealdrag::conditions::pipeline::{Analysis, Params, analyse};
use sealdrag::conditions::plot::{ch_svg, pc_scatter_svg};
use sealdrag::conditions::read::{LogFormat, collect_inputs, read_log};
use sealdrag::conditions::segment::SegmentParams;
use std::path::PathBuf;

/// `--format`: the library's [`LogFormat`] as a clap value (the library has no clap); the
/// variants' docs are the help text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// CSV if the first line is a header of names, else whitespace columns t, v\[, a\].
    Auto,
    /// Comma-separated with a header: `time_s`, `speed_kmh`, optional `accel_mps2`, `pedal_mm`,
    /// `pressure_mpa` (any order, extra columns ignored).
    Csv,
    /// Keskin et al. OBD-II trips: whitespace-separated t \[s\], v \[km/h\], a \[m/s²\], no header.
    Keskin,
    /// NREL ADVISOR cycles: CSV `time_s,speed_kmh` with a header (read as `csv`).
    Advisor,
}

impl From<Format> for LogFormat {
    fn from(f: Format) -> Self {
        match f {
            Format::Auto => LogFormat::Auto,
            Format::Csv => LogFormat::Csv,
            Format::Keskin => LogFormat::Keskin,
            Format::Advisor => LogFormat::Advisor,
        }
    }
}

/// Command-line arguments of `sealdrag conditions`.
#[derive(Debug, clap::Args)]
pub struct ConditionsArgs {
    /// Log files or directories (their .txt/.csv files).
    #[arg(long, required = true, num_args = 1..)]
    pub input: Vec<PathBuf>,
    /// Input format.
    #[arg(long, value_enum, default_value = "auto")]
    pub format: Format,
    /// Write the conditions file (the input of `sealdrag assess --conditions`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Range of cluster counts tried, "MIN..MAX" (inclusive, 2 ≤ MIN ≤ MAX ≤ 50).
    #[arg(long, default_value = "2..8", value_parser = parse_k_range)]
    pub k_range: (usize, usize),
    /// Seed of the K-means initialisation.
    #[arg(long, default_value_t = 42)]
    pub seed: u64,
    /// Directory for SVG plots (PC scatter, CH index against k).
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Print one JSON object instead of the text report.
    #[arg(long)]
    pub json: bool,
    /// Shortest braking segment kept [s].
    #[arg(long, default_value_t = 2.0)]
    pub min_segment_s: f64,
    /// Apply Table 4 strictly: do not extend a braking segment through the stop below 5 km/h.
    #[arg(long)]
    pub table4_strict: bool,
    /// Vehicle mass for the road-load correction [kg].
    #[arg(long, default_value_t = 2500.0)]
    pub mass_kg: f64,
    /// K-means restarts per k.
    #[arg(long, default_value_t = 10)]
    pub restarts: usize,
}

/// Largest k accepted by `--k-range`.
const K_MAX_LIMIT: usize = 50;

fn parse_k_range(s: &str) -> Result<(usize, usize), String> {
    let (a, b) = s.split_once("..").ok_or("expected MIN..MAX, e.g. 2..8")?;
    let a: usize = a.trim().parse().map_err(|e| format!("{e}"))?;
    let b: usize = b
        .trim()
        .trim_start_matches('=')
        .parse()
        .map_err(|e| format!("{e}"))?;
    // K-means cost grows with k (n · k per Lloyd iteration, for every k tried): a typo such
    // as 2..800 would run for hours, so the range is capped.
    if a < 2 || b < a || b > K_MAX_LIMIT {
        return Err(format!("need 2 ≤ MIN ≤ MAX ≤ {K_MAX_LIMIT}"));
    }
    Ok((a, b))
}

/// Pipeline parameters from the command line (defaults for everything not on it).
pub fn pipeline_params(args: &ConditionsArgs) -> Params {
    let d = Params::default();
    Params {
        k_min: args.k_range.0,
        k_max: args.k_range.1,
        kmeans: KMeansParams {
            seed: args.seed,
            n_init: args.restarts.max(1),
            ..d.kmeans
        },
        segment: SegmentParams {
            min_duration_s: args.min_segment_s,
            extend_to_stop: !args.table4_strict,
            ..d.segment
        },
        road: RoadLoad {
            mass_kg: args.mass_kg,
            ..d.road
        },
        ..d
    }
}

/// The `--json` object.
pub fn report_json(a: &Analysis, source: &str, warnings: usize) -> serde_json::Value {
    let ch: serde_json::Map<String, serde_json::Value> = a
        .ch_index
        .iter()
        .map(|(k, v)| (k.to_string(), serde_json::json!(v)))
        .collect();
    serde_json::json!({
        "source": source,
        "hours": a.hours,
        "braking_hours": a.braking_hours,
        "raw_samples": a.stats.raw_samples,
        "outlier_samples": a.stats.outlier_samples,
        "skipped_rows": warnings,
        "segments_total": a.segments_total,
        "outlier_segments": a.outlier_segments,
        "short_piece_samples": a.stats.short_piece_samples,
        "trips": a.trips,
        "pieces": a.stats.pieces,
        "segments_used": a.features.len(),
        "features": FEATURE_NAMES,
        "pca_features": a.pca_columns.iter().map(|&j| FEATURE_NAMES[j]).collect::<Vec<_>>(),
        "excluded_features": excluded_features(a),
        "eigenvalues": a.pca.eigenvalues,
        "explained_variance": a.pca.explained,
        "components_kept": a.pca.kept,
        "ch_index": ch,
        "k": a.k,
        "pedal_estimated": a.pedal_estimated,
        "pressure_estimated": a.pressure_estimated,
        "pedal_feel": {
            "dead_travel_mm": a.pedal_feel.dead_travel_mm,
            "mm_per_mps2": a.pedal_feel.mm_per_mps2,
            "mpa_per_mps2": a.pedal_feel.mpa_per_mps2,
        },
        "conditions": a.conditions,
    })
}

/// The features left out of PCA and clustering (estimated, not measured).
fn excluded_features(a: &Analysis) -> Vec<&'static str> {
    (0..FEATURE_NAMES.len())
        .filter(|j| !a.pca_columns.contains(j))
        .map(|j| FEATURE_NAMES[j])
        .collect()
}

/// A progress bar on stderr over `len` items, hidden unless `show`.
fn progress_bar(len: usize, show: bool, unit: &str) -> ProgressBar {
    let bar = if show {
        ProgressBar::new(len as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(&format!("{{msg}} [{{bar:30}}] {{pos}}/{{len}} {unit}"))
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

pub fn run(args: ConditionsArgs) -> anyhow::Result<()> {
    let files = collect_inputs(&args.input)?;
    let bar = progress_bar(files.len(), files.len() > 3, "files");
    bar.set_message("reading");
    let mut logs = Vec::new();
    let mut warnings = Vec::new();
    for f in &files {
        let (trips, w) = read_log(f, args.format.into())?;
        logs.extend(trips);
        warnings.extend(w);
        bar.inc(1);
    }
    bar.finish_and_clear();
    for w in warnings.iter().take(20) {
        eprintln!("warning: skipped {w}");
    }
    if warnings.len() > 20 {
        eprintln!("warning: ... {} skipped rows in all", warnings.len());
    }
    let p = pipeline_params(&args);
    // Long inputs: many files, or a few long ones (~1 s of work per 10^6 rows).
    let rows: usize = logs.iter().map(|l| l.len()).sum();
    let bar = progress_bar(logs.len(), files.len() > 3 || rows > 200_000, "logs");
    bar.set_message("analysing");
    let a = analyse(&logs, &p, |done, _| bar.set_position(done as u64));
    bar.finish_and_clear();
    let a = a?;
    let source = format!(
        "sealdrag conditions: {} file(s) ({}), {:.2} h, seed {}, k {}..{}, {}",
        files.len(),
        files
            .first()
            .map(|f| f.display().to_string())
            .unwrap_or_default(),
        a.hours,
        args.seed,
        p.k_min,
        p.k_max,
        if a.pedal_estimated {
            "pedal travel ESTIMATED from deceleration (pedal/pressure features not clustered on)"
        } else {
            "pedal logged"
        }
    );
    if let Some(out) = &args.out {
        a.conditions_file(&source)
            .write(out)
            .with_context(|| format!("{}", out.display()))?;
    }
    if let Some(dir) = &args.plots {
        std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
        let s = &a.pca.scores;
        let pc1: Vec<f64> = s.column(0).iter().copied().collect();
        let pc2: Vec<f64> = if s.ncols() > 1 {
            s.column(1).iter().copied().collect()
        } else {
            vec![0.0; pc1.len()]
        };
        // Labels in the order of the conditions (condition i = colour i).
        let mut rank = vec![0usize; a.k];
        for (i, &l) in a.order.iter().enumerate() {
            rank[l] = i;
        }
        let labels: Vec<usize> = a.labels.iter().map(|&l| rank[l]).collect();
        let names: Vec<String> = a
            .conditions
            .iter()
            .map(|c| format!("{} ({} seg.)", c.name, c.segments))
            .collect();
        std::fs::write(
            dir.join("pc_scatter.svg"),
            pc_scatter_svg(&pc1, &pc2, &labels, &names),
        )?;
        std::fs::write(dir.join("ch_index.svg"), ch_svg(&a.ch_index, a.k))?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report_json(&a, &source, warnings.len()))?
        );
        return Ok(());
    }
    print_report(&a, &p, &source, warnings.len());
    Ok(())
}

/// The text report of `sealdrag conditions` (without `--json`).
fn print_report(a: &Analysis, p: &Params, source: &str, skipped_rows: usize) {
    println!("{source}");
    println!(
        "samples {} raw in {} trips ({} outliers dropped, {} rows skipped, {} in pieces too \
         short) -> {} at {} Hz in {} pieces",
        a.stats.raw_samples,
        a.trips,
        a.stats.outlier_samples,
        skipped_rows,
        a.stats.short_piece_samples,
        a.stats.resampled_samples,
        p.preprocess.rate_hz,
        a.stats.pieces
    );
    println!(
        "braking segments: {} ({} outliers left out, {} used), {:.2} h braking of {:.2} h",
        a.segments_total,
        a.outlier_segments,
        a.features.len(),
        a.braking_hours,
        a.hours
    );
    let ev: Vec<String> = a
        .pca
        .explained
        .iter()
        .map(|e| format!("{:.3}", e))
        .collect();
    let excluded = excluded_features(a);
    if !excluded.is_empty() {
        println!(
            "PCA on {} of {} features; left out as estimated from deceleration, not measured: {}",
            a.pca_columns.len(),
            FEATURE_NAMES.len(),
            excluded.join(", ")
        );
    }
    println!(
        "explained variance: [{}]; kept {} components",
        ev.join(", "),
        a.pca.kept
    );
    let ch: Vec<String> = a
        .ch_index
        .iter()
        .map(|(k, v)| format!("{k}: {v:.1}"))
        .collect();
    println!("CH index: {}; chosen k = {}", ch.join(", "), a.k);
    if a.pedal_estimated {
        println!(
            "pedal travel ESTIMATED: {:.2} mm + {:.2} mm/(m/s²) × brake decel (fit to Table 5)",
            a.pedal_feel.dead_travel_mm, a.pedal_feel.mm_per_mps2
        );
    }
    println!(
        "{:<12} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>7} {:>6} {:>8}",
        "",
        "v0 km/h",
        "v1 km/h",
        "dv km/h",
        "a m/s²",
        "pedal mm",
        "mm/s",
        "t s",
        "cycles",
        "segments"
    );
    for c in &a.conditions {
        println!(
            "{:<12} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>7.2} {:>6} {:>8}",
            c.name,
            c.initial_speed_kmh,
            c.final_speed_kmh,
            c.speed_range_kmh,
            c.max_decel_mps2,
            c.max_pedal_mm,
            c.avg_pedal_rate_mmps,
            c.braking_time_s,
            c.apply_cycles,
            c.segments
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        a: ConditionsArgs,
    }

    // Every option reaches the pipeline parameters (`--table4-strict` used to be parsed and
    // then dropped, leaving the through-the-stop extension on).
    #[test]
    fn options_reach_the_parameters() {
        let parse = |extra: &[&str]| {
            let mut v = vec!["x", "--input", "f.txt"];
            v.extend_from_slice(extra);
            pipeline_params(&Cli::try_parse_from(v).unwrap().a)
        };
        let d = parse(&[]);
        assert!(d.segment.extend_to_stop);
        assert_eq!((d.k_min, d.k_max, d.kmeans.seed), (2, 8, 42));
        let p = parse(&[
            "--table4-strict",
            "--k-range",
            "3..5",
            "--seed",
            "9",
            "--min-segment-s",
            "3",
            "--mass-kg",
            "1500",
            "--restarts",
            "4",
        ]);
        assert!(!p.segment.extend_to_stop);
        assert_eq!(
            (p.k_min, p.k_max, p.kmeans.seed, p.kmeans.n_init),
            (3, 5, 9, 4)
        );
        assert_eq!((p.segment.min_duration_s, p.road.mass_kg), (3.0, 1500.0));
        assert!(Cli::try_parse_from(["x", "--input", "f", "--k-range", "1..3"]).is_err());
        assert!(Cli::try_parse_from(["x", "--input", "f", "--k-range", "2..51"]).is_err());
        assert_eq!(parse(&["--k-range", "2..=50"]).k_max, 50);
    }

    // The match is exhaustive: a format added to the library fails to compile here until
    // `--format` has a value for it.
    #[test]
    fn every_log_format_has_a_value() {
        use clap::ValueEnum;
        let value = |f: LogFormat| match f {
            LogFormat::Auto => Format::Auto,
            LogFormat::Csv => Format::Csv,
            LogFormat::Keskin => Format::Keskin,
            LogFormat::Advisor => Format::Advisor,
        };
        for f in Format::value_variants() {
            assert_eq!(value(LogFormat::from(*f)), *f);
        }
    }
}
