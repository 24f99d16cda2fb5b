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

use std::collections::HashMap;

use nalgebra::Vector3;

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
    /// Marker labels (`POINT:LABELS`, then `LABELS2`), trimmed.
    pub labels: Vec<String>,
    /// Point frame rate (Hz): `POINT:RATE`, else the header's.
    pub rate: f64,
    /// `POINT:UNITS` (e.g. `mm`), trimmed; empty when absent.
    pub units: String,
    /// Number of the first frame (header word 4).
    pub first_frame: usize,
    /// Number of frames.
    pub frames: usize,
    /// Processor type.
    pub processor: Processor,
    /// Per frame, per point: `x, y, z, residual` (residual negative when the sample is invalid).
    data: Vec<[f64; 4]>,
    points: usize,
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

fn decode_f32(p: Processor, s: [u8; 4]) -> f32 {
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

fn param_strings(p: &Param) -> Vec<String> {
    if p.kind != -1 || p.dims.is_empty() {
        return Vec::new();
    }
    let len = p.dims[0];
    if len == 0 {
        return Vec::new();
    }
    p.data.chunks(len).map(|c| String::from_utf8_lossy(c).trim().to_string()).collect()
}

/// Reads a C3D file's point data.
pub fn read_c3d(bytes: &[u8], file: &str) -> Result<C3d, C3dError> {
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
    let r = Bytes { b: bytes, proc_, file };
    let nblocks = bytes[pstart + 2] as usize;
    let pend = (pstart + nblocks.max(1) * 512).min(bytes.len());
    // Parameters.
    let mut groups: HashMap<u8, String> = HashMap::new();
    let mut raw: Vec<(u8, String, Param)> = Vec::new();
    let mut pos = pstart + 4;
    while pos + 2 <= pend {
        let nlen = bytes[pos] as i8;
        let gid = bytes[pos + 1] as i8;
        if nlen == 0 {
            break;
        }
        let n = nlen.unsigned_abs() as usize;
        let name = String::from_utf8_lossy(r.get(pos + 2, n, "parameter name")?).to_uppercase();
        let off_pos = pos + 2 + n;
        let offset = r.i16(off_pos, "parameter offset")?;
        if gid < 0 {
            // unsigned_abs: a group id byte of 0x80 is −128, whose negation overflows i8.
            groups.insert(gid.unsigned_abs(), name);
        } else if gid > 0 {
            let kind = r.get(off_pos + 2, 1, "parameter type")?[0] as i8;
            if ![-1, 1, 2, 4].contains(&kind) {
                return Err(err(format!("parameter {name} at byte {pos}: unknown data type {kind}")));
            }
            let nd = r.get(off_pos + 3, 1, "parameter dimensions")?[0] as usize;
            let dims: Vec<usize> =
                r.get(off_pos + 4, nd, "parameter dimensions")?.iter().map(|&d| d as usize).collect();
            // The size is the product of all dimensions: an empty parameter ([80, 0]) has none.
            let count: usize = dims.iter().product();
            let size = count * kind.unsigned_abs() as usize;
            let data = r.get(off_pos + 4 + nd, size, &format!("data of parameter {name}"))?;
            raw.push((gid.unsigned_abs(), name, Param { kind, dims, data }));
        }
        if offset == 0 {
            break;
        }
        let next = off_pos as i64 + offset as i64;
        if next <= pos as i64 {
            return Err(err(format!("parameter record at byte {pos} points backwards")));
        }
        pos = next as usize;
    }
    let params: HashMap<(String, String), Param> =
        raw.into_iter().map(|(gid, name, p)| ((groups.get(&gid).cloned().unwrap_or_default(), name), p)).collect();
    let get = |g: &str, n: &str| params.get(&(g.to_string(), n.to_string()));
    // Header words (in the processor's byte order).
    let points = r.u16(2, "header")? as usize;
    let analog_per_frame = r.u16(4, "header")? as usize;
    let first = r.u16(6, "header")? as usize;
    let last = r.u16(8, "header")? as usize;
    let scale = r.f32(12, "header")? as f64;
    let data_start = r.u16(16, "header")? as usize;
    let header_rate = r.f32(20, "header")? as f64;
    if last < first {
        return Err(err(format!("last frame {last} precedes first frame {first}")));
    }
    let frames = last - first + 1;
    let rate = get("POINT", "RATE").and_then(|p| param_f64(p, proc_)).unwrap_or(header_rate);
    if !(rate.is_finite() && rate > 0.0) {
        return Err(err(format!("invalid point rate {rate}")));
    }
    let mut labels: Vec<String> = get("POINT", "LABELS").map(param_strings).unwrap_or_default();
    labels.extend(get("POINT", "LABELS2").map(param_strings).unwrap_or_default());
    labels.truncate(points);
    while labels.len() < points {
        labels.push(format!("P{}", labels.len() + 1));
    }
    let units = get("POINT", "UNITS").map(param_strings).and_then(|v| v.into_iter().next()).unwrap_or_default();
    let float = scale < 0.0;
    let word = if float { 4 } else { 2 };
    let frame_size = (points * 4 + analog_per_frame) * word;
    if data_start < 2 {
        return Err(err(format!("data start block {data_start} is invalid")));
    }
    let dstart = (data_start - 1) * 512;
    let needed = dstart + frames * frame_size;
    if needed > bytes.len() {
        return Err(err(format!(
            "{frames} frames of {frame_size} bytes from byte {dstart} need {needed} bytes, but the file has {} (truncated, or a wrong frame count)",
            bytes.len()
        )));
    }
    let mut data = Vec::with_capacity(frames * points);
    let s = scale.abs();
    for f in 0..frames {
        let base = dstart + f * frame_size;
        for p in 0..points {
            let at = base + p * 4 * word;
            let sample = if float {
                let v = |k: usize| -> Result<f64, C3dError> { Ok(r.f32(at + 4 * k, "point data")? as f64) };
                let w = v(3)?;
                // The fourth value is the residual word stored as a float; negative = invalid.
                let word = if w.is_nan() { -1 } else { w as i32 };
                let residual = if word < 0 { -1.0 } else { (word & 0xff) as f64 * s };
                [v(0)?, v(1)?, v(2)?, residual]
            } else {
                let v = |k: usize| -> Result<i16, C3dError> { r.i16(at + 2 * k, "point data") };
                let w = v(3)?;
                let residual = if w < 0 { -1.0 } else { (w & 0xff) as f64 * s };
                [v(0)? as f64 * s, v(1)? as f64 * s, v(2)? as f64 * s, residual]
            };
            data.push(sample);
        }
    }
    Ok(C3d { labels, rate, units, first_frame: first, frames, processor: proc_, data, points })
}

/// Writes a minimal C3D file (Intel processor, float data, no analog): header, a POINT group
/// with USED, RATE, SCALE, UNITS, LABELS, FRAMES, DATA_START, and the point data. Missing samples
/// (`None`) are written with residual −1 and zero coordinates. Used by the tests and for
/// round-trips; `points[f][p]`.
pub fn write_c3d(labels: &[&str], rate: f32, units: &str, points: &[Vec<Option<[f32; 3]>>]) -> Vec<u8> {
    let n = labels.len();
    let frames = points.len();
    let mut params: Vec<u8> = vec![1, 0x50, 0, 84];
    let group_id: i8 = 1;
    // Group record.
    let gname = b"POINT";
    params.push(gname.len() as u8);
    params.push((-group_id) as u8);
    params.extend_from_slice(gname);
    params.extend_from_slice(&3i16.to_le_bytes()); // offset: 2 (itself) + 1 (desc len)
    params.push(0);
    fn param(params: &mut Vec<u8>, group_id: i8, name: &str, kind: i8, dims: &[u8], data: &[u8]) {
        params.push(name.len() as u8);
        params.push(group_id as u8);
        params.extend_from_slice(name.as_bytes());
        let body = 2 + dims.len() + data.len() + 1;
        params.extend_from_slice(&((body + 2) as i16).to_le_bytes());
        params.push(kind as u8);
        params.push(dims.len() as u8);
        params.extend_from_slice(dims);
        params.extend_from_slice(data);
        params.push(0);
    }
    param(&mut params, group_id, "USED", 2, &[], &(n as i16).to_le_bytes());
    param(&mut params, group_id, "RATE", 4, &[], &rate.to_le_bytes());
    param(&mut params, group_id, "SCALE", 4, &[], &(-1.0f32).to_le_bytes());
    param(&mut params, group_id, "UNITS", -1, &[units.len() as u8], units.as_bytes());
    let width = labels.iter().map(|l| l.len()).max().unwrap_or(1).max(1);
    let mut lab = Vec::new();
    for l in labels {
        let mut b = l.as_bytes().to_vec();
        b.resize(width, b' ');
        lab.extend(b);
    }
    param(&mut params, group_id, "LABELS", -1, &[width as u8, n as u8], &lab);
    param(&mut params, group_id, "DESCRIPTIONS", -1, &[32, 0], &[]); // empty, as in Vicon.c3d
    param(&mut params, group_id, "FRAMES", 2, &[], &(frames as i16).to_le_bytes());
    // DATA_START's record is 2 + 10 + 2 + 2 + 2 + 1 = 19 bytes; then the end marker.
    let pblocks = (params.len() + 19 + 1).div_ceil(512);
    let data_start = 2 + pblocks;
    param(&mut params, group_id, "DATA_START", 2, &[], &(data_start as i16).to_le_bytes());
    params.push(0);
    params[2] = pblocks as u8;
    params.resize(pblocks * 512, 0);
    let mut header = vec![0u8; 512];
    header[0] = 2;
    header[1] = 0x50;
    header[2..4].copy_from_slice(&(n as u16).to_le_bytes());
    header[6..8].copy_from_slice(&1u16.to_le_bytes());
    header[8..10].copy_from_slice(&(frames as u16).to_le_bytes());
    header[12..16].copy_from_slice(&(-1.0f32).to_le_bytes());
    header[16..18].copy_from_slice(&(data_start as u16).to_le_bytes());
    header[20..24].copy_from_slice(&rate.to_le_bytes());
    let mut out = header;
    out.extend(params);
    for frame in points {
        for p in frame {
            let (xyz, res) = match p {
                Some(v) => (*v, 0.5f32),
                None => ([0.0; 3], -1.0),
            };
            for v in xyz.iter().chain([res].iter()) {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    out.resize(out.len().div_ceil(512) * 512, 0);
    out
}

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
        assert!(read_c3d(&b, "x").unwrap_err().message.contains("5000 frames"));
        assert!(read_c3d(&good[..300], "x").unwrap_err().message.contains("too short"));
    }
}
