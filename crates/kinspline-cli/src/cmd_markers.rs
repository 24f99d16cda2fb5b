//! `kinspline markers`: marker clusters of a C3D or TRC trial to a pose table.

use std::fmt::Write as _;
use std::io::Write;

use kinspline_io::markers::{
    default_body_names, read_markers, track_cluster, track_partial_cluster, unique_body_names, MIN_SUBSET_ASPECT,
};
use kinspline_io::table::{format_row, header_line};
use kinspline_io::{Input, Output, RotationForm, WriteRow};

use crate::errors::{write_error, CliError};

const EXAMPLES: &str = "\
Per frame, the least-squares rigid transform (Söderkvist & Wedin 1993; SVD with the reflection
guard) of each cluster from its reference configuration — the first frame with all of its
markers, or --reference-frame — to that frame. The body frame is parallel to the global axes at
the reference frame with its origin at the cluster's centroid there. A frame where some cluster
markers are missing (NaN, negative residual, or exactly 0,0,0) but three or more are visible is
registered from the visible ones, against the same reference configuration; frames with fewer
than three, or whose visible markers lie near a line (spread across the line below 0.1 of the
spread along it), are left out and counted (--complete-only: only frames with every marker).
The `markers` column is the number of markers a pose was registered from, `rms` its RMS
residual over them and `frame` the 0-based frame index; lengths are in the file's units
(printed on standard error). Several --cluster groups give one long
table with a `body` column. Default body names are the first marker's label without its
number (`ArmR1` → `ArmR`), or the whole label where two clusters would share that name; they
are unique within a run (else give --name). --rate re-times frames from their frame numbers
(C3D frame index, TRC Frame# column): time = (frame − first frame) / rate. Where the file's
own sources disagree (a C3D header against its parameters, TRC header counts against the rows),
the reader says which it followed in a warning on standard error.

Examples:
  kinspline markers trial.c3d --cluster ArmR1,ArmR2,ArmR3 --name ArmR -o arm.csv
  kinspline markers trial.c3d --cluster A1,A2,A3 --name arm --cluster F1,F2,F3 --name forearm
  kinspline markers trial.trc --cluster M1,M2,M3,M4 --reference-frame 100 --rate 70";

#[derive(clap::Args)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// A C3D or TRC file (`-` for standard input).
    pub trial: String,
    /// Marker labels of one cluster, comma-separated (repeat for several bodies). Without it,
    /// the file's labels are listed.
    #[arg(long, value_delimiter = ';')]
    pub cluster: Vec<String>,
    /// Body names, one per --cluster (default: the first marker's label without its number,
    /// unique within the run).
    #[arg(long)]
    pub name: Vec<String>,
    /// Reference frame (0-based) instead of the first complete one.
    #[arg(long)]
    pub reference_frame: Option<usize>,
    /// Frame rate (Hz) instead of the file's (e.g. 70 for Optotrak files whose C3D says 69.9926):
    /// C3D and TRC frames are re-timed from their frame numbers.
    #[arg(long)]
    pub rate: Option<f64>,
    /// Only frames where every cluster marker is present (no poses from three or more of them).
    #[arg(long)]
    pub complete_only: bool,
    /// Output file (`-` for standard output).
    #[arg(short, long, default_value = "-")]
    pub output: String,
}

/// The file's marker labels with the share of frames each is present in (one per line on
/// standard output), and how to go on.
fn list_labels(trial: &kinspline_io::markers::MarkerTrial, file: &str) -> Result<(), CliError> {
    let frames = trial.positions.len().max(1);
    let mut text = String::from("label,present_percent\n");
    for (k, label) in trial.labels.iter().enumerate() {
        let present = trial.positions.iter().filter(|f| f.get(k).is_some_and(Option::is_some)).count();
        let _ = writeln!(text, "{label},{:.1}", 100.0 * present as f64 / frames as f64);
    }
    std::io::stdout().write_all(text.as_bytes()).map_err(|e| write_error("<stdout>", e))?;
    eprintln!(
        "kinspline: {file}: {} markers, {} frames at {} Hz; give --cluster A,B,C (three or more labels) to track a cluster",
        trial.labels.len(),
        trial.positions.len(),
        trial.rate
    );
    Ok(())
}

pub fn run(a: Args) -> Result<(), CliError> {
    if let Some(r) = a.rate {
        if !(r.is_finite() && r > 0.0) {
            return Err(CliError::Usage(format!("--rate {r} must be positive")));
        }
    }
    if !a.name.is_empty() && a.name.len() != a.cluster.len() {
        return Err(CliError::Usage(format!(
            "{} --name for {} --cluster: give one name per cluster",
            a.name.len(),
            a.cluster.len()
        )));
    }
    let input = Input::parse(&a.trial);
    let file = input.display_name();
    let clusters: Vec<Vec<String>> = a
        .cluster
        .iter()
        .map(|c| c.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect())
        .collect();
    let names = if a.name.is_empty() {
        default_body_names(&clusters)
    } else {
        unique_body_names(&a.name).map(|_| a.name.clone())
    }
    .map_err(CliError::Usage)?;
    let trial = read_markers(&input.read_all()?, &file, a.rate).map_err(|e| CliError::Data(e.to_string()))?;
    for w in &trial.warnings {
        eprintln!("kinspline: warning: {file}: {w}");
    }
    if a.cluster.is_empty() {
        return list_labels(&trial, &file);
    }
    let mut tracks = Vec::new();
    for (labels, name) in clusters.iter().zip(names) {
        let track = if a.complete_only { track_cluster } else { track_partial_cluster };
        let t = track(&trial, labels, a.reference_frame)
            .map_err(|e| CliError::Data(format!("{file}: cluster {name}: {e}")))?;
        let units = if trial.units.is_empty() { "unstated" } else { &trial.units };
        if a.complete_only {
            eprintln!(
                "kinspline: {file}: {name}: {} poses, {} frames left out (a marker missing), reference frame {}, units {units}",
                t.poses.len(),
                t.missing,
                t.reference_frame,
            );
        } else {
            let partial = t.used.iter().filter(|&&u| u < labels.len()).count();
            eprintln!(
                "kinspline: {file}: {name}: {} poses ({partial} from some of the {} markers), {} frames left out ({} with fewer than 3 visible, {} near-collinear: aspect below {MIN_SUBSET_ASPECT}), reference frame {}, units {units}",
                t.poses.len(),
                labels.len(),
                t.missing,
                t.too_few,
                t.collinear,
                t.reference_frame,
            );
        }
        tracks.push((name, t));
    }
    let mut out = Output::create(&a.output, &[&input])?;
    let oname = out.name().to_string();
    let has_body = tracks.len() > 1 || !a.name.is_empty();
    writeln!(out, "{},markers,rms,frame", header_line("time", RotationForm::Quaternion, has_body, false))
        .map_err(|e| write_error(&oname, e))?;
    let mut line = Vec::new();
    for (name, t) in &tracks {
        for i in 0..t.poses.len() {
            format_row(
                &mut line,
                RotationForm::Quaternion,
                &WriteRow { body: has_body.then_some(name.as_str()), t: t.times[i], pose: &t.poses[i], velocity: None },
            );
            line.pop();
            let _ = writeln!(line, ",{},{},{}", t.used[i], t.rms[i], t.frames[i]);
            out.write_all(&line).map_err(|e| write_error(&oname, e))?;
        }
    }
    out.commit()?;
    Ok(())
}
