//! The report's HTML: the run's provenance, failed cases, the lifetime DEL table (and the %
//! change of every lifetime DEL against the first run when several are compared), then the
//! figures as inline SVG with their captions and links to their PNG, SVG and CSV.

use super::Section;
use super::figures::share_columns;
use super::run::RunData;

/// Escapes text for HTML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;\
color:#222}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;\
padding:3px 8px;text-align:right}th{background:#f3f3f3}td.l,th.l{text-align:left}\
figure{margin:1.5em 0;border-top:1px solid #eee;padding-top:.8em}figcaption{font-size:.9em;\
color:#444;max-width:760px}.warn{color:#a40}.pos{color:#a40}.neg{color:#063}";

/// One lifetime row: `(channel, units, m, lifetime DEL, [(category, share)])`.
pub type LifetimeRow = (String, String, f64, f64, Vec<(String, f64)>);

/// The rows of `lifetime.csv`, each with its shares in decreasing order.
pub fn lifetime_rows(run: &RunData) -> Vec<LifetimeRow> {
    let Some(t) = &run.lifetime else {
        return Vec::new();
    };
    let (Some(c), Some(u), Some(m), Some(d)) = (
        t.col("channel"),
        t.col("units"),
        t.col("wohler_m"),
        t.col("lifetime_del"),
    ) else {
        return Vec::new();
    };
    let shares = share_columns(t);
    (0..t.rows.len())
        .map(|r| {
            let mut s: Vec<(String, f64)> = shares
                .iter()
                .map(|(i, n)| {
                    let name = if n.starts_with("DLC") {
                        n.clone()
                    } else {
                        format!("{n} m/s")
                    };
                    (name, t.num(r, *i))
                })
                .collect();
            s.sort_by(|a, b| b.1.total_cmp(&a.1));
            (
                t.text(r, c).to_string(),
                t.text(r, u).to_string(),
                t.num(r, m),
                t.num(r, d),
                s,
            )
        })
        .collect()
}

fn num(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (0.01..1e6).contains(&a) {
        format!("{:.4}", v)
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    } else {
        format!("{v:.4e}")
    }
}

/// A row of the run table: the text of one run.
type Field = dyn Fn(&RunData) -> String;

fn run_table(runs: &[RunData]) -> String {
    let mut h = String::from("<table><tr><th class=l>field</th>");
    for r in runs {
        h.push_str(&format!("<th class=l>{}</th>", esc(&r.label)));
    }
    h.push_str("</tr>");
    let rows: [(&str, &Field); 11] = [
        ("directory", &|r| r.dir.display().to_string()),
        ("gale version", &|r| r.summary_str("gale_version")),
        ("spec", &|r| r.summary_str("spec")),
        ("spec hash", &|r| r.summary_str("spec_hash")),
        ("turbine", &|r| r.turbine().unwrap_or_else(|| "–".into())),
        ("backend", &|r| own_or_first_dlc(r, "backend")),
        ("device", &|r| own_or_first_dlc(r, "device")),
        ("cases", &|r| {
            let n: u64 = if r.dlcs.is_empty() {
                r.summary.get("cases").and_then(|v| v.as_u64()).unwrap_or(0)
            } else {
                r.dlcs
                    .iter()
                    .map(|(_, d)| d.summary.get("cases").and_then(|v| v.as_u64()).unwrap_or(0))
                    .sum()
            };
            format!("{n} ({} failed)", r.failures().len())
        }),
        ("simulated (s)", &|r| num(sum_of(r, "sim_s"))),
        ("wall clock (s)", &|r| num(sum_of(r, "wall_s"))),
        ("throughput (simulated s per wall-clock s)", &|r| {
            let (s, w) = (sum_of(r, "sim_s"), sum_of(r, "wall_s"));
            if w > 0.0 { num(s / w) } else { "–".into() }
        }),
    ];
    for (name, f) in rows {
        h.push_str(&format!("<tr><td class=l>{name}</td>"));
        for r in runs {
            h.push_str(&format!("<td class=l>{}</td>", esc(&f(r))));
        }
        h.push_str("</tr>");
    }
    h.push_str("</table>");
    h
}

/// A text field of `summary.json`, or of the first DLC's for a DLC table's run.
fn own_or_first_dlc(r: &RunData, key: &str) -> String {
    let v = r.summary_str(key);
    if v.is_empty() {
        r.dlcs
            .first()
            .map(|(_, d)| d.summary_str(key))
            .unwrap_or_default()
    } else {
        v
    }
}

/// A number of `summary.json`, summed over the DLCs for a DLC table's run.
fn sum_of(r: &RunData, key: &str) -> f64 {
    if r.dlcs.is_empty() {
        r.summary.get(key).and_then(|v| v.as_f64()).unwrap_or(0.0)
    } else {
        r.dlcs.iter().map(|(_, d)| sum_of(d, key)).sum()
    }
}

fn failures(runs: &[RunData]) -> String {
    let mut h = String::new();
    for r in runs {
        let f = r.failures();
        if f.is_empty() {
            continue;
        }
        h.push_str(&format!(
            "<h3 class=warn>{}: {} failed case(s)</h3><table><tr><th class=l>case</th><th class=l>reason</th></tr>",
            esc(&r.label),
            f.len()
        ));
        for (c, why) in f {
            h.push_str(&format!(
                "<tr><td class=l>{}</td><td class=l>{}</td></tr>",
                esc(&c),
                esc(&why)
            ));
        }
        h.push_str("</table>");
    }
    h
}

fn lifetime_table(run: &RunData) -> String {
    let rows = lifetime_rows(run);
    if rows.is_empty() {
        return "<p>No lifetime.csv.</p>".into();
    }
    let mut h = String::from(
        "<table><tr><th class=l>channel</th><th class=l>units</th><th>Wöhler m</th>\
         <th>lifetime DEL</th><th class=l>largest shares of the lifetime damage</th></tr>",
    );
    for (c, u, m, d, s) in rows {
        let top: Vec<String> = s
            .iter()
            .take(3)
            .map(|(n, v)| format!("{n}: {:.1} %", 100.0 * v))
            .collect();
        h.push_str(&format!(
            "<tr><td class=l>{}</td><td class=l>{}</td><td>{}</td><td>{}</td><td class=l>{}</td></tr>",
            esc(&c),
            esc(&u),
            num(m),
            num(d),
            esc(&top.join(", "))
        ));
    }
    h.push_str("</table>");
    h
}

/// The % change of each lifetime DEL of runs 2.. against run 1: `(channel, units, DEL of
/// run 1, [change of run k (%)])`, `NaN` where a run lacks the channel or run 1's DEL is 0.
pub fn changes(runs: &[RunData]) -> Vec<(String, String, f64, Vec<f64>)> {
    let base = lifetime_rows(&runs[0]);
    let others: Vec<Vec<LifetimeRow>> = runs[1..].iter().map(lifetime_rows).collect();
    base.into_iter()
        .map(|(c, u, _, d0, _)| {
            let ch: Vec<f64> = others
                .iter()
                .map(|rows| {
                    rows.iter().find(|r| r.0 == c).map_or(f64::NAN, |r| {
                        if d0 != 0.0 {
                            100.0 * (r.3 / d0 - 1.0)
                        } else {
                            f64::NAN
                        }
                    })
                })
                .collect();
            (c, u, d0, ch)
        })
        .collect()
}

fn change_table(runs: &[RunData]) -> String {
    let mut h = format!(
        "<h2>Lifetime DEL against {}</h2><table><tr><th class=l>channel</th><th class=l>units</th><th>{}</th>",
        esc(&runs[0].label),
        esc(&runs[0].label)
    );
    for r in &runs[1..] {
        h.push_str(&format!("<th>{} (% change)</th>", esc(&r.label)));
    }
    h.push_str("</tr>");
    for (c, u, d0, ch) in changes(runs) {
        h.push_str(&format!(
            "<tr><td class=l>{}</td><td class=l>{}</td><td>{}</td>",
            esc(&c),
            esc(&u),
            num(d0)
        ));
        for v in ch {
            let class = if v > 0.0 { "pos" } else { "neg" };
            if v.is_finite() {
                h.push_str(&format!("<td class={class}>{v:+.2} %</td>"));
            } else {
                h.push_str("<td>–</td>");
            }
        }
        h.push_str("</tr>");
    }
    h.push_str("</table>");
    h
}

/// The page: `svgs[i][j]` is the SVG of `sections[i].figures[j]`; `fig_dir` the figures'
/// directory relative to the page.
pub fn html(
    runs: &[RunData],
    sections: &[Section],
    svgs: &[Vec<String>],
    fig_dir: &str,
    notes: &[String],
) -> String {
    let names: Vec<String> = runs.iter().map(|r| r.summary_str("spec")).collect();
    let mut h = format!(
        "<!DOCTYPE html>\n<html lang=en><head><meta charset=utf-8><title>gale report: {}</title>\
         <style>{STYLE}</style></head><body>\n<h1>gale report: {}</h1>\n",
        esc(&names.join(", ")),
        esc(&names.join(", "))
    );
    h.push_str("<h2>Run</h2>");
    h.push_str(&run_table(runs));
    for r in runs {
        let w: Vec<String> = r
            .summary
            .get("warnings")
            .and_then(|v| v.as_array())
            .map(|a| a.iter().filter_map(|x| x.as_str().map(esc)).collect())
            .unwrap_or_default();
        if !w.is_empty() {
            h.push_str(&format!(
                "<p class=warn>{} warnings:</p><ul class=warn><li>{}</li></ul>",
                esc(&r.label),
                w.join("</li><li>")
            ));
        }
    }
    h.push_str(&failures(runs));
    for n in notes {
        h.push_str(&format!("<p class=warn>Note: {}</p>", esc(n)));
    }
    h.push_str(&format!(
        "<h2>Lifetime damage-equivalent loads: {}</h2>",
        esc(&runs[0].label)
    ));
    h.push_str(&lifetime_table(&runs[0]));
    if runs.len() > 1 {
        h.push_str(&change_table(runs));
    }
    for (s, list) in sections.iter().zip(svgs) {
        h.push_str(&format!(
            "<h2>{}</h2><p>{}</p>\n",
            esc(&s.title),
            esc(&s.intro)
        ));
        if s.figures.is_empty() {
            h.push_str("<p>(nothing to show)</p>");
        }
        for (f, svg) in s.figures.iter().zip(list) {
            let link = |ext: &str| format!("<a href=\"{fig_dir}/{}.{ext}\">{ext}</a>", f.id);
            h.push_str(&format!(
                "<figure id=\"{}\">{svg}<figcaption>{} ({}, {}, {})</figcaption></figure>\n",
                esc(&f.id),
                esc(&f.caption),
                link("png"),
                link("svg"),
                link("csv")
            ));
        }
    }
    h.push_str("</body></html>\n");
    h
}
