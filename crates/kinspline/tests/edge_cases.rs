//! Numerical edge cases, each handled by a documented rule (docs/errors.md).

mod common;

use common::{open_modes, pose_error};
use kinspline::slerp::angle_between;
use kinspline::{Error, KinematicSpline, SplineOptions};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

fn iso(r: Vector3<f64>, d: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(d), UnitQuaternion::from_scaled_axis(r))
}

fn all_finite(p: &Isometry3<f64>) -> bool {
    p.rotation.coords.iter().chain(p.translation.vector.iter()).all(|c| c.is_finite())
}

#[test]
fn keys_1e_12_rad_apart() {
    let q0 = UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1);
    let keys: Vec<_> = (0..5)
        .map(|i| {
            Isometry3::from_parts(
                Translation3::new(i as f64, 0.0, 0.0),
                q0 * UnitQuaternion::from_scaled_axis(Vector3::x() * (1e-12 * i as f64)),
            )
        })
        .collect();
    let times = [0.0, 1.0, 2.0, 3.0, 4.0];
    for (name, o) in open_modes() {
        let s = KinematicSpline::new(&times, &keys, &o).unwrap_or_else(|e| panic!("{name}: {e}"));
        for j in 0..=40 {
            let t = j as f64 * 0.1;
            let x = s.sample(t).unwrap();
            assert!(all_finite(&x.pose) && x.angular_velocity.iter().all(|c| c.is_finite()), "{name} at {t}");
            assert!(angle_between(&x.pose.rotation, &q0) < 1e-11, "{name} at {t}");
        }
    }
}

#[test]
fn a_key_rotation_of_exactly_pi() {
    // A key at exactly 180° from the identity (w = 0), reached in steps of 60°.
    let times = [0.0, 1.0, 2.0, 3.0];
    let keys: Vec<_> =
        (0..4).map(|i| iso(Vector3::z() * (std::f64::consts::PI * i as f64 / 3.0), Vector3::zeros())).collect();
    assert!(keys[3].rotation.w.abs() < 1e-15, "w = 0: exactly a half turn from the identity");
    for (name, o) in open_modes() {
        let s = KinematicSpline::new(&times, &keys, &o).unwrap_or_else(|e| panic!("{name}: {e}"));
        let p = s.pose(3.0).unwrap();
        assert!(angle_between(&p.rotation, &keys[3].rotation) < 1e-12, "{name}");
        assert!(all_finite(&s.pose(2.5).unwrap()), "{name}");
    }
}

#[test]
fn exactly_a_half_turn_between_keys_is_refused_and_just_under_is_fine() {
    let times = [0.0, 1.0];
    let a = Isometry3::identity();
    let half = Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::new_unchecked(Quaternion::new(0.0, 1.0, 0.0, 0.0)),
    );
    assert!(matches!(
        KinematicSpline::new(&times, &[a, half], &SplineOptions::default()),
        Err(Error::HalfTurn { first: 0, second: 1, .. })
    ));
    let under = iso(Vector3::x() * (std::f64::consts::PI - 1e-5), Vector3::zeros());
    let s = KinematicSpline::new(&times, &[a, under], &SplineOptions::default()).unwrap();
    let mid = s.pose(0.5).unwrap();
    assert!((angle_between(&mid.rotation, &a.rotation) - (std::f64::consts::PI - 1e-5) / 2.0).abs() < 1e-9);
}

#[test]
fn very_short_and_very_long_series() {
    // Two keys: a constant-rate screw motion (also in tests/spline.rs); here with 1e9 mm.
    let a = iso(Vector3::zeros(), Vector3::new(1e9, -1e9, 5e8));
    let b = iso(Vector3::new(0.0, 0.4, 0.0), Vector3::new(1e9 + 10.0, -1e9, 5e8));
    let s = KinematicSpline::new(&[0.0, 1.0], &[a, b], &SplineOptions::default()).unwrap();
    let (r, d) = pose_error(&s.pose(1.0).unwrap(), &b);
    // f64 resolution at 1e9 is ~1e-7.
    assert!(r < 1e-12 && d < 1e-6, "{r} {d}");
    // 10⁷ keys, time-aware (O(N) build).
    let n = 10_000_000;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * 0.005).collect();
    let keys: Vec<_> = times
        .iter()
        .map(|&t| {
            iso(Vector3::new(0.5 * (0.7 * t).sin(), 0.2 * (1.3 * t).cos(), 0.1), Vector3::new(t, (0.1 * t).sin(), 0.0))
        })
        .collect();
    let s = KinematicSpline::new(&times, &keys, &SplineOptions::time_aware()).unwrap();
    for &i in &[0usize, 1, n / 2, n - 2, n - 1] {
        let (r, d) = pose_error(&s.pose(times[i]).unwrap(), &keys[i]);
        assert!(r < 1e-12 && d < 1e-9, "key {i}");
    }
    assert!(all_finite(&s.pose(times[n / 3] + 0.0025).unwrap()));
}

#[test]
fn parameters_near_1e15_and_spacing_near_resolution() {
    let base = 1e15;
    // ulp(1e15) = 0.125: spacing of a few ulps.
    let times = [base, base + 0.25, base + 0.5, base + 1.0];
    let keys: Vec<_> =
        (0..4).map(|i| iso(Vector3::new(0.1 * i as f64, 0.0, 0.0), Vector3::new(i as f64, 0.0, 0.0))).collect();
    for (name, o) in open_modes() {
        let s = KinematicSpline::new(&times, &keys, &o).unwrap_or_else(|e| panic!("{name}: {e}"));
        for (t, k) in times.iter().zip(&keys) {
            let (r, d) = pose_error(&s.pose(*t).unwrap(), k);
            assert!(r < 1e-12 && d < 1e-9, "{name}");
        }
        assert!(all_finite(&s.pose(base + 0.375).unwrap()), "{name}");
    }
    // Two keys one ulp apart at 1.0: velocities are huge but finite.
    let t1 = 1.0 + f64::EPSILON;
    let s = KinematicSpline::new(&[1.0, t1], &keys[..2], &SplineOptions::default()).unwrap();
    let x = s.sample(1.0).unwrap();
    assert!(x.angular_velocity.norm().is_finite() && x.angular_velocity.norm() > 1e14);
    assert!(pose_error(&s.pose(t1).unwrap(), &keys[1]).0 < 1e-12);
}

#[test]
fn values_beyond_the_magnitude_limit_are_refused() {
    let a = iso(Vector3::zeros(), Vector3::new(1e151, 0.0, 0.0));
    let b = iso(Vector3::zeros(), Vector3::zeros());
    assert_eq!(
        KinematicSpline::new(&[0.0, 1.0], &[a, b], &SplineOptions::default()).unwrap_err(),
        Error::TooLarge { index: 0 }
    );
    assert_eq!(
        KinematicSpline::new(&[0.0, 1e200], &[b, b], &SplineOptions::default()).unwrap_err(),
        Error::TooLarge { index: 1 }
    );
}

/// The screw path with the piecewise rule is plain ScLERP between consecutive keys, and with
/// the rounded rule it is ScLERP outside the corners (the middle half of every segment), beside
/// any rotation curve: the body origin's path does not depend on the rotation mode.
#[test]
fn the_screw_path_with_piecewise_or_rounded_tangents_is_sclerp_between_the_corners() {
    let times = [0.0, 1.0, 2.5, 3.0];
    let keys: Vec<Isometry3<f64>> = times
        .iter()
        .map(|&t| Isometry3::new(Vector3::new(t, t * t, 0.0), Vector3::new(0.0, 0.2 * t, 0.3 * t)))
        .collect();
    for (tangents, corners) in [(kinspline::Tangents::CHORD, false), (kinspline::Tangents::ROUNDED, true)] {
        for base in [SplineOptions::c2(), SplineOptions::time_aware()] {
            let o = SplineOptions { translation_tangents: tangents, ..kinspline::selection::screw_path(base) };
            let s = KinematicSpline::new(&times, &keys, &o).unwrap();
            for i in 0..3 {
                let (a, b) = (times[i], times[i + 1]);
                for u in [0.0, 0.02, 0.3, 0.5, 0.7, 0.98, 1.0] {
                    let want = kinspline::sclerp(&keys[i], &keys[i + 1], u).translation.vector;
                    let got = s.pose(a + u * (b - a)).unwrap().translation.vector;
                    let off = (got - want).norm();
                    // In a corner (within an eighth of the shorter segment of an interior key) the
                    // rounded path leaves the screw motion.
                    let in_corner = corners && ((u == 0.02 && i > 0) || (u == 0.98 && i < 2));
                    assert_eq!(off > 1e-9, in_corner, "{tangents:?} segment {i} at {u}: {off}");
                }
            }
        }
    }
}
