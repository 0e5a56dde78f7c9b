//! Packaging of the FMUs into `<out>/<modelIdentifier>.fmu` (default `target/fmu/`).
//!
//! Takes the already built cdylib (`sealdrag package`: `libsealdrag.so` next to the running
//! executable, or `--lib PATH`) and, when they are there, the cross-built binaries of the same
//! target directory and profile (`target/<rust target>/<profile>/`, see [`binaries`]): the
//! win64 DLL, and aarch64-linux, x86_64-darwin and aarch64-darwin; `sealdrag package` first
//! builds those whose toolchain is installed (mingw-w64; cargo-zigbuild and zig). Writes,
//! per model of [`crate::models::DESCRIPTORS`]: `modelDescription.xml` (the XML of
//! `modelDescription/` with the GUID build.rs derived from its content),
//! `binaries/linux64/<modelIdentifier>.so`, `binaries/win64/<modelIdentifier>.dll` and
//! `binaries/darwin64/<modelIdentifier>.dylib` (stripped
//! of debug info, which is kept in `<out>/debug/`), `resources/parameters.json` (defaults) and
//! `documentation/index.html` ([`docs`]).
//! The zip is deterministic: fixed timestamps (1980-01-01), fixed permissions, entries in
//! sorted order, so packaging twice gives identical bytes.
//!
//! The FMI 3.0 FMUs of the same models go to `<out>/fmi3/<modelIdentifier>.fmu`
//! ([`FMI3_DIR`], [`fmu3_bytes`]): the FMI 3.0 modelDescription.xml build.rs generated from the
//! same declaration, the same binary (it exports both APIs) in the FMI 3.0 platform folders
//! (`binaries/x86_64-linux/`, `x86_64-windows/`, `x86_64-darwin/`, `aarch64-darwin/`,
//! `aarch64-linux/`), and the same resources and
//! documentation.

pub mod binaries;
pub mod cross_check;
pub mod docs;
pub mod experiment;
pub mod reference;
pub mod ssp;
mod xml;

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::fmi2::{Causality, ModelDescriptor, Start, VarInfo};
use crate::fmi3::Fmi3Descriptor;

/// Sub-directory of the output directory that holds the FMI 3.0 FMUs.
pub const FMI3_DIR: &str = "fmi3";
pub use binaries::{Binaries, LIB_FILE};
pub use docs::documentation_html;
pub use reference::FmiVersion;

/// Package the FMUs into `dir` if one is missing or older than the running executable, from
/// the cdylib next to the executable (`target/<profile>/libsealdrag.so`): what a command that
/// runs the FMU backend does first.
pub fn ensure_packaged(dir: &Path) -> anyhow::Result<()> {
    if !needs_packaging(dir) {
        return Ok(());
    }
    let fail = |m: String| anyhow::anyhow!("FMU: {m}");
    let exe = std::env::current_exe().map_err(|e| fail(e.to_string()))?;
    let lib = exe
        .parent()
        .map(|d| d.join(LIB_FILE))
        .ok_or_else(|| fail("executable has no directory".into()))?;
    package_all(&lib, dir)
        .map(drop)
        .map_err(|e| fail(format!("packaging into {}: {e:#}", dir.display())))
}

/// True when an FMU of a model in `dir` is missing or older than the running executable.
pub fn needs_packaging(dir: &Path) -> bool {
    let exe_time = std::env::current_exe()
        .and_then(std::fs::metadata)
        .and_then(|m| m.modified())
        .ok();
    let files = crate::models::DESCRIPTORS.iter().flat_map(|d| {
        [
            dir.join(format!("{}.fmu", d.model_identifier)),
            dir.join(FMI3_DIR)
                .join(format!("{}.fmu", d.model_identifier)),
        ]
    });
    files.into_iter().any(|f| {
        let t = std::fs::metadata(f).and_then(|m| m.modified());
        match (t, exe_time) {
            (Err(_), _) => true,
            (Ok(t), Some(e)) => t < e,
            (Ok(_), None) => false,
        }
    })
}

/// Package every model from the cdylib `lib` and, when built, the win64 DLL and the zig
/// cross-builds beside it ([`binaries::win64_beside`], [`binaries::zig_beside`]); returns the written .fmu paths.
pub fn package_all(lib: &Path, out_dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let win64 = binaries::win64_beside(lib);
    let zig = binaries::zig_beside(lib);
    let bins = Binaries::load(lib, win64.as_deref(), &zig, &out_dir.join("debug"))?;
    write_fmus(&bins, out_dir)
}

/// Write `<out_dir>/<modelIdentifier>.fmu` (FMI 2.0) and
/// `<out_dir>/fmi3/<modelIdentifier>.fmu` (FMI 3.0) for every model; the FMI 2.0 paths first.
pub fn write_fmus(bins: &Binaries, out_dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    if cfg!(feature = "trace") {
        // The trace writes to stderr, past the host's FMI logger (Cargo.toml, `trace`).
        anyhow::bail!(
            "this build has the `trace` feature, which an FMU must not carry: rebuild without it"
        );
    }
    let dir3 = out_dir.join(FMI3_DIR);
    std::fs::create_dir_all(&dir3).with_context(|| format!("cannot create {}", dir3.display()))?;
    let mut written = Vec::new();
    for desc in crate::models::DESCRIPTORS {
        let path = out_dir.join(format!("{}.fmu", desc.model_identifier));
        write_atomic(&path, &fmu_bytes(desc, bins)?)?;
        written.push(path);
    }
    for desc in crate::models::FMI3_DESCRIPTORS {
        let path = dir3.join(format!("{}.fmu", desc.model.model_identifier));
        write_atomic(&path, &fmu3_bytes(desc, bins)?)?;
        written.push(path);
    }
    Ok(written)
}

/// Write to a temporary name and rename, so a reader never sees half a file.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    std::fs::write(&tmp, bytes).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// A deterministic zip of `(name, bytes, unix mode)` entries, in sorted order.
pub(crate) fn zip_bytes(entries: Vec<(String, Vec<u8>, u32)>) -> anyhow::Result<Vec<u8>> {
    zip_with(entries, CompressionMethod::Deflated)
}

/// [`zip_bytes`] with the entries stored or deflated as `method` says.
pub(crate) fn zip_with(
    mut entries: Vec<(String, Vec<u8>, u32)>,
    method: CompressionMethod,
) -> anyhow::Result<Vec<u8>> {
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    let mut zip = ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for (name, data, mode) in entries {
        let opts = SimpleFileOptions::default()
            .compression_method(method)
            .last_modified_time(DateTime::default())
            .unix_permissions(mode);
        zip.start_file(name.as_str(), opts)
            .with_context(|| format!("zip entry {name}"))?;
        zip.write_all(&data)?;
    }
    Ok(zip.finish()?.into_inner())
}

/// The .fmu (zip) of one model, in memory.
pub fn fmu_bytes(desc: &ModelDescriptor, bins: &Binaries) -> anyhow::Result<Vec<u8>> {
    let binaries = bins
        .entries()
        .into_iter()
        .map(|(platform, ext, bytes)| (platform, ext, bytes.to_vec()))
        .collect();
    fmu_entries(
        desc,
        desc.model_description_xml,
        binaries,
        &bins.platforms(),
        FmiVersion::V2,
    )
}

/// The FMI 3.0 .fmu of one model, in memory: its FMI 3.0 description and the same binaries
/// under the FMI 3.0 platform tuples (FMI 3.0 §2.5.1.1), aarch64 ones included.
pub fn fmu3_bytes(desc: &Fmi3Descriptor, bins: &Binaries) -> anyhow::Result<Vec<u8>> {
    let binaries: Vec<_> = bins
        .entries3()
        .into_iter()
        .map(|(tuple, ext, bytes)| (tuple, ext, bytes.to_vec()))
        .collect();
    let platforms: Vec<&str> = binaries.iter().map(|b| b.0).collect();
    fmu_entries(
        desc.model,
        desc.model_description_xml,
        binaries,
        &platforms,
        FmiVersion::V3,
    )
}

/// The zip of a model with this modelDescription and these (platform folder, extension,
/// bytes) binaries, and the reference results of its default experiment ([`reference`]),
/// which the FMU made of the other entries is run for.
fn fmu_entries(
    desc: &ModelDescriptor,
    model_description_xml: &str,
    binaries: Vec<(&str, &str, Vec<u8>)>,
    platforms: &[&str],
    version: FmiVersion,
) -> anyhow::Result<Vec<u8>> {
    let mut entries: Vec<(String, Vec<u8>, u32)> = vec![
        (
            "modelDescription.xml".into(),
            model_description_xml.as_bytes().to_vec(),
            0o644,
        ),
        (
            "resources/parameters.json".into(),
            parameters_json(desc)?.into_bytes(),
            0o644,
        ),
        (
            "documentation/index.html".into(),
            documentation_html(desc, platforms, version).into_bytes(),
            0o644,
        ),
    ];
    for (platform, ext, bytes) in binaries {
        entries.push((
            format!("binaries/{platform}/{}.{ext}", desc.model_identifier),
            bytes,
            0o755,
        ));
    }
    for (name, text) in docs::extra_files(desc) {
        entries.push((name, text.into_bytes(), 0o644));
    }
    for (name, text) in reference::files(desc, model_description_xml, version, &entries)? {
        entries.push((name, text.into_bytes(), 0o644));
    }
    zip_bytes(entries)
}

fn start_json(v: &VarInfo) -> serde_json::Value {
    match v.start {
        Some(Start::Real(x)) => serde_json::json!(x),
        Some(Start::Integer(x)) => serde_json::json!(x),
        Some(Start::Boolean(x)) => serde_json::json!(x),
        Some(Start::String(x)) => serde_json::json!(x),
        None => serde_json::Value::Null,
    }
}

/// `resources/parameters.json`: every parameter's default (start), unit and range, in
/// declaration order.
pub fn parameters_json(desc: &ModelDescriptor) -> anyhow::Result<String> {
    let params: Vec<serde_json::Value> = desc
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| {
            let mut p = serde_json::json!({
                "name": v.name,
                "value_reference": v.vr,
                "type": format!("{:?}", v.ty),
                "value": start_json(v),
                "unit": v.unit,
                "min": v.min,
                "max": v.max,
                "description": v.description,
            });
            if !v.items.is_empty() {
                let items: Vec<_> = v
                    .items
                    .iter()
                    .map(|i| serde_json::json!({"name": i.name, "value": i.value}))
                    .collect();
                p["items"] = serde_json::Value::from(items);
            }
            p
        })
        .collect();
    let doc = serde_json::json!({
        "model": desc.model_identifier,
        "guid": desc.guid,
        "parameters": params,
    });
    Ok(serde_json::to_string_pretty(&doc)? + "\n")
}
