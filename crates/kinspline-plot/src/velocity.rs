//! Angular velocity components and magnitude against the parameter, knots marked, so that
//! continuity (or its absence) can be seen.

use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::palette::{colour_of, XYZ};
use crate::{draw_err, every_note, legend_strip, padded, panel, titled, Entry, Figure, PlotError, Scale, Swatch};

/// The figure.
pub struct VelocityFigure {
    /// Title (the input file's stem and the configuration, or the user's).
    pub title: String,
    /// Parameter axis label.
    pub parameter: String,
    /// Unit of the angular velocity, e.g. `rad/s`.
    pub unit: String,
    /// Configuration name (its colour for the magnitude).
    pub configuration: String,
    /// (parameter, space-frame angular velocity).
    pub samples: Vec<(f64, Vector3<f64>)>,
    /// Knot parameters.
    pub knots: Vec<f64>,
    /// Mark every n-th knot (1: all; see [`crate::auto_every`]).
    pub every: usize,
}

/// Colour of the knot lines.
const KNOT: RGBAColor = RGBAColor(0, 0, 0, 0.3);

impl Figure for VelocityFigure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, sc: Scale) -> Result<(), PlotError> {
        if self.samples.is_empty() {
            return Err(PlotError::Empty("no samples"));
        }
        let magnitude = colour_of(&self.configuration);
        let legend = [
            Entry::new(Swatch::Tick(KNOT), format!("knots{}", every_note(self.every))),
            Entry::new(Swatch::Line(XYZ[0].to_rgba(), 2.0), "ωx"),
            Entry::new(Swatch::Line(XYZ[1].to_rgba(), 2.0), "ωy"),
            Entry::new(Swatch::Line(XYZ[2].to_rgba(), 2.0), "ωz"),
            Entry::new(Swatch::Line(magnitude.to_rgba(), 2.0), format!("|ω| ({})", self.configuration)),
        ];
        let body = legend_strip(&titled(area, sc, &self.title)?, sc, &legend)?;
        let panels = body.split_evenly((2, 1));
        let xr = padded(self.samples.iter().map(|s| s.0));
        type Get = fn(&Vector3<f64>) -> f64;
        type Component = (Get, RGBColor);
        let sets: [(&str, Vec<Component>); 2] = [
            (
                "angular velocity components (global frame)",
                vec![(|w| w.x, XYZ[0]), (|w| w.y, XYZ[1]), (|w| w.z, XYZ[2])],
            ),
            ("angular speed |ω|", vec![(|w| w.norm(), magnitude)]),
        ];
        for (area, (caption, comps)) in panels.iter().zip(sets.iter()) {
            let yr = padded(self.samples.iter().flat_map(|s| comps.iter().map(move |c| (c.0)(&s.1))));
            let mut chart = panel(
                area,
                sc,
                caption,
                xr.clone(),
                yr.clone(),
                &self.parameter,
                &format!("ω ({})", self.unit),
                false,
            )?;
            chart
                .draw_series(
                    self.knots
                        .iter()
                        .step_by(self.every.max(1))
                        .map(|&k| PathElement::new(vec![(k, yr.start), (k, yr.end)], sc.line(KNOT, 1.0))),
                )
                .map_err(draw_err)?;
            for &(get, colour) in comps {
                chart
                    .draw_series(LineSeries::new(self.samples.iter().map(|s| (s.0, get(&s.1))), sc.line(colour, 2.0)))
                    .map_err(draw_err)?;
            }
        }
        Ok(())
    }
}
