//! One figure of a report: its data (named series of points, vertical markers), drawn with
//! plotters as SVG (inline in the page) and PNG, and written as CSV so that every plotted
//! number can be checked against the file it came from.

use std::ops::Range;
use std::path::Path;
use std::sync::Once;

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use crate::io::write_atomic;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// A line through the points, in x order as given.
    Line,
    /// A thin line, for envelopes (minimum and maximum).
    ThinLine,
    /// One dot per point.
    Points,
    /// A thin grey guide line (1P, 3P …) labelled with its name at its end, not in the
    /// legend.
    Guide,
    /// A bar from zero to each point, `width` wide in x units.
    Bars {
        /// Bar width (x units) times 1000, so that the mark stays `Eq`.
        width_milli: u32,
    },
}

/// A named series of `(x, y)` points in the figure's units.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry (and the `series` column of the figure's CSV).
    pub name: String,
    /// How it is drawn.
    pub mark: Mark,
    /// Colour index into the report's palette (the same index, the same colour everywhere).
    pub colour: usize,
    /// The points (x, y), figure units.
    pub points: Vec<(f64, f64)>,
}

/// A vertical line at `x` with a label (1P, 3P, a natural frequency).
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Position (x units).
    pub x: f64,
    /// Text drawn beside it.
    pub label: String,
}

/// One figure: what it shows and the numbers it shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File stem of its SVG, PNG and CSV (letters, digits, `-`, `_`).
    pub id: String,
    /// Title drawn above the plot.
    pub title: String,
    /// X-axis label, with units.
    pub x_label: String,
    /// Y-axis label, with units.
    pub y_label: String,
    /// A logarithmic y axis (spectra).
    pub log_y: bool,
    /// The series.
    pub series: Vec<Series>,
    /// Vertical markers.
    pub markers: Vec<Marker>,
    /// A shaded x interval with its legend text (the operating range of a Campbell diagram).
    pub band: Option<(f64, f64, String)>,
    /// Names of the x axis's categories (bars): category i sits at x = i. Empty for a
    /// numeric x axis.
    pub categories: Vec<String>,
    /// What the figure shows and where its numbers come from, printed under it.
    pub caption: String,
}

/// Width and height of every figure (px).
pub const SIZE: (u32, u32) = (900, 440);

/// The palette: Okabe and Ito's colour-blind-safe eight, then four more.
const PALETTE: [RGBColor; 12] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
    RGBColor(136, 34, 85),
    RGBColor(68, 170, 153),
    RGBColor(153, 153, 51),
    RGBColor(102, 17, 0),
];

/// The palette's colour `i` (wrapping).
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

static FONT: Once = Once::new();

/// Registers the embedded DejaVu Sans as plotters' `sans-serif`, once per process: text is
/// measured and rasterised without any system font library.
fn register_font() {
    FONT.call_once(|| {
        // The embedded font is valid TrueType; a failure here would be a build defect.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

impl Figure {
    /// A figure with no series yet.
    pub fn new(id: &str, title: &str, x_label: &str, y_label: &str) -> Figure {
        Figure {
            id: id.to_string(),
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            log_y: false,
            series: Vec::new(),
            markers: Vec::new(),
            band: None,
            categories: Vec::new(),
            caption: String::new(),
        }
    }

    /// Whether any series has a finite point to draw.
    pub fn has_data(&self) -> bool {
        self.series
            .iter()
            .any(|s| s.points.iter().any(|p| self.drawable(*p)))
    }

    fn drawable(&self, (x, y): (f64, f64)) -> bool {
        x.is_finite() && y.is_finite() && (!self.log_y || y > 0.0)
    }

    /// The figure's numbers as CSV: `series,x,y`, one row per point, then the markers as
    /// `marker:<label>,x,`.
    pub fn data_csv(&self) -> String {
        let mut s = String::from("series,x,y\n");
        for se in &self.series {
            for (x, y) in &se.points {
                s.push_str(&format!("{},{x:e},{y:e}\n", csv_field(&se.name)));
            }
        }
        for m in &self.markers {
            s.push_str(&format!(
                "{},{:e},\n",
                csv_field(&format!("marker:{}", m.label)),
                m.x
            ));
        }
        s
    }

    fn x_range(&self) -> Range<f64> {
        if !self.categories.is_empty() {
            return -0.5..self.categories.len() as f64 - 0.5;
        }
        let xs = self
            .points()
            .map(|p| p.0)
            .chain(self.markers.iter().map(|m| m.x));
        padded(xs, false)
    }

    fn y_range(&self) -> Range<f64> {
        let mut ys: Vec<f64> = self.points().map(|p| p.1).collect();
        if !self.log_y
            && self
                .series
                .iter()
                .any(|s| matches!(s.mark, Mark::Bars { .. }))
        {
            ys.push(0.0);
        }
        padded(ys.into_iter(), self.log_y)
    }

    fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|p| self.drawable(*p))
    }

    /// The figure as an SVG document.
    pub fn svg(&self) -> Result<String, String> {
        register_font();
        let mut buf = String::new();
        {
            let root = SVGBackend::with_string(&mut buf, SIZE).into_drawing_area();
            self.draw(&root)?;
            root.present().map_err(|e| e.to_string())?;
        }
        Ok(buf)
    }

    /// Writes the figure as a PNG at `path` (atomically: `<stem>.tmp.png`, then renamed; the
    /// encoder picks the format by the extension).
    pub fn write_png(&self, path: &Path) -> Result<(), String> {
        register_font();
        let tmp = path.with_extension("tmp.png");
        {
            let root = BitMapBackend::new(&tmp, SIZE).into_drawing_area();
            self.draw(&root)?;
            root.present().map_err(|e| e.to_string())?;
        }
        std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Writes `<id>.svg`, `<id>.png` and `<id>.csv` into `dir`; returns the SVG text.
    pub fn write_files(&self, dir: &Path) -> Result<String, String> {
        let svg = self.svg()?;
        let name = |ext: &str| dir.join(format!("{}.{ext}", self.id));
        write_atomic(&name("svg"), svg.as_bytes())
            .map_err(|e| format!("{}: {e}", name("svg").display()))?;
        write_atomic(&name("csv"), self.data_csv().as_bytes())
            .map_err(|e| format!("{}: {e}", name("csv").display()))?;
        self.write_png(&name("png"))?;
        Ok(svg)
    }

    /// The legend's entries: `(name, colour, mark)`, the band's first.
    fn legend_entries(&self) -> Vec<(String, RGBColor, Option<Mark>)> {
        let mut out = Vec::new();
        if let Some((_, _, name)) = &self.band {
            out.push((name.clone(), BAND, None));
        }
        for s in &self.series {
            if !s.name.is_empty()
                && s.mark != Mark::Guide
                && s.points.iter().any(|p| self.drawable(*p))
            {
                out.push((s.name.clone(), colour(s.colour), Some(s.mark)));
            }
        }
        out
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let entries = self.legend_entries();
        // The legend sits in a panel right of the plot, never over the data.
        let (plot, panel) = root.split_horizontally(SIZE.0 - LEGEND_W);
        draw_legend(&panel, &entries).map_err(|e| e.to_string())?;
        let xr = self.x_range();
        let yr = self.y_range();
        if self.log_y {
            self.chart(&plot, xr, yr.clone().log_scale(), yr)
        } else {
            self.chart(&plot, xr, yr.clone(), yr)
        }
    }

    fn chart<DB, Y>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
        xr: Range<f64>,
        y_coord: Y,
        yr: Range<f64>,
    ) -> Result<(), String>
    where
        DB: DrawingBackend,
        Y: AsRangedCoord<Value = f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(78)
            .build_cartesian_2d::<Range<f64>, Y>(xr.clone(), y_coord)
            .map_err(err)?;
        let cats = &self.categories;
        let category = |x: &f64| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < cats.len() {
                cats[i as usize].clone()
            } else {
                String::new()
            }
        };
        let mut mesh = chart.configure_mesh();
        mesh.x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .light_line_style(RGBColor(235, 235, 235));
        if !cats.is_empty() {
            mesh.x_labels(cats.len()).x_label_formatter(&category);
        }
        mesh.draw().map_err(err)?;
        if let Some((x0, x1, _)) = &self.band {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(*x0, yr.start), (*x1, yr.end)],
                    BAND.filled(),
                )))
                .map_err(err)?;
        }
        let grey = RGBColor(110, 110, 110);
        for s in &self.series {
            let c = colour(s.colour);
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| self.drawable(*p))
                .collect();
            let Some(last) = pts.last().copied() else {
                continue;
            };
            match s.mark {
                Mark::Line => {
                    chart
                        .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                        .map_err(err)?;
                }
                Mark::ThinLine => {
                    chart
                        .draw_series(LineSeries::new(pts, c.mix(0.6).stroke_width(1)))
                        .map_err(err)?;
                }
                Mark::Guide => {
                    chart
                        .draw_series(LineSeries::new(pts, grey.stroke_width(1)))
                        .map_err(err)?;
                    chart
                        .draw_series(std::iter::once(Text::new(
                            s.name.clone(),
                            last,
                            ("sans-serif", 12).into_font().color(&grey),
                        )))
                        .map_err(err)?;
                }
                Mark::Points => {
                    chart
                        .draw_series(
                            pts.into_iter()
                                .map(|p| Circle::new(p, 3, c.mix(0.8).filled())),
                        )
                        .map_err(err)?;
                }
                Mark::Bars { width_milli } => {
                    let w = width_milli as f64 / 1000.0;
                    chart
                        .draw_series(pts.into_iter().map(|(x, y)| {
                            Rectangle::new([(x - w / 2.0, 0.0), (x + w / 2.0, y)], c.filled())
                        }))
                        .map_err(err)?;
                }
            }
        }
        let mut markers: Vec<&Marker> = self.markers.iter().collect();
        markers.sort_by(|a, b| a.x.total_cmp(&b.x));
        for (i, m) in markers.into_iter().enumerate() {
            // Labels of neighbouring markers on three staggered rows below the top.
            let row = (i % 3) as f64 * 0.07;
            let y_text = if self.log_y {
                let (l, h) = (yr.start.log10(), yr.end.log10());
                10f64.powf(h - row * (h - l))
            } else {
                yr.end - row * (yr.end - yr.start)
            };
            chart
                .draw_series(LineSeries::new(
                    [(m.x, yr.start), (m.x, yr.end)],
                    grey.stroke_width(1),
                ))
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    m.label.clone(),
                    (m.x, y_text),
                    ("sans-serif", 12).into_font().color(&grey),
                )))
                .map_err(err)?;
        }
        Ok(())
    }
}

/// Width of the legend panel right of every plot (px).
pub const LEGEND_W: u32 = 190;
/// The shade of a band.
const BAND: RGBColor = RGBColor(222, 230, 240);

/// Draws the legend `entries` down the panel, one row each.
fn draw_legend<DB: DrawingBackend>(
    panel: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(String, RGBColor, Option<Mark>)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let font = ("sans-serif", 12).into_font().color(&BLACK);
    for (i, (name, c, mark)) in entries.iter().enumerate() {
        let y = 44 + 18 * i as i32;
        if y > SIZE.1 as i32 - 12 {
            break;
        }
        match mark {
            Some(Mark::Points) => panel.draw(&Circle::new((12, y), 4, c.filled()))?,
            Some(Mark::Line) | Some(Mark::ThinLine) | Some(Mark::Guide) => {
                panel.draw(&PathElement::new([(4, y), (20, y)], c.stroke_width(2)))?
            }
            _ => panel.draw(&Rectangle::new([(4, y - 5), (20, y + 5)], c.filled()))?,
        }
        // Long names are cut to the panel's width.
        let text: String = name.chars().take(26).collect();
        panel.draw(&Text::new(text, (26, y - 7), font.clone()))?;
    }
    Ok(())
}

/// A padded axis range over `values` (finite ones; positive ones on a log axis).
fn padded(values: impl Iterator<Item = f64>, log: bool) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log { 0.1..10.0 } else { 0.0..1.0 };
    }
    if log {
        let (l, h) = (lo.log10(), hi.log10());
        let pad = ((h - l) * 0.05).max(0.1);
        return 10f64.powf(l - pad)..10f64.powf(h + pad);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        span * 0.05
    } else {
        lo.abs().max(1.0) * 0.05
    };
    (lo - pad)..(hi + pad)
}

/// An axis tick: plain digits from 0.001 to 10⁶ (trailing zeros dropped), else `1.5e7`.
fn tick(v: &f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    let trim = |s: String| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if (1e-3..1e6).contains(&a) {
        trim(format!("{v:.4}"))
    } else {
        let s = format!("{v:.2e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{e}", trim(m.to_string()))
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fig() -> Figure {
        let mut f = Figure::new("t", "A test", "x (m)", "y (N)");
        f.series.push(Series {
            name: "a, b".into(),
            mark: Mark::Line,
            colour: 0,
            points: vec![(0.0, 1.0), (1.0, 2.0)],
        });
        f.markers.push(Marker {
            x: 0.5,
            label: "1P".into(),
        });
        f
    }

    #[test]
    fn data_csv_lists_every_point_and_marker() {
        assert_eq!(
            fig().data_csv(),
            "series,x,y\n\"a, b\",0e0,1e0\n\"a, b\",1e0,2e0\nmarker:1P,5e-1,\n"
        );
    }

    #[test]
    fn svg_has_the_title_and_a_path() {
        let svg = fig().svg().unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..80]);
        assert!(svg.contains("A test"));
        assert!(svg.contains("<polyline") || svg.contains("<path"));
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(&5000.0), "5000");
        assert_eq!(tick(&0.25), "0.25");
        assert_eq!(tick(&1e7), "1e7");
        assert_eq!(tick(&-1.5e-5), "-1.5e-5");
        assert_eq!(tick(&0.0), "0");
    }

    #[test]
    fn ranges_pad_and_survive_empty_data() {
        let r = padded([1.0, 3.0].into_iter(), false);
        assert!((r.start - 0.9).abs() < 1e-12 && (r.end - 3.1).abs() < 1e-12);
        assert_eq!(padded(std::iter::empty(), false), 0.0..1.0);
        let l = padded([1e-2, 1e2, -1.0].into_iter(), true);
        assert!(l.start < 1e-2 && l.start > 1e-3 && l.end > 1e2 && l.end < 1e3);
    }
}
