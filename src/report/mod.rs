//! `gale report`: one self-contained HTML page of a run's results (inline SVG, no network,
//! no script), with every figure also written as SVG, PNG and the CSV of its numbers.
//!
//! [`run`] reads an output directory, [`figures`] turns its files into [`figure::Figure`]s
//! (data only), [`figure`] draws them with plotters, [`spectrum`] is Welch's PSD, and
//! [`page`] lays out the HTML. Several directories are overlaid, one colour each, with a
//! table of the % change of every lifetime DEL against the first.

pub mod figure;
pub mod figures;
pub mod page;
pub mod run;
pub mod spectrum;

use std::path::{Path, PathBuf};

use figure::Figure;
use figures::Source;
use run::RunData;

/// Errors of `gale report`, each naming the file.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A run directory could not be read.
    #[error(transparent)]
    Run(#[from] run::RunError),
    /// A figure or the page could not be written.
    #[error("{0}")]
    Write(String),
    /// Nothing to report.
    #[error("gale report: give at least one output directory")]
    NoRuns,
}

/// What [`write_report`] wrote.
#[derive(Debug, Clone)]
pub struct Written {
    /// The HTML page.
    pub html: PathBuf,
    /// The directory of the figures' SVG, PNG and CSV files.
    pub figures_dir: PathBuf,
    /// The figures' ids, in page order.
    pub figures: Vec<String>,
    /// What could not be shown, and why (a turbine that did not load, an unreadable series).
    pub notes: Vec<String>,
}

/// The directory of the figures of the page `html`: `report.html` → `report-figures/`.
pub fn figures_dir(html: &Path) -> PathBuf {
    let stem = html
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "report".into());
    html.with_file_name(format!("{stem}-figures"))
}

/// A titled group of figures on the page.
#[derive(Debug, Clone)]
pub struct Section {
    /// Heading.
    pub title: String,
    /// Text under the heading.
    pub intro: String,
    /// Its figures.
    pub figures: Vec<Figure>,
}

/// The natural frequencies marked on spectra: the parked coupled turbine's modes (as
/// `gale modes --coupled --no-tower-torsion`), the first of each kind (but the collective edge
/// mode), merged where two lie within 0.03 Hz.
pub fn marked_modes(turbine: &str) -> Result<Vec<(String, f64)>, String> {
    let t = crate::turbine::Turbine::load(turbine).map_err(|e| e.to_string())?;
    let modes = crate::model::linear::parked_modes(&t, false).map_err(|e| e.to_string())?;
    let mut out: Vec<(String, f64)> = Vec::new();
    let mut seen: Vec<String> = Vec::new();
    for m in modes {
        // The collective edge mode (above 3 Hz here) stays unmarked: rarely seen in loads.
        if seen.contains(&m.label)
            || m.frequency_hz > figures::SPECTRUM_MAX_HZ
            || m.label == "collective edge"
        {
            continue;
        }
        seen.push(m.label.clone());
        let short = short_label(&m.label);
        match out
            .iter_mut()
            .find(|(_, f)| (f - m.frequency_hz).abs() < 0.03)
        {
            Some(o) => o.0 = format!("{}/{short}", o.0),
            None => out.push((short, m.frequency_hz)),
        }
    }
    Ok(out)
}

fn short_label(l: &str) -> String {
    match l {
        "side-side 1" => "SS1".into(),
        "fore-aft 1" => "FA1".into(),
        "side-side 2" => "SS2".into(),
        "fore-aft 2" => "FA2".into(),
        "drivetrain" => "DT".into(),
        "flap 1" => "flap1".into(),
        "edge 1" => "edge1".into(),
        "flap 2" => "flap2".into(),
        other => other.replace(' ', ""),
    }
}

/// The sources of the figures: each run, or each DLC of a DLC table's run; labelled when
/// there is more than one.
fn sources(runs: &[RunData]) -> Vec<Source<'_>> {
    let mut out = Vec::new();
    for r in runs {
        if r.dlcs.is_empty() {
            out.push((r.label.clone(), r));
        } else {
            for (id, d) in &r.dlcs {
                let label = if runs.len() > 1 {
                    format!("{} DLC {id}", r.label)
                } else {
                    format!("DLC {id}")
                };
                out.push((label, d));
            }
        }
    }
    let single = out.len() == 1;
    out.into_iter()
        .enumerate()
        .map(|(i, (label, run))| Source {
            label: if single { String::new() } else { label },
            run,
            colour: i,
        })
        .collect()
}

/// Builds the page's sections from the runs.
pub fn sections(runs: &[RunData], notes: &mut Vec<String>) -> Vec<Section> {
    let srcs = sources(runs);
    let mut out = Vec::new();
    let first = &runs[0];
    // DEL against wind speed, one figure per channel that has a lifetime DEL.
    let mut dels = Vec::new();
    let lifetime_channels: Vec<String> = first
        .lifetime
        .as_ref()
        .and_then(|t| {
            let c = t.col("channel")?;
            Some(
                (0..t.rows.len())
                    .map(|r| t.text(r, c).to_string())
                    .collect(),
            )
        })
        .unwrap_or_default();
    // The structural loads first, in the order load engineers read them, then the rest.
    let mut ordered: Vec<&String> = figures::LOADS_FIRST
        .iter()
        .filter_map(|c| lifetime_channels.iter().find(|x| x == c))
        .collect();
    ordered.extend(
        lifetime_channels
            .iter()
            .filter(|c| !figures::LOADS_FIRST.contains(&c.as_str())),
    );
    for ch in ordered {
        if figures::NO_DEL.contains(&ch.as_str()) {
            continue;
        }
        let f = figures::del_vs_wind(&srcs, ch);
        if f.has_data() && f.series.iter().any(|s| s.points.iter().any(|p| p.1 != 0.0)) {
            dels.push(f);
        }
    }
    out.push(Section {
        title: "Damage-equivalent loads against wind speed".into(),
        intro: "Each seed's DEL as a point and each bin's DEL (the seeds' cycles pooled) as a \
                line, per channel."
            .into(),
        figures: dels,
    });
    let mut shares = Vec::new();
    for r in runs {
        if let Some(mut f) = figures::damage_shares(r) {
            if runs.len() > 1 {
                f.id = format!("{}-{}", f.id, figures::slug(&r.label));
                f.title = format!("{}: {}", r.label, f.title);
            }
            shares.push(f);
        }
    }
    out.push(Section {
        title: "Where the damage comes from".into(),
        intro: "Each bar is one bin's (or DLC's) share of the lifetime damage of a channel.".into(),
        figures: shares,
    });
    out.push(Section {
        title: "Operating curves".into(),
        intro: "Bin means with the bins' extremes.".into(),
        figures: figures::OPERATING
            .iter()
            .filter_map(|c| figures::operating_curve(&srcs, c))
            .collect(),
    });
    // Time series and spectra of every case written, overlaid over the sources that have it.
    let modes = match first.turbine() {
        Some(t) => marked_modes(&t).unwrap_or_else(|e| {
            notes.push(format!(
                "natural frequencies not marked: turbine `{t}` did not load: {e}"
            ));
            Vec::new()
        }),
        None => Vec::new(),
    };
    let mut cases: Vec<String> = Vec::new();
    for s in &srcs {
        for ts in &s.run.timeseries {
            if !cases.contains(&ts.case) {
                cases.push(ts.case.clone());
            }
        }
    }
    let mut ts_figs = Vec::new();
    let mut psd_figs = Vec::new();
    for case in &cases {
        let mut loaded = Vec::new();
        for s in &srcs {
            if let Some(ts) = s.run.timeseries.iter().find(|t| &t.case == case) {
                match crate::io::timeseries::TimeSeries::read(&ts.path) {
                    Ok(data) => loaded.push((s.clone(), data)),
                    Err(e) => notes.push(format!("time series not shown: {e}")),
                }
            }
        }
        let pairs: Vec<(Source, &crate::io::timeseries::TimeSeries)> =
            loaded.iter().map(|(s, d)| (s.clone(), d)).collect();
        for ch in figures::KEY {
            let units = srcs
                .iter()
                .find_map(|s| s.run.channel(ch))
                .map(|c| c.units.clone())
                .unwrap_or_default();
            if let Some(f) = figures::time_series(&pairs, case, ch, &units) {
                ts_figs.push(f);
            }
            if let Some(f) = figures::spectrum(&pairs, case, ch, &units, &modes) {
                psd_figs.push(f);
            }
        }
    }
    out.push(Section {
        title: "Time series".into(),
        intro: if cases.is_empty() {
            "No case's time series was written; list cases under `timeseries` in the spec.".into()
        } else {
            "The key channels of the cases written (`timeseries` in the spec).".into()
        },
        figures: ts_figs,
    });
    out.push(Section {
        title: "Spectra".into(),
        intro: "Power spectral densities of the same cases, with the rotor harmonics and the \
                turbine's natural frequencies marked."
            .into(),
        figures: psd_figs,
    });
    out
}

/// Reads the output directories `dirs`, writes the page `html` and its figures (SVG, PNG,
/// CSV) in [`figures_dir`]`(html)`, each file atomically.
pub fn write_report(dirs: &[PathBuf], html: &Path) -> Result<Written, ReportError> {
    if dirs.is_empty() {
        return Err(ReportError::NoRuns);
    }
    let runs: Vec<RunData> = dirs
        .iter()
        .map(|d| RunData::load(d))
        .collect::<Result<_, _>>()?;
    let mut notes = Vec::new();
    let secs = sections(&runs, &mut notes);
    let fig_dir = figures_dir(html);
    std::fs::create_dir_all(&fig_dir)
        .map_err(|e| ReportError::Write(format!("{}: {e}", fig_dir.display())))?;
    let mut svgs = Vec::new();
    let mut ids = Vec::new();
    for s in &secs {
        let mut list = Vec::new();
        for f in &s.figures {
            let svg = f.write_files(&fig_dir).map_err(ReportError::Write)?;
            ids.push(f.id.clone());
            list.push(svg);
        }
        svgs.push(list);
    }
    let rel = fig_dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let text = page::html(&runs, &secs, &svgs, &rel, &notes);
    crate::io::write_atomic(html, text.as_bytes())
        .map_err(|e| ReportError::Write(format!("{}: {e}", html.display())))?;
    Ok(Written {
        html: html.to_path_buf(),
        figures_dir: fig_dir,
        figures: ids,
        notes,
    })
}
