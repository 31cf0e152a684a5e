#![allow(clippy::unwrap_used, clippy::too_many_lines)]
//! Integration tests of the file-format crate (one binary, one module per topic).

mod bake_smooth;
mod bvh_scale;
mod frame_limit;
mod numbers;
mod pins;
mod summary_scale;
mod toe_tips;
mod joints_1e5;
