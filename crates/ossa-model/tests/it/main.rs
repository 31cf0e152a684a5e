#![allow(clippy::unwrap_used, clippy::too_many_lines)]
//! Integration tests of the model crate (one binary, one module per topic).

mod body_limits;
mod contact_joints;
mod pins_orientation;
