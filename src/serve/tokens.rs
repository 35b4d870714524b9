//! Who may do what: the three roles, their access tokens, and the check of a
//! presented token (in constant time, so its timing says nothing of how much
//! of it was right).

use crate::drive::session::Action;
use std::fmt;
use std::path::Path;

/// A connection's role.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Everything: faults, weather, pause, the exercise, notes, and the
    /// operator's buttons.
    Instructor,
    /// The operator's actions: joystick, mode, the safety buttons.
    Operator,
    /// Watches; sends nothing.
    Viewer,
}

impl Role {
    pub const ALL: [Role; 3] = [Role::Instructor, Role::Operator, Role::Viewer];

    pub fn name(self) -> &'static str {
        match self {
            Role::Instructor => "instructor",
            Role::Operator => "operator",
            Role::Viewer => "viewer",
        }
    }

    /// Whether this role may send `action`.
    pub fn allows(self, action: &Action) -> bool {
        let operator = matches!(
            action,
            Action::Joystick(_)
                | Action::JoystickAxis { .. }
                | Action::TipVelocity(_)
                | Action::RequestMode(_)
                | Action::SetForceTarget(_)
                | Action::Acknowledge
                | Action::ExtendCountdown
                | Action::LiftOff
                | Action::EStop
                | Action::SafetyReset
                | Action::OperatorInput { .. }
        );
        match self {
            Role::Instructor => true,
            Role::Operator => operator,
            Role::Viewer => false,
        }
    }

    /// Whether this role may pause, resume or restart the session.
    pub fn controls_the_session(self) -> bool {
        self == Role::Instructor
    }
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a token file was refused.
#[derive(Debug, thiserror::Error)]
pub enum TokenError {
    #[error("{file}: cannot read it: {source}")]
    Read {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}:{line}: {why}")]
    Invalid { file: String, line: usize, why: String },
    #[error("{file}: no token for the {role} role (give `instructor = …`, `operator = …` and `viewer = …`)")]
    Missing { file: String, role: Role },
    #[error("cannot draw a random token from the operating system: {0}")]
    Random(String),
}

/// The shortest token accepted, characters: 128 bits as hex is 32.
pub const TOKEN_MIN_CHARS: usize = 16;

/// One token per role.
#[derive(Clone)]
pub struct Tokens {
    tokens: [(Role, String); 3],
}

impl fmt::Debug for Tokens {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("Tokens(…)")
    }
}

impl Tokens {
    /// A fresh random token (128 bits, hex) for each role.
    pub fn random() -> Result<Self, TokenError> {
        let draw = || -> Result<String, TokenError> {
            let mut bytes = [0u8; 16];
            getrandom::fill(&mut bytes).map_err(|e| TokenError::Random(e.to_string()))?;
            Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
        };
        Ok(Self {
            tokens: [
                (Role::Instructor, draw()?),
                (Role::Operator, draw()?),
                (Role::Viewer, draw()?),
            ],
        })
    }

    /// Reads `role = "token"` lines (TOML); every role needs one, each at
    /// least [`TOKEN_MIN_CHARS`] printable characters, no two alike.
    pub fn from_file(path: &Path) -> Result<Self, TokenError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| TokenError::Read {
            file: file.clone(),
            source,
        })?;
        Self::parse(&text, &file)
    }

    pub fn parse(text: &str, file: &str) -> Result<Self, TokenError> {
        let invalid = |line: usize, why: String| TokenError::Invalid {
            file: file.to_string(),
            line,
            why,
        };
        let mut found: [Option<String>; 3] = [None, None, None];
        for (n, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let Some((key, value)) = line.split_once('=') else {
                return Err(invalid(n + 1, "expected `role = \"token\"`".into()));
            };
            let key = key.trim();
            let value = value.trim().trim_matches('"');
            let Some(k) = Role::ALL.iter().position(|r| r.name() == key) else {
                return Err(invalid(
                    n + 1,
                    format!("unknown role {key:?} (instructor, operator, viewer)"),
                ));
            };
            if value.len() < TOKEN_MIN_CHARS || !value.chars().all(|c| c.is_ascii_graphic()) {
                return Err(invalid(
                    n + 1,
                    format!("the {key} token must be at least {TOKEN_MIN_CHARS} printable ASCII characters"),
                ));
            }
            found[k] = Some(value.to_string());
        }
        let mut tokens = Vec::new();
        for (k, role) in Role::ALL.into_iter().enumerate() {
            let t = found[k].take().ok_or(TokenError::Missing {
                file: file.to_string(),
                role,
            })?;
            if tokens.iter().any(|(_, u): &(Role, String)| *u == t) {
                return Err(invalid(0, format!("the {role} token is another role's too")));
            }
            tokens.push((role, t));
        }
        let [a, b, c]: [(Role, String); 3] = tokens.try_into().map_err(|_| invalid(0, "three roles".into()))?;
        Ok(Self { tokens: [a, b, c] })
    }

    /// The role whose token `presented` is (compared in constant time with
    /// every token, so neither the match nor its position leaks by timing).
    pub fn role_of(&self, presented: &str) -> Option<Role> {
        let mut role = None;
        for (r, t) in &self.tokens {
            if constant_time_eq(presented.as_bytes(), t.as_bytes()) {
                role = Some(*r);
            }
        }
        role
    }

    /// The token of `role`.
    pub fn token(&self, role: Role) -> &str {
        self.tokens.iter().find(|(r, _)| *r == role).map_or("", |(_, t)| t)
    }
}

/// `a == b`, in a time that depends only on their lengths.
fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::safety::{Fault, FaultKind};

    #[test]
    fn each_role_is_found_by_its_own_token_only() {
        let t = Tokens::random().unwrap();
        for r in Role::ALL {
            assert_eq!(t.role_of(t.token(r)), Some(r));
            assert_eq!(t.token(r).len(), 32);
        }
        assert_eq!(t.role_of(""), None);
        assert_eq!(t.role_of(&t.token(Role::Viewer)[..31]), None);
        assert_ne!(
            t.token(Role::Instructor),
            Tokens::random().unwrap().token(Role::Instructor)
        );
    }

    #[test]
    fn roles_allow_what_their_desk_does() {
        let fault = Action::InjectFault(Fault::new(FaultKind::PumpTrip));
        assert!(Role::Instructor.allows(&fault));
        assert!(!Role::Operator.allows(&fault));
        assert!(Role::Operator.allows(&Action::EStop));
        assert!(!Role::Viewer.allows(&Action::EStop));
        assert!(!Role::Operator.allows(&Action::InstructorNote("x".into())));
    }

    #[test]
    fn a_token_file_names_the_line_that_is_wrong() {
        let good =
            "instructor = \"aaaaaaaaaaaaaaaa1\"\noperator = \"bbbbbbbbbbbbbbbb2\"\nviewer = \"cccccccccccccccc3\"\n";
        let t = Tokens::parse(good, "t.toml").unwrap();
        assert_eq!(t.role_of("bbbbbbbbbbbbbbbb2"), Some(Role::Operator));
        let short = good.replace("cccccccccccccccc3", "abc");
        let e = Tokens::parse(&short, "t.toml").err().unwrap().to_string();
        assert!(e.starts_with("t.toml:3:") && e.contains("at least 16"), "{e}");
        let missing = good.lines().take(2).collect::<Vec<_>>().join("\n");
        let e = Tokens::parse(&missing, "t.toml").err().unwrap().to_string();
        assert!(e.contains("viewer"), "{e}");
        let twice = good.replace("cccccccccccccccc3", "bbbbbbbbbbbbbbbb2");
        assert!(Tokens::parse(&twice, "t.toml").is_err());
    }
}
