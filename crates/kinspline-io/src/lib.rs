//! Reading and writing for kinspline: pose tables (CSV) in and out, atomic output files.
//!
//! Every reading error names the file, the row (1-based, the header is row 1) and the column,
//! and what was wrong ([`ReadError`]).

#![warn(missing_docs)]

pub mod bvh;
pub mod c3d;
pub mod c3d_write;
pub mod gap_splines;
pub mod hidden_cluster;
pub mod marker_fill;
pub mod markers;
pub mod mix;
pub mod output;
pub mod own_track;
pub mod relative_bridge;
pub mod table;
#[cfg(test)]
mod test_clusters;

pub use output::{Input, Output, OutputError};
pub use table::{
    read_column, read_pose_table, write_pose_table, BodyTrack, PoseTable, ReadError, RotationForm, TableOptions,
    WriteRow,
};

/// The shared real recordings (`../shared/data` from the workspace root) for tests and
/// benchmarks. `None`, with a printed reason, when the folder is absent (a fresh clone);
/// when `KINSPLINE_REQUIRE_SHARED_DATA=1` (CI) its absence is a panic instead, so a test that
/// needs the data cannot silently skip.
pub fn shared_data_dir() -> Option<std::path::PathBuf> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    if root.is_dir() {
        return Some(root);
    }
    if std::env::var("KINSPLINE_REQUIRE_SHARED_DATA").as_deref() == Ok("1") {
        panic!("KINSPLINE_REQUIRE_SHARED_DATA=1 but {} does not exist", root.display());
    }
    eprintln!(
        "skipping: the shared recordings are not at {} (set KINSPLINE_REQUIRE_SHARED_DATA=1 to fail instead)",
        root.display()
    );
    None
}
