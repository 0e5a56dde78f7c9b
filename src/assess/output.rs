//! What an assessment writes: the `--json` document and the report directory (CSVs, SVGs,
//! report.md).

use super::{
    Backend, ConditionRun, Criterion, Margins, Mechanism, Setup, Trace, TraceKind, budget, figures,
    map, montecarlo, report,
};
use crate::assess::AssessError;
use std::fmt::Write as _;
use std::path::Path;

/// One row of `--json`, fields in the documented order (docs/assessment.md).
#[derive(Debug, serde::Serialize)]
pub struct JsonRow<'a> {
    pub name: &'a str,
    pub drag: bool,
    /// The criteria that fired ([`super::Verdict::reason`]).
    pub drag_reason: String,
    pub drag_torque_nm: f64,
    pub drag_torque_paper_eq12_nm: f64,
    pub residual_pressure_mpa: f64,
    pub clearance_double_mm: f64,
    pub piston_displacement_mm: f64,
    pub piston_advance_mm: f64,
    pub inner_pad_force_n: f64,
    pub peak_pressure_mpa: f64,
    pub peak_pedal_mm: f64,
    pub restoring_force_first_n: f64,
    pub restoring_force_n: f64,
    pub sliding_resistance_n: f64,
    /// [`Mechanism`] in snake case.
    pub mechanism: Mechanism,
    pub retraction_mm: f64,
    pub piston_return_mm: f64,
    /// The deciding reading ([`Criterion`]).
    pub criterion: Criterion,
    pub inner_gap_um: f64,
    pub outer_gap_um: f64,
    pub outer_pad_force_n: f64,
    /// Every criterion's distance to drag, > 0 clear.
    pub margins: JsonMargins,
    /// The inner pad is loaded while the deciding reading does not count that as drag.
    pub pad_loaded_diagnostic: bool,
}

/// [`Margins`] in the report's units.
#[derive(Debug, serde::Serialize)]
pub struct JsonMargins {
    pub advance_um: f64,
    pub torque_nm: f64,
    pub runout_um: f64,
    pub contact_um: f64,
}

impl JsonMargins {
    pub fn of(m: &Margins) -> Self {
        Self {
            advance_um: m.advance_m * 1e6,
            torque_nm: m.torque_nm,
            runout_um: m.runout_m * 1e6,
            contact_um: m.contact_m * 1e6,
        }
    }
}

impl<'a> JsonRow<'a> {
    pub fn of(r: &'a ConditionRun) -> Self {
        let i = &r.indices;
        JsonRow {
            name: &r.name,
            drag: i.verdict.drag,
            drag_reason: i.verdict.reason(),
            drag_torque_nm: i.drag_torque_nm,
            drag_torque_paper_eq12_nm: i.drag_torque_paper_nm,
            residual_pressure_mpa: i.residual_pressure_pa * 1e-6,
            clearance_double_mm: i.clearance_double_m * 1e3,
            piston_displacement_mm: i.piston_displacement_m * 1e3,
            piston_advance_mm: i.piston_advance_m * 1e3,
            inner_pad_force_n: i.inner_pad_force_n,
            peak_pressure_mpa: i.peak_pressure_pa * 1e-6,
            peak_pedal_mm: r.peak_pedal_m * 1e3,
            restoring_force_first_n: i.restoring_force_first_n,
            restoring_force_n: i.restoring_force_n,
            sliding_resistance_n: i.sliding_resistance_n,
            mechanism: i.mechanism,
            retraction_mm: i.retraction_m * 1e3,
            piston_return_mm: i.piston_return_m * 1e3,
            criterion: i.verdict.criterion,
            inner_gap_um: i.inner_gap_m * 1e6,
            outer_gap_um: i.outer_gap_m * 1e6,
            outer_pad_force_n: i.outer_pad_force_n,
            margins: JsonMargins::of(&i.margins),
            pad_loaded_diagnostic: i.verdict.pad_loaded_diagnostic(),
        }
    }
}

#[derive(Debug, serde::Serialize)]
pub struct JsonOut<'a> {
    pub conditions: Vec<JsonRow<'a>>,
    /// The verdict map, when one ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map: Option<Vec<map::JsonPoint<'a>>>,
    /// The rollback map (seal shear stiffness × pad stiffness), when one ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rollback_map: Option<Vec<map::JsonPoint<'a>>>,
    /// The Monte Carlo over the tolerances, when one ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<&'a montecarlo::MonteCarlo>,
}

/// The `--json` document of `runs` (and of a verdict map and a Monte Carlo).
pub fn json_of<'a>(
    runs: &'a [ConditionRun],
    grid: Option<&'a map::VerdictMap>,
    rollback: Option<&'a map::VerdictMap>,
    mc: Option<&'a montecarlo::MonteCarlo>,
) -> JsonOut<'a> {
    JsonOut {
        conditions: runs.iter().map(JsonRow::of).collect(),
        map: grid.map(map::json_points),
        rollback_map: rollback.map(map::json_points),
        monte_carlo: mc,
    }
}

/// Write one output file; an error names it.
pub fn write(path: &Path, text: &str) -> Result<(), AssessError> {
    std::fs::write(path, text).map_err(|e| AssessError::Io(format!("{}: {e}", path.display())))
}

/// What differs between our models and the paper's by construction (not by result), so a
/// reader can weigh the two tables. See docs/hydraulics.md and docs/assessment.md.
pub const COMPARISON_NOTES: &str = "## Reading ours beside the paper's\n\n\
- Profiles: Table 5 gives maximum travel, average rate and duration only; our rule (apply at \
the average rate, hold, release at the same rate or faster so the braking time holds; \
condition 3 released at 3x its apply rate, \"fast release\") is in docs/assessment.md.\n\
- Pressure: by default from the condition's deceleration and a stated vehicle \
(docs/assessment.md, \"Pressure from the vehicle\"); the pedal peak is the travel at which our \
hydraulics reach it, Table 5's apply and release times kept. The paper gives no \
pedal-to-pressure map.\n\
- Residual pressure: our master cylinder has a compensating port, so a released caliper settles \
at the reservoir head (2.5 kPa) unless a stated mechanism holds pressure (closed port with \
fluid heating, a pedal held at standstill, a residual valve: docs/hydraulics.md).\n\
- Double-sided clearance: ours is the sum of both pad gaps (0.24 mm at rest in the floating \
caliper, 0.12 mm in the lumped one).\n\
- Verdict: QC/T 592-2013 as the paper words it, applied in the disc frame: drag when the inner \
pad is loaded at the end, the piston's advance relative to the disc exceeds the clearance, or \
the torque reaches 5 N.m. Restoring force vs sliding resistance is the paper's mechanism and is \
reported beside the verdict, not as one.\n\
- The paper's Table 6 rows are quoted from the paper for comparison; nothing in the code uses \
them.\n";

/// Write the SVGs and report.md into `dir`, beside the history files the runs wrote there
/// ([`super::history::HistoryWriter`], opened by the caller); returns the report text.
pub fn write_outputs(
    dir: &Path,
    runs: &[ConditionRun],
    setup: &Setup,
    trace: Option<&Trace>,
    mc: Option<&montecarlo::MonteCarlo>,
    sensitivity: Option<&str>,
    elapsed_s: f64,
) -> Result<String, AssessError> {
    std::fs::create_dir_all(dir).map_err(|e| AssessError::Io(format!("{}: {e}", dir.display())))?;
    let mut md = header_markdown(setup, trace, elapsed_s);
    md.push_str(&report::table_markdown(runs));
    md.push('\n');
    md.push_str(&report::table6_markdown(runs, &setup.hydraulics));
    md.push_str(&report::verdict_markdown(runs, &setup.run.limits));
    if let Some(m) = mc {
        md.push_str(&montecarlo::markdown(m, runs));
        write(
            &dir.join("margins_distribution.svg"),
            &figures::margins_distribution(m),
        )?;
    }
    write(
        &dir.join("verdict_summary.svg"),
        &figures::verdict_summary(runs, &setup.run.limits, mc),
    )?;
    md.push_str("\n![verdict summary](verdict_summary.svg)\n\n");
    md.push_str(&report::mechanism_markdown(
        runs,
        setup.run.limits.mechanism_tolerance_n,
    ));
    md.push('\n');
    let budgets = budget::budgets(runs, setup)?;
    md.push_str(&budget::markdown(&budgets));
    let drawn: Vec<_> = budgets
        .iter()
        .filter_map(|(name, b)| b.map(|b| (name.clone(), b)))
        .collect();
    write(
        &dir.join("rollback_budget.svg"),
        &figures::rollback_budget(&drawn, budget::PRACTICE_ROLLBACK_M),
    )?;
    md.push_str("\n![rollback budget](rollback_budget.svg)\n\n");
    for r in runs {
        md.push_str(&write_run(dir, r, setup, trace.is_some())?);
    }
    md.push_str(&write_clearance(dir, runs, setup)?);
    if let Some(s) = sensitivity {
        md.push_str(s);
    }
    md.push_str(COMPARISON_NOTES);
    write(&dir.join("report.md"), &md)?;
    Ok(md)
}

/// The report's title and the paragraphs that state the loop, the verdict and the pressure.
fn header_markdown(setup: &Setup, trace: Option<&Trace>, elapsed_s: f64) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Brake-drag assessment\n");
    let _ = writeln!(
        md,
        "Closed loop of BrakeHydraulics and SealDrag ({}), communication step {}, seal at {} °C, \
         Gauss–Seidel coupling (hydraulics first). Run time {:.1} s.\n",
        match setup.backend {
            Backend::Fmu => "through the packaged FMUs",
            Backend::InProcess => "in-process",
        },
        match &setup.cosim.adaptive {
            None => format!("{} ms", setup.cosim.step_s * 1e3),
            Some(a) => format!(
                "variable, {}–{} ms (error-controlled)",
                setup.cosim.step_s * 1e3,
                a.h_max_s * 1e3
            ),
        },
        setup.cosim.seal_temperature_k - crate::units::KELVIN_OFFSET,
        elapsed_s
    );
    let _ = writeln!(
        md,
        "Verdict (paper §5.2 after QC/T 592-2013, in the disc frame): drag when the inner pad is \
         loaded at the end (`inner_pad_loaded`), the piston's advance relative to the disc \
         exceeds {:.3} mm (`piston_advance`), or the drag torque reaches {} N·m (`torque`). \
         Caliper: {}. Pressure: {}. Rows \"paper Table 6\" are the paper's published values, \
         quoted for comparison only.\n",
        setup.run.limits.single_side_clearance_m * 1e3,
        setup.run.limits.drag_torque_nm,
        if setup.hydraulics.caliper_layout >= 0.5 {
            "lumped (one gap, the paper's Amesim layout)"
        } else {
            "floating (a gap on each side)"
        },
        pressure_text(setup, trace)
    );
    md
}

/// Where the caliper pressure comes from: the trace, the vehicle, or Table 5's pedal travel.
fn pressure_text(setup: &Setup, trace: Option<&Trace>) -> String {
    if let Some(t) = trace {
        match t.kind {
            TraceKind::Pedal => format!(
                "the pedal travel of trace {} at pedal ratio {}",
                t.name, setup.hydraulics.pedal_ratio
            ),
            TraceKind::Pressure => format!(
                "the master-cylinder pressure of trace {} (pressure drive; the pedal \
                 travel shown is the master travel × pedal ratio {})",
                t.name, setup.hydraulics.pedal_ratio
            ),
        }
    } else if setup.vehicle.from_vehicle() {
        format!(
            "from the deceleration of a {:.0} kg vehicle (front share {}, tyre radius {} m)",
            setup.vehicle.mass_kg, setup.vehicle.front_brake_share, setup.vehicle.tyre_radius_m
        )
    } else {
        format!(
            "Table 5's pedal travel at pedal ratio {}",
            setup.hydraulics.pedal_ratio
        )
    }
}

/// The sentence on the history files of the run `stem` (of a trace or a condition).
fn history_files_text(setup: &Setup, trace: bool, stem: &str) -> String {
    let out = &setup.run.history_out;
    let links: Vec<String> = out
        .formats
        .iter()
        .map(|f| format!("[{stem}.{e}]({stem}.{e})", e = f.extension()))
        .collect();
    format!(
        "Time history: {} ({}, and the last step).",
        links.join(", "),
        out.interval_text(trace, setup.cosim.step_s)
    )
}

/// One run's figures in `dir` (its history files were written while it ran,
/// [`super::history`]); returns its section of the report.
fn write_run(
    dir: &Path,
    r: &ConditionRun,
    setup: &Setup,
    trace: bool,
) -> Result<String, AssessError> {
    let s = report::slug(&r.name);
    write(
        &dir.join(format!("{s}_fig17_velocity.svg")),
        &report::fig17_velocity(r),
    )?;
    write(
        &dir.join(format!("{s}_fig17_pressure.svg")),
        &report::fig17_pressure(r),
    )?;
    write(
        &dir.join(format!("{s}_fig18_friction.svg")),
        &report::fig18_friction(r),
    )?;
    write(
        &dir.join(format!("{s}_friction_loop.svg")),
        &report::friction_loop(r),
    )?;
    Ok(format!(
        "## {}\n\n{} steps, ended at {:.3} s ({}); restoring force against sliding \
         resistance (the paper's mechanism): {}. {}\n\n\
         ![velocity]({s}_fig17_velocity.svg)\n\n![pressure]({s}_fig17_pressure.svg)\n\n\
         ![friction]({s}_fig18_friction.svg)\n\n![stick/slip loop]({s}_friction_loop.svg)\n\n",
        r.name,
        r.steps,
        r.t_end_s,
        if r.steady {
            "steady"
        } else {
            "NOT steady within the settle limit"
        },
        r.indices
            .mechanism
            .text(setup.run.limits.mechanism_tolerance_n),
        history_files_text(setup, trace, &s),
    ))
}

/// The clearance (cf. Fig. 19) and drag-torque figures of all runs in `dir`; returns their
/// section of the report.
fn write_clearance(
    dir: &Path,
    runs: &[ConditionRun],
    setup: &Setup,
) -> Result<String, AssessError> {
    let clearances = figures::Clearances {
        double_at_rest_m: setup.hydraulics.pad_clearance
            + setup.hydraulics.outer_clearance_at_rest(),
        single_side_m: setup.run.limits.single_side_clearance_m,
    };
    write(
        &dir.join("fig19_clearance.svg"),
        &report::fig19_clearance(runs, &clearances),
    )?;
    write(
        &dir.join("drag_torque.svg"),
        &figures::drag_torque(runs, &setup.run.limits),
    )?;
    Ok(
        "## Brake clearance (cf. Fig. 19) and drag torque\n\n![clearance](fig19_clearance.svg)\n\n\
        ![drag torque](drag_torque.svg)\n\n"
            .to_string(),
    )
}
