//! X–Y charts of studies (frequency responses, trade-offs), written as PNG and SVG from one
//! description with plotters' bitmap and SVG backends.
//!
//! A [`Chart`] has a title, axis labels (with units), curves drawn as lines or as dots, and a
//! legend; optionally a secondary x axis on top (the crank speed in rpm under one in rad/s).
//! Text needs a font: the one `fmu_cli::plot::font` finds (Debian's DejaVu Sans, or
//! `$FMU_PLOT_FONT`); without one [`Chart::draw`] fails and says so, since a figure without its
//! axes' numbers and its legend would be misread.

use std::path::Path;

use fmu_cli::plot::{decimals, font, range, tick_label, COLORS};
use plotters::coord::Shift;
use plotters::prelude::*;

/// How a curve is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    Line,
    /// Small dots, for a cloud of points (a parameter box's designs).
    Dots,
    /// A large marker, for a few designs to point out.
    Marker,
}

/// One labelled curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub label: String,
    pub style: Style,
    pub points: Vec<(f64, f64)>,
}

/// A linear map from the bottom axis's values to the top axis's (rad/s to rpm, say).
pub type AxisMap = fn(f64) -> f64;

/// A chart to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub curves: Vec<Curve>,
    /// A secondary x axis on top: its label and the map from the bottom axis to it.
    pub top_axis: Option<(String, AxisMap)>,
    /// A line of text under the title (a sign convention, the fixed parameters).
    pub note: Option<String>,
}

const X_LABELS: usize = 10;
const Y_LABELS: usize = 8;

impl Chart {
    /// Writes the chart to `png` and to `svg`.
    pub fn draw(&self, png: &Path, svg: &Path) -> Result<(), String> {
        if font().is_none() {
            return Err("no font for the figures' text: install fonts-dejavu-core or set FMU_PLOT_FONT to a .ttf file".into());
        }
        let size = (1000, 640);
        self.draw_on(BitMapBackend::new(png, size).into_drawing_area()).map_err(|e| format!("{}: {e}", png.display()))?;
        self.draw_on(SVGBackend::new(svg, size).into_drawing_area()).map_err(|e| format!("{}: {e}", svg.display()))
    }

    fn draw_on<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String> {
        let failed = |e: &dyn std::fmt::Display| e.to_string();
        root.fill(&WHITE).map_err(|e| failed(&e))?;
        let root = match &self.note {
            Some(note) => {
                let (top, rest) = root.split_vertically(58);
                top.titled(&self.title, ("sans-serif", 22)).map_err(|e| failed(&e))?
                    .draw_text(note, &("sans-serif", 15).into_text_style(&top), (12, 4)).map_err(|e| failed(&e))?;
                rest
            }
            None => root.titled(&self.title, ("sans-serif", 22)).map_err(|e| failed(&e))?,
        };
        let xs: Vec<f64> = self.curves.iter().flat_map(|c| c.points.iter().map(|p| p.0)).collect();
        let ys: Vec<f64> = self.curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)).collect();
        let (x0, x1) = span(&xs);
        let (y0, y1) = range(&ys);
        let mut builder = ChartBuilder::on(&root);
        builder.margin(14).x_label_area_size(48).y_label_area_size(80);
        if self.top_axis.is_some() {
            // Room for the top scale, drawn by hand below.
            builder.margin_top(58);
        }
        let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(|e| failed(&e))?;
        let (xd, yd) = (decimals(x1 - x0, X_LABELS), decimals(y1 - y0, Y_LABELS));
        let x_label = move |x: &f64| tick_label(*x, xd);
        let y_label = move |y: &f64| tick_label(*y, yd);
        chart
            .configure_mesh()
            .x_labels(X_LABELS)
            .y_labels(Y_LABELS)
            .x_label_formatter(&x_label)
            .y_label_formatter(&y_label)
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .axis_desc_style(("sans-serif", 17))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| failed(&e))?;
        if let Some((label, map)) = &self.top_axis {
            // A second scale along the top edge (plotters' secondary axes would repeat the
            // bottom one's labels there): ticks at round values of `map`, which is linear.
            let (t0, t1) = (map(x0), map(x1));
            let step = tick_step((t1 - t0).abs(), X_LABELS);
            let td = decimals((t1 - t0).abs(), X_LABELS);
            let style = ("sans-serif", 14).into_font();
            let mut t = (t0.min(t1) / step).ceil() * step;
            while t <= t0.max(t1) {
                let x = x0 + (t - t0) / (t1 - t0) * (x1 - x0);
                let text = tick_label(t, td);
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at((x, y1))
                            + PathElement::new(vec![(0, 0), (0, -5)], BLACK)
                            + Text::new(text, (-12, -22), style.clone()),
                    ))
                    .map_err(|e| failed(&e))?;
                t += step;
            }
            chart
                .draw_series(std::iter::once(EmptyElement::at((x0 + 0.42 * (x1 - x0), y1)) + Text::new(label.clone(), (0, -44), ("sans-serif", 17).into_font())))
                .map_err(|e| failed(&e))?;
        }
        for (k, curve) in self.curves.iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            let points = curve.points.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite());
            let series = match curve.style {
                Style::Line => chart.draw_series(LineSeries::new(points, color.stroke_width(2))),
                Style::Dots => chart.draw_series(points.map(|p| Circle::new(p, 2, color.mix(0.5).filled()))),
                Style::Marker => chart.draw_series(points.map(|p| TriangleMarker::new(p, 9, color.filled()))),
            }
            .map_err(|e| failed(&e))?;
            let style = curve.style;
            series.label(curve.label.as_str()).legend(move |(x, y)| match style {
                Style::Line => PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)).into_dyn(),
                Style::Dots => Circle::new((x + 10, y), 3, color.filled()).into_dyn(),
                Style::Marker => TriangleMarker::new((x + 10, y), 7, color.filled()).into_dyn(),
            });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(|e| failed(&e))?;
        root.present().map_err(|e| failed(&e))
    }
}

/// The step of round ticks (1, 2 or 5 times a power of ten) giving at most `labels` over `span`.
fn tick_step(span: f64, labels: usize) -> f64 {
    let raw = span / labels.max(1) as f64;
    let power = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * power).find(|&s| s >= raw).unwrap_or(10.0 * power)
}

/// The exact span of `values` (an x axis ends where the data end), or a unit span.
fn span(values: &[f64]) -> (f64, f64) {
    let (lo, hi) = values.iter().filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
    if lo < hi { (lo, hi) } else if lo.is_finite() { (lo - 1.0, lo + 1.0) } else { (0.0, 1.0) }
}
