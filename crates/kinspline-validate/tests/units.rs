//! The automatic choice does not depend on the units a lab records in, nor on the direction of
//! the motion: the same keys with the parameter in milliseconds or in frame numbers, an
//! angle in radians instead of degrees, the lengths in metres instead of millimetres, or the
//! keys in reverse order give the same choice (the rules between the candidates compare errors
//! of one kind with each other; the only fixed amount, the rounding-level test for repeated keys,
//! `STATIONARY_RELATIVE_DISTANCE`, is far below any measured motion in any of these units).
//! Checked on every generated family, at its committed seed and at a fresh one.

use kinspline::selection::{choose_explained, Choice};
use kinspline::{Closure, KinematicSpline};
use kinspline_validate::families::{all, fresh, Body, Family, Protocol, FRESH_SEED};
use kinspline_validate::study::decimate;
use nalgebra::{Isometry3, Translation3};

/// The keys the automatic choice sees for `body` under the family's protocol: every K-th
/// pose and the last (decimated), or every pose (static scans).
fn keys(f: &Family, body: &Body) -> (Vec<f64>, Vec<Isometry3<f64>>) {
    let idx: Vec<usize> = match f.protocol {
        Protocol::Decimate(k) => decimate(body.times.len(), k).keys,
        Protocol::LeaveOneOut => (0..body.times.len()).collect(),
    };
    (idx.iter().map(|&i| body.times[i]).collect(), idx.iter().map(|&i| body.poses[i]).collect())
}

/// What must not change: the choice's name, the candidates its parts came from, and the rules
/// that fired.
fn summary(c: &Choice) -> String {
    format!(
        "{} (rotation from {}, translation from {}; untested {}, plain at the keys' spacing {:?}, C¹ at the keys' spacing {}, excursion overruled {:?})",
        c.name,
        c.rotation_from,
        c.translation_from,
        c.segments_untested,
        c.plain_at_the_keys_spacing,
        c.c1_at_the_keys_spacing,
        c.excursion_overruled
    )
}

/// The changes: the parameter scaled and shifted (a negative scale: the keys reversed), the
/// lengths scaled.
const CHANGES: [(&str, f64, f64, f64); 5] = [
    ("in milliseconds", 1000.0, 0.0, 1.0),
    ("in frame numbers from 250", 100.0, 250.0, 1.0),
    ("in radians", std::f64::consts::PI / 180.0, 0.0, 1.0),
    ("in metres", 1.0, 0.0, 1e-3),
    ("reversed", -1.0, 0.0, 1.0),
];

/// Agreement of the curve in other units with the curve itself, back in the original units
/// (radians, and relative to the origin's distance from zero or 1 mm): rounding of the
/// parameter's and the lengths' scaling through the construction, far below any error of
/// interpolation.
const SAME_CURVE: f64 = 1e-9;

/// Parameters inside every segment of `t` (at a third and two thirds of each), where an error
/// of the construction shows that the keys cannot.
fn inside_the_segments(t: &[f64]) -> Vec<f64> {
    t.windows(2).flat_map(|w| [w[0] + (w[1] - w[0]) / 3.0, w[0] + 2.0 * (w[1] - w[0]) / 3.0]).collect()
}

#[test]
fn the_choice_is_the_same_in_any_units_and_either_direction() {
    let mut failures = Vec::new();
    let families = all().into_iter().chain(fresh(FRESH_SEED + 7));
    let mut checked = 0;
    for f in families {
        for body in &f.bodies {
            let (t, p) = keys(&f, body);
            let choice = choose_explained(&t, &p, Closure::Open).unwrap();
            let base = summary(&choice);
            let probes = inside_the_segments(&t);
            let expected = KinematicSpline::new(&t, &p, &choice.options).unwrap().poses(&probes).unwrap();
            for (unit, scale, shift, length) in CHANGES {
                // A negative scale reverses the keys' order, so that the parameter still increases.
                let mut order: Vec<usize> = (0..t.len()).collect();
                if scale < 0.0 {
                    order.reverse();
                }
                let ts: Vec<f64> = order.iter().map(|&i| t[i] * scale + shift).collect();
                let ps: Vec<Isometry3<f64>> = order
                    .iter()
                    .map(|&i| {
                        Isometry3::from_parts(Translation3::from(p[i].translation.vector * length), p[i].rotation)
                    })
                    .collect();
                let choice = choose_explained(&ts, &ps, Closure::Open).unwrap();
                let other = summary(&choice);
                if other != base {
                    failures.push(format!("{} {} {unit}: {other}, not {base}", f.name, body.name));
                    continue;
                }
                let moved = KinematicSpline::new(&ts, &ps, &choice.options).unwrap();
                for (&u, a) in probes.iter().zip(&expected) {
                    let b = moved.pose(u * scale + shift).unwrap();
                    let angle = a.rotation.angle_to(&b.rotation);
                    let distance = (a.translation.vector - b.translation.vector / length).norm();
                    let size = a.translation.vector.norm().max(1.0);
                    if angle > SAME_CURVE || distance > SAME_CURVE * size {
                        failures
                            .push(format!("{} {} {unit} at {u}: {angle:e} rad, {distance:e} mm", f.name, body.name));
                        break;
                    }
                }
            }
            checked += 1;
        }
    }
    println!("{checked} bodies checked");
    assert!(failures.is_empty(), "{failures:#?}");
}
