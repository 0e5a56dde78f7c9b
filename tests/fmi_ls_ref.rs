//! The FMI-LS-REF files of the four packaged FMUs (issue 24): the manifest
//! `extra/org.fmi-standard.fmi-ls-ref/fmi-ls-manifest.xml` is what the layered standard's
//! schema (modelica/fmi-ls-ref, `schema/fmi3LayeredStandardReferenceManifest.xsd`,
//! 1.0.0-alpha.1) asks for, and it names files that are in the zip: an input table of the
//! model's inputs and a result of its outputs over the modelDescription's default experiment.
//! That fmpy reproduces the result from the input: python_tests/test_reference_results.py.

use crate::common::fmus;

use std::collections::BTreeMap;
use std::io::Read;

use sealdrag::package::reference::{LS_REF_DIR, default_experiment};

const NS: &str = "http://fmi-standard.org/fmi-ls-manifest";
/// The schema fixes this description of the layered standard.
const FIXED_DESCRIPTION: &str =
    "Layered Standard providing information on related files included in an FMU.";

fn zip_entries(path: &std::path::Path) -> BTreeMap<String, Vec<u8>> {
    let bytes = std::fs::read(path).unwrap();
    let mut z = zip::ZipArchive::new(std::io::Cursor::new(bytes)).expect("a zip");
    (0..z.len())
        .map(|i| {
            let mut f = z.by_index(i).unwrap();
            let mut data = Vec::new();
            f.read_to_end(&mut data).unwrap();
            (f.name().unwrap().to_string(), data)
        })
        .collect()
}

/// The `role` values the schema's pattern allows.
fn role_allowed(role: &str) -> bool {
    const PLAIN: [&str; 16] = [
        "document",
        "requirement",
        "specification",
        "model",
        "parameter",
        "system",
        "testcase",
        "experiment",
        "result",
        "method",
        "rationale",
        "report",
        "request",
        "delivery",
        "configuration",
        "meta-data",
    ];
    PLAIN.contains(&role)
        || ["signature", "other", "serialized-state"].contains(&role)
        || role.starts_with("serialized-state/")
        || ["smoke-test", "validation", "uncertainty-analysis"]
            .iter()
            .any(|s| role == format!("experiment/{s}"))
}

/// Header and rows of a CSV of numbers; every row as long as the header.
fn csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            let r: Vec<f64> = l
                .split(',')
                .map(|x| x.parse().unwrap_or_else(|_| panic!("not a number: {x}")))
                .collect();
            assert_eq!(r.len(), header.len(), "row {l}");
            r
        })
        .collect();
    (header, rows)
}

/// (FMU path, modelDescription variables of that model) of the four FMUs.
fn fmus() -> Vec<(std::path::PathBuf, &'static sealdrag::fmi2::ModelDescriptor)> {
    let dir = fmus::packaged();
    sealdrag::models::DESCRIPTORS
        .iter()
        .flat_map(|d| {
            let f = format!("{}.fmu", d.model_identifier);
            [(dir.join(&f), *d), (dir.join("fmi3").join(&f), *d)]
        })
        .collect()
}

#[test]
fn manifest_is_well_formed_and_names_files_in_the_zip() {
    for (path, desc) in fmus() {
        let e = zip_entries(&path);
        let at = |n: &str| format!("{}: {n}", path.display());
        let manifest = e
            .get(&format!("{LS_REF_DIR}/fmi-ls-manifest.xml"))
            .unwrap_or_else(|| panic!("{}", at("no manifest")));
        let text = std::str::from_utf8(manifest).unwrap();
        let doc = roxmltree::Document::parse(text).unwrap();
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "fmiReferences", "{}", at("root"));
        assert_eq!(root.tag_name().namespace(), None);
        assert_eq!(
            root.attribute((NS, "fmi-ls-name")),
            Some("org.fmi-standard.fmi-ls-ref")
        );
        assert_eq!(
            root.attribute((NS, "fmi-ls-version")),
            Some("1.0.0-alpha.1")
        );
        assert_eq!(
            root.attribute((NS, "fmi-ls-description")),
            Some(FIXED_DESCRIPTION)
        );
        let mut roles = BTreeMap::new();
        for r in root.children().filter(|n| n.is_element()) {
            assert_eq!(r.tag_name().name(), "Related", "{}", at("only Related"));
            let role = r.attribute("role").expect("role is required");
            assert!(role_allowed(role), "{}", at(&format!("role {role}")));
            assert_eq!(r.attribute("type"), Some("text/csv"));
            assert!(!r.attribute("description").unwrap_or("").is_empty());
            let source = r.attribute("source").expect("source is required");
            // relative to the manifest's folder, inside it
            assert!(!source.contains("..") && !source.contains(':') && !source.starts_with('/'));
            let file = format!("{LS_REF_DIR}/{source}");
            let bytes = e
                .get(&file)
                .unwrap_or_else(|| panic!("{}", at(&format!("{file} not in the zip"))));
            roles.insert(role.to_string(), String::from_utf8(bytes.clone()).unwrap());
        }
        assert_eq!(
            roles.keys().collect::<Vec<_>>(),
            ["result", "testcase"],
            "{}",
            at("one input, one result")
        );
        let md = std::str::from_utf8(&e["modelDescription.xml"]).unwrap();
        let (start, stop, _) = default_experiment(md).unwrap();
        let is = |name: &str, c: sealdrag::fmi2::Causality| {
            desc.by_name(name).is_some_and(|v| v.causality == c)
        };
        for (role, causality) in [
            ("testcase", sealdrag::fmi2::Causality::Input),
            ("result", sealdrag::fmi2::Causality::Output),
        ] {
            let (header, rows) = csv(&roles[role]);
            assert_eq!(header[0], "time");
            for n in &header[1..] {
                assert!(is(n, causality), "{}", at(&format!("{role} column {n}")));
            }
            let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
            assert_eq!(t.first(), Some(&start), "{}", at(role));
            assert!((t.last().unwrap() - stop).abs() < 1e-9, "{}", at(role));
            assert!(t.windows(2).all(|w| w[1] >= w[0]), "{}", at("time order"));
        }
    }
}

/// The FMI 2.0 and the FMI 3.0 FMU of a model ship the same input and, run by our two
/// importers on the one library behind both APIs, results equal to 1e-12 of each output's
/// range (the closed-loop tolerance of issue 24).
#[test]
fn both_versions_ship_the_same_experiment() {
    let all = fmus();
    for pair in all.chunks(2) {
        let id = pair[0].1.model_identifier;
        let (e2, e3) = (zip_entries(&pair[0].0), zip_entries(&pair[1].0));
        let f = |n: &str| format!("{LS_REF_DIR}/{id}_{n}.csv");
        assert!(e2[&f("in")] == e3[&f("in")], "{id}: inputs differ");
        let (h2, r2) = csv(std::str::from_utf8(&e2[&f("out")]).unwrap());
        let (h3, r3) = csv(std::str::from_utf8(&e3[&f("out")]).unwrap());
        assert_eq!(h2, h3);
        assert_eq!(r2.len(), r3.len());
        for c in 1..h2.len() {
            let col = |r: &[Vec<f64>]| r.iter().map(|x| x[c]).collect::<Vec<f64>>();
            let (a, b) = (col(&r2), col(&r3));
            let span = a.iter().cloned().fold(f64::MIN, f64::max)
                - a.iter().cloned().fold(f64::MAX, f64::min);
            let d = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(d <= 1e-12 * span, "{id} {}: {d} of range {span}", h2[c]);
        }
    }
}
