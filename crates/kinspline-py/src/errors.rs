//! The Python exception classes: one per kind of error of the Rust library, all subclasses of
//! `kinspline.KinsplineError`, itself a `ValueError`. Each carries the Rust error's message and,
//! as attributes, the offending key or query `index` (None when the error has none) and `kind`
//! (the Rust variant's name).

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(kinspline, KinsplineError, PyValueError, "Base class of every kinspline error (a ValueError).");
create_exception!(kinspline, TooFewKeysError, KinsplineError, "Fewer than two keys were given.");
create_exception!(
    kinspline,
    LengthMismatchError,
    KinsplineError,
    "Times, rotations and translations differ in length."
);
create_exception!(
    kinspline,
    NonFiniteError,
    KinsplineError,
    "A parameter, rotation or translation value is NaN or infinite."
);
create_exception!(
    kinspline,
    TooLargeError,
    KinsplineError,
    "A value exceeds kinspline's largest accepted magnitude (1e150)."
);
create_exception!(kinspline, NotIncreasingError, KinsplineError, "Parameter values do not increase strictly.");
create_exception!(kinspline, ZeroQuaternionError, KinsplineError, "A quaternion of zero length.");
create_exception!(
    kinspline,
    NotUnitQuaternionError,
    KinsplineError,
    "A quaternion whose norm is not 1 (beyond the reader's tolerance)."
);
create_exception!(
    kinspline,
    NotRotationError,
    KinsplineError,
    "A matrix that is not a rotation (reflection, or not orthonormal within tolerance)."
);
create_exception!(
    kinspline,
    HalfTurnError,
    KinsplineError,
    "Two consecutive keys a half turn apart: the way round is undetermined."
);
create_exception!(
    kinspline,
    DegenerateTangentError,
    KinsplineError,
    "Shoemake's tangent is undefined at a key (the path turns back on itself)."
);
create_exception!(
    kinspline,
    NotClosingError,
    KinsplineError,
    "A closed curve without a period whose last key does not repeat the first."
);
create_exception!(kinspline, InvalidPeriodError, KinsplineError, "A period that does not exceed the keys' span.");
create_exception!(
    kinspline,
    ReferenceOutOfRangeError,
    KinsplineError,
    "The helical-axis reference key does not exist."
);
create_exception!(kinspline, UnsupportedError, KinsplineError, "A combination of options that does not exist.");
create_exception!(kinspline, SingularSystemError, KinsplineError, "The spline's linear system is singular.");
create_exception!(
    kinspline,
    C2NotConvergedError,
    KinsplineError,
    "The C² rotation spline's iteration did not converge."
);
create_exception!(kinspline, OutOfRangeError, KinsplineError, "A query outside the keys' range (without clamp=True).");
create_exception!(kinspline, NanQueryError, KinsplineError, "A query parameter is NaN.");
create_exception!(kinspline, OptionError, KinsplineError, "An unknown or invalid spline option value.");
create_exception!(kinspline, ShapeError, KinsplineError, "An input array of the wrong shape.");
create_exception!(
    kinspline,
    ReadError,
    KinsplineError,
    "A file that cannot be read as what it should be: carries file, row, column."
);

/// The library error as the matching Python exception, with `index` and `kind` set.
pub fn to_py(e: kinspline::Error) -> PyErr {
    use kinspline::Error as E;
    let message = e.to_string();
    let (err, index, kind): (PyErr, Option<usize>, &str) = match e {
        E::TooFewKeys { .. } => (TooFewKeysError::new_err(message), None, "TooFewKeys"),
        E::LengthMismatch { .. } => (LengthMismatchError::new_err(message), None, "LengthMismatch"),
        E::NonFinite { index, .. } => (NonFiniteError::new_err(message), Some(index), "NonFinite"),
        E::TooLarge { index } => (TooLargeError::new_err(message), Some(index), "TooLarge"),
        E::NotIncreasing { index, .. } => (NotIncreasingError::new_err(message), Some(index), "NotIncreasing"),
        E::ZeroQuaternion { index } => (ZeroQuaternionError::new_err(message), Some(index), "ZeroQuaternion"),
        E::NotUnitQuaternion { index, .. } => {
            (NotUnitQuaternionError::new_err(message), Some(index), "NotUnitQuaternion")
        }
        E::HalfTurn { first, .. } => (HalfTurnError::new_err(message), Some(first), "HalfTurn"),
        E::DegenerateTangent { index } => (DegenerateTangentError::new_err(message), Some(index), "DegenerateTangent"),
        E::NotClosing => (NotClosingError::new_err(message), None, "NotClosing"),
        E::InvalidPeriod { .. } => (InvalidPeriodError::new_err(message), None, "InvalidPeriod"),
        E::ReferenceOutOfRange { index, .. } => {
            (ReferenceOutOfRangeError::new_err(message), Some(index), "ReferenceOutOfRange")
        }
        E::Unsupported(_) => (UnsupportedError::new_err(message), None, "Unsupported"),
        E::SingularSystem => (SingularSystemError::new_err(message), None, "SingularSystem"),
        E::C2NotConverged => (C2NotConvergedError::new_err(message), None, "C2NotConverged"),
        E::OutOfRange { .. } => (OutOfRangeError::new_err(message), None, "OutOfRange"),
        E::NanQuery { index } => (NanQueryError::new_err(message), Some(index), "NanQuery"),
        // The bindings size every output themselves; kept for completeness.
        E::OutputLength { .. } => (ShapeError::new_err(message), None, "OutputLength"),
    };
    with_attributes(err, index, kind)
}

/// An error of the bindings' own checks (shapes, rotations, options) with its index.
pub fn input_error<T: pyo3::PyTypeInfo>(message: String, index: Option<usize>, kind: &str) -> PyErr {
    with_attributes(PyErr::new::<T, _>(message), index, kind)
}

fn with_attributes(err: PyErr, index: Option<usize>, kind: &str) -> PyErr {
    Python::with_gil(|py| {
        let v = err.value(py);
        // Setting attributes on a fresh exception object cannot fail but for memory exhaustion.
        let _ = v.setattr("index", index);
        let _ = v.setattr("kind", kind);
    });
    err
}

/// A reading error of kinspline-io (`file:row:column: message`) with `file`, `row`, `column`.
pub fn read_error(file: &str, row: Option<usize>, column: Option<String>, message: String) -> PyErr {
    let err = with_attributes(ReadError::new_err(message), row, "Read");
    Python::with_gil(|py| {
        let v = err.value(py);
        let _ = v.setattr("file", file);
        let _ = v.setattr("row", row);
        let _ = v.setattr("column", column);
    });
    err
}

/// Registers the classes on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    macro_rules! add {
        ($($t:ident),*) => { $( m.add(stringify!($t), py.get_type::<$t>())?; )* };
    }
    add!(
        KinsplineError,
        TooFewKeysError,
        LengthMismatchError,
        NonFiniteError,
        TooLargeError,
        NotIncreasingError,
        ZeroQuaternionError,
        NotUnitQuaternionError,
        NotRotationError,
        HalfTurnError,
        DegenerateTangentError,
        NotClosingError,
        InvalidPeriodError,
        ReferenceOutOfRangeError,
        UnsupportedError,
        SingularSystemError,
        C2NotConvergedError,
        OutOfRangeError,
        NanQueryError,
        OptionError,
        ShapeError,
        ReadError
    );
    Ok(())
}

/// The Python exception for a library error of kind `kind` at `index`: lets the tests check
/// the mapping of errors that valid input cannot reach (e.g. `DegenerateTangent`, which the
/// hemisphere-continuity step rules out, or `SingularSystem`).
#[pyfunction]
#[pyo3(name = "_library_error")]
pub fn library_error(kind: &str, index: usize) -> PyResult<PyErr> {
    use kinspline::Error as E;
    let e = match kind {
        "DegenerateTangent" => E::DegenerateTangent { index },
        "SingularSystem" => E::SingularSystem,
        "C2NotConverged" => E::C2NotConverged,
        "NanQuery" => E::NanQuery { index },
        "OutputLength" => E::OutputLength { queries: index, outputs: 0 },
        _ => return Err(PyValueError::new_err(format!("no test mapping for {kind}"))),
    };
    Ok(to_py(e))
}
