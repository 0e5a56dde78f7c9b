//! Fuzz target `set_inputs`: see `sealdrag::fmi2::drive::set_inputs`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| sealdrag::fmi2::drive::set_inputs(data));
