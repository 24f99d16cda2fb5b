//! The header of a pose table: its delimiter, where each column is, and single columns read by
//! name (the query files of `kinspline interpolate --at`).

use super::read::TableOptions;
use super::{ReadError, RotationForm};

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

/// Where each column of a table is.
pub(super) struct Columns {
    pub parameter: usize,
    pub body: Option<usize>,
    pub form: RotationForm,
    pub rotation: Vec<usize>,
    pub translation: Vec<usize>,
    /// The extra columns found: (name, index).
    pub extra: Vec<(String, usize)>,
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

pub(super) fn find_columns(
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

/// The bytes without a UTF-8 byte-order mark; `None` when nothing but white space is left.
pub(super) fn text_content(bytes: &[u8]) -> Option<&[u8]> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    (!bytes.iter().all(|b| b.is_ascii_whitespace())).then_some(bytes)
}

/// The header's column names, trimmed.
pub(super) fn trimmed_header(rdr: &mut csv::Reader<&[u8]>) -> Result<Vec<String>, String> {
    Ok(rdr
        .headers()
        .map_err(|e| format!("cannot read the header: {e}"))?
        .iter()
        .map(|h| h.trim().to_string())
        .collect())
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

/// `s` as a number, with a decimal comma read as a point when `decimal_comma`.
pub(super) fn parse_number(s: &str, decimal_comma: bool) -> Option<f64> {
    if decimal_comma && s.contains(',') {
        s.replace(',', ".").parse().ok()
    } else {
        s.parse().ok()
    }
}
