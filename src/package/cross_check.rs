//! `sealdrag package --cross-check DIR`: both FMUs in the layout of the modelica/fmi-cross-check
//! repository, `DIR/fmus/2.0/cs/<platform>/sealdrag/<version>/<Model>/`, once per platform the
//! FMU carries, with `<Model>.fmu`, `<Model>_in.csv` (a step input table), `<Model>_ref.csv`
//! (the FMU run over that table by our own master, the importer `fmi2::import::Fmu2Slave`),
//! `<Model>_ref.opt`, `ReadMe.txt` and `LICENSE.txt`. The rules' size limits are checked:
//! FMU <= 10 MB, every other file <= 1 MB.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use super::experiment::{self, Experiment, Header, experiment};
use crate::fmi2::VarType;
use crate::fmi2::import::Fmu2Slave;

/// The exporting tool's name in the layout.
const TOOL: &str = "sealdrag";
const MAX_FMU_BYTES: usize = 10_000_000;
const MAX_FILE_BYTES: usize = 1_000_000;

/// `_ref.csv`: the FMU run over the experiment by our importer: inputs of the segment that
/// holds at the start of each step, every real output after each step (and at the start).
fn reference_csv(fmu: &Path, e: &Experiment) -> anyhow::Result<String> {
    let mut s = Fmu2Slave::load(fmu, "cross_check").map_err(anyhow::Error::msg)?;
    let outputs: Vec<String> = s
        .description()
        .variables
        .iter()
        .filter(|v| v.causality == "output" && v.ty == VarType::Real)
        .map(|v| v.name.clone())
        .collect();
    let names: Vec<&str> = outputs.iter().map(String::as_str).collect();
    let stop = e.cross_check_stop_s;
    experiment::run(&mut s, e, e.step_s, stop, &names, 1, Header::Quoted)
}

fn ref_opt(e: &Experiment) -> String {
    format!(
        "StartTime,    0.0\nStopTime,     {:?}\nStepSize,     {:?}\nRelTol,       0.0001\n",
        e.cross_check_stop_s, e.step_s
    )
}

fn readme(model_id: &str, e: &Experiment) -> String {
    format!(
        "{model_id}: an FMI 2.0 co-simulation FMU exported by {TOOL} {version}, written by \
`sealdrag package --cross-check`.\n\n\
Experiment: start 0 s, stop {stop} s, communication step {step} s. The inputs of \
{model_id}_in.csv are held over each step (the FMU does not interpolate inputs); each \
value is written twice, at the start and the end of the interval it holds, so linear \
interpolation between rows holds it too.\n\n\
{model_id}_ref.csv is the FMU run by {TOOL}'s own importer: the inputs valid at the start \
of each step are set, the step is taken, and every Real output is recorded.\n\n\
The model, its variables and how to wire it: documentation/index.html inside the FMU.\n",
        version = env!("CARGO_PKG_VERSION"),
        stop = e.cross_check_stop_s,
        step = e.step_s,
    )
}

fn license() -> String {
    format!(
        "MIT License ({} {}, license \"{}\" in its Cargo.toml)\n\n\
Copyright (c) the sealdrag team\n\n\
Permission is hereby granted, free of charge, to any person obtaining a copy of this software \
and associated documentation files (the \"Software\"), to deal in the Software without \
restriction, including without limitation the rights to use, copy, modify, merge, publish, \
distribute, sublicense, and/or sell copies of the Software, and to permit persons to whom the \
Software is furnished to do so, subject to the following conditions:\n\n\
The above copyright notice and this permission notice shall be included in all copies or \
substantial portions of the Software.\n\n\
THE SOFTWARE IS PROVIDED \"AS IS\", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED, INCLUDING \
BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY, FITNESS FOR A PARTICULAR PURPOSE AND \
NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, \
DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM, \
OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE SOFTWARE.\n",
        TOOL,
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_LICENSE"),
    )
}

/// The FMI platform folders under `binaries/` in a packaged FMU.
fn platforms_in(fmu_bytes: &[u8]) -> anyhow::Result<Vec<String>> {
    let z = zip::ZipArchive::new(std::io::Cursor::new(fmu_bytes))?;
    let mut p: Vec<String> = z
        .file_names()
        .filter_map(|n| {
            let n = n.ok()?;
            Some(n.strip_prefix("binaries/")?.split('/').next()?.to_string())
        })
        .collect();
    p.sort();
    p.dedup();
    Ok(p)
}

/// Write the cross-check layout of every FMU in `fmu_dir` under `repo`; returns the model
/// folders written.
pub fn write(fmu_dir: &Path, repo: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for desc in crate::models::DESCRIPTORS {
        let id = desc.model_identifier;
        let e = experiment(id)?;
        let fmu = fmu_dir.join(format!("{id}.fmu"));
        let bytes = std::fs::read(&fmu)
            .with_context(|| format!("cannot read {} (package the FMUs first)", fmu.display()))?;
        let files = [
            (
                format!("{id}_in.csv"),
                experiment::input_csv(e, e.cross_check_stop_s, Header::Quoted),
            ),
            (format!("{id}_ref.csv"), reference_csv(&fmu, e)?),
            (format!("{id}_ref.opt"), ref_opt(e)),
            ("ReadMe.txt".to_string(), readme(id, e)),
            ("LICENSE.txt".to_string(), license()),
        ];
        if bytes.len() > MAX_FMU_BYTES {
            bail!(
                "{} is {} bytes, over the rules' 10 MB",
                fmu.display(),
                bytes.len()
            );
        }
        for (name, text) in &files {
            if text.len() > MAX_FILE_BYTES {
                bail!("{name} would be {} bytes, over the rules' 1 MB", text.len());
            }
        }
        for platform in platforms_in(&bytes)? {
            let dir = repo
                .join("fmus/2.0/cs")
                .join(&platform)
                .join(TOOL)
                .join(env!("CARGO_PKG_VERSION"))
                .join(id);
            std::fs::create_dir_all(&dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
            super::write_atomic(&dir.join(format!("{id}.fmu")), &bytes)?;
            for (name, text) in &files {
                super::write_atomic(&dir.join(name), text.as_bytes())?;
            }
            written.push(dir);
        }
    }
    Ok(written)
}
