//! Fuzz target `fmi3_state_blob`: see `sealdrag::fmi3::drive::fmi3_state_blob` (the models: `sealdrag::models::fuzz`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| sealdrag::models::fuzz::fmi3_state_blob(data));
