//! `kinspline ham`: the helical axis of motion of every pose.

use std::io::Write;

use kinspline::HamReference;
use kinspline_io::{read_pose_table, Input, Output};

use crate::errors::{explain, write_error, CliError};
use crate::spline_args::parse_reference;

const EXAMPLES: &str = "\
Columns: time, phi_deg, nx, ny, nz, t_ham, qlx, qly, qlz, conditioned (and body first when the
input has one). φ is signed so that the axis direction n stays continuous from row to row; Q_L1
is the point nearest the origin of the first axis with |φ| ≥ --axis-min-angle, every other Q_L
the point of its axis nearest Q_L1; rows below the threshold (conditioned = 0) take Q_L
interpolated from their neighbours. Lengths are in the input's units.

Examples:
  kinspline ham poses.csv -o ham.csv
  kinspline ham ct_scans.csv --reference identity --by flexion_deg
  kinspline ham poses.csv --reference index:3 -o -";

#[derive(clap::Args)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// Pose table (`-` for standard input).
    pub poses: String,
    /// The pose the motions are measured from: first, identity or index:N (0-based row of each body).
    #[arg(long, value_parser = parse_reference, default_value = "first")]
    pub reference: HamReference,
    /// Conditioning threshold (degrees) for a trusted axis location.
    #[arg(long, default_value_t = kinspline::AXIS_MIN_ANGLE.to_degrees())]
    pub axis_min_angle: f64,
    /// Name of the parameter column.
    #[arg(long, default_value = "time")]
    pub by: String,
    /// Output file (`-` for standard output).
    #[arg(short, long, default_value = "-")]
    pub output: String,
    #[command(flatten)]
    pub table: crate::table_args::TableArgs,
}

/// `--reference index:N` must be a row of every body.
fn check_reference(reference: &HamReference, table: &kinspline_io::PoseTable, file: &str) -> Result<(), CliError> {
    if *reference == HamReference::Ends {
        return Err(CliError::Usage(format!(
            "{file}: --reference ends averages the helical translations of a spline (interpolate); ham reports the axes from one pose: use first, identity or index:N"
        )));
    }
    let HamReference::Key(k) = *reference else { return Ok(()) };
    match table.bodies.iter().find(|b| k >= b.times.len()) {
        Some(b) => Err(CliError::Usage(format!(
            "{file}: --reference index:{k} is past the last pose{} (it has {} poses: index:0 to index:{})",
            b.name.as_deref().map(|n| format!(" of body '{n}'")).unwrap_or_default(),
            b.times.len(),
            b.times.len() - 1
        ))),
        None => Ok(()),
    }
}

pub fn run(a: Args) -> Result<(), CliError> {
    let input = Input::parse(&a.poses);
    let file = input.display_name();
    let table = read_pose_table(&input.read_all()?, &file, &a.table.options(&a.by)?)?;
    if !(a.axis_min_angle.is_finite() && a.axis_min_angle >= 0.0) {
        return Err(CliError::Usage(format!(
            "--axis-min-angle {} must be a non-negative number of degrees",
            a.axis_min_angle
        )));
    }
    crate::table_warnings::warn(&table, &file, &crate::messages::Messages::Stderr);
    check_reference(&a.reference, &table, &file)?;
    // Every body's axes before anything is written: an error leaves no partial output, even
    // on standard output. A decreasing parameter is given in the file's order.
    let mut bodies = Vec::with_capacity(table.bodies.len());
    for b in &table.bodies {
        let (mut times, mut poses, mut rows) = (b.times.clone(), b.poses.clone(), b.rows.clone());
        if b.reversed {
            times.reverse();
            poses.reverse();
            rows.reverse();
        }
        let axes = kinspline::helical_axes(&times, &poses, &a.reference, a.axis_min_angle.to_radians())
            .map_err(|e| explain(&e, &file, b.name.as_deref(), &rows))?;
        bodies.push((b.name.as_deref(), times, axes));
    }
    let mut out = Output::create(&a.output, &[&input])?;
    let name = out.name().to_string();
    let mut header = String::new();
    if table.has_body {
        header.push_str("body,");
    }
    header.push_str(&table.parameter);
    header.push_str(",phi_deg,nx,ny,nz,t_ham,qlx,qly,qlz,conditioned\n");
    out.write_all(header.as_bytes()).map_err(|e| write_error(&name, e))?;
    for (body_name, times, axes) in &bodies {
        for (t, k) in times.iter().zip(axes) {
            let (n, q) = (k.axis.direction, k.axis.location);
            let body = body_name.map(|s| format!("{s},")).unwrap_or_default();
            writeln!(
                out,
                "{body}{t},{},{},{},{},{},{},{},{},{}",
                k.axis.angle.to_degrees(),
                n.x,
                n.y,
                n.z,
                k.axis.translation,
                q.x,
                q.y,
                q.z,
                u8::from(k.well_conditioned)
            )
            .map_err(|e| write_error(&name, e))?;
        }
    }
    out.commit()?;
    Ok(())
}
