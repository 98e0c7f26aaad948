//! The resource pre-flight and output confinement: a spec says what it will cost before it
//! runs, a spec beyond the bounds is refused with its figures (and nothing is written), a
//! dry run runs nothing, and no name from a spec can leave the output directory.

use std::path::Path;
use std::process::Command;

use gale::ensemble::Spec;
use gale::ensemble::preflight::{self, FreeSpace, MAX_CASE_S};

fn gale(args: &[&str]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_gale"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn a_billion_second_case_is_refused_with_the_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("typo.toml");
    std::fs::write(
        &spec,
        "name = \"typo\"\nwind_speeds = [8.0, 12.0]\nduration_s = 1e9\ndt_s = 0.0125\nturbulence_class = \"B\"\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let (ok, _, err) = gale(&[
        "run",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!ok, "a 1e9 s case must be refused");
    // The figures: 8e10 steps per case, terabytes of spilled turbulence, the bound.
    assert!(err.contains("80000000000 steps"), "{err}");
    assert!(err.contains("TB of turbulence"), "{err}");
    assert!(
        err.contains(&format!("beyond the bound of {MAX_CASE_S} s")),
        "{err}"
    );
    assert!(err.contains("--force"), "{err}");
    assert!(!out.exists(), "a refused run must write nothing");
}

#[test]
fn a_dry_run_prints_the_case_table_and_runs_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let (ok, stdout, err) = gale(&[
        "run",
        "--dry-run",
        "--shard",
        "2/3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    // ensembles/quick.toml: 9 wind speeds × 2 seeds, so shard 2/3 holds 6 cases.
    let rows: Vec<&str> = stdout.lines().collect();
    assert_eq!(rows[0], "case,wind_speed,seed_index,seed,done");
    assert_eq!(rows.len(), 1 + 6, "{stdout}");
    assert!(rows[1].starts_with("ws04.00_s1,4,1,"), "{}", rows[1]);
    assert!(err.contains("6 cases (0 done)"), "{err}");
    assert!(err.contains("memory:") && err.contains("time:"), "{err}");
    assert!(!out.exists(), "a dry run must write nothing");
}

/// The estimate of the output directory's size holds the real size within a factor of two,
/// with every time-series format written.
#[test]
fn the_disk_estimate_is_within_a_factor_of_two() {
    let dir = tempfile::tempdir().unwrap();
    let text = "name = \"sizes\"\nwind_speeds = [6.0, 8.0, 10.0]\nseeds = 2\nduration_s = 6.0\ntransient_s = 1.0\ndt_s = 0.0125\ndecimation = 2\ntimeseries = [\"ws06.00_s0\", \"ws10.00_s1\"]\ntimeseries_format = [\"csv\", \"out\", \"outb\"]\n";
    let spec_path = dir.path().join("sizes.toml");
    std::fs::write(&spec_path, text).unwrap();
    let spec = Spec::parse(text, "sizes.toml").unwrap();
    let cases = preflight::shard_cases(&spec, "sizes.toml", 1, 1).unwrap();
    let est = preflight::estimate(&spec, &cases, 0, 64, 2);
    let out = dir.path().join("out");
    let (ok, _, err) = gale(&[
        "run",
        "--backend",
        "cpu",
        "--quiet",
        spec_path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let real = size(&out);
    let ts = size(&out.join("timeseries"));
    eprintln!(
        "estimated {} B ({} B of time series), wrote {real} B ({ts} B)",
        est.out_bytes, est.timeseries_bytes
    );
    let ratio = est.out_bytes as f64 / real as f64;
    assert!((0.5..=2.0).contains(&ratio), "ratio {ratio}");
    let ratio = est.timeseries_bytes as f64 / ts as f64;
    assert!((0.8..=1.25).contains(&ratio), "time series ratio {ratio}");
}

fn size(dir: &Path) -> u64 {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| {
            if e.path().is_dir() {
                size(&e.path())
            } else {
                e.metadata().unwrap().len()
            }
        })
        .sum()
}

#[test]
fn too_little_free_disk_is_refused_and_enough_is_not() {
    let spec = Spec::quick();
    let cases = preflight::shard_cases(&spec, "quick", 1, 1).unwrap();
    let est = preflight::estimate(&spec, &cases, 0, 64, 2);
    let tight = FreeSpace {
        out: Some(est.out_bytes - 1),
        temp: Some(u64::MAX),
    };
    let r = est.refusals(&tight);
    assert_eq!(r.len(), 1, "{r:?}");
    assert!(r[0].contains("free"), "{r:?}");
    let roomy = FreeSpace {
        out: Some(est.out_bytes),
        temp: Some(u64::MAX),
    };
    assert!(est.refusals(&roomy).is_empty());
}

#[test]
fn a_range_of_a_billion_wind_speeds_is_an_error_not_a_hang() {
    let e = Spec::parse(
        "name = \"x\"\nwind_speeds = \"0.5:60:1e-9\"\nduration_s = 10.0\ndt_s = 0.0125\n",
        "steps.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("steps.toml") && e.contains("wind_speeds"), "{e}");
    assert!(e.contains("more than 60000"), "{e}");
}

#[test]
fn names_from_a_spec_cannot_leave_the_output_directory() {
    for bad in [
        "../evil",
        "..",
        "/etc/passwd",
        "a/b",
        "a\\b",
        "C:evil",
        ".hidden",
        "",
        "tab\there",
        "nul\0",
    ] {
        let text = format!(
            "name = \"x\"\nwind_speeds = [8.0]\nduration_s = 10.0\ndt_s = 0.0125\ntimeseries = [{bad:?}]\n"
        );
        let e = Spec::parse(&text, "names.toml");
        let e = e
            .expect_err(&format!("`{bad}` must be refused"))
            .to_string();
        assert!(e.contains("names.toml") && e.contains("timeseries"), "{e}");
    }
    for good in ["ws08.00_s0", "case-1", "A+B_2.5"] {
        assert!(gale::io::names::check_name(good).is_ok(), "{good}");
    }
    let dir = Path::new("/out/timeseries");
    assert_eq!(
        gale::io::names::confined(dir, "ws08.00_s0", "csv").unwrap(),
        dir.join("ws08.00_s0.csv")
    );
    assert!(gale::io::names::confined(dir, "../../x", "csv").is_err());
}

/// A DLC table whose sweeps differ in length says so in the estimate: the steps of all its
/// cases together (here 2 × 800 + 1 × 400 = 2,000) and the longest case's, not one length
/// for every case.
#[test]
fn a_dry_run_of_a_table_of_unequal_cases_counts_their_steps() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("table.toml");
    std::fs::write(
        &spec,
        "name = \"table\"\nwind_speeds = [8.0, 12.0]\nduration_s = 10.0\ntransient_s = 0.0\ndt_s = 0.0125\n[[dlc]]\nid = \"a\"\ntime_share = 0.5\n[[dlc]]\nid = \"b\"\nwind_speeds = [10.0]\nduration_s = 5.0\ntime_share = 0.5\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let (ok, _, err) = gale(&[
        "run",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--dry-run",
    ]);
    assert!(ok, "{err}");
    assert!(
        err.contains("3 cases (0 done), 2000 steps in all, the longest 800 steps of 10 s"),
        "{err}"
    );
}
