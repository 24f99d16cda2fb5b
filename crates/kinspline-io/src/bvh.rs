//! BVH (Biovision hierarchy) motion files: each joint's channels in its own order, Euler angles
//! in degrees converted to quaternions per frame (so gimbal lock in the Euler channels does not
//! reach the poses), mixed line endings.
//!
//! A joint's local rotation is the product of its rotation channels in the order they are
//! listed (`Zrotation Yrotation Xrotation` gives `R = Rz(z) Ry(y) Rx(x)`), the BVH convention.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// A BVH reading error.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct BvhError {
    /// File name.
    pub file: String,
    /// Line (1-based), when it applies.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

/// One joint of the hierarchy.
#[derive(Clone, Debug)]
pub struct Joint {
    /// Name.
    pub name: String,
    /// Offset from the parent.
    pub offset: Vector3<f64>,
    /// Channel names in order.
    pub channels: Vec<String>,
    /// Index of this joint's first channel in a motion row.
    pub first_channel: usize,
}

/// A parsed BVH file.
#[derive(Clone, Debug)]
pub struct Bvh {
    /// Joints in file order (the root first).
    pub joints: Vec<Joint>,
    /// Frame time (s).
    pub frame_time: f64,
    /// Motion rows.
    pub frames: Vec<Vec<f64>>,
}

impl Bvh {
    /// The time of each frame (s): `i / rate` with `rate` (Hz) when given, else
    /// `i × Frame Time`.
    /// A file's Frame Time is often printed rounded (`0.0083333` for 120 Hz: frame 993 is then
    /// 0.33 ms early); the rate, when known, gives exact times.
    pub fn frame_times(&self, rate: Option<f64>) -> Vec<f64> {
        (0..self.frames.len()).map(|i| rate.map_or(i as f64 * self.frame_time, |r| i as f64 / r)).collect()
    }

    /// Per frame: the joint's local pose. Translation: its OFFSET plus its position channels
    /// (when it has them, usually only the root); rotation: its rotation channels. Readers
    /// differ here: bvh11 adds the offset, as kinspline does; bvhio 1.5.4 replaces each offset
    /// component by its position channel (on `tests/data/multi.bvh` it puts root A at
    /// (10, 20, 30) where kinspline gives (11, 22, 33)). They agree wherever the root OFFSET is
    /// zero, as in most files (the CMU ones included).
    pub fn joint_poses(&self, name: &str) -> Option<Vec<Isometry3<f64>>> {
        let j = self.joints.iter().find(|j| j.name == name)?;
        Some(
            self.frames
                .iter()
                .map(|row| {
                    let mut q = UnitQuaternion::identity();
                    let mut d = j.offset;
                    for (k, c) in j.channels.iter().enumerate() {
                        let v = row[j.first_channel + k];
                        let axis = match c.as_str() {
                            "Xrotation" => Some(Vector3::x_axis()),
                            "Yrotation" => Some(Vector3::y_axis()),
                            "Zrotation" => Some(Vector3::z_axis()),
                            _ => None,
                        };
                        if let Some(a) = axis {
                            q *= UnitQuaternion::from_axis_angle(&a, v.to_radians());
                        } else {
                            match c.as_str() {
                                "Xposition" => d.x += v,
                                "Yposition" => d.y += v,
                                _ => d.z += v,
                            }
                        }
                    }
                    Isometry3::from_parts(Translation3::from(d), q)
                })
                .collect(),
        )
    }
}

const CHANNEL_NAMES: [&str; 6] = ["Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"];

/// Parses a BVH file: the hierarchy (joints and their channels), the motion header (frame
/// count and time), then the frames.
pub fn read_bvh(bytes: &[u8], file: &str) -> Result<Bvh, BvhError> {
    let text = std::str::from_utf8(bytes).map_err(|e| BvhError {
        file: file.into(),
        line: None,
        message: format!("not UTF-8 text: {e}"),
    })?;
    let mut tokens = Tokens::new(text, file);
    let (joints, channels) = read_hierarchy(&mut tokens)?;
    let (frame_count, frame_time) = read_motion_header(&mut tokens)?;
    let frames = read_frames(&tokens, frame_count, channels)?;
    Ok(Bvh { joints, frame_time, frames })
}

/// The whitespace-separated tokens of a BVH file with their line numbers, read in order.
struct Tokens<'a> {
    toks: Vec<(usize, &'a str)>,
    /// The next token's index.
    k: usize,
    file: &'a str,
}

impl<'a> Tokens<'a> {
    /// `'\r'` counts as whitespace, so CRLF and LF mix freely.
    fn new(text: &'a str, file: &'a str) -> Self {
        let mut toks: Vec<(usize, &str)> = Vec::new();
        for (i, l) in text.split('\n').enumerate() {
            toks.extend(l.split_whitespace().map(|t| (i + 1, t)));
        }
        Tokens { toks, k: 0, file }
    }

    /// An error at `line`.
    fn err(&self, line: usize, message: String) -> BvhError {
        BvhError { file: self.file.to_string(), line: Some(line), message }
    }

    /// The next token and its line; `what` names it in the error at the end of the file.
    fn next(&mut self, what: &str) -> Result<(usize, &'a str), BvhError> {
        let t = self.toks.get(self.k).copied().ok_or_else(|| BvhError {
            file: self.file.into(),
            line: None,
            message: format!("unexpected end of file: expected {what}"),
        })?;
        self.k += 1;
        Ok(t)
    }

    /// The next token, which must be `word` (else the error `message(found)`); its line.
    fn expect(&mut self, word: &str, message: impl FnOnce(&str) -> String) -> Result<usize, BvhError> {
        let (l, t) = self.next(word)?;
        if t != word {
            return Err(self.err(l, message(t)));
        }
        Ok(l)
    }

    /// The number `s` read at line `l`.
    fn number(&self, l: usize, s: &str) -> Result<f64, BvhError> {
        s.parse().map_err(|_| self.err(l, format!("'{s}' is not a number")))
    }
}

/// `HIERARCHY` up to and including `MOTION`: the joints, and the number of channels of a
/// motion row.
fn read_hierarchy(tokens: &mut Tokens) -> Result<(Vec<Joint>, usize), BvhError> {
    tokens.expect("HIERARCHY", |t| format!("expected HIERARCHY, found '{t}'"))?;
    let mut joints: Vec<Joint> = Vec::new();
    let mut depth = 0usize;
    let mut channels_total = 0usize;
    loop {
        let (l, t) = tokens.next("MOTION")?;
        match t {
            "ROOT" | "JOINT" => {
                let joint = read_joint(tokens, t, channels_total)?;
                depth += 1;
                channels_total += joint.channels.len();
                joints.push(joint);
            }
            "End" => skip_end_site(tokens)?,
            "}" => {
                depth = depth.checked_sub(1).ok_or_else(|| tokens.err(l, "unbalanced '}'".into()))?;
            }
            "MOTION" => break,
            other => return Err(tokens.err(l, format!("unexpected '{other}' in the hierarchy"))),
        }
    }
    if depth != 0 || joints.is_empty() {
        return Err(BvhError {
            file: tokens.file.into(),
            line: None,
            message: "the hierarchy is empty or its braces do not balance".into(),
        });
    }
    Ok((joints, channels_total))
}

/// A joint after its `ROOT` or `JOINT` keyword (`kind`): name, `{`, `OFFSET` and `CHANNELS`;
/// its channels start at `first_channel` of a motion row.
fn read_joint(tokens: &mut Tokens, kind: &str, first_channel: usize) -> Result<Joint, BvhError> {
    let (_, name) = tokens.next("a joint name")?;
    tokens.expect("{", |_| format!("expected '{{' after {kind} {name}"))?;
    tokens.expect("OFFSET", |_| format!("expected OFFSET in {name}"))?;
    let mut offset = Vector3::zeros();
    for c in 0..3 {
        let (lx, x) = tokens.next("an offset")?;
        offset[c] = tokens.number(lx, x)?;
    }
    tokens.expect("CHANNELS", |_| format!("expected CHANNELS in {name}"))?;
    let (l5, n) = tokens.next("a channel count")?;
    let n: usize = n.parse().map_err(|_| tokens.err(l5, format!("channel count '{n}' is not a whole number")))?;
    if n == 0 || n > 6 {
        return Err(tokens.err(l5, format!("joint {name}: channel count {n} must be 1 to 6")));
    }
    let mut channels = Vec::new();
    for _ in 0..n {
        let (lc, c) = tokens.next("a channel name")?;
        if !CHANNEL_NAMES.contains(&c) {
            return Err(tokens.err(lc, format!("joint {name}: '{c}' is not a channel name (channel count {n} wrong?)")));
        }
        channels.push(c.to_string());
    }
    Ok(Joint { name: name.to_string(), offset, channels, first_channel })
}

/// An `End Site { OFFSET x y z }` after its `End` keyword (the offset is not used).
fn skip_end_site(tokens: &mut Tokens) -> Result<(), BvhError> {
    let _site = tokens.next("Site")?;
    tokens.expect("{", |_| "expected '{' after End Site".into())?;
    let _ = tokens.next("OFFSET")?;
    for _ in 0..3 {
        let _ = tokens.next("an offset")?;
    }
    tokens.expect("}", |_| "expected '}' closing End Site".into())?;
    Ok(())
}

/// `Frames: N` and `Frame Time: dt` after `MOTION`: the frame count and the (positive) frame
/// time.
fn read_motion_header(tokens: &mut Tokens) -> Result<(usize, f64), BvhError> {
    tokens.expect("Frames:", |f| format!("expected 'Frames:', found '{f}'"))?;
    let (l, n) = tokens.next("a frame count")?;
    let frame_count: usize =
        n.parse().map_err(|_| tokens.err(l, format!("frame count '{n}' is not a whole number")))?;
    let (l, a) = tokens.next("Frame Time:")?;
    let (_, b) = tokens.next("Frame Time:")?;
    if a != "Frame" || b != "Time:" {
        return Err(tokens.err(l, "expected 'Frame Time:'".into()));
    }
    let (l, dt) = tokens.next("a frame time")?;
    let frame_time = tokens.number(l, dt)?;
    if !(frame_time.is_finite() && frame_time > 0.0) {
        return Err(tokens.err(l, format!("frame time {frame_time} must be positive")));
    }
    Ok((frame_count, frame_time))
}

/// The rest of the file: exactly `frame_count` rows of `channels` numbers.
fn read_frames(tokens: &Tokens, frame_count: usize, channels: usize) -> Result<Vec<Vec<f64>>, BvhError> {
    let values = &tokens.toks[tokens.k..];
    // Saturating: a frame count near usize::MAX must give this error, not an overflow.
    let needed = frame_count.saturating_mul(channels);
    if values.len() != needed {
        return Err(BvhError {
            file: tokens.file.into(),
            line: values.last().map(|v| v.0),
            message: format!(
                "{frame_count} frames of {channels} channels need {} values, the file has {}",
                needed,
                values.len()
            ),
        });
    }
    let mut frames = Vec::with_capacity(frame_count);
    for row in values.chunks(channels.max(1)) {
        frames.push(row.iter().map(|&(l, s)| tokens.number(l, s)).collect::<Result<Vec<f64>, _>>()?);
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "HIERARCHY\r\nROOT Hips\r\n{\n\tOFFSET 0 0 0\r\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\tJOINT Arm\n\t{\n\t\tOFFSET 1 2 3\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: .0083333\n1 2 3 90 0 0 0 0 90\n1 2 3 0 90 0 0 0 0\n";

    #[test]
    fn parses_channels_in_each_joints_order() {
        let b = read_bvh(SMALL.as_bytes(), "s.bvh").unwrap();
        assert_eq!(b.frames.len(), 2);
        assert!((b.frame_time - 0.0083333).abs() < 1e-12);
        let root = b.joint_poses("Hips").unwrap();
        assert_eq!(root[0].translation.vector, Vector3::new(1.0, 2.0, 3.0));
        assert!(
            (root[0]
                .rotation
                .angle_to(&UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2)))
                < 1e-12
        );
        let arm = b.joint_poses("Arm").unwrap();
        assert_eq!(arm[0].translation.vector, Vector3::new(1.0, 2.0, 3.0));
        assert!(
            (arm[0]
                .rotation
                .angle_to(&UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2)))
                < 1e-12
        );
    }

    #[test]
    fn an_absurd_frame_count_is_an_error_not_an_overflow() {
        let e = read_bvh(SMALL.replace("Frames: 2", "Frames: 18446744073709551615").as_bytes(), "s.bvh").unwrap_err();
        assert!(e.message.contains("the file has 18"), "{e}");
    }

    #[test]
    fn bad_channel_count_and_short_motion() {
        let e = read_bvh(SMALL.replace("CHANNELS 3", "CHANNELS 4").as_bytes(), "s.bvh").unwrap_err();
        assert!(e.message.contains("not a channel name"), "{e}");
        let e = read_bvh(SMALL.replace("Frames: 2", "Frames: 3").as_bytes(), "s.bvh").unwrap_err();
        assert!(e.message.contains("3 frames of 9 channels need 27 values, the file has 18"), "{e}");
    }
}
