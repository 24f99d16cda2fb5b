//! Unit-quaternion logarithm, exponential and spherical linear interpolation.
//!
//! Implements Eq. 3 of Coburn & Crisco, `slerp(q0, q1; t) = q0 (q0⁻¹ q1)ᵗ` (Shoemake 1985, §3),
//! with the power taken through the logarithm, `qᵗ = exp(t log q)`, and the helpers of Shoemake's
//! tangent construction (`Double`, `Bisect`, Shoemake 1985 §4.2).
//!
//! Angles here are *full* rotation angles: [`rotvec`] returns the rotation vector `φ n` (not the
//! half-angle `θ n` of the true quaternion logarithm, and not nalgebra's `UnitQuaternion::ln`,
//! whose documentation and behaviour disagree, dimforge/nalgebra#1363). Neither function flips
//! the sign of its input, so `rotvec` of a quaternion with `w < 0` has a length in `(π, 2π]`;
//! this is what makes `slerp` follow the arc between the two given quaternions, as Eq. 3 states.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Below this half-angle (rad) the ratio `sin x / x` is evaluated by its Taylor series: at
/// `x < 1e-4` the series `1 − x²/6 + x⁴/120` is exact to f64 rounding (the next term is
/// `x⁶/5040 < 2e-28`), and it avoids the 0/0 of the direct formula.
const SINC_SERIES_BELOW: f64 = 1e-4;

/// `sin x / x`, exact to rounding for all finite `x`, including 0.
pub(crate) fn sinc(x: f64) -> f64 {
    if x.abs() < SINC_SERIES_BELOW {
        let x2 = x * x;
        1.0 - x2 / 6.0 + x2 * x2 / 120.0
    } else {
        x.sin() / x
    }
}

/// The rotation vector `φ n` of a unit quaternion `[cos(φ/2), n sin(φ/2)]`: twice the true
/// quaternion logarithm. No sign flip is applied: `φ = 2 atan2(|v|, w) ∈ [0, 2π]`.
///
/// ```
/// use kinspline::slerp::rotvec;
/// use nalgebra::{UnitQuaternion, Vector3};
/// let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 0.3));
/// assert!((rotvec(&q) - Vector3::new(0.0, 0.0, 0.3)).norm() < 1e-15);
/// ```
pub fn rotvec(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let v = q.imag();
    let s = v.norm();
    let half = s.atan2(q.w);
    // v = n sin(half), so φ n = v · 2 half / sin(half) = v · 2 / sinc(half).
    v * (2.0 / sinc(half))
}

/// The unit quaternion of a rotation vector `φ n`, `[cos(φ/2), n sin(φ/2)]`; inverse of
/// [`rotvec`] for `|φ| < 2π`.
pub fn from_rotvec(r: &Vector3<f64>) -> UnitQuaternion<f64> {
    let half = 0.5 * r.norm();
    let v = r * (0.5 * sinc(half));
    UnitQuaternion::new_unchecked(Quaternion::new(half.cos(), v.x, v.y, v.z))
}

/// Spherical linear interpolation, Eq. 3 of Coburn & Crisco:
/// `(q0 : q1)_t = q0 (q0⁻¹ q1)ᵗ`, for any real `t` (0 gives `q0`, 1 gives `q1`).
///
/// It follows the arc from `q0` to `q1` as given (no shortest-path sign flip, Shoemake 1985
/// §3), so the caller controls the hemisphere; the spline keeps consecutive keys in one
/// hemisphere ([`make_hemisphere_continuous`]). Tiny angles are exact (series in
/// [`from_rotvec`]/[`rotvec`], no 0/0).
///
/// ```
/// use kinspline::slerp::slerp;
/// use nalgebra::{UnitQuaternion, Vector3};
/// let q0 = UnitQuaternion::identity();
/// let q1 = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 1.0));
/// let half = slerp(&q0, &q1, 0.5);
/// assert!((half.angle() - 0.5).abs() < 1e-15);
/// ```
pub fn slerp(q0: &UnitQuaternion<f64>, q1: &UnitQuaternion<f64>, t: f64) -> UnitQuaternion<f64> {
    let rel = q0.inverse() * q1;
    q0 * from_rotvec(&(rotvec(&rel) * t))
}

/// Shoemake's `Double(p, q) = 2 (p·q) q − p`: the reflection of `p` through `q` on S³, equal to
/// `q p̄ q` (Shoemake 1985 §4.2).
pub fn double(p: &UnitQuaternion<f64>, q: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let d = 2.0 * p.coords.dot(&q.coords);
    UnitQuaternion::new_normalize(q.into_inner() * d - p.into_inner())
}

/// Shoemake's `Bisect(p, q) = (p + q)/‖p + q‖`, the midpoint of the arc (Shoemake 1985 §4.2).
/// Returns `None` when `p ≈ −q` (no unique midpoint).
pub fn bisect(p: &UnitQuaternion<f64>, q: &UnitQuaternion<f64>) -> Option<UnitQuaternion<f64>> {
    /// Below this norm of `p + q` the midpoint direction is lost to rounding (`p` and `q` are
    /// within ~1e-12 rad of antipodal).
    const BISECT_MIN_NORM: f64 = 1e-12;
    let s = p.into_inner() + q.into_inner();
    let n = s.norm();
    (n > BISECT_MIN_NORM).then(|| UnitQuaternion::new_unchecked(s / n))
}

/// Makes a quaternion sequence hemisphere-continuous, the visible pre-processing step of the
/// spline: `q_n → −q_n` whenever `q_n · q_{n−1} < 0`, so that consecutive keys are the shorter
/// way apart (both signs describe the same rotation). Returns the number of keys flipped.
///
/// ```
/// use kinspline::slerp::make_hemisphere_continuous;
/// use nalgebra::{UnitQuaternion, Vector3};
/// let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.1, 0.0, 0.0));
/// let mut keys = vec![q, UnitQuaternion::new_unchecked(-q.into_inner())];
/// assert_eq!(make_hemisphere_continuous(&mut keys), 1);
/// assert!(keys[1].coords.dot(&keys[0].coords) > 0.0);
/// ```
pub fn make_hemisphere_continuous(qs: &mut [UnitQuaternion<f64>]) -> usize {
    let mut flipped = 0;
    for i in 1..qs.len() {
        if qs[i].coords.dot(&qs[i - 1].coords) < 0.0 {
            qs[i] = UnitQuaternion::new_unchecked(-qs[i].into_inner());
            flipped += 1;
        }
    }
    flipped
}

/// `q` with the sign that puts it in the hemisphere of `reference` (`q` and `−q` are one
/// rotation; a slerp from `reference` to the result takes the shorter arc, Shoemake 1985, §3).
///
/// ```
/// use kinspline::slerp::{same_hemisphere, slerp};
/// use nalgebra::{UnitQuaternion, Vector3};
/// let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 0.4));
/// let flipped = UnitQuaternion::new_unchecked(-q.into_inner());
/// let half = slerp(&UnitQuaternion::identity(), &same_hemisphere(&flipped, &UnitQuaternion::identity()), 0.5);
/// assert!((half.angle() - 0.2).abs() < 1e-12);
/// ```
pub fn same_hemisphere(q: &UnitQuaternion<f64>, reference: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    if q.coords.dot(&reference.coords) < 0.0 {
        UnitQuaternion::new_unchecked(-q.into_inner())
    } else {
        *q
    }
}

/// The rotation angle (rad, in `[0, π]`) between two orientations, whatever their signs.
pub fn angle_between(p: &UnitQuaternion<f64>, q: &UnitQuaternion<f64>) -> f64 {
    let rel = p.inverse() * q;
    2.0 * rel.imag().norm().atan2(rel.w.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn quat(v: [f64; 3]) -> UnitQuaternion<f64> {
        from_rotvec(&Vector3::from(v))
    }

    #[test]
    fn rotvec_round_trip_including_long_way() {
        for r in [[0.0, 0.0, 0.0], [1e-12, 0.0, 0.0], [0.3, -0.2, 0.1], [0.0, 4.0, 0.0]] {
            let v = Vector3::from(r);
            assert!((rotvec(&from_rotvec(&v)) - v).norm() < 1e-14, "{r:?}");
        }
    }

    #[test]
    fn slerp_tiny_angle_is_finite_and_exact() {
        let q0 = quat([0.2, 0.1, 0.0]);
        let q1 = q0 * quat([1e-13, 0.0, 0.0]);
        let m = slerp(&q0, &q1, 0.5);
        assert!(m.coords.iter().all(|c| c.is_finite()));
        // 5e-14 rad to within the rounding of one quaternion product (~1e-16 absolute).
        assert!((angle_between(&q0, &m) - 5e-14).abs() < 1e-16);
    }

    #[test]
    fn sinc_is_sin_x_over_x_on_both_sides_of_the_series() {
        assert_eq!(sinc(0.0), 1.0);
        // Away from 0, sin x / x is accurate to a couple of roundings, so the series must agree
        // with it to a few on either side of the switch (the series' x² term is 1.7e-11 at
        // x = 1e-5, far above rounding).
        for x in [1e-5f64, -3e-5, 5e-5, 9.99e-5, 1e-4, 1.01e-4, 0.3, -2.0] {
            let want = x.sin() / x;
            assert!((sinc(x) - want).abs() < 4e-16, "{x}: {} vs {want}", sinc(x));
        }
    }

    #[test]
    fn only_a_negative_dot_product_flips_a_key() {
        // The identity, a half turn about x (dot product exactly 0: either sign is as near),
        // then its negative (dot −1 with the half turn): only the last is flipped.
        let half = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(0.0, 1.0, 0.0, 0.0));
        let mut keys = vec![UnitQuaternion::identity(), half, UnitQuaternion::new_unchecked(-half.into_inner())];
        assert_eq!(make_hemisphere_continuous(&mut keys), 1);
        assert_eq!((keys[1].coords, keys[2].coords), (half.coords, half.coords));
    }

    #[test]
    fn double_is_q_pbar_q() {
        let p = quat([0.3, 0.2, -0.1]);
        let q = quat([-0.1, 0.5, 0.2]);
        let d = double(&p, &q);
        let e = q * p.inverse() * q;
        assert!((d.coords - e.coords).norm() < 1e-14);
    }

    proptest! {
        /// Eq. 3: slerp(q0, q1; t) = q0 (q0⁻¹ q1)ᵗ, compared with the sine form
        /// [sin((1−t)Ω) q0 + sin(tΩ) q1] / sin Ω (Shoemake 1985).
        #[test]
        fn slerp_matches_sine_form(a in prop::array::uniform3(-1.5f64..1.5), b in prop::array::uniform3(-1.5f64..1.5), t in 0.0f64..1.0) {
            let q0 = quat(a);
            let q1 = same_hemisphere(&quat(b), &q0);
            let omega = q0.coords.dot(&q1.coords).clamp(-1.0, 1.0).acos();
            prop_assume!(omega > 1e-3);
            let s = (q0.coords * ((1.0 - t) * omega).sin() + q1.coords * (t * omega).sin()) / omega.sin();
            let got = slerp(&q0, &q1, t);
            prop_assert!((got.coords - s).norm() < 1e-12);
            prop_assert!((got.norm() - 1.0).abs() < 1e-12);
        }
    }
}
