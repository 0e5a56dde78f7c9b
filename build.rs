//! Reads `modelDescription/*.xml` (the one declaration of each FMU's variables), checks it
//! against the FMI 2.0 rules that masters and validators enforce, and generates per model
//! `$OUT_DIR/<modelIdentifier>_vars.rs`: value-reference constants, the variable table, the
//! GUID and the log categories. An inconsistent XML fails the build with a message.
//!
//! The GUID is derived from the content: the source XML carries the placeholder
//! `guid="@CONTENT_GUID@"`, the GUID is a SHA-256 of the source text (line ends normalised to
//! LF) formatted as an RFC 9562 version-8 UUID, and the packaged modelDescription.xml
//! (`$OUT_DIR/<modelIdentifier>_modelDescription.xml`) is the source with the placeholder
//! replaced. Any edit of the declaration changes the GUID (importers that cache compiled
//! wrappers by GUID, as Amesim does, then rebuild them); an unchanged file keeps it.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt::Write as _;
use std::path::Path;

// The GUID derivation, shared with the library (sealdrag::content_guid) so tests can check it.
#[path = "src/content_guid.rs"]
mod content_guid;
use content_guid::content_guid;

fn main() {
    println!("cargo:rerun-if-changed=modelDescription");
    println!("cargo:rerun-if-changed=src/content_guid.rs");
    let manifest = std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR");
    let out_dir = std::env::var("OUT_DIR").expect("OUT_DIR");
    let dir = Path::new(&manifest).join("modelDescription");
    let mut files: Vec<_> = match std::fs::read_dir(&dir) {
        Ok(rd) => rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "xml"))
            .collect(),
        Err(e) => fail(&format!("cannot read {}: {e}", dir.display())),
    };
    files.sort();
    for path in files {
        println!("cargo:rerun-if-changed={}", path.display());
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| fail(&format!("cannot read {}: {e}", path.display())));
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        let (guid, xml) =
            content_guid(&text).unwrap_or_else(|e| fail(&format!("{}: {e}", path.display())));
        let xml_out = Path::new(&out_dir).join(format!("{stem}_modelDescription.xml"));
        std::fs::write(&xml_out, &xml)
            .unwrap_or_else(|e| fail(&format!("cannot write {}: {e}", xml_out.display())));
        match generate(&xml, &stem, &path, &xml_out) {
            Ok(code) => {
                debug_assert!(code.contains(&guid));
                let out = Path::new(&out_dir).join(format!("{stem}_vars.rs"));
                std::fs::write(&out, code)
                    .unwrap_or_else(|e| fail(&format!("cannot write {}: {e}", out.display())));
            }
            Err(e) => fail(&format!("{}: {e}", path.display())),
        }
    }
}

fn fail(msg: &str) -> ! {
    // A build-script panic shows the message and stops the build: that is the point.
    panic!("modelDescription check failed: {msg}");
}

struct Var {
    name: String,
    vr: u32,
    ty: &'static str,
    causality: String,
    variability: String,
    initial: Option<String>,
    start: Option<String>,
    min: Option<f64>,
    max: Option<f64>,
    unit: Option<String>,
    display_unit: Option<String>,
    description: String,
}

fn num(s: &str, what: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{what}: '{s}' is not a number"))?;
    if !v.is_finite() {
        return Err(format!("{what}: '{s}' is not finite"));
    }
    Ok(v)
}

fn generate(text: &str, stem: &str, path: &Path, packaged: &Path) -> Result<String, String> {
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("XML: {e}"))?;
    let root = doc.root_element();
    if root.tag_name().name() != "fmiModelDescription" {
        return Err("root element must be fmiModelDescription".into());
    }
    if root.attribute("fmiVersion") != Some("2.0") {
        return Err("fmiVersion must be \"2.0\"".into());
    }
    let guid = root
        .attribute("guid")
        .filter(|g| !g.is_empty())
        .ok_or("missing guid")?;
    let model_name = root.attribute("modelName").ok_or("missing modelName")?;
    let description = root.attribute("description").unwrap_or("");
    let child = |name: &str| root.children().find(|n| n.has_tag_name(name));
    let cs = child("CoSimulation").ok_or("missing CoSimulation element")?;
    if child("ModelExchange").is_some() {
        return Err("only Co-Simulation is implemented; remove ModelExchange".into());
    }
    let ident = cs
        .attribute("modelIdentifier")
        .ok_or("missing modelIdentifier")?;
    if ident != stem {
        return Err(format!(
            "modelIdentifier '{ident}' must equal the file name '{stem}'"
        ));
    }
    for (flag, want) in [
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("needsExecutionTool", "false"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("providesDirectionalDerivative", "false"),
        ("canRunAsynchronuously", "false"),
    ] {
        if cs.attribute(flag) != Some(want) {
            return Err(format!(
                "CoSimulation {flag} must be \"{want}\" (that is what src/fmi2 implements)"
            ));
        }
    }

    // Units and their display units.
    let mut units: HashMap<String, HashSet<String>> = HashMap::new();
    if let Some(ud) = child("UnitDefinitions") {
        for u in ud.children().filter(|n| n.has_tag_name("Unit")) {
            let name = u.attribute("name").ok_or("Unit without name")?.to_string();
            let mut disp = HashSet::new();
            for d in u.children().filter(|n| n.has_tag_name("DisplayUnit")) {
                let dn = d.attribute("name").ok_or("DisplayUnit without name")?;
                if !disp.insert(dn.to_string()) {
                    return Err(format!("duplicate DisplayUnit {dn} in unit {name}"));
                }
            }
            if units.insert(name.clone(), disp).is_some() {
                return Err(format!("duplicate Unit {name}"));
            }
        }
    }

    let mut categories = Vec::new();
    if let Some(lc) = child("LogCategories") {
        for c in lc.children().filter(|n| n.has_tag_name("Category")) {
            let n = c.attribute("name").ok_or("Category without name")?;
            if categories.contains(&n) {
                return Err(format!("duplicate log category {n}"));
            }
            categories.push(n);
        }
    }
    for need in ["logStatusWarning", "logStatusError", "logAll", "logSolver"] {
        if !categories.contains(&need) {
            return Err(format!("LogCategories must declare {need}"));
        }
    }

    // Variables.
    let mv = child("ModelVariables").ok_or("missing ModelVariables")?;
    let mut vars = Vec::new();
    let mut names = HashSet::new();
    let mut vrs = HashSet::new();
    for sv in mv.children().filter(|n| n.has_tag_name("ScalarVariable")) {
        let name = sv.attribute("name").ok_or("ScalarVariable without name")?;
        let ctx = format!("variable '{name}'");
        let ident_ok = name.chars().next().is_some_and(|c| c.is_ascii_lowercase())
            && name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !ident_ok {
            return Err(format!("{ctx}: name must be snake_case [a-z][a-z0-9_]*"));
        }
        if !names.insert(name) {
            return Err(format!("{ctx}: duplicate name"));
        }
        let vr: u32 = sv
            .attribute("valueReference")
            .ok_or(format!("{ctx}: missing valueReference"))?
            .parse()
            .map_err(|_| format!("{ctx}: valueReference is not an unsigned integer"))?;
        if !vrs.insert(vr) {
            return Err(format!("{ctx}: duplicate valueReference {vr}"));
        }
        let causality = sv.attribute("causality").unwrap_or("local").to_string();
        let variability = sv
            .attribute("variability")
            .unwrap_or("continuous")
            .to_string();
        let initial = sv.attribute("initial").map(str::to_string);
        let types: Vec<_> = sv.children().filter(|n| n.is_element()).collect();
        if types.len() != 1 {
            return Err(format!("{ctx}: needs exactly one type element"));
        }
        let t = types[0];
        let ty = match t.tag_name().name() {
            "Real" => "Real",
            "Integer" => "Integer",
            "Boolean" => "Boolean",
            "String" => "String",
            other => return Err(format!("{ctx}: type {other} is not supported")),
        };
        let start = t.attribute("start").map(str::to_string);
        let min = t.attribute("min").map(|s| num(s, &ctx)).transpose()?;
        let max = t.attribute("max").map(|s| num(s, &ctx)).transpose()?;
        let unit = t.attribute("unit").map(str::to_string);
        let display_unit = t.attribute("displayUnit").map(str::to_string);
        let description = sv.attribute("description").unwrap_or("").to_string();

        if ![
            "parameter",
            "calculatedParameter",
            "input",
            "output",
            "local",
        ]
        .contains(&causality.as_str())
        {
            return Err(format!("{ctx}: causality '{causality}' not supported"));
        }
        if !["constant", "fixed", "tunable", "discrete", "continuous"]
            .contains(&variability.as_str())
        {
            return Err(format!("{ctx}: bad variability '{variability}'"));
        }
        if variability == "continuous" && ty != "Real" {
            return Err(format!("{ctx}: only Real variables can be continuous"));
        }
        if let Some(i) = &initial {
            if !["exact", "approx", "calculated"].contains(&i.as_str()) {
                return Err(format!("{ctx}: bad initial '{i}'"));
            }
        }
        match causality.as_str() {
            "parameter" => {
                if variability != "fixed" && variability != "tunable" {
                    return Err(format!(
                        "{ctx}: a parameter needs variability fixed or tunable"
                    ));
                }
                if start.is_none() {
                    return Err(format!("{ctx}: a parameter needs a start value"));
                }
                if initial.as_deref().is_some_and(|i| i != "exact") {
                    return Err(format!("{ctx}: a parameter must have initial=exact"));
                }
            }
            "input" => {
                if start.is_none() {
                    return Err(format!("{ctx}: an input needs a start value"));
                }
                if initial.is_some() {
                    return Err(format!(
                        "{ctx}: an input must not have an initial attribute"
                    ));
                }
            }
            "output" | "local" | "calculatedParameter" => {
                let init = initial.as_deref().unwrap_or("calculated");
                if init == "calculated" && start.is_some() {
                    return Err(format!(
                        "{ctx}: initial=calculated must not have a start value"
                    ));
                }
                if init != "calculated" && start.is_none() {
                    return Err(format!("{ctx}: initial={init} needs a start value"));
                }
            }
            _ => {}
        }
        if ty != "Real" && (unit.is_some() || display_unit.is_some()) {
            return Err(format!("{ctx}: only Real variables carry units here"));
        }
        if let Some(u) = &unit {
            let disp = units
                .get(u)
                .ok_or(format!("{ctx}: unit '{u}' is not in UnitDefinitions"))?;
            if let Some(d) = &display_unit {
                if !disp.contains(d) {
                    return Err(format!(
                        "{ctx}: displayUnit '{d}' is not declared for unit '{u}'"
                    ));
                }
            }
        } else if display_unit.is_some() {
            return Err(format!("{ctx}: displayUnit without unit"));
        }
        if let (Some(a), Some(b)) = (min, max) {
            if a > b {
                return Err(format!("{ctx}: min {a} > max {b}"));
            }
        }
        if let Some(s) = &start {
            match ty {
                "Real" | "Integer" => {
                    let v = num(s, &ctx)?;
                    if ty == "Integer" && (v.fract() != 0.0 || v.abs() > i32::MAX as f64) {
                        return Err(format!("{ctx}: start {s} is not a 32-bit integer"));
                    }
                    if min.is_some_and(|m| v < m) || max.is_some_and(|m| v > m) {
                        return Err(format!("{ctx}: start {s} outside [min, max]"));
                    }
                }
                "Boolean" if s != "true" && s != "false" => {
                    return Err(format!("{ctx}: Boolean start must be true or false"));
                }
                _ => {}
            }
        }
        if ty == "Boolean" && (min.is_some() || max.is_some()) {
            return Err(format!("{ctx}: Boolean has no min/max"));
        }
        vars.push(Var {
            name: name.to_string(),
            vr,
            ty,
            causality,
            variability,
            initial,
            start,
            min,
            max,
            unit,
            display_unit,
            description,
        });
    }
    if vars.is_empty() {
        return Err("no variables".into());
    }

    // ModelStructure: 1-based indices into ModelVariables.
    let ms = child("ModelStructure").ok_or("missing ModelStructure")?;
    let indices = |section: &str| -> Result<Vec<usize>, String> {
        let mut out = Vec::new();
        if let Some(s) = ms.children().find(|n| n.has_tag_name(section)) {
            for u in s.children().filter(|n| n.has_tag_name("Unknown")) {
                let i: usize = u
                    .attribute("index")
                    .ok_or(format!("{section}: Unknown without index"))?
                    .parse()
                    .map_err(|_| format!("{section}: bad index"))?;
                if i == 0 || i > vars.len() {
                    return Err(format!(
                        "{section}: index {i} outside 1..={} (indices are 1-based)",
                        vars.len()
                    ));
                }
                if let Some(deps) = u.attribute("dependencies") {
                    for d in deps.split_whitespace() {
                        let j: usize = d
                            .parse()
                            .map_err(|_| format!("{section}: bad dependency '{d}'"))?;
                        if j == 0 || j > vars.len() {
                            return Err(format!("{section}: dependency {j} out of range"));
                        }
                    }
                }
                if out.contains(&i) {
                    return Err(format!("{section}: index {i} listed twice"));
                }
                out.push(i);
            }
        }
        Ok(out)
    };
    let outputs = indices("Outputs")?;
    let expected: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == "output")
        .map(|(i, _)| i + 1)
        .collect();
    if outputs != expected {
        return Err(format!(
            "ModelStructure/Outputs must list exactly the outputs in order: {expected:?}, found {outputs:?}"
        ));
    }
    let initial_unknowns = indices("InitialUnknowns")?;
    let expected_iu: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == "output" && v.initial.as_deref().unwrap_or("calculated") != "exact")
                || v.causality == "calculatedParameter"
        })
        .map(|(i, _)| i + 1)
        .collect();
    if initial_unknowns != expected_iu {
        return Err(format!(
            "ModelStructure/InitialUnknowns must be {expected_iu:?} (outputs with initial approx/calculated and calculated parameters, in order), found {initial_unknowns:?}"
        ));
    }
    if ms.children().any(|n| n.has_tag_name("Derivatives")) {
        return Err("Derivatives declared but the FMU has no continuous states".into());
    }

    // Code.
    let mut c = String::new();
    let _ = writeln!(
        c,
        "// Generated by build.rs from {}. Do not edit.",
        path.display()
    );
    let _ = writeln!(c, "pub const GUID: &str = {guid:?};");
    let _ = writeln!(c, "pub const MODEL_IDENTIFIER: &str = {ident:?};");
    let _ = writeln!(c, "pub const MODEL_NAME: &str = {model_name:?};");
    let _ = writeln!(c, "pub const DESCRIPTION: &str = {description:?};");
    let _ = writeln!(
        c,
        "pub const MODEL_DESCRIPTION_XML: &str = include_str!({:?});",
        packaged.display().to_string()
    );
    let _ = writeln!(c, "pub const LOG_CATEGORIES: &[&str] = &{categories:?};");
    let mut consts = BTreeMap::new();
    for v in &vars {
        consts.insert(v.vr, v.name.to_uppercase());
        let _ = writeln!(c, "pub const VR_{}: u32 = {};", v.name.to_uppercase(), v.vr);
    }
    let _ = writeln!(c, "pub static VARIABLES: &[crate::fmi2::VarInfo] = &[");
    let opt_f = |x: Option<f64>| match x {
        Some(v) => format!("Some({v:?})"),
        None => "None".into(),
    };
    let opt_s = |x: &Option<String>| match x {
        Some(v) => format!("Some({v:?})"),
        None => "None".into(),
    };
    for v in &vars {
        let start = match (&v.start, v.ty) {
            (None, _) => "None".to_string(),
            (Some(s), "Real") => format!("Some(crate::fmi2::Start::Real({:?}))", num(s, "")?),
            (Some(s), "Integer") => {
                format!("Some(crate::fmi2::Start::Integer({}))", num(s, "")? as i64)
            }
            (Some(s), "Boolean") => format!("Some(crate::fmi2::Start::Boolean({}))", s == "true"),
            (Some(s), _) => format!("Some(crate::fmi2::Start::String({s:?}))"),
        };
        let cap = |s: &str| {
            let mut ch = s.chars();
            ch.next()
                .map(|f| f.to_ascii_uppercase().to_string() + ch.as_str())
                .unwrap_or_default()
        };
        let initial = match &v.initial {
            Some(i) => format!("Some(crate::fmi2::Initial::{})", cap(i)),
            None => "None".into(),
        };
        let _ = writeln!(
            c,
            "    crate::fmi2::VarInfo {{ name: {:?}, vr: {}, ty: crate::fmi2::VarType::{}, causality: crate::fmi2::Causality::{}, variability: crate::fmi2::Variability::{}, initial: {}, start: {}, min: {}, max: {}, unit: {}, display_unit: {}, description: {:?} }},",
            v.name,
            v.vr,
            v.ty,
            cap(&v.causality),
            cap(&v.variability),
            initial,
            start,
            opt_f(v.min),
            opt_f(v.max),
            opt_s(&v.unit),
            opt_s(&v.display_unit),
            v.description
        );
    }
    let _ = writeln!(c, "];");
    Ok(c)
}
