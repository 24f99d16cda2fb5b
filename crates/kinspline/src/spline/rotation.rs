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
use crate::slerp::{bisect, double, from_rotvec, rotvec, same_hemisphere};
use crate::tangents::{
    natural_end_controls, shoemake_controls, velocities_with, EndCondition, KeyControls, TangentRule, Tangents,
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
            crate::Tangents::CATMULL_ROM,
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
    if tangents.rule == TangentRule::Bisect {
        return bisect_controls(q, dt, closed, still, 1.0 - tangents.tension);
    }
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

/// Shoemake's controls adjusted to the spacing ([`TangentRule::Bisect`]). Shoemake's full
/// control `fᵢ = Bisect(Double(qᵢ₋₁, qᵢ), qᵢ₊₁)` (1985 §4.2) gives the body-frame tangent
/// `mᵢ = log(qᵢ⁻¹ fᵢ)`; Kochanek & Bartels' parameter adjustment (1984, §4) scales it on either
/// side, `aᵢ = qᵢ exp(sᵢ⁺ mᵢ/3)`, `bᵢ = qᵢ exp(−sᵢ⁻ mᵢ/3)` with `sᵢ⁺ = 2Δᵢ/(Δᵢ₋₁ + Δᵢ)`,
/// `sᵢ⁻ = 2Δᵢ₋₁/(Δᵢ₋₁ + Δᵢ)`, so the angular velocity leaving and reaching `qᵢ` is the same,
/// `2mᵢ/(Δᵢ₋₁ + Δᵢ)`, times `scale` (one minus the tension). With even spacing (`s = 1`) and no
/// tension these are Shoemake's `(qᵢ : fᵢ)_{⅓}` and `(qᵢ : Double(fᵢ, qᵢ))_{⅓}`. Ends: the
/// reflected phantom point (the first and last chord), or wrap-around when `closed`. Where the
/// bisector is undefined (`Double(qᵢ₋₁, qᵢ) = −qᵢ₊₁`: the motion turns back on itself by exactly
/// the way it came) the mean of the two body-frame chords stands in for `mᵢ`.
fn bisect_controls(q: &[UnitQuaternion<f64>], dt: &[f64], closed: bool, still: &[bool], scale: f64) -> KeyControls {
    let n = dt.len();
    let wrap = closed && n >= 2;
    let mut c: KeyControls = map_indices(n + 1, |i| {
        let prev = match i {
            0 if wrap => Some((same_hemisphere(&q[n - 1], &q[0]), dt[n - 1])),
            0 => None,
            _ => Some((q[i - 1], dt[i - 1])),
        };
        let next = match i {
            _ if i == n && wrap => Some((same_hemisphere(&q[1], &q[n]), dt[0])),
            _ if i == n => None,
            _ => Some((q[i + 1], dt[i])),
        };
        let body =
            |x: &UnitQuaternion<f64>| rotvec(&same_hemisphere(&(q[i].inverse() * x), &UnitQuaternion::identity()));
        match (prev, next) {
            (Some((p, hp)), Some((nx, hn))) => {
                let m = match bisect(&double(&p, &q[i]), &nx) {
                    Some(full) => body(&full),
                    None => (body(&nx) - body(&p)) * 0.5,
                };
                let (out, back) = (2.0 * hn / (hp + hn), 2.0 * hp / (hp + hn));
                (q[i] * from_rotvec(&(m * (scale * out / 3.0))), q[i] * from_rotvec(&(m * (-scale * back / 3.0))))
            }
            (None, Some((nx, _))) => (q[i] * from_rotvec(&(body(&nx) * (scale / 3.0))), q[i]),
            (Some((p, _)), None) => (q[i], q[i] * from_rotvec(&(body(&p) * (scale / 3.0)))),
            (None, None) => (q[i], q[i]),
        }
    });
    for (i, &s) in still.iter().enumerate() {
        if s {
            c[i] = (q[i], q[i]);
            c[i + 1] = (q[i + 1], q[i + 1]);
        }
    }
    c
}

/// Per segment, whether its two poses are the same: the rotation still (`still_rotation`) and the
/// origins identical to rounding ([`STATIONARY_RELATIVE_DISTANCE`]).
pub(super) fn still_poses(keys: &[Isometry3<f64>], still_rotation: &[bool]) -> Vec<bool> {
    (0..keys.len() - 1)
        .map(|i| {
            let (a, b) = (keys[i].translation.vector, keys[i + 1].translation.vector);
            still_rotation[i] && (b - a).norm() <= STATIONARY_RELATIVE_DISTANCE * a.norm().max(b.norm()).max(1.0)
        })
        .collect()
}

/// Screw controls: the same Catmull–Rom construction in the tangent space of SE(3),
/// `aᵢ = exp(hᵢ ξᵢ/3) Xᵢ`, `bᵢ = exp(−hᵢ₋₁ ξᵢ/3) Xᵢ`, chords `log(Xᵢ₊₁ Xᵢ⁻¹)/hᵢ`, the velocities
/// `ξᵢ` by the tangent rule `tangents` (the screw mode's is the time-aware Catmull–Rom).
pub(super) fn screw_controls(
    keys: &[Isometry3<f64>],
    h: &[f64],
    ends: EndCondition,
    closed: bool,
    still_rotation: &[bool],
    tangents: crate::Tangents,
) -> Vec<[Isometry3<f64>; 4]> {
    let n = h.len();
    let chords: Vec<Vector6<f64>> = (0..n).map(|i| se3_log(&(keys[i + 1] * keys[i].inverse())) / h[i]).collect();
    let still = still_poses(keys, still_rotation);
    let v = velocities_with(|i| chords[i], h, closed, &still, Vector6::zeros(), tangents);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slerp::angle_between;
    use crate::KinematicSpline;

    fn keys(n: usize) -> Vec<UnitQuaternion<f64>> {
        // Large, turning steps (up to ~70° a key), where the sphere's Bisect and the tangent
        // space's mean of chords part ways.
        (0..n)
            .map(|i| {
                let t = i as f64;
                UnitQuaternion::from_scaled_axis(Vector3::new(0.9 * t, 0.5 * (1.3 * t).sin(), 0.2 * t * t / 4.0))
            })
            .collect()
    }

    /// Rounding of a few quaternion products and one log/exp pair.
    const SAME_CONTROL: f64 = 1e-12;
    /// Relative agreement of the one-sided velocities at a knot: both are the same formula
    /// evaluated from either side, so they differ by rounding of the Bézier derivative.
    const SAME_VELOCITY: f64 = 1e-9;
    /// The paper's speed jump at a knot is the spacing ratio (here ≥ 1.5×), far above rounding.
    const PAPER_JUMP: f64 = 1e-3;
    /// The adjusted and the paper's curves share keys and tangent directions; between the keys
    /// they part by a fraction of a step (steps here are up to ~1.2 rad).
    const NEAR_PAPER: f64 = 0.5;

    #[test]
    fn adjusted_shoemake_controls_are_shoemakes_on_even_spacing() {
        let q = keys(7);
        for closed in [false, true] {
            let mut q = q.clone();
            if closed {
                let first = q[0];
                q.push(same_hemisphere(&first, &q[6]));
            }
            let n = q.len() - 1;
            let still = vec![false; n];
            let paper = shoemake_controls(&q, closed, &still).unwrap();
            let adjusted = bisect_controls(&q, &vec![0.4; n], closed, &still, 1.0);
            for (i, (p, a)) in paper.iter().zip(&adjusted).enumerate() {
                assert!(angle_between(&p.0, &a.0) < SAME_CONTROL, "closed {closed}, a at {i}");
                assert!(angle_between(&p.1, &a.1) < SAME_CONTROL, "closed {closed}, b at {i}");
            }
        }
    }

    #[test]
    fn adjusted_shoemake_is_c1_in_time_on_uneven_spacing() {
        let q = keys(6);
        let times = [0.0, 0.1, 0.9, 1.0, 1.6, 3.0];
        let poses: Vec<Isometry3<f64>> = q.iter().map(|r| Isometry3::from_parts(Vector3::zeros().into(), *r)).collect();
        let s = KinematicSpline::new(&times, &poses, &crate::selection::shoemake()).unwrap();
        let paper = KinematicSpline::new(
            &times,
            &poses,
            &SplineOptions {
                translation: TranslationMode::Direct,
                synchronisation: crate::Synchronisation::Off,
                ..SplineOptions::paper()
            },
        )
        .unwrap();
        for k in 1..5 {
            let (a, b) = (s.sample_on_segment(k - 1, 1.0), s.sample_on_segment(k, 0.0));
            let w = a.angular_velocity.norm();
            assert!((a.angular_velocity - b.angular_velocity).norm() < SAME_VELOCITY * w, "knot {k}");
            // The paper's uniform parameter jumps in speed there by the spacing ratio.
            let (pa, pb) = (paper.sample_on_segment(k - 1, 1.0), paper.sample_on_segment(k, 0.0));
            assert!((pa.angular_velocity - pb.angular_velocity).norm() > PAPER_JUMP * w, "knot {k}: paper");
            // Same direction as the paper's tangent: only the lengths are adjusted.
            assert!(
                a.angular_velocity.normalize().dot(&pa.angular_velocity.normalize()) > 1.0 - SAME_VELOCITY,
                "knot {k}"
            );
        }
        // Inside the segments (dense sampling), the curve stays a unit rotation and passes
        // between its keys without leaving the neighbourhood the paper's curve stays in.
        for i in 0..=500 {
            let t = 3.0 * i as f64 / 500.0;
            let (p, r) = (s.pose(t).unwrap(), paper.pose(t).unwrap());
            assert!((p.rotation.norm() - 1.0).abs() < SAME_CONTROL);
            assert!(angle_between(&p.rotation, &r.rotation) < NEAR_PAPER, "t = {t}");
        }
    }
}
