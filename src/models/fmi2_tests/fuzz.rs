//! The fuzz drivers on their committed corpus, and the random call sequences of
//! [`crate::fmi2::tests::oracle`] on both models.

use crate::fmi2::tests::oracle::{self, Subject};
use crate::models::fuzz::{fmi_sequence, fmi3_state_blob, set_inputs, state_blob};
use crate::models::{brake_hydraulics, seal_drag};

/// The committed corpus of every fuzz target runs clean (no nightly needed).
#[test]
fn committed_fuzz_corpus_replays() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds");
    type Target = fn(&[u8]);
    let targets: [(&str, Target); 4] = [
        ("fmi_sequence", fmi_sequence),
        ("state_blob", state_blob),
        ("set_inputs", set_inputs),
        ("fmi3_state_blob", fmi3_state_blob),
    ];
    for (name, f) in targets {
        let dir = root.join(name);
        let mut n = 0;
        for e in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let p = e.unwrap().path();
            f(&std::fs::read(&p).unwrap());
            n += 1;
        }
        assert!(n > 0, "{}: empty corpus", dir.display());
    }
}

/// The drivers on a few hand-made inputs (what the corpus started from).
#[test]
fn drivers_run_on_simple_inputs() {
    for d in [
        &b""[..],
        b"\x00\x01\x02\x03\x03\x03",
        b"\x01\x01\x02\x03\x04\x07\x0a",
    ] {
        fmi_sequence(d);
        set_inputs(d);
    }
    state_blob(b"\x02\x00\x05\x00\x00\x00\x01");
    state_blob(b"\x01\x00{}");
    state_blob(b"\x00\x01garbage");
    state_blob(b"\x03\x00\x05\x00\x00\x00\x00");
    state_blob(b"\x03\x01\x07\x00\x00\x00\x03\x09");
    for d in [
        &b""[..],
        b"\x00\x01garbage",
        b"\x01\x00{}",
        b"\x02\x00\x05\x00\x00\x00\x01",
        b"\x02\x01\x00\x00\x00\x00\x00",
        b"\x03\x00\x05\x00\x00\x00\x00\x03\x01\x02\x00\x01\x00\x00",
    ] {
        fmi3_state_blob(d);
    }
}

/// Both models; SealDrag on a grid of at most 8 x 4 so that thousands of steps stay cheap.
static SUBJECTS: &[Subject] = &[
    Subject {
        desc: &seal_drag::DESCRIPTOR,
        coarse: &[("grid_nx", 1..=8), ("grid_ny", 2..=4)],
    },
    Subject {
        desc: &brake_hydraulics::DESCRIPTOR,
        coarse: &[],
    },
];

/// Thousands of seeded random call sequences on both models follow the FMI 2.0 state
/// machine (see [`oracle::random_call_sequences`]). Warnings come from SealDrag's
/// temperature outside the range of its E(T) law.
#[test]
fn random_call_sequences_follow_the_state_machine() {
    oracle::random_call_sequences(SUBJECTS);
}
