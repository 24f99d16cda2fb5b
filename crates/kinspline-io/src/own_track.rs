//! How a marker's gap is filled where the cluster's pose is still measured (three or more of the
//! other markers visible). Three predictions compete:
//!
//! * the **rigid** one, from the pose measured from the other markers in each gap frame: it
//!   carries their frame-to-frame noise and the cluster's deformation (skin) into the filled
//!   marker;
//! * the **bridged** one, from the pose that the fill's spline carries across the gap from the
//!   measured poses on either side (as if the whole cluster were hidden there): free of the gap
//!   frames' registration noise, but it misses what the motion did inside the gap;
//! * the marker's own **straight line** between the gap's ends: no registration at all, but it
//!   misses the motion's curvature, an error that grows with the gap's length.
//!
//! The fill uses the combination `r · rigid + b · bridged + a · line` (`r + b + a = 1`, each
//! weight in steps of [`crate::mix::WEIGHT_STEPS`]) that minimises the mean error on runs of the
//! same length hidden from the trial's own visible samples ([`crate::mix`]): short gaps of a
//! noisy cluster lean on the line or the bridge, long gaps of a fast motion on the measured pose.

use std::ops::Range;

use kinspline::{KinematicSpline, SplineOptions};
use nalgebra::{Isometry3, Point3, Vector3};

use crate::markers::{subset_aspect, ClusterTrack, MarkerTrial, MIN_SUBSET_ASPECT};
use crate::mix::{combine, least_error, RunErrors, Weights};

/// Largest number of hidden runs the weights are estimated from (spread evenly over the eligible
/// places), as for the spline's choice per gap length (`kinspline::selection::GAP_FOLDS`): two
/// weights come from the same runs. In the fill study (docs/validation.md, seed 15), 240
/// instead of 60 runs changed the OptiTrack one-marker gaps of 5–80 frames from 0.348, 0.715,
/// 0.772, 0.987 and 1.083 mm to 0.351, 0.747, 0.775, 0.900 and 1.083, and the Vicon ones from
/// 0.066, 0.100, 0.197, 0.184 and 0.356 to 0.064, 0.103, 0.176, 0.184 and 0.356: better where
/// the runs are long and few, a little worse at 10 frames. With the rigid prediction and the
/// line alone, four times 60 changed the pooled errors by at most 2 %.
pub const OWN_TRACK_FOLDS: usize = 240;

/// Fewer hidden runs than this give no weight (the rigid prediction alone): a weight from a
/// handful of runs is itself mostly noise.
pub const MIN_OWN_TRACK_FOLDS: usize = 5;

/// The weights of the three predictions of a hidden sample (module documentation); they sum to
/// one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mix {
    /// The pose measured from the other markers in the gap frame.
    pub rigid: f64,
    /// The pose bridged across the gap by the spline.
    pub bridged: f64,
    /// The marker's own straight line.
    pub line: f64,
}

impl Mix {
    /// The rigid prediction alone (the fill without cross-validated weights).
    pub const RIGID: Mix = Mix { rigid: 1.0, bridged: 0.0, line: 0.0 };

    /// The weights as `[rigid, bridged, line]` ([`crate::mix`]).
    fn weights(&self) -> Weights {
        [self.rigid, self.bridged, self.line]
    }

    fn from_weights(w: Weights) -> Mix {
        Mix { rigid: w[0], bridged: w[1], line: w[2] }
    }

    /// The combined error (or prediction) from the three.
    pub fn apply(&self, rigid: Vector3<f64>, bridged: Vector3<f64>, line: Vector3<f64>) -> Vector3<f64> {
        combine(&self.weights(), &[rigid, bridged, line])
    }
}

/// The mix for the `k`-th cluster marker's gaps of `run` frames, and the number of hidden runs it
/// was estimated from (0, and the rigid prediction alone, with too few places). Per marker,
/// because the markers of one cluster differ: one on soft tissue moves against the others, which
/// its own track sees and the rigid prediction does not. `bridge` is the spline configuration
/// that bridges pose gaps of this length (the fill's); without it the bridged prediction is not
/// offered.
pub fn own_track_mix(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    k: usize,
    run: usize,
    bridge: Option<&SplineOptions>,
) -> (Mix, usize) {
    let starts = eligible_starts(trial, track, k, run);
    if starts.len() < MIN_OWN_TRACK_FOLDS {
        return (Mix::RIGID, 0);
    }
    let step = (starts.len() as f64 / OWN_TRACK_FOLDS as f64).max(1.0);
    let picked: Vec<usize> =
        (0..starts.len().min(OWN_TRACK_FOLDS)).map(|i| starts[(i as f64 * step) as usize]).collect();
    let runs: Vec<RunErrors> =
        picked.iter().filter_map(|&start| hidden_run_errors(trial, track, k, start, run, bridge)).collect();
    // The bridged pose joins only where it wins clearly over the rigid prediction and the line
    // alone: it is one more weight estimated from the same runs.
    let without = least_error(&runs, |w| w[1] == 0.0);
    let chosen = match bridge {
        Some(_) => {
            let with = least_error(&runs, |_| true);
            if kinspline::selection::wins_clearly(&with.1, &without.1) {
                with.0
            } else {
                without.0
            }
        }
        None => without.0,
    };
    (Mix::from_weights(chosen), picked.len())
}

/// The spline through the cluster's measured poses on either side of the frames `gap` (up to
/// [`kinspline::selection::CV_WINDOW`] on each side, none from inside it), configured by
/// `options`: the pose as the fill would bridge it were the whole cluster hidden there. `None`
/// without a measured pose on each side, or where the spline cannot be built.
pub fn bridge_across(track: &ClusterTrack, options: &SplineOptions, gap: &Range<usize>) -> Option<KinematicSpline> {
    let window = kinspline::selection::CV_WINDOW;
    let first_inside = track.frames.partition_point(|&f| f < gap.start);
    let first_after = track.frames.partition_point(|&f| f < gap.end);
    if first_inside == 0 || first_after == track.frames.len() {
        return None;
    }
    let keep = first_inside.saturating_sub(window)..first_inside;
    let after = first_after..(first_after + window).min(track.frames.len());
    let (times, poses): (Vec<f64>, Vec<Isometry3<f64>>) =
        keep.chain(after).map(|i| (track.times[i], track.poses[i])).unzip();
    KinematicSpline::new(&times, &poses, options).ok()
}

/// The cluster's measured pose at frame `f`, if there is one.
pub(crate) fn measured_pose(track: &ClusterTrack, f: usize) -> Option<&Isometry3<f64>> {
    track.frames.binary_search(&f).ok().map(|i| &track.poses[i])
}

/// Every first frame from which a run of `run` frames of marker `k` can be hidden: the cluster
/// complete from the frame before to the frame after, and at each hidden frame the other markers
/// not near-collinear.
fn eligible_starts(trial: &MarkerTrial, track: &ClusterTrack, k: usize, run: usize) -> Vec<usize> {
    let frames = trial.positions.len();
    if run == 0 || frames < run + 2 {
        return Vec::new();
    }
    let good: Vec<bool> = (0..frames).map(|f| others_define_pose(trial, track, k, f)).collect();
    let mut starts = Vec::new();
    // A sliding count of good frames over the run.
    let mut count = good[1..=run].iter().filter(|&&g| g).count();
    for start in 1..=frames - run - 1 {
        if start > 1 {
            count = count + usize::from(good[start + run - 1]) - usize::from(good[start - 1]);
        }
        if count == run && good[start - 1] && good[start + run] {
            starts.push(start);
        }
    }
    starts
}

/// Whether the cluster is complete at frame `f` and the other markers than `k` give a pose
/// there. Only complete frames host a hidden run: a sample next to another marker's dropout is
/// itself of doubtful quality (markers near an occlusion flicker), and the study of
/// docs/validation.md hides its gaps in complete stretches as well.
fn others_define_pose(trial: &MarkerTrial, track: &ClusterTrack, k: usize, f: usize) -> bool {
    if track.markers.iter().any(|&m| trial.positions[f][m].is_none()) {
        return false;
    }
    let others: Vec<Vector3<f64>> =
        (0..track.markers.len()).filter(|&j| j != k).filter_map(|j| trial.positions[f][track.markers[j]]).collect();
    others.len() >= 3 && subset_aspect(&others) >= MIN_SUBSET_ASPECT
}

/// For a run of marker `k` hidden from `start` for `run` frames (the cluster complete from the
/// frame before to the frame after, [`eligible_starts`]): per hidden frame, the errors of the
/// rigid prediction (the pose from the other markers, with the end offsets measured from the
/// same markers blended across, as the fill does), of the bridged one (the pose carried across
/// the run by [`bridge_across`], the end offsets against the measured poses blended across; the
/// rigid error where there is no bridge) and of the marker's own linear track.
fn hidden_run_errors(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    k: usize,
    start: usize,
    run: usize,
    bridge: Option<&SplineOptions>,
) -> Option<RunErrors> {
    let (m, others): (usize, Vec<usize>) = (track.markers[k], (0..track.markers.len()).filter(|&j| j != k).collect());
    let reference: Vec<Vector3<f64>> = others.iter().map(|&j| track.body[j]).collect();
    let place = |pose: &Isometry3<f64>| (pose * Point3::from(track.body[k])).coords;
    let predict = |f: usize| -> Option<Vector3<f64>> {
        let b: Vec<Vector3<f64>> =
            others.iter().map(|&j| trial.positions[f][track.markers[j]]).collect::<Option<_>>()?;
        Some(place(&kinspline::registration::register(&reference, &b)?.pose))
    };
    let (before, after) = (start - 1, start + run);
    let (xb, xa) = (trial.positions[before][m]?, trial.positions[after][m]?);
    let (ob, oa) = (xb - predict(before)?, xa - predict(after)?);
    let spline = bridge.and_then(|o| bridge_across(track, o, &(start..after)));
    let bridge_ends = (xb - place(measured_pose(track, before)?), xa - place(measured_pose(track, after)?));
    (start..after)
        .map(|g| {
            let w = (g - before) as f64 / (after - before) as f64;
            let truth = trial.positions[g][m]?;
            let rigid = predict(g)? + ob * (1.0 - w) + oa * w;
            let bridged = match &spline {
                Some(s) => place(&s.pose(trial.times[g]).ok()?) + bridge_ends.0 * (1.0 - w) + bridge_ends.1 * w,
                None => rigid,
            };
            let linear = xb * (1.0 - w) + xa * w;
            Some([rigid - truth, bridged - truth, linear - truth])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::markers::track_partial_cluster;
    use crate::test_clusters::{moving, placed, trial_of, BODY};

    /// A four-marker cluster turning and moving; `jitter` moves each marker by a fixed
    /// pseudo-random pattern per frame (a deforming, noisy cluster).
    fn trial(frames: usize, jitter: f64) -> (MarkerTrial, Vec<String>) {
        moving_trial(frames, jitter, 1.0)
    }

    /// [`trial`] with the motion `speed` times as fast.
    fn moving_trial(frames: usize, jitter: f64, speed: f64) -> (MarkerTrial, Vec<String>) {
        trial_of(frames, |f, j| {
            let n = ((f * 7 + j * 13) % 11) as f64 / 10.0 - 0.5;
            let wobble = Vector3::new(n, -n * 0.7, n * 0.3) * jitter;
            placed(&moving(speed * f as f64 / 100.0), BODY[j]) + wobble
        })
    }

    /// The mean error over the hidden runs of marker `k` with the mix `m`.
    fn mean_error(trial: &MarkerTrial, track: &ClusterTrack, run: usize, bridge: &SplineOptions, m: &Mix) -> f64 {
        let errors: Vec<[Vector3<f64>; 3]> = eligible_starts(trial, track, 1, run)
            .into_iter()
            .filter_map(|start| hidden_run_errors(trial, track, 1, start, run, Some(bridge)))
            .flatten()
            .collect();
        errors.iter().map(|[r, b, l]| m.apply(*r, *b, *l).norm()).sum::<f64>() / errors.len() as f64
    }

    #[test]
    fn a_rigid_cluster_leans_on_the_pose_and_a_noisy_one_on_the_marker() {
        let (rigid, labels) = trial(400, 0.0);
        let track = track_partial_cluster(&rigid, &labels, None).unwrap();
        let (m, folds) = own_track_mix(&rigid, &track, 1, 20, None);
        assert_eq!(folds, OWN_TRACK_FOLDS.min(400 - 22));
        // Exact rigid prediction: any weight on the line adds its curvature error.
        assert_eq!(m, Mix::RIGID, "rigid cluster");
        let (noisy, _) = trial(400, 2.0);
        let track = track_partial_cluster(&noisy, &labels, None).unwrap();
        let (short, _) = own_track_mix(&noisy, &track, 1, 2, None);
        let (long, _) = own_track_mix(&noisy, &track, 1, 40, None);
        // Over two frames the line is nearly exact and the pose carries the jitter; over forty
        // the line misses the motion.
        assert!(short.line > 0.5, "short gaps of a noisy cluster: {short:?}");
        assert!(long.line < short.line, "long gaps: {long:?} against {short:?}");
        assert_eq!(short.bridged + long.bridged, 0.0, "no bridge offered");
    }

    #[test]
    fn the_bridged_pose_joins_where_the_gap_frames_registration_is_noisy() {
        // Fast enough that the line misses the motion over five frames, and the registration
        // from three jittered markers is noisier than a spline through the poses around the gap.
        let (noisy, labels) = moving_trial(400, 2.0, 10.0);
        let track = track_partial_cluster(&noisy, &labels, None).unwrap();
        let bridge = SplineOptions::time_aware();
        let (with, _) = own_track_mix(&noisy, &track, 1, 5, Some(&bridge));
        let (without, _) = own_track_mix(&noisy, &track, 1, 5, None);
        let (e_with, e_without) =
            (mean_error(&noisy, &track, 5, &bridge, &with), mean_error(&noisy, &track, 5, &bridge, &without));
        println!("with the bridge {with:?}: {e_with:.4} mm; without {without:?}: {e_without:.4} mm");
        assert!(with.bridged > 0.0, "{with:?}");
        assert!((with.rigid + with.bridged + with.line - 1.0).abs() < 1e-12);
        assert!(e_with < 0.95 * e_without, "{e_with} against {e_without}");
        // A rigid cluster needs no bridge: the measured pose is exact.
        let (rigid, _) = trial(400, 0.0);
        let track = track_partial_cluster(&rigid, &labels, None).unwrap();
        assert_eq!(own_track_mix(&rigid, &track, 1, 5, Some(&bridge)).0, Mix::RIGID);
    }

    #[test]
    fn too_few_places_give_the_rigid_prediction() {
        let (t, labels) = trial(12, 1.0);
        let track = track_partial_cluster(&t, &labels, None).unwrap();
        // One place for a run of ten.
        let bridge = SplineOptions::time_aware();
        assert_eq!(own_track_mix(&t, &track, 1, 10, Some(&bridge)), (Mix::RIGID, 0));
        assert_eq!(own_track_mix(&t, &track, 1, 20, None), (Mix::RIGID, 0));
    }
}
