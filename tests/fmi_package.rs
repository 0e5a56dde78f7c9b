//! Packaging: deterministic bytes, the required layout, contents generated from the same
//! variable table; and the cdylib exports only the fmi2 and fmi3 APIs.

use crate::common::fmus;

use std::io::Read;

use sealdrag::fmi2::import::FMI2_CS_FUNCTIONS;
use sealdrag::fmi3::FMI3_FUNCTIONS;

/// Every function the binary must export: the FMI 2.0 and the FMI 3.0 API, sorted.
fn fmi_functions() -> Vec<String> {
    let mut want: Vec<String> = FMI2_CS_FUNCTIONS
        .iter()
        .chain(FMI3_FUNCTIONS.iter())
        .map(|s| s.to_string())
        .collect();
    want.sort();
    want
}

fn entries(fmu: &[u8]) -> Vec<(String, Vec<u8>)> {
    let mut z = zip::ZipArchive::new(std::io::Cursor::new(fmu)).expect("a zip");
    (0..z.len())
        .map(|i| {
            let mut f = z.by_index(i).unwrap();
            let mut data = Vec::new();
            f.read_to_end(&mut data).unwrap();
            (f.name().unwrap().to_string(), data)
        })
        .collect()
}

#[test]
fn packaging_twice_gives_identical_bytes() {
    let lib = fmus::cdylib();
    let base = fmus::profile_dir().join("fmu-determinism-test");
    let a = sealdrag::package::package_all(&lib, &base.join("a")).unwrap();
    let b = sealdrag::package::package_all(&lib, &base.join("b")).unwrap();
    // Two FMI 2.0 and two FMI 3.0 FMUs.
    assert_eq!(a.len(), 4);
    for (pa, pb) in a.iter().zip(&b) {
        let (x, y) = (std::fs::read(pa).unwrap(), std::fs::read(pb).unwrap());
        assert!(x == y, "{} and {} differ", pa.display(), pb.display());
    }
    let _ = std::fs::remove_dir_all(base);
}

/// The FMI 2.0 platform folders the packaged FMUs must carry: linux64, win64 when the DLL of
/// this target directory and profile has been built, darwin64 when the x86_64-darwin dylib has
/// (`sealdrag package` builds them). Sorted, as the zip is.
fn expected_platforms() -> Vec<&'static str> {
    let mut p = vec!["linux64"];
    if sealdrag::package::binaries::win64_beside(&fmus::cdylib()).is_some() {
        p.push("win64");
    }
    p.extend(zig_built().iter().filter_map(|t| t.fmi2));
    p.sort();
    p
}

/// The FMI 3.0 platform tuples the packaged FMI 3.0 FMUs must carry, sorted.
fn expected_tuples() -> Vec<&'static str> {
    let mut p = vec!["x86_64-linux"];
    if sealdrag::package::binaries::win64_beside(&fmus::cdylib()).is_some() {
        p.push("x86_64-windows");
    }
    p.extend(zig_built().iter().map(|t| t.fmi3));
    p.sort();
    p
}

/// The zig cross-builds beside this test's cdylib. With SEALDRAG_REQUIRE_ZIG=1 (scripts/test.sh
/// sets it once cargo-zigbuild, zig and the Rust targets are installed) all of them must be.
fn zig_built() -> Vec<&'static sealdrag::package::binaries::ZigTarget> {
    let built: Vec<_> = sealdrag::package::binaries::zig_beside(&fmus::cdylib())
        .into_iter()
        .map(|(t, _)| t)
        .collect();
    if std::env::var("SEALDRAG_REQUIRE_ZIG").as_deref() == Ok("1") {
        let all: Vec<_> = sealdrag::package::binaries::ZIG_TARGETS
            .iter()
            .map(|t| t.rust)
            .collect();
        let have: Vec<_> = built.iter().map(|t| t.rust).collect();
        assert_eq!(
            have, all,
            "SEALDRAG_REQUIRE_ZIG=1: a zig cross-build is missing"
        );
    }
    built
}

fn source_xml(id: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/modelDescription/{id}.xml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn fmu_layout_and_contents() {
    let platforms = expected_platforms();
    for desc in sealdrag::models::DESCRIPTORS {
        let path = fmus::packaged().join(format!("{}.fmu", desc.model_identifier));
        let e = entries(&std::fs::read(&path).unwrap());
        let names: Vec<&str> = e.iter().map(|x| x.0.as_str()).collect();
        let binaries: Vec<String> = platforms
            .iter()
            .map(|p| {
                let ext = match *p {
                    "win64" => "dll",
                    "darwin64" => "dylib",
                    _ => "so",
                };
                format!("binaries/{p}/{}.{ext}", desc.model_identifier)
            })
            .collect();
        let id = desc.model_identifier;
        let ls_ref = [
            "fmi-ls-manifest.xml".to_string(),
            format!("{id}_in.csv"),
            format!("{id}_out.csv"),
        ]
        .map(|f| format!("{}/{f}", sealdrag::package::reference::LS_REF_DIR));
        let mut want = vec![
            "modelDescription.xml",
            "resources/parameters.json",
            "documentation/index.html",
            "documentation/closed_loop_example.py",
        ];
        want.extend(binaries.iter().map(String::as_str));
        want.extend(ls_ref.iter().map(String::as_str));
        want.sort();
        assert_eq!(names, want, "sorted entries");
        let get = |n: &str| &e.iter().find(|x| x.0 == n).unwrap().1;
        // modelDescription.xml is the source XML with its content GUID filled in.
        let (guid, xml) =
            sealdrag::content_guid::content_guid(&source_xml(desc.model_identifier)).unwrap();
        assert_eq!(guid, desc.guid);
        assert!(get("modelDescription.xml") == xml.as_bytes());
        // parameters.json: every parameter with its start value.
        let json: serde_json::Value =
            serde_json::from_slice(get("resources/parameters.json")).unwrap();
        let params = json["parameters"].as_array().unwrap();
        let declared: Vec<_> = desc
            .variables
            .iter()
            .filter(|v| v.causality == sealdrag::fmi2::Causality::Parameter)
            .collect();
        assert_eq!(params.len(), declared.len());
        for (p, v) in params.iter().zip(&declared) {
            assert_eq!(p["name"], v.name);
            if let Some(sealdrag::fmi2::Start::Real(x)) = v.start {
                assert_eq!(p["value"].as_f64().unwrap().to_bits(), x.to_bits());
            }
        }
        // documentation: every variable appears in the table.
        let html = String::from_utf8(get("documentation/index.html").clone()).unwrap();
        for v in desc.variables {
            assert!(
                html.contains(&format!("<code>{}</code>", v.name)),
                "{} missing",
                v.name
            );
        }
        assert!(html.contains("References"));
    }
}

#[test]
fn cdylib_exports_exactly_the_fmi2_and_fmi3_functions() {
    let lib = fmus::cdylib();
    let out = std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(&lib)
        .output()
        .expect("nm (binutils) must be installed");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let mut syms: Vec<String> = text
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2).map(str::to_string))
        .collect();
    syms.sort();
    let others: Vec<_> = syms
        .iter()
        .filter(|s| !s.starts_with("fmi2") && !s.starts_with("fmi3"))
        .collect();
    assert!(others.is_empty(), "non-FMI exports: {others:?}");
    assert_eq!(syms, fmi_functions());
}

/// The binaries of one packaged FMU: (platform, bytes).
fn shipped_binaries(fmu: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    entries(&std::fs::read(fmu).unwrap())
        .into_iter()
        .filter_map(|(n, d)| {
            let rest = n.strip_prefix("binaries/")?;
            Some((rest.split('/').next()?.to_string(), d))
        })
        .collect()
}

fn tool_output(tool: &str, args: &[&str], file: &std::path::Path) -> String {
    let out = std::process::Command::new(tool)
        .args(args)
        .arg(file)
        .output()
        .unwrap_or_else(|e| panic!("{tool} must be installed: {e}"));
    assert!(out.status.success(), "{tool} {args:?} failed");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Names in the export table printed by `objdump -p` of a PE file.
fn pe_exports(objdump_p: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in objdump_p.lines() {
        if line.contains("[Ordinal/Name Pointer] Table") {
            inside = true;
            continue;
        }
        if inside {
            let l = line.trim();
            if l.is_empty() {
                break;
            }
            // "[   0] fmi2CancelStep"
            if let Some(name) = l.split(']').nth(1) {
                out.push(name.trim().to_string());
            }
        }
    }
    out
}

/// Libraries an ELF FMU binary may need: glibc's own (every Linux with glibc ships them) and
/// libgcc_s (the unwinder, part of every gcc-based distribution's base system).
const ELF_SYSTEM_LIBS: &[&str] = &[
    "libc.so.6",
    "libm.so.6",
    "libdl.so.2",
    "libpthread.so.0",
    "librt.so.1",
    "libgcc_s.so.1",
    "ld-linux-x86-64.so.2",
    "ld-linux-aarch64.so.1",
];
/// Libraries a Mach-O FMU binary may load: libSystem (the C library, libm, pthreads of macOS),
/// and libiconv with its libcharset, all in /usr/lib of every macOS (Rust's std links libiconv;
/// zig's stub of it names libcharset).
const MACHO_SYSTEM_LIBS: &[&str] = &[
    "/usr/lib/libSystem.B.dylib",
    "/usr/lib/libiconv.2.dylib",
    "/usr/lib/libcharset.1.dylib",
];

/// Exports a darwin dylib has beyond the FMI functions: the Mach-O header and DSO handle the
/// linker defines, Rust's unwinding personality and std's empty-panic payload. zig's linker
/// cannot hide them (it ignores rustc's exported-symbols list); none is an FMI name a host
/// could pick up by mistake.
const MACHO_EXTRA_EXPORTS: &[&str] = &["_mh_dylib_header", "__dso_handle", "rust_eh_personality"];
/// The mangled name of std's empty-panic payload ends so (its crate hash varies by target).
const MACHO_EMPTY_PANIC_SUFFIX: &str = "3std9panicking11EMPTY_PANIC";

/// (exported FMI-visible symbols, needed libraries, section headers) of one shipped binary,
/// read with the LLVM tools, which read every target's ELF and Mach-O; PE with mingw's objdump.
fn binary_tables(platform: &str, file: &std::path::Path) -> (Vec<String>, Vec<String>, String) {
    let words = |text: String, col: usize| -> Vec<String> {
        text.lines()
            .filter_map(|l| l.split_whitespace().nth(col).map(str::to_string))
            .collect()
    };
    if platform == "win64" || platform == "x86_64-windows" {
        let p = tool_output("x86_64-w64-mingw32-objdump", &["-p"], file);
        let dlls = p
            .lines()
            .filter_map(|l| l.trim().strip_prefix("DLL Name: ").map(str::to_string))
            .collect();
        let h = tool_output("x86_64-w64-mingw32-objdump", &["-h"], file);
        return (pe_exports(&p), dlls, h);
    }
    let h = tool_output("llvm-objdump", &["-h"], file);
    if platform.contains("darwin") {
        // The exports trie is what dyld resolves symbols from; Mach-O prefixes C names with `_`.
        let trie = tool_output("llvm-objdump", &["--macho", "--exports-trie"], file);
        let syms = trie
            .lines()
            .filter(|l| l.starts_with("0x"))
            .filter_map(|l| l.split_whitespace().nth(1))
            .map(|s| s.strip_prefix('_').unwrap_or(s).to_string())
            .filter(|s| !MACHO_EXTRA_EXPORTS.contains(&s.as_str()))
            .filter(|s| !s.starts_with("_R") || !s.ends_with(MACHO_EMPTY_PANIC_SUFFIX))
            .collect();
        // The dylib's own install name (LC_ID_DYLIB) is relocatable, not a build path.
        let id = tool_output("llvm-objdump", &["--macho", "--dylib-id"], file);
        let id = id.lines().last().unwrap_or("").trim().to_string();
        assert_eq!(id, "@rpath/libsealdrag.dylib", "{platform}: install name");
        // `--dylibs-used` lists LC_ID_DYLIB too, after the file name line.
        let used = tool_output("llvm-objdump", &["--macho", "--dylibs-used"], file);
        let libs = words(used, 0)
            .into_iter()
            .skip(1)
            .filter(|l| *l != id)
            .collect();
        return (syms, libs, h);
    }
    let nm = tool_output("llvm-nm", &["-D", "--defined-only"], file);
    let needed = tool_output("llvm-readobj", &["--needed-libs"], file);
    let libs = needed
        .lines()
        .map(str::trim)
        .filter(|l| l.ends_with(|c: char| c.is_ascii_digit()) && l.starts_with("l"))
        .map(str::to_string)
        .collect();
    (words(nm, 2), libs, h)
}

/// Every binary of both FMI versions' FMUs, read without the target OS: it exports exactly the
/// FMI 2.0 and FMI 3.0 functions, needs no library outside the OS ([`ELF_SYSTEM_LIBS`],
/// [`MACHO_SYSTEM_LIBS`]; the win64 imports are checked in python_tests/test_win64.py), and
/// carries no debug info.
#[test]
fn shipped_binaries_export_only_fmi_need_only_the_os_and_carry_no_debug_info() {
    let want = fmi_functions();
    let dir = fmus::profile_dir().join("fmu-binaries-test");
    std::fs::create_dir_all(&dir).unwrap();
    let fmu3 = fmus::packaged()
        .join(sealdrag::package::FMI3_DIR)
        .join("SealDrag.fmu");
    for (fmu, expected) in [
        (fmus::seal_fmu(), expected_platforms()),
        (fmu3, expected_tuples()),
    ] {
        let bins = shipped_binaries(&fmu);
        let platforms: Vec<&str> = bins.iter().map(|b| b.0.as_str()).collect();
        assert_eq!(platforms, expected, "{}", fmu.display());
        for (platform, bytes) in &bins {
            let file = dir.join(platform);
            std::fs::write(&file, bytes).unwrap();
            let (mut syms, libs, sections) = binary_tables(platform, &file);
            syms.sort();
            assert_eq!(syms, want, "{platform}: exports");
            let allowed = if platform.contains("darwin") {
                MACHO_SYSTEM_LIBS
            } else {
                ELF_SYSTEM_LIBS
            };
            if !platform.contains("win") {
                assert!(!libs.is_empty(), "{platform}: no needed libraries read");
                let beyond: Vec<_> = libs
                    .iter()
                    .filter(|l| !allowed.contains(&l.as_str()))
                    .collect();
                assert!(
                    beyond.is_empty(),
                    "{platform}: needs {beyond:?} beyond the OS"
                );
            }
            assert!(
                !sections.contains(".debug_") && !sections.contains("__debug_"),
                "{platform}: debug sections shipped:\n{sections}"
            );
            println!("{platform}: {} FMI exports; needs {libs:?}", syms.len());
        }
    }
    // The debug info is kept beside the FMUs.
    let debug = fmus::packaged().join("debug");
    let kept = tool_output("objdump", &["-h"], &debug.join("libsealdrag.so.debug"));
    assert!(kept.contains(".debug_info"), "{kept}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn guid_follows_the_model_description_content() {
    use sealdrag::content_guid::{GUID_PLACEHOLDER, content_guid};
    let mut guids = Vec::new();
    for desc in sealdrag::models::DESCRIPTORS {
        let src = source_xml(desc.model_identifier);
        let (guid, xml) = content_guid(&src).unwrap();
        // The GUID compiled into the binary is that of the current source.
        assert_eq!(guid, desc.guid);
        assert!(xml.contains(&format!("guid=\"{guid}\"")));
        assert!(!xml.contains(GUID_PLACEHOLDER));
        // An RFC 9562 version-8 UUID in braces.
        let b = guid.as_bytes();
        assert_eq!((b.len(), b[0], b[37]), (38, b'{', b'}'), "{guid}");
        assert_eq!(b[15], b'8', "{guid}: version 8");
        assert!(b"89ab".contains(&b[20]), "{guid}: variant");
        // Unchanged content keeps it, also checked out with CRLF line ends.
        assert_eq!(content_guid(&src).unwrap().0, guid);
        assert_eq!(content_guid(&src.replace('\n', "\r\n")).unwrap().0, guid);
        // Any change of a variable changes it.
        let first = desc.variables[0].name;
        let renamed = src.replacen(
            &format!("name=\"{first}\""),
            &format!("name=\"{first}_x\""),
            1,
        );
        assert_ne!(renamed, src);
        assert_ne!(content_guid(&renamed).unwrap().0, guid);
        let widened = src.replacen("max=\"", "max=\"1", 1);
        assert_ne!(content_guid(&widened).unwrap().0, guid);
        // No placeholder, or two, is refused.
        assert!(content_guid(&src.replace(GUID_PLACEHOLDER, "guid=\"{x}\"")).is_err());
        assert!(content_guid(&format!("{src}<!-- {GUID_PLACEHOLDER} -->")).is_err());
        guids.push(guid);
    }
    assert_ne!(guids[0], guids[1]);
}

/// One version: the crate's, which CHANGELOG.md's newest entry, each FMU's modelDescription
/// and the Python package carry too (CHANGELOG.md says so; a release bumps them together).
#[test]
fn every_version_is_the_crates() {
    let root = env!("CARGO_MANIFEST_DIR");
    let v = env!("CARGO_PKG_VERSION");
    let read = |p: &str| std::fs::read_to_string(format!("{root}/{p}")).unwrap();
    for xml in ["SealDrag.xml", "BrakeHydraulics.xml"] {
        let text = read(&format!("modelDescription/{xml}"));
        assert!(
            text.contains(&format!("version=\"{v}\"")),
            "{xml}: not version {v}"
        );
    }
    for toml in ["python/Cargo.toml", "python/pyproject.toml"] {
        assert!(
            read(toml).contains(&format!("version = \"{v}\"")),
            "{toml}: not {v}"
        );
    }
    let changelog = read("CHANGELOG.md");
    let newest = changelog
        .lines()
        .find(|l| l.starts_with("## "))
        .expect("a version heading");
    assert!(
        newest.starts_with(&format!("## {v} ")),
        "CHANGELOG.md's newest: {newest}"
    );
}
