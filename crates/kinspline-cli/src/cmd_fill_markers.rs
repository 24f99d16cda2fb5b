//! `kinspline fill-markers`: rigid-body gap filling of marker clusters, written back to C3D
//! (or TRC) with everything else kept.

use std::io::Write;

use kinspline::SplineOptions;
use kinspline_io::marker_fill::{
    fill_clusters, fill_method, shared_marker, ClusterFill, FillInput, FillOptions, FilledSample,
};
use kinspline_io::markers::{MarkerTrial, MIN_SUBSET_ASPECT};
use kinspline_io::{Input, Output};
use nalgebra::Isometry3;

use crate::cmd_fill::{parse_max_gap, MaxGap, DEFAULT_MAX_GAP_FRAMES};
use crate::errors::{write_error, CliError};
use crate::spline_args::SplineArgs;

const EXAMPLES: &str = "\
For each --cluster: its pose in every frame with three or more visible, non-collinear markers
(as `kinspline markers`), the default spline through those poses across the frames where the
cluster has no pose (runs of up to --max-gap frames; longer ones stay empty and are listed),
and every missing marker of the cluster rebuilt from its frame's pose (measured or
interpolated) and the reference configuration (the first frame with every cluster marker, or
--reference-frame). The offset between the measured marker and its rigid prediction at the two
frames around the marker's gap is blended linearly across it, so a filled track joins the
measured one without a step (--no-blend: the rigid prediction alone). Where the pose is
interpolated but one or two cluster markers are visible, it is first moved onto them (the least
rigid motion that puts them where they were measured). Where the pose is measured throughout a
marker's gap, the prediction is combined with the marker's own straight line across the gap by
a weight chosen per marker and gap length by hiding runs of that length in the trial's complete
stretches. Frames before the cluster's first pose or after its last are never filled.

With several --cluster, a gap where one cluster is hidden and another is measured throughout
may be bridged relative to it (the pose in that cluster's frame, bridged and put back
through its measured pose: a hand hidden while the forearm is seen follows the forearm): per
gap length, where hiding runs of that length in the trial's complete stretches shows it clearly
more accurate than the cluster's own poses (--no-relative: every cluster from its own poses).

A C3D file is written as the input was, byte for byte — header, parameters, analog data,
events, every other sample, the processor type and float or integer storage — except the
filled samples: their residual is 0 and their camera mask 0 (the C3D convention for an
interpolated point), and a parameter group KINSPLINE is appended listing them (FILL_RUNS,
FILL_RUNS2, …: point number, first and last frame of each run of filled samples; FILLED: their
count). A TRC input gives a TRC output (TRC has no place to mark filled samples; frames are
renumbered from 1). --list writes the filled samples as CSV (frame, label, x, y, z). The input
is never modified; the outputs are written atomically and may not be the input.

Examples:
  kinspline fill-markers trial.c3d --cluster ArmL:Marker1,ArmL:Marker2,ArmL:Marker3,ArmL:Marker4 -o filled.c3d
  kinspline fill-markers trial.c3d --cluster A1,A2,A3 --cluster B1,B2,B3,B4 --max-gap 0.2 -o filled.c3d
  kinspline fill-markers trial.trc --cluster M1,M2,M3,M4 --max-gap 40f -o filled.trc";

#[derive(clap::Args)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// A C3D or TRC file.
    pub trial: String,
    /// Marker labels of one cluster, comma-separated (three or more; repeat for several).
    #[arg(long, required = true, value_delimiter = ';')]
    pub cluster: Vec<String>,
    /// Longest run of frames without a pose to bridge: frames (`10f`) or seconds (`0.1`) [default: 10f].
    #[arg(long, value_parser = parse_max_gap)]
    pub max_gap: Option<MaxGap>,
    /// Reference frame (0-based) of every cluster's configuration instead of its first complete one.
    #[arg(long)]
    pub reference_frame: Option<usize>,
    /// Rebuild missing markers from the pose alone (no blending of the offsets at the gap's ends).
    #[arg(long)]
    pub no_blend: bool,
    /// Bridge every cluster's pose gaps from its own poses (never relative to another --cluster).
    #[arg(long)]
    pub no_relative: bool,
    /// Output file (C3D for a C3D input, TRC for a TRC input).
    #[arg(short, long)]
    pub output: String,
    /// Also write the filled samples as CSV: frame (0-based), label, x, y, z (file units).
    #[arg(long)]
    pub list: Option<String>,
    #[command(flatten)]
    pub spline: SplineArgs,
}

pub fn run(a: Args) -> Result<(), CliError> {
    a.spline.options()?;
    let input = Input::parse(&a.trial);
    let file = input.display_name();
    if a.trial == "-" || a.output == "-" {
        return Err(CliError::Usage("fill-markers reads and writes files (not standard input or output)".into()));
    }
    let clusters = parse_clusters(&a.cluster)?;
    let bytes = input.read_all()?;
    let mut read = FillInput::read(&bytes, &file).map_err(|e| CliError::Data(e.to_string()))?;
    for w in &read.trial.warnings {
        eprintln!("kinspline: warning: {file}: {w}");
    }
    if let Some(message) = read.output_name_error(std::path::Path::new(&a.output)) {
        return Err(CliError::Usage(message));
    }
    let out = Output::create(&a.output, &[&input])?;
    let step = 1.0 / read.trial.rate;
    let max_gap = match a.max_gap {
        None => DEFAULT_MAX_GAP_FRAMES as usize,
        Some(MaxGap::Frames(n)) => n as usize,
        Some(MaxGap::Span(dt)) => (dt / step + 1e-6).floor() as usize,
    };
    let options = FillOptions { max_gap_frames: max_gap, blend_ends: !a.no_blend, reference_frame: a.reference_frame };
    let build = |t: &[f64], p: &[Isometry3<f64>], run: usize| -> Result<(SplineOptions, String), kinspline::Error> {
        let (o, name) = a.spline.resolve_for_gaps(t, p, run)?;
        Ok((o, name.unwrap_or_else(|| format!("{:?}", a.spline.preset).to_lowercase())))
    };
    let named: Vec<(String, Vec<String>)> =
        clusters.iter().map(|labels| (labels.first().cloned().unwrap_or_default(), labels.clone())).collect();
    let fills = fill_clusters(&read.trial, &named, !a.no_relative, &options, &build)
        .map_err(|(i, e)| CliError::Data(format!("{file}: cluster {}: {e}", clusters[i].join(","))))?;
    for ((name, labels), fill) in named.iter().zip(&fills) {
        report(&file, name, labels.len(), fill, max_gap, &read.trial);
    }
    let samples: Vec<_> = fills.iter().flat_map(|f| f.samples.iter().copied()).collect();
    let name = std::path::Path::new(&a.output).file_name().map(|n| n.to_string_lossy().into_owned());
    let bytes_out = read
        .filled_bytes(
            &bytes,
            &samples,
            &fill_method(max_gap, !a.no_blend, !a.no_relative && clusters.len() > 1),
            &name.unwrap_or_default(),
        )
        .map_err(|e| CliError::Data(e.to_string()))?;
    let trial = &read.trial;
    let list = match &a.list {
        Some(path) => Some(write_list(path, &input, trial, &samples)?),
        None => None,
    };
    let mut out = out;
    let oname = out.name().to_string();
    out.write_all(&bytes_out).map_err(|e| write_error(&oname, e))?;
    out.commit()?;
    if let Some(l) = list {
        l.commit()?;
    }
    Ok(())
}

/// `--list`: the filled samples as CSV (`frame,label,x,y,z`), not yet committed.
fn write_list(path: &str, input: &Input, trial: &MarkerTrial, samples: &[FilledSample]) -> Result<Output, CliError> {
    use std::fmt::Write as _;
    let mut l = Output::create(path, &[input])?;
    let name = l.name().to_string();
    let mut text = String::from("frame,label,x,y,z\n");
    for s in samples {
        let _ =
            writeln!(text, "{},{},{},{},{}", s.frame, trial.labels[s.marker], s.position.x, s.position.y, s.position.z);
    }
    l.write_all(text.as_bytes()).map_err(|e| write_error(&name, e))?;
    Ok(l)
}

/// The clusters of `--cluster A,B,C …`; a marker in two clusters is refused.
fn parse_clusters(args: &[String]) -> Result<Vec<Vec<String>>, CliError> {
    let clusters: Vec<Vec<String>> =
        args.iter().map(|c| c.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect()).collect();
    match shared_marker(&clusters) {
        Some((m, j, i)) => Err(CliError::Usage(format!(
            "marker '{m}' is in clusters {} and {}: a marker is filled from one cluster",
            j + 1,
            i + 1
        ))),
        None => Ok(clusters),
    }
}

/// One cluster's summary on standard error.
fn report(file: &str, name: &str, markers: usize, f: &ClusterFill, max_gap: usize, trial: &MarkerTrial) {
    let t = &f.track;
    let partial = t.used.iter().filter(|&&u| u < markers).count();
    eprintln!(
        "kinspline: {file}: cluster {name}: {} poses ({partial} from some of the {markers} markers), {} frames without one ({} with fewer than 3 visible, {} near-collinear: aspect below {MIN_SUBSET_ASPECT}); {} poses interpolated{}; {} samples filled",
        t.poses.len(),
        t.missing,
        t.too_few,
        t.collinear,
        f.interpolated_frames,
        if f.spline.is_empty() { String::new() } else { format!(" ({})", f.spline) },
        f.samples.len(),
    );
    for line in [relative_summary(f), own_track_summary(f), hidden_cluster_summary(f)].into_iter().flatten() {
        eprintln!("kinspline: {file}: cluster {name}: {line}");
    }
    if !f.refused.is_empty() {
        let list: Vec<String> = f
            .refused
            .iter()
            .take(5)
            .map(|g| format!("frames {}–{} ({})", g.first, g.last, g.last - g.first + 1))
            .collect();
        let more = if f.refused.len() > 5 { format!(", and {} more", f.refused.len() - 5) } else { String::new() };
        eprintln!(
            "kinspline: {file}: cluster {name}: {} gap(s) without a pose longer than --max-gap {max_gap} frames ({:.4} s) left unfilled: {}{more}",
            f.refused.len(),
            max_gap as f64 / trial.rate,
            list.join(", ")
        );
    }
    if f.outside > 0 {
        eprintln!(
            "kinspline: {file}: cluster {name}: {} frames before its first or after its last pose left unfilled (no extrapolation)",
            f.outside
        );
    }
}

/// Which pose gaps were bridged relative to another cluster ([`ClusterFill::relative`]), with
/// what the hidden runs measured for those lengths: `None` where the fill had no other cluster
/// or no gap.
fn relative_summary(f: &ClusterFill) -> Option<String> {
    if f.relative.is_empty() {
        return None;
    }
    let gaps: usize = f.relative.iter().map(|r| r.of).sum();
    let relative: usize = f.relative.iter().map(|r| r.gaps).sum();
    let chosen: Vec<String> = f
        .relative
        .iter()
        .filter(|r| r.gaps > 0)
        .map(|r| {
            let c = &r.choice;
            format!(
                "{} of {} gaps of {} frames relative to {} ({} hidden runs of {} frames: mean marker error {:.4} against {:.4} from its own poses)",
                r.gaps,
                r.of,
                c.length,
                c.reference_name.as_deref().unwrap_or("?"),
                c.runs,
                c.scored_length,
                c.relative_error,
                c.own_error
            )
        })
        .collect();
    let own_lengths = f.relative.iter().filter(|r| r.gaps < r.of).count();
    let own = if relative == gaps {
        String::new()
    } else {
        format!(
            "; {} gap(s) of {own_lengths} length(s) from its own poses (no other cluster clearly better on hidden runs, or none measured throughout)",
            gaps - relative
        )
    };
    Some(format!(
        "pose gaps: {relative} of {gaps} bridged relative to another cluster{}{own}",
        if chosen.is_empty() { String::new() } else { format!(": {}", chosen.join("; ")) },
    ))
}

/// How much the gaps with a measured pose leaned on each marker's own track
/// ([`ClusterFill::own_track`]): `None` without such gaps.
fn own_track_summary(f: &ClusterFill) -> Option<String> {
    let o = &f.own_track;
    if o.is_empty() {
        return None;
    }
    let mean = |w: fn(&kinspline_io::marker_fill::OwnTrack) -> f64| o.iter().map(w).sum::<f64>() / o.len() as f64;
    let estimated = o.iter().filter(|x| x.runs > 0).count();
    Some(format!(
        "gaps with a measured pose: {} marker and gap length pairs, filled from the measured pose {:.2}, the pose bridged across the gap {:.2} and the marker's own straight line {:.2} (mean weights), cross-validated on the trial's complete stretches ({estimated} of {} with enough of them, the others rigid)",
        o.len(),
        mean(|x| x.mix.rigid),
        mean(|x| x.mix.bridged),
        mean(|x| x.mix.line),
        o.len()
    ))
}

/// How much the gaps where the whole cluster is hidden leaned on each marker's own line and cubic
/// spline ([`ClusterFill::hidden_cluster`]): `None` without such gaps.
fn hidden_cluster_summary(f: &ClusterFill) -> Option<String> {
    let mixes: Vec<&kinspline_io::hidden_cluster::HiddenMix> = f.hidden_cluster.iter().flat_map(|h| &h.mixes).collect();
    if mixes.is_empty() {
        return None;
    }
    let mean = |w: fn(&kinspline_io::hidden_cluster::HiddenMix) -> f64| {
        mixes.iter().map(|m| w(m)).sum::<f64>() / mixes.len() as f64
    };
    let lengths = f.hidden_cluster.len();
    let estimated = f.hidden_cluster.iter().filter(|h| h.runs > 0).count();
    Some(format!(
        "gaps of the whole cluster: {lengths} gap length(s), filled from the bridged pose {:.2}, the marker's own straight line {:.2} and its own cubic spline {:.2} (mean weights over markers and lengths), cross-validated on runs hidden in the trial's complete stretches ({estimated} of {lengths} lengths with enough of them, the others the bridged pose alone)",
        mean(|m| m.bridged),
        mean(|m| m.line),
        mean(|m| m.cubic),
    ))
}
