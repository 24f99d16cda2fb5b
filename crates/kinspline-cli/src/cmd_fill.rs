//! `kinspline fill`: rigid-body gap filling of a pose series.

use std::io::Write;

use kinspline::SplineOptions;
use kinspline_io::gap_splines::GapSplines;
use kinspline_io::table::{format_row, header_line};
use kinspline_io::{read_pose_table, BodyTrack, Input, Output, PoseTable, WriteRow};
use nalgebra::{Isometry3, Vector3};

use crate::errors::{explain, write_error, CliError};
use crate::gaps::short;
use crate::query_grid::{decimals_of, round_to};
use crate::spline_args::SplineArgs;

const EXAMPLES: &str = "\
A pose series sampled at a constant rate with frames missing (e.g. `kinspline markers` output)
gets interpolated poses at the missing frames, with a `filled` column (1 = interpolated,
0 = measured). The frame step is the series' most common time step (or 1/--rate). A gap is
counted in missing frames; gaps of more than --max-gap frames (default 10; `--max-gap 10f`, or
a duration: `--max-gap 0.1` is the frames that fit in 0.1) are refused: they stay empty and are
listed on standard error. The whole rigid pose is filled at once, so the filled poses are rigid,
unlike per-coordinate marker gap filling. Other columns (`frame`, `rms`, …) are kept: measured
rows keep their values, filled rows get the frame number when it counts on evenly across the
gap and an empty cell elsewhere.

Examples:
  kinspline fill arm.csv --max-gap 0.1 -o arm-filled.csv
  kinspline fill arm.csv --max-gap 20f -o arm-filled.csv
  kinspline markers trial.c3d --cluster A,B,C | kinspline fill - --rate 120";

/// Default longest gap filled, in missing frames: the marker fill's
/// ([`kinspline_io::marker_fill::DEFAULT_MAX_GAP_FRAMES`], ten frames).
pub const DEFAULT_MAX_GAP_FRAMES: u64 = kinspline_io::marker_fill::DEFAULT_MAX_GAP_FRAMES as u64;

/// A filled pose whose translation leaves the body's measured range (per axis) by more than
/// this fraction of the range's extent gets a warning: a fill between two measured neighbours
/// should stay among the measured positions, and overshooting a tenth of the whole trial's
/// extent is an invented excursion, not a plausible path.
pub const FILL_RANGE_MARGIN: f64 = 0.1;

/// `--max-gap`: missing frames (`10f`) or a duration in parameter units (`0.1`).
#[derive(Clone, Copy, Debug)]
pub enum MaxGap {
    /// This many missing frames.
    Frames(u64),
    /// The missing frames that fit in this span of the parameter.
    Span(f64),
}

pub fn parse_max_gap(s: &str) -> Result<MaxGap, String> {
    let s = s.trim();
    if let Some(n) = s.strip_suffix('f') {
        return n.parse().map(MaxGap::Frames).map_err(|_| format!("'{s}' is not a whole number of frames (e.g. 10f)"));
    }
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(MaxGap::Span(v)),
        _ => Err(format!("'{s}' is not a duration (e.g. 0.1) or a number of frames (e.g. 10f)")),
    }
}

#[derive(clap::Args)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// Pose table (`-` for standard input).
    pub poses: String,
    /// Longest gap to fill: missing frames (`10f`) or a duration (parameter units) [default: 10f].
    #[arg(long, value_parser = parse_max_gap)]
    pub max_gap: Option<MaxGap>,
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
    #[command(flatten)]
    pub table: crate::table_args::TableArgs,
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

/// One output row: time, pose, the other columns' text, and whether it was filled.
struct Row {
    t: f64,
    pose: Isometry3<f64>,
    extra: Vec<String>,
    filled: bool,
}

pub fn run(a: Args) -> Result<(), CliError> {
    a.spline.options()?;
    if let Some(r) = a.rate {
        if !(r.is_finite() && r > 0.0) {
            return Err(CliError::Usage(format!("--rate {r} must be positive")));
        }
    }
    let input = Input::parse(&a.poses);
    let file = input.display_name();
    let options = kinspline_io::TableOptions { keep_other_columns: true, ..a.table.options(&a.by)? };
    let table = read_pose_table(&input.read_all()?, &file, &options)?;
    crate::table_warnings::warn(&table, &file, &crate::messages::Messages::Stderr);
    let mut bodies = Vec::with_capacity(table.bodies.len());
    for b in &table.bodies {
        bodies.push(fill_body(&a, &file, &table, b)?);
    }
    let mut out = Output::create(&a.output, &[&input])?;
    let oname = out.name().to_string();
    let extra: String = table.extra_columns.iter().map(|c| format!(",{}", csv_field(c))).collect();
    writeln!(out, "{}{extra},filled", header_line(&table.parameter, table.form, table.has_body, false))
        .map_err(|e| write_error(&oname, e))?;
    let mut line = Vec::new();
    for (b, rows) in table.bodies.iter().zip(&bodies) {
        for r in rows {
            format_row(
                &mut line,
                table.form,
                &WriteRow { body: b.name.as_deref(), t: r.t, pose: &r.pose, velocity: None },
            );
            line.pop();
            for e in &r.extra {
                line.push(b',');
                line.extend_from_slice(csv_field(e).as_bytes());
            }
            line.extend_from_slice(if r.filled { b",1\n" } else { b",0\n" });
            out.write_all(&line).map_err(|e| write_error(&oname, e))?;
        }
    }
    out.commit()?;
    Ok(())
}

/// A field as CSV text (quoted when it holds a comma, a quote or a line end).
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One body's rows, measured and filled, in the file's order; its gaps reported.
fn fill_body(a: &Args, file: &str, table: &PoseTable, b: &BodyTrack) -> Result<Vec<Row>, CliError> {
    let step = a.rate.map(|r| 1.0 / r).unwrap_or_else(|| common_step(&b.times));
    let max_frames = match a.max_gap {
        None => DEFAULT_MAX_GAP_FRAMES,
        Some(MaxGap::Frames(n)) => n,
        Some(MaxGap::Span(dt)) => (dt / step + 1e-6).floor() as u64,
    };
    let fail = |e: kinspline::Error| explain(&e, file, b.name.as_deref(), &b.rows);
    let missing_after = |i: usize| ((b.times[i + 1] - b.times[i]) / step).round() as i64 - 1;
    let lengths = (0..b.times.len().saturating_sub(1))
        .map(missing_after)
        .filter(|&m| m >= 1 && m as u64 <= max_frames)
        .map(|m| m as usize);
    let build = |t: &[f64], p: &[Isometry3<f64>], run: usize| -> Result<(SplineOptions, String), kinspline::Error> {
        let (o, name) = a.spline.resolve_for_gaps(t, p, run)?;
        Ok((o, name.unwrap_or_default()))
    };
    let splines = GapSplines::new(&b.times, &b.poses, lengths, &build).map_err(fail)?;
    let whose = b.name.as_deref().map(|n| format!(" (body {n})")).unwrap_or_default();
    let range = measured_range(&b.poses);
    let frame_column = table.extra_columns.iter().position(|c| c == "frame");
    let mut rows = Vec::with_capacity(b.times.len());
    let (mut filled, mut refused) = (0u64, 0u64);
    for i in 0..b.times.len() {
        rows.push(Row { t: b.times[i], pose: b.poses[i], extra: b.extra[i].clone(), filled: false });
        let Some(&t1) = b.times.get(i + 1) else { break };
        let t0 = b.times[i];
        let missing = missing_after(i);
        if missing < 1 {
            continue;
        }
        let missing = missing as u64;
        if missing > max_frames {
            refused += missing;
            eprintln!(
                "kinspline: {file}{whose}: gap of {missing} frames ({}) from {} to {} (rows {}–{}) exceeds --max-gap {max_frames} frames: left unfilled",
                short(missing as f64 * step),
                short(t0),
                short(t1),
                b.rows[i],
                b.rows[i + 1]
            );
            continue;
        }
        let frames = frame_column.and_then(|c| frame_numbers(&b.extra[i][c], &b.extra[i + 1][c], missing));
        // Filled times at the precision the neighbours were written with (frames join).
        let decimals = decimals_of(t0).max(decimals_of(t1));
        let mut worst = (0.0, 0usize);
        for k in 1..=missing {
            let t = round_to(t0 + k as f64 * (t1 - t0) / (missing + 1) as f64, decimals);
            let spline = splines.get(missing as usize).expect("a spline for every gap length");
            let pose = spline.pose(t).map_err(|e| CliError::Data(e.to_string()))?;
            worst = larger(worst, outside_range(&range, &pose.translation.vector));
            let mut extra = vec![String::new(); table.extra_columns.len()];
            if let (Some(c), Some(f)) = (frame_column, frames) {
                extra[c] = (f + k as i64).to_string();
            }
            rows.push(Row { t, pose, extra, filled: true });
            filled += 1;
        }
        if worst.0 > 0.0 {
            eprintln!(
                "kinspline: warning: {file}{whose}: the fill from {} to {} leaves the measured range of {} by {} (more than {} % of its extent {}): check this gap",
                short(t0),
                short(t1),
                ["x", "y", "z"][worst.1],
                short(worst.0),
                FILL_RANGE_MARGIN * 100.0,
                short(range.1[worst.1] - range.0[worst.1])
            );
        }
    }
    eprintln!(
        "kinspline: {file}: {}{filled} frames filled, {refused} in gaps over the limit of {max_frames} frames",
        b.name.as_deref().map(|n| format!("{n}: ")).unwrap_or_default()
    );
    if b.reversed {
        rows.reverse();
    }
    Ok(rows)
}

/// The filled frames' first number: the frame before the gap, when the frames count on by one
/// across it (`after − before = missing + 1`).
fn frame_numbers(before: &str, after: &str, missing: u64) -> Option<i64> {
    let (f0, f1): (i64, i64) = (before.parse().ok()?, after.parse().ok()?);
    (f1 - f0 == missing as i64 + 1).then_some(f0)
}

/// Per axis, the smallest and largest measured translation.
fn measured_range(poses: &[Isometry3<f64>]) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for p in poses {
        lo = lo.inf(&p.translation.vector);
        hi = hi.sup(&p.translation.vector);
    }
    (lo, hi)
}

/// On its worst axis, how far `d` lies outside the measured range when that is more than
/// [`FILL_RANGE_MARGIN`] of the range's extent: (distance, axis); distance 0 otherwise.
fn outside_range(range: &(Vector3<f64>, Vector3<f64>), d: &Vector3<f64>) -> (f64, usize) {
    (0..3)
        .map(|k| {
            let distance = (range.0[k] - d[k]).max(d[k] - range.1[k]).max(0.0);
            let flagged = distance > FILL_RANGE_MARGIN * (range.1[k] - range.0[k]);
            (if flagged { distance } else { 0.0 }, k)
        })
        .fold((0.0, 0), larger)
}

/// The larger of two (distance, axis) pairs by distance.
fn larger(a: (f64, usize), b: (f64, usize)) -> (f64, usize) {
    if b.0 > a.0 {
        b
    } else {
        a
    }
}
