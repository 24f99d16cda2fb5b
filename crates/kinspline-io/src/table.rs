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

use std::fmt;
use std::io::Write;

use nalgebra::{Isometry3, Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};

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

/// The delimiters recognised in a header, in order of preference on a tie.
pub const DELIMITERS: [u8; 3] = [b',', b';', b'\t'];

/// The field delimiter of a table: whichever of `,` `;` and tab occurs most often in its first
/// line outside quotes (a comma on a tie or when none occurs: a one-column table).
pub fn detect_delimiter(bytes: &[u8]) -> u8 {
    let line = bytes.split(|&b| b == b'\n').next().unwrap_or(&[]);
    let mut counts = [0usize; 3];
    let mut quoted = false;
    for &b in line {
        if b == b'"' {
            quoted = !quoted;
        } else if !quoted {
            if let Some(k) = DELIMITERS.iter().position(|&d| d == b) {
                counts[k] += 1;
            }
        }
    }
    let best = (0..3).rev().max_by_key(|&k| counts[k]).unwrap_or(0);
    if counts[best] == 0 {
        b','
    } else {
        DELIMITERS[best]
    }
}

/// How a delimiter is named in messages.
fn delimiter_name(d: u8) -> String {
    match d {
        b'\t' => "tab".into(),
        d => format!("'{}'", d as char),
    }
}

/// `s` as a number, with a decimal comma read as a point when `decimal_comma`.
fn parse_number(s: &str, decimal_comma: bool) -> Option<f64> {
    if decimal_comma && s.contains(',') {
        s.replace(',', ".").parse().ok()
    } else {
        s.parse().ok()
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

struct Columns {
    parameter: usize,
    body: Option<usize>,
    form: RotationForm,
    rotation: Vec<usize>,
    translation: Vec<usize>,
    /// The extra columns found: (name, index).
    extra: Vec<(String, usize)>,
}

/// What a header split with `delimiter` into one column looks like when that was not the
/// delimiter: said in the missing-column message.
fn delimiter_hint(header: &[String], delimiter: u8) -> String {
    if header.len() != 1 {
        return String::new();
    }
    format!(
        "; the header is one column split at {}: is the delimiter another? ({} are detected; give --delimiter)",
        delimiter_name(delimiter),
        DELIMITERS.map(delimiter_name).join(", ")
    )
}

fn find_columns(
    header: &[String],
    opts: &TableOptions,
    delimiter: u8,
    err: &dyn Fn(Option<usize>, String) -> ReadError,
) -> Result<Columns, ReadError> {
    for (i, h) in header.iter().enumerate() {
        if let Some(j) = header[..i].iter().position(|g| g == h) {
            return Err(err(Some(i), format!("duplicated column (also column {})", j + 1)));
        }
    }
    let find = |name: &str| header.iter().position(|h| h == name);
    let parameter = find(&opts.parameter).ok_or_else(|| {
        err(
            None,
            format!(
                "missing column '{}' (the parameter; columns are: {}){}",
                opts.parameter,
                header.join(","),
                delimiter_hint(header, delimiter)
            ),
        )
    })?;
    let candidates = [RotationForm::Quaternion, RotationForm::Matrix, RotationForm::Homogeneous];
    let rotation_names = |f: RotationForm| -> Vec<String> {
        let mut c = f.columns();
        if f != RotationForm::Homogeneous {
            c.truncate(c.len() - 3);
        }
        c
    };
    let complete = candidates.iter().copied().find(|&f| rotation_names(f).iter().all(|n| find(n).is_some()));
    let form = match complete {
        Some(f) => f,
        None => {
            // Name what is missing of the most complete form.
            let best = candidates
                .iter()
                .copied()
                .max_by_key(|&f| rotation_names(f).iter().filter(|n| find(n).is_some()).count())
                .unwrap();
            let present = rotation_names(best).iter().filter(|n| find(n).is_some()).count();
            if present == 0 {
                return Err(err(None, "no rotation columns: need qw,qx,qy,qz or r11..r33 or m11..m44".into()));
            }
            let missing: Vec<String> = rotation_names(best).into_iter().filter(|n| find(n).is_none()).collect();
            return Err(err(None, format!("missing column(s) {}", missing.join(","))));
        }
    };
    let rotation: Vec<usize> = rotation_names(form).iter().map(|n| find(n).unwrap()).collect();
    let translation: Vec<usize> = if form == RotationForm::Homogeneous {
        Vec::new()
    } else {
        let t: Vec<Option<usize>> = ["x", "y", "z"].iter().map(|n| find(n)).collect();
        if let Some(k) = t.iter().position(Option::is_none) {
            return Err(err(None, format!("missing column '{}' (translation x,y,z)", ["x", "y", "z"][k])));
        }
        t.into_iter().map(Option::unwrap).collect()
    };
    let body = find("body");
    let used: Vec<usize> = [parameter]
        .into_iter()
        .chain(body)
        .chain(rotation.iter().copied())
        .chain(translation.iter().copied())
        .collect();
    let extra = if opts.keep_other_columns {
        (0..header.len()).filter(|i| !used.contains(i)).map(|i| (header[i].clone(), i)).collect()
    } else {
        Vec::new()
    };
    Ok(Columns { parameter, body, form, rotation, translation, extra })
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

/// The bytes without a UTF-8 byte-order mark; `None` when nothing but white space is left.
fn text_content(bytes: &[u8]) -> Option<&[u8]> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    (!bytes.iter().all(|b| b.is_ascii_whitespace())).then_some(bytes)
}

/// The header's column names, trimmed.
fn trimmed_header(rdr: &mut csv::Reader<&[u8]>) -> Result<Vec<String>, String> {
    Ok(rdr
        .headers()
        .map_err(|e| format!("cannot read the header: {e}"))?
        .iter()
        .map(|h| h.trim().to_string())
        .collect())
}

/// Tables smaller than this (bytes) are parsed on one thread: splitting costs more than it
/// saves.
const PARALLEL_MIN_BYTES: usize = 1 << 20;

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
fn push_float(out: &mut Vec<u8>, v: f64) {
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
fn push_short(out: &mut Vec<u8>, s: &[u8]) {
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

/// Reads one numeric column (by name) of a CSV file: the query parameters of
/// `kinspline interpolate --at`. Returns the values with their rows.
pub fn read_column(bytes: &[u8], file: &str, column: &str) -> Result<Vec<(f64, usize)>, ReadError> {
    let err_at = |row, column, message| ReadError { file: file.to_string(), row, column, message };
    let bytes = text_content(bytes)
        .ok_or_else(|| err_at(None, None, format!("empty file (expected a header with a '{column}' column)")))?;
    let delimiter = detect_delimiter(bytes);
    let mut rdr = csv::ReaderBuilder::new().has_headers(true).flexible(true).delimiter(delimiter).from_reader(bytes);
    let header = trimmed_header(&mut rdr).map_err(|m| err_at(Some(1), None, m))?;
    let c = header.iter().position(|h| h == column).ok_or_else(|| {
        err_at(Some(1), None, format!("missing column '{column}' (columns are: {})", header.join(",")))
    })?;
    let mut out = Vec::new();
    let mut record = csv::StringRecord::new();
    let mut row = 1;
    // Rows as in a text editor: each record's line from its byte offset (blank lines count).
    let mut counted = (0usize, 1usize); // (bytes scanned, line number there)
    let mut line_at = |mut b: usize| {
        // An offset may point at the line end before the record: skip line ends.
        while b < bytes.len() && matches!(bytes[b], b'\n' | b'\r') {
            b += 1;
        }
        let (from, line) = counted;
        let line = line + bytes[from..b.max(from)].iter().filter(|&&c| c == b'\n').count();
        counted = (b.max(from), line);
        line
    };
    loop {
        match rdr.read_record(&mut record) {
            Ok(false) => break,
            Ok(true) => row = record.position().map_or(row + 1, |p| line_at(p.byte() as usize)),
            Err(e) => return Err(err_at(Some(row + 1), None, format!("{e}"))),
        }
        let cell = || err_at(Some(row), Some((c + 1, column.to_string())), String::new());
        let s = record.get(c).unwrap_or("").trim();
        let v: f64 = parse_number(s, delimiter == b';').ok_or_else(|| ReadError {
            message: if s.is_empty() { "missing value".into() } else { format!("'{s}' is not a number") },
            ..cell()
        })?;
        if v.is_nan() {
            return Err(ReadError { message: "NaN query".into(), ..cell() });
        }
        out.push((v, row));
    }
    Ok(out)
}

/// The text of one column (by name) of a CSV file, one entry per record in the order
/// [`read_column`] reads them; `None` when the file has no such column. Used for the optional
/// `body` column of a query file.
pub fn read_text_column(bytes: &[u8], column: &str) -> Option<Vec<String>> {
    let bytes = text_content(bytes)?;
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .delimiter(detect_delimiter(bytes))
        .from_reader(bytes);
    let header = trimmed_header(&mut rdr).ok()?;
    let c = header.iter().position(|h| h == column)?;
    let mut out = Vec::new();
    for record in rdr.records() {
        out.push(record.ok()?.get(c).unwrap_or("").trim().to_string());
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(s: &str) -> Result<PoseTable, ReadError> {
        read_pose_table(s.as_bytes(), "t.csv", &TableOptions::default())
    }

    /// The error of a reading expected to fail (without printing a large table if it did not).
    fn failure(r: Result<PoseTable, ReadError>) -> ReadError {
        match r {
            Err(e) => e,
            Ok(_) => panic!("the table was read without an error"),
        }
    }

    /// A table large enough to be split (two bodies interleaved, CRLF line ends).
    fn large_table(rows: usize) -> String {
        let mut s = String::from("time,body,qw,qx,qy,qz,x,y,z\r\n");
        for i in 0..rows {
            let (h, body) = (0.001 * (i / 2) as f64, if i % 2 == 0 { "a" } else { "b" });
            let (c, sn) = (h.cos(), h.sin());
            s.push_str(&format!("{},{body},{c},{sn},0,0,{},{},{}\r\n", i / 2, 10.0 * h, -h, 1e3 * h));
        }
        s
    }

    #[test]
    fn parallel_reading_equals_the_sequential_reading() {
        let text = large_table(40_000);
        assert!(text.len() > 2 * PARALLEL_MIN_BYTES);
        let pool = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap();
        let parallel = pool.install(|| read(&text)).unwrap();
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let sequential = one.install(|| read(&text)).unwrap();
        assert_eq!(parallel.bodies.len(), 2);
        for (p, q) in parallel.bodies.iter().zip(&sequential.bodies) {
            assert_eq!((&p.name, &p.times, &p.poses, &p.rows), (&q.name, &q.times, &q.poses, &q.rows));
        }
        assert_eq!(parallel.bodies[1].rows[19_999], 40_001);
        // An error in the last third is reported as the sequential reading reports it.
        let bad = text.replacen("\n15000,a,", "\n15000,a,x", 1);
        let e = failure(pool.install(|| read(&bad)));
        assert_eq!(e, failure(one.install(|| read(&bad))));
        assert_eq!((e.row, e.column.as_ref().map(|c| c.0)), (Some(30_002), Some(3)), "{e}");
        // A body whose parameter turns back across a piece boundary: 'c' at 5 and 6 in the
        // first rows, at 1 in the last.
        let back = text.replacen("\r\n", "\r\n5,c,1,0,0,0,0,0,0\r\n6,c,1,0,0,0,0,0,0\r\n", 1) + "1,c,1,0,0,0,0,0,0\r\n";
        let e = failure(pool.install(|| read(&back)));
        assert_eq!(e, failure(one.install(|| read(&back))));
        assert_eq!(e.row, Some(40_004), "{e}");
        // Decreasing throughout is a body like any other, read in parallel as in sequence.
        let down = text.replacen("\r\n", "\r\n6,c,1,0,0,0,0,0,0\r\n", 1) + "1,c,1,0,0,0,0,0,0\r\n";
        let (p, q) = (pool.install(|| read(&down)).unwrap(), one.install(|| read(&down)).unwrap());
        let c = |t: &PoseTable| t.bodies.iter().find(|b| b.name.as_deref() == Some("c")).cloned().unwrap();
        assert_eq!((c(&p).times, c(&p).rows, c(&p).reversed), (vec![1.0, 6.0], vec![40_003, 2], true));
        assert_eq!((c(&q).times, c(&q).rows), (c(&p).times, c(&p).rows));
    }

    #[test]
    fn delimiters_are_detected_and_decimal_commas_read() {
        assert_eq!(detect_delimiter(b"time;qw;qx\n0,5;1;0\n"), b';');
        assert_eq!(detect_delimiter(b"time\tqw\tqx\n"), b'\t');
        assert_eq!(detect_delimiter(b"\"a;b\",time,qw\n"), b',');
        assert_eq!(detect_delimiter(b"time\n"), b',');
        let t = read("time;qw;qx;qy;qz;x;y;z\n0;1;0;0;0;0,5;0;0\n1,5;1;0;0;0;1;0;0\n").unwrap();
        assert_eq!(t.delimiter, b';');
        assert_eq!(t.bodies[0].times, vec![0.0, 1.5]);
        assert_eq!(t.bodies[0].poses[0].translation.vector.x, 0.5);
    }

    #[test]
    fn per_body_errors_fail_one_body_and_keep_the_others() {
        let text = "body,time,qw,qx,qy,qz,x,y,z\na,0,1,0,0,0,0,0,0\nb,0,1,0,0,0,0,0,0\na,1,1,0,0,0,0,0,0\nb,0,1,0,0,0,0,0,0\nc,0,1,0,0,0,0,0,0\nb,2,1,0,0,0,x,0,0\n";
        assert_eq!(failure(read(text)).row, Some(5));
        let opts = TableOptions { per_body_errors: true, ..TableOptions::default() };
        let t = read_pose_table(text.as_bytes(), "t.csv", &opts).unwrap();
        let error = |n: &str| t.bodies.iter().find(|b| b.name.as_deref() == Some(n)).unwrap().error.clone();
        assert_eq!(error("a"), None);
        assert_eq!(error("b").unwrap().row, Some(5), "the first error of b, not the later bad number");
        assert!(error("c").unwrap().message.contains("only one row"));
    }

    #[test]
    fn short_copies_write_every_length() {
        for n in 0..=30 {
            let s: Vec<u8> = (0..n).map(|k| b'a' + (k % 26) as u8).collect();
            let mut out = b"x,".to_vec();
            push_short(&mut out, &s);
            assert_eq!(&out[2..], &s[..], "length {n}");
        }
    }

    #[test]
    fn reads_quaternions_in_any_column_order_with_bom_and_crlf() {
        let t =
            read("\u{feff}x,qw,time,y,qx,z,qy,qz,note\r\n1,1,0,2,0,3,0,0,a\r\n1,0.7071068,1,2,0.7071068,3,0,0,b\r\n")
                .unwrap();
        assert_eq!(t.form, RotationForm::Quaternion);
        let b = &t.bodies[0];
        assert_eq!(b.times, vec![0.0, 1.0]);
        assert_eq!(b.rows, vec![2, 3]);
        assert!((b.poses[1].rotation.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
        assert_eq!(b.poses[0].translation.vector, Vector3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn errors_name_row_and_column() {
        let e = read("time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,1,0,abc,0,0,0,0\n").unwrap_err();
        assert_eq!((e.row, e.column.clone()), (Some(3), Some((4, "qy".into()))));
        assert_eq!(e.to_string(), "t.csv:3:4: column 'qy': 'abc' is not a number");
        let e = read("time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n0,1,0,0,0,0,0,0\n").unwrap_err();
        assert!(e.to_string().starts_with("t.csv:3:1: column 'time': time 0 repeats"), "{e}");
        let e = read("time,qw,qx,qy\n0,1,0,0\n").unwrap_err();
        assert!(e.to_string().contains("missing column(s) qz"), "{e}");
    }

    #[test]
    fn matrices_are_orthonormalised_within_tolerance_and_reflections_refused() {
        let ok = "time,r11,r12,r13,r21,r22,r23,r31,r32,r33,x,y,z\n0,1,0,0,0,1,0,0,0,1,0,0,0\n1,1.0001,0,0,0,1,0,0,0,1,0,0,0\n";
        let t = read(ok).unwrap();
        assert_eq!(t.orthonormalised, 1);
        let bad =
            "time,r11,r12,r13,r21,r22,r23,r31,r32,r33,x,y,z\n0,1,0,0,0,1,0,0,0,1,0,0,0\n1,-1,0,0,0,1,0,0,0,1,0,0,0\n";
        let e = read(bad).unwrap_err();
        assert!(e.to_string().contains("determinant"), "{e}");
        assert_eq!(e.row, Some(3));
    }

    /// `push_float` appends exactly Żmij's text (every length, after any prefix), which reads
    /// back to the same number.
    fn check_appended(v: f64, prefix: usize) {
        let mut out = vec![b'x'; prefix];
        push_float(&mut out, v);
        let want = if v.is_finite() { zmij::Buffer::new().format_finite(v).to_string() } else { format!("{v}") };
        assert!(out[..prefix].iter().all(|&b| b == b'x'), "{v}: prefix kept");
        assert_eq!(std::str::from_utf8(&out[prefix..]).unwrap(), want, "{v}");
        if v.is_finite() {
            assert_eq!(want.parse::<f64>().unwrap(), v);
        }
    }

    #[test]
    fn numbers_of_every_length_are_appended_exactly() {
        let values = [0.0, -0.0, 1.0, 0.5, -2.5, 12.345, 0.001, 1e-7, 123456.0, 0.1, 1.0 / 3.0, -1e300, 5e-324];
        for (k, v) in values.into_iter().chain([f64::NAN, f64::INFINITY]).enumerate() {
            for prefix in [0, 1, 7, 8, 23, 24 + k] {
                check_appended(v, prefix);
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn any_number_is_appended_exactly(bits in proptest::prelude::any::<u64>(), prefix in 0usize..40) {
            check_appended(f64::from_bits(bits), prefix);
        }
    }

    #[test]
    fn round_trip_precision() {
        let pose = Isometry3::new(Vector3::new(0.1, 1.0 / 3.0, -2e-17), Vector3::new(0.3, -0.2, 0.1));
        let mut buf = Vec::new();
        let rows = [
            WriteRow { body: Some("cap,itate"), t: 0.1 + 0.2, pose: &pose, velocity: None },
            WriteRow { body: Some("cap,itate"), t: 1.0, pose: &pose, velocity: None },
        ];
        write_pose_table(&mut buf, "time", RotationForm::Quaternion, true, false, rows).unwrap();
        let t = read(std::str::from_utf8(&buf).unwrap()).unwrap();
        assert_eq!(t.bodies[0].name.as_deref(), Some("cap,itate"));
        assert_eq!(t.bodies[0].times[0], 0.1 + 0.2);
        assert_eq!(t.bodies[0].poses[0].translation.vector, pose.translation.vector);
        assert!((t.bodies[0].poses[0].rotation.coords - pose.rotation.coords).norm() < 1e-16);
    }
}
