//! Power series near zero, shared by the fast kernels ([`crate::kernels`]) and the Jacobians
//! ([`crate::lie`]): Estrin's evaluation of a polynomial, and the Taylor series in `θ²` of the
//! coefficients `a`, `b`, `c` of the exponential-map Jacobians and of the first and second
//! derivatives of `a` and `b` (their closed forms and where each is used: [`crate::lie`]).
//!
//! Sources: the Taylor series of `sin`, `cos` and `x cot x` (Bernoulli numbers): Abramowitz &
//! Stegun, *Handbook of Mathematical Functions*, §4.3; Estrin's scheme: Knuth, *The Art of
//! Computer Programming* vol. 2, §4.6.4.

/// `Σ c[k] zᵏ` by Estrin's scheme (pairs `c₂ₖ + c₂ₖ₊₁ z`, then pairs of pairs with `z²`, …):
/// the same value as Horner's rule to rounding, with a dependency chain of depth `log₂ N`
/// instead of `N`, which is what bounds the speed of the kernels (their inputs depend on each
/// other level by level in Eq. 5).
#[inline(always)]
pub(crate) fn poly<const N: usize>(c: &[f64; N], z: f64) -> f64 {
    let mut a = *c;
    let mut n = N;
    let mut p = z;
    while n > 1 {
        let m = n.div_ceil(2);
        for k in 0..m {
            a[k] = if 2 * k + 1 < n { a[2 * k] + a[2 * k + 1] * p } else { a[2 * k] };
        }
        n = m;
        p *= p;
    }
    a[0]
}

/// Largest `θ²` (rad²) for the polynomial Jacobian coefficients `a` and `b`: `θ ≤ 2`, where the
/// first omitted Taylor terms (`θ²⁴/26!`, `θ²⁴/27!`) are below 1e-17 relative.
pub const JACOBIAN_AB_MAX_ANGLE_SQ: f64 = 4.0;

/// Largest `θ²` for the polynomial coefficient `c` of the inverse Jacobians: `θ ≤ 1`, where the
/// series (radius 2π) has converged to 4e-20 after twelve terms.
pub const JACOBIAN_C_MAX_ANGLE_SQ: f64 = 1.0;

/// `a(θ) = (1 − cos θ)/θ²` in `θ²`: `(−1)ᵏ/(2k+2)!`.
const COEF_A: [f64; 12] = [
    0.5,
    -0.041666666666666664,
    0.001388888888888889,
    -2.48015873015873e-05,
    2.755731922398589e-07,
    -2.08767569878681e-09,
    1.1470745597729725e-11,
    -4.779477332387385e-14,
    1.5619206968586225e-16,
    -4.110317623312165e-19,
    8.896791392450574e-22,
    -1.6117375710961184e-24,
];

/// `b(θ) = (θ − sin θ)/θ³` in `θ²`: `(−1)ᵏ/(2k+3)!`.
const COEF_B: [f64; 12] = [
    0.16666666666666666,
    -0.008333333333333333,
    0.0001984126984126984,
    -2.7557319223985893e-06,
    2.505210838544172e-08,
    -1.6059043836821613e-10,
    7.647163731819816e-13,
    -2.8114572543455206e-15,
    8.22063524662433e-18,
    -1.9572941063391263e-20,
    3.868170170630684e-23,
    -6.446950284384474e-26,
];

/// `c(θ) = (1 − (θ/2) cot(θ/2))/θ²` in `θ²`: `|B₂ₙ|/(2n)!`, n = 1..=12 (Bernoulli numbers).
const COEF_C: [f64; 12] = [
    0.08333333333333333,
    0.001388888888888889,
    3.306878306878307e-05,
    8.267195767195768e-07,
    2.08767569878681e-08,
    5.284190138687493e-10,
    1.3382536530684679e-11,
    3.3896802963225827e-13,
    8.586062056277845e-15,
    2.174868698558062e-16,
    5.5090028283602295e-18,
    1.3954464685812522e-19,
];

/// `a'(θ)/θ` in `θ²`: `2(j+1)(−1)^{j+1}/(2j+4)!`.
const COEF_DA: [f64; 12] = [
    -0.08333333333333333,
    0.005555555555555556,
    -0.00014880952380952382,
    2.204585537918871e-06,
    -2.08767569878681e-08,
    1.376489471727567e-10,
    -6.691268265342339e-13,
    2.499073114973796e-15,
    -7.398571721961897e-18,
    1.7793582784901146e-20,
    -3.54582265641146e-23,
    5.951031031739514e-26,
];

/// `b'(θ)/θ` in `θ²`: `2(j+1)(−1)^{j+1}/(2j+5)!`.
const COEF_DB: [f64; 12] = [
    -0.016666666666666666,
    0.0007936507936507937,
    -1.6534391534391536e-05,
    2.0041686708353376e-07,
    -1.6059043836821615e-09,
    9.17659647818378e-12,
    -3.936040156083729e-14,
    1.3153016394598927e-16,
    -3.523129391410427e-19,
    7.736340341261368e-22,
    -1.4183290625645841e-24,
    2.204085567310931e-27,
];

/// `(a'(θ)/θ)'/θ` in `θ²`: `(−1)ᵐ (2m+4)(2m+2)/(2m+6)!`.
const COEF_DDA: [f64; 12] = [
    0.011111111111111112,
    -0.0005952380952380953,
    1.3227513227513228e-05,
    -1.670140559029448e-07,
    1.376489471727567e-09,
    -8.029521918410807e-12,
    3.498702360963315e-14,
    -1.1837714755139035e-16,
    3.2028449012822063e-19,
    -7.091645312822921e-22,
    1.309226826982693e-24,
    -2.046650883931579e-27,
];

/// `(b'(θ)/θ)'/θ` in `θ²`: `(−1)ᵐ (2m+4)(2m+2)/(2m+7)!`.
const COEF_DDB: [f64; 12] = [
    0.0015873015873015873,
    -6.613756613756614e-05,
    1.2025012025012026e-06,
    -1.2847235069457292e-08,
    9.17659647818378e-11,
    -4.723248187300475e-13,
    1.8414222952438498e-15,
    -5.6370070262566834e-18,
    1.3925412614270462e-20,
    -2.836658125129168e-23,
    4.848988248084048e-26,
    -7.057416841143375e-29,
];

/// `a(θ) = (1 − cos θ)/θ²` from its series at `θ² = t2 ≤` [`JACOBIAN_AB_MAX_ANGLE_SQ`].
#[inline(always)]
pub(crate) fn series_a(t2: f64) -> f64 {
    poly(&COEF_A, t2)
}

/// `b(θ) = (θ − sin θ)/θ³` from its series, as [`series_a`].
#[inline(always)]
pub(crate) fn series_b(t2: f64) -> f64 {
    poly(&COEF_B, t2)
}

/// `a'(θ)/θ` from its series, as [`series_a`].
#[inline(always)]
pub(crate) fn series_da(t2: f64) -> f64 {
    poly(&COEF_DA, t2)
}

/// `b'(θ)/θ` from its series, as [`series_a`].
#[inline(always)]
pub(crate) fn series_db(t2: f64) -> f64 {
    poly(&COEF_DB, t2)
}

/// `(a'(θ)/θ)'/θ` from its series, as [`series_a`].
#[inline(always)]
pub(crate) fn series_dda(t2: f64) -> f64 {
    poly(&COEF_DDA, t2)
}

/// `(b'(θ)/θ)'/θ` from its series, as [`series_a`].
#[inline(always)]
pub(crate) fn series_ddb(t2: f64) -> f64 {
    poly(&COEF_DDB, t2)
}

/// `c(θ)` from its series at `θ² = t2 ≤` [`JACOBIAN_C_MAX_ANGLE_SQ`].
#[inline(always)]
pub(crate) fn series_c(t2: f64) -> f64 {
    poly(&COEF_C, t2)
}
