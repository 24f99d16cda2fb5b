//! The library's error type.

/// Largest accepted magnitude of any input value (parameter, quaternion component,
/// translation): squares and products of two such values stay finite (1e300 < f64::MAX ≈
/// 1.8e308), so norms, determinants and spline coefficients cannot overflow. Beyond it a key is
/// refused with [`Error::TooLarge`].
pub const MAX_MAGNITUDE: f64 = 1e150;

/// Everything that can go wrong building or evaluating a [`crate::KinematicSpline`]. Indices are
/// zero-based key (or query) indices as passed in.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// Fewer than two keys were given.
    #[error("at least 2 keys are needed, found {found}")]
    TooFewKeys {
        /// Number of keys given.
        found: usize,
    },
    /// The parameter and pose slices differ in length.
    #[error("{times} parameter values but {poses} poses")]
    LengthMismatch {
        /// Number of parameter values.
        times: usize,
        /// Number of poses.
        poses: usize,
    },
    /// A parameter value, quaternion component or translation is NaN or infinite.
    #[error("key {index}: {what} is not finite")]
    NonFinite {
        /// Key index.
        index: usize,
        /// Which value (`"parameter"`, `"rotation"`, `"translation"`).
        what: &'static str,
    },
    /// A value exceeds [`MAX_MAGNITUDE`] (its square would overflow).
    #[error("key {index}: a value exceeds {:e} in magnitude", MAX_MAGNITUDE)]
    TooLarge {
        /// Key index.
        index: usize,
    },
    /// Parameter values must increase strictly.
    #[error("key {index}: parameter {value} does not increase on the previous key's {previous}")]
    NotIncreasing {
        /// Index of the key whose parameter is not larger than its predecessor's.
        index: usize,
        /// The predecessor's parameter.
        previous: f64,
        /// This key's parameter.
        value: f64,
    },
    /// A quaternion of zero length.
    #[error("key {index}: zero quaternion")]
    ZeroQuaternion {
        /// Key index.
        index: usize,
    },
    /// A quaternion whose norm differs from 1 by more than [`crate::UNIT_NORM_TOLERANCE`].
    #[error("key {index}: quaternion norm {norm} is not 1")]
    NotUnitQuaternion {
        /// Key index.
        index: usize,
        /// Its norm.
        norm: f64,
    },
    /// Two consecutive keys are (within [`crate::HALF_TURN_TOLERANCE`]) a half turn apart, so the
    /// direction of rotation between them is undetermined.
    #[error("keys {first} and {second} are {angle_deg:.6}° apart: the way round between them is undetermined (insert a key in between)")]
    HalfTurn {
        /// Index of the first key.
        first: usize,
        /// Index of the second key.
        second: usize,
        /// Their relative rotation angle in degrees.
        angle_deg: f64,
    },
    /// Shoemake's construction has no tangent at this key (the path reverses by nearly 180°).
    #[error("key {index}: the Shoemake tangent is undefined (the path turns back on itself)")]
    DegenerateTangent {
        /// Key index.
        index: usize,
    },
    /// A closed curve without a period must end where it starts.
    #[error("closed curve: the last key does not repeat the first (give a period instead)")]
    NotClosing,
    /// The period of a closed curve must exceed the span of its keys.
    #[error("period {period} must exceed the keys' span {span}")]
    InvalidPeriod {
        /// Given period.
        period: f64,
        /// `t_last − t_first`.
        span: f64,
    },
    /// The helical-axis reference key does not exist.
    #[error("reference key {index} does not exist ({keys} keys)")]
    ReferenceOutOfRange {
        /// Requested index.
        index: usize,
        /// Number of keys.
        keys: usize,
    },
    /// A combination of options that does not exist.
    #[error("unsupported option combination: {0}")]
    Unsupported(&'static str),
    /// The C² system has a singular pivot (only with non-finite or absurd input).
    #[error("the spline's linear system is singular")]
    SingularSystem,
    /// The fixed-point iteration of the C² rotation spline did not converge.
    #[error("the C² rotation spline did not converge (key steps too large; use a C¹ mode)")]
    C2NotConverged,
    /// A query parameter lies outside the keys' range (with [`crate::OutOfRange::Error`]).
    #[error("parameter {t} is outside the range [{start}, {end}]")]
    OutOfRange {
        /// The query.
        t: f64,
        /// First key's parameter.
        start: f64,
        /// Last key's parameter.
        end: f64,
    },
    /// A query parameter is NaN.
    #[error("query {index} is NaN")]
    NanQuery {
        /// Query index.
        index: usize,
    },
    /// An output buffer does not have one place per query.
    #[error("{queries} queries but room for {outputs} results")]
    OutputLength {
        /// Queries given.
        queries: usize,
        /// Places in the output.
        outputs: usize,
    },
}
