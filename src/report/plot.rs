//! Charts as SVG and PNG (plotters): error against GPU time with the Pareto frontier, and error against
//! triangle count. Both files are drawn by the same code into an in-memory backend and written atomically.

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{Context as _, bail};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::model::image::Rgba8Image;
use crate::model::shading::{Interpolation, Reflection};

/// Where the chart font is looked for (Debian's fonts-dejavu-core, which the install script installs).
const FONT_PATHS: [&str; 3] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
];

/// One point of a chart.
#[derive(Debug, Clone)]
pub struct PlotPoint {
    /// x (GPU milliseconds or triangles).
    pub x: f64,
    /// y (error).
    pub y: f64,
    /// Marker shape.
    pub interpolation: Interpolation,
    /// Colour.
    pub reflection: Reflection,
    /// Label written beside frontier points.
    pub label: String,
    /// On the Pareto frontier (drawn joined and labelled).
    pub frontier: bool,
    /// Rendered with more than one sample per pixel (drawn ringed).
    pub multisampled: bool,
}

/// What a chart shows.
pub struct PlotSpec<'a> {
    /// Title line.
    pub title: &'a str,
    /// x-axis description.
    pub x_label: &'a str,
    /// y-axis description.
    pub y_label: &'a str,
    /// The points.
    pub points: &'a [PlotPoint],
}

fn register_font() -> anyhow::Result<()> {
    static FONT: OnceLock<Result<(), String>> = OnceLock::new();
    FONT.get_or_init(|| {
        let path = FONT_PATHS.iter().find(|p| Path::new(p).is_file()).ok_or_else(|| {
            format!("no chart font found (looked for {}) — install fonts-dejavu-core", FONT_PATHS.join(", "))
        })?;
        let bytes = std::fs::read(path).map_err(|e| format!("cannot read the chart font {path}: {e}"))?;
        plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(bytes.into_boxed_slice()))
            .map_err(|_| format!("{path} is not a usable font"))
    })
    .clone()
    .map_err(anyhow::Error::msg)
}

/// The colour of a reflection model: Lambert grey, then a categorical palette in the models' order.
pub fn colour(r: Reflection) -> RGBColor {
    const PALETTE: [RGBColor; 8] = [
        RGBColor(120, 120, 120),
        RGBColor(31, 119, 180),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(140, 86, 75),
        RGBColor(23, 190, 207),
    ];
    PALETTE[r.value() as usize % PALETTE.len()]
}

/// A chart that can draw itself on any plotters backend.
pub trait Chart {
    /// Draws onto `root`.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
    /// Whether there is anything to draw.
    fn is_empty(&self) -> bool;
}

impl Chart for PlotSpec<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        draw(root, self)
    }
    fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// Writes the chart as `stem.svg` and `stem.png`, each `size` pixels.
pub fn write(chart: &impl Chart, stem: &Path, size: (u32, u32)) -> anyhow::Result<[std::path::PathBuf; 2]> {
    register_font()?;
    if chart.is_empty() {
        bail!("nothing to chart");
    }
    let svg_path = stem.with_extension("svg");
    let png_path = stem.with_extension("png");
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        chart.draw(&root).map_err(|e| anyhow::anyhow!("drawing {}: {e}", svg_path.display()))?;
        root.present().map_err(|e| anyhow::anyhow!("drawing {}: {e}", svg_path.display()))?;
    }
    let mut rgb = vec![0u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        chart.draw(&root).map_err(|e| anyhow::anyhow!("drawing {}: {e}", png_path.display()))?;
        root.present().map_err(|e| anyhow::anyhow!("drawing {}: {e}", png_path.display()))?;
    }
    crate::util::write_atomic(&svg_path, svg.as_bytes())
        .with_context(|| format!("cannot write {}", svg_path.display()))?;
    let pixels = rgb.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect();
    Rgba8Image { width: size.0, height: size.1, pixels }.write_png(&png_path)?;
    Ok([svg_path, png_path])
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() { (1e-3, 1.0) } else { (lo / 1.25, hi * 1.25) }
}

/// A number with three significant digits and no trailing zeros.
pub fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{v:.digits$}");
    if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_string() } else { text }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    spec: &PlotSpec<'_>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (x0, x1) = range(spec.points.iter().map(|p| p.x));
    let (y0, y1) = range(spec.points.iter().map(|p| p.y));
    let mut chart = ChartBuilder::on(root)
        .caption(spec.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?;
    chart
        .configure_mesh()
        .x_desc(spec.x_label)
        .y_desc(spec.y_label)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .x_label_formatter(&|v| short(*v))
        .y_label_formatter(&|v| short(*v))
        .x_max_light_lines(1)
        .y_max_light_lines(1)
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;
    let mut frontier: Vec<&PlotPoint> = spec.points.iter().filter(|p| p.frontier).collect();
    frontier.sort_by(|a, b| a.x.total_cmp(&b.x));
    chart.draw_series(LineSeries::new(frontier.iter().map(|p| (p.x, p.y)), BLACK.stroke_width(2)))?;
    for &interpolation in Interpolation::ALL {
        for &reflection in Reflection::ALL {
            let style = colour(reflection).filled();
            let points = spec
                .points
                .iter()
                .filter(|p| p.interpolation == interpolation && p.reflection == reflection && p.x > 0.0 && p.y > 0.0);
            let series: Vec<(f64, f64)> = points.map(|p| (p.x, p.y)).collect();
            let label = format!("{interpolation}/{reflection}");
            let drawn = match interpolation {
                Interpolation::Flat => chart.draw_series(series.iter().map(|&c| TriangleMarker::new(c, 6, style)))?,
                Interpolation::Gouraud => chart.draw_series(series.iter().map(|&c| Cross::new(c, 5, style)))?,
                Interpolation::Phong => chart.draw_series(series.iter().map(|&c| Circle::new(c, 4, style)))?,
            };
            drawn.label(label).legend(move |(x, y)| match interpolation {
                Interpolation::Flat => TriangleMarker::new((x + 8, y), 6, style).into_dyn(),
                Interpolation::Gouraud => Cross::new((x + 8, y), 5, style).into_dyn(),
                Interpolation::Phong => Circle::new((x + 8, y), 4, style).into_dyn(),
            });
        }
    }
    let rings: Vec<(f64, f64)> =
        spec.points.iter().filter(|p| p.multisampled && p.x > 0.0 && p.y > 0.0).map(|p| (p.x, p.y)).collect();
    if !rings.is_empty() {
        let ring = BLACK.stroke_width(1);
        chart
            .draw_series(rings.iter().map(|&c| Circle::new(c, 9, ring)))?
            .label("ringed: MSAA")
            .legend(move |(x, y)| Circle::new((x + 8, y), 7, ring).into_dyn());
    }
    for p in &frontier {
        chart.draw_series(std::iter::once(Text::new(p.label.clone(), (p.x, p.y), ("sans-serif", 11))))?;
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight, 11)
}

/// Draws the series' legend at `position` in the charts' one style, its text `size` pixels high.
pub fn legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    size: u32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", size))
        .draw()
}
