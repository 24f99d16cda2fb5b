//! Rigid registration of marker clusters: the least-squares rotation and translation taking a
//! reference configuration onto measured positions (Söderkvist & Wedin 1993, "Determining the
//! movements of the skeleton using well-configured markers", *J Biomech* 26:1473–1477; the
//! Kabsch algorithm with the reflection guard).
//!
//! With centroids `ā, b̄`, `H = Σ (aᵢ − ā)(bᵢ − b̄)ᵀ = U Σ Vᵀ`, the rotation is
//! `R = V diag(1, 1, det(V Uᵀ)) Uᵀ` and the translation `d = b̄ − R ā`, minimising
//! `Σ |R aᵢ + d − bᵢ|²`.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// A cluster whose reference markers span less than this (relative to their spread) in the
/// second direction is collinear and has no defined rotation about its line: `σ₂/σ₁` below
/// 1e-6 means the markers lie on a line to within a micrometre per metre.
pub const MIN_CLUSTER_SPREAD: f64 = 1e-6;

/// Result of one registration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Registration {
    /// The pose taking reference coordinates to measured ones: `b ≈ R a + d`.
    pub pose: Isometry3<f64>,
    /// Root-mean-square residual `sqrt(Σ|R aᵢ + d − bᵢ|² / n)`.
    pub rms: f64,
}

/// Registers `reference` onto `measured` (same order, at least three non-collinear markers).
/// `None` when fewer than three markers are given or the reference is degenerate (collinear).
pub fn register(reference: &[Vector3<f64>], measured: &[Vector3<f64>]) -> Option<Registration> {
    let n = reference.len();
    if n < 3 || measured.len() != n {
        return None;
    }
    let ca = reference.iter().sum::<Vector3<f64>>() / n as f64;
    let cb = measured.iter().sum::<Vector3<f64>>() / n as f64;
    let mut h = Matrix3::zeros();
    let mut spread = Matrix3::zeros();
    for (a, b) in reference.iter().zip(measured) {
        h += (a - ca) * (b - cb).transpose();
        spread += (a - ca) * (a - ca).transpose();
    }
    let sv = spread.symmetric_eigenvalues();
    let mut s = [sv[0], sv[1], sv[2]];
    s.sort_by(|x, y| y.total_cmp(x));
    if s[0].is_nan() || s[0] <= 0.0 || s[1].max(0.0).sqrt() < MIN_CLUSTER_SPREAD * s[0].sqrt() {
        return None;
    }
    let svd = h.svd(true, true);
    let (u, vt) = (svd.u?, svd.v_t?);
    let v = vt.transpose();
    let det = (v * u.transpose()).determinant();
    let r = v * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, det.signum())) * u.transpose();
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    let d = cb - rot * ca;
    let pose = Isometry3::from_parts(Translation3::from(d), rot);
    let rms = (reference
        .iter()
        .zip(measured)
        .map(|(a, b)| (pose * nalgebra::Point3::from(*a) - nalgebra::Point3::from(*b)).norm_squared())
        .sum::<f64>()
        / n as f64)
        .sqrt();
    Some(Registration { pose, rms })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_known_motion_and_rejects_reflection() {
        let a = vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(100.0, 0.0, 0.0),
            Vector3::new(0.0, 60.0, 0.0),
            Vector3::new(20.0, 10.0, 40.0),
        ];
        let m = Isometry3::new(Vector3::new(5.0, -3.0, 800.0), Vector3::new(0.3, 1.2, -0.4));
        let b: Vec<_> = a.iter().map(|p| m * nalgebra::Point3::from(*p)).map(|p| p.coords).collect();
        let r = register(&a, &b).unwrap();
        assert!(r.rms < 1e-10);
        assert!((r.pose.rotation.angle_to(&m.rotation)) < 1e-12);
        assert!((r.pose.translation.vector - m.translation.vector).norm() < 1e-9);
        // A mirrored cluster still gives a proper rotation (det +1), with a large residual.
        let mirrored: Vec<_> = b.iter().map(|p| Vector3::new(-p.x, p.y, p.z)).collect();
        let r = register(&a, &mirrored).unwrap();
        assert!((r.pose.rotation.to_rotation_matrix().matrix().determinant() - 1.0).abs() < 1e-12);
        assert!(r.rms > 1.0);
        // Collinear markers have no rotation about their line.
        let line = vec![Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0), Vector3::new(2.0, 0.0, 0.0)];
        assert!(register(&line, &line).is_none());
    }
}
