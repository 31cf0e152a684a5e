#![allow(clippy::unwrap_used, clippy::too_many_lines)]
//! ossa-io's integration tests, one module per topic.

mod fbx;
