//! Fuzz target `state_blob`: see `sealdrag::fmi2::drive::state_blob`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| sealdrag::fmi2::drive::state_blob(data));
