//! The screw path with rounded corners: piecewise screw linear interpolation (ScLERP, the
//! constant screw motion between consecutive poses) with the corner at every interior key
//! rounded as [`crate::rounded`] rounds the slerp, here on SE(3). It is the body origin's path
//! of [`TranslationMode::ScrewPath`](crate::TranslationMode::ScrewPath) with
//! [`TangentRule::Rounded`](crate::TangentRule::Rounded) tangents, and with
//! [`TangentRule::Chord`](crate::TangentRule::Chord) (no corners) of plain ScLERP.
//!
//! Around key `k`, for `−δ⁻ ≤ τ ≤ δ⁺` (`τ = t − tₖ`), the pose is `Xₖ exp(r(τ))` with the
//! corner offset `r(τ)` of [`crate::rounded`] built from the body-frame twists per unit time
//! `ξ = log(Xᵢ⁻¹ Xᵢ₊₁)/hᵢ` (`log`, `exp` of SE(3), [`crate::lie::se3_log`]) of the segments
//! before and after the key. Outside the corners `r = τ ξ`, the one-parameter screw motion
//! through both keys of the segment: the body turns about, and slides along, the finite helical
//! axis of the two poses (the axis of the paper's helical decomposition, Eq. 1 and 2, taken
//! between consecutive poses), so a body turning about a remote joint moves its origin on the
//! arc, where straight-line interpolation of the origin cuts the chord. The rotation part of
//! `Xₖ exp(r)` is `qₖ exp(r_φ)`, which is the rounded slerp's exactly.
//!
//! The origin is `xₖ + Rₖ J_l(r_φ) r_ρ` (`r = (r_φ, r_ρ)`: the translation of the SE(3)
//! exponential, Barfoot 2017, §7.1), and its derivatives follow from those of `r` with
//! [`crate::lie::left_jacobian_derivative`] and
//! [`crate::lie::left_jacobian_second_derivative_along`]. The construction uses only products
//! of the keys with each other, so it is invariant to the global frame; the twists change by the
//! adjoint of a change of body frame, which `r` is linear in, so the curve of any body point is
//! the same whichever point is the origin (linear interpolation of the origin lacks that); and
//! `S(x) + S(1 − x) = 1` makes it the same curve when the keys are given in reverse order.

use nalgebra::{Isometry3, Vector3, Vector6};

use crate::lie::{left_jacobian, left_jacobian_derivative, left_jacobian_second_derivative_along, se3_log};
use crate::rounded::{corner, corner_extents, place, rates_around, Extent, Place};

/// The body origin's path of a screw motion with rounded corners (or none).
#[derive(Clone, Debug)]
pub(crate) struct RoundedScrew {
    keys: Vec<Isometry3<f64>>,
    /// Per segment: the body-frame twist per unit time `log(Xᵢ⁻¹ Xᵢ₊₁)/hᵢ`, `(φ, ρ)`.
    rates: Vec<Vector6<f64>>,
    h: Vec<f64>,
    extents: Vec<Extent>,
}

/// The offset `r` from a key and its first two derivatives in `τ`.
type Offset = (Vector6<f64>, Vector6<f64>, Vector6<f64>);

impl RoundedScrew {
    /// The path through `keys` with spacing `h`; `rounded`: corners at the interior keys (else
    /// piecewise ScLERP, C⁰); `closed`: the last key is the first again; `stationary` marks the
    /// segments whose two poses are the same (no motion: the corner lies on the moving side).
    pub fn new(keys: &[Isometry3<f64>], h: &[f64], rounded: bool, closed: bool, stationary: &[bool]) -> Self {
        let rates = (0..h.len())
            .map(|i| if stationary[i] { Vector6::zeros() } else { se3_log(&(keys[i].inverse() * keys[i + 1])) / h[i] })
            .collect();
        let extents = if rounded { corner_extents(h, closed, stationary) } else { vec![(0.0, 0.0); h.len() + 1] };
        RoundedScrew { keys: keys.to_vec(), rates, h: h.to_vec(), extents }
    }

    /// The key that `s` of segment `i` is measured from, and the offset from it with its
    /// derivatives in `τ`: on the chord `τ ξᵢ` from the nearer key, in a corner
    /// [`corner`]'s.
    #[inline(always)]
    fn offset(&self, i: usize, s: f64) -> (usize, Offset) {
        let zero = Vector6::zeros();
        match place(s, self.h[i], self.extents[i].1, self.extents[i + 1].0) {
            Place::Chord { from_end, tau } => (i + usize::from(from_end), (self.rates[i] * tau, self.rates[i], zero)),
            Place::Start(tau) => {
                let (w_in, w_out) = rates_around(&self.rates, i);
                (i, corner(tau, self.extents[i], &w_in, &w_out))
            }
            Place::End(tau) => {
                let (w_in, w_out) = rates_around(&self.rates, i + 1);
                (i + 1, corner(tau, self.extents[i + 1], &w_in, &w_out))
            }
        }
    }

    /// The body origin on segment `i` at `s`: `xₖ + Rₖ J_l(r_φ) r_ρ`.
    #[inline(always)]
    pub fn value(&self, i: usize, s: f64) -> Vector3<f64> {
        let (k, (r, _, _)) = self.offset(i, s);
        let (phi, rho) = split(&r);
        let x = &self.keys[k];
        x.translation.vector + x.rotation * (left_jacobian(&phi) * rho)
    }

    /// The body origin and its first two derivatives per unit `s` on segment `i`: with
    /// `d(τ) = J_l(φ(τ)) ρ(τ)`, `d' = dJ_l[φ'] ρ + J_l ρ'` and
    /// `d'' = d²J_l[φ', φ'] ρ + dJ_l[φ''] ρ + 2 dJ_l[φ'] ρ' + J_l ρ''`, rotated by `Rₖ` and scaled
    /// by `h` per derivative (`τ = s h` up to a constant).
    pub fn jet2(&self, i: usize, s: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let h = self.h[i];
        let (k, (r, r1, r2)) = self.offset(i, s);
        let ((phi, rho), (phi1, rho1), (phi2, rho2)) = (split(&r), split(&r1), split(&r2));
        let j = left_jacobian(&phi);
        let dj = left_jacobian_derivative(&phi, &phi1);
        let d = j * rho;
        let d1 = dj * rho + j * rho1;
        let d2 = left_jacobian_second_derivative_along(&phi, &phi1, &rho)
            + left_jacobian_derivative(&phi, &phi2) * rho
            + dj * rho1 * 2.0
            + j * rho2;
        let x = &self.keys[k];
        (x.translation.vector + x.rotation * d, x.rotation * d1 * h, x.rotation * d2 * (h * h))
    }
}

/// The rotation and translation parts `(φ, ρ)` of a twist.
#[inline(always)]
fn split(v: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (v.fixed_rows::<3>(0).into_owned(), v.fixed_rows::<3>(3).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    fn keys() -> (Vec<Isometry3<f64>>, Vec<f64>) {
        let p = [
            ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
            ((0.5, 0.1, -0.2), (10.0, 2.0, -1.0)),
            ((0.6, 0.9, 0.1), (12.0, 9.0, 3.0)),
            ((-0.3, 1.0, 0.4), (4.0, 11.0, 8.0)),
        ]
        .map(|((a, b, c), (x, y, z))| {
            Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(a, b, c))
        });
        (p.to_vec(), vec![1.0, 0.4, 2.0])
    }

    #[test]
    fn off_the_corners_it_is_the_screw_motion_between_the_keys() {
        let (x, h) = keys();
        for rounded in [true, false] {
            let c = RoundedScrew::new(&x, &h, rounded, false, &[false; 3]);
            for i in 0..3 {
                assert!((c.value(i, 0.0) - x[i].translation.vector).norm() < 1e-12);
                assert!((c.value(i, 1.0) - x[i + 1].translation.vector).norm() < 1e-12);
                for s in [0.3, 0.5, 0.7] {
                    let want = crate::bezier::sclerp(&x[i], &x[i + 1], s).translation.vector;
                    assert!((c.value(i, s) - want).norm() < 1e-12, "{i} {s}");
                }
            }
        }
    }

    #[test]
    fn a_body_turning_about_a_remote_axis_keeps_its_origin_on_the_circle() {
        // The origin 5 units from an axis through (0, 0, 0) along z, turned 30° per key: a
        // straight line between the keys cuts the circle, the screw path stays on it (off the
        // corners, and near them within the corners' rounding).
        let x: Vec<Isometry3<f64>> = (0..5)
            .map(|k| {
                let q = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_6 * k as f64);
                Isometry3::from_parts(Translation3::from(q * Vector3::new(5.0, 0.0, 0.0)), q)
            })
            .collect();
        let c = RoundedScrew::new(&x, &[1.0; 4], true, false, &[false; 4]);
        for i in 0..4 {
            for s in [0.2, 0.5, 0.8] {
                assert!((c.value(i, s).norm() - 5.0).abs() < 1e-9, "{i} {s}: {}", c.value(i, s).norm());
            }
        }
    }

    #[test]
    fn the_path_is_c1_and_its_derivatives_are_those_of_its_value() {
        let (x, h) = keys();
        let c = RoundedScrew::new(&x, &h, true, false, &[false; 3]);
        for k in 1..3 {
            let (_, v0, _) = c.jet2(k - 1, 1.0);
            let (_, v1, _) = c.jet2(k, 0.0);
            assert!((v0 / h[k - 1] - v1 / h[k]).norm() < 1e-10, "{k}: {v0} vs {v1}");
        }
        let e = 1e-5;
        for i in 0..3 {
            for s in [0.01, 0.05, 0.1, 0.12, 0.5, 0.8, 0.93, 0.99] {
                let (p, v, a) = c.jet2(i, s);
                assert!((p - c.value(i, s)).norm() < 1e-12);
                let (pp, vp, _) = c.jet2(i, s + e);
                let (pm, vm, _) = c.jet2(i, s - e);
                assert!(((pp - pm) / (2.0 * e) - v).norm() < 1e-6 * (1.0 + v.norm()), "{i} {s}");
                assert!(((vp - vm) / (2.0 * e) - a).norm() < 1e-5 * (1.0 + a.norm()), "{i} {s}");
            }
        }
    }

    #[test]
    fn the_path_is_frame_invariant_and_direction_independent() {
        let (x, h) = keys();
        let g =
            Isometry3::from_parts(Translation3::new(3.0, -7.0, 2.0), UnitQuaternion::from_euler_angles(0.3, -1.2, 2.0));
        let b =
            Isometry3::from_parts(Translation3::new(-1.0, 4.0, 0.5), UnitQuaternion::from_euler_angles(-0.7, 0.4, 0.2));
        let moved: Vec<_> = x.iter().map(|p| g * p * b).collect();
        let (rev_x, rev_h): (Vec<_>, Vec<_>) = (x.iter().rev().copied().collect(), h.iter().rev().copied().collect());
        let c = RoundedScrew::new(&x, &h, true, false, &[false; 3]);
        let m = RoundedScrew::new(&moved, &h, true, false, &[false; 3]);
        let r = RoundedScrew::new(&rev_x, &rev_h, true, false, &[false; 3]);
        // The body frame moved by b: the point b's origin marks in the first frame follows the
        // first curve's pose. That pose is the rounded slerp's rotation with this origin.
        let rotation = crate::rounded::RoundedRotation::new(
            &x.iter().map(|p| p.rotation).collect::<Vec<_>>(),
            &h,
            false,
            &[false; 3],
        );
        for i in 0..3 {
            for s in [0.05, 0.2, 0.5, 0.9, 0.97] {
                let pose = Isometry3::from_parts(Translation3::from(c.value(i, s)), rotation.value(i, s));
                assert!(((g * pose * b).translation.vector - m.value(i, s)).norm() < 1e-10, "{i} {s}");
                assert!((c.value(i, s) - r.value(2 - i, 1.0 - s)).norm() < 1e-10, "{i} {s}");
            }
        }
    }
}
