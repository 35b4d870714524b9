//! Errors of model loading: each names the file, the element and what is wrong.

use thiserror::Error;

/// Where in the URDF a problem sits: the file, and the line of the element when
/// it can be found.
#[derive(Debug, Clone, PartialEq)]
pub struct Location {
    pub file: String,
    pub line: Option<usize>,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}", self.file, line),
            None => write!(f, "{}", self.file),
        }
    }
}

/// Why a URDF was rejected.
#[derive(Debug, Error)]
pub enum ModelError {
    #[error("{file}: cannot read the URDF: {error}")]
    Read {
        file: String,
        #[source]
        error: std::io::Error,
    },
    #[error("{file}: malformed URDF XML: {error}")]
    Xml {
        file: String,
        #[source]
        error: urdf_rs::UrdfError,
    },
    #[error("{at}: {element} '{name}': {reason}")]
    Invalid {
        at: Location,
        /// `link` or `joint`
        element: &'static str,
        name: String,
        reason: String,
    },
    #[error("{file}: {reason}")]
    Structure { file: String, reason: String },
}
