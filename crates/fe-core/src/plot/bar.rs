//! Horizontal bar charts on a logarithmic value axis (e.g. the damage of
//! every component of a gearbox, which spans many decades).

use std::path::Path;

use plotters::coord::ranged1d::{BoldPoints, Ranged};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{FAMILY, N_TICKS, PALETTE, TickFormat, register_font};
use crate::error::{CoreError, Result};

/// Decades of the value axis below its top.
const MAX_DECADES: f64 = 14.0;
/// Height of the title (px).
const TITLE_PX: u32 = 22;
/// Height of the legend row under the title (px).
const LEGEND_PX: u32 = 22;

/// A horizontal bar chart: one bar per named category, values > 0 on a
/// log axis; each bar takes the colour of its group.
#[derive(Debug, Clone, PartialEq)]
pub struct BarChart {
    title: String,
    value_label: String,
    /// `(category, group, value)` in drawing order (top to bottom).
    bars: Vec<(String, usize, f64)>,
    /// Group names (legend).
    groups: Vec<String>,
}

impl BarChart {
    /// An empty chart.
    pub fn new(title: &str, value_label: &str) -> Self {
        Self {
            title: title.into(),
            value_label: value_label.into(),
            bars: Vec::new(),
            groups: Vec::new(),
        }
    }

    /// Add a bar of `value` (> 0; others are drawn as missing) labelled
    /// `category`, coloured by `group`.
    pub fn bar(mut self, category: &str, group: &str, value: f64) -> Self {
        let g = match self.groups.iter().position(|x| x == group) {
            Some(g) => g,
            None => {
                self.groups.push(group.into());
                self.groups.len() - 1
            }
        };
        self.bars.push((category.into(), g, value));
        self
    }

    /// The value range of the axis: whole decades around the positive
    /// values, at most [`MAX_DECADES`] below the largest (smaller values are
    /// drawn as stubs and labelled `< low`).
    fn range(&self) -> Result<(f64, f64)> {
        let pos: Vec<f64> = self
            .bars
            .iter()
            .map(|b| b.2)
            .filter(|v| v.is_finite() && *v > 0.0)
            .collect();
        if pos.is_empty() {
            return Err(CoreError::InvalidArgument(format!(
                "bar chart '{}': no positive finite value",
                self.title
            )));
        }
        let lo = pos.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = pos.iter().copied().fold(0.0, f64::max);
        let (lo, hi) = super::ticks::decade_range(lo, hi);
        Ok((lo.max(hi * 10f64.powf(-MAX_DECADES)), hi))
    }

    /// Write the chart; `.svg` gives SVG, `.png` PNG. Written atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        register_font();
        let height = (120 + 26 * self.bars.len()).clamp(240, 4000) as u32;
        let size = (900, height);
        super::write_atomic_plot(path, |tmp, ext| match ext {
            "svg" => self.draw(SVGBackend::new(tmp, size).into_drawing_area()),
            _ => self.draw(BitMapBackend::new(tmp, size).into_drawing_area()),
        })
    }

    /// One box and name per group, in a row under the title.
    fn draw_legend<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let mut x = 120;
        let y = (12 + TITLE_PX + LEGEND_PX / 2) as i32;
        for (g, name) in self.groups.iter().enumerate() {
            let c = PALETTE[g % PALETTE.len()];
            root.draw(&Rectangle::new([(x, y - 6), (x + 12, y + 6)], c.filled()))
                .map_err(|e| self.err(&e))?;
            root.draw(&Text::new(
                name.clone(),
                (x + 18, y),
                TextStyle::from((FAMILY, 13).into_font()).pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(|e| self.err(&e))?;
            x += 30 + 8 * name.chars().count() as i32;
        }
        Ok(())
    }

    fn err(&self, e: &dyn std::fmt::Display) -> CoreError {
        CoreError::InvalidArgument(format!("bar chart '{}': {e}", self.title))
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, plotters::coord::Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (x0, x1) = self.range()?;
        let n = self.bars.len();
        root.fill(&WHITE).map_err(|e| self.err(&e))?;
        let longest = self
            .bars
            .iter()
            .map(|b| b.0.chars().count())
            .max()
            .unwrap_or(4);
        let (w, _) = root.dim_in_pixel();
        root.draw(&Text::new(
            self.title.clone(),
            (w as i32 / 2, 12),
            TextStyle::from((FAMILY, 16).into_font()).pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(|e| self.err(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .margin_top(12 + TITLE_PX + LEGEND_PX + 6)
            .margin_right(90)
            .x_label_area_size(46)
            .y_label_area_size((8 * longest + 16).clamp(60, 400) as u32)
            .build_cartesian_2d((x0..x1).log_scale(), 0.0..n as f64)
            .map_err(|e| self.err(&e))?;
        let xc: LogCoord<f64> = (x0..x1).log_scale().into();
        let xf = TickFormat::logarithmic(&xc.key_points(BoldPoints(N_TICKS)));
        let x_fmt = |v: &f64| xf.label(*v);
        // category labels at the bar centres (y = n − i − 0.5)
        let y_fmt = |v: &f64| {
            let k = n as f64 - v - 0.5;
            let i = k.round();
            if (k - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < n {
                self.bars[i as usize].0.clone()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .x_labels(N_TICKS)
            .y_labels(2 * n + 1)
            .disable_y_mesh()
            .x_desc(self.value_label.as_str())
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 15))
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .draw()
            .map_err(|e| self.err(&e))?;
        for (i, (_, g, v)) in self.bars.iter().enumerate() {
            let y = (n - i) as f64;
            let c = PALETTE[g % PALETTE.len()];
            let (end, text) = match v {
                v if !(v.is_finite() && *v > 0.0) => continue,
                v if *v < x0 => (x0, format!("< {}", xf.label(x0))),
                v => (v.min(x1), format!("{v:.3e}")),
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, y - 0.8), (end, y - 0.2)],
                    c.filled(),
                )))
                .map_err(|e| self.err(&e))?;
            let (px, py) = chart.backend_coord(&(end, y - 0.5));
            root.draw(&Text::new(
                text,
                (px + 4, py),
                TextStyle::from((FAMILY, 12).into_font()).pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(|e| self.err(&e))?;
        }
        self.draw_legend(&root)?;
        root.present().map_err(|e| self.err(&e))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_svg_with_every_category() {
        let dir = std::env::temp_dir().join(format!("fe-core-bar-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("d.svg");
        BarChart::new("damage", "damage (–)")
            .bar("sun flank", "pitting", 3e-3)
            .bar("sun root", "bending", 2e-6)
            .bar("main bearing", "bearing", 0.4)
            .write(&p)
            .unwrap();
        let svg = std::fs::read_to_string(&p).unwrap();
        for s in [
            "sun flank",
            "sun root",
            "main bearing",
            "pitting",
            "bearing",
        ] {
            assert!(svg.contains(s), "{s} missing");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn refuses_a_chart_without_positive_values() {
        let p = std::env::temp_dir().join("fe-core-bar-empty.svg");
        let e = BarChart::new("t", "v").bar("a", "g", 0.0).write(&p);
        assert!(e.is_err());
        assert!(!p.exists());
    }
}
