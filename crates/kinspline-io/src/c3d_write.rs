//! Writing C3D files, by the same rules the reader ([`crate::c3d`]) applies.
//!
//! Two ways in:
//!
//! * [`write_new_c3d`] writes a file from scratch (Intel processor, float or scaled-integer
//!   storage, no analog data): a header, a POINT group and, past 65 535 frames, a TRIAL group,
//!   then the point data. It is what the tests and the demo data use.
//! * [`replace_points`] rewrites chosen samples of an *existing* file: the output is the input,
//!   byte for byte (header, parameter section, analog data, events, every other point), except
//!   the samples given, which are encoded in the input's own processor format and storage
//!   (float or scaled integer). This is the writer for commands that change some samples (gap
//!   filling) and must keep everything else.
//!
//! Frame count (C3D User Guide; c3d.org, "Writing the C3D frame count"): up to 65 534 frames,
//! header frame range `1..n` and `POINT:FRAMES = n`; from 65 535 frames on, the header range
//! `1..65535`, `POINT:FRAMES = 65535` (the 16-bit words cannot hold more) and
//! `TRIAL:ACTUAL_START_FIELD` / `ACTUAL_END_FIELD` with the first and last frame as two 16-bit
//! words each (low word first), as Vicon writes them; the reader takes the count from there.

use crate::c3d::{encode_f32, C3d, C3dError, Processor};

/// How point coordinates are stored.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Storage {
    /// 32-bit floats (`POINT:SCALE` negative; its magnitude scales the residual).
    Float {
        /// The magnitude of `POINT:SCALE` (the residual's unit).
        scale: f32,
    },
    /// 16-bit integers times `scale` (`POINT:SCALE` positive).
    Integer {
        /// Length per integer step (e.g. 0.1 mm).
        scale: f32,
    },
}

/// A new C3D file's description (see [`write_new_c3d`]).
#[derive(Clone, Debug)]
pub struct NewC3d<'a> {
    /// Point labels (any number: they continue in `LABELS2`, `LABELS3`, … past 255).
    pub labels: &'a [&'a str],
    /// Point descriptions (none, or one per label; continued like the labels).
    pub descriptions: &'a [&'a str],
    /// Point rate (Hz).
    pub rate: f32,
    /// `POINT:UNITS`.
    pub units: &'a str,
    /// Float or integer storage.
    pub storage: Storage,
}

impl<'a> NewC3d<'a> {
    /// Float storage (residual unit 1), no descriptions.
    pub fn float(labels: &'a [&'a str], rate: f32, units: &'a str) -> Self {
        NewC3d { labels, descriptions: &[], rate, units, storage: Storage::Float { scale: 1.0 } }
    }
}

/// The most entries one dimension of a parameter can hold (a dimension is one byte).
const MAX_DIMENSION: usize = 255;

/// The largest frame count the header and `POINT:FRAMES` hold as such; from it on the count is
/// in the TRIAL group.
const SIXTEEN_BIT_FRAMES: usize = 65_535;

/// One sample to write: point `point` of frame `frame` (0-based), `None` for an invalid sample
/// (residual word −1, coordinates 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointSample {
    /// Frame index (0-based).
    pub frame: usize,
    /// Point index (0-based).
    pub point: usize,
    /// Coordinates (file units), or `None` for invalid.
    pub value: Option<[f64; 3]>,
    /// Residual (file units, ≥ 0) for a valid sample; stored in the residual word's low byte as
    /// a multiple of the scale, so it is rounded to that and capped at 255 steps.
    pub residual: f64,
}

/// Parameter records of one group, appended in order (Intel byte order).
struct ParamWriter {
    bytes: Vec<u8>,
    group: i8,
}

impl ParamWriter {
    fn new() -> Self {
        // Parameter section header: first parameter block 1 (unused), key 0x50, block count
        // (patched at the end), processor type 84 (Intel).
        ParamWriter { bytes: vec![1, 0x50, 0, 84], group: 0 }
    }

    fn group(&mut self, name: &str) {
        self.group += 1;
        self.bytes.push(name.len() as u8);
        self.bytes.push((-self.group) as u8);
        self.bytes.extend_from_slice(name.as_bytes());
        self.bytes.extend_from_slice(&3i16.to_le_bytes()); // offset: itself (2) + description length (1)
        self.bytes.push(0);
    }

    fn param(&mut self, name: &str, kind: i8, dims: &[usize], data: &[u8]) {
        self.bytes.push(name.len() as u8);
        self.bytes.push(self.group as u8);
        self.bytes.extend_from_slice(name.as_bytes());
        let offset = 2 + 1 + 1 + dims.len() + data.len() + 1;
        self.bytes.extend_from_slice(&(offset as i16).to_le_bytes());
        self.bytes.push(kind as u8);
        self.bytes.push(dims.len() as u8);
        self.bytes.extend(dims.iter().map(|&d| d as u8));
        self.bytes.extend_from_slice(data);
        self.bytes.push(0); // description length
    }

    fn i16(&mut self, name: &str, v: u16) {
        self.param(name, 2, &[], &v.to_le_bytes());
    }

    fn f32(&mut self, name: &str, v: f32) {
        self.param(name, 4, &[], &v.to_le_bytes());
    }

    fn text(&mut self, name: &str, s: &str) {
        self.param(name, -1, &[s.len()], s.as_bytes());
    }

    /// `LABELS`, `LABELS2`, … with up to 255 entries each, padded with spaces to a common width.
    fn strings(&mut self, base: &str, items: &[&str]) {
        let width = items.iter().map(|l| l.len()).max().unwrap_or(1).max(1);
        if items.is_empty() {
            self.param(base, -1, &[width, 0], &[]);
        }
        for (k, chunk) in items.chunks(MAX_DIMENSION).enumerate() {
            let name = if k == 0 { base.to_string() } else { format!("{base}{}", k + 1) };
            let mut data = Vec::with_capacity(width * chunk.len());
            for l in chunk {
                let start = data.len();
                data.extend_from_slice(l.as_bytes());
                data.resize(start + width, b' ');
            }
            self.param(&name, -1, &[width, chunk.len()], &data);
        }
    }

    /// Ends the section (a zero name length) and pads it to whole blocks; returns it with its
    /// block count.
    fn finish(mut self) -> (Vec<u8>, usize) {
        self.bytes.extend_from_slice(&[0, 0]);
        let blocks = self.bytes.len().div_ceil(512);
        self.bytes[2] = blocks as u8;
        self.bytes.resize(blocks * 512, 0);
        (self.bytes, blocks)
    }
}

/// Two 16-bit words, low first: a TRIAL frame number.
fn trial_words(frame: usize) -> Vec<u8> {
    let mut v = ((frame & 0xffff) as u16).to_le_bytes().to_vec();
    v.extend_from_slice(&((frame >> 16) as u16).to_le_bytes());
    v
}

/// The parameter section of a new file whose point data starts at block `data_start`.
fn new_parameters(spec: &NewC3d, frames: usize, data_start: usize) -> ParamWriter {
    let mut p = ParamWriter::new();
    p.group("POINT");
    p.i16("USED", spec.labels.len() as u16);
    p.f32("RATE", spec.rate);
    p.f32("SCALE", scale_word(spec.storage));
    p.text("UNITS", spec.units);
    p.strings("LABELS", spec.labels);
    if spec.descriptions.is_empty() {
        p.param("DESCRIPTIONS", -1, &[32, 0], &[]); // empty, as in Vicon.c3d
    } else {
        p.strings("DESCRIPTIONS", spec.descriptions);
    }
    p.i16("FRAMES", frames.min(SIXTEEN_BIT_FRAMES) as u16);
    p.i16("DATA_START", data_start as u16);
    if frames >= SIXTEEN_BIT_FRAMES {
        p.group("TRIAL");
        p.param("ACTUAL_START_FIELD", 2, &[2], &trial_words(1));
        p.param("ACTUAL_END_FIELD", 2, &[2], &trial_words(frames));
    }
    p
}

fn scale_word(s: Storage) -> f32 {
    match s {
        Storage::Float { scale } => -scale.abs(),
        Storage::Integer { scale } => scale.abs(),
    }
}

fn header(spec: &NewC3d, frames: usize, data_start: usize) -> Vec<u8> {
    let mut h = vec![0u8; 512];
    h[0] = 2;
    h[1] = 0x50;
    h[2..4].copy_from_slice(&(spec.labels.len() as u16).to_le_bytes());
    h[6..8].copy_from_slice(&1u16.to_le_bytes());
    h[8..10].copy_from_slice(&(frames.min(SIXTEEN_BIT_FRAMES) as u16).to_le_bytes());
    h[12..16].copy_from_slice(&scale_word(spec.storage).to_le_bytes());
    h[16..18].copy_from_slice(&(data_start as u16).to_le_bytes());
    h[20..24].copy_from_slice(&spec.rate.to_le_bytes());
    h
}

/// Writes a new C3D file: `points[f][p]`, `None` for a missing sample (residual word −1,
/// coordinates 0). Valid samples get residual 0. Errors: a coordinate an integer file cannot
/// hold (`|x| / scale` beyond 32 767), a frame whose point count differs from the labels, more
/// than 65 535 labels.
pub fn write_new_c3d(spec: &NewC3d, points: &[Vec<Option<[f32; 3]>>]) -> Result<Vec<u8>, C3dError> {
    let err = |message: String| C3dError { file: "(new C3D file)".into(), message };
    let n = spec.labels.len();
    if n > u16::MAX as usize {
        return Err(err(format!("{n} points: a C3D file holds at most {}", u16::MAX)));
    }
    if !spec.descriptions.is_empty() && spec.descriptions.len() != n {
        return Err(err(format!("{} descriptions for {n} labels", spec.descriptions.len())));
    }
    if let Some(l) = spec.labels.iter().chain(spec.descriptions).find(|l| l.len() > MAX_DIMENSION) {
        return Err(err(format!("'{l}' is longer than {MAX_DIMENSION} bytes")));
    }
    let frames = points.len();
    // The section's size does not depend on DATA_START's value: measure it with a placeholder.
    let blocks = new_parameters(spec, frames, 0).finish().1;
    let data_start = 2 + blocks;
    let (params, _) = new_parameters(spec, frames, data_start).finish();
    let mut out = header(spec, frames, data_start);
    out.extend(params);
    let word = match spec.storage {
        Storage::Float { .. } => 4,
        Storage::Integer { .. } => 2,
    };
    out.reserve(frames * n * 4 * word);
    for (f, frame) in points.iter().enumerate() {
        if frame.len() != n {
            return Err(err(format!("frame {f} has {} points but there are {n} labels", frame.len())));
        }
        for (p, s) in frame.iter().enumerate() {
            let value = s.map(|v| v.map(f64::from));
            let at = out.len();
            out.resize(at + 4 * word, 0);
            encode_sample(&mut out[at..], Processor::Intel, spec.storage, value, 0.0)
                .map_err(|m| err(format!("frame {f}, point {p}: {m}")))?;
        }
    }
    out.resize(out.len().div_ceil(512) * 512, 0);
    Ok(out)
}

/// Writes a minimal float C3D file (Intel, no analog, residual scale 1): [`write_new_c3d`]
/// with [`Storage::Float`]. `points[f][p]`, `None` for a missing sample.
pub fn write_c3d(labels: &[&str], rate: f32, units: &str, points: &[Vec<Option<[f32; 3]>>]) -> Vec<u8> {
    let spec = NewC3d::float(labels, rate, units);
    // Float storage cannot fail on a value, and the point counts are the caller's to keep.
    write_new_c3d(&spec, points).expect("float C3D storage holds every value")
}

/// One sample's `x, y, z, residual word` in `out` (4 words), in the processor's format.
fn encode_sample(
    out: &mut [u8],
    proc_: Processor,
    storage: Storage,
    value: Option<[f64; 3]>,
    residual: f64,
) -> Result<(), String> {
    let scale = match storage {
        Storage::Float { scale } | Storage::Integer { scale } => scale.abs() as f64,
    };
    // The residual word: −1 invalid; else the residual in scale steps in the low byte (the
    // high byte, the camera mask, is left 0: no camera contributed to a written sample).
    let word: i16 = match value {
        None => -1,
        Some(_) => (residual / scale).round().clamp(0.0, 255.0) as i16,
    };
    let xyz = value.unwrap_or([0.0; 3]);
    match storage {
        Storage::Float { .. } => {
            for (k, v) in xyz.iter().copied().chain([word as f64]).enumerate() {
                out[4 * k..4 * k + 4].copy_from_slice(&encode_f32(proc_, v as f32));
            }
        }
        Storage::Integer { .. } => {
            for (k, v) in xyz.iter().enumerate() {
                let q = (v / scale).round();
                if q.is_nan() || q.abs() > i16::MAX as f64 {
                    return Err(format!(
                        "coordinate {v} is beyond what scale {scale} integers can hold (±{})",
                        i16::MAX as f64 * scale
                    ));
                }
                out[2 * k..2 * k + 2].copy_from_slice(&encode_i16(proc_, q as i16));
            }
            out[6..8].copy_from_slice(&encode_i16(proc_, word));
        }
    }
    Ok(())
}

fn encode_i16(p: Processor, v: i16) -> [u8; 2] {
    match p {
        Processor::Mips => v.to_be_bytes(),
        _ => v.to_le_bytes(),
    }
}

/// A copy of `original` (the bytes `c` was read from) with `samples` replaced, each encoded in
/// the file's own processor format and storage; every other byte is unchanged. Errors: a sample
/// outside the file's frames or points, or a coordinate an integer file cannot hold.
pub fn replace_points(original: &[u8], c: &C3d, samples: &[PointSample]) -> Result<Vec<u8>, C3dError> {
    let layout = c.layout();
    let err = |message: String| C3dError { file: c.file.clone(), message };
    let mut out = original.to_vec();
    for s in samples {
        if s.frame >= c.frames || s.point >= c.point_count() {
            return Err(err(format!(
                "sample of frame {} point {} is outside the file ({} frames, {} points)",
                s.frame,
                s.point,
                c.frames,
                c.point_count()
            )));
        }
        let at = layout.sample_offset(s.frame, s.point);
        let end = at + 4 * layout.word;
        let slot = out.get_mut(at..end).ok_or_else(|| err(format!("sample at byte {at} is past the end")))?;
        encode_sample(slot, c.processor, layout.storage, s.value, s.residual)
            .map_err(|m| err(format!("frame {}, point {}: {m}", s.frame, s.point)))?;
    }
    Ok(out)
}

/// A parameter to append with [`append_group`]: its name, description and value.
#[derive(Clone, Debug, PartialEq)]
pub struct NewParameter {
    /// Name (upper case, at most 127 bytes).
    pub name: String,
    /// Description (at most 255 bytes).
    pub description: String,
    /// The value.
    pub value: ParameterValue,
}

/// A parameter's value.
#[derive(Clone, Debug, PartialEq)]
pub enum ParameterValue {
    /// A text (`[len]` characters).
    Text(String),
    /// 32-bit floats with these dimensions (first fastest; `[]` for a scalar).
    Floats(Vec<usize>, Vec<f32>),
}

/// One record of an existing parameter section: its group id, name and the position of its
/// offset word.
struct RecordAt {
    gid: i8,
    name: String,
    offset_at: usize,
}

/// The records of the parameter section starting at `pstart`, and where its last one ends.
fn records(b: &[u8], pstart: usize, proc_: Processor, file: &str) -> Result<(Vec<RecordAt>, usize), C3dError> {
    let err = |m: String| C3dError { file: file.to_string(), message: m };
    let pend = (pstart + (b[pstart + 2] as usize).max(1) * 512).min(b.len());
    let word = |at: usize| -> Result<i16, C3dError> {
        let s = b.get(at..at + 2).ok_or_else(|| err(format!("parameter record at byte {at} is truncated")))?;
        Ok(match proc_ {
            Processor::Mips => i16::from_be_bytes([s[0], s[1]]),
            _ => i16::from_le_bytes([s[0], s[1]]),
        })
    };
    let byte = |at: usize| -> Result<u8, C3dError> {
        b.get(at).copied().ok_or_else(|| err(format!("parameter record at byte {at} is truncated")))
    };
    let mut out = Vec::new();
    let mut pos = pstart + 4;
    let mut end = pos;
    while pos + 2 <= pend && b[pos] != 0 {
        let n = (b[pos] as i8).unsigned_abs() as usize;
        let gid = b[pos + 1] as i8;
        let name = String::from_utf8_lossy(b.get(pos + 2..pos + 2 + n).unwrap_or_default()).to_uppercase();
        let offset_at = pos + 2 + n;
        let offset = word(offset_at)?;
        // The record's own length: a group has a description; a parameter its type,
        // dimensions, data and description.
        let mut at = offset_at + 2;
        if gid > 0 {
            let kind = byte(at)? as i8;
            let nd = byte(at + 1)? as usize;
            let mut size = kind.unsigned_abs() as usize;
            for k in 0..nd {
                size = size.saturating_mul(byte(at + 2 + k)? as usize);
            }
            at += 2 + nd + size;
        }
        at += 1 + byte(at)? as usize;
        end = at;
        out.push(RecordAt { gid, name, offset_at });
        if offset == 0 {
            break;
        }
        let next = offset_at as i64 + offset as i64;
        if next <= pos as i64 {
            return Err(err(format!("parameter record at byte {pos} points backwards")));
        }
        pos = next as usize;
    }
    Ok((out, end.max(pos)))
}

/// A copy of `bytes` (a C3D file as `c` describes it, e.g. from [`replace_points`]) with a new
/// parameter group appended to its parameter section. Everything else is kept: the records
/// before it unchanged except the last one's offset word (it now points to the new group), the
/// data after it byte for byte. When the section needs more blocks, they are inserted after
/// it, and the data start (header word 9 and `POINT:DATA_START`) and the section's block count
/// grow by as many. Errors: a group of that name exists, no free group id, the section would
/// pass 255 blocks, or a record or parameter too large.
pub fn append_group(
    bytes: &[u8],
    c: &C3d,
    group: &str,
    description: &str,
    parameters: &[NewParameter],
) -> Result<Vec<u8>, C3dError> {
    let err = |m: String| C3dError { file: c.file.clone(), message: m };
    let pstart = (bytes[0] as usize - 1) * 512;
    let (recs, end) = records(bytes, pstart, c.processor, &c.file)?;
    let group = group.to_uppercase();
    if recs.iter().any(|r| r.gid < 0 && r.name == group) {
        return Err(err(format!("the file already has a parameter group {group}")));
    }
    let used: Vec<u8> = recs.iter().filter(|r| r.gid < 0).map(|r| r.gid.unsigned_abs()).collect();
    let id = (1..=127u8).find(|i| !used.contains(i)).ok_or_else(|| err("no free parameter group id".into()))? as i8;
    let new = group_records(&group, id, description, parameters, c.processor, &err)?;
    let blocks = (bytes[pstart + 2] as usize).max(1);
    let needed = (end + new.len() + 2 - pstart).div_ceil(512);
    if needed > 255 {
        return Err(err(format!("the parameter section would need {needed} blocks (at most 255)")));
    }
    let extra = needed.saturating_sub(blocks);
    let mut out = with_blocks_inserted(bytes, pstart + blocks * 512, extra);
    out[end..end + new.len()].copy_from_slice(&new);
    out[end + new.len()..end + new.len() + 2].fill(0);
    // The previous last record points to the new group.
    if let Some(last) = recs.last() {
        let offset = i16::try_from(end - last.offset_at)
            .map_err(|_| err("the parameter section's last record is too far from its end".into()))?;
        out[last.offset_at..last.offset_at + 2].copy_from_slice(&encode_i16(c.processor, offset));
    }
    if extra > 0 {
        out[pstart + 2] = needed as u8;
        shift_data_start(&mut out, &recs, (pstart / 512 + blocks, extra), c.processor, &err)?;
    }
    Ok(out)
}

/// The records of a new parameter group `group` (id `id`) and its `parameters`, each with its
/// forward offset to the next, encoded for `proc_`; the terminator after them is the caller's.
fn group_records(
    group: &str,
    id: i8,
    description: &str,
    parameters: &[NewParameter],
    proc_: Processor,
    err: &impl Fn(String) -> C3dError,
) -> Result<Vec<u8>, C3dError> {
    let mut new = Vec::new();
    let mut record = |name: &str, gid: i8, body: Vec<u8>, desc: &str| -> Result<(), C3dError> {
        if name.is_empty() || name.len() > 127 || desc.len() > 255 {
            return Err(err(format!("parameter {name}: name or description too long")));
        }
        let offset = 2 + body.len() + 1 + desc.len();
        let offset = i16::try_from(offset).map_err(|_| err(format!("parameter {name} is too large for one record")))?;
        new.push(name.len() as u8);
        new.push(gid as u8);
        new.extend_from_slice(name.as_bytes());
        new.extend_from_slice(&encode_i16(proc_, offset));
        new.extend(body);
        new.push(desc.len() as u8);
        new.extend_from_slice(desc.as_bytes());
        Ok(())
    };
    record(group, -id, Vec::new(), description)?;
    for p in parameters {
        let (kind, dims, data): (i8, Vec<usize>, Vec<u8>) = match &p.value {
            ParameterValue::Text(s) => (-1, vec![s.len()], s.as_bytes().to_vec()),
            ParameterValue::Floats(dims, v) => {
                (4, dims.clone(), v.iter().flat_map(|x| encode_f32(proc_, *x)).collect())
            }
        };
        if dims.iter().any(|&d| d > MAX_DIMENSION) {
            return Err(err(format!("parameter {}: a dimension over {MAX_DIMENSION}", p.name)));
        }
        let mut body = vec![kind as u8, dims.len() as u8];
        body.extend(dims.iter().map(|&d| d as u8));
        body.extend(data);
        record(&p.name.to_uppercase(), id, body, &p.description)?;
    }
    Ok(new)
}

/// `bytes` with `extra` zeroed 512-byte blocks inserted at `at`.
fn with_blocks_inserted(bytes: &[u8], at: usize, extra: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(bytes.len() + extra * 512);
    out.extend_from_slice(&bytes[..at]);
    out.resize(at + extra * 512, 0);
    out.extend_from_slice(&bytes[at..]);
    out
}

/// Moves the data start (header word 9 and `POINT:DATA_START`) by `extra` blocks where it lies
/// after the parameter section, whose last block is `section_end` (block numbers from 1).
fn shift_data_start(
    out: &mut [u8],
    recs: &[RecordAt],
    (section_end, extra): (usize, usize),
    proc_: Processor,
    err: &impl Fn(String) -> C3dError,
) -> Result<(), C3dError> {
    let data_start = |b: &[u8], at: usize| match proc_ {
        Processor::Mips => u16::from_be_bytes([b[at], b[at + 1]]),
        _ => u16::from_le_bytes([b[at], b[at + 1]]),
    };
    let shift = |v: u16| -> Result<[u8; 2], C3dError> {
        let n = u16::try_from(v as usize + extra).map_err(|_| err("the data start passes block 65535".into()))?;
        Ok(encode_i16(proc_, n as i16))
    };
    // Header word 9, when the data are after the section (they always are in practice).
    let h = data_start(out, 16);
    if h as usize > section_end {
        out[16..18].copy_from_slice(&shift(h)?);
    }
    let point = recs.iter().find(|r| r.gid < 0 && r.name == "POINT").map(|r| r.gid.unsigned_abs() as i8);
    if let Some(r) = recs.iter().find(|r| Some(r.gid) == point && r.name == "DATA_START") {
        // type (2), no dimensions or one, then the value.
        let at = r.offset_at + 2;
        let (kind, nd) = (out[at] as i8, out[at + 1] as usize);
        if kind == 2 {
            let v = at + 2 + nd;
            let old = data_start(out, v);
            if old as usize > section_end {
                let w = shift(old)?;
                out[v..v + 2].copy_from_slice(&w);
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::c3d::read_c3d;

    fn frames(n: usize, points: usize) -> Vec<Vec<Option<[f32; 3]>>> {
        (0..n).map(|f| (0..points).map(|p| Some([f as f32 * 0.5, p as f32, 7.0])).collect()).collect()
    }

    #[test]
    fn integer_storage_round_trips_to_the_scale() {
        let spec = NewC3d { storage: Storage::Integer { scale: 0.1 }, ..NewC3d::float(&["A", "B"], 50.0, "mm") };
        let mut pts = frames(6, 2);
        pts[2][1] = None;
        let b = write_new_c3d(&spec, &pts).unwrap();
        let c = read_c3d(&b, "i.c3d").unwrap();
        assert_eq!((c.frames, c.point_count()), (6, 2));
        let p = c.point(5, 1).unwrap();
        assert!((p.x - 2.5).abs() < 1e-5 && (p.y - 1.0).abs() < 1e-5 && (p.z - 7.0).abs() < 1e-5, "{p}");
        assert_eq!(c.point(2, 1), None);
        let too_big = vec![vec![Some([4000.0, 0.0, 0.0]), Some([0.0; 3])]];
        let e = write_new_c3d(&spec, &too_big).unwrap_err();
        assert!(e.message.contains("coordinate 4000 is beyond"), "{e}");
    }

    #[test]
    fn replacing_a_sample_changes_only_its_bytes() {
        for storage in [Storage::Float { scale: 0.1 }, Storage::Integer { scale: 0.1 }] {
            let spec = NewC3d { storage, ..NewC3d::float(&["A", "B", "C"], 100.0, "mm") };
            let b = write_new_c3d(&spec, &frames(5, 3)).unwrap();
            let c = read_c3d(&b, "r.c3d").unwrap();
            let s = PointSample { frame: 3, point: 1, value: Some([10.0, -20.0, 30.5]), residual: 0.3 };
            let out = replace_points(&b, &c, &[s]).unwrap();
            let changed: Vec<usize> = (0..b.len()).filter(|&i| b[i] != out[i]).collect();
            let at = c.layout().sample_offset(3, 1);
            assert!(changed.iter().all(|&i| (at..at + 4 * c.layout().word).contains(&i)), "{storage:?}");
            let back = read_c3d(&out, "r.c3d").unwrap();
            let p = back.point(3, 1).unwrap();
            assert!((p - nalgebra::Vector3::new(10.0, -20.0, 30.5)).norm() < 1e-4, "{storage:?}: {p}");
            assert!((back.residual(3, 1) - 0.3).abs() < 1e-6, "{}", back.residual(3, 1));
            let gone = replace_points(&b, &c, &[PointSample { value: None, ..s }]).unwrap();
            assert_eq!(read_c3d(&gone, "r.c3d").unwrap().point(3, 1), None);
            let e = replace_points(&b, &c, &[PointSample { frame: 5, ..s }]).unwrap_err();
            assert!(e.message.contains("outside the file (5 frames, 3 points)"), "{e}");
        }
    }

    #[test]
    fn every_processor_encodes_what_it_decodes() {
        for p in [Processor::Intel, Processor::Dec, Processor::Mips] {
            for v in [0.0f32, 1.0, -2.5, 1234.567, 1e-3] {
                assert_eq!(crate::c3d::decode_f32(p, encode_f32(p, v)), v, "{p:?} {v}");
            }
        }
    }
}
