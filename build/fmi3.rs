//! The FMI 3.0 modelDescription.xml of a model, written from the same declaration as its
//! FMI 2.0 one (`modelDescription/<model>.xml`, already read and checked by build.rs): the
//! typed variables (Float64, Int32, Boolean, Enumeration), the units and display units (the
//! source's UnitDefinitions, whose schema FMI 3.0 kept), the Enumeration types, the log
//! categories, the default experiment, the ModelStructure by value reference, and the
//! independent variable `time` FMI 3.0 requires (value reference [`TIME_VR`]). The
//! instantiationToken is a content hash like the FMI 2.0 GUID (see `src/content_guid.rs`).
//!
//! What FMI 2.0 has no word for comes from `modelDescription/fmi3/<model>.xml` ([`Extension`],
//! optional): the capability flag mightReturnEarlyFromDoStep, the parameters that are
//! structural in FMI 3.0 (UInt64, set in Configuration Mode), and array outputs whose
//! Dimension references them. It names the scalar variables of the main declaration; it
//! declares none of them again.

use std::fmt::Write as _;
use std::path::Path;

use super::{EnumType, Units, Var};

/// Value reference of the independent variable `time`, which only the FMI 3.0 description
/// declares (FMI 3.0 §2.4.7.4: exactly one variable is independent). Far above the declared
/// ones so that variables added to the XML never meet it; build.rs checks that none does.
pub const TIME_VR: u32 = 999_999;

/// The placeholder the generated text carries until its hash replaces it.
pub const TOKEN_ATTR: &str = "instantiationToken";

/// What only the FMI 3.0 description of a model declares (`modelDescription/fmi3/<model>.xml`).
#[derive(Default)]
pub struct Extension {
    /// CoSimulation mightReturnEarlyFromDoStep.
    pub might_return_early: bool,
    /// Value references of the Integer parameters that FMI 3.0 declares as UInt64 structural
    /// parameters.
    pub structural: Vec<u32>,
    pub arrays: Vec<Array>,
}

/// A Float64 array output of one dimension, sized by a structural parameter.
pub struct Array {
    pub name: String,
    pub vr: u32,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub description: String,
    /// Value reference of the structural parameter that sizes it.
    pub dimension_vr: u32,
}

/// Read and check `dir/fmi3/<stem>.xml` against the model's variables and units (none:
/// the FMI 3.0 description declares nothing beyond the main one).
pub fn extension(dir: &Path, stem: &str, vars: &[Var], units: &Units) -> Result<Extension, String> {
    // build.rs reruns on any change under modelDescription/.
    let path = dir.join("fmi3").join(format!("{stem}.xml"));
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(Extension::default());
    };
    let ctx = path.display().to_string();
    let doc = roxmltree::Document::parse(&text).map_err(|e| format!("{ctx}: XML: {e}"))?;
    let root = doc.root_element();
    if root.tag_name().name() != "Fmi3Extension" {
        return Err(format!("{ctx}: root element must be Fmi3Extension"));
    }
    let flag = root
        .attribute("mightReturnEarlyFromDoStep")
        .unwrap_or("false");
    let mut ext = Extension {
        might_return_early: match flag {
            "true" => true,
            "false" => false,
            f => return Err(format!("{ctx}: mightReturnEarlyFromDoStep = {f}")),
        },
        ..Default::default()
    };
    for e in root.children().filter(|n| n.is_element()) {
        let name = e
            .attribute("name")
            .ok_or(format!("{ctx}: element without name"))?;
        match e.tag_name().name() {
            "StructuralParameter" => ext.structural.push(structural(vars, name, &ctx)?),
            "Array" => {
                let a = array(e, name, vars, units, &ext, &ctx)?;
                ext.arrays.push(a);
            }
            t => return Err(format!("{ctx}: unknown element {t}")),
        }
    }
    Ok(ext)
}

/// A structural parameter: an Integer parameter of the main declaration whose start and
/// minimum are > 0 (FMI 3.0 §2.4.7.4: a dimension's structural parameter starts above 0).
fn structural(vars: &[Var], name: &str, ctx: &str) -> Result<u32, String> {
    let v = vars.iter().find(|v| v.name == name).ok_or(format!(
        "{ctx}: structural parameter '{name}' is not declared"
    ))?;
    if v.ty != "Integer" || v.causality != "parameter" || v.min.is_none_or(|m| m < 1.0) {
        return Err(format!(
            "{ctx}: structural parameter '{name}' must be an Integer parameter with min >= 1"
        ));
    }
    Ok(v.vr)
}

fn array(
    e: roxmltree::Node,
    name: &str,
    vars: &[Var],
    units: &Units,
    ext: &Extension,
    ctx: &str,
) -> Result<Array, String> {
    let ctx = format!("{ctx}: array '{name}'");
    let vr: u32 = e
        .attribute("valueReference")
        .and_then(|s| s.parse().ok())
        .ok_or(format!(
            "{ctx}: valueReference missing or not an unsigned integer"
        ))?;
    let taken = vars.iter().any(|v| v.name == name || v.vr == vr)
        || ext.arrays.iter().any(|a| a.name == name || a.vr == vr)
        || vr == TIME_VR;
    if taken {
        return Err(format!(
            "{ctx}: name or value reference {vr} already declared"
        ));
    }
    let dim = e
        .attribute("dimension")
        .ok_or(format!("{ctx}: no dimension"))?;
    let dimension_vr = vars
        .iter()
        .find(|v| v.name == dim && ext.structural.contains(&v.vr))
        .ok_or(format!(
            "{ctx}: dimension '{dim}' is not a StructuralParameter above it"
        ))?
        .vr;
    let unit = e.attribute("unit").map(str::to_string);
    let display_unit = e.attribute("displayUnit").map(str::to_string);
    if let Some(u) = &unit {
        let disp = units
            .get(u)
            .ok_or(format!("{ctx}: unit '{u}' is not declared"))?;
        if display_unit.as_ref().is_some_and(|d| !disp.contains(d)) {
            return Err(format!("{ctx}: displayUnit not declared for unit '{u}'"));
        }
    } else if display_unit.is_some() {
        return Err(format!("{ctx}: displayUnit without unit"));
    }
    Ok(Array {
        name: name.to_string(),
        vr,
        unit,
        display_unit,
        description: e.attribute("description").unwrap_or("").to_string(),
        dimension_vr,
    })
}

/// The Rust constants of the extension for `<model>_vars.rs`.
pub fn extension_code(ext: &Extension) -> String {
    let mut c = String::new();
    let _ = writeln!(
        c,
        "/// FMI 3.0 only (modelDescription/fmi3/): mightReturnEarlyFromDoStep, the structural parameters, the arrays.\npub const FMI3_MIGHT_RETURN_EARLY: bool = {};\npub const FMI3_STRUCTURAL: &[u32] = &{:?};",
        ext.might_return_early, ext.structural
    );
    for a in &ext.arrays {
        let _ = writeln!(c, "pub const VR_{}: u32 = {};", a.name.to_uppercase(), a.vr);
    }
    let _ = writeln!(c, "pub static FMI3_ARRAYS: &[crate::fmi3::Fmi3Array] = &[");
    for a in &ext.arrays {
        let _ = writeln!(
            c,
            "    crate::fmi3::Fmi3Array {{ name: {:?}, vr: {}, dimension_vr: {} }},",
            a.name, a.vr, a.dimension_vr
        );
    }
    let _ = writeln!(c, "];");
    c
}

/// XML attribute text.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Descriptions of the shared declaration name FMI 2.0 statuses; in the FMI 3.0 file they
/// name the FMI 3.0 ones (fmi2Warning -> fmi3Warning).
fn fmi3_text(s: &str) -> String {
    esc(&s.replace("fmi2", "fmi3"))
}

/// The FMI 3.0 description with the token placeholder (`instantiationToken="@CONTENT_GUID@"`).
pub fn model_description(
    source: &str,
    root: roxmltree::Node,
    vars: &[Var],
    enums: &[EnumType],
    ext: &Extension,
) -> Result<String, String> {
    if vars.iter().any(|v| v.vr == TIME_VR) {
        return Err(format!(
            "value reference {TIME_VR} is that of the FMI 3.0 independent variable `time`"
        ));
    }
    let child = |name: &str| root.children().find(|n| n.has_tag_name(name));
    let verbatim = |name: &str| child(name).map(|n| &source[n.range()]);
    let cs = child("CoSimulation").ok_or("missing CoSimulation")?;
    let ident = cs
        .attribute("modelIdentifier")
        .ok_or("no modelIdentifier")?;
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        "<!-- Generated by build.rs from modelDescription/{ident}.xml, the one declaration of this FMU's FMI 2.0 and FMI 3.0 descriptions. -->"
    );
    let _ = writeln!(x, "<fmiModelDescription\n  fmiVersion=\"3.0\"");
    for a in ["modelName", "description", "author", "version", "license"] {
        if let Some(v) = root.attribute(a) {
            let _ = writeln!(x, "  {a}=\"{}\"", fmi3_text(v));
        }
    }
    let _ = writeln!(x, "  {TOKEN_ATTR}=\"@CONTENT_GUID@\"");
    for a in ["generationTool", "variableNamingConvention"] {
        if let Some(v) = root.attribute(a) {
            let _ = writeln!(x, "  {a}=\"{}\"", esc(v));
        }
    }
    let _ = writeln!(x, ">");
    let _ = writeln!(
        x,
        r#"  <CoSimulation
    modelIdentifier="{ident}"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="false"
    providesAdjointDerivatives="false"
    canHandleVariableCommunicationStepSize="true"
    maxOutputDerivativeOrder="0"
    providesIntermediateUpdate="false"
    mightReturnEarlyFromDoStep="{}"
    canReturnEarlyAfterIntermediateUpdate="false"
    hasEventMode="false"/>"#,
        ext.might_return_early
    );
    if let Some(u) = verbatim("UnitDefinitions") {
        let _ = writeln!(x, "  {u}");
    }
    if !enums.is_empty() {
        let _ = writeln!(x, "  <TypeDefinitions>");
        for e in enums {
            let _ = writeln!(x, "    <EnumerationType name=\"{}\">", esc(&e.name));
            for (n, v, d) in &e.items {
                let _ = writeln!(
                    x,
                    "      <Item name=\"{}\" value=\"{v}\" description=\"{}\"/>",
                    esc(n),
                    fmi3_text(d)
                );
            }
            let _ = writeln!(x, "    </EnumerationType>");
        }
        let _ = writeln!(x, "  </TypeDefinitions>");
    }
    if let Some(lc) = child("LogCategories") {
        let _ = writeln!(x, "  <LogCategories>");
        for c in lc.children().filter(|n| n.has_tag_name("Category")) {
            let _ = writeln!(
                x,
                "    <Category name=\"{}\" description=\"{}\"/>",
                esc(c.attribute("name").unwrap_or_default()),
                fmi3_text(c.attribute("description").unwrap_or_default())
            );
        }
        let _ = writeln!(x, "  </LogCategories>");
    }
    if let Some(d) = verbatim("DefaultExperiment") {
        let _ = writeln!(x, "  {d}");
    }
    model_variables(&mut x, vars, ext, source.contains("<Unit name=\"s\""));
    model_structure(&mut x, vars, ext);
    let _ = writeln!(x, "</fmiModelDescription>");
    Ok(x)
}

/// ModelVariables: `time`, then every declared variable as its FMI 3.0 type element.
fn model_variables(x: &mut String, vars: &[Var], ext: &Extension, has_seconds: bool) {
    let _ = writeln!(x, "  <ModelVariables>");
    let _ = writeln!(
        x,
        "    <Float64 name=\"time\" valueReference=\"{TIME_VR}\" causality=\"independent\" variability=\"continuous\" description=\"Simulation time\"{}/>",
        if has_seconds { " unit=\"s\"" } else { "" }
    );
    for v in vars {
        let structural = ext.structural.contains(&v.vr);
        let tag = match v.ty {
            _ if structural => "UInt64",
            "Real" => "Float64",
            "Integer" => "Int32",
            other => other,
        };
        let causality = if structural {
            "structuralParameter"
        } else {
            &v.causality
        };
        let mut a = format!(
            "name=\"{}\" valueReference=\"{}\" causality=\"{causality}\" variability=\"{}\"",
            esc(&v.name),
            v.vr,
            v.variability
        );
        if let Some(i) = &v.initial {
            let _ = write!(a, " initial=\"{i}\"");
        }
        let _ = write!(a, " description=\"{}\"", fmi3_text(&v.description));
        for (name, val) in [
            ("declaredType", v.declared_type.clone()),
            ("unit", v.unit.clone()),
            ("displayUnit", v.display_unit.clone()),
            ("min", v.min.map(|m| num_text(m, tag))),
            ("max", v.max.map(|m| num_text(m, tag))),
            ("start", v.start.clone()),
        ] {
            if let Some(val) = val {
                let _ = write!(a, " {name}=\"{}\"", esc(&val));
            }
        }
        let _ = writeln!(x, "    <{tag} {a}/>");
    }
    for r in &ext.arrays {
        let mut a = format!(
            "name=\"{}\" valueReference=\"{}\" causality=\"output\" variability=\"continuous\" description=\"{}\"",
            esc(&r.name),
            r.vr,
            fmi3_text(&r.description)
        );
        for (name, val) in [("unit", &r.unit), ("displayUnit", &r.display_unit)] {
            if let Some(val) = val {
                let _ = write!(a, " {name}=\"{}\"", esc(val));
            }
        }
        let _ = writeln!(
            x,
            "    <Float64 {a}>\n      <Dimension valueReference=\"{}\"/>\n    </Float64>",
            r.dimension_vr
        );
    }
    let _ = writeln!(x, "  </ModelVariables>");
}

/// A bound as the type writes it: integers without a decimal point.
fn num_text(v: f64, tag: &str) -> String {
    if tag == "Float64" {
        format!("{v:?}")
    } else {
        format!("{}", v as i64)
    }
}

/// ModelStructure by value reference: every output, and the initial unknowns FMI 3.0 §2.4.8
/// asks for (outputs with initial approx/calculated, calculated parameters), in declaration
/// order as in the FMI 2.0 description, the arrays after the scalars.
fn model_structure(x: &mut String, vars: &[Var], ext: &Extension) {
    let _ = writeln!(x, "  <ModelStructure>");
    let arrays = || ext.arrays.iter().map(|a| a.vr);
    let outputs = vars
        .iter()
        .filter(|v| v.causality == "output")
        .map(|v| v.vr);
    for vr in outputs.chain(arrays()) {
        let _ = writeln!(x, "    <Output valueReference=\"{vr}\"/>");
    }
    let unknowns = vars
        .iter()
        .filter(|v| {
            (v.causality == "output" && v.initial.as_deref().unwrap_or("calculated") != "exact")
                || v.causality == "calculatedParameter"
        })
        .map(|v| v.vr);
    // The arrays are calculated outputs.
    for vr in unknowns.chain(arrays()) {
        let _ = writeln!(x, "    <InitialUnknown valueReference=\"{vr}\"/>");
    }
    let _ = writeln!(x, "  </ModelStructure>");
}
