//! `kinspline bvh`: a BVH joint's poses as a pose table.

use kinspline_io::bvh::read_bvh;
use kinspline_io::{write_pose_table, Input, Output, RotationForm, WriteRow};

use crate::errors::{write_error, CliError};

const EXAMPLES: &str = "\
The root joint's translation and rotation (default), or a joint's local rotation (with its
offset as translation), one row per frame at the file's Frame Time, or at --rate (Frame Time is
often printed rounded: `.0083333` for 120 Hz puts frame 993 0.033 ms early). A joint's
translation is its OFFSET plus its position channels (the root's usually; the OFFSET of most
roots is 0, where readers that replace the OFFSET by the channels agree). Each joint's own channel
order is used and Euler angles (degrees) become quaternions per frame, so a gimbal lock in the
channels does not reach the poses. Lengths are in the file's units.

Examples:
  kinspline bvh walk.bvh -o root.csv
  kinspline bvh walk.bvh --joint LeftKnee -o knee.csv
  kinspline bvh walk.bvh --rate 120 -o root.csv";

#[derive(clap::Args)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// A BVH file (`-` for standard input).
    pub file: String,
    /// Joint name (default: the root).
    #[arg(long)]
    pub joint: Option<String>,
    /// Frame rate (Hz): times i / rate instead of i × Frame Time.
    #[arg(long)]
    pub rate: Option<f64>,
    /// Output file (`-` for standard output).
    #[arg(short, long, default_value = "-")]
    pub output: String,
}

pub fn run(a: Args) -> Result<(), CliError> {
    if let Some(r) = a.rate {
        if !(r.is_finite() && r > 0.0) {
            return Err(CliError::Usage(format!("--rate {r} must be positive")));
        }
    }
    let input = Input::parse(&a.file);
    let file = input.display_name();
    let b = read_bvh(&input.read_all()?, &file).map_err(|e| CliError::Data(e.to_string()))?;
    let joint = a.joint.clone().unwrap_or_else(|| b.joints[0].name.clone());
    let poses = b.joint_poses(&joint).ok_or_else(|| {
        let names: Vec<&str> = b.joints.iter().map(|j| j.name.as_str()).collect();
        CliError::Data(format!("{file}: no joint '{joint}' (joints: {})", names.join(", ")))
    })?;
    let mut out = Output::create(&a.output, &[&input])?;
    let name = out.name().to_string();
    let times = b.frame_times(a.rate);
    let rows = poses.iter().zip(&times).map(|(p, &t)| WriteRow { body: None, t, pose: p, velocity: None });
    write_pose_table(&mut out, "time", RotationForm::Quaternion, false, false, rows)
        .map_err(|e| write_error(&name, e))?;
    out.commit()?;
    Ok(())
}
