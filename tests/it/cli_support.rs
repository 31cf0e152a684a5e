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

/// Runs `ossa ARGS` in-process through `ossa_cli::run` (stdin empty): its stdout, or the typed
/// error.
pub fn run(args: &[&str]) -> Result<String, ossa_cli::CliError> {
    let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    let mut out = Vec::new();
    ossa_cli::run(&args, &mut std::io::empty(), &mut out)?;
    Ok(String::from_utf8_lossy(&out).into_owned())
}

/// Whether `result` is clap's refusal of the arguments with this kind.
pub fn is_usage(result: &Result<String, ossa_cli::CliError>, kind: ossa_cli::UsageKind) -> bool {
    matches!(result, Err(ossa_cli::CliError::Usage(u)) if u.kind() == kind)
}

/// The typed error clap kept of a refused value (`--steps 0` → its `NumberError`).
pub fn refused_value<E: std::error::Error + 'static>(
    result: &Result<String, ossa_cli::CliError>,
) -> Option<&E> {
    match result {
        Err(ossa_cli::CliError::Usage(u)) => u.value_error::<E>(),
        _ => None,
    }
}
