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

/// A run's standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code 2, a message that mentions `says`, no panic and no abort.
pub fn refused(o: &Output, says: &str, what: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{what}: exit {:?}: {err}", o.status);
    assert!(err.contains(says), "{what}: message `{err}` should mention `{says}`");
    assert!(!err.contains("panicked") && !err.contains("memory allocation"), "{what}: {err}");
}

/// The names in `dir`, sorted (hidden ones included).
pub fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

/// Writes `text` to `dir/file` and returns the path.
pub fn write(dir: &Path, file: &str, text: &str) -> String {
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// The longest a guarded run may take before it counts as a hang.
pub const HANG: std::time::Duration = std::time::Duration::from_secs(60);

/// Runs the built `pfc` in `dir` with the extra environment `env`, guarded: at most 4 GiB of
/// address space (a run that would exhaust memory fails at once instead of taking the machine)
/// and `limit` of wall time (a run that hangs is killed, and the test fails saying so).
pub fn pfc_guarded(dir: &Path, args: &[&str], env: &[(&str, &str)], limit: std::time::Duration) -> Output {
    pfc_capped(dir, args, env, limit, 4 << 30)
}

/// [`pfc_guarded`] with at most `address_space` bytes of address space.
pub fn pfc_capped(
    dir: &Path,
    args: &[&str],
    env: &[(&str, &str)],
    limit: std::time::Duration,
    address_space: u64,
) -> Output {
    use std::io::Read;
    use std::os::unix::process::CommandExt;
    use std::process::Stdio;
    let mut command = Command::new(env!("CARGO_BIN_EXE_pfc"));
    command.args(args).current_dir(dir).stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped());
    for (k, v) in env {
        command.env(k, v);
    }
    // SAFETY: setrlimit is async-signal-safe; nothing else runs between fork and exec.
    unsafe {
        command.pre_exec(move || {
            let cap = libc::rlimit { rlim_cur: address_space, rlim_max: address_space };
            libc::setrlimit(libc::RLIMIT_AS, &cap);
            Ok(())
        });
    }
    let mut child = command.spawn().expect("the binary runs");
    let pipe = |r: Option<Box<dyn Read + Send>>| {
        let mut r = r.expect("piped");
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            let _ = r.read_to_end(&mut bytes);
            bytes
        })
    };
    let out = pipe(child.stdout.take().map(|s| Box::new(s) as Box<dyn Read + Send>));
    let err = pipe(child.stderr.take().map(|s| Box::new(s) as Box<dyn Read + Send>));
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("waitable") {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("`pfc {}` did not finish within {limit:?}: it hangs", args.join(" "));
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    Output { status, stdout: out.join().unwrap(), stderr: err.join().unwrap() }
}
