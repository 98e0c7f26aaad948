//! The report in a real browser: headless Chromium (Debian's `chromium`, installed by
//! `.ci/run`) opens the page of a small run from the file system, with no network, and takes
//! a screenshot; the screenshot must show the figures' inline SVG drawn: plot lines in the
//! palette's first colour (0, 114, 178) over thousands of pixels, not only text.

use std::path::PathBuf;
use std::process::Command;

const SPEC: &str = r#"
name = "render-test"
wind_speeds = "6:14:4"
seeds = 1
duration_s = 20.0
transient_s = 5.0
dt_s = 0.0125
decimation = 4
timeseries = ["ws10.00_s0"]
"#;

fn browser() -> Option<PathBuf> {
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        if let Ok(out) = Command::new("which").arg(name).output()
            && out.status.success()
        {
            let p = String::from_utf8_lossy(&out.stdout).trim().to_string();
            if !p.is_empty() {
                return Some(PathBuf::from(p));
            }
        }
    }
    None
}

#[test]
fn the_report_renders_its_figures_in_chromium() {
    let Some(chromium) = browser() else {
        if std::env::var_os("GALE_REQUIRE_TOOLS").is_some() {
            panic!("no chromium on PATH (GALE_REQUIRE_TOOLS is set; .ci/run installs it)");
        }
        eprintln!("\n*** SKIPPING the browser check: no chromium (apt-get install chromium) ***\n");
        return;
    };
    let dir = std::env::temp_dir().join(format!("gale-render-{}", std::process::id()));
    let spec = dir.with_extension("toml");
    std::fs::write(&spec, SPEC).unwrap();
    let gale = env!("CARGO_BIN_EXE_gale");
    let run = Command::new(gale)
        .args([
            "run",
            spec.to_str().unwrap(),
            "--backend",
            "cpu",
            "--quiet",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let rep = Command::new(gale).arg("report").arg(&dir).output().unwrap();
    assert!(
        rep.status.success(),
        "{}",
        String::from_utf8_lossy(&rep.stderr)
    );
    let page = std::fs::canonicalize(dir.join("report.html")).unwrap();
    let shot = dir.join("screenshot.png");
    let profile = dir.join("chromium-profile");
    let out = Command::new(&chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--no-first-run",
            "--window-size=1200,4000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--screenshot={}", shot.display()))
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs");
    assert!(
        shot.is_file(),
        "no screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&shot).unwrap().to_rgb8();
    let (w, h) = img.dimensions();
    assert!(w >= 1000 && h >= 3000, "{w}×{h}");
    let mut blue = 0usize;
    let mut ink = 0usize;
    for p in img.pixels() {
        let [r, g, b] = p.0;
        if (r as i32).abs() < 40 && (g as i32 - 114).abs() < 40 && (b as i32 - 178).abs() < 40 {
            blue += 1;
        }
        if r < 200 || g < 200 || b < 200 {
            ink += 1;
        }
    }
    eprintln!(
        "screenshot {w}×{h}: {blue} plot-blue pixels, {ink} inked; {}",
        shot.display()
    );
    // A page of text alone has no blue; two figures' lines and points already give thousands.
    assert!(
        blue > 2_000,
        "the figures did not render: {blue} blue pixels"
    );
    assert!(ink > 20_000, "little drawn: {ink} pixels");
}
