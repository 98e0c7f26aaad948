//! Time series in OpenFAST's own output formats, laid out as OpenFAST writes them so that
//! openfast_io's `FASTOutputFile`, pCrunch and welib/pyFAST read gale's files as theirs.
//!
//! **Text (`.out`).** Eight header lines, as OpenFAST's glue code writes them with its
//! default tab delimiter: a blank line; `Predictions were generated on DD-Mon-YYYY at
//! HH:MM:SS using gale X`; ` linked with …` (one leading space); a blank line;
//! `Description from the gale input: …`; a blank line; the channel names; the units in
//! parentheses. Names and units are tab-separated without padding. Time is Fortran
//! `F<w>.4` with OpenFAST's width (at least 10, wider for long runs), every other channel a
//! tab and `ES15.7E2` (OpenFAST's `OutFmt` is the user's choice; 8 significant digits carry
//! every f32 gale computes, where the example decks' `ES10.3E2` would keep 4).
//!
//! **Binary (`.outb`).** OpenFAST's file format 4 (`FileFmtID_ChanLen_In`, what OpenFAST
//! writes by default since v3): the name length in the header, a constant time step given
//! by its first time and increment, and every channel packed in int16 with a per-channel
//! scale and offset over the channel's range, so a value is recovered within half a step of
//! range / 65,535. The uncompressed form (format 3, f64 data) is written by
//! [`to_outb_uncompressed`]; it fixes names at 10 characters, which gale's names fit.
//!
//! The date in the second line is the current UTC time, or `SOURCE_DATE_EPOCH` where that is
//! set, so a build system can make the files byte-reproducible.

/// OpenFAST's least column width of its text output (characters).
const MIN_CHAN_LEN: usize = 10;
/// Decimals of the `ES15.7E2` channel format.
const ES_DECIMALS: usize = 7;
/// Width of the `ES15.7E2` channel format (characters).
const ES_WIDTH: usize = 15;

/// A value in Fortran's `ESw.dE2` format: one digit before the point, `decimals` after, an
/// exponent of sign and two digits, right-aligned in `width`. Non-finite values as gfortran
/// writes them (`NaN`, `Infinity`, `-Infinity`).
pub fn fortran_es(v: f64, width: usize, decimals: usize) -> String {
    let body = if v.is_nan() {
        "NaN".to_string()
    } else if v.is_infinite() {
        if v > 0.0 { "Infinity" } else { "-Infinity" }.to_string()
    } else {
        let s = format!("{v:.decimals$E}");
        let (mantissa, exp) = s.split_once('E').expect("Rust's E format has an exponent");
        let e: i32 = exp.parse().expect("an integer exponent");
        let sign = if e < 0 { '-' } else { '+' };
        format!("{mantissa}E{sign}{:02}", e.abs())
    };
    format!("{body:>width$}")
}

/// A value in Fortran's `Fw.4` format, right-aligned in `width`.
pub fn fortran_f4(v: f64, width: usize) -> String {
    format!("{v:>width$.4}")
}

const MONTHS: [&str; 12] = [
    "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
];

/// `DD-Mon-YYYY` and `HH:MM:SS` of `secs` after the Unix epoch (UTC), as OpenFAST's
/// `CurDate` and `CurTime` print them.
pub fn date_time(secs: u64) -> (String, String) {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    (
        format!("{day:02}-{}-{year}", MONTHS[(month - 1) as usize]),
        format!("{:02}:{:02}:{:02}", rem / 3600, (rem / 60) % 60, rem % 60),
    )
}

/// Seconds since the epoch for the header: `SOURCE_DATE_EPOCH` where set, else now.
fn header_epoch() -> u64 {
    std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs())
        })
}

fn generated_line() -> String {
    let (date, time) = date_time(header_epoch());
    format!(
        "Predictions were generated on {date} at {time} using gale {}",
        env!("CARGO_PKG_VERSION")
    )
}

/// What OpenFAST's third line lists (its linked modules); gale's are its own.
const LINKED: &str =
    "linked with gale's modal structure, blade-element momentum rotor and controller kernels";

/// Width of the time column (characters): OpenFAST's `TChanLen`, at least 10 and wide
/// enough for the last time with four decimals.
fn time_width(time: &[f64]) -> usize {
    let t_max = time.iter().fold(0.0f64, |a, t| a.max(t.abs()));
    if t_max < 1.0 {
        MIN_CHAN_LEN
    } else {
        MIN_CHAN_LEN.max(t_max.log10() as usize + 7)
    }
}

/// A time series in OpenFAST's text output layout (see the module doc). `units` without
/// parentheses; `rows[k]` holds every channel at `time[k]`.
pub fn to_out(
    description: &str,
    names: &[&str],
    units: &[&str],
    time: &[f64],
    rows: &[Vec<f64>],
) -> Vec<u8> {
    let tw = time_width(time);
    let mut s = String::with_capacity(256 + rows.len() * (tw + (names.len()) * (ES_WIDTH + 1)));
    s += "\n";
    s += &generated_line();
    s += "\n ";
    s += LINKED;
    s += "\n\n";
    s += "Description from the gale input: ";
    s += description.lines().next().unwrap_or("");
    s += "\n\nTime";
    for n in names {
        s.push('\t');
        s += n;
    }
    s += "\n(s)";
    for u in units {
        s += &format!("\t({u})");
    }
    s += "\n";
    for (t, r) in time.iter().zip(rows) {
        s += &fortran_f4(*t, tw);
        for v in r {
            s.push('\t');
            s += &fortran_es(*v, ES_WIDTH, ES_DECIMALS);
        }
        s += "\n";
    }
    s.into_bytes()
}

/// Errors writing a binary file.
#[derive(Debug, thiserror::Error)]
pub enum OutbError {
    /// The series cannot be written in this format.
    #[error("cannot write OpenFAST binary output: {0}")]
    Unwritable(String),
}

fn padded(out: &mut Vec<u8>, s: &str, n: usize) {
    let b = s.as_bytes();
    let k = b.len().min(n);
    out.extend_from_slice(&b[..k]);
    out.extend(std::iter::repeat_n(b' ', n - k));
}

/// The constant time step of `time` (s): its first value and increment. An error where the
/// steps are not equal within 1e-9 of a step.
fn time_step(time: &[f64]) -> Result<(f64, f64), OutbError> {
    let t0 = time.first().copied().unwrap_or(0.0);
    let dt = if time.len() > 1 {
        time[1] - time[0]
    } else {
        0.0
    };
    for (k, t) in time.iter().enumerate() {
        if ((t - t0) - dt * k as f64).abs() > 1e-9 * dt.abs().max(1.0) {
            return Err(OutbError::Unwritable(format!(
                "the time step is not constant (sample {k} at {t} s)"
            )));
        }
    }
    Ok((t0, dt))
}

fn header(
    id: i16,
    len_name: Option<usize>,
    n_ch: usize,
    time: &[f64],
) -> Result<Vec<u8>, OutbError> {
    let (t0, dt) = time_step(time)?;
    let nt = i32::try_from(time.len())
        .map_err(|_| OutbError::Unwritable(format!("{} time steps", time.len())))?;
    let n = i32::try_from(n_ch).map_err(|_| OutbError::Unwritable(format!("{n_ch} channels")))?;
    let mut b = Vec::new();
    b.extend_from_slice(&id.to_le_bytes());
    if let Some(l) = len_name {
        b.extend_from_slice(&(l as i16).to_le_bytes());
    }
    b.extend_from_slice(&n.to_le_bytes());
    b.extend_from_slice(&nt.to_le_bytes());
    b.extend_from_slice(&t0.to_le_bytes());
    b.extend_from_slice(&dt.to_le_bytes());
    Ok(b)
}

fn names_units(b: &mut Vec<u8>, description: &str, names: &[&str], units: &[&str], len: usize) {
    let desc = description.lines().next().unwrap_or("");
    b.extend_from_slice(&(desc.len() as i32).to_le_bytes());
    b.extend_from_slice(desc.as_bytes());
    padded(b, "Time", len);
    for n in names {
        padded(b, n, len);
    }
    padded(b, "(s)", len);
    for u in units {
        padded(b, &format!("({u})"), len);
    }
}

const INT_MIN: f64 = -32768.0;
const INT_MAX: f64 = 32767.0;

/// Scale and offset of one channel over its range, as OpenFAST packs it: the range spans
/// every int16, packed = round(scale · value + offset). A constant channel gets scale 1.
fn scaling(col: impl Iterator<Item = f64>) -> (f32, f32) {
    let (lo, hi) = col
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (1.0, 0.0);
    }
    let scale = if hi > lo {
        ((INT_MAX - INT_MIN) / (hi - lo)) as f32
    } else {
        1.0
    };
    let offset = (INT_MIN - scale as f64 * lo) as f32;
    (scale, offset)
}

/// A time series as OpenFAST binary output, file format 4 (int16 channels with the name
/// length in the header; see the module doc). `time` must have a constant step.
pub fn to_outb(
    description: &str,
    names: &[&str],
    units: &[&str],
    time: &[f64],
    rows: &[Vec<f64>],
) -> Result<Vec<u8>, OutbError> {
    let n_ch = names.len();
    let len = names
        .iter()
        .map(|n| n.len())
        .chain(units.iter().map(|u| u.len() + 2))
        .fold(MIN_CHAN_LEN, usize::max);
    let mut b = header(4, Some(len), n_ch, time)?;
    let scales: Vec<(f32, f32)> = (0..n_ch)
        .map(|c| scaling(rows.iter().map(|r| r[c])))
        .collect();
    for (s, _) in &scales {
        b.extend_from_slice(&s.to_le_bytes());
    }
    for (_, o) in &scales {
        b.extend_from_slice(&o.to_le_bytes());
    }
    names_units(&mut b, description, names, units, len);
    b.reserve(rows.len() * n_ch * 2);
    for r in rows {
        for (v, (s, o)) in r.iter().zip(&scales) {
            let p = (*s as f64 * v + *o as f64).clamp(INT_MIN, INT_MAX).round();
            let p = if p.is_nan() { 0 } else { p as i16 };
            b.extend_from_slice(&p.to_le_bytes());
        }
    }
    Ok(b)
}

/// A time series as OpenFAST's uncompressed binary output, file format 3 (f64 channels,
/// names and units in 10 characters). An error where a name or unit is longer.
pub fn to_outb_uncompressed(
    description: &str,
    names: &[&str],
    units: &[&str],
    time: &[f64],
    rows: &[Vec<f64>],
) -> Result<Vec<u8>, OutbError> {
    if let Some(n) = names
        .iter()
        .map(|n| n.to_string())
        .chain(units.iter().map(|u| format!("({u})")))
        .find(|n| n.len() > MIN_CHAN_LEN)
    {
        return Err(OutbError::Unwritable(format!(
            "`{n}` is longer than the 10 characters of file format 3"
        )));
    }
    let mut b = header(3, None, names.len(), time)?;
    names_units(&mut b, description, names, units, MIN_CHAN_LEN);
    for r in rows {
        for v in r {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    Ok(b)
}
