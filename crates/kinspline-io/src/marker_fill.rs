//! Rigid-body gap filling of marker trajectories (`kinspline fill-markers`): per cluster, the
//! poses of [`track_partial_cluster`] (every frame with three or more visible, non-collinear
//! markers), a spline through them across the frames where the cluster has no pose (gaps of up
//! to a limit), and every missing marker of the cluster rebuilt from its frame's pose —
//! measured or interpolated — and the reference configuration.
//!
//! A rebuilt marker is `R b + d` (the pose applied to the marker's reference position `b`),
//! plus, with [`FillOptions::blend_ends`], the offset between the measured marker and that
//! prediction at the two frames around the marker's gap, blended linearly across it: the
//! filled track then joins the measured one without a step at either end, and the reference
//! frame's own noise and a slow drift of the marker on the body (skin) are taken out. With a
//! perfectly rigid cluster the offsets are zero and both forms agree.

use kinspline::KinematicSpline;
use nalgebra::{Isometry3, Point3, Vector3};

use crate::c3d::{C3d, C3dError};
use crate::c3d_write::{append_group, replace_points, NewParameter, ParameterValue, PointSample};
use crate::markers::{track_partial_cluster, ClusterError, ClusterTrack, MarkerTrial};

/// The offsets measured − predicted at a marker gap's two ends (before, after), where known.
type EndOffsets = (Option<Vector3<f64>>, Option<Vector3<f64>>);

/// What [`fill_cluster`] does.
#[derive(Clone, Copy, Debug)]
pub struct FillOptions {
    /// Longest run of frames without a pose bridged by the spline (longer runs stay empty).
    pub max_gap_frames: usize,
    /// Blend the measured-minus-predicted offset at a marker gap's ends across it.
    pub blend_ends: bool,
    /// Reference frame (0-based) of the cluster's configuration; the first complete one when
    /// `None`.
    pub reference_frame: Option<usize>,
}

/// One filled sample: frame, the marker's index in the trial, its position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilledSample {
    /// Frame index (0-based).
    pub frame: usize,
    /// Marker index in the trial.
    pub marker: usize,
    /// The rebuilt position (file units).
    pub position: Vector3<f64>,
}

/// A run of frames without a pose that was longer than the limit (left empty).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RefusedGap {
    /// First frame without a pose (0-based).
    pub first: usize,
    /// Last frame without a pose.
    pub last: usize,
}

/// The result of filling one cluster.
#[derive(Clone, Debug)]
pub struct ClusterFill {
    /// The measured poses (from three or more markers).
    pub track: ClusterTrack,
    /// Every filled sample, by marker then frame.
    pub samples: Vec<FilledSample>,
    /// Frames whose pose the spline gave (no pose measured there, gap within the limit).
    pub interpolated_frames: usize,
    /// Gaps of poses over the limit, left unfilled.
    pub refused: Vec<RefusedGap>,
    /// Frames before the first or after the last measured pose (never extrapolated).
    pub outside: usize,
    /// The spline's configuration name (the automatic choice's, or the builder's).
    pub spline: String,
}

/// Why a cluster could not be filled.
#[derive(Debug, thiserror::Error)]
pub enum FillError {
    /// The cluster could not be tracked.
    #[error(transparent)]
    Cluster(#[from] ClusterError),
    /// The spline through the poses failed.
    #[error("the spline through the cluster's poses: {0}")]
    Spline(#[from] kinspline::Error),
}

/// The spline through a cluster's poses: the default (`KinematicSpline::auto`) or another.
pub type SplineBuilder<'a> =
    dyn Fn(&[f64], &[Isometry3<f64>]) -> Result<(KinematicSpline, String), kinspline::Error> + 'a;

/// The default spline: [`KinematicSpline::auto`], the configuration chosen by cross-validation.
pub fn default_spline(times: &[f64], poses: &[Isometry3<f64>]) -> Result<(KinematicSpline, String), kinspline::Error> {
    KinematicSpline::auto(times, poses)
}

/// Fills the missing samples of one cluster's markers (see the module documentation).
pub fn fill_cluster(
    trial: &MarkerTrial,
    labels: &[String],
    options: &FillOptions,
    build: &SplineBuilder,
) -> Result<ClusterFill, FillError> {
    let track = track_partial_cluster(trial, labels, options.reference_frame)?;
    let frames = trial.positions.len();
    let mut pose: Vec<Option<Isometry3<f64>>> = vec![None; frames];
    for (&f, p) in track.frames.iter().zip(&track.poses) {
        pose[f] = Some(*p);
    }
    let mut refused = Vec::new();
    let mut interpolated = 0;
    let mut name = String::new();
    if track.poses.len() >= 2 {
        let gaps: Vec<(usize, usize)> =
            track.frames.windows(2).filter(|w| w[1] > w[0] + 1).map(|w| (w[0] + 1, w[1] - 1)).collect();
        let bridged: Vec<(usize, usize)> =
            gaps.iter().copied().filter(|g| g.1 - g.0 < options.max_gap_frames).collect();
        refused = gaps
            .iter()
            .filter(|g| g.1 - g.0 >= options.max_gap_frames)
            .map(|&(first, last)| RefusedGap { first, last })
            .collect();
        if !bridged.is_empty() {
            let (spline, n) = build(&track.times, &track.poses)?;
            name = n;
            for (first, last) in bridged {
                for (f, slot) in pose.iter_mut().enumerate().take(last + 1).skip(first) {
                    *slot = Some(spline.pose(trial.times[f])?);
                    interpolated += 1;
                }
            }
        }
    }
    let outside = match (track.frames.first(), track.frames.last()) {
        (Some(&a), Some(&b)) => a + (frames - 1 - b),
        _ => frames,
    };
    let mut measured_pose = vec![false; frames];
    for &f in &track.frames {
        measured_pose[f] = true;
    }
    let sample = |f: usize, k: usize| trial.positions[f][track.markers[k]];
    let mut samples = Vec::new();
    for (k, &m) in track.markers.iter().enumerate() {
        let measured = |f: usize| trial.positions[f][m];
        // The offset measured − predicted at a frame where the marker and a pose are known.
        let offset =
            |f: usize| -> Option<Vector3<f64>> { Some(measured(f)? - (pose[f]? * Point3::from(track.body[k])).coords) };
        // The same with the pose registered from the subset `subset` of the cluster's markers
        // alone (those that gave a gap frame's pose): the prediction inside the gap and at its
        // ends then come from the same markers, so the subset's own bias (skin, noise) cancels.
        let subset_offset = |f: usize, subset: &[usize]| -> Option<Vector3<f64>> {
            let a: Vec<Vector3<f64>> = subset.iter().map(|&j| track.body[j]).collect();
            let b: Vec<Vector3<f64>> = subset.iter().map(|&j| sample(f, j)).collect::<Option<_>>()?;
            let r = kinspline::registration::register(&a, &b)?;
            Some(measured(f)? - (r.pose * Point3::from(track.body[k])).coords)
        };
        let mut f = 0;
        while f < frames {
            if measured(f).is_some() {
                f += 1;
                continue;
            }
            let start = f;
            while f < frames && measured(f).is_none() {
                f += 1;
            }
            // Marker gap start..f (exclusive); its measured neighbours start − 1 and f.
            let (b0, a0) = (start.checked_sub(1), (f < frames).then_some(f));
            let ends = (b0.and_then(offset), a0.and_then(offset));
            let mut by_subset: Vec<(Vec<usize>, EndOffsets)> = Vec::new();
            for g in start..f {
                let Some(p) = pose[g] else { continue };
                let mut x = (p * Point3::from(track.body[k])).coords;
                if options.blend_ends {
                    let (before, after) = if measured_pose[g] {
                        let subset: Vec<usize> = (0..track.markers.len()).filter(|&j| sample(g, j).is_some()).collect();
                        match by_subset.iter().find(|(s, _)| *s == subset) {
                            Some((_, e)) => *e,
                            None => {
                                let e = (
                                    b0.and_then(|b| subset_offset(b, &subset)).or(ends.0),
                                    a0.and_then(|a| subset_offset(a, &subset)).or(ends.1),
                                );
                                by_subset.push((subset, e));
                                e
                            }
                        }
                    } else {
                        ends
                    };
                    x += match (before, after) {
                        (Some(a), Some(b)) => {
                            let w = (g + 1 - start) as f64 / (f + 1 - start) as f64;
                            a * (1.0 - w) + b * w
                        }
                        (Some(a), None) => a,
                        (None, Some(b)) => b,
                        (None, None) => Vector3::zeros(),
                    };
                }
                samples.push(FilledSample { frame: g, marker: m, position: x });
            }
        }
    }
    Ok(ClusterFill { track, samples, interpolated_frames: interpolated, refused, outside, spline: name })
}

/// The C3D parameter group that lists the filled samples.
pub const FILL_GROUP: &str = "KINSPLINE";

/// Runs of filled samples per FILL_RUNS parameter (a C3D dimension holds at most 255).
const RUNS_PER_PARAMETER: usize = 255;

/// The C3D file `original` (read as `c`) with the filled samples written in its own storage
/// (residual 0, camera mask 0: the C3D convention for an interpolated point) and a
/// [`FILL_GROUP`] parameter group that lists them: `FILLED` (count), `FILL_RUNS`, `FILL_RUNS2`, …
/// (point number from 1, first and last frame of each run of consecutive frames) and `METHOD`.
/// Everything else in the file is kept ([`replace_points`], [`append_group`]).
pub fn write_filled_c3d(original: &[u8], c: &C3d, samples: &[FilledSample], method: &str) -> Result<Vec<u8>, C3dError> {
    let points: Vec<PointSample> = samples
        .iter()
        .map(|s| PointSample {
            frame: s.frame,
            point: s.marker,
            value: Some([s.position.x, s.position.y, s.position.z]),
            residual: 0.0,
        })
        .collect();
    let replaced = replace_points(original, c, &points)?;
    let runs = filled_runs(samples);
    let mut params = vec![
        NewParameter {
            name: "FILLED".into(),
            description: "number of samples filled by kinspline fill-markers".into(),
            value: ParameterValue::Floats(vec![], vec![samples.len() as f32]),
        },
        NewParameter {
            name: "METHOD".into(),
            description: "how the samples were filled".into(),
            value: ParameterValue::Text(method.to_string()),
        },
    ];
    let chunks: Vec<&[(usize, usize, usize)]> =
        if runs.is_empty() { vec![&[]] } else { runs.chunks(RUNS_PER_PARAMETER).collect() };
    for (k, chunk) in chunks.iter().enumerate() {
        let values = chunk
            .iter()
            .flat_map(|&(m, f0, f1)| [(m + 1) as f32, (c.first_frame + f0) as f32, (c.first_frame + f1) as f32])
            .collect();
        params.push(NewParameter {
            name: if k == 0 { "FILL_RUNS".into() } else { format!("FILL_RUNS{}", k + 1) },
            description: "filled samples: point number (POINT:LABELS, from 1), first and last frame".into(),
            value: ParameterValue::Floats(vec![3, chunk.len()], values),
        });
    }
    append_group(&replaced, c, FILL_GROUP, "samples filled by kinspline (residual 0, camera mask 0)", &params)
}

/// The filled samples as runs `(marker, first frame, last frame)` of consecutive frames, by
/// marker then frame.
fn filled_runs(samples: &[FilledSample]) -> Vec<(usize, usize, usize)> {
    let mut sorted: Vec<(usize, usize)> = samples.iter().map(|s| (s.marker, s.frame)).collect();
    sorted.sort_unstable();
    let mut runs: Vec<(usize, usize, usize)> = Vec::new();
    for (m, f) in sorted {
        match runs.last_mut() {
            Some(r) if r.0 == m && r.2 + 1 == f => r.2 = f,
            _ => runs.push((m, f, f)),
        }
    }
    runs
}
