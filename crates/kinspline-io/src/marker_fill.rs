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
//!
//! Where the pose is bridged by the spline but one or two of the cluster's markers are still
//! visible (a three-marker cluster with one marker hidden), the bridged pose is first moved onto
//! them by the least rigid motion that puts them where they were measured
//! (`Filler::constrained`): only what they cannot fix is left to the spline.
//!
//! Where the cluster's pose is measured in every frame of a marker's gap (three or more other
//! markers visible), the blended prediction is combined with the pose bridged across the gap by
//! the spline and with the marker's own straight line between the gap's ends, with the weights
//! that cross-validation on the trial's own samples gives for gaps of that length
//! ([`crate::own_track`]).
//!
//! Where the whole cluster is hidden throughout a gap of its pose and another body given to the
//! fill ([`Reference`], the other clusters of `fill-markers`) is measured throughout it, the pose
//! may be bridged relative to that body instead ([`crate::relative_bridge`]): per gap length,
//! where hidden runs show it clearly better than the cluster's own bridge.
//!
//! Where the whole cluster is hidden throughout a gap (no pose measured, no marker of the
//! cluster visible), the blended prediction is combined with the marker's own straight line and
//! its own cubic spline, with the weights that cross-validation on runs where the whole cluster
//! is hidden from the trial's complete stretches gives for gaps of that length
//! ([`crate::hidden_cluster`]).

use std::collections::BTreeMap;

use kinspline::SplineOptions;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::c3d::{read_c3d, C3d, C3dError};
use crate::c3d_write::{append_group, replace_points, NewParameter, ParameterValue, PointSample};
use crate::gap_splines::GapSplines;
pub use crate::gap_splines::{default_spline, SplineBuilder};
use crate::hidden_cluster::{cubic_at, hidden_cluster_mixes, own_cubic, HiddenMix};
use crate::markers::{
    read_markers, track_partial_cluster, write_trc, ClusterError, ClusterTrack, MarkerError, MarkerTrial,
};
use crate::own_track::{bridge_across, own_track_mix, Mix};
use crate::relative_bridge::{bridge_relative, choose_reference, relative_track};
pub use crate::relative_bridge::{Reference, RelativeChoice};

/// Default longest run of frames without a pose that the fill bridges: ten frames, the gap
/// length that marker-based gap fillers commonly accept without a model (e.g. Vicon Nexus'
/// default).
pub const DEFAULT_MAX_GAP_FRAMES: usize = 10;

/// A marker file read for filling: its trial, and the C3D itself when it is one, kept so that
/// the filled copy is that file with only the filled samples changed ([`write_filled_c3d`]).
pub struct FillInput {
    /// The markers, frame by frame.
    pub trial: MarkerTrial,
    /// The C3D file as read, or `None` for a TRC file.
    pub c3d: Option<C3d>,
}

impl FillInput {
    /// Reads a C3D file (recognised by its header, whose second byte is 0x50) or a TRC file.
    pub fn read(bytes: &[u8], file: &str) -> Result<Self, MarkerError> {
        let is_c3d = bytes.len() >= 2 && bytes[1] == 0x50 && !bytes.starts_with(b"PathFileType");
        if !is_c3d {
            return Ok(FillInput { trial: read_markers(bytes, file, None)?, c3d: None });
        }
        let c = read_c3d(bytes, file).map_err(|e| MarkerError { file: e.file, line: None, message: e.message })?;
        Ok(FillInput { trial: MarkerTrial::from_c3d(&c, None), c3d: Some(c) })
    }

    /// The extension of the filled file: a C3D input is written as C3D, a TRC input as TRC.
    pub fn extension(&self) -> &'static str {
        if self.c3d.is_some() {
            "c3d"
        } else {
            "trc"
        }
    }

    /// Why `output` cannot hold the filled file, if it cannot: a C3D input is written as C3D and
    /// a TRC input as TRC, so an output named `.c3d` or `.trc` must be the input's kind (other
    /// names are the caller's choice).
    pub fn output_name_error(&self, output: &std::path::Path) -> Option<String> {
        let ext = output.extension().map(|e| e.to_string_lossy().to_ascii_lowercase())?;
        let want = self.extension();
        ((ext == "c3d" || ext == "trc") && ext != want).then(|| {
            format!(
                "{}: a {} input is written as {want}, not {ext}: name the output .{want}",
                output.display(),
                want.to_uppercase()
            )
        })
    }

    /// The filled file from the input's bytes `original`: a C3D with `samples` written in and
    /// `method` recorded ([`write_filled_c3d`]), or a TRC of the trial with the samples put in
    /// (`name`, the output file's name, goes into its header). The trial keeps the samples.
    pub fn filled_bytes(
        &mut self,
        original: &[u8],
        samples: &[FilledSample],
        method: &str,
        name: &str,
    ) -> Result<Vec<u8>, C3dError> {
        for s in samples {
            self.trial.positions[s.frame][s.marker] = Some(s.position);
        }
        match &self.c3d {
            Some(c) => write_filled_c3d(original, c, samples, method),
            None => Ok(write_trc(&self.trial, name).into_bytes()),
        }
    }
}

/// The first marker that two of `clusters` share, with the two clusters' indices: a marker is
/// filled from one cluster only.
pub fn shared_marker(clusters: &[Vec<String>]) -> Option<(&str, usize, usize)> {
    clusters.iter().enumerate().find_map(|(i, c)| {
        c.iter().find_map(|m| clusters[..i].iter().position(|o| o.contains(m)).map(|j| (m.as_str(), j, i)))
    })
}

/// The `METHOD` text of a filled C3D file (at most 255 characters, a C3D text parameter's
/// limit): the longest gap bridged, whether other clusters could bridge a pose gap
/// (`relative`, [`fill_clusters`]) and whether the end offsets were blended.
pub fn fill_method(max_gap_frames: usize, blend_ends: bool, relative: bool) -> String {
    format!(
        "kinspline {} fill-markers: rigid-body pose spline across gaps of up to {max_gap_frames} frames{}{}",
        env!("CARGO_PKG_VERSION"),
        if relative { " (or relative to another cluster)" } else { "" },
        if blend_ends {
            ", end offsets blended, with each marker's own line (and, whole cluster hidden, its own cubic) by cross-validated weights"
        } else {
            ""
        }
    )
}

/// Fills every one of `clusters` (name, labels): each [`fill_cluster_among`] the others (their
/// poses measured on `trial`, as references) where `relative`, or [`fill_cluster`] alone. An
/// error names the cluster's index.
pub fn fill_clusters(
    trial: &MarkerTrial,
    clusters: &[(String, Vec<String>)],
    relative: bool,
    options: &FillOptions,
    build: &SplineBuilder,
) -> Result<Vec<ClusterFill>, (usize, FillError)> {
    let mut tracks = Vec::new();
    if relative && clusters.len() > 1 {
        for (i, (name, labels)) in clusters.iter().enumerate() {
            let track = track_partial_cluster(trial, labels, options.reference_frame).map_err(|e| (i, e.into()))?;
            tracks.push(Reference { name: name.clone(), track });
        }
    }
    let mut fills = Vec::new();
    for (i, (_, labels)) in clusters.iter().enumerate() {
        let others: Vec<Reference> =
            tracks.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, r)| r.clone()).collect();
        fills.push(fill_cluster_among(trial, labels, &others, options, build).map_err(|e| (i, e))?);
    }
    Ok(fills)
}

/// A run of frames, first and last (inclusive).
type FrameRun = (usize, usize);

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
    /// The spline's configuration name (the automatic choice's, or the builder's); with several
    /// configurations (one per gap length), each with its gap lengths, `; `-separated.
    pub spline: String,
    /// Per cluster marker and length of its gaps whose every frame has a measured pose: the
    /// weights of the rigid, bridged and own-line predictions there
    /// ([`crate::own_track::own_track_mix`]). Empty without such gaps or without
    /// [`FillOptions::blend_ends`].
    pub own_track: Vec<OwnTrack>,
    /// Per length of the gaps where the whole cluster is hidden throughout: the weights of the
    /// bridged pose and of each marker's own line and cubic spline there
    /// ([`crate::hidden_cluster::hidden_cluster_mixes`]). Empty without such gaps or without
    /// [`FillOptions::blend_ends`].
    pub hidden_cluster: Vec<HiddenCluster>,
    /// Per length of the bridged pose gaps where the whole cluster is hidden, where the fill was
    /// given references: which bridge fills them ([`crate::relative_bridge`]) and how many it
    /// filled relative to another body.
    pub relative: Vec<RelativeGaps>,
}

/// How the pose gaps of one length were bridged where the fill had other bodies to bridge them
/// relative to.
#[derive(Clone, Debug, PartialEq)]
pub struct RelativeGaps {
    /// The choice and what the hidden runs measured.
    pub choice: RelativeChoice,
    /// Gaps of this length bridged relative to the chosen reference (measured throughout them).
    pub gaps: usize,
    /// Gaps of this length in all.
    pub of: usize,
}

/// How the gaps of one length where the whole cluster is hidden are filled
/// ([`crate::hidden_cluster`]).
#[derive(Clone, Debug, PartialEq)]
pub struct HiddenCluster {
    /// The gap length (frames).
    pub length: usize,
    /// Per cluster marker, the weights of the bridged pose, its own line and its own cubic.
    pub mixes: Vec<HiddenMix>,
    /// Hidden runs they were estimated from (0: too few places, the bridged pose alone).
    pub runs: usize,
}

/// How one marker's gaps of one length are filled where the cluster's pose is measured
/// throughout ([`crate::own_track`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OwnTrack {
    /// The marker's index in the cluster.
    pub marker: usize,
    /// The gap length (frames).
    pub length: usize,
    /// The weights of the rigid, bridged and own-line predictions.
    pub mix: Mix,
    /// Hidden runs it was estimated from (0: too few places, the rigid prediction alone).
    pub runs: usize,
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

/// Fills the missing samples of one cluster's markers (see the module documentation), from its
/// own poses alone.
pub fn fill_cluster(
    trial: &MarkerTrial,
    labels: &[String],
    options: &FillOptions,
    build: &SplineBuilder,
) -> Result<ClusterFill, FillError> {
    fill_cluster_among(trial, labels, &[], options, build)
}

/// [`fill_cluster`] with other bodies of the trial that the cluster's pose gaps may be bridged
/// relative to ([`crate::relative_bridge`]): `fill-markers` gives each cluster the others.
pub fn fill_cluster_among(
    trial: &MarkerTrial,
    labels: &[String],
    references: &[Reference],
    options: &FillOptions,
    build: &SplineBuilder,
) -> Result<ClusterFill, FillError> {
    let track = track_partial_cluster(trial, labels, options.reference_frame)?;
    let frames = trial.positions.len();
    // The pose gaps and the marker gaps with a measured pose ask for the configuration of the
    // same lengths through the same poses: each length's choice is made once.
    let chosen = std::cell::RefCell::new(BTreeMap::new());
    let build = |times: &[f64], poses: &[Isometry3<f64>], run: usize| {
        if let Some(hit) = chosen.borrow().get(&run) {
            return Ok(Clone::clone(hit));
        }
        let made: (SplineOptions, String) = build(times, poses, run)?;
        chosen.borrow_mut().insert(run, made.clone());
        Ok(made)
    };
    let build: &SplineBuilder = &build;
    let mut bridge = bridge_pose_gaps(trial, &track, options.max_gap_frames, build)?;
    let outside = match (track.frames.first(), track.frames.last()) {
        (Some(&a), Some(&b)) => a + (frames - 1 - b),
        _ => frames,
    };
    let mut measured_pose = vec![false; frames];
    for &f in &track.frames {
        measured_pose[f] = true;
    }
    let (relative, relative_pose) =
        bridge_relative_gaps(trial, &track, references, &mut bridge.pose, &measured_pose, build);
    let gaps: Vec<Vec<std::ops::Range<usize>>> = track.markers.iter().map(|&m| marker_gaps(trial, m)).collect();
    let (own_track, bridges) = if options.blend_ends {
        own_track_mixes(trial, &track, &gaps, &measured_pose, build)
    } else {
        (Vec::new(), BTreeMap::new())
    };
    let hidden_cluster = if options.blend_ends {
        hidden_cluster_fills(trial, &track, &gaps, &bridge.pose, &measured_pose, &relative_pose, build)
    } else {
        Vec::new()
    };

    let filler = Filler {
        trial,
        track: &track,
        pose: &bridge.pose,
        measured_pose,
        relative_pose,
        blend: options.blend_ends,
        own_track: &own_track,
        bridges: &bridges,
        hidden_cluster: &hidden_cluster,
    };
    let mut samples = Vec::new();
    for (k, marker_gaps) in gaps.into_iter().enumerate() {
        for gap in marker_gaps {
            filler.fill_gap(k, gap, &mut samples);
        }
    }
    let Bridge { interpolated, refused, name, .. } = bridge;
    Ok(ClusterFill {
        track,
        samples,
        interpolated_frames: interpolated,
        refused,
        outside,
        spline: name,
        own_track,
        hidden_cluster,
        relative,
    })
}

/// The pose gaps of `pose` (runs of bridged frames between measured ones, `measured_pose` per
/// frame) where the whole cluster is hidden throughout ([`hidden_throughout`]) that a choice per gap length ([`choose_reference`], with the
/// configuration `build` gives for the cluster's own bridge of that length) bridges relative to
/// one of `references`, re-bridged so; the choices, and per frame whether its pose is now bridged
/// relative to another body. Only gaps of the whole cluster: the choice is scored on such runs,
/// and where one or two markers are still visible the pose is moved onto them
/// ([`Filler::constrained`]), which leaves the two bridges other errors (in the fill study, the
/// Optotrak clusters' 80-frame gaps of one marker came out 14 % worse relative to another
/// cluster, 16.0 mm against 14.1, at commit d24c1c1, docs/validation.md).
fn bridge_relative_gaps(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    references: &[Reference],
    pose: &mut [Option<Isometry3<f64>>],
    measured_pose: &[bool],
    build: &SplineBuilder,
) -> (Vec<RelativeGaps>, Vec<bool>) {
    let mut relative_pose = vec![false; pose.len()];
    if references.is_empty() {
        return (Vec::new(), relative_pose);
    }
    let gaps: Vec<std::ops::Range<usize>> = track
        .frames
        .windows(2)
        .map(|w| w[0] + 1..w[1])
        .filter(|g| !g.is_empty() && hidden_throughout(trial, track, pose, measured_pose, g))
        .collect();
    if gaps.is_empty() {
        return (Vec::new(), relative_pose);
    }
    let relatives: Vec<ClusterTrack> = references.iter().map(|r| relative_track(track, &r.track)).collect();
    let mut by_length: BTreeMap<usize, (RelativeGaps, Option<SplineOptions>)> = BTreeMap::new();
    for gap in gaps {
        let (entry, options) = by_length.entry(gap.len()).or_insert_with(|| {
            let options = build(&track.times, &track.poses, gap.len()).ok().map(|o| o.0);
            let choice = match &options {
                Some(o) => choose_reference(trial, track, references, &relatives, gap.len(), o),
                None => RelativeChoice::own(gap.len()),
            };
            (RelativeGaps { choice, gaps: 0, of: 0 }, options)
        });
        entry.of += 1;
        let (Some(r), Some(options)) = (entry.choice.reference, options.as_ref()) else { continue };
        if let Some(poses) = bridge_relative(trial, &relatives[r], &references[r].track, options, &gap) {
            for (g, p) in gap.zip(poses) {
                pose[g] = Some(p);
                relative_pose[g] = true;
            }
            entry.gaps += 1;
        }
    }
    (by_length.into_values().map(|(r, _)| r).collect(), relative_pose)
}

/// [`hidden_cluster_mixes`] for each distinct length of the marker `gaps` where the whole
/// cluster is hidden throughout ([`hidden_throughout`]) and the pose not bridged relative to
/// another body (`relative_pose`, per frame: the mix's weights are those of the own bridge),
/// with the spline configuration `build` gives for bridging that length.
fn hidden_cluster_fills(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    gaps: &[Vec<std::ops::Range<usize>>],
    pose: &[Option<Isometry3<f64>>],
    measured_pose: &[bool],
    relative_pose: &[bool],
    build: &SplineBuilder,
) -> Vec<HiddenCluster> {
    let lengths: std::collections::BTreeSet<usize> = gaps
        .iter()
        .flatten()
        .filter(|g| {
            hidden_throughout(trial, track, pose, measured_pose, g) && !relative_pose[(*g).clone()].contains(&true)
        })
        .map(|g| g.len())
        .collect();
    lengths
        .into_iter()
        .filter_map(|run| {
            let (options, _) = build(&track.times, &track.poses, run).ok()?;
            let (mixes, runs) = hidden_cluster_mixes(trial, track, run, &options);
            Some(HiddenCluster { length: run, mixes, runs })
        })
        .collect()
}

/// Whether the whole cluster is hidden throughout the frames `gap`, which the spline bridges (a
/// pose at every frame, none measured, no marker of the cluster visible), between two frames
/// with a measured pose (`measured_pose`, per frame).
fn hidden_throughout(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    pose: &[Option<Isometry3<f64>>],
    measured_pose: &[bool],
    gap: &std::ops::Range<usize>,
) -> bool {
    let measured = |f: usize| measured_pose[f];
    let hidden = |f: usize| track.markers.iter().all(|&m| trial.positions[f][m].is_none());
    gap.start > 0
        && gap.end < trial.positions.len()
        && measured(gap.start - 1)
        && measured(gap.end)
        && gap.clone().all(|f| pose[f].is_some() && !measured(f) && hidden(f))
}

/// [`own_track_mix`] for each marker and each distinct length of its `gaps` whose every frame
/// has a measured pose, by marker then length; and the spline configuration `build` gives for
/// bridging each such length (where it gives one).
fn own_track_mixes(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    gaps: &[Vec<std::ops::Range<usize>>],
    measured_pose: &[bool],
    build: &SplineBuilder,
) -> (Vec<OwnTrack>, BTreeMap<usize, SplineOptions>) {
    let mut out = Vec::new();
    let mut bridges = BTreeMap::new();
    for (k, gaps) in gaps.iter().enumerate() {
        let lengths: std::collections::BTreeSet<usize> =
            gaps.iter().filter(|g| (g.start..g.end).all(|f| measured_pose[f])).map(|g| g.len()).collect();
        for run in lengths {
            if let std::collections::btree_map::Entry::Vacant(e) = bridges.entry(run) {
                if let Ok((options, _)) = build(&track.times, &track.poses, run) {
                    e.insert(options);
                }
            }
            let (mix, runs) = own_track_mix(trial, track, k, run, bridges.get(&run));
            out.push(OwnTrack { marker: k, length: run, mix, runs });
        }
    }
    (out, bridges)
}

/// The cluster's pose at every frame where it is known: measured, or from the spline through
/// the measured poses across the runs without a pose shorter than the limit.
struct Bridge {
    /// Per frame: the pose, where measured or bridged.
    pose: Vec<Option<Isometry3<f64>>>,
    /// Frames the spline gave.
    interpolated: usize,
    /// Runs over the limit, left without a pose.
    refused: Vec<RefusedGap>,
    /// The spline's configuration name (empty when no gap was bridged).
    name: String,
}

/// [`Bridge`] of a tracked cluster: the runs of frames without a pose between measured ones are
/// bridged, when shorter than `max_gap_frames`, by a spline through all measured poses whose
/// configuration `build` gives for the run's length.
fn bridge_pose_gaps(
    trial: &MarkerTrial,
    track: &ClusterTrack,
    max_gap_frames: usize,
    build: &SplineBuilder,
) -> Result<Bridge, FillError> {
    let mut pose: Vec<Option<Isometry3<f64>>> = vec![None; trial.positions.len()];
    for (&f, p) in track.frames.iter().zip(&track.poses) {
        pose[f] = Some(*p);
    }
    let mut bridge = Bridge { pose, interpolated: 0, refused: Vec::new(), name: String::new() };
    if track.poses.len() < 2 {
        return Ok(bridge);
    }
    let gaps = track.frames.windows(2).filter(|w| w[1] > w[0] + 1).map(|w| (w[0] + 1, w[1] - 1));
    let (bridged, refused): (Vec<FrameRun>, Vec<FrameRun>) = gaps.partition(|g| g.1 - g.0 < max_gap_frames);
    bridge.refused = refused.into_iter().map(|(first, last)| RefusedGap { first, last }).collect();
    if bridged.is_empty() {
        return Ok(bridge);
    }
    let splines = GapSplines::new(&track.times, &track.poses, bridged.iter().map(|g| g.1 - g.0 + 1), build)?;
    bridge.name = splines.name();
    for (first, last) in bridged {
        let spline = splines.get(last - first + 1).expect("a spline for every gap length");
        for f in first..=last {
            bridge.pose[f] = Some(spline.pose(trial.times[f])?);
            bridge.interpolated += 1;
        }
    }
    Ok(bridge)
}

/// The runs of frames where marker `m` is missing, as half-open ranges.
fn marker_gaps(trial: &MarkerTrial, m: usize) -> Vec<std::ops::Range<usize>> {
    let missing = |f: usize| trial.positions[f][m].is_none();
    let frames = trial.positions.len();
    let mut gaps = Vec::new();
    let mut f = 0;
    while f < frames {
        if !missing(f) {
            f += 1;
            continue;
        }
        let start = f;
        while f < frames && missing(f) {
            f += 1;
        }
        gaps.push(start..f);
    }
    gaps
}

/// How one marker gap with a measured pose throughout is filled ([`Filler::own_track_mix`]).
struct GapMix {
    /// The weights of the three predictions.
    mix: Mix,
    /// The marker where it was measured before and after the gap (its own line's ends).
    start: Vector3<f64>,
    end: Vector3<f64>,
    /// The spline that bridges the pose across the gap, where the mix uses it.
    bridge: Option<kinspline::KinematicSpline>,
}

/// What rebuilding one cluster's missing markers needs.
struct Filler<'a> {
    trial: &'a MarkerTrial,
    track: &'a ClusterTrack,
    /// The cluster's pose per frame ([`Bridge::pose`]).
    pose: &'a [Option<Isometry3<f64>>],
    /// Whether the frame's pose was measured (from a subset of the markers) or bridged.
    measured_pose: Vec<bool>,
    /// Whether the frame's pose was bridged relative to another body.
    relative_pose: Vec<bool>,
    /// [`FillOptions::blend_ends`].
    blend: bool,
    /// [`ClusterFill::own_track`].
    own_track: &'a [OwnTrack],
    /// The spline configuration that bridges the pose across a marker's gap, by gap length.
    bridges: &'a BTreeMap<usize, SplineOptions>,
    /// [`ClusterFill::hidden_cluster`].
    hidden_cluster: &'a [HiddenCluster],
}

/// How one marker gap where the whole cluster is hidden is filled ([`Filler::hidden_mix`]).
struct HiddenGap {
    /// The weights of the three predictions.
    mix: HiddenMix,
    /// The marker where it was measured before and after the gap (its own line's ends).
    start: Vector3<f64>,
    end: Vector3<f64>,
    /// The marker's own cubic spline across the gap, where it can be built.
    cubic: Option<kinspline::KinematicSpline>,
}

impl Filler<'_> {
    /// The `k`-th cluster marker's sample at frame `f`.
    fn sample(&self, f: usize, k: usize) -> Option<Vector3<f64>> {
        self.trial.positions[f][self.track.markers[k]]
    }

    /// Where the frame's pose puts the `k`-th marker.
    fn predicted(&self, pose: &Isometry3<f64>, k: usize) -> Vector3<f64> {
        (pose * Point3::from(self.track.body[k])).coords
    }

    /// The offset measured − predicted of marker `k` at a frame where it and a pose are known.
    fn offset(&self, f: usize, k: usize) -> Option<Vector3<f64>> {
        Some(self.sample(f, k)? - self.predicted(self.pose[f].as_ref()?, k))
    }

    /// [`Filler::offset`] with the pose registered from the markers `subset` alone (those that
    /// gave a gap frame's pose): the prediction inside the gap and at its ends then come from
    /// the same markers, so the subset's own bias (skin, noise) cancels.
    fn subset_offset(&self, f: usize, k: usize, subset: &[usize]) -> Option<Vector3<f64>> {
        let a: Vec<Vector3<f64>> = subset.iter().map(|&j| self.track.body[j]).collect();
        let b: Vec<Vector3<f64>> = subset.iter().map(|&j| self.sample(f, j)).collect::<Option<_>>()?;
        let r = kinspline::registration::register(&a, &b)?;
        Some(self.sample(f, k)? - self.predicted(&r.pose, k))
    }

    /// Rebuilds marker `k` over its gap (frames `gap`, measured at `gap.start − 1` and
    /// `gap.end` where those exist) at every frame with a pose, into `out`.
    fn fill_gap(&self, k: usize, gap: std::ops::Range<usize>, out: &mut Vec<FilledSample>) {
        let frames = self.trial.positions.len();
        let (before, after) = (gap.start.checked_sub(1), (gap.end < frames).then_some(gap.end));
        let ends = (before.and_then(|f| self.offset(f, k)), after.and_then(|f| self.offset(f, k)));
        // The subset ends, per subset of visible markers met in this gap.
        let mut by_subset: Vec<(Vec<usize>, EndOffsets)> = Vec::new();
        let own = self.own_track_mix(k, &gap);
        let hidden = self.hidden_mix(k, &gap);
        for g in gap.clone() {
            let Some(p) = self.pose[g] else { continue };
            let subset: Vec<usize> = (0..self.track.markers.len()).filter(|&j| self.sample(g, j).is_some()).collect();
            // A bridged pose is moved onto the one or two markers still visible.
            let constrain = !self.measured_pose[g] && !subset.is_empty();
            let pose = if constrain { self.constrained(&p, g, &subset).unwrap_or(p) } else { p };
            let mut x = self.predicted(&pose, k);
            if self.blend {
                let (b, a) = if self.measured_pose[g] || constrain {
                    match by_subset.iter().find(|(s, _)| *s == subset) {
                        Some((_, e)) => *e,
                        None => {
                            let end = |f: usize| {
                                if constrain {
                                    self.constrained_offset(f, k, &subset)
                                } else {
                                    self.subset_offset(f, k, &subset)
                                }
                            };
                            let e = (before.and_then(end).or(ends.0), after.and_then(end).or(ends.1));
                            by_subset.push((subset, e));
                            e
                        }
                    }
                } else {
                    ends
                };
                let w = (g + 1 - gap.start) as f64 / (gap.end + 1 - gap.start) as f64;
                x += blend(b, a, w);
                if let Some(GapMix { mix, start, end, bridge }) = &own {
                    let line = start * (1.0 - w) + end * w;
                    let bridged = match bridge.as_ref().map(|s| s.pose(self.trial.times[g])) {
                        Some(Ok(p)) => self.predicted(&p, k) + blend(ends.0, ends.1, w),
                        _ => x,
                    };
                    x = mix.apply(x, bridged, line);
                }
                if let Some(HiddenGap { mix, start, end, cubic }) = &hidden {
                    let line = start * (1.0 - w) + end * w;
                    let own = cubic.as_ref().and_then(|s| cubic_at(s, self.trial.times[g])).unwrap_or(x);
                    x = mix.apply(x, line, own);
                }
            }
            out.push(FilledSample { frame: g, marker: self.track.markers[k], position: x });
        }
    }

    /// `pose` moved by the least rigid motion that puts the markers `subset` (one or two, all
    /// visible at frame `f`) where they were measured: with one marker the translation between
    /// its predicted and measured positions; with two the rotation taking the predicted segment
    /// between them to the measured one's direction by the smallest angle (about the axis
    /// perpendicular to both), about the segments' midpoints. What the markers cannot fix (the
    /// turn about the line through two markers, every rotation for one) stays the spline's.
    /// `None` with three or more markers (a near-collinear subset, whose pose was refused) or
    /// where a marker is missing at `f`.
    fn constrained(&self, pose: &Isometry3<f64>, f: usize, subset: &[usize]) -> Option<Isometry3<f64>> {
        let predicted: Vec<Vector3<f64>> = subset.iter().map(|&j| self.predicted(pose, j)).collect();
        let measured: Vec<Vector3<f64>> = subset.iter().map(|&j| self.sample(f, j)).collect::<Option<_>>()?;
        let (cp, cm) = match subset.len() {
            1 => (predicted[0], measured[0]),
            2 => ((predicted[0] + predicted[1]) * 0.5, (measured[0] + measured[1]) * 0.5),
            _ => return None,
        };
        let turn = if subset.len() == 2 {
            smallest_turn(&(predicted[1] - predicted[0]), &(measured[1] - measured[0]))
        } else {
            UnitQuaternion::identity()
        };
        // x ↦ turn (x − cp) + cm, applied after the pose.
        let correction = Isometry3::from_parts(Translation3::from(cm - turn * cp), turn);
        Some(correction * pose)
    }

    /// The offset measured − predicted of marker `k` at frame `f` (where its pose is measured)
    /// with that pose [`Filler::constrained`] to `subset`, as inside a gap where only those
    /// markers are visible: the constraint's own error then cancels at the gap's ends.
    fn constrained_offset(&self, f: usize, k: usize, subset: &[usize]) -> Option<Vector3<f64>> {
        let pose = self.constrained(self.pose[f].as_ref()?, f, subset)?;
        Some(self.sample(f, k)? - self.predicted(&pose, k))
    }

    /// The mix of marker `k`'s predictions across `gap` ([`ClusterFill::own_track`]), the
    /// marker's own line's two ends, and the spline that bridges the pose across the gap (where
    /// the mix uses it), where the mix is not the rigid prediction alone and the marker is
    /// measured at both ends.
    fn own_track_mix(&self, k: usize, gap: &std::ops::Range<usize>) -> Option<GapMix> {
        let mix = self.own_track.iter().find(|o| o.marker == k && o.length == gap.len())?.mix;
        let start = self.sample(gap.start.checked_sub(1)?, k)?;
        let end = (gap.end < self.trial.positions.len()).then(|| self.sample(gap.end, k)).flatten()?;
        let bridge = if mix.bridged > 0.0 {
            self.bridges.get(&gap.len()).and_then(|o| bridge_across(self.track, o, gap))
        } else {
            None
        };
        (mix != Mix::RIGID).then_some(GapMix { mix, start, end, bridge })
    }

    /// The mix of marker `k`'s predictions across `gap` where the whole cluster is hidden
    /// throughout ([`ClusterFill::hidden_cluster`]), its own line's two ends and its own cubic
    /// spline, where the mix is not the bridged pose alone.
    fn hidden_mix(&self, k: usize, gap: &std::ops::Range<usize>) -> Option<HiddenGap> {
        let mix = self.hidden_cluster.iter().find(|h| h.length == gap.len())?.mixes[k];
        if mix == HiddenMix::BRIDGED
            || !hidden_throughout(self.trial, self.track, self.pose, &self.measured_pose, gap)
            || self.relative_pose[gap.clone()].contains(&true)
        {
            return None;
        }
        let start = self.sample(gap.start - 1, k)?;
        let end = self.sample(gap.end, k)?;
        let cubic = if mix.cubic > 0.0 { own_cubic(self.trial, self.track, k, gap) } else { None };
        Some(HiddenGap { mix, start, end, cubic })
    }
}

/// The rotation by the smallest angle taking the direction of `a` to that of `b`: the unit
/// quaternion `(1 + â·b̂, â × b̂)` normalised, the half-way construction, accurate for the small
/// angles met here (an angle from `acos(â·b̂)` loses half the digits near zero); the identity
/// for opposite or zero vectors, which a correction of a bridged pose never meets.
fn smallest_turn(a: &Vector3<f64>, b: &Vector3<f64>) -> UnitQuaternion<f64> {
    let (Some(a), Some(b)) = (a.try_normalize(0.0), b.try_normalize(0.0)) else { return UnitQuaternion::identity() };
    let (w, v) = (1.0 + a.dot(&b), a.cross(&b));
    if w <= OPPOSITE_DIRECTIONS {
        return UnitQuaternion::identity();
    }
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, v.x, v.y, v.z))
}

/// `1 + â·b̂` at or below which two directions count as opposite in [`smallest_turn`] (the
/// axis of a half turn is undefined): about 0.01° from opposite.
const OPPOSITE_DIRECTIONS: f64 = 1e-8;

/// The end offsets blended linearly (`w` from 0 at the frame before the gap to 1 at the frame
/// after it); one end's offset alone where the other is unknown.
fn blend(before: Option<Vector3<f64>>, after: Option<Vector3<f64>>, w: f64) -> Vector3<f64> {
    match (before, after) {
        (Some(a), Some(b)) => a * (1.0 - w) + b * w,
        (Some(a), None) => a,
        (None, Some(b)) => b,
        (None, None) => Vector3::zeros(),
    }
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
