//! Property tests over random key sets: the identities of the spline hold for any keys, not
//! only the hand-made ones.

mod common;

use common::{open_modes, pose_error};
use kinspline::{KinematicSpline, RotationMode, SplineOptions, Synchronisation, TranslationMode};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// Random keys: 2–9 keys, steps of up to ~70° and 100 length units, spacing ratios up to 20.
fn key_sets() -> impl Strategy<Value = (Vec<f64>, Vec<Isometry3<f64>>)> {
    (2usize..10).prop_flat_map(|n| {
        (
            prop::collection::vec(0.05f64..1.0, n),
            prop::collection::vec(prop::array::uniform3(-0.7f64..0.7), n),
            prop::collection::vec(prop::array::uniform3(-100.0f64..100.0), n),
            prop::array::uniform3(-3.0f64..3.0),
        )
            .prop_map(|(gaps, steps, moves, start)| {
                let mut t = 0.0;
                let mut q = UnitQuaternion::from_scaled_axis(Vector3::from(start));
                let mut p = Vector3::zeros();
                let mut times = Vec::new();
                let mut poses = Vec::new();
                for ((g, r), d) in gaps.iter().zip(&steps).zip(&moves) {
                    times.push(t);
                    poses.push(Isometry3::from_parts(Translation3::from(p), q));
                    t += g;
                    q = UnitQuaternion::from_scaled_axis(Vector3::from(*r)) * q;
                    p += Vector3::from(*d);
                }
                (times, poses)
            })
    })
}

fn probes(times: &[f64]) -> Vec<f64> {
    times.windows(2).flat_map(|w| (1..6).map(move |j| w[0] + (w[1] - w[0]) * j as f64 / 6.0)).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn keys_are_interpolated_and_quaternions_stay_unit((times, poses) in key_sets()) {
        for (name, o) in open_modes() {
            if let kinspline::HamReference::Key(k) = o.reference { if k >= times.len() { continue; } }
            let s = match KinematicSpline::new(&times, &poses, &o) {
                Ok(s) => s,
                Err(kinspline::Error::C2NotConverged) => continue,
                Err(e) => return Err(TestCaseError::fail(format!("{name}: {e}"))),
            };
            for (t, k) in times.iter().zip(&poses) {
                let (a, d) = pose_error(&s.pose(*t).unwrap(), k);
                prop_assert!(a < 1e-12 && d < 1e-9, "{} at {}: {} {}", name, t, a, d);
            }
            for t in probes(&times) {
                let p = s.pose(t).unwrap();
                prop_assert!((p.rotation.coords.norm() - 1.0).abs() < 1e-12);
                prop_assert!(p.translation.vector.iter().all(|c| c.is_finite()), "{}", name);
            }
        }
    }

    #[test]
    fn sign_of_input_quaternions_does_not_matter((times, poses) in key_sets(), mask in any::<u16>()) {
        let flipped: Vec<_> = poses.iter().enumerate().map(|(i, p)| {
            let mut p = *p;
            if mask >> (i % 16) & 1 == 1 { p.rotation = UnitQuaternion::new_unchecked(-p.rotation.into_inner()); }
            p
        }).collect();
        for o in [SplineOptions::paper(), SplineOptions::time_aware(), SplineOptions::screw(), SplineOptions::c2()] {
            let (Ok(a), Ok(b)) = (KinematicSpline::new(&times, &poses, &o), KinematicSpline::new(&times, &flipped, &o)) else { continue };
            for t in probes(&times) {
                let (r, d) = pose_error(&a.pose(t).unwrap(), &b.pose(t).unwrap());
                prop_assert!(r < 1e-12 && d < 1e-9);
            }
        }
    }

    #[test]
    fn reversal_and_rigid_motion_of_the_keys((times, poses) in key_sets(), g in (prop::array::uniform3(-3.0f64..3.0), prop::array::uniform3(-500.0f64..500.0))) {
        let g = Isometry3::from_parts(Translation3::from(Vector3::from(g.1)), UnitQuaternion::from_scaled_axis(Vector3::from(g.0)));
        let rt: Vec<f64> = times.iter().rev().map(|t| -t).collect();
        let rk: Vec<_> = poses.iter().rev().copied().collect();
        let moved: Vec<_> = poses.iter().map(|p| g * p).collect();
        for o in [SplineOptions::time_aware(), SplineOptions::screw(), SplineOptions::c2(),
                  SplineOptions { synchronisation: Synchronisation::Off, rotation: RotationMode::C2, translation: TranslationMode::Direct, ends: kinspline::EndCondition::Natural, ..SplineOptions::paper() }] {
            let (Ok(f), Ok(b), Ok(m)) = (KinematicSpline::new(&times, &poses, &o), KinematicSpline::new(&rt, &rk, &o), KinematicSpline::new(&times, &moved, &o)) else { continue };
            for t in probes(&times) {
                let (r, d) = pose_error(&f.pose(t).unwrap(), &b.pose(-t).unwrap());
                prop_assert!(r < 1e-9 && d < 1e-9, "reversal {:?}: {} {}", o.rotation, r, d);
                let (r, d) = pose_error(&(g * f.pose(t).unwrap()), &m.pose(t).unwrap());
                prop_assert!(r < 1e-9 && d < 1e-8, "rigid motion {:?}: {} {}", o.rotation, r, d);
            }
        }
    }
}
