//! `gale modes --campbell`: the Campbell diagram as a table, a CSV and a plot.

use anyhow::{Context, Result};

use gale::io::write_atomic;
use gale::model::campbell::{CampbellMode, campbell, operating_range_rpm};
use gale::model::linear::parked_model;
use gale::report::figure::{Figure, Mark, Series};
use gale::turbine::Turbine;

use super::modes::{Args, Format};

/// The diagram's CSV: `rpm,mode,frequency_hz,damping_ratio,kind`.
pub fn csv(rows: &[CampbellMode]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    Ok(w.into_inner()?)
}

/// The diagram as a figure: each kind of mode a colour of points, the 1P, 3P and 6P lines,
/// the controller's operating range shaded.
pub fn figure(name: &str, rows: &[CampbellMode], range: (f64, f64)) -> Figure {
    let mut f = Figure::new(
        "campbell",
        &format!("Campbell diagram: {name}"),
        "rotor speed (rpm)",
        "natural frequency (Hz)",
    );
    let top = rows.iter().map(|r| r.frequency_hz).fold(0.0f64, f64::max);
    let mut kinds: Vec<&str> = Vec::new();
    for r in rows {
        if !kinds.contains(&r.kind.as_str()) {
            kinds.push(&r.kind);
        }
    }
    for (i, k) in kinds.iter().enumerate() {
        f.series.push(Series {
            name: k.to_string(),
            mark: Mark::Points,
            colour: i,
            points: rows
                .iter()
                .filter(|r| r.kind == *k)
                .map(|r| (r.rpm, r.frequency_hz))
                .collect(),
        });
    }
    let rpm_max = rows.iter().map(|r| r.rpm).fold(0.0f64, f64::max);
    for (n, label) in [(1.0, "1P"), (3.0, "3P"), (6.0, "6P")] {
        // Each harmonic drawn up to the top of the modes.
        let end = rpm_max.min(top * 60.0 / n);
        f.series.push(Series {
            name: label.into(),
            mark: Mark::Guide,
            colour: 6,
            points: vec![(0.0, 0.0), (end, n * end / 60.0)],
        });
    }
    f.band = Some((
        range.0,
        range.1,
        format!("operating {:.1}–{:.1} rpm", range.0, range.1),
    ));
    f.caption = String::from(
        "Natural frequencies of the coupled turbine (generator held, no aerodynamics, pitch 0) \
         against rotor speed, blades in multi-blade coordinates: FW/BW the forward and \
         backward whirl of a cyclic blade mode. Lines: 1P, 3P and 6P; shaded: the controller's \
         rotor-speed range (cut-in to rated generator speed).",
    );
    f
}

/// Runs `gale modes --campbell`.
pub fn run(turbine: &Turbine, args: &Args) -> Result<()> {
    let rpms = super::aeromap::range(args.rpm.as_deref().unwrap_or("0:14:0.5"), "--rpm")?;
    anyhow::ensure!(
        rpms.iter().all(|r| r.is_finite() && *r >= 0.0),
        "--rpm: rotor speeds must be >= 0 rpm"
    );
    let m = parked_model(turbine, !args.no_tower_torsion)?;
    let mut rows = Vec::new();
    for rpm in &rpms {
        rows.extend(campbell(&m, *rpm).map_err(anyhow::Error::msg)?);
    }
    match args.format {
        Format::Csv => {
            use std::io::Write;
            std::io::stdout().write_all(&csv(&rows)?)?;
        }
        Format::Table => {
            println!(
                "{}: Campbell diagram (generator held, no aerodynamics, pitch 0{})",
                turbine.name,
                if args.no_tower_torsion {
                    ", no tower torsion"
                } else {
                    ""
                }
            );
            println!(
                "{:>7} {:>4} {:>13} {:>9}  kind",
                "rpm", "mode", "frequency_hz", "damping"
            );
            for r in &rows {
                println!(
                    "{:>7.2} {:>4} {:>13.4} {:>9.4}  {}",
                    r.rpm, r.mode, r.frequency_hz, r.damping_ratio, r.kind
                );
            }
        }
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let p = dir.join("campbell.csv");
        write_atomic(&p, &csv(&rows)?).with_context(|| format!("writing {}", p.display()))?;
        let f = figure(&turbine.name, &rows, operating_range_rpm(&m.params));
        let svg = f.svg().map_err(anyhow::Error::msg)?;
        let ps = dir.join("campbell.svg");
        write_atomic(&ps, svg.as_bytes()).with_context(|| format!("writing {}", ps.display()))?;
        f.write_png(&dir.join("campbell.png"))
            .map_err(anyhow::Error::msg)?;
        eprintln!(
            "gale: wrote campbell.csv, campbell.svg and campbell.png in {}",
            dir.display()
        );
    }
    Ok(())
}
