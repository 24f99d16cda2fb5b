//! `kinspline plot`: figures of an interpolation (SVG or PNG by the output's extension).

use std::path::{Path, PathBuf};

use clap::Subcommand;
use kinspline::KinematicSpline;
use kinspline_io::output::write_atomically;
use kinspline_io::{read_pose_table, BodyTrack, Input, TableOptions};
use kinspline_plot::data::{dense_between, ham_points};
use kinspline_plot::ham::HamFigure;
use kinspline_plot::path::PathFigure;
use kinspline_plot::velocity::VelocityFigure;
use kinspline_plot::{auto_every, ordinal, render, Figure, Format, MAX_MARKED_KEYS};

use crate::errors::{explain, CliError};
use crate::spline_args::SplineArgs;

const EXAMPLES: &str = "\
Examples:
  kinspline plot ham keys.csv --gold gold.csv --unit mm -o ham.svg
  kinspline plot path keys.csv --spacing 0.05 --unit mm -o path.png
  kinspline plot velocity keys.csv --preset paper -o velocity.svg
  kinspline plot path trial.csv --from 2 --to 4 --every 3 --title 'Right forearm' -o fig2.svg
  kinspline plot ham keys.csv --size 2400x1800 --dpi 300 -o ham.png
  kinspline validate gold.csv --decimate 5 --plot figures/";

#[derive(clap::Args)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    #[command(subcommand)]
    pub figure: Kind,
}

#[derive(Subcommand)]
pub enum Kind {
    /// φ, t_ham, axis direction n and axis location Q_L against the parameter (keys as dots, interpolation as a line, gold dashed).
    Ham {
        #[command(flatten)]
        common: Common,
        /// A gold-standard pose table to draw dashed.
        #[arg(long)]
        gold: Option<String>,
    },
    /// Fig. 2-style orthographic and oblique views: key triads in colour, interpolated poses in grey, helical axes.
    Path {
        #[command(flatten)]
        common: Common,
        /// Parameter spacing of the grey interpolated poses (default: 4 per segment).
        #[arg(long)]
        spacing: Option<f64>,
        /// Length of the triad arms (default: 8 % of the path's extent).
        #[arg(long)]
        triad: Option<f64>,
    },
    /// Angular velocity components and magnitude, knots marked.
    Velocity {
        #[command(flatten)]
        common: Common,
    },
}

#[derive(clap::Args)]
pub struct Common {
    /// Pose table with the keys (`-` for standard input).
    pub keys: String,
    /// Output file: `.svg` or `.png`.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Figure size in pixels, WIDTHxHEIGHT. Text, lines and margins scale with it (the figure
    /// looks the same at any size), unless --dpi is given.
    #[arg(long, default_value = "1200x900", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Resolution for print (dots per inch, 50–2400): written into the file (the PNG's pHYs,
    /// the SVG's width and height in inches) and text drawn at its size in points for it
    /// (labels 11¼ pt), so `--size 2400x1800 --dpi 300` is an 8 × 6 in figure. A size too
    /// small for that text is refused.
    #[arg(long, value_parser = parse_dpi)]
    pub dpi: Option<f64>,
    /// Figure title (default: what is drawn, the input file's name without its directory and
    /// extension, the body and the configuration).
    #[arg(long)]
    pub title: Option<String>,
    /// Draw only from this parameter value (default: the first key).
    #[arg(long, allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Draw only up to this parameter value (default: the last key).
    #[arg(long, allow_negative_numbers = true)]
    pub to: Option<f64>,
    /// Mark every N-th key only (key dots, key triads, knot lines). Default: all keys, or
    /// every n-th when more than 60 are drawn (a note says so), so that dense recordings do
    /// not become a solid band.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub every: Option<u32>,
    /// Length unit for the axis labels (the table's own unit; kinspline does not convert).
    #[arg(long, default_value = "length units")]
    pub unit: String,
    /// Body to plot in a multi-body table (default: the first).
    #[arg(long)]
    pub body: Option<String>,
    /// Name of the parameter column.
    #[arg(long, default_value = "time")]
    pub by: String,
    #[command(flatten)]
    pub spline: SplineArgs,
}

/// `WIDTHxHEIGHT`, each 200–8000 pixels.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("'{s}' is not WIDTHxHEIGHT"))?;
    let p = |v: &str| v.trim().parse::<u32>().ok().filter(|n| (200..=8000).contains(n));
    match (p(w), p(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(format!("'{s}': width and height must be 200 to 8000 pixels")),
    }
}

/// `--dpi`: 50 to 2400.
pub fn parse_dpi(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(d) if (50.0..=2400.0).contains(&d) => Ok(d),
        _ => Err(format!("'{s}': the resolution must be 50 to 2400 dots per inch")),
    }
}

/// Writes a figure to `path` (format from the extension), atomically.
pub fn write_figure(
    fig: &impl Figure,
    path: &Path,
    size: (u32, u32),
    dpi: Option<f64>,
    inputs: &[&Input],
) -> Result<(), CliError> {
    let format = Format::from_path(path)
        .ok_or_else(|| CliError::Usage(format!("{}: the output must end in .svg or .png", path.display())))?;
    kinspline_plot::text_fits(fig.reference_size(), size, dpi).map_err(CliError::Usage)?;
    let bytes = render(fig, format, size, dpi).map_err(|e| CliError::Data(format!("{}: {e}", path.display())))?;
    write_atomically(path, inputs, &bytes)?;
    Ok(())
}

struct Loaded {
    input: Input,
    file: String,
    body: BodyTrack,
    spline: KinematicSpline,
    configuration: String,
    parameter: String,
}

fn load(c: &Common) -> Result<Loaded, CliError> {
    c.spline.options()?;
    let input = Input::parse(&c.keys);
    let file = input.display_name();
    let table = read_pose_table(
        &input.read_all()?,
        &file,
        &TableOptions { parameter: c.by.clone(), ..TableOptions::default() },
    )?;
    let body = match &c.body {
        Some(n) => table
            .bodies
            .iter()
            .find(|b| b.name.as_deref() == Some(n))
            .cloned()
            .ok_or_else(|| CliError::Data(format!("{file}: no body '{n}'")))?,
        None => table.bodies[0].clone(),
    };
    let fail = |e: kinspline::Error| explain(&e, &file, body.name.as_deref(), &body.rows);
    let (options, choice) = c.spline.resolve(&body.times, &body.poses).map_err(fail)?;
    let spline = KinematicSpline::new(&body.times, &body.poses, &options).map_err(fail)?;
    let configuration =
        choice.map(|n| format!("default ({n})")).unwrap_or_else(|| format!("{:?}", c.spline.preset).to_lowercase());
    Ok(Loaded { input, file, body, spline, configuration, parameter: table.parameter })
}

/// A file's name for a title: without its directory and extension (`<stdin>` as it is).
pub fn file_stem(file: &str) -> String {
    Path::new(file).file_stem().and_then(|s| s.to_str()).map(str::to_string).unwrap_or_else(|| file.to_string())
}

fn title(c: &Common, l: &Loaded, what: &str) -> String {
    if let Some(t) = &c.title {
        return t.clone();
    }
    let body = l.body.name.as_deref().map(|b| format!(", body {b}")).unwrap_or_default();
    format!("{what} — {}{body} — {}", file_stem(&l.file), l.configuration)
}

fn parameter_label(p: &str) -> String {
    if p == "time" {
        "time (s)".into()
    } else {
        p.to_string()
    }
}

/// Samples of the dense curves drawn as lines: at least this many, and at least
/// [`SAMPLES_PER_SEGMENT`] per key interval drawn (at most [`MAX_SAMPLES`]).
const DENSE_SAMPLES: usize = 1500;
const SAMPLES_PER_SEGMENT: usize = 8;
const MAX_SAMPLES: usize = 20_000;

/// The drawn part of the recording: the window `[from, to]` inside the keys' range, the keys
/// inside it, and the stride of the marked keys.
struct Window {
    from: f64,
    to: f64,
    keys: std::ops::Range<usize>,
    every: usize,
}

fn window(c: &Common, l: &Loaded) -> Result<Window, CliError> {
    let (a, b) = l.spline.range();
    let nan = |v: Option<f64>| v.is_some_and(f64::is_nan);
    if nan(c.from) || nan(c.to) {
        return Err(CliError::Usage("--from and --to must be numbers".into()));
    }
    if let (Some(f), Some(t)) = (c.from, c.to) {
        if f >= t {
            return Err(CliError::Usage(format!(
                "--from {f} --to {t}: the window is empty (--from must be below --to)"
            )));
        }
    }
    if let Some(f) = c.from.filter(|&f| f >= b) {
        return Err(CliError::Usage(format!("--from {f} is at or after the last key ({b}): nothing to draw")));
    }
    if let Some(t) = c.to.filter(|&t| t <= a) {
        return Err(CliError::Usage(format!("--to {t} is at or before the first key ({a}): nothing to draw")));
    }
    let (from, to) = (c.from.unwrap_or(a), c.to.unwrap_or(b));
    let (from, to) = (from.max(a), to.min(b));
    let t = &l.body.times;
    let keys = t.partition_point(|&k| k < from)..t.partition_point(|&k| k <= to);
    let count = keys.len();
    let every = match c.every {
        Some(n) => n as usize,
        None => {
            let n = auto_every(count);
            if n > 1 {
                eprintln!(
                    "kinspline: {}: {count} keys drawn, marking every {} (more than {MAX_MARKED_KEYS} merge into a solid band; --every 1 marks all, --from/--to zoom in)",
                    l.file,
                    ordinal(n)
                );
            }
            n
        }
    };
    Ok(Window { from, to, keys, every })
}

impl Window {
    fn samples(&self) -> usize {
        (self.keys.len() * SAMPLES_PER_SEGMENT).clamp(DENSE_SAMPLES, MAX_SAMPLES)
    }
    fn contains(&self, t: f64) -> bool {
        self.from <= t && t <= self.to
    }
}

pub fn run(a: Args) -> Result<(), CliError> {
    match a.figure {
        Kind::Ham { common, gold } => plot_ham(&common, gold.as_deref()),
        Kind::Path { common, spacing, triad } => plot_path(&common, spacing, triad),
        Kind::Velocity { common } => plot_velocity(&common),
    }
}

/// `plot ham`: the helical axis of the keys and of the interpolation in the window, and of the
/// gold standard when given.
fn plot_ham(common: &Common, gold: Option<&str>) -> Result<(), CliError> {
    let l = load(common)?;
    let w = window(common, &l)?;
    let data = |e: kinspline::Error| CliError::Data(format!("{}: {e}", l.file));
    let (t, s) = dense_between(&l.spline, w.from, w.to, w.samples()).map_err(data)?;
    let poses: Vec<_> = s.iter().map(|x| x.pose).collect();
    let min_angle = l.spline.options().axis_min_angle;
    let (keys, curve) = ham_points(&l.body.times, &l.body.poses, &t, &poses, min_angle).map_err(data)?;
    let keys: Vec<_> = keys.into_iter().filter(|p| w.contains(p.t)).collect();
    if keys.is_empty() {
        return Err(no_key(&w));
    }
    let gold_in = gold.map(Input::parse);
    let gold_points = match &gold_in {
        Some(g) => {
            let gt = read_pose_table(
                &g.read_all()?,
                &g.display_name(),
                &TableOptions { parameter: common.by.clone(), ..TableOptions::default() },
            )?;
            let gb = match &l.body.name {
                Some(n) => gt.bodies.iter().find(|b| b.name.as_ref() == Some(n)).cloned(),
                None => gt.bodies.first().cloned(),
            }
            .ok_or_else(|| CliError::Data(format!("{}: no matching body", g.display_name())))?;
            let (gt, gp): (Vec<f64>, Vec<_>) =
                gb.times.iter().zip(&gb.poses).filter(|(t, _)| w.contains(**t)).map(|(t, p)| (*t, *p)).unzip();
            Some(ham_points(&l.body.times, &l.body.poses, &gt, &gp, min_angle).map_err(data)?.1)
        }
        None => None,
    };
    let fig = HamFigure {
        title: title(common, &l, "Helical axis of motion"),
        parameter: parameter_label(&l.parameter),
        unit: common.unit.clone(),
        configuration: l.configuration.clone(),
        keys,
        curve,
        gold: gold_points,
        every: w.every,
    };
    let mut inputs = vec![&l.input];
    if let Some(g) = &gold_in {
        inputs.push(g);
    }
    write_figure(&fig, &common.output, common.size, common.dpi, &inputs)
}

/// `plot path`: the marked keys' triads, interpolated poses and helical axes in orthographic
/// and oblique views.
fn plot_path(common: &Common, spacing: Option<f64>, triad: Option<f64>) -> Result<(), CliError> {
    let l = load(common)?;
    let w = window(common, &l)?;
    if w.keys.is_empty() {
        return Err(no_key(&w));
    }
    let data = |e: kinspline::Error| CliError::Data(format!("{}: {e}", l.file));
    let marked: Vec<f64> = l.body.times[w.keys.clone()].iter().copied().step_by(w.every).collect();
    let grid: Vec<f64> = match spacing {
        Some(s) if s.is_finite() && s > 0.0 => {
            l.spline.uniform_parameters(s).into_iter().filter(|&t| w.contains(t)).collect()
        }
        Some(s) => return Err(CliError::Usage(format!("--spacing {s} must be positive"))),
        // Three grey poses between consecutive marked keys.
        None => marked.windows(2).flat_map(|k| (1..4).map(move |j| k[0] + (k[1] - k[0]) * j as f64 / 4.0)).collect(),
    };
    let interpolated = l.spline.poses(&grid).map_err(data)?;
    let (_, s) = dense_between(&l.spline, w.from, w.to, w.samples()).map_err(data)?;
    let axes = kinspline::helical_axes(
        &l.body.times,
        &l.body.poses,
        &kinspline::HamReference::FirstKey,
        l.spline.options().axis_min_angle,
    )
    .map_err(data)?
    .into_iter()
    .skip(w.keys.start)
    .take(w.keys.len())
    .map(|k| k.well_conditioned.then(|| (k.axis.location, k.axis.direction.into_inner())))
    .collect();
    let fig = PathFigure {
        title: title(common, &l, "Path of the body"),
        unit: common.unit.clone(),
        keys: l.body.poses[w.keys.clone()].to_vec(),
        every: w.every,
        interpolated,
        path: s.iter().map(|x| x.pose.translation.vector).collect(),
        axes,
        triad,
    };
    write_figure(&fig, &common.output, common.size, common.dpi, &[&l.input])
}

/// `plot velocity`: the angular velocity over the window, with the knots marked.
fn plot_velocity(common: &Common) -> Result<(), CliError> {
    let l = load(common)?;
    let w = window(common, &l)?;
    let (t, s) =
        dense_between(&l.spline, w.from, w.to, w.samples()).map_err(|e| CliError::Data(format!("{}: {e}", l.file)))?;
    let unit = if l.parameter == "time" { "rad/s".to_string() } else { format!("rad per unit of {}", l.parameter) };
    let fig = VelocityFigure {
        title: title(common, &l, "Angular velocity"),
        parameter: parameter_label(&l.parameter),
        unit,
        configuration: l.configuration.clone(),
        samples: t.iter().zip(&s).map(|(t, x)| (*t, x.angular_velocity)).collect(),
        knots: l.spline.knots().iter().copied().filter(|&k| w.contains(k)).collect(),
        every: w.every,
    };
    write_figure(&fig, &common.output, common.size, common.dpi, &[&l.input])
}

fn no_key(w: &Window) -> CliError {
    CliError::Usage(format!("--from {} --to {}: no key in the window; widen it", w.from, w.to))
}
