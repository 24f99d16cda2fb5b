//! Jacobians of the rotation-vector and screw (SE(3)) exponential maps, used for the analytic
//! derivatives of the splines and for the C² rotation spline.
//!
//! With `θ = |φ|` and `[φ]×` the cross-product matrix (Barfoot, *State Estimation for Robotics*,
//! 2017, §7.1.3):
//!
//! * left Jacobian `J_l(φ) = I + a(θ)[φ]× + b(θ)[φ]×²`, `a = (1 − cos θ)/θ²`,
//!   `b = (θ − sin θ)/θ³`; it is also the `V` matrix of the SE(3) exponential,
//!   `exp(φ, ρ) = (exp φ, J_l(φ) ρ)`;
//! * right Jacobian `J_r(φ) = J_l(−φ)`: a body-frame angular velocity is `ω = J_r(r) ṙ` for
//!   `R = R₀ exp(r)`;
//! * inverses `J_l⁻¹(φ) = I − ½[φ]× + c(θ)[φ]×²`, `J_r⁻¹ = J_l⁻¹(−φ)`,
//!   `c = (1 − (θ/2) cot(θ/2))/θ²`.
//!
//! Every coefficient is evaluated by its power series near `θ = 0` (no 0/0).

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3, Vector6};

use crate::series;
use crate::slerp::{from_rotvec, rotvec};

/// Below this angle (rad) the coefficients `a`, `b` and their derivatives are taken from their
/// power series (`crate::series`, twelve terms, exact to rounding up to `θ = 2`); above it,
/// the direct formulas, whose relative rounding error grows like `ε/θ²` (`ε/θ⁴` for the
/// derivative coefficients), lose at most a few ulps.
const SERIES_BELOW: f64 = 2.0;

/// `a(θ) = (1 − cos θ)/θ²`.
pub(crate) fn coef_a(t: f64) -> f64 {
    if t < SERIES_BELOW {
        series::series_a(t * t)
    } else {
        let s = (0.5 * t).sin();
        2.0 * s * s / (t * t)
    }
}

/// `b(θ) = (θ − sin θ)/θ³`.
pub(crate) fn coef_b(t: f64) -> f64 {
    if t < SERIES_BELOW {
        series::series_b(t * t)
    } else {
        (t - t.sin()) / (t * t * t)
    }
}

/// `a'(θ)/θ`, the derivative coefficient of `a`.
fn coef_da(t: f64) -> f64 {
    if t < SERIES_BELOW {
        series::series_da(t * t)
    } else {
        (t * t.sin() - 2.0 * (1.0 - t.cos())) / (t * t * t * t)
    }
}

/// `b'(θ)/θ`.
fn coef_db(t: f64) -> f64 {
    if t < SERIES_BELOW {
        series::series_db(t * t)
    } else {
        let t2 = t * t;
        (1.0 - t.cos()) / (t2 * t) * (1.0 / t) - 3.0 * (t - t.sin()) / (t2 * t2 * t)
    }
}

/// `(a'(θ)/θ)'/θ = (θ² cos θ − 5θ sin θ + 8(1 − cos θ))/θ⁶`, the second-derivative coefficient
/// of `a`.
fn coef_dda(t: f64) -> f64 {
    if t < SERIES_BELOW {
        series::series_dda(t * t)
    } else {
        let t2 = t * t;
        (t2 * t.cos() - 5.0 * t * t.sin() + 8.0 * (1.0 - t.cos())) / (t2 * t2 * t2)
    }
}

/// `(b'(θ)/θ)'/θ = sin θ/θ⁵ − 7(1 − cos θ)/θ⁶ + 15(θ − sin θ)/θ⁷`.
fn coef_ddb(t: f64) -> f64 {
    if t < SERIES_BELOW {
        series::series_ddb(t * t)
    } else {
        let t2 = t * t;
        let t5 = t2 * t2 * t;
        (t.sin() - 7.0 * (1.0 - t.cos()) / t + 15.0 * (t - t.sin()) / t2) / t5
    }
}

/// `c(θ) = (1 − (θ/2) cot(θ/2))/θ²`, the `[φ]×²` coefficient of `J⁻¹`, from its series in `θ²`
/// (Bernoulli numbers; `crate::series`) below 1 rad, where twelve terms are exact to
/// rounding; above, the direct formula loses at most `12 ε/θ² ≈ 3e-15` relative.
pub(crate) fn coef_c(t: f64) -> f64 {
    if t * t <= series::JACOBIAN_C_MAX_ANGLE_SQ {
        series::series_c(t * t)
    } else {
        let h = 0.5 * t;
        (1.0 - h * h.cos() / h.sin()) / (t * t)
    }
}

/// The cross-product matrix `[v]×`.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Left Jacobian `J_l(φ)` of the rotation-vector exponential (Barfoot 2017, Eq. 7.77).
pub fn left_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    let t = phi.norm();
    let k = skew(phi);
    Matrix3::identity() + k * coef_a(t) + k * k * coef_b(t)
}

/// Right Jacobian `J_r(φ) = J_l(−φ)`.
pub fn right_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    left_jacobian(&-phi)
}

/// Inverse left Jacobian `J_l⁻¹(φ)`; singular at `θ = 2π`.
pub fn left_jacobian_inverse(phi: &Vector3<f64>) -> Matrix3<f64> {
    let t = phi.norm();
    let k = skew(phi);
    Matrix3::identity() - k * 0.5 + k * k * coef_c(t)
}

/// Inverse right Jacobian `J_r⁻¹(φ) = J_l⁻¹(−φ)`.
pub fn right_jacobian_inverse(phi: &Vector3<f64>) -> Matrix3<f64> {
    left_jacobian_inverse(&-phi)
}

/// Directional derivative `d/dε J_l(φ + ε δ)` at `ε = 0`.
pub fn left_jacobian_derivative(phi: &Vector3<f64>, delta: &Vector3<f64>) -> Matrix3<f64> {
    let t = phi.norm();
    let pd = phi.dot(delta);
    let kp = skew(phi);
    let kd = skew(delta);
    kp * (coef_da(t) * pd) + kd * coef_a(t) + kp * kp * (coef_db(t) * pd) + (kd * kp + kp * kd) * coef_b(t)
}

/// The second directional derivative `d²/dε² J_l(φ + ε δ)` at `ε = 0`, applied to `z`, without
/// forming matrices: [`left_jacobian_derivative`] differentiated once more along `δ`, with
/// `p = φ·δ`, `f = a'/θ`, `g = f'/θ` (and the same for `b`), since `d/dε p = |δ|²` and
/// `d/dε f(θ) = g p`:
///
/// ```text
/// (g_a p² + f_a |δ|²) φ×z + 2 f_a p δ×z + (g_b p² + f_b |δ|²) φ×(φ×z)
///   + 2 f_b p (δ×(φ×z) + φ×(δ×z)) + 2 b δ×(δ×z)
/// ```
pub fn left_jacobian_second_derivative_along(
    phi: &Vector3<f64>,
    delta: &Vector3<f64>,
    z: &Vector3<f64>,
) -> Vector3<f64> {
    let t = phi.norm();
    let (p, dd) = (phi.dot(delta), delta.norm_squared());
    let (fa, fb) = (coef_da(t), coef_db(t));
    let (pz, dz) = (phi.cross(z), delta.cross(z));
    pz * (coef_dda(t) * p * p + fa * dd)
        + dz * (2.0 * fa * p)
        + phi.cross(&pz) * (coef_ddb(t) * p * p + fb * dd)
        + (delta.cross(&pz) + phi.cross(&dz)) * (2.0 * fb * p)
        + delta.cross(&dz) * (2.0 * coef_b(t))
}

/// Directional derivative of the right Jacobian, `d/dε J_r(φ + ε δ) = −dJ_l(−φ)[δ]`.
pub fn right_jacobian_derivative(phi: &Vector3<f64>, delta: &Vector3<f64>) -> Matrix3<f64> {
    -left_jacobian_derivative(&-phi, delta)
}

/// `dJ_r(φ)[δ] δ`, the directional derivative of the right Jacobian along `δ` applied to `δ`
/// itself (the velocity-dependent term of an angular acceleration), without forming matrices:
/// `−a'(θ)/θ (φ·δ) φ×δ + b'(θ)/θ (φ·δ) φ×(φ×δ) + b(θ) δ×(φ×δ)`, from
/// [`left_jacobian_derivative`] with `[δ]× δ = 0`.
pub fn right_jacobian_derivative_along(phi: &Vector3<f64>, delta: &Vector3<f64>) -> Vector3<f64> {
    let t = phi.norm();
    let pd = phi.dot(delta);
    let pxd = phi.cross(delta);
    pxd * (-coef_da(t) * pd) + phi.cross(&pxd) * (coef_db(t) * pd) + delta.cross(&pxd) * coef_b(t)
}

/// The SE(3) logarithm `(φ, ρ)` with `X = (exp φ, J_l(φ) ρ)`; `φ` from [`rotvec`] (no sign flip).
pub fn se3_log(x: &Isometry3<f64>) -> Vector6<f64> {
    let phi = rotvec(&x.rotation);
    let rho = left_jacobian_inverse(&phi) * x.translation.vector;
    Vector6::new(phi.x, phi.y, phi.z, rho.x, rho.y, rho.z)
}

/// The SE(3) exponential of `(φ, ρ)`: rotation `exp φ`, translation `J_l(φ) ρ`.
pub fn se3_exp(xi: &Vector6<f64>) -> Isometry3<f64> {
    let phi = xi.fixed_rows::<3>(0).into_owned();
    let rho = xi.fixed_rows::<3>(3).into_owned();
    Isometry3::from_parts(Translation3::from(left_jacobian(&phi) * rho), from_rotvec(&phi))
}

/// Rotation of `v` by the inverse of `q`.
pub(crate) fn rotate_inv(q: &UnitQuaternion<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    q.inverse_transform_vector(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fd_jl(phi: Vector3<f64>, delta: Vector3<f64>) -> Matrix3<f64> {
        let h = 1e-6;
        (left_jacobian(&(phi + delta * h)) - left_jacobian(&(phi - delta * h))) / (2.0 * h)
    }

    #[test]
    fn series_and_direct_agree_at_the_switch() {
        for f in [coef_a, coef_b, coef_da, coef_db, coef_dda, coef_ddb, coef_c] {
            let lo = f(SERIES_BELOW * (1.0 - 1e-15));
            let hi = f(SERIES_BELOW * (1.0 + 1e-15));
            // The direct formulas lose ~ε·(term size / value) ≈ 1e-13 to cancellation at the switch.
            assert!((lo - hi).abs() < 1e-12 * lo.abs(), "{lo} {hi}");
        }
        assert!((coef_c(1.0 - 1e-12) - coef_c(1.0 + 1e-12)).abs() < 1e-13);
    }

    #[test]
    fn derivative_along_matches_the_matrix_form() {
        for phi in [Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.1, -0.2, 0.05), Vector3::new(0.9, 1.3, -0.4)] {
            let d = Vector3::new(0.4, 0.7, -1.1);
            let want = right_jacobian_derivative(&phi, &d) * d;
            assert!((right_jacobian_derivative_along(&phi, &d) - want).norm() < 1e-15, "{phi}");
        }
    }

    #[test]
    fn jacobian_inverse_is_inverse() {
        for phi in [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1e-9, 0.0, 0.0),
            Vector3::new(0.3, -1.0, 2.0),
            Vector3::new(0.05, 0.02, 0.0),
        ] {
            let e = left_jacobian(&phi) * left_jacobian_inverse(&phi) - Matrix3::identity();
            assert!(e.norm() < 1e-13, "{phi:?} {e}");
        }
    }

    #[test]
    fn jacobian_derivative_matches_finite_difference() {
        for phi in [Vector3::new(0.01, 0.02, -0.01), Vector3::new(0.3, -1.0, 2.0), Vector3::new(0.2, 0.3, 0.1)] {
            let delta = Vector3::new(0.7, -0.2, 0.4);
            let e = left_jacobian_derivative(&phi, &delta) - fd_jl(phi, delta);
            assert!(e.norm() < 1e-8, "{phi:?} {e}");
        }
    }

    #[test]
    fn second_derivative_matches_differences_of_the_first() {
        let z = Vector3::new(-0.3, 0.8, 0.5);
        // Small (series), around the switch at 2 rad, and large (direct formulas) angles.
        for phi in [
            Vector3::new(0.01, 0.02, -0.01),
            Vector3::new(0.2, 0.3, 0.1),
            Vector3::new(1.2, -1.5, 0.4),
            Vector3::new(0.3, -1.0, 2.0),
        ] {
            let delta = Vector3::new(0.7, -0.2, 0.4);
            let h = 1e-5;
            let fd = (left_jacobian_derivative(&(phi + delta * h), &delta)
                - left_jacobian_derivative(&(phi - delta * h), &delta))
                * z
                / (2.0 * h);
            let e = left_jacobian_second_derivative_along(&phi, &delta, &z) - fd;
            assert!(e.norm() < 1e-8, "{phi:?} {e}");
        }
    }

    #[test]
    fn right_jacobian_maps_rotvec_rate_to_body_rate() {
        // R(s) = exp(r(s)): body angular velocity = J_r(r) ṙ, checked by finite differences.
        let r = Vector3::new(0.4, -0.3, 1.1);
        let rd = Vector3::new(-0.2, 0.5, 0.3);
        let h = 1e-6;
        let q1 = from_rotvec(&(r + rd * h));
        let q0 = from_rotvec(&(r - rd * h));
        let w_fd = rotvec(&(q0.inverse() * q1)) / (2.0 * h);
        assert!((right_jacobian(&r) * rd - w_fd).norm() < 1e-8);
    }

    #[test]
    fn se3_exp_log_round_trip() {
        let xi = Vector6::new(0.3, -0.2, 0.9, 10.0, -4.0, 2.0);
        assert!((se3_log(&se3_exp(&xi)) - xi).norm() < 1e-12);
    }
}
