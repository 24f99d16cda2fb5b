//! Bench data: a smooth six-degree-of-freedom motion (mm, s) sampled at 200 Hz, the rate of the
//! issue's "hour of 200 Hz capture".
#![allow(dead_code)]

use kinspline::SplineOptions;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

pub fn keys(n: usize) -> (Vec<f64>, Vec<Isometry3<f64>>) {
    let times: Vec<f64> = (0..n).map(|i| i as f64 / 200.0).collect();
    let poses = times
        .iter()
        .map(|&t| {
            let r = Vector3::new(0.9 * (1.3 * t).sin(), 0.4 * (0.7 * t + 0.3).cos(), 0.25 * (0.2 * t).sin());
            let d = Vector3::new(300.0 * (0.8 * t).sin(), 120.0 * (0.3 * t).cos(), 50.0 * (1.7 * t).cos());
            Isometry3::from_parts(Translation3::from(d), UnitQuaternion::from_scaled_axis(r))
        })
        .collect();
    (times, poses)
}

/// The configurations measured: the paper's, each fixed mode, and the default's choice on
/// these keys (resolved once, outside the timing).
pub fn configurations(times: &[f64], poses: &[Isometry3<f64>]) -> Vec<(String, SplineOptions)> {
    let (name, auto) = kinspline::selection::choose(times, poses).unwrap();
    vec![
        (format!("default ({name})"), auto),
        ("paper".into(), SplineOptions::paper()),
        ("time-aware".into(), SplineOptions::time_aware()),
        ("c2".into(), SplineOptions::c2()),
        ("screw".into(), SplineOptions::screw()),
    ]
}

/// The fixed configurations measured (the presets).
pub fn fixed_configurations() -> Vec<(&'static str, SplineOptions)> {
    vec![
        ("paper", SplineOptions::paper()),
        ("time-aware", SplineOptions::time_aware()),
        ("c2", SplineOptions::c2()),
        ("screw", SplineOptions::screw()),
    ]
}

/// `count` query parameters spread over the range: sorted, or in a fixed pseudo-random order.
pub fn queries(times: &[f64], count: usize, sorted: bool) -> Vec<f64> {
    let (a, b) = (times[0], times[times.len() - 1]);
    let q: Vec<f64> = (0..count).map(|k| a + (b - a) * k as f64 / (count - 1) as f64).collect();
    if sorted {
        q
    } else {
        // A multiplicative permutation (the stride is coprime with the count).
        (0..count).map(|k| q[(k * 7_919 + 13) % count]).collect()
    }
}
