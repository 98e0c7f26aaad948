//! `gale aeromap`: the steady rotor-performance map (Cp, Ct, Cq over tip-speed ratio and
//! pitch) of the rigid rotor, from the same BEM the kernels run.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};

use gale::aero::rotor_coefficients;
use gale::io::write_atomic;
use gale::model::{StepSettings, build};
use gale::turbine::Turbine;

/// Arguments of `gale aeromap`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Turbine: `nrel5mw` or the path of a turbine.toml.
    #[arg(long, default_value = "nrel5mw")]
    pub turbine: String,
    /// Tip-speed ratios, start:stop:step (stop included) (-).
    #[arg(long, default_value = "2:14:0.5")]
    pub tsr: String,
    /// Collective pitch angles, start:stop:step (deg).
    #[arg(long, default_value = "-2:30:1")]
    pub pitch: String,
    /// Wind speed the coefficients are evaluated at (m/s); a rigid rotor without Reynolds
    /// effects gives the same coefficients at any speed.
    #[arg(long, default_value_t = 11.4)]
    pub wind: f64,
    /// Output CSV (`tsr,pitch_deg,cp,ct,cq`); standard output if absent.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn range(s: &str, what: &str) -> Result<Vec<f64>> {
    let parts: Vec<f64> = s
        .split(':')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .with_context(|| format!("{what}: expected start:stop:step, found `{s}`"))?;
    let [a, b, step] = parts[..] else {
        bail!("{what}: expected start:stop:step, found `{s}`");
    };
    if !(step > 0.0 && b >= a) {
        bail!("{what}: expected start <= stop and step > 0, found `{s}`");
    }
    let n = ((b - a) / step + 1e-9).floor() as usize + 1;
    if n > 10_000 {
        bail!("{what}: {n} values; at most 10,000");
    }
    Ok((0..n).map(|i| a + step * i as f64).collect())
}

/// Runs the command.
pub fn run(args: &Args) -> Result<()> {
    let tsrs = range(&args.tsr, "--tsr")?;
    let pitches = range(&args.pitch, "--pitch")?;
    anyhow::ensure!(
        args.wind > 0.0 && args.wind.is_finite(),
        "--wind: expected a positive speed (m/s)"
    );
    let turbine = Turbine::load(&args.turbine)?;
    let model = build(
        &turbine,
        &StepSettings {
            dt: 0.0125,
            controller_dt: 0.0125,
            decimation: 1,
            chunk_samples: 1,
            wind: None,
            aero: gale::model::AeroSettings::default(),
        },
    )?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["tsr", "pitch_deg", "cp", "ct", "cq"])?;
    for &p in &pitches {
        for &t in &tsrs {
            let c = rotor_coefficients(&model, t, p.to_radians(), args.wind);
            w.write_record([
                format!("{t}"),
                format!("{p}"),
                format!("{:.6}", c.cp),
                format!("{:.6}", c.ct),
                format!("{:.6}", c.cq),
            ])?;
        }
    }
    let bytes = w.into_inner()?;
    match &args.out {
        Some(path) => {
            write_atomic(path, &bytes).with_context(|| format!("writing {}", path.display()))?;
            eprintln!(
                "gale: wrote {} ({} tip-speed ratios × {} pitch angles)",
                path.display(),
                tsrs.len(),
                pitches.len()
            );
        }
        None => {
            use std::io::Write;
            std::io::stdout().write_all(&bytes)?;
        }
    }
    Ok(())
}
