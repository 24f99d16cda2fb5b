//! Issue 15, items 1–3: poses from partial clusters (three of four markers) and rigid-body
//! gap filling, on motions the test makes itself; the C3D writer's appended parameter group.

use kinspline_io::c3d::read_c3d;
use kinspline_io::c3d_write::{
    append_group, replace_points, write_new_c3d, NewC3d, NewParameter, ParameterValue, PointSample, Storage,
};
use kinspline_io::marker_fill::{default_spline, fill_cluster, FillOptions};
use kinspline_io::markers::{track_partial_cluster, ClusterError, MarkerTrial};
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};

const RATE: f64 = 100.0;

fn cluster() -> Vec<Vector3<f64>> {
    vec![
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(90.0, 0.0, 10.0),
        Vector3::new(15.0, 70.0, 0.0),
        Vector3::new(30.0, 25.0, 50.0),
    ]
}

fn motion(f: usize) -> Isometry3<f64> {
    let t = f as f64 / RATE;
    Isometry3::from_parts(
        Translation3::new(400.0 + 120.0 * t, 60.0 * (2.0 * t).sin(), 900.0 + 30.0 * t * t),
        UnitQuaternion::from_euler_angles(0.5 * t, -0.7 * (1.5 * t).sin(), 1.2 * t),
    )
}

/// Gaussian noise from a 64-bit LCG (Box–Muller): test noise only.
struct Noise(u64);
impl Noise {
    fn gauss(&mut self) -> f64 {
        let mut u = || {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }
}

/// A trial of the cluster moved by `pose(f)`, noise `sigma` (none in frame 0, the reference),
/// with the samples `hide(f, k)` missing.
fn trial(
    frames: usize,
    sigma: f64,
    pose: impl Fn(usize) -> Isometry3<f64>,
    hide: impl Fn(usize, usize) -> bool,
) -> MarkerTrial {
    let mut noise = Noise(7);
    let positions = (0..frames)
        .map(|f| {
            cluster()
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    let p = (pose(f) * Point3::from(*c)).coords;
                    let s = if f == 0 { 0.0 } else { sigma };
                    let p = p + Vector3::new(noise.gauss(), noise.gauss(), noise.gauss()) * s;
                    (!hide(f, k)).then_some(p)
                })
                .collect()
        })
        .collect();
    MarkerTrial {
        labels: ["M1", "M2", "M3", "M4"].map(String::from).to_vec(),
        rate: RATE,
        units: "mm".into(),
        times: (0..frames).map(|f| f as f64 / RATE).collect(),
        positions,
        warnings: vec![],
    }
}

fn labels() -> Vec<String> {
    ["M1", "M2", "M3", "M4"].map(String::from).to_vec()
}

/// The pose `track_partial_cluster` should find in frame `f`: body frame parallel to the
/// global axes in frame 0, origin at the cluster's centroid there.
fn expected(pose: &impl Fn(usize) -> Isometry3<f64>, f: usize) -> Isometry3<f64> {
    let c = cluster();
    let centroid = c.iter().map(|p| (pose(0) * Point3::from(*p)).coords).sum::<Vector3<f64>>() / c.len() as f64;
    pose(f) * pose(0).inverse() * Translation3::from(centroid)
}

#[test]
fn three_of_four_markers_give_the_known_pose_noise_free() {
    // Every frame but the reference lacks one marker, in turn.
    let t = trial(200, 0.0, motion, |f, k| f > 0 && f % 4 == k);
    let track = track_partial_cluster(&t, &labels(), None).unwrap();
    assert_eq!((track.poses.len(), track.missing, track.reference_frame), (200, 0, 0));
    assert_eq!(track.used.iter().filter(|&&u| u == 3).count(), 199);
    for (i, &f) in track.frames.iter().enumerate() {
        let e = expected(&motion, f);
        let p = track.poses[i];
        assert!(p.rotation.angle_to(&e.rotation) < 1e-9, "frame {f}");
        assert!((p.translation.vector - e.translation.vector).norm() < 1e-9, "frame {f}");
        assert!(track.rms[i] < 1e-9);
    }
}

#[test]
fn three_of_four_markers_with_noise_spread_as_expected() {
    // Marker 4 hidden in every frame but the (noise-free) reference: the subset M1–M3 always.
    let sigma = 0.5;
    let frames = 1500;
    let t = trial(frames, sigma, motion, |f, k| f > 0 && k == 3);
    let track = track_partial_cluster(&t, &labels(), None).unwrap();
    assert_eq!(track.poses.len(), frames);
    // First-order theory of least-squares registration: the rotation error (a small rotation
    // vector θ) has covariance σ² A⁻¹, A = Σ (|pₖ|² I − pₖ pₖᵀ) over the used markers relative
    // to their centroid; the used markers' centroid has error σ²/n I.
    let body = &track.body[..3];
    let c = body.iter().sum::<Vector3<f64>>() / 3.0;
    let mut a = Matrix3::zeros();
    for p in body {
        let q = p - c;
        a += Matrix3::identity() * q.norm_squared() - q * q.transpose();
    }
    let predicted_angle = sigma.powi(2) * a.try_inverse().unwrap().trace();
    let predicted_centroid = 3.0 * sigma.powi(2) / 3.0;
    let (mut angle, mut centroid) = (0.0, 0.0);
    for (i, &f) in track.frames.iter().enumerate().skip(1) {
        let e = expected(&motion, f);
        let d = track.poses[i].rotation * e.rotation.inverse();
        angle += d.scaled_axis().norm_squared();
        let pc = track.poses[i] * Point3::from(c);
        let ec = e * Point3::from(c);
        centroid += (pc - ec).norm_squared();
    }
    let n = (frames - 1) as f64;
    let (ra, rc) = (angle / n / predicted_angle, centroid / n / predicted_centroid);
    // 1499 frames: the mean of a χ²-like sum is within ±10 % of its expectation.
    assert!((0.85..1.15).contains(&ra), "rotation error variance {ra} × the predicted");
    assert!((0.85..1.15).contains(&rc), "centroid error variance {rc} × the predicted");
    // The residual: 3 markers, 6 parameters fitted from 9 coordinates → E[rms²] = σ² (9−6)/3.
    let rms2 = track.rms[1..].iter().map(|r| r * r).sum::<f64>() / n;
    assert!((rms2 / sigma.powi(2) - 1.0).abs() < 0.15, "rms² {rms2}");
}

#[test]
fn too_few_and_near_collinear_frames_are_left_out_and_counted() {
    // M1, M2 and a third marker nearly on their line: with M3 (the off-line one) hidden, the
    // visible M1, M2, M4' subset is near-collinear.
    let body = [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(100.0, 0.0, 0.0),
        Vector3::new(10.0, 80.0, 0.0),
        Vector3::new(50.0, 2.0, 0.0),
    ];
    let positions = (0..30)
        .map(|f| {
            body.iter()
                .enumerate()
                .map(|(k, b)| {
                    let hidden = ((10..15).contains(&f) && k == 2) || ((20..22).contains(&f) && k >= 1);
                    (!hidden).then(|| (motion(f) * Point3::from(*b)).coords)
                })
                .collect()
        })
        .collect();
    let t = MarkerTrial {
        labels: labels(),
        rate: RATE,
        units: "mm".into(),
        times: (0..30).map(|f| f as f64 / RATE).collect(),
        positions,
        warnings: vec![],
    };
    let track = track_partial_cluster(&t, &labels(), None).unwrap();
    assert_eq!((track.collinear, track.too_few, track.missing, track.poses.len()), (5, 2, 7, 23));
    // Never three visible: an error naming the most seen together.
    let t2 = trial(10, 0.0, motion, |_, k| k >= 2);
    let e = track_partial_cluster(&t2, &labels(), None).unwrap_err();
    assert_eq!(e, ClusterError::TooFewVisible { most: 2, of: 4 });
    assert!(e.to_string().contains("no frame has three of the cluster's 4 markers"), "{e}");
}

/// A motion the default spline reproduces exactly: a constant rotation rate about a fixed axis
/// through the cluster's centroid, which moves on a straight line at constant speed.
fn rigid_line(f: usize) -> Isometry3<f64> {
    let t = f as f64 / RATE;
    let c = cluster().iter().sum::<Vector3<f64>>() / 4.0;
    let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.5, 0.8) * t);
    Isometry3::from_parts(
        Translation3::from(Vector3::new(100.0, 200.0, 800.0) + Vector3::new(150.0, -40.0, 25.0) * t),
        r,
    ) * Translation3::from(-c)
}

#[test]
fn a_rigid_motion_with_known_poses_is_filled_exactly() {
    // One marker missing in frames 20..30 (pose measured from three), the whole cluster in
    // 50..62 (pose interpolated), M2 from 90 to the end (pose measured), M1 and M2 in 70..75
    // (two visible: pose interpolated), and a gap over the limit in 120..140.
    let hide = |f: usize, k: usize| {
        (20..30).contains(&f) && k == 0
            || (50..62).contains(&f)
            || (70..75).contains(&f) && k <= 1
            || f >= 90 && k == 1
            || (120..140).contains(&f)
    };
    let t = trial(160, 0.0, rigid_line, hide);
    let options = FillOptions { max_gap_frames: 12, blend_ends: true, reference_frame: None };
    let fill = fill_cluster(&t, &labels(), &options, &default_spline).unwrap();
    assert_eq!(fill.interpolated_frames, 12 + 5);
    assert_eq!(fill.refused.len(), 1);
    assert_eq!((fill.refused[0].first, fill.refused[0].last), (120, 139));
    let mut filled = std::collections::HashSet::new();
    let mut worst: f64 = 0.0;
    for s in &fill.samples {
        let truth = (rigid_line(s.frame) * Point3::from(cluster()[s.marker])).coords;
        worst = worst.max((s.position - truth).norm());
        filled.insert((s.frame, s.marker));
    }
    assert!(worst < 1e-6, "worst filled marker {worst} mm from the truth");
    for f in 0..160 {
        for k in 0..4 {
            let want = hide(f, k) && !(120..140).contains(&f);
            assert_eq!(filled.contains(&(f, k)), want, "frame {f} marker {k}");
        }
    }
    // Without blending: the same (the offsets are zero on a rigid cluster).
    let plain = fill_cluster(&t, &labels(), &FillOptions { blend_ends: false, ..options }, &default_spline).unwrap();
    assert_eq!(plain.samples.len(), fill.samples.len());
    for (a, b) in plain.samples.iter().zip(&fill.samples) {
        assert!((a.position - b.position).norm() < 1e-9);
    }
}

#[test]
fn blending_joins_the_measured_track_at_both_ends() {
    // A marker that drifts on the body (skin): its rigid prediction misses the drift; the
    // blended fill adds the measured-minus-predicted offsets of the gap's two neighbours,
    // blended linearly, and comes closer to the truth.
    let drift = |f: usize| Vector3::new(0.05, -0.02, 0.03) * f as f64;
    let mut t = trial(100, 0.0, rigid_line, |f, k| (40..50).contains(&f) && k == 2);
    let truth: Vec<Vector3<f64>> =
        (0..100).map(|f| (rigid_line(f) * Point3::from(cluster()[2])).coords + drift(f)).collect();
    for f in 0..100 {
        if let Some(p) = t.positions[f][2].as_mut() {
            *p += drift(f);
        }
    }
    let options = FillOptions { max_gap_frames: 10, blend_ends: true, reference_frame: None };
    let fill = fill_cluster(&t, &labels(), &options, &default_spline).unwrap();
    let plain = fill_cluster(&t, &labels(), &FillOptions { blend_ends: false, ..options }, &default_spline).unwrap();
    assert_eq!((fill.samples.len(), plain.samples.len()), (10, 10));
    // The gap frames' poses come from M1, M2, M4: the end offsets from poses registered from
    // the same three markers there.
    let track = &fill.track;
    let offset = |f: usize| {
        let a: Vec<Vector3<f64>> = [0, 1, 3].iter().map(|&j| track.body[j]).collect();
        let b: Vec<Vector3<f64>> = [0, 1, 3].iter().map(|&j| t.positions[f][j].unwrap()).collect();
        let r = kinspline::registration::register(&a, &b).unwrap();
        t.positions[f][2].unwrap() - (r.pose * Point3::from(track.body[2])).coords
    };
    let (before, after) = (offset(39), offset(50));
    let (mut e_blend, mut e_plain) = (0.0, 0.0);
    for (s, p) in fill.samples.iter().zip(&plain.samples) {
        let w = (s.frame - 39) as f64 / 11.0;
        let blend = before * (1.0 - w) + after * w;
        assert!((s.position - p.position - blend).norm() < 1e-9, "frame {}", s.frame);
        e_blend += (s.position - truth[s.frame]).norm();
        e_plain += (p.position - truth[s.frame]).norm();
    }
    assert!(e_blend < 0.5 * e_plain, "blended {e_blend} against rigid only {e_plain}");
}

#[test]
fn a_marker_sliding_on_the_body_follows_its_own_track_where_the_whole_cluster_is_hidden() {
    // M3 slides over the body along a slow curve (skin over bone, 25 mm): the pose of the rigid
    // reference configuration, end offsets blended linearly, misses the slide mid-gap; the
    // marker's own cubic spline follows it. Hidden runs of the whole cluster in the trial's
    // complete stretches show it, and the fill leans on the marker's own track there.
    let slide = |f: usize| Vector3::new(0.0, 25.0 * (f as f64 / 40.0).sin(), 0.0);
    let gap = 200..240;
    let mut t = trial(500, 0.0, rigid_line, |f, _| gap.contains(&f));
    let truth = |f: usize| (rigid_line(f) * Point3::from(cluster()[2] + slide(f))).coords;
    for f in 0..500 {
        if let Some(p) = t.positions[f][2].as_mut() {
            *p = truth(f);
        }
    }
    let options = FillOptions { max_gap_frames: 40, blend_ends: true, reference_frame: None };
    let fill = fill_cluster(&t, &labels(), &options, &default_spline).unwrap();
    let rigid = fill_cluster(&t, &labels(), &FillOptions { blend_ends: false, ..options }, &default_spline).unwrap();
    let hidden = fill.hidden_cluster.iter().find(|h| h.length == 40).expect("the gap's length");
    assert!(hidden.runs >= 5, "{hidden:?}");
    let m = hidden.mixes[2];
    assert!(m.line + m.cubic > 0.0 && (m.bridged + m.line + m.cubic - 1.0).abs() < 1e-12, "{m:?}");
    let error = |f: &kinspline_io::marker_fill::ClusterFill| {
        let e: Vec<f64> =
            f.samples.iter().filter(|s| s.marker == 2).map(|s| (s.position - truth(s.frame)).norm()).collect();
        assert_eq!(e.len(), gap.len());
        e.iter().sum::<f64>() / e.len() as f64
    };
    assert!(error(&fill) < 0.5 * error(&rigid), "{} against the rigid prediction's {}", error(&fill), error(&rigid));
}

#[test]
fn an_appended_group_keeps_every_other_byte_and_reads_back() {
    for storage in [Storage::Float { scale: 0.1 }, Storage::Integer { scale: 0.1 }] {
        let labels = ["A", "B", "C"];
        let frames: Vec<Vec<Option<[f32; 3]>>> = (0..40)
            .map(|f| (0..3).map(|p| (f != 7 || p != 1).then_some([f as f32, p as f32, 9.0])).collect())
            .collect();
        let spec = NewC3d { storage, ..NewC3d::float(&labels, 100.0, "mm") };
        let input = write_new_c3d(&spec, &frames).unwrap();
        let c = read_c3d(&input, "in.c3d").unwrap();
        let replaced = replace_points(
            &input,
            &c,
            &[PointSample { frame: 7, point: 1, value: Some([7.0, 1.0, 9.0]), residual: 0.0 }],
        )
        .unwrap();
        // Small group: fits the section's free bytes; large one (3 × 255 floats × 4): a new block.
        for n in [2usize, 700] {
            let params = vec![
                NewParameter {
                    name: "FILLED".into(),
                    description: "count".into(),
                    value: ParameterValue::Floats(vec![], vec![1.0]),
                },
                NewParameter {
                    name: "NOTE".into(),
                    description: String::new(),
                    value: ParameterValue::Text("hello".into()),
                },
                NewParameter {
                    name: "RUNS".into(),
                    description: "runs".into(),
                    value: ParameterValue::Floats(vec![3, n.min(255)], (0..3 * n.min(255)).map(|v| v as f32).collect()),
                },
                NewParameter {
                    name: "RUNS2".into(),
                    description: "runs".into(),
                    value: ParameterValue::Floats(
                        vec![3, n.saturating_sub(255).min(255)],
                        vec![1.0; 3 * n.saturating_sub(255).min(255)],
                    ),
                },
            ];
            let out = append_group(&replaced, &c, "KINSPLINE", "test group", &params).unwrap();
            let back = read_c3d(&out, "out.c3d").unwrap();
            assert!(back.warnings.is_empty(), "{:?}", back.warnings);
            assert_eq!((back.frames, back.labels.clone(), back.rate), (40, c.labels.clone(), 100.0));
            for f in 0..40 {
                for p in 0..3 {
                    assert_eq!(back.point(f, p), read_c3d(&replaced, "r").unwrap().point(f, p), "{storage:?} {n}");
                }
            }
            let shift = out.len() - replaced.len();
            assert_eq!(shift % 512, 0);
            assert_eq!(shift > 0, n == 700, "{storage:?} {n}: the section grows only when it must");
            // The point data, moved as a whole.
            let data = c.layout().data_offset;
            assert_eq!(&out[data + shift..], &replaced[data..]);
            // The header but its data start word, the parameter section before the new group
            // but the last record's offset word: unchanged.
            assert_eq!(&out[..16], &replaced[..16]);
            assert_eq!(&out[18..512], &replaced[18..512]);
            let differing: Vec<usize> = (512..data).filter(|&i| out[i] != replaced[i]).collect();
            let first_new = out.windows(9).position(|w| w == b"KINSPLINE").unwrap() - 2;
            // Before the new group: at most the block count, POINT:DATA_START and the last
            // record's offset word.
            let before = differing.iter().filter(|&&i| i < first_new).count();
            assert!(before <= if shift > 0 { 5 } else { 2 }, "{storage:?} {n}: {differing:?} before {first_new}");
            assert!(append_group(&out, &back, "KINSPLINE", "", &[])
                .unwrap_err()
                .message
                .contains("already has a parameter group KINSPLINE"));
        }
    }
}

#[test]
fn each_gap_length_is_bridged_by_the_spline_chosen_for_it() {
    // The whole cluster hidden in 30..33 (3 frames) and 60..72 (12 frames): the builder is
    // asked once per length, and each gap's poses come from the configuration it gave for that
    // length (here the C² spline for short gaps, slerp with rounded corners for long ones).
    let hide = |f: usize, _: usize| (30..33).contains(&f) || (60..72).contains(&f);
    let t = trial(120, 0.0, motion, hide);
    let asked = std::cell::RefCell::new(Vec::new());
    let build = |_: &[f64], _: &[Isometry3<f64>], run: usize| {
        asked.borrow_mut().push(run);
        Ok(if run <= 5 {
            (kinspline::SplineOptions::c2(), "c2".to_string())
        } else {
            (kinspline::selection::rounded(), "rounded".to_string())
        })
    };
    let options = FillOptions { max_gap_frames: 20, blend_ends: false, reference_frame: None };
    let fill = fill_cluster(&t, &labels(), &options, &build).unwrap();
    assert_eq!(*asked.borrow(), vec![3, 12]);
    assert_eq!(fill.spline, "c2 (gaps of 3 frames); rounded (gaps of 12 frames)");
    let track = &fill.track;
    let spline = |o: &kinspline::SplineOptions| kinspline::KinematicSpline::new(&track.times, &track.poses, o).unwrap();
    let (short, long) = (spline(&kinspline::SplineOptions::c2()), spline(&kinspline::selection::rounded()));
    assert_eq!(fill.samples.len(), 4 * 15);
    for s in &fill.samples {
        let from = if s.frame < 50 { &short } else { &long };
        let want = (from.pose(t.times[s.frame]).unwrap() * Point3::from(track.body[s.marker])).coords;
        assert!((s.position - want).norm() < 1e-9, "frame {} marker {}", s.frame, s.marker);
    }
    // The default asks the automatic choice for each length (runs of that many poses left out).
    let default = fill_cluster(&t, &labels(), &options, &default_spline).unwrap();
    let choice = |run| kinspline::selection::choose_for_gaps(&track.times, &track.poses, run).unwrap().name;
    let (a, b) = (choice(3), choice(12));
    let want = if a == b { a } else { format!("{a} (gaps of 3 frames); {b} (gaps of 12 frames)") };
    assert_eq!(default.spline, want);
}

/// Where the pose is measured in a marker's gap, the fill leans on the marker's own straight line
/// as far as the trial's complete stretches say it predicts better: with marker noise, short gaps
/// lean on it and long ones on the pose.
#[test]
fn gaps_with_a_measured_pose_lean_on_the_markers_own_track_by_gap_length() {
    let (short, long) = (100..103, 300..340);
    let hidden = |f: usize, k: usize| k == 1 && (short.contains(&f) || long.contains(&f));
    let noisy = trial(600, 0.5, motion, hidden);
    let truth = trial(600, 0.5, motion, |_, _| false);
    let options = FillOptions { max_gap_frames: 10, blend_ends: true, reference_frame: None };
    let fill = fill_cluster(&noisy, &labels(), &options, &default_spline).unwrap();
    let weight = |len: usize| fill.own_track.iter().find(|o| o.marker == 1 && o.length == len).unwrap();
    let (w3, w40) = (weight(3), weight(40));
    assert_eq!(
        (w3.runs, w40.runs),
        (kinspline_io::own_track::OWN_TRACK_FOLDS, kinspline_io::own_track::OWN_TRACK_FOLDS)
    );
    let (l3, l40) = (w3.mix.line, w40.mix.line);
    assert!(l3 > l40, "short gaps {l3} against long {l40}");
    assert!(l3 > 0.3, "three frames of a 0.5 mm noisy cluster at 100 Hz: weight {l3}");
    // The filled samples against the recorded ones (themselves noisy by 0.5 mm per coordinate,
    // 0.8 mm in distance on average): the line over three frames has no motion error to speak
    // of, so the fill stays at the noise's size.
    let err: f64 = fill
        .samples
        .iter()
        .filter(|s| short.contains(&s.frame))
        .map(|s| (s.position - truth.positions[s.frame][1].unwrap()).norm())
        .sum::<f64>()
        / short.len() as f64;
    println!("mixes {:?} (3 frames), {:?} (40 frames); error over the short gap {err} mm", w3.mix, w40.mix);
    assert!(err < 1.5, "short gap: {err} mm");
    assert_eq!(fill.samples.len(), 43);
}

/// Where the pose is bridged by the spline but one or two of the cluster's markers are still
/// visible, the bridged pose is moved onto them: the rebuilt markers then err only by what those
/// markers cannot fix (the turn about the line through two, the rotation for one), far less than
/// with the whole cluster hidden over as many frames. A fast turning motion, so that the spline
/// alone errs by millimetres across 60 frames.
#[test]
fn a_bridged_pose_is_moved_onto_the_markers_still_visible() {
    let fast = |f: usize| {
        let t = f as f64 / RATE;
        Isometry3::from_parts(
            Translation3::new(400.0 + 300.0 * (3.0 * t).sin(), 200.0 * (2.0 * t).cos(), 900.0),
            UnitQuaternion::from_euler_angles(1.5 * (2.5 * t).sin(), -1.2 * (1.7 * t).sin(), 2.0 * t),
        )
    };
    let (two, one, none) = (100..160, 250..310, 400..460);
    let hidden = |f: usize, k: usize| (two.contains(&f) && k >= 2) || (one.contains(&f) && k >= 1) || none.contains(&f);
    let trial = trial(600, 0.0, fast, hidden);
    let options = FillOptions { max_gap_frames: 60, blend_ends: true, reference_frame: Some(0) };
    let fill = fill_cluster(&trial, &labels(), &options, &default_spline).unwrap();
    assert_eq!(fill.interpolated_frames, 180);
    let mean_error = |range: &std::ops::Range<usize>| {
        let e: Vec<f64> = fill
            .samples
            .iter()
            .filter(|s| range.contains(&s.frame))
            .map(|s| {
                let truth = (fast(s.frame) * Point3::from(cluster()[s.marker])).coords;
                (s.position - truth).norm()
            })
            .collect();
        e.iter().sum::<f64>() / e.len() as f64
    };
    let (e2, e1, e0) = (mean_error(&two), mean_error(&one), mean_error(&none));
    println!("mean error with two markers visible {e2} mm, one {e1} mm, none {e0} mm");
    assert!(e0 > 0.5, "the spline alone should err across 60 fast frames: {e0} mm");
    assert!(e2 < e0 / 5.0, "two visible markers: {e2} against {e0} mm");
    assert!(e1 < e0, "one visible marker: {e1} against {e0} mm");
}

#[test]
fn the_method_text_fits_a_c3d_parameter() {
    // A C3D text parameter's dimension holds at most 255 characters; the fill's METHOD says the
    // longest gap it bridges, up to usize::MAX frames.
    for blend in [true, false] {
        for relative in [true, false] {
            let m = kinspline_io::marker_fill::fill_method(usize::MAX, blend, relative);
            assert!(m.len() <= 255, "{} characters: {m}", m.len());
        }
    }
}
