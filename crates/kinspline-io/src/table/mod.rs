//! Pose tables: CSV with a header, columns found by name in any order.
//!
//! * parameter: `time`, or the column named by [`TableOptions::parameter`];
//! * rotation: `qw,qx,qy,qz` (scalar first), or `r11..r33` (row-major rotation matrix), or
//!   `m11..m44` (row-major homogeneous 4×4, which also carries the translation);
//! * translation: `x,y,z` (not with `m11..m44`);
//! * optional `body`: several bodies in one long table, each with its own rows.
//!
//! A pose maps body to global coordinates, `x_global = R x_body + d`. Other columns are
//! ignored. Rows are numbered as in a text editor: the header is row 1.

//!
//! Reading ([`read_pose_table`], in `read`, with the header's columns found in `columns`) and
//! writing ([`write_pose_table`], in `write`) share the data model below.

mod columns;
mod read;
#[cfg(test)]
mod tests;
mod write;

use std::fmt;

use nalgebra::Isometry3;

pub use columns::{detect_delimiter, read_column, read_text_column, DELIMITERS};
pub use read::{
    nearest_rotation, read_pose_table, TableOptions, HOMOGENEOUS_ROW_TOLERANCE, MATRIX_ORTHONORMAL_TOLERANCE,
    QUATERNION_NORM_TOLERANCE,
};
pub use write::{append_row, extend_row, format_row, header_line, write_pose_table, WriteRow};

/// How a table gives its rotations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RotationForm {
    /// `qw,qx,qy,qz`, scalar first.
    Quaternion,
    /// `r11..r33`, row-major.
    Matrix,
    /// `m11..m44`, row-major homogeneous.
    Homogeneous,
}

impl RotationForm {
    /// The column names of this form (rotation, plus translation for the 3×3 forms).
    pub fn columns(self) -> Vec<String> {
        match self {
            RotationForm::Quaternion => ["qw", "qx", "qy", "qz", "x", "y", "z"].map(String::from).to_vec(),
            RotationForm::Matrix => {
                let mut c: Vec<String> = (1..=3).flat_map(|i| (1..=3).map(move |j| format!("r{i}{j}"))).collect();
                c.extend(["x", "y", "z"].map(String::from));
                c
            }
            RotationForm::Homogeneous => (1..=4).flat_map(|i| (1..=4).map(move |j| format!("m{i}{j}"))).collect(),
        }
    }
}

/// The keys of one body.
#[derive(Clone, Debug, Default)]
pub struct BodyTrack {
    /// The `body` label, if the table has that column.
    pub name: Option<String>,
    /// Parameter values.
    pub times: Vec<f64>,
    /// Poses.
    pub poses: Vec<Isometry3<f64>>,
    /// Row of each key in the file (header = 1).
    pub rows: Vec<usize>,
    /// The file lists this body with a decreasing parameter; `times`, `poses`, `rows` and
    /// `extra` here are in increasing order (the file's reversed).
    pub reversed: bool,
    /// With [`TableOptions::per_body_errors`]: the first error of this body (its keys are
    /// then incomplete and must not be used).
    pub error: Option<ReadError>,
    /// With [`TableOptions::keep_other_columns`]: the text of the other columns, per key.
    pub extra: Vec<Vec<String>>,
}

/// A whole table.
#[derive(Clone, Debug)]
pub struct PoseTable {
    /// Name of the parameter column.
    pub parameter: String,
    /// Rotation form used by the table.
    pub form: RotationForm,
    /// Whether the table has a `body` column.
    pub has_body: bool,
    /// Bodies in order of first appearance.
    pub bodies: Vec<BodyTrack>,
    /// Quaternions normalised (norm within tolerance but not 1 to 1e-12).
    pub normalised: usize,
    /// Matrices replaced by the nearest rotation.
    pub orthonormalised: usize,
    /// The field delimiter used.
    pub delimiter: u8,
    /// With [`TableOptions::keep_other_columns`]: the other columns' names, in the order of
    /// [`BodyTrack::extra`].
    pub extra_columns: Vec<String>,
}

/// A reading error: `file:row:column: message`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReadError {
    /// File name as given.
    pub file: String,
    /// Row (header = 1), if known.
    pub row: Option<usize>,
    /// Column (1-based) and its name, if known.
    pub column: Option<(usize, String)>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(r) = self.row {
            write!(f, ":{r}")?;
            if let Some((c, name)) = &self.column {
                write!(f, ":{c}: column '{name}'")?;
            }
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for ReadError {}
