//! The kinematic spline: one type built once from keys and [`SplineOptions`], evaluated at any
//! parameter value, with analytic first derivatives.
//!
//! The module follows the build and the evaluation stage by stage:
//!
//! * `keys`: the keys checked, closed and made hemisphere-continuous;
//! * `plan`: what the options make of each part (spacing, order, end conditions) and the
//!   combinations refused;
//! * `rotation`, `translation`, `retiming`: each curve, one builder per kind (the rotation
//!   curve of Eq. 5 or the C² cubic or the screw curve; the helical or direct translation; the
//!   arc-length re-timing of Eq. 6);
//! * `evaluate`: one pose, one sample (with first derivatives), accelerations;
//! * `batch`: many queries: the sorted walk, the lanes, the parallel collectors;
//! * `parts`: many queries into separate quaternion and translation buffers.

use std::borrow::Cow;

use nalgebra::{Isometry3, Vector3};

use crate::options::{SplineOptions, Synchronisation, TranslationMode};
use crate::parallel::join;
use crate::Error;

mod batch;
mod evaluate;
mod keys;
mod parts;
mod plan;
mod retiming;
mod rotation;
#[cfg(test)]
mod tests;
mod translation;

pub(crate) use keys::check_keys;
pub use keys::{CLOSING_TOLERANCE, HALF_TURN_TOLERANCE, STATIONARY_ANGLE, UNIT_NORM_TOLERANCE};

use crate::rounded_screw::RoundedScrew;
use crate::TangentRule;
use keys::Keys;
use plan::Plan;
use retiming::Retiming;
use rotation::{rotation_curve, screw_controls, still_poses, RotationCurve};
use translation::{direct_translation, TranslationCurve};

/// A pose of the interpolated motion with its first derivatives, in units per unit of the
/// parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The pose: `x_global = R x_body + d`.
    pub pose: Isometry3<f64>,
    /// Angular velocity in the global (space) frame, `ω = 2 q̇ q⁻¹` (rad per parameter unit).
    pub angular_velocity: Vector3<f64>,
    /// Angular velocity in the body frame, `Rᵀ ω`.
    pub body_angular_velocity: Vector3<f64>,
    /// Velocity of the body origin, `ḋ`.
    pub linear_velocity: Vector3<f64>,
}

/// Second derivatives ([`KinematicSpline::acceleration`]), analytic in every mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Acceleration {
    /// Angular acceleration in the global frame, `ω̇` (every rotation mode).
    pub angular: Vector3<f64>,
    /// Acceleration of the body origin (every mode). Always `Some`: the `Option` is kept for
    /// compatibility.
    pub linear: Option<Vector3<f64>>,
}

/// A smooth interpolated rigid-body motion through keys at strictly increasing parameters.
///
/// See the crate documentation for the conventions and an example.
#[derive(Clone, Debug)]
pub struct KinematicSpline {
    knots: Vec<f64>,
    period: Option<f64>,
    keys: Vec<Isometry3<f64>>,
    flipped: usize,
    rotation: RotationCurve,
    translation: TranslationCurve,
    retiming: Option<Retiming>,
    options: SplineOptions,
}

impl KinematicSpline {
    /// Builds the spline through `poses` at the strictly increasing parameters `times`.
    ///
    /// The quaternions are first made hemisphere-continuous
    /// ([`crate::slerp::make_hemisphere_continuous`]), so no result depends on their signs.
    ///
    /// The recipe of the paper: the keys, the rotation curve through them, the translation (the
    /// helical one of the paper, or the body origin's own curve, or for the screw mode the
    /// rotation curve's dual part), re-timed by the rotation's arc length (Eq. 6, or the
    /// cumulative arc).
    pub fn new(times: &[f64], poses: &[Isometry3<f64>], options: &SplineOptions) -> Result<Self, Error> {
        let keys = Keys::prepare(times, poses, options.closure)?;
        let plan = Plan::new(&keys.dt, keys.closed, options)?;
        // A direct translation without re-timing does not depend on the rotation: the two are
        // built at once (each C² part has a sequential block solve).
        let independent =
            options.translation == TranslationMode::Direct && options.synchronisation == Synchronisation::Off;
        let (rotation, early_translation) = join(
            || rotation_curve(&keys, &plan, options),
            || independent.then(|| direct_translation(&keys.poses, &plan.spacing, &plan)),
        );
        let mut spline = KinematicSpline {
            knots: keys.knots,
            period: keys.period,
            keys: keys.poses,
            flipped: keys.flipped,
            rotation: rotation?,
            translation: TranslationCurve::Screw,
            retiming: None,
            options: *options,
        };
        if options.translation == TranslationMode::Screw {
            return Ok(spline);
        }
        // Re-timing by rotational arc length (Eq. 6 or cumulative), on the knot spacing it sets.
        let mut spacing = Cow::Borrowed(&plan.spacing[..]);
        if options.synchronisation != Synchronisation::Off {
            let (retiming, retimed_spacing) = spline.arc_retiming(&keys.dt)?;
            spline.retiming = Some(retiming);
            spacing = retimed_spacing.map_or(spacing, Cow::Owned);
        }
        spline.translation = match (options.translation, early_translation) {
            (TranslationMode::Direct, Some(curve)) => TranslationCurve::Direct(curve?),
            (TranslationMode::Direct, None) => {
                TranslationCurve::Direct(direct_translation(&spline.keys, &spacing, &plan)?)
            }
            (TranslationMode::Helical, _) => {
                let references = options.reference.poses_among(poses)?;
                TranslationCurve::Helical(spline.helical_translation(&references, &spacing, &plan)?)
            }
            (TranslationMode::ScrewPath, _)
                if matches!(options.translation_tangents.rule, TangentRule::Chord | TangentRule::Rounded) =>
            {
                TranslationCurve::RoundedScrew(RoundedScrew::new(
                    &spline.keys,
                    &spacing,
                    options.translation_tangents.rule == TangentRule::Rounded,
                    plan.closed,
                    &still_poses(&spline.keys, &keys.still_rotation),
                ))
            }
            (TranslationMode::ScrewPath, _) => TranslationCurve::ScrewPath(screw_controls(
                &spline.keys,
                &spacing,
                plan.translation_ends,
                plan.closed,
                &keys.still_rotation,
                options.translation_tangents,
            )),
            (TranslationMode::Screw, _) => unreachable!(),
        };
        Ok(spline)
    }

    /// The options the spline was built with.
    pub fn options(&self) -> &SplineOptions {
        &self.options
    }

    /// The parameter range `[t_first, t_last]` (a closed curve's range includes its closing
    /// segment).
    pub fn range(&self) -> (f64, f64) {
        (self.knots[0], self.knots[self.knots.len() - 1])
    }

    /// The knot parameters (a closed curve with a period has its closing knot appended).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The keys after the hemisphere-continuity step.
    pub fn keys(&self) -> &[Isometry3<f64>] {
        &self.keys
    }

    /// How many input quaternions the hemisphere-continuity step negated.
    pub fn flipped_quaternions(&self) -> usize {
        self.flipped
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.knots.len() - 1
    }
}
