//! The FMI 2.0 Co-Simulation C ABI: with [`crate::fmi3`], the only FFI and `unsafe` code in the crate.
//!
//! - [`types`]: the C types, written by hand (`libc`), no bindgen.
//! - [`model`]: the variable table and the [`Model`] trait every FMU model implements.
//! - `instance`: one instance: state machine (spec §4.2.4), checks, logging, FMU states.
//! - [`exports`]: the 34 exported `fmi2*` functions.
//! - [`blob`]: the checked byte format of a serialized FMU state (header, CRC-32, payload).
//! - [`logger`]: a host's logger written in Rust (the importer's, the tests').
//! - [`import`]: a small safe importer (dlopen) for our own co-simulation master.
//! - `host` and `drive` (tests and feature `fuzzing`): a safe in-process host and the fuzz
//!   drivers built on it.
//!
//! The layer names no model: `export_fmi2!(list)` (invoked in lib.rs with the crate's model
//! list) exports `fmi2Instantiate`, which picks the model by GUID from that list; one cdylib
//! serves every FMU. Instances share nothing mutable. The layer's tests (`tests/`) run it on
//! test models of their own; the tests of the crate's models through it are in
//! `crate::models`.

pub mod blob;
#[cfg(any(test, feature = "fuzzing"))]
pub mod drive;
pub mod exports;
#[cfg(any(test, feature = "fuzzing"))]
pub mod host;
pub mod import;
pub(crate) mod instance;
pub mod logger;
pub mod model;
pub mod types;

#[cfg(test)]
pub(crate) mod tests;

pub use model::{
    Causality, Diagnostics, EnumItem, FmuModel, Initial, Level, Model, ModelDescriptor, ModelError,
    Start, VarInfo, VarType, Variability,
};
