//! `kinspline`: interpolate rigid-body kinematics from pose tables. A thin front over the
//! `kinspline` library (the math), `kinspline-io` (reading and writing) and
//! `kinspline-validate` (the gold-standard study): no math here.
//!
//! Exit codes: 0 success, 1 bad input data, 2 usage error, 3 file-system error.

mod batch;
mod batch_inputs;
mod batch_outputs;
mod cmd_bvh;
mod cmd_continuity;
mod cmd_demo;
mod cmd_fill;
mod cmd_fill_markers;
mod cmd_ham;
mod cmd_interpolate;
mod cmd_markers;
mod cmd_plot;
mod cmd_validate;
mod cmd_view;
mod errors;
mod file_names;
mod gaps;
mod messages;
mod query_grid;
mod spline_args;
mod table_args;
mod table_warnings;
mod view_page;

use errors::CliError;

use clap::{Parser, Subcommand};

const AFTER_HELP: &str = "\
Pose tables are CSV with a header: a parameter column (`time`, or the one named by --by),
rotation as qw,qx,qy,qz (scalar first) or r11..r33 or m11..m44, translation x,y,z, and an
optional `body` column. Poses map body to global coordinates: x_global = R·x_body + d.

Exit codes: 0 success, 1 bad input data, 2 usage error, 3 file-system error.

Examples:
  kinspline demo
  kinspline interpolate keys.csv --rate 100 -o dense.csv
  kinspline ham poses.csv --reference identity";

#[derive(Parser)]
#[command(name = "kinspline", version, about = "Smooth, verifiable interpolation of 3-D rigid-body kinematics (Coburn & Crisco's quaternion + helical-axis splines)", after_help = AFTER_HELP)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Interpolate a pose table at query parameters, a rate, a step or per segment.
    Interpolate(cmd_interpolate::Args),
    /// The helical axis of motion (φ, n, t_ham, Q_L) of every pose, by the paper's rule.
    Ham(cmd_ham::Args),
    /// The paper's gold-standard study on the project's own embedded 30 Hz motion.
    Demo(cmd_demo::Args),
    /// The gold-standard study on your data: decimate, interpolate, compare (all configurations).
    Validate(cmd_validate::Args),
    /// C⁰/C¹/C² report at every knot.
    Continuity(cmd_continuity::Args),
    /// Marker clusters of a C3D or TRC trial to poses (least-squares rigid registration).
    Markers(cmd_markers::Args),
    /// A BVH joint's poses (root translation + rotation, or a joint's local rotation).
    Bvh(cmd_bvh::Args),
    /// Fill missing frames of a pose series with interpolated rigid poses.
    Fill(cmd_fill::Args),
    /// Fill marker gaps of a C3D or TRC trial from each cluster's rigid-body pose spline.
    FillMarkers(cmd_fill_markers::Args),
    /// Figures (SVG or PNG): helical-axis curves, Fig. 2-style paths, angular velocities.
    Plot(cmd_plot::Args),
    /// One self-contained HTML page that plays the interpolation in 3-D (keys, motion, helical axes).
    View(cmd_view::Args),
}

fn main() {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // clap prints help/version with exit code 0 and usage errors with 2.
            e.exit();
        }
    };
    let result = match cli.command {
        Command::Interpolate(a) => cmd_interpolate::run(a),
        Command::Ham(a) => cmd_ham::run(a),
        Command::Demo(a) => cmd_demo::run(a),
        Command::Validate(a) => cmd_validate::run(a),
        Command::Continuity(a) => cmd_continuity::run(a),
        Command::Markers(a) => cmd_markers::run(a),
        Command::Bvh(a) => cmd_bvh::run(a),
        Command::Fill(a) => cmd_fill::run(a),
        Command::FillMarkers(a) => cmd_fill_markers::run(a),
        Command::Plot(a) => cmd_plot::run(a),
        Command::View(a) => cmd_view::run(a),
    };
    match result {
        Ok(()) | Err(CliError::BrokenPipe) => {}
        Err(e) => {
            eprintln!("kinspline: {e}");
            std::process::exit(e.exit_code());
        }
    }
}
