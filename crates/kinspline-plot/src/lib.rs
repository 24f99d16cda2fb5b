//! Figures for kinspline, as SVG or PNG, with no browser or Python: the helical-axis curves, a
//! Fig. 2-style view of the body's path (as in Coburn & Crisco's Fig. 2: key positions in
//! colour, interpolated positions in grey), angular velocities with the knots marked, and the
//! validation plots. Drawn with `plotters`; text uses a TrueType font found on the machine
//! ([`font`]).
//!
//! Every figure is a value implementing [`Figure`]; [`render`] turns it into file bytes. The
//! same configuration has the same colour in every figure ([`palette::colour_of`]).
//!
//! Figures are laid out for their [`Figure::reference_size`] and scaled as a whole to the
//! requested size (text, lines and margins alike, [`text_scale`]), so a figure twice as large
//! is the same figure with twice the resolution. SVG keeps sub-pixel coordinates ([`svg`]);
//! PNG is drawn supersampled and averaged down, so its lines and text are antialiased.

#![warn(missing_docs)]

pub mod data;
pub mod font;
pub mod ham;
pub mod palette;
pub mod path;
pub mod svg;
pub mod validation;
pub mod velocity;

use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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
    /// Text too large for the figure ([`text_fits`]).
    #[error("{0}")]
    TooSmall(String),
}

pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// Backend pixels per layout pixel: the figures are laid out in the pixels of their reference
/// size and drawn on a canvas that is larger by the text scale and by the backend's
/// subdivision (SVG) or supersampling (PNG).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale(pub f64);

impl Scale {
    /// A length in backend pixels.
    pub(crate) fn px(&self, v: f64) -> i32 {
        (v * self.0).round() as i32
    }
    /// A width or radius in backend pixels (at least one).
    pub(crate) fn upx(&self, v: f64) -> u32 {
        ((v * self.0).round() as u32).max(1)
    }
    /// A font size in backend pixels.
    pub(crate) fn font(&self, v: f64) -> f64 {
        v * self.0
    }
    /// A text style of the figures' family.
    pub(crate) fn text(&self, v: f64) -> TextStyle<'static> {
        TextStyle::from(("sans-serif", self.font(v)).into_font())
    }
    /// A solid line of `width` layout pixels.
    pub(crate) fn line(&self, colour: impl Color, width: f64) -> ShapeStyle {
        ShapeStyle { color: colour.to_rgba(), filled: false, stroke_width: self.upx(width) }
    }
}

/// A figure that can draw itself on any backend.
pub trait Figure {
    /// Draws on `area` (already filled white), every layout length multiplied by `scale`.
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, scale: Scale) -> Result<(), PlotError>;
    /// The size (pixels) the layout is designed for: at this size text has its nominal size.
    fn reference_size(&self) -> (u32, u32) {
        (1200, 900)
    }
}

/// The resolution the layout's text sizes are given for (CSS pixels): at the reference size
/// labels are 15 px, 11¼ pt at 96 dpi.
pub const REFERENCE_DPI: f64 = 96.0;

/// How much larger than at the reference size text, lines and margins are drawn: with `dpi`,
/// `dpi / 96` (text keeps its size in points); without, the figure's size over the reference
/// size (the smaller ratio of width and height), so the figure looks the same at any size.
pub fn text_scale(reference: (u32, u32), size: (u32, u32), dpi: Option<f64>) -> f64 {
    match dpi {
        Some(d) => d / REFERENCE_DPI,
        None => (size.0 as f64 / reference.0 as f64).min(size.1 as f64 / reference.1 as f64),
    }
}

/// Text (with lines and margins) may be at most this much larger, relative to the figure, than
/// at the reference size: at 1.6× the panels still hold their labels and data; beyond, the label
/// areas crowd the data out (a 1200×900 figure at 300 dpi is 4 × 3 in with 11¼ pt text).
pub const MAX_TEXT_GROWTH: f64 = 1.6;

/// Whether text at `dpi` fits a figure of `size` ([`MAX_TEXT_GROWTH`]); the error names the
/// smallest size (same aspect) that holds it.
pub fn text_fits(reference: (u32, u32), size: (u32, u32), dpi: Option<f64>) -> Result<(), String> {
    let fit = text_scale(reference, size, None);
    let s = text_scale(reference, size, dpi);
    if s <= MAX_TEXT_GROWTH * fit * (1.0 + 1e-9) {
        return Ok(());
    }
    let f = s / (MAX_TEXT_GROWTH * fit);
    let d = dpi.unwrap_or(REFERENCE_DPI);
    Err(format!(
        "--dpi {d} makes a {}x{} figure {} × {} in, too small for its text (11¼ pt labels): use at least --size {}x{} at {d} dpi, or leave out --dpi (the text then scales with the figure)",
        size.0,
        size.1,
        inches(size.0, d).trim_end_matches("in"),
        inches(size.1, d).trim_end_matches("in"),
        (size.0 as f64 * f - 1e-6).ceil(),
        (size.1 as f64 * f - 1e-6).ceil()
    ))
}

/// The largest supersampled PNG canvas (bytes): PNGs are drawn 4× (or less, to stay under this)
/// and averaged down.
const MAX_SUPERSAMPLED_BYTES: u64 = 128 << 20;

/// The supersampling factor of a PNG of `size` pixels: 4, or less for large pictures.
pub fn supersampling(size: (u32, u32)) -> u32 {
    let pixels = size.0 as u64 * size.1 as u64 * 3;
    (1..=4u32).rev().find(|k| pixels * (*k as u64).pow(2) <= MAX_SUPERSAMPLED_BYTES).unwrap_or(1)
}

/// Renders a figure to the bytes of an SVG or PNG file of `size` pixels. `dpi`, when given, is
/// recorded in the file (the PNG's pHYs chunk, the SVG's width and height in inches) and sets
/// the text size in points ([`text_scale`]).
pub fn render(figure: &impl Figure, format: Format, size: (u32, u32), dpi: Option<f64>) -> Result<Vec<u8>, PlotError> {
    font::ensure_registered()?;
    text_fits(figure.reference_size(), size, dpi).map_err(PlotError::TooSmall)?;
    let s = text_scale(figure.reference_size(), size, dpi);
    match format {
        Format::Svg => {
            let mut out = String::new();
            {
                let physical = dpi.map(|d| (inches(size.0, d), inches(size.1, d)));
                let root = svg::FineSvg::new(&mut out, size, physical).into_drawing_area();
                root.fill(&WHITE).map_err(draw_err)?;
                figure.draw(&root, Scale(s * svg::SUBDIVISION as f64))?;
                root.present().map_err(draw_err)?;
            }
            Ok(out.into_bytes())
        }
        Format::Png => {
            let k = supersampling(size);
            let big = (size.0 * k, size.1 * k);
            let mut rgb = vec![0u8; big.0 as usize * big.1 as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, big).into_drawing_area();
                root.fill(&WHITE).map_err(draw_err)?;
                figure.draw(&root, Scale(s * k as f64))?;
                root.present().map_err(draw_err)?;
            }
            let rgb = downsample(&rgb, big, k);
            let mut out = Vec::new();
            {
                let mut enc = png::Encoder::new(&mut out, size.0, size.1);
                enc.set_color(png::ColorType::Rgb);
                enc.set_depth(png::BitDepth::Eight);
                if let Some(d) = dpi {
                    let ppm = (d / 0.0254).round() as u32;
                    enc.set_pixel_dims(Some(png::PixelDimensions { xppu: ppm, yppu: ppm, unit: png::Unit::Meter }));
                }
                let mut w = enc.write_header().map_err(draw_err)?;
                w.write_image_data(&rgb).map_err(draw_err)?;
            }
            Ok(out)
        }
    }
}

fn inches(px: u32, dpi: f64) -> String {
    let s = format!("{:.3}", px as f64 / dpi);
    format!("{}in", s.trim_end_matches('0').trim_end_matches('.'))
}

/// Averages each `k` × `k` block of an RGB canvas into one pixel.
fn downsample(rgb: &[u8], (w, h): (u32, u32), k: u32) -> Vec<u8> {
    if k == 1 {
        return rgb.to_vec();
    }
    let (w, h, k) = (w as usize, h as usize, k as usize);
    let (ow, oh) = (w / k, h / k);
    let mut out = vec![0u8; ow * oh * 3];
    let n = (k * k) as u32;
    for oy in 0..oh {
        for ox in 0..ow {
            let mut sum = [0u32; 3];
            for y in oy * k..(oy + 1) * k {
                let row = &rgb[(y * w + ox * k) * 3..(y * w + (ox + 1) * k) * 3];
                for px in row.chunks_exact(3) {
                    for c in 0..3 {
                        sum[c] += px[c] as u32;
                    }
                }
            }
            for c in 0..3 {
                out[(oy * ow + ox) * 3 + c] = ((sum[c] + n / 2) / n) as u8;
            }
        }
    }
    out
}

/// Font sizes (layout pixels).
pub(crate) mod size {
    /// Figure titles.
    pub const TITLE: f64 = 18.0;
    /// Panel captions.
    pub const CAPTION: f64 = 16.0;
    /// Axis descriptions.
    pub const AXIS: f64 = 15.0;
    /// Tick labels.
    pub const TICK: f64 = 13.0;
    /// Legend entries.
    pub const LEGEND: f64 = 13.0;
    /// Value labels on bars.
    pub const VALUE: f64 = 12.0;
}

/// A panel's chart: f64 axes.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The tick values plotters draws for `range` with at most `n` labels, and the decimals that
/// write their step exactly.
pub fn ticks(range: std::ops::Range<f64>, n: usize) -> (Vec<f64>, usize) {
    let points = RangedCoordf64::from(range).key_points(n);
    let step = points.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
    (points, if step.is_finite() { decimals(step) } else { 0 })
}

/// The fewest decimals (up to 12) that write `step` exactly (to 1e-6 of itself).
fn decimals(step: f64) -> usize {
    (0..=12)
        .find(|&d| {
            let v = step.abs() * 10f64.powi(d as i32);
            (v - v.round()).abs() <= 1e-6 * v.max(1.0)
        })
        .unwrap_or(12)
}

/// A tick label: `decimals` decimals (the same on the whole axis, so no needless `.0` on an
/// integer axis), no `-0`, and a true minus sign.
pub fn tick_label(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let zero = s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.');
    if zero {
        s.trim_start_matches('-').to_string()
    } else if let Some(rest) = s.strip_prefix('-') {
        format!("\u{2212}{rest}")
    } else {
        s
    }
}

/// Tick labels per axis (at most).
const X_TICKS: usize = 8;
const Y_TICKS: usize = 7;

/// A panel with the figures' common layout: caption, margins, label areas, a mesh without
/// minor lines, tick labels by [`tick_label`], and the axis descriptions. With `equal`, the
/// ranges are widened (about their centres) so that one unit has the same length in pixels on
/// both axes.
#[allow(clippy::too_many_arguments)]
pub(crate) fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    s: Scale,
    caption: &str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_desc: &str,
    y_desc: &str,
    equal: bool,
) -> Result<Chart<'a, DB>, PlotError> {
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(caption, s.text(size::CAPTION))
        .margin(s.px(8.0))
        .x_label_area_size(s.px(40.0))
        .y_label_area_size(s.px(72.0));
    let (x, y) = if equal {
        // The plotting area's size does not depend on the ranges: measure it on a probe chart
        // with the same layout and an invisible caption.
        let chart = ChartBuilder::on(area)
            .caption(caption, s.text(size::CAPTION).color(&TRANSPARENT))
            .margin(s.px(8.0))
            .x_label_area_size(s.px(40.0))
            .y_label_area_size(s.px(72.0))
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(draw_err)?;
        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        equal_ranges(x, y, pw as f64, ph as f64)
    } else {
        (x, y)
    };
    let mut chart = builder.build_cartesian_2d(x.clone(), y.clone()).map_err(draw_err)?;
    let (_, xd) = ticks(x, X_TICKS);
    let (_, yd) = ticks(y, Y_TICKS);
    let xf = move |v: &f64| tick_label(*v, xd);
    let yf = move |v: &f64| tick_label(*v, yd);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(X_TICKS)
        .y_labels(Y_TICKS)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf);
    house_style(&mut mesh, s).draw().map_err(draw_err)?;
    Ok(chart)
}

/// The figures' axes and grid: tick and axis-label text at their sizes, 5 px tick marks, a black
/// axis line, a faint major grid and no minor one.
pub(crate) fn house_style<'m, 'a, 'b, X: Ranged, Y: Ranged, DB: DrawingBackend>(
    mesh: &'m mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>,
    s: Scale,
) -> &'m mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB> {
    mesh.label_style(s.text(size::TICK))
        .axis_desc_style(s.text(size::AXIS))
        .set_all_tick_mark_size(s.px(5.0))
        .axis_style(s.line(BLACK, 1.0))
        .bold_line_style(s.line(BLACK.mix(0.12), 1.0))
        .light_line_style(TRANSPARENT)
}

/// Widens `x` or `y` about its centre so that both have `pw / ph` units per pixel alike.
pub fn equal_ranges(
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    pw: f64,
    ph: f64,
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let (sx, sy) = (x.end - x.start, y.end - y.start);
    let per_px = (sx / pw.max(1.0)).max(sy / ph.max(1.0));
    let (cx, cy) = (0.5 * (x.start + x.end), 0.5 * (y.start + y.end));
    let (hx, hy) = (0.5 * per_px * pw, 0.5 * per_px * ph);
    ((cx - hx)..(cx + hx), (cy - hy)..(cy + hy))
}

/// How a legend entry is drawn.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Swatch {
    /// A line of this colour and width (layout pixels).
    Line(RGBAColor, f64),
    /// A dashed line.
    Dashed(RGBAColor, f64),
    /// A dot of this radius.
    Dot(RGBAColor, f64),
    /// A filled square.
    Block(RGBAColor),
    /// A short vertical line (a knot).
    Tick(RGBAColor),
}

/// One legend entry.
pub(crate) struct Entry {
    pub swatch: Swatch,
    pub label: String,
}

impl Entry {
    pub(crate) fn new(swatch: Swatch, label: impl Into<String>) -> Self {
        Entry { swatch, label: label.into() }
    }
}

/// Draws one legend for the whole figure in a strip at the top of `area`, outside every panel
/// (rows of entries, wrapped to the width and centred), and returns the area below it.
pub(crate) fn legend_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: Scale,
    entries: &[Entry],
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    if entries.is_empty() {
        return Ok(area.clone());
    }
    let style = s.text(size::LEGEND);
    let (w, _) = area.dim_in_pixel();
    let (swatch, gap, spacing, row_h) = (s.px(26.0), s.px(6.0), s.px(22.0), s.px(22.0));
    let widths: Vec<i32> = entries
        .iter()
        .map(|e| area.estimate_text_size(&e.label, &style).map(|(tw, _)| swatch + gap + tw as i32))
        .collect::<Result<_, _>>()
        .map_err(draw_err)?;
    let usable = w as i32 - 2 * s.px(12.0);
    let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
    let mut used = 0;
    for (i, &ew) in widths.iter().enumerate() {
        let need = if rows.last().unwrap().is_empty() { ew } else { used + spacing + ew };
        if need > usable && !rows.last().unwrap().is_empty() {
            rows.push(vec![i]);
            used = ew;
        } else {
            rows.last_mut().unwrap().push(i);
            used = need;
        }
    }
    let height = rows.len() as i32 * row_h + s.px(6.0);
    let (strip, rest) = area.split_vertically(height);
    for (r, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|&i| widths[i]).sum::<i32>() + spacing * (row.len() as i32 - 1);
        let mut x = (w as i32 - total) / 2;
        let y = s.px(3.0) + r as i32 * row_h + row_h / 2;
        for &i in row {
            let e = &entries[i];
            let (x0, x1) = (x + s.px(2.0), x + swatch - s.px(2.0));
            match e.swatch {
                Swatch::Line(c, width) => {
                    strip.draw(&PathElement::new(vec![(x0, y), (x1, y)], s.line(c, width))).map_err(draw_err)?
                }
                Swatch::Dashed(c, width) => {
                    let dash = (x1 - x0) / 5;
                    for k in [0, 2, 4] {
                        strip
                            .draw(&PathElement::new(
                                vec![(x0 + k * dash, y), (x0 + (k + 1) * dash, y)],
                                s.line(c, width),
                            ))
                            .map_err(draw_err)?;
                    }
                }
                Swatch::Dot(c, r) => {
                    strip.draw(&Circle::new(((x0 + x1) / 2, y), s.upx(r), c.filled())).map_err(draw_err)?
                }
                Swatch::Block(c) => strip
                    .draw(&Rectangle::new(
                        [((x0 + x1) / 2 - s.px(6.0), y - s.px(6.0)), ((x0 + x1) / 2 + s.px(6.0), y + s.px(6.0))],
                        c.filled(),
                    ))
                    .map_err(draw_err)?,
                Swatch::Tick(c) => strip
                    .draw(&PathElement::new(
                        vec![((x0 + x1) / 2, y - s.px(7.0)), ((x0 + x1) / 2, y + s.px(7.0))],
                        s.line(c, 1.0),
                    ))
                    .map_err(draw_err)?,
            }
            strip
                .draw_text(&e.label, &style.pos(Pos::new(HPos::Left, VPos::Center)), (x + swatch + gap, y))
                .map_err(draw_err)?;
            x += widths[i] + spacing;
        }
    }
    Ok(rest)
}

/// Draws the figure title at the top and returns the area below it.
pub(crate) fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: Scale,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    let style = s.text(size::TITLE);
    let (w, _) = area.dim_in_pixel();
    let (_, h) = area.estimate_text_size(title, &style).map_err(draw_err)?;
    let pad = s.px(7.0);
    area.draw_text(title, &style.pos(Pos::new(HPos::Center, VPos::Top)), (w as i32 / 2, pad)).map_err(draw_err)?;
    Ok(area.split_vertically(h as i32 + 2 * pad).1)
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

/// At most this many keys are marked (key dots, key triads, knot lines) unless told otherwise;
/// more are thinned to every n-th. A panel's time axis is about 500 px at the reference size
/// (and everything scales with the figure), where 60 key dots 8 px wide just stay apart and 60
/// triads whose arms are 8 % of the path stay distinguishable; 700 keys make a solid band of
/// dots, a solid ribbon of triads and a grey wash of knot lines.
pub const MAX_MARKED_KEYS: usize = 60;

/// The stride that marks at most [`MAX_MARKED_KEYS`] of `count` keys.
pub fn auto_every(count: usize) -> usize {
    count.div_ceil(MAX_MARKED_KEYS).max(1)
}

/// `1st`, `2nd`, `3rd`, `4th`, … `11th`, `12th`, `21st`.
pub fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// The legend's note on thinning: `""` for 1, else ` (every 12th)`.
pub fn every_note(every: usize) -> String {
    if every <= 1 {
        String::new()
    } else {
        format!(" (every {})", ordinal(every))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_no_negative_zero_and_no_needless_decimals() {
        assert_eq!(tick_label(-0.0, 1), "0.0");
        assert_eq!(tick_label(-0.00001, 2), "0.00");
        assert_eq!(tick_label(-0.00001, 0), "0");
        assert_eq!(tick_label(-2.0, 0), "\u{2212}2");
        assert_eq!(tick_label(2.5, 1), "2.5");
        // An integer step: no decimals on any label.
        let (t, d) = ticks(-10.3..60.2, 8);
        assert_eq!(d, 0, "{t:?}");
        let labels: Vec<String> = t.iter().map(|&v| tick_label(v, d)).collect();
        assert!(labels.iter().all(|l| !l.contains('.')), "{labels:?}");
        // A step of 0.25 takes two decimals, 0.2 one.
        assert_eq!(decimals(0.25), 2);
        assert_eq!(decimals(0.2), 1);
        assert_eq!(decimals(5.0), 0);
        assert_eq!(decimals(0.001), 3);
        let (t, d) = ticks(-1.05..1.05, 7);
        assert!(t.iter().map(|&v| tick_label(v, d)).all(|l| l != "-0.0" && l != "\u{2212}0.0"), "{t:?}");
    }

    #[test]
    fn equal_ranges_give_equal_pixels_per_unit() {
        let (x, y) = equal_ranges(0.0..10.0, -1.0..1.0, 500.0, 300.0);
        assert!(((x.end - x.start) / 500.0 - (y.end - y.start) / 300.0).abs() < 1e-12);
        assert!(x.start <= 0.0 && x.end >= 10.0 && y.start <= -1.0 && y.end >= 1.0);
    }

    #[test]
    fn text_scales_with_size_or_dpi() {
        assert_eq!(text_scale((1200, 900), (1200, 900), None), 1.0);
        assert_eq!(text_scale((1200, 900), (2400, 1800), None), 2.0);
        assert_eq!(text_scale((1200, 900), (2400, 900), None), 1.0);
        assert_eq!(text_scale((1200, 900), (1200, 900), Some(300.0)), 300.0 / 96.0);
        assert!(text_fits((1200, 900), (1200, 900), Some(150.0)).is_ok());
        assert!(text_fits((1200, 900), (2400, 1800), Some(300.0)).is_ok());
        let e = text_fits((1200, 900), (1200, 900), Some(300.0)).unwrap_err();
        assert!(e.contains("1200x900 figure 4 × 3 in") && e.contains("--size 2344x1758 at 300 dpi"), "{e}");
        assert!(text_fits((1200, 900), (2500, 1875), Some(300.0)).is_ok());
    }

    #[test]
    fn thinning() {
        assert_eq!(auto_every(37), 1);
        assert_eq!(auto_every(60), 1);
        assert_eq!(auto_every(700), 12);
        assert_eq!(every_note(1), "");
        assert_eq!(every_note(2), " (every 2nd)");
        assert_eq!(every_note(12), " (every 12th)");
        assert_eq!(every_note(21), " (every 21st)");
        assert_eq!(every_note(113), " (every 113th)");
    }

    #[test]
    fn supersampling_is_bounded() {
        assert_eq!(supersampling((1200, 900)), 4);
        assert!(supersampling((8000, 8000)) == 1);
        let px = downsample(&[0, 0, 0, 255, 255, 255, 255, 255, 255, 0, 0, 0], (2, 2), 2);
        assert_eq!(px, vec![128, 128, 128]);
    }
}
