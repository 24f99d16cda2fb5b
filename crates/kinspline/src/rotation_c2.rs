//! The C² rotation spline: on each segment the orientation is `R(τ) = Rᵢ exp(r(τ))` with `r` a
//! cubic rotation vector, `r(0) = 0`, `r(Δᵢ) = ρᵢ = log(Rᵢ⁻¹Rᵢ₊₁)`; the body angular velocities
//! `ωᵢ` at the keys are chosen so that the angular acceleration is continuous at every knot.
//!
//! This is the construction of scipy's `RotationSpline` (after Jia, "Rotation spline", and
//! McEnnan's qspline), derived here with the right Jacobian: `ω = J_r(r) ṙ` and
//! `ω̇ = J_r(r) r̈ + dJ_r(r)[ṙ] ṙ`. At the start of a segment `r = 0`, so `ṙ(0) = ωᵢ` and
//! `r̈(0) = ω̇`; at its end `ṙ(Δ) = J_r(ρ)⁻¹ ωᵢ₊₁`. Continuity of `ω̇` gives a block-tridiagonal
//! system in the `ωᵢ` whose only non-linear part is the term `dJ_r[ṙ]ṙ`; it is solved by fixed
//! point iteration, each step an O(N) block solve ([`crate::banded`]).

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::banded;
use crate::hermite::c2_rows;
use crate::lie::{right_jacobian, right_jacobian_derivative, right_jacobian_inverse};
use crate::slerp::{from_rotvec, rotvec};
use crate::tangents::EndCondition;
use crate::Error;

/// The fixed-point iteration stops when no knot velocity changes by more than this many radians
/// per segment (`|Δω| Δt`): far below any measurable rotation, and reached in a handful of
/// iterations for key steps under ~90°.
pub const C2_ITERATION_TOLERANCE: f64 = 1e-13;

/// Upper bound on the fixed-point iterations; convergence is linear with a rate that grows with
/// the rotation per segment, and steps near 180° may not converge at all (reported as an error).
pub const C2_MAX_ITERATIONS: usize = 200;

/// One segment: `q(s) = q0 · exp(c1 s + c2 s² + c3 s³)` for `s ∈ [0, 1]` (`s = τ/Δ`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct CubicSegment {
    pub q0: UnitQuaternion<f64>,
    pub c: [Vector3<f64>; 3],
}

/// Orientation, body angular velocity and body angular acceleration (per unit `s`).
pub(crate) struct RotationJet2 {
    pub q: UnitQuaternion<f64>,
    pub w: Vector3<f64>,
    pub wd: Vector3<f64>,
}

impl CubicSegment {
    #[inline]
    pub fn value(&self, s: f64) -> UnitQuaternion<f64> {
        let r = (self.c[0] + (self.c[1] + self.c[2] * s) * s) * s;
        self.q0 * from_rotvec(&r)
    }

    pub fn jet(&self, s: f64) -> RotationJet2 {
        let [c1, c2, c3] = self.c;
        let r = (c1 + (c2 + c3 * s) * s) * s;
        let rd = c1 + (c2 * 2.0 + c3 * (3.0 * s)) * s;
        let rdd = c2 * 2.0 + c3 * (6.0 * s);
        let j = right_jacobian(&r);
        RotationJet2 {
            q: self.q0 * from_rotvec(&r),
            w: j * rd,
            wd: j * rdd + right_jacobian_derivative(&r, &rd) * rd,
        }
    }
}

/// Builds the C² segments through hemisphere-continuous keys `q` with spacings `h`.
pub(crate) fn build(
    q: &[UnitQuaternion<f64>],
    h: &[f64],
    ends: EndCondition,
    stationary: &[bool],
) -> Result<Vec<CubicSegment>, Error> {
    let n = h.len();
    let rho: Vec<Vector3<f64>> = (0..n).map(|i| rotvec(&(q[i].inverse() * q[i + 1]))).collect();
    let jac: Vec<Matrix3<f64>> = rho.iter().map(right_jacobian).collect();
    let jinv: Vec<Matrix3<f64>> = rho.iter().map(right_jacobian_inverse).collect();
    let mut nonlinear = vec![Vector3::zeros(); n];
    let mut omega = vec![Vector3::zeros(); n + 1];
    let mut converged = false;
    for _ in 0..C2_MAX_ITERATIONS {
        let rows = c2_rows(&rho, h, &jac, &jinv, &nonlinear, ends, stationary);
        let next = banded::solve(rows).ok_or(Error::SingularSystem)?;
        let change = (0..=n)
            .map(|k| (next[k] - omega[k]).norm() * h[k.min(n - 1)])
            .fold(0.0, f64::max);
        omega = next;
        if !change.is_finite() {
            break;
        }
        // N_i = dJ_r(ρᵢ)[ṙ] ṙ at the end of segment i, ṙ = J_r⁻¹(ρᵢ) ωᵢ₊₁.
        for i in 0..n {
            let rd = jinv[i] * omega[i + 1];
            nonlinear[i] = right_jacobian_derivative(&rho[i], &rd) * rd;
        }
        if change < C2_ITERATION_TOLERANCE {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(Error::C2NotConverged);
    }
    Ok((0..n)
        .map(|i| {
            // Hermite cubic in s: r(0) = 0, r(1) = ρ, r'(0) = Δ ωᵢ, r'(1) = Δ J_r⁻¹(ρ) ωᵢ₊₁.
            let m0 = omega[i] * h[i];
            let m1 = jinv[i] * omega[i + 1] * h[i];
            let p = rho[i];
            CubicSegment { q0: q[i], c: [m0, p * 3.0 - m0 * 2.0 - m1, m0 + m1 - p * 2.0] }
        })
        .collect())
}
