//! Output of the assessment: the console table, CSV time histories and `report.md`; the
//! figures are in [`super::figures`] (drawn by [`super::chart`]).

use super::chart::{Line, Panel, figure};
pub use super::figures::{
    COLORS, fig17_pressure, fig17_velocity, fig18_friction, fig19_clearance, friction_loop,
};
use super::indices::{Criterion, VerdictLimits};
use super::runner::ConditionRun;
use crate::cosim::Sample;
use std::fmt::Write as _;

/// The paper's Table 6 (§5.2), printed beside ours as a citation only: drag torque [N·m],
/// residual pressure \[MPa\], double-sided clearance \[mm\], piston relative displacement \[mm\].
/// Restoring force / sliding resistance \[N\] are from the paper's text on Fig. 18.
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

/// The paper's ±20 % study (§5.2): drag torques of conditions 1 and 3 stayed within
/// 1.71–2.86 N·m, of condition 2 within 83.90–139.84 N·m; the literature's steady drag of
/// this type of brake is 2–2.5 N·m (its ref. 49). Quoted, never computed with.
pub const PAPER_TORQUE_RANGES_NM: [(&str, f64, f64); 3] = [
    ("condition 1", 1.71, 2.86),
    ("condition 2", 83.90, 139.84),
    ("condition 3", 1.71, 2.86),
];
pub const LITERATURE_DRAG_NM: (f64, f64) = (2.0, 2.5);

/// Table 6 read honestly (issue 22, item 5): what its own numbers imply with the paper's
/// constants (μ, R_e from Table 2, the piston of Table 1, K_p of Table 1), and ours beside
/// its ranges with the mechanism each would need.
pub fn table6_markdown(runs: &[ConditionRun], hy: &crate::hydraulics::HydraulicParams) -> String {
    let mu_re = hy.pad_friction_coefficient * hy.effective_radius;
    let area = std::f64::consts::PI / 4.0 * hy.caliper_piston_diameter.powi(2);
    let faces = hy.friction_faces;
    let (t2, p2, c2) = (
        PAPER_TABLE6[1].1[0],
        PAPER_TABLE6[1].1[1],
        PAPER_TABLE6[1].1[2],
    );
    let mut s = String::from("## Table 6, read honestly\n\n");
    let _ = writeln!(
        s,
        "Table 6 contradicts itself. At its μ = {} and R_e = {} m, condition 2's {t2} N·m needs \
         {:.0} N on one face (eq. 1), {:.0} N per pad on {faces} faces. Its residual pressure, \
         {p2} MPa on the {:.1} mm piston, gives {:.0} N; its double-sided clearance of {c2} mm, \
         all of it pad compression at K_p = {:.1e} N/m, gives at most {:.0} N. Neither reaches \
         the torque. So the paper's rows are compared with ours below as published, and none \
         of them is a target.\n",
        hy.pad_friction_coefficient,
        hy.effective_radius,
        t2 / mu_re,
        t2 / (mu_re * faces),
        hy.caliper_piston_diameter * 1e3,
        p2 * 1e6 * area,
        hy.pad_contact_stiffness,
        -c2 * 1e-3 * hy.pad_contact_stiffness
    );
    let _ = writeln!(
        s,
        "| condition | ours [N·m] | paper's ±20 % range [N·m] | literature 2–2.5 N·m | what ours would need |\n|---|---:|---|---|---|"
    );
    for r in runs {
        let Some(&(_, lo, hi)) = PAPER_TORQUE_RANGES_NM
            .iter()
            .find(|(n, _, _)| n.eq_ignore_ascii_case(&r.name))
        else {
            continue;
        };
        let t = r.indices.drag_torque_nm;
        let place = |lo: f64, hi: f64| {
            if t < lo {
                "below"
            } else if t > hi {
                "above"
            } else {
                "within"
            }
        };
        // The pad force per face a torque needs, and the pressure that would hold it.
        let per_pad = |torque: f64| torque / (mu_re * faces);
        let need = if hi > 10.0 {
            format!(
                "{:.0} N per pad: {:.2} MPa held in the caliper (a closed compensating port \
                 with fluid heating, a pedal held at standstill; docs/hydraulics.md), far above \
                 anything the seal can push ({:.0} N of breakaway)",
                per_pad(lo),
                per_pad(lo) / area * 1e-6,
                r.indices.restoring_force_n
            )
        } else {
            format!(
                "{:.0}–{:.0} N on each pad at the end: the seal deflected back past its neutral \
                 position pushing the piston onto the pads (condition 2's end state), or \
                 {:.1}–{:.1} kPa of residual pressure on the piston",
                per_pad(lo),
                per_pad(hi),
                per_pad(lo) / area * 1e-3,
                per_pad(hi) / area * 1e-3
            )
        };
        let _ = writeln!(
            s,
            "| {} | {t:.3} | {lo}–{hi}: {} | {} | {need} |",
            r.name,
            place(lo, hi),
            place(LITERATURE_DRAG_NM.0, LITERATURE_DRAG_NM.1)
        );
    }
    s.push('\n');
    s
}

/// The words of the deciding reading, for the report.
pub fn criterion_text(lim: &VerdictLimits) -> String {
    let torque = format!("the drag torque reaches {} N·m", lim.drag_torque_nm);
    match lim.criterion {
        Criterion::Paper => format!(
            "**paper** (§5.2, after QC/T 592-2013): drag when the piston's advance relative to the \
             disc exceeds the {:.0} µm single-side clearance, or {torque}",
            lim.single_side_clearance_m * 1e6
        ),
        Criterion::Torque => format!("**torque**: drag when {torque}"),
        Criterion::Runout => format!(
            "**runout**: drag when a pad ends nearer the disc than its {:.0} µm lateral runout \
             (the disc touches it once a revolution), or {torque}",
            lim.disc_runout_m * 1e6
        ),
        Criterion::Contact => {
            format!("**contact**: drag when the inner pad is loaded at the end, or {torque}")
        }
    }
}

/// The verdict of each run with every criterion's margin (> 0: clear by that much).
pub fn verdict_markdown(runs: &[ConditionRun], lim: &VerdictLimits) -> String {
    let mut s = String::from("## The verdict and its margins\n\n");
    let _ = writeln!(
        s,
        "Criterion {} (`--criterion paper|torque|runout|contact`). Each margin is the distance \
         to drag in its own unit: > 0 clear by that much, < 0 past the threshold.\n",
        criterion_text(lim)
    );
    let _ = writeln!(
        s,
        "| condition | verdict | piston advance [µm] (margin to {:.0}) | drag torque [N·m] (margin to {}) | inner gap [µm] | outer gap [µm] | pad force inner / outer [N] | runout margin [µm] (gap − {:.0}) | diagnostics |",
        lim.single_side_clearance_m * 1e6,
        lim.drag_torque_nm,
        lim.disc_runout_m * 1e6
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|---|");
    for r in runs {
        let i = &r.indices;
        let m = &i.margins;
        let diag = if i.verdict.pad_loaded_diagnostic() {
            format!(
                "inner pad loaded ({:.2} N) below the torque threshold: not drag by itself",
                i.inner_pad_force_n
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "| {} | {} ({}) | {:.2} ({:+.2}) | {:.3} ({:+.3}) | {:.2} | {:.2} | {:.2} / {:.2} | {:+.2} | {} |",
            r.name,
            yes_no(i.verdict.drag),
            i.verdict.reason(),
            i.piston_advance_m * 1e6,
            m.advance_m * 1e6,
            i.drag_torque_nm,
            m.torque_nm,
            i.inner_gap_m * 1e6,
            i.outer_gap_m * 1e6,
            i.inner_pad_force_n,
            i.outer_pad_force_n,
            m.runout_m * 1e6,
            diag
        );
    }
    let _ = writeln!(
        s,
        "\nThe piston ends at the pad-contact point in these runs, so the advance is the inner \
         gap at the start of the first apply minus the end gap, and \"advance > clearance\" is \
         \"the inner pad compressed by more than that start gap's shortfall from the clearance\" \
         ({}): a µm-level test, like \"pad loaded\" (the contact reading) and unlike the \
         torque. Whether a condition drags under the paper's rule is therefore decided within \
         micrometres of the contact point, inside the model's uncertainty: read it with the \
         probability below.\n",
        runs.iter()
            .map(|r| format!(
                "{}: {:.2} µm",
                r.name,
                (lim.single_side_clearance_m
                    - (r.indices.piston_advance_m + r.indices.inner_gap_m))
                    * 1e6
            ))
            .collect::<Vec<_>>()
            .join(", ")
    );
    s
}

/// The paper's mechanism beside the verdict (§2.2, §5.2): the restoring force (breakaway at
/// the start of an extension; first and last extension) against the sliding resistance
/// (largest friction while the seal slides during the last retraction), compared within
/// `tol_n`. Not a verdict.
pub fn mechanism_markdown(runs: &[ConditionRun], tol_n: f64) -> String {
    let mut s = String::from(
        "## Restoring force and sliding resistance (the paper's mechanism, not a verdict)\n\n",
    );
    let _ = writeln!(
        s,
        "Restoring force: the largest breakaway while the seal is stuck at the start of an \
         extension. Sliding resistance: the largest friction while the seal slides during the \
         last retraction; the elastic unloading of a stuck seal pulls the piston back and does \
         not count, so a piston that came back by the unloading alone has none. Within {tol_n} N \
         the two are reported as equal (the film stepping's accuracy).\n"
    );
    let _ = writeln!(
        s,
        "| condition | source | restoring force, first extension [N] | restoring force, last extension [N] | sliding resistance [N] | comparison |"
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
            i.mechanism.text(tol_n)
        );
        if let Some(p) = paper_row(&r.name) {
            let _ = writeln!(
                s,
                "| {} | paper (text on Fig. 18) | {} | — | {} | {} |",
                r.name,
                p[4],
                p[5],
                super::indices::Mechanism::of(p[4], p[5], tol_n).text(tol_n)
            );
        }
    }
    s
}

/// A CSV number at 7 significant digits (the solver's tolerances are ~1e-6 relative; full
/// f64 digits only made the files 3x larger).
pub fn csv_num(x: f64) -> String {
    let mut s = String::new();
    push_csv_num(&mut s, x);
    s
}

/// [`csv_num`] appended to `s` (no allocation per value: a long history has millions).
pub fn push_csv_num(s: &mut String, x: f64) {
    if x == 0.0 {
        s.push('0');
    } else if x.is_finite() {
        let _ = write!(s, "{x:.6e}");
    }
}

/// The columns of a history file (CSV and Parquet), SI units in the names (`_s`, `_m`,
/// `_mps`, `_pa`, `_n`, `_nm`; film ratios and the asperity share are dimensionless), in the
/// order of [`history_values`].
pub const HISTORY_COLUMNS: [&str; 19] = [
    "t_s",
    "pedal_travel_m",
    "piston_velocity_mps",
    "piston_displacement_m",
    "caliper_pressure_pa",
    "brake_clearance_m",
    "brake_clearance_double_m",
    "pad_contact_force_n",
    "braking_torque_nm",
    "drag_torque_nm",
    "residual_pressure_pa",
    "friction_force_n",
    "retraction_m",
    "restoring_force_n",
    "sliding_resistance_n",
    "film_ratio_min",
    "film_ratio_mean",
    "asperity_load_share",
    "wear_depth_max_m",
];

/// One sample as the values of [`HISTORY_COLUMNS`].
pub fn history_values(x: &Sample) -> [f64; 19] {
    let h = &x.hydraulics;
    let e = &x.seal;
    [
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
        e.wear_depth_max_m,
    ]
}

/// The header line of a history CSV ([`HISTORY_COLUMNS`]), with its newline.
pub fn history_csv_header() -> String {
    let mut s = HISTORY_COLUMNS.join(",");
    s.push('\n');
    s
}

/// Append one sample to `s` as a CSV row: time at 6 decimals, the rest at 7 significant
/// digits ([`csv_num`]).
pub fn history_csv_row(s: &mut String, x: &Sample) {
    let v = history_values(x);
    // Time on the 0.1 ms grid of the steps: 6 decimals keep any step >= 1 us exact.
    let _ = write!(s, "{:.6}", v[0]);
    for v in &v[1..] {
        s.push(',');
        push_csv_num(s, *v);
    }
    s.push('\n');
}

/// CSV of a history ([`history_csv_header`], then a [`history_csv_row`] per sample).
pub fn history_csv(history: &[Sample]) -> String {
    let mut s = history_csv_header();
    for x in history {
        history_csv_row(&mut s, x);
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
