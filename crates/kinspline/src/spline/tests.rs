//! Tests of the spline's internals: the Eq. 6 tables against fine integration, the vector and
//! portable batch builds, the uniform grid.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::KinematicSpline;
use crate::arc_length::ARC_FRACTION_ACCURACY;
use crate::options::{RotationMode, SplineOptions};
use crate::slerp::angle_between;

fn keys() -> (Vec<f64>, Vec<Isometry3<f64>>) {
    let times = vec![0.0, 0.3, 0.5, 1.2, 1.5, 2.3];
    let poses = times
        .iter()
        .map(|&t: &f64| {
            let r = Vector3::new(0.9 * (1.3 * t).sin(), 0.4 * (0.7 * t + 0.3).cos(), 0.25 * t);
            Isometry3::from_parts(Translation3::new(30.0 * t, t * t, 0.0), UnitQuaternion::from_scaled_axis(r))
        })
        .collect();
    (times, poses)
}

/// The cumulative integral of `speed` over `[0, 1]` by composite Simpson with `panels` panels:
/// entry `k` is the integral up to `k / panels`.
fn simpson_cumulative(speed: impl Fn(f64) -> f64, panels: usize) -> Vec<f64> {
    let h = 1.0 / panels as f64;
    let mut cumulative = vec![0.0; panels + 1];
    for k in 0..panels {
        let a = k as f64 * h;
        cumulative[k + 1] = cumulative[k] + h / 6.0 * (speed(a) + 4.0 * speed(a + 0.5 * h) + speed(a + h));
    }
    cumulative
}

/// Eq. 6 on segments whose rotation reverses inside them (|ω| has a kink where ω passes
/// through zero): the fraction still agrees with a fine Simpson integration (200 000 panels
/// per segment) to the promised accuracy (measured: ≤ 2.7e-12 here and on 40 random reversing
/// key sets; the review's 2.15e-9 case was not reproduced).
#[test]
fn eq6_holds_its_accuracy_where_the_rotation_reverses() {
    let times = [0.0, 0.7, 1.0, 2.1, 2.4, 3.6];
    let angles = [0.0, 0.5, 0.05, 0.6, -0.3, 0.4];
    let poses: Vec<_> = angles
        .iter()
        .zip(&times)
        .map(|(&a, &t)| {
            let axis = Vector3::new(1.0, 0.2 * t, 0.05).normalize();
            Isometry3::from_parts(Translation3::new(t, 0.0, 0.0), UnitQuaternion::from_scaled_axis(axis * a))
        })
        .collect();
    let mut worst: f64 = 0.0;
    for rotation in [RotationMode::Shoemake, RotationMode::TimeAware, RotationMode::C2] {
        let s = KinematicSpline::new(&times, &poses, &SplineOptions { rotation, ..SplineOptions::paper() }).unwrap();
        for i in 0..s.segments() {
            let panels = 200_000;
            let h = 1.0 / panels as f64;
            let cumulative = simpson_cumulative(|x| s.rotation_jet(i, x).1.norm(), panels);
            let total = cumulative[panels];
            for k in (0..=panels).step_by(50) {
                worst = worst.max((s.retime(i, k as f64 * h).0 - cumulative[k] / total).abs());
            }
        }
    }
    assert!(worst < ARC_FRACTION_ACCURACY, "worst fraction error {worst:e}");
}

/// Eq. 6: the tabulated arc-length fraction agrees with a fine composite Simpson integration
/// of |ω| (20 000 panels per segment) to the promised accuracy, and with the paper's own
/// constant-increment sum Σθₙ/S to the latter's discretisation error.
#[test]
fn eq6_matches_fine_integration() {
    let (times, poses) = keys();
    for rotation in [RotationMode::Shoemake, RotationMode::TimeAware, RotationMode::C2] {
        let s = KinematicSpline::new(&times, &poses, &SplineOptions { rotation, ..SplineOptions::paper() }).unwrap();
        let r = s.retiming.as_ref().unwrap();
        for i in 0..s.segments() {
            let panels = 20_000;
            let h = 1.0 / panels as f64;
            let cumulative = simpson_cumulative(|x| s.rotation_jet(i, x).1.norm(), panels);
            let total = cumulative[panels];
            assert!((r.tables.total(i) - total).abs() < 1e-11 * total.max(1.0));
            let mut worst: f64 = 0.0;
            for k in (0..=panels).step_by(100) {
                let (u, _) = s.retime(i, k as f64 * h);
                let e = (u - cumulative[k] / total).abs();
                worst = worst.max(e);
            }
            assert!(worst < ARC_FRACTION_ACCURACY, "{rotation:?} segment {i}: {worst}");
            // The paper's discrete form: sample at a constant increment, sum the angles.
            let m = 2000;
            let q: Vec<_> = (0..=m).map(|k| s.pose_on_segment(i, k as f64 / m as f64).rotation).collect();
            let mut sum = 0.0;
            for k in 1..=m {
                sum += angle_between(&q[k - 1], &q[k]);
                if k % 200 == 0 {
                    let (u, _) = s.retime(i, k as f64 / m as f64);
                    assert!((u - sum / total).abs() < 1e-5, "discrete Eq. 6 at {k}");
                }
            }
        }
    }
}

#[test]
fn eq6_falls_back_to_the_plain_parameter_without_rotation() {
    let times = [0.0, 1.0, 2.0];
    let poses = [0.0, 1.0, 3.0].map(|x| Isometry3::translation(x, 0.0, 0.0));
    let s = KinematicSpline::new(&times, &poses, &SplineOptions::paper()).unwrap();
    assert_eq!(s.retime(0, 0.37), (0.37, 1.0));
    let p = s.pose(0.5).unwrap();
    assert!(p.translation.vector.iter().all(|c| c.is_finite()));
}

/// The AVX2 build of the batch evaluation and the portable one give the same bits.
#[test]
#[cfg(target_arch = "x86_64")]
fn vector_and_portable_batches_agree_bit_for_bit() {
    if !std::arch::is_x86_feature_detected!("avx2") {
        println!("skipped: this processor has no AVX2");
        return;
    }
    let (times, poses) = keys();
    let ts: Vec<f64> = (0..=1000).map(|k| 2.3 * k as f64 / 1000.0).collect();
    for o in [SplineOptions::paper(), SplineOptions::time_aware(), SplineOptions::c2(), SplineOptions::screw()] {
        let s = KinematicSpline::new(&times, &poses, &o).unwrap();
        let mut a = vec![Isometry3::identity(); ts.len()];
        let mut b = a.clone();
        // SAFETY: AVX2 is present (checked above).
        unsafe { s.emit_poses_avx2(&ts, |k, p| a[k] = p).unwrap() };
        s.emit_poses_portable(&ts, |k, p| b[k] = p).unwrap();
        assert_eq!(a, b, "{o:?}");
    }
}

#[test]
fn uniform_parameters_cover_the_range() {
    let (times, poses) = keys();
    let s = KinematicSpline::new(&times, &poses, &SplineOptions::default()).unwrap();
    let g = s.uniform_parameters(0.1);
    assert_eq!(g.len(), 24);
    assert_eq!(g[0], 0.0);
    assert!((g[23] - 2.3).abs() < 1e-12);
    assert!(s.uniform_parameters(0.0).is_empty());
}
