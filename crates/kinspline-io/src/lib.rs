//! Reading and writing for kinspline: pose tables (CSV) in and out, atomic output files.
//!
//! Every reading error names the file, the row (1-based, the header is row 1) and the column,
//! and what was wrong ([`ReadError`]).

#![warn(missing_docs)]

pub mod output;
pub mod table;

pub use output::{Input, Output, OutputError};
pub use table::{
    read_column, read_pose_table, write_pose_table, BodyTrack, PoseTable, ReadError, RotationForm, TableOptions,
    WriteRow,
};
