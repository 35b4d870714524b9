//! A test's scratch folder: made fresh under the system's temporary folder,
//! with a name no other test or run shares, and removed when it goes out of
//! scope, whether the test passed or failed (a panic unwinds through it).

use std::ops::Deref;
use std::path::Path;

pub struct Scratch(tempfile::TempDir);

/// A new empty folder named `gangway-TAG-…`.
pub fn scratch(tag: &str) -> Scratch {
    let dir = tempfile::Builder::new()
        .prefix(&format!("gangway-{tag}-"))
        .tempdir()
        .expect("a scratch folder under the temporary folder");
    Scratch(dir)
}

impl Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}
