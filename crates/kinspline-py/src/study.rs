//! `kinspline.helical_axes` (the paper's helical axes of a series of poses) and
//! `kinspline.validate` (the gold-standard study of `kinspline validate`).

use kinspline::HamReference;
use kinspline_validate::study::compare;
use kinspline_validate::{decimate, standard_configurations, Configuration, Summary};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{output, Keys};
use crate::errors::{input_error, to_py, OptionError};
use crate::options::SplineKeywords;

fn reference_of(value: &Bound<'_, PyAny>) -> PyResult<HamReference> {
    let d = PyDict::new(value.py());
    d.set_item("reference", value)?;
    // The same parsing as the spline's `reference=` keyword.
    let k = SplineKeywords::parse("paper", Some(&d))?;
    let (o, _) = k.resolve(&[0.0, 1.0], &[nalgebra::Isometry3::identity(); 2]).map_err(to_py)?;
    Ok(o.reference)
}

/// The helical axis of motion of every pose relative to a reference, by the paper's rule
/// (Eq. 2; ``n`` kept continuous, ``Q_L1`` nearest the origin, every other ``Q_Ln`` nearest
/// ``Q_L1``; keys rotating less than ``axis_min_angle`` take ``Q_L`` interpolated).
///
/// Parameters
/// ----------
/// times : array_like, shape (N,)
/// rotations : array_like or scipy Rotation
///     As for :class:`Spline`.
/// translations : array_like, shape (N, 3)
/// reference : str or int, default "first"
///     ``"first"``, ``"ends"``, ``"identity"``, ``"index:N"`` or an int.
/// axis_min_angle : float, optional
///     Conditioning threshold in degrees (default: the library's ``AXIS_MIN_ANGLE``).
///
/// Returns
/// -------
/// dict
///     ``phi`` (N,) signed angle in rad, ``n`` (N, 3) unit directions, ``t_ham`` (N,)
///     translation along the axis, ``q_l`` (N, 3) axis locations, ``well_conditioned`` (N,)
///     bool and ``residual`` (N, 3), the translation the axis leaves unexplained.
#[pyfunction]
#[pyo3(signature = (times, rotations, translations, reference = None, axis_min_angle = None))]
pub fn helical_axes<'py>(
    py: Python<'py>,
    times: &Bound<'py, PyAny>,
    rotations: &Bound<'py, PyAny>,
    translations: &Bound<'py, PyAny>,
    reference: Option<&Bound<'py, PyAny>>,
    axis_min_angle: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let keys = Keys::from_args(times, rotations, translations)?;
    let r = match reference {
        Some(v) => reference_of(v)?,
        None => HamReference::FirstKey,
    };
    let min_angle = axis_min_angle.map_or(kinspline::AXIS_MIN_ANGLE, f64::to_radians);
    let axes = py.allow_threads(|| kinspline::helical_axes(&keys.times, &keys.poses, &r, min_angle)).map_err(to_py)?;
    let n = axes.len();
    let d = PyDict::new(py);
    d.set_item("phi", output(py, vec![n], axes.iter().map(|a| a.axis.angle).collect()))?;
    d.set_item(
        "n",
        output(py, vec![n, 3], axes.iter().flat_map(|a| a.axis.direction.into_inner().data.0[0]).collect()),
    )?;
    d.set_item("t_ham", output(py, vec![n], axes.iter().map(|a| a.axis.translation).collect()))?;
    d.set_item("q_l", output(py, vec![n, 3], axes.iter().flat_map(|a| a.axis.location.data.0[0]).collect()))?;
    let good: Vec<bool> = axes.iter().map(|a| a.well_conditioned).collect();
    d.set_item("well_conditioned", numpy::PyArray1::from_vec(py, good))?;
    d.set_item("residual", output(py, vec![n, 3], axes.iter().flat_map(|a| a.residual.data.0[0]).collect()))?;
    Ok(d)
}

fn summary<'py>(py: Python<'py>, s: &Summary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("n", s.n)?;
    d.set_item("mean", s.mean)?;
    d.set_item("sd", s.sd)?;
    d.set_item("median", s.median)?;
    d.set_item("max", s.max)?;
    Ok(d)
}

/// The paper's gold-standard study on a densely sampled recording (``kinspline validate``):
/// keep every ``decimate``-th pose (and the last), interpolate the others with every standard
/// configuration, compare with the recording.
///
/// Parameters
/// ----------
/// times, rotations, translations
///     The recording, as for :class:`Spline`.
/// decimate : int, default 5
///     Keep every K-th pose (the paper: 30 Hz → 6 Hz, K = 5).
/// only : list of str, optional
///     Compare only these configurations (names as the command line's ``--only``).
/// axis_min_angle : float, optional
///     Held-out poses whose gold φ is below this (degrees) are left out of the HAM rows.
///
/// Returns
/// -------
/// dict
///     ``{configuration: {measure: {n, mean, sd, median, max}}}`` with measures
///     ``rotation_deg``, ``translation``, ``phi_deg``, ``t_ham``, ``axis_orientation_deg``,
///     ``axis_location`` and ``ham_skipped``. :func:`kinspline.validate` (the Python wrapper)
///     also gives a pandas DataFrame when pandas is installed.
#[pyfunction]
#[pyo3(signature = (times, rotations, translations, decimate = 5, only = None, axis_min_angle = None))]
pub fn validate_study<'py>(
    py: Python<'py>,
    times: &Bound<'py, PyAny>,
    rotations: &Bound<'py, PyAny>,
    translations: &Bound<'py, PyAny>,
    decimate: usize,
    only: Option<Vec<String>>,
    axis_min_angle: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    if decimate < 2 {
        return Err(input_error::<OptionError>("decimate must be at least 2".into(), None, "Option"));
    }
    let keys = Keys::from_args(times, rotations, translations)?;
    let mut configs: Vec<Configuration> = standard_configurations();
    if let Some(only) = &only {
        for n in only {
            if !configs.iter().any(|c| &c.name == n) {
                let names: Vec<&str> = configs.iter().map(|c| c.name.as_str()).collect();
                return Err(input_error::<OptionError>(
                    format!("unknown configuration '{n}' (known: {})", names.join(", ")),
                    None,
                    "Option",
                ));
            }
        }
        configs.retain(|c| only.contains(&c.name));
    }
    let d = decimate_checked(keys.times.len(), decimate)?;
    let min_angle = axis_min_angle.map_or(kinspline::AXIS_MIN_ANGLE, f64::to_radians);
    let results = py.allow_threads(|| {
        configs.iter().map(|c| compare(c, &keys.times, &keys.poses, &d, &keys.poses[0], min_angle)).collect::<Vec<_>>()
    });
    let out = PyDict::new(py);
    for (c, r) in configs.iter().zip(results) {
        let r = r.map_err(to_py)?;
        let m = PyDict::new(py);
        m.set_item("rotation_deg", summary(py, &r.rotation_deg)?)?;
        m.set_item("translation", summary(py, &r.translation)?)?;
        m.set_item("phi_deg", summary(py, &r.phi_deg)?)?;
        m.set_item("t_ham", summary(py, &r.t_ham)?)?;
        m.set_item("axis_orientation_deg", summary(py, &r.axis_orientation_deg)?)?;
        m.set_item("axis_location", summary(py, &r.axis_location)?)?;
        m.set_item("ham_skipped", r.ham_skipped)?;
        out.set_item(if c.name == "auto" { r.name.clone() } else { c.name.clone() }, m)?;
    }
    Ok(out)
}

fn decimate_checked(n: usize, k: usize) -> PyResult<kinspline_validate::Decimation> {
    let d = decimate(n, k);
    if d.keys.len() < 2 || d.held_out.is_empty() {
        return Err(input_error::<OptionError>(
            format!("{n} poses are too few to keep every {k}th and hold out the rest"),
            None,
            "Option",
        ));
    }
    Ok(d)
}
