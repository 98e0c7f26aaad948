//! `gale report` end to end: a small turbulent run (CPU) and a second one with other seeds,
//! then the report of each and of both. Every figure's numbers (its CSV) are checked against
//! the run files they come from, read here independently with the `csv` crate; the page is
//! self-contained (inline SVG, no script, nothing fetched); the comparison table's % change is
//! recomputed from both lifetime.csv files.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

const SPEC: &str = r#"
name = "report-test"
wind_speeds = "6:14:4"
seeds = 2
duration_s = 30.0
transient_s = 5.0
dt_s = 0.0125
decimation = 4
turbulence_class = "B"
timeseries = ["ws10.00_s0"]
[turbulence]
grid = 7
size_m = 145.0
dt_s = 0.1
"#;

fn gale(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gale"))
        .args(args)
        .output()
        .expect("gale runs")
}

fn run_dir(name: &str, sweep_seed: u64) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gale-report-{name}-{}", std::process::id()));
    let spec = dir.with_extension("toml");
    std::fs::write(&spec, format!("sweep_seed = {sweep_seed}\n{SPEC}")).unwrap();
    let out = gale(&[
        "run",
        spec.to_str().unwrap(),
        "--backend",
        "cpu",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("gale report {}", dir.display())),
        "gale run ends with a pointer to gale report: {err}"
    );
    dir
}

/// Two runs (different sweep seeds) and the report of the first.
fn runs() -> &'static (PathBuf, PathBuf) {
    static RUNS: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    RUNS.get_or_init(|| {
        let a = run_dir("a", 1);
        let b = run_dir("b", 2);
        let out = gale(&["report", a.to_str().unwrap()]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        (a, b)
    })
}

fn read(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let h = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(str::to_string).collect())
        .collect();
    (h, rows)
}

/// A figure's CSV as series name → points.
fn figure(dir: &Path, id: &str) -> HashMap<String, Vec<(f64, f64)>> {
    let (h, rows) = read(&dir.join("report-figures").join(format!("{id}.csv")));
    assert_eq!(h, ["series", "x", "y"]);
    let mut m: HashMap<String, Vec<(f64, f64)>> = HashMap::new();
    for r in rows {
        if r[0].starts_with("marker:") {
            m.entry(r[0].clone())
                .or_default()
                .push((r[1].parse().unwrap(), f64::NAN));
            continue;
        }
        m.entry(r[0].clone())
            .or_default()
            .push((r[1].parse().unwrap(), r[2].parse().unwrap()));
    }
    m
}

fn close(a: &[(f64, f64)], b: &[(f64, f64)], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: {a:?} vs {b:?}");
    for (p, q) in a.iter().zip(b) {
        let tol = 1e-9 * (1.0 + q.1.abs());
        assert!(
            (p.0 - q.0).abs() < 1e-9 && (p.1 - q.1).abs() < tol,
            "{what}: {p:?} vs {q:?}"
        );
    }
}

fn col(h: &[String], name: &str) -> usize {
    h.iter()
        .position(|x| x == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn del_figures_plot_the_cases_and_bins_files() {
    let (a, _) = runs();
    let (h, rows) = read(&a.join("cases.csv"));
    let (bh, brows) = read(&a.join("bins.csv"));
    for ch in ["RootMyc1", "TwrBsMyt", "LSShftTq"] {
        let f = figure(a, &format!("del-{ch}"));
        let (ws, d, st) = (
            col(&h, "wind_speed"),
            col(&h, &format!("{ch}_del")),
            col(&h, "status"),
        );
        let want: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r[st] == "ok")
            .map(|r| (r[ws].parse().unwrap(), r[d].parse().unwrap()))
            .collect();
        assert_eq!(want.len(), 6);
        close(&f["seeds"], &want, ch);
        let (bws, bch, bd) = (col(&bh, "wind_speed"), col(&bh, "channel"), col(&bh, "del"));
        let want: Vec<(f64, f64)> = brows
            .iter()
            .filter(|r| r[bch] == ch)
            .map(|r| (r[bws].parse().unwrap(), r[bd].parse().unwrap()))
            .collect();
        assert_eq!(want.len(), 3);
        close(&f["bin (seeds pooled)"], &want, ch);
    }
    // No DEL figure for the azimuth's sawtooth.
    assert!(!a.join("report-figures/del-Azimuth.csv").exists());
}

#[test]
fn operating_curves_and_shares_plot_bins_and_lifetime() {
    let (a, _) = runs();
    let (bh, brows) = read(&a.join("bins.csv"));
    for ch in ["GenPwr", "RotSpeed", "BldPitch1", "RotThrust"] {
        let f = figure(a, &format!("op-{ch}"));
        let (bws, bch, bm) = (
            col(&bh, "wind_speed"),
            col(&bh, "channel"),
            col(&bh, "mean"),
        );
        let want: Vec<(f64, f64)> = brows
            .iter()
            .filter(|r| r[bch] == ch)
            .map(|r| (r[bws].parse().unwrap(), r[bm].parse().unwrap()))
            .collect();
        close(&f["mean"], &want, ch);
    }
    let (lh, lrows) = read(&a.join("lifetime.csv"));
    let f = figure(a, "damage-shares");
    let shares: Vec<usize> = (0..lh.len())
        .filter(|i| lh[*i].starts_with("share_"))
        .collect();
    assert_eq!(shares.len(), 3);
    let row = lrows.iter().find(|r| r[0] == "RootMyc1").unwrap();
    let got: Vec<f64> = f["RootMyc1"].iter().map(|p| p.1).collect();
    let want: Vec<f64> = shares
        .iter()
        .map(|i| 100.0 * row[*i].parse::<f64>().unwrap())
        .collect();
    for (g, w) in got.iter().zip(&want) {
        assert!(
            (g - w).abs() < 1e-9 * (1.0 + w.abs()),
            "{got:?} vs {want:?}"
        );
    }
    assert!(
        (want.iter().sum::<f64>() - 100.0).abs() < 1e-6,
        "shares sum to 100 %"
    );
}

#[test]
fn time_series_and_spectra_come_from_the_written_case() {
    let (a, _) = runs();
    let (h, rows) = read(&a.join("timeseries/ws10.00_s0.csv"));
    let (t, p, r) = (col(&h, "Time"), col(&h, "GenPwr"), col(&h, "RotSpeed"));
    let want: Vec<(f64, f64)> = rows
        .iter()
        .map(|x| (x[t].parse().unwrap(), x[p].parse().unwrap()))
        .collect();
    close(
        &figure(a, "ts-ws10-00-s0-GenPwr")[""],
        &want,
        "GenPwr series",
    );
    let psd = figure(a, "psd-ws10-00-s0-RootMyc1");
    let rpm: f64 = rows
        .iter()
        .map(|x| x[r].parse::<f64>().unwrap())
        .sum::<f64>()
        / rows.len() as f64;
    let one_p = psd["marker:1P"][0].0;
    assert!(
        (one_p - rpm / 60.0).abs() < 1e-9,
        "1P at {one_p} Hz, rpm {rpm}"
    );
    let three_p = psd["marker:3P"][0].0;
    assert!((three_p - 3.0 * rpm / 60.0).abs() < 1e-9);
    // The parked turbine's first tower mode (gale modes --coupled) is marked.
    assert!(
        psd.keys()
            .any(|k| k.starts_with("marker:") && k.contains("FA1"))
    );
    assert!(
        psd[""]
            .iter()
            .all(|(f, v)| *f > 0.0 && *f <= 4.0 && *v >= 0.0)
    );
}

#[test]
fn the_page_is_self_contained_and_every_figure_has_its_files() {
    let (a, _) = runs();
    let html = std::fs::read_to_string(a.join("report.html")).unwrap();
    assert!(!html.contains("<script"), "no script");
    for bad in ["src=\"http", "href=\"http", "@import", "url(http"] {
        assert!(!html.contains(bad), "nothing fetched: {bad}");
    }
    let figures = html.matches("<figure").count();
    assert!(figures >= 20, "{figures} figures");
    assert_eq!(html.matches("<svg").count(), figures, "each figure inline");
    for id in [
        "del-RootMyc1",
        "damage-shares",
        "op-GenPwr",
        "psd-ws10-00-s0-TwrBsMyt",
    ] {
        assert!(html.contains(&format!("<figure id=\"{id}\">")), "{id}");
        let png = std::fs::read(a.join(format!("report-figures/{id}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{id}.png is a PNG");
        let svg = std::fs::read_to_string(a.join(format!("report-figures/{id}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{id}.svg");
    }
    for key in ["report-test", "cpu", "lifetime DEL", "RootMyc1", "kN-m"] {
        assert!(html.contains(key), "page names {key}");
    }
}

#[test]
fn two_runs_are_overlaid_with_the_change_of_every_lifetime_del() {
    let (a, b) = runs();
    let page = a.with_extension("compare.html");
    let out = gale(&[
        "report",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        page.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("% change"));
    let runs = [
        gale::report::run::RunData::load(a).unwrap(),
        gale::report::run::RunData::load(b).unwrap(),
    ];
    let changes = gale::report::page::changes(&runs);
    let (ha, ra) = read(&a.join("lifetime.csv"));
    let (_, rb) = read(&b.join("lifetime.csv"));
    let d = col(&ha, "lifetime_del");
    let mut checked = 0;
    for (x, y) in ra.iter().zip(&rb) {
        let (da, db): (f64, f64) = (x[d].parse().unwrap(), y[d].parse().unwrap());
        if da == 0.0 {
            continue;
        }
        let want = 100.0 * (db / da - 1.0);
        let got = changes.iter().find(|c| c.0 == x[0]).unwrap().3[0];
        assert!((got - want).abs() < 1e-9, "{}: {got} vs {want}", x[0]);
        assert!(
            html.contains(&format!("{want:+.2} %")),
            "{} in the page",
            x[0]
        );
        checked += 1;
    }
    assert!(checked > 10);
    // Both runs' seeds are overlaid, one series each.
    let fig_dir = gale::report::figures_dir(&page);
    let (_, rows) = read(&fig_dir.join("del-RootMyc1.csv"));
    let names: std::collections::BTreeSet<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    let la = a.file_name().unwrap().to_str().unwrap();
    assert!(names.contains(format!("{la}: seeds").as_str()), "{names:?}");
}

#[test]
fn a_directory_without_a_run_is_named() {
    let dir = std::env::temp_dir().join(format!("gale-report-empty-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = gale(&["report", dir.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&dir.display().to_string()) && err.contains("summary.json"),
        "{err}"
    );
}

/// A run of a `[[dlc]]` table: each DLC is a series of its own, and the damage shares are
/// the DLCs' (the top-level lifetime.csv's `share_dlc_*` columns).
#[test]
fn a_dlc_table_is_shown_dlc_by_dlc() {
    let dir = std::env::temp_dir().join(format!("gale-report-dlc-{}", std::process::id()));
    let spec = dir.with_extension("toml");
    std::fs::write(
        &spec,
        r#"
name = "report-dlc"
wind_speeds = "8:12:4"
seeds = 1
duration_s = 10.0
transient_s = 2.0
dt_s = 0.0125
decimation = 4

[[dlc]]
id = "1.2"
time_share = 0.9

[[dlc]]
id = "6.4"
mode = "idling"
time_share = 0.1
"#,
    )
    .unwrap();
    let out = gale(
        &[
            "run",
            spec.to_str().unwrap(),
            "--backend",
            "cpu",
            "--quiet",
            "--out",
        ]
        .iter()
        .copied()
        .chain([dir.to_str().unwrap()])
        .collect::<Vec<_>>(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rep = gale(&["report", dir.to_str().unwrap()]);
    assert!(
        rep.status.success(),
        "{}",
        String::from_utf8_lossy(&rep.stderr)
    );
    let f = figure(&dir, "del-RootMyc1");
    let (h, rows) = read(&dir.join("dlc/1.2/cases.csv"));
    let d = col(&h, "RootMyc1_del");
    let ws = col(&h, "wind_speed");
    let want: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r[ws].parse().unwrap(), r[d].parse().unwrap()))
        .collect();
    close(&f["DLC 1.2: seeds"], &want, "DLC 1.2 seeds");
    assert!(f.contains_key("DLC 6.4: seeds"), "{:?}", f.keys());
    let shares = figure(&dir, "damage-shares");
    let (lh, lrows) = read(&dir.join("lifetime.csv"));
    let row = lrows.iter().find(|r| r[0] == "RootMyc1").unwrap();
    let want: Vec<f64> = ["share_dlc_1.2", "share_dlc_6.4"]
        .iter()
        .map(|c| 100.0 * row[col(&lh, c)].parse::<f64>().unwrap())
        .collect();
    let got: Vec<f64> = shares["RootMyc1"].iter().map(|p| p.1).collect();
    assert_eq!(got.len(), 2);
    for (g, w) in got.iter().zip(&want) {
        assert!(
            (g - w).abs() < 1e-9 * (1.0 + w.abs()),
            "{got:?} vs {want:?}"
        );
    }
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("DLC 1.2") && html.contains("by DLC"));
}

/// A run that writes its time series only as OpenFAST text output still gets its time-series
/// figures: the report reads `timeseries/<case>.out` with gale's own reader.
#[test]
fn time_series_written_as_out_only_are_shown() {
    let dir = std::env::temp_dir().join(format!("gale-report-out-{}", std::process::id()));
    let spec = dir.with_extension("toml");
    std::fs::write(
        &spec,
        r#"
name = "report-out"
wind_speeds = [10.0]
seeds = 1
duration_s = 10.0
transient_s = 2.0
dt_s = 0.0125
decimation = 4
timeseries = ["ws10.00_s0"]
timeseries_format = ["out"]
"#,
    )
    .unwrap();
    let out = gale(&[
        "run",
        spec.to_str().unwrap(),
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!dir.join("timeseries/ws10.00_s0.csv").exists());
    let rep = gale(&["report", dir.to_str().unwrap()]);
    assert!(
        rep.status.success(),
        "{}",
        String::from_utf8_lossy(&rep.stderr)
    );
    let ts =
        gale::io::timeseries::TimeSeries::read(&dir.join("timeseries/ws10.00_s0.out")).unwrap();
    let (t, p) = (ts.time().unwrap(), &ts.columns[ts.index("GenPwr").unwrap()]);
    let want: Vec<(f64, f64)> = t.iter().copied().zip(p.iter().copied()).collect();
    assert_eq!(want.len(), 200);
    close(
        &figure(&dir, "ts-ws10-00-s0-GenPwr")[""],
        &want,
        "GenPwr from the .out",
    );
}
