//! The accuracy study of marker gap filling (issue 15, item 5; docs/validation.md, "Filling
//! marker gaps"): in the shared recordings, frames where a cluster is complete get gaps of 5,
//! 10, 20, 40 and 80 frames hidden at seeded random places (one marker of the cluster, or the
//! whole cluster; five placements, pooled), each run's gaps are filled, and the filled samples compared with the hidden
//! truth. Methods: `kinspline fill-markers` (the library's `fill_cluster`, default spline, with
//! and without the blending of the end offsets), and the baselines on the same gaps: a cubic
//! spline per marker through that marker's visible samples (natural ends), linear per marker
//! between the gap's neighbours, and rigid reconstruction from the visible markers of the same
//! frame (three or more, not near-collinear: the reference configuration registered onto them).
//!
//!     cargo run --release -p kinspline-validate --example fill_study     (scripts/fill_study.sh)
//!     cargo run --release -p kinspline-validate --example fill_study -- 16    (one placement)
//!
//! Prints Markdown: the pooled table (mm) and one line per target.

use kinspline::registration::register;
use kinspline_io::marker_fill::{default_spline, fill_cluster_among, FillOptions, Reference};
use kinspline_io::markers::{
    read_markers, subset_aspect, track_cluster, track_partial_cluster, ClusterTrack, MarkerTrial, MIN_SUBSET_ASPECT,
};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Gap lengths (frames).
const GAPS: [usize; 5] = [5, 10, 20, 40, 80];
/// Gaps hidden per cluster, gap length and mode (fewer when the complete stretches are short).
const GAPS_PER_RUN: usize = 12;
/// Complete frames required on each side of a hidden gap (its measured neighbours).
const MARGIN: usize = 2;
/// The seeds of the gap placements pooled in the tables of docs/validation.md (each with the
/// cluster, gap length and mode mixed in; each seed's gaps hidden and filled as a run of their
/// own). With one placement a cell rests on 12 gaps, and one fast stretch can decide it: the
/// kinspline fill's 40-frame Optotrak one-marker cell moved by 24 % between two choices that
/// differed by less at the other seeds. Five placements pool up to 60 gaps per cell.
/// `fill_study SEED…` places the gaps from other seeds.
const SEEDS: [u64; 5] = [15, 16, 17, 18, 19];

/// The methods compared. The kinspline fills are given the recording's other studied clusters,
/// as `fill-markers` is when they are filled together ([`fill_cluster_among`]: a pose gap may be
/// bridged relative to one of them); the last one is the cluster given alone.
const METHODS: [&str; 7] = [
    "kinspline (default spline, ends blended)",
    "kinspline (default spline, rigid prediction only)",
    "kinspline (--preset c2, ends blended)",
    "per-marker cubic spline",
    "per-marker linear",
    "rigid, same frame (≥ 3 visible)",
    "kinspline (default, the cluster given alone)",
];

/// The baselines among [`METHODS`].
const BASELINES: std::ops::Range<usize> = 3..6;

struct Cluster {
    recording: &'static str,
    file: &'static str,
    name: &'static str,
    labels: Vec<String>,
}

fn clusters() -> Vec<Cluster> {
    let racing = "kineticstoolkit/kinematics_racing_propulsion.c3d";
    let basket = "kineticstoolkit/kinematics_basket_sprint.c3d";
    let vicon = "ezc3d-testfiles/Vicon.c3d";
    let numbered = |base: &str, n: usize| (1..=n).map(|i| format!("{base}{i}")).collect::<Vec<_>>();
    let named = |prefix: &str, names: &[&str]| names.iter().map(|m| format!("{prefix}{m}")).collect::<Vec<_>>();
    vec![
        Cluster { recording: "Optotrak", file: racing, name: "ArmR", labels: numbered("ArmR", 3) },
        Cluster { recording: "Optotrak", file: racing, name: "ForearmR", labels: numbered("ForearmR", 3) },
        Cluster { recording: "Optotrak", file: racing, name: "GloveR", labels: numbered("GloveR", 3) },
        Cluster { recording: "OptiTrack", file: basket, name: "ArmL", labels: numbered("ArmL:Marker", 4) },
        Cluster { recording: "OptiTrack", file: basket, name: "SWL", labels: numbered("SWL:Marker", 4) },
        Cluster {
            recording: "Vicon",
            file: vicon,
            name: "box",
            labels: named(
                "boite:",
                &[
                    "gauche_ext",
                    "gauche_int",
                    "droite_int",
                    "droite_ext",
                    "avant_gauche",
                    "avant_droit",
                    "arriere_droit",
                    "arriere_gauche",
                ],
            ),
        },
        Cluster {
            recording: "Vicon",
            file: vicon,
            name: "pelvis",
            labels: named("Daphnee:", &["ASISr", "ASISl", "PSISr", "PSISl"]),
        },
    ]
}

/// A natural cubic spline through `(x, y)` (x increasing), per coordinate.
struct Cubic {
    x: Vec<f64>,
    y: Vec<Vector3<f64>>,
    m: Vec<Vector3<f64>>,
}

impl Cubic {
    fn new(x: Vec<f64>, y: Vec<Vector3<f64>>) -> Self {
        let n = x.len();
        let mut m = vec![Vector3::zeros(); n];
        if n >= 3 {
            // Second derivatives m: h[i-1] m[i-1] + 2 (h[i-1] + h[i]) m[i] + h[i] m[i+1] = rhs.
            let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
            let mut diag = vec![0.0; n];
            let mut rhs = vec![Vector3::zeros(); n];
            for i in 1..n - 1 {
                diag[i] = 2.0 * (h[i - 1] + h[i]);
                rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
            }
            // Thomas algorithm on rows 1..n-1 (m[0] = m[n-1] = 0).
            for i in 2..n - 1 {
                let w = h[i - 1] / diag[i - 1];
                diag[i] -= w * h[i - 1];
                let r = rhs[i - 1] * w;
                rhs[i] -= r;
            }
            for i in (1..n - 1).rev() {
                let next = if i + 1 < n - 1 { m[i + 1] * h[i] } else { Vector3::zeros() };
                m[i] = (rhs[i] - next) / diag[i];
            }
        }
        Cubic { x, y, m }
    }

    fn eval(&self, t: f64) -> Option<Vector3<f64>> {
        let n = self.x.len();
        if n < 2 || t < self.x[0] || t > self.x[n - 1] {
            return None;
        }
        let i = self.x.partition_point(|&v| v <= t).clamp(1, n - 1) - 1;
        let h = self.x[i + 1] - self.x[i];
        let (a, b) = ((self.x[i + 1] - t) / h, (t - self.x[i]) / h);
        Some(
            self.y[i] * a
                + self.y[i + 1] * b
                + (self.m[i] * (a * a * a - a) + self.m[i + 1] * (b * b * b - b)) * (h * h / 6.0),
        )
    }
}

/// Per hidden sample, each method's error (mm), `None` where the method cannot fill it.
#[derive(Default, Clone)]
struct Tally {
    samples: Vec<[Option<f64>; METHODS.len()]>,
}

impl Tally {
    fn errors(&self, k: usize) -> Vec<f64> {
        self.samples.iter().filter_map(|s| s[k]).collect()
    }
    fn unfilled(&self, k: usize) -> usize {
        self.samples.iter().filter(|s| s[k].is_none()).count()
    }
    /// Mean errors of methods `a` and `b` over the samples both fill.
    fn paired(&self, a: usize, b: usize) -> Option<(f64, f64, usize)> {
        let both: Vec<(f64, f64)> = self.samples.iter().filter_map(|s| Some((s[a]?, s[b]?))).collect();
        let n = both.len();
        (n > 0).then(|| {
            (both.iter().map(|p| p.0).sum::<f64>() / n as f64, both.iter().map(|p| p.1).sum::<f64>() / n as f64, n)
        })
    }
}

fn stats(v: &[f64]) -> Option<(f64, f64, f64)> {
    if v.is_empty() {
        return None;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let p95 = s[((0.95 * (s.len() - 1) as f64).round() as usize).min(s.len() - 1)];
    Some((s.iter().sum::<f64>() / s.len() as f64, p95, s[s.len() - 1]))
}

/// Gap starts: `count` runs of `len` complete frames with `MARGIN` complete frames on each
/// side, after the reference frame, apart from each other by at least `len + 2 MARGIN`.
fn place_gaps(complete: &[bool], reference: usize, len: usize, count: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
    let n = complete.len();
    let ok = |s: usize| {
        s >= reference + 1 + MARGIN && s + len + MARGIN <= n && (s - MARGIN..s + len + MARGIN).all(|f| complete[f])
    };
    let candidates: Vec<usize> = (0..n).filter(|&s| ok(s)).collect();
    let mut chosen: Vec<usize> = Vec::new();
    for _ in 0..5000 {
        if chosen.len() == count || candidates.is_empty() {
            break;
        }
        let s = candidates[rng.gen_range(0..candidates.len())];
        if chosen.iter().all(|&c| c.abs_diff(s) >= 2 * (len + 2 * MARGIN)) {
            chosen.push(s);
        }
    }
    chosen.sort_unstable();
    chosen
}

/// One placement of a cell's gaps: what [`hide_and_fill`] hid and how each method filled it.
struct Placement {
    /// Per hidden sample, each method's error.
    tally: Tally,
    /// Gaps hidden.
    gaps: usize,
    /// The configuration the default chose (per gap length).
    choice: String,
}

/// Hides up to [`GAPS_PER_RUN`] gaps of `len` frames of cluster `c` (one marker per gap, or the
/// whole cluster) at places drawn from `rng`, fills them with every method and compares the
/// filled samples with the recorded ones. `full` is the cluster tracked on the whole trial (its
/// markers, reference frame and configuration), `complete` the frames where it is complete,
/// `references` the recording's other studied clusters.
#[allow(clippy::too_many_arguments)]
fn hide_and_fill(
    trial: &MarkerTrial,
    c: &Cluster,
    full: &ClusterTrack,
    references: &[Reference],
    complete: &[bool],
    len: usize,
    whole: bool,
    rng: &mut ChaCha8Rng,
) -> Placement {
    let (idx, reference) = (&full.markers, full.reference_frame);
    let to_mm = if trial.units.trim() == "m" { 1000.0 } else { 1.0 };
    let starts = place_gaps(complete, reference, len, GAPS_PER_RUN, rng);
    // Hidden samples: (frame, cluster marker k).
    let mut hidden = trial.clone();
    let mut truth: Vec<(usize, usize)> = Vec::new();
    for &s in &starts {
        let ks: Vec<usize> = if whole { (0..idx.len()).collect() } else { vec![rng.gen_range(0..idx.len())] };
        for f in s..s + len {
            for &k in &ks {
                hidden.positions[f][idx[k]] = None;
                truth.push((f, k));
            }
        }
    }
    let mut choice = String::new();
    let mut tally = Tally { samples: vec![[None; METHODS.len()]; truth.len()] };
    let c2 =
        |_: &[f64], _: &[nalgebra::Isometry3<f64>], _: usize| Ok((kinspline::SplineOptions::c2(), "c2".to_string()));
    for (mi, blend) in [(0, true), (1, false), (2, true), (6, true)] {
        let options = FillOptions { max_gap_frames: usize::MAX, blend_ends: blend, reference_frame: Some(reference) };
        let given = if mi == 6 { &[][..] } else { references };
        let fill = if mi == 2 {
            fill_cluster_among(&hidden, &c.labels, given, &options, &c2).expect("fill")
        } else {
            fill_cluster_among(&hidden, &c.labels, given, &options, &default_spline).expect("fill")
        };
        if mi == 0 {
            choice = fill.spline.clone();
            for r in &fill.relative {
                let c = &r.choice;
                let to =
                    c.reference.map_or("its own poses".to_string(), |i| format!("relative to {}", references[i].name));
                choice += &format!(
                    "; gaps of {}: {to} ({} of {} gaps; {} runs of {}: own {:.3}, best relative {:.3})",
                    c.length, r.gaps, r.of, c.runs, c.scored_length, c.own_error, c.relative_error
                );
            }
        }
        let mut at = std::collections::HashMap::new();
        for s in &fill.samples {
            at.insert((s.frame, s.marker), s.position);
        }
        for (j, &(f, k)) in truth.iter().enumerate() {
            let t = trial.positions[f][idx[k]].unwrap();
            tally.samples[j][mi] = at.get(&(f, idx[k])).map(|p| (p - t).norm() * to_mm);
        }
    }
    // Per-marker baselines on the hidden trial.
    let mut cubic = Vec::new();
    let mut visible_frames = Vec::new();
    for &i in idx {
        let frames: Vec<usize> = (0..hidden.positions.len()).filter(|&f| hidden.positions[f][i].is_some()).collect();
        let y = frames.iter().map(|&f| hidden.positions[f][i].unwrap()).collect();
        cubic.push(Cubic::new(frames.iter().map(|&f| f as f64).collect(), y));
        visible_frames.push(frames);
    }
    for (j, &(f, k)) in truth.iter().enumerate() {
        let i = idx[k];
        let t = trial.positions[f][i].unwrap();
        let err = |p: Vector3<f64>| (p - t).norm() * to_mm;
        tally.samples[j][3] = cubic[k].eval(f as f64).map(err);
        let v = &visible_frames[k];
        let n = v.partition_point(|&g| g < f);
        let linear = (n > 0 && n < v.len()).then(|| {
            let (a, b) = (v[n - 1], v[n]);
            let w = (f - a) as f64 / (b - a) as f64;
            hidden.positions[a][i].unwrap() * (1.0 - w) + hidden.positions[b][i].unwrap() * w
        });
        tally.samples[j][4] = linear.map(err);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for (kk, &ii) in idx.iter().enumerate() {
            if let Some(p) = hidden.positions[f][ii] {
                a.push(full.body[kk]);
                b.push(p);
            }
        }
        let rigid = (a.len() >= 3 && subset_aspect(&a) >= MIN_SUBSET_ASPECT)
            .then(|| register(&a, &b))
            .flatten()
            .map(|r| (r.pose * Point3::from(full.body[k])).coords);
        tally.samples[j][5] = rigid.map(err);
    }
    Placement { tally, gaps: starts.len(), choice }
}

/// One row of the per-cluster table: cluster, whole cluster hidden (0/1), gap length, the mean
/// error per method, and the configuration the default chose.
type ClusterRow = (String, usize, usize, Vec<Option<f64>>, String);

fn main() {
    let Some(dir) = kinspline_io::shared_data_dir() else { return };
    let mut seeds: Vec<u64> = std::env::args().skip(1).map(|s| s.parse().expect("usage: fill_study [SEED…]")).collect();
    if seeds.is_empty() {
        seeds = SEEDS.to_vec();
    }
    let recordings = ["Optotrak", "OptiTrack", "Vicon"];
    // (recording, whole cluster?, gap index) → tally.
    let mut pooled: Vec<Vec<Vec<Tally>>> = vec![vec![vec![Tally::default(); GAPS.len()]; 2]; recordings.len()];
    let mut per_cluster: Vec<ClusterRow> = Vec::new();
    let mut gaps_hidden = vec![vec![vec![0usize; GAPS.len()]; 2]; recordings.len()];
    let mut cache: Option<(&str, MarkerTrial)> = None;
    for (ci, c) in clusters().iter().enumerate() {
        if cache.as_ref().map(|(f, _)| *f) != Some(c.file) {
            let bytes = std::fs::read(dir.join(c.file)).expect("a shared recording");
            cache = Some((c.file, read_markers(&bytes, c.file, None).expect("readable")));
        }
        let trial = &cache.as_ref().unwrap().1;
        let ri = recordings.iter().position(|r| *r == c.recording).unwrap();
        let full = track_cluster(trial, &c.labels, None).expect("a trackable cluster");
        let references: Vec<Reference> = clusters()
            .into_iter()
            .filter(|o| o.file == c.file && o.name != c.name)
            .map(|o| Reference {
                name: o.name.to_string(),
                track: track_partial_cluster(trial, &o.labels, None).expect("a trackable cluster"),
            })
            .collect();
        let complete: Vec<bool> =
            (0..trial.positions.len()).map(|f| full.markers.iter().all(|&i| trial.positions[f][i].is_some())).collect();
        for whole in [false, true] {
            for (gi, &len) in GAPS.iter().enumerate() {
                let mut cell = Tally::default();
                let mut choice = String::new();
                for (si, &seed) in seeds.iter().enumerate() {
                    let mut rng =
                        ChaCha8Rng::seed_from_u64(seed ^ ((ci as u64) << 32) ^ ((len as u64) << 8) ^ whole as u64);
                    let placed = hide_and_fill(trial, c, &full, &references, &complete, len, whole, &mut rng);
                    gaps_hidden[ri][whole as usize][gi] += placed.gaps;
                    if si == 0 {
                        choice = placed.choice;
                    }
                    cell.samples.extend(placed.tally.samples);
                }
                per_cluster.push((
                    format!("{} {}", c.recording, c.name),
                    whole as usize,
                    len,
                    (0..METHODS.len()).map(|k| stats(&cell.errors(k)).map(|s| s.0)).collect(),
                    choice,
                ));
                pooled[ri][whole as usize][gi].samples.extend(cell.samples);
            }
        }
    }
    let mode = ["one marker hidden", "whole cluster hidden"];
    let list: Vec<String> = seeds.iter().map(|s| s.to_string()).collect();
    println!("Gap placements pooled: seeds {}.\n", list.join(", "));
    for (ri, rec) in recordings.iter().enumerate() {
        for (w, m) in mode.iter().enumerate() {
            println!("#### {rec}, {m} — marker error (mm): mean / 95th percentile / max\n");
            print!("| method |");
            for (gi, len) in GAPS.iter().enumerate() {
                print!(" {len} frames ({} gaps) |", gaps_hidden[ri][w][gi]);
            }
            println!();
            println!("|---|{}", "---|".repeat(GAPS.len()));
            for (k, name) in METHODS.iter().enumerate() {
                print!("| {name} |");
                for t in &pooled[ri][w] {
                    match stats(&t.errors(k)) {
                        Some((mean, p95, max)) => {
                            let share = t.unfilled(k) as f64 / t.samples.len() as f64;
                            let note = if t.unfilled(k) > 0 {
                                format!(" ({:.0} % unfilled)", 100.0 * share)
                            } else {
                                String::new()
                            };
                            print!(" {mean:.3} / {p95:.3} / {max:.2}{note} |");
                        }
                        None => print!(" — |"),
                    }
                }
                println!();
            }
            println!();
        }
    }
    println!("#### Mean marker error (mm) per cluster\n");
    println!("| cluster | hidden | gap | {} | the default's choice (seed {}) |", METHODS.join(" | "), seeds[0]);
    println!("|---|---|---|{}---|", "---|".repeat(METHODS.len()));
    for (name, w, len, means, choice) in &per_cluster {
        let cells: Vec<String> =
            means.iter().map(|m| m.map(|v| format!("{v:.3}")).unwrap_or_else(|| "—".into())).collect();
        println!("| {name} | {} | {len} | {} | {choice} |", ["one", "all"][*w], cells.join(" | "));
    }
    println!();
    // The targets (issue 15, item 5): kinspline's mean against each baseline's on the samples
    // both fill (the rigid reconstruction fills only frames with three visible markers).
    println!("Targets (kinspline's default fill against each baseline, means over the samples both fill):\n");
    for (ri, rec) in recordings.iter().enumerate() {
        for (w, m) in mode.iter().enumerate() {
            for (gi, len) in GAPS.iter().enumerate() {
                let t = &pooled[ri][w][gi];
                let mut line = format!("* {rec}, {m}, {len} frames:");
                let mut met = true;
                for k in BASELINES {
                    let method = METHODS[k];
                    if let Some((ks, b, n)) = t.paired(0, k) {
                        let ok = ks <= b;
                        met &= ok;
                        line += &format!(
                            " {method} {b:.3} against {ks:.3} ({n} samples{});",
                            if ok { "" } else { ", kinspline worse" }
                        );
                    }
                }
                line += if met { " at least as good as every baseline: met" } else { " NOT met" };
                if w == 1 && *len >= 20 {
                    if let Some((ks, b, _)) = t.paired(0, 3) {
                        line += if ks < b {
                            "; better than per-marker cubic: met"
                        } else {
                            "; better than per-marker cubic: NOT met"
                        };
                    }
                }
                println!("{line}");
            }
        }
    }
}
