//! `kinspline.fill_markers`: rigid-body gap filling of a C3D or TRC trial's marker clusters, as
//! ``kinspline fill-markers`` (kinspline-io's `marker_fill`), returning the filled markers as
//! arrays and, when asked, writing the filled file the way the command line does.

use kinspline_io::marker_fill::{
    default_spline, fill_clusters, fill_method, shared_marker, FillInput, FillOptions, FilledSample,
    DEFAULT_MAX_GAP_FRAMES,
};
use kinspline_io::output::write_atomically;
use kinspline_io::Input;
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::output;
use crate::errors::{input_error, read_error, OptionError};
use crate::io::read_file;

/// Fills the gaps of marker clusters from each cluster's rigid-body pose, as
/// ``kinspline fill-markers``: the pose in every frame with three or more visible,
/// non-collinear markers; the default spline through those poses (chosen for each gap length)
/// across runs of up to ``max_gap`` frames without one; every missing marker of the cluster
/// rebuilt from its frame's pose and the reference configuration, with the offsets at the
/// gap's ends blended across it.
///
/// Parameters
/// ----------
/// path : str or os.PathLike
///     A ``.c3d`` or ``.trc`` file. It is never modified.
/// clusters : dict of str to list of str
///     Cluster name → its marker labels (at least three); a marker belongs to one cluster.
/// max_gap : int, default 10
///     Longest run of frames without a pose that is bridged (longer runs stay empty).
/// blend_ends : bool, default True
///     Blend the measured-minus-predicted offsets at a gap's two ends across it.
/// reference_frame : int, optional
///     The frame (0-based) of each cluster's configuration; default its first complete frame.
/// relative : bool, default True
///     With several clusters, bridge a gap where one cluster is hidden throughout relative to
///     another cluster measured throughout it (the pose in that cluster's frame, put back
///     through its measured pose) where hiding runs of the gap's length in the trial's complete
///     stretches shows it clearly more accurate than the cluster's own poses.
/// output : str or os.PathLike, optional
///     Also write the filled file there, atomically: a C3D input as C3D (everything else in it
///     kept byte for byte, filled samples marked with residual 0 and listed in a ``KINSPLINE``
///     parameter group), a TRC input as TRC. Refused if it is the input.
///
/// Returns
/// -------
/// dict
///     ``labels`` (list of str), ``rate`` (Hz), ``units``, ``times`` (F,), ``positions``
///     (F, M, 3) with NaN where a marker is still missing, ``filled`` (F, M) bool, the samples
///     kinspline filled, and ``clusters``: per cluster a dict of ``spline`` (the chosen
///     configurations), ``filled`` (samples), ``interpolated_frames``, ``refused`` (list of
///     (first, last) frame runs over ``max_gap``), ``outside`` (frames before the first or
///     after the last pose, never extrapolated) and ``own_track`` (list of dicts with
///     ``marker`` (label), ``length`` (gap frames), ``rigid``, ``bridged``, ``line`` and
///     ``runs``: in gaps where the pose is measured from the other markers, the weights of the
///     prediction from that pose, from the pose bridged across the gap and from the marker's own
///     straight line, chosen by hiding ``runs`` runs of that length in the trial's complete
///     stretches) and ``hidden_cluster`` (the same for the gaps where the whole cluster is hidden:
///     ``marker``, ``length``, ``bridged``, ``line``, ``cubic`` and ``runs``, the weights of the
///     pose bridged across the gap, the marker's own straight line and its own cubic spline,
///     chosen on ``runs`` non-overlapping runs where the whole cluster is hidden) and
///     ``relative`` (per length of the pose gaps, with several clusters and ``relative``: a dict
///     of ``length``, ``reference`` (the cluster the gaps were bridged relative to, or None: the
///     cluster's own poses), ``compared_with`` (the cluster whose relative bridge was scored),
///     ``runs``, ``own_error`` and ``relative_error`` (mean marker error on those hidden runs,
///     file units), ``gaps`` (bridged relative to ``reference``) and ``of`` (gaps of that length)).
///
/// Raises
/// ------
/// ReadError
///     A file that cannot be read, or a cluster that cannot be tracked (a label not in the
///     file, fewer than three markers ever visible together).
/// OptionError
///     A marker in two clusters, or ``output`` named ``.c3d`` for a TRC input or ``.trc`` for a
///     C3D one.
/// OSError
///     The output cannot be written, or is the input.
#[pyfunction]
#[allow(clippy::too_many_arguments)] // one per keyword argument of the Python function
#[pyo3(signature = (path, clusters, max_gap = DEFAULT_MAX_GAP_FRAMES, blend_ends = true, reference_frame = None, relative = true, output = None))]
pub fn fill_markers<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    clusters: &Bound<'py, PyDict>,
    max_gap: usize,
    blend_ends: bool,
    reference_frame: Option<usize>,
    relative: bool,
    output: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let name = path.display().to_string();
    let bytes = read_file(&name)?;
    let mut read = FillInput::read(&bytes, &name).map_err(|e| read_error(&e.file, e.line, None, e.to_string()))?;
    let named = cluster_labels(clusters)?;
    if let Some(message) = output.as_deref().and_then(|o| read.output_name_error(o)) {
        return Err(option_error(format!("output={message}")));
    }
    let options = FillOptions { max_gap_frames: max_gap, blend_ends, reference_frame };
    let fills = py.allow_threads(|| fill_clusters(&read.trial, &named, relative, &options, &default_spline));
    let fills =
        fills.map_err(|(i, e)| read_error(&name, None, None, format!("{name}: cluster {}: {e}", named[i].0)))?;
    let samples: Vec<FilledSample> = fills.iter().flat_map(|f| f.samples.iter().copied()).collect();
    let out_name = output.as_ref().and_then(|o| o.file_name()).map(|n| n.to_string_lossy().into_owned());
    let filled_file = read
        .filled_bytes(
            &bytes,
            &samples,
            &fill_method(max_gap, blend_ends, relative && named.len() > 1),
            &out_name.unwrap_or_default(),
        )
        .map_err(|e| read_error(&e.file, None, None, e.to_string()))?;
    if let Some(out) = &output {
        write_atomically(out, &[&Input::parse(&name)], &filled_file).map_err(|e| PyOSError::new_err(e.to_string()))?;
    }
    let d = trial_arrays(py, &read.trial, &samples)?;
    let per_cluster = PyDict::new(py);
    for ((body, _), f) in named.iter().zip(&fills) {
        let c = PyDict::new(py);
        c.set_item("spline", &f.spline)?;
        c.set_item("filled", f.samples.len())?;
        c.set_item("interpolated_frames", f.interpolated_frames)?;
        c.set_item("refused", PyList::new(py, f.refused.iter().map(|g| (g.first, g.last)))?)?;
        c.set_item("outside", f.outside)?;
        let label = |k: usize| read.trial.labels[f.track.markers[k]].clone();
        let own = PyList::empty(py);
        for o in &f.own_track {
            let e = PyDict::new(py);
            e.set_item("marker", label(o.marker))?;
            e.set_item("length", o.length)?;
            e.set_item("rigid", o.mix.rigid)?;
            e.set_item("bridged", o.mix.bridged)?;
            e.set_item("line", o.mix.line)?;
            e.set_item("runs", o.runs)?;
            own.append(e)?;
        }
        c.set_item("own_track", own)?;
        let hidden = PyList::empty(py);
        for h in &f.hidden_cluster {
            for (k, m) in h.mixes.iter().enumerate() {
                let e = PyDict::new(py);
                e.set_item("marker", label(k))?;
                e.set_item("length", h.length)?;
                e.set_item("bridged", m.bridged)?;
                e.set_item("line", m.line)?;
                e.set_item("cubic", m.cubic)?;
                e.set_item("runs", h.runs)?;
                hidden.append(e)?;
            }
        }
        c.set_item("hidden_cluster", hidden)?;
        let relative = PyList::empty(py);
        for r in &f.relative {
            let e = PyDict::new(py);
            e.set_item("length", r.choice.length)?;
            e.set_item("reference", r.choice.reference.and(r.choice.reference_name.clone()))?;
            e.set_item("compared_with", r.choice.reference_name.clone())?;
            e.set_item("runs", r.choice.runs)?;
            e.set_item("own_error", r.choice.own_error)?;
            e.set_item("relative_error", r.choice.relative_error)?;
            e.set_item("gaps", r.gaps)?;
            e.set_item("of", r.of)?;
            relative.append(e)?;
        }
        c.set_item("relative", relative)?;
        per_cluster.set_item(body, c)?;
    }
    d.set_item("clusters", per_cluster)?;
    Ok(d)
}

/// The clusters as (name, labels), a marker in two of them refused.
fn cluster_labels(clusters: &Bound<'_, PyDict>) -> PyResult<Vec<(String, Vec<String>)>> {
    let named: Vec<(String, Vec<String>)> =
        clusters.iter().map(|(body, labels)| Ok((body.extract()?, labels.extract()?))).collect::<PyResult<_>>()?;
    let labels: Vec<Vec<String>> = named.iter().map(|(_, l)| l.clone()).collect();
    match shared_marker(&labels) {
        Some((m, j, i)) => Err(option_error(format!(
            "marker '{m}' is in clusters {} and {}: a marker is filled from one cluster",
            named[j].0, named[i].0
        ))),
        None => Ok(named),
    }
}

fn option_error(message: String) -> PyErr {
    input_error::<OptionError>(message, None, "Option")
}

/// The trial as arrays: labels, rate, units, times, positions (NaN where missing) and the mask
/// of the filled samples.
fn trial_arrays<'py>(
    py: Python<'py>,
    trial: &kinspline_io::markers::MarkerTrial,
    samples: &[FilledSample],
) -> PyResult<Bound<'py, PyDict>> {
    let (frames, markers) = (trial.positions.len(), trial.labels.len());
    let xyz = trial
        .positions
        .iter()
        .flat_map(|row| row.iter().flat_map(|p| p.map_or([f64::NAN; 3], |v| [v.x, v.y, v.z])))
        .collect();
    let mut filled = Array2::from_elem((frames, markers), false);
    for s in samples {
        filled[(s.frame, s.marker)] = true;
    }
    let d = PyDict::new(py);
    d.set_item("labels", trial.labels.clone())?;
    d.set_item("rate", trial.rate)?;
    d.set_item("units", &trial.units)?;
    d.set_item("times", output(py, vec![frames], trial.times.clone()))?;
    d.set_item("positions", output(py, vec![frames, markers, 3], xyz))?;
    d.set_item("filled", filled.into_pyarray(py))?;
    Ok(d)
}
