//! How much the helical translation's blend near the reference adds to the body origin's
//! acceleration (README, the continuity table): the keys of the CLI's acceleration test (a body
//! 0.5 m from the origin, turning at about 1 rad/s, mm and s), the paper's preset with and
//! without Eq. 6 against the same configuration with the direct translation, densely sampled.
//! `cargo run --release -p kinspline --example helical_blend_acceleration`.
use kinspline::{KinematicSpline, SplineOptions, Synchronisation, TranslationMode, AXIS_MIN_ANGLE};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// Samples over the keys' range.
const SAMPLES: usize = 30_000;

fn motion(t: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(200.0 * t, 30.0 * (2.0 * t).sin(), 500.0),
        UnitQuaternion::from_euler_angles(0.5 * t, 0.3 * (3.0 * t).sin(), -0.7 * t),
    )
}

fn main() {
    let times: Vec<f64> = (0..8).map(|i| i as f64 * 0.25 + if i % 2 == 1 { 0.05 } else { 0.0 }).collect();
    let keys: Vec<_> = times.iter().map(|&t| motion(t)).collect();
    let (low, high) = (AXIS_MIN_ANGLE, 2.0 * AXIS_MIN_ANGLE);
    let paper = SplineOptions::paper();
    for (name, helical) in
        [("paper", paper), ("paper, --sync off", SplineOptions { synchronisation: Synchronisation::Off, ..paper })]
    {
        let direct = SplineOptions { translation: TranslationMode::Direct, ..helical };
        let (h, d) = (
            KinematicSpline::new(&times, &keys, &helical).unwrap(),
            KinematicSpline::new(&times, &keys, &direct).unwrap(),
        );
        let accel = |s: &KinematicSpline, t: f64| s.acceleration(t).unwrap().unwrap().linear.unwrap();
        let (mut in_band, mut gap, mut outside, mut largest) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for k in 0..SAMPLES {
            let t = times[0] + (times[7] - times[0]) * (k as f64 + 0.5) / SAMPLES as f64;
            let angle = h.pose(t).unwrap().rotation.angle_to(&keys[0].rotation);
            let diff = (accel(&h, t) - accel(&d, t)).norm();
            largest = largest.max(accel(&d, t).norm());
            if angle > low && angle < high {
                in_band = in_band.max(diff);
                gap = gap.max((h.pose(t).unwrap().translation.vector - d.pose(t).unwrap().translation.vector).norm());
            } else {
                outside = outside.max(diff);
            }
        }
        println!(
            "{name}: |a_helical − a_direct| up to {:.0} mm/s² in the band (positions {gap:.2} mm apart), {:.0} outside it; the direct curve's largest |a| {:.0} mm/s²",
            in_band, outside, largest
        );
    }
}
