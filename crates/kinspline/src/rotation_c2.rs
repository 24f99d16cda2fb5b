//! The C² rotation spline: on each segment the orientation is `R(τ) = Rᵢ exp(r(τ))` with `r` a
//! cubic rotation vector, `r(0) = 0`, `r(Δᵢ) = ρᵢ = log(Rᵢ⁻¹Rᵢ₊₁)`; the body angular velocities
//! `ωᵢ` at the keys are chosen so that the angular acceleration is continuous at every knot.
//!
//! This is the construction of scipy's `RotationSpline` (cubic rotation vectors between keys),
//! derived here with the right Jacobian, `ω = J_r(r) ṙ` and `ω̇ = J_r(r) r̈ + dJ_r(r)[ṙ] ṙ`, and
//! with one change: the rotation vector is taken in the chart of the segment's geodesic
//! midpoint instead of its first key, which makes the spline exactly direction-independent.
//! Continuity of `ω̇` gives a block-tridiagonal system in the `ωᵢ` whose only non-linear part is
//! the terms `dJ_r[ṙ]ṙ`; it is solved by fixed-point iteration, each step an O(N) block solve
//! ([`crate::banded`]).

use nalgebra::{UnitQuaternion, Vector3};

use crate::banded;
use crate::hermite::{c2_nonlinear_rhs, c2_rows, effective_ends};
use crate::kernels;
use crate::lie::{right_jacobian, right_jacobian_derivative, right_jacobian_derivative_along, right_jacobian_inverse};
use crate::parallel::{fill, map_indices};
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

/// One segment in its midpoint chart: `q(s) = q_mid · exp(r(s))`, `r(s) = c₀ + c₁ s + c₂ s² + c₃ s³`,
/// `s ∈ [0, 1]`, with `r(0) = −ρ/2` and `r(1) = ρ/2`. The midpoint chart makes the construction
/// symmetric: the reversed keys give the same segments traversed backwards.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CubicSegment {
    pub q_mid: UnitQuaternion<f64>,
    pub c: [Vector3<f64>; 4],
}

/// Orientation, body angular velocity and body angular acceleration (per unit `s`).
pub(crate) struct RotationJet2 {
    pub q: UnitQuaternion<f64>,
    pub w: Vector3<f64>,
    pub wd: Vector3<f64>,
}

impl CubicSegment {
    /// The orientations `q_mid exp(r(s))` at `L` parameters at once, lane by lane, through the
    /// fast exponential of [`crate::kernels`] (one lane is the single evaluation).
    #[inline(always)]
    pub fn value_lanes<const L: usize>(&self, s: &[f64; L]) -> kernels::Quats<L> {
        let [c0, c1, c2, c3] = self.c;
        let mut r = kernels::Vecs { x: [0.0; L], y: [0.0; L], z: [0.0; L] };
        for (l, &t) in s.iter().enumerate() {
            r.x[l] = c0.x + (c1.x + (c2.x + c3.x * t) * t) * t;
            r.y[l] = c0.y + (c1.y + (c2.y + c3.y * t) * t) * t;
            r.z[l] = c0.z + (c1.z + (c2.z + c3.z * t) * t) * t;
        }
        kernels::Quats::splat(&self.q_mid).mul(&kernels::exp_lanes(&r))
    }

    /// [`CubicSegment::value_lanes`] at one parameter with the C library's sine and cosine: the
    /// reference the tests hold the fast path to.
    pub fn value_reference(&self, s: f64) -> UnitQuaternion<f64> {
        let r = self.c[0] + (self.c[1] + (self.c[2] + self.c[3] * s) * s) * s;
        self.q_mid * from_rotvec(&r)
    }

    pub fn jet(&self, s: f64) -> RotationJet2 {
        let [c0, c1, c2, c3] = self.c;
        let r = c0 + (c1 + (c2 + c3 * s) * s) * s;
        let rd = c1 + (c2 * 2.0 + c3 * (3.0 * s)) * s;
        let rdd = c2 * 2.0 + c3 * (6.0 * s);
        let j = right_jacobian(&r);
        RotationJet2 {
            q: self.q_mid * from_rotvec(&r),
            w: j * rd,
            wd: j * rdd + right_jacobian_derivative(&r, &rd) * rd,
        }
    }
}

/// Builds the C² segments through hemisphere-continuous keys `q` with spacings `h`.
///
/// In segment `i`'s midpoint chart, `ṙ(0) = Aᵢ ωᵢ` with `Aᵢ = J_r(−ρᵢ/2)⁻¹` and
/// `ṙ(Δ) = Bᵢ ωᵢ₊₁` with `Bᵢ = J_r(ρᵢ/2)⁻¹`; the angular acceleration at the ends is
/// `J_r(∓ρ/2) r̈ + dJ_r(∓ρ/2)[ṙ] ṙ`. Continuity at each knot is a row of
/// [`crate::hermite::c2_rows`] with `Pᵢ = J_r(ρᵢ/2) Aᵢ`, `Qᵢ = J_r(−ρᵢ/2) Bᵢ`.
pub(crate) fn build(
    q: &[UnitQuaternion<f64>],
    h: &[f64],
    ends: EndCondition,
    stationary: &[bool],
) -> Result<Vec<CubicSegment>, Error> {
    let n = h.len();
    let rho: Vec<Vector3<f64>> = map_indices(n, |i| rotvec(&(q[i].inverse() * q[i + 1])));
    // Aᵢ ω and Bᵢ ω as Jacobian–vector products (no 3×3 blocks stored per segment).
    let start_rate = |i: usize, w: &Vector3<f64>| kernels::right_jacobian_inverse_times(&(-rho[i] * 0.5), w);
    let end_rate = |i: usize, w: &Vector3<f64>| kernels::right_jacobian_inverse_times(&(rho[i] * 0.5), w);
    let mut omega = vec![Vector3::zeros(); n + 1];
    let mut converged = false;
    // The matrix does not change between iterations, only the right-hand side: eliminate once.
    let system = banded::Factored::new(c2_rows(
        &rho,
        h,
        |i| right_jacobian(&(rho[i] * 0.5)) * right_jacobian_inverse(&(-rho[i] * 0.5)),
        |i| right_jacobian(&(-rho[i] * 0.5)) * right_jacobian_inverse(&(rho[i] * 0.5)),
        ends,
        stationary,
    ))
    .ok_or(Error::SingularSystem)?;
    let mut rhs: Vec<Vector3<f64>> = (0..=n).map(|k| system.rhs(k)).collect();
    let mut next = Vec::with_capacity(n + 1);
    let effective = effective_ends(ends, stationary);
    for _ in 0..C2_MAX_ITERATIONS {
        system.solve_into(&rhs, &mut next);
        let change = (0..=n).map(|k| (next[k] - omega[k]).norm() * h[k.min(n - 1)]).fold(0.0, f64::max);
        std::mem::swap(&mut omega, &mut next);
        if !change.is_finite() {
            break;
        }
        if change < C2_ITERATION_TOLERANCE {
            converged = true;
            break;
        }
        // The velocity-dependent terms dJ_r(r)[ṙ] ṙ at the start and the end of every segment.
        let nl_start = |i: usize| right_jacobian_derivative_along(&(-rho[i] * 0.5), &start_rate(i, &omega[i]));
        let nl_end = |i: usize| right_jacobian_derivative_along(&(rho[i] * 0.5), &end_rate(i, &omega[i + 1]));
        fill(&mut rhs, |k| c2_nonlinear_rhs(k, n, system.rhs(k), nl_end, nl_start, effective, stationary));
    }
    if !converged {
        return Err(Error::C2NotConverged);
    }
    Ok(map_indices(n, |i| {
        // Hermite cubic in s: r(0) = −ρ/2, r(1) = ρ/2, r'(0) = Δ Aᵢ ωᵢ, r'(1) = Δ Bᵢ ωᵢ₊₁.
        let m0 = start_rate(i, &omega[i]) * h[i];
        let m1 = end_rate(i, &omega[i + 1]) * h[i];
        let r = rho[i];
        CubicSegment {
            q_mid: q[i] * from_rotvec(&(r * 0.5)),
            c: [-r * 0.5, m0, r * 3.0 - m0 * 2.0 - m1, m0 + m1 - r * 2.0],
        }
    }))
}
