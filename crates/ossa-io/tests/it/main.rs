//! ossa-io's integration tests: one binary, a module per topic.
#![allow(clippy::unwrap_used, clippy::too_many_lines)]

mod retarget;
