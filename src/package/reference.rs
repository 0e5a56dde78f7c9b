//! Reference results inside each FMU, FMI 2.0 and FMI 3.0, after the layered standard
//! FMI-LS-REF (`org.fmi-standard.fmi-ls-ref` 1.0.0-alpha.1) as the modelica Reference-FMUs
//! ship them: `extra/org.fmi-standard.fmi-ls-ref/fmi-ls-manifest.xml` names
//! `<Model>_in.csv` (the input signal of [`super::experiment`], role `testcase`) and
//! `<Model>_out.csv` (role `result`): the FMU's default experiment (modelDescription
//! `DefaultExperiment`) run at package time by our own importer, `fmi2::import` or
//! `fmi3::import`, through the binary this FMU ships for the packaging host.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use super::experiment::{self, Header};
use crate::fmi2::import::Fmu2Slave;
use crate::fmi2::{Causality, ModelDescriptor, VarType};
use crate::fmi3::import::Fmu3Slave;

/// The folder of the layered standard in the FMU.
pub const LS_REF_DIR: &str = "extra/org.fmi-standard.fmi-ls-ref";
/// The layered standard's name and the version these files follow.
pub const LS_REF_NAME: &str = "org.fmi-standard.fmi-ls-ref";
pub const LS_REF_VERSION: &str = "1.0.0-alpha.1";
/// The description the standard's schema fixes for its manifest.
const LS_REF_DESCRIPTION: &str =
    "Layered Standard providing information on related files included in an FMU.";
/// Outputs are written every this many communication steps (every 1 ms at the default
/// 0.1 ms step): the run takes every step, the file keeps a tenth of them.
pub const RECORD_EVERY: usize = 10;

/// The FMI version of an FMU being packaged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

impl FmiVersion {
    /// The platform folder of the packaging host's binary, which our importers load.
    pub fn host_platform(self) -> &'static str {
        match self {
            FmiVersion::V2 => "linux64",
            FmiVersion::V3 => "x86_64-linux",
        }
    }
}

/// `startTime`, `stopTime`, `stepSize` of the modelDescription's `DefaultExperiment`.
pub fn default_experiment(model_description_xml: &str) -> anyhow::Result<(f64, f64, f64)> {
    let doc = roxmltree::Document::parse(model_description_xml)?;
    let de = doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("DefaultExperiment"))
        .context("modelDescription.xml has no DefaultExperiment")?;
    let num = |a: &str| -> anyhow::Result<f64> {
        de.attribute(a)
            .with_context(|| format!("DefaultExperiment has no {a}"))?
            .parse::<f64>()
            .with_context(|| format!("DefaultExperiment {a}"))
    };
    Ok((num("startTime")?, num("stopTime")?, num("stepSize")?))
}

/// The manifest naming the two CSVs of `model_id`.
pub fn manifest_xml(model_id: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiReferences
    xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest"
    fmi-ls:fmi-ls-name="{LS_REF_NAME}"
    fmi-ls:fmi-ls-version="{LS_REF_VERSION}"
    fmi-ls:fmi-ls-description="{LS_REF_DESCRIPTION}">
    <Related type="text/csv" source="{model_id}_in.csv" role="testcase" description="Input of the default experiment, held over each communication step"/>
    <Related type="text/csv" source="{model_id}_out.csv" role="result" description="Output of the default experiment with that input, from the exporting tool's own run of this FMU"/>
</fmiReferences>
"#
    )
}

/// The real (Float64) scalar outputs, by name, in declaration order: the columns of the
/// result.
fn real_outputs(desc: &ModelDescriptor) -> Vec<&'static str> {
    desc.variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| v.name)
        .collect()
}

/// A temporary .fmu holding only what our importer loads of `entries`.
struct RunFmu(PathBuf);

impl RunFmu {
    fn write(
        entries: &[(String, Vec<u8>, u32)],
        platform: &str,
        name: &str,
    ) -> anyhow::Result<Self> {
        let bin = format!("binaries/{platform}/");
        let subset: Vec<_> = entries
            .iter()
            .filter(|e| {
                e.0 == "modelDescription.xml"
                    || e.0.starts_with("resources/")
                    || e.0.starts_with(&bin)
            })
            .cloned()
            .collect();
        if !subset.iter().any(|e| e.0.starts_with(&bin)) {
            bail!("no {bin} binary to run the reference experiment with");
        }
        let path = std::env::temp_dir().join(format!(
            "sealdrag-ref-{}-{name}-{platform}.fmu",
            std::process::id()
        ));
        // stored, not deflated: it is unzipped once, right away
        let zip = super::zip_with(subset, zip::CompressionMethod::Stored)?;
        super::write_atomic(&path, &zip)?;
        Ok(Self(path))
    }
}

impl Drop for RunFmu {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// The FMI-LS-REF files of one FMU whose other `entries` are given: the default experiment
/// run by our importer of `version` on the host binary among them.
pub fn files(
    desc: &ModelDescriptor,
    model_description_xml: &str,
    version: FmiVersion,
    entries: &[(String, Vec<u8>, u32)],
) -> anyhow::Result<Vec<(String, String)>> {
    let id = desc.model_identifier;
    let e = experiment::experiment(id)?;
    let (start, stop, step) = default_experiment(model_description_xml)?;
    if start != 0.0 {
        bail!("{id}: the reference run starts at 0, the DefaultExperiment at {start}");
    }
    let fmu = RunFmu::write(entries, version.host_platform(), id)?;
    let outputs = real_outputs(desc);
    let out_csv = run_default(&fmu.0, version, e, step, stop, &outputs)
        .with_context(|| format!("{id} ({version:?}): reference run"))?;
    Ok(vec![
        (
            format!("{LS_REF_DIR}/fmi-ls-manifest.xml"),
            manifest_xml(id),
        ),
        (
            format!("{LS_REF_DIR}/{id}_in.csv"),
            experiment::input_csv(e, stop, Header::Bare),
        ),
        (format!("{LS_REF_DIR}/{id}_out.csv"), out_csv),
    ])
}

fn run_default(
    fmu: &Path,
    version: FmiVersion,
    e: &experiment::Experiment,
    step: f64,
    stop: f64,
    outputs: &[&str],
) -> anyhow::Result<String> {
    let mut slave: Box<dyn experiment::Stepper> = match version {
        FmiVersion::V2 => Box::new(Fmu2Slave::load(fmu, "reference").map_err(anyhow::Error::msg)?),
        FmiVersion::V3 => {
            Box::new(Fmu3Slave::load(fmu, "reference", false).map_err(anyhow::Error::msg)?)
        }
    };
    experiment::run(
        slave.as_mut(),
        e,
        step,
        stop,
        outputs,
        RECORD_EVERY,
        Header::Bare,
    )
}
