//! A disk that fills mid-run: the run stops with a message that names the file and says what
//! to do, every finished case's record stays intact, and running the same command again
//! (with room) resumes and gives the outputs of an uninterrupted run, byte for byte.
//!
//! Two ways to fill it: a file-size limit (`RLIMIT_FSIZE`, any user, always run), and, where
//! this process may mount one (root, as in CI), a small tmpfs that really runs out of space.

use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::Command;

/// Four steady cases of 4 s, one at a time, the third with its time series (about 100 kB of
/// CSV; a case record is under 10 kB).
const SPEC: &str = "name = \"disk-full\"\nwind_speeds = [6.0, 8.0, 10.0, 12.0]\nduration_s = 4.0\ntransient_s = 1.0\ndt_s = 0.0125\ntimeseries = [\"ws10.00_s0\"]\ntimeseries_format = [\"csv\"]\n";

/// `gale run` of `spec` into `out`, under a file-size limit (B) where given. `--force`: the
/// pre-flight would refuse the tmpfs run (it is too small, which is the point), and a disk
/// that fills from elsewhere mid-run is what is tested.
fn gale(spec: &Path, out: &Path, fsize_limit: Option<u64>) -> (bool, String) {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gale"));
    c.args([
        "run",
        "--backend",
        "cpu",
        "--quiet",
        "--force",
        "--batch",
        "1",
    ])
    .arg(spec)
    .arg("--out")
    .arg(out);
    if let Some(limit) = fsize_limit {
        // SAFETY: only async-signal-safe calls between fork and exec.
        unsafe {
            c.pre_exec(move || {
                // A write past the limit then fails with EFBIG instead of killing the process.
                libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
                let r = libc::rlimit {
                    rlim_cur: limit,
                    rlim_max: limit,
                };
                if libc::setrlimit(libc::RLIMIT_FSIZE, &r) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
    }
    let o = c.output().unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The files that must come out identical (the summary holds wall times, so it is left out).
fn outputs(out: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v = Vec::new();
    for rel in [
        "cases.csv",
        "bins.csv",
        "lifetime.csv",
        "timeseries/ws10.00_s0.csv",
    ] {
        v.push((rel.to_string(), std::fs::read(out.join(rel)).unwrap()));
    }
    let mut ids: Vec<_> = std::fs::read_dir(out.join("cases"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    ids.sort();
    for id in ids {
        v.push((
            id.clone(),
            std::fs::read(out.join("cases").join(&id)).unwrap(),
        ));
    }
    v
}

/// After the failed run in `out`: the first two cases finished and intact, the third not
/// marked finished, no temporary file left; then the resumed run equals `reference`.
fn check_stopped_then_resume(spec: &Path, out: &Path, err: &str, reference: &[(String, Vec<u8>)]) {
    assert!(
        err.contains("ws10.00_s0.csv") && err.contains("run the same command again"),
        "the message must name the file and say what to do: {err}"
    );
    for id in ["ws06.00_s0", "ws08.00_s0"] {
        let text = std::fs::read_to_string(out.join("cases").join(format!("{id}.json"))).unwrap();
        let want = &reference
            .iter()
            .find(|(n, _)| n == &format!("{id}.json"))
            .unwrap()
            .1;
        assert_eq!(text.as_bytes(), &want[..], "{id} was not left intact");
    }
    assert!(!out.join("cases/ws10.00_s0.json").exists());
    let leftovers: Vec<_> = walk(out)
        .into_iter()
        .filter(|p| p.contains(".tmp."))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    let (ok, err) = gale(spec, out, None);
    assert!(ok, "resumption failed: {err}");
    assert_eq!(outputs(out), reference, "the resumed outputs differ");
}

fn walk(dir: &Path) -> Vec<String> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        if e.path().is_dir() {
            v.extend(walk(&e.path()));
        } else {
            v.push(e.path().display().to_string());
        }
    }
    v
}

fn reference(dir: &Path) -> (std::path::PathBuf, Vec<(String, Vec<u8>)>) {
    let spec = dir.join("spec.toml");
    std::fs::write(&spec, SPEC).unwrap();
    let (ok, err) = gale(&spec, &dir.join("reference"), None);
    assert!(ok, "reference run failed: {err}");
    (spec, outputs(&dir.join("reference")))
}

#[test]
fn a_file_size_limit_mid_run_stops_cleanly_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, reference) = reference(dir.path());
    let out = dir.path().join("limited");
    let (ok, err) = gale(&spec, &out, Some(40 << 10));
    assert!(!ok, "the run should have stopped at the time series");
    assert!(err.contains("file size limit"), "{err}");
    check_stopped_then_resume(&spec, &out, &err, &reference);
}

#[test]
fn a_full_tmpfs_mid_run_stops_cleanly_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, reference) = reference(dir.path());
    let mnt = dir.path().join("small");
    std::fs::create_dir(&mnt).unwrap();
    // Room for run.json and a few records (tmpfs counts 4 kB pages), not for the series.
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=96k", "tmpfs"])
        .arg(&mnt)
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!(
            "SKIPPED: cannot mount a tmpfs here (needs root); the file-size-limit test covers the same path"
        );
        return;
    }
    let out = mnt.join("out");
    let (ok, err) = gale(&spec, &out, None);
    // Move the stopped run to a disk with room, then resume it there.
    let moved = dir.path().join("moved");
    let copy = Command::new("cp").arg("-a").arg(&out).arg(&moved).status();
    let _ = Command::new("umount").arg(&mnt).status();
    assert!(!ok, "the run should have run out of space");
    assert!(err.contains("the disk is full"), "{err}");
    assert!(copy.unwrap().success());
    check_stopped_then_resume(&spec, &moved, &err, &reference);
}

/// A directory that turns read-only between cases (a remounted tmpfs, where this process may
/// mount one): the run stops with a message saying the directory cannot be written, the
/// finished records stay, and once it is writable again the same command finishes the run.
#[test]
fn a_directory_turned_read_only_stops_cleanly_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, reference) = reference(dir.path());
    let mnt = dir.path().join("ro");
    std::fs::create_dir(&mnt).unwrap();
    let mount = |opts: &str| {
        Command::new("mount")
            .args(["-t", "tmpfs", "-o", opts, "tmpfs"])
            .arg(&mnt)
            .status()
            .is_ok_and(|s| s.success())
    };
    if !mount("size=4m") {
        eprintln!("SKIPPED: cannot mount a tmpfs here (needs root)");
        return;
    }
    let out = mnt.join("out");
    // The first two cases finished, as an interrupted run leaves them.
    std::fs::create_dir_all(out.join("cases")).unwrap();
    let src = dir.path().join("reference");
    std::fs::copy(src.join("run.json"), out.join("run.json")).unwrap();
    for id in ["ws06.00_s0", "ws08.00_s0"] {
        let f = format!("{id}.json");
        std::fs::copy(src.join("cases").join(&f), out.join("cases").join(&f)).unwrap();
    }
    let remount = |opts: &str| {
        Command::new("mount")
            .args(["-o", &format!("remount,{opts}")])
            .arg(&mnt)
            .status()
            .is_ok_and(|s| s.success())
    };
    assert!(remount("ro"));
    let (ok, err) = gale(&spec, &out, None);
    assert!(remount("rw"));
    let moved = dir.path().join("moved");
    let copied = Command::new("cp").arg("-a").arg(&out).arg(&moved).status();
    let _ = Command::new("umount").arg(&mnt).status();
    assert!(!ok, "the run should have stopped");
    assert!(
        err.contains("cannot be written") && err.contains("Read-only file system"),
        "{err}"
    );
    assert!(copied.unwrap().success());
    assert!(!moved.join("cases/ws10.00_s0.json").exists());
    let (ok, err) = gale(&spec, &moved, None);
    assert!(ok, "resumption failed: {err}");
    assert_eq!(outputs(&moved), reference, "the resumed outputs differ");
}
