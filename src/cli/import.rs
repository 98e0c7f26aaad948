//! `gale import`: an OpenFAST model as gale's own turbine files, for review and editing.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};

use gale::io::write_atomic;
use gale::turbine::openfast::{ImportOptions, import};

/// Arguments of `gale import`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The OpenFAST glue file (`.fst`) of a land-based turbine (ElastoDyn, AeroDyn 15,
    /// ServoDyn).
    pub fst: PathBuf,
    /// Folder for `turbine.toml`, `blade.csv`, `airfoils/`, the ElastoDyn tower and blade
    /// files, `spec.toml` (one case that follows the model's settings) and `import-notes.md`.
    #[arg(long)]
    pub out: PathBuf,
    /// Drop AeroDyn's prebend and sweep (BlCrvAC, BlSwpAC, BlCrvAng; otherwise modelled): the
    /// blade becomes straight, and the import notes their size.
    #[arg(long)]
    pub ignore_prebend: bool,
    /// Replace files already in `--out`.
    #[arg(long)]
    pub force: bool,
    /// Call this Bladed-style controller library (such as ROSCO's `libdiscon.so`) instead of
    /// ServoDyn's `DLL_FileName`: `[controller] kind = "dll"` in turbine.toml.
    #[arg(long)]
    pub controller_library: Option<PathBuf>,
    /// The controller's input file (ROSCO's DISCON.IN) instead of ServoDyn's `DLL_InFile`.
    #[arg(long)]
    pub controller_input: Option<PathBuf>,
    /// Fly the controller's DISCON.IN with gale's built-in ROSCO: `[controller] kind =
    /// "rosco"` in turbine.toml (no library needed).
    #[arg(long, conflicts_with = "controller_library")]
    pub rosco: bool,
}

/// Runs `gale import`.
pub fn run(args: &Args) -> Result<()> {
    if args.controller_input.is_some() && args.controller_library.is_none() && !args.rosco {
        bail!(
            "--controller-input names the input of a controller: give --controller-library or --rosco with it"
        );
    }
    let opts = ImportOptions {
        ignore_prebend: args.ignore_prebend,
        controller_library: args.controller_library.clone(),
        controller_input: args.controller_input.clone(),
        builtin_rosco: args.rosco,
    };
    let imported = import(&args.fst, &opts)?;
    // The files must assemble into a turbine before anything is written.
    imported
        .turbine(&args.fst)
        .context("the imported files do not make a valid turbine")?;
    let toml = args.out.join("turbine.toml");
    if toml.exists() && !args.force {
        bail!(
            "{} exists; pass --force to replace the files of an earlier import",
            toml.display()
        );
    }
    for (name, text) in &imported.files {
        if name.contains("..") || std::path::Path::new(name).is_absolute() {
            bail!("refusing to write {name:?} outside {}", args.out.display());
        }
        let path = args.out.join(name);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        write_atomic(&path, text.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let mut notes = format!(
        "# Notes of the import of {}\n\nWhat gale reads differently, ignores or leaves to the spec:\n\n",
        args.fst.display()
    );
    for n in &imported.notes {
        notes.push_str(&format!("- {n}\n"));
    }
    let spec_path = args.out.join("spec.toml");
    write_atomic(&spec_path, imported.spec.as_bytes())
        .with_context(|| format!("writing {}", spec_path.display()))?;
    let notes_path = args.out.join("import-notes.md");
    write_atomic(&notes_path, notes.as_bytes())
        .with_context(|| format!("writing {}", notes_path.display()))?;
    eprintln!(
        "gale: imported {} into {}: {} files, a spec that follows the model in spec.toml; notes in {}",
        args.fst.display(),
        args.out.display(),
        imported.files.len() + 2,
        notes_path.display()
    );
    for n in &imported.notes {
        eprintln!("  note: {n}");
    }
    Ok(())
}
