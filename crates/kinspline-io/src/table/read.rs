//! Reading a pose table: the rows parsed into poses (on all threads for large tables), each
//! body's parameter checked to be monotonic, rotations checked and normalised within the
//! tolerances below.

use nalgebra::{Isometry3, Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::columns::{detect_delimiter, find_columns, parse_number, text_content, trimmed_header, Columns};
use super::{BodyTrack, PoseTable, ReadError, RotationForm};

/// A quaternion whose norm is within this (relative) of 1 is normalised: tables written with
/// four decimals (0.7071) have norms within ~2e-4 of 1; a norm further off is not rounding but
/// a wrong column, a scaled value or a corrupt row, and is an error.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-3;

/// A rotation matrix whose `‖RᵀR − I‖_F` is within this is replaced by the nearest rotation (SVD
/// polar factor), with a warning that counts them: the same rounding budget as
/// [`QUATERNION_NORM_TOLERANCE`]. Beyond it the matrix is not a rotation and the row is an error.
pub const MATRIX_ORTHONORMAL_TOLERANCE: f64 = 1e-3;

/// The last row of a homogeneous matrix must be `(0, 0, 0, 1)` to within this.
pub const HOMOGENEOUS_ROW_TOLERANCE: f64 = 1e-6;

/// Reading options.
#[derive(Clone, Debug)]
pub struct TableOptions {
    /// Name of the parameter column (default `time`).
    pub parameter: String,
    /// Field delimiter; `None` detects `,`, `;` or tab from the header ([`detect_delimiter`]).
    pub delimiter: Option<u8>,
    /// Numbers written with a decimal comma (`0,5`); `None`: exactly when the delimiter is `;`
    /// (Excel's export in locales with a decimal comma).
    pub decimal_comma: Option<bool>,
    /// A bad row of one body (a bad number, a repeated or non-monotonic parameter, a body
    /// with one row) fails that body only ([`BodyTrack::error`]) instead of the whole table.
    pub per_body_errors: bool,
    /// Keep the text of every other column (not the parameter, `body`, rotation or
    /// translation) with each key ([`BodyTrack::extra`]), e.g. `frame` and `rms`.
    pub keep_other_columns: bool,
}

impl Default for TableOptions {
    fn default() -> Self {
        TableOptions {
            parameter: "time".into(),
            delimiter: None,
            decimal_comma: None,
            per_body_errors: false,
            keep_other_columns: false,
        }
    }
}

/// The nearest rotation to `m` (the orthogonal polar factor, by SVD), if `m` is within
/// tolerance of one; the error says why not.
pub fn nearest_rotation(m: &Matrix3<f64>) -> Result<(Rotation3<f64>, bool), String> {
    let det = m.determinant();
    if det <= 0.0 {
        return Err(format!("rotation matrix has determinant {det:.6} ≤ 0 (a reflection or degenerate)"));
    }
    let dev = (m.transpose() * m - Matrix3::identity()).norm();
    if dev > MATRIX_ORTHONORMAL_TOLERANCE {
        return Err(format!(
            "matrix is not a rotation: ‖RᵀR − I‖ = {dev:.3e} exceeds {MATRIX_ORTHONORMAL_TOLERANCE:e}"
        ));
    }
    let svd = m.svd(true, true);
    let (u, vt) = (svd.u.ok_or("SVD failed")?, svd.v_t.ok_or("SVD failed")?);
    let r = u * vt;
    Ok((Rotation3::from_matrix_unchecked(r), dev > 1e-12))
}

/// Tables smaller than this (bytes) are parsed on one thread: splitting costs more than it
/// saves.
pub(super) const PARALLEL_MIN_BYTES: usize = 1 << 20;

/// Reads a pose table from `bytes` (`file` names it in errors).
///
/// Large tables without quoted fields are split at line ends and parsed on all threads; the
/// pieces are joined in order, and if any piece fails the table is read again on one thread so
/// that the error reported is the first in the file, exactly as a sequential read gives it.
///
/// Each body's parameter must be strictly monotonic: a strictly decreasing body is returned in
/// increasing order with [`BodyTrack::reversed`] set.
pub fn read_pose_table(bytes: &[u8], file: &str, opts: &TableOptions) -> Result<PoseTable, ReadError> {
    let err_at = |row, column, message| ReadError { file: file.to_string(), row, column, message };
    let bytes = text_content(bytes)
        .ok_or_else(|| err_at(None, None, "empty file (expected a header and at least two rows)".into()))?;
    let delimiter = opts.delimiter.unwrap_or_else(|| detect_delimiter(bytes));
    let decimal_comma = opts.decimal_comma.unwrap_or(delimiter == b';');
    let mut rdr = csv::ReaderBuilder::new().has_headers(true).flexible(false).delimiter(delimiter).from_reader(bytes);
    let header = trimmed_header(&mut rdr).map_err(|m| err_at(Some(1), None, m))?;
    let cols =
        find_columns(&header, opts, delimiter, &|c, m| err_at(Some(1), c.map(|i| (i + 1, header[i].clone())), m))?;
    let start = usize::try_from(rdr.position().byte()).unwrap_or(bytes.len()).min(bytes.len());
    let ctx = Context {
        bytes,
        file,
        header: &header,
        cols: &cols,
        parameter: &opts.parameter,
        delimiter,
        decimal_comma,
        per_body_errors: opts.per_body_errors,
    };
    let threads = rayon::current_num_threads();
    let body = &bytes[start..];
    let pieces = if threads > 1 && body.len() >= PARALLEL_MIN_BYTES && !body.contains(&b'"') {
        split_at_lines(bytes, start, threads)
    } else {
        Vec::new()
    };
    let parsed = if pieces.len() > 1 {
        use rayon::prelude::*;
        let parts: Vec<Result<Piece, ReadError>> = pieces.par_iter().map(|r| ctx.parse(r.clone())).collect();
        parts.into_iter().collect::<Result<Vec<Piece>, ReadError>>().ok().and_then(join_pieces)
    } else {
        None
    };
    let piece = match parsed {
        Some(p) => p,
        None => ctx.parse(start..bytes.len())?,
    };
    let mut table = PoseTable {
        parameter: opts.parameter.clone(),
        form: cols.form,
        has_body: cols.body.is_some(),
        bodies: piece.bodies,
        normalised: piece.normalised,
        orthonormalised: piece.orthonormalised,
        delimiter,
        extra_columns: cols.extra.iter().map(|(n, _)| n.clone()).collect(),
    };
    if table.bodies.is_empty() {
        return Err(err_at(None, None, "header only: no data rows (at least two keys are needed)".into()));
    }
    for b in &mut table.bodies {
        if b.error.is_none() && b.times.len() < 2 {
            let whose = b.name.as_deref().map(|n| format!("body '{n}' has")).unwrap_or_else(|| "the table has".into());
            let e =
                err_at(b.rows.first().copied(), None, format!("{whose} only one row; at least two keys are needed"));
            if !opts.per_body_errors {
                return Err(e);
            }
            b.error = Some(e);
        }
        if b.error.is_none() && b.times[1] < b.times[0] {
            b.times.reverse();
            b.poses.reverse();
            b.rows.reverse();
            b.extra.reverse();
            b.reversed = true;
        }
    }
    Ok(table)
}

/// `threads` ranges covering `bytes[start..]`, each ending just after a line end.
fn split_at_lines(bytes: &[u8], start: usize, threads: usize) -> Vec<std::ops::Range<usize>> {
    let mut cuts = vec![start];
    let step = (bytes.len() - start) / threads;
    for k in 1..threads {
        let guess = (start + k * step).max(*cuts.last().unwrap());
        match bytes[guess..].iter().position(|&b| b == b'\n') {
            Some(p) if guess + p + 1 < bytes.len() => cuts.push(guess + p + 1),
            _ => break,
        }
    }
    cuts.push(bytes.len());
    cuts.windows(2).filter(|w| w[1] > w[0]).map(|w| w[0]..w[1]).collect()
}

/// Whether a body's parameter increases (`None` with fewer than two keys).
fn increasing(times: &[f64]) -> Option<bool> {
    (times.len() >= 2).then(|| times[1] > times[0])
}

/// Joins the pieces of a table parsed in parallel, in order: `None` when a body's parameter
/// is not monotonic across a boundary (the sequential read then reports it).
fn join_pieces(pieces: Vec<Piece>) -> Option<Piece> {
    let mut all = Piece::default();
    for p in pieces {
        all.normalised += p.normalised;
        all.orthonormalised += p.orthonormalised;
        for b in p.bodies {
            match all.bodies.iter_mut().find(|a| a.name == b.name) {
                Some(a) => {
                    if a.error.is_some() {
                        continue; // The sequential read skips a failed body's later rows too.
                    }
                    if let (Some(&last), Some(&first)) = (a.times.last(), b.times.first()) {
                        let across = first > last;
                        let agree = |d: Option<bool>| d.map_or(true, |d| d == across);
                        if first == last || !agree(increasing(&a.times)) || !agree(increasing(&b.times)) {
                            return None;
                        }
                    }
                    a.times.extend(b.times);
                    a.poses.extend(b.poses);
                    a.rows.extend(b.rows);
                    a.extra.extend(b.extra);
                    a.error = b.error;
                }
                None => all.bodies.push(b),
            }
        }
    }
    Some(all)
}

/// Rows of a table read from one range of it.
#[derive(Default)]
struct Piece {
    bodies: Vec<BodyTrack>,
    normalised: usize,
    orthonormalised: usize,
}

/// What every piece of a table needs: the whole text (for row numbers), the header and the
/// columns found in it.
struct Context<'a> {
    bytes: &'a [u8],
    file: &'a str,
    header: &'a [String],
    cols: &'a Columns,
    parameter: &'a str,
    delimiter: u8,
    decimal_comma: bool,
    per_body_errors: bool,
}

/// One row read: the key and whether its rotation was normalised / orthonormalised.
struct Key {
    t: f64,
    pose: Isometry3<f64>,
    extra: Vec<String>,
    normalised: bool,
    orthonormalised: bool,
}

impl Context<'_> {
    fn err_at(&self, row: Option<usize>, column: Option<usize>, message: String) -> ReadError {
        ReadError { file: self.file.to_string(), row, column: column.map(|c| (c + 1, self.header[c].clone())), message }
    }

    /// Parses the records in `range` (which starts at a record).
    fn parse(&self, range: std::ops::Range<usize>) -> Result<Piece, ReadError> {
        let bytes = self.bytes;
        // Row numbers from byte offsets (the csv crate's own line count is off with CRLF
        // endings), counted incrementally: records come in order.
        let mut counted = (0usize, 1usize); // (bytes scanned, line number there)
        let mut line_of = |byte: usize| {
            // A record's offset may point at the `\n` ending the previous line (CRLF): skip
            // line ends.
            let mut b = byte;
            while b < bytes.len() && (bytes[b] == b'\n' || bytes[b] == b'\r') {
                b += 1;
            }
            let (from, line) = counted;
            let line = line + bytes[from..b].iter().filter(|&&c| c == b'\n').count();
            counted = (b, line);
            line
        };
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .delimiter(self.delimiter)
            .from_reader(&bytes[range.clone()]);
        let mut piece = Piece::default();
        let mut record = csv::StringRecord::new();
        loop {
            match rdr.read_record(&mut record) {
                Ok(false) => break,
                Ok(true) => {}
                Err(e) => {
                    let row = e.position().map(|p| line_of(range.start + p.byte() as usize));
                    let message = match e.kind() {
                        csv::ErrorKind::Utf8 { .. } => "not valid UTF-8 text".into(),
                        _ => format!("{e}"),
                    };
                    return Err(self.err_at(row, None, message));
                }
            }
            let row = record.position().map(|p| line_of(range.start + p.byte() as usize)).unwrap_or(0);
            let at = record.position().map_or(range.end, |p| range.start + p.byte() as usize);
            let raw_record = &bytes[at.min(range.end)..range.end];
            let raw_record = raw_record.strip_prefix(b"\n").unwrap_or(raw_record); // CRLF: see `line_of`
            let name = self.cols.body.map(|c| body_name(&record, c, raw_record, self.delimiter));
            let idx = match piece.bodies.iter().position(|b| b.name.as_deref() == name) {
                Some(i) => i,
                None => {
                    piece.bodies.push(BodyTrack { name: name.map(str::to_string), ..Default::default() });
                    piece.bodies.len() - 1
                }
            };
            let body = &mut piece.bodies[idx];
            if body.error.is_some() {
                continue; // A failed body's later rows are not read (per-body errors).
            }
            match self.key(&record, row).and_then(|k| self.check_order(body, k.t, row).map(|()| k)) {
                Ok(k) => {
                    piece.normalised += usize::from(k.normalised);
                    piece.orthonormalised += usize::from(k.orthonormalised);
                    body.times.push(k.t);
                    body.poses.push(k.pose);
                    body.rows.push(row);
                    body.extra.push(k.extra);
                }
                Err(e) if self.per_body_errors => body.error = Some(e),
                Err(e) => return Err(e),
            }
        }
        Ok(piece)
    }

    /// The parameter must keep the direction of the body's first two rows, strictly.
    fn check_order(&self, body: &BodyTrack, t: f64, row: usize) -> Result<(), ReadError> {
        let Some(&prev) = body.times.last() else { return Ok(()) };
        let whose = body.name.as_deref().map(|n| format!(" of body '{n}'")).unwrap_or_default();
        let prev_row = body.rows.last().copied().unwrap_or(0);
        let fail = |m: String| Err(self.err_at(Some(row), Some(self.cols.parameter), m));
        if t == prev {
            return fail(format!(
                "{} {t} repeats the previous row's {prev}{whose} (row {prev_row}): values must strictly increase or strictly decrease",
                self.parameter
            ));
        }
        match increasing(&body.times) {
            Some(up) if (t > prev) != up => fail(format!(
                "{} {t} is {} than the previous row's {prev}{whose} (row {prev_row}), but the values {} from row {}: the parameter must be monotonic (strictly increasing or strictly decreasing)",
                self.parameter,
                if up { "smaller" } else { "larger" },
                if up { "increase" } else { "decrease" },
                body.rows[0]
            )),
            _ => Ok(()),
        }
    }

    /// One row's key: parameter, pose and the extra columns' text.
    fn key(&self, record: &csv::StringRecord, row: usize) -> Result<Key, ReadError> {
        let (header, cols) = (self.header, self.cols);
        if record.len() != header.len() {
            let message = format!("row has {} fields but the header has {}", record.len(), header.len());
            return Err(self.err_at(Some(row), None, message));
        }
        let num = |c: usize| -> Result<f64, ReadError> {
            let s = record.get(c).unwrap_or("").trim();
            let fail = |message: String| self.err_at(Some(row), Some(c), message);
            if s.is_empty() {
                return Err(fail("missing value".into()));
            }
            let v = parse_number(s, self.decimal_comma).ok_or_else(|| fail(format!("'{s}' is not a number")))?;
            if !v.is_finite() {
                return Err(fail(format!("'{s}' is not a finite number")));
            }
            if v.abs() > kinspline::MAX_MAGNITUDE {
                return Err(fail(format!(
                    "'{s}' is too large (limit {:e}: its square must be finite)",
                    kinspline::MAX_MAGNITUDE
                )));
            }
            Ok(v)
        };
        let t = num(cols.parameter)?;
        let mut r = [0.0; 16];
        for (k, &c) in cols.rotation.iter().enumerate() {
            r[k] = num(c)?;
        }
        let (mut normalised, mut orthonormalised) = (false, false);
        let rot_err = |m: String| self.err_at(Some(row), Some(cols.rotation[0]), m);
        let (rotation, translation) = match cols.form {
            RotationForm::Quaternion => {
                let q = Quaternion::new(r[0], r[1], r[2], r[3]);
                let n = q.norm();
                if n == 0.0 {
                    return Err(rot_err("zero quaternion".into()));
                }
                if (n - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
                    return Err(rot_err(format!(
                        "quaternion norm {n:.6} is not 1 (tolerance {QUATERNION_NORM_TOLERANCE:e})"
                    )));
                }
                normalised = (n - 1.0).abs() > 1e-12;
                (UnitQuaternion::new_normalize(q), None)
            }
            RotationForm::Matrix | RotationForm::Homogeneous => {
                let stride = if cols.form == RotationForm::Matrix { 3 } else { 4 };
                let m = Matrix3::from_fn(|i, j| r[i * stride + j]);
                let (rot, fixed) = nearest_rotation(&m).map_err(rot_err)?;
                orthonormalised = fixed;
                let d = if stride == 4 {
                    let last = [r[12], r[13], r[14], r[15]];
                    if (last[0].abs() + last[1].abs() + last[2].abs() + (last[3] - 1.0).abs())
                        > HOMOGENEOUS_ROW_TOLERANCE
                    {
                        return Err(self.err_at(
                            Some(row),
                            Some(cols.rotation[12]),
                            "the last row of a homogeneous matrix must be 0,0,0,1".into(),
                        ));
                    }
                    Some(Vector3::new(r[3], r[7], r[11]))
                } else {
                    None
                };
                (UnitQuaternion::from_rotation_matrix(&rot), d)
            }
        };
        let d = match translation {
            Some(d) => d,
            None => Vector3::new(num(cols.translation[0])?, num(cols.translation[1])?, num(cols.translation[2])?),
        };
        let extra = cols.extra.iter().map(|&(_, c)| record.get(c).unwrap_or("").trim().to_string()).collect();
        Ok(Key { t, pose: Isometry3::from_parts(Translation3::from(d), rotation), extra, normalised, orthonormalised })
    }
}

/// The body name in field `col`: trimmed, unless the field was quoted, whose spaces are the
/// name's own (`"a "` and `"a"` are two bodies; `a ` and `a` one).
fn body_name<'r>(record: &'r csv::StringRecord, col: usize, raw_record: &[u8], delimiter: u8) -> &'r str {
    let value = record.get(col).unwrap_or("");
    if value.trim().len() == value.len() || field_opens_with_quote(raw_record, col, delimiter) {
        value
    } else {
        value.trim()
    }
}

/// Whether field `col` of the record whose raw text starts `raw` opens with a quote: the csv
/// crate's rule, under which a quote makes a field quoted only as the field's first byte.
fn field_opens_with_quote(raw: &[u8], col: usize, delimiter: u8) -> bool {
    let (mut field, mut at_start, mut quoted, mut i) = (0, true, false, 0);
    while let Some(&b) = raw.get(i) {
        i += 1;
        if at_start {
            if field == col {
                return b == b'"';
            }
            at_start = false;
            if b == b'"' {
                quoted = true;
                continue;
            }
        }
        if quoted {
            if b == b'"' && raw.get(i) == Some(&b'"') {
                i += 1; // an escaped quote inside the field
            } else if b == b'"' {
                quoted = false;
            }
        } else if b == delimiter {
            (field, at_start) = (field + 1, true);
        } else if b == b'\n' || b == b'\r' {
            return false;
        }
    }
    false
}
