//! Importer for OpenFAST ElastoDyn tower and blade files (`ELASTODYN V1.00.*` layout: one
//! `value  Name  - description` per line, then a distributed-properties table). CRLF and LF
//! both work; comment and separator lines are skipped. ElastoDyn models bending only, so the
//! imported beams hold axial stretching and torsion fixed, as ElastoDyn does.

use super::TurbineError;
use super::parse::Source;
use crate::structure::BeamStation;

/// Stations with positions as fractions of the length (0..1), and the first mode's damping.
pub(super) struct Imported {
    pub stations: Vec<BeamStation>,
    pub damping_ratio: f64,
}

fn lines(src: &Source) -> Vec<&str> {
    src.text.lines().map(|l| l.trim_end_matches('\r')).collect()
}

fn table_err(src: &Source, line: usize, message: String) -> TurbineError {
    TurbineError::Table {
        path: src.origin.clone(),
        line,
        message,
    }
}

/// The value of key `name` (case-insensitive): the first token of the line whose second
/// token is the name.
fn scalar(src: &Source, lines: &[&str], name: &str) -> Result<f64, TurbineError> {
    for (i, l) in lines.iter().enumerate() {
        let mut t = l.split_whitespace();
        let (Some(v), Some(k)) = (t.next(), t.next()) else {
            continue;
        };
        if k.eq_ignore_ascii_case(name) {
            return match v.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(table_err(
                    src,
                    i + 1,
                    format!("{name}: expected a finite number, found `{v}`"),
                )),
            };
        }
    }
    Err(TurbineError::Value {
        path: src.origin.clone(),
        field: name.into(),
        message: "missing: not found in this ElastoDyn file".into(),
    })
}

/// The value of key `v4` (`BldFlDmp(1)`), or of its v5 spelling `v5` (`BldFlDmp1`) where the
/// file has that one.
fn scalar_v4_v5(src: &Source, lines: &[&str], v4: &str, v5: &str) -> Result<f64, TurbineError> {
    let has = |name: &str| {
        lines.iter().any(|l| {
            l.split_whitespace()
                .nth(1)
                .is_some_and(|k| k.eq_ignore_ascii_case(name))
        })
    };
    scalar(src, lines, if !has(v4) && has(v5) { v5 } else { v4 })
}

/// The distributed-properties table after the line containing `marker`: a row of column names,
/// a row of units, then `n` rows. Returns (1-based line, values by requested column).
fn table(
    src: &Source,
    lines: &[&str],
    marker: &str,
    n: usize,
    columns: &[&str],
) -> Result<Vec<(usize, Vec<f64>)>, TurbineError> {
    let start = lines
        .iter()
        .position(|l| l.to_ascii_uppercase().contains(marker))
        .ok_or_else(|| TurbineError::Value {
            path: src.origin.clone(),
            field: marker.into(),
            message: "section not found".into(),
        })?;
    let names: Vec<String> = lines
        .get(start + 1)
        .map(|l| l.split_whitespace().map(str::to_ascii_lowercase).collect())
        .unwrap_or_default();
    let idx: Vec<usize> = columns
        .iter()
        .map(|c| {
            names
                .iter()
                .position(|n| n == &c.to_ascii_lowercase())
                .ok_or_else(|| {
                    table_err(
                        src,
                        start + 2,
                        format!("column `{c}` not found in the header `{}`", names.join(" ")),
                    )
                })
        })
        .collect::<Result<_, _>>()?;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let line = start + 3 + k;
        let Some(text) = lines.get(line) else {
            return Err(table_err(
                src,
                line + 1,
                format!("expected {n} table rows, the file ends after {k}"),
            ));
        };
        let fields: Vec<&str> = text.split_whitespace().collect();
        if fields.len() < names.len() {
            return Err(table_err(
                src,
                line + 1,
                format!("expected {} columns, found {}", names.len(), fields.len()),
            ));
        }
        let vals = idx
            .iter()
            .zip(columns)
            .map(|(&i, c)| {
                fields[i]
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        table_err(
                            src,
                            line + 1,
                            format!("column `{c}`: expected a number, found `{}`", fields[i]),
                        )
                    })
            })
            .collect::<Result<Vec<f64>, _>>()?;
        out.push((line + 1, vals));
    }
    Ok(out)
}

fn count(src: &Source, lines: &[&str], name: &str) -> Result<usize, TurbineError> {
    let v = scalar(src, lines, name)?;
    if v < 2.0 || v.fract() != 0.0 {
        return Err(TurbineError::Value {
            path: src.origin.clone(),
            field: name.into(),
            message: format!("expected a whole number of stations >= 2, found {v}"),
        });
    }
    // Each station is a line of the file: a count beyond them is a broken file, not a
    // size to allocate.
    if v > lines.len() as f64 {
        return Err(TurbineError::Value {
            path: src.origin.clone(),
            field: name.into(),
            message: format!("{v} stations, but the file has only {} lines", lines.len()),
        });
    }
    Ok(v as usize)
}

fn positive(src: &Source, line: usize, what: &str, v: f64) -> Result<(), TurbineError> {
    if v > 0.0 {
        Ok(())
    } else {
        Err(table_err(
            src,
            line,
            format!("column `{what}`: expected a positive number, found {v}"),
        ))
    }
}

fn station(s: f64, mass: f64, ei1: f64, ei2: f64, twist: f64) -> BeamStation {
    BeamStation {
        s,
        mass,
        ei1,
        ei2,
        ea: 0.0,
        gj: 0.0,
        polar_inertia: 0.0,
        twist,
    }
}

/// Reads an ElastoDyn tower file: HtFract, TMassDen, TwFAStif, TwSSStif with the AdjTwMa,
/// AdjFASt and AdjSSSt factors applied; damping from TwrFADmp(1) (% → ratio).
pub(super) fn tower(src: &Source) -> Result<Imported, TurbineError> {
    let ls = lines(src);
    let n = count(src, &ls, "NTwInpSt")?;
    let adj_m = scalar(src, &ls, "AdjTwMa")?;
    let adj_fa = scalar(src, &ls, "AdjFASt")?;
    let adj_ss = scalar(src, &ls, "AdjSSSt")?;
    let cols = ["HtFract", "TMassDen", "TwFAStif", "TwSSStif"];
    let mut stations = Vec::with_capacity(n);
    for (line, v) in table(src, &ls, "DISTRIBUTED TOWER PROPERTIES", n, &cols)? {
        for (c, x) in cols[1..].iter().zip(&v[1..]) {
            positive(src, line, c, *x)?;
        }
        stations.push(station(
            v[0],
            v[1] * adj_m,
            v[2] * adj_fa,
            v[3] * adj_ss,
            0.0,
        ));
    }
    Ok(Imported {
        stations,
        damping_ratio: scalar_v4_v5(src, &ls, "TwrFADmp(1)", "TwrFADmp1")? / 100.0,
    })
}

/// Reads an ElastoDyn blade file: BlFract, StrcTwst, BMassDen, FlpStff, EdgStff with AdjBlMs,
/// AdjFlSt and AdjEdSt applied; damping from BldFlDmp(1) (% → ratio).
pub(super) fn blade(src: &Source) -> Result<Imported, TurbineError> {
    let ls = lines(src);
    let n = count(src, &ls, "NBlInpSt")?;
    let adj_m = scalar(src, &ls, "AdjBlMs")?;
    let adj_f = scalar(src, &ls, "AdjFlSt")?;
    let adj_e = scalar(src, &ls, "AdjEdSt")?;
    let cols = ["BlFract", "StrcTwst", "BMassDen", "FlpStff", "EdgStff"];
    let mut stations = Vec::with_capacity(n);
    for (line, v) in table(src, &ls, "DISTRIBUTED BLADE PROPERTIES", n, &cols)? {
        for (c, x) in cols[2..].iter().zip(&v[2..]) {
            positive(src, line, c, *x)?;
        }
        stations.push(station(
            v[0],
            v[2] * adj_m,
            v[3] * adj_f,
            v[4] * adj_e,
            v[1].to_radians(),
        ));
    }
    Ok(Imported {
        stations,
        damping_ratio: scalar_v4_v5(src, &ls, "BldFlDmp(1)", "BldFlDmp1")? / 100.0,
    })
}
