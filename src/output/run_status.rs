//! How a run ended, as `summary.json` and the sweep's `cases.csv` write it:
//! `completed`, `interrupted` or `error: …`.

use serde::{Deserialize, Serialize};
use std::fmt;

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", from = "String")]
pub enum RunStatus {
    /// It ran to its end.
    Completed,
    /// Ctrl-C (or a front end) stopped it early; what it wrote is kept.
    Interrupted,
    /// The model failed (diverged, or a step did not converge); the text says how.
    Error(String),
}

impl RunStatus {
    pub fn is_completed(&self) -> bool {
        *self == RunStatus::Completed
    }
}

impl fmt::Display for RunStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunStatus::Completed => f.write_str("completed"),
            RunStatus::Interrupted => f.write_str("interrupted"),
            RunStatus::Error(why) => write!(f, "error: {why}"),
        }
    }
}

impl From<RunStatus> for String {
    fn from(s: RunStatus) -> String {
        s.to_string()
    }
}

/// Reads the text back; anything that is neither of the two words is an
/// error with that text (so nothing read is lost).
impl From<String> for RunStatus {
    fn from(s: String) -> Self {
        match s.as_str() {
            "completed" => RunStatus::Completed,
            "interrupted" => RunStatus::Interrupted,
            _ => RunStatus::Error(s.strip_prefix("error: ").unwrap_or(&s).to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::RunStatus;

    #[test]
    fn each_status_reads_back_from_its_text() {
        for s in [
            RunStatus::Completed,
            RunStatus::Interrupted,
            RunStatus::Error("diverged at t = 3.2 s".into()),
        ] {
            let json = serde_json::to_string(&s).unwrap();
            assert_eq!(serde_json::from_str::<RunStatus>(&json).unwrap(), s, "{json}");
        }
        assert_eq!(serde_json::to_string(&RunStatus::Completed).unwrap(), "\"completed\"");
    }
}
