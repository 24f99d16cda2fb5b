//! The project's own demonstration data: a realistic rigid-body motion, generated here (not
//! recorded), with optical-tracker-like noise from a fixed seed so that every run is identical.
//!
//! The motion imitates a hand segment during repeated wrist flexion–extension with radial and
//! ulnar deviation and a little pronation, tracked in millimetres: the rotation (about 50° of
//! flexion amplitude) is about an axis that migrates, and the segment origin, 80 mm from the
//! joint, translates with it plus a slow drift of the forearm.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Standard deviation of the simulated marker-cluster orientation noise (rad): 0.05°, typical of
/// a five-marker Optotrak rigid body.
pub const ROTATION_NOISE: f64 = 0.05 * std::f64::consts::PI / 180.0;

/// Standard deviation of the simulated position noise (mm): 0.1 mm, the Optotrak's stated RMS
/// accuracy order of magnitude.
pub const TRANSLATION_NOISE: f64 = 0.1;

/// The noise-free motion at time `t` (s): pose of the hand segment, millimetres.
pub fn wrist_motion(t: f64) -> Isometry3<f64> {
    let tau = std::f64::consts::TAU;
    // Flexion–extension 0.45 Hz with a second harmonic; deviation and pronation slower.
    let flexion = 0.85 * (tau * 0.45 * t).sin() + 0.12 * (tau * 0.9 * t + 0.4).sin();
    let deviation = 0.25 * (tau * 0.3 * t + 1.0).sin();
    let pronation = 0.15 * (tau * 0.2 * t).sin();
    let rotation = UnitQuaternion::from_euler_angles(pronation, deviation, flexion);
    // The joint centre drifts with the forearm; the segment origin sits 80 mm distal.
    let joint = Vector3::new(5.0 * (tau * 0.1 * t).sin(), 3.0 * t, 4.0 * (tau * 0.25 * t).cos());
    let lever = Vector3::new(80.0, 0.0, 10.0);
    Isometry3::from_parts(Translation3::from(joint + rotation * lever), rotation)
}

/// The demo recording: `duration` seconds at `rate` Hz of [`wrist_motion`] with noise of the
/// given standard deviations, from a fixed `seed`. Returns times and poses.
pub fn recording(
    rate: f64,
    duration: f64,
    seed: u64,
    rotation_noise: f64,
    translation_noise: f64,
) -> (Vec<f64>, Vec<Isometry3<f64>>) {
    let n = (duration * rate).round() as usize + 1;
    let times: Vec<f64> = (0..n).map(|i| i as f64 / rate).collect();
    (times.clone(), add_noise(&times, seed, rotation_noise, translation_noise))
}

/// The motion at the given times with noise.
pub fn add_noise(times: &[f64], seed: u64, rotation_noise: f64, translation_noise: f64) -> Vec<Isometry3<f64>> {
    let motion: Vec<Isometry3<f64>> = times.iter().map(|&t| wrist_motion(t)).collect();
    perturb(&motion, &mut ChaCha8Rng::seed_from_u64(seed), rotation_noise, translation_noise)
}

/// `poses` with independent Gaussian noise of the given standard deviations (rad and length per
/// axis, negative taken as 0) drawn from `rng`, pose by pose, rotation first: a rotation by a
/// random rotation vector before each pose's, and a displacement.
pub fn perturb(poses: &[Isometry3<f64>], rng: &mut ChaCha8Rng, rotation: f64, translation: f64) -> Vec<Isometry3<f64>> {
    let rn = Normal::new(0.0, rotation.max(0.0)).expect("finite sd");
    let tn = Normal::new(0.0, translation.max(0.0)).expect("finite sd");
    poses
        .iter()
        .map(|p| {
            let dr = Vector3::new(rn.sample(rng), rn.sample(rng), rn.sample(rng));
            let dt = Vector3::new(tn.sample(rng), tn.sample(rng), tn.sample(rng));
            Isometry3::from_parts(
                Translation3::from(p.translation.vector + dt),
                UnitQuaternion::from_scaled_axis(dr) * p.rotation,
            )
        })
        .collect()
}

/// Sample times at `rate` Hz with each instant moved by a uniform jitter of up to `jitter` of a
/// frame (0 ≤ jitter < 0.5), so the spacing is irregular but increasing.
pub fn jittered_times(rate: f64, duration: f64, jitter: f64, seed: u64) -> Vec<f64> {
    use rand::Rng;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = (duration * rate).round() as usize + 1;
    (0..n)
        .map(|i| {
            let j = if i == 0 || i + 1 == n { 0.0 } else { rng.gen_range(-jitter..=jitter) };
            (i as f64 + j) / rate
        })
        .collect()
}
