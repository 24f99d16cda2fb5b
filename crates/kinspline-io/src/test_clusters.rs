//! Test fixtures shared by the fill modules' unit tests: a four-marker cluster moved through a
//! trial at 100 Hz.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::markers::MarkerTrial;

/// The cluster's four markers in body coordinates (mm).
pub const BODY: [Vector3<f64>; 4] = [
    Vector3::new(0.0, 0.0, 0.0),
    Vector3::new(100.0, 0.0, 0.0),
    Vector3::new(0.0, 80.0, 0.0),
    Vector3::new(30.0, 20.0, 60.0),
];

/// The cluster turning and moving at time `t` (s): half a metre of sway, 0.2 m/s of drift.
pub fn moving(t: f64) -> Isometry3<f64> {
    Isometry3::new(
        Vector3::new(500.0 * t.sin(), 200.0 * t, 50.0 * (2.0 * t).cos()),
        Vector3::new(0.8 * t.sin(), 0.5 * t, 0.2),
    )
}

/// A trial of `frames` frames at 100 Hz whose marker `j` is at `place(f, j)` in frame `f`, and
/// the cluster's labels (`M0` … `M3`).
pub fn trial_of(frames: usize, place: impl Fn(usize, usize) -> Vector3<f64>) -> (MarkerTrial, Vec<String>) {
    let labels: Vec<String> = (0..BODY.len()).map(|i| format!("M{i}")).collect();
    let positions = (0..frames).map(|f| (0..BODY.len()).map(|j| Some(place(f, j))).collect()).collect();
    let times = (0..frames).map(|f| f as f64 / 100.0).collect();
    let trial =
        MarkerTrial { labels: labels.clone(), times, positions, units: "mm".into(), rate: 100.0, warnings: Vec::new() };
    (trial, labels)
}

/// Where `pose` puts the body point `b`.
pub fn placed(pose: &Isometry3<f64>, b: Vector3<f64>) -> Vector3<f64> {
    (pose * Point3::from(b)).coords
}
