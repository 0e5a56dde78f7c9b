//! `SEALDRAG_TRACE`: the solver's trace on stderr, in builds with the `trace` feature only.

/// Without the `trace` feature (the default, and the FMUs' build) there is no trace: stderr is
/// past the host's FMI logger, and the solver has no instance to log through.
#[cfg(not(feature = "trace"))]
pub(super) fn trace_level() -> u8 {
    0
}

/// `SEALDRAG_TRACE` (unset: 0, "2": 2, anything else: 1), read once per process: a getenv
/// per solve is a measurable part of a sliding step.
#[cfg(feature = "trace")]
pub(super) fn trace_level() -> u8 {
    static LEVEL: std::sync::OnceLock<u8> = std::sync::OnceLock::new();
    *LEVEL.get_or_init(|| match std::env::var("SEALDRAG_TRACE") {
        Err(_) => 0,
        Ok(v) if v == "2" => 2,
        Ok(_) => 1,
    })
}

pub(super) fn trace(msg: impl FnOnce() -> String) {
    if trace_level() > 0 {
        eprintln!("{}", msg());
    }
}
