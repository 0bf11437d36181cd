//! PNG plots of results: one panel per variable over time, stacked, drawn
//! with plotters' bitmap backend.
//!
//! Callers give each series in the unit to show (the variable's display unit, see
//! [`crate::units::display`]), which labels its panel. Tick labels carry as many decimals as
//! the spacing of the ticks needs, without trailing zeros ([`tick_label`]). A curve with more
//! points than the panel has pixel columns is drawn as its envelope: the minimum and maximum
//! of the points in each pixel column ([`envelope`]), filled between — a line through tens of
//! points per pixel would alias into moiré and apparent gaps. Fewer points: the line itself.
//!
//! Text needs a TrueType font, which plotters (feature `ab_glyph`, no system
//! font libraries) reads from a file: `$FMU_PLOT_FONT` when it is set (set
//! and empty: no font), else the first of [`FONT_FILES`] that exists
//! (`DejaVuSans.ttf` comes with Debian's `fonts-dejavu-core`). Without one
//! the plot is drawn without any text — curves, axes and grid only — and the
//! caller is told so.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use crate::Failure;

/// Where fonts are looked for, in order.
pub const FONT_FILES: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
    "/Library/Fonts/Arial.ttf",
    "C:\\Windows\\Fonts\\arial.ttf",
];

/// Curve colours, dark enough to read on white.
pub const COLORS: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
];

/// One curve: its name and unit label it.
pub struct Series<'a> {
    pub name: &'a str,
    pub unit: Option<&'a str>,
    pub values: &'a [f64],
}

/// What the plot came out like.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Text {
    Labelled,
    /// No font was found, so the plot has no text.
    Unlabelled,
}

/// Registers the font as plotters' "sans-serif" once; the file it came from.
pub fn font() -> Option<&'static Path> {
    static FONT: OnceLock<Option<PathBuf>> = OnceLock::new();
    FONT.get_or_init(|| {
        let candidates: Vec<PathBuf> = match std::env::var_os("FMU_PLOT_FONT") {
            Some(chosen) if chosen.is_empty() => Vec::new(),
            Some(chosen) => vec![PathBuf::from(chosen)],
            None => FONT_FILES.iter().map(PathBuf::from).collect(),
        };
        for path in candidates {
            let Ok(bytes) = std::fs::read(&path) else { continue };
            // plotters keeps fonts for the life of the program.
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            if register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                return Some(path);
            }
            log::warn!("{}: not a usable TrueType font", path.display());
        }
        None
    })
    .as_deref()
}

/// Draws `series` over `time` into a PNG file at `path`.
pub fn plot(path: &Path, time: &[f64], series: &[Series]) -> Result<Text, Failure> {
    plot_as(path, &path.display().to_string(), time, series)
}

/// Like [`plot`], naming the file `shown` in messages (when `path` is a temporary file).
pub fn plot_as(path: &Path, shown: &str, time: &[f64], series: &[Series]) -> Result<Text, Failure> {
    let failed = |e: &dyn std::fmt::Display| Failure(format!("{shown}: cannot draw the plot: {e}"));
    let text = font().is_some();
    let panel_height = 220;
    let size = (1000, (panel_height * series.len() as u32).max(300));
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| failed(&e))?;
    let panels = root.split_evenly((series.len().max(1), 1));
    let (t0, t1) = (time.first().copied().unwrap_or(0.0), time.last().copied().unwrap_or(1.0));
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    const X_LABELS: usize = 10;
    const Y_LABELS: usize = 6;
    for (k, (panel, s)) in panels.iter().zip(series).enumerate() {
        let (low, high) = range(s.values);
        let mut builder = ChartBuilder::on(panel);
        builder.margin(12);
        if text {
            let caption = match s.unit {
                Some(unit) => format!("{} [{unit}]", s.name),
                None => s.name.to_owned(),
            };
            builder.caption(caption, ("sans-serif", 18)).x_label_area_size(30).y_label_area_size(80);
        }
        let mut chart = builder.build_cartesian_2d(t0..t1, low..high).map_err(|e| failed(&e))?;
        let x_decimals = decimals(t1 - t0, X_LABELS);
        let y_decimals = decimals(high - low, Y_LABELS);
        let x_label = move |x: &f64| tick_label(*x, x_decimals);
        let y_label = move |y: &f64| tick_label(*y, y_decimals);
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(X_LABELS).y_labels(Y_LABELS);
        if text {
            mesh.x_label_formatter(&x_label).y_label_formatter(&y_label);
            if k + 1 == series.len() {
                mesh.x_desc("time [s]");
            }
        } else {
            // The grid without its numbers.
            mesh.x_label_formatter(&|_| String::new()).y_label_formatter(&|_| String::new());
        }
        mesh.draw().map_err(|e| failed(&e))?;
        chart
            .plotting_area()
            .draw(&Rectangle::new([(t0, low), (t1, high)], BLACK.stroke_width(1)))
            .map_err(|e| failed(&e))?;
        let color = COLORS[k % COLORS.len()];
        let pixels = chart.plotting_area().dim_in_pixel().0.max(1) as usize;
        let points = time.iter().zip(s.values).filter(|(t, v)| t.is_finite() && v.is_finite()).count();
        if points <= pixels {
            let line = time.iter().copied().zip(s.values.iter().copied()).filter(|(t, v)| t.is_finite() && v.is_finite());
            chart.draw_series(LineSeries::new(line, color.stroke_width(2))).map_err(|e| failed(&e))?;
        } else {
            let columns = envelope(time, s.values, t0, t1, pixels);
            let upper = columns.iter().map(|c| (c.time, c.max));
            let lower = columns.iter().rev().map(|c| (c.time, c.min));
            chart.draw_series(std::iter::once(Polygon::new(upper.chain(lower).collect::<Vec<_>>(), color.filled()))).map_err(|e| failed(&e))?;
            for edge in [columns.iter().map(|c| (c.time, c.max)).collect::<Vec<_>>(), columns.iter().map(|c| (c.time, c.min)).collect()] {
                chart.draw_series(LineSeries::new(edge, color.stroke_width(1))).map_err(|e| failed(&e))?;
            }
        }
    }
    root.present().map_err(|e| failed(&e))?;
    Ok(if text { Text::Labelled } else { Text::Unlabelled })
}

/// The points of a curve that fall into one pixel column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column {
    /// The time at the column's centre.
    pub time: f64,
    pub min: f64,
    pub max: f64,
}

/// The min/max envelope of `values` over `time` in `columns` equal columns of `t0..t1`: one
/// entry per column that holds a finite point, in order. A point at `t1` belongs to the last
/// column; points outside `t0..=t1` and non-finite ones are left out.
pub fn envelope(time: &[f64], values: &[f64], t0: f64, t1: f64, columns: usize) -> Vec<Column> {
    let columns = columns.max(1);
    let width = (t1 - t0) / columns as f64;
    let mut bins: Vec<Option<(f64, f64)>> = vec![None; columns];
    for (&t, &v) in time.iter().zip(values) {
        if !(t.is_finite() && v.is_finite()) || t < t0 || t > t1 {
            continue;
        }
        let c = (((t - t0) / width) as usize).min(columns - 1);
        bins[c] = Some(match bins[c] {
            Some((low, high)) => (low.min(v), high.max(v)),
            None => (v, v),
        });
    }
    bins.iter()
        .enumerate()
        .filter_map(|(c, bin)| bin.map(|(min, max)| Column { time: t0 + (c as f64 + 0.5) * width, min, max }))
        .collect()
}

/// Decimals for tick labels `labels` to a `span`: those of the finest tick step plotters can
/// choose (steps of 1, 2 or 5 times a power of ten, at most `labels` over the span), so that
/// neighbouring labels differ.
pub fn decimals(span: f64, labels: usize) -> usize {
    if !(span.is_finite() && span > 0.0) {
        return 0;
    }
    let finest = span / (labels.max(1) as f64) / 5.0;
    (-finest.log10().floor()).clamp(0.0, 12.0) as usize
}

/// A tick value with at most `decimals` decimals, trailing zeros removed: `2`, `2.5`, `-0.25`.
pub fn tick_label(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    let text = if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.') } else { &text };
    if text == "-0" {
        "0".to_owned()
    } else {
        text.to_owned()
    }
}

/// The value range of a curve, widened a little so that it fills the
/// panel without touching its edges, and to a unit when it is flat.
/// The axis range of `values`: their span with 5 % margins (a flat or empty set gets one).
pub fn range(values: &[f64]) -> (f64, f64) {
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let (low, high) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    if low > high {
        return (-1.0, 1.0);
    }
    let span = high - low;
    if span <= f64::EPSILON * low.abs().max(high.abs()) {
        let pad = if low == 0.0 { 1.0 } else { low.abs() * 0.1 };
        return (low - pad, high + pad);
    }
    (low - 0.05 * span, high + 0.05 * span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_envelope_keeps_the_min_and_max_of_each_pixel_column() {
        // A 35 Hz carrier sampled at 1 kHz for 60 s, as the field-work F_d: 60,001 points.
        let time: Vec<f64> = (0..=60_000).map(|k| k as f64 * 1e-3).collect();
        let values: Vec<f64> = time.iter().map(|t| (2.0 * std::f64::consts::PI * 35.0 * t).sin() * (1.0 + 0.1 * t)).collect();
        let columns = 900;
        let envelope = envelope(&time, &values, 0.0, 60.0, columns);
        assert_eq!(envelope.len(), columns, "every column holds points: no gap");
        for (c, column) in envelope.iter().enumerate() {
            // The raw points of this column, chosen independently: by the column's time interval.
            let (a, b) = (c as f64 * 60.0 / columns as f64, (c + 1) as f64 * 60.0 / columns as f64);
            let inside: Vec<f64> = time
                .iter()
                .zip(&values)
                .filter(|(&t, _)| t >= a && (t < b || (c == columns - 1 && t <= b)))
                .map(|(_, &v)| v)
                .collect();
            let min = inside.iter().copied().fold(f64::INFINITY, f64::min);
            let max = inside.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            assert_eq!((column.min, column.max), (min, max), "column {c}");
            assert!((column.time - (a + b) / 2.0).abs() < 1e-9);
        }
    }

    #[test]
    fn the_envelope_skips_empty_columns_and_bad_points() {
        let envelope = envelope(&[0.0, 0.1, 0.9, 1.0, 2.0], &[1.0, f64::NAN, -2.0, 3.0, 9.0], 0.0, 1.0, 4);
        assert_eq!(envelope, [Column { time: 0.125, min: 1.0, max: 1.0 }, Column { time: 0.875, min: -2.0, max: 3.0 }]);
    }

    #[test]
    fn tick_labels_have_the_decimals_their_spacing_needs() {
        assert_eq!(decimals(60.0, 10), 0);
        assert_eq!(decimals(1.2, 6), 2);
        assert_eq!(tick_label(10.0, decimals(60.0, 10)), "10");
        assert_eq!(tick_label(0.5, 2), "0.5");
        assert_eq!(tick_label(0.25, 2), "0.25");
        assert_eq!(tick_label(-0.0001, 2), "0");
        assert_eq!(tick_label(300.0, 0), "300");
        assert_eq!(tick_label(0.1 + 0.2, 2), "0.3");
    }

    #[test]
    fn ranges_cover_the_values_and_open_up_flat_curves() {
        assert_eq!(range(&[0.0, 10.0]), (-0.5, 10.5));
        assert_eq!(range(&[10.0, 10.0]), (9.0, 11.0));
        assert_eq!(range(&[0.0]), (-1.0, 1.0));
        assert_eq!(range(&[]), (-1.0, 1.0));
    }
}
