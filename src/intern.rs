//! Names kept as `&'static str` (alarm log events, condition and state
//! names) read back from a checkpoint: each distinct text is leaked once and
//! shared after, so restoring checkpoints again and again does not grow
//! memory (the names come from a fixed set of enums).

use std::collections::HashSet;
use std::sync::{Mutex, OnceLock};

/// The one `&'static str` with the text `s`.
pub fn intern(s: &str) -> &'static str {
    static NAMES: OnceLock<Mutex<HashSet<&'static str>>> = OnceLock::new();
    let mut names = match NAMES.get_or_init(Default::default).lock() {
        Ok(g) => g,
        Err(poisoned) => poisoned.into_inner(),
    };
    match names.get(s) {
        Some(n) => n,
        None => {
            let n: &'static str = Box::leak(s.to_owned().into_boxed_str());
            names.insert(n);
            n
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn one_text_is_one_name() {
        let a = super::intern(&String::from("raise"));
        let b = super::intern(&String::from("raise"));
        assert_eq!(a, "raise");
        assert!(std::ptr::eq(a, b), "the second lookup shares the first");
    }
}
