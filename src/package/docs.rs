//! `documentation/index.html` of each FMU: the model in short (its descriptor's HTML), how to
//! use it in a closed loop (signals with their signs and units, a diagram, the communication
//! step, what a discard means), a runnable fmpy example of the loop, the variable table.
//! Every fact comes from where it is defined: the connections from [`super::ssp::CONNECTIONS`],
//! units and descriptions from the modelDescription, the step from [`CosimParams`].

use crate::cosim::{CosimParams, step_advice};
use crate::fmi2::{ModelDescriptor, Start, VarType};
use crate::hydraulics::HydraulicParams;
use crate::seal::SealParams;
use crate::units::KELVIN_OFFSET;

use super::FmiVersion;
use super::ssp::CONNECTIONS;
use super::xml::esc;

/// The fmpy closed-loop example, shipped as `documentation/closed_loop_example.py` and shown
/// in index.html. python_tests/test_ssp.py runs it as extracted from the FMU.
pub const CLOSED_LOOP_EXAMPLE: &str = include_str!("doc/closed_loop_example.py");

/// The source paper's citation, as far as the copy the models were built from gives it
/// (`/work/shared/seeds/000_0209a8052ee313f5.txt`: the article type and the title; it names no
/// authors, journal, year, volume or DOI, and its newest references are of 2025).
const PAPER_CITATION_HTML: &str = r#"<h2>Citing the source paper</h2>
<p><i>Piston Retraction-Induced Braking Drag Mechanism of Commercial Vehicle Disc Brake Under
Dynamic Working Conditions.</i> Research article. The text these models were built from gives the
title only: it names no authors, journal, year, volume or DOI (its newest references are of 2025),
so none is given here; look the title up for the publication details.</p>"#;

/// Files shipped in `documentation/` besides index.html.
pub fn extra_files(_desc: &ModelDescriptor) -> Vec<(String, String)> {
    vec![(
        "documentation/closed_loop_example.py".into(),
        CLOSED_LOOP_EXAMPLE.into(),
    )]
}

fn opt_num(x: Option<f64>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

fn model(id: &str) -> Option<&'static ModelDescriptor> {
    crate::models::descriptor_by_identifier(id)
}

/// (unit, description) of `model.var` from its modelDescription.
fn unit_and_description(model_id: &str, var: &str) -> (String, String) {
    model(model_id)
        .and_then(|d| d.by_name(var))
        .map(|v| (v.unit.unwrap_or("").to_string(), v.description.to_string()))
        .unwrap_or_default()
}

/// The wiring table and an SVG diagram of the three connections.
fn wiring_html() -> String {
    let mut rows = String::new();
    for c in CONNECTIONS {
        let (unit, from_desc) = unit_and_description(c.from.0, c.from.1);
        let (_, to_desc) = unit_and_description(c.to.0, c.to.1);
        rows.push_str(&format!(
            "<tr><td><code>{}.{}</code></td><td><code>{}.{}</code></td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            c.from.0,
            c.from.1,
            c.to.0,
            c.to.1,
            esc(&unit),
            esc(&from_desc),
            esc(&to_desc)
        ));
    }
    let mut arrows = String::new();
    for (i, c) in CONNECTIONS.iter().enumerate() {
        let y = 40 + 35 * i;
        let (x1, x2) = if c.from.0 == "SealDrag" {
            (440, 200)
        } else {
            (200, 440)
        };
        arrows.push_str(&format!(
            "<line x1=\"{x1}\" y1=\"{y}\" x2=\"{x2}\" y2=\"{y}\" stroke=\"black\" marker-end=\"url(#a)\"/>\
<text x=\"320\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">{} &#8594; {}</text>\n",
            y - 5,
            c.from.1,
            c.to.1
        ));
    }
    let h = 40 + 35 * CONNECTIONS.len();
    format!(
        r##"<table>
<tr><th>from (output)</th><th>to (input)</th><th>unit</th><th>output</th><th>input</th></tr>
{rows}</table>
<svg xmlns="http://www.w3.org/2000/svg" width="640" height="{h}" role="img" aria-label="wiring diagram">
<defs><marker id="a" markerWidth="10" markerHeight="7" refX="10" refY="3.5" orient="auto"><polygon points="0 0, 10 3.5, 0 7"/></marker></defs>
<rect x="10" y="10" width="190" height="{hb}" fill="#eef" stroke="black"/><text x="105" y="{ht}" text-anchor="middle">BrakeHydraulics (or your hydraulic model)</text>
<rect x="440" y="10" width="190" height="{hb}" fill="#efe" stroke="black"/><text x="535" y="{ht}" text-anchor="middle">SealDrag</text>
{arrows}</svg>
<p>Signs: velocity, displacement and force are positive towards the disc (piston extension);
<code>friction_force</code> is the force of the seal <em>on the piston</em>, so in your piston's
force balance it is added as it comes (it is negative, pulling the piston back, while the piston
extends). Pressures are gauge pressures in Pa. Temperatures are in K.
<code>seal_temperature</code> is not connected in this loop: set it (default 296.15 K = 23 degC) or
connect it to a thermal model.</p>"##,
        hb = h - 20,
        ht = h - 20,
    )
}

/// The communication step and why, from [`step_advice`] on the defaults.
fn step_html() -> String {
    let h = CosimParams::default().step_s;
    let t_c = CosimParams::default().seal_temperature_k - KELVIN_OFFSET;
    let a = step_advice(&SealParams::default(), &HydraulicParams::default(), t_c)
        .expect("the default parameters are valid");
    format!(
        r#"<h2>Communication step</h2>
<p>The project's own master uses <b>{h_ms} ms</b> ({h} s); a fixed step up to <b>{max_ms} ms</b>
gives its answers. Why: the seal force reaches the hydraulics one communication step late in
any non-iterative master, and what that lag couples is the caliper piston ({m} kg) on the
seal's shear stiffness (k_t = {kt:.3e} N/m on the defaults at {t_c} degC, while the seal sticks):
a period of {period_ms:.1} ms. A one-step lag of a spring is stable below 2/&omega; =
{stable_ms:.1} ms; {max_ms} ms is a tenth of the period, rounded down. The stiff pair, the pads
on the piston (a {pad_ms:.2} ms period), is inside BrakeHydraulics and integrated there on its
own sub-steps, so it does not bound the step. A stiffer or colder seal shortens the period
(k_t grows with the seal's modulus); scale the step with √(m/k_t). Shorter steps are fine:
from 0.2 down to 0.0125 ms the project's built-in conditions move their drag torques by at
most 1.4 % (the project's scripts/step_convergence.sh). The FMUs accept a variable
step (the project's variable-step master runs 0.1 to 2 ms). Inputs are held over a step
(<code>canInterpolateInputs="false"</code>): set them as step values, not as ramps.</p>"#,
        h_ms = h * 1e3,
        max_ms = a.advised_max_s * 1e3,
        m = a.piston_mass_kg,
        kt = a.seal_shear_stiffness_n_per_m,
        period_ms = a.period_s * 1e3,
        stable_ms = a.stable_below_s * 1e3,
        pad_ms = a.pad_period_s * 1e3,
    )
}

/// What a discard means and what to do, in the calls of `version`.
fn discard_html(version: FmiVersion) -> &'static str {
    match version {
        FmiVersion::V2 => {
            r#"<h2>When a step is discarded</h2>
<p><code>fmi2DoStep</code> returns <code>fmi2Discard</code> when the seal solver finds no contact
solution for the step (no convergence, or inputs outside the physics: see the
<code>logStatusDiscard</code> message). The FMU's state is as before the step;
<code>fmi2GetRealStatus(fmi2LastSuccessfulTime)</code> gives the last good time, and
<code>fmi2GetBooleanStatus(fmi2Terminated)</code> is true, so a master that does not retry (fmpy's
<code>simulate_fmu</code>) stops there. No number is made up for the failed step. What to do:
save the state before each step (<code>fmi2GetFMUstate</code>; the FMU can serialise it), and on a
discard restore it (<code>fmi2SetFMUstate</code>) and retry the interval in smaller steps (the
FMU handles a variable step); check that the inputs are in the declared ranges (the log says
which); if a discard persists at one operating point, report the inputs: that point has no
steady contact solution in the model.</p>"#
        }
        FmiVersion::V3 => {
            r#"<h2>When a step is discarded</h2>
<p><code>fmi3DoStep</code> returns <code>fmi3Discard</code> when the seal solver finds no contact
solution for the step (no convergence, or inputs outside the physics: see the
<code>logStatusDiscard</code> message). The instance stays in Step Mode with its time, state and
outputs as before the call, and <code>lastSuccessfulTime</code> is that time. No number is made
up for the failed step. What to do: retry the interval at once in smaller steps (the FMU
handles a variable step; no saved state is needed, though <code>fmi3GetFMUState</code> and
<code>fmi3SerializeFMUState</code> are there); check that the inputs are in the declared ranges
(the log says which). <code>terminateSimulation</code> is true only when no step size can pass
(the piston at the end of its stroke, driven further). If a discard persists at one operating
point, report the inputs: that point has no steady contact solution in the model.</p>"#
        }
    }
}

/// The FMI version, identity, types and binaries of the FMU.
fn identity_html(desc: &ModelDescriptor, platforms: &[&str], version: FmiVersion) -> String {
    let platforms = platforms.join(", ");
    let darwin = "The darwin binaries are cross-built and checked here (exports, libraries), \
but have not been run on macOS before shipping.";
    match version {
        FmiVersion::V2 => format!(
            "<p>FMI 2.0 Co-Simulation, GUID <code>{}</code> (derived from the modelDescription \
content), binaries for: {platforms}. {darwin}</p>",
            esc(desc.guid)
        ),
        FmiVersion::V3 => {
            let token = fmi3(desc).map_or("", |d| d.instantiation_token);
            format!(
                "<p>FMI 3.0 Co-Simulation, instantiationToken <code>{}</code> (derived from the \
modelDescription content), binaries for: {platforms} (FMI 3.0 platform tuples). {darwin} The \
variables and value references are those of the FMI 2.0 version of this FMU, typed as FMI 3.0 \
types them: Real as <code>Float64</code> (<code>fmi3GetFloat64</code>/<code>fmi3SetFloat64</code>), \
Integer as <code>Int32</code>, Boolean as <code>Boolean</code>, and Enumerations read and written \
with <code>fmi3GetInt64</code>/<code>fmi3SetInt64</code>; the independent variable \
<code>time</code> is added.</p>",
                esc(token)
            )
        }
    }
}

fn fmi3(desc: &ModelDescriptor) -> Option<&'static crate::fmi3::Fmi3Descriptor> {
    crate::models::FMI3_DESCRIPTORS
        .iter()
        .copied()
        .find(|d| d.model.model_identifier == desc.model_identifier)
}

/// A variable's type as `version` names it.
fn type_name(ty: VarType, version: FmiVersion) -> String {
    match (version, ty) {
        (FmiVersion::V3, VarType::Real) => "Float64".into(),
        (FmiVersion::V3, VarType::Integer) => "Int32".into(),
        _ => format!("{ty:?}"),
    }
}

/// Where the reference results are and how to reproduce them.
fn reference_html(desc: &ModelDescriptor) -> String {
    let id = esc(desc.model_identifier);
    let dir = super::reference::LS_REF_DIR;
    format!(
        r#"<h2>Reference results (FMI-LS-REF)</h2>
<p><code>{dir}/fmi-ls-manifest.xml</code> names <code>{id}_in.csv</code>, the inputs of the
default experiment of the modelDescription (each held over the steps that start in its
interval; a time given twice is a switch, the second row holds from it), and
<code>{id}_out.csv</code>, the outputs of this FMU's run over it by the exporting tool's own
importer, every {every} communication steps. An importer checks itself by running the default
experiment with that input and the default experiment's step as its communication step, e.g.
<code>simulate_fmu(fmu, input=fmpy.util.read_csv('{id}_in.csv'), output_interval=stepSize)</code>
in fmpy: the outputs agree with <code>{id}_out.csv</code> to rounding.</p>"#,
        every = super::reference::RECORD_EVERY,
    )
}

/// `documentation/index.html`: the model in short, the closed loop, the variable table,
/// references; `platforms` are the binaries this FMU carries.
pub fn documentation_html(
    desc: &ModelDescriptor,
    platforms: &[&str],
    version: FmiVersion,
) -> String {
    let mut rows = String::new();
    for v in desc.variables {
        let start = match v.start {
            Some(Start::Real(x)) => x.to_string(),
            Some(Start::Integer(x)) => match v.items.iter().find(|i| i64::from(i.value) == x) {
                Some(item) => format!("{x} ({})", item.name),
                None => x.to_string(),
            },
            Some(Start::Boolean(x)) => x.to_string(),
            Some(Start::String(x)) => x.to_string(),
            None => String::new(),
        };
        // An Enumeration's items are its range: name them beside its meaning.
        let description = match v.ty {
            VarType::Enumeration => format!("{}: {}", v.description, v.range_text()),
            _ => v.description.to_string(),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{:?}</td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            esc(v.name),
            v.vr,
            type_name(v.ty, version),
            v.causality,
            v.variability,
            esc(v.unit.unwrap_or("")),
            esc(v.display_unit.unwrap_or("")),
            esc(&start),
            opt_num(v.min),
            opt_num(v.max),
            esc(&description)
        ));
    }
    if let (FmiVersion::V3, Some(d)) = (version, fmi3(desc)) {
        rows.push_str(&format!(
            "<tr><td><code>time</code></td><td>{}</td><td>Float64</td><td>Independent</td><td>Continuous</td><td>s</td><td></td><td></td><td></td><td></td><td>Simulation time (FMI 3.0's independent variable)</td></tr>\n",
            d.time_vr
        ));
    }
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head><meta charset="utf-8"><title>{id}</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 6px;font-size:90%}}pre{{background:#f4f4f4;padding:6px}}</style>
</head>
<body>
<h1>{id}</h1>
<p>{desc}</p>
{identity}
<h2>Wiring SealDrag to a hydraulic model</h2>
<p>SealDrag stands for the caliper piston seal in a brake hydraulic model; BrakeHydraulics is
such a model (pedal, master cylinder, lines, caliper piston, pads). Three signals close the loop:</p>
{wiring}
{step}
{discard}
<h2>The closed loop in fmpy</h2>
<p>Also in this FMU as <code>documentation/closed_loop_example.py</code>; it runs as written in a
folder holding both FMUs{example_version}.</p>
<pre><code>{example}</code></pre>
{reference}
{citation}
{doc}
<h2>Variables</h2>
<table>
<tr><th>name</th><th>vr</th><th>type</th><th>causality</th><th>variability</th><th>unit</th><th>display unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>
{rows}</table>
</body>
</html>
"#,
        id = esc(desc.model_identifier),
        desc = esc(desc.description),
        identity = identity_html(desc, platforms, version),
        wiring = wiring_html(),
        step = step_html(),
        discard = discard_html(version),
        example_version = match version {
            FmiVersion::V2 => "",
            FmiVersion::V3 =>
                " in their FMI 2.0 version (it drives them with fmpy's FMU2Slave; \
the FMI 3.0 loop is the same with FMU3Slave and the fmi3 calls)",
        },
        reference = reference_html(desc),
        example = esc(CLOSED_LOOP_EXAMPLE),
        citation = PAPER_CITATION_HTML,
        doc = desc.documentation_html,
    )
}
