//! Generated data families that reproduce the failure modes of an automatic choice tuned on a
//! few recordings (issue 12): static positions against a *measured* independent variable with
//! near-repeated values, heavy-tailed timing jitter, noisy dense capture, very few keys, long
//! gaps inside dense capture; and, among the fresh seeds only, a box set down with an impact
//! (the Vicon box's motion, where the default is known to fall behind: docs/validation.md), a
//! robot's key-framed moves with holds and a thrown body spinning fast.
//! Every family comes from a fixed seed, so the Python peers (`scripts/peers.py`) see exactly
//! the same numbers when the tables are written out
//! (`cargo run -p kinspline-validate --example families`).

use kinspline::slerp::{angle_between, same_hemisphere, slerp};
use kinspline::{Error, KinematicSpline};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, StandardNormal};

use crate::study::{decimate, Configuration};
use crate::synthetic::{add_noise, perturb, ROTATION_NOISE, TRANSLATION_NOISE};

/// How the held-out poses of a family are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Protocol {
    /// Keep every K-th pose and the last, predict the others (the paper's study).
    Decimate(usize),
    /// Leave each interior key out in turn and predict it from all the others (static scans).
    LeaveOneOut,
}

impl Protocol {
    /// The command-line form `scripts/peers.py` takes: `--decimate K` or `--leave-one-out`.
    pub fn peers_args(&self) -> String {
        match self {
            Protocol::Decimate(k) => format!("--decimate {k}"),
            Protocol::LeaveOneOut => "--leave-one-out".into(),
        }
    }
}

/// One body's poses.
#[derive(Clone, Debug)]
pub struct Body {
    /// Body name.
    pub name: String,
    /// Parameter values (time, or a measured angle), strictly increasing.
    pub times: Vec<f64>,
    /// Poses (lengths in mm).
    pub poses: Vec<Isometry3<f64>>,
}

/// A generated data set: its bodies and how it is evaluated.
#[derive(Clone, Debug)]
pub struct Family {
    /// Short name (the ledger's key).
    pub name: &'static str,
    /// What it reproduces.
    pub description: &'static str,
    /// The bodies.
    pub bodies: Vec<Body>,
    /// The evaluation protocol.
    pub protocol: Protocol,
}

/// A way of interpolating keys: a kinspline configuration or plain slerp + linear.
#[derive(Clone, Debug)]
pub enum Method {
    /// A fixed configuration or the automatic choice.
    Spline(Configuration),
    /// Piecewise slerp of the rotation and linear interpolation of the body origin, the floor.
    SlerpLinear,
}

/// Pooled mean errors of a method on a family, and what the automatic choice picked.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// Mean geodesic rotation error over every held-out pose of every body (degrees).
    pub rotation_deg: f64,
    /// Mean distance of the body origins (mm).
    pub translation: f64,
    /// Number of predicted poses.
    pub count: usize,
    /// The configuration's names (for the automatic choice, one per body and prediction, deduplicated).
    pub choices: Vec<String>,
}

/// Piecewise slerp + linear translation at `t` between the keys (the floor of issue 12). The
/// slerp takes the shorter arc between two keys (Shoemake 1985, §3: `q` and `−q` are the same
/// rotation), as every library's slerp + linear does: a pose table may store consecutive
/// orientations in opposite hemispheres (a registration's quaternion has either sign).
pub fn slerp_linear(times: &[f64], poses: &[Isometry3<f64>], t: f64) -> Isometry3<f64> {
    let i = times.partition_point(|&x| x <= t).clamp(1, times.len() - 1) - 1;
    let u = ((t - times[i]) / (times[i + 1] - times[i])).clamp(0.0, 1.0);
    let (a, b) = (&poses[i], &poses[i + 1]);
    let d = a.translation.vector * (1.0 - u) + b.translation.vector * u;
    let qb = same_hemisphere(&b.rotation, &a.rotation);
    Isometry3::from_parts(Translation3::from(d), slerp(&a.rotation, &qb, u))
}

/// Predictions of `method` at `queries` from the keys; the name of the configuration.
fn predict(
    method: &Method,
    times: &[f64],
    poses: &[Isometry3<f64>],
    queries: &[f64],
) -> Result<(Vec<Isometry3<f64>>, String), Error> {
    match method {
        Method::SlerpLinear => {
            Ok((queries.iter().map(|&t| slerp_linear(times, poses, t)).collect(), "slerp + linear".into()))
        }
        Method::Spline(c) => {
            let (name, o) = c.resolve(times, poses)?;
            Ok((KinematicSpline::new(times, poses, &o)?.poses(queries)?, name))
        }
    }
}

/// Evaluates `method` on `family` by its protocol: pooled mean errors over every body.
pub fn evaluate(family: &Family, method: &Method) -> Result<Outcome, Error> {
    let (mut er, mut et, mut count) = (0.0, 0.0, 0usize);
    let mut choices: Vec<String> = Vec::new();
    let mut score = |gold: &[Isometry3<f64>], got: &[Isometry3<f64>], name: String| {
        for (g, p) in gold.iter().zip(got) {
            er += angle_between(&g.rotation, &p.rotation).to_degrees();
            et += (g.translation.vector - p.translation.vector).norm();
            count += 1;
        }
        if !choices.contains(&name) {
            choices.push(name);
        }
    };
    for b in &family.bodies {
        match family.protocol {
            Protocol::Decimate(k) => {
                let d = decimate(b.times.len(), k);
                let kt: Vec<f64> = d.keys.iter().map(|&i| b.times[i]).collect();
                let kp: Vec<_> = d.keys.iter().map(|&i| b.poses[i]).collect();
                let qt: Vec<f64> = d.held_out.iter().map(|&i| b.times[i]).collect();
                let gold: Vec<_> = d.held_out.iter().map(|&i| b.poses[i]).collect();
                let (got, name) = predict(method, &kt, &kp, &qt)?;
                score(&gold, &got, name);
            }
            Protocol::LeaveOneOut => {
                for j in 1..b.times.len() - 1 {
                    let (kt, kp): (Vec<f64>, Vec<_>) =
                        (0..b.times.len()).filter(|&i| i != j).map(|i| (b.times[i], b.poses[i])).unzip();
                    let (got, name) = predict(method, &kt, &kp, &[b.times[j]])?;
                    score(&[b.poses[j]], &got, name);
                }
            }
        }
    }
    let n = count.max(1) as f64;
    Ok(Outcome { rotation_deg: er / n, translation: et / n, count, choices })
}

/// Every fixed kinspline configuration compared with the default: the validation study's
/// configurations (the presets among them) and the automatic choice's candidates.
pub fn fixed_configurations() -> Vec<Configuration> {
    let mut v: Vec<Configuration> =
        kinspline::selection::candidates().into_iter().map(|(n, o)| Configuration::fixed(n, o)).collect();
    for (n, o) in kinspline::selection::auto_candidates() {
        if !v.iter().any(|c| c.name == n) {
            v.push(Configuration::fixed(n, o));
        }
    }
    // The automatic choice's fallbacks (fewer than four keys; too few left-out keys testing a
    // segment), and its screw-path candidate.
    v.push(Configuration::fixed("c2+screw-path", kinspline::selection::screw_path(kinspline::SplineOptions::c2())));
    v.push(Configuration::fixed("rounded-screw", kinspline::selection::rounded_screw()));
    v.push(Configuration::fixed(
        "time-aware+screw-path",
        kinspline::selection::screw_path(kinspline::SplineOptions::time_aware()),
    ));
    v
}

/// Flexion of the scanned "capitate" (the measured parameter), degrees, as in a CT series of
/// one wrist: `n` values in ±40° with `pairs` near-repeated pairs, each pair closer than a
/// tenth of the mean spacing (`NEAR_REPEAT`).
fn measured_parameter(n: usize, pairs: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let singles = n - pairs;
    let mut v: Vec<f64> =
        (0..singles).map(|i| -40.0 + 80.0 * (i as f64 + rng.gen_range(0.2..0.8)) / singles as f64).collect();
    let mean_spacing = 80.0 / (n - 1) as f64;
    // Pairs at distinct interior positions.
    let mut at: Vec<usize> = Vec::new();
    while at.len() < pairs {
        let i = rng.gen_range(0..singles);
        if !at.contains(&i) {
            at.push(i);
        }
    }
    for &i in &at {
        v.push(v[i] + rng.gen_range(0.02..NEAR_REPEAT) * mean_spacing);
    }
    v.sort_by(f64::total_cmp);
    v
}

/// Largest spacing of a near-repeated pair, relative to the mean spacing (issue 12: closer than
/// 1/10 of the mean spacing).
pub const NEAR_REPEAT: f64 = 0.1;

/// CT-like static positions: `bones` bones of one wrist scanned at `n` flexion angles (the
/// measured independent variable, degrees) with near-repeated values. Each scan also has its own
/// radial–ulnar deviation and pronation, not part of the parameter (a measured parameter
/// never fixes the whole posture): between the scans of a near-repeated pair the bones'
/// other rotation components differ by 3–30°. Bones rotate by a bone-specific fraction of the
/// flexion and deviation about a centre 15–40 mm away; lengths in mm.
pub fn ct_like(name: &'static str, n: usize, pairs: usize, bones: usize, seed: u64) -> Family {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let theta = measured_parameter(n, pairs, &mut rng);
    // Per scan: deviation and pronation (degrees); a near-repeated scan differs from its twin by
    // 3–30° in total.
    let mut posture: Vec<(f64, f64)> = Vec::with_capacity(n);
    let near = NEAR_REPEAT * 80.0 / (n - 1) as f64;
    for i in 0..n {
        // Dart-thrower coupling of deviation to flexion, a little pronation, and the scan's own
        // scatter (±5° and ±3°).
        let smooth = (0.25 * theta[i] + 4.0 * (theta[i] / 15.0).sin(), -0.1 * theta[i]);
        let mut p = (smooth.0 + rng.gen_range(-5.0..5.0), smooth.1 + rng.gen_range(-3.0..3.0));
        if i > 0 && theta[i] - theta[i - 1] < near {
            // The twin of a near-repeated pair: another posture, 3–30° from the first.
            let prev = posture[i - 1];
            loop {
                let diff = ((p.0 - prev.0).powi(2) + (p.1 - prev.1).powi(2)).sqrt();
                if (3.0..=30.0).contains(&diff) {
                    break;
                }
                p = (smooth.0 + rng.gen_range(-15.0..15.0), smooth.1 + rng.gen_range(-8.0..8.0));
            }
        }
        posture.push(p);
    }
    let bodies = (0..bones)
        .map(|b| {
            let gain = (rng.gen_range(0.3..1.0), rng.gen_range(0.3..1.2), rng.gen_range(0.2..1.0));
            let lever = Vector3::new(rng.gen_range(15.0..40.0), rng.gen_range(-10.0..10.0), rng.gen_range(-8.0..8.0));
            let poses = theta
                .iter()
                .zip(&posture)
                .map(|(&f, &(dev, pro))| {
                    let r = UnitQuaternion::from_euler_angles(
                        (gain.2 * pro).to_radians(),
                        (gain.1 * dev).to_radians(),
                        (gain.0 * f + 0.004 * f * f).to_radians(),
                    );
                    Isometry3::from_parts(Translation3::from(r * lever), r)
                })
                .collect();
            Body { name: format!("bone{b}"), times: theta.clone(), poses }
        })
        .collect();
    Family {
        name,
        description: "static scans against a measured flexion angle, near-repeated values",
        bodies,
        protocol: Protocol::LeaveOneOut,
    }
}

/// The wrist motion at 30 Hz for 8 s with heavy-tailed timing jitter: each frame interval is
/// the nominal one times `exp(0.5 z)` with `z` Student-t distributed with 2 degrees of freedom
/// (occasional intervals of a tenth or ten times the nominal), with the demo's noise.
pub fn heavy_tailed_jitter(seed: u64) -> Family {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let t2 = rand_distr::StudentT::new(2.0).expect("positive degrees of freedom");
    let mut t = 0.0;
    let times: Vec<f64> = (0..241)
        .map(|_| {
            let now = t;
            let z: f64 = t2.sample(&mut rng);
            t += (0.5 * z.clamp(-5.0, 5.0)).exp() / 30.0;
            now
        })
        .collect();
    let poses = add_noise(&times, seed + 1, ROTATION_NOISE, TRANSLATION_NOISE);
    Family {
        name: "heavy-tailed-jitter",
        description: "30 Hz wrist motion, frame intervals × exp(0.5·t₂)",
        bodies: vec![Body { name: "hand".into(), times, poses }],
        protocol: Protocol::Decimate(5),
    }
}

/// Marker-cluster orientation noise of the noisy dense capture (rad): 0.4°, a thigh cluster of
/// four skin markers on a 100 mm base with ~0.5 mm marker noise.
pub const THIGH_ROTATION_NOISE: f64 = 0.4 * std::f64::consts::PI / 180.0;

/// Position noise of the noisy dense capture (mm).
pub const THIGH_TRANSLATION_NOISE: f64 = 0.5;

/// Noisy dense capture: a thigh-like segment at 240 Hz for 3 s of gait (1 Hz, ±25° flexion,
/// smaller abduction and rotation), with cluster noise large against the motion of one frame
/// (≈ 0.65°), so that a spline's overshoot follows the noise.
pub fn noisy_dense(seed: u64) -> Family {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let rn = Normal::new(0.0, THIGH_ROTATION_NOISE).expect("finite sd");
    let times: Vec<f64> = (0..=720).map(|i| i as f64 / 240.0).collect();
    let tau = std::f64::consts::TAU;
    let poses = times
        .iter()
        .map(|&t| {
            let flex = 0.44 * (tau * t).sin() + 0.1 * (2.0 * tau * t + 0.5).sin();
            let abd = 0.08 * (tau * t + 1.0).sin();
            let rot = 0.12 * (tau * t + 2.0).sin();
            let r = UnitQuaternion::from_euler_angles(abd, rot, flex);
            let hip = Vector3::new(1200.0 * t, 20.0 * (2.0 * tau * t).sin(), 900.0 + 25.0 * (2.0 * tau * t).cos());
            let dr = Vector3::new(rn.sample(&mut rng), rn.sample(&mut rng), rn.sample(&mut rng));
            let dt: Vector3<f64> = Vector3::from_fn(|_, _| {
                let z: f64 = StandardNormal.sample(&mut rng);
                z * THIGH_TRANSLATION_NOISE
            });
            let r = UnitQuaternion::from_scaled_axis(dr) * r;
            Isometry3::from_parts(Translation3::from(hip + r * Vector3::new(0.0, -200.0, 0.0) + dt), r)
        })
        .collect();
    Family {
        name: "noisy-dense",
        description: "240 Hz thigh-like gait with 0.4° / 0.5 mm cluster noise",
        bodies: vec![Body { name: "thigh".into(), times, poses }],
        protocol: Protocol::Decimate(5),
    }
}

/// Very few keys: one second of the wrist motion at 30 Hz (31 frames) decimated so that
/// `keys` (3–6) remain; the held-out frames are the other 30 Hz frames.
pub fn few_keys(name: &'static str, keys: usize, seed: u64) -> Family {
    // Decimation step giving exactly `keys` keys from 31 frames (every K-th and the last).
    let k = match keys {
        3 => 15,
        4 => 10,
        5 => 8,
        _ => 7,
    };
    let times: Vec<f64> = (0..=30).map(|i| i as f64 / 30.0 + 0.4).collect();
    let poses = add_noise(&times, seed, ROTATION_NOISE, TRANSLATION_NOISE);
    Family {
        name,
        description: "1 s of the wrist motion, 3–6 keys",
        bodies: vec![Body { name: "hand".into(), times, poses }],
        protocol: Protocol::Decimate(k),
    }
}

/// Long gaps inside dense capture: the wrist motion at 60 Hz for 6 s with the demo's noise and
/// three gaps of 15–40 frames removed (a marker hidden), decimated by row as a gappy recording.
pub fn long_gaps(seed: u64) -> Family {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut keep = vec![true; 361];
    for g in 0..3 {
        let len = rng.gen_range(15..=40);
        let start = 40 + g * 110 + rng.gen_range(0..50);
        for k in keep.iter_mut().skip(start).take(len) {
            *k = false;
        }
    }
    let times: Vec<f64> = (0..361).filter(|&i| keep[i]).map(|i| i as f64 / 60.0).collect();
    let poses = add_noise(&times, seed + 1, ROTATION_NOISE, TRANSLATION_NOISE);
    Family {
        name: "long-gaps",
        description: "60 Hz wrist motion with three gaps of 15–40 frames",
        bodies: vec![Body { name: "hand".into(), times, poses }],
        protocol: Protocol::Decimate(5),
    }
}

/// Orientation noise of the set-down box at rest (rad per axis): 0.01°, an eight-marker rigid
/// body on a ~200 mm base with ~0.02 mm marker noise, so that between the moves the keys differ
/// by their noise alone.
pub const BOX_ROTATION_NOISE: f64 = 0.01 * std::f64::consts::PI / 180.0;

/// Position noise of the set-down box (mm per axis).
pub const BOX_TRANSLATION_NOISE: f64 = 0.05;

/// A box lifted, turned and set down, the Vicon box's motion (issue 12's table: its default 5 %
/// behind the time-aware rotation): at rest for 0.8–1.5 s, lifted by 50–150 mm and carried
/// 0–280 mm while turning 15–40° about a random axis over 1.2–2.0 s, then set down *while still
/// moving*: the minimum-jerk profile is cut at 60–80 % of its course, so the velocity jumps to
/// zero at the landing (an impact, as when an object meets a table or a foot the ground), and the
/// box rocks by up to 1° at 5–10 Hz, damped in ~0.1 s; then at rest to 6 s. 100 Hz, decimated
/// by 5 (20 Hz keys, the shared Vicon recording's protocol), with [`BOX_ROTATION_NOISE`] and
/// [`BOX_TRANSLATION_NOISE`]. Most of the frames are at rest, where every interpolant predicts
/// the noise and plain interpolation amplifies it least; the keys that judge the candidates are
/// those of the move, where leave-one-out, at twice the keys' spacing, favours a spline, and
/// the key at the landing, whose fold is an order of magnitude worse than any other.
pub fn set_down(seed: u64) -> Family {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (axis, rock_axis) = (random_axis(&mut rng), random_axis(&mut rng));
    let angle = rng.gen_range(15.0f64..40.0).to_radians();
    let carry = Vector3::new(rng.gen_range(-200.0..200.0), rng.gen_range(-200.0..200.0), 0.0);
    let lift = rng.gen_range(50.0..150.0);
    let (start, duration) = (rng.gen_range(0.8..1.5), rng.gen_range(1.2..2.0));
    let course = rng.gen_range(0.6..0.8);
    let (rock, rock_rate) = (rng.gen_range(0.0f64..1.0).to_radians(), rng.gen_range(5.0..10.0));
    // Minimum-jerk progress (Flash & Hogan 1985) over the part of its course the box completes.
    let min_jerk = |u: f64| u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    let times: Vec<f64> = (0..=600).map(|i| i as f64 / 100.0).collect();
    let poses: Vec<Isometry3<f64>> = times
        .iter()
        .map(|&t| {
            let s = min_jerk(((t - start) / duration).clamp(0.0, 1.0) * course) / min_jerk(course);
            let up = lift * (std::f64::consts::PI * s).sin();
            let mut r = UnitQuaternion::from_axis_angle(&axis, angle * s);
            let after = t - start - duration;
            if after > 0.0 {
                let a = rock * (-after / 0.08).exp() * (std::f64::consts::TAU * rock_rate * after).sin();
                r = UnitQuaternion::from_axis_angle(&rock_axis, a) * r;
            }
            let at = Vector3::new(50.0, -30.0, 700.0) + carry * s + Vector3::new(0.0, 0.0, up);
            Isometry3::from_parts(Translation3::from(at), r)
        })
        .collect();
    let poses = perturb(&poses, &mut rng, BOX_ROTATION_NOISE, BOX_TRANSLATION_NOISE);
    Family {
        name: "set-down",
        description: "100 Hz box lifted, turned and set down with an impact, mostly at rest",
        bodies: vec![Body { name: "box".into(), times, poses }],
        protocol: Protocol::Decimate(5),
    }
}

/// Orientation noise of the tracked tool of [`move_hold`] (rad per axis): 0.02°, a rigid marker
/// body on a robot's flange or a tool, at rest between the moves as a robot holds a pose.
pub const TOOL_ROTATION_NOISE: f64 = 0.02 * std::f64::consts::PI / 180.0;

/// Position noise of the tracked tool of [`move_hold`] (mm per axis).
pub const TOOL_TRANSLATION_NOISE: f64 = 0.05;

/// Progress along a move with a trapezoidal velocity profile (a robot controller's point-to-point
/// move): constant acceleration over the fraction `accelerating` of the move, constant speed,
/// constant deceleration; 0 at `u = 0`, 1 at `u = 1`. The acceleration jumps at four instants.
fn trapezoidal(u: f64, accelerating: f64) -> f64 {
    let top = 1.0 / (1.0 - accelerating);
    if u < accelerating {
        0.5 * top / accelerating * u * u
    } else if u < 1.0 - accelerating {
        0.5 * top * accelerating + top * (u - accelerating)
    } else {
        1.0 - 0.5 * top / accelerating * (1.0 - u).powi(2)
    }
}

/// A key-framed track with holds, as a robot or an animation rig plays it: six point-to-point
/// moves between seven poses (each turned 10–60° about a random axis from the one before and
/// moved up to 300 mm), each 0.5–1.2 s long with a trapezoidal velocity profile (15–40 % of it
/// accelerating, as much decelerating) along the geodesic (slerp and a straight line), held
/// 0.15–0.8 s between moves; tracked at 100 Hz with [`TOOL_ROTATION_NOISE`] and
/// [`TOOL_TRANSLATION_NOISE`], keys every 5th frame. The acceleration jumps at every start and
/// stop of a move, so no curve is exact there, and plain interpolation is exact along the
/// cruise of a move and at rest but not where a move starts or ends; leave-one-out, at twice
/// the keys' spacing, has plain interpolation far behind the splines, and the straight-line
/// extrapolation to the keys' own spacing once took the rotation to it, up to 30 % behind the
/// paper's rotation (`selection::plain_cannot_win`).
pub fn move_hold(seed: u64) -> Family {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut way = vec![Isometry3::identity()];
    for _ in 0..6 {
        let axis = random_axis(&mut rng);
        let angle = rng.gen_range(10.0f64..60.0).to_radians();
        let step =
            Vector3::new(rng.gen_range(-300.0..300.0), rng.gen_range(-300.0..300.0), rng.gen_range(-100.0..100.0));
        let last = way[way.len() - 1];
        way.push(Isometry3::from_parts(
            Translation3::from(last.translation.vector + step),
            UnitQuaternion::from_axis_angle(&axis, angle) * last.rotation,
        ));
    }
    // The moves' start times and durations, with the holds between them.
    let mut moves = Vec::new();
    let mut t = rng.gen_range(0.2..0.6);
    for _ in 0..6 {
        let duration = rng.gen_range(0.5..1.2);
        moves.push((t, duration));
        t += duration + rng.gen_range(0.15..0.8);
    }
    let accelerating = rng.gen_range(0.15..0.4);
    let times: Vec<f64> = (0..=(t * 100.0) as usize).map(|i| i as f64 / 100.0).collect();
    let poses: Vec<Isometry3<f64>> = times
        .iter()
        .map(|&t| {
            // The move under way (or the last one begun), and how far along it is.
            let k = moves.iter().rposition(|&(start, _)| t >= start);
            let (k, u) = k.map_or((0, 0.0), |k| (k, ((t - moves[k].0) / moves[k].1).min(1.0)));
            let s = trapezoidal(u, accelerating);
            let (a, b) = (way[k], way[k + 1]);
            let at = a.translation.vector * (1.0 - s) + b.translation.vector * s;
            Isometry3::from_parts(Translation3::from(at), a.rotation.slerp(&b.rotation, s))
        })
        .collect();
    let poses = perturb(&poses, &mut rng, TOOL_ROTATION_NOISE, TOOL_TRANSLATION_NOISE);
    Family {
        name: "move-hold",
        description: "100 Hz key-framed moves with trapezoidal velocity and holds (a robot's track)",
        bodies: vec![Body { name: "tool".into(), times, poses }],
        protocol: Protocol::Decimate(5),
    }
}

/// A thrown body spinning fast: 1–2 turns per second about an axis that precesses at 0.8 rad/s,
/// on a ballistic path (launched at 1–3 m/s forward, ±0.5 m/s sideways, 2–4 m/s up, under
/// gravity), for 1.5 s at 100 Hz with the demo's noise, keys every 5th frame: 18–36° of rotation
/// between keys. The spin about a slowly moving axis is nearly a geodesic between keys, so plain
/// interpolation is close to the splines at the keys' spacing and far behind them at twice it.
pub fn fast_spin(seed: u64) -> Family {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let spin = rng.gen_range(1.0..2.0) * std::f64::consts::TAU;
    let (axis, precession) = (random_axis(&mut rng), random_axis(&mut rng));
    let launch =
        Vector3::new(rng.gen_range(1000.0..3000.0), rng.gen_range(-500.0..500.0), rng.gen_range(2000.0..4000.0));
    let gravity = Vector3::new(0.0, 0.0, -9810.0);
    let times: Vec<f64> = (0..=150).map(|i| i as f64 / 100.0).collect();
    let poses: Vec<Isometry3<f64>> = times
        .iter()
        .map(|&t| {
            let now = UnitQuaternion::from_axis_angle(&precession, 0.8 * t) * axis;
            Isometry3::from_parts(
                Translation3::from(launch * t + 0.5 * gravity * t * t),
                UnitQuaternion::from_axis_angle(&now, spin * t),
            )
        })
        .collect();
    let poses = perturb(&poses, &mut rng, ROTATION_NOISE, TRANSLATION_NOISE);
    Family {
        name: "fast-spin",
        description: "a thrown body spinning 1–2 turns/s, 100 Hz, 18–36° between keys",
        bodies: vec![Body { name: "ball".into(), times, poses }],
        protocol: Protocol::Decimate(5),
    }
}

/// A direction drawn uniformly from the cube's directions (normalised), as [`set_down`] draws its axes.
fn random_axis(rng: &mut ChaCha8Rng) -> Unit<Vector3<f64>> {
    Unit::new_normalize(Vector3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)))
}

/// Every family of issue 12, from fixed seeds.
pub fn all() -> Vec<Family> {
    vec![
        ct_like("ct-like-5", 5, 2, 8, 1210),
        ct_like("ct-like-7", 7, 2, 8, 1201),
        ct_like("ct-like-11", 11, 3, 8, 1202),
        heavy_tailed_jitter(1203),
        noisy_dense(1204),
        few_keys("few-keys-3", 3, 1205),
        few_keys("few-keys-4", 4, 1206),
        few_keys("few-keys-5", 5, 1207),
        few_keys("few-keys-6", 6, 1208),
        long_gaps(1209),
    ]
}

/// First seed of [`fresh`]: far from the seeds [`all`] uses (1201–1210), which the automatic
/// choice was tuned on.
pub const FRESH_SEED: u64 = 90_000;

/// Every generator of [`all`] (and CT-like scans at 5 positions, the box set down with an
/// impact, [`set_down`], the key-framed moves with holds, [`move_hold`], and the thrown body
/// spinning, [`fast_spin`]) at seed `s` (from [`FRESH_SEED`] on): data the automatic choice was
/// not tuned on, for the check that its floor is not an artefact of the committed seeds
/// (`families seeds N [FIRST]`, `tests/families.rs`). `set_down` and `fast_spin` are here and not
/// in [`all`]: on them the default is known to miss issue 12's 2 % at some seeds
/// (docs/validation.md), which the committed families' test would have to exempt; the fresh
/// seeds' bound holds on them. `move_hold` came with them and has no committed seed yet (its
/// peers are not in the ledger).
pub fn fresh(s: u64) -> Vec<Family> {
    vec![
        ct_like("ct-like-5", 5, 2, 8, s),
        ct_like("ct-like-7", 7, 2, 8, s),
        ct_like("ct-like-11", 11, 3, 8, s),
        heavy_tailed_jitter(s),
        noisy_dense(s),
        few_keys("few-keys-3", 3, s),
        few_keys("few-keys-4", 4, s),
        few_keys("few-keys-5", 5, s),
        few_keys("few-keys-6", 6, s),
        long_gaps(s),
        set_down(s),
        move_hold(s),
        fast_spin(s),
    ]
}

/// The family as a pose table (`body,time,qw,qx,qy,qz,x,y,z`, every number round-trip exact),
/// the form `scripts/peers.py` reads.
pub fn to_csv(family: &Family) -> String {
    let mut s = String::from("body,time,qw,qx,qy,qz,x,y,z\n");
    for b in &family.bodies {
        for (t, p) in b.times.iter().zip(&b.poses) {
            let (q, d) = (p.rotation.quaternion(), p.translation.vector);
            s += &format!("{},{t:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}\n", b.name, q.w, q.i, q.j, q.k, d.x, d.y, d.z);
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ct_like_has_near_repeated_pairs_with_off_axis_differences() {
        let f = ct_like("x", 9, 2, 3, 7);
        let t = &f.bodies[0].times;
        let mean = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
        let close: Vec<usize> = (1..t.len()).filter(|&i| t[i] - t[i - 1] < NEAR_REPEAT * mean).collect();
        assert!(close.len() >= 2, "{t:?}");
        assert!(t.windows(2).all(|w| w[1] > w[0]));
        let p = &f.bodies[1].poses;
        for &i in &close {
            let deg = angle_between(&p[i].rotation, &p[i - 1].rotation).to_degrees();
            assert!(deg > 0.5, "the bones of a near-repeated pair differ ({deg}°)");
        }
    }

    #[test]
    fn set_down_rests_moves_and_lands_at_speed() {
        for seed in [1, 2, 3] {
            let b = &set_down(seed).bodies[0];
            let steps: Vec<f64> =
                b.poses.windows(2).map(|w| (w[1].translation.vector - w[0].translation.vector).norm()).collect();
            let max = steps.iter().cloned().fold(0.0, f64::max);
            // Moving: more than a millimetre per frame (the noise alone moves the box ~0.1 mm).
            let first = steps.iter().position(|&s| s > 1.0).expect("the box moves");
            let last = steps.iter().rposition(|&s| s > 1.0).expect("the box moves");
            assert!(b.times[first] > 0.7 && b.times[last] < 3.6, "seed {seed}: moves {first}..{last}");
            // An impact: the last moving frame is still fast, then the box is at rest.
            assert!(steps[last] > 0.3 * max, "seed {seed}: lands at {} of the peak speed", steps[last] / max);
            assert!(steps[last + 1..].iter().all(|&s| s < 0.5), "seed {seed}: at rest after landing");
            let turn = angle_between(&b.poses[0].rotation, &b.poses[b.poses.len() - 1].rotation).to_degrees();
            assert!((14.0..41.0).contains(&turn), "seed {seed}: turns {turn}°");
        }
    }

    #[test]
    fn few_keys_gives_the_asked_number_of_keys() {
        for k in 3..=6 {
            let f = few_keys("x", k, 1);
            let Protocol::Decimate(step) = f.protocol else { panic!() };
            assert_eq!(decimate(f.bodies[0].times.len(), step).keys.len(), k);
        }
    }

    #[test]
    fn slerp_linear_passes_through_the_keys_and_halves() {
        let f = long_gaps(3);
        let b = &f.bodies[0];
        let p = slerp_linear(&b.times, &b.poses, b.times[4]);
        assert!(angle_between(&p.rotation, &b.poses[4].rotation) < 1e-12);
        let mid = slerp_linear(&b.times, &b.poses, 0.5 * (b.times[0] + b.times[1]));
        let want = 0.5 * (b.poses[0].translation.vector + b.poses[1].translation.vector);
        assert!((mid.translation.vector - want).norm() < 1e-12);
    }

    #[test]
    fn slerp_linear_takes_the_shorter_arc_whatever_the_stored_sign() {
        let a = Isometry3::identity();
        let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 0.4));
        let flipped = Isometry3::from_parts(Translation3::identity(), UnitQuaternion::new_unchecked(-r.into_inner()));
        let mid = slerp_linear(&[0.0, 1.0], &[a, flipped], 0.5);
        assert!((mid.rotation.angle() - 0.2).abs() < 1e-12, "{}", mid.rotation.angle());
    }
}
