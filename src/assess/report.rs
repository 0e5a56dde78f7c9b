//! Output of the assessment: the console table, CSV time histories, SVG plots (paper
//! Figs. 17–19) and `report.md`.
//!
//! The SVG is written by hand (a polyline per series, axes, ticks, a legend): the plots are
//! simple line charts, and a plotting crate would add a dependency tree to every build of the
//! FMU binary for ~150 lines of text output.

use super::runner::ConditionRun;
use crate::cosim::Sample;
use std::fmt::Write as _;

/// The paper's Table 6 (§5.2), printed beside ours as a citation only: drag torque [N·m],
/// residual pressure [MPa], double-sided clearance [mm], piston relative displacement [mm].
/// Restoring force / sliding resistance [N] are from the paper's text on Fig. 18.
/// Never used in a computation.
pub const PAPER_TABLE6: [(&str, [f64; 6]); 3] = [
    (
        "condition 1",
        [2.2821, 0.0459, 0.1185, 0.0014, 63.08, 63.08],
    ),
    (
        "condition 2",
        [111.87, 0.1479, -0.0414, 0.1554, 63.0623, 66.9276],
    ),
    (
        "condition 3",
        [2.3836, 0.0479, -0.0028, 0.1143, 58.2432, 58.2418],
    ),
];

fn paper_row(name: &str) -> Option<[f64; 6]> {
    PAPER_TABLE6
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name))
        .map(|(_, v)| *v)
}

fn yes_no(b: bool) -> &'static str {
    if b { "DRAG" } else { "no drag" }
}

/// The console/markdown table: ours, and the paper's where a condition has the same name.
/// The verdict names the criterion that fired (`drag_reason`).
pub fn table_markdown(runs: &[ConditionRun]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| condition | source | drag torque [N·m] | eq. 1/2 as written [N·m] | residual pressure [MPa] | clearance, double-sided [mm] | piston rel. displacement, bore [mm] | piston advance, disc [mm] | peak pressure [MPa] | peak pedal [mm] | verdict (criterion) |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    for r in runs {
        let i = &r.indices;
        let _ = writeln!(
            s,
            "| {} | ours{}{} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.3} | {:.2} | {} ({}) |",
            r.name,
            if r.steady { "" } else { " (not steady)" },
            if r.held_seal_steps > 0 {
                format!(
                    " ({} of {} seal steps held: NOT a valid result)",
                    r.held_seal_steps, r.steps
                )
            } else {
                String::new()
            },
            i.drag_torque_nm,
            i.drag_torque_paper_nm,
            i.residual_pressure_pa * 1e-6,
            i.clearance_double_m * 1e3,
            i.piston_displacement_m * 1e3,
            i.piston_advance_m * 1e3,
            i.peak_pressure_pa * 1e-6,
            r.peak_pedal_m * 1e3,
            yes_no(i.verdict.drag),
            i.verdict.reason()
        );
        if let Some(p) = paper_row(&r.name) {
            // The paper's own reading (§5.2): displacement > 0.12 mm or torque >= 5 N·m.
            let paper_drag = p[3] > 0.12 || p[0] >= 5.0;
            let _ = writeln!(
                s,
                "| {} | paper Table 6 | {} | — | {} | {} | {} | — | — | — | {} |",
                r.name,
                p[0],
                p[1],
                p[2],
                p[3],
                yes_no(paper_drag)
            );
        }
    }
    s
}

/// The paper's mechanism beside the verdict (§2.2, §5.2): the restoring force (breakaway at
/// the start of an extension; first and last extension) against the sliding resistance
/// (largest friction during the last retraction). Not a verdict.
pub fn mechanism_markdown(runs: &[ConditionRun]) -> String {
    let mut s = String::from(
        "## Restoring force and sliding resistance (the paper's mechanism, not a verdict)\n\n",
    );
    let _ = writeln!(
        s,
        "| condition | source | restoring force, first extension [N] | restoring force, last extension [N] | sliding resistance [N] | restoring < sliding |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---|");
    for r in runs {
        let i = &r.indices;
        let _ = writeln!(
            s,
            "| {} | ours | {:.2} | {:.2} | {:.2} | {} |",
            r.name,
            i.restoring_force_first_n,
            i.restoring_force_n,
            i.sliding_resistance_n,
            if i.restoring_below_sliding {
                "yes"
            } else {
                "no"
            }
        );
        if let Some(p) = paper_row(&r.name) {
            let _ = writeln!(
                s,
                "| {} | paper (text on Fig. 18) | {} | — | {} | {} |",
                r.name,
                p[4],
                p[5],
                if p[4] < p[5] { "yes" } else { "no" }
            );
        }
    }
    s
}

/// CSV of a history, SI units in the header.
pub fn history_csv(history: &[Sample]) -> String {
    let mut s = String::from(
        "t_s,pedal_travel_m,piston_velocity_mps,piston_displacement_m,caliper_pressure_pa,\
         brake_clearance_m,brake_clearance_double_m,pad_contact_force_n,braking_torque_nm,drag_torque_nm,\
         residual_pressure_pa,friction_force_n,retraction_m,restoring_force_n,\
         sliding_resistance_n,film_ratio_min,film_ratio_mean,asperity_load_share,wear_depth_max_m\n",
    );
    for x in history {
        let h = &x.hydraulics;
        let e = &x.seal;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            x.t_s,
            x.pedal_travel_m,
            h.piston_velocity_mps,
            h.piston_displacement_m,
            h.caliper_pressure_pa,
            h.brake_clearance_m,
            h.brake_clearance_double_m,
            h.pad_contact_force_n,
            h.braking_torque_nm,
            h.drag_torque_nm,
            h.residual_pressure_pa,
            e.friction_force_n,
            e.retraction_m,
            e.restoring_force_n,
            e.sliding_resistance_n,
            e.film_ratio_min,
            e.film_ratio_mean,
            e.asperity_load_share,
            e.wear_depth_max_m
        );
    }
    s
}

/// One line series of a plot.
pub struct Series<'a> {
    pub label: &'a str,
    pub color: &'a str,
    pub points: Vec<(f64, f64)>,
}

/// A "nice" tick step for a range (1, 2, 5 × 10^k), about `n` ticks.
fn tick_step(range: f64, n: f64) -> f64 {
    if !(range.is_finite() && range > 0.0) {
        return 1.0;
    }
    let raw = range / n;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let m = if f < 1.5 {
        1.0
    } else if f < 3.5 {
        2.0
    } else if f < 7.5 {
        5.0
    } else {
        10.0
    };
    m * mag
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A line chart as SVG text. Non-finite points are skipped; series are thinned to at most
/// ~4000 points by striding (the CSV keeps the full history).
pub fn svg_chart(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    let (w, h) = (900.0, 420.0);
    let (ml, mr, mt, mb) = (80.0, 20.0, 40.0, 55.0);
    let pw = w - ml - mr;
    let ph = h - mt - mb;
    let pts = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in pts {
        x0 = x0.min(p.0);
        x1 = x1.max(p.0);
        y0 = y0.min(p.1);
        y1 = y1.max(p.1);
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if x1 - x0 <= 0.0 {
        x1 = x0 + 1.0;
    }
    if y1 - y0 <= f64::EPSILON * y1.abs().max(1.0) {
        let d = y1.abs().max(1.0) * 0.1;
        y0 -= d;
        y1 += d;
    }
    let pad = 0.05 * (y1 - y0);
    y0 -= pad;
    y1 += pad;
    let sx = |x: f64| ml + (x - x0) / (x1 - x0) * pw;
    let sy = |y: f64| mt + ph - (y - y0) / (y1 - y0) * ph;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
        w / 2.0,
        esc(title)
    );
    // Grid and ticks.
    let xs = tick_step(x1 - x0, 10.0);
    let mut t = (x0 / xs).ceil() * xs;
    while t <= x1 + 1e-12 * xs {
        let px = sx(t);
        let _ = writeln!(
            s,
            r##"<line x1="{px:.1}" y1="{mt}" x2="{px:.1}" y2="{:.1}" stroke="#ddd"/><text x="{px:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            mt + ph,
            mt + ph + 16.0,
            fmt_tick(t, xs)
        );
        t += xs;
    }
    let ys = tick_step(y1 - y0, 6.0);
    let mut t = (y0 / ys).ceil() * ys;
    while t <= y1 + 1e-12 * ys {
        let py = sy(t);
        let _ = writeln!(
            s,
            r##"<line x1="{ml}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            ml + pw,
            ml - 6.0,
            py + 4.0,
            fmt_tick(t, ys)
        );
        t += ys;
    }
    let _ = writeln!(
        s,
        r#"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        ml + pw / 2.0,
        h - 12.0,
        esc(x_label)
    );
    let _ = writeln!(
        s,
        r#"<text x="18" y="{:.1}" text-anchor="middle" transform="rotate(-90 18 {:.1})">{}</text>"#,
        mt + ph / 2.0,
        mt + ph / 2.0,
        esc(y_label)
    );
    // Legend box (drawn after the curves below would hide them; drawn first, the curves
    // would cross the text): curves first, then this box and the labels on top.
    let mut legend = String::new();
    if !series.is_empty() {
        let _ = writeln!(
            legend,
            r##"<rect x="{:.1}" y="{:.1}" width="210" height="{:.1}" fill="white" fill-opacity="0.85" stroke="#999"/>"##,
            ml + 5.0,
            mt + 4.0,
            16.0 * series.len() as f64 + 4.0
        );
    }
    for (k, ser) in series.iter().enumerate() {
        let stride = ser.points.len().div_ceil(4000).max(1);
        let mut d = String::new();
        for p in ser.points.iter().step_by(stride) {
            if p.0.is_finite() && p.1.is_finite() {
                let _ = write!(d, "{:.2},{:.2} ", sx(p.0), sy(p.1));
            }
        }
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{}" stroke-width="1.3" points="{}"/>"#,
            ser.color,
            d.trim_end()
        );
        let ly = mt + 14.0 + 16.0 * k as f64;
        let _ = writeln!(
            legend,
            r#"<line x1="{:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            ml + 10.0,
            ml + 30.0,
            ser.color,
            ml + 35.0,
            ly + 4.0,
            esc(ser.label)
        );
    }
    s.push_str(&legend);
    s.push_str("</svg>\n");
    s
}

fn fmt_tick(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10()).ceil() as usize
    };
    let v = if v.abs() < step * 1e-9 { 0.0 } else { v };
    format!("{v:.decimals$}")
}

const COLORS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
];

/// Figure 17: piston velocity [mm/s] and seal pressure [MPa] of one condition (two charts
/// stacked in one file would need a layout engine: two files instead).
pub fn fig17_velocity(run: &ConditionRun) -> String {
    svg_chart(
        &format!("Piston velocity, {} (cf. paper Fig. 17)", run.name),
        "time [s]",
        "piston velocity [mm/s]",
        &[Series {
            label: "piston velocity",
            color: COLORS[0],
            points: run
                .history
                .iter()
                .map(|s| (s.t_s, s.hydraulics.piston_velocity_mps * 1e3))
                .collect(),
        }],
    )
}

pub fn fig17_pressure(run: &ConditionRun) -> String {
    svg_chart(
        &format!("Seal (caliper) pressure, {} (cf. paper Fig. 17)", run.name),
        "time [s]",
        "seal pressure [MPa]",
        &[Series {
            label: "seal pressure",
            color: COLORS[1],
            points: run
                .history
                .iter()
                .map(|s| (s.t_s, s.hydraulics.caliper_pressure_pa * 1e-6))
                .collect(),
        }],
    )
}

/// Figure 18: friction force of the seal on the piston.
pub fn fig18_friction(run: &ConditionRun) -> String {
    svg_chart(
        &format!(
            "Seal friction on the piston, {} (cf. paper Fig. 18)",
            run.name
        ),
        "time [s]",
        "friction force [N] (> 0 towards the disc)",
        &[Series {
            label: "friction force",
            color: COLORS[2],
            points: run
                .history
                .iter()
                .map(|s| (s.t_s, s.seal.friction_force_n))
                .collect(),
        }],
    )
}

/// Figure 19: double-sided brake clearance of every condition in one chart.
pub fn fig19_clearance(runs: &[ConditionRun]) -> String {
    let series: Vec<Series> = runs
        .iter()
        .enumerate()
        .map(|(k, r)| Series {
            label: &r.name,
            color: COLORS[k % COLORS.len()],
            points: r
                .history
                .iter()
                .map(|s| (s.t_s, s.hydraulics.brake_clearance_double_m * 1e3))
                .collect(),
        })
        .collect();
    svg_chart(
        "Brake clearance, double-sided (cf. paper Fig. 19)",
        "time [s]",
        "clearance [mm] (< 0: pads compressed)",
        &series,
    )
}

/// A file-name-safe form of a condition name.
pub fn slug(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "condition".into() } else { s }
}

/// Where the piston ends after the last release, and what brought it back: the figures that
/// explain the displacement column (docs/assessment.md, "Where the piston ends").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RetractionBudget {
    /// Largest piston displacement of the run, relative to the start of the first apply [m].
    pub peak_displacement_m: f64,
    /// Displacement at the end of the run [m] (the Table 6 column).
    pub end_displacement_m: f64,
    /// Seal force on the piston when the last release begins [N], > 0 towards the disc: the
    /// elastic force of the seal's stored deflection while it sticks.
    pub seal_force_release_n: f64,
    /// Seal force on the piston at the end [N], > 0 towards the disc.
    pub seal_force_end_n: f64,
    /// Inner pad contact force at the end [N].
    pub pad_contact_force_end_n: f64,
}

/// The index of the sample at which the last release begins: walking back from the last
/// sample with pedal travel > 0 while the travel keeps rising backwards (the release ramp),
/// stopping at the end of the hold. None without any pedal travel.
pub fn last_release_start(history: &[Sample]) -> Option<usize> {
    let mut k = history.iter().rposition(|s| s.pedal_travel_m > 0.0)?;
    while k > 0 && history[k - 1].pedal_travel_m > history[k].pedal_travel_m {
        k -= 1;
    }
    Some(k)
}

/// The retraction budget of a run (None for an empty history or no pedal travel).
pub fn retraction_budget(run: &ConditionRun) -> Option<RetractionBudget> {
    let h = &run.history;
    let k = last_release_start(h)?;
    let last = h.last()?;
    let rel = |s: &Sample| s.hydraulics.piston_displacement_m - run.reference_displacement_m;
    Some(RetractionBudget {
        peak_displacement_m: h.iter().map(rel).fold(f64::NEG_INFINITY, f64::max),
        end_displacement_m: run.indices.piston_displacement_m,
        seal_force_release_n: h[k].seal.friction_force_n,
        seal_force_end_n: last.seal.friction_force_n,
        pad_contact_force_end_n: last.hydraulics.pad_contact_force_n,
    })
}

/// Markdown section with the retraction budget of every run. `both_pads_touch_m` is the piston
/// displacement at which both pads touch the disc (2 × the pad clearance in the floating
/// caliper), `shear_stiffness_n_per_m` the seal's k_t (rollback per newton of seal force).
pub fn retraction_markdown(
    runs: &[ConditionRun],
    both_pads_touch_m: f64,
    shear_stiffness_n_per_m: f64,
) -> String {
    let mut s = String::from("## Where the piston ends, and why\n\n");
    let _ = writeln!(
        s,
        "Piston displacement is relative to the caliper housing (the seal's frame) and to the \
         start of the first apply. In the floating caliper both pads touch the disc at {:.3} mm \
         (inner and outer clearance). The seal can pull the piston back by its stored deflection \
         only; at k_t = {:.3e} N/m a restoring force of F newtons stores F/k_t of rollback.\n",
        both_pads_touch_m * 1e3,
        shear_stiffness_n_per_m
    );
    let _ = writeln!(
        s,
        "| condition | peak displacement [mm] | end displacement [mm] | came back [mm] | rollback stored by the restoring force [mm] | seal force at release [N] | seal force at end [N] | pad contact force at end [N] |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|---:|");
    // (name, seal force at the end [N]) of the runs that end with both pads on the disc.
    let mut at_contact: Vec<(&str, f64)> = Vec::new();
    for r in runs {
        let Some(b) = retraction_budget(r) else {
            let _ = writeln!(s, "| {} | no pedal travel in the history ||||||| ", r.name);
            continue;
        };
        let rollback = if shear_stiffness_n_per_m > 0.0 {
            r.indices.restoring_force_n / shear_stiffness_n_per_m
        } else {
            f64::NAN
        };
        let _ = writeln!(
            s,
            "| {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.2} | {:.2} | {:.2} |",
            r.name,
            b.peak_displacement_m * 1e3,
            b.end_displacement_m * 1e3,
            (b.peak_displacement_m - b.end_displacement_m) * 1e3,
            rollback * 1e3,
            b.seal_force_release_n,
            b.seal_force_end_n,
            b.pad_contact_force_end_n
        );
        if b.end_displacement_m >= 0.99 * both_pads_touch_m && b.pad_contact_force_end_n > 0.0 {
            at_contact.push((r.name.as_str(), b.seal_force_end_n));
        }
    }
    if !at_contact.is_empty() {
        let names: Vec<&str> = at_contact.iter().map(|c| c.0).collect();
        let _ = writeln!(
            s,
            "\nEnded with both pads on the disc: {}. What came back is the caliper's elastic \
             rebound and the seal's rollback; the rebound ends where the pads touch, and the \
             seal's stored rollback did not carry the piston past that point:",
            names.join(", ")
        );
        for (name, f_end) in at_contact {
            // The sign of the seal force at the end says which way the rollback ran out.
            let why = if f_end > 0.0 {
                format!(
                    "the seal slid back with the piston and ends deflected the other way, \
                     pushing towards the disc with {f_end:.2} N"
                )
            } else {
                format!(
                    "the seal still pulls back with {:.2} N, less than the pad-in-groove and \
                     guide-pin resistances that hold the pads",
                    -f_end
                )
            };
            let _ = writeln!(s, "- {name}: {why}.");
        }
        let _ = writeln!(
            s,
            "\nThe displacement criterion then says drag although the torque (no residual \
             pressure) stays small."
        );
    }
    s.push('\n');
    s
}
