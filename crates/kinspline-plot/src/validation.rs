//! Validation plots: the error against time for each configuration with the held-out frames
//! marked, and a bar chart of the paper's four helical-axis differences per configuration.

use kinspline_validate::{Comparison, Summary};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::palette::colour_of;
use crate::{
    draw_err, legend_strip, padded, panel, size, tick_label, ticks, titled, Entry, Figure, PlotError, Scale, Swatch,
};

/// Error against time, one line per configuration.
pub struct ErrorFigure {
    /// Title.
    pub title: String,
    /// Length unit of the translation error.
    pub unit: String,
    /// The comparisons (their `per_frame` errors).
    pub results: Vec<Comparison>,
}

/// One legend entry per configuration, in its colour.
fn configurations(results: &[Comparison], swatch: fn(RGBAColor) -> Swatch) -> Vec<Entry> {
    results.iter().map(|c| Entry::new(swatch(colour_of(&c.name).to_rgba()), c.name.as_str())).collect()
}

impl Figure for ErrorFigure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, sc: Scale) -> Result<(), PlotError> {
        if self.results.iter().all(|c| c.per_frame.is_empty()) {
            return Err(PlotError::Empty("no held-out frames"));
        }
        let legend = configurations(&self.results, |c| Swatch::Line(c, 2.0));
        let body = legend_strip(&titled(area, sc, &self.title)?, sc, &legend)?;
        let panels = body.split_evenly((2, 1));
        let xr = padded(self.results.iter().flat_map(|c| c.per_frame.iter().map(|p| p.0)));
        type Get = fn(&(f64, f64, f64)) -> f64;
        let unit = format!("translation error ({})", self.unit);
        let sets: [(&str, &str, Get); 2] = [
            ("rotation error at the held-out frames", "rotation error (°)", |p| p.1),
            ("translation error at the held-out frames", unit.as_str(), |p| p.2),
        ];
        for (area, (caption, ylab, get)) in panels.iter().zip(sets.iter()) {
            let yr = padded(self.results.iter().flat_map(|c| c.per_frame.iter().map(get)).chain([0.0]));
            let mut chart = panel(area, sc, caption, xr.clone(), yr, "time (s)", ylab, false)?;
            for c in &self.results {
                let colour = colour_of(&c.name);
                chart
                    .draw_series(LineSeries::new(c.per_frame.iter().map(|p| (p.0, get(p))), sc.line(colour, 1.0)))
                    .map_err(draw_err)?;
                // The held-out frames themselves.
                chart
                    .draw_series(c.per_frame.iter().map(|p| Circle::new((p.0, get(p)), sc.upx(2.0), colour.filled())))
                    .map_err(draw_err)?;
            }
        }
        Ok(())
    }

    fn reference_size(&self) -> (u32, u32) {
        (1200, 800)
    }
}

/// The paper's four helical-axis differences per configuration, as the result tables report
/// them: a bar of the mean with a whisker of ± one SD, labelled `mean ± SD`.
pub struct HamBarsFigure {
    /// Title.
    pub title: String,
    /// Length unit.
    pub unit: String,
    /// The comparisons.
    pub results: Vec<Comparison>,
}

/// One of the four measures of a comparison.
type Measure = fn(&Comparison) -> &Summary;

/// A bar panel's coordinates: bar index along x, the measure along y.
type BarChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The SD of a summary, zero where undefined (one value).
fn sd(s: &Summary) -> f64 {
    if s.sd.is_finite() {
        s.sd
    } else {
        0.0
    }
}

/// The y range of a bar panel: zero, every mean ± SD, and headroom for the two-line value labels
/// on the side they go (above positive means, below negative ones).
fn bar_range(present: &[&Summary]) -> std::ops::Range<f64> {
    let lo = present.iter().map(|s| s.mean - sd(s)).fold(0.0, f64::min);
    let hi = present.iter().map(|s| s.mean + sd(s)).fold(0.0, f64::max);
    let span = (hi - lo).max(1e-12);
    // Headroom for the two-line value labels beyond the whiskers (about 70 px of a 260 px
    // plotting height).
    let room = 0.37 * span;
    let (down, up) = (present.iter().any(|s| s.mean < 0.0), present.iter().any(|s| s.mean >= 0.0));
    let pad = 0.05 * span;
    let bottom = if down {
        lo - room
    } else if lo < 0.0 {
        lo - pad
    } else {
        0.0
    };
    let top = if up {
        hi + room
    } else if hi > 0.0 {
        hi + pad
    } else {
        pad
    };
    bottom..top
}

/// The axes, mesh and zero line of one measure's panel with `n` bars.
fn bar_panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    sc: Scale,
    label: &str,
    n: usize,
    yr: std::ops::Range<f64>,
) -> Result<BarChart<'a, DB>, PlotError> {
    let mut chart = ChartBuilder::on(area)
        .caption(format!("{label}, mean ± SD"), sc.text(size::CAPTION))
        .margin(sc.px(8.0))
        .x_label_area_size(sc.px(12.0))
        .y_label_area_size(sc.px(72.0))
        .build_cartesian_2d(0.0..n as f64, yr.clone())
        .map_err(draw_err)?;
    let (_, yd) = ticks(yr, 6);
    let yf = move |v: &f64| tick_label(*v, yd);
    let mut mesh = chart.configure_mesh();
    mesh.disable_x_mesh().x_labels(0).y_labels(6).y_label_formatter(&yf).y_desc(label);
    crate::house_style(&mut mesh, sc).draw().map_err(draw_err)?;
    chart.draw_series([PathElement::new(vec![(0.0, 0.0), (n as f64, 0.0)], sc.line(BLACK, 1.0))]).map_err(draw_err)?;
    Ok(chart)
}

/// Bar `i`: the mean in the configuration's colour with a whisker of ± one SD (nothing when the
/// measure has no values), and its value label.
fn draw_bar<DB: DrawingBackend>(
    chart: &mut BarChart<'_, DB>,
    sc: Scale,
    i: usize,
    name: &str,
    s: &Summary,
) -> Result<(), PlotError> {
    let x = i as f64 + 0.5;
    if s.n > 0 {
        let fill = colour_of(name).filled();
        chart
            .draw_series([Rectangle::new([(i as f64 + 0.18, 0.0), (i as f64 + 0.82, s.mean)], fill)])
            .map_err(draw_err)?;
        let (a, b) = (s.mean - sd(s), s.mean + sd(s));
        let whisker = sc.line(BLACK, 1.2);
        chart
            .draw_series([
                PathElement::new(vec![(x, a), (x, b)], whisker),
                PathElement::new(vec![(x - 0.12, a), (x + 0.12, a)], whisker),
                PathElement::new(vec![(x - 0.12, b), (x + 0.12, b)], whisker),
            ])
            .map_err(draw_err)?;
    }
    draw_value_label(chart, sc, x, s)
}

/// The value label beyond the whisker's end, away from zero (at zero, above, for a measure
/// without values).
fn draw_value_label<DB: DrawingBackend>(
    chart: &BarChart<'_, DB>,
    sc: Scale,
    x: f64,
    s: &Summary,
) -> Result<(), PlotError> {
    let (line1, line2) = value_label(s);
    let (end, up) = match s.n {
        0 => (0.0, true),
        _ if s.mean >= 0.0 => (s.mean + sd(s), true),
        _ => (s.mean - sd(s), false),
    };
    let (px, py) = chart.backend_coord(&(x, end));
    let gap = sc.px(4.0);
    let line_h = sc.px(size::VALUE * 1.2);
    let plotting = chart.plotting_area().strip_coord_spec();
    let (bx, by) = plotting.get_base_pixel();
    let (y1, y2, v) =
        if up { (py - gap - line_h, py - gap, VPos::Bottom) } else { (py + gap, py + gap + line_h, VPos::Top) };
    let style = sc.text(size::VALUE).pos(Pos::new(HPos::Center, v));
    plotting.draw_text(&line1, &style, (px - bx, y1 - by)).map_err(draw_err)?;
    if !line2.is_empty() {
        plotting.draw_text(&line2, &style, (px - bx, y2 - by)).map_err(draw_err)?;
    }
    Ok(())
}

/// A value label as the Markdown tables write it: four decimals.
pub fn value_label(s: &Summary) -> (String, String) {
    if s.n == 0 {
        return ("n/a".into(), String::new());
    }
    let sd = if s.sd.is_finite() { s.sd } else { 0.0 };
    (tick_label(s.mean, 4), format!("± {:.4}", sd))
}

impl Figure for HamBarsFigure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, sc: Scale) -> Result<(), PlotError> {
        if self.results.is_empty() {
            return Err(PlotError::Empty("no configurations"));
        }
        let legend = configurations(&self.results, Swatch::Block);
        let body = legend_strip(&titled(area, sc, &self.title)?, sc, &legend)?;
        let panels = body.split_evenly((2, 2));
        let u = &self.unit;
        let measures: [(String, Measure); 4] = [
            ("Δφ (°)".into(), |c| &c.phi_deg),
            (format!("Δt_ham ({u})"), |c| &c.t_ham),
            ("axis orientation (°)".into(), |c| &c.axis_orientation_deg),
            (format!("axis location ({u})"), |c| &c.axis_location),
        ];
        for (panel_area, (label, get)) in panels.iter().zip(measures.iter()) {
            let present: Vec<&Summary> = self.results.iter().map(get).filter(|s| s.n > 0).collect();
            let mut chart = bar_panel(panel_area, sc, label, self.results.len(), bar_range(&present))?;
            for (i, c) in self.results.iter().enumerate() {
                draw_bar(&mut chart, sc, i, &c.name, get(c))?;
            }
        }
        Ok(())
    }

    fn reference_size(&self) -> (u32, u32) {
        (1200, 800)
    }
}
