//! Continuity at the knots and inside the segments: the jumps of pose, velocity and
//! acceleration between the two one-sided limits at every knot, the check behind the
//! paper's "C¹-continuity was verified for all interpolated curves"; and, by dense sampling with
//! refinement ([`interior`]), jumps of position and linear velocity *inside* a segment, which a
//! check at the knots alone cannot see.

use nalgebra::Vector3;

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
    /// Relative jump of the angular acceleration (0 to rounding for the C² modes; the C¹ modes'
    /// accelerations jump).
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

/// The largest jumps found inside one segment ([`interior`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentContinuity {
    /// Segment index (between knots `segment` and `segment + 1`).
    pub segment: usize,
    /// The largest position jump inside the segment (length units): what is left of
    /// `|p(b) − p(a) − ½(ṗ(a) + ṗ(b))(b − a)|` after refining the worst intervals (a smooth
    /// curve's defect shrinks eightfold per halving; a jump's does not).
    pub position_jump: f64,
    /// Segment parameter `s ∈ [0, 1]` near which it lies.
    pub position_jump_at: f64,
    /// The largest jump of the linear velocity inside the segment, relative to the segment's
    /// largest sampled speed (as the knots' relative jumps).
    pub linear_velocity_jump: f64,
    /// Segment parameter near which it lies.
    pub linear_velocity_jump_at: f64,
}

/// Evenly spaced intervals per segment in the first pass of [`interior`]: 64 keeps a smooth
/// segment's sampled defects far below any jump worth reporting, while the refinement below
/// resolves the rest.
pub const INTERIOR_INTERVALS: usize = 64;

/// Halvings of a suspect interval: after 30 the interval is 2⁻³⁰/64 ≈ 1.5e-11 of the segment, so
/// a smooth curve's velocity change across it is ~1e-11 of its scale and its position defect
/// vanishes, while a jump keeps its full size.
pub const INTERIOR_DEPTH: u32 = 30;

/// The suspect intervals refined per segment and quantity (the worst first; an interval whose
/// first-pass defect is below the largest jump already found is not refined).
pub const INTERIOR_REFINED: usize = 8;

/// Jumps of position and linear velocity inside every segment, by dense sampling: each segment
/// is cut into [`INTERIOR_INTERVALS`] intervals, and the worst of them are halved
/// [`INTERIOR_DEPTH`] times towards their worst half.
pub fn interior(spline: &KinematicSpline) -> Vec<SegmentContinuity> {
    let knots = spline.knots();
    interior_of(spline.segments(), |i, s| {
        let sample = spline.sample_on_segment(i, s);
        (sample.pose.translation.vector, sample.linear_velocity * (knots[i + 1] - knots[i]))
    })
}

/// [`interior`] for any curve given per segment `i` and parameter `s ∈ [0, 1]` as the position
/// and its rate per unit `s`.
pub fn interior_of(
    segments: usize,
    curve: impl Fn(usize, f64) -> (Vector3<f64>, Vector3<f64>),
) -> Vec<SegmentContinuity> {
    (0..segments)
        .map(|i| {
            let at = |s: f64| curve(i, s);
            let base: Vec<(Vector3<f64>, Vector3<f64>)> =
                (0..=INTERIOR_INTERVALS).map(|k| at(k as f64 / INTERIOR_INTERVALS as f64)).collect();
            let speed = base.iter().map(|(_, v)| v.norm()).fold(0.0, f64::max);
            let defect = |a: &(Vector3<f64>, Vector3<f64>), b: &(Vector3<f64>, Vector3<f64>), h: f64| {
                (b.0 - a.0 - (a.1 + b.1) * (0.5 * h)).norm()
            };
            let change =
                |a: &(Vector3<f64>, Vector3<f64>), b: &(Vector3<f64>, Vector3<f64>), _: f64| (b.1 - a.1).norm();
            let (position_jump, position_jump_at) = largest_jump(&at, &base, defect);
            let (velocity, linear_velocity_jump_at) = largest_jump(&at, &base, change);
            let linear_velocity_jump = if speed > 0.0 { velocity / speed } else { 0.0 };
            SegmentContinuity {
                segment: i,
                position_jump,
                position_jump_at,
                linear_velocity_jump,
                linear_velocity_jump_at,
            }
        })
        .collect()
}

/// The largest `metric` left after refining the worst first-pass intervals of one segment, and
/// where it lies.
fn largest_jump<X: Copy>(at: &impl Fn(f64) -> X, base: &[X], metric: impl Fn(&X, &X, f64) -> f64) -> (f64, f64) {
    let h = 1.0 / (base.len() - 1) as f64;
    let mut order: Vec<(f64, usize)> = base.windows(2).enumerate().map(|(k, w)| (metric(&w[0], &w[1], h), k)).collect();
    order.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut best = (0.0, 0.0);
    for &(first, k) in order.iter().take(INTERIOR_REFINED) {
        if first <= best.0 {
            break;
        }
        let (mut a, mut b) = (k as f64 * h, (k + 1) as f64 * h);
        let (mut xa, mut xb) = (base[k], base[k + 1]);
        let mut m = first;
        for _ in 0..INTERIOR_DEPTH {
            let mid = 0.5 * (a + b);
            let xm = at(mid);
            let (left, right) = (metric(&xa, &xm, mid - a), metric(&xm, &xb, b - mid));
            if left >= right {
                (b, xb, m) = (mid, xm, left);
            } else {
                (a, xa, m) = (mid, xm, right);
            }
            if m == 0.0 {
                break;
            }
        }
        if m > best.0 {
            best = (m, 0.5 * (a + b));
        }
    }
    best
}
