//! The readers and the writer of kinspline-io: pose tables (CSV), marker clusters of C3D/TRC
//! trials to poses, BVH joints. Files are read whole; errors name the file, row and column.

use kinspline_io::markers::{read_markers, track_cluster};
use kinspline_io::output::write_atomically;
use kinspline_io::table::{write_pose_table, RotationForm, WriteRow};
use kinspline_io::{read_pose_table, TableOptions};
use nalgebra::{Isometry3, Vector3};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{output, values, Keys};
use crate::errors::{input_error, read_error, OptionError, ShapeError};

/// The bytes of `path`, or an `OSError` naming it.
pub(crate) fn read_file(path: &str) -> PyResult<Vec<u8>> {
    std::fs::read(path).map_err(|e| PyOSError::new_err(format!("{path}: {e}")))
}

/// A track as a dictionary of arrays.
fn track<'py>(py: Python<'py>, times: &[f64], poses: &[Isometry3<f64>]) -> PyResult<Bound<'py, PyDict>> {
    let n = times.len();
    let d = PyDict::new(py);
    d.set_item("times", output(py, vec![n], times.to_vec()))?;
    let q = poses.iter().flat_map(|p| [p.rotation.w, p.rotation.i, p.rotation.j, p.rotation.k]).collect();
    d.set_item("rotations", output(py, vec![n, 4], q))?;
    let t = poses.iter().flat_map(|p| p.translation.vector.data.0[0]).collect();
    d.set_item("translations", output(py, vec![n, 3], t))?;
    Ok(d)
}

/// Reads a pose table (the command line's format: a header, ``time`` or ``by`` column,
/// ``qw,qx,qy,qz`` or ``r11..r33`` or ``m11..m44``, ``x,y,z``, optional ``body``).
///
/// Parameters
/// ----------
/// path : str or os.PathLike
/// by : str, default "time"
///     Name of the parameter column.
///
/// Returns
/// -------
/// list of dict
///     One per body in order of first appearance: ``body`` (str or None), ``times`` (N,),
///     ``rotations`` (N, 4) scalar-first quaternions, ``translations`` (N, 3), ``rows`` (N,)
///     the file rows (header = 1).
///
/// Raises
/// ------
/// ReadError
///     With ``file``, ``row`` and ``column`` of the first bad value.
#[pyfunction]
#[pyo3(signature = (path, by = "time"))]
pub fn read_table<'py>(py: Python<'py>, path: std::path::PathBuf, by: &str) -> PyResult<Bound<'py, PyList>> {
    let name = path.display().to_string();
    let bytes = read_file(&name)?;
    let table = py
        .allow_threads(|| {
            read_pose_table(&bytes, &name, &TableOptions { parameter: by.to_string(), ..TableOptions::default() })
        })
        .map_err(|e| read_error(&e.file, e.row, e.column.as_ref().map(|c| c.1.clone()), e.to_string()))?;
    let list = PyList::empty(py);
    for b in &table.bodies {
        let d = track(py, &b.times, &b.poses)?;
        d.set_item("body", b.name.clone())?;
        d.set_item("rows", numpy::PyArray1::from_vec(py, b.rows.iter().map(|&r| r as u64).collect()))?;
        list.append(d)?;
    }
    Ok(list)
}

/// Writes a pose table atomically (a temporary file, then a rename), with full f64 round-trip
/// precision, in the command line's format.
///
/// Parameters
/// ----------
/// path : str or os.PathLike
/// times, rotations, translations
///     As for :class:`Spline` (quaternions are written scalar first).
/// velocities : tuple of two (N, 3) arrays, optional
///     Angular (space frame) and linear velocity, written as ``wx,wy,wz,vx,vy,vz``.
/// form : str, default "quaternion"
///     ``"quaternion"``, ``"matrix"`` or ``"homogeneous"``.
/// by : str, default "time"
///     Name of the parameter column.
#[pyfunction]
#[pyo3(signature = (path, times, rotations, translations, velocities = None, form = "quaternion", by = "time"))]
#[allow(clippy::too_many_arguments)]
pub fn write_table(
    py: Python<'_>,
    path: std::path::PathBuf,
    times: &Bound<'_, PyAny>,
    rotations: &Bound<'_, PyAny>,
    translations: &Bound<'_, PyAny>,
    velocities: Option<(Bound<'_, PyAny>, Bound<'_, PyAny>)>,
    form: &str,
    by: &str,
) -> PyResult<()> {
    let keys = Keys::from_args(times, rotations, translations)?;
    let n = keys.times.len();
    let form = match form {
        "quaternion" => RotationForm::Quaternion,
        "matrix" => RotationForm::Matrix,
        "homogeneous" => RotationForm::Homogeneous,
        _ => {
            return Err(input_error::<OptionError>(
                format!("form={form:?}: expected 'quaternion', 'matrix' or 'homogeneous'"),
                None,
                "Option",
            ))
        }
    };
    let vel: Option<Vec<(Vector3<f64>, Vector3<f64>)>> = match velocities {
        None => None,
        Some((w, v)) => {
            let ((ws, w), (vs, v)) = (values(&w)?, values(&v)?);
            if ws != [n, 3] || vs != [n, 3] {
                return Err(input_error::<ShapeError>(
                    format!("velocities must be two ({n}, 3) arrays, got {ws:?} and {vs:?}"),
                    None,
                    "Shape",
                ));
            }
            Some(
                (0..n)
                    .map(|i| {
                        (Vector3::from_row_slice(&w[3 * i..3 * i + 3]), Vector3::from_row_slice(&v[3 * i..3 * i + 3]))
                    })
                    .collect(),
            )
        }
    };
    let name = path.display().to_string();
    let bytes = py.allow_threads(|| {
        let rows = (0..n).map(|i| WriteRow {
            body: None,
            t: keys.times[i],
            pose: &keys.poses[i],
            velocity: vel.as_ref().map(|v| v[i]),
        });
        let mut out = Vec::new();
        write_pose_table(&mut out, by, form, false, vel.is_some(), rows).map(|_| out)
    });
    let bytes = bytes.map_err(|e| PyOSError::new_err(format!("{name}: {e}")))?;
    write_atomically(&path, &[], &bytes).map_err(|e| PyOSError::new_err(e.to_string()))
}

/// Marker clusters of a C3D or TRC trial to rigid-body poses (least-squares registration,
/// Söderkvist & Wedin 1993, with a reflection guard), as ``kinspline markers``.
///
/// Parameters
/// ----------
/// path : str or os.PathLike
///     A ``.c3d`` or ``.trc`` file.
/// clusters : dict of str to list of str
///     Body name → its marker labels (at least three, not collinear).
/// rate : float, optional
///     Frame rate (Hz) instead of the file's.
/// reference_frame : int, optional
///     The frame whose configuration is the body frame (default: the first complete frame).
///
/// Returns
/// -------
/// dict of str to dict
///     Per body: ``times`` (M,), ``rotations`` (M, 4), ``translations`` (M, 3), ``rms`` (M,)
///     registration residuals, ``frames`` (M,) frame indices, ``missing`` (frames left out
///     because a marker was missing). The body frame is parallel to the global axes at the
///     reference frame, with its origin at the cluster's centroid there.
#[pyfunction]
#[pyo3(signature = (path, clusters, rate = None, reference_frame = None))]
pub fn markers_to_poses<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    clusters: &Bound<'py, PyDict>,
    rate: Option<f64>,
    reference_frame: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let name = path.display().to_string();
    let bytes = read_file(&name)?;
    let trial = py
        .allow_threads(|| read_markers(&bytes, &name, rate))
        .map_err(|e| read_error(&e.file, e.line, None, e.to_string()))?;
    let out = PyDict::new(py);
    for (body, labels) in clusters.iter() {
        let body: String = body.extract()?;
        let labels: Vec<String> = labels.extract()?;
        let c = track_cluster(&trial, &labels, reference_frame)
            .map_err(|e| read_error(&name, None, None, format!("{name}: cluster {body}: {e}")))?;
        let d = track(py, &c.times, &c.poses)?;
        d.set_item("rms", output(py, vec![c.rms.len()], c.rms.clone()))?;
        d.set_item("frames", numpy::PyArray1::from_vec(py, c.frames.iter().map(|&f| f as u64).collect()))?;
        d.set_item("missing", c.missing)?;
        out.set_item(body, d)?;
    }
    Ok(out)
}

/// A BVH file's joint poses, one per frame at the file's frame time.
///
/// Parameters
/// ----------
/// path : str or os.PathLike
/// joint : str, optional
///     The joint (default: the root): its translation channels (the root) or offset, and its
///     local rotation.
///
/// Returns
/// -------
/// dict
///     ``joint``, ``joints`` (all names), ``times``, ``rotations`` (scalar first),
///     ``translations``.
#[pyfunction]
#[pyo3(signature = (path, joint = None))]
pub fn read_bvh<'py>(py: Python<'py>, path: std::path::PathBuf, joint: Option<String>) -> PyResult<Bound<'py, PyDict>> {
    let name = path.display().to_string();
    let bytes = read_file(&name)?;
    let b = kinspline_io::bvh::read_bvh(&bytes, &name).map_err(|e| read_error(&e.file, e.line, None, e.to_string()))?;
    let joint = joint.unwrap_or_else(|| b.joints[0].name.clone());
    let names: Vec<String> = b.joints.iter().map(|j| j.name.clone()).collect();
    let poses = b.joint_poses(&joint).ok_or_else(|| {
        read_error(&name, None, None, format!("{name}: no joint '{joint}' (joints: {})", names.join(", ")))
    })?;
    let times: Vec<f64> = (0..poses.len()).map(|f| f as f64 * b.frame_time).collect();
    let d = track(py, &times, &poses)?;
    d.set_item("joint", joint)?;
    d.set_item("joints", names)?;
    Ok(d)
}
