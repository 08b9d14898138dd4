//! Line charts (plotters) for the stability report: one line per series over linear axes, solid or dashed,
//! with an optional power-of-two x axis (tessellations) and an equal-aspect mode for polar lobe plots.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot::{Chart, short};

/// One line.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub colour: RGBColor,
    /// Drawn dashed (a second family of lines in the same colours).
    pub dashed: bool,
    /// The points, in order.
    pub points: Vec<(f64, f64)>,
}

/// What a line chart shows.
#[derive(Debug, Clone)]
pub struct LineChart {
    /// Title line.
    pub title: String,
    /// x-axis description.
    pub x_label: String,
    /// y-axis description.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// x values are log₂ of what the axis labels show (tessellations 1, 2, 4 …).
    pub powers_of_two: bool,
    /// Fixed y range; `None` fits the data from 0.
    pub y_range: Option<(f64, f64)>,
    /// One unit of x as long as one unit of y (lobe plots), the ranges fitted around the data.
    pub equal_aspect: bool,
    /// Where the legend goes (where the lines are not).
    pub legend: SeriesLabelPosition,
}

impl LineChart {
    fn ranges(&self, size: (u32, u32)) -> ((f64, f64), (f64, f64)) {
        let points = || self.series.iter().flat_map(|s| s.points.iter()).filter(|p| p.0.is_finite() && p.1.is_finite());
        let (x0, x1) = points().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
        let (y0, y1) = points().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
        if !x0.is_finite() {
            return ((0.0, 1.0), (0.0, 1.0));
        }
        if self.equal_aspect {
            let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
            let aspect = f64::from(size.0) / f64::from(size.1);
            let half_h = ((x1 - x0) / aspect).max(y1 - y0) * 0.55;
            return ((cx - half_h * aspect, cx + half_h * aspect), (cy - half_h, cy + half_h));
        }
        let x_pad = ((x1 - x0) * 0.02).max(1e-9);
        let y = self.y_range.unwrap_or((y0.min(0.0), y1 * 1.08 + 1e-12));
        ((x0 - x_pad, x1 + x_pad), y)
    }
}

/// A tick value with rounding noise around zero removed (a tick at −2e−17 reads 0).
fn tidy(v: f64, span: f64) -> f64 {
    if v.abs() < span * 1e-9 { 0.0 } else { v }
}

impl Chart for LineChart {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let (w, h) = root.dim_in_pixel();
        let ((x0, x1), (y0, y1)) = self.ranges((w.saturating_sub(100).max(1), h.saturating_sub(80).max(1)));
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        let powers = self.powers_of_two;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .x_label_formatter(&|v| if powers { short(2f64.powf(v.round())) } else { short(tidy(*v, x1 - x0)) })
            .y_label_formatter(&|v| short(tidy(*v, y1 - y0)))
            .x_max_light_lines(1)
            .y_max_light_lines(1)
            .light_line_style(RGBColor(240, 240, 240))
            .draw()?;
        for s in &self.series {
            let style = s.colour.stroke_width(2);
            let points: Vec<(f64, f64)> =
                s.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
            let legend_style = style;
            let dashed = s.dashed;
            let drawn = if s.dashed {
                chart.draw_series(DashedLineSeries::new(points.clone(), 6, 4, style))?
            } else {
                chart.draw_series(LineSeries::new(points.clone(), style))?
            };
            drawn.label(s.label.clone()).legend(move |(x, y)| {
                if dashed {
                    PathElement::new(vec![(x, y), (x + 7, y)], legend_style).into_dyn()
                } else {
                    PathElement::new(vec![(x, y), (x + 18, y)], legend_style).into_dyn()
                }
            });
            // Markers show where the samples are; a dense curve (a lobe) is its line alone.
            if points.len() <= 40 {
                chart.draw_series(points.iter().map(|&p| Circle::new(p, 2, s.colour.filled())))?;
            }
        }
        super::plot::legend(&mut chart, self.legend.clone(), 12)
    }

    fn is_empty(&self) -> bool {
        self.series.iter().all(|s| s.points.is_empty())
    }
}
