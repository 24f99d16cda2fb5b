//! Continuity at the knots: the jumps of pose, velocity and (for C² modes) acceleration between
//! the two one-sided limits at every knot, the check behind the paper's "C¹-continuity was
//! verified for all interpolated curves".

use crate::slerp::angle_between;
use crate::KinematicSpline;

/// One knot's report. Velocity jumps are relative, `|a − b| / max(|a|, |b|)` (0 when both are
/// zero).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KnotContinuity {
    /// Knot index (for a closed curve, `0` is the closing knot).
    pub index: usize,
    /// Knot parameter.
    pub t: f64,
    /// Orientation jump (rad): C⁰ of the rotation.
    pub rotation_jump: f64,
    /// Position jump (length units): C⁰ of the translation.
    pub position_jump: f64,
    /// Relative jump of the angular velocity.
    pub angular_velocity_jump: f64,
    /// Relative jump of the linear velocity of the body origin.
    pub linear_velocity_jump: f64,
    /// Relative jump of the angular acceleration, for C² modes.
    pub angular_acceleration_jump: Option<f64>,
    /// Relative jump of the linear acceleration, where the mode has it analytically.
    pub linear_acceleration_jump: Option<f64>,
}

fn relative(a: &nalgebra::Vector3<f64>, b: &nalgebra::Vector3<f64>) -> f64 {
    let scale = a.norm().max(b.norm());
    if scale == 0.0 {
        0.0
    } else {
        (a - b).norm() / scale
    }
}

/// The continuity report at every interior knot (and the closing knot of a closed curve).
pub fn report(spline: &KinematicSpline) -> Vec<KnotContinuity> {
    let n = spline.segments();
    let closed = matches!(spline.options().closure, crate::Closure::Closed { .. });
    let mut pairs: Vec<(usize, usize, usize)> = (1..n).map(|k| (k, k - 1, k)).collect();
    if closed {
        pairs.push((0, n - 1, 0));
    }
    pairs
        .into_iter()
        .map(|(index, left, right)| {
            let a = spline.sample_on_segment(left, 1.0);
            let b = spline.sample_on_segment(right, 0.0);
            let acc_a = spline.acceleration_on_segment(left, 1.0);
            let acc_b = spline.acceleration_on_segment(right, 0.0);
            let (angular_acceleration_jump, linear_acceleration_jump) = match (acc_a, acc_b) {
                (Some(x), Some(y)) => {
                    (Some(relative(&x.angular, &y.angular)), x.linear.zip(y.linear).map(|(p, q)| relative(&p, &q)))
                }
                _ => (None, None),
            };
            KnotContinuity {
                index,
                t: spline.knots()[index],
                rotation_jump: angle_between(&a.pose.rotation, &b.pose.rotation),
                position_jump: (a.pose.translation.vector - b.pose.translation.vector).norm(),
                angular_velocity_jump: relative(&a.angular_velocity, &b.angular_velocity),
                linear_velocity_jump: relative(&a.linear_velocity, &b.linear_velocity),
                angular_acceleration_jump,
                linear_acceleration_jump,
            }
        })
        .collect()
}
