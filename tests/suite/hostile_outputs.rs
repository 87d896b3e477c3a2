//! Hostile output folders, round two: a command never touches a file it did not write (it
//! knows its own exactly, from the manifest it wrote), leaves no staging folder behind when
//! killed, keeps the mode and group of what it replaces, and refuses what the user could not
//! write.

use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::common::{listing, pfc_guarded, refused, scratch, stderr, write, HANG, SHORT};

const MANIFEST: &str = ".pfc-manifest.json";
const OUTPUTS: [&str; 6] = ["alpha.svg", "cost.svg", "speed.svg", "summary.json", "timeseries.csv", "trajectories.svg"];

fn run(dir: &Path, args: &[&str]) -> Output {
    pfc_guarded(dir, args, &[], HANG)
}

fn hidden(dir: &Path) -> Vec<String> {
    listing(dir).into_iter().filter(|n| n.starts_with('.')).collect()
}

fn simulate(dir: &Path, scenario: &str, out: &Path) -> Output {
    run(dir, &["simulate", "--scenario", scenario, "--out", out.to_str().unwrap()])
}

#[test]
fn an_out_folder_is_replaced_only_when_its_manifest_says_this_command_wrote_all_of_it() {
    let dir = scratch("manifest");
    let scenario = write(&dir, "s.toml", SHORT);
    let out = dir.join("out");
    assert!(simulate(&dir, &scenario, &out).status.success());
    let mut expected: Vec<String> = OUTPUTS.iter().map(|s| s.to_string()).collect();
    expected.insert(0, MANIFEST.into());
    assert_eq!(listing(&out), expected);
    // a user's file, whatever its name (`.partial` was once taken for a leftover), is kept
    std::fs::write(out.join("notes.partial"), "mine").unwrap();
    refused(&simulate(&dir, &scenario, &out), "notes.partial", "a .partial file");
    let link = dir.join("link");
    std::os::unix::fs::symlink(&out, &link).unwrap();
    refused(&simulate(&dir, &scenario, &link), "notes.partial", "through a symlinked --out");
    assert_eq!(std::fs::read_to_string(out.join("notes.partial")).unwrap(), "mine");
    std::fs::remove_file(out.join("notes.partial")).unwrap();
    // an output edited since is the user's now
    std::fs::write(out.join("summary.json"), "{\"mine\": true}").unwrap();
    refused(&simulate(&dir, &scenario, &out), "summary.json", "an edited output");
    assert_eq!(std::fs::read_to_string(out.join("summary.json")).unwrap(), "{\"mine\": true}");
    // files named like outputs, without a manifest, are not this command's
    let bare = dir.join("bare");
    std::fs::create_dir(&bare).unwrap();
    std::fs::write(bare.join("summary.json"), "mine").unwrap();
    refused(&simulate(&dir, &scenario, &bare), "summary.json", "no manifest");
    // through the link, the folder it names is replaced and the link stays
    std::fs::remove_dir_all(&out).unwrap();
    assert!(simulate(&dir, &scenario, &out).status.success());
    assert!(simulate(&dir, &scenario, &link).status.success());
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(listing(&out), expected);
    assert!(hidden(&dir).is_empty(), "{:?}", hidden(&dir));
}

#[test]
fn report_out_refuses_a_folder_with_files_it_did_not_write_before_running_the_checkers() {
    let dir = scratch("report-out");
    let full = dir.join("full");
    std::fs::create_dir_all(full.join("figures")).unwrap();
    std::fs::write(full.join("figures/notes.md"), "mine").unwrap();
    let start = Instant::now();
    let o = run(&dir, &["report", "--quick", "--out", full.to_str().unwrap()]);
    refused(&o, "figures/notes.md", "a note in figures/");
    assert!(start.elapsed() < Duration::from_secs(10), "refused only after {:?}", start.elapsed());
    assert_eq!(std::fs::read_to_string(full.join("figures/notes.md")).unwrap(), "mine");
    assert_eq!(listing(&full.join("figures")), ["notes.md"]);
    // `--only` never overwrites a file it did not write, and replaces its own
    let only = dir.join("only");
    std::fs::create_dir_all(only.join("figures")).unwrap();
    std::fs::write(only.join("figures/cperp-cost.svg"), "my drawing").unwrap();
    let args = ["report", "--only", "cperp", "--quick", "--out"];
    let mut with_out = args.to_vec();
    with_out.push(only.to_str().unwrap());
    refused(&run(&dir, &with_out), "figures/cperp-cost.svg", "a user's file named like a figure");
    assert_eq!(std::fs::read_to_string(only.join("figures/cperp-cost.svg")).unwrap(), "my drawing");
    let fresh = dir.join("fresh");
    let mut with_out = args.to_vec();
    with_out.push(fresh.to_str().unwrap());
    for round in 0..2 {
        let o = run(&dir, &with_out);
        assert!(o.status.success(), "round {round}: {}", stderr(&o));
    }
    assert!(fresh.join(MANIFEST).is_file() && fresh.join("cperp.md").is_file());
}

/// A process id that is certainly not running: a child that has exited.
fn dead_pid() -> u32 {
    let mut child = Command::new("true").spawn().unwrap();
    let pid = child.id();
    child.wait().unwrap();
    pid
}

#[test]
fn staging_folders_of_killed_runs_are_removed_by_the_next_run_and_by_the_signal_itself() {
    let dir = scratch("staging");
    let scenario = write(&dir, "s.toml", SHORT);
    let out = dir.join("out");
    let pid = dead_pid();
    let stale = dir.join(format!(".pfc-stage-{pid}-0-1"));
    std::fs::create_dir(&stale).unwrap();
    std::fs::write(stale.join(".pfc-staging"), format!("pfc {pid}\n")).unwrap();
    std::fs::write(stale.join("timeseries.csv"), "half").unwrap();
    let foreign = dir.join(format!(".pfc-stage-{pid}-0-2"));
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("mine.txt"), "mine").unwrap();
    assert!(simulate(&dir, &scenario, &out).status.success());
    assert!(!stale.exists(), "the dead run's staging folder is removed");
    assert!(foreign.join("mine.txt").is_file(), "a folder that is not marked as this program's is kept");
    std::fs::remove_dir_all(&foreign).unwrap();
    // a run killed while it writes leaves no staging folder: a long run with many samples
    let big = SHORT.replace("duration = 30.0\ndt = 0.05", "duration = 1200.0\ndt = 0.05\noutput_every = 1");
    let scenario = write(&dir, "big.toml", &big);
    let mut caught = 0;
    for _ in 0..20 {
        let target = dir.join("killed");
        let mut child = Command::new(env!("CARGO_BIN_EXE_pfc"))
            .args(["simulate", "--scenario", &scenario, "--out", target.to_str().unwrap()])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let start = Instant::now();
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if !hidden(&dir).is_empty() {
                // SAFETY: signalling our own child.
                unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
                let status = child.wait().unwrap();
                use std::os::unix::process::ExitStatusExt;
                if status.signal() == Some(libc::SIGTERM) {
                    caught += 1;
                }
                break status;
            }
            assert!(start.elapsed() < HANG, "the run hangs");
        };
        assert!(hidden(&dir).is_empty(), "left behind after {status:?}: {:?}", hidden(&dir));
        if target.exists() {
            let mut expected: Vec<String> = OUTPUTS.iter().map(|s| s.to_string()).collect();
            expected.insert(0, MANIFEST.into());
            assert_eq!(listing(&target), expected, "a whole set or none");
            std::fs::remove_dir_all(&target).unwrap();
        }
        if caught >= 3 {
            break;
        }
    }
    assert!(caught >= 1, "never caught a run in its write phase");
}

#[test]
fn a_replaced_folder_keeps_its_mode_and_group_and_a_read_only_one_is_refused() {
    let dir = scratch("mode");
    let scenario = write(&dir, "s.toml", SHORT);
    let out = dir.join("out");
    assert!(simulate(&dir, &scenario, &out).status.success());
    // SAFETY: plain id queries.
    let (root, groups) = unsafe {
        let mut list = vec![0 as libc::gid_t; 64];
        let k = libc::getgroups(64, list.as_mut_ptr());
        list.truncate(k.max(0) as usize);
        (libc::geteuid() == 0, list)
    };
    let current = std::fs::metadata(&out).unwrap().gid();
    let group = if root { Some(4242) } else { groups.into_iter().find(|g| *g != current) };
    if let Some(g) = group {
        std::os::unix::fs::chown(&out, None, Some(g)).unwrap();
    }
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o2770)).unwrap();
    let before = std::fs::metadata(&out).unwrap();
    assert!(simulate(&dir, &scenario, &out).status.success());
    let after = std::fs::metadata(&out).unwrap();
    assert_eq!(after.mode() & 0o7777, 0o2770, "the mode, setgid bit included, is kept");
    assert_eq!(after.gid(), before.gid(), "the group is kept");
    if group.is_some() {
        assert_eq!(std::fs::metadata(out.join("summary.json")).unwrap().gid(), before.gid(), "files get the group");
    }
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o555)).unwrap();
    let summary = std::fs::read(out.join("summary.json")).unwrap();
    refused(&simulate(&dir, &scenario, &out), "read-only", "a read-only folder");
    assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), summary, "left whole");
    assert!(hidden(&dir).is_empty(), "no hidden set left: {:?}", hidden(&dir));
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o755)).unwrap();
}

#[test]
fn certificate_out_never_overwrites_a_file_that_is_not_a_certificate() {
    let dir = scratch("certificate-out");
    let design = |path: &Path, gain: &str| {
        run(
            &dir,
            &["max-delay", "--n", "4", "--gain", gain, "--tau-lo", "0", "--certificate-out", path.to_str().unwrap()],
        )
    };
    let notes = dir.join("notes.txt");
    std::fs::write(&notes, "my notes").unwrap();
    let start = Instant::now();
    refused(&design(&notes, "5e-3"), "not a certificate", "a text file");
    assert!(start.elapsed() < Duration::from_secs(5), "refused before the search: {:?}", start.elapsed());
    let link = dir.join("link.json");
    std::os::unix::fs::symlink(&notes, &link).unwrap();
    refused(&design(&link, "5e-3"), "not a certificate", "a link to a text file");
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "my notes");
    let dangling = dir.join("dangling.json");
    std::os::unix::fs::symlink(dir.join("nothing"), &dangling).unwrap();
    refused(&design(&dangling, "5e-3"), "does not exist", "a dangling link");
    // a certificate is replaced, atomically, with nothing left beside it
    let cert = dir.join("cert.json");
    assert!(design(&cert, "5e-3").status.success());
    let first = std::fs::read_to_string(&cert).unwrap();
    std::fs::set_permissions(&cert, std::fs::Permissions::from_mode(0o640)).unwrap();
    assert!(design(&cert, "4e-3").status.success());
    assert_ne!(std::fs::read_to_string(&cert).unwrap(), first);
    assert_eq!(std::fs::metadata(&cert).unwrap().mode() & 0o777, 0o640, "its mode is kept");
    assert!(hidden(&dir).is_empty(), "{:?}", hidden(&dir));
    // a certificate made read-only is not replaced
    std::fs::set_permissions(&cert, std::fs::Permissions::from_mode(0o444)).unwrap();
    let kept = std::fs::read_to_string(&cert).unwrap();
    refused(&design(&cert, "5e-3"), "read-only", "a read-only certificate");
    assert_eq!(std::fs::read_to_string(&cert).unwrap(), kept);
}

#[test]
fn a_closed_or_full_stdout_is_exit_code_2_and_says_what_was_written() {
    let dir = scratch("stdout");
    let scenario = write(&dir, "s.toml", SHORT);
    let out = dir.join("out");
    let closed = |args: &[&str]| {
        use std::os::unix::process::CommandExt;
        let mut command = Command::new(env!("CARGO_BIN_EXE_pfc"));
        command.args(args).stderr(Stdio::piped());
        // SAFETY: close is async-signal-safe.
        unsafe {
            command.pre_exec(|| {
                libc::close(1);
                Ok(())
            });
        }
        command.output().unwrap()
    };
    let o = closed(&["simulate", "--scenario", &scenario, "--out", out.to_str().unwrap()]);
    refused(&o, "standard output is closed", ">&-");
    assert!(stderr(&o).contains("was written in full"), "{}", stderr(&o));
    refused(&closed(&["--help"]), "standard output is closed", "--help >&-");
    let full = |args: &[&str]| {
        let f = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        Command::new(env!("CARGO_BIN_EXE_pfc")).args(args).stdout(f).output().unwrap()
    };
    let o = full(&["simulate", "--scenario", &scenario, "--out", out.to_str().unwrap()]);
    refused(&o, "cannot write to standard output", "/dev/full");
    assert!(stderr(&o).contains(&format!("the output folder {} was written", out.display())), "{}", stderr(&o));
    let cert = dir.join("cert.json");
    let o = full(&[
        "max-delay",
        "--n",
        "4",
        "--gain",
        "5e-3",
        "--tau-lo",
        "0",
        "--certificate-out",
        cert.to_str().unwrap(),
    ]);
    refused(&o, "cannot write to standard output", "/dev/full");
    assert!(stderr(&o).contains(&format!("the certificate {} was written", cert.display())), "{}", stderr(&o));
}
