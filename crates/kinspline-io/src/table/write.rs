//! Writing a pose table: the header and rows in a rotation form, numbers with full f64
//! round-trip precision.

use std::io::Write;

use nalgebra::{Isometry3, Vector3};

use super::RotationForm;

/// One output row.
pub struct WriteRow<'a> {
    /// Body label (written when the table has a body column).
    pub body: Option<&'a str>,
    /// Parameter value.
    pub t: f64,
    /// Pose.
    pub pose: &'a Isometry3<f64>,
    /// Angular velocity (space frame) and linear velocity, if requested.
    pub velocity: Option<(Vector3<f64>, Vector3<f64>)>,
}

/// The header line of an output table.
pub fn header_line(parameter: &str, form: RotationForm, has_body: bool, velocities: bool) -> String {
    let mut cols: Vec<String> = Vec::new();
    if has_body {
        cols.push("body".into());
    }
    cols.push(parameter.into());
    cols.extend(form.columns());
    if velocities {
        cols.extend(["wx", "wy", "wz", "vx", "vy", "vz"].map(String::from));
    }
    cols.join(",")
}

fn push_num(out: &mut Vec<u8>, v: f64) {
    out.push(b',');
    push_float(out, v);
}

/// The shortest decimal that reads back to the same f64 (round trip), by the Żmij algorithm
/// (Zverovich 2025, after Schubfach; the `zmij` crate), several times faster than `Display` and
/// about twice as fast as Ryū.
#[inline]
pub(super) fn push_float(out: &mut Vec<u8>, v: f64) {
    if v.is_finite() {
        let mut b = zmij::Buffer::new();
        push_short(out, b.format_finite(v).as_bytes());
    } else {
        use std::io::Write as _;
        let _ = write!(out, "{v}");
    }
}

/// Appends `s` (a formatted number: at most 24 bytes) with fixed-size 8-byte copies, which
/// compile to single moves, instead of a library call per number (measured: the call was a
/// tenth of the command's time), straight into the spare capacity (no zero-filling first).
/// Numbers shorter than 8 bytes are copied as they are (measured: splitting them into 4-byte
/// copies was slower).
#[inline]
pub(super) fn push_short(out: &mut Vec<u8>, s: &[u8]) {
    /// Copies the `W` bytes at offset `k` of `src` to offset `k` of `dst`.
    ///
    /// SAFETY (for the caller): `k + W` bytes are readable at `src` and writable at `dst`.
    #[inline(always)]
    unsafe fn chunk<const W: usize>(src: *const u8, dst: *mut u8, k: usize) {
        // SAFETY: guaranteed by the caller.
        unsafe { std::ptr::copy_nonoverlapping(src.add(k), dst.add(k), W) }
    }
    let n = s.len();
    if n > 24 {
        out.extend_from_slice(s);
        return;
    }
    out.reserve(24);
    let at = out.len();
    // SAFETY: `reserve(24)` leaves at least 24 ≥ n writable bytes from `at`. Every copy reads
    // and writes the same offsets inside `0..n` (for 8 ≤ n: 0..8, 8..16 when n > 16, n−8..n;
    // below 8 all n at once), and together they cover `0..n`, so `set_len` exposes only bytes
    // just written.
    unsafe {
        let (src, dst) = (s.as_ptr(), out.as_mut_ptr().add(at));
        if n >= 8 {
            chunk::<8>(src, dst, 0);
            if n > 16 {
                chunk::<8>(src, dst, 8);
            }
            chunk::<8>(src, dst, n - 8);
        } else {
            std::ptr::copy_nonoverlapping(src, dst, n);
        }
        out.set_len(at + n);
    }
}

/// One row, with its line end, in `line` (cleared first).
pub fn format_row(line: &mut Vec<u8>, form: RotationForm, row: &WriteRow<'_>) {
    line.clear();
    append_row(line, form, row);
}

/// Appends `values` as further fields to the row `append_row` just wrote (before its line end):
/// columns a command adds after the pose (accelerations), each as its shortest round-trip
/// decimal.
pub fn extend_row(out: &mut Vec<u8>, values: &[f64]) {
    if values.is_empty() {
        return;
    }
    let ended = out.last() == Some(&b'\n');
    if ended {
        out.pop();
    }
    for &v in values {
        push_num(out, v);
    }
    if ended {
        out.push(b'\n');
    }
}

/// Appends one row, with its line end, to `out` (UTF-8 text).
pub fn append_row(out: &mut Vec<u8>, form: RotationForm, row: &WriteRow<'_>) {
    use std::io::Write as _;
    if let Some(b) = row.body {
        if b.contains([',', '"', '\n', '\r']) || b.trim().len() != b.len() {
            let _ = write!(out, "\"{}\",", b.replace('"', "\"\""));
        } else {
            out.extend_from_slice(b.as_bytes());
            out.push(b',');
        }
    }
    push_float(out, row.t);
    let line = out;
    let d = row.pose.translation.vector;
    match form {
        RotationForm::Quaternion => {
            let q = row.pose.rotation;
            for v in [q.w, q.i, q.j, q.k, d.x, d.y, d.z] {
                push_num(line, v);
            }
        }
        RotationForm::Matrix => {
            let m = row.pose.rotation.to_rotation_matrix();
            for i in 0..3 {
                for j in 0..3 {
                    push_num(line, m[(i, j)]);
                }
            }
            for v in [d.x, d.y, d.z] {
                push_num(line, v);
            }
        }
        RotationForm::Homogeneous => {
            let m = row.pose.to_homogeneous();
            for i in 0..4 {
                for j in 0..4 {
                    push_num(line, m[(i, j)]);
                }
            }
        }
    }
    if let Some((w, v)) = row.velocity {
        for x in [w.x, w.y, w.z, v.x, v.y, v.z] {
            push_num(line, x);
        }
    }
    line.push(b'\n');
}

/// Writes a header and rows.
pub fn write_pose_table<'a, W: Write>(
    w: &mut W,
    parameter: &str,
    form: RotationForm,
    has_body: bool,
    velocities: bool,
    rows: impl IntoIterator<Item = WriteRow<'a>>,
) -> std::io::Result<()> {
    writeln!(w, "{}", header_line(parameter, form, has_body, velocities))?;
    let mut line = Vec::with_capacity(256);
    for r in rows {
        format_row(&mut line, form, &r);
        w.write_all(&line)?;
    }
    Ok(())
}
