//! Markers → poses on data the test moves rigidly itself, written as C3D and TRC by the
//! project's own writers: exact recovery, noise, and each kind of missing sample (NaN, negative
//! residual, exactly (0, 0, 0)).

use kinspline_io::c3d::write_c3d;
use kinspline_io::markers::{read_markers, track_cluster, write_trc, MarkerTrial};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

const FRAMES: usize = 60;
const RATE: f64 = 100.0;

fn motion(f: usize) -> Isometry3<f64> {
    let t = f as f64 / RATE;
    Isometry3::from_parts(
        Translation3::new(300.0 + 100.0 * t, 50.0 * (3.0 * t).sin(), 900.0),
        UnitQuaternion::from_euler_angles(0.4 * t, -0.8 * (2.0 * t).sin(), 1.1 * t),
    )
}

fn cluster() -> Vec<Vector3<f64>> {
    vec![
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(80.0, 0.0, 5.0),
        Vector3::new(10.0, 60.0, 0.0),
        Vector3::new(30.0, 20.0, 45.0),
    ]
}

/// Positions per frame; `missing(f, m)` chooses which samples to drop and how.
fn positions(noise: f64, missing: impl Fn(usize, usize) -> Option<Kind>) -> Vec<Vec<(Vector3<f64>, Option<Kind>)>> {
    let mut seed = 12345u64;
    let mut gauss = move || {
        // Box–Muller on a 64-bit LCG: test noise only.
        let mut u = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    (0..FRAMES)
        .map(|f| {
            cluster()
                .iter()
                .enumerate()
                .map(|(m, c)| {
                    let p = motion(f) * Point3::from(*c);
                    (p.coords + Vector3::new(gauss(), gauss(), gauss()) * noise, missing(f, m))
                })
                .collect()
        })
        .collect()
}

#[derive(Clone, Copy)]
enum Kind {
    Nan,
    NegativeResidual,
    Zero,
}

fn labels() -> Vec<String> {
    (1..=4).map(|i| format!("M{i}")).collect()
}

fn as_c3d(pos: &[Vec<(Vector3<f64>, Option<Kind>)>]) -> Vec<u8> {
    let frames: Vec<Vec<Option<[f32; 3]>>> = pos
        .iter()
        .map(|row| {
            row.iter()
                .map(|(p, k)| match k {
                    None => Some([p.x as f32, p.y as f32, p.z as f32]),
                    Some(Kind::Nan) => Some([f32::NAN, f32::NAN, f32::NAN]),
                    Some(Kind::Zero) => Some([0.0, 0.0, 0.0]),
                    Some(Kind::NegativeResidual) => None,
                })
                .collect()
        })
        .collect();
    let l = labels();
    let refs: Vec<&str> = l.iter().map(String::as_str).collect();
    write_c3d(&refs, RATE as f32, "mm", &frames)
}

fn as_trc(pos: &[Vec<(Vector3<f64>, Option<Kind>)>]) -> String {
    let trial = MarkerTrial {
        labels: labels(),
        rate: RATE,
        units: "mm".into(),
        times: (0..FRAMES).map(|f| f as f64 / RATE).collect(),
        positions: pos
            .iter()
            .map(|row| row.iter().map(|(p, k)| if k.is_none() { Some(*p) } else { None }).collect())
            .collect(),
        ..Default::default()
    };
    write_trc(&trial, "test.trc")
}

/// The pose the tracker should report: body frame parallel to the global axes at frame 0,
/// origin at the cluster centroid there, so `P_f = M_f M_0⁻¹ T(c₀)`.
fn expected(f: usize) -> Isometry3<f64> {
    let c0 = cluster().iter().map(|c| (motion(0) * Point3::from(*c)).coords).sum::<Vector3<f64>>() / 4.0;
    motion(f) * motion(0).inverse() * Isometry3::from_parts(Translation3::from(c0), UnitQuaternion::identity())
}

fn worst(track: &kinspline_io::markers::ClusterTrack) -> (f64, f64) {
    track.frames.iter().zip(&track.poses).fold((0.0, 0.0), |(r, d), (&f, p)| {
        let e = expected(f);
        (
            f64::max(r, e.rotation.angle_to(&p.rotation)),
            f64::max(d, (e.translation.vector - p.translation.vector).norm()),
        )
    })
}

#[test]
fn exact_recovery_from_trc_and_c3d() {
    let pos = positions(0.0, |_, _| None);
    let trc = read_markers(as_trc(&pos).as_bytes(), "t.trc", None).unwrap();
    let t = track_cluster(&trc, &labels(), None).unwrap();
    assert_eq!((t.poses.len(), t.missing), (FRAMES, 0));
    let (r, d) = worst(&t);
    assert!(r < 1e-12 && d < 1e-9, "TRC: {r} {d}");
    assert!(t.rms.iter().all(|&x| x < 1e-9));
    let c3d = read_markers(&as_c3d(&pos), "t.c3d", None).unwrap();
    let t = track_cluster(&c3d, &labels(), None).unwrap();
    let (r, d) = worst(&t);
    // f32 storage: ~1e-7 relative of 1000 mm coordinates.
    assert!(r < 1e-5 && d < 2e-3, "C3D: {r} {d}");
    assert!((t.times[7] - 0.07).abs() < 1e-12);
}

#[test]
fn noise_gives_residuals_of_its_size_and_small_pose_errors() {
    let sigma = 0.1;
    let pos = positions(sigma, |_, _| None);
    let trial = read_markers(as_trc(&pos).as_bytes(), "n.trc", None).unwrap();
    let t = track_cluster(&trial, &labels(), None).unwrap();
    let rms = t.rms.iter().sum::<f64>() / t.rms.len() as f64;
    // With 4 markers and 6 pose parameters, E[rms²] = σ²·(3·4 − 6)/4.
    let expected_rms = sigma * (6.0f64 / 4.0).sqrt();
    assert!((rms - expected_rms).abs() < 0.3 * expected_rms, "rms {rms} vs {expected_rms}");
    // The reference frame is noisy too: per-axis rotation noise ≈ σ√2 / (r √n) ≈ 1.4e-3 rad
    // for a ~50 mm cluster of 4 markers; the largest of 60 frames stays within ~8 of those.
    let (r, d) = worst(&t);
    assert!(r < 0.012 && d < 0.5, "{r} {d}");
}

#[test]
fn every_kind_of_missing_sample_is_left_out_and_counted() {
    let missing = |f: usize, m: usize| match (f, m) {
        (5, 1) => Some(Kind::Nan),
        (9, 2) => Some(Kind::NegativeResidual),
        (14, 0) => Some(Kind::Zero),
        (20..=22, 3) => Some(Kind::NegativeResidual),
        _ => None,
    };
    let pos = positions(0.0, missing);
    for (name, trial) in [
        ("c3d", read_markers(&as_c3d(&pos), "g.c3d", None).unwrap()),
        ("trc", read_markers(as_trc(&pos).as_bytes(), "g.trc", None).unwrap()),
    ] {
        let t = track_cluster(&trial, &labels(), None).unwrap();
        assert_eq!(t.missing, 6, "{name}");
        for f in [5, 9, 14, 20, 21, 22] {
            assert!(!t.frames.contains(&f), "{name}: frame {f} left out");
        }
        let (r, _) = worst(&t);
        assert!(r < 1e-5, "{name}: the other frames are still exact");
    }
    // A reference frame with a missing marker is refused.
    let trial = read_markers(&as_c3d(&pos), "g.c3d", None).unwrap();
    assert!(track_cluster(&trial, &labels(), Some(5)).is_err());
}
