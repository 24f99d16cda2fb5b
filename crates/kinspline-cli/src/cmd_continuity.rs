//! `kinspline continuity`: the C⁰/C¹/C² report at every knot.

use std::io::Write;

use kinspline::continuity::{interior, report, SegmentContinuity};
use kinspline::KinematicSpline;
use kinspline_io::{read_pose_table, Input, Output};

use crate::errors::{explain, write_error, CliError};
use crate::spline_args::SplineArgs;

const EXAMPLES: &str = "\
For every interior knot (and a closed curve's closing knot): the jump of orientation (rad) and
position, and the relative jumps |a − b|/max(|a|,|b|) of angular and linear velocity (and of
angular and linear acceleration: zero for the C² modes, a jump for the C¹ ones) between the two one-sided limits. The last
line per body states whether C¹ holds to --tolerance, at the knots and inside the segments:
each segment is also sampled densely (64 intervals, the worst refined to 1.5e-11 of the
segment) for jumps of position (relative to the largest key coordinate) and of linear velocity
(relative to the segment's speed), which a check at the knots alone cannot see.

Examples:
  kinspline continuity keys.csv
  kinspline continuity keys.csv --preset paper          # uneven spacing: the paper's C¹ breaks, measured
  kinspline continuity keys.csv --preset c2 -o knots.csv";

/// Default relative tolerance for the C¹ verdict: far above rounding (~1e-14) and far below
/// any real discontinuity (the paper's artifacts are of order 0.1).
pub const C1_TOLERANCE: f64 = 1e-6;

#[derive(clap::Args)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// Pose table with the keys (`-` for standard input).
    pub keys: String,
    /// Name of the parameter column.
    #[arg(long, default_value = "time")]
    pub by: String,
    /// Relative tolerance of the C¹ verdict.
    #[arg(long, default_value_t = C1_TOLERANCE)]
    pub tolerance: f64,
    /// Output file for the per-knot table (`-` for standard output).
    #[arg(short, long, default_value = "-")]
    pub output: String,
    #[command(flatten)]
    pub spline: SplineArgs,
    #[command(flatten)]
    pub table: crate::table_args::TableArgs,
}

pub fn run(a: Args) -> Result<(), CliError> {
    a.spline.options()?;
    let input = Input::parse(&a.keys);
    let file = input.display_name();
    let table = read_pose_table(&input.read_all()?, &file, &a.table.options(&a.by)?)?;
    crate::table_warnings::warn(&table, &file, &crate::messages::Messages::Stderr);
    let mut out = Output::create(&a.output, &[&input])?;
    let name = out.name().to_string();
    let w = |out: &mut Output, s: String| out.write_all(s.as_bytes()).map_err(|e| write_error(&name, e));
    w(&mut out, format!("body,knot,{},rotation_jump_rad,position_jump,angular_velocity_jump,linear_velocity_jump,angular_acceleration_jump,linear_acceleration_jump\n", table.parameter))?;
    let mut verdicts = Vec::new();
    for b in &table.bodies {
        let fail = |e: kinspline::Error| explain(&e, &file, b.name.as_deref(), &b.rows);
        let (options, _) = a.spline.resolve(&b.times, &b.poses).map_err(fail)?;
        let s = KinematicSpline::new(&b.times, &b.poses, &options).map_err(fail)?;
        let r = report(&s);
        let body = b.name.clone().unwrap_or_default();
        let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
        for k in &r {
            w(
                &mut out,
                format!(
                    "{body},{},{},{},{},{},{},{},{}\n",
                    k.index,
                    k.t,
                    k.rotation_jump,
                    k.position_jump,
                    k.angular_velocity_jump,
                    k.linear_velocity_jump,
                    opt(k.angular_acceleration_jump),
                    opt(k.linear_acceleration_jump)
                ),
            )?;
        }
        let wmax = r.iter().map(|k| k.angular_velocity_jump).fold(0.0, f64::max);
        let vmax = r.iter().map(|k| k.linear_velocity_jump).fold(0.0, f64::max);
        let amax = r
            .iter()
            .filter_map(|k| k.angular_acceleration_jump)
            .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))));
        let inside = worst_inside(&s, &interior(&s));
        let c1 = wmax <= a.tolerance && vmax <= a.tolerance && inside.0 <= a.tolerance && inside.2 <= a.tolerance;
        let mut v = format!(
            "{}{} knots: largest relative jump of angular velocity {wmax:.3e}, of linear velocity {vmax:.3e}; inside the segments: of position {:.3e} (t = {}), of linear velocity {:.3e} (t = {}): C¹ {}",
            b.name.as_deref().map(|n| format!("{n}: ")).unwrap_or_default(),
            r.len(),
            inside.0,
            inside.1,
            inside.2,
            inside.3,
            if c1 { "verified" } else { "NOT satisfied" }
        );
        if let Some(am) = amax {
            v.push_str(&format!(
                "; angular acceleration {am:.3e}: C² {}",
                if am <= a.tolerance { "verified" } else { "NOT satisfied" }
            ));
        }
        verdicts.push(v);
    }
    out.commit()?;
    for v in verdicts {
        eprintln!("{v}");
    }
    Ok(())
}

/// The largest jumps inside the segments: position relative to the largest key coordinate (at
/// least 1), linear velocity relative to its segment's speed, each with its parameter value.
fn worst_inside(s: &KinematicSpline, segments: &[SegmentContinuity]) -> (f64, f64, f64, f64) {
    let scale = s.keys().iter().map(|k| k.translation.vector.amax()).fold(1.0, f64::max);
    let at = |i: usize, u: f64| s.knots()[i] + (s.knots()[i + 1] - s.knots()[i]) * u;
    let mut worst = (0.0, s.knots()[0], 0.0, s.knots()[0]);
    for j in segments {
        if j.position_jump / scale > worst.0 {
            (worst.0, worst.1) = (j.position_jump / scale, at(j.segment, j.position_jump_at));
        }
        if j.linear_velocity_jump > worst.2 {
            (worst.2, worst.3) = (j.linear_velocity_jump, at(j.segment, j.linear_velocity_jump_at));
        }
    }
    worst
}
