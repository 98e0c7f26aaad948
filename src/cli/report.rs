//! `gale report`: the HTML page of one or more runs' results.

use std::path::PathBuf;

use anyhow::Result;

/// Arguments of `gale report`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output directories of `gale run` (several: overlaid, with the % change of every
    /// lifetime DEL against the first).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// The page to write (default: `report.html` in the first directory); its figures go to
    /// `<stem>-figures/` beside it as SVG, PNG and CSV.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the command.
pub fn run(args: &Args) -> Result<()> {
    let html = args
        .out
        .clone()
        .unwrap_or_else(|| args.dirs[0].join("report.html"));
    let w = gale::report::write_report(&args.dirs, &html)?;
    for n in &w.notes {
        eprintln!("gale: report: {n}");
    }
    eprintln!(
        "gale: wrote {} with {} figures (SVG, PNG and the CSV of each in {})",
        w.html.display(),
        w.figures.len(),
        w.figures_dir.display()
    );
    Ok(())
}
