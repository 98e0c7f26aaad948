//! Reading time series for post-processing: CSV (a header row of channel names, optionally a
//! row of units), OpenFAST text output (`.out`: header lines, a row of channel names starting
//! with `Time`, a row of units, then data) and OpenFAST binary output (`.outb`, file formats 1
//! to 4 of OpenFAST's writer: with a packed time column, with a start time and step, without
//! compression, and with the channel-name length in the header).

use std::path::Path;

/// A time series: named channels as columns.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeSeries {
    /// Channel names, time first where the file has a time channel.
    pub names: Vec<String>,
    /// Units per channel (empty strings where the file gives none).
    pub units: Vec<String>,
    /// Samples per channel, all of the same length.
    pub columns: Vec<Vec<f64>>,
}

/// Errors reading a time series; each names the file, and the line or byte where it can.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The content is malformed.
    #[error("{path}{}: {message}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    Format {
        /// The file.
        path: String,
        /// 1-based line, for text files.
        line: Option<usize>,
        /// What was expected.
        message: String,
    },
}

fn format_err(path: &str, line: Option<usize>, message: impl Into<String>) -> ReadError {
    ReadError::Format {
        path: path.into(),
        line,
        message: message.into(),
    }
}

impl TimeSeries {
    /// Reads `path`, by extension: `.outb` binary, `.out` OpenFAST text, anything else CSV.
    pub fn read(path: &Path) -> Result<TimeSeries, ReadError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| ReadError::Io {
            path: name.clone(),
            source,
        })?;
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "outb" => parse_outb(&name, &bytes),
            "out" => parse_out(&name, &String::from_utf8_lossy(&bytes)),
            _ => parse_csv(&name, &String::from_utf8_lossy(&bytes)),
        }
    }

    /// Index of the channel called `name` (case-insensitive).
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n.eq_ignore_ascii_case(name))
    }

    /// The time column: a channel named `Time` (case-insensitive), if any.
    pub fn time(&self) -> Option<&[f64]> {
        self.index("Time").map(|i| self.columns[i].as_slice())
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

fn numbers(path: &str, line: usize, fields: &[&str], n: usize) -> Result<Vec<f64>, ReadError> {
    if fields.len() != n {
        return Err(format_err(
            path,
            Some(line),
            format!("expected {n} values, found {}", fields.len()),
        ));
    }
    fields
        .iter()
        .enumerate()
        .map(|(i, f)| {
            f.trim().parse::<f64>().map_err(|_| {
                format_err(
                    path,
                    Some(line),
                    format!("column {}: expected a number, found `{}`", i + 1, f.trim()),
                )
            })
        })
        .collect()
}

fn columns(rows: Vec<Vec<f64>>, n: usize) -> Vec<Vec<f64>> {
    let mut cols = vec![Vec::with_capacity(rows.len()); n];
    for r in rows {
        for (c, v) in cols.iter_mut().zip(r) {
            c.push(v);
        }
    }
    cols
}

/// CSV: `#` comment lines skipped; the first row names the channels; a second row that is not
/// numeric is taken as units.
pub fn parse_csv(path: &str, text: &str) -> Result<TimeSeries, ReadError> {
    let mut names: Option<Vec<String>> = None;
    let mut units: Option<Vec<String>> = None;
    let mut rows = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim_end_matches('\r');
        if line.trim().is_empty() || line.trim_start().starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').collect();
        let Some(n) = names.as_ref().map(Vec::len) else {
            names = Some(
                fields
                    .iter()
                    .map(|f| f.trim().trim_matches('"').to_string())
                    .collect(),
            );
            continue;
        };
        // A units row: right after the names, with no field that reads as a number.
        if rows.is_empty()
            && units.is_none()
            && fields.len() == n
            && fields.iter().all(|f| f.trim().parse::<f64>().is_err())
        {
            units = Some(
                fields
                    .iter()
                    .map(|f| f.trim().trim_matches('"').to_string())
                    .collect(),
            );
            continue;
        }
        rows.push(numbers(path, i + 1, &fields, n)?);
    }
    let names = names.ok_or_else(|| format_err(path, None, "no header row of channel names"))?;
    let n = names.len();
    Ok(TimeSeries {
        units: units.unwrap_or_else(|| vec![String::new(); n]),
        columns: columns(rows, n),
        names,
    })
}

/// OpenFAST text output: the first row whose first field is `Time` names the channels; the
/// next row holds units in parentheses; data rows follow (tab- or space-separated).
pub fn parse_out(path: &str, text: &str) -> Result<TimeSeries, ReadError> {
    let lines: Vec<&str> = text.lines().map(|l| l.trim_end_matches('\r')).collect();
    let header = lines
        .iter()
        .position(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|f| f.eq_ignore_ascii_case("time"))
        })
        .ok_or_else(|| format_err(path, None, "no channel-name row starting with `Time`"))?;
    let names: Vec<String> = lines[header]
        .split_whitespace()
        .map(str::to_string)
        .collect();
    let n = names.len();
    let mut first_data = header + 1;
    let mut units = vec![String::new(); n];
    if let Some(u) = lines.get(header + 1)
        && u.trim_start().starts_with('(')
    {
        let found: Vec<String> = u
            .split_whitespace()
            .map(|s| s.trim_matches(|c| c == '(' || c == ')').to_string())
            .collect();
        if found.len() == n {
            units = found;
        }
        first_data += 1;
    }
    let mut rows = Vec::new();
    for (i, line) in lines.iter().enumerate().skip(first_data) {
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        rows.push(numbers(path, i + 1, &fields, n)?);
    }
    Ok(TimeSeries {
        names,
        units,
        columns: columns(rows, n),
    })
}

struct Reader<'a> {
    path: &'a str,
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize, what: &str) -> Result<&[u8], ReadError> {
        if n > self.bytes.len().saturating_sub(self.at) {
            return Err(format_err(
                self.path,
                None,
                format!(
                    "the file ends at byte {} while reading {what}",
                    self.bytes.len()
                ),
            ));
        }
        let s = &self.bytes[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn i16(&mut self, what: &str) -> Result<i16, ReadError> {
        Ok(i16::from_le_bytes(
            self.take(2, what)?.try_into().expect("2 bytes"),
        ))
    }
    fn i32(&mut self, what: &str) -> Result<i32, ReadError> {
        Ok(i32::from_le_bytes(
            self.take(4, what)?.try_into().expect("4 bytes"),
        ))
    }
    fn f32(&mut self, what: &str) -> Result<f32, ReadError> {
        Ok(f32::from_le_bytes(
            self.take(4, what)?.try_into().expect("4 bytes"),
        ))
    }
    fn f64(&mut self, what: &str) -> Result<f64, ReadError> {
        Ok(f64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }
    fn text(&mut self, n: usize, what: &str) -> Result<String, ReadError> {
        Ok(String::from_utf8_lossy(self.take(n, what)?)
            .trim()
            .to_string())
    }
}

/// OpenFAST binary output (little-endian). File format IDs: 1 packed time column, 2 start time
/// and step, 3 start time and step with uncompressed f64 data, 4 as 2 with the name length in
/// the header. Channel data are int16 scaled per channel: value = (packed − offset) / scale.
pub fn parse_outb(path: &str, bytes: &[u8]) -> Result<TimeSeries, ReadError> {
    let mut r = Reader { path, bytes, at: 0 };
    let id = r.i16("the file format ID")?;
    if !(1..=4).contains(&id) {
        return Err(format_err(
            path,
            None,
            format!("unknown OpenFAST binary format ID {id} (expected 1 to 4)"),
        ));
    }
    let len_name = if id == 4 {
        let n = r.i16("the name length")?;
        if n < 1 {
            return Err(format_err(
                path,
                None,
                format!("channel names of length {n}"),
            ));
        }
        n as usize
    } else {
        10
    };
    let n_ch = r.i32("the channel count")?;
    let nt = r.i32("the time-step count")?;
    if n_ch < 1 || nt < 0 {
        return Err(format_err(
            path,
            None,
            format!("{n_ch} channels and {nt} time steps"),
        ));
    }
    let (n_ch, nt) = (n_ch as usize, nt as usize);
    let (a, b) = (r.f64("the time scaling")?, r.f64("the time scaling")?);
    let (scale, offset) = if id == 3 {
        (vec![1.0f32; n_ch], vec![0.0f32; n_ch])
    } else {
        let s = (0..n_ch)
            .map(|_| r.f32("the channel scales"))
            .collect::<Result<Vec<_>, _>>()?;
        let o = (0..n_ch)
            .map(|_| r.f32("the channel offsets"))
            .collect::<Result<Vec<_>, _>>()?;
        (s, o)
    };
    let len_desc = r.i32("the description length")?.max(0) as usize;
    let _description = r.text(len_desc, "the description")?;
    let names = (0..=n_ch)
        .map(|_| r.text(len_name, "the channel names"))
        .collect::<Result<Vec<_>, _>>()?;
    let units: Vec<String> = (0..=n_ch)
        .map(|_| {
            r.text(len_name, "the channel units")
                .map(|u| u.trim_matches(|c| c == '(' || c == ')').to_string())
        })
        .collect::<Result<_, _>>()?;
    // The data must be in the file before anything is sized by the header's counts.
    let width = match id {
        3 => 8,
        _ => 2,
    };
    let need = nt
        .checked_mul(n_ch)
        .and_then(|v| v.checked_mul(width))
        .and_then(|v| v.checked_add(if id == 1 { nt.checked_mul(4)? } else { 0 }));
    let left = bytes.len().saturating_sub(r.at);
    if need.is_none_or(|n| n > left) {
        return Err(format_err(
            path,
            None,
            format!(
                "the file ends before the channel data: {n_ch} channels × {nt} time steps need more than the {left} bytes left"
            ),
        ));
    }
    let time: Vec<f64> = if id == 1 {
        let packed = (0..nt)
            .map(|_| r.i32("the packed time"))
            .collect::<Result<Vec<_>, _>>()?;
        packed.iter().map(|&p| (p as f64 - b) / a).collect()
    } else {
        (0..nt).map(|i| a + b * i as f64).collect()
    };
    let mut cols = vec![Vec::with_capacity(nt); n_ch + 1];
    cols[0] = time;
    for _ in 0..nt {
        for c in 0..n_ch {
            let v = if id == 3 {
                r.f64("the channel data")?
            } else {
                (r.i16("the channel data")? as f64 - offset[c] as f64) / scale[c] as f64
            };
            cols[c + 1].push(v);
        }
    }
    Ok(TimeSeries {
        names,
        units,
        columns: cols,
    })
}

/// A time series as CSV: one header line `Time,<channels…>` (so `pd.read_csv` reads it
/// directly; units are in `summary.json`), then one row per sample.
pub fn to_csv(names: &[&str], time: &[f64], rows: &[Vec<f64>]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["Time".to_string()];
    header.extend(names.iter().map(|n| n.to_string()));
    w.write_record(&header)?;
    for (t, r) in time.iter().zip(rows) {
        let mut row = vec![format!("{t:.6}")];
        row.extend(r.iter().map(|v| format!("{v:.7e}")));
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
