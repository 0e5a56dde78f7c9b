//! The crate's models as the fuzz drivers of [`crate::fmi2::drive`] take them: the entry
//! points `fuzz/fuzz_targets/*.rs` call, and the work bound of each model.

use super::{brake_hydraulics, seal_drag};
use crate::fmi2::drive::{self, Subject};
use crate::fmi3::drive as fmi3_drive;

/// Every model, with the parameters that bound one input's work: SealDrag on a 4 x 2 grid
/// with at most 60 coupled and 5000 linear iterations (a 2048 x 2048 grid is a legal value
/// but takes minutes per step); BrakeHydraulics needs no bound.
pub static SUBJECTS: &[Subject] = &[
    Subject {
        desc: &seal_drag::DESCRIPTOR,
        caps: &[
            ("grid_nx", 4),
            ("grid_ny", 2),
            ("max_iterations", 60),
            ("linear_max_sweeps", 5000),
        ],
    },
    Subject {
        desc: &brake_hydraulics::DESCRIPTOR,
        caps: &[],
    },
];

/// Fuzz target `fmi_sequence`: see [`drive::fmi_sequence`].
pub fn fmi_sequence(data: &[u8]) {
    drive::fmi_sequence(SUBJECTS, data);
}

/// Fuzz target `state_blob`: see [`drive::state_blob`].
pub fn state_blob(data: &[u8]) {
    drive::state_blob(SUBJECTS, data);
}

/// Fuzz target `set_inputs`: see [`drive::set_inputs`].
pub fn set_inputs(data: &[u8]) {
    drive::set_inputs(SUBJECTS, data);
}

/// Fuzz target `fmi3_state_blob`: see [`fmi3_drive::fmi3_state_blob`].
pub fn fmi3_state_blob(data: &[u8]) {
    fmi3_drive::fmi3_state_blob(SUBJECTS, super::FMI3_DESCRIPTORS, data);
}
