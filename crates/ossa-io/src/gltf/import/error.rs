//! What goes wrong while importing a glTF file.

/// Why a glTF file, or a part of it, could not be read. Messages name the place (accessor,
/// node, buffer, mesh primitive, animation channel).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(super) enum ImportError {
    /// The file is broken (out of range, truncated, wrong type): refuse it.
    #[error("{0}")]
    Broken(String),
    /// The data needs a feature we do not have (e.g. compressed buffer views): skip its user.
    #[error("{0}")]
    Unsupported(String),
}

impl ImportError {
    /// A broken file.
    pub fn broken(message: impl Into<String>) -> ImportError {
        ImportError::Broken(message.into())
    }

    /// The same error with `place: ` in front of its message.
    pub fn at(self, place: &str) -> ImportError {
        match self {
            ImportError::Broken(m) => ImportError::Broken(format!("{place}: {m}")),
            ImportError::Unsupported(m) => ImportError::Unsupported(format!("{place}: {m}")),
        }
    }
}
