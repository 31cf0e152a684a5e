//! The integration tests of `ossa-io` (files into model values and back, and the model on real
//! files), one binary: a module per topic.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

/// Counts allocations per thread (the tests that prove a path allocates nothing, or
/// nothing huge, read it through `ossa_test_support::alloc`).
#[global_allocator]
static GLOBAL: ossa_test_support::alloc::Tracking = ossa_test_support::alloc::Tracking;

mod animation;
mod assets;
mod bake_smooth;
mod bind;
mod bvh_scale;
mod fbx;
mod frame_limit;
mod gltf_edge_cases;
mod kinematics;
mod limb_ik;
mod mutation;
mod numbers;
mod pins;
mod plant_track;
mod project_meshes;
mod retarget;
mod scaling;
mod skinning;
mod summary_scale;
mod toe_tips;
