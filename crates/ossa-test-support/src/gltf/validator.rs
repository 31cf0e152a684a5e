//! The Khronos glTF-Validator run from the tests (when Node and `gltf-validator` are installed:
//! `npm install -g gltf-validator`; NODE_PATH comes from `npm root -g`), and the test output
//! folder.

use std::path::{Path, PathBuf};

/// A fresh folder for this test process's output files.
pub fn out_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ossa-gltf-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    dir
}

/// The Khronos validator's report of `file`, or `None` (with a message) when it cannot run and
/// `OSSA_REQUIRE_GLTF_VALIDATOR` is not `1`.
pub fn validate(file: &Path) -> Option<serde_json::Value> {
    super::node::run_script(
        "validate.mjs",
        &[file.as_os_str()],
        "OSSA_REQUIRE_GLTF_VALIDATOR",
    )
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
