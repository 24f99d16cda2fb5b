//! A cluster's pose bridged across a gap relative to another body of the trial: the idea of the
//! "relational" gap fill of commercial tools (issue 15 names Qualisys Track Manager's), which
//! fills a marker from its neighbours, applied to the rigid-body pose of a segment whose markers
//! are all hidden while a neighbouring segment is seen.
//!
//! Where cluster A is hidden throughout a gap (the fill applies it there only,
//! [`crate::marker_fill`]) but another cluster B given to the fill is measured throughout it,
//! A's pose in B's frame, `B⁻¹ A`, is often far easier to bridge than A's pose in the laboratory:
//! a hand's pose relative to the forearm changes only by the wrist's motion, while in the
//! laboratory it follows the swing of the whole arm. The relative poses at the frames where both
//! are measured are bridged by the fill's spline (the same configuration as A's own bridge of
//! that length, through [`CV_WINDOW`](kinspline::selection::CV_WINDOW) poses on either side) and
//! put back through B's measured pose: `A(f) = B(f) · S(t_f)`. At the gap's ends both bridges
//! meet A's measured poses, and both are frame-invariant: a change of laboratory frame moves A
//! and B alike and leaves `B⁻¹ A` unchanged.
//!
//! Which bridge a gap length gets is chosen on the trial itself: runs of that length between
//! frames where A is complete, with B measured throughout, are hidden; both bridges fill A's
//! markers there (end offsets blended, as the fill does), and the body whose bridge has the least
//! mean error on the markers the trial measured inside the runs is taken only if it beats A's own
//! bridge clearly ([`kinspline::selection::wins_clearly`], on runs that do not overlap): two
//! bodies that move independently give a relative pose no easier to bridge, and the fill then
//! keeps A's own. A trial too short for enough runs of a long gap's length is scored on shorter
//! runs ([`choose_reference`]).

use std::ops::Range;

use kinspline::SplineOptions;
use nalgebra::{Isometry3, Point3};

use crate::hidden_cluster::apart;
use crate::markers::{ClusterTrack, MarkerTrial};
use crate::own_track::{bridge_across, measured_pose, MIN_OWN_TRACK_FOLDS, OWN_TRACK_FOLDS};

/// Another body of the trial that a cluster's pose may be bridged relative to: a cluster given
/// to the same fill, tracked on the trial as read.
#[derive(Clone, Debug)]
pub struct Reference {
    /// Its name (for reports).
    pub name: String,
    /// Its measured poses.
    pub track: ClusterTrack,
}

/// Which bridge fills one length of a cluster's pose gaps, and what the hidden runs measured.
#[derive(Clone, Debug, PartialEq)]
pub struct RelativeChoice {
    /// The gap length (frames without a pose).
    pub length: usize,
    /// The index (among the fill's references) of the body the pose is bridged relative to;
    /// `None`: the cluster's own pose.
    pub reference: Option<usize>,
    /// The name of the reference the errors below are of: the chosen one, or the best one tried
    /// where none won clearly (`None`: none had enough places).
    pub reference_name: Option<String>,
    /// The length of the runs hidden to choose: the gap length, or shorter where the trial has
    /// too few places for runs that long ([`choose_reference`]).
    pub scored_length: usize,
    /// Hidden runs the chosen reference (or, with `None`, the best one tried) was scored on; 0
    /// with too few places for any.
    pub runs: usize,
    /// Mean marker error (file units) of the cluster's own bridge on those runs.
    pub own_error: f64,
    /// Mean marker error of the bridge relative to that reference on the same runs.
    pub relative_error: f64,
}

impl RelativeChoice {
    /// The cluster's own bridge, with nothing measured.
    pub fn own(length: usize) -> Self {
        RelativeChoice {
            length,
            reference: None,
            reference_name: None,
            scored_length: length,
            runs: 0,
            own_error: f64::NAN,
            relative_error: f64::NAN,
        }
    }
}

/// The poses of `track` relative to `reference` (`B⁻¹ A`) at the frames where both are measured,
/// as a track of their own (its other fields those of `track`).
pub fn relative_track(track: &ClusterTrack, reference: &ClusterTrack) -> ClusterTrack {
    let mut out = ClusterTrack {
        times: Vec::new(),
        poses: Vec::new(),
        rms: Vec::new(),
        frames: Vec::new(),
        used: Vec::new(),
        ..track.clone()
    };
    for (i, &f) in track.frames.iter().enumerate() {
        if let Some(b) = measured_pose(reference, f) {
            out.times.push(track.times[i]);
            out.poses.push(b.inverse() * track.poses[i]);
            out.rms.push(track.rms[i]);
            out.frames.push(f);
            out.used.push(track.used[i]);
        }
    }
    out
}

/// The pose of the cluster at each frame of `gap` bridged relative to `reference` (module
/// documentation): `relative` is [`relative_track`] of the cluster against it, `options` the
/// bridge's spline configuration. `None` where the reference is not measured at every frame of
/// the gap or the relative pose cannot be bridged.
pub fn bridge_relative(
    trial: &MarkerTrial,
    relative: &ClusterTrack,
    reference: &ClusterTrack,
    options: &SplineOptions,
    gap: &Range<usize>,
) -> Option<Vec<Isometry3<f64>>> {
    let spline = bridge_across(relative, options, gap)?;
    gap.clone().map(|g| Some(measured_pose(reference, g)? * spline.pose(trial.times[g]).ok()?)).collect()
}

/// The bridge for gaps of `run` frames of `track`'s pose: its own, or relative to one of
/// `references` (with their [`relative_track`]s `relatives`), chosen on hidden runs (module
/// documentation). `options` is the spline configuration of the cluster's own bridge of that
/// length. Where no reference has [`MIN_OWN_TRACK_FOLDS`] places for runs of `run` frames (a long
/// gap in a short trial), the runs are halved until one has: a body that carries the cluster
/// across half the gap's length is the candidate to carry it across the whole.
pub fn choose_reference(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    references: &[Reference],
    relatives: &[ClusterTrack],
    run: usize,
    options: &SplineOptions,
) -> RelativeChoice {
    let mut scored_run = run;
    let scored = loop {
        let scored = score_references(trial, track, references, relatives, scored_run, options);
        if !scored.is_empty() || scored_run <= 1 {
            break scored;
        }
        scored_run /= 2;
    };
    // A clear win first, then the least relative error against the own bridge's on the same runs.
    let ratio = |own: &[f64], rel: &[f64]| mean(rel) / mean(own);
    let best = scored.iter().min_by(|a, b| (!a.3).cmp(&!b.3).then(ratio(&a.1, &a.2).total_cmp(&ratio(&b.1, &b.2))));
    match best {
        Some((r, own, rel, wins)) => RelativeChoice {
            length: run,
            reference: wins.then_some(*r),
            reference_name: Some(references[*r].name.clone()),
            scored_length: scored_run,
            runs: own.len(),
            own_error: mean(own),
            relative_error: mean(rel),
        },
        None => RelativeChoice::own(run),
    }
}

/// Per reference with at least [`MIN_OWN_TRACK_FOLDS`] runs of `run` frames to hide
/// ([`places`]): its index, the own bridge's and the relative bridge's mean marker error on
/// each run ([`marker_error`]), and whether the relative one wins clearly.
fn score_references(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    references: &[Reference],
    relatives: &[ClusterTrack],
    run: usize,
    options: &SplineOptions,
) -> Vec<(usize, Vec<f64>, Vec<f64>, bool)> {
    let mut scored = Vec::new();
    // The own bridge's error per run start, shared by the references whose runs start there.
    let mut own_at: std::collections::HashMap<usize, Option<f64>> = std::collections::HashMap::new();
    for (r, (reference, relative)) in references.iter().zip(relatives).enumerate() {
        let starts = places(trial, track, &reference.track, run);
        if starts.len() < MIN_OWN_TRACK_FOLDS {
            continue;
        }
        let step = (starts.len() as f64 / OWN_TRACK_FOLDS as f64).max(1.0);
        let (mut own, mut rel) = (Vec::new(), Vec::new());
        for i in 0..starts.len().min(OWN_TRACK_FOLDS) {
            let start = starts[(i as f64 * step) as usize];
            let gap = start..start + run;
            let Some(e_rel) = bridge_relative(trial, relative, &reference.track, options, &gap)
                .and_then(|poses| marker_error(trial, track, &gap, &poses))
            else {
                continue;
            };
            let own_bridge = || {
                let s = bridge_across(track, options, &gap)?;
                let poses = gap.clone().map(|g| s.pose(trial.times[g]).ok()).collect::<Option<Vec<_>>>()?;
                marker_error(trial, track, &gap, &poses)
            };
            if let Some(e_own) = *own_at.entry(start).or_insert_with(own_bridge) {
                own.push(e_own);
                rel.push(e_rel);
            }
        }
        if own.len() >= MIN_OWN_TRACK_FOLDS {
            let wins = kinspline::selection::wins_clearly(&rel, &own);
            scored.push((r, own, rel, wins));
        }
    }
    scored
}

/// The first frames of runs of `run` frames, none overlapping ([`apart`]), that can be hidden to
/// score a bridge relative to `reference`: the cluster complete at the frame before the run and
/// at the frame after it (the bridges' ends and the fill's end offsets), the reference measured
/// at every frame from the one before to the one after. Inside the run, whatever the trial
/// measured of the cluster is the truth.
fn places(trial: &MarkerTrial, track: &ClusterTrack, reference: &ClusterTrack, run: usize) -> Vec<usize> {
    let frames = trial.positions.len();
    if run == 0 || frames < run + 2 {
        return Vec::new();
    }
    let complete = |f: usize| track.markers.iter().all(|&m| trial.positions[f][m].is_some());
    let mut seen = vec![false; frames];
    for &f in &reference.frames {
        seen[f] = true;
    }
    // The first frame at or after each frame where the reference is not measured.
    let mut next_unseen = vec![frames; frames + 1];
    for f in (0..frames).rev() {
        next_unseen[f] = if seen[f] { next_unseen[f + 1] } else { f };
    }
    let starts: Vec<usize> =
        (1..frames - run).filter(|&s| complete(s - 1) && complete(s + run) && next_unseen[s - 1] > s + run).collect();
    apart(&starts, run)
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

/// The mean distance, over the cluster's markers measured in the frames of `gap`, between the
/// markers as the `poses` (one per frame of the gap) put them, with the end offsets against the
/// measured poses at the frames before and after the gap blended across it (as the fill does),
/// and as they were measured. `None` where a marker or a pose is missing at an end, or no marker
/// was measured inside.
fn marker_error(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    gap: &Range<usize>,
    poses: &[Isometry3<f64>],
) -> Option<f64> {
    let (before, after) = (gap.start.checked_sub(1)?, gap.end);
    let (pose_before, pose_after) = (*measured_pose(track, before)?, *measured_pose(track, after)?);
    let (mut total, mut count) = (0.0, 0usize);
    for (k, &m) in track.markers.iter().enumerate() {
        let place = |pose: &Isometry3<f64>| (pose * Point3::from(track.body[k])).coords;
        let ob = trial.positions[before][m]? - place(&pose_before);
        let oa = trial.positions[after][m]? - place(&pose_after);
        for (g, pose) in gap.clone().zip(poses) {
            let Some(truth) = trial.positions[g][m] else { continue };
            let w = (g - before) as f64 / (after - before) as f64;
            total += (place(pose) + ob * (1.0 - w) + oa * w - truth).norm();
            count += 1;
        }
    }
    (count > 0).then(|| total / count as f64)
}
