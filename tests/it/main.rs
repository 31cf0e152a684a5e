//! The tests of the `ossa` binary and the command line (subcommands run as a user runs them, and
//! in-process through `ossa_cli::run`), one binary: a module per topic.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

/// Counts allocations per thread (the tests that prove a path allocates nothing, or
/// nothing huge, read it through `ossa_test_support::alloc`).
#[global_allocator]
static GLOBAL: ossa_test_support::alloc::Tracking = ossa_test_support::alloc::Tracking;

mod bvh;
mod bvh_export;
mod cli_contract;
mod cli_ik;
mod cli_interp;
mod cli_rot;
mod cli_skin;
mod cli_support;
mod gltf_export;
mod gltf_import;
mod gltf_lossless;
mod hostile;
mod mocap;
mod three_js;
