//! How much of a marker's own track goes into a gap where the cluster's pose is still measured
//! (three or more of the other markers visible): the rigid prediction from the other markers
//! carries their frame-to-frame noise and the cluster's deformation (skin) into the filled
//! marker, while the marker's own straight line between the gap's ends carries none of that but
//! misses the motion's curvature, an error that grows with the gap's length. The fill uses the
//! combination `(1 − a) · rigid + a · linear` with the weight `a ∈ [0, 1]` that minimises the
//! mean error on runs of the same length hidden from the trial's own visible samples: short gaps
//! of a noisy cluster lean on the marker's own track, long gaps of a fast motion on the pose.

use nalgebra::Vector3;

use crate::markers::{subset_aspect, ClusterTrack, MarkerTrial, MIN_SUBSET_ASPECT};

/// Largest number of hidden runs a weight is estimated from (spread evenly over the eligible
/// places): as for the spline's cross-validation (`kinspline::selection::CV_FOLDS`), enough to
/// estimate a mean error to about a tenth, and a bounded cost. Four times as many changed the
/// fill study's pooled errors by at most 2 % (0.411 → 0.418 mm, OptiTrack 5-frame gaps).
pub const OWN_TRACK_FOLDS: usize = 60;

/// The weights tried: `0, 1/WEIGHT_STEPS, …, 1`. Steps of 0.05 change the combination's error
/// by far less than the spread between hidden runs.
pub const WEIGHT_STEPS: usize = 20;

/// Fewer hidden runs than this give no weight (the rigid prediction alone, weight 0): a weight
/// from a handful of runs is itself mostly noise.
pub const MIN_OWN_TRACK_FOLDS: usize = 5;

/// The weight of the `k`-th cluster marker's own linear track for its gaps of `run` frames, and
/// the number of hidden runs it was estimated from (0, and weight 0, with too few places). Per
/// marker, because the markers of one cluster differ: one on soft tissue moves against the
/// others, which its own track sees and the rigid prediction does not.
pub fn own_track_weight(trial: &MarkerTrial, track: &ClusterTrack, k: usize, run: usize) -> (f64, usize) {
    let starts = eligible_starts(trial, track, k, run);
    if starts.len() < MIN_OWN_TRACK_FOLDS {
        return (0.0, 0);
    }
    let step = (starts.len() as f64 / OWN_TRACK_FOLDS as f64).max(1.0);
    let picked: Vec<usize> =
        (0..starts.len().min(OWN_TRACK_FOLDS)).map(|i| starts[(i as f64 * step) as usize]).collect();
    let errors: Vec<(Vector3<f64>, Vector3<f64>)> =
        picked.iter().filter_map(|&start| hidden_run_errors(trial, track, k, start, run)).flatten().collect();
    // The weight on the grid with the least mean distance (the fill's own measure of error;
    // a squared error would let one glitch of another marker decide).
    let mean_distance = |a: f64| errors.iter().map(|(er, el)| (er + (el - er) * a).norm()).sum::<f64>();
    let weight = (0..=WEIGHT_STEPS)
        .map(|i| i as f64 / WEIGHT_STEPS as f64)
        .min_by(|&a, &b| mean_distance(a).total_cmp(&mean_distance(b)))
        .unwrap_or(0.0);
    (weight, picked.len())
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
/// frame before to the frame after, [`eligible_starts`]): per hidden frame, the error of the
/// rigid prediction (the pose from the other markers, with the end offsets measured from the
/// same markers blended across, as the fill does) and of the marker's own linear track.
fn hidden_run_errors(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    k: usize,
    start: usize,
    run: usize,
) -> Option<Vec<(Vector3<f64>, Vector3<f64>)>> {
    let (m, others): (usize, Vec<usize>) = (track.markers[k], (0..track.markers.len()).filter(|&j| j != k).collect());
    let reference: Vec<Vector3<f64>> = others.iter().map(|&j| track.body[j]).collect();
    let predict = |f: usize| -> Option<Vector3<f64>> {
        let b: Vec<Vector3<f64>> =
            others.iter().map(|&j| trial.positions[f][track.markers[j]]).collect::<Option<_>>()?;
        let r = kinspline::registration::register(&reference, &b)?;
        Some((r.pose * nalgebra::Point3::from(track.body[k])).coords)
    };
    let (before, after) = (start - 1, start + run);
    let (xb, xa) = (trial.positions[before][m]?, trial.positions[after][m]?);
    let (ob, oa) = (xb - predict(before)?, xa - predict(after)?);
    (start..after)
        .map(|g| {
            let w = (g - before) as f64 / (after - before) as f64;
            let truth = trial.positions[g][m]?;
            let rigid = predict(g)? + ob * (1.0 - w) + oa * w;
            let linear = xb * (1.0 - w) + xa * w;
            Some((rigid - truth, linear - truth))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::markers::track_partial_cluster;
    use nalgebra::{Isometry3, Point3};

    /// A four-marker cluster turning and moving; `jitter` moves each marker by a fixed
    /// pseudo-random pattern per frame (a deforming, noisy cluster).
    fn trial(frames: usize, jitter: f64) -> (MarkerTrial, Vec<String>) {
        let body = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(100.0, 0.0, 0.0),
            Vector3::new(0.0, 80.0, 0.0),
            Vector3::new(30.0, 20.0, 60.0),
        ];
        let labels: Vec<String> = (0..4).map(|i| format!("M{i}")).collect();
        let mut positions = Vec::new();
        for f in 0..frames {
            let t = f as f64 / 100.0;
            let pose = Isometry3::new(
                Vector3::new(500.0 * t.sin(), 200.0 * t, 50.0 * (2.0 * t).cos()),
                Vector3::new(0.8 * t.sin(), 0.5 * t, 0.2),
            );
            let row: Vec<Option<Vector3<f64>>> = body
                .iter()
                .enumerate()
                .map(|(j, b)| {
                    let n = ((f * 7 + j * 13) % 11) as f64 / 10.0 - 0.5;
                    let wobble = Vector3::new(n, -n * 0.7, n * 0.3) * jitter;
                    Some((pose * Point3::from(*b)).coords + wobble)
                })
                .collect();
            positions.push(row);
        }
        let times = (0..frames).map(|f| f as f64 / 100.0).collect();
        (
            MarkerTrial {
                labels: labels.clone(),
                times,
                positions,
                units: "mm".into(),
                rate: 100.0,
                warnings: Vec::new(),
            },
            labels,
        )
    }

    #[test]
    fn a_rigid_cluster_leans_on_the_pose_and_a_noisy_one_on_the_marker() {
        let (rigid, labels) = trial(400, 0.0);
        let track = track_partial_cluster(&rigid, &labels, None).unwrap();
        let (w, folds) = own_track_weight(&rigid, &track, 1, 20);
        assert_eq!(folds, OWN_TRACK_FOLDS);
        // Exact rigid prediction: any weight on the line adds its curvature error.
        assert!(w < 1e-6, "rigid cluster: weight {w}");
        let (noisy, _) = trial(400, 2.0);
        let track = track_partial_cluster(&noisy, &labels, None).unwrap();
        let (short, _) = own_track_weight(&noisy, &track, 1, 2);
        let (long, _) = own_track_weight(&noisy, &track, 1, 40);
        // Over two frames the line is nearly exact and the pose carries the jitter; over forty
        // the line misses the motion.
        assert!(short > 0.5, "short gaps of a noisy cluster: weight {short}");
        assert!(long < short, "long gaps: weight {long} against {short}");
    }

    #[test]
    fn too_few_places_give_the_rigid_prediction() {
        let (t, labels) = trial(12, 1.0);
        let track = track_partial_cluster(&t, &labels, None).unwrap();
        // One place for a run of ten.
        assert_eq!(own_track_weight(&t, &track, 1, 10), (0.0, 0));
        assert_eq!(own_track_weight(&t, &track, 1, 20), (0.0, 0));
    }
}
