//! The binary run as a user runs it: in a folder, with its output kept.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// `gangway-sim ARGS` run in `dir`.
pub fn gangway(args: &[&str], dir: &Path) -> Output {
    gangway_with(args, dir, &[])
}

/// `gangway-sim ARGS` run in `dir` with `env` set.
pub fn gangway_with(args: &[&str], dir: &Path, env: &[(&str, &str)]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gangway-sim"))
        .args(args)
        .current_dir(dir)
        .envs(env.iter().copied())
        .output()
        .expect("the binary runs")
}

/// Its stdout, then its stderr.
pub fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}
