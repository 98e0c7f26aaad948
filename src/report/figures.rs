//! The report's figures, each built from the run files it plots: DEL against wind speed
//! (`cases.csv` and `bins.csv`), damage shares (`lifetime.csv`), operating curves
//! (`bins.csv`), time series and their spectra (`timeseries/<case>.csv`, `.out` or `.outb`,
//! read by `io::timeseries`).

use super::figure::{Figure, Mark, Marker, Series};
use super::run::{RunData, Table};
use super::spectrum::welch;
use crate::io::timeseries::TimeSeries;

/// A set of cases plotted as one colour: one run, one DLC of a run, or one of several runs
/// compared.
#[derive(Debug, Clone)]
pub struct Source<'a> {
    /// Legend name ("" for the only source).
    pub label: String,
    /// Its files.
    pub run: &'a RunData,
    /// Its colour index.
    pub colour: usize,
}

/// The channels whose operating curves are drawn (where the run has them).
pub const OPERATING: [&str; 4] = ["GenPwr", "RotSpeed", "BldPitch1", "RotThrust"];
/// The channels whose time series and spectra are drawn (where the run has them).
pub const KEY: [&str; 6] = [
    "GenPwr",
    "RotSpeed",
    "BldPitch1",
    "RootMyc1",
    "TwrBsMyt",
    "TwrBsMxt",
];
/// The channels whose damage shares are drawn side by side (where the run has them).
pub const SHARES: [&str; 4] = ["RootMyc1", "RootMxc1", "TwrBsMyt", "LSShftTq"];
/// The channels whose DEL figures come first, in this order.
pub const LOADS_FIRST: [&str; 8] = [
    "RootMyc1",
    "RootMxc1",
    "RootMyb1",
    "TwrBsMyt",
    "TwrBsMxt",
    "YawBrMyp",
    "LSShftTq",
    "RotThrust",
];
/// Channels that get no DEL figure: a DEL of the azimuth's sawtooth means nothing.
pub const NO_DEL: [&str; 1] = ["Azimuth"];

fn prefixed(label: &str, name: &str) -> String {
    if label.is_empty() {
        name.to_string()
    } else {
        format!("{label}: {name}")
    }
}

/// A figure id from free text: letters and digits kept, anything else `-`.
pub fn slug(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect()
}

/// Points of a series, `(x, y)`.
pub type Points = Vec<(f64, f64)>;

/// The ok cases' `(wind speed, <channel>_del)` and the bins' pooled `(wind speed, del)` of
/// one source.
pub fn del_points(run: &RunData, channel: &str) -> (Points, Points) {
    let mut seeds = Vec::new();
    if let Some(t) = &run.cases
        && let (Some(ws), Some(d), Some(st)) = (
            t.col("wind_speed"),
            t.col(&format!("{channel}_del")),
            t.col("status"),
        )
    {
        for r in 0..t.rows.len() {
            if t.text(r, st) == "ok" {
                seeds.push((t.num(r, ws), t.num(r, d)));
            }
        }
    }
    let bins = bin_column(run.bins.as_ref(), channel, "del");
    (seeds, bins)
}

/// `(wind speed, <stat>)` of `channel` over the rows of `bins.csv`.
pub fn bin_column(bins: Option<&Table>, channel: &str, stat: &str) -> Vec<(f64, f64)> {
    let Some(t) = bins else {
        return Vec::new();
    };
    let (Some(ws), Some(ch), Some(v)) = (t.col("wind_speed"), t.col("channel"), t.col(stat)) else {
        return Vec::new();
    };
    (0..t.rows.len())
        .filter(|r| t.text(*r, ch) == channel)
        .map(|r| (t.num(r, ws), t.num(r, v)))
        .collect()
}

/// DEL of `channel` against wind speed: each seed a point, each bin's pooled DEL a line.
pub fn del_vs_wind(sources: &[Source], channel: &str) -> Figure {
    let ch = sources.iter().find_map(|s| s.run.channel(channel));
    let (units, m) = ch.map_or((String::new(), 0.0), |c| (c.units.clone(), c.wohler_m));
    let mut f = Figure::new(
        &format!("del-{}", slug(channel)),
        &format!("{channel}: damage-equivalent load against wind speed"),
        "hub-height wind speed (m/s)",
        &format!("{channel} DEL, m = {m} ({units})"),
    );
    for s in sources {
        let (seeds, bins) = del_points(s.run, channel);
        f.series.push(Series {
            name: prefixed(&s.label, "seeds"),
            mark: Mark::Points,
            colour: s.colour,
            points: seeds,
        });
        f.series.push(Series {
            name: prefixed(&s.label, "bin (seeds pooled)"),
            mark: Mark::Line,
            colour: s.colour,
            points: bins,
        });
    }
    f.caption = format!(
        "Points: each case's DEL (cases.csv, {channel}_del); line: each wind-speed bin's DEL from \
         its seeds' pooled rainflow counts (bins.csv). 1 Hz equivalent, Wöhler exponent {m}."
    );
    f
}

/// The share columns of `lifetime.csv` and the names the report gives them: `share_10.00`
/// is the 10 m/s bin (`10`), `share_dlc_1.2` the DLC 1.2.
pub fn share_columns(t: &Table) -> Vec<(usize, String)> {
    t.header
        .iter()
        .enumerate()
        .filter_map(|(i, h)| {
            let rest = h.strip_prefix("share_")?;
            Some((
                i,
                match rest.strip_prefix("dlc_") {
                    Some(id) => format!("DLC {id}"),
                    None => rest
                        .parse::<f64>()
                        .map_or_else(|_| rest.to_string(), |v| format!("{v}")),
                },
            ))
        })
        .collect()
}

/// Each bin's (or each DLC's) share of the lifetime damage of a few channels, as bars side
/// by side: x is the category's index.
pub fn damage_shares(run: &RunData) -> Option<Figure> {
    let t = run.lifetime.as_ref()?;
    let cols = share_columns(t);
    let ch = t.col("channel")?;
    let rows: Vec<(usize, &str)> = SHARES
        .iter()
        .filter_map(|name| {
            (0..t.rows.len())
                .find(|r| t.text(*r, ch) == *name)
                .map(|r| (r, *name))
        })
        .collect();
    if cols.is_empty() || rows.is_empty() {
        return None;
    }
    let dlc = cols.iter().any(|(_, n)| n.starts_with("DLC"));
    let mut f = Figure::new(
        "damage-shares",
        if dlc {
            "Share of the lifetime damage by DLC"
        } else {
            "Share of the lifetime damage by wind-speed bin"
        },
        if dlc { "DLC" } else { "wind-speed bin (m/s)" },
        "share of lifetime damage (%)",
    );
    let n = rows.len() as f64;
    let width = 0.8 / n;
    for (k, (r, name)) in rows.iter().enumerate() {
        let off = -0.4 + width * (k as f64 + 0.5);
        f.series.push(Series {
            name: name.to_string(),
            mark: Mark::Bars {
                width_milli: (width * 1000.0).round() as u32,
            },
            colour: k,
            points: cols
                .iter()
                .enumerate()
                .map(|(i, (c, _))| (i as f64 + off, 100.0 * t.num(*r, *c)))
                .collect(),
        });
    }
    f.categories = cols.into_iter().map(|(_, n)| n).collect();
    f.caption = format!(
        "Each {}'s share of the lifetime damage (Miner's sum) of each channel (lifetime.csv, share_* columns).",
        if dlc { "DLC" } else { "wind-speed bin" }
    );
    Some(f)
}

/// The operating curve of `channel`: the bins' mean, minimum and maximum against wind speed.
pub fn operating_curve(sources: &[Source], channel: &str) -> Option<Figure> {
    let units = sources
        .iter()
        .find_map(|s| s.run.channel(channel))?
        .units
        .clone();
    let mut f = Figure::new(
        &format!("op-{}", slug(channel)),
        &format!("Operating curve: {channel}"),
        "hub-height wind speed (m/s)",
        &format!("{channel} ({units})"),
    );
    for s in sources {
        let b = s.run.bins.as_ref();
        for (stat, mark) in [
            ("mean", Mark::Line),
            ("min", Mark::ThinLine),
            ("max", Mark::ThinLine),
        ] {
            f.series.push(Series {
                name: if stat == "mean" {
                    prefixed(&s.label, "mean")
                } else {
                    String::new()
                },
                mark,
                colour: s.colour,
                points: bin_column(b, channel, stat),
            });
        }
    }
    f.caption = format!(
        "Thick line: each wind-speed bin's mean of {channel} over its seeds; thin lines: the \
         bin's minimum and maximum (bins.csv)."
    );
    f.has_data().then_some(f)
}

/// Time (s) and the values of `channel` in a written time series, where it has both.
fn time_and<'a>(ts: &'a TimeSeries, channel: &str) -> Option<(&'a [f64], &'a [f64])> {
    let t = ts.time()?;
    let k = ts.index(channel)?;
    Some((t, &ts.columns[k]))
}

/// The time series of `channel` in case `case` of each source that wrote it.
pub fn time_series(
    sources: &[(Source, &TimeSeries)],
    case: &str,
    channel: &str,
    units: &str,
) -> Option<Figure> {
    let mut f = Figure::new(
        &format!("ts-{}-{}", slug(case), slug(channel)),
        &format!("{case}: {channel}"),
        "time (s)",
        &format!("{channel} ({units})"),
    );
    for (s, ts) in sources {
        let Some((time, values)) = time_and(ts, channel) else {
            continue;
        };
        f.series.push(Series {
            name: s.label.to_string(),
            mark: Mark::Line,
            colour: s.colour,
            points: time.iter().copied().zip(values.iter().copied()).collect(),
        });
    }
    f.caption = format!("{channel} of case {case} (timeseries/{case}.*).");
    f.has_data().then_some(f)
}

/// Welch segment length (samples): 2048, about 100 s at gale's default 20 Hz output.
pub const SEGMENT: usize = 2048;
/// Highest frequency a spectrum shows (Hz).
pub const SPECTRUM_MAX_HZ: f64 = 4.0;

/// The PSD of `channel` in case `case` of each source, with the 1P and 3P of the first
/// source's mean rotor speed and the natural frequencies `modes` (label, Hz) marked.
pub fn spectrum(
    sources: &[(Source, &TimeSeries)],
    case: &str,
    channel: &str,
    units: &str,
    modes: &[(String, f64)],
) -> Option<Figure> {
    let mut f = Figure::new(
        &format!("psd-{}-{}", slug(case), slug(channel)),
        &format!("{case}: spectrum of {channel}"),
        "frequency (Hz)",
        &format!("PSD of {channel} (({units})²/Hz)"),
    );
    f.log_y = true;
    let mut top = 0.0f64;
    let mut rpm = None;
    for (s, ts) in sources {
        let Some((time, values)) = time_and(ts, channel) else {
            continue;
        };
        if time.len() < 16 {
            continue;
        }
        let dt = (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64;
        let Some(sp) = welch(values, 1.0 / dt, SEGMENT) else {
            continue;
        };
        top = top.max(*sp.frequency_hz.last().unwrap_or(&0.0));
        if rpm.is_none()
            && let Some((_, v)) = time_and(ts, "RotSpeed")
        {
            rpm = Some(v.iter().sum::<f64>() / v.len() as f64);
        }
        f.series.push(Series {
            name: s.label.to_string(),
            mark: Mark::Line,
            colour: s.colour,
            points: sp
                .frequency_hz
                .iter()
                .copied()
                .zip(sp.psd.iter().copied())
                .skip(1)
                .filter(|(fr, _)| *fr <= SPECTRUM_MAX_HZ)
                .collect(),
        });
    }
    let top = top.min(SPECTRUM_MAX_HZ);
    if let Some(rpm) = rpm.filter(|r| *r > 0.1) {
        for (n, l) in [(1.0, "1P"), (3.0, "3P"), (6.0, "6P")] {
            let x = n * rpm / 60.0;
            if x <= top {
                f.markers.push(Marker {
                    x,
                    label: l.to_string(),
                });
            }
        }
    }
    for (l, hz) in modes {
        if *hz > 0.0 && *hz <= top {
            f.markers.push(Marker {
                x: *hz,
                label: l.clone(),
            });
        }
    }
    f.caption = format!(
        "Welch PSD of {channel} (Hann segments of {SEGMENT} samples, half overlapping, mean \
         removed; timeseries/{case}.*). Marked: 1P, 3P and 6P of the case's mean rotor \
         speed, and the parked turbine's natural frequencies (gale modes --coupled)."
    );
    f.has_data().then_some(f)
}
