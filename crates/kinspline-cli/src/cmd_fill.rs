//! `kinspline fill`: rigid-body gap filling of a pose series.

use std::io::Write;

use kinspline::KinematicSpline;
use kinspline_io::table::{format_row, header_line};
use kinspline_io::{read_pose_table, Input, Output, WriteRow};

use crate::errors::{explain, write_error, CliError};
use crate::spline_args::SplineArgs;

const EXAMPLES: &str = "\
A pose series sampled at a constant rate with frames missing (e.g. `kinspline markers` output)
gets interpolated poses at the missing frames, with a `filled` column (1 = interpolated,
0 = measured). The frame step is the series' most common time step (or 1/--rate). Gaps longer
than --max-gap (default: 10 frames) are refused: they stay empty and are listed on standard
error. The whole rigid pose is filled at once, so the filled poses are rigid, unlike
per-coordinate marker gap filling.

Examples:
  kinspline fill arm.csv --max-gap 0.1 -o arm-filled.csv
  kinspline markers trial.c3d --cluster A,B,C | kinspline fill - --rate 120";

/// Default longest gap filled, in frames: ten frames is the gap length that marker-based gap
/// fillers commonly accept without a model (e.g. Vicon Nexus' default).
pub const DEFAULT_MAX_GAP_FRAMES: f64 = 10.0;

#[derive(clap::Args)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// Pose table (`-` for standard input).
    pub poses: String,
    /// Longest gap to fill, in parameter units (default: 10 frames).
    #[arg(long)]
    pub max_gap: Option<f64>,
    /// Frame rate (default: from the most common time step).
    #[arg(long)]
    pub rate: Option<f64>,
    /// Name of the parameter column.
    #[arg(long, default_value = "time")]
    pub by: String,
    /// Output file (`-` for standard output).
    #[arg(short, long, default_value = "-")]
    pub output: String,
    #[command(flatten)]
    pub spline: SplineArgs,
}

/// The most common step between consecutive times (to 1e-6 relative).
fn common_step(times: &[f64]) -> f64 {
    let mut d: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(f64::total_cmp);
    let mut best = (d[0], 0usize);
    let mut i = 0;
    while i < d.len() {
        let mut j = i;
        while j < d.len() && (d[j] - d[i]).abs() <= 1e-6 * d[i].abs() {
            j += 1;
        }
        if j - i > best.1 {
            best = (d[i], j - i);
        }
        i = j;
    }
    best.0
}

pub fn run(a: Args) -> Result<(), CliError> {
    a.spline.options()?;
    let input = Input::parse(&a.poses);
    let file = input.display_name();
    let table = read_pose_table(&input.read_all()?, &file, &TableOptions { parameter: a.by.clone() })?;
    let mut out = Output::create(&a.output, &[&input])?;
    let oname = out.name().to_string();
    writeln!(out, "{},filled", header_line(&table.parameter, table.form, table.has_body, false))
        .map_err(|e| write_error(&oname, e))?;
    let mut line = Vec::new();
    for b in &table.bodies {
        let step = match a.rate {
            Some(r) if r.is_finite() && r > 0.0 => 1.0 / r,
            Some(r) => return Err(CliError::Usage(format!("--rate {r} must be positive"))),
            None => common_step(&b.times),
        };
        let max_gap = a.max_gap.unwrap_or(DEFAULT_MAX_GAP_FRAMES * step);
        let fail = |e: kinspline::Error| explain(&e, &file, b.name.as_deref(), &b.rows);
        let (options, _) = a.spline.resolve(&b.times, &b.poses).map_err(fail)?;
        let spline = KinematicSpline::new(&b.times, &b.poses, &options).map_err(fail)?;
        let body = b.name.as_deref();
        let (mut filled, mut refused) = (0usize, 0usize);
        for i in 0..b.times.len() {
            let write = |out: &mut Output, line: &mut Vec<u8>, t: f64, pose: &nalgebra::Isometry3<f64>, flag: u8| {
                format_row(line, table.form, &WriteRow { body, t, pose, velocity: None });
                line.pop();
                line.extend_from_slice(if flag == 1 { b",1\n" } else { b",0\n" });
                out.write_all(line).map_err(|e| write_error(&oname, e))
            };
            write(&mut out, &mut line, b.times[i], &b.poses[i], 0)?;
            if i + 1 == b.times.len() {
                break;
            }
            let (t0, t1) = (b.times[i], b.times[i + 1]);
            let missing = ((t1 - t0) / step).round() as i64 - 1;
            if missing < 1 {
                continue;
            }
            if t1 - t0 > max_gap + 1e-9 * step {
                refused += missing as usize;
                eprintln!("kinspline: {file}: gap of {missing} frames from {t0} to {t1}{} exceeds --max-gap {max_gap}: left unfilled", body.map(|n| format!(" (body {n})")).unwrap_or_default());
                continue;
            }
            for k in 1..=missing {
                let t = t0 + k as f64 * (t1 - t0) / (missing + 1) as f64;
                let p = spline.pose(t).map_err(|e| CliError::Data(e.to_string()))?;
                write(&mut out, &mut line, t, &p, 1)?;
                filled += 1;
            }
        }
        eprintln!(
            "kinspline: {file}: {}{filled} frames filled, {refused} in gaps over the limit",
            body.map(|n| format!("{n}: ")).unwrap_or_default()
        );
    }
    out.commit()?;
    Ok(())
}

use kinspline_io::TableOptions;
