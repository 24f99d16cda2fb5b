//! `kinspline.Spline`: one built spline, evaluated at scalars or arrays of any shape, with the
//! GIL released while it builds and evaluates (several Python threads may evaluate one spline
//! at once: it is immutable).

use kinspline::KinematicSpline;
use nalgebra::Isometry3;
use numpy::{PyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt, PyTuple};

use crate::arrays::{f64_array, output, values, with_last, with_values, Keys};
use crate::errors::{input_error, to_py};
use crate::options::{describe, SplineKeywords};
use crate::uninit::UninitRows;

/// A smooth rigid-body motion through key poses (Coburn & Crisco's method and its fixes).
///
/// Parameters
/// ----------
/// times : array_like, shape (N,)
///     Strictly increasing parameter values (time, or e.g. a flexion angle).
/// rotations : array_like or scipy.spatial.transform.Rotation
///     Key rotations: an (N, 4) array of unit quaternions **scalar first** (w, x, y, z; the
///     sign is free), an (N, 3, 3) array of rotation matrices, or a scipy ``Rotation`` of N
///     rotations. Quaternions within 1e-3 of unit norm are normalised and matrices within 1e-3
///     of orthonormal replaced by the nearest rotation, as the command line's reader does.
/// translations : array_like, shape (N, 3)
///     Key positions of the body origin: ``x_global = R x_body + d``.
/// preset : str, default "default"
///     ``"default"`` (chosen per data set by cross-validation on the keys), ``"paper"`` (the
///     paper's method exactly), ``"time-aware"``, ``"c2"`` or ``"screw"``.
/// **options
///     The command line's spline options by the same names: ``rotation`` ("shoemake",
///     "time-aware", "c2"), ``translation`` ("helical", "direct", "screw", "screw-path"), ``ends``
///     ("reflect", "natural", "not-a-knot"), ``closed`` (bool), ``period`` (float),
///     ``sync`` ("off", "eq6", "cumulative"), ``time_weight`` (float), ``reference``
///     ("first", "ends", "identity", "index:N" or an int), ``axis_min_angle`` (degrees),
///     ``clamp`` (bool: queries outside the range get the nearest end instead of an error).
///
/// Raises
/// ------
/// KinsplineError
///     A subclass per kind of error (e.g. ``NotIncreasingError``), each a ``ValueError`` with
///     the library's message and the offending key's ``index``.
///
/// Examples
/// --------
/// >>> import numpy as np, kinspline
/// >>> t = np.array([0.0, 0.4, 1.0, 1.5])
/// >>> q = np.array([[np.cos(0.4 * x), 0, 0, np.sin(0.4 * x)] for x in t])
/// >>> d = np.stack([10 * t, 2 * t * t, 0 * t], axis=1)
/// >>> s = kinspline.Spline(t, q, d)
/// >>> quat, trans = s(np.linspace(0, 1.5, 7))
/// >>> quat.shape, trans.shape
/// ((7, 4), (7, 3))
#[pyclass(frozen, module = "kinspline._kinspline")]
pub struct Spline {
    inner: KinematicSpline,
    choice: Option<String>,
    keys: Keys,
    preset: String,
    keywords: Py<PyDict>,
}

/// The quaternions of `poses` scalar last, `(x, y, z, w)`, as scipy's `Rotation.from_quat`
/// takes them.
fn scalar_last_quaternions(poses: &[Isometry3<f64>]) -> Vec<f64> {
    poses.iter().flat_map(|p| [p.rotation.i, p.rotation.j, p.rotation.k, p.rotation.w]).collect()
}

/// Below this many queries the evaluation keeps the GIL: releasing and re-taking it costs about
/// as much as evaluating a hundred poses, and no other thread could do much in that time.
const GIL_RELEASE_MIN: usize = 128;

/// The query parameters of a call.
enum Queries<'py> {
    /// A Python number (a 0-d query, without a numpy array).
    Scalar(f64),
    /// An array of any shape.
    Array(Bound<'py, PyArrayDyn<f64>>),
}

impl Queries<'_> {
    /// The shape of the queries (empty for a number).
    fn shape(&self) -> &[usize] {
        match self {
            Queries::Scalar(_) => &[],
            Queries::Array(a) => a.shape(),
        }
    }
}

/// The query parameters of `t`.
fn queries<'py>(t: &Bound<'py, PyAny>) -> PyResult<Queries<'py>> {
    if t.is_instance_of::<PyFloat>() || t.is_instance_of::<PyInt>() {
        return Ok(Queries::Scalar(t.extract()?));
    }
    Ok(Queries::Array(f64_array(t)?))
}

impl Spline {
    /// Resolves the options for the keys and builds, without the GIL.
    fn build(py: Python<'_>, keys: Keys, preset: &str, options: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let keywords = SplineKeywords::parse(preset, options)?;
        let (inner, choice) = py.allow_threads(|| keywords.build(&keys.times, &keys.poses)).map_err(to_py)?;
        let keywords = match options {
            Some(o) => o.copy()?.unbind(),
            None => PyDict::new(py).unbind(),
        };
        Ok(Spline { inner, choice, keys, preset: preset.to_string(), keywords })
    }

    /// Runs `f` on the queries of `t` without the GIL and returns its values with their shape.
    fn eval<R: Send>(
        &self,
        py: Python<'_>,
        t: &Bound<'_, PyAny>,
        f: impl Fn(&KinematicSpline, &[f64]) -> Result<R, kinspline::Error> + Send + Sync,
    ) -> PyResult<(Vec<usize>, R)> {
        let q = queries(t)?;
        let shape = q.shape().to_vec();
        let r = match q {
            Queries::Scalar(x) => f(&self.inner, &[x]),
            Queries::Array(a) => with_values(&a, |ts| {
                if ts.len() < GIL_RELEASE_MIN {
                    f(&self.inner, ts)
                } else {
                    py.allow_threads(|| f(&self.inner, ts))
                }
            })?,
        };
        Ok((shape, r.map_err(to_py)?))
    }
}

#[pymethods]
impl Spline {
    #[new]
    #[pyo3(signature = (times, rotations, translations, preset = "default", **options))]
    fn new(
        py: Python<'_>,
        times: &Bound<'_, PyAny>,
        rotations: &Bound<'_, PyAny>,
        translations: &Bound<'_, PyAny>,
        preset: &str,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        Spline::build(py, Keys::from_args(times, rotations, translations)?, preset, options)
    }

    /// Poses at `t`.
    ///
    /// Parameters
    /// ----------
    /// t : float or array_like of any shape
    ///     Query parameters (sorted queries are walked without a search per query).
    /// parallel : bool, default False
    ///     Evaluate on all cores (same results, in the same order).
    ///
    /// Returns
    /// -------
    /// quaternions : ndarray, shape t.shape + (4,)
    ///     Unit quaternions, scalar first (w, x, y, z).
    /// translations : ndarray, shape t.shape + (3,)
    #[pyo3(signature = (t, parallel = false))]
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        parallel: bool,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let q = queries(t)?;
        let mut quats = UninitRows::<4>::new(py, q.shape());
        let mut trans = UninitRows::<3>::new(py, q.shape());
        let (qr, dr) = (quats.rows_mut(), trans.rows_mut());
        let mut fill = |ts: &[f64]| {
            if parallel {
                self.inner.poses_into_parts_uninit_par(ts, qr, dr)
            } else {
                self.inner.poses_into_parts_uninit(ts, qr, dr)
            }
        };
        match q {
            Queries::Scalar(x) => fill(&[x]),
            Queries::Array(a) => {
                with_values(&a, |ts| if ts.len() < GIL_RELEASE_MIN { fill(ts) } else { py.allow_threads(|| fill(ts)) })?
            }
        }
        .map_err(to_py)?;
        // SAFETY: the library returned `Ok`, so it wrote every row of both arrays.
        Ok(unsafe { (quats.assume_init(), trans.assume_init()) })
    }

    /// The orientations at `t` as a ``scipy.spatial.transform.Rotation`` (imports scipy).
    ///
    /// Parameters
    /// ----------
    /// t : float or array_like, at most one-dimensional
    ///
    /// Returns
    /// -------
    /// scipy.spatial.transform.Rotation
    ///     A single rotation for a scalar ``t``.
    fn rotation<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (shape, poses) = self.eval(py, t, |s, ts| s.poses(ts))?;
        if shape.len() > 1 {
            return Err(input_error::<crate::errors::ShapeError>(
                format!("rotation(t) takes a scalar or a one-dimensional t (a scipy Rotation is a flat sequence), got shape {shape:?}"),
                None,
                "Shape",
            ));
        }
        let q = scalar_last_quaternions(&poses);
        let rotation = py.import("scipy.spatial.transform")?.getattr("Rotation")?;
        rotation.call_method1("from_quat", (output(py, with_last(&shape, &[4]), q),))
    }

    /// Angular and linear velocities at `t` (analytic, per unit of the parameter).
    ///
    /// Parameters
    /// ----------
    /// t : float or array_like of any shape
    ///
    /// Returns
    /// -------
    /// angular : ndarray, shape t.shape + (3,)
    ///     Angular velocity in the global (space) frame, ``ω = 2 q̇ q⁻¹`` (rad per unit).
    /// body_angular : ndarray, shape t.shape + (3,)
    ///     The same in the body frame, ``Rᵀ ω``.
    /// linear : ndarray, shape t.shape + (3,)
    ///     Velocity of the body origin.
    fn velocities<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyTuple>> {
        let (shape, samples) = self.eval(py, t, |s, ts| s.samples(ts))?;
        let shape3 = with_last(&shape, &[3]);
        let mut parts: [Vec<f64>; 3] = std::array::from_fn(|_| Vec::with_capacity(3 * samples.len()));
        for s in &samples {
            parts[0].extend_from_slice(s.angular_velocity.as_slice());
            parts[1].extend_from_slice(s.body_angular_velocity.as_slice());
            parts[2].extend_from_slice(s.linear_velocity.as_slice());
        }
        let [w, wb, v] = parts;
        PyTuple::new(py, [output(py, shape3.clone(), w), output(py, shape3.clone(), wb), output(py, shape3, v)])
    }

    /// Angular and linear accelerations at `t`, analytic in every mode.
    ///
    /// Within a segment the exact second derivative; at a key the value of the segment it
    /// starts. The C¹ modes' accelerations jump at the keys (``kinspline continuity`` reports
    /// by how much); the C² mode's (``rotation="c2"`` with the cubic translation) do not.
    ///
    /// Returns
    /// -------
    /// angular : ndarray, shape t.shape + (3,)
    ///     Angular acceleration in the global frame, per parameter unit squared.
    /// linear : ndarray, shape t.shape + (3,), or None
    ///     Acceleration of the body origin, in every mode (re-timed or not); never None (the
    ///     Optional is kept for compatibility).
    fn accelerations<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Option<Bound<'py, PyAny>>)> {
        let (shape, acc) =
            self.eval(py, t, |s, ts| ts.iter().map(|&x| s.acceleration(x)).collect::<Result<Vec<_>, _>>())?;
        let mut angular = Vec::with_capacity(3 * acc.len());
        let mut linear = Vec::with_capacity(3 * acc.len());
        let mut has_linear = true;
        for a in acc.iter().flatten() {
            angular.extend_from_slice(a.angular.as_slice());
            match a.linear {
                Some(l) => linear.extend_from_slice(l.as_slice()),
                None => has_linear = false,
            }
        }
        let shape3 = with_last(&shape, &[3]);
        Ok((output(py, shape3.clone(), angular), has_linear.then(|| output(py, shape3, linear))))
    }

    /// What the configuration is: for ``preset="default"`` the automatic choice's name and its
    /// cross-validation table (mean rotation error in rad, mean translation error, the combined
    /// score, best first, one row per candidate; each candidate's excursion around near-repeated
    /// parameter values, relative to the largest key step nearby, above which it cannot be
    /// chosen unless enough left-out keys test the segments and it wins there clearly; and which
    /// candidate each part was taken from), and ``segments_untested``: True
    /// when too few left-out keys tested a segment's inside (the others sat next to a
    /// near-repeated twin: fewer than two, or with fewer than ten no more than the twins'),
    /// so that both parts are plain interpolation; ``folds``, the number of left-out keys, and
    /// ``segment_folds``, how many of them tested a segment's inside (not beside a twin);
    /// ``plain_at_the_keys_spacing``: ``{"rotation": bool, "translation": bool}``, True for a
    /// part moved to plain interpolation because it predicts better at the keys' own spacing
    /// (extrapolated from one and two left-out keys); ``c1_at_the_keys_spacing``, True where the
    /// rotation is a C¹ candidate in place of the C² spline the scores chose, because it predicts
    /// better at the keys' own spacing; ``excursion_overruled``, the same form as the first,
    /// True for a part taken beyond the excursion limit because at least ten left-out keys test
    /// the curve inside segments and it wins there clearly; for a fixed preset the preset's
    /// name, ``table`` None, every flag False and both counts 0.
    #[getter]
    fn choice<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("name", self.choice.clone().unwrap_or_else(|| self.preset.clone()))?;
        d.set_item("options", describe(py, self.inner.options())?)?;
        let explained = if self.choice.is_some() && self.keys.times.len() >= 4 {
            let closure = self.inner.options().closure;
            let c = py
                .allow_threads(|| kinspline::selection::choose_explained(&self.keys.times, &self.keys.poses, closure))
                .map_err(to_py)?;
            Some(c)
        } else {
            None
        };
        let row = |c: &kinspline::selection::Choice, s: &kinspline::selection::Score| -> PyResult<Bound<'py, PyDict>> {
            let r = PyDict::new(py);
            r.set_item("name", s.name)?;
            r.set_item("rotation_error", s.rotation)?;
            r.set_item("translation_error", s.translation)?;
            r.set_item("combined", s.combined)?;
            r.set_item("rotation_excursion", s.excursion.rotation)?;
            r.set_item("translation_excursion", s.excursion.translation)?;
            r.set_item("rotation_chosen", s.name == c.rotation_from)?;
            r.set_item("translation_chosen", s.name == c.translation_from)?;
            Ok(r)
        };
        let table =
            explained.as_ref().map(|c| c.scores.iter().map(|s| row(c, s)).collect::<PyResult<Vec<_>>>()).transpose()?;
        d.set_item("table", table)?;
        d.set_item("segments_untested", explained.as_ref().is_some_and(|c| c.segments_untested))?;
        d.set_item("folds", explained.as_ref().map_or(0, |c| c.folds))?;
        d.set_item("segment_folds", explained.as_ref().map_or(0, |c| c.segment_folds))?;
        let (rotation, translation) = explained.as_ref().map_or((false, false), |c| c.plain_at_the_keys_spacing);
        let moved = PyDict::new(py);
        moved.set_item("rotation", rotation)?;
        moved.set_item("translation", translation)?;
        d.set_item("plain_at_the_keys_spacing", moved)?;
        d.set_item("c1_at_the_keys_spacing", explained.as_ref().is_some_and(|c| c.c1_at_the_keys_spacing))?;
        let (rotation, translation) = explained.as_ref().map_or((false, false), |c| c.excursion_overruled);
        let overruled = PyDict::new(py);
        overruled.set_item("rotation", rotation)?;
        overruled.set_item("translation", translation)?;
        d.set_item("excursion_overruled", overruled)?;
        Ok(d)
    }

    /// The resolved options (every keyword's value, after the preset and the choice).
    #[getter]
    fn options<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        describe(py, self.inner.options())
    }

    /// The knot parameters, shape (K,) (a closed curve with a period has its closing knot).
    #[getter]
    fn knots<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let k = self.inner.knots().to_vec();
        output(py, vec![k.len()], k)
    }

    /// The parameter range ``(t_first, t_last)``.
    #[getter]
    fn range(&self) -> (f64, f64) {
        self.inner.range()
    }

    /// The number of keys.
    fn __len__(&self) -> usize {
        self.keys.times.len()
    }

    fn __repr__(&self) -> String {
        let (a, b) = self.inner.range();
        format!(
            "kinspline.Spline({} keys on [{a}, {b}], {})",
            self.keys.times.len(),
            self.choice.clone().unwrap_or_else(|| self.preset.clone())
        )
    }

    /// Pickles as the keys, the preset and the keywords; unpickling rebuilds the same spline.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let rebuild = py.import("kinspline._kinspline")?.getattr("_rebuild_spline")?;
        let n = self.keys.times.len();
        let args = PyTuple::new(
            py,
            [
                output(py, vec![n], self.keys.times.clone()),
                output(py, vec![n, 4], self.keys.flat_quats()),
                output(py, vec![n, 3], self.keys.translations.clone()),
                self.preset.clone().into_pyobject(py)?.into_any(),
                self.keywords.bind(py).clone().into_any(),
            ],
        )?;
        Ok((rebuild, args))
    }
}

/// Unpickling: the spline of these keys (their unit quaternions taken as they are, so that the
/// rebuilt spline is the same to the last bit), the preset and the keywords.
#[pyfunction]
#[pyo3(name = "_rebuild_spline")]
pub fn rebuild_spline(
    py: Python<'_>,
    times: &Bound<'_, PyAny>,
    quats: &Bound<'_, PyAny>,
    translations: &Bound<'_, PyAny>,
    preset: &str,
    keywords: &Bound<'_, PyDict>,
) -> PyResult<Spline> {
    let keys = Keys::from_unit(values(times)?.1, &values(quats)?.1, values(translations)?.1)?;
    Spline::build(py, keys, preset, Some(keywords))
}
