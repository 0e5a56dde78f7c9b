//! Fuzz target `fmi_sequence`: see `sealdrag::fmi2::drive::fmi_sequence`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| sealdrag::fmi2::drive::fmi_sequence(data));
