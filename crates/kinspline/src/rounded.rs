//! Rounded corners ([`TangentRule::Rounded`](crate::TangentRule::Rounded)): piecewise slerp of
//! the rotation and piecewise linear interpolation of a vector, with the corner at every
//! interior key rounded so that the velocity is continuous (C¹), still through every key.
//!
//! Plain interpolation (slerp and linear) amplifies scatter in the keys least of all
//! interpolants, so it is the floor the default is held to (issue 12), but its velocity jumps at
//! every key. Here, around key `k`, for `−δ⁻ ≤ τ ≤ δ⁺` (`τ = t − tₖ`), the motion is
//!
//! ```text
//! r(τ) = τ (w⁻ + (w⁺ − w⁻) g(τ)),   g(τ) = S((τ + δ⁻)/(δ⁻ + δ⁺)),   S(x) = 3x² − 2x³,
//! ```
//!
//! added to the key (`xₖ + r` for a vector, `qₖ exp(r)` for a rotation, `r` in the body frame),
//! where `w⁻` and `w⁺` are the chord rates of the segments before and after the key. Outside the
//! corners `g` is 0 or 1 and `r` is the chord itself, so the curve is the slerp or the straight
//! line; where a corner begins and ends value and velocity meet those of the chord (`g' = 0`
//! there), and at the key `r = 0`, with the velocity `(w⁻ + w⁺)/2` for a symmetric corner. Next
//! to a stationary segment (identical keys) the corner lies wholly on the moving side
//! (`δ = 0` on the resting one), so that the body rests on the whole segment. The second derivative jumps where a corner
//! begins and ends: C¹, not C². This is the "linear segments with blends" of robot trajectory
//! planning (Craig, *Introduction to Robotics*, 3rd ed., 2005, §7.3), made to pass through the
//! via points, with a smoothstep (cubic Hermite) blend of the rates instead of a parabola.
//!
//! The construction depends on the keys only through their differences and the rates' vector
//! operations, so it is invariant to the global frame (and, for rotations, to the body frame);
//! `S(x) + S(1 − x) = 1` makes it the same curve when the keys are given in reverse order.

use nalgebra::{SVector, UnitQuaternion, Vector3};

use crate::kernels::{self, exp_lanes, Quats, Vecs};

/// Half-width of a corner as a fraction of the shorter of its two segments. An eighth leaves at
/// least the middle half of every segment on the chord (three quarters between two moving
/// segments), where a left-out key of evenly spaced data lies, so that the leave-one-out score
/// there is plain interpolation's; a quarter was measured 2.1 % behind plain interpolation on
/// the CT-like family of issue 12 (near-repeated keys put held-out positions inside corners),
/// an eighth keeps it within 1 %. Corners never overlap while it is at most a quarter.
pub const CORNER_FRACTION: f64 = 0.125;

/// The extent `(δ⁻, δ⁺)` of the corner at a key, before and after it.
pub(crate) type Extent = (f64, f64);

/// The corners' extents per key (`n + 1` values for `n` segments of spacing `h`, `stationary`
/// marking the resting ones): [`CORNER_FRACTION`] of the shorter neighbouring segment on either
/// side; next to a stationary segment twice that on the moving side and none on the resting
/// one; no corner at the ends of an open curve, and at the wrap-around key of a closed one the
/// corner spans its last and first segments. A segment's corners never overlap: each takes at
/// most `2 · CORNER_FRACTION` of it.
pub(crate) fn corner_extents(h: &[f64], closed: bool, stationary: &[bool]) -> Vec<Extent> {
    let n = h.len();
    (0..=n)
        .map(|k| {
            let (before, after) = match (k, closed) {
                (0, false) => return (0.0, 0.0),
                (k, false) if k == n => return (0.0, 0.0),
                (0, true) => (n - 1, 0),
                (k, true) if k == n => (n - 1, 0),
                (k, _) => (k - 1, k),
            };
            let m = CORNER_FRACTION * h[before].min(h[after]);
            match (stationary[before], stationary[after]) {
                (false, false) => (m, m),
                (true, false) => (0.0, 2.0 * m),
                (false, true) => (2.0 * m, 0.0),
                (true, true) => (0.0, 0.0),
            }
        })
        .collect()
}

/// The smoothstep weight `g(τ)` over `[−δ⁻, δ⁺]` and its first two derivatives in `τ`.
#[inline(always)]
fn blend(tau: f64, (lo, hi): Extent) -> (f64, f64, f64) {
    let w = 1.0 / (lo + hi);
    let x = ((tau + lo) * w).clamp(0.0, 1.0);
    (x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x) * w, (6.0 - 12.0 * x) * w * w)
}

/// The corner offset `r(τ) = τ (w⁻ + Δ g(τ))`, `Δ = w⁺ − w⁻`, with `r'` and `r''` in `τ`, for a
/// corner of extent `(δ⁻, δ⁺)` (not both zero).
#[inline(always)]
pub(crate) fn corner<const D: usize>(
    tau: f64,
    extent: Extent,
    w_in: &SVector<f64, D>,
    w_out: &SVector<f64, D>,
) -> (SVector<f64, D>, SVector<f64, D>, SVector<f64, D>) {
    let (g, g1, g2) = blend(tau, extent);
    let delta = w_out - w_in;
    (tau * (w_in + delta * g), w_in + delta * (g + tau * g1), delta * (2.0 * g1 + tau * g2))
}

/// The per-segment rates before and after key `k`, wrapping around on a closed curve (key `0`
/// takes the last segment's as its rate before, key `n` the first's as its rate after).
#[inline]
pub(crate) fn rates_around<T: Copy>(rates: &[T], k: usize) -> (T, T) {
    let n = rates.len();
    let before = if k == 0 { rates[n - 1] } else { rates[k - 1] };
    let after = if k == n { rates[0] } else { rates[k] };
    (before, after)
}

/// Where parameter `s ∈ [0, 1]` of segment `i` (spacing `h`) lies: in the corner of its first
/// key (`τ = s h`), of its last key (`τ = (s − 1) h`), or on the chord, given the half-widths of
/// the two corners.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Place {
    /// In the corner of the segment's first key, at `τ`.
    Start(f64),
    /// In the corner of the segment's last key, at `τ ≤ 0`.
    End(f64),
    /// On the chord, at `τ` from the nearer key (first if `s ≤ ½`, `τ ≥ 0`; else last, `τ ≤ 0`),
    /// so that each key is reproduced exactly.
    Chord { from_end: bool, tau: f64 },
}

/// [`Place`] of `s` on a segment of spacing `h` whose first key's corner reaches `after` into
/// it and whose last key's corner reaches `before`.
#[inline]
pub(crate) fn place(s: f64, h: f64, after: f64, before: f64) -> Place {
    let (tau0, tau1) = (s * h, (s - 1.0) * h);
    if after > 0.0 && tau0 < after {
        Place::Start(tau0)
    } else if before > 0.0 && -tau1 < before {
        Place::End(tau1)
    } else if s <= 0.5 {
        Place::Chord { from_end: false, tau: tau0 }
    } else {
        Place::Chord { from_end: true, tau: tau1 }
    }
}

/// Where a parameter of a segment lies ([`RoundedRotation`]): on the chord at `τ` from `key`,
/// or in the corner of `key` at `τ`, between the rates `w_in` and `w_out`.
enum At {
    Chord { key: usize, tau: f64 },
    Corner { key: usize, tau: f64, w_in: Vector3<f64>, w_out: Vector3<f64> },
}

/// A rotation by piecewise slerp with rounded corners.
#[derive(Clone, Debug)]
pub(crate) struct RoundedRotation {
    keys: Vec<UnitQuaternion<f64>>,
    /// Per segment: the body-frame chord rate `log(qᵢ⁻¹ qᵢ₊₁)/hᵢ`.
    rates: Vec<Vector3<f64>>,
    h: Vec<f64>,
    extents: Vec<Extent>,
}

impl RoundedRotation {
    /// The curve through `keys` (hemisphere-continuous) with spacing `h`; `closed`: the last key
    /// is the first again and the corner at it spans the last and the first segment;
    /// `stationary` marks the segments whose keys are the same rotation.
    pub fn new(keys: &[UnitQuaternion<f64>], h: &[f64], closed: bool, stationary: &[bool]) -> Self {
        let rates =
            (0..h.len())
                .map(|i| {
                    if stationary[i] {
                        Vector3::zeros()
                    } else {
                        kernels::log(&(keys[i].inverse() * keys[i + 1])) / h[i]
                    }
                })
                .collect();
        let extents = corner_extents(h, closed, stationary);
        RoundedRotation { keys: keys.to_vec(), rates, h: h.to_vec(), extents }
    }

    /// The rates before and after key `k` ([`rates_around`]).
    fn rates_at(&self, k: usize) -> (Vector3<f64>, Vector3<f64>) {
        rates_around(&self.rates, k)
    }

    /// Where `s` of segment `i` lies: on the chord, or in the corner of a key with the rates
    /// before and after it.
    #[inline(always)]
    fn at(&self, i: usize, s: f64) -> At {
        match place(s, self.h[i], self.extents[i].1, self.extents[i + 1].0) {
            Place::Chord { from_end, tau } => At::Chord { key: i + usize::from(from_end), tau },
            Place::Start(tau) => {
                let (w_in, w_out) = self.rates_at(i);
                At::Corner { key: i, tau, w_in, w_out }
            }
            Place::End(tau) => {
                let (w_in, w_out) = self.rates_at(i + 1);
                At::Corner { key: i + 1, tau, w_in, w_out }
            }
        }
    }

    /// The orientation and the body angular velocity (per unit `s`) on segment `i` at `s`: for
    /// `q = qₖ exp(r)` the body rate is `J_r(r) ṙ` (Barfoot 2017, §7.1.3).
    pub fn jet(&self, i: usize, s: f64) -> (UnitQuaternion<f64>, Vector3<f64>) {
        let h = self.h[i];
        let (k, tau, w_in, w_out) = match self.at(i, s) {
            At::Chord { key, tau } => {
                return (self.keys[key] * kernels::exp(&(self.rates[i] * tau)), self.rates[i] * h)
            }
            At::Corner { key, tau, w_in, w_out } => (key, tau, w_in, w_out),
        };
        let (r, r1, _) = corner(tau, self.extents[k], &w_in, &w_out);
        (self.keys[k] * kernels::exp(&r), crate::lie::right_jacobian(&r) * r1 * h)
    }

    /// [`Self::jet`] with the derivative of the body angular velocity (per unit `s²`): `0` on a
    /// chord (the slerp turns at a constant body rate), `dJ_r(r)[ṙ] ṙ + J_r(r) r̈` in a corner.
    pub fn jet2(&self, i: usize, s: f64) -> (UnitQuaternion<f64>, Vector3<f64>, Vector3<f64>) {
        let h = self.h[i];
        let At::Corner { key: k, tau, w_in, w_out } = self.at(i, s) else {
            let (q, w) = self.jet(i, s);
            return (q, w, Vector3::zeros());
        };
        let (r, r1, r2) = corner(tau, self.extents[k], &w_in, &w_out);
        let jr = crate::lie::right_jacobian(&r);
        let wd = (crate::lie::right_jacobian_derivative_along(&r, &r1) + jr * r2) * (h * h);
        (self.keys[k] * kernels::exp(&r), jr * r1 * h, wd)
    }

    /// The key and the body-frame offset from it of the orientation on segment `i` at `s`: the
    /// orientation is `q_key exp(offset)`, with the arithmetic of [`Self::jet`].
    #[inline(always)]
    fn offset(&self, i: usize, s: f64) -> (usize, Vector3<f64>) {
        match self.at(i, s) {
            At::Chord { key, tau } => (key, self.rates[i] * tau),
            At::Corner { key, tau, w_in, w_out } => (key, corner(tau, self.extents[key], &w_in, &w_out).0),
        }
    }

    /// The orientation on segment `i` at `s`: [`Self::jet`]'s, the same bits, without the
    /// velocity.
    pub fn value(&self, i: usize, s: f64) -> UnitQuaternion<f64> {
        self.value_lanes(i, &[s]).lane(0)
    }

    /// [`Self::value`] at `L` parameters of segment `i`: each lane's key and offset, then the
    /// exponentials and the products with the keys lane by lane (the arithmetic of one lane,
    /// [`kernels::exp`] and the quaternion product, in each).
    #[inline(always)]
    pub fn value_lanes<const L: usize>(&self, i: usize, s: &[f64; L]) -> Quats<L> {
        let mut keys = Quats { w: [0.0; L], x: [0.0; L], y: [0.0; L], z: [0.0; L] };
        let mut r = Vecs { x: [0.0; L], y: [0.0; L], z: [0.0; L] };
        for (l, &sl) in s.iter().enumerate() {
            let (k, o) = self.offset(i, sl);
            let q = &self.keys[k];
            (keys.w[l], keys.x[l], keys.y[l], keys.z[l]) = (q.w, q.i, q.j, q.k);
            (r.x[l], r.y[l], r.z[l]) = (o.x, o.y, o.z);
        }
        keys.mul(&exp_lanes(&r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slerp::angle_between;

    fn keys() -> (Vec<UnitQuaternion<f64>>, Vec<f64>) {
        let q = [(0.0, 0.0, 0.0), (0.5, 0.1, -0.2), (0.6, 0.9, 0.1), (-0.3, 1.0, 0.4)]
            .map(|(a, b, c)| UnitQuaternion::from_euler_angles(a, b, c));
        (q.to_vec(), vec![1.0, 0.4, 2.0])
    }

    #[test]
    fn extents_are_a_fraction_of_the_shorter_neighbour_none_at_open_ends_and_one_sided_at_rest() {
        let moving = [false; 3];
        assert_eq!(
            corner_extents(&[1.0, 0.4, 2.0], false, &moving),
            [(0.0, 0.0), (0.05, 0.05), (0.05, 0.05), (0.0, 0.0)]
        );
        assert_eq!(
            corner_extents(&[1.0, 0.4, 2.0], true, &moving),
            [(0.125, 0.125), (0.05, 0.05), (0.05, 0.05), (0.125, 0.125)]
        );
        let still = [false, true, false];
        assert_eq!(corner_extents(&[1.0, 0.4, 2.0], false, &still), [(0.0, 0.0), (0.1, 0.0), (0.0, 0.1), (0.0, 0.0)]);
    }

    #[test]
    fn the_corner_meets_the_chords_with_their_velocities() {
        let (a, b) = (Vector3::new(1.0, -2.0, 0.5), Vector3::new(-3.0, 0.0, 4.0));
        let x = (0.3, 0.3);
        let (r, r1, _) = corner(-0.3, x, &a, &b);
        assert!((r - a * -0.3).norm() < 1e-15 && (r1 - a).norm() < 1e-15);
        let (r, r1, _) = corner(0.3, x, &a, &b);
        assert!((r - b * 0.3).norm() < 1e-15 && (r1 - b).norm() < 1e-15);
        let (r, r1, _) = corner(0.0, x, &a, &b);
        assert!(r.norm() == 0.0 && (r1 - (a + b) / 2.0).norm() < 1e-15);
        // A one-sided corner leaves the key with the rate of the other side.
        let (r, r1, _) = corner(0.0, (0.6, 0.0), &a, &b);
        assert!(r.norm() == 0.0 && (r1 - b).norm() < 1e-15);
        // r' and r'' are the derivatives of r (central differences).
        let e = 1e-6;
        for (tau, x) in [(-0.2, x), (-0.05, x), (0.1, x), (0.25, x), (0.3, (0.0, 0.6)), (-0.4, (0.6, 0.0))] {
            let (_, r1, r2) = corner(tau, x, &a, &b);
            let (p, p1, _) = corner(tau + e, x, &a, &b);
            let (m, m1, _) = corner(tau - e, x, &a, &b);
            assert!(((p - m) / (2.0 * e) - r1).norm() < 1e-8, "{tau}");
            assert!(((p1 - m1) / (2.0 * e) - r2).norm() < 1e-6, "{tau}");
        }
    }

    #[test]
    fn the_rotation_passes_through_the_keys_is_the_slerp_between_corners_and_is_c1() {
        let (q, h) = keys();
        let c = RoundedRotation::new(&q, &h, false, &[false; 3]);
        for i in 0..3 {
            assert_eq!(c.value(i, 0.0), q[i]);
            assert!(angle_between(&c.value(i, 1.0), &q[i + 1]) < 1e-15);
            // The middle of every segment is on the slerp.
            let want = crate::slerp::slerp(&q[i], &q[i + 1], 0.5);
            assert!(angle_between(&c.value(i, 0.5), &want) < 1e-14, "{i}");
        }
        // Velocities agree on both sides of the interior keys, and everywhere the body rate
        // is the derivative of the orientation (central differences inside the segments).
        for k in 1..3 {
            let (_, w0) = c.jet(k - 1, 1.0);
            let (_, w1) = c.jet(k, 0.0);
            assert!((w0 / h[k - 1] - w1 / h[k]).norm() < 1e-12, "{k}");
        }
        let e = 1e-6;
        for i in 0..3 {
            for s in [0.01, 0.05, 0.1, 0.12, 0.5, 0.8, 0.93, 0.99] {
                let (qs, w) = c.jet(i, s);
                let (qp, qm) = (c.value(i, s + e), c.value(i, s - e));
                let fd = kernels::log(&(qm.inverse() * qp)) / (2.0 * e);
                assert!((fd - w).norm() < 1e-7 * (1.0 + w.norm()), "{i} {s}: {fd} vs {w}");
                assert!((qs.norm() - 1.0).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn lanes_give_the_bits_of_the_jet_on_chords_and_in_corners() {
        // Open, closed and with a resting segment: eight lanes per segment spread over corners
        // and the chord, against the orientation of the jet (the velocity's construction).
        let (q, h) = keys();
        let mut rest = q.clone();
        rest[2] = rest[1];
        for (keys, closed, still) in
            [(&q, false, [false; 3]), (&q, true, [false; 3]), (&rest, false, [false, true, false])]
        {
            let mut k = keys.clone();
            if closed {
                k[3] = k[0];
            }
            let c = RoundedRotation::new(&k, &h, closed, &still);
            for i in 0..3 {
                for first in [0.0, 0.0625, 0.5] {
                    let s: [f64; 8] = std::array::from_fn(|l| (first + l as f64 / 7.0 * (1.0 - first)).min(1.0));
                    let lanes = c.value_lanes(i, &s);
                    for (l, &sl) in s.iter().enumerate() {
                        let want = c.jet(i, sl).0;
                        assert_eq!(lanes.lane(l), want, "segment {i} at {sl}");
                        assert_eq!(c.value(i, sl), want, "segment {i} at {sl}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_rotation_is_frame_invariant_and_direction_independent() {
        let (q, h) = keys();
        let g = UnitQuaternion::from_euler_angles(0.3, -1.2, 2.0);
        let b = UnitQuaternion::from_euler_angles(-0.7, 0.4, 0.2);
        let moved: Vec<_> = q.iter().map(|x| g * x * b).collect();
        let rev_q: Vec<_> = q.iter().rev().copied().collect();
        let rev_h: Vec<_> = h.iter().rev().copied().collect();
        let (c, m, r) = (
            RoundedRotation::new(&q, &h, false, &[false; 3]),
            RoundedRotation::new(&moved, &h, false, &[false; 3]),
            RoundedRotation::new(&rev_q, &rev_h, false, &[false; 3]),
        );
        for i in 0..3 {
            for s in [0.05, 0.2, 0.5, 0.9] {
                assert!(angle_between(&(g * c.value(i, s) * b), &m.value(i, s)) < 1e-14);
                assert!(angle_between(&c.value(i, s), &r.value(2 - i, 1.0 - s)) < 1e-14, "{i} {s}");
            }
        }
    }
}
