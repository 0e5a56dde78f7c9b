//! `sealdrag assess --sensitivity`: the study of paper §5.2, each parameter at ±20 % of its
//! (possibly `--set`) value, every condition rerun, as a section of the report.

use super::progress::run_all;
use sealdrag::assess::{AssessError, ConditionRun, ConditionSpec, Setup};
use std::fmt::Write as _;

/// The parameters of §5.2's study.
pub const SENSITIVITY_PARAMS: [&str; 3] = [
    "seal_modulus_factor",
    "dry_friction_coefficient",
    "fluid_viscosity_factor",
];

/// Run the study over `specs` (the conditions whose `base` run succeeded, in the same order)
/// and return its markdown section.
pub fn study(
    setup: &Setup,
    specs: &[ConditionSpec],
    base: &[ConditionRun],
) -> Result<String, AssessError> {
    let mut s = String::from(
        "## Sensitivity (paper §5.2: ±20 % in seal modulus, dry friction, viscosity)\n\n",
    );
    let _ = write!(s, "| parameter | factor |");
    for r in base {
        let _ = write!(s, " {} drag torque [N·m] |", r.name);
    }
    let _ = writeln!(s, " verdict changed |");
    let _ = write!(s, "|---|---:|");
    for _ in base {
        s.push_str("---:|");
    }
    s.push_str("---|\n");
    let mut any_change = false;
    let mut failed = 0;
    for name in SENSITIVITY_PARAMS {
        let Some(v0) = setup.seal.get(name) else {
            return Err(AssessError::Parameter(format!(
                "sensitivity: SealParams has no '{name}'"
            )));
        };
        for f in [0.8, 1.2] {
            let mut st = setup.clone();
            st.seal
                .set(name, v0 * f)
                .map_err(|e| AssessError::Parameter(format!("sensitivity: {e}")))?;
            let results = run_all(&st, specs, &format!("{name}×{f} "), None)?;
            let changed: Vec<&str> = results
                .iter()
                .zip(base)
                .filter_map(|(a, b)| a.as_ref().ok().map(|a| (a, b)))
                .filter(|(a, b)| a.indices.verdict.drag != b.indices.verdict.drag)
                .map(|(a, _)| a.name.as_str())
                .collect();
            any_change |= !changed.is_empty();
            let _ = write!(s, "| {name} | {f} |");
            for r in &results {
                match r {
                    Ok(r) => {
                        let _ = write!(
                            s,
                            " {:.4} ({}) |",
                            r.indices.drag_torque_nm,
                            if r.indices.verdict.drag {
                                "drag"
                            } else {
                                "no drag"
                            }
                        );
                    }
                    Err(e) => {
                        failed += 1;
                        let _ = write!(s, " failed: {} |", e.to_string().replace('|', "/"));
                    }
                }
            }
            let _ = writeln!(
                s,
                " {} |",
                if changed.is_empty() {
                    "no".to_string()
                } else {
                    format!("yes: {}", changed.join(", "))
                }
            );
        }
    }
    let _ = writeln!(
        s,
        "\nAny verdict changed: **{}**{}.\n",
        if any_change { "yes" } else { "no" },
        if failed > 0 {
            format!(" ({failed} runs failed and are not counted)")
        } else {
            String::new()
        }
    );
    Ok(s)
}
