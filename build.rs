//! Reads `modelDescription/*.xml` (the one declaration of each FMU's variables), checks it
//! against the FMI 2.0 rules that masters and validators enforce, and generates per model
//! `$OUT_DIR/<modelIdentifier>_vars.rs`: value-reference constants, the variable table, the
//! input and output names, the GUID and the log categories. An inconsistent XML fails the
//! build with a message. From the same declaration it writes the FMI 3.0 description
//! (`$OUT_DIR/<modelIdentifier>_fmi3_modelDescription.xml`, [`fmi3`]) with its content-hash
//! instantiationToken.
//!
//! The GUID is derived from the content: the source XML carries the placeholder
//! `guid="@CONTENT_GUID@"`, the GUID is a SHA-256 of the source text (line ends normalised to
//! LF) formatted as an RFC 9562 version-8 UUID, and the packaged modelDescription.xml
//! (`$OUT_DIR/<modelIdentifier>_modelDescription.xml`) is the source with the placeholder
//! replaced. Any edit of the declaration changes the GUID (importers that cache compiled
//! wrappers by GUID, as Amesim does, then rebuild them); an unchanged file keeps it.

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;
use std::path::Path;

// The GUID derivation, shared with the library (sealdrag::content_guid) so tests can check it.
// (The placeholder constant is for the library's tests.)
#[allow(dead_code)]
#[path = "src/content_guid.rs"]
mod content_guid;
use content_guid::{content_guid, content_hash_attr};

// The FMI 3.0 description, written from the same declaration.
#[path = "build/fmi3.rs"]
mod fmi3;

// The seal's tables of Gaussian integrals, computed here rather than in each load of the library.
#[path = "build/tables.rs"]
mod tables;

fn main() {
    println!("cargo:rerun-if-changed=modelDescription");
    println!("cargo:rerun-if-changed=src/content_guid.rs");
    println!("cargo:rerun-if-changed=build/fmi3.rs");
    let manifest = std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR");
    let out_dir = std::env::var("OUT_DIR").expect("OUT_DIR");
    tables::generate(Path::new(&out_dir));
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
        let fmi3_out = Path::new(&out_dir).join(format!("{stem}_fmi3_modelDescription.xml"));
        match generate(&xml, &stem, &path, &xml_out, &fmi3_out) {
            Ok((vars, params)) => {
                debug_assert!(vars.contains(&guid));
                for (suffix, code) in [("vars", vars), ("params", params)] {
                    let out = Path::new(&out_dir).join(format!("{stem}_{suffix}.rs"));
                    std::fs::write(&out, code)
                        .unwrap_or_else(|e| fail(&format!("cannot write {}: {e}", out.display())));
                }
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
    /// Enumeration only: the SimpleType named by declaredType.
    declared_type: Option<String>,
}

/// Each declared unit's display units.
type Units = HashMap<String, HashSet<String>>;

/// An Enumeration SimpleType of TypeDefinitions: its items (name, value, description).
struct EnumType {
    name: String,
    items: Vec<(String, i32, String)>,
}

fn enum_types(td: Option<roxmltree::Node>) -> Result<Vec<EnumType>, String> {
    let mut out: Vec<EnumType> = Vec::new();
    let Some(td) = td else { return Ok(out) };
    for st in td.children().filter(|n| n.has_tag_name("SimpleType")) {
        let name = st.attribute("name").ok_or("SimpleType without name")?;
        let ctx = format!("SimpleType '{name}'");
        if out.iter().any(|t| t.name == name) {
            return Err(format!("{ctx}: duplicate name"));
        }
        let e = st
            .children()
            .find(|n| n.has_tag_name("Enumeration"))
            .ok_or(format!("{ctx}: only Enumeration types are supported"))?;
        let mut items: Vec<(String, i32, String)> = Vec::new();
        for it in e.children().filter(|n| n.has_tag_name("Item")) {
            let n = it
                .attribute("name")
                .ok_or(format!("{ctx}: Item without name"))?;
            let v: i32 = it
                .attribute("value")
                .ok_or(format!("{ctx}: Item '{n}' without value"))?
                .parse()
                .map_err(|_| format!("{ctx}: Item '{n}': value is not a 32-bit integer"))?;
            if items.iter().any(|i| i.0 == n || i.1 == v) {
                return Err(format!("{ctx}: Item '{n}' = {v}: duplicate name or value"));
            }
            let d = it.attribute("description").unwrap_or("").to_string();
            items.push((n.to_string(), v, d));
        }
        if items.is_empty() {
            return Err(format!("{ctx}: no Items"));
        }
        out.push(EnumType {
            name: name.to_string(),
            items,
        });
    }
    Ok(out)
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

/// Check one model description and generate its `_vars.rs` and `_params.rs`.
fn generate(
    text: &str,
    stem: &str,
    path: &Path,
    packaged: &Path,
    packaged_fmi3: &Path,
) -> Result<(String, String), String> {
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
    let ident = check_cosimulation(cs, stem)?;
    let units = unit_definitions(child("UnitDefinitions"))?;
    let enums = enum_types(child("TypeDefinitions"))?;
    let categories = log_categories(child("LogCategories"))?;
    let mv = child("ModelVariables").ok_or("missing ModelVariables")?;
    let vars = model_variables(mv, &units, &enums)?;
    check_model_structure(child("ModelStructure"), &vars)?;
    let dir = path.parent().ok_or("no directory")?;
    let ext = fmi3::extension(dir, stem, &vars, &units)?;
    let fmi3_text = fmi3::model_description(text, root, &vars, &enums, &ext)
        .map_err(|e| format!("FMI 3.0 description: {e}"))?;
    let (token, fmi3_xml) = content_hash_attr(&fmi3_text, fmi3::TOKEN_ATTR)?;
    std::fs::write(packaged_fmi3, fmi3_xml)
        .map_err(|e| format!("cannot write {}: {e}", packaged_fmi3.display()))?;
    let header = Header {
        source: path.display().to_string(),
        guid,
        ident,
        model_name,
        description,
        packaged: packaged.display().to_string(),
        categories: &categories,
        fmi3_token: &token,
        fmi3_packaged: packaged_fmi3.display().to_string(),
    };
    Ok((
        vars_code(&header, &vars, &enums)? + &fmi3::extension_code(&ext),
        params_code(&header, &vars, &enums)?,
    ))
}

/// The CoSimulation element: its modelIdentifier (which must be the file's name) and the
/// capability flags src/fmi2 implements.
fn check_cosimulation<'a>(cs: roxmltree::Node<'a, '_>, stem: &str) -> Result<&'a str, String> {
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
    Ok(ident)
}

/// Units and their display units.
fn unit_definitions(ud: Option<roxmltree::Node>) -> Result<Units, String> {
    let mut units = Units::new();
    let Some(ud) = ud else { return Ok(units) };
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
    Ok(units)
}

/// The declared log categories, which must include those the layer logs to.
fn log_categories<'a>(lc: Option<roxmltree::Node<'a, '_>>) -> Result<Vec<&'a str>, String> {
    let mut categories = Vec::new();
    if let Some(lc) = lc {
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
    Ok(categories)
}

/// Every ScalarVariable, read and checked by the FMI 2.0 rules, in declaration order.
fn model_variables(
    mv: roxmltree::Node,
    units: &Units,
    enums: &[EnumType],
) -> Result<Vec<Var>, String> {
    let mut vars = Vec::new();
    let mut names = HashSet::new();
    let mut vrs = HashSet::new();
    for sv in mv.children().filter(|n| n.has_tag_name("ScalarVariable")) {
        let (v, enum_ty) = read_variable(sv, enums, &mut names, &mut vrs)?;
        let ctx = format!("variable '{}'", v.name);
        check_kind(&v, &ctx)?;
        check_units(&v, units, &ctx)?;
        check_values(&v, enum_ty, &ctx)?;
        vars.push(v);
    }
    if vars.is_empty() {
        return Err("no variables".into());
    }
    Ok(vars)
}

/// One ScalarVariable's attributes and its type element, and the Enumeration type it
/// declares (if it is one). Its name and value reference must not be in `names` and `vrs`
/// (the variables before it), and are added there.
fn read_variable<'e>(
    sv: roxmltree::Node,
    enums: &'e [EnumType],
    names: &mut HashSet<String>,
    vrs: &mut HashSet<u32>,
) -> Result<(Var, Option<&'e EnumType>), String> {
    let name = sv.attribute("name").ok_or("ScalarVariable without name")?;
    let ctx = format!("variable '{name}'");
    let ident_ok = name.chars().next().is_some_and(|c| c.is_ascii_lowercase())
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    if !ident_ok {
        return Err(format!("{ctx}: name must be snake_case [a-z][a-z0-9_]*"));
    }
    if !names.insert(name.to_string()) {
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
        "Enumeration" => "Enumeration",
        other => return Err(format!("{ctx}: type {other} is not supported")),
    };
    let min = t.attribute("min").map(|s| num(s, &ctx)).transpose()?;
    let max = t.attribute("max").map(|s| num(s, &ctx)).transpose()?;
    let declared_type = t.attribute("declaredType").map(str::to_string);
    let enum_ty = match (ty, &declared_type) {
        ("Enumeration", Some(d)) => Some(enums.iter().find(|e| &e.name == d).ok_or(format!(
            "{ctx}: declaredType '{d}' is not in TypeDefinitions"
        ))?),
        ("Enumeration", None) => {
            return Err(format!("{ctx}: an Enumeration needs a declaredType"));
        }
        (_, Some(d)) => {
            return Err(format!(
                "{ctx}: declaredType '{d}' on a {ty} (only Enumerations have one here)"
            ));
        }
        _ => None,
    };
    if ty == "Integer" || ty == "Enumeration" {
        for (what, x) in [("min", min), ("max", max)] {
            if x.is_some_and(|x| x.fract() != 0.0 || x.abs() > f64::from(i32::MAX)) {
                return Err(format!("{ctx}: {what} is not a 32-bit integer"));
            }
        }
    }
    let var = Var {
        name: name.to_string(),
        vr,
        ty,
        causality: sv.attribute("causality").unwrap_or("local").to_string(),
        variability: sv
            .attribute("variability")
            .unwrap_or("continuous")
            .to_string(),
        initial: sv.attribute("initial").map(str::to_string),
        start: t.attribute("start").map(str::to_string),
        min,
        max,
        unit: t.attribute("unit").map(str::to_string),
        display_unit: t.attribute("displayUnit").map(str::to_string),
        description: sv.attribute("description").unwrap_or("").to_string(),
        declared_type,
    };
    Ok((var, enum_ty))
}

/// Causality, variability and initial: each a legal value, and a legal combination with the
/// start value (FMI 2.0 §2.2.7).
fn check_kind(v: &Var, ctx: &str) -> Result<(), String> {
    let (causality, variability) = (v.causality.as_str(), v.variability.as_str());
    if ![
        "parameter",
        "calculatedParameter",
        "input",
        "output",
        "local",
    ]
    .contains(&causality)
    {
        return Err(format!("{ctx}: causality '{causality}' not supported"));
    }
    if !["constant", "fixed", "tunable", "discrete", "continuous"].contains(&variability) {
        return Err(format!("{ctx}: bad variability '{variability}'"));
    }
    if variability == "continuous" && v.ty != "Real" {
        return Err(format!("{ctx}: only Real variables can be continuous"));
    }
    if let Some(i) = &v.initial {
        if !["exact", "approx", "calculated"].contains(&i.as_str()) {
            return Err(format!("{ctx}: bad initial '{i}'"));
        }
    }
    match causality {
        "parameter" => {
            if variability != "fixed" && variability != "tunable" {
                return Err(format!(
                    "{ctx}: a parameter needs variability fixed or tunable"
                ));
            }
            if v.start.is_none() {
                return Err(format!("{ctx}: a parameter needs a start value"));
            }
            if v.initial.as_deref().is_some_and(|i| i != "exact") {
                return Err(format!("{ctx}: a parameter must have initial=exact"));
            }
        }
        "input" => {
            if v.start.is_none() {
                return Err(format!("{ctx}: an input needs a start value"));
            }
            if v.initial.is_some() {
                return Err(format!(
                    "{ctx}: an input must not have an initial attribute"
                ));
            }
        }
        "output" | "local" | "calculatedParameter" => {
            let init = v.initial.as_deref().unwrap_or("calculated");
            if init == "calculated" && v.start.is_some() {
                return Err(format!(
                    "{ctx}: initial=calculated must not have a start value"
                ));
            }
            if init != "calculated" && v.start.is_none() {
                return Err(format!("{ctx}: initial={init} needs a start value"));
            }
        }
        _ => {}
    }
    Ok(())
}

/// A unit (Real only) is declared in UnitDefinitions, and so is its display unit.
fn check_units(v: &Var, units: &Units, ctx: &str) -> Result<(), String> {
    if v.ty != "Real" && (v.unit.is_some() || v.display_unit.is_some()) {
        return Err(format!("{ctx}: only Real variables carry units here"));
    }
    if let Some(u) = &v.unit {
        let disp = units
            .get(u)
            .ok_or(format!("{ctx}: unit '{u}' is not in UnitDefinitions"))?;
        if let Some(d) = &v.display_unit {
            if !disp.contains(d) {
                return Err(format!(
                    "{ctx}: displayUnit '{d}' is not declared for unit '{u}'"
                ));
            }
        }
    } else if v.display_unit.is_some() {
        return Err(format!("{ctx}: displayUnit without unit"));
    }
    Ok(())
}

/// min <= max, and a start value of the variable's type inside them (an Enumeration's one of
/// its items).
fn check_values(v: &Var, enum_ty: Option<&EnumType>, ctx: &str) -> Result<(), String> {
    if let (Some(a), Some(b)) = (v.min, v.max) {
        if a > b {
            return Err(format!("{ctx}: min {a} > max {b}"));
        }
    }
    if let Some(s) = &v.start {
        match v.ty {
            "Real" | "Integer" | "Enumeration" => {
                let x = num(s, ctx)?;
                if v.ty != "Real" && (x.fract() != 0.0 || x.abs() > i32::MAX as f64) {
                    return Err(format!("{ctx}: start {s} is not a 32-bit integer"));
                }
                if v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
                    return Err(format!("{ctx}: start {s} outside [min, max]"));
                }
                if enum_ty.is_some_and(|e| !e.items.iter().any(|i| f64::from(i.1) == x)) {
                    return Err(format!("{ctx}: start {s} is not an item of its type"));
                }
            }
            "Boolean" if s != "true" && s != "false" => {
                return Err(format!("{ctx}: Boolean start must be true or false"));
            }
            _ => {}
        }
    }
    if v.ty == "Boolean" && (v.min.is_some() || v.max.is_some()) {
        return Err(format!("{ctx}: Boolean has no min/max"));
    }
    Ok(())
}

/// ModelStructure: Outputs and InitialUnknowns list exactly what FMI 2.0 §2.2.8 says, by
/// 1-based index into ModelVariables; no Derivatives (no continuous states).
fn check_model_structure(ms: Option<roxmltree::Node>, vars: &[Var]) -> Result<(), String> {
    let ms = ms.ok_or("missing ModelStructure")?;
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
    Ok(())
}

/// What the generated variable module says about the model besides its variables.
struct Header<'a> {
    source: String,
    guid: &'a str,
    ident: &'a str,
    model_name: &'a str,
    description: &'a str,
    packaged: String,
    categories: &'a [&'a str],
    fmi3_token: &'a str,
    fmi3_packaged: String,
}

/// `<modelIdentifier>_vars.rs`: identity, value-reference constants, the variable table and
/// the input and output names a master looks up (arrays in declaration order, and modules
/// `input`/`output` with one constant per name).
fn vars_code(h: &Header, vars: &[Var], enums: &[EnumType]) -> Result<String, String> {
    let mut c = String::new();
    let _ = writeln!(
        c,
        "// Generated by build.rs from {}. Do not edit.",
        h.source
    );
    let _ = writeln!(c, "pub const GUID: &str = {:?};", h.guid);
    let _ = writeln!(c, "pub const MODEL_IDENTIFIER: &str = {:?};", h.ident);
    let _ = writeln!(c, "pub const MODEL_NAME: &str = {:?};", h.model_name);
    let _ = writeln!(c, "pub const DESCRIPTION: &str = {:?};", h.description);
    let _ = writeln!(
        c,
        "pub const MODEL_DESCRIPTION_XML: &str = include_str!({:?});",
        h.packaged
    );
    let _ = writeln!(
        c,
        "pub const LOG_CATEGORIES: &[&str] = &{:?};",
        h.categories
    );
    let _ = writeln!(
        c,
        "/// The FMI 3.0 description (build/fmi3.rs) and its content-hash instantiationToken.\npub const FMI3_INSTANTIATION_TOKEN: &str = {:?};\npub const FMI3_MODEL_DESCRIPTION_XML: &str = include_str!({:?});\npub const FMI3_TIME_VR: u32 = {};",
        h.fmi3_token,
        h.fmi3_packaged,
        fmi3::TIME_VR
    );
    for (what, causality) in [("INPUTS", "input"), ("OUTPUTS", "output")] {
        let names: Vec<&str> = vars
            .iter()
            .filter(|v| v.causality == causality)
            .map(|v| v.name.as_str())
            .collect();
        let _ = writeln!(
            c,
            "/// Names of the {causality}s, in declaration order.\npub const {what}: &[&str] = &{names:?};"
        );
        // One constant per name, so code that connects a variable (the FMU adapters of
        // cosim/fmu.rs) fails to build when the XML renames it or changes its causality.
        let _ = writeln!(
            c,
            "/// The name of each {causality}, as in the modelDescription.\npub mod {causality} {{"
        );
        for n in &names {
            let _ = writeln!(c, "    pub const {}: &str = {n:?};", n.to_uppercase());
        }
        let _ = writeln!(c, "}}");
    }
    for v in vars {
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
    for v in vars {
        let start = match (&v.start, v.ty) {
            (None, _) => "None".to_string(),
            (Some(s), "Real") => format!("Some(crate::fmi2::Start::Real({:?}))", num(s, "")?),
            (Some(s), "Integer" | "Enumeration") => {
                format!("Some(crate::fmi2::Start::Integer({}))", num(s, "")? as i64)
            }
            (Some(s), "Boolean") => format!("Some(crate::fmi2::Start::Boolean({}))", s == "true"),
            (Some(s), _) => format!("Some(crate::fmi2::Start::String({s:?}))"),
        };
        let initial = match &v.initial {
            Some(i) => format!("Some(crate::fmi2::Initial::{})", cap(i)),
            None => "None".into(),
        };
        let items = enum_of(v, enums)
            .map(|e| {
                let list: Vec<String> = e
                    .items
                    .iter()
                    .map(|(n, x, d)| {
                        format!(
                            "crate::fmi2::EnumItem {{ name: {n:?}, value: {x}, description: {d:?} }}"
                        )
                    })
                    .collect();
                format!("&[{}]", list.join(", "))
            })
            .unwrap_or_else(|| "&[]".into());
        let _ = writeln!(
            c,
            "    crate::fmi2::VarInfo {{ name: {:?}, vr: {}, ty: crate::fmi2::VarType::{}, causality: crate::fmi2::Causality::{}, variability: crate::fmi2::Variability::{}, initial: {}, start: {}, min: {}, max: {}, unit: {}, display_unit: {}, description: {:?}, declared_type: {}, items: {} }},",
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
            v.description,
            opt_s(&v.declared_type),
            items
        );
    }
    let _ = writeln!(c, "];");
    Ok(c)
}

fn cap(s: &str) -> String {
    let mut ch = s.chars();
    ch.next()
        .map(|f| f.to_ascii_uppercase().to_string() + ch.as_str())
        .unwrap_or_default()
}

fn enum_of<'a>(v: &Var, enums: &'a [EnumType]) -> Option<&'a EnumType> {
    let d = v.declared_type.as_ref()?;
    enums.iter().find(|e| &e.name == d)
}

/// `<modelIdentifier>_params.rs`: the model's parameter table, the parameters of value
/// reference 100 and up, as rows for `param_table::param_struct!` (see src/param_table.rs).
/// The XML is the table's only source: its start is the struct's default, its min/max (the
/// items for an Enumeration, 0/1 for a Boolean) the range, its unit ("1" if none).
fn params_code(h: &Header, vars: &[Var], enums: &[EnumType]) -> Result<String, String> {
    let mut rows = String::new();
    for v in vars
        .iter()
        .filter(|v| v.causality == "parameter" && v.vr >= 100)
    {
        let ctx = format!("parameter '{}'", v.name);
        let start = v.start.as_deref().ok_or(format!("{ctx}: no start"))?;
        let need =
            |x: Option<f64>, what: &str| x.ok_or(format!("{ctx}: a table parameter needs {what}"));
        let (default, min, max, kind) = match v.ty {
            "Real" => (
                num(start, &ctx)?,
                need(v.min, "min")?,
                need(v.max, "max")?,
                "Real".to_string(),
            ),
            "Integer" => (
                num(start, &ctx)?,
                need(v.min, "min")?,
                need(v.max, "max")?,
                "Integer".to_string(),
            ),
            "Boolean" => (
                if start == "true" { 1.0 } else { 0.0 },
                0.0,
                1.0,
                "Boolean".to_string(),
            ),
            "Enumeration" => {
                let e = enum_of(v, enums).ok_or(format!("{ctx}: no declaredType"))?;
                let lo = e.items.iter().map(|i| i.1).min().unwrap_or(0);
                let hi = e.items.iter().map(|i| i.1).max().unwrap_or(0);
                let items: Vec<String> = e
                    .items
                    .iter()
                    .map(|(n, x, _)| format!("({n:?}, {x})"))
                    .collect();
                (
                    num(start, &ctx)?,
                    v.min.unwrap_or(f64::from(lo)),
                    v.max.unwrap_or(f64::from(hi)),
                    format!("Enumeration(&[{}])", items.join(", ")),
                )
            }
            other => return Err(format!("{ctx}: a table parameter cannot be {other}")),
        };
        let unit = v.unit.as_deref().unwrap_or("1");
        let _ = writeln!(
            rows,
            "        #[doc = {:?}]\n        {}: {default:?}, {unit:?}, {min:?}, {max:?}, {:?}, crate::param_table::ParamKind::{kind};",
            // Escaped: rustdoc reads a bare `[m]` as an intra-doc link.
            format!("{} \\[{unit}\\]", v.description),
            v.name,
            v.description
        );
    }
    Ok(format!(
        "// Generated by build.rs from {}. Do not edit.\n\
         /// Hands the parameter rows of the XML to `$then!` after the caller's struct header.\n\
         macro_rules! declared_parameters {{\n    ($then:ident {{ $($head:tt)* }}) => {{\n        $then! {{ $($head)* rows: {{\n{rows}        }} }}\n    }};\n}}\n",
        h.source
    ))
}
