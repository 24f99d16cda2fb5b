//! Figures for kinspline, as SVG or PNG, with no browser or Python: the helical-axis curves, a
//! Fig. 2-style view of the body's path (as in Coburn & Crisco's Fig. 2: key positions in
//! colour, interpolated positions in grey), angular velocities with the knots marked, and the
//! validation plots. Drawn with `plotters`; text uses a TrueType font found on the machine
//! ([`font`]).
//!
//! Every figure is a value implementing [`Figure`]; [`render`] turns it into file bytes. The
//! same configuration has the same colour in every figure ([`palette::colour_of`]).

#![warn(missing_docs)]

pub mod data;
pub mod font;
pub mod ham;
pub mod palette;
pub mod path;
pub mod validation;
pub mod velocity;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics.
    Svg,
    /// Portable network graphics (RGB).
    Png,
}

impl Format {
    /// From a file name's extension (`.svg` or `.png`).
    pub fn from_path(p: &std::path::Path) -> Option<Self> {
        match p.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "svg" => Some(Format::Svg),
            "png" => Some(Format::Png),
            _ => None,
        }
    }
}

/// Plotting errors.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// No usable font.
    #[error("{0}")]
    Font(String),
    /// Drawing failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// Nothing to plot.
    #[error("nothing to plot: {0}")]
    Empty(&'static str),
}

pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// A figure that can draw itself on any backend.
pub trait Figure {
    /// Draws on `area` (already filled white).
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// Renders a figure to the bytes of an SVG or PNG file of `size` pixels.
pub fn render(figure: &impl Figure, format: Format, size: (u32, u32)) -> Result<Vec<u8>, PlotError> {
    font::ensure_registered()?;
    match format {
        Format::Svg => {
            let mut s = String::new();
            {
                let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
                root.fill(&WHITE).map_err(draw_err)?;
                figure.draw(&root)?;
                root.present().map_err(draw_err)?;
            }
            Ok(s.into_bytes())
        }
        Format::Png => {
            let mut rgb = vec![0u8; (size.0 * size.1 * 3) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
                root.fill(&WHITE).map_err(draw_err)?;
                figure.draw(&root)?;
                root.present().map_err(draw_err)?;
            }
            let mut out = Vec::new();
            {
                let mut enc = png::Encoder::new(&mut out, size.0, size.1);
                enc.set_color(png::ColorType::Rgb);
                enc.set_depth(png::BitDepth::Eight);
                let mut w = enc.write_header().map_err(draw_err)?;
                w.write_image_data(&rgb).map_err(draw_err)?;
            }
            Ok(out)
        }
    }
}

/// Font size of panel captions and axis labels (pixels), readable at the default sizes.
pub(crate) const LABEL_SIZE: u32 = 15;
/// Font size of figure titles.
pub(crate) const TITLE_SIZE: u32 = 18;

/// A panel's chart: f64 axes.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A panel with the figures' common layout: caption, margins, label areas, and a mesh without
/// minor lines, labelled with the axis descriptions.
pub(crate) fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_desc: &str,
    y_desc: &str,
) -> Result<Chart<'a, DB>, PlotError> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", LABEL_SIZE + 1))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(("sans-serif", LABEL_SIZE - 2))
        .axis_desc_style(("sans-serif", LABEL_SIZE))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(draw_err)?;
    Ok(chart)
}

/// The legend box of a panel.
pub(crate) fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
    font: u32,
) -> Result<(), PlotError> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", font))
        .position(position)
        .draw()
        .map_err(draw_err)
}

/// Draws the figure title at the top and returns the area below it.
pub(crate) fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    area.titled(title, ("sans-serif", TITLE_SIZE)).map_err(draw_err)
}

/// A range padded by 5 % (and never empty).
pub(crate) fn padded(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
    (lo - pad)..(hi + pad)
}
