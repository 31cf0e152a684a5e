//! The integration tests of `ossa-cli` (subcommands run in-process), one binary: a module per topic.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion

mod ik_pins;
mod retarget;
