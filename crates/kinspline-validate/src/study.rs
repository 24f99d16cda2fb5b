//! Decimate, interpolate at the held-out instants, compare.

use kinspline::slerp::angle_between;
use kinspline::{HelicalAxis, KinematicSpline, SplineOptions, AXIS_MIN_ANGLE};
use nalgebra::{Isometry3, Vector3};

/// A named spline configuration: fixed options, or the automatic choice made on the keys.
#[derive(Clone, Debug)]
pub struct Configuration {
    /// Short name (used in tables, plots and on the command line).
    pub name: String,
    /// The options; `None` for the automatic choice by cross-validation on the keys
    /// ([`kinspline::selection::choose`]).
    pub options: Option<SplineOptions>,
}

impl Configuration {
    /// A fixed configuration.
    pub fn fixed(name: &str, options: SplineOptions) -> Self {
        Configuration { name: name.into(), options: Some(options) }
    }

    /// The automatic choice.
    pub fn auto() -> Self {
        Configuration { name: "auto".into(), options: None }
    }

    /// The options for these keys, with the name of the choice.
    pub fn resolve(
        &self,
        times: &[f64],
        poses: &[Isometry3<f64>],
    ) -> Result<(String, SplineOptions), kinspline::Error> {
        match self.options {
            Some(o) => Ok((self.name.clone(), o)),
            None => {
                let (n, o) = kinspline::selection::choose(times, poses)?;
                Ok((if self.name == "auto" { format!("auto:{n}") } else { format!("{} ({n})", self.name) }, o))
            }
        }
    }
}

/// The configurations compared side by side by default: every candidate of the automatic
/// choice, and the automatic choice itself.
pub fn standard_configurations() -> Vec<Configuration> {
    let mut v: Vec<Configuration> =
        kinspline::selection::candidates().into_iter().map(|(n, o)| Configuration::fixed(n, o)).collect();
    v.push(Configuration::auto());
    v
}

/// Which poses are kept as keys and which are held out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Decimation {
    /// Indices of the keys: every K-th pose and the last.
    pub keys: Vec<usize>,
    /// The other indices.
    pub held_out: Vec<usize>,
}

/// Keeps every `k`-th pose (and the last one).
pub fn decimate(n: usize, k: usize) -> Decimation {
    let k = k.max(1);
    let mut keys: Vec<usize> = (0..n).step_by(k).collect();
    if n > 0 && keys.last() != Some(&(n - 1)) {
        keys.push(n - 1);
    }
    let held_out = (0..n).filter(|i| !keys.contains(i)).collect();
    Decimation { keys, held_out }
}

/// Mean ± SD, median and max of a set of values.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Summary {
    /// Number of values.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
    /// Median.
    pub median: f64,
    /// Largest absolute value.
    pub max: f64,
}

impl Summary {
    /// Summarises `values` (empty gives `n = 0` and NaN statistics).
    pub fn of(values: &[f64]) -> Self {
        let n = values.len();
        if n == 0 {
            return Summary { n, mean: f64::NAN, sd: f64::NAN, median: f64::NAN, max: f64::NAN };
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let var = if n > 1 { values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64 } else { 0.0 };
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let median = if n % 2 == 1 { sorted[n / 2] } else { 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]) };
        let max = values.iter().map(|v| v.abs()).fold(0.0, f64::max);
        Summary { n, mean, sd: var.sqrt(), median, max }
    }
}

/// The comparison of one configuration with the gold standard at the held-out instants.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// Configuration name.
    pub name: String,
    /// Geodesic rotation error (degrees).
    pub rotation_deg: Summary,
    /// Distance between the interpolated and gold body origins (length units).
    pub translation: Summary,
    /// Signed difference of the helical rotation angle φ (degrees).
    pub phi_deg: Summary,
    /// Signed difference of the translation along the axis t_ham (length units).
    pub t_ham: Summary,
    /// Angle between the helical axis directions (degrees).
    pub axis_orientation_deg: Summary,
    /// Distance between the axis locations Q_L by the paper's rule (length units).
    pub axis_location: Summary,
    /// Held-out frames skipped in the HAM rows because the gold φ is below the threshold.
    pub ham_skipped: usize,
    /// Per held-out frame: (time, rotation error in degrees, translation error).
    pub per_frame: Vec<(f64, f64, f64)>,
}

/// Interpolates `times`/`poses` from the keys of `decimation` with `config` and compares at the
/// held-out instants. `reference` is the pose the helical axes are taken from (the paper: the
/// first pose of the recording); `min_angle` the HAM conditioning threshold (rad).
pub fn compare(
    config: &Configuration,
    times: &[f64],
    poses: &[Isometry3<f64>],
    decimation: &Decimation,
    reference: &Isometry3<f64>,
    min_angle: f64,
) -> Result<Comparison, kinspline::Error> {
    let kt: Vec<f64> = decimation.keys.iter().map(|&i| times[i]).collect();
    let kp: Vec<Isometry3<f64>> = decimation.keys.iter().map(|&i| poses[i]).collect();
    let (name, options) = config.resolve(&kt, &kp)?;
    let spline = KinematicSpline::new(&kt, &kp, &options)?;
    let qt: Vec<f64> = decimation.held_out.iter().map(|&i| times[i]).collect();
    let interpolated = spline.poses(&qt)?;
    let gold: Vec<Isometry3<f64>> = decimation.held_out.iter().map(|&i| poses[i]).collect();
    Ok(compare_poses(&name, &qt, &gold, &interpolated, reference, min_angle))
}

/// Compares interpolated poses with gold poses at the same instants.
pub fn compare_poses(
    name: &str,
    times: &[f64],
    gold: &[Isometry3<f64>],
    interpolated: &[Isometry3<f64>],
    reference: &Isometry3<f64>,
    min_angle: f64,
) -> Comparison {
    let mut rot = Vec::new();
    let mut tra = Vec::new();
    let mut per_frame = Vec::new();
    let (mut dphi, mut dt, mut dn, mut dq) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut skipped = 0;
    // Q_L1: the first well-conditioned gold axis' point nearest the origin.
    let gold_axes: Vec<HelicalAxis> = gold.iter().map(|g| HelicalAxis::between(g, reference)).collect();
    let ql1 = gold_axes.iter().find(|a| a.angle.abs() >= min_angle).map(|a| a.location).unwrap_or_else(Vector3::zeros);
    for (k, (g, p)) in gold.iter().zip(interpolated).enumerate() {
        let r = angle_between(&g.rotation, &p.rotation).to_degrees();
        let d = (g.translation.vector - p.translation.vector).norm();
        rot.push(r);
        tra.push(d);
        per_frame.push((times[k], r, d));
        let ga = gold_axes[k];
        if ga.angle.abs() < min_angle {
            skipped += 1;
            continue;
        }
        let mut pa = HelicalAxis::between(p, reference);
        if pa.direction.dot(&ga.direction) < 0.0 {
            pa = pa.flipped();
        }
        // Angles are compared modulo a full turn (φ and φ ± 360° are the same rotation).
        let diff =
            (pa.angle - ga.angle + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        dphi.push(diff.to_degrees());
        dt.push(pa.translation - ga.translation);
        dn.push(pa.direction.dot(&ga.direction).clamp(-1.0, 1.0).acos().to_degrees());
        dq.push((pa.with_location_nearest(&ql1).location - ga.with_location_nearest(&ql1).location).norm());
    }
    Comparison {
        name: name.to_string(),
        rotation_deg: Summary::of(&rot),
        translation: Summary::of(&tra),
        phi_deg: Summary::of(&dphi),
        t_ham: Summary::of(&dt),
        axis_orientation_deg: Summary::of(&dn),
        axis_location: Summary::of(&dq),
        ham_skipped: skipped,
        per_frame,
    }
}

/// The default HAM conditioning threshold of the study (the library's).
pub const STUDY_MIN_ANGLE: f64 = AXIS_MIN_ANGLE;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_every_kth_and_the_last() {
        let d = decimate(12, 5);
        assert_eq!(d.keys, vec![0, 5, 10, 11]);
        assert_eq!(d.held_out, vec![1, 2, 3, 4, 6, 7, 8, 9]);
    }

    #[test]
    fn summary_statistics() {
        let s = Summary::of(&[1.0, 2.0, 3.0, -6.0]);
        assert_eq!(s.mean, 0.0);
        assert_eq!(s.median, 1.5);
        assert_eq!(s.max, 6.0);
        assert!((s.sd - (50.0f64 / 3.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn a_perfect_interpolation_compares_to_zero() {
        let (t, p) = crate::synthetic::recording(30.0, 2.0, 1, 0.0, 0.0);
        let c = compare_poses("x", &t, &p, &p, &p[0], STUDY_MIN_ANGLE);
        assert!(c.rotation_deg.max < 1e-12);
        assert!(c.axis_location.max < 1e-9 && c.phi_deg.max < 1e-12);
        assert!(c.ham_skipped >= 1, "the reference frame itself is skipped");
    }
}
