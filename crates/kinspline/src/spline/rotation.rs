//! The rotation curve, one builder per kind: the quaternion Bézier curve of Eq. 5 with
//! Shoemake's or the time-aware controls, the C² cubic rotation spline, piecewise slerp with
//! rounded corners, and, for the screw mode, the dual-quaternion Bézier curve of the whole
//! pose.

use nalgebra::{Isometry3, UnitQuaternion, Vector3, Vector6};

use super::keys::Keys;
use super::plan::Plan;
use crate::bezier::{self, BezierSegment};
use crate::hermite::STATIONARY_RELATIVE_DISTANCE;
use crate::lie::{se3_exp, se3_log};
use crate::options::{RotationMode, SplineOptions, TranslationMode};
use crate::parallel::map_indices;
use crate::rotation_c2::{self, CubicSegment};
use crate::rounded::RoundedRotation;
use crate::slerp::{from_rotvec, rotvec, same_hemisphere};
use crate::tangents::{
    catmull_rom_velocities, natural_end_controls, shoemake_controls, velocities_with, EndCondition, KeyControls,
    TangentRule, Tangents,
};
use crate::Error;

/// The rotation curve, segment by segment.
#[derive(Clone, Debug)]
pub(super) enum RotationCurve {
    /// Eq. 5: a quaternion Bézier segment per key interval.
    Bezier(Vec<BezierSegment>),
    /// The C² cubic rotation spline.
    Cubic(Vec<CubicSegment>),
    /// Piecewise slerp with rounded corners ([`TangentRule::Rounded`]).
    Rounded(RoundedRotation),
    /// The screw mode's dual-quaternion Bézier controls (rotation and translation together).
    Screw(Vec<[Isometry3<f64>; 4]>),
}

/// The rotation curve the options ask for (the combinations [`Plan::new`] refuses never get
/// here).
pub(super) fn rotation_curve(keys: &Keys, plan: &Plan, options: &SplineOptions) -> Result<RotationCurve, Error> {
    Ok(match (options.translation, options.rotation) {
        (TranslationMode::Screw, _) => RotationCurve::Screw(screw_controls(
            &keys.poses,
            &plan.spacing,
            plan.rotation_ends,
            keys.closed,
            &keys.still_rotation,
        )),
        (_, RotationMode::TimeAware) if options.rotation_tangents.rule == TangentRule::Rounded => {
            RotationCurve::Rounded(RoundedRotation::new(&keys.quats, &keys.dt, keys.closed, &keys.still_rotation))
        }
        (_, RotationMode::Shoemake | RotationMode::TimeAware) => {
            RotationCurve::Bezier(bezier_rotation(keys, plan.rotation_ends, options)?)
        }
        (_, RotationMode::C2) => {
            RotationCurve::Cubic(rotation_c2::build(&keys.quats, &keys.dt, plan.rotation_ends, &keys.still_rotation)?)
        }
    })
}

/// The quaternion Bézier curve of Eq. 5 through the keys, with Shoemake's controls (the paper)
/// or the time-aware ones, and natural ends where asked.
fn bezier_rotation(keys: &Keys, ends: EndCondition, options: &SplineOptions) -> Result<Vec<BezierSegment>, Error> {
    let (quats, closed, still) = (&keys.quats, keys.closed, &keys.still_rotation);
    let mut c = if options.rotation == RotationMode::Shoemake {
        shoemake_controls(quats, closed, still)?
    } else {
        time_aware_controls(quats, &keys.dt, closed, still, options.rotation_tangents)
    };
    if ends == EndCondition::Natural && !closed {
        natural_end_controls(quats, &mut c);
    }
    Ok(map_indices(keys.segments(), |i| BezierSegment::new([quats[i], c[i].0, c[i + 1].1, quats[i + 1]])))
}

/// Time-aware (non-uniform Catmull–Rom) quaternion controls, notes §1.4: `aᵢ = exp(Δᵢ ω̃ᵢ/3) qᵢ`,
/// `bᵢ = exp(−Δᵢ₋₁ ω̃ᵢ/3) qᵢ`, with `ω̃ᵢ` the spacing-weighted mean of the space-frame chord rates
/// `log(qᵢ₊₁ qᵢ⁻¹)/Δᵢ` (or the spacing-robust rule and a tension, [`crate::tangents::Tangents`]).
/// Returned per key as `(aᵢ, bᵢ)`, as [`shoemake_controls`] does (`b₀` and `a_N` are not used
/// and are the keys).
fn time_aware_controls(
    q: &[UnitQuaternion<f64>],
    dt: &[f64],
    closed: bool,
    still: &[bool],
    tangents: Tangents,
) -> KeyControls {
    let n = dt.len();
    let chords: Vec<Vector3<f64>> = (0..n)
        .map(|i| rotvec(&same_hemisphere(&(q[i + 1] * q[i].inverse()), &UnitQuaternion::identity())) / dt[i])
        .collect();
    if tangents.rule == TangentRule::Chord {
        // Controls at a third and two thirds of each geodesic: the Bézier curve is the slerp.
        return (0..=n)
            .map(|i| {
                let a = if i < n { from_rotvec(&(chords[i] * (dt[i] / 3.0))) * q[i] } else { q[i] };
                let b = if i > 0 { from_rotvec(&(chords[i - 1] * (-dt[i - 1] / 3.0))) * q[i] } else { q[i] };
                (a, b)
            })
            .collect();
    }
    let v = velocities_with(|i| chords[i], dt, closed, still, Vector3::zeros(), tangents);
    (0..=n)
        .map(|i| {
            let a = if i < n { from_rotvec(&(v[i] * (dt[i] / 3.0))) * q[i] } else { q[i] };
            let b = if i > 0 { from_rotvec(&(v[i] * (-dt[i - 1] / 3.0))) * q[i] } else { q[i] };
            (a, b)
        })
        .collect()
}

/// Screw controls: the same Catmull–Rom construction in the tangent space of SE(3),
/// `aᵢ = exp(hᵢ ξᵢ/3) Xᵢ`, `bᵢ = exp(−hᵢ₋₁ ξᵢ/3) Xᵢ`, chords `log(Xᵢ₊₁ Xᵢ⁻¹)/hᵢ`.
fn screw_controls(
    keys: &[Isometry3<f64>],
    h: &[f64],
    ends: EndCondition,
    closed: bool,
    still_rotation: &[bool],
) -> Vec<[Isometry3<f64>; 4]> {
    let n = h.len();
    let chords: Vec<Vector6<f64>> = (0..n).map(|i| se3_log(&(keys[i + 1] * keys[i].inverse())) / h[i]).collect();
    let still: Vec<bool> = (0..n)
        .map(|i| {
            let (a, b) = (keys[i].translation.vector, keys[i + 1].translation.vector);
            still_rotation[i] && (b - a).norm() <= STATIONARY_RELATIVE_DISTANCE * a.norm().max(b.norm()).max(1.0)
        })
        .collect();
    let v = catmull_rom_velocities(|i| chords[i], h, closed, &still, Vector6::zeros());
    let mut c: Vec<[Isometry3<f64>; 4]> = (0..n)
        .map(|i| {
            let a = se3_exp(&(v[i] * (h[i] / 3.0))) * keys[i];
            let b = se3_exp(&(v[i + 1] * (-h[i] / 3.0))) * keys[i + 1];
            [keys[i], a, b, keys[i + 1]]
        })
        .collect();
    if ends == EndCondition::Natural && !closed && n >= 2 {
        c[0][1] = bezier::sclerp(&c[0][0], &c[0][2], 0.5);
        c[n - 1][2] = bezier::sclerp(&c[n - 1][3], &c[n - 1][1], 0.5);
    }
    c
}
