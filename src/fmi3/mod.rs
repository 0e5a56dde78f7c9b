//! The FMI 3.0 Co-Simulation C ABI: with [`crate::fmi2`], the only FFI and `unsafe` code.
//!
//! - [`types`]: the C types, by hand from the standard's headers.
//! - [`exports`]: the exported `fmi3*` functions (common and Co-Simulation).
//! - [`import`]: a small importer (dlopen) of our FMI 3.0 FMUs, for our master and tests.
//! - `drive` (tests and feature `fuzzing`): the state-blob fuzz driver on the `fmi3*`
//!   entry points, with a safe in-process FMI 3.0 host.
//!
//! The layer names no model and holds no physics: `export_fmi3!(list)` (lib.rs) exports
//! fmi3InstantiateCoSimulation, which picks the model by instantiationToken from that list of
//! [`Fmi3Descriptor`]s; each wraps the FMI 2.0 [`crate::fmi2::ModelDescriptor`] of the same model. The
//! instance, its state machine and checks, and its FMU states (the same checked blobs) are
//! those of `crate::fmi2`; this layer adds what FMI 3.0 changes (typed accessors, `nValues`,
//! the independent variable, the DoStep out-arguments, a discard that leaves the FMU in Step
//! Mode). The same cdylib exports both APIs, so one binary serves all four FMUs.

#[cfg(any(test, feature = "fuzzing"))]
pub mod drive;
pub mod exports;
pub mod import;
pub mod types;

// The FMI 3.0 facts of a model are declared beside its FMI 2.0 descriptor, in the instance
// layer both APIs share (which reads them); this layer re-exports them.
pub use crate::fmi2::model::{Fmi3Array, Fmi3Descriptor};

/// An early return ([`Fmi3Descriptor::might_return_early`]) locates the event to one of this
/// many equal sub-steps of the communication step: the FMU's internal step is h / 64.
pub const EARLY_RETURN_SUBSTEPS: u32 = 64;

/// Every function of the FMI 3.0 API (fmi3FunctionTypes.h): the common and Co-Simulation
/// ones, and those of Model Exchange and Scheduled Execution, which refuse (importers such as
/// fmpy resolve them all on load). A binary of ours exports exactly these and the FMI 2.0
/// ones.
pub const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3ActivateModelPartition",
];
