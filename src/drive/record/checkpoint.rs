//! A recording's checkpoint lines: the session's state as hex, with its
//! FNV-1a fingerprint, and how a line is read back.

use super::*;

/// A checkpoint line's content.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CheckpointBody {
    pub(super) step: u64,
    pub(super) fnv64: String,
    pub(super) state: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CheckpointLine {
    pub(super) checkpoint: CheckpointBody,
}

/// A checkpoint as read: the session's state after the step to `step`.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    pub step: u64,
    /// The records before it (the index of the first one after it).
    pub next_record: usize,
    /// [`crate::drive::session::Session::state_bytes`] then.
    pub state: Vec<u8>,
}

pub(super) fn to_hex(bytes: &[u8]) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(2 * bytes.len());
    for b in bytes {
        let _ = write!(s, "{b:02x}");
    }
    s
}

/// Why a checkpoint line cannot be used.
#[derive(Debug, Error)]
pub(super) enum CheckpointLineError {
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    #[error("an odd number of hex digits")]
    OddHex,
    #[error("not hex at character {0}")]
    NotHex(usize),
    #[error("its state's fingerprint is {sum}, the line says {line}")]
    Fingerprint { sum: String, line: String },
}

pub(super) fn from_hex(text: &str) -> Result<Vec<u8>, CheckpointLineError> {
    if !text.len().is_multiple_of(2) {
        return Err(CheckpointLineError::OddHex);
    }
    (0..text.len())
        .step_by(2)
        .map(|i| {
            text.get(i..i + 2)
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or(CheckpointLineError::NotHex(i))
        })
        .collect()
}

/// FNV-1a 64 of bytes, in hex.
pub fn fnv64_bytes(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

impl CheckpointLine {
    pub(super) fn decode(self) -> Result<(u64, Vec<u8>), CheckpointLineError> {
        let c = self.checkpoint;
        let state = from_hex(&c.state)?;
        let sum = fnv64_bytes(&state);
        if sum != c.fnv64 {
            return Err(CheckpointLineError::Fingerprint { sum, line: c.fnv64 });
        }
        Ok((c.step, state))
    }
}
