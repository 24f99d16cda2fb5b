//! Angular velocity components and magnitude against the parameter, knots marked, so that
//! continuity (or its absence) can be seen.

use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::palette::{colour_of, XYZ};
use crate::{draw_err, legend, padded, panel, titled, Figure, PlotError, LABEL_SIZE};

/// The figure.
pub struct VelocityFigure {
    /// Title (input file and configuration).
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
}

impl Figure for VelocityFigure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        if self.samples.is_empty() {
            return Err(PlotError::Empty("no samples"));
        }
        let body = titled(area, &self.title)?;
        let panels = body.split_evenly((2, 1));
        let xr = padded(self.samples.iter().map(|s| s.0));
        type Get = fn(&Vector3<f64>) -> f64;
        type Component<'a> = (Get, RGBColor, &'a str);
        let sets: [(&str, Vec<Component>); 2] = [
            (
                "angular velocity components (global frame)",
                vec![(|w| w.x, XYZ[0], "ωx"), (|w| w.y, XYZ[1], "ωy"), (|w| w.z, XYZ[2], "ωz")],
            ),
            ("angular speed |ω|", vec![(|w| w.norm(), colour_of(&self.configuration), "|ω|")]),
        ];
        for (area, (caption, comps)) in panels.iter().zip(sets.iter()) {
            let yr = padded(self.samples.iter().flat_map(|s| comps.iter().map(move |c| (c.0)(&s.1))));
            let mut chart =
                panel(area, caption, xr.clone(), yr.clone(), &self.parameter, &format!("ω ({})", self.unit))?;
            chart
                .draw_series(
                    self.knots.iter().map(|&k| PathElement::new(vec![(k, yr.start), (k, yr.end)], BLACK.mix(0.25))),
                )
                .map_err(draw_err)?
                .label("knots")
                .legend(|(x, y)| PathElement::new(vec![(x, y - 6), (x, y + 6)], BLACK.mix(0.4)));
            for &(get, colour, name) in comps {
                chart
                    .draw_series(LineSeries::new(self.samples.iter().map(|s| (s.0, get(&s.1))), colour.stroke_width(2)))
                    .map_err(draw_err)?
                    .label(name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
            }
            legend(&mut chart, SeriesLabelPosition::UpperRight, LABEL_SIZE - 3)?;
        }
        Ok(())
    }
}
