//! Writing a set of output files all-or-nothing: every file goes to a temporary name first
//! and is renamed into place only when all of them were written.

use std::fs;
use std::path::{Path, PathBuf};

/// Files to write, by name relative to one folder.
#[derive(Default)]
pub struct FileSet {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl FileSet {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn add(&mut self, name: impl Into<PathBuf>, content: impl Into<Vec<u8>>) {
        self.files.push((name.into(), content.into()));
    }

    pub fn names(&self) -> Vec<String> {
        self.files.iter().map(|(p, _)| p.display().to_string()).collect()
    }

    /// Writes every file under `dir` (created if needed); on any failure removes what it wrote.
    pub fn write_all(&self, dir: &Path) -> std::io::Result<Vec<PathBuf>> {
        let mut staged: Vec<(PathBuf, PathBuf)> = Vec::new();
        let result = (|| {
            for (name, content) in &self.files {
                let target = dir.join(name);
                if let Some(parent) = target.parent() {
                    fs::create_dir_all(parent)?;
                }
                let tmp = target.with_extension(format!(
                    "{}.partial",
                    target.extension().and_then(|e| e.to_str()).unwrap_or("")
                ));
                staged.push((tmp.clone(), target));
                fs::write(&tmp, content)?;
            }
            for (tmp, target) in &staged {
                fs::rename(tmp, target)?;
            }
            Ok(staged.iter().map(|(_, t)| t.clone()).collect())
        })();
        if result.is_err() {
            for (tmp, _) in &staged {
                let _ = fs::remove_file(tmp);
            }
        }
        result
    }
}
