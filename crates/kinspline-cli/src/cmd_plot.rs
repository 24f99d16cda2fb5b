//! `kinspline plot`: figures of an interpolation (SVG or PNG by the output's extension).

use std::path::{Path, PathBuf};

use clap::Subcommand;
use kinspline::KinematicSpline;
use kinspline_io::output::write_atomically;
use kinspline_io::{read_pose_table, BodyTrack, Input, TableOptions};
use kinspline_plot::data::{dense, ham_points};
use kinspline_plot::ham::HamFigure;
use kinspline_plot::path::PathFigure;
use kinspline_plot::velocity::VelocityFigure;
use kinspline_plot::{render, Figure, Format};

use crate::errors::{explain, CliError};
use crate::spline_args::SplineArgs;

const EXAMPLES: &str = "\
Examples:
  kinspline plot ham keys.csv --gold gold.csv --unit mm -o ham.svg
  kinspline plot path keys.csv --spacing 0.05 --unit mm -o path.png
  kinspline plot velocity keys.csv --preset paper -o velocity.svg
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
    /// Figure size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "1200x900", value_parser = parse_size)]
    pub size: (u32, u32),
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

/// Writes a figure to `path` (format from the extension), atomically.
pub fn write_figure(fig: &impl Figure, path: &Path, size: (u32, u32), inputs: &[&Input]) -> Result<(), CliError> {
    let format = Format::from_path(path)
        .ok_or_else(|| CliError::Usage(format!("{}: the output must end in .svg or .png", path.display())))?;
    let bytes = render(fig, format, size).map_err(|e| CliError::Data(format!("{}: {e}", path.display())))?;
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

fn title(l: &Loaded, what: &str) -> String {
    let body = l.body.name.as_deref().map(|b| format!(", body {b}")).unwrap_or_default();
    format!("{what} — {}{body} — {}", l.file, l.configuration)
}

fn parameter_label(p: &str) -> String {
    if p == "time" {
        "time (s)".into()
    } else {
        p.to_string()
    }
}

/// Samples of the dense curves drawn as lines.
const DENSE_SAMPLES: usize = 1500;

pub fn run(a: Args) -> Result<(), CliError> {
    match a.figure {
        Kind::Ham { common, gold } => plot_ham(&common, gold.as_deref()),
        Kind::Path { common, spacing, triad } => plot_path(&common, spacing, triad),
        Kind::Velocity { common } => plot_velocity(&common),
    }
}

/// `plot ham`: the helical axis of the keys and of the interpolation, and of the gold
/// standard when given.
fn plot_ham(common: &Common, gold: Option<&str>) -> Result<(), CliError> {
    let l = load(common)?;
    let data = |e: kinspline::Error| CliError::Data(format!("{}: {e}", l.file));
    let (t, s) = dense(&l.spline, DENSE_SAMPLES).map_err(data)?;
    let poses: Vec<_> = s.iter().map(|x| x.pose).collect();
    let min_angle = l.spline.options().axis_min_angle;
    let (keys, curve) = ham_points(&l.body.times, &l.body.poses, &t, &poses, min_angle).map_err(data)?;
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
            Some(ham_points(&l.body.times, &l.body.poses, &gb.times, &gb.poses, min_angle).map_err(data)?.1)
        }
        None => None,
    };
    let fig = HamFigure {
        title: title(&l, "Helical axis of motion"),
        parameter: parameter_label(&l.parameter),
        unit: common.unit.clone(),
        configuration: l.configuration.clone(),
        keys,
        curve,
        gold: gold_points,
    };
    let mut inputs = vec![&l.input];
    if let Some(g) = &gold_in {
        inputs.push(g);
    }
    write_figure(&fig, &common.output, common.size, &inputs)
}

/// `plot path`: the key triads, interpolated poses and helical axes in orthographic and
/// oblique views.
fn plot_path(common: &Common, spacing: Option<f64>, triad: Option<f64>) -> Result<(), CliError> {
    let l = load(common)?;
    let data = |e: kinspline::Error| CliError::Data(format!("{}: {e}", l.file));
    let grid: Vec<f64> = match spacing {
        Some(s) if s.is_finite() && s > 0.0 => l.spline.uniform_parameters(s),
        Some(s) => return Err(CliError::Usage(format!("--spacing {s} must be positive"))),
        None => l
            .spline
            .knots()
            .windows(2)
            .flat_map(|w| (1..4).map(move |j| w[0] + (w[1] - w[0]) * j as f64 / 4.0))
            .collect(),
    };
    let interpolated = l.spline.poses(&grid).map_err(data)?;
    let (_, s) = dense(&l.spline, DENSE_SAMPLES).map_err(data)?;
    let axes = kinspline::helical_axes(
        &l.body.times,
        &l.body.poses,
        &kinspline::HamReference::FirstKey,
        l.spline.options().axis_min_angle,
    )
    .map_err(data)?
    .into_iter()
    .filter(|k| k.well_conditioned)
    .map(|k| (k.axis.location, k.axis.direction.into_inner()))
    .collect();
    let fig = PathFigure {
        title: title(&l, "Path of the body"),
        unit: common.unit.clone(),
        keys: l.body.poses.clone(),
        interpolated,
        path: s.iter().map(|x| x.pose.translation.vector).collect(),
        axes,
        triad,
    };
    write_figure(&fig, &common.output, common.size, &[&l.input])
}

/// `plot velocity`: the angular velocity, knots marked.
fn plot_velocity(common: &Common) -> Result<(), CliError> {
    let l = load(common)?;
    let (t, s) = dense(&l.spline, DENSE_SAMPLES).map_err(|e| CliError::Data(format!("{}: {e}", l.file)))?;
    let unit = if l.parameter == "time" { "rad/s".to_string() } else { format!("rad per unit of {}", l.parameter) };
    let fig = VelocityFigure {
        title: title(&l, "Angular velocity"),
        parameter: parameter_label(&l.parameter),
        unit,
        configuration: l.configuration.clone(),
        samples: t.iter().zip(&s).map(|(t, x)| (*t, x.angular_velocity)).collect(),
        knots: l.spline.knots().to_vec(),
    };
    write_figure(&fig, &common.output, common.size, &[&l.input])
}
