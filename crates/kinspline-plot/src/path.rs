//! A Fig. 2-style view of the body's path (Coburn & Crisco, Fig. 2: scanned positions in
//! colour, interpolated positions in grey): three orthographic projections and an oblique view;
//! key poses as body-fixed triads (x red, y green, z blue), interpolated poses as grey triads,
//! the path of the body origin, and the helical axes of the keys as line segments.

use nalgebra::{Isometry3, Matrix2x3, Point3, Vector2, Vector3};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::palette::{INTERPOLATED, XYZ};
use crate::{draw_err, every_note, legend_strip, panel, titled, Entry, Figure, PlotError, Scale, Swatch};

/// Colour of the helical-axis segments.
const AXIS_COLOUR: RGBColor = RGBColor(148, 103, 189);

/// The figure.
pub struct PathFigure {
    /// Title (the input file's stem and the configuration, or the user's).
    pub title: String,
    /// Length unit of the axes, e.g. `mm`.
    pub unit: String,
    /// Key poses.
    pub keys: Vec<Isometry3<f64>>,
    /// Draw the triads (and helical axes) of every n-th key (1: all; see [`crate::auto_every`]).
    pub every: usize,
    /// Interpolated poses (drawn in grey).
    pub interpolated: Vec<Isometry3<f64>>,
    /// The body origin along the interpolated curve (densely sampled).
    pub path: Vec<Vector3<f64>>,
    /// Helical axes of the keys, one per key: a point on the axis and its direction, `None`
    /// where the axis is ill-conditioned.
    pub axes: Vec<Option<(Vector3<f64>, Vector3<f64>)>>,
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

type P = (f64, f64);

/// The part of the segment `a`–`b` inside the rectangle `x` × `y` (Liang–Barsky), if any.
pub fn clip(a: P, b: P, x: &std::ops::Range<f64>, y: &std::ops::Range<f64>) -> Option<(P, P)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0 - x.start), (dx, x.end - a.0), (-dy, a.1 - y.start), (dy, y.end - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 < t1).then_some(((a.0 + t0 * dx, a.1 + t0 * dy), (a.0 + t1 * dx, a.1 + t1 * dy)))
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

    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        sc: Scale,
        view: &View,
        arm: f64,
    ) -> Result<(), PlotError> {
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
        // Room for the triads; `panel` then makes the scales equal (one length unit the same
        // number of pixels across and up, so orthogonal triads stay orthogonal).
        let room = 1.5 * arm;
        let u = &self.unit;
        let mut chart = panel(
            area,
            sc,
            view.name,
            (x0 - room)..(x1 + room),
            (y0 - room)..(y1 + room),
            &format!("{} ({u})", view.h),
            &format!("{} ({u})", view.v),
            true,
        )?;
        let every = self.every.max(1);
        // Helical axes of the marked keys, cut at the edges of the view (an axis can lie far
        // from the path).
        let (xr, yr) = (chart.x_range(), chart.y_range());
        chart
            .draw_series(self.axes.iter().step_by(every).flatten().filter_map(|(q, n)| {
                let a = proj(&(q - n * (2.0 * arm)));
                let b = proj(&(q + n * (2.0 * arm)));
                clip(a, b, &xr, &yr).map(|(a, b)| PathElement::new(vec![a, b], sc.line(AXIS_COLOUR, 2.0)))
            }))
            .map_err(draw_err)?;
        // The interpolated path and grey triads.
        chart.draw_series(LineSeries::new(self.path.iter().map(proj), sc.line(INTERPOLATED, 1.0))).map_err(draw_err)?;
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
                        .map(|p| PathElement::new(triad(p, k, 0.6 * arm), sc.line(INTERPOLATED, 1.0))),
                )
                .map_err(draw_err)?;
        }
        for (k, colour) in XYZ.iter().enumerate() {
            chart
                .draw_series(
                    self.keys.iter().step_by(every).map(|p| PathElement::new(triad(p, k, arm), sc.line(*colour, 3.0))),
                )
                .map_err(draw_err)?;
        }
        Ok(())
    }

    fn legend(&self) -> Vec<Entry> {
        let note = every_note(self.every);
        let mut v = vec![
            Entry::new(Swatch::Line(AXIS_COLOUR.to_rgba(), 2.0), format!("helical axes of the keys{note}")),
            Entry::new(Swatch::Line(INTERPOLATED.to_rgba(), 2.0), "interpolated (grey)"),
        ];
        for (k, name) in ["x", "y", "z"].iter().enumerate() {
            v.push(Entry::new(Swatch::Line(XYZ[k].to_rgba(), 3.0), format!("key body {name} axis{note}")));
        }
        v
    }
}

impl Figure for PathFigure {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, sc: Scale) -> Result<(), PlotError> {
        if self.keys.is_empty() {
            return Err(PlotError::Empty("no keys"));
        }
        let arm = self.triad.unwrap_or(0.08 * self.extent());
        let body = legend_strip(&titled(area, sc, &self.title)?, sc, &self.legend())?;
        let panels = body.split_evenly((2, 2));
        for (panel, view) in panels.iter().zip(views().iter()) {
            self.panel(panel, sc, view, arm)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::clip;

    #[test]
    fn segments_are_cut_at_the_view() {
        let (x, y) = (0.0..1.0, 0.0..1.0);
        assert_eq!(clip((0.2, 0.2), (0.8, 0.5), &x, &y), Some(((0.2, 0.2), (0.8, 0.5))));
        assert_eq!(clip((-1.0, 0.5), (2.0, 0.5), &x, &y), Some(((0.0, 0.5), (1.0, 0.5))));
        assert_eq!(clip((2.0, 2.0), (3.0, 5.0), &x, &y), None);
        assert_eq!(clip((-1.0, 2.0), (2.0, 2.0), &x, &y), None);
    }
}
