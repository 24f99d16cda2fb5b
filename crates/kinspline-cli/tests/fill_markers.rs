//! `kinspline fill-markers` (issue 15, items 2–3): a rigid cluster with gaps, written as C3D
//! (float and integer storage) and TRC, filled; the output keeps every other byte, the filled
//! samples are where the truth is, marked, and listed in the KINSPLINE parameter group.

use assert_cmd::Command;
use kinspline_io::c3d::read_c3d;
use kinspline_io::c3d_write::{write_new_c3d, NewC3d, Storage};
use kinspline_io::markers::{read_trc, write_trc, MarkerTrial};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

const RATE: f64 = 100.0;
const FRAMES: usize = 120;

fn cluster() -> [Vector3<f64>; 4] {
    [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(90.0, 0.0, 10.0),
        Vector3::new(15.0, 70.0, 0.0),
        Vector3::new(30.0, 25.0, 50.0),
    ]
}

/// Constant rotation rate about a fixed axis through the centroid, which moves on a line: the
/// default spline reproduces it exactly.
fn motion(f: usize) -> Isometry3<f64> {
    let t = f as f64 / RATE;
    let c = cluster().iter().sum::<Vector3<f64>>() / 4.0;
    let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.5, 0.8) * t);
    Isometry3::from_parts(
        Translation3::from(Vector3::new(100.0, 200.0, 800.0) + Vector3::new(150.0, -40.0, 25.0) * t),
        r,
    ) * Translation3::from(-c)
}

fn truth(f: usize, k: usize) -> Vector3<f64> {
    (motion(f) * Point3::from(cluster()[k])).coords
}

/// Cluster A1..A4 (points 0, 2, 3, 4) and an unrelated point X (point 1, with its own gaps):
/// one marker missing in 20..30, the whole cluster in 50..58, and in 90..110 (over the limit).
fn hidden(f: usize, k: usize) -> bool {
    (20..30).contains(&f) && k == 1 || (50..58).contains(&f) || (90..110).contains(&f)
}

const LABELS: [&str; 5] = ["A1", "X", "A2", "A3", "A4"];

fn points() -> Vec<Vec<Option<[f32; 3]>>> {
    (0..FRAMES)
        .map(|f| {
            let mut row = Vec::new();
            for (p, _) in LABELS.iter().enumerate() {
                row.push(match p {
                    1 => (f % 13 != 0).then_some([f as f32, -3.0, 17.5]),
                    _ => {
                        let k = if p == 0 { 0 } else { p - 1 };
                        (!hidden(f, k)).then(|| truth(f, k).map(|v| v as f32).into())
                    }
                });
            }
            row
        })
        .collect()
}

fn kinspline() -> Command {
    Command::cargo_bin("kinspline").unwrap()
}

#[test]
fn a_c3d_trial_is_filled_with_everything_else_kept() {
    for storage in [Storage::Float { scale: 0.1 }, Storage::Integer { scale: 0.05 }] {
        let d = tempfile::tempdir().unwrap();
        let spec = NewC3d { storage, ..NewC3d::float(&LABELS, RATE as f32, "mm") };
        let input = write_new_c3d(&spec, &points()).unwrap();
        let inp = d.path().join("trial.c3d");
        let outp = d.path().join("filled.c3d");
        std::fs::write(&inp, &input).unwrap();
        let run = kinspline()
            .args(["fill-markers", inp.to_str().unwrap(), "--cluster", "A1,A2,A3,A4", "-o", outp.to_str().unwrap()])
            .assert()
            .success();
        let stderr = String::from_utf8_lossy(&run.get_output().stderr).into_owned();
        assert!(stderr.contains("8 poses interpolated"), "{stderr}");
        assert!(stderr.contains("1 gap(s) without a pose longer than --max-gap 10 frames"), "{stderr}");
        assert!(stderr.contains("frames 90–109 (20)"), "{stderr}");
        assert_eq!(std::fs::read(&inp).unwrap(), input, "the input is unchanged");
        let out = std::fs::read(&outp).unwrap();
        let c = read_c3d(&input, "in").unwrap();
        let o = read_c3d(&out, "out").unwrap();
        assert!(o.warnings.is_empty(), "{:?}", o.warnings);
        assert_eq!(
            (o.frames, o.rate, o.labels.clone(), o.first_frame, o.processor),
            (c.frames, c.rate, c.labels.clone(), c.first_frame, c.processor)
        );
        assert_eq!(o.layout().storage, c.layout().storage);
        let tol = match storage {
            Storage::Float { .. } => 1e-3,
            // The measured samples are rounded to the scale (±scale/2 per coordinate): that
            // noise, through the registration's lever arms, moves a rebuilt marker by a few
            // steps; the written value is rounded once more.
            Storage::Integer { scale } => 4.0 * scale as f64,
        };
        let shift = o.layout().data_offset - c.layout().data_offset;
        let w = 4 * c.layout().word;
        let mut filled = 0;
        for f in 0..FRAMES {
            for p in 0..LABELS.len() {
                let (a, b) = (c.layout().sample_offset(f, p), o.layout().sample_offset(f, p));
                let k = if p == 0 { 0 } else { p.saturating_sub(1) };
                let fill = p != 1 && hidden(f, k) && !(90..110).contains(&f);
                if fill {
                    filled += 1;
                    let v = o.point(f, p).unwrap_or_else(|| panic!("frame {f} point {p} filled"));
                    assert!(
                        (v - truth(f, k)).norm() < tol,
                        "{storage:?} frame {f} point {p}: {}",
                        (v - truth(f, k)).norm()
                    );
                    assert_eq!(o.residual(f, p), 0.0);
                } else {
                    assert_eq!(&out[b..b + w], &input[a..a + w], "{storage:?} frame {f} point {p}: untouched bytes");
                }
                assert_eq!(b, a + shift);
            }
        }
        assert_eq!(filled, 10 + 8 * 4);
        // The parameter group: FILLED = 42, the runs as point number, first and last frame.
        let at = out.windows(6).position(|w| w == b"FILLED").unwrap();
        let value = &out[at + 6 + 2 + 2..at + 6 + 2 + 2 + 4];
        assert_eq!(f32::from_le_bytes(value.try_into().unwrap()), 42.0);
        let at = out.windows(9).position(|w| w == b"FILL_RUNS").unwrap() + 9 + 2;
        assert_eq!((out[at] as i8, out[at + 1], out[at + 2], out[at + 3]), (4, 2, 3, 5));
        let runs: Vec<f32> =
            out[at + 4..at + 4 + 60].chunks(4).map(|b| f32::from_le_bytes(b.try_into().unwrap())).collect();
        // A1 (point 1): 51..58; A2 (point 3): 21..30 and 51..58; A3, A4: 51..58 (frames from 1).
        assert_eq!(runs, [1., 51., 58., 3., 21., 30., 3., 51., 58., 4., 51., 58., 5., 51., 58.]);
        // The output is no input: filling it again refuses nothing but finds nothing to add
        // over the refused gap; writing over the input is refused.
        kinspline()
            .args(["fill-markers", inp.to_str().unwrap(), "--cluster", "A1,A2,A3,A4", "-o", inp.to_str().unwrap()])
            .assert()
            .code(2);
        assert_eq!(std::fs::read(&inp).unwrap(), input);
    }
}

#[test]
fn a_trc_trial_is_filled_to_trc() {
    let d = tempfile::tempdir().unwrap();
    let trial = MarkerTrial {
        labels: LABELS.map(String::from).to_vec(),
        rate: RATE,
        units: "mm".into(),
        times: (0..FRAMES).map(|f| f as f64 / RATE).collect(),
        positions: points()
            .iter()
            .map(|r| r.iter().map(|p| p.map(|v| Vector3::new(v[0] as f64, v[1] as f64, v[2] as f64))).collect())
            .collect(),
        warnings: vec![],
    };
    let inp = d.path().join("trial.trc");
    std::fs::write(&inp, write_trc(&trial, "trial.trc")).unwrap();
    let outp = d.path().join("filled.trc");
    kinspline()
        .args([
            "fill-markers",
            inp.to_str().unwrap(),
            "--cluster",
            "A1,A2,A3,A4",
            "--max-gap",
            "0.2",
            "-o",
            outp.to_str().unwrap(),
        ])
        .assert()
        .success();
    let back = read_trc(&std::fs::read(&outp).unwrap(), "filled.trc").unwrap();
    assert_eq!(back.labels, trial.labels);
    assert_eq!(back.times, trial.times);
    for f in 0..FRAMES {
        for p in 0..LABELS.len() {
            match (trial.positions[f][p], back.positions[f][p]) {
                (Some(a), Some(b)) => assert_eq!(a, b, "frame {f} point {p}: measured samples unchanged"),
                (None, Some(b)) => {
                    let k = if p == 0 { 0 } else { p - 1 };
                    assert!(p != 1, "X is not in the cluster");
                    assert!((b - truth(f, k)).norm() < 1e-3, "frame {f} point {p}");
                }
                (None, None) => assert!(p == 1, "frame {f} point {p} left unfilled (a 20-frame gap is within 0.2 s)"),
                (Some(_), None) => panic!("frame {f} point {p} lost"),
            }
        }
    }
    // A C3D output name for a TRC input is a usage error.
    kinspline()
        .args([
            "fill-markers",
            inp.to_str().unwrap(),
            "--cluster",
            "A1,A2,A3,A4",
            "-o",
            d.path().join("x.c3d").to_str().unwrap(),
        ])
        .assert()
        .code(2);
}

/// A forearm swinging half a metre and turning ±1.2 rad at about 1 Hz, and a hand on a slow
/// hinge 250 mm along it: where the hand is hidden for 40 frames the forearm carries it.
fn forearm_and_hand(f: usize) -> [Isometry3<f64>; 2] {
    let t = f as f64 / RATE;
    let forearm = Isometry3::from_parts(
        Translation3::new(500.0 * (6.0 * t).sin(), 300.0 * (6.0 * t).cos(), 900.0),
        UnitQuaternion::from_euler_angles(1.2 * (6.0 * t).sin(), 0.4 * (6.0 * t).cos(), 0.3 * t),
    );
    let wrist = Isometry3::from_parts(
        Translation3::new(250.0, 0.0, 0.0),
        UnitQuaternion::from_scaled_axis(Vector3::z() * 0.3 * (1.3 * t).sin()),
    );
    [forearm, forearm * wrist]
}

#[test]
fn a_hidden_hand_follows_the_forearm_given_beside_it() {
    const LONG: usize = 600;
    let gap = 300..340;
    let labels: Vec<String> = ["F1", "F2", "F3", "F4", "H1", "H2", "H3", "H4"].map(String::from).to_vec();
    let hand = |f: usize, k: usize| (forearm_and_hand(f)[1] * Point3::from(cluster()[k])).coords;
    let positions = (0..LONG)
        .map(|f| {
            let [forearm, _] = forearm_and_hand(f);
            let mut row: Vec<Option<Vector3<f64>>> =
                cluster().iter().map(|c| Some((forearm * Point3::from(*c)).coords)).collect();
            row.extend((0..4).map(|k| (!gap.contains(&f)).then(|| hand(f, k))));
            row
        })
        .collect();
    let trial = MarkerTrial {
        labels,
        rate: RATE,
        units: "mm".into(),
        times: (0..LONG).map(|f| f as f64 / RATE).collect(),
        positions,
        warnings: vec![],
    };
    let d = tempfile::tempdir().unwrap();
    let inp = d.path().join("arm.trc");
    std::fs::write(&inp, write_trc(&trial, "arm.trc")).unwrap();
    let fill = |extra: &[&str]| {
        let outp = d.path().join("filled.trc");
        let mut args = vec!["fill-markers", inp.to_str().unwrap(), "--cluster", "H1,H2,H3,H4", "--cluster"];
        args.extend(["F1,F2,F3,F4", "--max-gap", "40f", "-o", outp.to_str().unwrap()]);
        args.extend(extra);
        let run = kinspline().args(&args).assert().success();
        let stderr = String::from_utf8_lossy(&run.get_output().stderr).into_owned();
        let back = read_trc(&std::fs::read(&outp).unwrap(), "filled.trc").unwrap();
        let errors: Vec<f64> = gap
            .clone()
            .flat_map(|f| (0..4).map(move |k| (f, k)))
            .map(|(f, k)| (back.positions[f][4 + k].unwrap() - hand(f, k)).norm())
            .collect();
        (stderr, errors.iter().sum::<f64>() / errors.len() as f64)
    };
    let (stderr, relative) = fill(&[]);
    assert!(
        stderr.contains(
            "cluster H1: pose gaps: 1 of 1 bridged relative to another cluster: 1 of 1 gaps of 40 frames relative to F1 ("
        ),
        "{stderr}"
    );
    let (stderr, own) = fill(&["--no-relative"]);
    assert!(!stderr.contains("pose gaps:"), "{stderr}");
    assert!(relative < 0.1 * own, "hand filled relative to the forearm {relative} mm, from its own poses {own} mm");
}
