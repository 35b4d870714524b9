//! What an FMU instance says: its log categories, a message to the master's
//! logger, and the error a call fails with.

use thiserror::Error;

/// A log category of the model description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// Actions applied and refused, the session's events.
    Events,
    Warning,
    Error,
}

impl Category {
    pub const ALL: [Category; 3] = [Category::Events, Category::Warning, Category::Error];
    pub fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::Warning => "logStatusWarning",
            Category::Error => "logStatusError",
        }
    }
    pub fn description(self) -> &'static str {
        match self {
            Category::Events => "the operator's and instructor's actions as the session takes or refuses them",
            Category::Warning => "what the model did not do as asked, and why",
            Category::Error => "why a call failed",
        }
    }
}

/// A message for the master's logger.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub category: Category,
    pub text: String,
}

/// Why a call failed (`fmi2Error`); the text names the variable or the rule.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("{0}")]
pub struct FmuError(pub String);

impl FmuError {
    pub fn new(text: impl Into<String>) -> Self {
        Self(text.into())
    }
}
