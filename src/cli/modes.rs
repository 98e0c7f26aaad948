//! `gale modes`: the frequency table of the tower and blade.

use std::path::PathBuf;

use anyhow::{Context, Result};

use gale::io::write_atomic;
use gale::structure::report::{ModeRow, modes};
use gale::turbine::Turbine;

/// Output format of the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Aligned columns for reading.
    Table,
    /// CSV: `component,mode,frequency_hz,kind`.
    Csv,
}

/// Arguments of `gale modes`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Turbine: `nrel5mw`, the path of a turbine.toml, or an OpenFAST `.fst` (imported as
    /// `gale import` reads it).
    #[arg(long, default_value = "nrel5mw")]
    pub turbine: String,
    /// Modes per component.
    #[arg(long, default_value_t = 6)]
    pub modes: usize,
    /// Also list the blade's modes at this rotor speed (rpm), with centrifugal stiffening;
    /// with `--campbell`, the rotor speeds as start:stop:step (rpm, default 0:14:0.5).
    #[arg(long)]
    pub rpm: Option<String>,
    /// The Campbell diagram: the coupled turbine's modes against rotor speed, in multi-blade
    /// coordinates (forward and backward whirl), generator held, no aerodynamics.
    #[arg(long)]
    pub campbell: bool,
    /// With `--campbell`: write `campbell.csv` and the plot `campbell.svg` / `campbell.png`
    /// (with 1P, 3P and 6P and the operating range) in this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// List the natural modes of the coupled turbine instead (parked: generator locked,
    /// azimuth 0, pitch 0; modal tower, drivetrain and modal blades as the kernels step them).
    #[arg(long)]
    pub coupled: bool,
    /// With `--coupled`: leave the tower's torsion modes out, as ElastoDyn's tower has none.
    #[arg(long)]
    pub no_tower_torsion: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the modal data (φ, reduced mass, stiffness, damping, centrifugal stiffness) of
    /// the tower and blade as JSON to this file.
    #[arg(long)]
    pub write: Option<PathBuf>,
}

/// The rows as CSV.
pub fn csv(rows: &[ModeRow]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    Ok(w.into_inner()?)
}

/// Runs the command.
pub fn run(args: &Args) -> Result<()> {
    anyhow::ensure!(args.modes >= 1, "--modes: expected at least 1");
    if args.campbell {
        let turbine = Turbine::load(&args.turbine)?;
        return super::campbell::run(&turbine, args);
    }
    anyhow::ensure!(
        args.out.is_none(),
        "--out: only with --campbell (use --write for the modal data)"
    );
    let rpm = match &args.rpm {
        Some(s) => {
            let rpm: f64 = s
                .trim()
                .parse()
                .with_context(|| format!("--rpm: expected a rotor speed in rpm, found `{s}`"))?;
            anyhow::ensure!(
                rpm.is_finite() && rpm >= 0.0,
                "--rpm: expected a rotor speed >= 0 rpm, found {rpm}"
            );
            Some(rpm)
        }
        None => None,
    };
    let turbine = Turbine::load(&args.turbine)?;
    if args.coupled {
        return coupled(&turbine, args);
    }
    let (rows, file) = modes(&turbine, args.modes, rpm)?;
    match args.format {
        Format::Csv => {
            use std::io::Write;
            std::io::stdout().write_all(&csv(&rows)?)?;
        }
        Format::Table => {
            println!(
                "{}: natural frequencies (FEM, clamped at the root)",
                turbine.name
            );
            println!(
                "{:<16} {:>4} {:>14}  kind",
                "component", "mode", "frequency_hz"
            );
            for r in &rows {
                println!(
                    "{:<16} {:>4} {:>14.4}  {}",
                    r.component, r.mode, r.frequency_hz, r.kind
                );
            }
        }
    }
    if let Some(path) = &args.write {
        let json = serde_json::to_vec_pretty(&file)?;
        write_atomic(path, &json).with_context(|| format!("writing {}", path.display()))?;
        eprintln!("gale: wrote the modal data to {}", path.display());
    }
    Ok(())
}

/// `gale modes --coupled`: the parked coupled turbine's natural modes.
fn coupled(turbine: &Turbine, args: &Args) -> Result<()> {
    let rows: Vec<ModeRow> = gale::model::linear::parked_modes(turbine, !args.no_tower_torsion)?
        .into_iter()
        .enumerate()
        .map(|(i, n)| ModeRow {
            component: "coupled".into(),
            mode: i + 1,
            frequency_hz: n.frequency_hz,
            kind: n.label,
        })
        .collect();
    match args.format {
        Format::Csv => {
            use std::io::Write;
            std::io::stdout().write_all(&csv(&rows)?)?;
        }
        Format::Table => {
            println!(
                "{}: natural frequencies of the parked coupled turbine (generator locked, azimuth 0, pitch 0{})",
                turbine.name,
                if args.no_tower_torsion {
                    ", no tower torsion"
                } else {
                    ""
                }
            );
            println!("{:>4} {:>14}  kind", "mode", "frequency_hz");
            for r in &rows {
                println!("{:>4} {:>14.4}  {}", r.mode, r.frequency_hz, r.kind);
            }
        }
    }
    Ok(())
}
