//! Output of the assessment: the console table, CSV time histories and `report.md`; the
//! figures are in [`super::figures`] (drawn by [`super::chart`]).

use super::chart::{Line, Panel, figure};
pub use super::figures::{
    COLORS, fig17_pressure, fig17_velocity, fig18_friction, fig19_clearance, friction_loop,
};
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

/// A CSV number at 7 significant digits (the solver's tolerances are ~1e-6 relative; full
/// f64 digits only made the files 3x larger).
pub fn csv_num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.is_finite() {
        format!("{x:.6e}")
    } else {
        String::new()
    }
}

/// CSV of a history, SI units in the header (`_s`, `_m`, `_mps`, `_pa`, `_n`, `_nm`;
/// film ratios and the asperity share are dimensionless), 7 significant digits.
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
        // Time on the 0.1 ms grid of the steps: 6 decimals keep any step >= 1 us exact.
        let _ = write!(s, "{:.6}", x.t_s);
        for v in [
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
            e.wear_depth_max_m,
        ] {
            s.push(',');
            s.push_str(&csv_num(v));
        }
        s.push('\n');
    }
    s
}

/// One line series of a plot.
pub struct Series<'a> {
    pub label: &'a str,
    pub color: &'a str,
    pub points: Vec<(f64, f64)>,
}

/// A single-panel line chart as SVG text ([`super::chart::figure`]). Non-finite points are
/// skipped; series are thinned to at most ~4000 points by striding (the CSV keeps the full
/// history).
pub fn svg_chart(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    // chart::Line wants a 'static colour; the few callers pass one of ours or a literal.
    let lines = series
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let color = COLORS
                .iter()
                .find(|c| **c == s.color)
                .copied()
                .unwrap_or(COLORS[k % COLORS.len()]);
            Line::new(s.label, color, s.points.clone())
        })
        .collect();
    figure(
        title,
        &[Panel {
            x_label: x_label.into(),
            y_label: y_label.into(),
            lines,
            height: 320.0,
            ..Panel::default()
        }],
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
