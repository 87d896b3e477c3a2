//! Writing output: sets of files all-or-nothing, never touching a file that this program did
//! not write, and text on standard output with errors returned instead of panics.
//!
//! **Ownership.** Every folder a command writes holds a manifest, [`MANIFEST`], naming the
//! command and every file it wrote with its size and hash. A file is the command's own exactly
//! when the manifest lists it with those bytes, never by its name or suffix; anything else is
//! the user's, and a command that would replace, overwrite or remove it refuses instead.
//!
//! **Staging.** Every write goes through a fresh hidden folder `.pfc-stage-<pid>-<k>-<t>`
//! beside its target (short, so that a 255-byte output name still fits), marked by a
//! [`STAGING_MARKER`] file naming the process. The next run removes the staging folders of
//! processes that died, and SIGINT, SIGTERM or SIGHUP remove the current ones before the
//! process dies ([`install_signal_cleanup`]).
//!
//! [`FileSet::replace_dir`] (simulate, fuzz) fills a staging folder and swaps it with the
//! target in one step, so the target holds the previous set or the new one, never a mix; the
//! replaced folder keeps its mode and group. [`FileSet::write_into`] (the report) renames each
//! staged file into place and removes the stale files of earlier reports (only those).
//! [`write_file`] (`--certificate-out`) replaces one file atomically.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;

/// The manifest of a folder this program wrote: the command and every file with its bytes.
pub const MANIFEST: &str = ".pfc-manifest.json";
/// The file that marks a staging folder as this program's, with the writing process's id.
pub const STAGING_MARKER: &str = ".pfc-staging";
const STAGING_PREFIX: &str = ".pfc-stage-";
const ASIDE_PREFIX: &str = ".pfc-old-";

static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Records whether standard output was closed when the process started (`pfc … >&-`). The
/// Rust runtime reopens a closed descriptor 1 on /dev/null before `main`, which would make
/// every write "succeed" into nothing; the binary calls this from its `.init_array`, before.
pub extern "C" fn record_stdout_state() {
    #[cfg(unix)]
    // SAFETY: fcntl(F_GETFD) only queries the descriptor.
    if unsafe { libc::fcntl(1, libc::F_GETFD) } == -1 {
        STDOUT_CLOSED.store(true, Ordering::Relaxed);
    }
}

/// The error of a write to standard output that was closed at start.
fn closed_stdout() -> io::Error {
    io::Error::new(io::ErrorKind::BrokenPipe, "standard output is closed (`>&-`)")
}

/// Fails when standard output was closed at start ([`record_stdout_state`]).
pub fn check_stdout_open() -> io::Result<()> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Err(closed_stdout());
    }
    Ok(())
}

/// Writes `text` to standard output in full and flushes it; a closed or full stdout
/// (`>&-`, `> /dev/full`) is an error, not a panic or a silent loss.
pub fn emit(text: &str) -> io::Result<()> {
    check_stdout_open()?;
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()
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

/// Refuses a path below something that is not a folder (`--out results.csv/run`): names the
/// file in the way instead of the operating system's "File exists" or "Not a directory".
fn check_below_folders(path: &Path) -> io::Result<()> {
    for ancestor in path.ancestors().skip(1).filter(|a| !a.as_os_str().is_empty()) {
        if let Ok(meta) = fs::metadata(ancestor) {
            if !meta.is_dir() {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidInput,
                    format!(
                        "{} is below {}, which is a file, not a folder; choose a path whose folders are folders",
                        path.display(),
                        ancestor.display()
                    ),
                ));
            }
            return Ok(());
        }
    }
    Ok(())
}

/// Refuses an existing `dir` that is not a folder (a regular file, a device such as /dev/full).
fn check_is_folder(dir: &Path) -> io::Result<()> {
    match fs::metadata(dir) {
        Ok(meta) if !meta.is_dir() => Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "{} exists and is not a folder (a file or a device); the output goes into a folder: choose a new or empty folder",
                dir.display()
            ),
        )),
        _ => Ok(()),
    }
}

/// Refuses the file system's root as an output folder at once: it holds files this program
/// did not write (checking them one by one would walk the whole file system).
fn check_not_root(dir: &Path) -> io::Result<()> {
    if dir.file_name().is_none() && dir.has_root() {
        return Err(refused(format!(
            "{} is the root of the file system, which holds files this program did not write; choose a new or empty folder",
            dir.display()
        )));
    }
    Ok(())
}

fn refused(why: String) -> io::Error {
    io::Error::new(io::ErrorKind::AlreadyExists, why)
}

/// FNV-1a, 64 bits: a file's fingerprint in the manifest (no security claim: it tells a file
/// this program wrote from one that was changed or put there since).
fn fnv1a64(bytes: &[u8]) -> String {
    let hash =
        bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3));
    format!("{hash:016x}")
}

/// One file of a manifest: its size and fingerprint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Record {
    bytes: u64,
    fnv1a64: String,
}

impl Record {
    fn of(content: &[u8]) -> Self {
        Record { bytes: content.len() as u64, fnv1a64: fnv1a64(content) }
    }
}

/// What a command wrote into a folder: `written_by` and every file (relative path, `/`
/// separated) with its record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    written_by: String,
    files: BTreeMap<String, Record>,
}

impl Manifest {
    fn new(command: &str) -> Self {
        Manifest { written_by: command.to_string(), files: BTreeMap::new() }
    }

    /// The manifest of `dir`; `None` when it has none. A manifest that cannot be read as one
    /// is an error (the folder is then not known to be this program's).
    fn read(dir: &Path) -> io::Result<Option<Self>> {
        let path = dir.join(MANIFEST);
        match fs::symlink_metadata(&path) {
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(e),
            Ok(m) if !m.is_file() => return Err(refused(format!("its {MANIFEST} is not a file this program wrote"))),
            Ok(_) => {}
        }
        let text = fs::read_to_string(&path)?;
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| refused(format!("its {MANIFEST} is not a manifest this program wrote ({e})")))
    }

    /// Whether `dir/name` is a regular file with exactly the bytes this manifest lists.
    fn owns(&self, dir: &Path, name: &str) -> bool {
        let Some(record) = self.files.get(name) else { return false };
        let path = dir.join(name);
        match fs::symlink_metadata(&path) {
            Ok(m) if m.is_file() && m.len() == record.bytes => {
                fs::read(&path).is_ok_and(|content| fnv1a64(&content) == record.fnv1a64)
            }
            _ => false,
        }
    }

    fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a manifest serialises") + "\n"
    }
}

/// Every file and folder under `dir` (relative paths, `/` separated, sorted), folders with
/// a trailing `/`; links are listed as files (never followed).
fn walk(dir: &Path) -> io::Result<Vec<String>> {
    let mut out = Vec::new();
    let mut pending = vec![(dir.to_path_buf(), String::new())];
    while let Some((folder, prefix)) = pending.pop() {
        for entry in fs::read_dir(&folder)? {
            let entry = entry?;
            let name = format!("{prefix}{}", entry.file_name().to_string_lossy());
            if entry.file_type()?.is_dir() {
                out.push(format!("{name}/"));
                pending.push((entry.path(), format!("{name}/")));
            } else {
                out.push(name);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// Refuses a folder the user could not (or said not to) write: no write permission for
/// anyone (read-only), or none for this process.
fn check_writable(dir: &Path) -> io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        use std::os::unix::fs::PermissionsExt;
        let mode = fs::metadata(dir)?.permissions().mode();
        if mode & 0o222 == 0 {
            return Err(io::Error::new(
                io::ErrorKind::PermissionDenied,
                format!(
                    "{} is read-only (mode {:o}); make it writable (chmod u+w) or choose another folder",
                    dir.display(),
                    mode & 0o7777
                ),
            ));
        }
        let path = std::ffi::CString::new(dir.as_os_str().as_bytes())
            .map_err(|e| io::Error::new(io::ErrorKind::InvalidInput, e))?;
        // SAFETY: a NUL-terminated path that lives across the call.
        if unsafe { libc::access(path.as_ptr(), libc::W_OK | libc::X_OK) } != 0 {
            let e = io::Error::last_os_error();
            return Err(io::Error::new(e.kind(), format!("{} cannot be written by you: {e}", dir.display())));
        }
    }
    Ok(())
}

/// Refuses to replace a file made read-only (no write permission for anyone): the user said
/// not to change it.
fn check_not_read_only(path: &Path, meta: &fs::Metadata) -> io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        if meta.permissions().mode() & 0o222 == 0 {
            return Err(io::Error::new(
                io::ErrorKind::PermissionDenied,
                format!("{} is read-only; make it writable (chmod u+w) or choose another path", path.display()),
            ));
        }
    }
    Ok(())
}

/// Gives `path` the mode (setgid bit included) and group of `like`. A group the user may
/// not give is an error: the replaced folder would change hands.
fn keep_mode_and_group(path: &Path, like: &fs::Metadata) -> io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::{MetadataExt, PermissionsExt};
        if fs::metadata(path)?.gid() != like.gid() {
            std::os::unix::fs::chown(path, None, Some(like.gid())).map_err(|e| {
                io::Error::new(e.kind(), format!("cannot keep the folder's group {} on the new set: {e}", like.gid()))
            })?;
        }
        fs::set_permissions(path, fs::Permissions::from_mode(like.mode() & 0o7777))?;
    }
    Ok(())
}

/// The staging folders (and replaced sets being removed) of this process, for the signal
/// handler; every change to them happens under this lock.
static ACTIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn active() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    ACTIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes a folder this program left: a staging folder (marked) as a whole, a replaced set
/// (with its manifest) file by file, only what the manifest owns. Anything else stays.
fn remove_leftover(folder: &Path) {
    if fs::symlink_metadata(folder.join(STAGING_MARKER)).is_ok_and(|m| m.is_file()) {
        let _ = fs::remove_dir_all(folder);
    } else if let Ok(Some(manifest)) = Manifest::read(folder) {
        remove_owned(folder, &manifest);
    }
}

/// Deletes the files `manifest` owns in `folder`, then the manifest and the folders that this
/// left empty; warns about what it could not remove.
fn remove_owned(folder: &Path, manifest: &Manifest) {
    for name in manifest.files.keys() {
        if manifest.owns(folder, name) {
            if let Err(e) = fs::remove_file(folder.join(name)) {
                warn(&format!("warning: could not remove {} of the replaced set: {e}", folder.join(name).display()));
            }
        }
    }
    let _ = fs::remove_file(folder.join(MANIFEST));
    if let Ok(mut entries) = walk(folder) {
        entries.reverse();
        for sub in entries.iter().filter(|e| e.ends_with('/')) {
            let _ = fs::remove_dir(folder.join(sub));
        }
    }
    if fs::remove_dir(folder).is_err() && folder.exists() {
        warn(&format!(
            "warning: the replaced set left files in {}; they are not this program's, remove them",
            folder.display()
        ));
    }
}

/// Whether the process `pid` is alive (a signal 0 reaches it, or it exists but is another
/// user's).
fn process_alive(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Ok(pid) = libc::pid_t::try_from(pid) else { return false };
        // SAFETY: signal 0 only checks that the process exists.
        unsafe { libc::kill(pid, 0) == 0 || io::Error::last_os_error().raw_os_error() == Some(libc::EPERM) }
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

/// Removes from `parent` the staging folders and replaced sets that runs of this program left
/// when they died (their process no longer exists), and nothing else.
fn clean_stale(parent: &Path) {
    let Ok(entries) = fs::read_dir(parent) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = name.strip_prefix(STAGING_PREFIX).or_else(|| name.strip_prefix(ASIDE_PREFIX)) else {
            continue;
        };
        let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<u32>().ok()) else { continue };
        if pid == std::process::id() || process_alive(pid) || !entry.file_type().is_ok_and(|t| t.is_dir()) {
            continue;
        }
        remove_leftover(&entry.path());
        if !entry.path().exists() {
            warn(&format!("removed {}, left by an interrupted run", entry.path().display()));
        }
    }
}

/// Blocks SIGINT, SIGTERM and SIGHUP in every thread and waits for them in one of its own:
/// on a signal it removes this process's staging folders (under the lock that guards them, so
/// never in the middle of a file or a swap), then dies of the signal as it would have.
/// Call first in `main`, before any other thread starts.
pub fn install_signal_cleanup() {
    #[cfg(unix)]
    // SAFETY: plain libc signal-mask calls on a local, initialised set; the waiting thread
    // only takes the lock, removes folders and re-raises the signal with its default action.
    unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
            libc::sigaddset(&mut set, sig);
        }
        if libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) != 0 {
            return;
        }
        std::thread::spawn(move || {
            let mut sig: libc::c_int = 0;
            while libc::sigwait(&set, &mut sig) != 0 {}
            {
                let folders = active();
                for folder in folders.iter() {
                    remove_leftover(folder);
                }
                libc::signal(sig, libc::SIG_DFL);
                let mut only: libc::sigset_t = std::mem::zeroed();
                libc::sigemptyset(&mut only);
                libc::sigaddset(&mut only, sig);
                libc::pthread_sigmask(libc::SIG_UNBLOCK, &only, std::ptr::null_mut());
                libc::raise(sig);
                libc::_exit(128 + sig);
            }
        });
    }
}

/// A fresh, marked staging folder of this process in `parent`, known to the signal handler
/// until dropped; dropping it removes it if it is still a staging folder.
struct Staging {
    path: PathBuf,
}

impl Staging {
    fn create(parent: &Path) -> io::Result<Self> {
        loop {
            let path = parent.join(format!("{STAGING_PREFIX}{}", unique_tag()));
            let mut folders = active();
            match fs::create_dir(&path) {
                Ok(()) => {}
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            }
            folders.push(path.clone());
            drop(folders);
            let staging = Staging { path };
            fs::write(staging.path.join(STAGING_MARKER), format!("pfc {}\n", std::process::id()))?;
            return Ok(staging);
        }
    }

    /// Writes `content` to `name` inside (creating its folders).
    fn add(&self, name: &Path, content: &[u8]) -> io::Result<()> {
        let target = self.path.join(name);
        let _lock = active();
        fs::create_dir_all(parent_of(&target))?;
        write_synced(&target, content)
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        let mut folders = active();
        remove_leftover(&self.path);
        // a staging folder that failed before its marker was written is still empty
        let _ = fs::remove_dir(&self.path);
        folders.retain(|p| p != &self.path);
    }
}

fn write_synced(path: &Path, content: &[u8]) -> io::Result<()> {
    let mut f = fs::File::create(path)?;
    f.write_all(content)?;
    f.sync_all()
}

/// `path`, or the path a link there names (the link stays; what it names is written). A link
/// to nothing is an error.
fn resolve(path: &Path) -> io::Result<PathBuf> {
    let is_link = fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    if is_link || path.file_name().is_none() {
        fs::canonicalize(path).map_err(|e| {
            io::Error::new(e.kind(), format!("{} is a link to something that does not exist ({e})", path.display()))
        })
    } else {
        Ok(path.to_path_buf())
    }
}

/// Whether `dir` is this repository's root (where the program was built from): its
/// `figures/` and `counterexamples/` are the report's own folders, under version control.
fn is_repository(dir: &Path) -> bool {
    let root = fs::canonicalize(env!("CARGO_MANIFEST_DIR"));
    matches!((fs::canonicalize(dir), root), (Ok(a), Ok(b)) if a == b)
}

/// What [`FileSet::write_into`] did.
pub struct Written {
    /// The files written.
    pub files: Vec<PathBuf>,
    /// The stale files removed (what earlier runs wrote and this one no longer does).
    pub removed: Vec<PathBuf>,
}

/// Files to write, by name relative to one folder (`/`-separated).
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

    fn manifest(&self, command: &str) -> Manifest {
        let mut m = Manifest::new(command);
        for (name, content) in &self.files {
            m.files.insert(name.display().to_string(), Record::of(content));
        }
        m
    }

    fn contains(&self, name: &str) -> bool {
        self.files.iter().any(|(n, _)| n.display().to_string() == name)
    }

    fn fill(&self, staging: &Staging) -> io::Result<()> {
        for (name, content) in &self.files {
            if name.file_name().is_none() || name.is_absolute() {
                return Err(io::Error::new(io::ErrorKind::InvalidInput, format!("{} names no file", name.display())));
            }
            staging.add(name, content)?;
        }
        Ok(())
    }

    /// Makes `dir` hold exactly this set, in one step: the files (and the manifest of
    /// `command`) are written into a staging folder beside `dir`, which is then swapped with
    /// `dir` (or renamed to it when `dir` does not exist) and the previous set removed. Until
    /// the swap `dir` is untouched, so a failure leaves the previous set whole; two runs at once
    /// leave one complete set. A link to a folder is followed (the folder it names is replaced,
    /// the link stays).
    ///
    /// An existing `dir` is replaced only when it is empty or holds nothing but what `command`
    /// wrote there (its manifest, byte for byte), and only when the user can write it (not
    /// read-only); the new folder keeps its mode and group. Returns the written files' paths.
    pub fn replace_dir(&self, dir: &Path, command: &str) -> io::Result<Vec<PathBuf>> {
        check_below_folders(dir)?;
        let dir = resolve(dir)?;
        check_not_root(&dir)?;
        if dir.file_name().is_none() {
            return Err(io::Error::new(io::ErrorKind::InvalidInput, "the output folder needs a name"));
        }
        let parent = parent_of(&dir);
        fs::create_dir_all(&parent)?;
        clean_stale(&parent);
        let old = if fs::symlink_metadata(&dir).is_ok() { Some(check_replaceable(&dir, command)?) } else { None };
        let staging = Staging::create(&parent)?;
        if let Some(meta) = &old {
            keep_mode_and_group(&staging.path, meta)?;
        }
        self.fill(&staging)?;
        staging.add(Path::new(MANIFEST), self.manifest(command).to_json().as_bytes())?;
        swap_into_place(&staging, &dir, command)?;
        Ok(self.files.iter().map(|(n, _)| dir.join(n)).collect())
    }

    /// Writes every file under `dir` (created if needed) for `command`, each staged first and
    /// renamed into place when all were written, and removes from the `prune` subfolders the
    /// files this set no longer contains. Outside this repository's root, only files an
    /// earlier run of `command` wrote (its manifest, byte for byte) are overwritten or removed:
    /// a folder where that would touch another file is refused before anything is written, and
    /// the manifest is updated. Returns what was written and removed.
    pub fn write_into(&self, dir: &Path, command: &str, prune: &[&str]) -> io::Result<Written> {
        check_below_folders(dir)?;
        check_is_folder(dir)?;
        fs::create_dir_all(dir)?;
        clean_stale(dir);
        let repository = is_repository(dir);
        let names = self.names();
        let old = if repository { None } else { folder_manifest(dir, command, prune, &names)? };
        let mut stale = Vec::new();
        for sub in prune {
            let folder = dir.join(sub);
            let entries = if folder.is_dir() { walk(&folder)? } else { vec![] };
            for entry in entries.into_iter().filter(|e| !e.ends_with('/')) {
                let name = format!("{sub}/{entry}");
                if !self.contains(&name) && (repository || old.as_ref().is_some_and(|m| m.owns(dir, &name))) {
                    stale.push(name);
                }
            }
        }
        let staging = Staging::create(dir)?;
        self.fill(&staging)?;
        if !repository {
            let mut manifest = old.unwrap_or_else(|| Manifest::new(command));
            manifest.files.retain(|name, _| !stale.contains(name));
            manifest.files.extend(self.manifest(command).files);
            staging.add(Path::new(MANIFEST), manifest.to_json().as_bytes())?;
        }
        // every rename, removal and the manifest in one step for the signal handler
        let _lock = active();
        let mut written = Vec::new();
        for (name, _) in &self.files {
            let target = dir.join(name);
            fs::create_dir_all(parent_of(&target))?;
            let staged = staging.path.join(name);
            if let Ok(meta) = fs::metadata(&target) {
                keep_mode_and_group(&staged, &meta)?;
            }
            fs::rename(&staged, &target)?;
            written.push(target);
        }
        let mut removed = Vec::new();
        for name in stale {
            fs::remove_file(dir.join(&name))?;
            removed.push(dir.join(name));
        }
        if !repository {
            fs::rename(staging.path.join(MANIFEST), dir.join(MANIFEST))?;
        }
        Ok(Written { files: written, removed })
    }
}

/// Checks, before a long run, that [`FileSet::write_into`] may write `names` into `dir` for
/// `command` and prune its `prune` subfolders: outside this repository's root, every file
/// that would be overwritten or removed must be one an earlier run of `command` wrote (its
/// manifest, byte for byte), and `dir` must be writable.
pub fn check_folder(dir: &Path, command: &str, prune: &[&str], names: &[String]) -> io::Result<()> {
    folder_manifest(dir, command, prune, names).map(|_| ())
}

/// [`check_folder`], returning the folder's manifest.
fn folder_manifest(dir: &Path, command: &str, prune: &[&str], names: &[String]) -> io::Result<Option<Manifest>> {
    check_below_folders(dir)?;
    check_is_folder(dir)?;
    if is_repository(dir) || !dir.exists() {
        return Ok(None);
    }
    check_writable(dir)?;
    let manifest = Manifest::read(dir)?;
    if let Some(m) = manifest.as_ref().filter(|m| m.written_by != command) {
        return Err(refused(format!(
            "{} holds the output of `{}`, not of `{command}`; choose another folder",
            dir.display(),
            m.written_by
        )));
    }
    let owned = |name: &str| manifest.as_ref().is_some_and(|m| m.owns(dir, name));
    let foreign = |name: &str, why: &str| {
        refused(format!(
            "{} holds `{name}`, which `{command}` did not write (no manifest lists it with these bytes) and {why}; \
             move it away or choose another folder",
            dir.display()
        ))
    };
    for name in names {
        if let Ok(meta) = fs::symlink_metadata(dir.join(name)) {
            if !owned(name) {
                return Err(foreign(name, "would overwrite"));
            }
            check_not_read_only(&dir.join(name), &meta)?;
        }
    }
    for sub in prune {
        let folder = dir.join(sub);
        if folder.is_dir() {
            for entry in walk(&folder)?.into_iter().filter(|e| !e.ends_with('/')) {
                let name = format!("{sub}/{entry}");
                if !owned(&name) {
                    return Err(foreign(&name, "would remove as stale"));
                }
            }
        }
    }
    Ok(manifest)
}

/// Checks, before a long run, that [`FileSet::replace_dir`] may replace `dir` for `command`
/// (a folder that does not exist yet may be created).
pub fn check_replaceable_dir(dir: &Path, command: &str) -> io::Result<()> {
    check_below_folders(dir)?;
    let dir = resolve(dir)?;
    check_not_root(&dir)?;
    if fs::symlink_metadata(&dir).is_ok() {
        check_replaceable(&dir, command)?;
    }
    Ok(())
}

/// An existing output folder may be replaced only if it is a writable folder that is empty or
/// holds nothing but what `command` wrote there. Returns its metadata. A folder that another
/// run replaces while it is checked (its manifest changed meanwhile) is checked again.
fn check_replaceable(dir: &Path, command: &str) -> io::Result<fs::Metadata> {
    for _ in 0..8 {
        let before = fs::read(dir.join(MANIFEST)).ok();
        let checked = check_replaceable_once(dir, command);
        if fs::read(dir.join(MANIFEST)).ok() == before {
            return checked;
        }
    }
    Err(io::Error::other("the output folder kept changing under concurrent runs"))
}

fn check_replaceable_once(dir: &Path, command: &str) -> io::Result<fs::Metadata> {
    let meta = fs::symlink_metadata(dir)?;
    if !meta.is_dir() {
        return Err(refused("it exists and is not a folder; choose a new or empty folder".into()));
    }
    check_writable(dir)?;
    check_writable(&parent_of(dir))?;
    let manifest = Manifest::read(dir)?;
    if manifest.is_none() {
        // no manifest: any entry is foreign, found without walking the tree below
        if let Some(entry) = fs::read_dir(dir)?.next().transpose()? {
            return Err(refused(format!(
                "it holds `{}` and no manifest says that `{command}` wrote it, and it is replaced as a whole; \
                 choose a new or empty folder",
                entry.file_name().to_string_lossy()
            )));
        }
    }
    let entries: Vec<String> = walk(dir)?.into_iter().filter(|e| e != MANIFEST).collect();
    if entries.is_empty() {
        return Ok(meta);
    }
    let Some(m) = manifest else {
        return Err(refused(format!(
            "it holds `{}` and no manifest says that `{command}` wrote it, and it is replaced as a whole; \
             choose a new or empty folder",
            entries[0]
        )));
    };
    if m.written_by != command {
        return Err(refused(format!(
            "it holds the output of `{}`, not of `{command}`; choose a new or empty folder",
            m.written_by
        )));
    }
    if let Some(other) = entries.iter().find(|e| !e.ends_with('/') && !m.owns(dir, e)) {
        return Err(refused(format!(
            "it holds `{other}`, which `{command}` did not write (or which was changed since), and it is replaced \
             as a whole; choose a new or empty folder"
        )));
    }
    Ok(meta)
}

/// Puts the filled staging folder at `dir` in one step and removes the previous set.
fn swap_into_place(staging: &Staging, dir: &Path, command: &str) -> io::Result<()> {
    let _ = fs::remove_file(staging.path.join(STAGING_MARKER));
    for _ in 0..8 {
        let lock = active();
        if fs::symlink_metadata(dir).is_err() {
            match fs::rename(&staging.path, dir) {
                Ok(()) => return Ok(()),
                // another run put its set there first: replace it below
                Err(_) if dir.exists() => {}
                Err(e) => return Err(e),
            }
        }
        drop(lock);
        check_replaceable(dir, command)?;
        let lock = active();
        if exchange(&staging.path, dir)? {
            // the staging path now holds the previous set (no marker): removed by its manifest
            drop(lock);
            remove_replaced(&staging.path);
            return Ok(());
        }
        // no atomic exchange: move the old set aside, put the new one in, restore on failure
        let aside = parent_of(dir).join(format!("{ASIDE_PREFIX}{}", unique_tag()));
        match fs::rename(dir, &aside) {
            Ok(()) => {}
            Err(_) if !dir.exists() => continue,
            Err(e) => return Err(e),
        }
        match fs::rename(&staging.path, dir) {
            Ok(()) => {
                drop(lock);
                remove_replaced(&aside);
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

/// Removes a replaced set by its own manifest (the set that was in place when swapped, which
/// may be another run's); an empty folder without one goes too.
fn remove_replaced(folder: &Path) {
    match Manifest::read(folder) {
        Ok(Some(manifest)) => remove_owned(folder, &manifest),
        _ => {
            if fs::remove_dir(folder).is_err() {
                warn(&format!(
                    "warning: the replaced folder {} holds files that are not this program's",
                    folder.display()
                ));
            }
        }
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

/// Checks, before a long run, that [`write_file`] may write `path`: nothing is there, or a
/// file whose text `replaceable` accepts (a link is followed; a link to nothing is refused).
pub fn check_file(path: &Path, what: &str, replaceable: &dyn Fn(&str) -> bool) -> io::Result<()> {
    checked_file(path, what, replaceable).map(|_| ())
}

/// [`check_file`], returning the file to write and the metadata of the one it replaces.
fn checked_file(
    path: &Path,
    what: &str,
    replaceable: &dyn Fn(&str) -> bool,
) -> io::Result<(PathBuf, Option<fs::Metadata>)> {
    check_below_folders(path)?;
    let target = resolve(path)?;
    let folder = parent_of(&target);
    if !folder.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::NotFound,
            format!("the folder {} of {} does not exist; create it first", folder.display(), target.display()),
        ));
    }
    let existing = fs::symlink_metadata(&target).ok();
    if let Some(meta) = &existing {
        let text = if meta.is_file() {
            pfc_models::scenario::read_capped(&target, 64 << 20, "the existing file").ok()
        } else {
            None
        };
        if !text.is_some_and(|t| replaceable(&t)) {
            return Err(refused(format!(
                "{} exists and is not a {what}; it is never overwritten: remove it or choose another path",
                target.display()
            )));
        }
        check_not_read_only(&target, meta)?;
    }
    Ok((target, existing))
}

/// Writes one file atomically (staged beside it, then renamed over it): a link is followed
/// (the file it names is written, the link stays), an existing file is replaced only when
/// `replaceable` accepts its text (e.g. it is a certificate), and keeps its mode and group.
/// `what` names the kind of file in the refusal.
pub fn write_file(path: &Path, content: &[u8], what: &str, replaceable: &dyn Fn(&str) -> bool) -> io::Result<PathBuf> {
    let (target, existing) = checked_file(path, what, replaceable)?;
    let name = target
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, format!("{} names no file", path.display())))?;
    let parent = parent_of(&target);
    clean_stale(&parent);
    let staging = Staging::create(&parent)?;
    staging.add(Path::new(name), content)?;
    let staged = staging.path.join(name);
    if let Some(meta) = &existing {
        keep_mode_and_group(&staged, meta)?;
    }
    let _lock = active();
    fs::rename(&staged, &target)?;
    Ok(target)
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn write_into_removes_only_stale_files_an_earlier_run_wrote() {
        let dir = scratch("write-into");
        let mut old = FileSet::new();
        old.add("figures/a.svg", "a");
        old.add("figures/b.svg", "b");
        old.add("keep.md", "k");
        old.write_into(&dir, "pfc test", &["figures"]).unwrap();
        let mut new = FileSet::new();
        new.add("figures/a.svg", "a2");
        let w = new.write_into(&dir, "pfc test", &["figures", "counterexamples"]).unwrap();
        assert_eq!(w.removed, vec![dir.join("figures/b.svg")]);
        assert!(dir.join("figures/a.svg").is_file() && dir.join("keep.md").is_file());
        assert_eq!(listing(&dir), [MANIFEST, "figures", "keep.md"], "no staging folder left");
        // a file the user put there is neither overwritten nor removed: the run is refused
        fs::write(dir.join("figures/notes.md"), "mine").unwrap();
        let e = new.write_into(&dir, "pfc test", &["figures"]).err().unwrap().to_string();
        assert!(e.contains("notes.md"), "{e}");
        fs::remove_file(dir.join("figures/notes.md")).unwrap();
        fs::write(dir.join("figures/a.svg"), "edited").unwrap();
        let e = new.write_into(&dir, "pfc test", &[]).err().unwrap().to_string();
        assert!(e.contains("figures/a.svg"), "an edited output is the user's now: {e}");
        assert_eq!(fs::read_to_string(dir.join("figures/a.svg")).unwrap(), "edited");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn replace_dir_swaps_whole_sets_and_a_failure_keeps_the_previous_one() {
        let root = scratch("replace");
        let dir = root.join("run");
        let mut first = FileSet::new();
        first.add("a.txt", "1");
        first.add("b.txt", "1");
        first.replace_dir(&dir, "pfc test").unwrap();
        let mut second = FileSet::new();
        second.add("a.txt", "2");
        second.add("c.txt", "2");
        second.replace_dir(&dir, "pfc test").unwrap();
        assert_eq!(listing(&dir), [MANIFEST, "a.txt", "c.txt"], "the old b.txt belongs to the replaced set");
        assert_eq!(fs::read_to_string(dir.join("a.txt")).unwrap(), "2");
        // a set that fails half-way (a file name the system refuses) leaves the previous set whole
        let mut broken = FileSet::new();
        broken.add("a.txt", "3");
        broken.add("bad\0name", "3");
        assert!(broken.replace_dir(&dir, "pfc test").is_err());
        assert_eq!(listing(&dir), [MANIFEST, "a.txt", "c.txt"]);
        assert_eq!(fs::read_to_string(dir.join("a.txt")).unwrap(), "2");
        assert_eq!(listing(&root), ["run"], "no staging folder left beside the target");
        #[cfg(unix)]
        {
            let link = root.join("link");
            std::os::unix::fs::symlink(&dir, &link).unwrap();
            first.replace_dir(&link, "pfc test").unwrap();
            assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link stays a link");
            assert_eq!(listing(&dir), [MANIFEST, "a.txt", "b.txt"]);
            fs::remove_file(&link).unwrap();
        }
        let e = second.replace_dir(&dir, "pfc other").unwrap_err().to_string();
        assert!(e.contains("pfc test"), "another command's folder is not replaced: {e}");
        fs::write(dir.join("notes.md"), "mine").unwrap();
        let e = second.replace_dir(&dir, "pfc test").unwrap_err().to_string();
        assert!(e.contains("notes.md"), "{e}");
        assert_eq!(fs::read_to_string(dir.join("notes.md")).unwrap(), "mine");
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn stale_staging_folders_of_dead_runs_are_removed_and_nothing_else() {
        let root = scratch("stale");
        // a process id that is certainly dead: a child that has exited
        let dead = std::process::Command::new("true").spawn().unwrap();
        let pid = dead.id();
        let mut child = dead;
        child.wait().unwrap();
        let stale = root.join(format!("{STAGING_PREFIX}{pid}-0-1"));
        fs::create_dir_all(&stale).unwrap();
        fs::write(stale.join(STAGING_MARKER), format!("pfc {pid}\n")).unwrap();
        fs::write(stale.join("timeseries.csv"), "half").unwrap();
        let unmarked = root.join(format!("{STAGING_PREFIX}{pid}-0-2"));
        fs::create_dir_all(&unmarked).unwrap();
        fs::write(unmarked.join("mine.txt"), "mine").unwrap();
        clean_stale(&root);
        assert!(!stale.exists(), "the dead run's staging folder is removed");
        assert!(unmarked.join("mine.txt").is_file(), "a folder without the marker is not ours");
        fs::remove_dir_all(&root).unwrap();
    }
}
