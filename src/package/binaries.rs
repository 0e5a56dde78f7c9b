//! The binaries that go into the FMUs: the linux64 cdylib and, when they can be built here, the
//! win64 DLL cross-built with Debian's mingw-w64 (`.cargo/config.toml` links it statically and
//! without a link timestamp) and the [`ZIG_TARGETS`] (aarch64-linux, x86_64-darwin,
//! aarch64-darwin) cross-built with cargo-zigbuild. All are shipped stripped of debug info; the
//! ELF and PE debug info is kept beside the FMUs (`<out>/debug/<file>.debug`,
//! `objcopy --only-keep-debug`) for profilers and debuggers (`gdb`:
//! `symbol-file target/fmu/debug/libsealdrag.so.debug`); a Mach-O dylib carries none (rustc
//! leaves the DWARF of a darwin build in its object files), only its symbol table is stripped.
//!
//! Why zig for the aarch64 and darwin targets: one linker (`zig cc`, from the `ziglang` Python
//! package) serves all three, with the glibc and libSystem stubs it ships; no macOS SDK and no
//! per-target gcc are needed, because the cdylib links only libc/libm (linux) and
//! libSystem (darwin).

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

/// A platform cross-built with cargo-zigbuild: its Rust target, its FMI 2.0 platform folder
/// (FMI 2.0 §2.4 names only win32/win64/linux32/linux64/darwin32/darwin64: aarch64 has none),
/// its FMI 3.0 platform tuple (FMI 3.0 §2.5.1.1), and the file cargo builds.
#[derive(Debug)]
pub struct ZigTarget {
    pub rust: &'static str,
    pub fmi2: Option<&'static str>,
    pub fmi3: &'static str,
    pub file: &'static str,
    pub ext: &'static str,
}

/// The platforms cross-built with cargo-zigbuild.
pub const ZIG_TARGETS: [ZigTarget; 3] = [
    ZigTarget {
        rust: "aarch64-unknown-linux-gnu",
        fmi2: None,
        fmi3: "aarch64-linux",
        file: LIB_FILE,
        ext: "so",
    },
    ZigTarget {
        rust: "x86_64-apple-darwin",
        fmi2: Some("darwin64"),
        fmi3: "x86_64-darwin",
        file: DYLIB_FILE,
        ext: "dylib",
    },
    ZigTarget {
        rust: "aarch64-apple-darwin",
        fmi2: None,
        fmi3: "aarch64-darwin",
        file: DYLIB_FILE,
        ext: "dylib",
    },
];

/// File name of the cdylib cargo builds for darwin.
pub const DYLIB_FILE: &str = "libsealdrag.dylib";
/// The cargo subcommand of the zig cross-builds (Python package cargo-zigbuild).
pub const CARGO_ZIGBUILD: &str = "cargo-zigbuild";

/// The shipped (stripped) binaries, per platform.
#[derive(Debug, Clone)]
pub struct Binaries {
    pub linux64: Vec<u8>,
    pub win64: Option<Vec<u8>>,
    /// The [`ZIG_TARGETS`] that were built, in that order.
    pub zig: Vec<(&'static ZigTarget, Vec<u8>)>,
}

impl Binaries {
    /// Read, check and strip the binaries (`zig`: the built [`ZIG_TARGETS`] and their files);
    /// the debug info goes to `debug_dir`.
    pub fn load(
        lib: &Path,
        win64: Option<&Path>,
        zig: &[(&'static ZigTarget, PathBuf)],
        debug_dir: &Path,
    ) -> anyhow::Result<Self> {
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
        let mut built = Vec::new();
        for (t, path) in zig {
            let (magic, what) = match t.ext {
                "dylib" => (&b"\xcf\xfa\xed\xfe"[..], "a 64-bit Mach-O dylib"),
                _ => (&b"\x7fELF"[..], "an ELF shared library"),
            };
            let bytes = read_checked(path, magic, what)?;
            let name = format!("{}-{}", t.rust, t.file);
            let stripped = if t.ext == "dylib" {
                strip_macho(&bytes, debug_dir, &name)?
            } else {
                strip(&bytes, LLVM_OBJCOPY, debug_dir, &name)?
            };
            built.push((*t, stripped));
        }
        Ok(Self {
            linux64,
            win64,
            zig: built,
        })
    }

    /// FMI 2.0 platform folders present, in order.
    pub fn platforms(&self) -> Vec<&'static str> {
        self.entries().into_iter().map(|(p, _, _)| p).collect()
    }

    /// (FMI 2.0 platform folder, file extension, bytes) of each binary FMI 2.0 has a name for.
    pub fn entries(&self) -> Vec<(&'static str, &'static str, &[u8])> {
        let mut v = vec![("linux64", "so", self.linux64.as_slice())];
        if let Some(w) = &self.win64 {
            v.push(("win64", "dll", w.as_slice()));
        }
        for (t, bytes) in &self.zig {
            if let Some(folder) = t.fmi2 {
                v.push((folder, t.ext, bytes.as_slice()));
            }
        }
        v
    }

    /// (FMI 3.0 platform tuple, file extension, bytes) of every binary.
    pub fn entries3(&self) -> Vec<(&'static str, &'static str, &[u8])> {
        let mut v = vec![("x86_64-linux", "so", self.linux64.as_slice())];
        if let Some(w) = &self.win64 {
            v.push(("x86_64-windows", "dll", w.as_slice()));
        }
        for (t, bytes) in &self.zig {
            v.push((t.fmi3, t.ext, bytes.as_slice()));
        }
        v
    }
}

/// LLVM's objcopy, which reads every target's ELF (GNU objcopy of the host reads x86 only).
const LLVM_OBJCOPY: &str = "llvm-objcopy";
/// LLVM's strip, for Mach-O.
const LLVM_STRIP: &str = "llvm-strip";

/// Strip a Mach-O dylib's local symbols (`llvm-strip -x`): the exported FMI functions stay.
/// No debug file: a darwin cdylib holds no DWARF.
fn strip_macho(bytes: &[u8], debug_dir: &Path, name: &str) -> anyhow::Result<Vec<u8>> {
    std::fs::create_dir_all(debug_dir)
        .with_context(|| format!("cannot create {}", debug_dir.display()))?;
    let file = debug_dir.join(format!(".{}.{name}", std::process::id()));
    std::fs::write(&file, bytes).with_context(|| format!("cannot write {}", file.display()))?;
    let out = Command::new(LLVM_STRIP)
        .arg("-x")
        .arg(&file)
        .output()
        .with_context(|| format!("cannot run {LLVM_STRIP} (Debian package llvm)"));
    let result = out.and_then(|o| {
        if !o.status.success() {
            bail!(
                "{LLVM_STRIP} -x failed: {}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
        std::fs::read(&file).with_context(|| format!("cannot read {}", file.display()))
    });
    let _ = std::fs::remove_file(&file);
    result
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
/// `debug_dir/<name>.debug`, through a temporary name and a rename: a command that packages
/// beside another (`ensure_packaged` in two runs at once) or a reader never sees half a file.
fn strip(bytes: &[u8], objcopy: &str, debug_dir: &Path, name: &str) -> anyhow::Result<Vec<u8>> {
    std::fs::create_dir_all(debug_dir)
        .with_context(|| format!("cannot create {}", debug_dir.display()))?;
    let tag = format!("{}.{}", std::process::id(), name);
    let input = debug_dir.join(format!(".{tag}.in"));
    let stripped = debug_dir.join(format!(".{tag}.stripped"));
    let debug_tmp = debug_dir.join(format!(".{tag}.debug"));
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
        debug_tmp.as_os_str(),
    ])
    .and_then(|_| {
        std::fs::rename(&debug_tmp, &debug)
            .with_context(|| format!("cannot write {}", debug.display()))
    })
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
    let _ = std::fs::remove_file(&debug_tmp);
    result
}

/// The win64 DLL of the same cargo target directory and profile as the linux cdylib `lib`
/// (`target/<profile>/[deps/]libsealdrag.so` -> `target/x86_64-pc-windows-gnu/<profile>/
/// sealdrag.dll`), if it has been built.
pub fn win64_beside(lib: &Path) -> Option<PathBuf> {
    cross_beside(lib, WIN64_TARGET, DLL_FILE)
}

/// The [`ZIG_TARGETS`] built in the same cargo target directory and profile as `lib`, with
/// their files.
pub fn zig_beside(lib: &Path) -> Vec<(&'static ZigTarget, PathBuf)> {
    ZIG_TARGETS
        .iter()
        .filter_map(|t| cross_beside(lib, t.rust, t.file).map(|p| (t, p)))
        .collect()
}

/// `target/<rust target>/<profile>/<file>` for the cdylib `lib` = `target/<profile>/[deps/]..`,
/// if it exists.
fn cross_beside(lib: &Path, rust_target: &str, file: &str) -> Option<PathBuf> {
    let mut profile_dir = lib.parent()?;
    if profile_dir.file_name()? == "deps" {
        profile_dir = profile_dir.parent()?;
    }
    let profile = profile_dir.file_name()?;
    let built = profile_dir
        .parent()?
        .join(rust_target)
        .join(profile)
        .join(file);
    built.is_file().then_some(built)
}

/// The sysroot of the active Rust toolchain, if rustc runs.
fn rust_sysroot() -> Option<PathBuf> {
    Command::new("rustc")
        .args(["--print", "sysroot"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()))
}

/// Why the Rust standard library of `target` is missing, or `None` when it is installed.
fn rust_target_missing(target: &str) -> Option<String> {
    let Some(sysroot) = rust_sysroot() else {
        return Some("rustc is not on PATH".into());
    };
    (!sysroot.join("lib/rustlib").join(target).is_dir())
        .then(|| format!("the Rust target {target} is not installed (rustup target add {target})"))
}

fn runs(program: &str, args: &[&str]) -> bool {
    Command::new(program)
        .args(args)
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Why the win64 DLL cannot be built here, or `None` when it can.
pub fn win64_toolchain_missing() -> Option<String> {
    if let Some(why) = rust_target_missing(WIN64_TARGET) {
        return Some(why);
    }
    if !runs(MINGW_GCC, &["--version"]) {
        return Some(format!(
            "the linker {MINGW_GCC} is not on PATH (Debian: apt-get install gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64)"
        ));
    }
    None
}

/// Why `target` cannot be cross-built with cargo-zigbuild here, or `None` when it can: the
/// Rust target, `cargo-zigbuild` on PATH, zig where cargo-zigbuild looks for it (`zig` on PATH,
/// or the `ziglang` Python package of `python3` on PATH), and the LLVM binutils that strip it.
pub fn zig_toolchain_missing(target: &ZigTarget) -> Option<String> {
    if let Some(why) = rust_target_missing(target.rust) {
        return Some(why);
    }
    if !runs(CARGO_ZIGBUILD, &["--version"]) {
        return Some(format!(
            "{CARGO_ZIGBUILD} is not on PATH (pip install cargo-zigbuild ziglang)"
        ));
    }
    if !runs("zig", &["version"]) && !runs("python3", &["-m", "ziglang", "version"]) {
        return Some(
            "zig is neither on PATH nor a Python module of python3 (pip install ziglang)".into(),
        );
    }
    let strip = if target.ext == "dylib" {
        LLVM_STRIP
    } else {
        LLVM_OBJCOPY
    };
    if !runs(strip, &["--version"]) {
        return Some(format!(
            "{strip} is not on PATH (Debian: apt-get install llvm)"
        ));
    }
    None
}

/// Build the win64 DLL with cargo, in the target directory and profile of the running
/// executable (`exe_dir` = `target/<profile>`), from the sources this executable was built
/// from. `Ok(None)` (and a message saying why) when the toolchain is not installed.
pub fn build_win64(exe_dir: &Path) -> anyhow::Result<Option<PathBuf>> {
    if let Some(why) = win64_toolchain_missing() {
        println!("win64: NOT built, the FMUs carry no win64 binary: {why}");
        return Ok(None);
    }
    cargo_build(exe_dir, "build", WIN64_TARGET, DLL_FILE)
}

/// Build every [`ZIG_TARGETS`] platform whose toolchain is here (saying why for the others),
/// like [`build_win64`]; returns the built ones.
pub fn build_zig(exe_dir: &Path) -> anyhow::Result<Vec<(&'static ZigTarget, PathBuf)>> {
    let mut built = Vec::new();
    for t in &ZIG_TARGETS {
        if let Some(why) = zig_toolchain_missing(t) {
            println!(
                "{}: NOT built, the FMUs carry no {} binary: {why}",
                t.fmi3, t.fmi3
            );
            continue;
        }
        if let Some(path) = cargo_build(exe_dir, "zigbuild", t.rust, t.file)? {
            built.push((t, path));
        }
    }
    Ok(built)
}

/// `cargo <subcommand> --lib --target <target>` in the target directory and profile of
/// `exe_dir`; the built `<file>`. `Ok(None)` when the sources are not here.
fn cargo_build(
    exe_dir: &Path,
    subcommand: &str,
    target: &str,
    file: &str,
) -> anyhow::Result<Option<PathBuf>> {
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
    if !manifest.is_file() {
        println!(
            "{target}: NOT built: the sources ({}) are not here",
            manifest.display()
        );
        return Ok(None);
    }
    let mut cmd = if target.ends_with("-apple-darwin") {
        // zig's Mach-O linker ignores the exported-symbols list rustc passes, so a plain build
        // exports every Rust symbol. Built as a cdylib alone (no rlib, whose Rust symbols must
        // stay public) with fat LTO, the non-FMI symbols get internal linkage before the link.
        let p = profile.to_uppercase().replace('-', "_");
        let mut c = Command::new(CARGO_ZIGBUILD);
        c.env(format!("CARGO_PROFILE_{p}_LTO"), "fat")
            .env(format!("CARGO_PROFILE_{p}_CODEGEN_UNITS"), "1")
            .args([
                "rustc",
                "--lib",
                "--crate-type",
                "cdylib",
                "--target",
                target,
            ]);
        c
    } else {
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let mut c = Command::new(cargo);
        c.args([subcommand, "--lib", "--target", target]);
        c
    };
    // No default features: the FMU binary needs none of them (the Parquet history writer is
    // the command's), and each cross build would compile them for its target.
    cmd.arg("--manifest-path")
        .arg(&manifest)
        .arg("--target-dir")
        .arg(target_dir)
        .arg("--no-default-features");
    match profile {
        "debug" => {}
        "release" => {
            cmd.arg("--release");
        }
        p => {
            cmd.args(["--profile", p]);
        }
    }
    println!("{target}: building {file} (cargo {subcommand}, {profile})");
    let status = cmd.status().context("cannot run cargo")?;
    if !status.success() {
        bail!("cargo {subcommand} --target {target} failed ({status})");
    }
    let built = target_dir.join(target).join(profile).join(file);
    if !built.is_file() {
        bail!("cargo built no {}", built.display());
    }
    Ok(Some(built))
}
