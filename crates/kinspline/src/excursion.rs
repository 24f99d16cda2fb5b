//! How far a curve strays from plain interpolation between its keys, where leave-one-out cannot
//! see it: the guard of the automatic choice against ringing at uneven spacing.
//!
//! Leave-one-out scores a candidate at the keys it leaves out, so it tests the curve only
//! across the segments around those keys. A spline with spacing-driven tangents or global (C²)
//! stiffness turns a near-repeated pair of parameter values with different poses into a huge
//! velocity, which it carries into the long neighbouring segments; when those segments are not
//! tested (an end segment, or every left-out key is one of a near-repeated pair and is predicted
//! from its twin) the choice can take a candidate that misses the poses in between by more than
//! 100° (issue 12: CT-like scans, 7 keys, one left out; `families seeds`). So around every
//! such pair (see [`uneven_segments`]) the curve is compared with the geodesic between the
//! segment's keys (shorter-arc slerp, straight line), relative to the largest step the keys make
//! nearby. This is the project's own guard, measured on the generated families and the shared
//! recordings (docs/validation.md), not a published criterion.
//!
//! Cost: at most [`EXCURSION_SEGMENTS`] segments per candidate, each built from the
//! [`CV_WINDOW`] keys on either side: a constant, like the
//! leave-one-out's.

use nalgebra::Isometry3;

use crate::selection::{spread, CV_WINDOW};
use crate::slerp::{angle_between, same_hemisphere, slerp};
use crate::{Error, KinematicSpline, SplineOptions};

/// A candidate whose curve strays from the geodesic between two keys by more than this many
/// times the largest step of the keys nearby (the segment's and its neighbours') cannot be
/// chosen for that part. Measured with `kinspline interpolate --explain`: around the
/// near-repeated scans of the CT-like families the candidates that missed held-out poses by
/// 10–175° (fresh seeds, `families seeds`) strayed 0.96–1.9 (time-aware tangents) and 5–30
/// (C²) times that step, the guarded `robust` rotation up to 0.74 and plain interpolation 0; on
/// the shared recordings and the committed jittered, gappy and noisy families no segment needs
/// the check (at fresh seeds of heavy-tailed jitter, noise over a short interval imitates a
/// near-repeated pair; leave-one-out then overrules the check,
/// [`overrules_the_excursion`](crate::selection)).
/// Half the largest step excludes every candidate that failed, while a motion along a circular
/// arc strays half its chord from it only as a half circle between two keys.
pub const EXCURSION_LIMIT: f64 = 0.5;

/// A segment is a near-repeated pair ([`uneven_segments`]) when it is shorter than each
/// neighbour by more than this ratio and the pose changes across it faster than across either
/// neighbour by more than this ratio: the same ratio up to which the guarded tangents keep the
/// weighted rule ([`SPACING_GUARD`](crate::SPACING_GUARD)), below which every candidate's
/// tangents stay bounded by the neighbouring chords.
pub const SPACING_CONTRAST: f64 = 3.0;

/// Most segments checked per candidate, spread symmetrically over those around near-repeated
/// pairs (as many as leave-one-out's folds, [`CV_FOLDS`](crate::selection::CV_FOLDS)).
pub const EXCURSION_SEGMENTS: usize = 60;

/// Interior samples per checked segment (at `k / (n + 1)` of the segment): the excursion of a
/// cubic segment peaks once or twice, and seven samples find its peak to a few per cent.
pub const EXCURSION_SAMPLES: usize = 7;

/// Deviations below this (relative to the size of the quantity: radians, or the larger distance
/// of the two keys' origins from the frame's origin plus their step) are rounding, not
/// excursion: far above a spline evaluation's rounding (~1e-15) and far below any motion a
/// recording resolves.
const ROUNDING: f64 = 1e-9;

/// The largest excursion of a curve over the checked segments, each relative to the largest
/// step nearby (0 when no segment needed a check).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Excursion {
    /// Rotation: angle from the slerp between the segment's keys over the largest key-to-key
    /// angle nearby.
    pub rotation: f64,
    /// Translation: distance from the straight line between the segment's origins over the
    /// largest step of the origin nearby.
    pub translation: f64,
}

impl Excursion {
    /// Whether the rotation stays within [`EXCURSION_LIMIT`].
    pub fn rotation_ok(&self) -> bool {
        self.rotation <= EXCURSION_LIMIT
    }

    /// Whether the translation stays within [`EXCURSION_LIMIT`].
    pub fn translation_ok(&self) -> bool {
        self.translation <= EXCURSION_LIMIT
    }
}

/// The segments (segment `i` between keys `i` and `i + 1`) around every near-repeated pair of
/// parameter values whose poses differ as if the parameter had not been the motion's: a segment
/// shorter by more than [`SPACING_CONTRAST`] than each of its neighbours, across which the pose
/// changes (rotation angle or origin distance) at more than [`SPACING_CONTRAST`] times the rate
/// of either neighbour; with those neighbours. At most [`EXCURSION_SEGMENTS`], spread
/// symmetrically (the set of a reversed parameter is the mirror image).
///
/// Not checked: a long segment between short ones (a gap in dense capture: its tangents come
/// from the dense keys on either side, whose steps are motion, and the curve across it may bulge
/// as the motion did), and a short interval whose rate matches its neighbours' (timing jitter of
/// a continuous motion: the short step is a small piece of the same motion; unless measurement
/// noise, large against so short a step, makes its rate look fast). A near-repeated
/// pair of scans with different postures has a "rate" that is the difference of two postures
/// over a tiny step of the parameter, which spacing-driven tangents carry into the long segments
/// around it.
pub fn uneven_segments(times: &[f64], poses: &[Isometry3<f64>]) -> Vec<usize> {
    let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let m = h.len();
    if m < 2 {
        return Vec::new();
    }
    let rate = |i: usize| {
        let (a, b) = (&poses[i], &poses[i + 1]);
        let r = angle_between(&a.rotation, &b.rotation) / h[i];
        let t = (a.translation.vector - b.translation.vector).norm() / h[i];
        (r, t)
    };
    let mut checked = vec![false; m];
    for i in 0..m {
        let (before, after) = (i.checked_sub(1), (i + 1 < m).then_some(i + 1));
        // The spacing first: on evenly or smoothly sampled keys no rate is computed.
        let longer = |j: Option<usize>| j.map_or(true, |j| h[j] > SPACING_CONTRAST * h[i]);
        if !(longer(before) && longer(after)) {
            continue;
        }
        let (ri, ti) = rate(i);
        let slower = |j: Option<usize>| {
            j.map_or(true, |j| {
                let (rj, tj) = rate(j);
                ri > SPACING_CONTRAST * rj || ti > SPACING_CONTRAST * tj
            })
        };
        if slower(before) && slower(after) {
            for j in [before, Some(i), after].into_iter().flatten() {
                checked[j] = true;
            }
        }
    }
    let near: Vec<usize> = (0..m).filter(|&i| checked[i]).collect();
    spread(&near, EXCURSION_SEGMENTS)
}

/// The excursion of the curve `options` builds on the keys, over `segments` (from
/// [`uneven_segments`]); each segment's curve is built from the [`CV_WINDOW`] keys on either
/// side of it. A candidate that fails to build there strays without bound (infinite excursion).
pub fn excursion(
    times: &[f64],
    poses: &[Isometry3<f64>],
    options: &SplineOptions,
    segments: &[usize],
) -> Result<Excursion, Error> {
    let n = times.len();
    let mut worst = Excursion::default();
    for &i in segments {
        let lo = i.saturating_sub(CV_WINDOW);
        let hi = (i + 2 + CV_WINDOW).min(n);
        let Ok(s) = KinematicSpline::new(&times[lo..hi], &poses[lo..hi], options) else {
            return Ok(Excursion { rotation: f64::INFINITY, translation: f64::INFINITY });
        };
        let (a, b) = (&poses[i], &poses[i + 1]);
        let (qb, h) = (same_hemisphere(&b.rotation, &a.rotation), times[i + 1] - times[i]);
        let (step_r, step_t) = largest_step_near(poses, i);
        let size = a.translation.vector.norm().max(b.translation.vector.norm()) + step_t;
        let u: Vec<f64> = (1..=EXCURSION_SAMPLES).map(|k| k as f64 / (EXCURSION_SAMPLES + 1) as f64).collect();
        let q: Vec<f64> = u.iter().map(|u| times[i] + u * h).collect();
        for (&u, p) in u.iter().zip(s.poses(&q)?) {
            let dr = angle_between(&p.rotation, &slerp(&a.rotation, &qb, u));
            let dt = (p.translation.vector - a.translation.vector.lerp(&b.translation.vector, u)).norm();
            worst.rotation = worst.rotation.max(relative(dr, step_r, ROUNDING));
            worst.translation = worst.translation.max(relative(dt, step_t, ROUNDING * size));
        }
    }
    Ok(worst)
}

/// `deviation / scale`, 0 for a deviation below `negligible` (rounding).
fn relative(deviation: f64, scale: f64, negligible: f64) -> f64 {
    if deviation <= negligible {
        0.0
    } else {
        deviation / scale.max(f64::MIN_POSITIVE)
    }
}

/// The largest rotation angle and origin step between consecutive keys over segment `i` and its
/// two neighbours.
fn largest_step_near(poses: &[Isometry3<f64>], i: usize) -> (f64, f64) {
    (i.saturating_sub(1)..(i + 2).min(poses.len() - 1)).fold((0.0f64, 0.0f64), |(r, t), k| {
        let (a, b) = (&poses[k], &poses[k + 1]);
        (r.max(angle_between(&a.rotation, &b.rotation)), t.max((a.translation.vector - b.translation.vector).norm()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    fn keys(times: &[f64], angle: impl Fn(usize) -> f64) -> Vec<Isometry3<f64>> {
        (0..times.len())
            .map(|i| {
                let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, angle(i)));
                Isometry3::from_parts(Translation3::new(10.0 * angle(i), 0.0, 0.0), r)
            })
            .collect()
    }

    #[test]
    fn even_spacing_gaps_and_jitter_are_not_checked_and_a_near_repeat_is() {
        // Keys of one steady motion (angle = parameter): no rate stands out.
        let steady = |t: &[f64]| keys(t, |i| 0.1 * t[i]);
        let even = [0.0, 1.0, 2.0, 3.1, 4.0];
        assert!(uneven_segments(&even, &steady(&even)).is_empty());
        // A gap: one long segment between short ones.
        let gap = [0.0, 1.0, 2.0, 9.0, 10.0, 11.0];
        assert!(uneven_segments(&gap, &steady(&gap)).is_empty());
        // A short interval of the same motion (timing jitter).
        let pair = [0.0, 1.0, 2.0, 2.05, 3.0, 4.0];
        assert!(uneven_segments(&pair, &steady(&pair)).is_empty());
        // The same pair with postures 10° apart: the segment between them and both neighbours.
        let posture = [0.0, 0.1, 0.2, 0.2 + 0.17, 0.3, 0.4];
        assert_eq!(uneven_segments(&pair, &keys(&pair, |i| posture[i])), vec![1, 2, 3]);
        // A near-repeated pair at the start.
        let start = [0.0, 0.1, 2.0, 3.0];
        assert_eq!(uneven_segments(&start, &keys(&start, |i| [0.0, 0.2, 0.3, 0.4][i])), vec![0, 1]);
    }

    #[test]
    fn the_check_is_mirrored_for_reversed_keys() {
        // Near-repeats every seventh key, each a posture 10° off the steady motion.
        let t: Vec<f64> = (0..400).map(|i| i as f64 + if i % 7 == 3 { 0.9 } else { 0.0 }).collect();
        let angle = |i: usize| 0.01 * i as f64 + if i % 7 == 3 { 0.17 } else { 0.0 };
        let p = keys(&t, angle);
        let s = uneven_segments(&t, &p);
        assert!(s.len() <= EXCURSION_SEGMENTS && s.len() > EXCURSION_SEGMENTS / 2, "{}", s.len());
        let r: Vec<f64> = t.iter().rev().map(|x| -x).collect();
        let rp: Vec<_> = p.iter().rev().copied().collect();
        let mut mirrored: Vec<usize> = uneven_segments(&r, &rp).iter().map(|&i| t.len() - 2 - i).collect();
        mirrored.sort_unstable();
        assert_eq!(s, mirrored);
    }

    #[test]
    fn a_near_repeated_pair_with_different_poses_makes_the_c2_spline_stray() {
        // Flexion-like keys: a pair 0.4 apart whose poses differ by 10°, long segments around.
        let t = [-34.0, -0.2, 0.2, 11.2, 11.6, 35.1];
        let deg = [-30.0, 2.0, -8.0, 14.0, 6.0, 30.0];
        let p = keys(&t, |i| f64::to_radians(deg[i]));
        let seg = uneven_segments(&t, &p);
        let c2 = excursion(&t, &p, &SplineOptions::c2(), &seg).unwrap();
        assert!(!c2.rotation_ok() && !c2.translation_ok(), "{c2:?}");
        let plain = excursion(&t, &p, &crate::selection::rounded(), &seg).unwrap();
        assert!(plain.rotation < 0.2 && plain.translation < 0.2, "{plain:?}");
    }

    #[test]
    fn smooth_motion_at_uneven_spacing_stays_within_its_steps() {
        // A quadratic motion sampled unevenly (close pairs), every segment checked: every
        // candidate follows it closely.
        let t = [0.0, 0.1, 0.9, 1.0, 1.8, 1.85, 2.6, 3.4];
        let p = keys(&t, |i| 0.5 * t[i] * t[i]);
        let seg: Vec<usize> = (0..t.len() - 1).collect();
        for (name, o) in crate::selection::auto_candidates() {
            let e = excursion(&t, &p, &o, &seg).unwrap();
            assert!(e.rotation < 0.5 && e.translation < 0.5, "{name}: {e:?}");
        }
    }
}
