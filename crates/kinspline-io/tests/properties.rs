//! Property tests: random data into every reader-to-spline path, asserting no panic (errors
//! are fine; they are checked elsewhere).

use kinspline::{KinematicSpline, SplineOptions};
use kinspline_io::markers::{read_trc, track_cluster, write_trc, MarkerTrial};
use kinspline_io::{read_pose_table, TableOptions};
use nalgebra::Vector3;
use proptest::prelude::*;

fn modes() -> [SplineOptions; 4] {
    [SplineOptions::default(), SplineOptions::paper(), SplineOptions::screw(), SplineOptions::time_aware()]
}

fn evaluate_all(times: &[f64], poses: &[nalgebra::Isometry3<f64>]) {
    for o in modes() {
        if let Ok(s) = KinematicSpline::new(times, poses, &o) {
            let (a, b) = s.range();
            for k in 0..=10 {
                let _ = s.sample(a + (b - a) * k as f64 / 10.0);
            }
        }
    }
    let _ = KinematicSpline::auto(times, poses);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Random finite numbers in a quaternion table, in any column order, with random times.
    #[test]
    fn random_pose_tables(rows in prop::collection::vec(prop::array::uniform8(-1e3f64..1e3), 0..12), order in Just([0usize, 1, 2, 3, 4, 5, 6, 7]).prop_shuffle()) {
        let names = ["time", "qw", "qx", "qy", "qz", "x", "y", "z"];
        let mut s: String = order.iter().map(|&i| names[i]).collect::<Vec<_>>().join(",");
        s.push('\n');
        for r in &rows {
            s.push_str(&order.iter().map(|&i| r[i].to_string()).collect::<Vec<_>>().join(","));
            s.push('\n');
        }
        if let Ok(t) = read_pose_table(s.as_bytes(), "p.csv", &TableOptions::default()) {
            for b in &t.bodies {
                evaluate_all(&b.times, &b.poses);
            }
        }
    }

    /// Random matrices (near and far from rotations) in r11..r33 tables.
    #[test]
    fn random_matrix_tables(rows in prop::collection::vec((0.0f64..100.0, prop::array::uniform9(-1.5f64..1.5), prop::array::uniform3(-1e6f64..1e6)), 2..8)) {
        let mut s = String::from("time,r11,r12,r13,r21,r22,r23,r31,r32,r33,x,y,z\n");
        let mut t = 0.0;
        for (dt, m, d) in &rows {
            t += dt;
            let v: Vec<String> = m.iter().chain(d.iter()).map(|x| x.to_string()).collect();
            s.push_str(&format!("{t},{}\n", v.join(",")));
        }
        if let Ok(t) = read_pose_table(s.as_bytes(), "m.csv", &TableOptions::default()) {
            for b in &t.bodies {
                evaluate_all(&b.times, &b.poses);
            }
        }
    }

    /// Random marker trajectories (with missing samples) through TRC, tracking and the spline.
    #[test]
    fn random_marker_trials(frames in prop::collection::vec(prop::collection::vec(prop::option::weighted(0.9, prop::array::uniform3(-500.0f64..500.0)), 4), 3..20)) {
        let trial = MarkerTrial {
            labels: (1..=4).map(|i| format!("M{i}")).collect(),
            rate: 100.0,
            units: "mm".into(),
            times: (0..frames.len()).map(|f| f as f64 / 100.0).collect(),
            positions: frames.iter().map(|r| r.iter().map(|p| p.map(Vector3::from)).collect()).collect(),
            ..Default::default()
        };
        let text = write_trc(&trial, "r.trc");
        let back = read_trc(text.as_bytes(), "r.trc").unwrap();
        let labels: Vec<String> = back.labels.clone();
        if let Ok(track) = track_cluster(&back, &labels, None) {
            evaluate_all(&track.times, &track.poses);
        }
    }

    /// Arbitrary bytes into every binary and text reader.
    #[test]
    fn arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..2048)) {
        let _ = kinspline_io::c3d::read_c3d(&bytes, "x.c3d");
        let _ = read_trc(&bytes, "x.trc");
        let _ = kinspline_io::bvh::read_bvh(&bytes, "x.bvh");
        let _ = read_pose_table(&bytes, "x.csv", &TableOptions::default());
    }

    /// Arbitrary bytes after a valid C3D header block (corrupt parameters and data).
    #[test]
    fn corrupt_c3d(tail in prop::collection::vec(any::<u8>(), 0..3000), flips in prop::collection::vec((0usize..1536, any::<u8>()), 0..16)) {
        let frames: Vec<Vec<Option<[f32; 3]>>> = (0..4).map(|f| vec![Some([f as f32, 1.0, 2.0]), Some([0.0, 1.0, 0.0]), Some([1.0, 0.0, 0.0])]).collect();
        let mut b = kinspline_io::c3d::write_c3d(&["A", "B", "C"], 50.0, "mm", &frames);
        for (i, v) in flips {
            if i < b.len() {
                b[i] = v;
            }
        }
        b.extend(tail);
        if let Ok(c) = kinspline_io::c3d::read_c3d(&b, "c.c3d") {
            let trial = kinspline_io::markers::MarkerTrial::from_c3d(&c, None);
            if trial.labels.len() >= 3 {
                let _ = track_cluster(&trial, &trial.labels[..3], None);
            }
        }
    }
}
