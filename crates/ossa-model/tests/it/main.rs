//! The integration tests of `ossa-model`, one binary: a module per topic.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

/// Counts allocations per thread (the tests that prove a path allocates nothing, or
/// nothing huge, read it through `ossa_test_support::alloc`).
#[global_allocator]
static GLOBAL: ossa_test_support::alloc::Tracking = ossa_test_support::alloc::Tracking;

mod bind;
mod body_limits;
mod contact_joints;
mod ik;
mod ik_alloc;
mod pins_orientation;
mod skinning_kernels;
