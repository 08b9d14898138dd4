//! Horizontal bar charts (plotters): one row per category, each with one bar per series, over a linear axis
//! from 0, and vertical reference lines (a threshold of visibility).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot::{Chart, short};

/// What a bar chart shows.
#[derive(Debug, Clone)]
pub struct BarChart {
    /// Title line.
    pub title: String,
    /// The value axis' description.
    pub x_label: String,
    /// The rows, top to bottom.
    pub categories: Vec<String>,
    /// Each series' legend text, colour and one value per category.
    pub series: Vec<(String, RGBColor, Vec<f64>)>,
    /// Vertical lines: value and legend text.
    pub marks: Vec<(f64, String)>,
}

impl Chart for BarChart {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let values = self.series.iter().flat_map(|s| s.2.iter()).chain(self.marks.iter().map(|m| &m.0));
        let top = values.copied().filter(|v| v.is_finite()).fold(0.0f64, f64::max).max(1e-9) * 1.08;
        let rows = self.categories.len() as f64;
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(300)
            .build_cartesian_2d(0.0..top, 0.0..rows)?;
        let categories = &self.categories;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .x_label_formatter(&|v| short(*v))
            .y_labels(categories.len() * 2 + 1)
            .y_label_formatter(&|y| {
                // A label at each row's middle (rows count from the top).
                let row = rows - y - 0.5;
                let i = row.round();
                if (row - i).abs() < 0.01 && i >= 0.0 {
                    categories.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .disable_y_mesh()
            .light_line_style(RGBColor(240, 240, 240))
            .draw()?;
        let n = self.series.len().max(1) as f64;
        for (k, (label, colour, values)) in self.series.iter().enumerate() {
            let bar = |(i, v): (usize, &f64)| {
                let y = rows - i as f64 - 1.0 + 0.1 + 0.8 * (n - 1.0 - k as f64) / n;
                Rectangle::new([(0.0, y), (v.max(0.0), y + 0.8 / n)], colour.filled())
            };
            let colour = *colour;
            chart
                .draw_series(values.iter().enumerate().map(bar))?
                .label(label.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], colour.filled()));
        }
        for (value, label) in &self.marks {
            let style = BLACK.mix(0.6).stroke_width(1);
            chart
                .draw_series(DashedLineSeries::new(vec![(*value, 0.0), (*value, rows)], 5, 4, style))?
                .label(label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], style));
        }
        super::plot::legend(&mut chart, SeriesLabelPosition::LowerRight, 12)
    }

    fn is_empty(&self) -> bool {
        self.categories.is_empty()
    }
}
