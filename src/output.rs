//! Writing output: sets of files all-or-nothing, and text on standard output with errors
//! returned instead of panics.
//!
//! [`FileSet::replace_dir`] (simulate, fuzz) writes the whole set into a fresh hidden folder
//! beside the target (`.<name>.pfc-tmp-<pid>-<k>`) and swaps it into place in one step, so the
//! target holds either the previous set or the new one, never a mix, even with two runs at once.
//! [`FileSet::write_all`] (the report, which writes into the repository root) stages each file
//! under a hidden temporary name in its folder and renames it into place.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Writes `text` to standard output in full and flushes it; a closed or full stdout
/// (`> /dev/full`) is an error, not a panic.
pub fn emit(text: &str) -> io::Result<()> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()
}

/// [`emit`] with a newline.
pub fn emit_line(text: &str) -> io::Result<()> {
    emit(&format!("{text}\n"))
}

/// Best effort on standard error: a failure to write there cannot be reported anywhere.
pub fn warn(text: &str) {
    let mut err = io::stderr().lock();
    let _ = writeln!(err, "{text}");
    let _ = err.flush();
}

static UNIQUE: AtomicU64 = AtomicU64::new(0);

/// A name no other run uses: process id, a per-process counter and the clock.
fn unique_tag() -> String {
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
    format!("{}-{}-{nanos}", std::process::id(), UNIQUE.fetch_add(1, Ordering::Relaxed))
}

/// `dir`'s parent, `.` for a bare name.
fn parent_of(dir: &Path) -> PathBuf {
    match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Swaps two paths atomically (Linux `renameat2(RENAME_EXCHANGE)`); `Ok(false)` where the
/// system or the file system does not support it.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> io::Result<bool> {
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| {
        std::ffi::CString::new(p.as_os_str().as_bytes()).map_err(|e| io::Error::new(io::ErrorKind::InvalidInput, e))
    };
    let (ca, cb) = (c(a)?, c(b)?);
    const RENAME_EXCHANGE: libc::c_uint = 2;
    // SAFETY: two NUL-terminated paths that live across the call.
    let r = unsafe {
        libc::syscall(libc::SYS_renameat2, libc::AT_FDCWD, ca.as_ptr(), libc::AT_FDCWD, cb.as_ptr(), RENAME_EXCHANGE)
    };
    if r == 0 {
        return Ok(true);
    }
    let e = io::Error::last_os_error();
    match e.raw_os_error() {
        Some(libc::ENOSYS) | Some(libc::EINVAL) | Some(libc::ENOTSUP) => Ok(false),
        _ => Err(e),
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_a: &Path, _b: &Path) -> io::Result<bool> {
    Ok(false)
}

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

    /// Writes every file under `dir` (created if needed), each under a hidden temporary name
    /// first, renamed into place only when all were written; on any failure removes what it wrote.
    pub fn write_all(&self, dir: &Path) -> io::Result<Vec<PathBuf>> {
        let mut staged: Vec<(PathBuf, PathBuf)> = Vec::new();
        let result = (|| {
            for (name, content) in &self.files {
                let target = dir.join(name);
                let parent = parent_of(&target);
                fs::create_dir_all(&parent)?;
                let file_name = target.file_name().ok_or_else(|| {
                    io::Error::new(io::ErrorKind::InvalidInput, format!("{} names no file", name.display()))
                })?;
                let tmp = parent.join(format!(".{}.pfc-tmp-{}", file_name.to_string_lossy(), unique_tag()));
                staged.push((tmp.clone(), target));
                write_synced(&tmp, content)?;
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

    /// Makes `dir` hold exactly this set, in one step: the files are written into a fresh hidden
    /// folder beside `dir`, which is then swapped with `dir` (or renamed to it when `dir` does
    /// not exist) and the previous set removed. Until the swap `dir` is untouched, so a failure
    /// leaves the previous set whole; two runs at once leave one complete set.
    ///
    /// An existing `dir` is replaced only when it holds nothing but files whose names `owned`
    /// accepts (what an earlier run wrote), so that `--out` pointing at a folder of other files
    /// never deletes them. Returns the paths of the written files.
    pub fn replace_dir(&self, dir: &Path, owned: &dyn Fn(&str) -> bool) -> io::Result<Vec<PathBuf>> {
        // a link to a folder is followed: the folder it names is the one replaced, the link stays
        let is_link = fs::symlink_metadata(dir).is_ok_and(|m| m.file_type().is_symlink());
        let dir = if dir.file_name().is_none() || is_link { fs::canonicalize(dir)? } else { dir.to_path_buf() };
        let base = dir
            .file_name()
            .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the output folder needs a name"))?
            .to_string_lossy()
            .into_owned();
        let parent = parent_of(&dir);
        fs::create_dir_all(&parent)?;
        if dir.exists() {
            check_replaceable(&dir, owned)?;
        }
        let staging = loop {
            let candidate = parent.join(format!(".{base}.pfc-tmp-{}", unique_tag()));
            match fs::create_dir(&candidate) {
                Ok(()) => break candidate,
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            }
        };
        let result = self.fill(&staging).and_then(|()| swap_into_place(&staging, &dir, owned));
        if result.is_err() {
            let _ = fs::remove_dir_all(&staging);
        }
        result?;
        Ok(self.files.iter().map(|(n, _)| dir.join(n)).collect())
    }

    fn fill(&self, folder: &Path) -> io::Result<()> {
        for (name, content) in &self.files {
            let target = folder.join(name);
            fs::create_dir_all(parent_of(&target))?;
            write_synced(&target, content)?;
        }
        Ok(())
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

fn write_synced(path: &Path, content: &[u8]) -> io::Result<()> {
    let mut f = fs::File::create(path)?;
    f.write_all(content)?;
    f.sync_all()
}

/// An existing output folder may be replaced only if it holds files `owned` accepts (or the
/// `*.partial` leftovers of older versions), and nothing else.
fn check_replaceable(dir: &Path, owned: &dyn Fn(&str) -> bool) -> io::Result<()> {
    if !dir.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            "it exists and is not a folder; choose a new or empty folder",
        ));
    }
    for entry in fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if !entry.file_type()?.is_file() || !(owned(&name) || name.ends_with(".partial")) {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                format!(
                    "it holds `{name}`, which is not an output of this command, and is replaced as a whole; \
                     choose a new or empty folder"
                ),
            ));
        }
    }
    Ok(())
}

/// Puts the filled `staging` folder at `dir` in one step and removes the previous set.
fn swap_into_place(staging: &Path, dir: &Path, owned: &dyn Fn(&str) -> bool) -> io::Result<()> {
    for _ in 0..8 {
        if !dir.exists() {
            match fs::rename(staging, dir) {
                Ok(()) => return Ok(()),
                // another run put its set there first: replace it below
                Err(_) if dir.exists() => {}
                Err(e) => return Err(e),
            }
        }
        check_replaceable(dir, owned)?;
        if exchange(staging, dir)? {
            // `staging` now holds the previous set
            remove_old_set(staging, owned);
            return Ok(());
        }
        // no atomic exchange: move the old set aside, put the new one in, restore on failure
        let aside = parent_of(dir).join(format!(
            ".{}.pfc-old-{}",
            dir.file_name().map_or("out".into(), |n| n.to_string_lossy()),
            unique_tag()
        ));
        match fs::rename(dir, &aside) {
            Ok(()) => {}
            Err(_) if !dir.exists() => continue,
            Err(e) => return Err(e),
        }
        match fs::rename(staging, dir) {
            Ok(()) => {
                remove_old_set(&aside, owned);
                return Ok(());
            }
            Err(e) => {
                let _ = fs::rename(&aside, dir);
                return Err(e);
            }
        }
    }
    Err(io::Error::other("the output folder kept changing under concurrent runs"))
}

/// Deletes a replaced set: its own files only, then the folder if that left it empty.
fn remove_old_set(folder: &Path, owned: &dyn Fn(&str) -> bool) {
    if let Ok(entries) = fs::read_dir(folder) {
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if entry.file_type().is_ok_and(|t| t.is_file()) && (owned(&name) || name.ends_with(".partial")) {
                let _ = fs::remove_file(entry.path());
            }
        }
    }
    let _ = fs::remove_dir(folder);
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

    fn scratch(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("pfc-output-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> =
            fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        names.sort();
        names
    }

    #[test]
    fn replace_dir_swaps_whole_sets_and_a_failure_keeps_the_previous_one() {
        let root = scratch("replace");
        let dir = root.join("run");
        let owned = |n: &str| ["a.txt", "b.txt", "c.txt"].contains(&n);
        let mut first = FileSet::new();
        first.add("a.txt", "1");
        first.add("b.txt", "1");
        first.replace_dir(&dir, &owned).unwrap();
        let mut second = FileSet::new();
        second.add("a.txt", "2");
        second.add("c.txt", "2");
        second.replace_dir(&dir, &owned).unwrap();
        assert_eq!(listing(&dir), ["a.txt", "c.txt"], "the old b.txt belongs to the replaced set");
        assert_eq!(fs::read_to_string(dir.join("a.txt")).unwrap(), "2");
        // a set that fails half-way (a file name the system refuses) leaves the previous set whole
        let mut broken = FileSet::new();
        broken.add("a.txt", "3");
        broken.add("bad\0name", "3");
        assert!(broken.replace_dir(&dir, &owned).is_err());
        assert_eq!(listing(&dir), ["a.txt", "c.txt"]);
        assert_eq!(fs::read_to_string(dir.join("a.txt")).unwrap(), "2");
        assert_eq!(listing(&root), ["run"], "no staging folder left beside the target");
        // a folder of other files is never replaced
        #[cfg(unix)]
        {
            let link = root.join("link");
            std::os::unix::fs::symlink(&dir, &link).unwrap();
            first.replace_dir(&link, &owned).unwrap();
            assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link stays a link");
            assert_eq!(listing(&dir), ["a.txt", "b.txt"]);
            fs::remove_file(&link).unwrap();
        }
        fs::write(dir.join("notes.md"), "mine").unwrap();
        let e = second.replace_dir(&dir, &owned).unwrap_err().to_string();
        assert!(e.contains("notes.md"), "{e}");
        assert_eq!(fs::read_to_string(dir.join("notes.md")).unwrap(), "mine");
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn write_all_leaves_no_temporary_files() {
        let dir = scratch("write-all");
        let mut set = FileSet::new();
        set.add("x/a.svg", "a");
        set.add("b.md", "b");
        set.write_all(&dir).unwrap();
        assert_eq!(listing(&dir), ["b.md", "x"]);
        assert_eq!(listing(&dir.join("x")), ["a.svg"]);
        fs::remove_dir_all(&dir).unwrap();
    }
}
