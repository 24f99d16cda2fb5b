//! A Fig. 2-style view of the body's path (Coburn & Crisco, Fig. 2: scanned positions in
//! colour, interpolated positions in grey): three orthographic projections and an oblique view;
//! key poses as body-fixed triads (x red, y green, z blue), interpolated poses as grey triads,
//! the path of the body origin, and the helical axes of the keys as line segments.

use nalgebra::{Isometry3, Matrix2x3, Point3, Vector2, Vector3};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::palette::{INTERPOLATED, XYZ};
use crate::{draw_err, legend, panel, titled, Figure, PlotError, LABEL_SIZE};

/// Colour of the helical-axis segments.
const AXIS_COLOUR: RGBColor = RGBColor(148, 103, 189);

/// The figure.
pub struct PathFigure {
    /// Title (input file and configuration).
    pub title: String,
    /// Length unit of the axes, e.g. `mm`.
    pub unit: String,
    /// Key poses.
    pub keys: Vec<Isometry3<f64>>,
    /// Interpolated poses (drawn in grey).
    pub interpolated: Vec<Isometry3<f64>>,
    /// The body origin along the interpolated curve (densely sampled).
    pub path: Vec<Vector3<f64>>,
    /// Helical axes of the keys: a point on the axis and its direction.
    pub axes: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Length of the triad arms (length units); `None` = 8 % of the path's extent.
    pub triad: Option<f64>,
}

struct View {
    name: &'static str,
    h: &'static str,
    v: &'static str,
    m: Matrix2x3<f64>,
}

fn views() -> [View; 4] {
    let s2 = std::f64::consts::FRAC_1_SQRT_2;
    let s6 = 1.0 / 6f64.sqrt();
    [
        View { name: "top view (x–y)", h: "x", v: "y", m: Matrix2x3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0) },
        View { name: "front view (x–z)", h: "x", v: "z", m: Matrix2x3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0) },
        View { name: "side view (y–z)", h: "y", v: "z", m: Matrix2x3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0) },
        // Isometric: looking along (1, 1, 1) with z up.
        View { name: "oblique view (isometric)", h: "u", v: "w", m: Matrix2x3::new(-s2, s2, 0.0, -s6, -s6, 2.0 * s6) },
    ]
}

impl PathFigure {
    fn extent(&self) -> f64 {
        let pts: Vec<Vector3<f64>> =
            self.path.iter().copied().chain(self.keys.iter().map(|k| k.translation.vector)).collect();
        let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
        for p in &pts {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        (hi - lo).max().max(1e-9)
    }

    fn panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, view: &View, arm: f64) -> Result<(), PlotError> {
        let proj = |p: &Vector3<f64>| -> (f64, f64) {
            let q: Vector2<f64> = view.m * p;
            (q.x, q.y)
        };
        let mut pts: Vec<(f64, f64)> = self.path.iter().map(proj).collect();
        pts.extend(self.keys.iter().map(|k| proj(&k.translation.vector)));
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in &pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        // Equal scales on both axes: the same span, centred, with room for the triads.
        let span = (x1 - x0).max(y1 - y0) * 0.5 + 1.5 * arm;
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let u = &self.unit;
        let mut chart = panel(
            area,
            view.name,
            (cx - span)..(cx + span),
            (cy - span)..(cy + span),
            &format!("{} ({u})", view.h),
            &format!("{} ({u})", view.v),
        )?;
        // Helical axes of the keys.
        let s = chart
            .draw_series(self.axes.iter().map(|(q, n)| {
                let a = proj(&(q - n * (2.0 * arm)));
                let b = proj(&(q + n * (2.0 * arm)));
                PathElement::new(vec![a, b], AXIS_COLOUR.stroke_width(2))
            }))
            .map_err(draw_err)?;
        s.label("helical axes of the keys")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], AXIS_COLOUR.stroke_width(2)));
        // The interpolated path and grey triads.
        chart
            .draw_series(LineSeries::new(self.path.iter().map(proj), INTERPOLATED.stroke_width(1)))
            .map_err(draw_err)?
            .label("interpolated (grey)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], INTERPOLATED.stroke_width(2)));
        let triad = |p: &Isometry3<f64>, k: usize, len: f64| {
            let o = p.translation.vector;
            let e = (p * Point3::from(Vector3::ith(k, len))).coords;
            vec![proj(&o), proj(&e)]
        };
        for k in 0..3 {
            chart
                .draw_series(
                    self.interpolated
                        .iter()
                        .map(|p| PathElement::new(triad(p, k, 0.6 * arm), INTERPOLATED.stroke_width(1))),
                )
                .map_err(draw_err)?;
        }
        for (k, colour) in XYZ.iter().enumerate() {
            let colour = *colour;
            let s = chart
                .draw_series(self.keys.iter().map(|p| PathElement::new(triad(p, k, arm), colour.stroke_width(3))))
                .map_err(draw_err)?;
            s.label(format!("key body {} axis", ["x", "y", "z"][k]))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(3)));
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight, LABEL_SIZE - 3)?;
        Ok(())
    }
}

impl Figure for PathFigure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        if self.keys.is_empty() {
            return Err(PlotError::Empty("no keys"));
        }
        let arm = self.triad.unwrap_or(0.08 * self.extent());
        let body = titled(area, &self.title)?;
        let panels = body.split_evenly((2, 2));
        for (panel, view) in panels.iter().zip(views().iter()) {
            self.panel(panel, view, arm)?;
        }
        Ok(())
    }
}
