//! Node scripts under `tests/support/` run from the tests, with the global npm modules
//! (`npm root -g`, or NODE_PATH when set) where the scripts look for their packages.

use std::ffi::OsStr;
use std::process::Command;

/// Exit status of a support script whose npm package is not installed.
const UNAVAILABLE: i32 = 3;

/// Runs `node tests/support/SCRIPT ARGS` and parses the JSON it prints. `None` (with a message)
/// when Node or the script's package is missing, unless the environment variable `require` is
/// `1` (CI sets it), which makes a missing tool a failure; any other script failure panics.
pub fn run_script(script: &str, args: &[&OsStr], require: &str) -> Option<serde_json::Value> {
    let node_path = std::env::var("NODE_PATH").ok().or_else(|| {
        let out = Command::new("npm").args(["root", "-g"]).output().ok()?;
        Some(String::from_utf8_lossy(&out.stdout).trim().to_string())
    });
    let path = crate::repo_path("tests/support").join(script);
    let mut command = Command::new("node");
    command.arg(&path).args(args);
    if let Some(p) = node_path {
        command.env("NODE_PATH", p);
    }
    let skip = |why: String| {
        assert!(
            std::env::var(require).as_deref() != Ok("1"),
            "{require}=1 but {script} cannot run: {why}"
        );
        println!("skipping {script}: {why}");
        None
    };
    match command.output() {
        Ok(out) if out.status.success() => Some(
            serde_json::from_slice(&out.stdout)
                .unwrap_or_else(|e| panic!("{script} printed no JSON document: {e}")),
        ),
        Ok(out) if out.status.code() == Some(UNAVAILABLE) => {
            skip(String::from_utf8_lossy(&out.stdout).trim().to_string())
        }
        Ok(out) => panic!(
            "{script} failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ),
        Err(e) => skip(format!("node is not available ({e})")),
    }
}
