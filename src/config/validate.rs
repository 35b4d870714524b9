//! One way to validate every parameter table and scenario field: a [`Checker`]
//! collects the first failure as an [`Invalid`] with the dotted key, the value
//! and the rule it broke (and so the allowed range).

use std::fmt::Display;
use thiserror::Error;

/// One failed check.
#[derive(Debug, Clone, PartialEq, Error, serde::Serialize, serde::Deserialize)]
#[error("`{key}` = {value}: {reason}")]
pub struct Invalid {
    /// Dotted key, as written in the file (`hydraulics.pump.p_set_bar`, `events[2].mode`).
    pub key: String,
    /// The value as given.
    pub value: String,
    /// The rule, with the allowed range.
    pub reason: String,
}

/// Checks fields in order and keeps the first failure.
#[derive(Debug, Default)]
pub struct Checker {
    prefix: String,
    first: Option<Invalid>,
}

impl Checker {
    /// Keys are written `prefix.key` (no prefix: as given).
    pub fn new(prefix: &str) -> Self {
        Self {
            prefix: prefix.to_string(),
            first: None,
        }
    }

    fn key(&self, key: &str) -> String {
        if self.prefix.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.prefix)
        }
    }

    /// Any value: fails unless `ok`.
    pub fn check_shown(&mut self, key: &str, value: impl Display, ok: bool, reason: impl Display) {
        if self.first.is_none() && !ok {
            self.first = Some(Invalid {
                key: self.key(key),
                value: value.to_string(),
                reason: reason.to_string(),
            });
        }
    }

    /// A number: fails unless it is finite and `ok`.
    pub fn check(&mut self, key: &str, value: f64, ok: bool, reason: impl Display) {
        self.check_shown(key, value, ok && value.is_finite(), reason);
    }

    pub fn finite(&mut self, key: &str, v: f64) {
        self.check(key, v, true, "must be a finite number");
    }

    pub fn positive(&mut self, key: &str, v: f64) {
        self.check(key, v, v > 0.0, "must be positive");
    }

    pub fn non_negative(&mut self, key: &str, v: f64) {
        self.check(key, v, v >= 0.0, "must not be negative");
    }

    /// `lo ≤ v ≤ hi`, stated with its unit.
    pub fn within(&mut self, key: &str, v: f64, lo: f64, hi: f64, unit: &str) {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        self.check(key, v, (lo..=hi).contains(&v), format!("must be in [{lo}, {hi}]{unit}"));
    }

    /// `lo < v ≤ hi`, stated with its unit.
    pub fn above_up_to(&mut self, key: &str, v: f64, lo: f64, hi: f64, unit: &str) {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        self.check(key, v, v > lo && v <= hi, format!("must be in ({lo}, {hi}]{unit}"));
    }

    /// Takes the first failure of a nested check (already keyed).
    pub fn nested(&mut self, r: Result<(), Invalid>) {
        if let (None, Err(e)) = (&self.first, r) {
            self.first = Some(e);
        }
    }

    pub fn finish(self) -> Result<(), Invalid> {
        self.first.map_or(Ok(()), Err)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_failure_names_key_value_and_range() {
        let mut c = Checker::new("pump");
        c.positive("speed_rpm", 1500.0);
        c.within("efficiency", 1.5, 0.0, 1.0, "");
        c.positive("p_set_bar", -1.0);
        let e = c.finish().unwrap_err();
        assert_eq!(e.key, "pump.efficiency");
        assert_eq!(e.to_string(), "`pump.efficiency` = 1.5: must be in [0, 1]");
    }

    #[test]
    fn non_finite_numbers_fail_every_check() {
        let mut c = Checker::new("");
        c.check("x", f64::NAN, true, "anything");
        assert_eq!(c.finish().unwrap_err().key, "x");
    }
}

/// A data file that could not be read or parsed, or whose values break a
/// rule: the file, and what is wrong (a sweep file, the station file).
#[derive(Debug, Error)]
pub enum DataError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{file}: {source}")]
    Invalid {
        file: String,
        #[source]
        source: Invalid,
    },
}

/// Parses `text` (read from `file`) and checks it with `validate`.
pub fn parse_checked<T: serde::de::DeserializeOwned>(
    text: &str,
    file: &str,
    validate: impl FnOnce(&T) -> Result<(), Invalid>,
) -> Result<T, DataError> {
    let value: T = parse_toml(text, file)?;
    validate(&value).map_err(|source| DataError::Invalid {
        file: file.to_string(),
        source,
    })?;
    Ok(value)
}

/// A data file that could not be read or parsed (the scenario, the parameter
/// file, a sweep file, the RAO table): the file, and the reader's own error.
#[derive(Debug, Error)]
pub enum FileError {
    #[error("{file}: cannot read the {what}: {error}")]
    Read {
        file: String,
        what: &'static str,
        #[source]
        error: std::io::Error,
    },
    #[error("{file}: {error}")]
    Syntax {
        file: String,
        #[source]
        error: toml::de::Error,
    },
    /// An unknown key, at its own line (the TOML reader names the table's
    /// header for a key of a table whose `kind` picks its fields).
    #[error("{file}: TOML parse error at line {line}\n  |\n{line:>2} | {text}\n  |\n{message}")]
    UnknownKey {
        file: String,
        line: usize,
        text: String,
        message: String,
    },
}

/// Reads a text file; `what` names it in the error ("scenario", "sweep file").
pub fn read_text(path: &std::path::Path, what: &'static str) -> Result<String, FileError> {
    std::fs::read_to_string(path).map_err(|error| FileError::Read {
        file: path.display().to_string(),
        what,
        error,
    })
}

/// Parses TOML text; `file` names it in the error (with the line and column).
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T, FileError> {
    toml::from_str(text).map_err(|error| {
        key_line(text, &error)
            .map(|(line, key_text)| FileError::UnknownKey {
                file: file.to_string(),
                line,
                text: key_text,
                message: error.message().trim_end().to_string(),
            })
            .unwrap_or(FileError::Syntax {
                file: file.to_string(),
                error,
            })
    })
}

/// Where an unknown key that the reader placed at its table's header is
/// written: its line (1-based) and text, the first `KEY =` after the
/// header and before the next table.
fn key_line(text: &str, error: &toml::de::Error) -> Option<(usize, String)> {
    let message = error.message();
    let key = message.strip_prefix("unknown field `")?.split('`').next()?;
    let start = error.span()?.start;
    let header = text.get(..start)?.matches('\n').count();
    let mut lines = text.lines().enumerate().skip(header);
    let (_, first) = lines.next()?;
    if !first.trim_start().starts_with('[') {
        return None;
    }
    lines
        .take_while(|(_, l)| !l.trim_start().starts_with('['))
        .find(|(_, l)| {
            l.trim_start()
                .strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|(k, l)| (k + 1, l.to_string()))
}
