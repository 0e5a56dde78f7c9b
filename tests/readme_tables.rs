//! The README's variable and parameter tables against `modelDescription/*.xml`, the one
//! declaration of the variables (issue 15: the README and the XML had drifted apart on
//! `compensating_port_conductance` and the `cavitation_pressure_pa` range). Every table row
//! that names a declared variable in backticks must give its start value and, where the row
//! has one, its [min, max] as the XML declares them.

use std::collections::HashMap;

/// (start, min, max) of a declared variable, as written in the XML.
type Declared = (Option<String>, Option<String>, Option<String>);

/// Every declared variable of both FMUs by name.
fn declared() -> HashMap<String, Declared> {
    let mut out = HashMap::new();
    for f in ["SealDrag.xml", "BrakeHydraulics.xml"] {
        let path = format!("{}/modelDescription/{f}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        for v in doc
            .descendants()
            .filter(|n| n.has_tag_name("ScalarVariable"))
        {
            let Some(t) = v.children().find(|c| c.is_element()) else {
                continue;
            };
            let get = |k: &str| t.attribute(k).map(str::to_string);
            out.insert(
                v.attribute("name").unwrap().to_string(),
                (get("start"), get("min"), get("max")),
            );
        }
    }
    out
}

fn same_number(a: &str, b: &str) -> bool {
    match (a.trim().parse::<f64>(), b.trim().parse::<f64>()) {
        (Ok(x), Ok(y)) => x == y || (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
        _ => a.trim() == b.trim(),
    }
}

#[test]
fn readme_tables_agree_with_the_model_descriptions() {
    let decl = declared();
    let readme =
        std::fs::read_to_string(format!("{}/README.md", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut checked = 0;
    let mut wrong = Vec::new();
    for line in readme.lines().filter(|l| l.starts_with('|')) {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        // Variables table: | vr | `name` | type | causality | unit | start | range |
        // Parameters table: | FMU | `name` | unit | default | what |
        let Some(name) = cells
            .get(1)
            .and_then(|c| c.strip_prefix('`')?.strip_suffix('`'))
        else {
            continue;
        };
        let Some((start, min, max)) = decl.get(name) else {
            continue;
        };
        let (start_cell, range_cell) = if cells.len() >= 7 {
            (cells[5], Some(cells[6]))
        } else if cells.len() >= 5 {
            (cells[3], None)
        } else {
            continue;
        };
        checked += 1;
        if let Some(s) = start {
            if !start_cell.is_empty() && !same_number(start_cell, s) {
                wrong.push(format!(
                    "{name}: start {start_cell} in the README, {s} in the XML"
                ));
            }
        }
        // A range cell "[a, b]..." (outputs have a description there instead).
        if let (Some(r), Some(lo), Some(hi)) = (range_cell, min, max) {
            if let Some(inner) = r.strip_prefix('[').and_then(|r| r.split(']').next()) {
                let mut it = inner.split(',');
                let (a, b) = (it.next().unwrap_or(""), it.next().unwrap_or(""));
                if !(same_number(a, lo) && same_number(b, hi)) {
                    wrong.push(format!(
                        "{name}: range [{a}, {b}] in the README, [{lo}, {hi}] in the XML"
                    ));
                }
            }
        }
    }
    assert!(
        checked >= 20,
        "only {checked} README rows name a declared variable"
    );
    assert!(
        wrong.is_empty(),
        "README tables disagree with modelDescription/*.xml:\n{}",
        wrong.join("\n")
    );
}
