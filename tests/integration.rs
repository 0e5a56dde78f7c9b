//! The integration tests as one test binary (Cargo.toml: `autotests = false`): one link of
//! the library and its dependencies instead of one per file, which was most of the test
//! command's build time on a 2-core machine. Each file stays a module of its own name, so
//! `cargo test --release --test integration seal_transient::` runs one file's tests.
//! `numerics_alloc.rs` stays a binary of its own: its counting global allocator must not
//! see the other tests' allocations.

mod common;

mod assess_figures;
mod assess_history;
mod assess_inputs;
mod assess_layout;
mod assess_montecarlo;
mod assess_profile;
mod assess_report;
mod assess_strokes;
mod assess_trace;
mod assess_verdict;
mod bench_cli;
mod cli_params;
mod cli_units;
mod conditions_keskin;
mod conditions_pipeline;
mod conditions_segmentation;
mod cosim_adapter;
mod cosim_adaptive;
mod cosim_convergence;
mod cosim_fmu;
mod cosim_policy;
mod cosim_profiles;
mod fmi3_fmu;
mod fmi3_refusals;
mod fmi_import_fmi_crate;
mod fmi_import_own;
mod fmi_load_cycle;
mod fmi_ls_ref;
mod fmi_package;
mod fmi_params;
mod hydraulics_model;
mod hydraulics_pressure;
mod hydraulics_residual;
mod numerics_axisymmetric;
mod numerics_banded;
mod numerics_step;
mod readme_tables;
mod seal_cli;
mod seal_groove;
mod seal_history;
mod seal_physics;
mod seal_reference_agreement;
mod seal_state;
mod seal_transient;
