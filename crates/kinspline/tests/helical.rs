//! The helical-axis translation between the keys: dense sampling inside every segment, on the
//! review's repro key sets (`tests/data/helical/`, generated) and on random key sets.

mod common;

use kinspline::{
    continuity, helical_series, relative_motion, HamReference, KinematicSpline, RotationMode, SplineOptions,
    Synchronisation, TranslationMode, AXIS_MIN_ANGLE,
};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// A key table of the repro folder: `time,qw,qx,qy,qz,x,y,z`.
fn repro(name: &str) -> (Vec<f64>, Vec<Isometry3<f64>>) {
    let path = format!("{}/tests/data/helical/{name}.csv", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let (mut times, mut poses) = (Vec::new(), Vec::new());
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        times.push(v[0]);
        let q = UnitQuaternion::from_quaternion(Quaternion::new(v[1], v[2], v[3], v[4]));
        poses.push(Isometry3::from_parts(Translation3::new(v[5], v[6], v[7]), q));
    }
    (times, poses)
}

/// Every configuration with a helical translation.
fn helical_modes() -> Vec<(&'static str, SplineOptions)> {
    let ta = SplineOptions { translation: TranslationMode::Helical, ..SplineOptions::time_aware() };
    vec![
        ("paper", SplineOptions::paper()),
        ("time-aware-helical", ta),
        ("time-aware-helical-eq6", SplineOptions { synchronisation: Synchronisation::ArcFraction, ..ta }),
        ("c2-helical", SplineOptions { rotation: RotationMode::C2, ..ta }),
        ("helical-identity-reference", SplineOptions { reference: HamReference::Identity, ..ta }),
    ]
}

/// Queries per segment for the dense checks: 10⁴, as the repro (0.1 ms steps over 1 s
/// segments).
const PER_SEGMENT: usize = 10_000;

/// The largest ratio, over consecutive dense samples, of the position step to what the local
/// speed allows: `|p(b) − p(a)| / (SPEED_MARGIN · max(|ṗ(a)|, |ṗ(b)|) · (b − a) + floor)`. A smooth
/// curve sampled this densely stays well below 1; a jump of any size relative to the local speed
/// exceeds it. `floor` is rounding: 1e-9 of the largest coordinate.
fn worst_step(spline: &KinematicSpline) -> (f64, f64) {
    /// The speed may change between two samples 1e-4 of a segment apart; 1.5 leaves room for a
    /// speed that grows by half within one step (far more than any smooth curve here does).
    const SPEED_MARGIN: f64 = 1.5;
    let k = spline.knots();
    let scale = spline.keys().iter().map(|p| p.translation.vector.amax()).fold(1.0, f64::max);
    let floor = 1e-9 * scale;
    let mut worst = (0.0, f64::NAN);
    for i in 0..spline.segments() {
        // The last sample is the knot itself: `k[i] + (k[i + 1] − k[i])` can round past it.
        let ts: Vec<f64> = (0..=PER_SEGMENT)
            .map(|j| (k[i] + (k[i + 1] - k[i]) * j as f64 / PER_SEGMENT as f64).min(k[i + 1]))
            .collect();
        let samples = spline.samples(&ts).unwrap();
        for (j, w) in samples.windows(2).enumerate() {
            let step = (w[1].pose.translation.vector - w[0].pose.translation.vector).norm();
            let speed = w[0].linear_velocity.norm().max(w[1].linear_velocity.norm());
            let ratio = step / (SPEED_MARGIN * speed * (ts[j + 1] - ts[j]) + floor);
            if ratio > worst.0 {
                worst = (ratio, ts[j]);
            }
        }
    }
    worst
}

#[test]
fn no_jumps_inside_segments_on_the_repro_keys() {
    // flex: 71 mm step at t = 2.129 before; bigphi: 26.8 mm at 3.529; knee: 0.355 mm at 1.964.
    for file in ["flex", "bigphi", "knee", "slide", "walk", "turn", "small"] {
        let (times, poses) = repro(file);
        for (name, o) in helical_modes() {
            let s = KinematicSpline::new(&times, &poses, &o).unwrap();
            let (ratio, at) = worst_step(&s);
            assert!(ratio < 1.0, "{file} {name}: a step {ratio:.3e}× what the speed allows near t = {at}");
        }
    }
}

#[test]
fn every_key_is_reproduced_in_every_helical_mode() {
    for file in ["flex", "bigphi", "knee", "slide", "walk", "turn", "small"] {
        let (times, poses) = repro(file);
        for (name, o) in helical_modes() {
            let s = KinematicSpline::new(&times, &poses, &o).unwrap();
            for (t, p) in times.iter().zip(&poses) {
                let got = s.pose(*t).unwrap().translation.vector;
                let err = (got - p.translation.vector).norm();
                assert!(err < 1e-9 * p.translation.vector.norm().max(1.0), "{file} {name} t = {t}: {err:e}");
            }
        }
    }
}

#[test]
fn small_rotations_keep_the_straight_line() {
    // slide: a 0.1–0.3° wobble while the keys move along a straight line (the paper's output left
    // the line by 114.6 mm).
    let (times, poses) = repro("slide");
    let (a, b) = (poses[0].translation.vector, poses[poses.len() - 1].translation.vector);
    let dir = (b - a).normalize();
    for (name, o) in helical_modes() {
        let s = KinematicSpline::new(&times, &poses, &o).unwrap();
        let ts: Vec<f64> =
            (0..=40_000).map(|j| times[0] + (times[times.len() - 1] - times[0]) * j as f64 / 4e4).collect();
        let off = s
            .poses(&ts)
            .unwrap()
            .iter()
            .map(|p| {
                let r = p.translation.vector - a;
                (r - dir * r.dot(&dir)).norm()
            })
            .fold(0.0, f64::max);
        assert!(off < 1e-6, "{name}: {off} mm off the line");
    }
}

#[test]
fn a_key_at_the_reference_orientation_is_not_an_isolated_point() {
    // walk: the key at t = 1.0 has the reference orientation; before, both sides of it were 99.5 mm
    // away from the key itself.
    let (times, poses) = repro("walk");
    let k = times.iter().position(|&t| t == 1.0).unwrap();
    for (name, o) in helical_modes() {
        let s = KinematicSpline::new(&times, &poses, &o).unwrap();
        for t in [1.0 - 1e-9, 1.0 + 1e-9] {
            let gap = (s.pose(t).unwrap().translation.vector - poses[k].translation.vector).norm();
            assert!(gap < 1e-3, "{name}: {gap} mm from the key at t = {t}");
        }
    }
}

#[test]
fn the_paper_preset_follows_the_body_origin_at_small_rotations() {
    // walk (< 1.5° rotation, 1.2 m/s): the paper's helical translation was 112 mm from the path;
    // measured against the direct Catmull–Rom of the body origin on the same keys and re-timing,
    // it now differs from it only by the blend and the small-rotation form (all pass through the
    // keys).
    let (times, poses) = repro("walk");
    let paper = KinematicSpline::new(&times, &poses, &SplineOptions::paper()).unwrap();
    let direct = SplineOptions { translation: TranslationMode::Direct, ..SplineOptions::paper() };
    let direct = KinematicSpline::new(&times, &poses, &direct).unwrap();
    let ts: Vec<f64> = (0..=20_000).map(|j| 2.0 * j as f64 / 2e4).collect();
    let (p, d) = (paper.poses(&ts).unwrap(), direct.poses(&ts).unwrap());
    let worst = p.iter().zip(&d).map(|(a, b)| (a.translation.vector - b.translation.vector).norm()).fold(0.0, f64::max);
    // Measured: 15.7 mm, all of it where the rotation is between 1° and 1.5° from the reference
    // (the blend zone, `HELICAL_BLEND_RATIO`), where the helical form still carries part of the
    // origin: at such angles the axis direction of the interpolated rotation is poorly
    // conditioned, which is the method's, not a defect of the construction.
    assert!(worst < 20.0, "paper vs direct: {worst} mm");
}

#[test]
fn a_key_past_half_a_turn_is_conditioned_by_its_angular_distance() {
    // turn: a rotation about z with 0.5 mm noise on the key at 359.5°, 0.5° from the reference.
    let (times, poses) = repro("turn");
    let motions: Vec<_> = poses.iter().map(|p| relative_motion(p, &poses[0])).collect();
    let series = helical_series(&motions, &times, AXIS_MIN_ANGLE);
    let first = series.iter().find(|k| k.well_conditioned).unwrap().axis.location;
    for (k, m) in series.iter().zip(&motions) {
        let distance = m.rotation.angle();
        assert_eq!(k.well_conditioned, distance >= AXIS_MIN_ANGLE, "key at {}°", distance.to_degrees());
        if k.well_conditioned {
            // One fixed axis: the noisy key near the reference must not move it (before: 57.3 mm).
            assert!((k.axis.location - first).norm() < 1e-6, "Q_L {:?} against {first:?}", k.axis.location);
        }
    }
    assert!(series.iter().any(|k| !k.well_conditioned && k.axis.angle.abs() > 6.0), "the 359.5° key is in the file");
}

#[test]
fn the_origin_rests_while_the_body_rests() {
    // A repeated key: the rotation rests on that segment, and now so does the origin (before:
    // drifts of up to 1.59 mm in the helical modes).
    let times = common::uneven_times();
    let mut poses = common::keys(&times);
    poses[4] = poses[3];
    for (name, o) in helical_modes() {
        let s = KinematicSpline::new(&times, &poses, &o).unwrap();
        let ts: Vec<f64> = (0..=1000).map(|j| times[3] + (times[4] - times[3]) * j as f64 / 1e3).collect();
        let drift = s
            .poses(&ts)
            .unwrap()
            .iter()
            .map(|p| (p.translation.vector - poses[3].translation.vector).norm())
            .fold(0.0, f64::max);
        assert!(drift < 1e-9, "{name}: the origin moves {drift} while the body rests");
    }
}

#[test]
fn the_continuity_report_sees_a_jump_inside_a_segment() {
    // The report samples inside the segments: on a smooth spline it finds nothing…
    let (times, poses) = repro("bigphi");
    let s = KinematicSpline::new(&times, &poses, &SplineOptions::paper()).unwrap();
    for seg in continuity::interior(&s) {
        assert!(seg.position_jump < 1e-6, "segment {}: {:?}", seg.segment, seg);
        assert!(seg.linear_velocity_jump < 1e-6, "segment {}: {:?}", seg.segment, seg);
    }
    // …and the sign rule of the paper's series (consecutive key axes kept within 90°, φ signed),
    // rebuilt here from the reported axes and evaluated with the per-query sign of the old code,
    // has the 26.8 mm jump that the dense check must flag.
    let at = |i: usize, u: f64| times[i] + (times[i + 1] - times[i]) * u;
    let jumps = continuity::interior_of(s.segments(), |i, u| old_reconstruction(&s, &times, &poses, at(i, u)));
    let worst = jumps.iter().map(|j| j.position_jump).fold(0.0, f64::max);
    assert!(worst > 20.0, "the old construction's jump is found: {worst}");
}

/// The old reconstruction (a per-query axis sign from a straight blend of the paper's key axes),
/// kept in the test to show that the dense check flags it: value and rate at `t`.
fn old_reconstruction(
    s: &KinematicSpline,
    times: &[f64],
    poses: &[Isometry3<f64>],
    t: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let reference = poses[0];
    let motions: Vec<_> = poses.iter().map(|p| relative_motion(p, &reference)).collect();
    let series = helical_series(&motions, times, AXIS_MIN_ANGLE);
    let i = times.partition_point(|&k| k <= t).clamp(1, times.len() - 1) - 1;
    let u = (t - times[i]) / (times[i + 1] - times[i]);
    let hint = series[i].axis.direction.into_inner() * (1.0 - u) + series[i + 1].axis.direction.into_inner() * u;
    let lerp = |a: f64, b: f64| a * (1.0 - u) + b * u;
    let (k0, k1) = (&series[i].axis, &series[i + 1].axis);
    let q_rel = s.pose(t).unwrap().rotation * reference.rotation.inverse();
    let n = q_rel.imag().normalize();
    let n = if n.dot(&hint) < 0.0 { -n } else { n };
    let ql = k0.location * (1.0 - u) + k1.location * u;
    let d = q_rel * (reference.translation.vector - ql) + ql + n * lerp(k0.translation, k1.translation);
    (d, Vector3::zeros())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Random key sets (rotations up to ~100° from the reference, axes anywhere), every helical
    /// mode, 10⁴ samples per segment: no step beyond what the local speed allows.
    #[test]
    fn random_keys_have_no_jumps(
        keys in prop::collection::vec((prop::array::uniform3(-1.0f64..1.0), prop::array::uniform3(-50.0f64..50.0)), 4..7),
        gaps in prop::collection::vec(0.2f64..1.5, 6),
    ) {
        let mut times = vec![0.0];
        for g in gaps.iter().take(keys.len() - 1) {
            times.push(times[times.len() - 1] + g);
        }
        let poses: Vec<_> = keys
            .iter()
            .map(|(r, p)| Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), UnitQuaternion::from_scaled_axis(Vector3::from(*r))))
            .collect();
        for (name, o) in helical_modes() {
            let Ok(s) = KinematicSpline::new(&times, &poses, &o) else { continue };
            let (ratio, at) = worst_step(&s);
            prop_assert!(ratio < 1.0, "{}: step {:.3e}× the speed bound near t = {}", name, ratio, at);
        }
    }
}

#[test]
fn the_paper_construction_is_unchanged_where_it_is_well_defined() {
    // Keys 25–60° from the reference, consecutive axes within 90°: the new construction must give
    // the paper's curve as before. `paper_domain_a1d4998.csv` was written by the release binary
    // of commit a1d4998 (before this change):
    //   kinspline interpolate paper_domain.csv --preset paper --reference identity --per-segment 40
    let (times, poses) = repro("paper_domain");
    let (at, before) = repro("paper_domain_a1d4998");
    let o = SplineOptions { reference: HamReference::Identity, ..SplineOptions::paper() };
    let s = KinematicSpline::new(&times, &poses, &o).unwrap();
    for (t, p) in at.iter().zip(&before) {
        let now = s.pose(*t).unwrap();
        let d = (now.translation.vector - p.translation.vector).norm();
        assert!(d < 1e-9, "t = {t}: {d}");
        assert!(now.rotation.angle_to(&p.rotation) < 1e-9, "t = {t}");
    }
}

#[test]
fn a_tiny_wobble_far_from_the_origin_still_reproduces_every_key() {
    // A 1e-11 rad wobble at 1e6 mm (the review measured the old curve missing the last key of
    // its set by 1.0–1.9 mm): far below θ₀, only the direct form is used.
    let times: Vec<f64> = (0..8).map(|i| i as f64 * 0.5).collect();
    let poses: Vec<_> = times
        .iter()
        .map(|&t| {
            let r = Vector3::new(1e-11 * (3.0 * t).sin(), 1e-11 * (2.0 * t).cos(), 0.0);
            let p = Vector3::new(1e6 + 100.0 * t, -2e5 + 30.0 * t * t, 5e5);
            Isometry3::from_parts(Translation3::from(p), UnitQuaternion::from_scaled_axis(r))
        })
        .collect();
    for (name, o) in helical_modes() {
        let s = KinematicSpline::new(&times, &poses, &o).unwrap();
        for (t, p) in times.iter().zip(&poses) {
            let err = (s.pose(*t).unwrap().translation.vector - p.translation.vector).norm();
            assert!(err < 1e-6, "{name} t = {t}: {err} mm");
        }
    }
}
