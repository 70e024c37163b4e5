//! What the suites that drive the real binary share.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `cabin` binary with `args`, run in `dir`.
pub fn command(dir: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_cabin"));
    c.current_dir(dir).args(args);
    c
}

/// Run it to the end.
pub fn cabin(dir: &Path, args: &[&str]) -> Output {
    command(dir, args).output().expect("runs")
}

/// A fresh directory for one test, named after its suite, the test and this process.
pub fn tmp(name: &str) -> PathBuf {
    let suite = env!("CARGO_CRATE_NAME");
    let d = std::env::temp_dir().join(format!("cabin-{suite}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
