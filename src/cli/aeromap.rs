//! `gale aeromap`: the steady rotor-performance map (Cp, Ct, Cq over tip-speed ratio and
//! pitch) of the rigid rotor, from the same BEM the kernels run.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};

use gale::aero::rotor_coefficients_sheared;
use gale::io::write_atomic;
use gale::kernel::types::AERO_UA_EQUILIBRIUM;
use gale::model::{StepSettings, build};
use gale::turbine::Turbine;

/// Arguments of `gale aeromap`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Turbine: `nrel5mw`, the path of a turbine.toml, or an OpenFAST `.fst` (imported as
    /// `gale import` reads it).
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
    /// Power-law shear exponent α of the wind about the hub height (-), the coefficients
    /// referred to the hub-height wind; 0 (the default) is uniform wind. ROSCO's toolbox
    /// makes its Cp/Ct/Cq tables with CCBlade in α = 0.2, averaged over the revolution.
    #[arg(long, default_value_t = 0.0)]
    pub shear: f64,
    /// Output CSV (`tsr,pitch_deg,cp,ct,cq`); standard output if absent.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// A ROSCO rotor-performance file (`Cp_Ct_Cq.*.txt`) to compare with instead of writing
    /// the map: every table point inside the --tsr and --pitch ranges with Cp above
    /// --compare-min-cp is evaluated, and the mean and largest differences are printed.
    #[arg(long)]
    pub compare: Option<PathBuf>,
    /// Smallest reference Cp of the points compared (-).
    #[arg(long, default_value_t = 0.2)]
    pub compare_min_cp: f64,
    /// Loads from the static polars alone, without the Beddoes–Leishman equilibrium of the
    /// airfoils that have its coefficients (as CCBlade, and ROSCO's tables, compute them).
    #[arg(long)]
    pub static_polars: bool,
    /// Zero load at the blade's root and tip (as CCBlade, and ROSCO's tables, integrate),
    /// instead of the turbine's `[rotor] end_node_loads` (AeroDyn's end-node loads by default).
    #[arg(long)]
    pub zero_end_loads: bool,
}

/// A ROSCO rotor-performance table: pitch (deg) and TSR vectors, Cp and Ct matrices (rows by
/// TSR, columns by pitch).
struct RoscoTable {
    pitch: Vec<f64>,
    tsr: Vec<f64>,
    cp: Vec<Vec<f64>>,
    ct: Vec<Vec<f64>>,
}

fn read_rosco(path: &std::path::Path) -> Result<RoscoTable> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let lines: Vec<&str> = text.lines().collect();
    let numbers = |i: usize| -> Result<Vec<f64>> {
        lines[i]
            .split_whitespace()
            .map(|x| x.parse::<f64>())
            .collect::<Result<_, _>>()
            .with_context(|| format!("{} line {}: expected numbers", path.display(), i + 1))
    };
    let after = |key: &str| -> Result<usize> {
        lines
            .iter()
            .position(|l| l.starts_with('#') && l.contains(key))
            .map(|i| i + 1)
            .with_context(|| format!("{}: no `# {key}` header", path.display()))
    };
    let first_data = |from: usize| (from..lines.len()).find(|&i| !lines[i].trim().is_empty());
    let pitch = numbers(after("Pitch angle vector")?)?;
    let tsr = numbers(after("TSR vector")?)?;
    let matrix = |key: &str| -> Result<Vec<Vec<f64>>> {
        let start = first_data(after(key)?)
            .with_context(|| format!("{}: `{key}` has no rows", path.display()))?;
        (start..start + tsr.len())
            .map(|i| {
                let row = numbers(i.min(lines.len() - 1))?;
                anyhow::ensure!(
                    row.len() == pitch.len(),
                    "{} line {}: expected {} values (one per pitch), found {}",
                    path.display(),
                    i + 1,
                    pitch.len(),
                    row.len()
                );
                Ok(row)
            })
            .collect()
    };
    Ok(RoscoTable {
        cp: matrix("Power coefficient")?,
        ct: matrix("Thrust coefficient")?,
        pitch,
        tsr,
    })
}

/// Prints the comparison of the map with a ROSCO table.
fn compare(args: &Args, model: &gale::model::ModelData, path: &std::path::Path) -> Result<()> {
    let t = read_rosco(path)?;
    let tsrs = range(&args.tsr, "--tsr")?;
    let pitches = range(&args.pitch, "--pitch")?;
    let (t_lo, t_hi) = (tsrs[0], tsrs[tsrs.len() - 1]);
    let (p_lo, p_hi) = (pitches[0], pitches[pitches.len() - 1]);
    let mut n = 0usize;
    let (mut sum_cp, mut sum_ct) = (0.0f64, 0.0f64);
    let (mut max_cp, mut max_ct) = ((0.0f64, 0.0, 0.0), (0.0f64, 0.0, 0.0));
    for (i, &tsr) in t.tsr.iter().enumerate() {
        for (j, &pitch) in t.pitch.iter().enumerate() {
            if !(t_lo..=t_hi).contains(&tsr)
                || !(p_lo..=p_hi).contains(&pitch)
                || t.cp[i][j] <= args.compare_min_cp
            {
                continue;
            }
            let c =
                rotor_coefficients_sheared(model, tsr, pitch.to_radians(), args.wind, args.shear);
            let (dcp, dct) = (c.cp - t.cp[i][j], c.ct - t.ct[i][j]);
            n += 1;
            sum_cp += dcp.abs();
            sum_ct += dct.abs();
            if dcp.abs() > max_cp.0.abs() {
                max_cp = (dcp, tsr, pitch);
            }
            if dct.abs() > max_ct.0.abs() {
                max_ct = (dct, tsr, pitch);
            }
        }
    }
    anyhow::ensure!(
        n > 0,
        "{}: no table point inside the ranges",
        path.display()
    );
    println!(
        "{n} points (TSR {t_lo}..{t_hi}, pitch {p_lo}..{p_hi} deg, reference Cp > {}):",
        args.compare_min_cp
    );
    println!(
        "  Cp: mean |gale - reference| {:.4}, largest {:+.4} at TSR {} pitch {} deg",
        sum_cp / n as f64,
        max_cp.0,
        max_cp.1,
        max_cp.2
    );
    println!(
        "  Ct: mean |gale - reference| {:.4}, largest {:+.4} at TSR {} pitch {} deg",
        sum_ct / n as f64,
        max_ct.0,
        max_ct.1,
        max_ct.2
    );
    Ok(())
}

/// `start:stop:step` (stop included) as its values, or an error naming the option `what`.
pub fn range(s: &str, what: &str) -> Result<Vec<f64>> {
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
    anyhow::ensure!(
        args.shear.is_finite() && (0.0..=1.0).contains(&args.shear),
        "--shear: expected a power-law exponent from 0 to 1 (-), found {}",
        args.shear
    );
    let mut turbine = Turbine::load(&args.turbine)?;
    if args.zero_end_loads {
        turbine.rotor.end_node_loads = gale::turbine::EndNodeLoads::Zero;
    }
    let mut settings = StepSettings::default();
    if args.static_polars {
        settings.aero.flags &= !AERO_UA_EQUILIBRIUM;
    }
    let model = build(&turbine, &settings)?;
    if let Some(path) = &args.compare {
        return compare(args, &model, path);
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["tsr", "pitch_deg", "cp", "ct", "cq"])?;
    for &p in &pitches {
        for &t in &tsrs {
            let c = rotor_coefficients_sheared(&model, t, p.to_radians(), args.wind, args.shear);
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
