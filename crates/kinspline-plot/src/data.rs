//! The numbers behind the figures, computed with the library (no drawing here).

use kinspline::{HamReference, HelicalAxis, KinematicSpline};
use nalgebra::{Isometry3, Vector3};

/// One helical-axis sample: parameter, φ (degrees, signed), direction n, t_ham, Q_L, and
/// whether the axis location is conditioned (|φ| ≥ threshold).
#[derive(Clone, Copy, Debug)]
pub struct HamPoint {
    /// Parameter.
    pub t: f64,
    /// Signed rotation angle (degrees).
    pub phi_deg: f64,
    /// Axis direction.
    pub n: Vector3<f64>,
    /// Translation along the axis.
    pub t_ham: f64,
    /// Axis location by the paper's rule.
    pub ql: Vector3<f64>,
    /// |φ| at or above the conditioning threshold.
    pub conditioned: bool,
}

/// The keys' helical axes relative to the first key (the paper's rule) and those of `poses`
/// at `times` (an interpolated curve or a gold standard), on the same terms: the same
/// reference, Q_L nearest the keys' Q_L1, and each direction's sign taken from the nearest key.
pub fn ham_points(
    key_times: &[f64],
    keys: &[Isometry3<f64>],
    times: &[f64],
    poses: &[Isometry3<f64>],
    min_angle: f64,
) -> Result<(Vec<HamPoint>, Vec<HamPoint>), kinspline::Error> {
    let axes = kinspline::helical_axes(key_times, keys, &HamReference::FirstKey, min_angle)?;
    let key_points: Vec<HamPoint> = key_times
        .iter()
        .zip(&axes)
        .map(|(&t, k)| HamPoint {
            t,
            phi_deg: k.axis.angle.to_degrees(),
            n: k.axis.direction.into_inner(),
            t_ham: k.axis.translation,
            ql: k.axis.location,
            conditioned: k.well_conditioned,
        })
        .collect();
    let ql1 = axes.iter().find(|k| k.well_conditioned).map(|k| k.axis.location).unwrap_or_else(Vector3::zeros);
    let reference = keys[0];
    let curve = times
        .iter()
        .zip(poses)
        .map(|(&t, p)| {
            let mut a = HelicalAxis::between(p, &reference);
            let nearest = key_times.partition_point(|&k| k < t).min(key_times.len() - 1);
            if a.direction.dot(&axes[nearest].axis.direction) < 0.0 {
                a = a.flipped();
            }
            let conditioned = a.angle.abs() >= min_angle;
            let a = a.with_location_nearest(&ql1);
            HamPoint {
                t,
                phi_deg: a.angle.to_degrees(),
                n: a.direction.into_inner(),
                t_ham: a.translation,
                ql: a.location,
                conditioned,
            }
        })
        .collect();
    Ok((key_points, curve))
}

/// A dense evaluation of a spline: `count` evenly spaced parameters over its range, with poses
/// and space-frame angular velocities.
pub fn dense(spline: &KinematicSpline, count: usize) -> Result<(Vec<f64>, Vec<kinspline::Sample>), kinspline::Error> {
    let (a, b) = spline.range();
    dense_between(spline, a, b, count)
}

/// As [`dense`], over `[a, b]` (inside the spline's range).
pub fn dense_between(
    spline: &KinematicSpline,
    a: f64,
    b: f64,
    count: usize,
) -> Result<(Vec<f64>, Vec<kinspline::Sample>), kinspline::Error> {
    let n = count.max(2);
    let t: Vec<f64> = (0..n).map(|i| if i + 1 == n { b } else { a + (b - a) * i as f64 / (n - 1) as f64 }).collect();
    let s = spline.samples(&t)?;
    Ok((t, s))
}
