//! The translation curve, one builder per kind: the body origin's own curve (direct), or the
//! paper's helical curve reconstructed from the interpolated rotation (`crate::helical_curve`).
//! The screw mode's translation is the dual part of its rotation curve.

use nalgebra::Isometry3;

use super::plan::Plan;
use super::KinematicSpline;
use crate::helical_curve::{HelicalCurve, Layout};
use crate::hermite::VectorCurve;
use crate::Error;

/// The translation curve, segment by segment.
#[derive(Clone, Debug)]
pub(super) enum TranslationCurve {
    /// The body origin's Catmull–Rom or C² cubic curve.
    Direct(VectorCurve<3>),
    /// The paper's helical translation.
    Helical(HelicalCurve),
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
    /// The paper's helical translation relative to `reference`, on `spacing`, reconstructed
    /// with the spline's rotation curve (built before it).
    pub(super) fn helical_translation(
        &self,
        reference: Isometry3<f64>,
        spacing: &[f64],
        plan: &Plan,
    ) -> Result<HelicalCurve, Error> {
        let layout = Layout { spacing, order: plan.order, ends: plan.translation_ends, closed: plan.closed };
        let rotation = |i: usize, s: f64| self.rotation_jet(i, s).0;
        HelicalCurve::new(&self.keys, &self.knots, reference, self.options.axis_min_angle, layout, rotation)
    }
}
