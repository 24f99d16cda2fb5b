//! The compiled halves of `kinspline.scipy` (the Python module does scipy's argument checks and
//! builds the `Rotation` objects): scipy's constructions and kinspline's midpoint-chart C²
//! spline, evaluated on one-dimensional float64 queries without the GIL. Quaternions are scalar
//! last here, as scipy's.

use kinspline::{KinematicSpline, SplineOptions};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::arrays::{f64_array, output, values, with_values};
use crate::errors::to_py;
use crate::scipy_chart::{ScipySlerp, StartChartSpline};

/// Unit quaternions from scipy's `(N, 4)` scalar-last array (already normalised by scipy).
fn scalar_last_keys(quats: &Bound<'_, PyAny>) -> PyResult<Vec<UnitQuaternion<f64>>> {
    let (shape, v) = values(quats)?;
    if shape.len() != 2 || shape[1] != 4 {
        return Err(PyValueError::new_err(format!("expected quaternions of shape (N, 4), got {shape:?}")));
    }
    Ok(v.chunks_exact(4).map(|q| UnitQuaternion::new_normalize(Quaternion::new(q[3], q[0], q[1], q[2]))).collect())
}

fn times_of(t: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    Ok(values(t)?.1)
}

/// Runs `f` on the queries (the caller's memory when contiguous float64) without the GIL.
fn on_queries<R: Send>(
    py: Python<'_>,
    t: &Bound<'_, PyAny>,
    f: impl FnOnce(&[f64]) -> R + Send,
) -> PyResult<(usize, R)> {
    let a = f64_array(t)?;
    with_values(&a, |ts| (ts.len(), py.allow_threads(|| f(ts))))
}

fn quat_rows(qs: impl Iterator<Item = UnitQuaternion<f64>>, n: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(4 * n);
    for q in qs {
        out.extend_from_slice(&[q.i, q.j, q.k, q.w]);
    }
    out
}

fn vec_rows(vs: impl Iterator<Item = Vector3<f64>>, n: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(3 * n);
    for v in vs {
        out.extend_from_slice(v.as_slice());
    }
    out
}

/// scipy's `RotationSpline` construction (the chart of each segment's first key).
#[pyclass(frozen, module = "kinspline._kinspline")]
pub struct StartChart(StartChartSpline);

#[pymethods]
impl StartChart {
    #[new]
    fn new(py: Python<'_>, times: &Bound<'_, PyAny>, quats: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (t, k) = (times_of(times)?, scalar_last_keys(quats)?);
        py.allow_threads(|| StartChartSpline::new(&t, &k))
            .map(StartChart)
            .map_err(|_| PyValueError::new_err("the rotation spline's linear system is singular"))
    }

    /// `(n, 4)` scalar-last quaternions at the queries.
    fn rotations<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (n, q) = on_queries(py, t, |t| quat_rows(t.iter().map(|&x| self.0.rotation(x)), t.len()))?;
        Ok(output(py, vec![n, 4], q))
    }

    /// `(n, 3)` angular rates (order 1) or accelerations (order 2).
    fn derivatives<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>, order: u8) -> PyResult<Bound<'py, PyAny>> {
        let (n, v) = on_queries(py, t, |t| {
            if order == 1 {
                vec_rows(t.iter().map(|&x| self.0.rate(x)), t.len())
            } else {
                vec_rows(t.iter().map(|&x| self.0.acceleration(x)), t.len())
            }
        })?;
        Ok(output(py, vec![n, 3], v))
    }
}

/// kinspline's C² rotation spline (midpoint chart, not-a-knot ends), with scipy's frames:
/// angular rate and acceleration in the body frame (`Rᵀω`, `Rᵀω̇`), as scipy's.
#[pyclass(frozen, module = "kinspline._kinspline")]
pub struct MidpointChart(KinematicSpline);

#[pymethods]
impl MidpointChart {
    #[new]
    fn new(py: Python<'_>, times: &Bound<'_, PyAny>, quats: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (t, k) = (times_of(times)?, scalar_last_keys(quats)?);
        let poses: Vec<Isometry3<f64>> =
            k.iter().map(|q| Isometry3::from_parts(Translation3::identity(), *q)).collect();
        let options = SplineOptions { rotation: kinspline::RotationMode::C2, ..SplineOptions::c2() };
        py.allow_threads(|| KinematicSpline::new(&t, &poses, &options)).map(MidpointChart).map_err(to_py)
    }

    fn rotations<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (n, poses) = on_queries(py, t, |t| self.0.poses(t))?;
        let poses = poses.map_err(to_py)?;
        Ok(output(py, vec![n, 4], quat_rows(poses.iter().map(|p| p.rotation), n)))
    }

    fn derivatives<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>, order: u8) -> PyResult<Bound<'py, PyAny>> {
        let (n, v) = on_queries(py, t, |t| -> Result<Vec<f64>, kinspline::Error> {
            let samples = self.0.samples(t)?;
            if order == 1 {
                return Ok(vec_rows(samples.iter().map(|s| s.body_angular_velocity), t.len()));
            }
            let mut out = Vec::with_capacity(3 * t.len());
            for (s, &x) in samples.iter().zip(t) {
                let a = self.0.acceleration(x)?.expect("the C² rotation has accelerations");
                out.extend_from_slice(s.pose.rotation.inverse_transform_vector(&a.angular).as_slice());
            }
            Ok(out)
        })?;
        Ok(output(py, vec![n, 3], v.map_err(to_py)?))
    }
}

/// scipy's `Slerp` construction.
#[pyclass(frozen, module = "kinspline._kinspline")]
pub struct SlerpCore(ScipySlerp);

#[pymethods]
impl SlerpCore {
    #[new]
    fn new(times: &Bound<'_, PyAny>, quats: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(SlerpCore(ScipySlerp::new(&times_of(times)?, &scalar_last_keys(quats)?)))
    }

    /// `(n, 4)` scalar-last quaternions, or `None` when a query is outside the range.
    fn rotations<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let (n, q) = on_queries(py, t, |t| {
            let qs: Option<Vec<UnitQuaternion<f64>>> = t.iter().map(|&x| self.0.rotation(x)).collect();
            qs.map(|qs| quat_rows(qs.into_iter(), t.len()))
        })?;
        Ok(q.map(|q| output(py, vec![n, 4], q)))
    }
}
