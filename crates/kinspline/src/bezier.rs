//! The cubic Bézier curve on the rotation group and on SE(3), evaluated by de Casteljau's
//! construction with geodesic interpolation: Eq. 5 of Coburn & Crisco (Shoemake 1985, §4.2).
//!
//! For control points `c0, c1, c2, c3` (for a rotation spline segment `qₙ, aₙ, bₙ₊₁, qₙ₊₁`):
//!
//! ```text
//! p1 = (c0 : c1)_s   p2 = (c1 : c2)_s   p3 = (c2 : c3)_s
//! p4 = (p1 : p2)_s   p5 = (p2 : p3)_s   q(s) = (p4 : p5)_s
//! ```
//!
//! With rotations only, `(x : y)_s` is slerp (Eq. 3). Lifted to rigid motions it is the screw
//! linear interpolation ScLERP, `X (X⁻¹Y)^s` on SE(3) (Kavan et al. 2008, "Geometric skinning
//! with approximate dual quaternion blending"), which is what the unit-dual-quaternion form
//! computes; this module works with `Isometry3` (rotation quaternion + translation), the same
//! group element.
//!
//! The derivative with respect to `s` is carried exactly through every level (forward-mode
//! differentiation of each geodesic interpolation, with the Jacobians of [`crate::lie`]), so
//! angular and linear velocities are analytic, not finite differences.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::kernels::{
    self, exp_lanes, log_lanes, right_jacobian_inverse_times_lanes, right_jacobian_times_lanes, rotate_inv_lanes,
    slerp_lanes, Quats, Vecs,
};
use crate::lie::{
    left_jacobian, left_jacobian_derivative, left_jacobian_inverse, left_jacobian_second_derivative_along,
    right_jacobian, right_jacobian_derivative_along, right_jacobian_inverse, rotate_inv,
};
use crate::slerp::{from_rotvec, rotvec, slerp};

/// A point of the curve with its derivative in `s`: orientation `q`, body-frame angular velocity
/// `w` (rad per unit `s`, full angle), position `p` and its velocity `v` (space frame).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Jet {
    pub q: UnitQuaternion<f64>,
    pub w: Vector3<f64>,
    pub p: Vector3<f64>,
    pub v: Vector3<f64>,
}

impl Jet {
    pub fn fixed(x: &Isometry3<f64>) -> Self {
        Jet { q: x.rotation, w: Vector3::zeros(), p: x.translation.vector, v: Vector3::zeros() }
    }
}

/// Geodesic interpolation `a (a⁻¹ b)^s` of two moving points, with its derivative in `s`.
/// With `with_translation == false` only the rotation part (slerp) is computed.
fn interpolate_jet(a: &Jet, b: &Jet, s: f64, with_translation: bool) -> Jet {
    // c = a⁻¹ b and its body angular velocity ω_c = ω_b − R_cᵀ ω_a.
    let qc = a.q.inverse() * b.q;
    let wc = b.w - rotate_inv(&qc, &a.w);
    let l = rotvec(&qc);
    let ld = right_jacobian_inverse(&l) * wc; // d/ds log(c)
    let u = l * s;
    let ud = l + ld * s;
    let eu = from_rotvec(&u);
    let q = a.q * eu;
    let w = rotate_inv(&eu, &a.w) + right_jacobian(&u) * ud;
    if !with_translation {
        return Jet { q, w, p: Vector3::zeros(), v: Vector3::zeros() };
    }
    // Translation of c, pc = R_aᵀ (p_b − p_a), and its rate.
    let dp = b.p - a.p;
    let pc = rotate_inv(&a.q, &dp);
    let pcd = -a.w.cross(&pc) + rotate_inv(&a.q, &(b.v - a.v));
    let jinv = left_jacobian_inverse(&l);
    let rho = jinv * pc;
    let rhod = jinv * (pcd - left_jacobian_derivative(&l, &ld) * rho);
    let wv = rho * s;
    let wvd = rho + rhod * s;
    let jl = left_jacobian(&u);
    let sv = jl * wv;
    let svd = left_jacobian_derivative(&u, &ud) * wv + jl * wvd;
    let p = a.p + a.q * sv;
    let v = a.v + a.q * (a.w.cross(&sv) + svd);
    Jet { q, w, p, v }
}

/// A rotation of the curve with its first two derivatives in `s`: orientation `q`, body angular
/// velocity `w` and its derivative `wd` (body frame; the space-frame angular acceleration is
/// `R(q) wd`, since `d(R w)/ds = R (w × w) + R ẇ`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct RotationJet2 {
    pub q: UnitQuaternion<f64>,
    pub w: Vector3<f64>,
    pub wd: Vector3<f64>,
}

/// Slerp `a (a⁻¹ b)^s` of two moving rotations with its first and second derivatives in `s`:
/// the rotation part of [`interpolate_jet`] differentiated once more. With `c = a⁻¹ b`,
/// `l = log c`, `u = s l`:
///
/// ```text
/// ω_c = ω_b − R_cᵀ ω_a                 ω̇_c = ω̇_b − R_cᵀ ω̇_a + ω_c × (R_cᵀ ω_a)
/// l̇ = J_r⁻¹(l) ω_c                     l̈ = J_r⁻¹(l) (ω̇_c − dJ_r(l)[l̇] l̇)
/// u̇ = l + s l̇                          ü = 2 l̇ + s l̈
/// ω = R_uᵀ ω_a + J_r(u) u̇              ω̇ = R_uᵀ ω̇_a − ω_u × (R_uᵀ ω_a) + dJ_r(u)[u̇] u̇ + J_r(u) ü
/// ```
///
/// with `ω_u = J_r(u) u̇` the body rate of `exp(u)` (`Ṙᵀ = −[ω]× Rᵀ` for a body rate `ω`;
/// `d(J⁻¹) = −J⁻¹ dJ J⁻¹`; Barfoot 2017, §7.1.3, for the Jacobians).
fn interpolate_rotation_jet2(a: &RotationJet2, b: &RotationJet2, s: f64) -> RotationJet2 {
    interpolate_rotation_jet2_with_leg(a, b, s).0
}

/// [`interpolate_rotation_jet2`], with the leg `l = log(a⁻¹ b)` and its first two derivatives
/// `(l, l̇, l̈)` (the screw interpolation's translation is built on them).
fn interpolate_rotation_jet2_with_leg(a: &RotationJet2, b: &RotationJet2, s: f64) -> (RotationJet2, [Vector3<f64>; 3]) {
    let qc = a.q.inverse() * b.q;
    let wa_c = rotate_inv(&qc, &a.w);
    let wc = b.w - wa_c;
    let wcd = b.wd - rotate_inv(&qc, &a.wd) + wc.cross(&wa_c);
    let l = rotvec(&qc);
    let jinv = right_jacobian_inverse(&l);
    let ld = jinv * wc;
    let ldd = jinv * (wcd - right_jacobian_derivative_along(&l, &ld));
    let u = l * s;
    let ud = l + ld * s;
    let udd = ld * 2.0 + ldd * s;
    let eu = from_rotvec(&u);
    let jr = right_jacobian(&u);
    let wu = jr * ud;
    let wa_u = rotate_inv(&eu, &a.w);
    let jet = RotationJet2 {
        q: a.q * eu,
        w: wa_u + wu,
        wd: rotate_inv(&eu, &a.wd) - wu.cross(&wa_u) + right_jacobian_derivative_along(&u, &ud) + jr * udd,
    };
    (jet, [l, ld, ldd])
}

/// de Casteljau evaluation of a rotation Bézier segment (Eq. 5) with the first and second
/// derivatives in `s` ([`interpolate_rotation_jet2`] at every level; the control points are
/// fixed).
pub(crate) fn rotation_jet2(c: &[UnitQuaternion<f64>; 4], s: f64) -> RotationJet2 {
    let fixed = |q: &UnitQuaternion<f64>| RotationJet2 { q: *q, w: Vector3::zeros(), wd: Vector3::zeros() };
    de_casteljau(&c.map(|q| fixed(&q)), |a, b| interpolate_rotation_jet2(a, b, s))
}

/// The rotation part of [`interpolate_jet`] (the same formulas) through the fast kernels, lane
/// by lane: orientations and body angular velocities `(q, ω)` of the two moving end points.
#[inline(always)]
fn interpolate_rotation_jet<const L: usize>(
    a: &(Quats<L>, Vecs<L>),
    b: &(Quats<L>, Vecs<L>),
    s: &[f64; L],
) -> (Quats<L>, Vecs<L>) {
    let qc = a.0.inv_mul(&b.0);
    let wc = b.1.add_scaled(&rotate_inv_lanes(&qc, &a.1), &[-1.0; L]);
    let l = log_lanes(&qc);
    let ld = right_jacobian_inverse_times_lanes(&l, &wc);
    let u = l.times(s);
    let ud = l.add_scaled(&ld, s);
    let eu = exp_lanes(&u);
    let w = rotate_inv_lanes(&eu, &a.1).add_scaled(&right_jacobian_times_lanes(&u, &ud), &[1.0; L]);
    (a.0.mul(&eu), w)
}

/// A rotation Bézier segment with the logarithms of its three control legs precomputed at
/// build time: the first level of Eq. 5 slerps between fixed control points, so
/// `p_k = c_k exp(s log(c_k⁻¹ c_{k+1}))` needs one exponential each instead of a full slerp.
/// The last control point is not kept (it is the next key, and only enters through the last
/// leg).
#[derive(Clone, Copy, Debug)]
pub(crate) struct BezierSegment {
    pub c: [UnitQuaternion<f64>; 3],
    legs: [Vector3<f64>; 3],
}

impl BezierSegment {
    pub fn new(c: [UnitQuaternion<f64>; 4]) -> Self {
        let leg = |k: usize| kernels::log(&(c[k].inverse() * c[k + 1]));
        BezierSegment { c: [c[0], c[1], c[2]], legs: [leg(0), leg(1), leg(2)] }
    }

    /// The orientation and body angular velocity (per unit `s`) at `s`: the exact derivative
    /// of Eq. 5 as in [`jet`], through the fast kernels and with the first level's velocities
    /// known in closed form (`p_k = c_k exp(s L_k)` turns at the constant body rate `L_k`).
    pub fn rotation_jet(&self, s: f64) -> (UnitQuaternion<f64>, Vector3<f64>) {
        let (q, w) = self.rotation_jet_lanes(&[s]);
        (q.lane(0), w.lane(0))
    }

    /// [`BezierSegment::rotation_jet`] at `L` parameters at once, lane by lane.
    #[inline(always)]
    pub fn rotation_jet_lanes<const L: usize>(&self, s: &[f64; L]) -> (Quats<L>, Vecs<L>) {
        // p_k = c_k exp(s L_k) turns at the constant body rate L_k.
        let p1 =
            (Quats::splat(&self.c[0]).mul(&exp_lanes(&Vecs::scaled(&self.legs[0], s))), Vecs::splat(&self.legs[0]));
        let p2 =
            (Quats::splat(&self.c[1]).mul(&exp_lanes(&Vecs::scaled(&self.legs[1], s))), Vecs::splat(&self.legs[1]));
        let p3 =
            (Quats::splat(&self.c[2]).mul(&exp_lanes(&Vecs::scaled(&self.legs[2], s))), Vecs::splat(&self.legs[2]));
        let p4 = interpolate_rotation_jet(&p1, &p2, s);
        let p5 = interpolate_rotation_jet(&p2, &p3, s);
        interpolate_rotation_jet(&p4, &p5, s)
    }

    /// The orientation with its first two derivatives in `s` ([`rotation_jet2`]; the last
    /// control point rebuilt from the last leg, `c₂ exp(L₂)`).
    pub fn rotation_jet2(&self, s: f64) -> RotationJet2 {
        let c3 = self.c[2] * kernels::exp(&self.legs[2]);
        rotation_jet2(&[self.c[0], self.c[1], self.c[2], c3], s)
    }

    /// The angular speeds `|ω(s)|` (per unit `s`) at `L` parameters: [`Self::rotation_jet_lanes`]
    /// with the last level's velocity measured in the frame of its start point `p₄` instead of
    /// the result's (the same length): `ω = R(u)ᵀ ω₄ + J_r(u) u̇` has the length of
    /// `ω₄ + J_l(u) u̇`, since `R(u) J_r(u) = J_l(u) = J_r(−u)` (Barfoot 2017, §7.1.3), so the
    /// last level needs no exponential and no rotation.
    #[cfg(test)]
    pub fn speeds_lanes<const L: usize>(&self, s: &[f64; L]) -> [f64; L] {
        speeds_gathered(&[self; L], s)
    }

    /// The angular speeds (per unit `s`) at `s = 0` and `s = 1`: three times the first and the
    /// last control leg, as for a Euclidean cubic Bézier curve (the level-2 and level-3 slerps
    /// contribute nothing at the ends; tested against the exact jet).
    pub fn end_speeds(&self) -> (f64, f64) {
        (3.0 * self.legs[0].norm(), 3.0 * self.legs[2].norm())
    }

    /// Eq. 5 with the precomputed first level and the fast exponential and logarithm of
    /// [`crate::kernels`]; equal to [`rotation_value`] to rounding.
    #[inline]
    #[cfg(test)]
    pub fn value(&self, s: f64) -> UnitQuaternion<f64> {
        self.value_lanes(&[s]).lane(0)
    }

    /// [`BezierSegment::value`] at `L` parameters at once, lane by lane (the same bits).
    #[inline(always)]
    pub fn value_lanes<const L: usize>(&self, s: &[f64; L]) -> Quats<L> {
        let p1 = Quats::splat(&self.c[0]).mul(&exp_lanes(&Vecs::scaled(&self.legs[0], s)));
        let p2 = Quats::splat(&self.c[1]).mul(&exp_lanes(&Vecs::scaled(&self.legs[1], s)));
        let p3 = Quats::splat(&self.c[2]).mul(&exp_lanes(&Vecs::scaled(&self.legs[2], s)));
        let p4 = slerp_lanes(&p1, &p2, s);
        let p5 = slerp_lanes(&p2, &p3, s);
        slerp_lanes(&p4, &p5, s)
    }
}

/// [`BezierSegment::speeds_lanes`] with each lane on its own segment: lane `l` is segment
/// `segs[l]` at `s[l]` (so that the Gauss nodes of two segments fill more of the vector lanes
/// than one segment's five do). Every lane has the arithmetic of the one-lane case.
#[inline(always)]
pub(crate) fn speeds_gathered<const L: usize>(segs: &[&BezierSegment; L], s: &[f64; L]) -> [f64; L] {
    /// `p_k = c_k exp(s L_k)` and its constant body rate `L_k`, lane by lane.
    #[inline(always)]
    fn point<const L: usize>(segs: &[&BezierSegment; L], s: &[f64; L], k: usize) -> (Quats<L>, Vecs<L>) {
        let c = Quats {
            w: segs.map(|g| g.c[k].w),
            x: segs.map(|g| g.c[k].i),
            y: segs.map(|g| g.c[k].j),
            z: segs.map(|g| g.c[k].k),
        };
        let leg = Vecs { x: segs.map(|g| g.legs[k].x), y: segs.map(|g| g.legs[k].y), z: segs.map(|g| g.legs[k].z) };
        (c.mul(&exp_lanes(&leg.times(s))), leg)
    }
    let (p1, p2, p3) = (point(segs, s, 0), point(segs, s, 1), point(segs, s, 2));
    let (q4, w4) = interpolate_rotation_jet(&p1, &p2, s);
    let (q5, w5) = interpolate_rotation_jet(&p2, &p3, s);
    // The last level as in interpolate_rotation_jet, up to u and u̇.
    let qc = q4.inv_mul(&q5);
    let wc = w5.add_scaled(&rotate_inv_lanes(&qc, &w4), &[-1.0; L]);
    let l = log_lanes(&qc);
    let ld = right_jacobian_inverse_times_lanes(&l, &wc);
    let ud = l.add_scaled(&ld, s);
    let minus_u = l.times(&s.map(|s| -s));
    w4.add_scaled(&right_jacobian_times_lanes(&minus_u, &ud), &[1.0; L]).norm_squared().map(f64::sqrt)
}

/// de Casteljau evaluation of a rotation Bézier segment, value only (six slerps, Eq. 5): the
/// straightforward form, against which the precomputed [`BezierSegment::value`] is tested.
pub(crate) fn rotation_value(c: &[UnitQuaternion<f64>; 4], s: f64) -> UnitQuaternion<f64> {
    de_casteljau(c, |x, y| slerp(x, y, s))
}

/// Eq. 5's construction over a geodesic interpolation `lerp` (taken at the caller's `s`): the
/// three levels, six interpolations, from the control points `c` to the point of the curve.
#[inline(always)]
fn de_casteljau<T>(c: &[T; 4], lerp: impl Fn(&T, &T) -> T) -> T {
    let (p1, p2, p3) = (lerp(&c[0], &c[1]), lerp(&c[1], &c[2]), lerp(&c[2], &c[3]));
    let (p4, p5) = (lerp(&p1, &p2), lerp(&p2, &p3));
    lerp(&p4, &p5)
}

/// de Casteljau evaluation (Eq. 5) with the exact derivative in `s`.
pub(crate) fn jet(c: &[Isometry3<f64>; 4], s: f64, with_translation: bool) -> Jet {
    de_casteljau(&c.map(|x| Jet::fixed(&x)), |a, b| interpolate_jet(a, b, s, with_translation))
}

/// A point of a screw curve with its first two derivatives in `s`: the rotation's
/// ([`RotationJet2`]) and the position `p` with its velocity `v` and acceleration `a` (space
/// frame).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Jet2 {
    pub rotation: RotationJet2,
    pub p: Vector3<f64>,
    pub v: Vector3<f64>,
    pub a: Vector3<f64>,
}

/// ScLERP `a exp(s log(a⁻¹ b))` of two moving rigid motions with its first and second
/// derivatives in `s`: the translation part of [`interpolate_jet`] differentiated once more,
/// the rotation by [`interpolate_rotation_jet2`]. With `p_c = R_aᵀ (p_b − p_a)`, the leg
/// `l = log(R_a⁻¹ R_b)`, `ρ = J_l⁻¹(l) p_c`, `u = s l`, `x = s ρ` and `t = J_l(u) x` (the
/// translation of `exp(s (l, ρ))`; [`crate::lie`]):
///
/// ```text
/// ṗ_c = −ω_a × p_c + R_aᵀ Δ̇                     p̈_c = −ω̇_a × p_c − ω_a × ṗ_c − ω_a × (R_aᵀ Δ̇) + R_aᵀ Δ̈
/// ρ̇ = J_l⁻¹(l) (ṗ_c − dJ_l(l)[l̇] ρ)
/// ρ̈ = J_l⁻¹(l) (p̈_c − d²J_l(l)[l̇, l̇] ρ − dJ_l(l)[l̈] ρ − 2 dJ_l(l)[l̇] ρ̇)
/// ẗ = d²J_l(u)[u̇, u̇] x + dJ_l(u)[ü] x + 2 dJ_l(u)[u̇] ẋ + J_l(u) ẍ
/// p = p_a + R_a t    ṗ = ṗ_a + R_a (ω_a × t + ṫ)
/// p̈ = p̈_a + R_a (ω_a × (ω_a × t) + 2 ω_a × ṫ + ω̇_a × t + ẗ)
/// ```
///
/// with `Δ = p_b − p_a` and `ω_a` the body angular velocity of `a`.
fn interpolate_jet2(a: &Jet2, b: &Jet2, s: f64) -> Jet2 {
    let (rotation, [l, ld, ldd]) = interpolate_rotation_jet2_with_leg(&a.rotation, &b.rotation, s);
    let RotationJet2 { q: qa, w: wa, wd: wda } = a.rotation;
    let pc = rotate_inv(&qa, &(b.p - a.p));
    let dv = rotate_inv(&qa, &(b.v - a.v));
    let pc1 = dv - wa.cross(&pc);
    let pc2 = rotate_inv(&qa, &(b.a - a.a)) - wda.cross(&pc) - wa.cross(&pc1) - wa.cross(&dv);
    let jinv = left_jacobian_inverse(&l);
    let dj = left_jacobian_derivative(&l, &ld);
    let rho = jinv * pc;
    let rho1 = jinv * (pc1 - dj * rho);
    let rho2 = jinv
        * (pc2
            - left_jacobian_second_derivative_along(&l, &ld, &rho)
            - left_jacobian_derivative(&l, &ldd) * rho
            - dj * rho1 * 2.0);
    let (u, u1, u2) = (l * s, l + ld * s, ld * 2.0 + ldd * s);
    let (x, x1, x2) = (rho * s, rho + rho1 * s, rho1 * 2.0 + rho2 * s);
    let jl = left_jacobian(&u);
    let dju = left_jacobian_derivative(&u, &u1);
    let t = jl * x;
    let t1 = dju * x + jl * x1;
    let t2 = left_jacobian_second_derivative_along(&u, &u1, &x)
        + left_jacobian_derivative(&u, &u2) * x
        + dju * x1 * 2.0
        + jl * x2;
    let turn = wa.cross(&t) + t1;
    Jet2 {
        rotation,
        p: a.p + qa * t,
        v: a.v + qa * turn,
        a: a.a + qa * (wa.cross(&turn) + wda.cross(&t) + wa.cross(&t1) + t2),
    }
}

/// de Casteljau evaluation of a screw Bézier segment with the first and second derivatives in
/// `s` ([`interpolate_jet2`] at every level; the control points are fixed).
pub(crate) fn screw_jet2(c: &[Isometry3<f64>; 4], s: f64) -> Jet2 {
    let fixed = |x: &Isometry3<f64>| Jet2 {
        rotation: RotationJet2 { q: x.rotation, w: Vector3::zeros(), wd: Vector3::zeros() },
        p: x.translation.vector,
        v: Vector3::zeros(),
        a: Vector3::zeros(),
    };
    de_casteljau(&c.map(|x| fixed(&x)), |a, b| interpolate_jet2(a, b, s))
}

/// Screw linear interpolation `x (x⁻¹ y)^s` on SE(3) (ScLERP), value only.
pub fn sclerp(x: &Isometry3<f64>, y: &Isometry3<f64>, s: f64) -> Isometry3<f64> {
    let c = x.inverse() * y;
    let l = rotvec(&c.rotation);
    let rho = left_jacobian_inverse(&l) * c.translation.vector;
    let u = l * s;
    let step = Isometry3::from_parts(Translation3::from(left_jacobian(&u) * (rho * s)), from_rotvec(&u));
    x * step
}

/// de Casteljau evaluation of a screw Bézier segment, value only (six ScLERPs).
pub(crate) fn screw_value(c: &[Isometry3<f64>; 4], s: f64) -> Isometry3<f64> {
    de_casteljau(c, |x, y| sclerp(x, y, s))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iso(r: [f64; 3], p: [f64; 3]) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), from_rotvec(&Vector3::from(r)))
    }

    fn controls() -> [Isometry3<f64>; 4] {
        [
            iso([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
            iso([0.3, 0.1, 0.0], [10.0, 2.0, 0.0]),
            iso([0.5, 0.4, -0.2], [15.0, 8.0, 3.0]),
            iso([0.9, 0.3, -0.6], [20.0, 10.0, 1.0]),
        ]
    }

    #[test]
    fn jet_derivative_matches_central_difference() {
        let c = controls();
        for &s in &[0.0, 0.17, 0.5, 0.93, 1.0] {
            let j = jet(&c, s, true);
            let h = 1e-6;
            let a = screw_value(&c, s - h);
            let b = screw_value(&c, s + h);
            let w_fd = rotvec(&(a.rotation.inverse() * b.rotation)) / (2.0 * h);
            let v_fd = (b.translation.vector - a.translation.vector) / (2.0 * h);
            assert!((j.w - w_fd).norm() < 1e-7, "s={s} {} {}", j.w, w_fd);
            assert!((j.v - v_fd).norm() < 1e-6, "s={s} {} {}", j.v, v_fd);
            let v = screw_value(&c, s);
            assert!((v.rotation.coords - j.q.coords).norm() < 1e-14);
            assert!((v.translation.vector - j.p).norm() < 1e-12);
        }
    }

    #[test]
    fn second_order_jet_matches_differences_of_the_first() {
        let c = controls();
        for &s in &[0.0, 0.17, 0.5, 0.93, 1.0] {
            let j = screw_jet2(&c, s);
            let one = jet(&c, s, true);
            assert!((j.rotation.q.coords - one.q.coords).norm() < 1e-14 && (j.rotation.w - one.w).norm() < 1e-12);
            assert!((j.p - one.p).norm() < 1e-12 && (j.v - one.v).norm() < 1e-11, "s={s}");
            let h = 1e-6;
            let (a, b) = (jet(&c, s - h, true), jet(&c, s + h, true));
            let a_fd = (b.v - a.v) / (2.0 * h);
            assert!((j.a - a_fd).norm() < 1e-6 * a_fd.norm().max(1.0), "s={s} {} {}", j.a, a_fd);
            let wd_fd = (b.w - a.w) / (2.0 * h);
            assert!((j.rotation.wd - wd_fd).norm() < 1e-6 * wd_fd.norm().max(1.0), "s={s}");
        }
    }

    #[test]
    fn precomputed_segment_matches_the_straightforward_construction() {
        let q = controls().map(|x| x.rotation);
        let seg = BezierSegment::new(q);
        for k in 0..=100 {
            let s = k as f64 / 100.0;
            let a = seg.value(s);
            let b = rotation_value(&q, s);
            assert!((a.coords - b.coords).norm() < 1e-12, "s = {s}");
        }
    }

    #[test]
    fn rotation_jet_matches_slerp_value() {
        let c = controls();
        let q = c.map(|x| x.rotation);
        let j = jet(&c, 0.4, false);
        assert!((j.q.coords - rotation_value(&q, 0.4).coords).norm() < 1e-15);
    }

    #[test]
    fn fast_rotation_jet_matches_the_reference_jet() {
        // The test controls and a set with large legs (past the kernels' series domains).
        let wide = [[0.0, 0.0, 0.0], [1.4, 0.3, 0.0], [2.0, 1.5, -0.7], [3.4, 0.3, -1.6]];
        let big = wide.map(|r| iso(r, [0.0; 3]));
        for c in [controls(), big] {
            let seg = BezierSegment::new(c.map(|x| x.rotation));
            for k in 0..=50 {
                let s = k as f64 / 50.0;
                let (q, w) = seg.rotation_jet(s);
                let j = jet(&c, s, false);
                assert!((q.coords - j.q.coords).norm() < 1e-14, "s = {s}");
                assert!((w - j.w).norm() < 1e-13 * j.w.norm().max(1.0), "s = {s}: {}", (w - j.w).norm());
            }
        }
    }

    #[test]
    fn speeds_are_the_lengths_of_the_jet_velocities() {
        let wide = [[0.0, 0.0, 0.0], [1.4, 0.3, 0.0], [2.0, 1.5, -0.7], [3.4, 0.3, -1.6]];
        for c in [controls(), wide.map(|r| iso(r, [0.0; 3]))] {
            let seg = BezierSegment::new(c.map(|x| x.rotation));
            for k in 0..=20 {
                let s = [k as f64 / 20.0, 0.3];
                let speeds = seg.speeds_lanes(&s);
                let want = jet(&c, s[0], false).w.norm();
                assert!((speeds[0] - want).abs() < 1e-13 * want.max(1.0), "s = {}: {} {want}", s[0], speeds[0]);
            }
        }
    }

    #[test]
    fn end_speeds_are_the_exact_jet_speeds() {
        let c = controls();
        let seg = BezierSegment::new(c.map(|x| x.rotation));
        let (a, b) = seg.end_speeds();
        assert!((jet(&c, 0.0, false).w.norm() - a).abs() < 1e-13);
        assert!((jet(&c, 1.0, false).w.norm() - b).abs() < 1e-13);
    }

    #[test]
    fn endpoint_derivative_is_three_times_first_leg() {
        let c = controls();
        let j = jet(&c, 0.0, false);
        let leg = rotvec(&(c[0].rotation.inverse() * c[1].rotation));
        assert!((j.w - leg * 3.0).norm() < 1e-13);
    }
}
