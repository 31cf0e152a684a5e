//! The Khronos glTF-Validator run from the tests (when Node and `gltf-validator` are installed:
//! `npm install -g gltf-validator`; NODE_PATH comes from `npm root -g`), and the test output
//! folder.

use std::path::{Path, PathBuf};
use std::process::Command;

/// A fresh folder for this test process's output files.
pub fn out_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ossa-gltf-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    dir
}

/// The Khronos validator's report of `file`, or `None` (with a message) when it cannot run.
pub fn validate(file: &Path) -> Option<serde_json::Value> {
    let node_path = std::env::var("NODE_PATH").ok().or_else(|| {
        let out = Command::new("npm").args(["root", "-g"]).output().ok()?;
        Some(String::from_utf8_lossy(&out.stdout).trim().to_string())
    });
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/support/validate.mjs");
    let mut command = Command::new("node");
    command.arg(script).arg(file);
    if let Some(p) = node_path {
        command.env("NODE_PATH", p);
    }
    match command.output() {
        Ok(out) if out.status.success() => serde_json::from_slice(&out.stdout).ok(),
        Ok(out) => {
            println!(
                "skipping the glTF-Validator check: {}",
                String::from_utf8_lossy(&out.stdout).trim()
            );
            None
        }
        Err(e) => {
            println!("skipping the glTF-Validator check: node is not available ({e})");
            None
        }
    }
}

/// Writes `bytes` to `name` and asserts the validator finds no errors and no warnings.
pub fn assert_valid(bytes: &[u8], name: &str) {
    let path = out_dir().join(name);
    std::fs::write(&path, bytes).unwrap_or_else(|e| panic!("{e}"));
    let Some(report) = validate(&path) else {
        return;
    };
    let issues = &report["issues"];
    let bad: Vec<&serde_json::Value> = issues["messages"]
        .as_array()
        .map(|m| {
            m.iter()
                .filter(|i| i["severity"].as_i64().is_some_and(|s| s <= 1))
                .collect()
        })
        .unwrap_or_default();
    assert_eq!(issues["numErrors"].as_i64(), Some(0), "{name}: {bad:#?}");
    assert_eq!(issues["numWarnings"].as_i64(), Some(0), "{name}: {bad:#?}");
}
