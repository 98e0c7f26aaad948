//! gale's `.out`, `.outb` and `.bts` files read by the readers OpenFAST users have:
//! openfast_io's `FASTOutputFile` and `TurbSimFile`, pCrunch, and the `rainflow` package for
//! the DELs. This test writes the files with the `gale` binary and runs
//! `tests/readers/check_openfast_readers.py`, which compares every value with gale's CSV and
//! with gale's own reading of the `.bts` (see that script for the tolerances and why).
//!
//! The readers come from PyPI (`pip install openfast-io pCrunch rainflow`; `.ci/run` installs
//! them). Where they or Python are missing the test fails when `GALE_REQUIRE_TOOLS` is set
//! (as in CI), and otherwise skips with a loud message.

use std::path::{Path, PathBuf};
use std::process::Command;

use gale::model::channels::CHANNELS;
use gale::wind::bts::Bts;

fn gale(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_gale"))
        .args(args)
        .output()
        .expect("gale runs");
    assert!(
        out.status.success(),
        "gale {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn tools_required() -> bool {
    std::env::var("GALE_REQUIRE_TOOLS").is_ok_and(|v| !v.is_empty() && v != "0")
}

fn python_has_readers() -> Result<(), String> {
    let probe = Command::new("python3")
        .args([
            "-c",
            "import numpy, pandas, rainflow, openfast_io.FAST_output_reader, openfast_io.turbsim_file, pCrunch.openfast_readers",
        ])
        .output()
        .map_err(|e| format!("python3 cannot be started: {e}"))?;
    if probe.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&probe.stderr).trim().to_string())
    }
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

fn write_inputs(dir: &Path) {
    // One turbulent case, written three ways: the same numbers in each.
    for ext in ["csv", "out", "outb"] {
        let f = dir.join(format!("sim.{ext}"));
        gale(&[
            "simulate",
            "--wind",
            "12",
            "--turbulence",
            "7",
            "--time",
            "20",
            "--transient",
            "5",
            "--backend",
            "cpu",
            "--out",
            s(&f),
        ]);
    }
    let units: Vec<String> = std::iter::once("s")
        .chain(CHANNELS.iter().map(|c| c.units))
        .map(str::to_string)
        .collect();
    std::fs::write(dir.join("units.csv"), units.join(",") + "\n").expect("units.csv");
    // A sweep that writes its time series in every format.
    let spec = dir.join("spec.toml");
    std::fs::write(
        &spec,
        "name = \"readers\"\nwind_speeds = [10.0]\nduration_s = 6.0\ntransient_s = 2.0\n\
         dt_s = 0.0125\ndecimation = 4\nturbulence_class = \"B\"\nsweep_seed = 3\n\
         timeseries = [\"ws10.00_s0\"]\ntimeseries_format = [\"csv\", \"out\", \"outb\"]\n",
    )
    .expect("spec");
    gale(&[
        "run",
        s(&spec),
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        s(&dir.join("sweep")),
    ]);
    for ext in ["out", "outb"] {
        let f = dir.join(format!("sim.{ext}"));
        let o = dir.join(format!("fatigue_{ext}.csv"));
        gale(&[
            "fatigue",
            s(&f),
            "--channels",
            "RootMyc1,RootMxc1,TwrBsMyt,LSShftTq,GenPwr",
            "--m",
            "10,10,4,4,4",
            "--format",
            "csv",
            "--out",
            s(&o),
        ]);
    }
    // A wind field, and every grid value as gale's own reader takes it.
    let bts = dir.join("wind.bts");
    gale(&[
        "wind",
        "--speed",
        "11",
        "--seed",
        "5",
        "--grid",
        "7",
        "--duration",
        "8",
        "--out",
        s(&bts),
    ]);
    let field = Bts::read(&bts).expect("gale reads its .bts");
    let mut text = String::from("it,iy,iz,u,v,w\n");
    for it in 0..field.nt {
        for iz in 0..field.nz {
            for iy in 0..field.ny {
                let [u, v, w] = field.velocity(it, iz, iy);
                text += &format!("{it},{iy},{iz},{u:.9e},{v:.9e},{w:.9e}\n");
            }
        }
    }
    std::fs::write(dir.join("wind_gale.csv"), text).expect("wind_gale.csv");
}

#[test]
fn openfast_readers_read_gale_files_as_gale_does() {
    if let Err(e) = python_has_readers() {
        assert!(
            !tools_required(),
            "GALE_REQUIRE_TOOLS is set but the Python readers are missing: {e}"
        );
        eprintln!(
            "\n*** SKIPPING: openfast_io, pCrunch or rainflow missing ({e}); `pip install openfast-io pCrunch rainflow`, set GALE_REQUIRE_TOOLS=1 to fail instead ***\n"
        );
        return;
    }
    let dir: PathBuf =
        std::env::temp_dir().join(format!("gale-openfast-readers-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    write_inputs(&dir);
    let script =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/readers/check_openfast_readers.py");
    let out = Command::new("python3")
        .arg(&script)
        .arg(&dir)
        .output()
        .expect("python3 runs");
    let report = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{report}");
    assert!(
        out.status.success(),
        "the readers disagree with gale:\n{report}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
