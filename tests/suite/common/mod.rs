//! What the command-line tests share: the built binary, scratch folders, a short scenario.
#![allow(dead_code)] // each test file uses part of it

pub mod svg;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the built `pfc` in `dir`.
pub fn pfc_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pfc")).args(args).current_dir(dir).output().expect("the binary runs")
}

/// Runs the built `pfc` in the current folder.
pub fn pfc(args: &[&str]) -> Output {
    pfc_in(Path::new("."), args)
}

/// An empty scratch folder of this test process.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pfc-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A 30-s scenario of the N = 4 circle.
pub const SHORT: &str = r#"
name = "short"
[formation]
kind = "circle"
n = 4
radius = 6.0
[frames]
kind = "seeded"
seed = 1
[initial]
kind = "paper"
seed = 1
[controller]
gain = 5e-3
gamma = 1.0
[delay]
lo = 12.0
hi = 18.0
pattern = "random"
seed = 2
dwell = 1.0
[simulation]
duration = 30.0
dt = 0.05
"#;

/// Writes `text` to `dir/file` and returns the path.
pub fn write(dir: &Path, file: &str, text: &str) -> String {
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}
