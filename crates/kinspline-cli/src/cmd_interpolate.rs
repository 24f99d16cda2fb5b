//! `kinspline interpolate`: keys in, interpolated poses out.
//!
//! The recipe ([`run`]): find the key tables (one, or a batch: `batch_inputs.rs`); a batch
//! goes to its driver (`batch.rs`), which runs the rest for each file. For one table: read the
//! keys, read the queries, then [`interpolate_keys`]: open the output, build every body's
//! spline, plan each body's queries (its grid or its rows of the query file, its long gaps),
//! report the bodies that failed, evaluate and write.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;

use clap::{ArgGroup, ValueEnum};
use kinspline::KinematicSpline;
use kinspline_io::table::{append_row, extend_row, header_line, read_text_column};
use kinspline_io::{
    read_column, read_pose_table, BodyTrack, Input, Output, OutputError, PoseTable, RotationForm, WriteRow,
};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rayon::prelude::*;

use crate::batch_inputs::{find_key_tables, KeyTables};
use crate::errors::{explain, write_error, CliError};
use crate::gaps::{describe, find_gaps, in_gap, median_spacing, short, Gap, GAP_FACTOR};
use crate::messages::Messages;
use crate::query_grid::{parse_step, per_segment, rate_grid, step_grid, Step};
use crate::spline_args::SplineArgs;
use crate::table_args::TableArgs;

const EXAMPLES: &str = "\
A key spacing longer than 10 × the body's median spacing is a gap: it is reported on standard
error (where and how long) and bridged by the spline unless --max-gap leaves it empty.
A parameter may decrease throughout (e.g. scans from 60° to −75° flexion): the output then
runs in the same order. With --at, a `body` column in the query file gives each row's body.

Several key tables (files, or folders: their .csv and .tsv files, sorted by name) are
interpolated in parallel with --output-dir, each into DIR/<its name>.csv; a file that fails is
reported and the others are written (exit code 1), with a closing line counting them.

Examples:
  kinspline interpolate keys.csv --rate 100 -o dense.csv
  kinspline interpolate trial1.csv trial2.csv scans/ --rate 100 --output-dir dense/
  kinspline interpolate scans.csv --by flexion_deg --step 1 --preset paper
  kinspline interpolate keys.csv --at frames.csv --velocities -o -
  kinspline interpolate sprint.csv --rate 120 --max-gap 0.1 --keep-gaps --gap-column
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

/// The usage line: the single-file form as it always was (docs/errors.md and scripts quote it);
/// clap would write `<KEYS>...`, and the batch form is in the help of KEYS and --output-dir
/// and in the examples.
const USAGE: &str = "kinspline interpolate <--at <AT>|--rate <RATE>|--step <STEP>|--per-segment <PER_SEGMENT>> <KEYS>";

#[derive(clap::Args)]
#[command(override_usage = USAGE, after_help = EXAMPLES, group(ArgGroup::new("queries").required(true).args(["at", "rate", "step", "per_segment"])))]
pub struct Args {
    /// Pose table with the keys (`-` for standard input); or, with --output-dir, several
    /// tables and folders (a folder's .csv and .tsv files, sorted by name, not its subfolders).
    #[arg(required = true, value_name = "KEYS")]
    pub keys: Vec<String>,
    /// Query parameters: a CSV file with a `time` column (or the `--by` column), and optionally
    /// a `body` column naming each row's body.
    #[arg(long)]
    pub at: Option<String>,
    /// Queries at this rate (per parameter unit, e.g. Hz) from each body's first key: times
    /// i / rate exactly.
    #[arg(long)]
    pub rate: Option<f64>,
    /// Queries at this parameter step from each body's first key, rounded to the decimals of
    /// the step and of the first key (`--step 0.1` writes 0.3, not 0.30000000000000004).
    #[arg(long, value_parser = parse_step)]
    pub step: Option<Step>,
    /// This many equal steps in every segment (the keys included).
    #[arg(long)]
    pub per_segment: Option<usize>,
    /// Name of the parameter column (e.g. a flexion angle), in the keys and the query file.
    #[arg(long, default_value = "time")]
    pub by: String,
    /// Output file (`-` for standard output).
    #[arg(short, long, default_value = "-")]
    pub output: String,
    /// Interpolate every key table given into this folder (created if missing), in parallel:
    /// one output each, DIR/<the input's name without its extension>.csv.
    #[arg(long, value_name = "DIR", conflicts_with = "output")]
    pub output_dir: Option<PathBuf>,
    /// Add angular velocity (wx,wy,wz; space frame, rad per parameter unit) and linear velocity (vx,vy,vz).
    #[arg(long)]
    pub velocities: bool,
    /// Add angular acceleration (alphax,alphay,alphaz; space frame, rad per parameter unit²) and
    /// the body origin's linear acceleration (ax,ay,az), analytic in every mode: exact inside a
    /// segment; at a key the segment it starts (the C¹ modes' accelerations jump at keys, see
    /// `kinspline continuity`), in every mode (re-timed by `--sync` or not).
    #[arg(long)]
    pub accelerations: bool,
    /// Angular velocity and acceleration in the body frame (Rᵀω, Rᵀω̇) instead of the space frame.
    #[arg(long)]
    pub body_frame: bool,
    /// Rotation form of the output.
    #[arg(long, value_enum, default_value = "same")]
    pub rotation_form: Form,
    /// Leave out queries outside a body's range instead of failing (multi-body tables).
    #[arg(long)]
    pub skip_outside: bool,
    /// With a multi-body table, write the bodies that work when others fail (bad rows, too
    /// few keys, build errors, queries out of range); the failed ones are listed, exit code 1.
    #[arg(long)]
    pub keep_going: bool,
    /// Leave key spacings longer than this (parameter units) empty instead of bridging them:
    /// the queries inside are left out (or NaN with --keep-gaps).
    #[arg(long)]
    pub max_gap: Option<f64>,
    /// With --max-gap: write the queries inside a gap as rows of NaN instead of leaving them out.
    #[arg(long, requires = "max_gap")]
    pub keep_gaps: bool,
    /// Add a `gap` column: 1 where the row lies inside a gap (bridged or NaN), 0 where keys
    /// support it.
    #[arg(long)]
    pub gap_column: bool,
    #[command(flatten)]
    pub table: TableArgs,
    /// Do not print the automatic choice (one line per body on standard error), nor a batch's
    /// closing line when every file was written.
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

/// The `--at` file: its values with their rows, and each row's body if it has that column.
pub(crate) struct Queries {
    pub input: Input,
    values: Vec<(f64, usize)>,
    bodies: Option<Vec<String>>,
}

/// One body ready to write: its keys, spline, queries and gaps.
struct Plan<'a> {
    track: &'a BodyTrack,
    spline: KinematicSpline,
    queries: Vec<f64>,
    gaps: Vec<Gap>,
}

/// A body that failed, by its index in the table.
pub(crate) type Failure = (usize, CliError);

pub fn run(a: Args) -> Result<(), CliError> {
    check_arguments(&a)?;
    let keys_in = match find_key_tables(&a.keys, a.output_dir.as_deref())? {
        KeyTables::One(keys) => keys,
        KeyTables::Batch { files, dir } => return crate::batch::run(&a, files, &dir),
    };
    let messages = Messages::Stderr;
    let table = read_keys(&a, &keys_in, &keys_in.display_name(), &messages)?;
    let queries = read_queries(&a)?;
    interpolate_keys(&a, &keys_in, &table, queries.as_ref(), |inputs| Output::create(&a.output, inputs), &messages)
}

/// One key table interpolated into the output `open_output` opens (given the inputs it must
/// not overwrite), its messages said to `messages`.
pub(crate) fn interpolate_keys(
    a: &Args,
    keys: &Input,
    table: &PoseTable,
    queries: Option<&Queries>,
    open_output: impl FnOnce(&[&Input]) -> Result<Output, OutputError>,
    messages: &Messages,
) -> Result<(), CliError> {
    let file = keys.display_name();
    check_query_bodies(queries, table, &file)?;
    let mut inputs = vec![keys];
    if let Some(q) = queries {
        inputs.push(&q.input);
    }
    let out = open_output(&inputs)?;
    let report = ChoiceReport { quiet: a.quiet, explain: a.explain };
    let (splines, mut failures) = build_splines(&a.spline, table, &file, report, messages);
    let plans = plan_bodies(a, table, splines, queries, &mut failures);
    report_failures(a.keep_going, failures, table.bodies.len(), messages)?;
    let failed = table.bodies.len() - plans.len();
    for p in &plans {
        warn_gaps(a, &file, p, messages);
    }
    write_rows(a, table, &plans, out, messages.live())?;
    if failed > 0 {
        return Err(CliError::Data(format!("{failed} of the bodies failed (listed above); the others were written")));
    }
    Ok(())
}

/// The option values clap cannot check.
fn check_arguments(a: &Args) -> Result<(), CliError> {
    a.spline.options()?;
    for (name, v) in [("--rate", a.rate), ("--max-gap", a.max_gap)] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(CliError::Usage(format!("{name} {v} must be a positive number")));
            }
        }
    }
    if a.per_segment == Some(0) {
        return Err(CliError::Usage("--per-segment must be at least 1".into()));
    }
    Ok(())
}

/// The key table, each body's reading errors kept with the body (so that --keep-going can
/// write the others), with its warnings said.
pub(crate) fn read_keys(a: &Args, input: &Input, file: &str, messages: &Messages) -> Result<PoseTable, CliError> {
    read_table(input, file, &kinspline_io::TableOptions { per_body_errors: true, ..a.table.options(&a.by)? }, messages)
}

/// Reads a pose table with the reader's errors (file, row, column), its warnings said to
/// `messages`. Shared with `kinspline view`.
pub(crate) fn read_table(
    input: &Input,
    file: &str,
    options: &kinspline_io::TableOptions,
    messages: &Messages,
) -> Result<PoseTable, CliError> {
    let table = read_pose_table(&input.read_all()?, file, options)?;
    crate::table_warnings::warn(&table, file, messages);
    Ok(table)
}

/// The `--at` file (read once, for every key table of a batch).
pub(crate) fn read_queries(a: &Args) -> Result<Option<Queries>, CliError> {
    let Some(at) = a.at.as_deref() else { return Ok(None) };
    let input = Input::parse(at);
    let name = input.display_name();
    let bytes = input.read_all()?;
    let values = read_column(&bytes, &name, &a.by)?;
    let bodies = read_text_column(&bytes, "body");
    Ok(Some(Queries { input, values, bodies }))
}

/// The query file's `body` column checked against the keys' bodies.
fn check_query_bodies(queries: Option<&Queries>, table: &PoseTable, keys: &str) -> Result<(), CliError> {
    let Some(Queries { input, values, bodies: Some(b) }) = queries else { return Ok(()) };
    let name = input.display_name();
    if !table.has_body {
        return Err(CliError::Usage(format!(
            "{name} has a body column but {keys} has none: drop the column, or give keys with a body column"
        )));
    }
    let known: Vec<&str> = table.bodies.iter().filter_map(|t| t.name.as_deref()).collect();
    if let Some((body, (_, row))) = b.iter().zip(values).find(|(b, _)| !known.contains(&b.as_str())) {
        return Err(CliError::Data(format!(
            "{name}:{row}: body '{body}' is not in {keys} (its bodies: {})",
            known.join(", ")
        )));
    }
    Ok(())
}

/// Every body's spline, built on all threads (every bad body is reported, not only the
/// first), or the body's failure.
pub(crate) fn build_splines(
    spline: &SplineArgs,
    table: &PoseTable,
    file: &str,
    report: ChoiceReport,
    messages: &Messages,
) -> (Vec<Option<KinematicSpline>>, Vec<Failure>) {
    type Built = (KinematicSpline, Option<kinspline::selection::Choice>);
    let built: Vec<Result<Built, CliError>> = table
        .bodies
        .par_iter()
        .map(|b| {
            if let Some(e) = &b.error {
                return Err(CliError::Data(e.to_string()));
            }
            let fail = |e: kinspline::Error| explain(&e, file, b.name.as_deref(), &b.rows);
            let (options, choice) = spline.resolve_explained(&b.times, &b.poses).map_err(fail)?;
            Ok((KinematicSpline::new(&b.times, &b.poses, &options).map_err(fail)?, choice))
        })
        .collect();
    let mut failures = Vec::new();
    let splines = table
        .bodies
        .iter()
        .zip(built)
        .enumerate()
        .map(|(i, (b, result))| match result {
            Ok((s, choice)) => {
                report_choice(file, b, choice, report, messages);
                Some(s)
            }
            Err(e) => {
                failures.push((i, e));
                None
            }
        })
        .collect();
    (splines, failures)
}

/// Whether to print the default's choice per body, and its cross-validation table.
#[derive(Clone, Copy)]
pub(crate) struct ChoiceReport {
    pub quiet: bool,
    pub explain: bool,
}

/// The configuration the default chose for a body: one line on standard error unless quiet (so
/// it reaches batch logs), with `--explain` its cross-validation table.
fn report_choice(
    file: &str,
    b: &BodyTrack,
    choice: Option<kinspline::selection::Choice>,
    report: ChoiceReport,
    messages: &Messages,
) {
    if let Some(c) = choice.filter(|_| !report.quiet) {
        let body = b.name.as_deref().map(|n| format!(" body {n}")).unwrap_or_default();
        messages.say(format_args!("{file}{body}: configuration chosen by cross-validation: {}", c.name));
        if report.explain {
            messages.continue_with(&explain_table(&c));
        }
    }
}

/// Each built body's queries and gaps; a body whose queries fall outside its range (without
/// --clamp or --skip-outside) fails here, before anything is written.
fn plan_bodies<'a>(
    a: &Args,
    table: &'a PoseTable,
    splines: Vec<Option<KinematicSpline>>,
    queries: Option<&Queries>,
    failures: &mut Vec<Failure>,
) -> Vec<Plan<'a>> {
    let mut plans = Vec::new();
    for (i, (track, spline)) in table.bodies.iter().zip(splines).enumerate() {
        let Some(spline) = spline else { continue };
        let (lo, hi) = spline.range();
        let mut q = match queries {
            Some(q) => body_queries(q, track.name.as_deref()),
            None => grid(&spline, a, track),
        };
        if a.skip_outside {
            q.retain(|t| (lo..=hi).contains(t));
        } else if !a.spline.clamp {
            if let Some(&t) = q.iter().find(|t| !(lo..=hi).contains(*t)) {
                let e = kinspline::Error::OutOfRange { t, start: lo, end: hi };
                failures.push((i, query_error(&e, queries, track.name.as_deref())));
                continue;
            }
        }
        let limit = a.max_gap.unwrap_or(GAP_FACTOR * median_spacing(&track.times));
        let gaps = find_gaps(&track.times, &track.rows, limit);
        if a.max_gap.is_some() && !a.keep_gaps {
            q.retain(|&t| !in_gap(&gaps, t));
        }
        plans.push(Plan { track, spline, queries: q, gaps });
    }
    plans
}

/// The query file's values for one body: every row, or the rows naming it.
fn body_queries(q: &Queries, body: Option<&str>) -> Vec<f64> {
    match (&q.bodies, body) {
        (Some(names), Some(b)) => {
            q.values.iter().zip(names).filter(|(_, n)| n.as_str() == b).map(|(v, _)| v.0).collect()
        }
        _ => q.values.iter().map(|v| v.0).collect(),
    }
}

/// Fails unless every body worked, or --keep-going and some did (then lists the failed ones,
/// in the table's order).
pub(crate) fn report_failures(
    keep_going: bool,
    mut failures: Vec<Failure>,
    bodies: usize,
    messages: &Messages,
) -> Result<(), CliError> {
    let count = failures.len();
    if count == 0 {
        return Ok(());
    }
    failures.sort_by_key(|f| f.0);
    let mut failures: Vec<CliError> = failures.into_iter().map(|f| f.1).collect();
    if count == 1 && bodies == 1 {
        return Err(failures.remove(0));
    }
    let ok = bodies - count;
    let summary = format!(
        "{count} of {bodies} bodies failed:\n  {}",
        failures.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n  ")
    );
    if !keep_going || ok == 0 {
        let hint =
            if ok > 0 { format!("\n(the other {ok} are fine: --keep-going writes them)") } else { String::new() };
        return Err(CliError::Data(format!("{summary}{hint}")));
    }
    messages.say(format_args!("{summary}\n(--keep-going: writing the other {ok})"));
    Ok(())
}

/// The warning for a body's gaps: where, how long, and what was done with them.
fn warn_gaps(a: &Args, file: &str, p: &Plan<'_>, messages: &Messages) {
    if p.gaps.is_empty() {
        return;
    }
    let whose = p.track.name.as_deref().map(|n| format!(" (body {n})")).unwrap_or_default();
    let rule = match a.max_gap {
        Some(m) => format!("longer than --max-gap {}", short(m)),
        None => format!("longer than {GAP_FACTOR} × the median key spacing {}", short(median_spacing(&p.track.times))),
    };
    let action = match (a.max_gap.is_some(), a.keep_gaps) {
        (false, _) => "bridged by the spline with nothing measured in them (--max-gap DT leaves them empty)",
        (true, false) => "left empty (their queries are left out)",
        (true, true) => "written as NaN rows",
    };
    messages.say(format_args!(
        "warning: {file}{whose}: {} gap(s) {rule}: {}; {action}",
        p.gaps.len(),
        describe(&p.gaps)
    ));
}

/// How the rows are written.
struct RowFormat<'a> {
    body: Option<&'a str>,
    form: RotationForm,
    velocities: bool,
    /// Angular and linear acceleration columns after the pose (and velocities).
    accelerations: bool,
    /// Angular velocity and acceleration in the body frame.
    body_frame: bool,
    gaps: &'a [Gap],
    nan_in_gaps: bool,
    gap_column: bool,
}

/// The output's rotation form.
fn output_form(a: &Args, table: &PoseTable) -> RotationForm {
    match a.rotation_form {
        Form::Same => table.form,
        Form::Quaternion => RotationForm::Quaternion,
        Form::Matrix => RotationForm::Matrix,
        Form::Homogeneous => RotationForm::Homogeneous,
    }
}

/// Evaluates and writes every planned body: chunks are evaluated and formatted on all threads
/// while a writer thread writes the previous ones, in order; commits the output. A progress bar
/// is drawn for a long output if `progress` and standard error is a terminal.
fn write_rows(
    a: &Args,
    table: &PoseTable,
    plans: &[Plan<'_>],
    mut out: Output,
    progress: bool,
) -> Result<(), CliError> {
    let form = output_form(a, table);
    let total: usize = plans.iter().map(|p| p.queries.len()).sum();
    let bar = (progress && std::io::stderr().is_terminal() && total >= PROGRESS_MIN_ROWS).then(|| {
        let b = indicatif::ProgressBar::new(total as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} rows {eta}").expect("valid template"),
        );
        b
    });
    let name = out.name().to_string();
    let gap = if a.gap_column { ",gap" } else { "" };
    let accelerations = if a.accelerations { ",alphax,alphay,alphaz,ax,ay,az" } else { "" };
    writeln!(out, "{}{accelerations}{gap}", header_line(&table.parameter, form, table.has_body, a.velocities))
        .map_err(|e| write_error(&name, e))?;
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
        'bodies: for p in plans {
            let rf = RowFormat {
                body: p.track.name.as_deref(),
                form,
                velocities: a.velocities,
                accelerations: a.accelerations,
                body_frame: a.body_frame,
                gaps: &p.gaps,
                nan_in_gaps: a.keep_gaps,
                gap_column: a.gap_column,
            };
            for chunk in p.queries.chunks(CHUNK) {
                let texts = match format_chunk(&p.spline, chunk, &rf) {
                    Ok(t) => t,
                    Err(e) => {
                        failed = Some(CliError::Data(format!("{e}")));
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
    Ok(())
}

/// A pose of NaNs: a query inside a gap left empty.
fn nan_pose() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(f64::NAN, f64::NAN, f64::NAN),
        UnitQuaternion::new_unchecked(Quaternion::new(f64::NAN, f64::NAN, f64::NAN, f64::NAN)),
    )
}

/// The rows of `chunk` evaluated and formatted on all threads, as texts in order.
fn format_chunk(spline: &KinematicSpline, chunk: &[f64], rf: &RowFormat<'_>) -> Result<Vec<Vec<u8>>, kinspline::Error> {
    let nan = nan_pose();
    let nan_vector = Vector3::repeat(f64::NAN);
    chunk
        .par_chunks(PAR_ROWS)
        .map(|ts| {
            let mut text = Vec::with_capacity(ts.len() * 160);
            let mut push = |t: f64,
                            pose: &Isometry3<f64>,
                            velocity: Option<(Vector3<f64>, Vector3<f64>)>|
             -> Result<(), kinspline::Error> {
                let inside = !rf.gaps.is_empty() && in_gap(rf.gaps, t);
                let empty = inside && rf.nan_in_gaps;
                let (pose, velocity) =
                    if empty { (&nan, velocity.map(|_| (nan_vector, nan_vector))) } else { (pose, velocity) };
                let to_frame = |w: Vector3<f64>| if rf.body_frame { pose.rotation.inverse() * w } else { w };
                let velocity = velocity.map(|(w, v)| (to_frame(w), v));
                append_row(&mut text, rf.form, &WriteRow { body: rf.body, t, pose, velocity });
                if rf.accelerations {
                    let acc = if empty { None } else { spline.acceleration(t)? };
                    let alpha = acc.map_or(nan_vector, |x| to_frame(x.angular));
                    let linear = acc.and_then(|x| x.linear).unwrap_or(nan_vector);
                    extend_row(&mut text, &[alpha.x, alpha.y, alpha.z, linear.x, linear.y, linear.z]);
                }
                if rf.gap_column {
                    text.pop();
                    text.extend_from_slice(if inside { b",1\n" } else { b",0\n" });
                }
                Ok(())
            };
            if rf.velocities {
                for (s, &t) in spline.samples(ts)?.iter().zip(ts) {
                    push(t, &s.pose, Some((s.angular_velocity, s.linear_velocity)))?;
                }
            } else {
                for (p, &t) in spline.poses(ts)?.iter().zip(ts) {
                    push(t, p, None)?;
                }
            }
            Ok(text)
        })
        .collect()
}

/// The query grid of `--rate`, `--step` or `--per-segment`, from the body's first key as
/// written (so a decreasing parameter gives a decreasing grid).
fn grid(s: &KinematicSpline, a: &Args, track: &BodyTrack) -> Vec<f64> {
    if let Some(n) = a.per_segment {
        return per_segment(s.knots(), n, track.reversed);
    }
    let (lo, hi) = s.range();
    let first = if track.reversed { hi } else { lo };
    match (a.step, a.rate) {
        (Some(step), _) => step_grid(lo, hi, first, step),
        (None, Some(rate)) => rate_grid(lo, hi, first, rate),
        (None, None) => unreachable!("clap requires one query option"),
    }
}

/// A query out of range in terms of the `--at` file: the first row with that value.
fn query_error(e: &kinspline::Error, queries: Option<&Queries>, body: Option<&str>) -> CliError {
    let whose = body.map(|b| format!(" of body '{b}'")).unwrap_or_default();
    if let (kinspline::Error::OutOfRange { t, start, end }, Some(q)) = (e, queries) {
        let row = q.values.iter().find(|c| c.0 == *t).map(|c| c.1).unwrap_or(0);
        return CliError::Data(format!(
            "{}:{row}: query {t} is outside the range [{start}, {end}]{whose} (use --clamp or --skip-outside)",
            q.input.display_name()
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
    let mut s = format!(
        "  {} left-out keys; excursion: the curve's largest distance from the geodesic between keys around near-repeated parameter values, over the largest key step nearby (above {} a part is not chosen)\n  {:<18} {:>14} {:>14} {:>11}\n",
        c.folds,
        kinspline::excursion::EXCURSION_LIMIT,
        "candidate",
        "rotation (°)",
        "translation",
        "excursion"
    );
    for sc in &c.scores {
        let mut mark = String::new();
        if sc.name == c.rotation_from {
            mark.push_str("  ← rotation");
        }
        if sc.name == c.translation_from {
            mark.push_str("  ← translation");
        }
        let e = sc.excursion;
        s.push_str(&format!(
            "  {:<18} {:>14.6} {:>14.6e} {:>5.2}/{:<5.2}{mark}\n",
            sc.name,
            sc.rotation.to_degrees(),
            sc.translation,
            e.rotation,
            e.translation
        ));
    }
    if c.segments_untested {
        s.push_str(&format!(
            "  {} of {} left-out keys test the curve inside a segment (the others sit next to a near-repeated twin): too few to choose by, plain interpolation (rounded) for both parts, the origin along the screw motion between the poses\n",
            c.segment_folds, c.folds
        ));
    }
    for (part, moved) in [("rotation", c.plain_at_the_keys_spacing.0), ("translation", c.plain_at_the_keys_spacing.1)] {
        if moved {
            s.push_str(&format!("  {part}: plain interpolation (rounded), the better predictor at the keys' own spacing (extrapolated from one and two left-out keys)\n"));
        }
    }
    if c.c1_at_the_keys_spacing {
        s.push_str(&format!("  rotation: {} (C¹) in place of the C² spline the scores chose, the better predictor at the keys' own spacing (mean square error extrapolated from one and two left-out keys)\n", c.rotation_from));
    }
    for (part, overruled) in [("rotation", c.excursion_overruled.0), ("translation", c.excursion_overruled.1)] {
        if overruled {
            s.push_str(&format!(
                "  {part}: taken beyond the excursion limit: at least {} left-out keys test the curve inside segments, and it wins there clearly\n",
                kinspline::selection::FEW_FOLDS
            ));
        }
    }
    s
}
