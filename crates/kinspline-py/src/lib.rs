//! `kinspline._kinspline`: the compiled part of the Python package `kinspline` (PyO3). The
//! Python package (`python/kinspline`) re-exports it and adds the scipy drop-in's argument
//! handling and `map_trials`.

use pyo3::prelude::*;

mod arrays;
mod dropin;
mod errors;
mod fill;
mod io;
mod options;
mod scipy_chart;
mod spline;
mod study;
mod uninit;

#[pymodule]
fn _kinspline(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(errors::library_error, m)?)?;
    m.add_class::<spline::Spline>()?;
    m.add_function(wrap_pyfunction!(spline::rebuild_spline, m)?)?;
    m.add_function(wrap_pyfunction!(study::helical_axes, m)?)?;
    m.add_function(wrap_pyfunction!(study::validate_study, m)?)?;
    m.add_function(wrap_pyfunction!(io::read_table, m)?)?;
    m.add_function(wrap_pyfunction!(io::write_table, m)?)?;
    m.add_function(wrap_pyfunction!(io::markers_to_poses, m)?)?;
    m.add_function(wrap_pyfunction!(io::read_bvh, m)?)?;
    m.add_function(wrap_pyfunction!(fill::fill_markers, m)?)?;
    m.add_class::<dropin::StartChart>()?;
    m.add_class::<dropin::MidpointChart>()?;
    m.add_class::<dropin::SlerpCore>()?;
    m.add("AXIS_MIN_ANGLE_DEG", kinspline::AXIS_MIN_ANGLE.to_degrees())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
