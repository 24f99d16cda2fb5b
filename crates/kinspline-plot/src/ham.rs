//! The helical-axis curves: φ, t_ham, the axis direction n and the axis location Q_L against
//! the parameter; keys as dots, the interpolated curve as a line, the gold standard dashed.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::data::HamPoint;
use crate::palette::{colour_of, XYZ};
use crate::{draw_err, legend, padded, panel, titled, Figure, PlotError, LABEL_SIZE};

/// The figure.
pub struct HamFigure {
    /// Title (input file and configuration).
    pub title: String,
    /// Parameter axis label, e.g. `time (s)`.
    pub parameter: String,
    /// Length unit for t_ham and Q_L, e.g. `mm`.
    pub unit: String,
    /// Configuration name (its colour).
    pub configuration: String,
    /// Keys.
    pub keys: Vec<HamPoint>,
    /// Interpolated curve.
    pub curve: Vec<HamPoint>,
    /// Gold standard, if any.
    pub gold: Option<Vec<HamPoint>>,
}

type Getter = fn(&HamPoint) -> f64;

/// Runs of consecutive conditioned points (Q_L is not drawn where it is ill-conditioned).
fn runs(points: &[HamPoint], all: bool) -> Vec<Vec<&HamPoint>> {
    let mut out: Vec<Vec<&HamPoint>> = vec![Vec::new()];
    for p in points {
        if all || p.conditioned {
            out.last_mut().unwrap().push(p);
        } else if !out.last().unwrap().is_empty() {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

impl HamFigure {
    #[allow(clippy::too_many_arguments)]
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        caption: &str,
        y_label: &str,
        components: &[(Getter, RGBColor, &str)],
        location: bool,
    ) -> Result<(), PlotError> {
        let all: Vec<&HamPoint> = self.keys.iter().chain(&self.curve).chain(self.gold.iter().flatten()).collect();
        let xr = padded(all.iter().map(|p| p.t));
        let yr = padded(
            all.iter().filter(|p| !location || p.conditioned).flat_map(|p| components.iter().map(move |c| (c.0)(p))),
        );
        let mut chart = panel(area, caption, xr, yr, &self.parameter, y_label)?;
        let single = components.len() == 1;
        for &(get, colour, name) in components {
            let line_colour = if single { colour_of(&self.configuration) } else { colour };
            for (k, run) in runs(&self.curve, !location).into_iter().enumerate() {
                let s = chart
                    .draw_series(LineSeries::new(run.iter().map(|p| (p.t, get(p))), line_colour.stroke_width(2)))
                    .map_err(draw_err)?;
                if k == 0 {
                    let label = if single {
                        format!("interpolated ({})", self.configuration)
                    } else {
                        format!("{name} interpolated")
                    };
                    s.label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], line_colour.stroke_width(2)));
                }
            }
            if let Some(gold) = &self.gold {
                for (k, run) in runs(gold, !location).into_iter().enumerate() {
                    let s = chart
                        .draw_series(DashedLineSeries::new(
                            run.iter().map(|p| (p.t, get(p))),
                            6,
                            4,
                            colour_of("gold").stroke_width(1),
                        ))
                        .map_err(draw_err)?;
                    if k == 0 && (single || name == "x") {
                        s.label("gold standard (dashed)")
                            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour_of("gold")));
                    }
                }
            }
            let keys: Vec<&HamPoint> = self.keys.iter().filter(|p| !location || p.conditioned).collect();
            let s = chart
                .draw_series(keys.iter().map(|p| Circle::new((p.t, get(p)), 4, line_colour.filled())))
                .map_err(draw_err)?;
            if single || name == "x" {
                s.label("keys").legend(move |(x, y)| Circle::new((x + 9, y), 4, line_colour.filled()));
            }
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight, LABEL_SIZE - 3)?;
        Ok(())
    }
}

impl Figure for HamFigure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        if self.keys.is_empty() {
            return Err(PlotError::Empty("no keys"));
        }
        let body = titled(area, &self.title)?;
        let panels = body.split_evenly((2, 2));
        let u = &self.unit;
        self.panel(&panels[0], "rotation angle φ", "φ (°)", &[(|p| p.phi_deg, XYZ[0], "φ")], false)?;
        self.panel(
            &panels[1],
            "translation along the axis t_ham",
            &format!("t_ham ({u})"),
            &[(|p| p.t_ham, XYZ[0], "t_ham")],
            false,
        )?;
        self.panel(
            &panels[2],
            "axis direction n",
            "n (unit vector)",
            &[(|p| p.n.x, XYZ[0], "x"), (|p| p.n.y, XYZ[1], "y"), (|p| p.n.z, XYZ[2], "z")],
            false,
        )?;
        self.panel(
            &panels[3],
            "axis location Q_L (where |φ| ≥ threshold)",
            &format!("Q_L ({u})"),
            &[(|p| p.ql.x, XYZ[0], "x"), (|p| p.ql.y, XYZ[1], "y"), (|p| p.ql.z, XYZ[2], "z")],
            true,
        )?;
        Ok(())
    }
}
