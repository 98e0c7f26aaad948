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
    /// Names of the x axis's categories (bars): category i sits at x = i. Empty for a
    /// numeric x axis.
    pub categories: Vec<String>,
    /// What the figure shows and where its numbers come from, printed under it.
    pub caption: String,
}

/// Width and height of every figure (px).
pub const SIZE: (u32, u32) = (760, 420);

/// The palette (colour-blind-safe, Okabe and Ito).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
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
            s.push_str(&format!("{},{:e},\n", csv_field(&format!("marker:{}", m.label)), m.x));
        }
        s
    }

    fn x_range(&self) -> Range<f64> {
        if !self.categories.is_empty() {
            return -0.5..self.categories.len() as f64 - 0.5;
        }
        let xs = self.points().map(|p| p.0).chain(self.markers.iter().map(|m| m.x));
        padded(xs, false)
    }

    fn y_range(&self) -> Range<f64> {
        let mut ys: Vec<f64> = self.points().map(|p| p.1).collect();
        if !self.log_y && self.series.iter().any(|s| matches!(s.mark, Mark::Bars { .. })) {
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

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, plotters::coord::Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let xr = self.x_range();
        let yr = self.y_range();
        if self.log_y {
            self.chart(root, xr, yr.clone().log_scale(), yr)
        } else {
            self.chart(root, xr, yr.clone(), yr)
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
            .build_cartesian_2d::<Range<f64>, Y>(xr, y_coord)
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
        let mut legend = false;
        for s in &self.series {
            let c = colour(s.colour);
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| self.drawable(*p))
                .collect();
            if pts.is_empty() {
                continue;
            }
            let anno = match s.mark {
                Mark::Line => chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                    .map_err(err)?,
                Mark::ThinLine => chart
                    .draw_series(LineSeries::new(pts, c.mix(0.6).stroke_width(1)))
                    .map_err(err)?,
                Mark::Points => chart
                    .draw_series(
                        pts.into_iter()
                            .map(|p| Circle::new(p, 3, c.mix(0.75).filled())),
                    )
                    .map_err(err)?,
                Mark::Bars { width_milli } => {
                    let w = width_milli as f64 / 1000.0;
                    chart
                        .draw_series(pts.into_iter().map(|(x, y)| {
                            Rectangle::new([(x - w / 2.0, 0.0), (x + w / 2.0, y)], c.filled())
                        }))
                        .map_err(err)?
                }
            };
            if !s.name.is_empty() {
                legend = true;
                let anno = anno.label(s.name.as_str());
                match s.mark {
                    Mark::Points => {
                        anno.legend(move |(x, y)| Circle::new((x + 7, y), 3, c.filled()));
                    }
                    Mark::Bars { .. } => {
                        anno.legend(move |(x, y)| {
                            Rectangle::new([(x, y - 4), (x + 14, y + 4)], c.filled())
                        });
                    }
                    Mark::Line | Mark::ThinLine => {
                        anno.legend(move |(x, y)| {
                            PathElement::new([(x, y), (x + 14, y)], c.stroke_width(2))
                        });
                    }
                }
            }
        }
        let grey = RGBColor(120, 120, 120);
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
        if legend {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .label_font(("sans-serif", 12))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(err)?;
        }
        Ok(())
    }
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
