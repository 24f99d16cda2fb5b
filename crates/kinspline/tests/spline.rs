//! The identities the spline must satisfy, in every mode.

mod common;

use common::*;
use kinspline::continuity::report;
use kinspline::slerp::{angle_between, rotvec};
use kinspline::{
    Closure, EndCondition, Error, HamReference, KinematicSpline, OutOfRange, RotationMode, SplineOptions,
    Synchronisation, TranslationMode, AXIS_MIN_ANGLE,
};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Points per segment at which curves are compared.
const PROBES: usize = 13;

fn probes(spline: &KinematicSpline) -> Vec<f64> {
    let k = spline.knots();
    let mut out = Vec::new();
    for w in k.windows(2) {
        for j in 0..PROBES {
            out.push(w[0] + (w[1] - w[0]) * (j as f64 + 0.5) / PROBES as f64);
        }
    }
    out
}

#[test]
fn passes_through_every_key_in_every_mode() {
    let times = uneven_times();
    let keys = keys(&times);
    for (name, o) in open_modes() {
        let s = build(&times, &keys, &o);
        for (t, k) in times.iter().zip(&keys) {
            let (a, d) = pose_error(&s.pose(*t).unwrap(), k);
            assert!(a < 1e-12 && d < 1e-12, "{name} at t={t}: {a} rad, {d}");
        }
    }
    let period = 2.0 * std::f64::consts::PI;
    let ct: Vec<f64> = (0..7).map(|i| i as f64 * period / 7.0 + 0.05 * (i as f64).sin()).collect();
    let ck: Vec<_> = ct.iter().map(|&t| cyclic(t)).collect();
    for (name, o) in closed_modes(period) {
        let s = build(&ct, &ck, &o);
        for (t, k) in ct.iter().zip(&ck) {
            let (a, d) = pose_error(&s.pose(*t).unwrap(), k);
            assert!(a < 1e-12 && d < 1e-12, "{name} at t={t}: {a} rad, {d}");
        }
        // The closing knot reproduces the first key, and evaluation wraps.
        let (a, d) = pose_error(&s.pose(ct[0] + period).unwrap(), &ck[0]);
        assert!(a < 1e-12 && d < 1e-12, "{name} closing knot");
        let (a, d) = pose_error(&s.pose(ct[2] + 3.0 * period).unwrap(), &ck[2]);
        assert!(a < 1e-11 && d < 1e-10, "{name} wrapped");
    }
}

#[test]
fn quaternions_stay_unit() {
    let times = uneven_times();
    let keys = keys(&times);
    for (name, o) in open_modes() {
        let s = build(&times, &keys, &o);
        for t in probes(&s) {
            let q = s.pose(t).unwrap().rotation;
            assert!((q.coords.norm() - 1.0).abs() < 1e-12, "{name} at {t}");
        }
    }
}

/// Largest relative jump of angular and linear velocity over the knots.
fn worst_c1(s: &KinematicSpline) -> (f64, f64) {
    report(s)
        .iter()
        .fold((0.0, 0.0), |(a, b), k| (f64::max(a, k.angular_velocity_jump), f64::max(b, k.linear_velocity_jump)))
}

#[test]
fn c1_at_every_knot_where_the_construction_is_c1() {
    let times = uneven_times();
    let keys = keys(&times);
    for (name, o) in open_modes() {
        let s = build(&times, &keys, &o);
        for k in report(&s) {
            assert!(k.rotation_jump < 1e-12 && k.position_jump < 1e-12, "{name}: C0 at knot {}", k.index);
        }
        if c1_in_time(&o) {
            let (w, v) = worst_c1(&s);
            assert!(w < 1e-6 && v < 1e-6, "{name}: jumps {w} {v}");
        }
    }
    let period = 2.0 * std::f64::consts::PI;
    let ct: Vec<f64> = (0..7).map(|i| i as f64 * period / 7.0 + 0.05 * (i as f64).sin()).collect();
    let ck: Vec<_> = ct.iter().map(|&t| cyclic(t)).collect();
    for (name, o) in closed_modes(period) {
        let s = build(&ct, &ck, &o);
        let r = report(&s);
        assert!(r.iter().any(|k| k.index == 0), "{name}: the closing knot is checked");
        if c1_in_time(&o) {
            let (w, v) = worst_c1(&s);
            assert!(w < 1e-6 && v < 1e-6, "{name}: jumps {w} {v}");
        }
    }
}

/// The paper's Shoemake tangents are C¹ with even spacing and break with uneven spacing; the
/// jump is what the paper calls "artifacts" and is measured here.
#[test]
fn shoemake_is_c1_only_with_even_spacing() {
    let o = SplineOptions {
        translation: TranslationMode::Direct,
        synchronisation: Synchronisation::Off,
        ..SplineOptions::paper()
    };
    let even: Vec<f64> = (0..8).map(|i| i as f64 * 0.4).collect();
    let s = build(&even, &keys(&even), &o);
    let (w, v) = worst_c1(&s);
    assert!(w < 1e-6 && v < 1e-6, "even spacing: {w} {v}");
    let uneven = uneven_times();
    let s = build(&uneven, &keys(&uneven), &o);
    let (w, v) = worst_c1(&s);
    // Interval ratios up to 3.5 in `uneven_times` give velocity jumps of the same order.
    assert!(w > 0.3 && v > 0.3, "uneven spacing should break C1 in time: {w} {v}");
}

/// Eq. 6 re-times each segment by its own arc length, so even with even spacing the
/// translation velocity jumps by about the ratio of neighbouring segment arcs; the cumulative
/// arc mode removes the jump.
#[test]
fn eq6_breaks_c1_where_arc_lengths_differ_and_cumulative_arc_fixes_it() {
    let even: Vec<f64> = (0..8).map(|i| i as f64 * 0.4).collect();
    let k = keys(&even);
    let eq6 = build(&even, &k, &SplineOptions { rotation: RotationMode::TimeAware, ..SplineOptions::paper() });
    let (w, v) = worst_c1(&eq6);
    assert!(w < 1e-6, "rotation stays C1: {w}");
    assert!(v > 0.05, "Eq. 6 translation jump measured: {v}");
    let cum = SplineOptions {
        rotation: RotationMode::TimeAware,
        synchronisation: Synchronisation::CumulativeArc { time_weight: kinspline::DEFAULT_TIME_WEIGHT },
        ..SplineOptions::paper()
    };
    let (w, v) = worst_c1(&build(&even, &k, &cum));
    assert!(w < 1e-6 && v < 1e-6, "cumulative arc: {w} {v}");
}

#[test]
fn c2_modes_are_c2() {
    let times = uneven_times();
    let keys = keys(&times);
    for ends in [EndCondition::Natural, EndCondition::NotAKnot, EndCondition::Reflect] {
        let s = build(&times, &keys, &SplineOptions { ends, ..SplineOptions::c2() });
        for k in report(&s) {
            let a = k.angular_acceleration_jump.expect("C2 has accelerations");
            let l = k.linear_acceleration_jump.expect("direct C2 translation");
            assert!(a < 1e-6 && l < 1e-6, "{ends:?} knot {}: {a} {l}", k.index);
        }
    }
    // Natural ends: zero angular acceleration at both ends.
    let s = build(&times, &keys, &SplineOptions { ends: EndCondition::Natural, ..SplineOptions::c2() });
    for t in [times[0], times[times.len() - 1]] {
        assert!(s.acceleration(t).unwrap().unwrap().angular.norm() < 1e-9);
    }
}

#[test]
fn analytic_derivatives_match_central_differences() {
    let times = uneven_times();
    let keys = keys(&times);
    let mut modes = open_modes();
    let period = 2.0 * std::f64::consts::PI;
    modes.extend(closed_modes(period));
    for (name, o) in modes {
        let (t, k): (Vec<f64>, Vec<Isometry3<f64>>) = if matches!(o.closure, Closure::Closed { .. }) {
            let ct: Vec<f64> = (0..7).map(|i| i as f64 * period / 7.0).collect();
            let ck = ct.iter().map(|&t| cyclic(t)).collect();
            (ct, ck)
        } else {
            (times.clone(), keys.clone())
        };
        let s = build(&t, &k, &o);
        let h = 1e-6;
        for t in probes(&s) {
            let a = s.pose(t - h).unwrap();
            let b = s.pose(t + h).unwrap();
            let w_fd = a.rotation * rotvec(&(a.rotation.inverse() * b.rotation)) / (2.0 * h);
            let v_fd = (b.translation.vector - a.translation.vector) / (2.0 * h);
            let x = s.sample(t).unwrap();
            let scale_w = x.angular_velocity.norm().max(1.0);
            let scale_v = x.linear_velocity.norm().max(1.0);
            assert!(
                (x.angular_velocity - w_fd).norm() < 1e-6 * scale_w,
                "{name} ω at {t}: {} vs {}",
                x.angular_velocity,
                w_fd
            );
            assert!(
                (x.linear_velocity - v_fd).norm() < 1e-6 * scale_v,
                "{name} v at {t}: {} vs {}",
                x.linear_velocity,
                v_fd
            );
            assert!((x.body_angular_velocity - x.pose.rotation.inverse() * x.angular_velocity).norm() < 1e-12);
            // Accelerations in every mode (issue 15, item 7), angular and linear, re-timed (Eq. 6,
            // cumulative arc) or not.
            let acc = s.acceleration(t).unwrap().expect("every mode has accelerations");
            let wa = s.sample(t - h).unwrap().angular_velocity;
            let wb = s.sample(t + h).unwrap().angular_velocity;
            assert!(
                (acc.angular - (wb - wa) / (2.0 * h)).norm() < 1e-5 * acc.angular.norm().max(1.0),
                "{name} α at {t}: {} vs {}",
                acc.angular,
                (wb - wa) / (2.0 * h)
            );
            let l = acc.linear.expect("every mode has a linear acceleration");
            let fd = linear_acceleration_by_differences(&s, &o, t, h);
            assert!((l - fd).norm() < 1e-5 * l.norm().max(1.0), "{name} a at {t}: {l} vs {fd}");
        }
    }
}

/// The body origin's acceleration at `t` by differences of the analytic velocity, step `h`: the
/// central difference, or for a re-timed curve the second-order forward one. A re-timed curve's
/// parameter is a piecewise polynomial in the segment's (the arc table's intervals, with breaks
/// at dyadic fractions where probes can fall, e.g. 0.125); its acceleration is that of the
/// interval a break starts.
fn linear_acceleration_by_differences(s: &KinematicSpline, o: &SplineOptions, t: f64, h: f64) -> Vector3<f64> {
    let v = |x: f64| s.sample(x).unwrap().linear_velocity;
    if o.synchronisation != Synchronisation::Off {
        (4.0 * v(t + h) - 3.0 * v(t) - v(t + 2.0 * h)) / (2.0 * h)
    } else {
        (v(t + h) - v(t - h)) / (2.0 * h)
    }
}

/// The helical translation's linear acceleration where the rotation is near the reference
/// (issue 15, item 7): the keys turn away from the first key by 0.6° per unit, so the
/// reconstruction's blend with the direct curve (1° to 2° from the reference with the default
/// threshold) lies inside segments, with its weight's first and second derivatives in play; the
/// acceleration is held to differences of the analytic velocity densely there, for
/// the paper's preset, its Eq. 6 re-timing switched off, and the two-ends reference.
#[test]
fn helical_acceleration_holds_through_the_blend_near_the_reference() {
    let times: Vec<f64> = (0..6).map(|i| i as f64).collect();
    let step = 0.6_f64.to_radians();
    let keys: Vec<Isometry3<f64>> = times
        .iter()
        .map(|&t| {
            let axis = Vector3::new(1.0, 0.3 * t.sin(), 0.2 * t).normalize();
            let d = Vector3::new(40.0 + 3.0 * t, -20.0 + t * t, 10.0 * (0.5 * t).cos());
            Isometry3::from_parts(Translation3::from(d), UnitQuaternion::from_scaled_axis(axis * (step * t)))
        })
        .collect();
    let paper = SplineOptions::paper();
    let configurations = [
        ("paper", paper),
        ("paper-unsynchronised", SplineOptions { synchronisation: Synchronisation::Off, ..paper }),
        ("paper-ends", SplineOptions { reference: HamReference::Ends, ..paper }),
    ];
    /// Probes per segment: about 0.006° of rotation apart, so the blend's band is crossed by
    /// well over a hundred of them.
    const DENSE: usize = 100;
    let (low, high) = (AXIS_MIN_ANGLE, 2.0 * AXIS_MIN_ANGLE);
    for (name, o) in configurations {
        let s = build(&times, &keys, &o);
        let (h, mut in_blend) = (1e-6, 0);
        for k in 0..5 * DENSE {
            let t = (k as f64 + 0.5) / DENSE as f64;
            let a = s.acceleration(t).unwrap().unwrap().linear.expect("the helical translation has it");
            let fd = linear_acceleration_by_differences(&s, &o, t, h);
            assert!((a - fd).norm() < 1e-5 * a.norm().max(1.0), "{name} a at {t}: {a} vs {fd}");
            let angle = angle_between(&s.pose(t).unwrap().rotation, &keys[0].rotation);
            in_blend += usize::from(angle > low && angle < high);
        }
        assert!(in_blend > 100, "{name}: {in_blend} probes in the blend");
    }
}

fn direction_independent(o: &SplineOptions) -> bool {
    o.translation != TranslationMode::Helical && o.rotation != RotationMode::Shoemake
        || o.translation == TranslationMode::Screw
}

#[test]
fn reversing_the_keys_reverses_the_curve() {
    let times = uneven_times();
    let keys = keys(&times);
    let rt: Vec<f64> = times.iter().rev().map(|t| -t).collect();
    let rk: Vec<Isometry3<f64>> = keys.iter().rev().copied().collect();
    let mut checked = 0;
    for (name, o) in open_modes() {
        if !direction_independent(&o) || o.synchronisation != Synchronisation::Off {
            continue;
        }
        let f = build(&times, &keys, &o);
        let b = build(&rt, &rk, &o);
        for t in probes(&f) {
            let (a, d) = pose_error(&f.pose(t).unwrap(), &b.pose(-t).unwrap());
            assert!(a < 1e-9 && d < 1e-9, "{name} at {t}: {a} {d}");
        }
        checked += 1;
    }
    assert!(checked >= 8, "time-aware, C2 (all three ends) and screw modes checked: {checked}");
}

/// The helical translation relative to both end keys (`HamReference::Ends`) is
/// direction-independent and moves with the keys under a change of the global frame, inside the
/// segments as at the keys, on the C¹ and the C² rotation and the rounded one; the paper's
/// first-key reference is neither.
#[test]
fn the_helical_translation_on_both_ends_is_direction_independent_and_frame_invariant() {
    let times = uneven_times();
    let keys = keys(&times);
    let rt: Vec<f64> = times.iter().rev().map(|t| -t).collect();
    let rk: Vec<Isometry3<f64>> = keys.iter().rev().copied().collect();
    let g = Isometry3::new(Vector3::new(120.0, -40.0, 7.0), Vector3::new(0.3, -1.1, 0.8));
    let moved: Vec<Isometry3<f64>> = keys.iter().map(|p| g * p).collect();
    for base in [SplineOptions::time_aware(), SplineOptions::c2(), kinspline::selection::rounded()] {
        let o = SplineOptions {
            translation: TranslationMode::Helical,
            translation_spline: kinspline::TranslationSpline::CatmullRom,
            synchronisation: Synchronisation::CumulativeArc { time_weight: kinspline::DEFAULT_TIME_WEIGHT },
            reference: kinspline::HamReference::Ends,
            ..base
        };
        let (f, b, m) = (build(&times, &keys, &o), build(&rt, &rk, &o), build(&times, &moved, &o));
        for t in probes(&f) {
            let (a, d) = pose_error(&f.pose(t).unwrap(), &b.pose(-t).unwrap());
            assert!(a < 1e-9 && d < 1e-8, "{:?} reversed at {t}: {a} {d}", base.rotation);
            let (a, d) = pose_error(&(g * f.pose(t).unwrap()), &m.pose(t).unwrap());
            assert!(a < 1e-9 && d < 1e-8, "{:?} moved at {t}: {a} {d}", base.rotation);
        }
        // The first key alone as the reference is not direction-independent.
        let first = SplineOptions { reference: kinspline::HamReference::FirstKey, ..o };
        let (f, b) = (build(&times, &keys, &first), build(&rt, &rk, &first));
        let worst =
            probes(&f).iter().map(|&t| pose_error(&f.pose(t).unwrap(), &b.pose(-t).unwrap()).1).fold(0.0, f64::max);
        assert!(worst > 1e-6, "{:?}: first-key reference forward vs backward differ by {worst}", base.rotation);
    }
}

/// The paper's Q_L rule takes Q_L1 at the first key: reversed keys give another curve.
#[test]
fn the_paper_preset_is_direction_dependent() {
    let times = uneven_times();
    let keys = keys(&times);
    let rt: Vec<f64> = times.iter().rev().map(|t| -t).collect();
    let rk: Vec<Isometry3<f64>> = keys.iter().rev().copied().collect();
    let f = build(&times, &keys, &SplineOptions::paper());
    let b = build(&rt, &rk, &SplineOptions::paper());
    let worst = probes(&f).iter().map(|&t| pose_error(&f.pose(t).unwrap(), &b.pose(-t).unwrap()).1).fold(0.0, f64::max);
    assert!(worst > 1e-3, "paper preset forward vs backward differ by {worst}");
}

#[test]
fn negating_input_quaternions_changes_nothing() {
    let times = uneven_times();
    let keys = keys(&times);
    let negated: Vec<Isometry3<f64>> = keys
        .iter()
        .enumerate()
        .map(|(i, k)| {
            let mut k = *k;
            if i % 3 != 1 {
                k.rotation = UnitQuaternion::new_unchecked(-k.rotation.into_inner());
            }
            k
        })
        .collect();
    for (name, o) in open_modes() {
        let a = build(&times, &keys, &o);
        let b = build(&times, &negated, &o);
        for t in probes(&a) {
            let (x, y) = (a.sample(t).unwrap(), b.sample(t).unwrap());
            let (r, d) = pose_error(&x.pose, &y.pose);
            assert!(r < 1e-12 && d < 1e-9, "{name} at {t}: {r} {d}");
            assert!((x.angular_velocity - y.angular_velocity).norm() < 1e-9, "{name}");
        }
    }
}

fn frame_change() -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(250.0, -40.0, 13.0), UnitQuaternion::from_euler_angles(0.4, -1.1, 2.0))
}

#[test]
fn moving_all_keys_by_a_rigid_transform_moves_the_curve() {
    let g = frame_change();
    let times = uneven_times();
    let keys = keys(&times);
    let moved: Vec<_> = keys.iter().map(|k| g * k).collect();
    for (name, o) in open_modes() {
        // The helical translation is tied to the global origin (Q_L1 is the axis point nearest
        // the origin), so it is not invariant (see `helical_translation_depends_on_the_origin`).
        if o.translation == TranslationMode::Helical {
            continue;
        }
        let a = build(&times, &keys, &o);
        let b = build(&times, &moved, &o);
        for t in probes(&a) {
            let (r, d) = pose_error(&(g * a.pose(t).unwrap()), &b.pose(t).unwrap());
            assert!(r < 1e-9 && d < 1e-9, "{name} at {t}: {r} {d}");
        }
    }
}

#[test]
fn helical_translation_depends_on_the_origin() {
    let g = frame_change();
    let times = uneven_times();
    let keys = keys(&times);
    let moved: Vec<_> = keys.iter().map(|k| g * k).collect();
    let a = build(&times, &keys, &SplineOptions::paper());
    let b = build(&times, &moved, &SplineOptions::paper());
    let worst =
        probes(&a).iter().map(|&t| pose_error(&(g * a.pose(t).unwrap()), &b.pose(t).unwrap()).1).fold(0.0, f64::max);
    // Rotations are invariant; the translation difference is measured and stays bounded.
    assert!(worst > 1e-9, "measured {worst}");
    for t in probes(&a) {
        assert!(pose_error(&(g * a.pose(t).unwrap()), &b.pose(t).unwrap()).0 < 1e-9);
    }
}

#[test]
fn screw_modes_are_invariant_to_the_body_frame() {
    let h =
        Isometry3::from_parts(Translation3::new(-7.0, 3.0, 55.0), UnitQuaternion::from_euler_angles(-0.3, 0.8, 0.1));
    let times = uneven_times();
    let keys = keys(&times);
    let moved: Vec<_> = keys.iter().map(|k| k * h).collect();
    for o in [SplineOptions::screw(), SplineOptions { ends: EndCondition::Natural, ..SplineOptions::screw() }] {
        let a = build(&times, &keys, &o);
        let b = build(&times, &moved, &o);
        for t in probes(&a) {
            let (r, d) = pose_error(&(a.pose(t).unwrap() * h), &b.pose(t).unwrap());
            assert!(r < 1e-9 && d < 1e-9, "at {t}: {r} {d}");
        }
    }
    // So is the rounded screw path with its own rounded rotation (the automatic choice's
    // fallback where the keys cannot judge), and plain ScLERP.
    for o in [kinspline::selection::rounded_screw(), kinspline::selection::screw_path(kinspline::selection::linear())] {
        let a = build(&times, &keys, &o);
        let b = build(&times, &moved, &o);
        for t in probes(&a) {
            let (r, d) = pose_error(&(a.pose(t).unwrap() * h), &b.pose(t).unwrap());
            assert!(r < 1e-9 && d < 1e-9, "{o:?} at {t}: {r} {d}");
        }
    }
    // ... which the direct translation is not, nor the plain straight line.
    for o in [SplineOptions::c2(), kinspline::selection::rounded()] {
        let a = build(&times, &keys, &o);
        let b = build(&times, &moved, &o);
        let worst = probes(&a)
            .iter()
            .map(|&t| pose_error(&(a.pose(t).unwrap() * h), &b.pose(t).unwrap()).1)
            .fold(0.0, f64::max);
        assert!(worst > 1e-6, "{o:?} depends on the body frame: {worst}");
    }
}

/// The helical translation is built from the motions relative to the reference, which a change
/// of body frame leaves unchanged (the reference moves with the keys): the curve is invariant
/// wherever the rotation is far enough from the reference for the helical form alone (here a
/// reference pose about 90° from every key; near the reference the curve blends into the body
/// origin's direct curve, which is not invariant).
#[test]
fn helical_modes_are_invariant_to_the_body_frame_away_from_the_reference() {
    let h =
        Isometry3::from_parts(Translation3::new(-7.0, 3.0, 55.0), UnitQuaternion::from_euler_angles(-0.3, 0.8, 0.1));
    let times = uneven_times();
    let keys = keys(&times);
    let moved: Vec<_> = keys.iter().map(|k| k * h).collect();
    let far =
        Isometry3::from_parts(Translation3::new(5.0, -2.0, 1.0), UnitQuaternion::from_euler_angles(0.0, 0.0, 1.6));
    let helical = SplineOptions { translation: TranslationMode::Helical, ..SplineOptions::time_aware() };
    for o in [SplineOptions::paper(), helical, SplineOptions { rotation: RotationMode::C2, ..helical }] {
        let a = build(&times, &keys, &SplineOptions { reference: HamReference::Pose(far), ..o });
        let b = build(&times, &moved, &SplineOptions { reference: HamReference::Pose(far * h), ..o });
        for t in probes(&a) {
            let (r, d) = pose_error(&(a.pose(t).unwrap() * h), &b.pose(t).unwrap());
            assert!(r < 1e-9 && d < 1e-9, "{o:?} at {t}: {r} {d}");
        }
    }
}

#[test]
fn two_keys_give_a_constant_rate_screw_motion() {
    let a = Isometry3::from_parts(Translation3::new(1.0, 2.0, 3.0), UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3));
    let screw = Isometry3::from_parts(
        Translation3::new(5.0, -2.0, 1.0),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.3, 0.9, -0.2)),
    );
    let b = a * screw;
    for (name, o) in open_modes() {
        if o.reference == kinspline::HamReference::Key(3) {
            continue; // needs more than two keys
        }
        if o.rotation_tangents.tension > 0.0 {
            continue; // a Kochanek–Bartels tension slows the ends down by design
        }
        let s = build(&[0.0, 2.0], &[a, b], &o);
        let w0 = s.sample(0.0).unwrap().angular_velocity;
        for j in 0..=10 {
            let t = 0.2 * j as f64;
            let w = s.sample(t).unwrap().angular_velocity;
            assert!((w - w0).norm() < 1e-9, "{name}: angular velocity constant");
            let (r, _) = pose_error(&s.pose(t).unwrap(), &kinspline::sclerp(&a, &b, t / 2.0));
            assert!(r < 1e-12, "{name}: rotation is the slerp");
        }
        if o.reference == kinspline::HamReference::Key(3) {
            continue; // needs more than two keys
        }
        if matches!(o.translation, TranslationMode::Screw | TranslationMode::ScrewPath)
            || o.translation == TranslationMode::Helical && o.reference == kinspline::HamReference::FirstKey
        {
            for j in 0..=10 {
                let t = 0.2 * j as f64;
                let (_, d) = pose_error(&s.pose(t).unwrap(), &kinspline::sclerp(&a, &b, t / 2.0));
                assert!(d < 1e-9, "{name}: the screw motion at {t}: {d}");
            }
        }
    }
}

/// The documented exception to C² (crate docs, "Known breaks"): at a knot where the body comes to
/// rest (a repeated key), the C² rotation has zero velocity and acceleration on the resting side
/// and an unconstrained acceleration on the other, so ω̇ jumps there; C¹ holds, and C² holds at
/// every other knot.
#[test]
fn c2_rotation_is_c1_not_c2_where_the_body_comes_to_rest() {
    let times = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let mut keys = keys(&times);
    keys[3] = keys[2];
    let s = build(&times, &keys, &SplineOptions::c2());
    for k in report(&s) {
        let jump = k.angular_acceleration_jump.unwrap();
        if k.index == 2 || k.index == 3 {
            // C¹: the body is at rest on both sides (the relative jump of two zeros is meaningless).
            for (seg, at) in [(k.index - 1, 1.0), (k.index, 0.0)] {
                let w = s.sample_on_segment(seg, at).angular_velocity.norm();
                assert!(w < 1e-12, "knot {}: ω = {w} at the resting knot", k.index);
            }
            assert!(jump > 0.1, "knot {}: the resting knot's acceleration jump {jump}", k.index);
        } else {
            assert!(k.angular_velocity_jump < 1e-9, "knot {}: C¹ {}", k.index, k.angular_velocity_jump);
            assert!(jump < 1e-6, "knot {}: C² {jump}", k.index);
        }
    }
}

#[test]
fn identical_consecutive_keys_give_a_stationary_segment() {
    let times = [0.0, 1.0, 2.0, 3.0, 4.0];
    let mut keys = keys(&times);
    keys[2] = keys[1];
    for (name, o) in open_modes() {
        let s = build(&times, &keys, &o);
        for j in 0..=8 {
            let t = 1.0 + j as f64 / 8.0;
            let (r, d) = pose_error(&s.pose(t).unwrap(), &keys[1]);
            assert!(r < 1e-12 && d < 1e-9, "{name} at {t}: {r} {d}");
        }
    }
}

#[test]
fn bad_input_gets_typed_errors_naming_the_key() {
    let times = uneven_times();
    let keys = keys(&times);
    let o = SplineOptions::default();
    assert_eq!(KinematicSpline::new(&times[..1], &keys[..1], &o).unwrap_err(), Error::TooFewKeys { found: 1 });
    assert!(matches!(KinematicSpline::new(&times, &keys[..3], &o), Err(Error::LengthMismatch { .. })));
    let mut t2 = times.clone();
    t2[4] = t2[3];
    assert!(matches!(KinematicSpline::new(&t2, &keys, &o), Err(Error::NotIncreasing { index: 4, .. })));
    t2[4] = f64::NAN;
    assert!(matches!(KinematicSpline::new(&t2, &keys, &o), Err(Error::NonFinite { index: 4, what: "parameter" })));
    let mut k2 = keys.clone();
    k2[2].translation.vector.y = f64::INFINITY;
    assert!(matches!(KinematicSpline::new(&times, &k2, &o), Err(Error::NonFinite { index: 2, what: "translation" })));
    let mut k3 = keys.clone();
    k3[5].rotation = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(0.0, 0.0, 0.0, 0.0));
    assert_eq!(KinematicSpline::new(&times, &k3, &o).unwrap_err(), Error::ZeroQuaternion { index: 5 });
    k3[5].rotation = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(0.5, 0.0, 0.0, 0.0));
    assert!(matches!(KinematicSpline::new(&times, &k3, &o), Err(Error::NotUnitQuaternion { index: 5, .. })));
    // 180° between keys 2 and 3.
    let mut k4 = keys.clone();
    k4[3].rotation = k4[2].rotation * UnitQuaternion::from_scaled_axis(Vector3::x() * std::f64::consts::PI);
    assert!(matches!(KinematicSpline::new(&times, &k4, &o), Err(Error::HalfTurn { first: 2, second: 3, .. })));
    // Out of range: an error by default, clamped on request.
    let s = KinematicSpline::new(&times, &keys, &o).unwrap();
    assert!(matches!(s.pose(-0.1), Err(Error::OutOfRange { .. })));
    assert!(matches!(s.poses(&[0.1, f64::NAN]), Err(Error::NanQuery { index: 1 })));
    let mut short = vec![Isometry3::identity(); 1];
    assert!(matches!(s.poses_into(&[0.1, 0.2], &mut short), Err(Error::OutputLength { queries: 2, outputs: 1 })));
    let c = KinematicSpline::new(&times, &keys, &SplineOptions { outside: OutOfRange::Clamp, ..o }).unwrap();
    assert_eq!(c.pose(-5.0).unwrap(), c.pose(0.0).unwrap());
    // Option combinations that do not exist.
    assert!(matches!(
        KinematicSpline::new(
            &times,
            &keys,
            &SplineOptions { ends: EndCondition::NotAKnot, ..SplineOptions::time_aware() }
        ),
        Err(Error::Unsupported(_))
    ));
    assert!(matches!(
        KinematicSpline::new(
            &times,
            &keys,
            &SplineOptions { closure: Closure::Closed { period: Some(1.0) }, ..SplineOptions::time_aware() }
        ),
        Err(Error::InvalidPeriod { .. })
    ));
    assert_eq!(
        KinematicSpline::new(
            &times,
            &keys,
            &SplineOptions { closure: Closure::Closed { period: None }, ..SplineOptions::time_aware() }
        )
        .unwrap_err(),
        Error::NotClosing
    );
}

#[test]
fn closed_curve_without_period_uses_the_repeated_last_key() {
    let period = 2.0 * std::f64::consts::PI;
    let ct: Vec<f64> = (0..=7).map(|i| i as f64 * period / 7.0).collect();
    let ck: Vec<_> = ct.iter().map(|&t| cyclic(t)).collect();
    let with_period = build(
        &ct[..7],
        &ck[..7],
        &SplineOptions { closure: Closure::Closed { period: Some(period) }, ..SplineOptions::time_aware() },
    );
    let repeated =
        build(&ct, &ck, &SplineOptions { closure: Closure::Closed { period: None }, ..SplineOptions::time_aware() });
    for t in probes(&with_period) {
        let (r, d) = pose_error(&with_period.pose(t).unwrap(), &repeated.pose(t).unwrap());
        assert!(r < 1e-9 && d < 1e-9);
    }
}

#[test]
fn sorted_and_unsorted_batches_agree_with_single_queries() {
    let times = uneven_times();
    let keys = keys(&times);
    let s = build(&times, &keys, &SplineOptions::default());
    let mut q = probes(&s);
    q.push(times[3]);
    q.push(times[7]);
    let single: Vec<_> = q.iter().map(|&t| s.pose(t).unwrap()).collect();
    assert_eq!(s.poses(&q).unwrap(), single);
    let mut sorted = q.clone();
    sorted.sort_by(f64::total_cmp);
    let single_sorted: Vec<_> = sorted.iter().map(|&t| s.pose(t).unwrap()).collect();
    assert_eq!(s.poses(&sorted).unwrap(), single_sorted);
}

#[test]
fn batches_with_few_queries_per_segment_give_the_bits_of_single_queries() {
    // One to nine queries per segment: batches of partly filled lanes (padded four- and
    // eight-lane evaluations) must give exactly the single evaluations, in every mode.
    let times = uneven_times();
    let keys = keys(&times);
    for (name, o) in open_modes() {
        let s = build(&times, &keys, &o);
        let mut q = Vec::new();
        for (i, w) in s.knots().windows(2).enumerate() {
            let count = 1 + i % 9;
            q.extend((0..count).map(|j| w[0] + (w[1] - w[0]) * (j as f64 + 0.3) / count as f64));
        }
        let single: Vec<_> = q.iter().map(|&t| s.pose(t).unwrap()).collect();
        assert_eq!(s.poses(&q).unwrap(), single, "{name}");
        assert_eq!(s.poses_par(&q).unwrap(), single, "{name}");
    }
}

#[test]
fn sorted_queries_many_segments_apart_give_the_bits_of_single_queries() {
    // The sorted walk steps a few segments, then bisects the rest: queries 1 to 1000 segments
    // apart (on both sides of the switch), inside segments and exactly on knots, the last knot
    // included, must land on the segments single queries find.
    let times: Vec<f64> = (0..4_000).map(|i| i as f64 * 0.01 + 0.003 * ((i * 7) % 5) as f64).collect();
    let keys = keys(&times);
    let s = build(&times, &keys, &SplineOptions::c2());
    let mut q = Vec::new();
    let mut k = 0;
    for gap in [1, 3, 47, 48, 49, 50, 97, 300, 1_000].into_iter().cycle().take(60) {
        k += gap;
        if k >= times.len() - 1 {
            break;
        }
        q.push(times[k]);
        q.push(0.6 * times[k] + 0.4 * times[k + 1]);
    }
    q.push(times[times.len() - 1]);
    assert!(q.len() > 20, "the gaps cover the range");
    let single: Vec<_> = q.iter().map(|&t| s.pose(t).unwrap()).collect();
    assert_eq!(s.poses(&q).unwrap(), single);
}

#[test]
fn the_accuracy_on_a_smooth_motion_is_what_a_cubic_gives() {
    // Keys every 0.1 of the smooth test motion: all C1/C2 modes should be within ~1e-3 rad.
    let times: Vec<f64> = (0..=30).map(|i| i as f64 * 0.1).collect();
    let keys = keys(&times);
    for (name, o) in open_modes() {
        if matches!(o.rotation_tangents.rule, kinspline::TangentRule::Chord | kinspline::TangentRule::Rounded)
            || o.rotation_tangents.tension > 0.0
        {
            continue; // piecewise linear and tensed tangents are not cubic-accurate by design
        }
        let s = build(&times, &keys, &o);
        let mut worst: (f64, f64) = (0.0, 0.0);
        for j in 0..300 {
            let t = 0.005 + j as f64 * 0.01;
            let (r, d) = pose_error(&s.pose(t).unwrap(), &motion(t));
            worst = (worst.0.max(r), worst.1.max(d));
        }
        // The helical translation measured from the global origin (identity reference) carries
        // the axis location 30 units away through the interpolation and is the least accurate.
        let max_d = if o.reference == kinspline::HamReference::Identity { 0.2 } else { 0.1 };
        assert!(worst.0 < 2e-3 && worst.1 < max_d, "{name}: {worst:?}");
    }
}

#[test]
fn a_179_9_degree_step_goes_the_short_way() {
    let times = [0.0, 1.0, 2.0];
    let step = UnitQuaternion::from_scaled_axis(Vector3::x() * 179.9f64.to_radians());
    let q0 = UnitQuaternion::from_euler_angles(0.2, 0.1, -0.3);
    let keys = [q0, q0 * step, q0 * step * UnitQuaternion::from_scaled_axis(Vector3::x() * 0.2)]
        .map(|q| Isometry3::from_parts(Translation3::identity(), q));
    for (name, o) in open_modes() {
        let Ok(s) = KinematicSpline::new(&times, &keys, &o) else {
            continue;
        };
        // The body-frame rotation vector from key 0 to the middle of the first segment turns
        // about +x (the short way), not about −x.
        let mid = s.pose(0.5).unwrap();
        let r = rotvec(&(q0.inverse() * mid.rotation));
        assert!(
            r.x > 0.0 && (angle_between(&mid.rotation, &keys[0].rotation) - 89.95f64.to_radians()).abs() < 0.5,
            "{name}: {r}"
        );
    }
}

/// The default (automatic choice) is direction-independent and invariant to the global frame,
/// as every candidate it picks from is and its left-out keys are symmetric.
#[test]
fn the_default_is_direction_independent_and_frame_invariant() {
    let times: Vec<f64> = (0..40).map(|i| i as f64 * 0.08 + 0.01 * ((i * 7) % 5) as f64).collect();
    let keys = keys(&times);
    let (f, name) = KinematicSpline::auto(&times, &keys).unwrap();
    let rt: Vec<f64> = times.iter().rev().map(|t| -t).collect();
    let rk: Vec<Isometry3<f64>> = keys.iter().rev().copied().collect();
    let (b, name_b) = KinematicSpline::auto(&rt, &rk).unwrap();
    assert_eq!(name, name_b);
    let g = frame_change();
    let moved: Vec<_> = keys.iter().map(|k| g * k).collect();
    let (m, name_m) = KinematicSpline::auto(&times, &moved).unwrap();
    assert_eq!(name, name_m);
    for t in probes(&f) {
        let (r, d) = pose_error(&f.pose(t).unwrap(), &b.pose(-t).unwrap());
        assert!(r < 1e-9 && d < 1e-9, "reversal at {t}: {r} {d}");
        let (r, d) = pose_error(&(g * f.pose(t).unwrap()), &m.pose(t).unwrap());
        assert!(r < 1e-9 && d < 1e-8, "frame at {t}: {r} {d}");
    }
}

/// The fast paths (precomputed first de Casteljau level, sorted walk, parallel chunks) agree
/// with the straightforward evaluation everywhere, in every mode, sorted or not.
#[test]
fn fast_paths_agree_with_the_straightforward_evaluation() {
    let times: Vec<f64> = (0..200).map(|i| i as f64 * 0.05 + 0.01 * ((i * 13) % 7) as f64).collect();
    let keys = keys(&times);
    let (a, b) = (times[0], times[times.len() - 1]);
    let sorted: Vec<f64> = (0..20_000).map(|k| a + (b - a) * k as f64 / 19_999.0).collect();
    let mut shuffled = sorted.clone();
    // A fixed permutation (multiplicative stride, coprime with the length).
    shuffled = (0..shuffled.len()).map(|k| shuffled[(k * 7919) % sorted.len()]).collect();
    let mut modes = open_modes();
    modes.push(("auto", kinspline::selection::choose(&times, &keys).unwrap().1));
    for (name, o) in modes.clone() {
        check_fast_paths(name, &build(&times, &keys, &o), &sorted, &shuffled);
    }
    // Large steps (up to ~140° between keys, about a wandering axis), where the fast kernels
    // leave their series for the half-angle reductions and the C library fallbacks.
    let coarse: Vec<f64> = (0..12).map(|i| i as f64 + 0.2 * ((i * 5) % 3) as f64).collect();
    let wild: Vec<Isometry3<f64>> = coarse
        .iter()
        .map(|&t| {
            let r = Vector3::new(2.4 * t, 0.8 * (1.1 * t).sin(), 0.5 * (0.3 * t).cos());
            Isometry3::from_parts(Translation3::new(10.0 * t, t * t, -t), UnitQuaternion::from_scaled_axis(r))
        })
        .collect();
    let (a, b) = (coarse[0], coarse[coarse.len() - 1]);
    let sorted: Vec<f64> = (0..5_000).map(|k| a + (b - a) * k as f64 / 4_999.0).collect();
    let shuffled: Vec<f64> = (0..sorted.len()).map(|k| sorted[(k * 7919) % sorted.len()]).collect();
    for (name, o) in modes {
        check_fast_paths(name, &build(&coarse, &wild, &o), &sorted, &shuffled);
    }
}

/// Batch, parallel and single evaluations against the straightforward one (1e-12 rad and
/// 1e-12 of the translation's scale), and parallel batches bit for bit against sequential ones.
fn check_fast_paths(name: &str, s: &KinematicSpline, sorted: &[f64], shuffled: &[f64]) {
    for q in [sorted, shuffled] {
        let fast = s.poses(q).unwrap();
        let par = s.poses_par(q).unwrap();
        for ((t, f), p) in q.iter().zip(&fast).zip(&par) {
            let slow = s.pose_straightforward(*t).unwrap();
            let scale = slow.translation.vector.norm().max(1.0);
            let (r, d) = pose_error(f, &slow);
            assert!(r < 1e-12 && d < 1e-12 * scale, "{name} at {t}: {r} {d}");
            assert_eq!(f, p, "{name}: parallel result identical");
            assert_eq!(*f, s.pose(*t).unwrap(), "{name}: batch and single evaluation identical");
        }
        let mut into = vec![Isometry3::identity(); q.len()];
        s.poses_into(q, &mut into).unwrap();
        assert_eq!(into, fast, "{name}: poses_into identical");
        let samples = s.samples_par(q).unwrap();
        assert_eq!(samples, s.samples(q).unwrap(), "{name}");
    }
}
