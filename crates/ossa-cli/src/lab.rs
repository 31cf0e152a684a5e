//! `ossa lab [FILE] [--lesson NAME|FILE]`: the editor with the rotation lab open. The `ossa`
//! binary opens it; this crate only reads its arguments (it has no editor).

/// `ossa lab`'s arguments.
#[derive(clap::Args, Debug, Clone)]
pub struct LabArgs {
    /// The file to open (default builtin:gimbal)
    #[arg(value_name = "FILE")]
    pub file: Option<String>,
    /// The lesson to run: a built-in lesson's name (gimbal-lock) or a lesson file
    #[arg(long, value_name = "NAME|FILE")]
    pub lesson: Option<String>,
}

impl LabArgs {
    /// The file to open: FILE, else the gimbal rig.
    #[must_use]
    pub fn file_or_default(&self) -> String {
        self.file
            .clone()
            .unwrap_or_else(|| "builtin:gimbal".to_string())
    }
}
