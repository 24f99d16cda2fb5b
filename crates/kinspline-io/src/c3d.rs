//! A focused reader for C3D motion-capture files: the header, the parameter section and the 3-D
//! point data (analog data is skipped over). Written from the format's documentation (*The C3D
//! File Format User Guide*, Motion Lab Systems, 2008, chapters 2–4), not from any library.
//!
//! Why our own: the `c3dio` crate 0.8 reads an empty parameter (dimensions `[80, 0]`, no data)
//! as 80 bytes of data, which runs past the parameter section of Vicon's `Vicon.c3d` and fails
//! to load it (`../shared/data/README.md`). This reader computes a parameter's size as the
//! product of *all* its dimensions, so an empty one has none. Checked on the three C3D files
//! of `../shared/data` (Optotrak via Kinetics Toolkit, OptiTrack Motive, Vicon Nexus: Intel
//! processor, float data) and on integer and big-endian files written by the tests.
//!
//! Layout summary: 512-byte blocks. Block 1 is the header (word 1: parameter block and key
//! 0x50; words 2–12: point count, analog values per frame, first and last frame, scale, data
//! start block, analog samples per frame, frame rate). The parameter section starts with four
//! bytes (`…, block count, processor type 84 Intel / 85 DEC / 86 MIPS`) followed by group and
//! parameter records. Point data: per frame, per point `x, y, z, residual word` as scaled
//! 16-bit integers (scale > 0) or 32-bit floats (scale < 0); a negative residual word marks the
//! sample invalid.
//!
//! Where the header and the parameters disagree, the parameters decide, as the guide makes
//! them the authority (c3d.org, "Reading the frame count"): the frame count comes from
//! `TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD`, else `POINT:LONG_FRAMES`, else `POINT:FRAMES`,
//! else the header; float or integer storage from `POINT:SCALE`; the data start from the header,
//! else `POINT:DATA_START`. Each choice between disagreeing sources is a warning in
//! [`C3d::warnings`] naming both values (`docs/errors.md`). The writer, [`crate::c3d_write`],
//! follows the same rules.

use std::collections::HashMap;

use nalgebra::Vector3;

pub use crate::c3d_write::Storage;

/// A C3D reading error (`file: message`).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{file}: {message}")]
pub struct C3dError {
    /// File name.
    pub file: String,
    /// What is wrong, with the byte offset where it helps.
    pub message: String,
}

/// Byte order and float format, from the processor type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Processor {
    /// Intel (84): little-endian IEEE.
    Intel,
    /// DEC (85): little-endian words, VAX F-floating floats.
    Dec,
    /// SGI/MIPS (86): big-endian IEEE.
    Mips,
}

/// 3-D point data of a C3D file.
#[derive(Clone, Debug)]
pub struct C3d {
    /// Marker labels (`POINT:LABELS`, then `LABELS2`, `LABELS3`, …), trimmed of spaces and NUL.
    pub labels: Vec<String>,
    /// Point descriptions (`POINT:DESCRIPTIONS`, `DESCRIPTIONS2`, …), trimmed; may be shorter
    /// than `labels` (often empty).
    pub descriptions: Vec<String>,
    /// Point frame rate (Hz): `POINT:RATE`, else the header's.
    pub rate: f64,
    /// `POINT:UNITS` (e.g. `mm`), trimmed; empty when absent.
    pub units: String,
    /// Number of the first frame (`TRIAL:ACTUAL_START_FIELD` when the frame count came from
    /// there, else header word 4).
    pub first_frame: usize,
    /// Number of frames.
    pub frames: usize,
    /// Processor type.
    pub processor: Processor,
    /// Where the file's sources disagreed and which one the reader followed (each names both
    /// values); for the user to see (`kinspline: warning: FILE: …`).
    pub warnings: Vec<String>,
    /// The file name it was read as (for errors of [`crate::c3d_write::replace_points`]).
    pub(crate) file: String,
    /// Per frame, per point: `x, y, z, residual` (residual negative when the sample is invalid).
    data: Vec<[f64; 4]>,
    points: usize,
    layout: Layout,
}

impl C3d {
    /// The position of point `p` in frame `f` (0-based), or `None` when it is missing: any of
    /// NaN coordinates, a negative residual, or exactly `(0, 0, 0)` (the three conventions of
    /// the shared recordings).
    pub fn point(&self, f: usize, p: usize) -> Option<Vector3<f64>> {
        let [x, y, z, r] = self.data[f * self.points + p];
        let missing = x.is_nan() || y.is_nan() || z.is_nan() || r < 0.0 || (x == 0.0 && y == 0.0 && z == 0.0);
        (!missing).then(|| Vector3::new(x, y, z))
    }

    /// The residual of point `p` in frame `f` (negative: invalid).
    pub fn residual(&self, f: usize, p: usize) -> f64 {
        self.data[f * self.points + p][3]
    }

    /// Index of the point with this label.
    pub fn index_of(&self, label: &str) -> Option<usize> {
        self.labels.iter().position(|l| l == label)
    }

    /// Number of points per frame.
    pub fn point_count(&self) -> usize {
        self.points
    }

    /// Where the samples are in the file and how they are stored.
    pub fn layout(&self) -> Layout {
        self.layout
    }
}

struct Param<'a> {
    kind: i8,
    dims: Vec<usize>,
    data: &'a [u8],
}

struct Bytes<'a> {
    b: &'a [u8],
    proc_: Processor,
    file: &'a str,
}

impl<'a> Bytes<'a> {
    fn err(&self, m: String) -> C3dError {
        C3dError { file: self.file.to_string(), message: m }
    }
    fn get(&self, at: usize, n: usize, what: &str) -> Result<&'a [u8], C3dError> {
        self.b.get(at..at + n).ok_or_else(|| {
            self.err(format!("truncated: {what} at byte {at} is past the end of the file ({} bytes)", self.b.len()))
        })
    }
    fn u16(&self, at: usize, what: &str) -> Result<u16, C3dError> {
        let s = self.get(at, 2, what)?;
        Ok(match self.proc_ {
            Processor::Mips => u16::from_be_bytes([s[0], s[1]]),
            _ => u16::from_le_bytes([s[0], s[1]]),
        })
    }
    fn i16(&self, at: usize, what: &str) -> Result<i16, C3dError> {
        Ok(self.u16(at, what)? as i16)
    }
    fn f32(&self, at: usize, what: &str) -> Result<f32, C3dError> {
        let s = self.get(at, 4, what)?;
        Ok(decode_f32(self.proc_, [s[0], s[1], s[2], s[3]]))
    }
}

pub(crate) fn decode_f32(p: Processor, s: [u8; 4]) -> f32 {
    match p {
        Processor::Intel => f32::from_le_bytes(s),
        Processor::Mips => f32::from_be_bytes(s),
        // VAX F-floating: the two 16-bit halves swapped relative to IEEE, exponent bias 128
        // instead of 126 (hence the division by 4).
        Processor::Dec => {
            let v = f32::from_bits(u32::from_le_bytes([s[2], s[3], s[0], s[1]]));
            v / 4.0
        }
    }
}

/// The inverse of [`decode_f32`].
pub(crate) fn encode_f32(p: Processor, v: f32) -> [u8; 4] {
    match p {
        Processor::Intel => v.to_le_bytes(),
        Processor::Mips => v.to_be_bytes(),
        Processor::Dec => {
            let s = (v * 4.0).to_bits().to_le_bytes();
            [s[2], s[3], s[0], s[1]]
        }
    }
}

fn param_f64(p: &Param, proc_: Processor) -> Option<f64> {
    match p.kind {
        4 if p.data.len() >= 4 => Some(decode_f32(proc_, [p.data[0], p.data[1], p.data[2], p.data[3]]) as f64),
        2 if p.data.len() >= 2 => Some(match proc_ {
            Processor::Mips => i16::from_be_bytes([p.data[0], p.data[1]]) as f64,
            _ => i16::from_le_bytes([p.data[0], p.data[1]]) as f64,
        }),
        1 if !p.data.is_empty() => Some(p.data[0] as f64),
        _ => None,
    }
}

/// A string parameter's entries, trimmed of spaces and NUL (the padding writers use). An entry
/// that is not valid UTF-8 is decoded as Windows-1252 (which includes Latin-1's letters), with
/// a warning naming it.
fn param_strings(p: &Param, what: &str, warnings: &mut Vec<String>) -> Vec<String> {
    if p.kind != -1 || p.dims.is_empty() || p.dims[0] == 0 {
        return Vec::new();
    }
    let trim = |s: &str| s.trim_matches(|c: char| c == '\0' || c.is_whitespace()).to_string();
    p.data
        .chunks(p.dims[0])
        .map(|c| match std::str::from_utf8(c) {
            Ok(s) => trim(s),
            Err(_) => {
                let s = trim(&encoding_rs::WINDOWS_1252.decode_without_bom_handling(c).0);
                warnings.push(format!("{what}: '{s}' is not UTF-8; decoded as Windows-1252"));
                s
            }
        })
        .collect()
}

/// The header words the reader uses (block 1, in the processor's byte order).
struct Header {
    points: usize,
    analog_per_frame: usize,
    first: usize,
    last: usize,
    scale: f64,
    data_start: usize,
    rate: f64,
}

fn read_header(r: &Bytes) -> Result<Header, C3dError> {
    Ok(Header {
        points: r.u16(2, "header")? as usize,
        analog_per_frame: r.u16(4, "header")? as usize,
        first: r.u16(6, "header")? as usize,
        last: r.u16(8, "header")? as usize,
        scale: r.f32(12, "header")? as f64,
        data_start: r.u16(16, "header")? as usize,
        rate: r.f32(20, "header")? as f64,
    })
}

/// The parameter section's start (byte) and the processor type it declares.
fn parameter_start(bytes: &[u8], file: &str) -> Result<(usize, Processor), C3dError> {
    let err = |m: String| C3dError { file: file.to_string(), message: m };
    if bytes.len() < 512 {
        return Err(err(format!("too short for a C3D header ({} bytes, need 512)", bytes.len())));
    }
    if bytes[1] != 0x50 {
        return Err(err(format!("not a C3D file: byte 2 is 0x{:02x}, expected 0x50", bytes[1])));
    }
    let pblock = bytes[0] as usize;
    if pblock < 2 {
        return Err(err(format!("parameter block pointer {pblock} is invalid (must be ≥ 2)")));
    }
    let pstart = (pblock - 1) * 512;
    if pstart + 4 > bytes.len() {
        return Err(err(format!("parameter block pointer {pblock} points past the end of the file")));
    }
    let proc_ = match bytes[pstart + 3] {
        84 => Processor::Intel,
        85 => Processor::Dec,
        86 => Processor::Mips,
        other => {
            return Err(err(format!(
                "unknown processor type {other} at byte {} (expected 84 Intel, 85 DEC or 86 MIPS); is the parameter block pointer ({pblock}) right?",
                pstart + 3
            )))
        }
    };
    Ok((pstart, proc_))
}

/// The parameters by `(GROUP, NAME)`, upper case.
struct Parameters<'a> {
    map: HashMap<(String, String), Param<'a>>,
    proc_: Processor,
}

impl<'a> Parameters<'a> {
    fn get(&self, group: &str, name: &str) -> Option<&Param<'a>> {
        self.map.get(&(group.to_string(), name.to_string()))
    }

    /// A numeric parameter's first value.
    fn number(&self, group: &str, name: &str) -> Option<f64> {
        self.get(group, name).and_then(|p| param_f64(p, self.proc_))
    }

    /// A 16-bit parameter's words as unsigned numbers (frame counts, block numbers: the C3D
    /// guide allows them past 32 767).
    fn words(&self, group: &str, name: &str) -> Option<Vec<u16>> {
        let p = self.get(group, name).filter(|p| p.kind == 2)?;
        Some(
            p.data
                .chunks_exact(2)
                .map(|w| match self.proc_ {
                    Processor::Mips => u16::from_be_bytes([w[0], w[1]]),
                    _ => u16::from_le_bytes([w[0], w[1]]),
                })
                .collect(),
        )
    }
}

/// One parameter or group record at `pos`: its group id, name, parameter (none for a group
/// record) and the offset to the next record (0: the last).
type Record<'a> = (i8, String, Option<Param<'a>>, i16);

fn read_record<'a>(r: &Bytes<'a>, pos: usize) -> Result<Record<'a>, C3dError> {
    let n = (r.b[pos] as i8).unsigned_abs() as usize;
    let gid = r.b[pos + 1] as i8;
    let name = String::from_utf8_lossy(r.get(pos + 2, n, "parameter name")?).to_uppercase();
    let off_pos = pos + 2 + n;
    let offset = r.i16(off_pos, "parameter offset")?;
    if gid <= 0 {
        return Ok((gid, name, None, offset));
    }
    let kind = r.get(off_pos + 2, 1, "parameter type")?[0] as i8;
    if ![-1, 1, 2, 4].contains(&kind) {
        return Err(r.err(format!("parameter {name} at byte {pos}: unknown data type {kind}")));
    }
    let nd = r.get(off_pos + 3, 1, "parameter dimensions")?[0] as usize;
    let dims: Vec<usize> = r.get(off_pos + 4, nd, "parameter dimensions")?.iter().map(|&d| d as usize).collect();
    // The size is the product of all dimensions: an empty parameter ([80, 0]) has none.
    // Checked: up to 255 dimensions of up to 255 overflow any integer (a corrupt record).
    let size = dims
        .iter()
        .try_fold(kind.unsigned_abs() as usize, |n, &d| n.checked_mul(d))
        .ok_or_else(|| r.err(format!("parameter {name} at byte {pos}: dimensions {dims:?} are too large")))?;
    let data = r.get(off_pos + 4 + nd, size, &format!("data of parameter {name}"))?;
    Ok((gid, name, Some(Param { kind, dims, data }), offset))
}

fn read_parameters<'a>(r: &Bytes<'a>, pstart: usize) -> Result<Parameters<'a>, C3dError> {
    let nblocks = r.b[pstart + 2] as usize;
    let pend = (pstart + nblocks.max(1) * 512).min(r.b.len());
    let mut groups: HashMap<u8, String> = HashMap::new();
    let mut raw: Vec<(u8, String, Param)> = Vec::new();
    let mut pos = pstart + 4;
    while pos + 2 <= pend && r.b[pos] != 0 {
        let (gid, name, param, offset) = read_record(r, pos)?;
        match param {
            // unsigned_abs: a group id byte of 0x80 is −128, whose negation overflows i8.
            None if gid < 0 => drop(groups.insert(gid.unsigned_abs(), name)),
            None => {}
            Some(p) => raw.push((gid.unsigned_abs(), name, p)),
        }
        if offset == 0 {
            break;
        }
        let next = (pos + 2 + (r.b[pos] as i8).unsigned_abs() as usize) as i64 + offset as i64;
        if next <= pos as i64 {
            return Err(r.err(format!("parameter record at byte {pos} points backwards")));
        }
        pos = next as usize;
    }
    let map =
        raw.into_iter().map(|(gid, name, p)| ((groups.get(&gid).cloned().unwrap_or_default(), name), p)).collect();
    Ok(Parameters { map, proc_: r.proc_ })
}

/// The largest value a 16-bit frame word holds: a count there that equals it may be cut short.
const SIXTEEN_BIT_LIMIT: usize = 65_535;

/// A frame range as one source states it.
struct FrameSource {
    first: usize,
    frames: usize,
    what: String,
}

/// `TRIAL:ACTUAL_START_FIELD` / `ACTUAL_END_FIELD`: two 16-bit words each, low word first (as
/// Vicon writes them, and BTK and ezc3d read them).
fn trial_range(params: &Parameters) -> Option<FrameSource> {
    let field = |name: &str| -> Option<usize> {
        let w = params.words("TRIAL", name)?;
        Some(*w.first()? as usize + ((*w.get(1).unwrap_or(&0) as usize) << 16))
    };
    let (start, end) = (field("ACTUAL_START_FIELD")?, field("ACTUAL_END_FIELD")?);
    (end >= start).then(|| FrameSource {
        first: start,
        frames: end - start + 1,
        what: format!("TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD {start}..{end} ({} frames)", end - start + 1),
    })
}

/// A frame count parameter: unsigned 16-bit, or a float where a writer stored it so.
fn frame_count_param(params: &Parameters, name: &str, first: usize) -> Option<FrameSource> {
    let p = params.get("POINT", name)?;
    let n = match p.kind {
        2 => *params.words("POINT", name)?.first()? as usize,
        _ => params.number("POINT", name).filter(|v| v.is_finite() && *v >= 0.0 && v.fract() == 0.0)? as usize,
    };
    Some(FrameSource { first, frames: n, what: format!("POINT:{name} {n}") })
}

/// The first frame's number and the frame count, by the C3D guide's authorities (c3d.org,
/// "Reading the frame count"): `TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD` when present, else
/// `POINT:LONG_FRAMES`, else `POINT:FRAMES`, else the header's range (words 4–5). Every other
/// source that disagrees is named in a warning.
fn frame_range(h: &Header, params: &Parameters, warnings: &mut Vec<String>) -> Result<(usize, usize), String> {
    let header = (h.last >= h.first).then(|| FrameSource {
        first: h.first,
        frames: h.last - h.first + 1,
        what: format!("the header's frame range {}..{} ({} frames)", h.first, h.last, h.last - h.first + 1),
    });
    let sources: Vec<FrameSource> = [
        trial_range(params),
        frame_count_param(params, "LONG_FRAMES", h.first),
        frame_count_param(params, "FRAMES", h.first),
        header,
    ]
    .into_iter()
    .flatten()
    .collect();
    let Some(chosen) = sources.first() else {
        return Err(format!("last frame {} precedes first frame {} (and no POINT:FRAMES)", h.last, h.first));
    };
    for other in sources.iter().skip(1).filter(|o| o.frames != chosen.frames) {
        let cut = if other.frames == SIXTEEN_BIT_LIMIT { " (a 16-bit word holds no more)" } else { "" };
        warnings.push(format!(
            "frame count: reading {} frames as {} says; {} disagrees{cut}",
            chosen.frames, chosen.what, other.what
        ));
    }
    Ok((chosen.first, chosen.frames))
}

/// Float or integer storage, and the scale: `POINT:SCALE` decides (the C3D guide; ezc3d does
/// the same), the header's scale word (word 7) only when the parameter is absent or zero.
fn storage(h: &Header, params: &Parameters, warnings: &mut Vec<String>) -> Storage {
    let kind = |s: f64| if s < 0.0 { "float" } else { "integer" };
    let scale = match params.number("POINT", "SCALE").filter(|s| s.is_finite() && *s != 0.0) {
        Some(p) => {
            if p as f32 != h.scale as f32 {
                warnings.push(format!(
                    "storage: POINT:SCALE {} ({} data) decides; the header's scale word {} ({}) disagrees",
                    p as f32,
                    kind(p),
                    h.scale as f32,
                    kind(h.scale)
                ));
            }
            p
        }
        None => h.scale,
    };
    if scale < 0.0 {
        Storage::Float { scale: scale.abs() as f32 }
    } else {
        Storage::Integer { scale: scale as f32 }
    }
}

/// The block where point data starts: the header's word 9, or `POINT:DATA_START` when the
/// header's is not a valid block (0 or 1). Both valid and different: the header's, with a
/// warning.
fn data_start(h: &Header, params: &Parameters, warnings: &mut Vec<String>) -> Result<usize, String> {
    let param = params.words("POINT", "DATA_START").and_then(|w| w.first().map(|&b| b as usize));
    match param {
        Some(p) if h.data_start < 2 && p >= 2 => {
            warnings.push(format!(
                "data start: reading from block {p} as POINT:DATA_START {p} says; the header's data start block {} is invalid",
                h.data_start
            ));
            Ok(p)
        }
        Some(p) if h.data_start >= 2 && p != h.data_start => {
            warnings.push(format!(
                "data start: reading from block {} as the header says; POINT:DATA_START {p} disagrees",
                h.data_start
            ));
            Ok(h.data_start)
        }
        _ if h.data_start < 2 => {
            Err(format!("data start block {} is invalid (and no valid POINT:DATA_START)", h.data_start))
        }
        _ => Ok(h.data_start),
    }
}

/// The point rate: `POINT:RATE`, else the header's.
fn point_rate(h: &Header, params: &Parameters) -> Result<f64, String> {
    let rate = params.number("POINT", "RATE").unwrap_or(h.rate);
    if !(rate.is_finite() && rate > 0.0) {
        return Err(format!("invalid point rate {rate}"));
    }
    Ok(rate)
}

/// `LABELS`, `LABELS2`, `LABELS3`, … (or `DESCRIPTIONS`, …) in order, at most `points`
/// entries.
fn point_strings(params: &Parameters, base: &str, points: usize, warnings: &mut Vec<String>) -> Vec<String> {
    let mut out = Vec::new();
    let mut k = 1;
    while let Some(p) = params.get("POINT", &if k == 1 { base.to_string() } else { format!("{base}{k}") }) {
        out.extend(param_strings(p, &format!("POINT:{base}"), warnings));
        k += 1;
    }
    out.truncate(points);
    out
}

/// Where the samples are in the file and how they are stored.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// Byte offset of frame 0.
    pub data_offset: usize,
    /// Bytes per frame (points and analog samples).
    pub frame_size: usize,
    /// Bytes per value: 4 (float) or 2 (integer).
    pub word: usize,
    /// Float or integer storage, with the scale.
    pub storage: Storage,
}

impl Layout {
    /// Byte offset of point `p` of frame `f`.
    pub fn sample_offset(&self, f: usize, p: usize) -> usize {
        self.data_offset + f * self.frame_size + p * 4 * self.word
    }
}

fn layout(h: &Header, storage: Storage, data_start: usize) -> Layout {
    let word = if matches!(storage, Storage::Float { .. }) { 4 } else { 2 };
    Layout {
        data_offset: (data_start - 1) * 512,
        frame_size: (h.points * 4 + h.analog_per_frame) * word,
        word,
        storage,
    }
}

/// Every point sample as `x, y, z, residual` (residual −1: invalid).
fn read_samples(r: &Bytes, l: &Layout, frames: usize, points: usize) -> Result<Vec<[f64; 4]>, C3dError> {
    // Saturating: a corrupt frame count (POINT:LONG_FRAMES 1e30) must give this error.
    let needed = frames.saturating_mul(l.frame_size).saturating_add(l.data_offset);
    if needed > r.b.len() {
        return Err(r.err(format!(
            "{frames} frames of {} bytes from byte {} need {needed} bytes, but the file has {} (truncated, or a wrong frame count)",
            l.frame_size,
            l.data_offset,
            r.b.len()
        )));
    }
    let mut data = Vec::with_capacity(frames * points);
    for f in 0..frames {
        for p in 0..points {
            data.push(read_sample(r, l, l.sample_offset(f, p))?);
        }
    }
    Ok(data)
}

fn read_sample(r: &Bytes, l: &Layout, at: usize) -> Result<[f64; 4], C3dError> {
    Ok(match l.storage {
        Storage::Float { scale } => {
            let v = |k: usize| -> Result<f64, C3dError> { Ok(r.f32(at + 4 * k, "point data")? as f64) };
            let w = v(3)?;
            // The fourth value is the residual word stored as a float; negative = invalid.
            let word = if w.is_nan() { -1 } else { w as i32 };
            let residual = if word < 0 { -1.0 } else { (word & 0xff) as f64 * scale as f64 };
            [v(0)?, v(1)?, v(2)?, residual]
        }
        Storage::Integer { scale } => {
            let s = scale as f64;
            let v = |k: usize| -> Result<i16, C3dError> { r.i16(at + 2 * k, "point data") };
            let w = v(3)?;
            let residual = if w < 0 { -1.0 } else { (w & 0xff) as f64 * s };
            [v(0)? as f64 * s, v(1)? as f64 * s, v(2)? as f64 * s, residual]
        }
    })
}

/// Reads a C3D file's point data: the parameter section, then the header, the frame range,
/// storage and data start (the parameters decide where they disagree with the header, with a
/// warning in [`C3d::warnings`]), the labels, and the samples.
pub fn read_c3d(bytes: &[u8], file: &str) -> Result<C3d, C3dError> {
    let (pstart, proc_) = parameter_start(bytes, file)?;
    let r = Bytes { b: bytes, proc_, file };
    let params = read_parameters(&r, pstart)?;
    let h = read_header(&r)?;
    let mut warnings = Vec::new();
    let (first_frame, frames) = frame_range(&h, &params, &mut warnings).map_err(|m| r.err(m))?;
    let storage = storage(&h, &params, &mut warnings);
    let data_start = data_start(&h, &params, &mut warnings).map_err(|m| r.err(m))?;
    let rate = point_rate(&h, &params).map_err(|m| r.err(m))?;
    let mut labels = point_strings(&params, "LABELS", h.points, &mut warnings);
    while labels.len() < h.points {
        labels.push(format!("P{}", labels.len() + 1));
    }
    let descriptions = point_strings(&params, "DESCRIPTIONS", h.points, &mut warnings);
    let units = params
        .get("POINT", "UNITS")
        .map(|p| param_strings(p, "POINT:UNITS", &mut warnings))
        .and_then(|v| v.into_iter().next())
        .unwrap_or_default();
    let layout = layout(&h, storage, data_start);
    let data = read_samples(&r, &layout, frames, h.points)?;
    Ok(C3d {
        labels,
        descriptions,
        rate,
        units,
        first_frame,
        frames,
        processor: proc_,
        warnings,
        file: file.to_string(),
        data,
        points: h.points,
        layout,
    })
}

pub use crate::c3d_write::write_c3d;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_file_reads_back_with_missing_samples() {
        let frames: Vec<Vec<Option<[f32; 3]>>> = (0..10)
            .map(|f| vec![Some([f as f32, 1.0, 2.0]), if f == 3 { None } else { Some([0.5, f as f32, 9.0]) }])
            .collect();
        let b = write_c3d(&["A", "Bee"], 100.0, "mm", &frames);
        let c = read_c3d(&b, "t.c3d").unwrap();
        assert_eq!(c.labels, ["A", "Bee"]);
        assert_eq!((c.frames, c.rate, c.units.as_str()), (10, 100.0, "mm"));
        assert_eq!(c.point(4, 0), Some(Vector3::new(4.0, 1.0, 2.0)));
        assert_eq!(c.point(3, 1), None);
        assert!(c.point(5, 1).is_some());
    }

    /// Regression (found by the property test `corrupt_c3d`): the product of a corrupt
    /// record's dimensions overflowed.
    #[test]
    fn a_parameter_with_absurd_dimensions_is_an_error_not_an_overflow() {
        let frames: Vec<Vec<Option<[f32; 3]>>> = (0..3).map(|_| vec![Some([1.0, 1.0, 2.0])]).collect();
        let mut b = write_c3d(&["A"], 100.0, "mm", &frames);
        // POINT:LABELS (the fifth record) gets 40 dimensions of 255, read from its own bytes.
        let at = b.windows(6).position(|w| w == b"LABELS").unwrap() + 6 + 2 + 1;
        b[at] = 40;
        b[at + 1..at + 41].fill(255);
        let e = read_c3d(&b, "x").unwrap_err();
        assert!(e.message.contains("are too large"), "{e}");
    }

    /// Regression (found by the property test `corrupt_c3d`): a group id byte of 0x80 (−128)
    /// overflowed when negated.
    #[test]
    fn group_id_minus_128_is_read_not_a_panic() {
        let frames: Vec<Vec<Option<[f32; 3]>>> = (0..3).map(|_| vec![Some([1.0, 1.0, 2.0])]).collect();
        let mut b = write_c3d(&["A"], 100.0, "mm", &frames);
        b[512 + 4 + 1] = 0x80; // the POINT group record's id
        let _ = read_c3d(&b, "x");
    }

    #[test]
    fn corrupt_files_give_errors() {
        let frames: Vec<Vec<Option<[f32; 3]>>> = (0..10).map(|_| vec![Some([1.0, 1.0, 2.0])]).collect();
        let good = write_c3d(&["A"], 100.0, "mm", &frames);
        let mut b = good.clone();
        b[0] = 9; // parameter block pointer past the end
        assert!(read_c3d(&b, "x").unwrap_err().message.contains("past the end"));
        let mut b = good.clone();
        b[512 + 3] = 99;
        assert!(read_c3d(&b, "x").unwrap_err().message.contains("unknown processor type 99"));
        let mut b = good.clone();
        b[8..10].copy_from_slice(&5000u16.to_le_bytes());
        let at = b.windows(6).position(|w| w == b"FRAMES").unwrap() + 10; // POINT:FRAMES's value
        b[at..at + 2].copy_from_slice(&5000u16.to_le_bytes());
        assert!(read_c3d(&b, "x").unwrap_err().message.contains("5000 frames"));
        assert!(read_c3d(&good[..300], "x").unwrap_err().message.contains("too short"));
    }
}
