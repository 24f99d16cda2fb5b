//! The study commands on files the tests write: markers (C3D and TRC), bvh, fill, validate,
//! continuity.

use assert_cmd::Command;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use predicates::prelude::*;

fn kinspline() -> Command {
    Command::cargo_bin("kinspline").unwrap()
}

fn motion(t: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(200.0 * t, 30.0 * (2.0 * t).sin(), 500.0),
        UnitQuaternion::from_euler_angles(0.5 * t, 0.3 * (3.0 * t).sin(), -0.7 * t),
    )
}

fn c3d_trial(dir: &std::path::Path, gap: std::ops::Range<usize>) -> std::path::PathBuf {
    let cluster = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(60.0, 0.0, 0.0), Vector3::new(0.0, 40.0, 10.0)];
    let frames: Vec<Vec<Option<[f32; 3]>>> = (0..100)
        .map(|f| {
            cluster
                .iter()
                .enumerate()
                .map(|(m, c)| {
                    if m == 1 && gap.contains(&f) {
                        return None;
                    }
                    let p = motion(f as f64 / 100.0) * Point3::from(*c);
                    Some([p.x as f32, p.y as f32, p.z as f32])
                })
                .collect()
        })
        .collect();
    let bytes = kinspline_io::c3d::write_c3d(&["A1", "A2", "A3"], 100.0, "mm", &frames);
    let p = dir.join("trial.c3d");
    std::fs::write(&p, bytes).unwrap();
    p
}

fn stdout(args: &[&str]) -> String {
    String::from_utf8(kinspline().args(args).assert().success().get_output().stdout.clone()).unwrap()
}

#[test]
fn markers_then_fill_then_validate_and_continuity() {
    let d = tempfile::tempdir().unwrap();
    let c3d = c3d_trial(d.path(), 40..44);
    let poses = d.path().join("poses.csv");
    kinspline()
        .args(["markers", c3d.to_str().unwrap(), "--cluster", "A1,A2,A3", "-o", poses.to_str().unwrap()])
        .assert()
        .success()
        .stderr(
            predicate::str::contains(
                "96 poses (0 from some of the 3 markers), 4 frames left out (4 with fewer than 3 visible",
            )
            .and(predicate::str::contains("units mm")),
        );
    let text = std::fs::read_to_string(&poses).unwrap();
    assert!(text.starts_with("time,qw,qx,qy,qz,x,y,z,markers,rms,frame\n"));
    assert_eq!(text.lines().count(), 97);
    // Fill the 4-frame gap: 100 rows, 4 flagged.
    let out = stdout(&["fill", poses.to_str().unwrap()]);
    assert_eq!(out.lines().count(), 101);
    assert_eq!(out.lines().filter(|l| l.ends_with(",1")).count(), 4);
    // Filled poses are close to the true motion (relative to the first frame's pose).
    let line = out
        .lines()
        .skip(1)
        .find(|l| l.ends_with(",1") && (l.split(',').next().unwrap().parse::<f64>().unwrap() - 0.41).abs() < 1e-9)
        .expect("frame 41 filled");
    let v: Vec<f64> = line.split(',').take(8).map(|s| s.parse().unwrap()).collect();
    let c0 = (motion(0.0) * Point3::new(20.0, 40.0 / 3.0, 10.0 / 3.0)).coords;
    let expected = motion(0.41) * motion(0.0).inverse() * Point3::from(c0);
    assert!((Vector3::new(v[5], v[6], v[7]) - expected.coords).norm() < 0.05, "{line}");
    // A limit shorter than the gap refuses it.
    kinspline()
        .args(["fill", poses.to_str().unwrap(), "--max-gap", "0.02"])
        .assert()
        .success()
        .stderr(predicate::str::contains("exceeds --max-gap"));
    // Validate on the poses, all configurations, JSON written.
    let json = d.path().join("v.json");
    let out = stdout(&["validate", poses.to_str().unwrap(), "--decimate", "4", "--json", json.to_str().unwrap()]);
    for name in ["paper", "time-aware", "c2", "screw", "auto:"] {
        assert!(out.contains(name), "{name} in\n{out}");
    }
    let j = std::fs::read_to_string(&json).unwrap();
    assert!(j.contains("\"rotation_deg\"") && j.contains("\"axis_location\""));
    // The default's choice on the decimated keys is recorded per body.
    assert!(j.contains("\"default_choice\": \""), "{j}");
    // interpolate says what it chose, on standard error even when it is not a terminal;
    // --explain adds the cross-validation table; --quiet silences it.
    let p = poses.to_str().unwrap();
    kinspline()
        .args(["interpolate", p, "--rate", "50", "-o", "-"])
        .assert()
        .success()
        .stderr(predicate::str::contains("configuration chosen by cross-validation: ").count(1));
    kinspline()
        .args(["interpolate", p, "--rate", "50", "-o", "-", "--explain"])
        .assert()
        .success()
        .stderr(predicate::str::contains("left-out keys").and(predicate::str::contains("← rotation")));
    kinspline().args(["interpolate", p, "--rate", "50", "-o", "-", "--quiet"]).assert().success().stderr("");
    // Continuity verdicts.
    kinspline()
        .args(["continuity", poses.to_str().unwrap(), "-o", "-"])
        .assert()
        .success()
        .stderr(predicate::str::contains("C¹ verified"));
}

#[test]
fn markers_from_trc_with_several_clusters() {
    let d = tempfile::tempdir().unwrap();
    let mk = |i: usize| Vector3::new(i as f64 * 10.0, (i * i) as f64, 3.0 * i as f64);
    let trial = kinspline_io::markers::MarkerTrial {
        labels: (1..=6).map(|i| format!("M{i}")).collect(),
        rate: 50.0,
        units: "mm".into(),
        times: (0..20).map(|f| f as f64 / 50.0).collect(),
        positions: (0..20)
            .map(|f| (1..=6).map(|i| Some((motion(f as f64 / 50.0) * Point3::from(mk(i))).coords)).collect())
            .collect(),
        ..Default::default()
    };
    let p = d.path().join("t.trc");
    std::fs::write(&p, kinspline_io::markers::write_trc(&trial, "t.trc")).unwrap();
    let out = stdout(&[
        "markers",
        p.to_str().unwrap(),
        "--cluster",
        "M1,M2,M3",
        "--name",
        "a",
        "--cluster",
        "M4,M5,M6",
        "--name",
        "b",
    ]);
    assert!(out.starts_with("body,time,"));
    assert_eq!(out.lines().filter(|l| l.starts_with("a,")).count(), 20);
    assert_eq!(out.lines().filter(|l| l.starts_with("b,")).count(), 20);
    kinspline()
        .args(["markers", p.to_str().unwrap(), "--cluster", "M1,M2,X9"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("marker 'X9' is not in the file"));
}

#[test]
fn bvh_root_and_joint() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("s.bvh");
    std::fs::write(&p, "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n JOINT Knee\n {\n  OFFSET 0 -4 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 -4 0\n  }\n }\n}\nMOTION\nFrames: 3\nFrame Time: .01\n0 1 0 0 0 0 0 10 0\n1 1 0 5 0 0 0 20 0\n2 1 0 10 0 0 0 30 0\n").unwrap();
    let root = stdout(&["bvh", p.to_str().unwrap()]);
    assert_eq!(root.lines().count(), 4);
    assert!(root.lines().nth(2).unwrap().starts_with("0.01,"));
    let knee = stdout(&["bvh", p.to_str().unwrap(), "--joint", "Knee"]);
    let v: Vec<f64> = knee.lines().nth(3).unwrap().split(',').map(|s| s.parse().unwrap()).collect();
    // 30° about x: qw = cos 15°, qx = sin 15°; translation = the offset.
    assert!((v[1] - 15f64.to_radians().cos()).abs() < 1e-12 && (v[2] - 15f64.to_radians().sin()).abs() < 1e-12);
    assert_eq!(&v[5..8], &[0.0, -4.0, 0.0]);
    kinspline()
        .args(["bvh", p.to_str().unwrap(), "--joint", "Elbow"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("no joint 'Elbow'"));
}

fn repro(name: &str) -> String {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../kinspline-io/tests/data").join(name).display().to_string()
}

/// Issue 19 item 6: `--rate` re-times TRC frames from their Frame# numbers.
#[test]
fn markers_rate_retimes_trc_frames() {
    let times = |extra: &[&str]| -> Vec<f64> {
        let mut args = vec!["markers", "--cluster", "A,B,C"];
        let file = repro("plain.trc");
        args.insert(1, &file);
        args.extend_from_slice(extra);
        stdout(&args).lines().skip(1).map(|l| l.split(',').next().unwrap().parse().unwrap()).collect()
    };
    assert_eq!(times(&[]), [0.0, 0.01, 0.03]);
    assert_eq!(times(&["--rate", "50"]), [0.0, 0.02, 0.06]);
}

/// Issue 19 items 1 and 7: the reader's warnings reach the user; default body names do not
/// collide, so `fill` reads the output back.
#[test]
fn markers_warn_and_name_bodies_uniquely() {
    kinspline().args(["markers", &repro("hdr_more.c3d"), "--cluster", "A,B,C"]).assert().success().stderr(
        predicate::str::contains("kinspline: warning: ").and(predicate::str::contains("frame count: reading 5 frames")),
    );
    let d = tempfile::tempdir().unwrap();
    let c3d = c3d_trial(d.path(), 40..44);
    let poses = d.path().join("poses.csv");
    kinspline()
        .args(["markers", c3d.to_str().unwrap(), "--cluster", "A1,A2,A3", "--cluster", "A2,A3,A1"])
        .args(["-o", poses.to_str().unwrap()])
        .assert()
        .success();
    let text = std::fs::read_to_string(&poses).unwrap();
    assert!(
        text.lines().nth(1).unwrap().starts_with("A1,") && text.lines().last().unwrap().starts_with("A2,"),
        "{text}"
    );
    kinspline().args(["fill", poses.to_str().unwrap()]).assert().success();
}

/// Issue 19 item 9: `bvh --rate` times frames exactly.
#[test]
fn bvh_rate_gives_exact_times() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("r.bvh");
    let body = "0 0 0\n".repeat(994);
    std::fs::write(&p, format!("HIERARCHY\nROOT R\n{{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n}}\nMOTION\nFrames: 994\nFrame Time: .0083333\n{body}")).unwrap();
    let last = |extra: &[&str]| -> f64 {
        let mut args = vec!["bvh", p.to_str().unwrap()];
        args.extend_from_slice(extra);
        stdout(&args).lines().last().unwrap().split(',').next().unwrap().parse().unwrap()
    };
    assert_eq!(last(&["--rate", "120"]), 993.0 / 120.0);
    assert!((last(&[]) - 993.0 * 0.0083333).abs() < 1e-12);
    kinspline().args(["bvh", p.to_str().unwrap(), "--rate", "0"]).assert().code(2);
}

/// Issue 15, item 7: `interpolate --accelerations` writes the analytic angular and linear
/// accelerations, which agree with the differences of the written velocities inside the
/// segments in a C¹ mode with the direct translation, in the paper's (helical translation,
/// Eq. 6) and in the screw mode; `--body-frame` gives `Rᵀω` and `Rᵀω̇`.
#[test]
fn interpolate_writes_accelerations_in_a_c1_mode() {
    let d = tempfile::tempdir().unwrap();
    let keys = d.path().join("keys.csv");
    let mut text = String::from("time,qw,qx,qy,qz,x,y,z\n");
    for i in 0..8 {
        let t = i as f64 * 0.25 + if i % 2 == 1 { 0.05 } else { 0.0 };
        let m = motion(t);
        let (q, p) = (m.rotation, m.translation.vector);
        text += &format!("{t},{},{},{},{},{},{},{}\n", q.w, q.i, q.j, q.k, p.x, p.y, p.z);
    }
    std::fs::write(&keys, text).unwrap();
    let k = keys.to_str().unwrap();
    let rows = |preset: &str, extra: &[&str]| -> Vec<Vec<f64>> {
        let mut args = vec!["interpolate", k, "--rate", "10000", "--preset", preset, "--velocities", "--accelerations"];
        args.extend_from_slice(extra);
        let out = stdout(&args);
        let mut lines = out.lines();
        assert_eq!(lines.next().unwrap(), "time,qw,qx,qy,qz,x,y,z,wx,wy,wz,vx,vy,vz,alphax,alphay,alphaz,ax,ay,az");
        lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect()
    };
    let h = 1e-4;
    let knots: Vec<f64> = (0..8).map(|i| i as f64 * 0.25 + if i % 2 == 1 { 0.05 } else { 0.0 }).collect();
    // The helical translation's acceleration also jumps where the rotation crosses 1° and 2°
    // from its reference, the first key (the ends of its blend band, README).
    let reference = motion(0.0).rotation;
    let from_reference = |r: &[f64]| {
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(r[1], r[2], r[3], r[4]));
        q.angle_to(&reference).to_degrees()
    };
    let crosses = |a: f64, c: f64, edge: f64| (a - edge) * (c - edge) <= 0.0;
    for preset in ["time-aware", "paper", "screw"] {
        let mut checked = 0;
        for w in rows(preset, &[]).windows(3) {
            let (a, b, c) = (&w[0], &w[1], &w[2]);
            // Central differences only where the three rows lie in one segment.
            if knots.iter().any(|&k| a[0] < k + 1e-9 && k < c[0] + 1e-9) {
                continue;
            }
            let (ra, rc) = (from_reference(a), from_reference(c));
            if preset == "paper" && (crosses(ra, rc, 1.0) || crosses(ra, rc, 2.0)) {
                continue;
            }
            for j in 0..6 {
                let fd = (c[8 + j] - a[8 + j]) / (2.0 * h);
                let analytic = b[14 + j];
                // The central difference is off by h²/6 times the acceleration's second
                // derivative, which the written accelerations' second difference estimates (it
                // matters in the helical blend band, where the acceleration turns quickly).
                let truncation = (c[14 + j] - 2.0 * analytic + a[14 + j]).abs() / 6.0;
                assert!(
                    (fd - analytic).abs() < 1e-3 * analytic.abs().max(1.0) + 2.0 * truncation,
                    "{preset} t = {}: column {j}: {fd} vs {analytic}",
                    b[0]
                );
            }
            checked += 1;
        }
        assert!(checked > 15_000, "{preset}: {checked} rows checked");
    }
    let space = rows("time-aware", &[]);
    // Body frame: Rᵀω and Rᵀω̇.
    let body = rows("time-aware", &["--body-frame"]);
    for (s, b) in space.iter().zip(&body).step_by(997) {
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(s[1], s[2], s[3], s[4]));
        for (col, name) in [(8, "ω"), (14, "ω̇")] {
            let want = q.inverse() * Vector3::new(s[col], s[col + 1], s[col + 2]);
            let got = Vector3::new(b[col], b[col + 1], b[col + 2]);
            assert!((want - got).norm() < 1e-9 * want.norm().max(1.0), "{name} at {}", s[0]);
        }
    }
    // A re-timed body-origin curve has its linear acceleration.
    let retimed = kinspline()
        .args(["interpolate", k, "--rate", "10", "--preset", "time-aware", "--sync", "cumulative", "--accelerations"])
        .assert()
        .success();
    let out = String::from_utf8(retimed.get_output().stdout.clone()).unwrap();
    assert!(out.lines().next().unwrap().ends_with("alphax,alphay,alphaz,ax,ay,az"), "{}", out.lines().next().unwrap());
}

/// Three keys leave nothing to cross-validate: the default says so and takes the C² rotation
/// with the screw path, the same curve as `--rotation c2 --translation screw-path`.
#[test]
fn three_keys_take_the_c2_rotation_with_the_screw_path() {
    let d = tempfile::tempdir().unwrap();
    let keys = d.path().join("keys.csv");
    let mut text = String::from("time,qw,qx,qy,qz,x,y,z\n");
    for t in [0.0, 0.4, 1.0] {
        let m = motion(t);
        let (q, p) = (m.rotation, m.translation.vector);
        text += &format!("{t},{},{},{},{},{},{},{}\n", q.w, q.i, q.j, q.k, p.x, p.y, p.z);
    }
    std::fs::write(&keys, text).unwrap();
    let k = keys.to_str().unwrap();
    kinspline()
        .args(["interpolate", k, "--rate", "20", "-o", "-"])
        .assert()
        .success()
        .stderr(predicate::str::contains("c2+screw-path (too few keys to cross-validate)"));
    let default = stdout(&["interpolate", k, "--rate", "20", "--quiet"]);
    let fixed = stdout(&["interpolate", k, "--rate", "20", "--rotation", "c2", "--translation", "screw-path"]);
    let body_origin = stdout(&["interpolate", k, "--rate", "20", "--preset", "c2"]);
    assert_eq!(default, fixed);
    // The screw path is not the body origin's cubic: the translation columns differ inside the
    // segments, the rotation columns do not.
    assert_ne!(default, body_origin);
    let column = |out: &str, c: usize| -> Vec<String> {
        out.lines().map(|l| l.split(',').nth(c).unwrap().to_string()).collect()
    };
    assert_eq!(column(&default, 1), column(&body_origin, 1));
}

/// `interpolate --explain` on scans `(flexion, degrees about z)` with the origin 10 mm per
/// radian along x, by flexion: its standard error.
fn explain_scans(scans: &[(f64, f64)]) -> String {
    let d = tempfile::tempdir().unwrap();
    let keys = d.path().join("scans.csv");
    let mut text = String::from("flexion,qw,qx,qy,qz,x,y,z\n");
    for &(t, deg) in scans {
        let a = f64::to_radians(deg);
        text += &format!("{t},{},0,0,{},{},0,0\n", (a / 2.0).cos(), (a / 2.0).sin(), 10.0 * a);
    }
    std::fs::write(&keys, text).unwrap();
    let out = kinspline()
        .args(["interpolate", keys.to_str().unwrap(), "--by", "flexion", "--step", "1", "-o", "-", "--explain"])
        .assert()
        .success()
        .get_output()
        .stderr
        .clone();
    String::from_utf8(out).unwrap()
}

#[test]
fn explain_shows_the_excursion_that_keeps_a_straying_candidate_out() {
    // Scans against a measured angle: a near-repeated pair 0.4 apart whose postures differ by
    // 10°, long segments around it, where the C² spline strays far from the keys' geodesic.
    // Five scans away from the pairs, so that more left-out keys test the curve inside a
    // segment than sit next to a twin.
    let err = explain_scans(&[
        (-34.0, -30.0),
        (-27.0, -25.0),
        (-20.0, -18.0),
        (-10.0, -8.0),
        (-0.2, 2.0),
        (0.2, -8.0),
        (11.2, 14.0),
        (11.6, 6.0),
        (23.0, 22.0),
        (29.0, 26.0),
        (35.1, 30.0),
    ]);
    assert!(err.contains("excursion"), "{err}");
    let c2 = err.lines().find(|l| l.trim_start().starts_with("c2 ")).expect("a c2 row");
    let excursion: f64 = c2.split_whitespace().nth(3).unwrap().split('/').next().unwrap().parse().unwrap();
    assert!(excursion > kinspline::excursion::EXCURSION_LIMIT, "{c2}");
    assert!(!c2.contains('←'), "{c2}");
    assert!(!err.contains("left-out keys test the curve inside a segment"), "{err}");
}

#[test]
fn explain_says_when_no_left_out_key_tests_a_segment() {
    // Four scans, a near-repeated pair at each end of one long segment: each left-out key is
    // predicted from its twin, and the choice says so and takes plain interpolation.
    let err = explain_scans(&[(-19.6, -12.0), (-18.0, -9.0), (32.5, 20.0), (33.7, 24.0)]);
    assert!(err.contains("left-out keys test the curve inside a segment"), "{err}");
    let rounded = err.lines().find(|l| l.trim_start().starts_with("rounded ")).expect("a rounded row");
    assert!(rounded.contains("← rotation") && rounded.contains("← translation"), "{err}");
}

#[test]
fn explain_says_when_plain_interpolation_wins_at_the_keys_spacing() {
    // A thigh-like cluster at 48 Hz whose origin carries 0.5 mm of noise (a fixed xorshift
    // sequence through Box–Muller): leave-one-out favours a spline at doubled spacing, and the
    // extrapolation to the keys' own spacing keeps plain interpolation for the origin.
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut normal = move || (-2.0 * (1.0 - uniform()).ln()).sqrt() * (std::f64::consts::TAU * uniform()).cos();
    let d = tempfile::tempdir().unwrap();
    let keys = d.path().join("thigh.csv");
    let mut text = String::from("time,qw,qx,qy,qz,x,y,z\n");
    let tau = std::f64::consts::TAU;
    for i in (0..=720).step_by(5) {
        let t = i as f64 / 240.0;
        let half = 0.5 * (0.44 * (tau * t).sin() + 0.1 * (2.0 * tau * t + 0.5).sin());
        let hip = [1200.0 * t, 20.0 * (2.0 * tau * t).sin(), 900.0 + 25.0 * (2.0 * tau * t).cos()];
        let [x, y, z] = hip.map(|v| v + 0.5 * normal());
        text += &format!("{t},{},0,0,{},{x},{y},{z}\n", half.cos(), half.sin());
    }
    std::fs::write(&keys, text).unwrap();
    let out = kinspline()
        .args(["interpolate", keys.to_str().unwrap(), "--rate", "240", "-o", "-", "--explain"])
        .assert()
        .success()
        .get_output()
        .stderr
        .clone();
    let err = String::from_utf8(out).unwrap();
    assert!(
        err.contains("translation: plain interpolation (rounded), the better predictor at the keys' own spacing"),
        "{err}"
    );
    let rounded = err.lines().find(|l| l.trim_start().starts_with("rounded ")).expect("a rounded row");
    assert!(rounded.contains("← translation"), "{err}");
}
