//! `kinspline view`: one self-contained HTML page that plays the interpolation in 3-D (the
//! player itself is the workspace's `viewer/` folder; this file only gathers the data).

use std::path::PathBuf;

use clap::ValueEnum;
use kinspline::{HamReference, KinematicSpline};
use kinspline_io::markers::{read_markers, MarkerTrial};
use kinspline_io::output::write_atomically;
use kinspline_io::{read_pose_table, BodyTrack, Input, TableOptions};
use nalgebra::Isometry3;
use serde_json::{json, Value};

use crate::cmd_interpolate::{build_splines, read_table, report_failures, ChoiceReport};
use crate::errors::{explain, CliError};
use crate::messages::Messages;
use crate::query_grid::{per_segment, rate_grid};
use crate::spline_args::SplineArgs;
use crate::view_page::{blob_page_bytes, page, shell_bytes, Blobs, MAX_PAGE_BYTES};

const EXAMPLES: &str = "\
The page needs no network and no server: open it by double-click. Keys are coloured triads
(x red, y green, z blue, as the paper's Fig. 2), the interpolation a grey triad, the helical
axis of the current pose relative to the reference a segment through Q_L along n (φ and t_ham
in the readout, as `kinspline ham` of the interpolated poses). Space plays, arrows step,
the mouse orbits (left), pans (right or shift) and zooms (wheel).

Examples:
  kinspline demo --output demo-out && kinspline view demo-out/keys.csv --gold demo-out/gold.csv -o demo.html
  kinspline view carpals.csv --by flexion_deg --per-segment 20 --preset paper -o carpals.html
  kinspline view keys.csv --rate 70 --markers trial.c3d --cluster ArmR1,ArmR2,ArmR3 --up z -o arm.html";

/// The up axis of the data (the standard views are taken about it).
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Up {
    /// Y up (e.g. BVH, OpenSim).
    Y,
    /// Z up (e.g. most C3D laboratories).
    Z,
}

#[derive(clap::Args)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// Pose table with the keys (`-` for standard input).
    pub keys: String,
    /// Interpolated frames at this rate (per parameter unit) from each body's first key.
    #[arg(long, conflicts_with = "per_segment")]
    pub rate: Option<f64>,
    /// This many interpolated frames in every segment (default 10 when --rate is not given).
    #[arg(long)]
    pub per_segment: Option<usize>,
    /// Name of the parameter column (e.g. flexion_deg): the player's timeline shows it.
    #[arg(long, default_value = "time")]
    pub by: String,
    /// Only these bodies (comma-separated names), e.g. to stay inside the page's size budget.
    #[arg(long, value_delimiter = ',')]
    pub bodies: Vec<String>,
    /// A gold-standard pose table shown dashed and translucent (bodies matched by name).
    #[arg(long)]
    pub gold: Option<String>,
    /// A C3D or TRC trial whose cluster markers are shown (placed by time).
    #[arg(long, requires = "cluster")]
    pub markers: Option<String>,
    /// Marker labels of one cluster, comma-separated (repeat for several), joined by lines.
    #[arg(long, value_delimiter = ';', requires = "markers")]
    pub cluster: Vec<String>,
    /// Frame rate (Hz) of the marker trial instead of the file's.
    #[arg(long, requires = "markers")]
    pub markers_rate: Option<f64>,
    /// The data's up axis.
    #[arg(long, value_enum, default_value = "y")]
    pub up: Up,
    /// The anterior axis (x, y, z, -x, -y, -z; perpendicular to --up): the front view looks
    /// from it, the side view from up × anterior (default: z with Y up, -y with Z up).
    #[arg(long, allow_hyphen_values = true)]
    pub anterior: Option<String>,
    /// A ghost triad every N-th interpolated frame in the ghost trail layer (the page can change
    /// it; default: about 60 triads per body).
    #[arg(long, value_name = "N")]
    pub ghost_every: Option<usize>,
    /// Length of the triad arms (default: 6 % of the scene's extent).
    #[arg(long)]
    pub triad: Option<f64>,
    /// Length unit shown in the readout (the table's own unit; nothing is converted).
    #[arg(long, default_value = "")]
    pub unit: String,
    /// Output HTML file.
    #[arg(short, long)]
    pub output: PathBuf,
    #[command(flatten)]
    pub spline: SplineArgs,
}

/// Interpolated frames per segment when neither --rate nor --per-segment is given.
const DEFAULT_PER_SEGMENT: usize = 10;

/// Floats per interpolated frame: t − t₀, d (3), n (3), φ, Q_L (3); the rotation is
/// R(n, φ)·R_ref (the helical axis is of T·T_ref⁻¹), so it needs no floats of its own.
const FRAME_FLOATS: usize = 11;
/// Floats per key: x, y, z, qw, qx, qy, qz.
const KEY_FLOATS: usize = 7;
/// Floats per gold pose: t − t₀, x, y, z, qw, qx, qy, qz.
const GOLD_FLOATS: usize = 8;

pub fn run(a: Args) -> Result<(), CliError> {
    a.spline.options()?;
    check_options(&a)?;
    let keys_in = Input::parse(&a.keys);
    let file = keys_in.display_name();
    let options = TableOptions { parameter: a.by.clone(), ..TableOptions::default() };
    let mut table = read_table(&keys_in, &file, &options, &Messages::Stderr)?;
    select_bodies(&mut table.bodies, &a.bodies, &file)?;
    let report = ChoiceReport { quiet: false, explain: false };
    let (splines, failures) = build_splines(&a.spline, &table, &file, report, &Messages::Stderr);
    report_failures(false, failures, table.bodies.len(), &Messages::Stderr)?;
    let splines: Vec<KinematicSpline> =
        splines.into_iter().map(|s| s.expect("no failure without keep-going")).collect();
    let grids: Vec<Vec<f64>> = splines
        .iter()
        .map(|s| {
            let (lo, hi) = s.range();
            match a.rate {
                Some(rate) if a.per_segment.is_none() => rate_grid(lo, hi, lo, rate),
                _ => per_segment(s.knots(), a.per_segment.unwrap_or(DEFAULT_PER_SEGMENT), false),
            }
        })
        .collect();
    let gold_in = a.gold.as_deref().map(Input::parse);
    let gold = match &gold_in {
        Some(g) => Some(read_gold(g, &a.by, &table.bodies)?),
        None => None,
    };
    let markers_in = a.markers.as_deref().map(Input::parse);
    let markers = match &markers_in {
        Some(m) => Some(read_clusters(m, &a.cluster, a.markers_rate)?),
        None => None,
    };
    check_budget(&file, &table.bodies, &grids, gold.as_deref(), markers.as_ref())?;
    let mut blobs = Blobs::default();
    let mut bodies = Vec::with_capacity(splines.len());
    for (k, (body, spline)) in table.bodies.iter().zip(&splines).enumerate() {
        let gold_track = gold.as_ref().and_then(|g| g[k].as_ref());
        bodies.push(body_data(&file, body, spline, &grids[k], gold_track, &mut blobs)?);
    }
    let mut data = json!({
        "version": 2,
        "title": std::path::Path::new(&file).file_name().map_or(file.clone(), |n| n.to_string_lossy().into_owned()),
        "parameter": table.parameter,
        "unit": a.unit,
        "configuration": format!("{:?}", a.spline.preset).to_lowercase(),
        "up": match a.up { Up::Y => "y", Up::Z => "z" },
        "anterior": a.anterior.as_deref().map(|t| anterior_axis(t, a.up)).transpose()?,
        "ghostEvery": a.ghost_every,
        "triad": a.triad,
        "axisMinAngle": splines[0].options().axis_min_angle,
        "gold": gold_in.as_ref().map(Input::display_name),
        "bodies": bodies,
        "markers": markers.as_ref().map(|m| markers_data(m, markers_in.as_ref().expect("read above"), &mut blobs)),
        "packed": Value::Null,
    });
    let packed = blobs.finish();
    data["packed"] = packed.json.clone();
    let html = page(&data, &packed);
    let mut inputs = vec![&keys_in];
    inputs.extend(gold_in.iter());
    inputs.extend(markers_in.iter());
    write_atomically(&a.output, &inputs, html.as_bytes())?;
    Ok(())
}

fn check_options(a: &Args) -> Result<(), CliError> {
    if let Some(r) = a.rate {
        if !(r.is_finite() && r > 0.0) {
            return Err(CliError::Usage(format!("--rate {r} must be a positive number")));
        }
    }
    if a.ghost_every == Some(0) {
        return Err(CliError::Usage("--ghost-every must be at least 1 (a triad every N-th frame)".into()));
    }
    if let Some(anterior) = &a.anterior {
        anterior_axis(anterior, a.up)?;
    }
    if a.per_segment == Some(0) {
        return Err(CliError::Usage("--per-segment must be at least 1".into()));
    }
    if let Some(t) = a.triad {
        if !(t.is_finite() && t > 0.0) {
            return Err(CliError::Usage(format!("--triad {t} must be a positive length")));
        }
    }
    if let Some(r) = a.markers_rate {
        if !(r.is_finite() && r > 0.0) {
            return Err(CliError::Usage(format!("--markers-rate {r} must be positive")));
        }
    }
    Ok(())
}

/// The `--anterior` axis as the page names it (`x` … `-z`), checked against the up axis.
fn anterior_axis(text: &str, up: Up) -> Result<&'static str, CliError> {
    let axis = match text.trim().trim_start_matches('+').to_ascii_lowercase().as_str() {
        "x" => "x",
        "y" => "y",
        "z" => "z",
        "-x" => "-x",
        "-y" => "-y",
        "-z" => "-z",
        _ => {
            return Err(CliError::Usage(format!("--anterior {text}: not an axis (x, y, z, -x, -y, -z)")));
        }
    };
    let up_name = match up {
        Up::Y => "y",
        Up::Z => "z",
    };
    if axis.trim_start_matches('-') == up_name {
        let choices = ["x", "y", "z"].iter().filter(|c| **c != up_name).flat_map(|c| [c.to_string(), format!("-{c}")]);
        return Err(CliError::Usage(format!(
            "--anterior {text} lies along the up axis {up_name}: choose one of {}",
            choices.collect::<Vec<_>>().join(", ")
        )));
    }
    Ok(axis)
}

/// Keeps the bodies named by `--bodies` (all when none is named), in the table's order.
fn select_bodies(bodies: &mut Vec<BodyTrack>, names: &[String], file: &str) -> Result<(), CliError> {
    if names.is_empty() {
        return Ok(());
    }
    for n in names {
        if !bodies.iter().any(|b| b.name.as_deref() == Some(n.as_str())) {
            let known: Vec<&str> = bodies.iter().filter_map(|b| b.name.as_deref()).collect();
            return Err(CliError::Usage(format!(
                "--bodies: {file} has no body '{n}' (bodies: {})",
                if known.is_empty() { "none named: the table has no body column".into() } else { known.join(",") }
            )));
        }
    }
    bodies.retain(|b| b.name.as_deref().is_some_and(|n| names.iter().any(|m| m == n)));
    Ok(())
}

/// The gold standard's track of every body (by name; a table without bodies matches the first).
fn read_gold(input: &Input, by: &str, bodies: &[BodyTrack]) -> Result<Vec<Option<BodyTrack>>, CliError> {
    let name = input.display_name();
    let table = read_pose_table(
        &input.read_all()?,
        &name,
        &TableOptions { parameter: by.to_string(), ..TableOptions::default() },
    )?;
    let tracks: Vec<Option<BodyTrack>> = bodies
        .iter()
        .map(|b| match &b.name {
            Some(n) if table.has_body => table.bodies.iter().find(|g| g.name.as_ref() == Some(n)).cloned(),
            _ => table.bodies.first().cloned(),
        })
        .collect();
    if tracks.iter().all(Option::is_none) {
        return Err(CliError::Data(format!("{name}: no body of the gold standard matches a body of the keys")));
    }
    Ok(tracks)
}

/// The clusters of a marker trial: their names and marker indices in the trial.
struct Clusters {
    trial: MarkerTrial,
    clusters: Vec<(String, Vec<usize>)>,
}

fn read_clusters(input: &Input, groups: &[String], rate: Option<f64>) -> Result<Clusters, CliError> {
    let file = input.display_name();
    let trial = read_markers(&input.read_all()?, &file, rate).map_err(|e| CliError::Data(e.to_string()))?;
    let mut clusters = Vec::new();
    for group in groups {
        let labels: Vec<&str> = group.split(',').map(str::trim).filter(|s| !s.is_empty()).collect();
        let name = labels.first().map(|l| l.trim_end_matches(|c: char| c.is_ascii_digit())).unwrap_or_default();
        let indices = labels
            .iter()
            .map(|l| {
                trial.index_of(l).ok_or_else(|| {
                    CliError::Data(format!(
                        "{file}: cluster {name}: marker '{l}' is not in the file (markers: {})",
                        trial.labels.join(",")
                    ))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        clusters.push((name.to_string(), indices));
    }
    Ok(Clusters { trial, clusters })
}

/// Fails before any evaluation when the page would exceed [`MAX_PAGE_BYTES`].
fn check_budget(
    file: &str,
    bodies: &[BodyTrack],
    grids: &[Vec<f64>],
    gold: Option<&[Option<BodyTrack>]>,
    markers: Option<&Clusters>,
) -> Result<(), CliError> {
    let frames: usize = grids.iter().map(Vec::len).sum();
    let keys: usize = bodies.iter().map(|b| b.times.len()).sum();
    let gold_poses: usize = gold.map_or(0, |g| g.iter().flatten().map(|b| b.times.len()).sum());
    let marker_floats = markers.map_or(0, |m| {
        let count: usize = m.clusters.iter().map(|c| c.1.len()).sum();
        m.trial.times.len() * (1 + 3 * count)
    });
    let names: usize = bodies.iter().map(|b| b.name.as_ref().map_or(0, String::len) * 6 + 200).sum();
    let bytes = shell_bytes()
        + names
        + blob_page_bytes(
            4 * frames * FRAME_FLOATS
                + 4 * keys * KEY_FLOATS
                + 8 * keys
                + 4 * gold_poses * GOLD_FLOATS
                + 4 * marker_floats,
        );
    if bytes > MAX_PAGE_BYTES {
        let mb = |b: usize| b as f64 / (1024.0 * 1024.0);
        return Err(CliError::Usage(format!(
            "{file}: the page would be {:.1} MiB ({} bodies, {frames} interpolated frames), over the {:.0} MiB budget \
             of `kinspline view` (a page must open quickly in a browser): lower --rate or --per-segment, or choose \
             bodies with --bodies NAME,NAME",
            mb(bytes),
            bodies.len(),
            mb(MAX_PAGE_BYTES)
        )));
    }
    Ok(())
}

/// The pose the helical axes are measured from (the spline's `--reference`).
fn reference_pose(reference: &HamReference, poses: &[Isometry3<f64>]) -> Isometry3<f64> {
    reference.pose_among(poses).unwrap_or(poses[0])
}

fn pose_floats(p: &Isometry3<f64>, out: &mut Vec<f64>) {
    let (d, q) = (p.translation.vector, p.rotation.into_inner());
    out.extend_from_slice(&[d.x, d.y, d.z, q.w, q.i, q.j, q.k]);
}

/// One body's keys, interpolated frames with their helical axes (as `kinspline ham` computes
/// them for the interpolated poses) and gold standard.
fn body_data(
    file: &str,
    body: &BodyTrack,
    spline: &KinematicSpline,
    grid: &[f64],
    gold: Option<&BodyTrack>,
    blobs: &mut Blobs,
) -> Result<Value, CliError> {
    let data = |e: kinspline::Error| match e {
        kinspline::Error::OutOfRange { .. } => CliError::Data(format!("{file}: {e}")),
        e => explain(&e, file, body.name.as_deref(), &body.rows),
    };
    let poses = spline.poses(grid).map_err(data)?;
    let reference = reference_pose(&spline.options().reference, &body.poses);
    let axes = kinspline::helical_axes(grid, &poses, &HamReference::Pose(reference), spline.options().axis_min_angle)
        .map_err(data)?;
    let t0 = body.times[0];
    let mut frames = Vec::with_capacity(grid.len() * FRAME_FLOATS);
    for ((t, p), k) in grid.iter().zip(&poses).zip(&axes) {
        let (d, n, q) = (p.translation.vector, k.axis.direction, k.axis.location);
        frames.extend_from_slice(&[t - t0, d.x, d.y, d.z, n.x, n.y, n.z, k.axis.angle, q.x, q.y, q.z]);
    }
    let mut keys = Vec::with_capacity(body.poses.len() * KEY_FLOATS);
    body.poses.iter().for_each(|p| pose_floats(p, &mut keys));
    let mut reference_floats = Vec::with_capacity(KEY_FLOATS);
    pose_floats(&reference, &mut reference_floats);
    let gold = gold.map(|g| {
        let mut f = Vec::with_capacity(g.times.len() * GOLD_FLOATS);
        for (t, p) in g.times.iter().zip(&g.poses) {
            f.push(t - t0);
            pose_floats(p, &mut f);
        }
        json!({ "count": g.times.len(), "frames": blobs.f32(&f, GOLD_FLOATS) })
    });
    Ok(json!({
        "name": body.name,
        "t0": t0,
        "keyCount": body.times.len(),
        "keyTimes": blobs.f64(&body.times),
        "keys": blobs.f32(&keys, KEY_FLOATS),
        "reference": reference_floats,
        "frameCount": grid.len(),
        "frames": blobs.f32(&frames, FRAME_FLOATS),
        "gold": gold,
    }))
}

/// The cluster markers' positions, every frame (NaN where a marker is missing).
fn markers_data(m: &Clusters, input: &Input, blobs: &mut Blobs) -> Value {
    let t0 = m.trial.times.first().copied().unwrap_or(0.0);
    let used: Vec<usize> = m.clusters.iter().flat_map(|c| c.1.iter().copied()).collect();
    let mut positions = Vec::with_capacity(m.trial.times.len() * used.len() * 3);
    for frame in &m.trial.positions {
        for &i in &used {
            match frame.get(i).copied().flatten() {
                Some(p) => positions.extend_from_slice(&[p.x, p.y, p.z]),
                None => positions.extend_from_slice(&[f64::NAN; 3]),
            }
        }
    }
    let mut next = 0;
    let clusters: Vec<Value> = m
        .clusters
        .iter()
        .map(|(name, idx)| {
            let columns: Vec<usize> = (next..next + idx.len()).collect();
            next += idx.len();
            json!({ "name": name, "markers": columns })
        })
        .collect();
    let times: Vec<f64> = m.trial.times.iter().map(|t| t - t0).collect();
    json!({
        "file": input.display_name(),
        "units": m.trial.units,
        "labels": used.iter().map(|&i| m.trial.labels[i].clone()).collect::<Vec<_>>(),
        "t0": t0,
        "frameCount": m.trial.times.len(),
        "times": blobs.f32(&times, 1),
        "clusters": clusters,
        "positions": blobs.f32(&positions, 3),
    })
}
