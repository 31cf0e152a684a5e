//! ossa-model's integration tests, one module per topic.
#![allow(clippy::unwrap_used, clippy::too_many_lines)]

mod bind;
