//! Marker trajectories (from C3D or TRC) and their conversion to rigid-body poses.

use kinspline::registration::register;
use nalgebra::{Isometry3, Vector3};

use crate::c3d::{read_c3d, C3d};

/// Marker trajectories: per frame, per marker, a position or `None` (missing).
#[derive(Clone, Debug, Default)]
pub struct MarkerTrial {
    /// Marker labels.
    pub labels: Vec<String>,
    /// Frame rate (Hz).
    pub rate: f64,
    /// Length unit as the file states it (e.g. `mm`, `m`).
    pub units: String,
    /// Time of each frame (s).
    pub times: Vec<f64>,
    /// `positions[frame][marker]`.
    pub positions: Vec<Vec<Option<Vector3<f64>>>>,
    /// Where the file's sources disagreed and which one the reader followed; for the user to
    /// see (`kinspline: warning: FILE: …`).
    pub warnings: Vec<String>,
}

impl MarkerTrial {
    /// From a C3D file's points (times `(frame − first)/rate`, or at `rate` when given).
    pub fn from_c3d(c: &C3d, rate: Option<f64>) -> Self {
        let rate = rate.unwrap_or(c.rate);
        let positions = (0..c.frames).map(|f| (0..c.point_count()).map(|p| c.point(f, p)).collect()).collect();
        MarkerTrial {
            labels: c.labels.clone(),
            rate,
            units: c.units.clone(),
            times: (0..c.frames).map(|f| f as f64 / rate).collect(),
            positions,
            warnings: c.warnings.clone(),
        }
    }

    /// Index of a label.
    pub fn index_of(&self, label: &str) -> Option<usize> {
        self.labels.iter().position(|l| l == label)
    }
}

/// A reading error of a marker file (`file[:line]: message`).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct MarkerError {
    /// File name.
    pub file: String,
    /// Line (1-based), when it applies.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

/// Reads a C3D (by content: byte 2 is 0x50) or a TRC file. With `rate`, frames are re-timed
/// from their frame numbers, `(number − first number) / rate`: the C3D frame index, the TRC
/// `Frame#` column.
pub fn read_markers(bytes: &[u8], file: &str, rate: Option<f64>) -> Result<MarkerTrial, MarkerError> {
    let is_c3d = bytes.len() >= 2 && bytes[1] == 0x50 && !bytes.starts_with(b"PathFileType");
    if is_c3d || file.to_ascii_lowercase().ends_with(".c3d") {
        let c = read_c3d(bytes, file).map_err(|e| MarkerError { file: e.file, line: None, message: e.message })?;
        return Ok(MarkerTrial::from_c3d(&c, rate));
    }
    let (mut t, numbers) = parse_trc(bytes, file)?;
    if let Some(r) = rate {
        t.times = retime(&numbers, r).map_err(|(line, message)| MarkerError { file: file.into(), line, message })?;
        t.rate = r;
    }
    Ok(t)
}

/// Each TRC row's line and its `Frame#` (`None` when it is not a number).
type FrameNumbers = Vec<(usize, Option<f64>)>;

/// One TRC data row: its `Frame#` (when a number), time and marker positions.
type TrcRow = (Option<f64>, f64, Vec<Option<Vector3<f64>>>);

/// Times `(n − n₀) / rate` from frame numbers (with their lines), or the line lacking one.
fn retime(numbers: &FrameNumbers, rate: f64) -> Result<Vec<f64>, (Option<usize>, String)> {
    let n0 = numbers.first().and_then(|n| n.1).unwrap_or(0.0);
    numbers
        .iter()
        .map(|&(line, n)| {
            n.map(|n| (n - n0) / rate).ok_or((
                Some(line),
                "--rate re-times frames from the Frame# column, and this row has no frame number".to_string(),
            ))
        })
        .collect()
}

/// TRC text: UTF-8, or else Windows-1252 (with a warning).
fn trc_text<'a>(bytes: &'a [u8], warnings: &mut Vec<String>) -> std::borrow::Cow<'a, str> {
    match std::str::from_utf8(bytes) {
        Ok(s) => s.into(),
        Err(e) => {
            warnings.push(format!("not UTF-8 (byte {}); decoded as Windows-1252", e.valid_up_to()));
            encoding_rs::WINDOWS_1252.decode_without_bom_handling(bytes).0
        }
    }
}

/// The header counts `NumFrames` and `NumMarkers` (line 3), checked for form only: the rows
/// and the names of line 4 decide, a disagreeing count is a warning.
fn header_count(field: Result<&str, MarkerError>, name: &str, line: usize, file: &str) -> Result<usize, MarkerError> {
    field?.parse().map_err(|_| MarkerError {
        file: file.into(),
        line: Some(line),
        message: format!("{name} is not a whole number"),
    })
}

/// Reads an OpenSim TRC file: two header lines of metadata (`DataRate … NumFrames NumMarkers
/// Units …`), a line of marker names, a line of `X1 Y1 Z1 …`, then tab-separated rows
/// `Frame# Time x y z …`. Empty or `NaN` fields are missing samples; empty fields past the
/// last marker (a trailing tab) are ignored. Times come from the `Time` column; the names of
/// line 4 and the rows decide the counts, a `NumMarkers` or `NumFrames` that disagrees is a
/// warning.
pub fn read_trc(bytes: &[u8], file: &str) -> Result<MarkerTrial, MarkerError> {
    Ok(parse_trc(bytes, file)?.0)
}

/// [`read_trc`], with each row's line and `Frame#` (when it is a number).
fn parse_trc(bytes: &[u8], file: &str) -> Result<(MarkerTrial, FrameNumbers), MarkerError> {
    let err = |line: Option<usize>, message: String| MarkerError { file: file.to_string(), line, message };
    let mut warnings = Vec::new();
    let text = trc_text(bytes, &mut warnings);
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let lines: Vec<&str> = text.lines().map(|l| l.trim_end_matches('\r')).collect();
    if lines.len() < 5 || !lines[0].starts_with("PathFileType") {
        return Err(err(Some(1), "not a TRC file (expected 'PathFileType' and four header lines)".into()));
    }
    let keys: Vec<&str> = lines[1].split('\t').map(str::trim).collect();
    let vals: Vec<&str> = lines[2].split('\t').map(str::trim).collect();
    let field = |name: &str| -> Result<&str, MarkerError> {
        let i = keys
            .iter()
            .position(|k| *k == name)
            .ok_or_else(|| err(Some(2), format!("missing header field '{name}'")))?;
        vals.get(i).copied().ok_or_else(|| err(Some(3), format!("no value for header field '{name}'")))
    };
    let rate: f64 = field("DataRate")?.parse().map_err(|_| err(Some(3), "DataRate is not a number".into()))?;
    let nframes = header_count(field("NumFrames"), "NumFrames", 3, file)?;
    let nmarkers = header_count(field("NumMarkers"), "NumMarkers", 3, file)?;
    let units = field("Units")?.to_string();
    if !(rate.is_finite() && rate > 0.0) {
        return Err(err(Some(3), format!("DataRate {rate} must be positive")));
    }
    let names: Vec<String> =
        lines[3].split('\t').skip(2).map(str::trim).filter(|s| !s.is_empty()).map(String::from).collect();
    if names.is_empty() {
        return Err(err(Some(4), "line 4 names no markers (expected Frame#, Time and the marker names)".into()));
    }
    if names.len() != nmarkers {
        warnings.push(format!(
            "reading the {} markers line 4 names; the header's NumMarkers {nmarkers} disagrees",
            names.len()
        ));
    }
    let mut times = Vec::new();
    let mut positions = Vec::new();
    let mut numbers = Vec::new();
    for (k, line) in lines.iter().enumerate().skip(5) {
        if line.trim().is_empty() {
            continue;
        }
        let (number, t, row) = trc_row(line, k + 1, &names, file)?;
        numbers.push((k + 1, number));
        times.push(t);
        positions.push(row);
    }
    if times.len() != nframes {
        warnings
            .push(format!("reading the {} rows the file has; the header's NumFrames {nframes} disagrees", times.len()));
    }
    Ok((MarkerTrial { labels: names, rate, units, times, positions, warnings }, numbers))
}

/// One data row (see [`TrcRow`]).
fn trc_row(line: &str, no: usize, names: &[String], file: &str) -> Result<TrcRow, MarkerError> {
    let err = |message: String| MarkerError { file: file.to_string(), line: Some(no), message };
    let need = 2 + 3 * names.len();
    let mut cells: Vec<&str> = line.split('\t').collect();
    // Empty fields past the last marker: a trailing tab, as OpenSim's own example data end rows.
    while cells.len() > need && cells.last().is_some_and(|c| c.trim().is_empty()) {
        cells.pop();
    }
    if cells.len() > need || cells.len() < 2 {
        return Err(err(format!("row has {} fields; {} markers need {need}", cells.len(), names.len())));
    }
    let t: f64 = cells[1].trim().parse().map_err(|_| err(format!("time '{}' is not a number", cells[1].trim())))?;
    let mut row = Vec::with_capacity(names.len());
    for (m, marker) in names.iter().enumerate() {
        let mut v = [f64::NAN; 3];
        for (c, slot) in v.iter_mut().enumerate() {
            let s = cells.get(2 + 3 * m + c).map(|s| s.trim()).unwrap_or("");
            if !s.is_empty() {
                *slot = s
                    .parse()
                    .map_err(|_| err(format!("marker {marker} {}: '{s}' is not a number", ["X", "Y", "Z"][c])))?;
            }
        }
        let p = Vector3::from(v);
        let missing = p.iter().any(|x| !x.is_finite()) || p == Vector3::zeros();
        row.push((!missing).then_some(p));
    }
    Ok((cells[0].trim().parse().ok(), t, row))
}

/// Writes a TRC file (used by tests and for exchanging marker data with OpenSim).
pub fn write_trc(trial: &MarkerTrial, name: &str) -> String {
    let n = trial.labels.len();
    let mut s = format!("PathFileType\t4\t(X/Y/Z)\t{name}\n");
    s.push_str("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n");
    s.push_str(&format!(
        "{r}\t{r}\t{f}\t{n}\t{u}\t{r}\t1\t{f}\n",
        r = trial.rate,
        f = trial.times.len(),
        u = trial.units
    ));
    s.push_str("Frame#\tTime");
    for l in &trial.labels {
        s.push_str(&format!("\t{l}\t\t"));
    }
    s.push_str("\n\t");
    for i in 1..=n {
        s.push_str(&format!("\tX{i}\tY{i}\tZ{i}"));
    }
    s.push_str("\n\n");
    for (f, (t, row)) in trial.times.iter().zip(&trial.positions).enumerate() {
        s.push_str(&format!("{}\t{t}", f + 1));
        for p in row {
            match p {
                Some(p) => s.push_str(&format!("\t{}\t{}\t{}", p.x, p.y, p.z)),
                None => s.push_str("\t\t\t"),
            }
        }
        s.push('\n');
    }
    s
}

/// Default body names for clusters given as marker labels, unique within the run: the first
/// marker's label without its trailing digits (`ArmR1` → `ArmR`); where that name would be
/// shared by several clusters (or is empty), the first marker's full label (`ArmR1`, `ArmR2`).
/// Clusters that even so cannot be told apart (the same first marker) are an error asking for
/// `--name`.
pub fn default_body_names(clusters: &[Vec<String>]) -> Result<Vec<String>, String> {
    let first = |c: &Vec<String>| c.first().cloned().unwrap_or_default();
    let short: Vec<String> =
        clusters.iter().map(|c| first(c).trim_end_matches(|ch: char| ch.is_ascii_digit()).to_string()).collect();
    let names: Vec<String> = clusters
        .iter()
        .zip(&short)
        .map(|(c, s)| if s.is_empty() || short.iter().filter(|o| *o == s).count() > 1 { first(c) } else { s.clone() })
        .collect();
    unique_body_names(&names)?;
    Ok(names)
}

/// Checks that body names are unique (several bodies of one name would merge into one track).
pub fn unique_body_names(names: &[String]) -> Result<(), String> {
    for (i, n) in names.iter().enumerate() {
        if let Some(j) = names[..i].iter().position(|o| o == n) {
            return Err(format!(
                "clusters {} and {} would both be body '{n}': give each cluster its own --name",
                j + 1,
                i + 1
            ));
        }
    }
    Ok(())
}

/// A frame whose visible markers of a cluster (fewer than all) lie this close to a line is
/// left out: `√(σ₂/σ₁)`, the spread of the subset's reference positions across its principal
/// line relative to the spread along it, below 0.1. The rotation about that line is determined
/// by the spread across it only, so its error is about the marker noise divided by that spread:
/// at 0.1 it is ten times worse than the other rotations and a missing marker a cluster's
/// length away is reconstructed with ten times the noise. (A complete cluster only has to pass
/// [`kinspline::registration::MIN_CLUSTER_SPREAD`] in its reference frame.)
pub const MIN_SUBSET_ASPECT: f64 = 0.1;

/// Poses of one marker cluster.
#[derive(Clone, Debug)]
pub struct ClusterTrack {
    /// Frame times of the poses.
    pub times: Vec<f64>,
    /// Poses: body frame parallel to the global axes at the reference frame, origin at the
    /// cluster's centroid there; `x_global = R x_body + d`.
    pub poses: Vec<Isometry3<f64>>,
    /// RMS residual of each registration (file units), over the markers it used.
    pub rms: Vec<f64>,
    /// Frame index of each pose.
    pub frames: Vec<usize>,
    /// Number of the cluster's markers each pose was registered from (3 up to all).
    pub used: Vec<usize>,
    /// Frames left out: fewer than three markers visible, or (for [`track_partial_cluster`])
    /// a visible subset near-collinear by [`MIN_SUBSET_ASPECT`], or (for [`track_cluster`]) a
    /// marker missing. `too_few + collinear` when partial frames are used.
    pub missing: usize,
    /// Of `missing`, frames with fewer than three of the cluster's markers visible (all of
    /// them for [`track_cluster`]).
    pub too_few: usize,
    /// Of `missing`, frames whose visible subset is near-collinear ([`MIN_SUBSET_ASPECT`]).
    pub collinear: usize,
    /// The reference frame used.
    pub reference_frame: usize,
    /// The reference configuration: each cluster marker in body coordinates (its position in
    /// the reference frame less the centroid there), in the order of the labels.
    pub body: Vec<Vector3<f64>>,
    /// Each cluster marker's index in the trial, in the order of the labels.
    pub markers: Vec<usize>,
}

/// Why a cluster could not be tracked.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ClusterError {
    /// A label is not in the file.
    #[error("marker '{0}' is not in the file (markers: {1})")]
    UnknownMarker(String, String),
    /// Fewer than three markers.
    #[error("a cluster needs at least three markers, got {0}")]
    TooFewMarkers(usize),
    /// No frame has three of the cluster's markers.
    #[error(
        "no frame has three of the cluster's {of} markers (at most {most} are visible together): a pose needs three"
    )]
    TooFewVisible {
        /// The most markers of the cluster visible in one frame.
        most: usize,
        /// The cluster's markers.
        of: usize,
    },
    /// No frame has all markers.
    #[error("no frame has all of the cluster's markers")]
    NeverComplete,
    /// The requested reference frame lacks a marker or does not exist.
    #[error("reference frame {0} does not have all of the cluster's markers (or does not exist)")]
    BadReference(usize),
    /// The markers are collinear.
    #[error("the cluster's markers are collinear in the reference frame")]
    Degenerate,
}

/// `√(σ₂/σ₁)` of points: the spread across their principal line relative to the spread along
/// it (0 for collinear points, 1 for an isotropic planar or spatial spread).
pub fn subset_aspect(points: &[Vector3<f64>]) -> f64 {
    let n = points.len().max(1) as f64;
    let c = points.iter().sum::<Vector3<f64>>() / n;
    let mut s = nalgebra::Matrix3::zeros();
    for p in points {
        s += (p - c) * (p - c).transpose();
    }
    let e = s.symmetric_eigenvalues();
    let mut e = [e[0], e[1], e[2]];
    e.sort_by(|x, y| y.total_cmp(x));
    if e[0].is_nan() || e[0] <= 0.0 {
        return 0.0;
    }
    (e[1].max(0.0) / e[0]).sqrt()
}

/// Tracks a cluster: per frame with all of `labels` present, the least-squares rigid transform
/// from the reference configuration (the first complete frame, or `reference_frame`).
pub fn track_cluster(
    trial: &MarkerTrial,
    labels: &[String],
    reference_frame: Option<usize>,
) -> Result<ClusterTrack, ClusterError> {
    track(trial, labels, reference_frame, false)
}

/// Tracks a cluster from partial frames too: per frame with at least three of `labels`
/// visible, the least-squares rigid transform of the visible subset of the reference
/// configuration (the first complete frame, or `reference_frame`) onto those markers. Frames
/// with fewer than three, or whose visible subset is near-collinear ([`MIN_SUBSET_ASPECT`]),
/// are left out and counted.
pub fn track_partial_cluster(
    trial: &MarkerTrial,
    labels: &[String],
    reference_frame: Option<usize>,
) -> Result<ClusterTrack, ClusterError> {
    track(trial, labels, reference_frame, true)
}

fn track(
    trial: &MarkerTrial,
    labels: &[String],
    reference_frame: Option<usize>,
    partial: bool,
) -> Result<ClusterTrack, ClusterError> {
    if labels.len() < 3 {
        return Err(ClusterError::TooFewMarkers(labels.len()));
    }
    let idx: Vec<usize> = labels
        .iter()
        .map(|l| trial.index_of(l).ok_or_else(|| ClusterError::UnknownMarker(l.clone(), trial.labels.join(","))))
        .collect::<Result<_, _>>()?;
    let sample = |f: usize, i: usize| trial.positions.get(f).and_then(|row| row.get(i)).copied().flatten();
    let complete = |f: usize| -> Option<Vec<Vector3<f64>>> { idx.iter().map(|&i| sample(f, i)).collect() };
    let frames = trial.positions.len();
    let visible = |f: usize| idx.iter().filter(|&&i| sample(f, i).is_some()).count();
    let most = (0..frames).map(visible).max().unwrap_or(0);
    if most < 3 {
        return Err(ClusterError::TooFewVisible { most, of: idx.len() });
    }
    let reference_frame = match reference_frame {
        Some(f) => f,
        None => (0..frames).find(|&f| complete(f).is_some()).ok_or(ClusterError::NeverComplete)?,
    };
    let reference = complete(reference_frame).ok_or(ClusterError::BadReference(reference_frame))?;
    let centroid = reference.iter().sum::<Vector3<f64>>() / reference.len() as f64;
    let body: Vec<Vector3<f64>> = reference.iter().map(|p| p - centroid).collect();
    if register(&body, &reference).is_none() {
        return Err(ClusterError::Degenerate);
    }
    let mut track = ClusterTrack {
        times: Vec::new(),
        poses: Vec::new(),
        rms: Vec::new(),
        frames: Vec::new(),
        used: Vec::new(),
        missing: 0,
        too_few: 0,
        collinear: 0,
        reference_frame,
        body: body.clone(),
        markers: idx.clone(),
    };
    let mut a = Vec::with_capacity(idx.len());
    let mut b = Vec::with_capacity(idx.len());
    for f in 0..frames {
        a.clear();
        b.clear();
        for (k, &i) in idx.iter().enumerate() {
            if let Some(p) = sample(f, i) {
                a.push(body[k]);
                b.push(p);
            }
        }
        let all = a.len() == idx.len();
        if a.len() < 3 || (!partial && !all) {
            track.too_few += 1;
            continue;
        }
        let r = if all || subset_aspect(&a) >= MIN_SUBSET_ASPECT { register(&a, &b) } else { None };
        let Some(r) = r else {
            // Only a subset can be degenerate here: the complete cluster passed in its reference.
            track.collinear += 1;
            continue;
        };
        track.times.push(trial.times[f]);
        track.poses.push(r.pose);
        track.rms.push(r.rms);
        track.frames.push(f);
        track.used.push(a.len());
    }
    track.missing = track.too_few + track.collinear;
    Ok(track)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trc_round_trip_and_header_checks() {
        let trial = MarkerTrial {
            labels: vec!["A".into(), "B".into()],
            rate: 50.0,
            units: "mm".into(),
            times: vec![0.0, 0.02, 0.04],
            positions: vec![
                vec![Some(Vector3::new(1.0, 2.0, 3.0)), None],
                vec![Some(Vector3::new(1.5, 2.0, 3.0)), Some(Vector3::new(0.1, 0.2, 0.3))],
                vec![None, None],
            ],
            ..Default::default()
        };
        let s = write_trc(&trial, "x.trc");
        let back = read_trc(s.as_bytes(), "x.trc").unwrap();
        assert_eq!(back.labels, trial.labels);
        assert_eq!(back.positions, trial.positions);
        assert_eq!(back.times, trial.times);
        // Absurd or disagreeing header counts: the names and rows decide (no overflow), warned.
        let huge = s.replacen("\t3\t2\tmm", "\t3\t18446744073709551615\tmm", 1);
        let t = read_trc(huge.as_bytes(), "x.trc").unwrap();
        assert_eq!(t.labels.len(), 2);
        assert!(t.warnings[0].contains("NumMarkers 18446744073709551615"), "{:?}", t.warnings);
        let bad = s.replacen("\t3\t2\tmm", "\t4\t2\tmm", 1);
        let t = read_trc(bad.as_bytes(), "x.trc").unwrap();
        assert_eq!(t.times.len(), 3);
        assert!(t.warnings[0].contains("3 rows the file has; the header's NumFrames 4"), "{:?}", t.warnings);
    }
}
