//! Running the `ossa` binary from integration tests.

use std::process::Command;

/// Runs `ossa ARGS`; (exit status, stdout, stderr). A signal (abort, stack overflow) is -1.
pub fn ossa(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ossa"))
        .args(args)
        .output()
        .expect("run ossa");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
