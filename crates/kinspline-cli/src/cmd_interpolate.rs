//! `kinspline interpolate`: keys in, interpolated poses out.

use std::io::{IsTerminal, Write};

use clap::{ArgGroup, ValueEnum};
use kinspline::KinematicSpline;
use kinspline_io::table::{append_row, header_line};
use kinspline_io::{read_column, read_pose_table, Input, Output, RotationForm, TableOptions, WriteRow};
use rayon::prelude::*;

use crate::errors::{explain, write_error, CliError};
use crate::spline_args::SplineArgs;

const EXAMPLES: &str = "\
Examples:
  kinspline interpolate keys.csv --rate 100 -o dense.csv
  kinspline interpolate scans.csv --by flexion_deg --step 1 --preset paper
  kinspline interpolate keys.csv --at frames.csv --velocities -o -
  cat keys.csv | kinspline interpolate - --per-segment 10 > out.csv";

/// Output rotation form.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Form {
    /// The input table's form.
    Same,
    /// qw,qx,qy,qz (scalar first).
    Quaternion,
    /// r11..r33.
    Matrix,
    /// m11..m44.
    Homogeneous,
}

#[derive(clap::Args)]
#[command(after_help = EXAMPLES, group(ArgGroup::new("queries").required(true).args(["at", "rate", "step", "per_segment"])))]
pub struct Args {
    /// Pose table with the keys (`-` for standard input).
    pub keys: String,
    /// Query parameters: a CSV file with a `time` column (or the `--by` column).
    #[arg(long)]
    pub at: Option<String>,
    /// Queries at this rate (per parameter unit, e.g. Hz) from each body's first key.
    #[arg(long)]
    pub rate: Option<f64>,
    /// Queries at this parameter step from each body's first key.
    #[arg(long)]
    pub step: Option<f64>,
    /// This many equal steps in every segment (the keys included).
    #[arg(long)]
    pub per_segment: Option<usize>,
    /// Name of the parameter column (e.g. a flexion angle), in the keys and the query file.
    #[arg(long, default_value = "time")]
    pub by: String,
    /// Output file (`-` for standard output).
    #[arg(short, long, default_value = "-")]
    pub output: String,
    /// Add angular velocity (wx,wy,wz; space frame, rad per parameter unit) and linear velocity (vx,vy,vz).
    #[arg(long)]
    pub velocities: bool,
    /// Rotation form of the output.
    #[arg(long, value_enum, default_value = "same")]
    pub rotation_form: Form,
    /// Leave out queries outside a body's range instead of failing (multi-body tables).
    #[arg(long)]
    pub skip_outside: bool,
    /// With a multi-body table, write the bodies that work when others fail (exit code 1 still).
    #[arg(long)]
    pub keep_going: bool,
    /// Do not print the automatic choice (one line per body on standard error).
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Print the automatic choice's cross-validation table per body on standard error
    /// (candidate, mean rotation and translation error at the left-out keys, folds).
    #[arg(long, conflicts_with = "quiet")]
    pub explain: bool,
    #[command(flatten)]
    pub spline: SplineArgs,
}

/// Evaluation chunk: bounds memory whatever the output size (≈ 10 MB of text at a time).
const CHUNK: usize = 1 << 16;

/// Rows per parallel work item inside a chunk.
const PAR_ROWS: usize = 4096;

/// Formatted chunks waiting for the writer thread: two keep it busy while the next is made,
/// and bound the memory held (a chunk is ~10 MB of text).
const WRITE_QUEUE: usize = 2;

/// Outputs with more rows than this get a progress bar on a terminal.
const PROGRESS_MIN_ROWS: usize = 200_000;

pub fn run(a: Args) -> Result<(), CliError> {
    a.spline.options()?;
    let keys_in = Input::parse(&a.keys);
    let file = keys_in.display_name();
    let table = read_pose_table(&keys_in.read_all()?, &file, &TableOptions { parameter: a.by.clone() })?;
    if table.normalised > 0 {
        eprintln!(
            "kinspline: warning: {file}: {} quaternion(s) normalised (norm within {:e} of 1)",
            table.normalised,
            kinspline_io::table::QUATERNION_NORM_TOLERANCE
        );
    }
    if table.orthonormalised > 0 {
        eprintln!(
            "kinspline: warning: {file}: {} rotation matrix(es) replaced by the nearest rotation",
            table.orthonormalised
        );
    }
    for (name, v) in [("--rate", a.rate), ("--step", a.step)] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(CliError::Usage(format!("{name} {v} must be a positive number")));
            }
        }
    }
    if a.per_segment == Some(0) {
        return Err(CliError::Usage("--per-segment must be at least 1".into()));
    }
    let at_in = a.at.as_deref().map(Input::parse);
    let at: Option<Vec<(f64, usize)>> = match &at_in {
        Some(i) => Some(read_column(&i.read_all()?, &i.display_name(), &a.by)?),
        None => None,
    };
    let mut inputs = vec![&keys_in];
    if let Some(i) = &at_in {
        inputs.push(i);
    }
    let mut out = Output::create(&a.output, &inputs)?;
    let form = match a.rotation_form {
        Form::Same => table.form,
        Form::Quaternion => RotationForm::Quaternion,
        Form::Matrix => RotationForm::Matrix,
        Form::Homogeneous => RotationForm::Homogeneous,
    };
    // Build every spline first, on all threads: a bad body fails before anything is written,
    // and every bad body is reported, not only the first (messages in the table's order).
    type Built = (KinematicSpline, Option<kinspline::selection::Choice>);
    let built: Vec<Result<Built, kinspline::Error>> = table
        .bodies
        .par_iter()
        .map(|b| {
            let (options, choice) = a.spline.resolve_explained(&b.times, &b.poses)?;
            Ok((KinematicSpline::new(&b.times, &b.poses, &options)?, choice))
        })
        .collect();
    let mut splines = Vec::with_capacity(table.bodies.len());
    let mut failures = Vec::new();
    for (b, result) in table.bodies.iter().zip(built) {
        match result {
            Ok((s, choice)) => {
                if let Some(c) = choice.filter(|_| !a.quiet) {
                    let body = b.name.as_deref().map(|n| format!(" body {n}")).unwrap_or_default();
                    eprintln!("kinspline: {file}{body}: configuration chosen by cross-validation: {}", c.name);
                    if a.explain {
                        eprint!("{}", explain_table(&c));
                    }
                }
                splines.push(Some(s));
            }
            Err(e) => {
                failures.push(explain(&e, &file, b.name.as_deref(), &b.rows));
                splines.push(None);
            }
        }
    }
    if failures.len() == 1 && splines.len() == 1 {
        return Err(failures.remove(0));
    }
    if !failures.is_empty() {
        let ok = splines.iter().filter(|s| s.is_some()).count();
        let summary = format!(
            "{} of {} bodies failed:\n  {}",
            failures.len(),
            splines.len(),
            failures.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n  ")
        );
        if !a.keep_going || ok == 0 {
            let hint =
                if ok > 0 { format!("\n(the other {ok} are fine: --keep-going writes them)") } else { String::new() };
            return Err(CliError::Data(format!("{summary}{hint}")));
        }
        eprintln!("kinspline: {summary}\n(--keep-going: writing the other {ok})");
    }
    let bodies: Vec<(&kinspline_io::BodyTrack, KinematicSpline)> =
        table.bodies.iter().zip(splines).filter_map(|(b, s)| s.map(|s| (b, s))).collect();
    let queries: Vec<Vec<f64>> = bodies
        .iter()
        .map(|(_, s)| match &at {
            Some(q) => {
                let (lo, hi) = s.range();
                q.iter().map(|&(t, _)| t).filter(|t| !a.skip_outside || (lo..=hi).contains(t)).collect()
            }
            None => grid(s, &a),
        })
        .collect();
    let total: usize = queries.iter().map(Vec::len).sum();
    let bar = (std::io::stderr().is_terminal() && total >= PROGRESS_MIN_ROWS).then(|| {
        let b = indicatif::ProgressBar::new(total as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} rows {eta}").expect("valid template"),
        );
        b
    });
    let name = out.name().to_string();
    writeln!(out, "{}", header_line(&table.parameter, form, table.has_body, a.velocities))
        .map_err(|e| write_error(&name, e))?;
    // Chunks are evaluated and formatted on all threads while a writer thread writes the
    // previous ones, in order.
    let out = std::thread::scope(|scope| -> Result<Output, CliError> {
        let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<Vec<u8>>>(WRITE_QUEUE);
        let writer = scope.spawn(move || -> std::io::Result<Output> {
            for texts in rx {
                for text in texts {
                    out.write_all(&text)?;
                }
            }
            Ok(out)
        });
        let mut failed = None;
        'bodies: for ((body, spline), q) in bodies.iter().zip(&queries) {
            for chunk in q.chunks(CHUNK) {
                let texts = match format_chunk(spline, chunk, body.name.as_deref(), form, a.velocities) {
                    Ok(t) => t,
                    Err(e) => {
                        failed = Some(query_error(&e, at.as_deref(), at_in.as_ref(), body.name.as_deref()));
                        break 'bodies;
                    }
                };
                if tx.send(texts).is_err() {
                    break 'bodies; // The writer stopped on an error, reported below.
                }
                if let Some(b) = &bar {
                    b.inc(chunk.len() as u64);
                }
            }
        }
        drop(tx);
        let written = writer.join().expect("the writer thread does not panic");
        if let Some(e) = failed {
            return Err(e);
        }
        written.map_err(|e| write_error(&name, e))
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    out.commit()?;
    if !failures.is_empty() {
        return Err(CliError::Data(format!(
            "{} of the bodies failed (listed above); the others were written",
            failures.len()
        )));
    }
    Ok(())
}

/// The rows of `chunk` evaluated and formatted on all threads, as texts in order.
fn format_chunk(
    spline: &KinematicSpline,
    chunk: &[f64],
    body: Option<&str>,
    form: RotationForm,
    velocities: bool,
) -> Result<Vec<Vec<u8>>, kinspline::Error> {
    chunk
        .par_chunks(PAR_ROWS)
        .map(|ts| {
            let mut text = Vec::with_capacity(ts.len() * 160);
            let mut push = |t: f64, pose: &nalgebra::Isometry3<f64>, velocity| {
                append_row(&mut text, form, &WriteRow { body, t, pose, velocity });
            };
            if velocities {
                for (s, &t) in spline.samples(ts)?.iter().zip(ts) {
                    push(t, &s.pose, Some((s.angular_velocity, s.linear_velocity)));
                }
            } else {
                for (p, &t) in spline.poses(ts)?.iter().zip(ts) {
                    push(t, p, None);
                }
            }
            Ok(text)
        })
        .collect()
}

/// The query grid of `--rate`, `--step` or `--per-segment`.
fn grid(s: &KinematicSpline, a: &Args) -> Vec<f64> {
    if let Some(n) = a.per_segment {
        let k = s.knots();
        let mut g: Vec<f64> =
            k.windows(2).flat_map(|w| (0..n).map(move |j| w[0] + (w[1] - w[0]) * j as f64 / n as f64)).collect();
        g.push(k[k.len() - 1]);
        return g;
    }
    let step = a.step.or(a.rate.map(|r| 1.0 / r)).expect("clap requires one query option");
    s.uniform_parameters(step)
}

/// A query error in terms of the `--at` file (`at`: its values and rows): the first row with
/// the value out of range (values are evaluated in order, so it is the one that failed).
fn query_error(
    e: &kinspline::Error,
    at: Option<&[(f64, usize)]>,
    input: Option<&Input>,
    body: Option<&str>,
) -> CliError {
    let whose = body.map(|b| format!(" of body '{b}'")).unwrap_or_default();
    if let (kinspline::Error::OutOfRange { t, start, end }, Some(input), Some(at)) = (e, input, at) {
        let row = at.iter().find(|c| c.0 == *t).map(|c| c.1).unwrap_or(0);
        return CliError::Data(format!(
            "{}:{row}: query {t} is outside the range [{start}, {end}]{whose} (use --clamp or --skip-outside)",
            input.display_name()
        ));
    }
    CliError::Data(format!("{e}{whose}"))
}

/// The cross-validation table of an automatic choice: candidate, mean rotation error (°) and
/// translation error at the left-out keys, and which parts were taken.
fn explain_table(c: &kinspline::selection::Choice) -> String {
    if c.scores.is_empty() {
        return "  (no cross-validation: fixed choice)\n".into();
    }
    let mut s =
        format!("  {} left-out keys\n  {:<18} {:>14} {:>14}\n", c.folds, "candidate", "rotation (°)", "translation");
    for sc in &c.scores {
        let mut mark = String::new();
        if sc.name == c.rotation_from {
            mark.push_str("  ← rotation");
        }
        if sc.name == c.translation_from {
            mark.push_str("  ← translation");
        }
        s.push_str(&format!("  {:<18} {:>14.6} {:>14.6e}{mark}\n", sc.name, sc.rotation.to_degrees(), sc.translation));
    }
    s
}
