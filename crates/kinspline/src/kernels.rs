//! Fast kernels for the unit-quaternion exponential and logarithm: the same functions as
//! [`crate::slerp::from_rotvec`] and [`crate::slerp::rotvec`], evaluated with polynomials,
//! square roots and divisions instead of calls to the sine, cosine and arctangent of the
//! C library. They serve the hot loops (the de Casteljau evaluation of Eq. 5 and its jets); the
//! libm forms remain the reference the tests compare them with, to 1e-15.
//!
//! * Exponential: `exp(φ n) = [cos(φ/2), n sin(φ/2)]` needs `cos x` and `sin x / x` at the
//!   half-angle `x`; both are even, so their Taylor series are polynomials in `x² = |r|²/4` and
//!   no square root is needed.
//! * Logarithm: the half-angle of `[w, v]` is `θ = atan2(|v|, w)`. For small rotations it is
//!   `asin |v|`, whose series in `|v|²` needs neither root nor division. Otherwise three
//!   half-angle reductions,
//!   `tan(θ/2) = |v|/(1 + w)`, `tan(α/2) = tan α / (1 + √(1 + tan² α))` (twice), bring it to
//!   `tan(θ/8) ≤ tan(π/16) ≈ 0.199` for `w ≥ 0`, where the series of `atan y / y` in `y²`
//!   converges fast; the whole factor `φ/|v|` then comes out as a product of well-conditioned
//!   terms, with no cancellation at small angles and no 0/0 at zero.
//!
//! * Jacobians: the coefficients `a`, `b`, `c` of [`crate::lie`] and the derivatives of `a`, `b`
//!   are even too: series in `θ²` (kept in one private module, `series`, that this module and
//!   [`crate::lie`] share), applied to a vector as cross products (no 3×3 matrix).
//!
//! Outside the polynomials' domains (half-angles beyond [`EXP_MAX_HALF_ANGLE_SQ`], quaternions
//! with `w < 0`, i.e. rotations by more than π, which the spline's hemisphere-continuous keys
//! rarely produce; Jacobian angles beyond [`JACOBIAN_AB_MAX_ANGLE_SQ`] or
//! [`JACOBIAN_C_MAX_ANGLE_SQ`]) the kernels fall back to the libm forms.
//!
//! The kernels are written for `L` lanes at once (`Quats`, `Vecs`: one array per
//! component), each lane with exactly the arithmetic of the one-lane case, so that a batch of
//! queries gives the bits of single evaluations while the processor overlaps, and the compiler
//! vectorises, the lanes' independent dependency chains.
//!
//! Sources: the Taylor series of `sin`, `cos` and `x cot x` (Bernoulli numbers) and of `arcsin`
//! and `arctan`: Abramowitz & Stegun, *Handbook of Mathematical Functions*, §4.3 and §4.4;
//! Estrin's scheme: Knuth, *The Art of Computer Programming* vol. 2, §4.6.4.

// Lane loops index several arrays by the lane; that is the shape the vectoriser wants.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use crate::lie::{coef_a, coef_b, coef_c};
use crate::series::{poly, series_a, series_b, series_c};
pub use crate::series::{JACOBIAN_AB_MAX_ANGLE_SQ, JACOBIAN_C_MAX_ANGLE_SQ};
use crate::slerp::{from_rotvec, sinc};

/// Largest squared half-angle (rad²) given to the exponential's polynomials: half-angles up to
/// 1.64 rad, beyond the π/2 of a half turn. There the first omitted Taylor terms,
/// `x²⁴/24!` and `x²⁴/25!`, are below 3e-19, far under the rounding of the result.
pub const EXP_MAX_HALF_ANGLE_SQ: f64 = 2.7;

/// Taylor coefficients of `cos x` in `x²`: `(−1)ᵏ/(2k)!`, k = 0..=11.
const COS: [f64; 12] = [
    1.0,
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
    -1.0 / 6_402_373_705_728_000.0,
    1.0 / 2_432_902_008_176_640_000.0,
    -1.0 / 1_124_000_727_777_607_680_000.0,
];

/// Taylor coefficients of `sin x / x` in `x²`: `(−1)ᵏ/(2k+1)!`, k = 0..=11.
const SINC: [f64; 12] = [
    1.0,
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5_040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
    -1.0 / 121_645_100_408_832_000.0,
    1.0 / 51_090_942_171_709_440_000.0,
    -1.0 / 25_852_016_738_884_976_640_000.0,
];

/// Below this `|v|²` (rotations by less than 23°) the logarithm takes the half-angle as
/// `asin |v|` from its series in `|v|²` (no square root, no division); the first omitted term,
/// at `|v|² = 0.04`, is 1e-19.
pub const LOG_SERIES_MAX_SIN_SQ: f64 = 0.04;

/// Coefficients of `asin x / x` in `x²`: `(2k)! / (4ᵏ (k!)² (2k+1))`, k = 0..=11.
const ASIN: [f64; 12] = [
    1.0,
    1.0 / 6.0,
    3.0 / 40.0,
    5.0 / 112.0,
    35.0 / 1152.0,
    63.0 / 2816.0,
    231.0 / 13312.0,
    143.0 / 10240.0,
    6435.0 / 557_056.0,
    12155.0 / 1_245_184.0,
    46189.0 / 5_505_024.0,
    88179.0 / 12_058_624.0,
];

/// Coefficients of `atan y / y` in `z = y²`: `(−1)ᵏ/(2k+1)`, k = 0..=12. At `z ≤ tan²(π/16)
/// ≈ 0.0396` the first omitted term is below 2e-19.
const ATAN: [f64; 13] = [
    1.0,
    -1.0 / 3.0,
    1.0 / 5.0,
    -1.0 / 7.0,
    1.0 / 9.0,
    -1.0 / 11.0,
    1.0 / 13.0,
    -1.0 / 15.0,
    1.0 / 17.0,
    -1.0 / 19.0,
    1.0 / 21.0,
    -1.0 / 23.0,
    1.0 / 25.0,
];

/// `L` unit quaternions, component by component (structure of arrays), so that each kernel
/// below runs as `L` independent chains the processor overlaps and the compiler can vectorise.
/// Every lane is computed with exactly the arithmetic of the one-lane case, so a batch gives the
/// same bits as `L` single evaluations.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Quats<const L: usize> {
    pub w: [f64; L],
    pub x: [f64; L],
    pub y: [f64; L],
    pub z: [f64; L],
}

/// `L` vectors of ℝ³, component by component.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Vecs<const L: usize> {
    pub x: [f64; L],
    pub y: [f64; L],
    pub z: [f64; L],
}

impl<const L: usize> Quats<L> {
    #[inline(always)]
    pub fn splat(q: &UnitQuaternion<f64>) -> Self {
        Quats { w: [q.w; L], x: [q.i; L], y: [q.j; L], z: [q.k; L] }
    }

    #[inline(always)]
    pub fn lane(&self, l: usize) -> UnitQuaternion<f64> {
        UnitQuaternion::new_unchecked(Quaternion::new(self.w[l], self.x[l], self.y[l], self.z[l]))
    }

    #[inline(always)]
    fn set_lane(&mut self, l: usize, q: &UnitQuaternion<f64>) {
        (self.w[l], self.x[l], self.y[l], self.z[l]) = (q.w, q.i, q.j, q.k);
    }

    /// The Hamilton product `self · b`, lane by lane.
    #[inline(always)]
    pub fn mul(&self, b: &Self) -> Self {
        let a = self;
        let mut r = Quats { w: [0.0; L], x: [0.0; L], y: [0.0; L], z: [0.0; L] };
        for l in 0..L {
            r.w[l] = a.w[l] * b.w[l] - a.x[l] * b.x[l] - a.y[l] * b.y[l] - a.z[l] * b.z[l];
            r.x[l] = a.w[l] * b.x[l] + a.x[l] * b.w[l] + a.y[l] * b.z[l] - a.z[l] * b.y[l];
            r.y[l] = a.w[l] * b.y[l] - a.x[l] * b.z[l] + a.y[l] * b.w[l] + a.z[l] * b.x[l];
            r.z[l] = a.w[l] * b.z[l] + a.x[l] * b.y[l] - a.y[l] * b.x[l] + a.z[l] * b.w[l];
        }
        r
    }

    /// `self⁻¹ · b` for unit quaternions (the conjugate times `b`), lane by lane.
    #[inline(always)]
    pub fn inv_mul(&self, b: &Self) -> Self {
        let a = self;
        let mut r = Quats { w: [0.0; L], x: [0.0; L], y: [0.0; L], z: [0.0; L] };
        for l in 0..L {
            r.w[l] = a.w[l] * b.w[l] + a.x[l] * b.x[l] + a.y[l] * b.y[l] + a.z[l] * b.z[l];
            r.x[l] = a.w[l] * b.x[l] - a.x[l] * b.w[l] - a.y[l] * b.z[l] + a.z[l] * b.y[l];
            r.y[l] = a.w[l] * b.y[l] + a.x[l] * b.z[l] - a.y[l] * b.w[l] - a.z[l] * b.x[l];
            r.z[l] = a.w[l] * b.z[l] - a.x[l] * b.y[l] + a.y[l] * b.x[l] - a.z[l] * b.w[l];
        }
        r
    }
}

impl<const L: usize> Vecs<L> {
    /// `v · t[l]` in lane `l`.
    #[inline(always)]
    pub fn scaled(v: &Vector3<f64>, t: &[f64; L]) -> Self {
        let mut r = Vecs { x: [0.0; L], y: [0.0; L], z: [0.0; L] };
        for l in 0..L {
            (r.x[l], r.y[l], r.z[l]) = (v.x * t[l], v.y * t[l], v.z * t[l]);
        }
        r
    }

    #[inline(always)]
    pub fn lane(&self, l: usize) -> Vector3<f64> {
        Vector3::new(self.x[l], self.y[l], self.z[l])
    }

    #[inline(always)]
    pub fn splat(v: &Vector3<f64>) -> Self {
        Vecs { x: [v.x; L], y: [v.y; L], z: [v.z; L] }
    }

    /// Lane-wise `self + b · k`.
    #[inline(always)]
    pub fn add_scaled(&self, b: &Self, k: &[f64; L]) -> Self {
        let mut r = *self;
        for l in 0..L {
            (r.x[l], r.y[l], r.z[l]) = (r.x[l] + b.x[l] * k[l], r.y[l] + b.y[l] * k[l], r.z[l] + b.z[l] * k[l]);
        }
        r
    }

    /// Lane-wise `self · k`.
    #[inline(always)]
    pub fn times(&self, k: &[f64; L]) -> Self {
        let mut r = *self;
        for l in 0..L {
            (r.x[l], r.y[l], r.z[l]) = (r.x[l] * k[l], r.y[l] * k[l], r.z[l] * k[l]);
        }
        r
    }

    #[inline(always)]
    pub fn cross(&self, b: &Self) -> Self {
        let a = self;
        let mut r = *self;
        for l in 0..L {
            r.x[l] = a.y[l] * b.z[l] - a.z[l] * b.y[l];
            r.y[l] = a.z[l] * b.x[l] - a.x[l] * b.z[l];
            r.z[l] = a.x[l] * b.y[l] - a.y[l] * b.x[l];
        }
        r
    }

    #[inline(always)]
    pub fn norm_squared(&self) -> [f64; L] {
        let mut r = [0.0; L];
        for l in 0..L {
            r[l] = self.x[l] * self.x[l] + self.y[l] * self.y[l] + self.z[l] * self.z[l];
        }
        r
    }

    /// Lane-wise `self + b · k + c · m` (the shape of the Jacobian products).
    #[inline(always)]
    fn combine(&self, b: &Self, k: &[f64; L], c: &Self, m: &[f64; L]) -> Self {
        let mut r = *self;
        for l in 0..L {
            r.x[l] = self.x[l] + b.x[l] * k[l] + c.x[l] * m[l];
            r.y[l] = self.y[l] + b.y[l] * k[l] + c.y[l] * m[l];
            r.z[l] = self.z[l] + b.z[l] * k[l] + c.z[l] * m[l];
        }
        r
    }
}

/// `q⁻¹ v q`, the rotation of `v` by the inverse of each unit quaternion:
/// `v − 2w (u × v) + 2 u × (u × v)` with `q = [w, u]`.
#[inline(always)]
pub(crate) fn rotate_inv_lanes<const L: usize>(q: &Quats<L>, v: &Vecs<L>) -> Vecs<L> {
    let u = Vecs { x: q.x, y: q.y, z: q.z };
    let uv = u.cross(v);
    let uuv = u.cross(&uv);
    let mut m2w = [0.0; L];
    for l in 0..L {
        m2w[l] = -2.0 * q.w[l];
    }
    v.combine(&uv, &m2w, &uuv, &[2.0; L])
}

/// The unit quaternions of rotation vectors `r = φ n`, `[cos(φ/2), n sin(φ/2)]`, lane by lane:
/// equal to [`from_rotvec`] to rounding.
#[inline(always)]
pub(crate) fn exp_lanes<const L: usize>(r: &Vecs<L>) -> Quats<L> {
    let mut x2 = [0.0; L];
    for l in 0..L {
        x2[l] = 0.25 * (r.x[l] * r.x[l] + r.y[l] * r.y[l] + r.z[l] * r.z[l]);
    }
    let mut q = Quats { w: [0.0; L], x: [0.0; L], y: [0.0; L], z: [0.0; L] };
    let fast = |q: &mut Quats<L>, l: usize| {
        let c = poly(&COS, x2[l]);
        let k = 0.5 * poly(&SINC, x2[l]);
        (q.w[l], q.x[l], q.y[l], q.z[l]) = (c, k * r.x[l], k * r.y[l], k * r.z[l]);
    };
    if x2.iter().all(|&v| v <= EXP_MAX_HALF_ANGLE_SQ) {
        for l in 0..L {
            fast(&mut q, l);
        }
    } else {
        for l in 0..L {
            if x2[l] <= EXP_MAX_HALF_ANGLE_SQ {
                fast(&mut q, l);
            } else {
                q.set_lane(l, &from_rotvec(&r.lane(l)));
            }
        }
    }
    q
}

/// The rotation vectors `φ n` of unit quaternions (full angle, no sign flip), lane by lane:
/// equal to [`crate::slerp::rotvec`] to rounding.
#[inline(always)]
pub(crate) fn log_lanes<const L: usize>(q: &Quats<L>) -> Vecs<L> {
    let mut s2 = [0.0; L];
    for l in 0..L {
        s2[l] = q.x[l] * q.x[l] + q.y[l] * q.y[l] + q.z[l] * q.z[l];
    }
    // The factor φ/|v| per lane.
    let mut f = [0.0; L];
    let series = |l: usize| q.w[l] >= 0.0 && s2[l] <= LOG_SERIES_MAX_SIN_SQ;
    if (0..L).all(series) {
        for l in 0..L {
            // θ = asin |v| (w ≥ 0), φ/|v| = 2 asin(|v|)/|v|.
            f[l] = 2.0 * poly(&ASIN, s2[l]);
        }
    } else {
        for l in 0..L {
            let w = q.w[l];
            f[l] = if w < 0.0 {
                // A rotation by more than π (the long way round): libm, as `rotvec`.
                2.0 / sinc(s2[l].sqrt().atan2(w))
            } else if s2[l] <= LOG_SERIES_MAX_SIN_SQ {
                2.0 * poly(&ASIN, s2[l])
            } else {
                reduced_log_factor(w, s2[l])
            };
        }
    }
    let mut v = Vecs { x: [0.0; L], y: [0.0; L], z: [0.0; L] };
    for l in 0..L {
        (v.x[l], v.y[l], v.z[l]) = (q.x[l] * f[l], q.y[l] * f[l], q.z[l] * f[l]);
    }
    v
}

/// The factor `φ/|v|` of the logarithm of `[w, v]` for `w ≥ 0` and `|v|² = s2`, by three
/// half-angle reductions (module doc).
#[inline(always)]
fn reduced_log_factor(w: f64, s2: f64) -> f64 {
    // tan²(θ/2) with θ = atan2(|v|, w) ∈ [0, π/2]; then two more halvings of the angle.
    let d = 1.0 + w;
    let t1 = s2 / (d * d);
    let e1 = 1.0 + (1.0 + t1).sqrt();
    let t2 = t1 / (e1 * e1);
    let e2 = 1.0 + (1.0 + t2).sqrt();
    // tan(θ/8) = |v| / (d e1 e2); φ = 2θ = 16 tan(θ/8) · atan(y)/y at y = tan(θ/8).
    let inv = 1.0 / (d * e1 * e2);
    let z = s2 * inv * inv;
    16.0 * inv * poly(&ATAN, z)
}

/// Slerp, Eq. 3 (`a (a⁻¹ b)ᵗ`), lane by lane through the fast kernels.
#[inline(always)]
pub(crate) fn slerp_lanes<const L: usize>(a: &Quats<L>, b: &Quats<L>, t: &[f64; L]) -> Quats<L> {
    let mut l = log_lanes(&a.inv_mul(b));
    for k in 0..L {
        (l.x[k], l.y[k], l.z[k]) = (l.x[k] * t[k], l.y[k] * t[k], l.z[k] * t[k]);
    }
    a.mul(&exp_lanes(&l))
}

/// The unit quaternion of a rotation vector `r = φ n`, `[cos(φ/2), n sin(φ/2)]`: equal to
/// [`from_rotvec`] to rounding.
#[inline(always)]
pub fn exp(r: &Vector3<f64>) -> UnitQuaternion<f64> {
    exp_lanes(&Vecs { x: [r.x], y: [r.y], z: [r.z] }).lane(0)
}

/// The rotation vector `φ n` of a unit quaternion (full angle, no sign flip): equal to
/// [`crate::slerp::rotvec`] to rounding.
#[inline(always)]
pub fn log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    log_lanes(&Quats::<1>::splat(q)).lane(0)
}

/// Slerp, Eq. 3 (`q0 (q0⁻¹ q1)ᵗ`), through the fast kernels: equal to [`crate::slerp::slerp`]
/// to rounding.
#[inline(always)]
pub fn slerp(q0: &UnitQuaternion<f64>, q1: &UnitQuaternion<f64>, t: f64) -> UnitQuaternion<f64> {
    slerp_lanes(&Quats::<1>::splat(q0), &Quats::<1>::splat(q1), &[t]).lane(0)
}

/// `J_r(φ) x = x − a(θ) φ×x + b(θ) φ×(φ×x)`, the right Jacobian of the rotation-vector
/// exponential applied to `x` (see [`crate::lie`]; Barfoot 2017, §7.1.3), lane by lane, without
/// forming the matrix; the coefficients come from their series below
/// [`JACOBIAN_AB_MAX_ANGLE_SQ`] (no square root or trigonometric call), from [`crate::lie`]
/// above it.
#[inline(always)]
pub(crate) fn right_jacobian_times_lanes<const L: usize>(phi: &Vecs<L>, x: &Vecs<L>) -> Vecs<L> {
    let t2 = phi.norm_squared();
    let (mut a, mut b) = ([0.0; L], [0.0; L]);
    for l in 0..L {
        if t2[l] <= JACOBIAN_AB_MAX_ANGLE_SQ {
            (a[l], b[l]) = (-series_a(t2[l]), series_b(t2[l]));
        } else {
            let t = t2[l].sqrt();
            (a[l], b[l]) = (-coef_a(t), coef_b(t));
        }
    }
    let px = phi.cross(x);
    x.combine(&px, &a, &phi.cross(&px), &b)
}

/// `J_r⁻¹(φ) x = x + ½ φ×x + c(θ) φ×(φ×x)`, the inverse right Jacobian applied to `x`, as
/// [`right_jacobian_times_lanes`] (series below [`JACOBIAN_C_MAX_ANGLE_SQ`]).
#[inline(always)]
pub(crate) fn right_jacobian_inverse_times_lanes<const L: usize>(phi: &Vecs<L>, x: &Vecs<L>) -> Vecs<L> {
    let t2 = phi.norm_squared();
    let mut c = [0.0; L];
    for l in 0..L {
        c[l] = if t2[l] <= JACOBIAN_C_MAX_ANGLE_SQ { series_c(t2[l]) } else { coef_c(t2[l].sqrt()) };
    }
    let px = phi.cross(x);
    x.combine(&px, &[0.5; L], &phi.cross(&px), &c)
}

/// [`right_jacobian_inverse_times_lanes`] for one vector.
#[inline]
pub(crate) fn right_jacobian_inverse_times(phi: &Vector3<f64>, x: &Vector3<f64>) -> Vector3<f64> {
    right_jacobian_inverse_times_lanes(&Vecs::<1>::splat(phi), &Vecs::splat(x)).lane(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slerp::rotvec;
    use proptest::prelude::*;

    /// The kernels against the libm forms: rounding-level agreement is a few 1e-16.
    const AGREEMENT: f64 = 1e-15;

    #[test]
    fn exact_at_zero_and_across_the_domain_boundaries() {
        assert_eq!(exp(&Vector3::zeros()), UnitQuaternion::identity());
        assert_eq!(log(&UnitQuaternion::identity()), Vector3::zeros());
        for angle in
            [1e-300, 1e-12, 1e-6, 0.3, 0.4027, 0.4028, 1.0, 3.0, std::f64::consts::PI - 1e-9, 3.2, 3.28, 3.3, 4.0, 6.0]
        {
            for axis in [Vector3::x(), Vector3::new(0.3, -0.5, 0.8).normalize()] {
                let r = axis * angle;
                let a = exp(&r);
                let b = from_rotvec(&r);
                assert!((a.coords - b.coords).norm() < AGREEMENT, "exp at {angle}");
                let l = log(&b);
                assert!((l - rotvec(&b)).norm() < AGREEMENT * angle, "log at {angle}");
            }
        }
    }

    #[test]
    fn jacobian_products_agree_with_the_matrices() {
        use crate::lie::{right_jacobian, right_jacobian_inverse};
        let x = Vector3::new(0.3, -1.2, 0.7);
        for angle in [0.0, 1e-8, 0.2, 0.999, 1.001, 1.9, 2.1, 3.0] {
            let phi = Vector3::new(-0.4, 0.8, 0.45).normalize() * angle;
            let lanes = |v: &Vector3<f64>| Vecs::<1>::splat(v);
            let a = right_jacobian_times_lanes(&lanes(&phi), &lanes(&x)).lane(0);
            let b = right_jacobian(&phi) * x;
            assert!((a - b).norm() < 1e-15 * x.norm() * 4.0, "J_r at {angle}: {}", (a - b).norm());
            let a = right_jacobian_inverse_times_lanes(&lanes(&phi), &lanes(&x)).lane(0);
            let b = right_jacobian_inverse(&phi) * x;
            assert!((a - b).norm() < 1e-15 * x.norm() * 4.0, "J_r⁻¹ at {angle}: {}", (a - b).norm());
        }
    }

    proptest! {
        #[test]
        fn kernels_agree_with_libm(r in prop::array::uniform3(-4.0f64..4.0), t in -0.5f64..1.5) {
            let r = Vector3::from(r);
            let q = from_rotvec(&r);
            prop_assert!((exp(&r).coords - q.coords).norm() < AGREEMENT);
            prop_assert!((log(&q) - rotvec(&q)).norm() < AGREEMENT * r.norm().max(1.0));
            let p = from_rotvec(&(r * 0.3 + Vector3::new(0.2, 0.0, -0.1)));
            let a = slerp(&p, &q, t);
            let b = crate::slerp::slerp(&p, &q, t);
            prop_assert!((a.coords - b.coords).norm() < 4.0 * AGREEMENT);
        }
    }
}
