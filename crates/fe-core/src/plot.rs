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

use plotters::prelude::*;

use crate::error::{CoreError, Result};

static FONT: Once = Once::new();
const FAMILY: &str = "flexdrive-sans";

fn register_font() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// One named series of `(x, y)` points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Points in drawing order.
    pub points: Vec<(f64, f64)>,
}

/// A 2-D line plot with any number of series.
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
    /// Logarithmic y axis (non-positive values are dropped).
    pub log_y: bool,
    /// Image size in pixels.
    pub size: (u32, u32),
}

impl LinePlot {
    /// An empty plot.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        LinePlot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            log_y: false,
            size: (900, 560),
        }
    }

    /// Add a series.
    pub fn series(mut self, name: &str, points: Vec<(f64, f64)>) -> Self {
        self.series.push(Series {
            name: name.into(),
            points,
        });
        self
    }

    /// Use a logarithmic y axis.
    pub fn log_y(mut self, on: bool) -> Self {
        self.log_y = on;
        self
    }

    fn ranges(&self) -> Result<((f64, f64), (f64, f64))> {
        let mut xr = (f64::INFINITY, f64::NEG_INFINITY);
        let mut yr = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.series {
            for &(x, y) in &s.points {
                if !x.is_finite() || !y.is_finite() || (self.log_y && y <= 0.0) {
                    continue;
                }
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
        if !self.log_y {
            let d = 0.05 * (yr.1 - yr.0);
            yr = (yr.0 - d, yr.1 + d);
        }
        Ok((xr, yr))
    }

    /// Write the plot; `.svg` gives SVG, `.png` PNG. Written atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        register_font();
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        let tmp = crate::output::temp_path(path);
        let res = match ext.as_str() {
            "svg" => {
                let root = SVGBackend::new(&tmp, self.size).into_drawing_area();
                self.draw(root)
            }
            "png" => {
                let root = BitMapBackend::new(&tmp, self.size).into_drawing_area();
                self.draw(root)
            }
            _ => Err(CoreError::InvalidArgument(format!(
                "{}: plot files must end in .svg or .png",
                path.display()
            ))),
        };
        match res.and_then(|_| {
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

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, plotters::coord::Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: &dyn std::fmt::Display| {
            CoreError::InvalidArgument(format!("plot '{}': {e}", self.title))
        };
        let ((x0, x1), (y0, y1)) = self.ranges()?;
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let font = (FAMILY, 16).into_font();
        let palette = [
            RGBColor(31, 119, 180),
            RGBColor(214, 39, 40),
            RGBColor(44, 160, 44),
            RGBColor(255, 127, 14),
            RGBColor(148, 103, 189),
            RGBColor(140, 86, 75),
            RGBColor(227, 119, 194),
            RGBColor(127, 127, 127),
        ];
        macro_rules! body {
            ($chart:expr) => {{
                let mut chart = $chart;
                chart
                    .configure_mesh()
                    .x_desc(self.x_label.as_str())
                    .y_desc(self.y_label.as_str())
                    .label_style((FAMILY, 13))
                    .axis_desc_style((FAMILY, 15))
                    .y_label_formatter(&|v| format_tick(*v))
                    .draw()
                    .map_err(|e| err(&e))?;
                for (i, s) in self.series.iter().enumerate() {
                    let c = palette[i % palette.len()];
                    let pts: Vec<(f64, f64)> = s
                        .points
                        .iter()
                        .copied()
                        .filter(|&(x, y)| {
                            x.is_finite() && y.is_finite() && (!self.log_y || y > 0.0)
                        })
                        .collect();
                    chart
                        .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                        .map_err(|e| err(&e))?
                        .label(s.name.as_str())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                        });
                }
                if self.series.len() > 1 {
                    chart
                        .configure_series_labels()
                        .label_font((FAMILY, 13))
                        .background_style(WHITE.mix(0.85))
                        .border_style(BLACK)
                        .draw()
                        .map_err(|e| err(&e))?;
                }
            }};
        }
        let mut builder = ChartBuilder::on(&root);
        builder
            .caption(self.title.as_str(), font)
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(110);
        if self.log_y {
            body!(
                builder
                    .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                    .map_err(|e| err(&e))?
            );
        } else {
            body!(
                builder
                    .build_cartesian_2d(x0..x1, y0..y1)
                    .map_err(|e| err(&e))?
            );
        }
        root.present().map_err(|e| err(&e))?;
        Ok(())
    }
}

/// Compact tick labels: plain decimals for moderate magnitudes, otherwise
/// scientific notation with three significant digits.
fn format_tick(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if (1e-2..1e4).contains(&a) {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.2e}")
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
}
