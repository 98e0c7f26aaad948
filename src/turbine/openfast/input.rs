//! OpenFAST's input-file layout, shared by the `.fst`, ElastoDyn, AeroDyn, airfoil and
//! ServoDyn files: one `value  Key  - description` per line (a list value spans several
//! tokens before the key), `"quoted strings"`, `"default"`, comment lines starting with `!`
//! or `#`, section lines of dashes or `=`, and tables of numbers after a count key. CRLF and
//! LF both work. Keys are matched without regard to case, as OpenFAST matches them.

use crate::turbine::TurbineError;
use std::path::{Path, PathBuf};

/// One input file: its lines and where it came from (for errors).
pub struct InputFile {
    /// The path the file was read from, as reported in errors.
    pub origin: String,
    /// The folder relative file names in it are taken from.
    pub dir: PathBuf,
    lines: Vec<String>,
}

/// Splits a line into tokens: whitespace or commas separate them, double or single quotes
/// group them (the quotes removed).
fn tokens(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quote: Option<char> = None;
    let mut quoted = false;
    for c in line.chars() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => cur.push(c),
            None if c == '"' || c == '\'' => {
                quote = Some(c);
                quoted = true;
            }
            None if c.is_whitespace() || c == ',' => {
                if !cur.is_empty() || quoted {
                    out.push(std::mem::take(&mut cur));
                    quoted = false;
                }
            }
            None => cur.push(c),
        }
    }
    if !cur.is_empty() || quoted {
        out.push(cur);
    }
    out
}

/// Where `key` stands among a line's tokens: second after one value of any kind, or after
/// several numbers (a list such as `5, 9, 13  BldGagNd`); never in the description.
fn key_index(t: &[String], key: &str) -> Option<usize> {
    for (k, s) in t.iter().enumerate().skip(1) {
        if s.eq_ignore_ascii_case(key) {
            return Some(k);
        }
        if s.parse::<f64>().is_err() {
            return None;
        }
    }
    None
}

impl InputFile {
    /// Reads `path`.
    pub fn read(path: &Path) -> Result<InputFile, TurbineError> {
        let bytes = std::fs::read(path).map_err(|source| TurbineError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Ok(Self::from_text(
            &path.display().to_string(),
            path.parent().map(Path::to_path_buf).unwrap_or_default(),
            &String::from_utf8_lossy(&bytes),
        ))
    }

    /// A file from its text; `origin` names it in errors, `dir` resolves the names in it.
    pub fn from_text(origin: &str, dir: PathBuf, text: &str) -> InputFile {
        InputFile {
            origin: origin.to_string(),
            dir,
            lines: text
                .lines()
                .map(|l| l.trim_end_matches('\r').to_string())
                .collect(),
        }
    }

    /// An error about `key` of this file.
    pub fn err(&self, key: &str, message: String) -> TurbineError {
        TurbineError::Value {
            path: self.origin.clone(),
            field: key.to_string(),
            message,
        }
    }

    /// An error at 1-based `line` of this file.
    pub fn line_err(&self, line: usize, message: String) -> TurbineError {
        TurbineError::Table {
            path: self.origin.clone(),
            line,
            message,
        }
    }

    /// Comment lines (`!`, `#`) and section lines (`---- NAME ----`, `==== NAME ====`).
    fn is_comment(line: &str) -> bool {
        let t = line.trim_start();
        t.starts_with('!') || t.starts_with('#') || t.starts_with("--") || t.starts_with("==")
    }

    /// The value tokens of `key` and its 0-based line, if the key is present: the tokens
    /// before the first token that equals the key.
    pub fn find(&self, key: &str) -> Option<(usize, Vec<String>)> {
        self.lines.iter().enumerate().find_map(|(i, l)| {
            if Self::is_comment(l) {
                return None;
            }
            let t = tokens(l);
            let k = key_index(&t, key)?;
            Some((i, t[..k].to_vec()))
        })
    }

    /// The first value token of `key`, lower-case `default` kept as written.
    pub fn string(&self, key: &str) -> Result<String, TurbineError> {
        self.find(key)
            .map(|(_, v)| v[0].clone())
            .ok_or_else(|| self.err(key, "missing: not found in this file".into()))
    }

    /// Whether the value of `key` is OpenFAST's `default`.
    pub fn is_default(&self, key: &str) -> bool {
        self.find(key)
            .is_some_and(|(_, v)| v[0].eq_ignore_ascii_case("default"))
    }

    /// The number `key` holds; `default` is an error (use [`InputFile::number_or`]).
    pub fn number(&self, key: &str) -> Result<f64, TurbineError> {
        let (i, v) = self
            .find(key)
            .ok_or_else(|| self.err(key, "missing: not found in this file".into()))?;
        let x = v[0].parse::<f64>().map_err(|_| {
            self.line_err(i + 1, format!("{key}: expected a number, found `{}`", v[0]))
        })?;
        if !x.is_finite() {
            return Err(self.line_err(i + 1, format!("{key}: {x} is not a finite number")));
        }
        Ok(x)
    }

    /// The number `key` holds, or `fallback` where it is `default` or absent.
    pub fn number_or(&self, key: &str, fallback: f64) -> Result<f64, TurbineError> {
        match self.find(key) {
            None => Ok(fallback),
            Some(_) if self.is_default(key) => Ok(fallback),
            Some(_) => self.number(key),
        }
    }

    /// The whole number `key` holds (a count or a switch).
    pub fn integer(&self, key: &str) -> Result<i64, TurbineError> {
        let x = self.number(key)?;
        if x.fract() != 0.0 || x.abs() > 1e9 {
            return Err(self.err(key, format!("expected a whole number, found {x}")));
        }
        Ok(x as i64)
    }

    /// The flag `key` holds (`True`/`False`, `T`/`F`, case-insensitive).
    pub fn flag(&self, key: &str) -> Result<bool, TurbineError> {
        let v = self.string(key)?;
        match v.to_ascii_lowercase().as_str() {
            "true" | "t" => Ok(true),
            "false" | "f" => Ok(false),
            _ => Err(self.err(key, format!("expected True or False, found `{v}`"))),
        }
    }

    /// The flag `key` holds, or `fallback` where the key is absent (a key of a newer layout).
    pub fn flag_or(&self, key: &str, fallback: bool) -> Result<bool, TurbineError> {
        if self.find(key).is_none() {
            Ok(fallback)
        } else {
            self.flag(key)
        }
    }

    /// The path a file-name key names, relative to this file's folder; `None` where it is
    /// `unused`, `none` or empty.
    pub fn path(&self, key: &str) -> Result<Option<PathBuf>, TurbineError> {
        let v = self.string(key)?;
        let lower = v.to_ascii_lowercase();
        if v.is_empty() || lower == "unused" || lower == "none" {
            return Ok(None);
        }
        Ok(Some(self.dir.join(v)))
    }

    /// The first value token of each of the `n` lines that start at the line of `key` (the
    /// AFNames layout: the key on the first line only).
    pub fn list_from(&self, key: &str, n: usize) -> Result<Vec<String>, TurbineError> {
        let (i, v) = self
            .find(key)
            .ok_or_else(|| self.err(key, "missing: not found in this file".into()))?;
        let mut out = vec![v[0].clone()];
        let mut j = i + 1;
        while out.len() < n {
            let line = self.lines.get(j).ok_or_else(|| {
                self.err(
                    key,
                    format!("expected {n} entries, the file ends after {}", out.len()),
                )
            })?;
            j += 1;
            if Self::is_comment(line) || line.trim().is_empty() {
                continue;
            }
            let t = tokens(line);
            out.push(t.first().cloned().unwrap_or_default());
        }
        Ok(out)
    }

    /// `n` rows of numbers after the line of `key`, skipping `skip` lines (column names and
    /// units) and comment lines; each row has at least `min_cols` numbers. Returns the rows
    /// with their 1-based line numbers.
    pub fn table_after(
        &self,
        key: &str,
        skip: usize,
        n: usize,
        min_cols: usize,
    ) -> Result<Vec<(usize, Vec<f64>)>, TurbineError> {
        let (i, _) = self
            .find(key)
            .ok_or_else(|| self.err(key, "missing: not found in this file".into()))?;
        let mut j = i + 1 + skip;
        let mut rows = Vec::with_capacity(n.min(4096));
        while rows.len() < n {
            let line = self.lines.get(j).ok_or_else(|| {
                self.err(
                    key,
                    format!(
                        "expected {n} table rows, the file ends after {}",
                        rows.len()
                    ),
                )
            })?;
            j += 1;
            if Self::is_comment(line) || line.trim().is_empty() {
                continue;
            }
            let t = tokens(line);
            let mut row = Vec::with_capacity(t.len());
            for s in &t {
                match s.parse::<f64>() {
                    Ok(x) if x.is_finite() => row.push(x),
                    _ => break,
                }
            }
            if row.len() < min_cols {
                return Err(self.line_err(
                    j,
                    format!(
                        "row {} of the table after {key}: expected at least {min_cols} numbers, found `{}`",
                        rows.len() + 1,
                        line.trim()
                    ),
                ));
            }
            rows.push((j, row));
        }
        Ok(rows)
    }

    /// The 0-based index of the `k`-th line (0-based) that holds the key `key`, for files with
    /// repeated keys (an airfoil file's tables).
    pub fn nth_line_of(&self, key: &str, k: usize) -> Option<usize> {
        self.lines
            .iter()
            .enumerate()
            .filter(|(_, l)| !Self::is_comment(l))
            .filter(|(_, l)| key_index(&tokens(l), key).is_some())
            .map(|(i, _)| i)
            .nth(k)
    }

    /// The part of this file from 0-based line `from` to `to` (exclusive), as a file of its own
    /// with the same origin (so that keys repeated per table resolve within one table).
    pub fn slice(&self, from: usize, to: usize) -> InputFile {
        let to = to.min(self.lines.len());
        InputFile {
            origin: self.origin.clone(),
            dir: self.dir.clone(),
            lines: self.lines[from.min(to)..to].to_vec(),
        }
    }

    /// Number of lines.
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// Whether the file has no lines.
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(text: &str) -> InputFile {
        InputFile::from_text("t.dat", PathBuf::new(), text)
    }

    #[test]
    fn values_keys_quotes_and_defaults() {
        let f = file(
            "---- header\r\n  90.0   TowerHt  - Height (m) depends on Re, EDFile\r\n1  Re - Reynolds\r\n\"a b.dat\"  EDFile - name\n\"default\"  AirDens - x\n30, 60  LinTimes - list\n! 5 Commented\nTrue  Echo - flag\n",
        );
        assert_eq!(f.number("towerht").unwrap(), 90.0);
        assert_eq!(
            f.number("Re").unwrap(),
            1.0,
            "keys in descriptions are not keys"
        );
        assert_eq!(f.string("EDFile").unwrap(), "a b.dat");
        assert!(f.is_default("AirDens"));
        assert_eq!(f.number_or("AirDens", 1.2).unwrap(), 1.2);
        assert_eq!(f.find("LinTimes").unwrap().1, vec!["30", "60"]);
        assert!(f.find("Commented").is_none());
        assert!(f.flag("Echo").unwrap());
        let e = f.number("AirDens").unwrap_err().to_string();
        assert!(
            e.contains("t.dat") && e.contains("line 5") && e.contains("AirDens"),
            "{e}"
        );
        let e = f.number("Missing").unwrap_err().to_string();
        assert!(e.contains("t.dat") && e.contains("Missing"), "{e}");
    }

    #[test]
    fn tables_and_truncation() {
        let f = file("3  NumAlf - n\n! a b\n-180 0 0.1\n0 0.5 0.01\n180 0 0.1\n");
        let rows = f.table_after("NumAlf", 0, 3, 3).unwrap();
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[1].1, vec![0.0, 0.5, 0.01]);
        let e = f.table_after("NumAlf", 0, 4, 3).unwrap_err().to_string();
        assert!(e.contains("NumAlf") && e.contains("ends"), "{e}");
        let g = file("2  NumAlf\n1 2 3\n1 x 3\n");
        let e = g.table_after("NumAlf", 0, 2, 3).unwrap_err().to_string();
        assert!(e.contains("line 3"), "{e}");
    }
}
