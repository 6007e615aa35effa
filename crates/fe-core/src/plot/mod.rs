//! Simple line plots (SVG or PNG by file extension) for examples, reports
//! and the CLI, with an embedded DejaVu font so no system fonts are needed.
//! Feature `plot`.
//!
//! ```no_run
//! use fe_core::plot::LinePlot;
//! let pts: Vec<(f64, f64)> = (0..100).map(|i| (i as f64, (i as f64 / 10.0).sin())).collect();
//! LinePlot::new("k(t)", "t (s)", "k (N/m)").series("sun-planet", pts).write("k.svg".as_ref()).unwrap();
//! ```

use std::path::Path;
use std::sync::Once;

use plotters::coord::ranged1d::{BoldPoints, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{CoreError, Result};

mod bar;
mod campbell;
mod ticks;

pub use bar::BarChart;
pub use campbell::{CampbellCrossing, CampbellOrder, campbell_plot};
pub use ticks::TickFormat;

static FONT: Once = Once::new();
const FAMILY: &str = "flexdrive-sans";
/// Number of bold ticks asked of plotters per axis (its default is 11).
const N_TICKS: usize = 11;
/// Pixels reserved right of the axes for edge labels.
const RIGHT_PANEL_PX: u32 = 150;
/// Height of a hand-drawn title.
const TITLE_PX: u32 = 22;
/// Height of the legend row above the axes (`Legend::Outside`).
const LEGEND_ROW_PX: i32 = 24;

fn register_font() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum Style {
    /// A solid line of the given width in pixels.
    Line {
        /// Stroke width (px).
        width: u32,
    },
    /// One filled circle per point; `radius_px[i]` is point i's radius (px),
    /// the last radius repeats when the list is shorter.
    Markers {
        /// Radii (px).
        radius_px: Vec<u32>,
    },
}

/// One named series of `(x, y)` points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Line or markers.
    pub style: Style,
    /// Label written at the series' last point instead of a legend entry;
    /// for a line that ends at the right edge of the axes it sits just outside
    /// them (e.g. a Campbell mode line). Labels are spread so they never overlap.
    pub edge_label: Option<String>,
    /// Colour as RGB; `None` takes the next palette colour.
    pub colour: Option<[u8; 3]>,
}

/// A reference drawn across the axes.
#[derive(Debug, Clone, PartialEq)]
pub enum Mark {
    /// A dashed vertical line at x with a label at its top (e.g. a mesh harmonic).
    VLine {
        /// Position (x units).
        x: f64,
        /// Label.
        label: String,
    },
    /// A shaded vertical band from x0 to x1 (e.g. the operating speed range).
    Band {
        /// Start (x units).
        x0: f64,
        /// End (x units).
        x1: f64,
        /// Legend entry.
        label: String,
    },
}

/// Label row (0 = top) of every [`Mark::VLine`] of `marks`, in their
/// order: labels are taken left to right by pixel position `px(x)` and go
/// into the first row where they do not overlap the previous label (width
/// estimated at 7 px per character of the 12 px font, plus a gap).
fn vline_label_rows(marks: &[Mark], px: impl Fn(f64) -> i32) -> Vec<usize> {
    let lines: Vec<(i32, usize)> = marks
        .iter()
        .filter_map(|m| match m {
            Mark::VLine { x, label } => Some((px(*x), label.chars().count())),
            Mark::Band { .. } => None,
        })
        .collect();
    let mut order: Vec<usize> = (0..lines.len()).collect();
    order.sort_by_key(|&i| lines[i].0);
    let mut row_end: Vec<i32> = Vec::new();
    let mut rows = vec![0; lines.len()];
    for i in order {
        let (x, n) = lines[i];
        let row = row_end
            .iter()
            .position(|&end| end < x)
            .unwrap_or(row_end.len());
        let end = x + 7 * n as i32 + 6;
        if row == row_end.len() {
            row_end.push(end);
        } else {
            row_end[row] = end;
        }
        rows[i] = row;
    }
    rows
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Legend {
    /// In the upper right corner inside the axes (when there are ≥ 2 series).
    Inside,
    /// In a panel right of the axes, never covering data.
    Outside,
}

/// A 2-D line plot with any number of series and reference marks.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// Title above the plot.
    pub title: String,
    /// x-axis label (with unit).
    pub x_label: String,
    /// y-axis label (with unit).
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Vertical lines and bands.
    pub marks: Vec<Mark>,
    /// Logarithmic y axis (non-positive values are dropped).
    pub log_y: bool,
    /// Legend placement.
    pub legend: Legend,
    /// Fixed axis ranges `((x0, x1), (y0, y1))` instead of the data's.
    pub ranges: Option<((f64, f64), (f64, f64))>,
    /// Image size in pixels.
    pub size: (u32, u32),
}

/// The tick values and labels of both axes, as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisTicks {
    /// x tick labels, left to right.
    pub x: Vec<String>,
    /// y tick labels, bottom to top.
    pub y: Vec<String>,
    /// The x axis description including the common factor or offset.
    pub x_desc: String,
    /// The y axis description including the common factor or offset.
    pub y_desc: String,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

impl LinePlot {
    /// An empty plot.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        LinePlot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            marks: Vec::new(),
            log_y: false,
            legend: Legend::Inside,
            ranges: None,
            size: (900, 560),
        }
    }

    /// Add a line series (2 px).
    pub fn series(self, name: &str, points: Vec<(f64, f64)>) -> Self {
        self.styled(name, points, Style::Line { width: 2 }, None)
    }

    /// Add a series with a style and an optional right-edge label.
    pub fn styled(
        mut self,
        name: &str,
        points: Vec<(f64, f64)>,
        style: Style,
        edge_label: Option<String>,
    ) -> Self {
        self.series.push(Series {
            name: name.into(),
            points,
            style,
            edge_label,
            colour: None,
        });
        self
    }

    /// Give the last added series a fixed colour (RGB).
    pub fn coloured(mut self, rgb: [u8; 3]) -> Self {
        if let Some(s) = self.series.last_mut() {
            s.colour = Some(rgb);
        }
        self
    }

    /// Add a vertical line or band.
    pub fn mark(mut self, mark: Mark) -> Self {
        self.marks.push(mark);
        self
    }

    /// Use a logarithmic y axis.
    pub fn log_y(mut self, on: bool) -> Self {
        self.log_y = on;
        self
    }

    /// Place the legend.
    pub fn legend(mut self, legend: Legend) -> Self {
        self.legend = legend;
        self
    }

    /// Fix the axis ranges.
    pub fn with_ranges(mut self, x: (f64, f64), y: (f64, f64)) -> Self {
        self.ranges = Some((x, y));
        self
    }

    fn keep(&self, x: f64, y: f64) -> bool {
        x.is_finite() && y.is_finite() && (!self.log_y || y > 0.0)
    }

    fn data_ranges(&self) -> Result<((f64, f64), (f64, f64))> {
        if let Some(r) = self.ranges {
            let ok = |r: (f64, f64)| r.0.is_finite() && r.1.is_finite() && r.1 > r.0;
            if ok(r.0) && ok(r.1) && (!self.log_y || r.1.0 > 0.0) {
                return Ok(r);
            }
            return Err(CoreError::InvalidArgument(format!(
                "plot '{}': fixed ranges {r:?} are not increasing finite intervals",
                self.title
            )));
        }
        let mut xr = (f64::INFINITY, f64::NEG_INFINITY);
        let mut yr = (f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in self.series.iter().flat_map(|s| &s.points) {
            if self.keep(x, y) {
                xr = (xr.0.min(x), xr.1.max(x));
                yr = (yr.0.min(y), yr.1.max(y));
            }
        }
        if !xr.0.is_finite() || !yr.0.is_finite() {
            return Err(CoreError::InvalidArgument(format!(
                "plot '{}' has no finite points",
                self.title
            )));
        }
        let pad = |r: (f64, f64)| {
            if r.1 > r.0 {
                r
            } else {
                let d = r.0.abs().max(1e-30) * 0.05;
                (r.0 - d, r.1 + d)
            }
        };
        let xr = pad(xr);
        let mut yr = pad(yr);
        if self.log_y {
            // whole decades (see decade_range)
            yr = ticks::decade_range(yr.0, yr.1);
        } else {
            let d = 0.05 * (yr.1 - yr.0);
            yr = (yr.0 - d, yr.1 + d);
        }
        Ok((xr, yr))
    }

    fn formats(&self) -> Result<(TickFormat, TickFormat)> {
        let ((x0, x1), (y0, y1)) = self.data_ranges()?;
        let xc: RangedCoordf64 = (x0..x1).into();
        let xf = TickFormat::linear(&xc.key_points(BoldPoints(N_TICKS)));
        let yf = if self.log_y {
            let yc: LogCoord<f64> = (y0..y1).log_scale().into();
            TickFormat::logarithmic(&yc.key_points(BoldPoints(N_TICKS)))
        } else {
            let yc: RangedCoordf64 = (y0..y1).into();
            TickFormat::linear(&yc.key_points(BoldPoints(N_TICKS)))
        };
        Ok((xf, yf))
    }

    /// The tick labels and axis descriptions the plot draws (for checks and
    /// for callers that want to know what a reader will see).
    pub fn ticks(&self) -> Result<AxisTicks> {
        let ((x0, x1), (y0, y1)) = self.data_ranges()?;
        let (xf, yf) = self.formats()?;
        let xc: RangedCoordf64 = (x0..x1).into();
        let x = xc.key_points(BoldPoints(N_TICKS));
        let y = if self.log_y {
            let yc: LogCoord<f64> = (y0..y1).log_scale().into();
            yc.key_points(BoldPoints(N_TICKS))
        } else {
            let yc: RangedCoordf64 = (y0..y1).into();
            yc.key_points(BoldPoints(N_TICKS))
        };
        Ok(AxisTicks {
            x: x.iter().map(|&v| xf.label(v)).collect(),
            y: y.iter().map(|&v| yf.label(v)).collect(),
            x_desc: axis_desc(&self.x_label, &xf),
            y_desc: axis_desc(&self.y_label, &yf),
        })
    }

    /// Write the plot; `.svg` gives SVG, `.png` PNG. Written atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        register_font();
        write_atomic_plot(path, |tmp, ext| match ext {
            "svg" => self.draw(SVGBackend::new(tmp, self.size).into_drawing_area()),
            _ => self.draw(BitMapBackend::new(tmp, self.size).into_drawing_area()),
        })
    }

    fn needs_right_panel(&self) -> bool {
        self.series.iter().any(|s| s.edge_label.is_some())
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, plotters::coord::Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let ((x0, x1), (y0, y1)) = self.data_ranges()?;
        root.fill(&WHITE).map_err(|e| self.err(&e))?;
        let mut builder = ChartBuilder::on(&root);
        builder
            .margin(12)
            .margin_right(if self.needs_right_panel() {
                RIGHT_PANEL_PX
            } else {
                12
            })
            .x_label_area_size(46)
            .y_label_area_size(80);
        if self.legend == Legend::Outside {
            // title and legend row drawn by hand above the axes
            let (w, _) = root.dim_in_pixel();
            root.draw(&Text::new(
                self.title.clone(),
                (w as i32 / 2, 12),
                TextStyle::from((FAMILY, 16).into_font()).pos(Pos::new(HPos::Center, VPos::Top)),
            ))
            .map_err(|e| self.err(&e))?;
            builder.margin_top(12 + TITLE_PX + LEGEND_ROW_PX as u32);
        } else {
            builder.caption(self.title.as_str(), (FAMILY, 16).into_font());
        }
        if self.log_y {
            let chart = builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(|e| self.err(&e))?;
            self.draw_chart(&root, chart)?;
        } else {
            let chart = builder
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| self.err(&e))?;
            self.draw_chart(&root, chart)?;
        }
        root.present().map_err(|e| self.err(&e))?;
        Ok(())
    }

    fn err(&self, e: &dyn std::fmt::Display) -> CoreError {
        CoreError::InvalidArgument(format!("plot '{}': {e}", self.title))
    }

    fn draw_chart<'a, DB, Y>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
        mut chart: ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    ) -> Result<()>
    where
        DB: DrawingBackend + 'a,
        DB::ErrorType: 'static,
        Y: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
    {
        let (xf, yf) = self.formats()?;
        let x_fmt = |v: &f64| xf.label(*v);
        let y_fmt = |v: &f64| yf.label(*v);
        let (x_desc, y_desc) = (axis_desc(&self.x_label, &xf), axis_desc(&self.y_label, &yf));
        chart
            .configure_mesh()
            .x_labels(N_TICKS)
            .y_labels(N_TICKS)
            .x_desc(x_desc.as_str())
            .y_desc(y_desc.as_str())
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 15))
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .draw()
            .map_err(|e| self.err(&e))?;
        self.draw_marks(&mut chart)?;
        let mut legend_entries = Vec::new();
        let mut edge_labels = Vec::new();
        let mut next = 0;
        for s in &self.series {
            let c = match s.colour {
                Some([r, g, b]) => RGBColor(r, g, b),
                None => {
                    next += 1;
                    PALETTE[(next - 1) % PALETTE.len()]
                }
            };
            self.draw_series(&mut chart, s, c)?;
            match (
                &s.edge_label,
                s.points.iter().rev().find(|&&(x, y)| self.keep(x, y)),
            ) {
                (Some(label), Some(p)) => {
                    // a line that leaves through the top of the axes is labelled
                    // just inside them, never in the title or legend rows above
                    let (px, py) = chart.backend_coord(p);
                    let top = chart.plotting_area().get_base_pixel().1;
                    edge_labels.push(((px, py.max(top + 14)), label.as_str(), c))
                }
                (Some(_), None) => {}
                (None, _) => legend_entries.push((
                    s.name.as_str(),
                    c,
                    matches!(s.style, Style::Markers { .. }),
                )),
            }
        }
        self.draw_edge_labels(root, &mut edge_labels)?;
        self.draw_legend(root, &mut chart, &legend_entries)
    }

    fn draw_series<DB, Y>(
        &self,
        chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, Y>>,
        s: &Series,
        c: RGBColor,
    ) -> Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
        Y: Ranged<ValueType = f64>,
    {
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|&(x, y)| self.keep(x, y))
            .collect();
        match &s.style {
            Style::Line { width } => {
                chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(*width)))
                    .map_err(|e| self.err(&e))?;
            }
            Style::Markers { radius_px } => {
                let radius = |i: usize| radius_px.get(i).or(radius_px.last()).copied().unwrap_or(4);
                chart
                    .draw_series(
                        pts.iter()
                            .enumerate()
                            .map(|(i, &p)| Circle::new(p, radius(i), c.mix(0.8).filled())),
                    )
                    .map_err(|e| self.err(&e))?;
            }
        }
        Ok(())
    }

    fn draw_marks<DB, Y>(
        &self,
        chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, Y>>,
    ) -> Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
        Y: Ranged<ValueType = f64>,
    {
        let (ylo, yhi) = {
            let r = chart.y_range();
            (r.start, r.end)
        };
        let grey = RGBColor(120, 120, 120);
        let rows = vline_label_rows(&self.marks, |x| chart.backend_coord(&(x, yhi)).0);
        let mut vline = 0;
        for m in &self.marks {
            match m {
                Mark::Band { x0, x1, .. } => {
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(*x0, ylo), (*x1, yhi)],
                            RGBColor(255, 200, 80).mix(0.18).filled(),
                        )))
                        .map_err(|e| self.err(&e))?;
                }
                Mark::VLine { x, label } => {
                    chart
                        .draw_series(DashedLineSeries::new(
                            [(*x, ylo), (*x, yhi)],
                            6,
                            4,
                            grey.stroke_width(1),
                        ))
                        .map_err(|e| self.err(&e))?;
                    let row = rows.get(vline).copied().unwrap_or(0);
                    vline += 1;
                    let font = (FAMILY, 12).into_font().color(&grey);
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at((*x, yhi))
                                + Text::new(label.clone(), (2, 2 + 14 * row as i32), font),
                        ))
                        .map_err(|e| self.err(&e))?;
                }
            }
        }
        Ok(())
    }

    /// Draw labels at their anchor pixels, moved apart vertically (in anchor
    /// order) so that no two overlap.
    fn draw_edge_labels<DB>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
        labels: &mut [((i32, i32), &str, RGBColor)],
    ) -> Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
    {
        const ROW_PX: i32 = 13;
        // bottom (largest pixel y) first, each label at least one row above the last
        labels.sort_by_key(|&((_, py), _, _)| std::cmp::Reverse(py));
        let mut last: Option<i32> = None;
        for &mut ((px, py), label, c) in labels.iter_mut() {
            let y = match last {
                Some(l) if py > l - ROW_PX => l - ROW_PX,
                _ => py,
            };
            last = Some(y);
            root.draw(&Text::new(
                label.to_string(),
                (px + 6, y - 6),
                (FAMILY, 12).into_font().color(&c),
            ))
            .map_err(|e| self.err(&e))?;
        }
        Ok(())
    }

    fn draw_legend<'a, DB, Y>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
        chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
        entries: &[(&str, RGBColor, bool)],
    ) -> Result<()>
    where
        DB: DrawingBackend + 'a,
        DB::ErrorType: 'static,
        Y: Ranged<ValueType = f64>,
    {
        let bands = self.marks.iter().filter_map(|m| match m {
            Mark::Band { label, .. } => Some(label.as_str()),
            Mark::VLine { .. } => None,
        });
        match self.legend {
            Legend::Inside if entries.len() > 1 => {
                for &(name, c, _) in entries {
                    chart
                        .draw_series(std::iter::empty::<Circle<(f64, f64), u32>>())
                        .map_err(|e| self.err(&e))?
                        .label(name)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                        });
                }
                chart
                    .configure_series_labels()
                    .label_font((FAMILY, 13))
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .draw()
                    .map_err(|e| self.err(&e))
            }
            Legend::Inside => Ok(()),
            Legend::Outside => {
                // one row above the axes, left to right
                let (x_px, y_px) = chart.plotting_area().get_base_pixel();
                let font = (FAMILY, 13).into_font();
                let (mut x, y) = (x_px, y_px - LEGEND_ROW_PX / 2 - 2);
                let advance = |name: &str| 34 + 7 * name.chars().count() as i32;
                for band in bands {
                    root.draw(&Rectangle::new(
                        [(x, y - 5), (x + 18, y + 5)],
                        RGBColor(255, 200, 80).mix(0.5).filled(),
                    ))
                    .map_err(|e| self.err(&e))?;
                    root.draw(&Text::new(band.to_string(), (x + 24, y - 7), font.clone()))
                        .map_err(|e| self.err(&e))?;
                    x += advance(band);
                }
                for &(name, c, marker) in entries {
                    if marker {
                        root.draw(&Circle::new((x + 9, y), 5, c.filled()))
                    } else {
                        root.draw(&PathElement::new(
                            vec![(x, y), (x + 18, y)],
                            c.stroke_width(2),
                        ))
                    }
                    .map_err(|e| self.err(&e))?;
                    root.draw(&Text::new(name.to_string(), (x + 24, y - 7), font.clone()))
                        .map_err(|e| self.err(&e))?;
                    x += advance(name);
                }
                Ok(())
            }
        }
    }
}

/// The axis description with the tick format's common factor or offset.
/// Draw a plot into a temporary sibling of `path` with `draw(tmp, ext)`
/// (`ext` is `svg` or `png`, by `path`'s extension) and rename it into
/// place; nothing is left at `path` on an error.
fn write_atomic_plot(path: &Path, draw: impl FnOnce(&Path, &str) -> Result<()>) -> Result<()> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if ext != "svg" && ext != "png" {
        return Err(CoreError::InvalidArgument(format!(
            "{}: plot files must end in .svg or .png",
            path.display()
        )));
    }
    let tmp = crate::output::temp_path(path);
    match draw(&tmp, &ext).and_then(|_| {
        std::fs::rename(&tmp, path)
            .map_err(|e| CoreError::InvalidArgument(format!("{}: {e}", path.display())))
    }) {
        Ok(()) => Ok(()),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

fn axis_desc(label: &str, f: &TickFormat) -> String {
    match f.axis_note() {
        Some(note) => format!("{label} [{note}]"),
        None => label.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_svg_and_png() {
        let dir = std::env::temp_dir().join(format!("fe-core-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let pts: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64, 1.0 + (i as f64 * 0.2).sin()))
            .collect();
        let p = LinePlot::new("test", "x (s)", "y (m)")
            .series("a", pts.clone())
            .series("b", pts.iter().map(|&(x, y)| (x, 2.0 * y)).collect());
        p.write(&dir.join("a.svg")).unwrap();
        p.clone().log_y(true).write(&dir.join("a.png")).unwrap();
        let svg = std::fs::read_to_string(dir.join("a.svg")).unwrap();
        assert!(svg.contains("<svg") && svg.contains("test"));
        assert!(std::fs::metadata(dir.join("a.png")).unwrap().len() > 1000);
        assert!(p.write(&dir.join("a.txt")).is_err());
        assert!(
            LinePlot::new("e", "x", "y")
                .write(&dir.join("e.svg"))
                .is_err()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The text content of every `<text>` element of an SVG written by plotters.
    fn svg_texts(svg: &str) -> Vec<String> {
        svg.split("<text")
            .skip(1)
            .filter_map(|t| {
                let body = &t[t.find('>')? + 1..];
                Some(body[..body.find("</text>")?].trim().to_string())
            })
            .collect()
    }

    fn unique(labels: &[String]) -> bool {
        let mut s = labels.to_vec();
        s.sort();
        s.dedup();
        s.len() == labels.len()
    }

    /// Renders plots whose data used to give repeated or unreadable tick
    /// labels and checks, in the SVG itself, that every tick label is drawn
    /// once per axis and that the labels of each axis are distinct.
    #[test]
    fn rendered_tick_labels_are_distinct() {
        let dir = std::env::temp_dir().join(format!("fe-core-ticks-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let wave = |mean: f64, amp: f64| -> Vec<(f64, f64)> {
            (0..400)
                .map(|i| {
                    let t = i as f64 * 5e-3;
                    (t, mean + amp * (40.0 * t).sin())
                })
                .collect()
        };
        let cases = [
            ("gear4", wave(0.0126, 8.5e-4), false),
            ("tiny", wave(0.0, 3e-9), false),
            ("offset", wave(1000.0, 1e-4), false),
            ("spectrum", wave(1e-6, 9.9e-7), true),
            // a sweep amplitude inside one decade (1.6e-7 … 5.4e-7) on a log axis
            ("narrow-log", wave(3.5e-7, 1.9e-7), true),
        ];
        for (name, pts, log) in cases {
            let p = LinePlot::new(name, "time (s)", "θz (rad)")
                .series(name, pts)
                .log_y(log);
            let ticks = p.ticks().unwrap();
            assert!(unique(&ticks.x) && unique(&ticks.y), "{name}: {ticks:?}");
            assert!(
                ticks.x.len() >= 2 && ticks.y.len() >= 2,
                "{name}: {ticks:?}"
            );
            let path = dir.join(format!("{name}.svg"));
            p.write(&path).unwrap();
            let texts = svg_texts(&std::fs::read_to_string(&path).unwrap());
            for l in ticks.y.iter().chain(&ticks.x).chain([&ticks.y_desc]) {
                assert!(
                    texts.contains(l),
                    "{name}: label {l} not drawn in {texts:?}"
                );
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn campbell_renders_with_legend_outside() {
        let dir = std::env::temp_dir().join(format!("fe-core-campbell-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let orders = [CampbellOrder {
            name: "f_e12".into(),
            hz_per_rpm: 9.63,
        }];
        let cr = [CampbellCrossing {
            rpm: 9.52,
            frequency_hz: 91.7,
            response: None,
        }];
        let p = campbell_plot(
            "Campbell",
            &[91.7, 120.0, 121.0],
            &orders,
            &cr,
            (5.0, 20.0),
            Some((9.0, 17.2)),
            250.0,
        );
        p.write(&dir.join("c.svg")).unwrap();
        p.write(&dir.join("c.png")).unwrap();
        let texts = svg_texts(&std::fs::read_to_string(dir.join("c.svg")).unwrap());
        for text in [
            "mode 1 (91.7 Hz)",
            "mode 3 (121.0 Hz)",
            "f_e12",
            "operating range",
            "crossing",
        ] {
            assert!(
                texts.iter().any(|t| t == text),
                "{text} missing in {texts:?}"
            );
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
