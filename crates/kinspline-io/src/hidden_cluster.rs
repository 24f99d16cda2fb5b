//! How a marker is filled where the whole cluster is hidden (no marker of it visible, the pose
//! bridged by the spline). Three predictions compete:
//!
//! * the **bridged** one, from the pose the spline carries across the gap, with the marker's
//!   measured-minus-predicted offsets at the gap's ends blended across (the fill's own);
//! * the marker's own **straight line** between the gap's ends (the "linear fill" of the
//!   commercial tools): where the motion across the gap is close to a straight one, it carries
//!   none of the spline's overshoot;
//! * the marker's own **cubic spline** through its samples around the gap (their "spline
//!   fill"): where the cluster deforms (skin), its markers follow curves that no rigid pose
//!   reproduces.
//!
//! The fill uses the combination `b · bridged + a · line + c · cubic` (`b + a + c = 1`, steps of
//! [`crate::mix::WEIGHT_STEPS`]) with the least mean error on runs of the same length with the
//! whole cluster hidden in the trial's complete stretches ([`crate::mix`]), per marker; the
//! bridged prediction alone where there are too few such places.

use std::ops::Range;

use kinspline::{KinematicSpline, SplineOptions, TranslationMode, TranslationSpline};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::markers::{ClusterTrack, MarkerTrial};
use crate::mix::{combine, least_error, RunErrors, Weights};
use crate::own_track::{bridge_across, MIN_OWN_TRACK_FOLDS, OWN_TRACK_FOLDS};

/// The weights of the three predictions of a marker in a gap of the whole cluster (module
/// documentation); they sum to one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HiddenMix {
    /// The pose bridged across the gap by the spline.
    pub bridged: f64,
    /// The marker's own straight line.
    pub line: f64,
    /// The marker's own cubic spline.
    pub cubic: f64,
}

impl HiddenMix {
    /// The bridged prediction alone (the fill without cross-validated weights).
    pub const BRIDGED: HiddenMix = HiddenMix { bridged: 1.0, line: 0.0, cubic: 0.0 };

    /// The weights as `[bridged, line, cubic]` ([`crate::mix`]).
    fn weights(&self) -> Weights {
        [self.bridged, self.line, self.cubic]
    }

    /// The combined prediction (or error) from the three.
    pub fn apply(&self, bridged: Vector3<f64>, line: Vector3<f64>, cubic: Vector3<f64>) -> Vector3<f64> {
        combine(&self.weights(), &[bridged, line, cubic])
    }
}

/// The mix for each of the cluster's markers (in the cluster's order) in gaps of `run` frames of
/// the whole cluster, and the number of hidden runs it was estimated from (0, and the bridged
/// prediction alone, with fewer than [`MIN_OWN_TRACK_FOLDS`] places). `bridge` is the spline
/// configuration that bridges pose gaps of this length (the fill's).
pub fn hidden_cluster_mixes(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    run: usize,
    bridge: &SplineOptions,
) -> (Vec<HiddenMix>, usize) {
    let markers = track.markers.len();
    let starts = complete_runs(trial, track, run);
    if starts.len() < MIN_OWN_TRACK_FOLDS {
        return (vec![HiddenMix::BRIDGED; markers], 0);
    }
    let step = (starts.len() as f64 / OWN_TRACK_FOLDS as f64).max(1.0);
    let picked: Vec<usize> =
        (0..starts.len().min(OWN_TRACK_FOLDS)).map(|i| starts[(i as f64 * step) as usize]).collect();
    let mut per_marker: Vec<Vec<RunErrors>> = vec![Vec::new(); markers];
    for &start in &picked {
        if let Some(errors) = hidden_run_errors(trial, track, start..start + run, bridge) {
            for (k, e) in errors.into_iter().enumerate() {
                per_marker[k].push(e);
            }
        }
    }
    let mixes = per_marker
        .iter()
        .map(|runs| {
            let [bridged, line, cubic] = least_error(runs, |_| true).0;
            HiddenMix { bridged, line, cubic }
        })
        .collect();
    (mixes, picked.len())
}

/// The marker's own cubic spline through its samples on either side of `gap` (up to
/// [`kinspline::selection::CV_WINDOW`] on each side, the nearest ones): the per-marker "spline
/// fill", as the C² cubic spline of the translation with the rotation held fixed. `None` with
/// fewer than two samples on a side.
pub fn marker_cubic(trial: &MarkerTrial, m: usize, gap: &Range<usize>) -> Option<KinematicSpline> {
    let window = kinspline::selection::CV_WINDOW;
    let seen = |f: &usize| trial.positions[*f][m].is_some();
    let before: Vec<usize> = (0..gap.start).rev().filter(seen).take(window).collect();
    let after: Vec<usize> = (gap.end..trial.positions.len()).filter(seen).take(window).collect();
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
    let options = SplineOptions {
        translation: TranslationMode::Direct,
        translation_spline: TranslationSpline::Cubic,
        ..SplineOptions::time_aware()
    };
    KinematicSpline::new(&times, &poses, &options).ok()
}

/// Every first frame from which the whole cluster can be hidden for `run` frames: the cluster
/// complete from the frame before to the frame after (as the study of docs/validation.md hides
/// its gaps).
fn complete_runs(trial: &MarkerTrial, track: &ClusterTrack, run: usize) -> Vec<usize> {
    let frames = trial.positions.len();
    if run == 0 || frames < run + 2 {
        return Vec::new();
    }
    let complete: Vec<bool> =
        (0..frames).map(|f| track.markers.iter().all(|&m| trial.positions[f][m].is_some())).collect();
    // The length of the complete stretch ending at each frame.
    let mut stretch = 0usize;
    let mut starts = Vec::new();
    for (f, &c) in complete.iter().enumerate() {
        stretch = if c { stretch + 1 } else { 0 };
        // Frames f − run − 1 ..= f complete: a run from f − run, with a frame on each side.
        if stretch >= run + 2 {
            starts.push(f - run);
        }
    }
    starts
}

/// For the whole cluster hidden over `gap` (complete from the frame before to the frame after):
/// per cluster marker, per hidden frame, the errors of the bridged prediction
/// ([`bridge_across`], the end offsets against the measured poses blended across), of the
/// marker's own line and of its own cubic spline ([`marker_cubic`]; the bridged error where
/// there is none). `None` where the pose cannot be bridged.
fn hidden_run_errors(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    gap: Range<usize>,
    bridge: &SplineOptions,
) -> Option<Vec<RunErrors>> {
    let (before, after) = (gap.start - 1, gap.end);
    let spline = bridge_across(track, bridge, &gap)?;
    let pose_at = |f: usize| track.frames.binary_search(&f).ok().map(|i| track.poses[i]);
    let (pb, pa) = (pose_at(before)?, pose_at(after)?);
    let poses: Vec<Isometry3<f64>> = gap.clone().map(|g| spline.pose(trial.times[g]).ok()).collect::<Option<_>>()?;
    let mut out = Vec::with_capacity(track.markers.len());
    for (k, &m) in track.markers.iter().enumerate() {
        let place = |pose: &Isometry3<f64>| (pose * Point3::from(track.body[k])).coords;
        let (xb, xa) = (trial.positions[before][m]?, trial.positions[after][m]?);
        let (ob, oa) = (xb - place(&pb), xa - place(&pa));
        let cubic = marker_cubic(trial, m, &gap);
        let errors = gap
            .clone()
            .zip(&poses)
            .map(|(g, pose)| {
                let w = (g - before) as f64 / (after - before) as f64;
                let truth = trial.positions[g][m]?;
                let bridged = place(pose) + ob * (1.0 - w) + oa * w;
                let line = xb * (1.0 - w) + xa * w;
                let own_cubic = match &cubic {
                    Some(c) => c.pose(trial.times[g]).ok()?.translation.vector,
                    None => bridged,
                };
                Some([bridged - truth, line - truth, own_cubic - truth])
            })
            .collect::<Option<RunErrors>>()?;
        out.push(errors);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::markers::track_partial_cluster;

    /// A four-marker cluster spinning at a constant rate about a fixed axis while moving at a
    /// constant velocity (a screw motion, which the screw spline reproduces exactly, its markers
    /// on helices that no cubic does); marker 0 also slides along x by `sliding` mm on a smooth curve of its own
    /// (a marker on skin).
    fn trial(frames: usize, sliding: f64) -> (MarkerTrial, Vec<String>) {
        // No marker on the spin axis (the body's z axis), where it would move on a line.
        let body = [
            Vector3::new(50.0, 40.0, 0.0),
            Vector3::new(150.0, 40.0, 0.0),
            Vector3::new(50.0, 120.0, 0.0),
            Vector3::new(80.0, 60.0, 60.0),
        ];
        let labels: Vec<String> = (0..4).map(|i| format!("M{i}")).collect();
        let positions = (0..frames)
            .map(|f| {
                let t = f as f64 / 100.0;
                let pose = Isometry3::new(Vector3::new(0.0, 0.0, 200.0 * t), Vector3::new(0.0, 0.0, 6.0 * t));
                body.iter()
                    .enumerate()
                    .map(|(j, b)| {
                        let slide =
                            if j == 0 { Vector3::new(sliding * (9.0 * t).sin(), 0.0, 0.0) } else { Vector3::zeros() };
                        Some((pose * Point3::from(*b)).coords + slide)
                    })
                    .collect()
            })
            .collect();
        let times = (0..frames).map(|f| f as f64 / 100.0).collect();
        let t = MarkerTrial {
            labels: labels.clone(),
            times,
            positions,
            units: "mm".into(),
            rate: 100.0,
            warnings: Vec::new(),
        };
        (t, labels)
    }

    #[test]
    fn a_rigid_cluster_keeps_the_bridge_and_a_sliding_marker_takes_its_own_curve() {
        // The screw spline reproduces a constant screw motion exactly.
        let bridge = SplineOptions::screw();
        let (rigid, labels) = trial(500, 0.0);
        let track = track_partial_cluster(&rigid, &labels, None).unwrap();
        let (mixes, runs) = hidden_cluster_mixes(&rigid, &track, 10, &bridge);
        assert_eq!(runs, OWN_TRACK_FOLDS);
        // The bridge is exact, either of a marker's own curves is not.
        for m in &mixes {
            assert_eq!(*m, HiddenMix::BRIDGED, "rigid cluster");
        }
        let (sliding, _) = trial(500, 20.0);
        let track = track_partial_cluster(&sliding, &labels, None).unwrap();
        let (mixes, _) = hidden_cluster_mixes(&sliding, &track, 10, &bridge);
        // Marker 0 slides on a curve of its own, which its cubic follows and no pose does (the
        // slide also tilts the registered poses, so the others lean on their cubics as well).
        assert!(mixes[0].cubic > 0.5, "sliding marker: {:?}", mixes[0]);
    }

    #[test]
    fn too_few_places_give_the_bridge() {
        let (t, labels) = trial(14, 0.0);
        let track = track_partial_cluster(&t, &labels, None).unwrap();
        assert_eq!(hidden_cluster_mixes(&t, &track, 10, &SplineOptions::c2()), (vec![HiddenMix::BRIDGED; 4], 0));
    }

    #[test]
    fn the_marker_cubic_passes_through_its_samples_and_needs_two_on_each_side() {
        let (t, _) = trial(40, 0.0);
        let c = marker_cubic(&t, 1, &(20..25)).unwrap();
        for f in [12, 19, 25, 32] {
            let x = c.pose(t.times[f]).unwrap().translation.vector;
            assert!((x - t.positions[f][1].unwrap()).norm() < 1e-9, "frame {f}");
        }
        assert!(marker_cubic(&t, 1, &(1..5)).is_none());
    }
}
