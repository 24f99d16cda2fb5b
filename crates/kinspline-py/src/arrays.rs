//! numpy arrays in and out: float64 views of the caller's arrays (no copy when they already are
//! contiguous float64), the keys' three input forms, and result arrays of any leading shape.

use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::{input_error, to_py, NotRotationError, ShapeError};

/// `obj` as a float64 array: the array itself when it already is one (no copy), else
/// `numpy.asarray(obj, dtype=float64)` (which keeps a scalar 0-dimensional).
pub fn f64_array<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = obj.downcast::<PyArrayDyn<f64>>() {
        return Ok(a.clone());
    }
    let np = obj.py().import("numpy")?;
    Ok(np.call_method1("asarray", (obj, "float64"))?.downcast_into::<PyArrayDyn<f64>>()?)
}

/// Calls `f` with the array's values in C order: its own memory when contiguous, else a copy.
pub fn with_values<R>(a: &Bound<'_, PyArrayDyn<f64>>, f: impl FnOnce(&[f64]) -> R) -> PyResult<R> {
    let ro = a.try_readonly()?;
    Ok(match ro.as_slice() {
        Ok(s) => f(s),
        Err(_) => f(&ro.as_array().iter().copied().collect::<Vec<f64>>()),
    })
}

/// The values of a float array with its shape.
pub fn values(obj: &Bound<'_, PyAny>) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let a = f64_array(obj)?;
    let shape = a.shape().to_vec();
    Ok((shape, with_values(&a, |v| v.to_vec())?))
}

/// A float64 array of shape `shape` from `data` (moved, not copied).
pub fn output<'py>(py: Python<'py>, shape: Vec<usize>, data: Vec<f64>) -> Bound<'py, PyAny> {
    ArrayD::from_shape_vec(IxDyn(&shape), data).expect("shape matches the data").into_pyarray(py).into_any()
}

/// `shape` with `last` appended.
pub fn with_last(shape: &[usize], last: &[usize]) -> Vec<usize> {
    shape.iter().chain(last).copied().collect()
}

/// Key rotations as given: quaternions still to be checked and normalised, or unit quaternions
/// already derived from matrices (normalising those again would change their last bits, and
/// the pose-table reader does not).
pub enum KeyRotations {
    Quaternions(Vec<[f64; 4]>),
    FromMatrices(Vec<[f64; 4]>),
}

/// The key rotations from any accepted form: an `(N, 4)` scalar-first quaternion array, an
/// `(N, 3, 3)` matrix array, or a `scipy.spatial.transform.Rotation` (recognised by its module,
/// so scipy is never imported here).
pub fn key_rotations(rotations: &Bound<'_, PyAny>) -> PyResult<KeyRotations> {
    if is_scipy_rotation(rotations)? {
        let (shape, v) = values(&rotations.call_method0("as_quat")?)?;
        if shape.len() != 2 {
            return Err(input_error::<ShapeError>(
                "a single scipy Rotation was given where a sequence of key rotations is needed".into(),
                None,
                "Shape",
            ));
        }
        // scipy's quaternions are scalar last.
        return Ok(KeyRotations::Quaternions(v.chunks_exact(4).map(|q| [q[3], q[0], q[1], q[2]]).collect()));
    }
    let (shape, v) = values(rotations)?;
    match shape.as_slice() {
        [_, 4] => Ok(KeyRotations::Quaternions(v.chunks_exact(4).map(|q| [q[0], q[1], q[2], q[3]]).collect())),
        [_, 3, 3] => Ok(KeyRotations::FromMatrices(
            v.chunks_exact(9)
                .enumerate()
                .map(|(i, m)| matrix_quaternion(i, &Matrix3::from_row_slice(m)))
                .collect::<PyResult<_>>()?,
        )),
        _ => Err(input_error::<ShapeError>(
            format!("rotations must have shape (N, 4) (quaternions w, x, y, z) or (N, 3, 3) (matrices), got {shape:?}"),
            None,
            "Shape",
        )),
    }
}

/// Whether `obj` is a scipy `Rotation`.
pub fn is_scipy_rotation(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    let module: String = obj.get_type().getattr("__module__")?.extract().unwrap_or_default();
    Ok(module.starts_with("scipy.") && obj.hasattr("as_quat")?)
}

/// A rotation matrix as a quaternion, as the pose-table reader does (nearest rotation within
/// kinspline-io's `MATRIX_ORTHONORMAL_TOLERANCE`, else an error naming the key).
fn matrix_quaternion(i: usize, m: &Matrix3<f64>) -> PyResult<[f64; 4]> {
    if !m.iter().all(|x| x.is_finite()) {
        return Err(to_py(kinspline::Error::NonFinite { index: i, what: "rotation" }));
    }
    let (r, _) = kinspline_io::table::nearest_rotation(m)
        .map_err(|e| input_error::<NotRotationError>(format!("key {i}: {e}"), Some(i), "NotRotation"))?;
    let q = UnitQuaternion::from_rotation_matrix(&r);
    Ok([q.w, q.i, q.j, q.k])
}

/// The keys as the library takes them. Quaternions within kinspline-io's
/// `QUATERNION_NORM_TOLERANCE` of unit norm are normalised (as the pose-table reader does, so
/// the same numbers give the same spline); anything else is the library's error for that key.
/// `unit`: the quaternions are unit already (from matrices, or a spline's own keys) and are taken
/// as they are.
pub fn poses(times: &[f64], quats: &[[f64; 4]], translations: &[f64], unit: bool) -> PyResult<Vec<Isometry3<f64>>> {
    if quats.len() != times.len() {
        return Err(to_py(kinspline::Error::LengthMismatch { times: times.len(), poses: quats.len() }));
    }
    if translations.len() != 3 * times.len() {
        return Err(input_error::<ShapeError>(
            format!("translations must have shape ({}, 3), got {} values", times.len(), translations.len()),
            None,
            "Shape",
        ));
    }
    quats
        .iter()
        .zip(translations.chunks_exact(3))
        .enumerate()
        .map(|(i, (q, d))| {
            let q = Quaternion::new(q[0], q[1], q[2], q[3]);
            if !q.coords.iter().all(|c| c.is_finite()) {
                return Err(to_py(kinspline::Error::NonFinite { index: i, what: "rotation" }));
            }
            let n = q.norm();
            if n == 0.0 {
                return Err(to_py(kinspline::Error::ZeroQuaternion { index: i }));
            }
            if (n - 1.0).abs() > kinspline_io::table::QUATERNION_NORM_TOLERANCE {
                return Err(to_py(kinspline::Error::NotUnitQuaternion { index: i, norm: n }));
            }
            let t = Translation3::from(Vector3::new(d[0], d[1], d[2]));
            let r = if unit { UnitQuaternion::new_unchecked(q) } else { UnitQuaternion::new_normalize(q) };
            Ok(Isometry3::from_parts(t, r))
        })
        .collect()
}

/// Times, key poses and translations from the three arguments.
pub struct Keys {
    pub times: Vec<f64>,
    pub translations: Vec<f64>,
    pub poses: Vec<Isometry3<f64>>,
}

impl Keys {
    pub fn from_args(
        times: &Bound<'_, PyAny>,
        rotations: &Bound<'_, PyAny>,
        translations: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (tshape, times) = values(times)?;
        if tshape.len() != 1 {
            return Err(input_error::<ShapeError>(
                format!("times must be one-dimensional, got shape {tshape:?}"),
                None,
                "Shape",
            ));
        }
        let rotations = key_rotations(rotations)?;
        let (dshape, translations) = values(translations)?;
        if dshape.len() != 2 || dshape[1] != 3 {
            return Err(input_error::<ShapeError>(
                format!("translations must have shape (N, 3), got {dshape:?}"),
                None,
                "Shape",
            ));
        }
        let poses = match &rotations {
            KeyRotations::Quaternions(q) => poses(&times, q, &translations, false)?,
            KeyRotations::FromMatrices(q) => poses(&times, q, &translations, true)?,
        };
        Ok(Keys { times, translations, poses })
    }

    /// Keys whose quaternions are the unit quaternions of earlier keys (unpickling).
    pub fn from_unit(times: Vec<f64>, quats: &[f64], translations: Vec<f64>) -> PyResult<Self> {
        let q: Vec<[f64; 4]> = quats.chunks_exact(4).map(|q| [q[0], q[1], q[2], q[3]]).collect();
        let poses = poses(&times, &q, &translations, true)?;
        Ok(Keys { times, translations, poses })
    }

    /// The key quaternions (as the spline took them) as a flat `(N, 4)` array's values.
    pub fn flat_quats(&self) -> Vec<f64> {
        self.poses.iter().flat_map(|p| [p.rotation.w, p.rotation.i, p.rotation.j, p.rotation.k]).collect()
    }
}
