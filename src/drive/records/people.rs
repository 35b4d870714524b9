//! Who is at the controls: a trainee's or an instructor's identifier, which
//! the training centre chooses, and the name shown beside it.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use thiserror::Error;

/// The longest identifier, characters.
pub const ID_MAX: usize = 32;
/// The longest display name, characters.
pub const NAME_MAX: usize = 80;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum PersonError {
    #[error(
        "identifier '{0}': use 1 to {ID_MAX} letters, digits, '.', '_' or '-' (a short code the centre chooses; not an e-mail address)"
    )]
    BadId(String),
    #[error("display name of '{id}': {why}")]
    BadName { id: String, why: String },
}

/// A trainee or an instructor.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Person {
    pub id: String,
    pub display_name: String,
}

impl Person {
    /// `id` checked (1 to [`ID_MAX`] of `A–Z a–z 0–9 . _ -`: no spaces, no
    /// `@`, so never an e-mail address), with `display_name` (the id itself
    /// when there is none).
    pub fn new(id: &str, display_name: Option<&str>) -> Result<Self, PersonError> {
        let ok = |c: char| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-');
        if id.is_empty() || id.chars().count() > ID_MAX || !id.chars().all(ok) {
            return Err(PersonError::BadId(id.into()));
        }
        let name = display_name.map(str::trim).filter(|n| !n.is_empty()).unwrap_or(id);
        let bad = |why: &str| PersonError::BadName {
            id: id.into(),
            why: why.into(),
        };
        if name.chars().count() > NAME_MAX {
            return Err(bad(&format!("longer than {NAME_MAX} characters")));
        }
        if name.chars().any(char::is_control) {
            return Err(bad("it holds a control character"));
        }
        Ok(Self {
            id: id.into(),
            display_name: name.into(),
        })
    }
}

/// A random (version 4) UUID, from the clock and the process drawn through
/// ChaCha: unique to an attempt, not a secret.
pub fn new_uuid() -> String {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64);
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let seed = nanos ^ (u64::from(std::process::id()) << 32) ^ n.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut b = [0u8; 16];
    rng.fill_bytes(&mut b);
    b[6] = (b[6] & 0x0f) | 0x40;
    b[8] = (b[8] & 0x3f) | 0x80;
    let h: String = b.iter().map(|x| format!("{x:02x}")).collect();
    format!(
        "{}-{}-{}-{}-{}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_identifier_is_a_short_code_and_never_an_email_address() {
        assert_eq!(Person::new("T-042", None).unwrap().display_name, "T-042");
        assert_eq!(Person::new("T-042", Some(" Ada L. ")).unwrap().display_name, "Ada L.");
        for bad in ["", "ada@centre.example", "two words", &"x".repeat(ID_MAX + 1)] {
            assert!(matches!(Person::new(bad, None), Err(PersonError::BadId(_))), "{bad:?}");
        }
        assert!(Person::new("T1", Some("a\u{7}b")).is_err());
    }

    #[test]
    fn uuids_are_version_four_and_differ() {
        let (a, b) = (new_uuid(), new_uuid());
        assert_ne!(a, b);
        assert_eq!(a.len(), 36);
        assert_eq!(&a[14..15], "4");
        assert!(matches!(&a[19..20], "8" | "9" | "a" | "b"), "{a}");
    }
}
