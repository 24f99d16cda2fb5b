//! How a marker's gap is filled where the whole cluster is hidden (no pose measured in any frame
//! of the gap and no other marker of the cluster visible there). Three predictions compete:
//!
//! * the **bridged** one: the pose the fill's spline carries across the gap, with the end
//!   offsets blended across it (the rigid-body fill, [`crate::marker_fill`]);
//! * the marker's own **straight line** between the gap's ends;
//! * the marker's own **cubic spline** through its samples on either side of the gap (the
//!   "spline fill" of the commercial tools), the body origin's not-a-knot cubic of kinspline
//!   applied to the marker.
//!
//! The bridged pose keeps the cluster rigid and carries each marker on the arcs of the body's
//! turn; the marker's own curves follow what the cluster's reference configuration does not (a
//! skin-mounted marker sliding over the bone, a cluster that bends). Which is better depends on
//! the recording and on the gap's length, so the fill uses the combination
//! `b · bridged + a · line + c · cubic` (`b + a + c = 1`, steps of [`crate::mix::WEIGHT_STEPS`])
//! with the least mean error on runs of the same length where the whole cluster is hidden from
//! the trial's own complete stretches ([`crate::mix`]), per marker. The marker's own predictions
//! join only where the combination, its weights chosen without the run it is scored on
//! ([`crate::mix::held_out_errors`]), beats the bridged pose alone clearly
//! ([`kinspline::selection::wins_clearly`]) on runs that do not overlap. A blend of predictions
//! whose errors are not fully correlated is more accurate than each (docs/validation.md, "Filling
//! marker gaps").

use std::ops::Range;

use kinspline::{KinematicSpline, SplineOptions};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::markers::{ClusterTrack, MarkerTrial};
use crate::mix::{combine, held_out_errors, least_error, RunErrors, Weights};
use crate::own_track::{bridge_across, measured_pose, MIN_OWN_TRACK_FOLDS, OWN_TRACK_FOLDS};

/// The weights of the three predictions of a marker sample in a gap of the whole cluster
/// (module documentation); they sum to one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HiddenMix {
    /// The pose bridged across the gap by the spline, end offsets blended.
    pub bridged: f64,
    /// The marker's own straight line.
    pub line: f64,
    /// The marker's own cubic spline.
    pub cubic: f64,
}

impl HiddenMix {
    /// The bridged pose alone (the rigid-body fill).
    pub const BRIDGED: HiddenMix = HiddenMix { bridged: 1.0, line: 0.0, cubic: 0.0 };

    fn from_weights(w: Weights) -> HiddenMix {
        HiddenMix { bridged: w[0], line: w[1], cubic: w[2] }
    }

    /// The combined prediction (or error) from the three.
    pub fn apply(&self, bridged: Vector3<f64>, line: Vector3<f64>, cubic: Vector3<f64>) -> Vector3<f64> {
        combine(&[self.bridged, self.line, self.cubic], &[bridged, line, cubic])
    }
}

/// The mix for each cluster marker in gaps of `run` frames where the whole cluster is hidden, and
/// the number of hidden runs it was estimated from (0, and the bridged pose alone, with fewer
/// than [`MIN_OWN_TRACK_FOLDS`] places). `bridge` is the spline configuration that bridges pose
/// gaps of this length (the fill's). Per marker, because the markers of one cluster differ: one
/// on soft tissue moves against the others, which its own track sees and the pose does not.
pub fn hidden_cluster_mixes(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    run: usize,
    bridge: &SplineOptions,
) -> (Vec<HiddenMix>, usize) {
    let markers = track.markers.len();
    let starts = apart(&complete_starts(trial, track, run), run);
    if starts.len() < MIN_OWN_TRACK_FOLDS {
        return (vec![HiddenMix::BRIDGED; markers], 0);
    }
    let step = (starts.len() as f64 / OWN_TRACK_FOLDS as f64).max(1.0);
    let picked: Vec<usize> =
        (0..starts.len().min(OWN_TRACK_FOLDS)).map(|i| starts[(i as f64 * step) as usize]).collect();
    // Per hidden run, per marker: the three predictions' errors at each hidden frame.
    let runs: Vec<Vec<RunErrors>> =
        picked.iter().filter_map(|&start| hidden_run_errors(trial, track, &(start..start + run), bridge)).collect();
    let mixes = (0..markers)
        .map(|k| {
            let own: Vec<RunErrors> = runs.iter().map(|r| r[k].clone()).collect();
            let (_, alone) = least_error(&own, |w| w[0] == 1.0);
            if kinspline::selection::wins_clearly(&held_out_errors(&own, |_| true), &alone) {
                HiddenMix::from_weights(least_error(&own, |_| true).0)
            } else {
                HiddenMix::BRIDGED
            }
        })
        .collect();
    (mixes, runs.len())
}

/// The `k`-th cluster marker's own cubic spline through its visible samples on either side of
/// the frames `gap` (up to [`kinspline::selection::CV_WINDOW`] on each side, none from inside
/// it): the body origin's not-a-knot cubic spline (`selection::time_aware_cubic`) of a body
/// that does not turn, placed at the marker. `None` with fewer than two samples on a side, or
/// where the spline cannot be built.
pub fn own_cubic(trial: &MarkerTrial, track: &ClusterTrack, k: usize, gap: &Range<usize>) -> Option<KinematicSpline> {
    let window = kinspline::selection::CV_WINDOW;
    let m = track.markers[k];
    let visible = |f: &usize| trial.positions[*f][m].is_some();
    let before: Vec<usize> = (0..gap.start).rev().filter(visible).take(window).collect();
    let after: Vec<usize> = (gap.end..trial.positions.len()).filter(visible).take(window).collect();
    if before.len() < 2 || after.len() < 2 {
        return None;
    }
    let (times, poses): (Vec<f64>, Vec<Isometry3<f64>>) = before
        .into_iter()
        .rev()
        .chain(after)
        .map(|f| {
            let x = trial.positions[f][m].expect("a visible sample");
            (trial.times[f], Isometry3::from_parts(Translation3::from(x), UnitQuaternion::identity()))
        })
        .unzip();
    KinematicSpline::new(&times, &poses, &kinspline::selection::time_aware_cubic()).ok()
}

/// The position of [`own_cubic`] at time `t`.
pub fn cubic_at(spline: &KinematicSpline, t: f64) -> Option<Vector3<f64>> {
    spline.pose(t).ok().map(|p| p.translation.vector)
}

/// The first frames of runs of `run` frames that do not overlap (each starts after the frame that
/// follows the previous one), taken in order from `starts`. Overlapping runs share most of their
/// frames and their errors: counted as separate runs they make a chance lead of one stretch of
/// the recording look clear to [`kinspline::selection::wins_clearly`]. In the fill study
/// (docs/validation.md, five placements pooled), every start taken made the Vicon clusters'
/// 40-frame gaps 2.103 mm against 1.853 with runs apart (2.355 with the weights also scored on
/// the runs they were chosen on instead of [`crate::mix::held_out_errors`]), against 1.838 for
/// the bridged pose alone.
pub(crate) fn apart(starts: &[usize], run: usize) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    for &s in starts {
        if out.last().map_or(true, |&last| s > last + run) {
            out.push(s);
        }
    }
    out
}

/// Every first frame from which a run of `run` frames of the whole cluster can be hidden: the
/// cluster complete from the frame before the run to the frame after it (as the study of
/// docs/validation.md hides its gaps in complete stretches).
fn complete_starts(trial: &MarkerTrial, track: &ClusterTrack, run: usize) -> Vec<usize> {
    let frames = trial.positions.len();
    if run == 0 || frames < run + 2 {
        return Vec::new();
    }
    let complete: Vec<bool> =
        (0..frames).map(|f| track.markers.iter().all(|&m| trial.positions[f][m].is_some())).collect();
    // The first incomplete frame at or after each frame.
    let mut next_gap = vec![frames; frames + 1];
    for f in (0..frames).rev() {
        next_gap[f] = if complete[f] { next_gap[f + 1] } else { f };
    }
    (1..frames - run).filter(|&s| next_gap[s - 1] > s + run).collect()
}

/// For the whole cluster hidden over the frames `gap` (complete from the frame before to the
/// frame after, [`complete_starts`]): per cluster marker, per hidden frame, the errors of the
/// bridged pose (the spline across the gap, [`bridge_across`], the end offsets against the
/// measured poses blended across, as the fill does), of the marker's own line and of its own
/// cubic spline ([`own_cubic`]; the bridged error where it cannot be built). `None` where the
/// pose cannot be bridged.
fn hidden_run_errors(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    gap: &Range<usize>,
    bridge: &SplineOptions,
) -> Option<Vec<RunErrors>> {
    let spline = bridge_across(track, bridge, gap)?;
    let (before, after) = (gap.start - 1, gap.end);
    let (pose_before, pose_after) = (*measured_pose(track, before)?, *measured_pose(track, after)?);
    let poses: Vec<Isometry3<f64>> = gap.clone().map(|g| spline.pose(trial.times[g]).ok()).collect::<Option<_>>()?;
    (0..track.markers.len())
        .map(|k| {
            let m = track.markers[k];
            let place = |pose: &Isometry3<f64>| (pose * Point3::from(track.body[k])).coords;
            let (xb, xa) = (trial.positions[before][m]?, trial.positions[after][m]?);
            let (ob, oa) = (xb - place(&pose_before), xa - place(&pose_after));
            let cubic = own_cubic(trial, track, k, gap);
            gap.clone()
                .zip(&poses)
                .map(|(g, pose)| {
                    let w = (g - before) as f64 / (after - before) as f64;
                    let truth = trial.positions[g][m]?;
                    let bridged = place(pose) + ob * (1.0 - w) + oa * w;
                    let line = xb * (1.0 - w) + xa * w;
                    let own = cubic.as_ref().and_then(|s| cubic_at(s, trial.times[g])).unwrap_or(bridged);
                    Some([bridged - truth, line - truth, own - truth])
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::markers::track_partial_cluster;
    use crate::test_clusters::{moving, placed, trial_of, BODY};

    /// The cluster turning and moving for `frames` frames; marker 1 slides over the body by
    /// `slide` mm along a slow curve (skin over bone).
    fn trial(frames: usize, slide: f64) -> (MarkerTrial, Vec<String>) {
        trial_of(frames, |f, j| {
            let t = f as f64 / 100.0;
            let along = if j == 1 { Vector3::new(0.0, slide * (3.0 * t).sin(), 0.0) } else { Vector3::zeros() };
            placed(&moving(t), BODY[j] + along)
        })
    }

    #[test]
    fn a_turning_rigid_cluster_keeps_the_bridged_pose() {
        // A rigid cluster turning at a constant 4 rad/s about an axis through its centroid while
        // moving at a constant velocity: the spline through the poses carries each marker on its
        // arc exactly, while the marker's own curves cut across it (1.6 rad over a gap of 40
        // frames).
        let centroid = BODY.iter().sum::<Vector3<f64>>() / 4.0;
        let (t, labels) = trial_of(400, |f, j| {
            let time = f as f64 / 100.0;
            let pose = Isometry3::new(Vector3::new(300.0 * time, 0.0, 0.0), Vector3::new(0.0, 0.0, 4.0 * time));
            placed(&pose, BODY[j] - centroid)
        });
        let track = track_partial_cluster(&t, &labels, None).unwrap();
        let (mixes, runs) = hidden_cluster_mixes(&t, &track, 40, &SplineOptions::c2());
        assert_eq!(runs, apart(&complete_starts(&t, &track, 40), 40).len());
        assert_eq!(mixes, vec![HiddenMix::BRIDGED; 4]);
    }

    #[test]
    fn a_sliding_marker_leans_on_its_own_track() {
        // Marker 1 slides 30 mm over the body: its own cubic follows the slide, which the pose of
        // a rigid reference configuration (end offsets blended linearly) misses mid-gap.
        let (t, labels) = trial(400, 30.0);
        let track = track_partial_cluster(&t, &labels, None).unwrap();
        let (mixes, runs) = hidden_cluster_mixes(&t, &track, 40, &SplineOptions::c2());
        assert!(runs >= MIN_OWN_TRACK_FOLDS);
        let m = mixes[1];
        assert!(m.cubic > 0.0, "{m:?}");
        assert!((m.bridged + m.line + m.cubic - 1.0).abs() < 1e-12);
        // The mix is better than the bridged pose alone on the runs it was chosen from.
        let mean = |mix: &HiddenMix| {
            let e: Vec<f64> = complete_starts(&t, &track, 40)
                .into_iter()
                .filter_map(|s| hidden_run_errors(&t, &track, &(s..s + 40), &SplineOptions::c2()))
                .flat_map(|r| r[1].clone())
                .map(|[b, l, c]| mix.apply(b, l, c).norm())
                .collect();
            e.iter().sum::<f64>() / e.len() as f64
        };
        assert!(mean(&m) < 0.8 * mean(&HiddenMix::BRIDGED), "{} against {}", mean(&m), mean(&HiddenMix::BRIDGED));
    }

    #[test]
    fn the_own_cubic_reproduces_a_cubic_track_across_the_gap() {
        let (mut t, labels) = trial(60, 0.0);
        let cubic = |x: f64| Vector3::new(x * x * x - 2.0 * x, 3.0 * x * x, 1.0 - x);
        for (f, row) in t.positions.iter_mut().enumerate() {
            row[2] = Some(cubic(f as f64 / 100.0));
        }
        let track = track_partial_cluster(&t, &labels, None).unwrap();
        let gap = 20..35;
        for row in &mut t.positions[gap.clone()] {
            row[2] = None;
        }
        let s = own_cubic(&t, &track, 2, &gap).unwrap();
        for f in gap {
            let x = f as f64 / 100.0;
            assert!((cubic_at(&s, x).unwrap() - cubic(x)).norm() < 1e-9, "frame {f}");
        }
        // Too few samples on one side.
        assert!(own_cubic(&t, &track, 2, &(1..10)).is_none());
    }

    #[test]
    fn too_few_complete_places_give_the_bridged_pose() {
        let (t, labels) = trial(30, 5.0);
        let track = track_partial_cluster(&t, &labels, None).unwrap();
        assert_eq!(hidden_cluster_mixes(&t, &track, 25, &SplineOptions::c2()), (vec![HiddenMix::BRIDGED; 4], 0));
        assert_eq!(complete_starts(&t, &track, 25), vec![1, 2, 3, 4]);
        // Runs that do not overlap: the next starts after the frame that follows the last.
        assert_eq!(apart(&[1, 2, 3, 7, 8, 12, 13], 5), vec![1, 7, 13]);
    }
}
