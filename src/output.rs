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
                let tmp = target
                    .with_extension(format!("{}.partial", target.extension().and_then(|e| e.to_str()).unwrap_or("")));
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

    /// Removes the files directly in `dir/sub` that this set does not contain: what an
    /// earlier run wrote and this one no longer does. Returns the removed paths.
    pub fn remove_stale(&self, dir: &Path, sub: &str) -> std::io::Result<Vec<PathBuf>> {
        let folder = dir.join(sub);
        if !folder.is_dir() {
            return Ok(vec![]);
        }
        let mut entries: Vec<PathBuf> =
            fs::read_dir(&folder)?.map(|e| e.map(|e| e.path())).collect::<Result<_, _>>()?;
        entries.sort();
        let mut removed = Vec::new();
        for path in entries.into_iter().filter(|p| p.is_file()) {
            let name = Path::new(sub).join(path.file_name().expect("read_dir entries have names"));
            if !self.files.iter().any(|(n, _)| *n == name) {
                fs::remove_file(&path)?;
                removed.push(path);
            }
        }
        Ok(removed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remove_stale_deletes_only_files_the_set_no_longer_writes() {
        let dir = std::env::temp_dir().join(format!("pfc-output-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        let mut old = FileSet::new();
        old.add("figures/a.svg", "a");
        old.add("figures/b.svg", "b");
        old.add("keep.md", "k");
        old.write_all(&dir).unwrap();
        let mut new = FileSet::new();
        new.add("figures/a.svg", "a2");
        new.write_all(&dir).unwrap();
        assert_eq!(new.remove_stale(&dir, "figures").unwrap(), vec![dir.join("figures/b.svg")]);
        assert!(dir.join("figures/a.svg").is_file() && dir.join("keep.md").is_file());
        assert!(new.remove_stale(&dir, "counterexamples").unwrap().is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }
}
