//! Validation plots: the error against time for each configuration with the held-out frames
//! marked, and a bar chart of the paper's four helical-axis differences per configuration.

use kinspline_validate::{Comparison, Summary};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::palette::colour_of;
use crate::{draw_err, legend, padded, panel, titled, Figure, PlotError, LABEL_SIZE};

/// Error against time, one line per configuration.
pub struct ErrorFigure {
    /// Title.
    pub title: String,
    /// Length unit of the translation error.
    pub unit: String,
    /// The comparisons (their `per_frame` errors).
    pub results: Vec<Comparison>,
}

impl Figure for ErrorFigure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        if self.results.iter().all(|c| c.per_frame.is_empty()) {
            return Err(PlotError::Empty("no held-out frames"));
        }
        let body = titled(area, &self.title)?;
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
            let mut chart = panel(area, caption, xr.clone(), yr, "time (s)", ylab)?;
            for c in &self.results {
                let colour = colour_of(&c.name);
                chart
                    .draw_series(LineSeries::new(c.per_frame.iter().map(|p| (p.0, get(p))), colour.stroke_width(1)))
                    .map_err(draw_err)?
                    .label(c.name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
                // The held-out frames themselves.
                chart
                    .draw_series(c.per_frame.iter().map(|p| Circle::new((p.0, get(p)), 2, colour.filled())))
                    .map_err(draw_err)?;
            }
            legend(&mut chart, SeriesLabelPosition::UpperRight, LABEL_SIZE - 3)?;
        }
        Ok(())
    }
}

/// The paper's four helical-axis differences per configuration, as bars of the RMS difference
/// (`sqrt(mean² + SD²)`, so a signed difference with zero mean still shows its spread).
pub struct HamBarsFigure {
    /// Title.
    pub title: String,
    /// Length unit.
    pub unit: String,
    /// The comparisons.
    pub results: Vec<Comparison>,
}

fn rms(s: &Summary) -> f64 {
    if s.n == 0 {
        0.0
    } else {
        (s.mean * s.mean + s.sd * s.sd).sqrt()
    }
}

impl Figure for HamBarsFigure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        if self.results.is_empty() {
            return Err(PlotError::Empty("no configurations"));
        }
        let body = titled(area, &self.title)?;
        let panels = body.split_evenly((2, 2));
        type Get = fn(&Comparison) -> &Summary;
        let u = &self.unit;
        let measures: [(String, Get); 4] = [
            ("Δφ (°)".into(), |c| &c.phi_deg),
            (format!("Δt_ham ({u})"), |c| &c.t_ham),
            ("axis orientation (°)".into(), |c| &c.axis_orientation_deg),
            (format!("axis location ({u})"), |c| &c.axis_location),
        ];
        let n = self.results.len();
        for (panel, (label, get)) in panels.iter().zip(measures.iter()) {
            // Bars fill the lower 55 % of the panel, the legend the space above them.
            let top = self.results.iter().map(|c| rms(get(c))).fold(0.0, f64::max).max(1e-12) / 0.55;
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("RMS {label}"), ("sans-serif", LABEL_SIZE + 1))
                .margin(8)
                .x_label_area_size(30)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..n as f64, 0.0..top)
                .map_err(draw_err)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(0)
                .y_desc(label.as_str())
                .label_style(("sans-serif", LABEL_SIZE - 2))
                .axis_desc_style(("sans-serif", LABEL_SIZE))
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(draw_err)?;
            for (i, c) in self.results.iter().enumerate() {
                let colour = colour_of(&c.name);
                chart
                    .draw_series([Rectangle::new(
                        [(i as f64 + 0.15, 0.0), (i as f64 + 0.85, rms(get(c)))],
                        colour.filled(),
                    )])
                    .map_err(draw_err)?
                    .label(c.name.as_str())
                    .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], colour.filled()));
            }
            legend(&mut chart, SeriesLabelPosition::UpperRight, LABEL_SIZE - 4)?;
        }
        Ok(())
    }
}
