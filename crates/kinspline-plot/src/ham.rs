//! The helical-axis curves: φ, t_ham, the axis direction n and the axis location Q_L against
//! the parameter; keys as dots, the interpolated curve as a line, the gold standard dashed.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::data::HamPoint;
use crate::palette::{colour_of, XYZ};
use crate::{draw_err, every_note, legend_strip, padded, panel, titled, Entry, Figure, PlotError, Scale, Swatch};

/// The figure.
pub struct HamFigure {
    /// Title (the input file's stem and the configuration, or the user's).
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
    /// Mark every n-th key (1: all; see [`crate::auto_every`]).
    pub every: usize,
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
    fn marked(&self) -> impl Iterator<Item = &HamPoint> {
        self.keys.iter().step_by(self.every.max(1))
    }

    #[allow(clippy::too_many_arguments)]
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        sc: Scale,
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
        let mut chart = panel(area, sc, caption, xr, yr, &self.parameter, y_label, false)?;
        let single = components.len() == 1;
        for &(get, colour, _) in components {
            let line_colour = if single { colour_of(&self.configuration) } else { colour };
            for run in runs(&self.curve, !location) {
                chart
                    .draw_series(LineSeries::new(run.iter().map(|p| (p.t, get(p))), sc.line(line_colour, 2.0)))
                    .map_err(draw_err)?;
            }
            if let Some(gold) = &self.gold {
                for run in runs(gold, !location) {
                    chart
                        .draw_series(DashedLineSeries::new(
                            run.iter().map(|p| (p.t, get(p))),
                            sc.upx(6.0),
                            sc.upx(4.0),
                            sc.line(colour_of("gold"), 1.0),
                        ))
                        .map_err(draw_err)?;
                }
            }
            let keys: Vec<&HamPoint> = self.marked().filter(|p| !location || p.conditioned).collect();
            chart
                .draw_series(keys.iter().map(|p| Circle::new((p.t, get(p)), sc.upx(4.0), line_colour.filled())))
                .map_err(draw_err)?;
        }
        Ok(())
    }

    fn legend(&self) -> Vec<Entry> {
        let c = colour_of(&self.configuration).to_rgba();
        let mut v = vec![Entry::new(Swatch::Line(c, 2.0), format!("interpolated ({})", self.configuration))];
        if self.gold.is_some() {
            v.push(Entry::new(Swatch::Dashed(colour_of("gold").to_rgba(), 1.5), "gold standard (dashed)"));
        }
        v.push(Entry::new(Swatch::Dot(c, 4.0), format!("keys{}", every_note(self.every))));
        for (k, name) in ["x", "y", "z"].iter().enumerate() {
            v.push(Entry::new(Swatch::Line(XYZ[k].to_rgba(), 2.0), format!("{name} component (n, Q_L)")));
        }
        v
    }
}

impl Figure for HamFigure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, sc: Scale) -> Result<(), PlotError> {
        if self.keys.is_empty() {
            return Err(PlotError::Empty("no keys"));
        }
        let body = legend_strip(&titled(area, sc, &self.title)?, sc, &self.legend())?;
        let panels = body.split_evenly((2, 2));
        let u = &self.unit;
        self.panel(&panels[0], sc, "rotation angle φ", "φ (°)", &[(|p| p.phi_deg, XYZ[0], "φ")], false)?;
        self.panel(
            &panels[1],
            sc,
            "translation along the axis t_ham",
            &format!("t_ham ({u})"),
            &[(|p| p.t_ham, XYZ[0], "t_ham")],
            false,
        )?;
        self.panel(
            &panels[2],
            sc,
            "axis direction n",
            "n (unit vector)",
            &[(|p| p.n.x, XYZ[0], "x"), (|p| p.n.y, XYZ[1], "y"), (|p| p.n.z, XYZ[2], "z")],
            false,
        )?;
        self.panel(
            &panels[3],
            sc,
            "axis location Q_L (where |φ| ≥ threshold)",
            &format!("Q_L ({u})"),
            &[(|p| p.ql.x, XYZ[0], "x"), (|p| p.ql.y, XYZ[1], "y"), (|p| p.ql.z, XYZ[2], "z")],
            true,
        )?;
        Ok(())
    }
}
