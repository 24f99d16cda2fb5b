//! Warnings about a pose table that was read but looks doubtful, printed once per table.

use kinspline_io::{PoseTable, RotationForm};

use crate::messages::Messages;

/// A quaternion table whose `qw` is below this in magnitude in every row is probably
/// scalar-last (x,y,z,w) under scalar-first labels: |qw| < 0.1 means every rotation is within
/// 11.5° of a half turn (2·acos 0.1 = 168.5°), which a real recording almost never is for its
/// whole length, while a scalar-last table read as scalar-first shows exactly this whenever
/// the rotation about the first axis stays small.
pub const SCALAR_LAST_QW: f64 = 0.1;

/// Says the table's warnings: rotations normalised or orthonormalised, and likely scalar-last
/// quaternions.
pub fn warn(table: &PoseTable, file: &str, messages: &Messages) {
    if table.normalised > 0 {
        messages.say(format_args!(
            "warning: {file}: {} quaternion(s) normalised (norm within {:e} of 1)",
            table.normalised,
            kinspline_io::table::QUATERNION_NORM_TOLERANCE
        ));
    }
    if table.orthonormalised > 0 {
        messages.say(format_args!(
            "warning: {file}: {} rotation matrix(es) replaced by the nearest rotation",
            table.orthonormalised
        ));
    }
    if looks_scalar_last(table) {
        messages.say(format_args!(
            "warning: {file}: |qw| < {SCALAR_LAST_QW} in every row (every rotation within 11.5° of a half turn): \
             the quaternions are probably scalar-last (x,y,z,w); kinspline reads qw,qx,qy,qz as scalar first, so name the \
             columns by what they hold"
        ));
    }
}

/// Every key of a quaternion table has |qw| < [`SCALAR_LAST_QW`].
fn looks_scalar_last(table: &PoseTable) -> bool {
    let mut keys = table.bodies.iter().filter(|b| b.error.is_none()).flat_map(|b| &b.poses).peekable();
    table.form == RotationForm::Quaternion && keys.peek().is_some() && keys.all(|p| p.rotation.w.abs() < SCALAR_LAST_QW)
}
