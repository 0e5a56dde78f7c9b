//! The binaries that go into the FMUs: the linux64 cdylib and, when it can be built here, the
//! win64 DLL cross-built with Debian's mingw-w64 (`.cargo/config.toml` links it statically and
//! without a link timestamp). Both are shipped stripped of debug info; the debug info is kept
//! beside the FMUs (`<out>/debug/<file>.debug`, `objcopy --only-keep-debug`) for profilers and
//! debuggers (`gdb`: `symbol-file target/fmu/debug/libsealdrag.so.debug`).

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, bail};

/// File name of the cdylib cargo builds for linux.
pub const LIB_FILE: &str = "libsealdrag.so";
/// File name of the cdylib cargo builds for windows.
pub const DLL_FILE: &str = "sealdrag.dll";
/// The Rust target of the win64 binary.
pub const WIN64_TARGET: &str = "x86_64-pc-windows-gnu";
/// The linker of that target (Debian package gcc-mingw-w64-x86-64); its binutils strip it.
pub const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";
const MINGW_OBJCOPY: &str = "x86_64-w64-mingw32-objcopy";

/// The shipped (stripped) binaries, per FMI platform folder.
#[derive(Debug, Clone)]
pub struct Binaries {
    pub linux64: Vec<u8>,
    pub win64: Option<Vec<u8>>,
}

impl Binaries {
    /// Read, check and strip the binaries; the debug info goes to `debug_dir`.
    pub fn load(lib: &Path, win64: Option<&Path>, debug_dir: &Path) -> anyhow::Result<Self> {
        if !cfg!(all(target_os = "linux", target_arch = "x86_64")) {
            bail!("packaging runs on linux x86_64 only (it ships binaries/linux64/)");
        }
        let linux = read_checked(lib, b"\x7fELF", "an ELF shared library")?;
        let linux64 = strip(&linux, "objcopy", debug_dir, LIB_FILE)?;
        let win64 = match win64 {
            Some(dll) => {
                let bytes = read_checked(dll, b"MZ", "a PE (Windows) DLL")?;
                Some(strip(&bytes, MINGW_OBJCOPY, debug_dir, DLL_FILE)?)
            }
            None => None,
        };
        Ok(Self { linux64, win64 })
    }

    /// FMI platform folders present, in order.
    pub fn platforms(&self) -> Vec<&'static str> {
        self.entries().into_iter().map(|(p, _, _)| p).collect()
    }

    /// (platform folder, file extension, bytes) of each binary.
    pub fn entries(&self) -> Vec<(&'static str, &'static str, &[u8])> {
        let mut v = vec![("linux64", "so", self.linux64.as_slice())];
        if let Some(w) = &self.win64 {
            v.push(("win64", "dll", w.as_slice()));
        }
        v
    }
}

/// Read a binary, check its magic bytes, and check that it serves the models of this build
/// (it holds each model's GUID; the GUIDs follow the modelDescription content, so a binary
/// built before the last change of a modelDescription is refused instead of packaged).
fn read_checked(path: &Path, magic: &[u8], what: &str) -> anyhow::Result<Vec<u8>> {
    let bytes = std::fs::read(path).with_context(|| {
        format!(
            "cannot read the FMU binary {} (build it first: cargo build --release --lib)",
            path.display()
        )
    })?;
    if !bytes.starts_with(magic) {
        bail!("{} is not {what}", path.display());
    }
    for desc in crate::models::DESCRIPTORS {
        if !contains(&bytes, desc.guid.as_bytes()) {
            bail!(
                "{} does not serve {} with GUID {}: it was built from another modelDescription; rebuild it (`sealdrag package` builds both platforms)",
                path.display(),
                desc.model_identifier,
                desc.guid
            );
        }
    }
    Ok(bytes)
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    hay.windows(needle.len()).any(|w| w == needle)
}

/// Strip `bytes` with `objcopy` (GNU binutils, or mingw's for PE): the result keeps the
/// dynamic exports and drops symbols and debug info; the debug info is written to
/// `debug_dir/<name>.debug`.
fn strip(bytes: &[u8], objcopy: &str, debug_dir: &Path, name: &str) -> anyhow::Result<Vec<u8>> {
    std::fs::create_dir_all(debug_dir)
        .with_context(|| format!("cannot create {}", debug_dir.display()))?;
    let tag = format!("{}.{}", std::process::id(), name);
    let input = debug_dir.join(format!(".{tag}.in"));
    let stripped = debug_dir.join(format!(".{tag}.stripped"));
    let debug = debug_dir.join(format!("{name}.debug"));
    std::fs::write(&input, bytes).with_context(|| format!("cannot write {}", input.display()))?;
    let run = |args: &[&std::ffi::OsStr]| -> anyhow::Result<()> {
        // SOURCE_DATE_EPOCH=0: objcopy writes the time of the copy into a PE header's
        // TimeDateStamp otherwise, and the package would differ from run to run.
        let out = Command::new(objcopy)
            .args(args)
            .env("SOURCE_DATE_EPOCH", "0")
            .output()
            .with_context(|| {
                format!("cannot run {objcopy} (binutils; for win64 binutils-mingw-w64-x86-64)")
            })?;
        if !out.status.success() {
            bail!(
                "{objcopy} {args:?} failed: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        Ok(())
    };
    let result = run(&[
        "--only-keep-debug".as_ref(),
        input.as_os_str(),
        debug.as_os_str(),
    ])
    .and_then(|_| {
        run(&[
            "--strip-all".as_ref(),
            input.as_os_str(),
            stripped.as_os_str(),
        ])
    })
    .and_then(|_| {
        std::fs::read(&stripped).with_context(|| format!("cannot read {}", stripped.display()))
    });
    let _ = std::fs::remove_file(&input);
    let _ = std::fs::remove_file(&stripped);
    result
}

/// The win64 DLL of the same cargo target directory and profile as the linux cdylib `lib`
/// (`target/<profile>/[deps/]libsealdrag.so` -> `target/x86_64-pc-windows-gnu/<profile>/
/// sealdrag.dll`), if it has been built.
pub fn win64_beside(lib: &Path) -> Option<PathBuf> {
    let mut profile_dir = lib.parent()?;
    if profile_dir.file_name()? == "deps" {
        profile_dir = profile_dir.parent()?;
    }
    let profile = profile_dir.file_name()?;
    let dll = profile_dir
        .parent()?
        .join(WIN64_TARGET)
        .join(profile)
        .join(DLL_FILE);
    dll.is_file().then_some(dll)
}

/// Why the win64 DLL cannot be built here, or `None` when it can.
pub fn win64_toolchain_missing() -> Option<String> {
    let sysroot = Command::new("rustc")
        .args(["--print", "sysroot"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
    let Some(sysroot) = sysroot else {
        return Some("rustc is not on PATH".into());
    };
    if !sysroot.join("lib/rustlib").join(WIN64_TARGET).is_dir() {
        return Some(format!(
            "the Rust target {WIN64_TARGET} is not installed (rustup target add {WIN64_TARGET})"
        ));
    }
    let linker = Command::new(MINGW_GCC).arg("--version").output();
    if !linker.is_ok_and(|o| o.status.success()) {
        return Some(format!(
            "the linker {MINGW_GCC} is not on PATH (Debian: apt-get install gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64)"
        ));
    }
    None
}

/// Build the win64 DLL with cargo, in the target directory and profile of the running
/// executable (`exe_dir` = `target/<profile>`), from the sources this executable was built
/// from. `Ok(None)` (and a message saying why) when the toolchain is not installed.
pub fn build_win64(exe_dir: &Path) -> anyhow::Result<Option<PathBuf>> {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml");
    let (Some(target_dir), Some(profile)) = (
        exe_dir.parent(),
        exe_dir.file_name().and_then(|p| p.to_str()),
    ) else {
        bail!(
            "{} is not a cargo target/<profile> folder",
            exe_dir.display()
        );
    };
    if let Some(why) = win64_toolchain_missing() {
        println!("win64: NOT built, the FMUs carry linux64 only: {why}");
        return Ok(None);
    }
    if !manifest.is_file() {
        println!(
            "win64: NOT built, the FMUs carry linux64 only: the sources ({}) are not here",
            manifest.display()
        );
        return Ok(None);
    }
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args(["build", "--lib", "--target", WIN64_TARGET])
        .arg("--manifest-path")
        .arg(&manifest)
        .arg("--target-dir")
        .arg(target_dir);
    match profile {
        "debug" => {}
        "release" => {
            cmd.arg("--release");
        }
        p => {
            cmd.args(["--profile", p]);
        }
    }
    println!("win64: building {DLL_FILE} ({WIN64_TARGET}, {profile})");
    let status = cmd.status().context("cannot run cargo")?;
    if !status.success() {
        bail!("cargo build --target {WIN64_TARGET} failed ({status})");
    }
    let dll = target_dir.join(WIN64_TARGET).join(profile).join(DLL_FILE);
    if !dll.is_file() {
        bail!("cargo built no {}", dll.display());
    }
    Ok(Some(dll))
}
