//! The translation curve, one builder per kind: the body origin's own curve (direct), or the
//! paper's helical curve reconstructed from the interpolated rotation (`crate::helical_curve`).
//! The screw mode's translation is the dual part of its rotation curve; the screw path is the
//! origin's path of a screw curve of its own, beside any rotation curve.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::plan::Plan;
use super::KinematicSpline;
use crate::helical_axis::Anchor;
use crate::helical_curve::{HelicalCurve, Layout};
use crate::hermite::VectorCurve;
use crate::kernels::{Quats, Vecs};
use crate::rounded_screw::RoundedScrew;
use crate::Error;

/// The helical translation: the paper's, relative to one reference, or the mean of the curves
/// relative to the two end keys ([`crate::HamReference::Ends`]). Each end's curve is built in
/// coordinates whose origin is its reference's origin (added back to its values: the mean of the
/// two curves is theirs plus the mean of the two origins), which makes it move with the keys
/// under a change of the global frame; the paper's single curve keeps the global origin, which
/// its `Q_L` rule (the axis point nearest the origin) refers to.
#[derive(Clone, Debug)]
pub(super) enum Helical {
    /// One reference.
    One(HelicalCurve),
    /// Both end keys: the two curves, and the mean of the origins they were built about.
    Ends(Box<[HelicalCurve; 2]>, Vector3<f64>),
}

impl Helical {
    /// The body origin ([`HelicalCurve::value`]).
    #[inline(always)]
    pub fn value(&self, q: &UnitQuaternion<f64>, i: usize, s: f64, u: f64) -> Vector3<f64> {
        match self {
            Helical::One(c) => c.value(q, i, s, u),
            Helical::Ends(e, origin) => (e[0].value(q, i, s, u) + e[1].value(q, i, s, u)) * 0.5 + origin,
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
        match self {
            Helical::One(c) => c.value_and_rate(q, w, i, s, u, du),
            Helical::Ends(e, origin) => {
                let ((pa, va), (pb, vb)) =
                    (e[0].value_and_rate(q, w, i, s, u, du), e[1].value_and_rate(q, w, i, s, u, du));
                ((pa + pb) * 0.5 + origin, (va + vb) * 0.5)
            }
        }
    }

    /// The body origin's second derivative ([`HelicalCurve::acceleration`]).
    pub fn acceleration(
        &self,
        q: &UnitQuaternion<f64>,
        rates: (&Vector3<f64>, &Vector3<f64>),
        i: usize,
        s: f64,
        retiming: (f64, f64, f64),
    ) -> Vector3<f64> {
        match self {
            Helical::One(c) => c.acceleration(q, rates, i, s, retiming),
            Helical::Ends(e, _) => {
                (e[0].acceleration(q, rates, i, s, retiming) + e[1].acceleration(q, rates, i, s, retiming)) * 0.5
            }
        }
    }

    /// The body origins at `L` parameters ([`HelicalCurve::value_lanes`]).
    #[inline(always)]
    pub fn value_lanes<const L: usize>(&self, q: &Quats<L>, i: usize, s: &[f64; L], u: &[f64; L]) -> Vecs<L> {
        match self {
            Helical::One(c) => c.value_lanes(q, i, s, u),
            Helical::Ends(e, origin) => {
                let (mut d, f) = (e[0].value_lanes(q, i, s, u), e[1].value_lanes(q, i, s, u));
                for l in 0..L {
                    d.x[l] = (d.x[l] + f.x[l]) * 0.5 + origin.x;
                    d.y[l] = (d.y[l] + f.y[l]) * 0.5 + origin.y;
                    d.z[l] = (d.z[l] + f.z[l]) * 0.5 + origin.z;
                }
                d
            }
        }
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
    /// The origin's path of a screw curve of its own ([`crate::TranslationMode::ScrewPath`]):
    /// the four SE(3) controls per segment.
    ScrewPath(Vec<[Isometry3<f64>; 4]>),
    /// The screw path with piecewise or rounded tangents: piecewise ScLERP, with rounded
    /// corners or none ([`crate::rounded_screw`]).
    RoundedScrew(RoundedScrew),
}

impl TranslationCurve {
    /// The screw path's origin and its first derivative in `u` on segment `i`.
    pub fn screw_path_jet(c: &[[Isometry3<f64>; 4]], i: usize, u: f64) -> (Vector3<f64>, Vector3<f64>) {
        let j = crate::bezier::jet(&c[i], u, true);
        (j.p, j.v)
    }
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
        references: &[(Isometry3<f64>, Anchor)],
        spacing: &[f64],
        plan: &Plan,
    ) -> Result<Helical, Error> {
        let layout = || Layout { spacing, order: plan.order, ends: plan.translation_ends, closed: plan.closed };
        let rotation = |i: usize, s: f64| self.rotation_jet(i, s).0;
        let min_angle = self.options.axis_min_angle;
        // One end's curve, about its reference's origin.
        let about_origin = |&(reference, anchor): &(Isometry3<f64>, Anchor)| -> Result<_, Error> {
            let origin = reference.translation.vector;
            let shift = |p: &Isometry3<f64>| Isometry3::from_parts((p.translation.vector - origin).into(), p.rotation);
            let keys: Vec<Isometry3<f64>> = self.keys.iter().map(shift).collect();
            HelicalCurve::new(&keys, &self.knots, (shift(&reference), anchor), min_angle, layout(), rotation)
        };
        match references {
            [one] => Ok(Helical::One(HelicalCurve::new(&self.keys, &self.knots, *one, min_angle, layout(), rotation)?)),
            [first, last] => {
                let origin = (first.0.translation.vector + last.0.translation.vector) * 0.5;
                Ok(Helical::Ends(Box::new([about_origin(first)?, about_origin(last)?]), origin))
            }
            _ => unreachable!("one reference, or the two ends"),
        }
    }
}
