//! A run's output directory as the report reads it: `summary.json`, `run.json`, `cases.csv`,
//! `bins.csv`, `lifetime.csv`, `dlc_damage.csv`, `timeseries/*` and, for a run of a DLC
//! table, each DLC's own directory under `dlc/`.

use std::path::{Path, PathBuf};

/// Errors reading a run directory: each names the file.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A file could not be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file could not be parsed.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line or key.
        message: String,
    },
    /// The directory holds no gale run.
    #[error(
        "{0}: not a gale output directory (no summary.json; `gale run SPEC --out DIR` writes one)"
    )]
    NotARun(PathBuf),
}

/// A CSV table held as text, with typed access by column name.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// The file it came from.
    pub path: PathBuf,
    /// Column names.
    pub header: Vec<String>,
    /// Rows, as many fields as the header.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Reads a CSV file with a header row.
    pub fn read(path: &Path) -> Result<Table, RunError> {
        let mut r = csv::Reader::from_path(path).map_err(|e| parse(path, e))?;
        let header = r
            .headers()
            .map_err(|e| parse(path, e))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut rows = Vec::new();
        for rec in r.records() {
            let rec = rec.map_err(|e| parse(path, e))?;
            rows.push(rec.iter().map(str::to_string).collect());
        }
        Ok(Table {
            path: path.to_path_buf(),
            header,
            rows,
        })
    }

    /// Reads `path` if it exists.
    pub fn read_if(path: &Path) -> Result<Option<Table>, RunError> {
        if path.is_file() {
            Table::read(path).map(Some)
        } else {
            Ok(None)
        }
    }

    /// Index of column `name`.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The number in `row` at column `c` (NaN where empty or not a number).
    pub fn num(&self, row: usize, c: usize) -> f64 {
        self.rows[row][c].trim().parse().unwrap_or(f64::NAN)
    }

    /// The text in `row` at column `c`.
    pub fn text(&self, row: usize, c: usize) -> &str {
        &self.rows[row][c]
    }
}

fn parse(path: &Path, e: impl std::fmt::Display) -> RunError {
    RunError::Parse {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// A channel of the run: name, units and Wöhler exponent (from `summary.json`).
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// OpenFAST-style name.
    pub name: String,
    /// Units.
    pub units: String,
    /// Wöhler exponent of its DEL.
    pub wohler_m: f64,
}

/// One written time series.
#[derive(Debug, Clone)]
pub struct WrittenSeries {
    /// The case id.
    pub case: String,
    /// Its file: the CSV where written, else the `.out`, else the `.outb`.
    pub path: PathBuf,
}

/// Everything the report reads from one output directory.
#[derive(Debug, Clone)]
pub struct RunData {
    /// The directory.
    pub dir: PathBuf,
    /// How the report names it: the directory's last component.
    pub label: String,
    /// `summary.json`, as written.
    pub summary: serde_json::Value,
    /// `run.json`'s spec, where present.
    pub spec: Option<serde_json::Value>,
    /// The channels with units and Wöhler exponents.
    pub channels: Vec<Channel>,
    /// `cases.csv` (absent at the top of a DLC table's run).
    pub cases: Option<Table>,
    /// `bins.csv`.
    pub bins: Option<Table>,
    /// `lifetime.csv`.
    pub lifetime: Option<Table>,
    /// `dlc_damage.csv` (a DLC table's run).
    pub dlc_damage: Option<Table>,
    /// The DLCs' own directories (a DLC table's run), in `summary.json`'s order.
    pub dlcs: Vec<(String, RunData)>,
    /// The time series written.
    pub timeseries: Vec<WrittenSeries>,
}

fn read_json(path: &Path) -> Result<serde_json::Value, RunError> {
    let text = std::fs::read_to_string(path).map_err(|source| RunError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| parse(path, e))
}

impl RunData {
    /// Reads the output directory `dir`.
    pub fn load(dir: &Path) -> Result<RunData, RunError> {
        let sp = dir.join("summary.json");
        if !sp.is_file() {
            return Err(RunError::NotARun(dir.to_path_buf()));
        }
        let summary = read_json(&sp)?;
        let spec = match dir.join("run.json") {
            p if p.is_file() => read_json(&p)?.get("spec").cloned(),
            _ => None,
        };
        let mut channels: Vec<Channel> = summary
            .get("channels")
            .and_then(|c| c.as_array())
            .map(|a| {
                a.iter()
                    .filter_map(|c| {
                        Some(Channel {
                            name: c.get("name")?.as_str()?.to_string(),
                            units: c.get("units")?.as_str()?.to_string(),
                            wohler_m: c.get("wohler_m")?.as_f64()?,
                        })
                    })
                    .collect()
            })
            .unwrap_or_default();
        let mut dlcs = Vec::new();
        if let Some(list) = summary.get("dlcs").and_then(|d| d.as_array()) {
            for d in list {
                let (Some(id), Some(sub)) = (
                    d.get("id").and_then(|v| v.as_str()),
                    d.get("dir").and_then(|v| v.as_str()),
                ) else {
                    continue;
                };
                let sub_dir = dir.join(sub);
                if sub_dir.join("summary.json").is_file() {
                    dlcs.push((id.to_string(), RunData::load(&sub_dir)?));
                }
            }
        }
        if channels.is_empty()
            && let Some((_, first)) = dlcs.first()
        {
            channels = first.channels.clone();
        }
        // Each case once, in the first of the formats gale writes that is there.
        let mut timeseries: Vec<WrittenSeries> = Vec::new();
        if let Ok(rd) = std::fs::read_dir(dir.join("timeseries")) {
            let mut files: Vec<PathBuf> = rd.flatten().map(|e| e.path()).collect();
            files.sort();
            for ext in ["csv", "out", "outb"] {
                for p in files
                    .iter()
                    .filter(|p| p.extension().is_some_and(|x| x == ext))
                {
                    if let Some(stem) = p.file_stem().and_then(|s| s.to_str())
                        && !timeseries.iter().any(|t| t.case == stem)
                    {
                        timeseries.push(WrittenSeries {
                            case: stem.to_string(),
                            path: p.clone(),
                        });
                    }
                }
            }
        }
        timeseries.sort_by(|a, b| a.case.cmp(&b.case));
        Ok(RunData {
            dir: dir.to_path_buf(),
            label: dir
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| dir.display().to_string()),
            summary,
            spec,
            channels,
            cases: Table::read_if(&dir.join("cases.csv"))?,
            bins: Table::read_if(&dir.join("bins.csv"))?,
            lifetime: Table::read_if(&dir.join("lifetime.csv"))?,
            dlc_damage: Table::read_if(&dir.join("dlc_damage.csv"))?,
            dlcs,
            timeseries,
        })
    }

    /// A string field of `summary.json` ("" where absent).
    pub fn summary_str(&self, key: &str) -> String {
        match self.summary.get(key) {
            Some(serde_json::Value::String(s)) => s.clone(),
            Some(v) if !v.is_null() => v.to_string(),
            _ => String::new(),
        }
    }

    /// The channel named `name`.
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| c.name == name)
    }

    /// The turbine the spec names, as `run.json` recorded it (a built-in name or a path; a
    /// relative path is taken from the directory `gale report` runs in).
    pub fn turbine(&self) -> Option<String> {
        let spec = self.spec.as_ref()?;
        let t = spec.get("turbine")?.as_str()?;
        Some(t.to_string())
    }

    /// Failed cases with their status and message, over the DLCs too: `(case, reason)`.
    pub fn failures(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        let mut push = |prefix: &str, v: &serde_json::Value| {
            if let Some(a) = v.get("failures").and_then(|f| f.as_array()) {
                for f in a {
                    let id = f.get("id").and_then(|x| x.as_str()).unwrap_or("?");
                    let status = f.get("status").and_then(|x| x.as_str()).unwrap_or("");
                    let msg = f.get("message").and_then(|x| x.as_str()).unwrap_or("");
                    let reason = if msg.is_empty() {
                        status.to_string()
                    } else {
                        format!("{status}: {msg}")
                    };
                    out.push((format!("{prefix}{id}"), reason));
                }
            }
        };
        push("", &self.summary);
        if let Some(list) = self.summary.get("dlcs").and_then(|d| d.as_array()) {
            for d in list {
                let id = d.get("id").and_then(|x| x.as_str()).unwrap_or("?");
                push(&format!("DLC {id}: "), d);
            }
        }
        out
    }
}
