#![allow(clippy::unwrap_used, clippy::too_many_lines)]
//! Integration tests of the command line crate (one binary, one module per topic).

mod ik_pins;
