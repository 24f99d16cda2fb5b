//! The translation curve, one builder per kind: the body origin's own curve (direct), or the
//! paper's helical curve reconstructed from the interpolated rotation (`crate::helical_curve`).
//! The screw mode's translation is the dual part of its rotation curve.

use std::borrow::Cow;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::plan::Plan;
use super::KinematicSpline;
use crate::helical_curve::{HelicalCurve, Layout};
use crate::hermite::VectorCurve;
use crate::kernels::{Quats, Vecs};
use crate::Error;

/// The helical translation relative to one reference, or the mean of the curves relative to the
/// two end keys ([`crate::HamReference::Ends`]): each evaluation averages its curves' values.
/// Each curve is built in coordinates whose origin is `origin` (added back to its values): the
/// global origin for the paper's single reference (its `Q_L` rule picks the axis point nearest
/// the global origin), the reference's own origin for the two ends, which makes them move with
/// the keys under a change of the global frame.
#[derive(Clone, Debug)]
pub(super) struct Helical(Vec<(HelicalCurve, Vector3<f64>)>);

impl Helical {
    /// The body origin ([`HelicalCurve::value`]).
    #[inline(always)]
    pub fn value(&self, q: &UnitQuaternion<f64>, i: usize, s: f64, u: f64) -> Vector3<f64> {
        let one = |(c, o): &(HelicalCurve, Vector3<f64>)| c.value(q, i, s, u) + o;
        match &self.0[..] {
            [a, b] => (one(a) + one(b)) * 0.5,
            [a, ..] => one(a),
            [] => unreachable!("a helical translation has a curve"),
        }
    }

    /// The body origin and its rate ([`HelicalCurve::value_and_rate`]).
    pub fn value_and_rate(
        &self,
        q: &UnitQuaternion<f64>,
        w: &Vector3<f64>,
        i: usize,
        s: f64,
        u: f64,
        du: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let one = |(c, o): &(HelicalCurve, Vector3<f64>)| {
            let (p, v) = c.value_and_rate(q, w, i, s, u, du);
            (p + o, v)
        };
        match &self.0[..] {
            [a, b] => {
                let ((pa, va), (pb, vb)) = (one(a), one(b));
                ((pa + pb) * 0.5, (va + vb) * 0.5)
            }
            [a, ..] => one(a),
            [] => unreachable!("a helical translation has a curve"),
        }
    }

    /// The body origins at `L` parameters ([`HelicalCurve::value_lanes`]).
    #[inline(always)]
    pub fn value_lanes<const L: usize>(&self, q: &Quats<L>, i: usize, s: &[f64; L], u: &[f64; L]) -> Vecs<L> {
        let weight = 1.0 / self.0.len() as f64;
        let mut d = Vecs { x: [0.0; L], y: [0.0; L], z: [0.0; L] };
        for (c, o) in &self.0 {
            let e = c.value_lanes(q, i, s, u);
            for l in 0..L {
                let (x, y, z) = (e.x[l] + o.x, e.y[l] + o.y, e.z[l] + o.z);
                if self.0.len() == 1 {
                    (d.x[l], d.y[l], d.z[l]) = (x, y, z);
                } else {
                    (d.x[l], d.y[l], d.z[l]) = (d.x[l] + x * weight, d.y[l] + y * weight, d.z[l] + z * weight);
                }
            }
        }
        d
    }
}

/// The translation curve, segment by segment.
#[derive(Clone, Debug)]
pub(super) enum TranslationCurve {
    /// The body origin's Catmull–Rom or C² cubic curve.
    Direct(VectorCurve<3>),
    /// The paper's helical translation.
    Helical(Helical),
    /// Carried by the rotation curve's screw controls.
    Screw,
}

/// The body origin's own curve through the keys' positions, on `spacing` (the plan's, or the
/// re-timed one).
pub(super) fn direct_translation(
    keys: &[Isometry3<f64>],
    spacing: &[f64],
    plan: &Plan,
) -> Result<VectorCurve<3>, Error> {
    let x = keys.iter().map(|k| k.translation.vector).collect();
    VectorCurve::new(x, spacing, plan.order, plan.translation_ends, plan.closed, true)
}

impl KinematicSpline {
    /// The paper's helical translation relative to `references` (one, or the two ends whose
    /// curves are averaged), on `spacing`, reconstructed with the spline's rotation curve (built
    /// before it).
    pub(super) fn helical_translation(
        &self,
        references: &[(Isometry3<f64>, crate::helical_axis::Anchor)],
        spacing: &[f64],
        plan: &Plan,
    ) -> Result<Helical, Error> {
        let rotation = |i: usize, s: f64| self.rotation_jet(i, s).0;
        let two = references.len() > 1;
        let curves = references
            .iter()
            .map(|&(reference, anchor)| {
                let layout = Layout { spacing, order: plan.order, ends: plan.translation_ends, closed: plan.closed };
                let origin = if two { reference.translation.vector } else { Vector3::zeros() };
                let shift =
                    |p: &Isometry3<f64>| Isometry3::from_parts((p.translation.vector - origin).into(), p.rotation);
                let keys: Cow<[Isometry3<f64>]> =
                    if two { Cow::Owned(self.keys.iter().map(shift).collect()) } else { Cow::Borrowed(&self.keys) };
                let reference = (shift(&reference), anchor);
                let min_angle = self.options.axis_min_angle;
                Ok((HelicalCurve::new(&keys, &self.knots, reference, min_angle, layout, rotation)?, origin))
            })
            .collect::<Result<_, Error>>()?;
        Ok(Helical(curves))
    }
}
