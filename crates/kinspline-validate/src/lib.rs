//! The paper's gold-standard study as a library: keep every K-th pose of a densely sampled
//! recording, interpolate the rest, and compare with the recording in the paper's terms (the
//! helical-axis parameters φ, t_ham, axis orientation and location) and as plain rotation and
//! translation errors. The `demo` and `validate` commands and the tests share this code.

#![warn(missing_docs)]

pub mod families;
pub mod ledger;
pub mod study;
pub mod synthetic;

pub use study::{compare, decimate, standard_configurations, Comparison, Configuration, Decimation, Summary};
