//! The sweep engine: sharded and merged equals unsharded, batch size changes nothing,
//! interrupted and resumed equals uninterrupted (bit for bit, CPU), a diverging case is flagged
//! and the rest complete, bad specs are refused with the key, and the lifetime DEL equals a
//! hand calculation over the bins.

use std::path::{Path, PathBuf};
use std::process::Command;

use gale::backend::{BackendChoice, make_stepper};
use gale::ensemble::Spec;
use gale::ensemble::sweep::{Shard, SweepOptions, merge, run_sweep};

const SPEC: &str = r#"
name = "sweep-test"
wind_speeds = [6.0, 12.0, 18.0]
seeds = 2
sweep_seed = 5
duration_s = 4.0
transient_s = 1.0
dt_s = 0.0125
decimation = 4
wind_class = "II"
timeseries = ["ws12.00_s1"]
[initial]
rotor_speed_rpm = 9.0      # off the operating point, so that the controller acts and loads cycle
"#;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gale-sweep-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn sweep(
    spec: &Spec,
    out: &Path,
    shard: Shard,
    batch: usize,
) -> Result<gale::ensemble::sweep::SweepOutcome, String> {
    let mut make = |p: &gale::ensemble::Prepared| make_stepper(BackendChoice::Cpu, p, &mut |_| {});
    run_sweep(
        spec,
        "<test>",
        SweepOptions {
            out: out.to_path_buf(),
            shard,
            batch,
            make_stepper: &mut make,
            progress: &mut |_| {},
            note: &mut |_| {},
        },
    )
    .map_err(|e| e.to_string())
}

fn outputs(d: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = vec![];
    for f in ["cases.csv", "bins.csv", "lifetime.csv"] {
        files.push((f.to_string(), std::fs::read(d.join(f)).unwrap()));
    }
    let mut cases: Vec<_> = std::fs::read_dir(d.join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    cases.sort();
    for c in cases {
        files.push((
            c.file_name().unwrap().to_string_lossy().into_owned(),
            std::fs::read(&c).unwrap(),
        ));
    }
    files
}

/// Asserts two directories' outputs are byte-identical, naming the first file that differs.
fn same(a: &[(String, Vec<u8>)], b: &[(String, Vec<u8>)], what: &str) {
    let names = |x: &[(String, Vec<u8>)]| x.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(a), names(b), "{what}: different files");
    for ((n, x), (_, y)) in a.iter().zip(b) {
        assert!(
            x == y,
            "{what}: {n} differs:\n{}\n---\n{}",
            String::from_utf8_lossy(x),
            String::from_utf8_lossy(y)
        );
    }
}

/// Finished case records in a directory (not the temporary files of a write in progress).
fn finished(d: &Path) -> usize {
    std::fs::read_dir(d.join("cases"))
        .map(|r| {
            r.filter(|e| {
                let n = e
                    .as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .into_owned();
                n.ends_with(".json") && !n.starts_with('.')
            })
            .count()
        })
        .unwrap_or(0)
}

fn spec() -> Spec {
    Spec::parse(SPEC, "<test>").unwrap()
}

#[test]
fn sharded_merged_and_batched_equal_the_single_run() {
    let s = spec();
    let whole = dir("whole");
    sweep(&s, &whole, Shard::ALL, 64).unwrap();
    let reference = outputs(&whole);
    assert_eq!(reference.len(), 3 + 6);
    assert!(
        whole.join("timeseries/ws12.00_s1.csv").exists()
            && whole.join("timeseries/ws12.00_s1.out").exists()
    );

    let one_by_one = dir("batch1");
    sweep(&s, &one_by_one, Shard::ALL, 1).unwrap();
    same(
        &outputs(&one_by_one),
        &reference,
        "batch size must not change any number",
    );

    let shards: Vec<PathBuf> = (1..=3).map(|k| dir(&format!("shard{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let o = sweep(
            &s,
            d,
            Shard {
                k: k as u32 + 1,
                n: 3,
            },
            64,
        )
        .unwrap();
        assert_eq!(o.summary.cases, 2);
    }
    let merged = dir("merged");
    // A missing shard is refused, naming it.
    let e = merge(&shards[..2], &merged).unwrap_err().to_string();
    assert!(e.contains("missing 3/3"), "{e}");
    // Shards of another spec are refused.
    let other = Spec::parse(&SPEC.replace("sweep_seed = 5", "sweep_seed = 6"), "<test>").unwrap();
    let foreign = dir("foreign");
    sweep(&other, &foreign, Shard { k: 3, n: 3 }, 64).unwrap();
    let e = merge(
        &[shards[0].clone(), shards[1].clone(), foreign],
        &dir("merged-bad"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("different specs"), "{e}");
    let summary = merge(&shards, &merged).unwrap();
    assert_eq!(summary.cases, 6);
    same(
        &outputs(&merged),
        &reference,
        "merged shards equal the single run, bit for bit",
    );
}

#[test]
fn resumed_equals_uninterrupted() {
    let s = spec();
    let whole = dir("res-whole");
    sweep(&s, &whole, Shard::ALL, 2).unwrap();
    let reference = outputs(&whole);
    // Simulate an interruption after two cases: keep their records, drop everything else.
    let part = dir("res-part");
    std::fs::create_dir_all(part.join("cases")).unwrap();
    std::fs::copy(whole.join("run.json"), part.join("run.json")).unwrap();
    for id in ["ws06.00_s0", "ws06.00_s1"] {
        std::fs::copy(
            whole.join(format!("cases/{id}.json")),
            part.join(format!("cases/{id}.json")),
        )
        .unwrap();
    }
    let o = sweep(&s, &part, Shard::ALL, 2).unwrap();
    assert_eq!((o.summary.cases_resumed, o.summary.cases_run), (2, 4));
    same(&outputs(&part), &reference, "resumed");
    // A different spec is refused in that directory.
    let other = Spec::parse(&SPEC.replace("seeds = 2", "seeds = 3"), "<test>").unwrap();
    let e = sweep(&other, &part, Shard::ALL, 2).unwrap_err();
    assert!(e.contains("another spec") && e.contains("--out"), "{e}");
}

/// A real kill -9 of `gale run` in the middle of a sweep, then the same command again.
#[test]
fn killed_mid_run_and_resumed_equals_uninterrupted() {
    let spec_text = SPEC
        .replace("duration_s = 4.0", "duration_s = 30.0")
        .replace("seeds = 2", "seeds = 3");
    let spec_path = std::env::temp_dir().join(format!("gale-kill-{}.toml", std::process::id()));
    std::fs::write(&spec_path, &spec_text).unwrap();
    let gale = |out: &Path| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_gale"));
        c.args([
            "run",
            spec_path.to_str().unwrap(),
            "--backend",
            "cpu",
            "--batch",
            "1",
            "--quiet",
            "--out",
        ])
        .arg(out);
        c
    };
    let reference_dir = dir("kill-ref");
    assert!(gale(&reference_dir).output().unwrap().status.success());
    let killed = dir("kill");
    let mut child = gale(&killed)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    loop {
        let n = finished(&killed);
        if n >= 2 {
            break;
        }
        assert!(
            t0.elapsed().as_secs() < 120,
            "no case finished in 2 minutes"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let done = finished(&killed);
    assert!(
        done < 9,
        "the kill came too late to test anything ({done} of 9 done)"
    );
    let out = gale(&killed).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(line["cases_resumed"].as_u64().unwrap() >= 2, "{line}");
    same(
        &outputs(&killed),
        &outputs(&reference_dir),
        "killed and resumed",
    );
}

/// A case forced to diverge (50 m/s with the blades held at 0° pitch at the start: the rotor
/// runs away past the overspeed limit before the pitch controller can act) is flagged, left
/// out of the lifetime sums with a warning, and the other case completes.
#[test]
fn a_diverging_case_is_flagged_and_the_rest_complete() {
    let text = r#"
name = "diverge"
wind_speeds = [8.0, 50.0]
duration_s = 10.0
dt_s = 0.0125
decimation = 4
[initial]
pitch_deg = 0.0
rotor_speed_rpm = 12.0
"#;
    let s = Spec::parse(text, "<test>").unwrap();
    let d = dir("diverge");
    let o = sweep(&s, &d, Shard::ALL, 64).unwrap();
    assert_eq!(o.summary.failed_cases, vec!["ws50.00_s0".to_string()]);
    let csv = std::fs::read_to_string(d.join("cases.csv")).unwrap();
    assert!(csv.contains("ws08.00_s0,8,") && csv.lines().nth(1).unwrap().contains(",ok,"));
    assert!(csv.lines().nth(2).unwrap().contains(",overspeed,"));
    assert!(o.summary.warnings.iter().any(|w| w.contains("ws50.00_s0")));
    assert_eq!(o.aggregate.bins[1].cases_ok, 0);
    assert_eq!(o.aggregate.bins[1].cases_failed, 1);
}

#[test]
fn bad_specs_name_the_key() {
    let base = "name = \"x\"\nwind_speeds = [8.0]\nduration_s = 10.0\ndt_s = 0.0125\n";
    let table = [
        ("wind_class = \"IV\"", "wind_class"),
        ("turbulence_class = \"D\"", "turbulence_class"),
        ("lifetime_years = -1", "lifetime_years"),
        ("[wohler]\nRootMyc9 = 10", "RootMyc9"),
        ("[wohler]\nRootMyc1 = 0", "wohler"),
        ("[model]\nblades = \"beamdyn\"", "model.blades"),
        ("[model]\nblade_modes = 4", "model.blade_modes"),
        ("[model]\ntower = \"beam\"", "model.tower"),
        ("[model]\ntower_modes = 7", "model.tower_modes"),
        ("[model]\ndrivetrain = \"geared\"", "model.drivetrain"),
        ("[aero]\nshear = \"cubic\"", "aero.shear"),
        ("[aero]\nshear_exponent = 3.0", "aero.shear_exponent"),
        ("[aero]\nroughness_m = 0.0", "aero.roughness_m"),
        (
            "[aero]\ninflow_horizontal_deg = 90.0",
            "aero.inflow_horizontal_deg",
        ),
        ("[aero]\ntower_shadows = false", "tower_shadows"),
        ("[weibull]\nmean_speed_m_s = 8.0\nk = -2", "weibull"),
        ("seeds = 0", "seeds"),
        ("decimation = 0", "decimation"),
        ("turbulance_class = \"B\"", "turbulance_class"),
        ("[turbulence]\ngrid = 15", "turbulence_class"),
        (
            "turbulence_class = \"B\"\n[turbulence]\ngrid = 1",
            "turbulence.grid",
        ),
    ];
    for (extra, fragment) in table {
        let text = format!("{base}{extra}\n");
        let e = Spec::parse(&text, "bad.toml")
            .map(|_| ())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bad.toml") && e.contains(fragment),
            "`{extra}`: {e}"
        );
    }
    // Allowed values are listed.
    let e = Spec::parse(&format!("{base}wind_class = \"IV\"\n"), "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("\"I\", \"II\" or \"III\""), "{e}");
    // An unknown time-series case is refused when the cases are known.
    let s = Spec::parse(
        &format!("{base}timeseries = [\"ws09.00_s0\"]\n"),
        "bad.toml",
    )
    .unwrap();
    let e = gale::ensemble::prepare(&s, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("timeseries") && e.contains("ws09.00_s0") && e.contains("ws08.00_s0"),
        "{e}"
    );
}

/// lifetime.csv against a hand calculation from cases.csv: bins 6, 12, 18 m/s under IEC class
/// II (Rayleigh, V_ave = 8.5 m/s; P_R(V) = 1 − exp(−π (V / 2V_ave)²), IEC 61400-1 ed. 3), bin
/// edges 3, 9, 15, 21 m/s; equal durations, so DEL_life = (Σᵢ pᵢ · mean over seeds of DELᵢₛᵐ)^(1/m).
#[test]
fn lifetime_del_by_hand() {
    let s = spec();
    let d = dir("life");
    sweep(&s, &d, Shard::ALL, 64).unwrap();
    let cases = std::fs::read_to_string(d.join("cases.csv")).unwrap();
    let mut lines = cases.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let life = std::fs::read_to_string(d.join("lifetime.csv")).unwrap();
    let lh: Vec<&str> = life.lines().next().unwrap().split(',').collect();
    let p_r = |v: f64| 1.0 - (-std::f64::consts::PI * (v / 17.0).powi(2)).exp();
    let edges = [3.0, 9.0, 15.0, 21.0];
    let mut checked = 0;
    for (ch, m) in [("RotThrust", 4.0), ("RootMyc1", 10.0), ("GenTq", 4.0)] {
        let col = header
            .iter()
            .position(|h| *h == format!("{ch}_del"))
            .unwrap();
        let mut sum = 0.0;
        for (i, ws) in [6.0, 12.0, 18.0].iter().enumerate() {
            let dels: Vec<f64> = rows
                .iter()
                .filter(|r| r[1].parse::<f64>().unwrap() == *ws)
                .map(|r| r[col].parse::<f64>().unwrap())
                .collect();
            assert_eq!(dels.len(), 2);
            let p = p_r(edges[i + 1]) - p_r(edges[i]);
            sum += p * dels.iter().map(|d| d.powf(m)).sum::<f64>() / 2.0;
        }
        let hand = sum.powf(1.0 / m);
        let row: Vec<&str> = life
            .lines()
            .find(|l| l.starts_with(&format!("{ch},")))
            .unwrap()
            .split(',')
            .collect();
        let got: f64 = row[lh.iter().position(|h| *h == "lifetime_del").unwrap()]
            .parse()
            .unwrap();
        assert!(hand > 0.0);
        // cases.csv holds DELs to 10 significant digits.
        assert!((got - hand).abs() < 1e-8 * hand, "{ch}: {got} vs {hand}");
        checked += 1;
    }
    assert_eq!(checked, 3);
}
