//! The helical-axis translation curve: the paper's Catmull–Rom curves over the helical axis of
//! motion (Coburn & Crisco, "C¹-continuous piecewise Cartesian spline"), made continuous inside
//! every segment and well conditioned at small rotations.
//!
//! Per key, relative to the reference pose, the curve carries `y = [Q_L, t_ham, e, d]`: the
//! axis location, the translation along the axis, the residual of an ill-conditioned key
//! ([`crate::helical_axis::helical_series`], rule 3) and the body origin itself. At a query with
//! interpolated orientation `q` and relative rotation `q_rel = q q_ref⁻¹ = [w, v]` the origin is
//!
//! ```text
//! d_helical = R_rel d_ref + (I − R_rel) Q_L + t_ham n + e,     n = v / |v|
//! d = d_direct + β(|v|) (d_helical − d_direct)
//! ```
//!
//! with `d_direct` the Catmull–Rom (or cubic) curve of the body origin on the same knots and
//! re-timing, the `--translation direct` curve. The helical form is built from the motions
//! relative to the reference, so it is invariant to a change of body frame; the direct form is
//! not, so that invariance holds where the rotation is at least `θ₁` from the reference. (A
//! body-frame-invariant fallback, the relative motion's translation interpolated and the
//! reference origin turned by the interpolated rotation, was tried: its error grows with the
//! distance of the body from the global origin, 0.26 mm off a straight line of the review's
//! `slide` keys where the direct curve stays on it.)
//!
//! **The axis sign follows the interpolated quaternion.** `n = σ v/|v|` with a sign `σ = ±1`
//! fixed per segment at build time: `v/|v|` is a continuous function of the (continuous)
//! interpolated quaternion wherever `v ≠ 0`, so there is no sign decision per query. The keys
//! start with the paper's sign rule (consecutive axes within 90°, φ signed, so `t_ham` stays
//! smooth through the reference). A segment whose two keys then disagree with the interpolated
//! quaternion (`σ` would differ at its ends) is handled at build time in one of two ways:
//! * its rotation passes within `θ₀` of the reference (`|v|` is smallest there): `σ` changes at
//!   that point, where only the direct form below is used, so nothing jumps;
//! * it does not (the interpolated axis swings by more than 90° far from the reference, where the
//!   paper's rule put a jump of `2 t_ham n` mid-segment): the later key's axis is re-signed to
//!   agree with the interpolated quaternion, and the rule goes on from there.
//!
//! `v` vanishes only at the reference orientation (angular distance 0), which the blend below
//! keeps out of the helical form.
//!
//! **Small rotations.** `|v| = sin(θ/2)` with `θ` the angular distance of the interpolated
//! orientation from the reference. Where `θ` is below the conditioning threshold `θ₀` (the
//! spline's `axis_min_angle`), the axis direction and location are dominated by noise (their
//! sensitivity grows like `1/θ`, Woltring et al. 1985), and the origin is `d_direct` (no
//! division by the angle anywhere). Between `θ₀` and
//! `HELICAL_BLEND_RATIO · θ₀` the two forms are blended with the C¹ smoothstep
//! `β(x) = x²(3 − 2x)`, `x = (|v| − sin(θ₀/2)) / (sin(θ₁/2) − sin(θ₀/2))`. Both forms pass
//! through every key, so the blend does too; `β` is C¹ in `|v|`, which is smooth where `v ≠ 0`,
//! so the curve stays C¹. Above `θ₁` the curve is the paper's construction unchanged.

use nalgebra::{Isometry3, SVector, UnitQuaternion, Vector3};

use crate::helical_axis::{relative_motion, residual, series_axes_anchored, Anchor, AXIS_DIRECTION_MIN_ANGLE};
use crate::hermite::{Order, VectorCurve};
use crate::kernels::{Quats, Vecs};
use crate::tangents::EndCondition;
use crate::Error;

/// The helical form takes over completely at this multiple of the conditioning threshold
/// (`θ₁ = 2 θ₀`; with the default θ₀ = 1° the blend runs from 1° to 2°): wide enough that the
/// smoothstep's slope (`1.5/(θ₁ − θ₀)` per radian) stays moderate, narrow enough that the
/// paper's construction is untouched wherever the rotation is well away from the reference.
pub const HELICAL_BLEND_RATIO: f64 = 2.0;

/// Curve coordinates per key: `Q_L` (3), `t_ham` (1), residual `e` (3), body origin `d` (3).
const DIM: usize = 10;

/// The blend weight of the helical form as a function of `|v| = sin(θ/2)`.
#[derive(Clone, Copy, Debug)]
struct Blend {
    /// `sin(θ₀/2)`: at or below it, the direct form only.
    low: f64,
    /// `sin(θ₁/2)`: at or above it, the helical form only.
    high: f64,
}

impl Blend {
    fn new(min_angle: f64) -> Self {
        let half = |a: f64| (0.5 * a.clamp(0.0, std::f64::consts::PI)).sin();
        Blend { low: half(min_angle), high: half(HELICAL_BLEND_RATIO * min_angle) }
    }

    /// `(β, dβ/d|v|, d²β/d|v|²)`: the smoothstep `x²(3 − 2x)` and its derivatives `6x(1 − x)`
    /// and `6 − 12x`, divided by the width once and twice.
    #[inline(always)]
    fn weight(&self, vn: f64) -> (f64, f64, f64) {
        if vn <= self.low {
            (0.0, 0.0, 0.0)
        } else if vn >= self.high {
            (1.0, 0.0, 0.0)
        } else {
            let width = self.high - self.low;
            let x = (vn - self.low) / width;
            (x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x) / width, (6.0 - 12.0 * x) / (width * width))
        }
    }
}

/// Samples per segment in the search for the point nearest the reference (where a segment's
/// axis sign changes): the minimum of `|v|` is then bracketed to 1/32 of the segment and refined
/// by golden-section search to [`SIGN_CHANGE_ITERATIONS`].
const SIGN_CHANGE_SAMPLES: usize = 32;

/// Golden-section steps refining the point nearest the reference: 0.618⁴⁰ ≈ 4e-9 of the bracket.
const SIGN_CHANGE_ITERATIONS: usize = 40;

/// The axis sign `σ` of one segment: `before` up to the parameter `change`, `after` from it on
/// (`change > 1` when the sign does not change).
#[derive(Clone, Copy, Debug)]
struct SegmentSign {
    before: f64,
    after: f64,
    change: f64,
}

impl SegmentSign {
    #[inline(always)]
    fn at(&self, s: f64) -> f64 {
        if s < self.change {
            self.before
        } else {
            self.after
        }
    }
}

/// The helical translation curve of a spline (see the module documentation).
#[derive(Clone, Debug)]
pub(crate) struct HelicalCurve {
    curve: VectorCurve<DIM>,
    signs: Vec<SegmentSign>,
    reference: Isometry3<f64>,
    blend: Blend,
}

/// How the curve is laid out over the keys: the spline's knot spacing, order and ends.
pub(crate) struct Layout<'a> {
    pub spacing: &'a [f64],
    pub order: Order,
    pub ends: EndCondition,
    pub closed: bool,
}

impl HelicalCurve {
    /// The curve through `keys` (hemisphere-continuous quaternions, as the rotation curve has
    /// them; a closed curve's last key repeats the first) relative to `reference`, with the
    /// conditioning threshold `min_angle` (rad, by angular distance to the reference), its series
    /// of axes anchored at `anchor`.
    ///
    /// `rotation(i, s)` is the interpolated orientation on segment `i` (the rotation curve the
    /// translation will be evaluated with).
    pub fn new(
        keys: &[Isometry3<f64>],
        knots: &[f64],
        (reference, anchor): (Isometry3<f64>, Anchor),
        min_angle: f64,
        layout: Layout<'_>,
        rotation: impl Fn(usize, f64) -> UnitQuaternion<f64>,
    ) -> Result<Self, Error> {
        let n = keys.len() - 1;
        let blend = Blend::new(min_angle);
        let mut motions = crate::parallel::map_indices(keys.len(), |i| relative_motion(&keys[i], &reference));
        let (mut axes, good) = series_axes_anchored(&mut motions, knots, min_angle, anchor);
        let key = |i: usize| if layout.closed && i == n { 0 } else { i };
        let v_at = |i: usize, s: f64| (rotation(i, s) * reference.rotation.inverse()).imag();
        // The curve passes through the keys with their signs, so its ends are the keys'.
        let v_key: Vec<Vector3<f64>> =
            keys.iter().map(|k| (k.rotation * reference.rotation.inverse()).imag()).collect();
        // The sign of each key's axis against its own quaternion's vector part (0: no rotation
        // from the reference, any sign fits).
        let side = |v: Vector3<f64>, n: &Vector3<f64>| {
            if 2.0 * v.norm() <= AXIS_DIRECTION_MIN_ANGLE {
                0.0
            } else {
                v.dot(n).signum()
            }
        };
        let mut signs = Vec::with_capacity(n);
        for i in 0..n {
            let start = side(v_key[i], &axes[key(i)].direction);
            let mut end = side(v_key[i + 1], &axes[key(i + 1)].direction);
            // Keys without a rotation from the reference take the sign of the other end (both
            // without one: the segment's own, +1).
            let free = |x: f64, other: f64| {
                if x != 0.0 {
                    x
                } else if other != 0.0 {
                    other
                } else {
                    1.0
                }
            };
            let (before, after) = (free(start, end), free(end, start));
            if before == after {
                signs.push(SegmentSign { before, after: before, change: f64::INFINITY });
                continue;
            }
            let (s_near, v_near) = nearest_to_reference(|s| v_at(i, s).norm());
            if blend.weight(v_near).0 == 0.0 {
                signs.push(SegmentSign { before, after, change: s_near });
            } else if key(i + 1) == i + 1 {
                axes[i + 1] = axes[i + 1].flipped();
                end = -end;
                signs.push(SegmentSign { before, after: end, change: f64::INFINITY });
            } else {
                return Err(Error::Unsupported(
                    "a closed helical curve whose axis sign cannot close over the cycle away from the reference: use a key of the cycle as the reference or --translation direct",
                ));
            }
        }
        let x: Vec<SVector<f64, DIM>> = crate::parallel::map_indices(keys.len(), |i| {
            let (a, g) = (&axes[key(i)], good[key(i)]);
            let (l, r) = (a.location, residual(a, g, &motions[key(i)]));
            let d = keys[key(i)].translation.vector;
            SVector::<f64, DIM>::from([l.x, l.y, l.z, a.translation, r.x, r.y, r.z, d.x, d.y, d.z])
        });
        let curve = VectorCurve::new(x, layout.spacing, layout.order, layout.ends, layout.closed, true)?;
        Ok(HelicalCurve { curve, signs, reference, blend })
    }

    /// The body origin on segment `i` at curve parameter `u`, for the interpolated orientation
    /// `q` there.
    #[inline(always)]
    ///
    /// `s` is the segment parameter of the rotation (before re-timing), which places the
    /// segment's sign change.
    pub fn value(&self, q: &UnitQuaternion<f64>, i: usize, s: f64, u: f64) -> Vector3<f64> {
        let q_rel = q * self.reference.rotation.inverse();
        self.origin(q_rel.w, q_rel.imag(), self.signs[i].at(s), &self.curve.value(i, u))
    }

    /// [`HelicalCurve::value`] at `L` parameters of segment `i`, lane by lane with the same
    /// arithmetic (so a batch gives the bits of single evaluations).
    #[inline(always)]
    pub fn value_lanes<const L: usize>(&self, q: &Quats<L>, i: usize, s: &[f64; L], u: &[f64; L]) -> Vecs<L> {
        let q_rel = q.mul(&Quats::splat(&self.reference.rotation.inverse()));
        let y = self.curve.value_lanes(i, u);
        let mut out = Vecs { x: [0.0; L], y: [0.0; L], z: [0.0; L] };
        for l in 0..L {
            let yl = SVector::<f64, DIM>::from_fn(|c, _| y[c][l]);
            let v = Vector3::new(q_rel.x[l], q_rel.y[l], q_rel.z[l]);
            let d = self.origin(q_rel.w[l], v, self.signs[i].at(s[l]), &yl);
            (out.x[l], out.y[l], out.z[l]) = (d.x, d.y, d.z);
        }
        out
    }

    /// The body origin and its rate on segment `i` at `u`: `du` is `du/ds` (the re-timing's
    /// rate) and `w` the space angular velocity per unit `s`, so the rate is per unit `s`.
    pub fn value_and_rate(
        &self,
        q: &UnitQuaternion<f64>,
        w: &Vector3<f64>,
        i: usize,
        s: f64,
        u: f64,
        du: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let (y, yu, _) = self.curve.eval(i, u);
        let yd = yu * du;
        let q_rel = q * self.reference.rotation.inverse();
        let v = q_rel.imag();
        let vn = v.norm();
        let direct = Vector3::new(y[7], y[8], y[9]);
        let direct_rate = Vector3::new(yd[7], yd[8], yd[9]);
        let (beta, dbeta, _) = self.blend.weight(vn);
        if beta == 0.0 {
            return (direct, direct_rate);
        }
        let sigma = self.signs[i].at(s);
        let n = v * (sigma / vn);
        let (helical, turned) = self.helical_form(q_rel.w, v, n, &y);
        // q̇_rel = ½ (0, ω) q_rel  ⇒  v̇ = ½ (w ω + ω × v);  ṅ = σ (v̇ − v̂ (v̂·v̇)) / |v|.
        let vd = (w * q_rel.w + w.cross(&v)) * 0.5;
        let vn_rate = n.dot(&vd) * sigma;
        let nd = (vd * sigma - n * vn_rate) / vn;
        let qld = Vector3::new(yd[0], yd[1], yd[2]);
        let ed = Vector3::new(yd[4], yd[5], yd[6]);
        let helical_rate = w.cross(&turned) + qld - rotate(q_rel.w, &v, &qld) + n * yd[3] + nd * y[3] + ed;
        if beta == 1.0 {
            return (helical, helical_rate);
        }
        let gap = helical - direct;
        (direct + gap * beta, direct_rate + (helical_rate - direct_rate) * beta + gap * (dbeta * vn_rate))
    }

    /// The body origin's second derivative on segment `i` at `u`, per unit `s²`:
    /// [`HelicalCurve::value_and_rate`] differentiated once more. `(u, du, ddu)` is the
    /// re-timing with its derivatives in `s`; `w` and `wd` are the space angular velocity and
    /// acceleration per unit `s`. With `q_rel = [w₀, v]`, `m = |v|`, `v̂ = v/m`, `L = d_ref − Q_L`:
    ///
    /// ```text
    /// v̇ = ½ (w₀ ω + ω × v)                 ẇ₀ = −½ ω·v
    /// v̈ = ½ (ẇ₀ ω + w₀ ω̇ + ω̇ × v + ω × v̇)
    /// ṁ = v̂·v̇    v̂̇ = (v̇ − v̂ ṁ)/m    m̈ = v̂̇·v̇ + v̂·v̈    v̂̈ = (v̈ − 2 v̂̇ ṁ − v̂ m̈)/m
    /// T = R_rel L:  Ṫ = ω × T − R_rel Q̇_L
    ///               T̈ = ω̇ × T + ω × (ω × T) − 2 ω × (R_rel Q̇_L) − R_rel Q̈_L
    /// h = T + Q_L + t_ham n + e            (n = σ v̂; each of Q_L, t_ham, e twice differentiated)
    /// d = D + β(m) (h − D)                 d̈ = D̈ + β̈ (h − D) + 2 β̇ (ḣ − Ḋ) + β (ḧ − D̈)
    /// ```
    ///
    /// with `β̇ = β' ṁ`, `β̈ = β'' ṁ² + β' m̈`, and every curve coordinate `y(u(s))` differentiated
    /// by the chain rule `ÿ = y_uu u̇² + y_u ü`.
    pub fn acceleration(
        &self,
        q: &UnitQuaternion<f64>,
        (w, wd): (&Vector3<f64>, &Vector3<f64>),
        i: usize,
        s: f64,
        (u, du, ddu): (f64, f64, f64),
    ) -> Vector3<f64> {
        let (y, yu, yuu) = self.curve.eval(i, u);
        let (y1, y2) = (yu * du, yuu * (du * du) + yu * ddu);
        let part = |y: &SVector<f64, DIM>, k: usize| Vector3::new(y[k], y[k + 1], y[k + 2]);
        let direct = [part(&y, 7), part(&y1, 7), part(&y2, 7)];
        let q_rel = q * self.reference.rotation.inverse();
        let (w0, v) = (q_rel.w, q_rel.imag());
        let m = v.norm();
        let (beta, dbeta, ddbeta) = self.blend.weight(m);
        if beta == 0.0 {
            return direct[2];
        }
        let vd = (w * w0 + w.cross(&v)) * 0.5;
        let w0d = -0.5 * w.dot(&v);
        let vdd = (w * w0d + wd * w0 + wd.cross(&v) + w.cross(&vd)) * 0.5;
        let hat = v / m;
        let md = hat.dot(&vd);
        let hat_d = (vd - hat * md) / m;
        let mdd = hat_d.dot(&vd) + hat.dot(&vdd);
        let hat_dd = (vdd - hat_d * (2.0 * md) - hat * mdd) / m;
        let sigma = self.signs[i].at(s);
        let n = [hat * sigma, hat_d * sigma, hat_dd * sigma];
        let ql = [part(&y, 0), part(&y1, 0), part(&y2, 0)];
        let e = [part(&y, 4), part(&y1, 4), part(&y2, 4)];
        let t = [y[3], y1[3], y2[3]];
        let turned = rotate(w0, &v, &(self.reference.translation.vector - ql[0]));
        let (r_ql1, r_ql2) = (rotate(w0, &v, &ql[1]), rotate(w0, &v, &ql[2]));
        let turned_d = w.cross(&turned) - r_ql1;
        let turned_dd = wd.cross(&turned) + w.cross(&w.cross(&turned)) - w.cross(&r_ql1) * 2.0 - r_ql2;
        let h = [
            turned + ql[0] + n[0] * t[0] + e[0],
            turned_d + ql[1] + n[0] * t[1] + n[1] * t[0] + e[1],
            turned_dd + ql[2] + n[0] * t[2] + n[1] * (2.0 * t[1]) + n[2] * t[0] + e[2],
        ];
        if beta == 1.0 {
            return h[2];
        }
        let (beta_d, beta_dd) = (dbeta * md, ddbeta * md * md + dbeta * mdd);
        let gap = [h[0] - direct[0], h[1] - direct[1], h[2] - direct[2]];
        direct[2] + gap[2] * beta + gap[1] * (2.0 * beta_d) + gap[0] * beta_dd
    }

    /// The blended origin from the relative rotation `[w, v]` and the curve's coordinates `y`.
    #[inline(always)]
    fn origin(&self, w: f64, v: Vector3<f64>, sigma: f64, y: &SVector<f64, DIM>) -> Vector3<f64> {
        let direct = Vector3::new(y[7], y[8], y[9]);
        let vn = (v.x * v.x + v.y * v.y + v.z * v.z).sqrt();
        let (beta, _, _) = self.blend.weight(vn);
        if beta == 0.0 {
            return direct;
        }
        let (helical, _) = self.helical_form(w, v, v * (sigma / vn), y);
        if beta == 1.0 {
            helical
        } else {
            direct + (helical - direct) * beta
        }
    }

    /// The paper's reconstruction `R_rel d_ref + (I − R_rel) Q_L + t_ham n + e`, and the turned
    /// lever `R_rel (d_ref − Q_L)`.
    #[inline(always)]
    fn helical_form(
        &self,
        w: f64,
        v: Vector3<f64>,
        n: Vector3<f64>,
        y: &SVector<f64, DIM>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let ql = Vector3::new(y[0], y[1], y[2]);
        let turned = rotate(w, &v, &(self.reference.translation.vector - ql));
        (turned + ql + n * y[3] + Vector3::new(y[4], y[5], y[6]), turned)
    }
}

/// `x` turned by the unit quaternion `[w, v]`: `x + 2w (v × x) + 2 v × (v × x)`.
#[inline(always)]
fn rotate(w: f64, v: &Vector3<f64>, x: &Vector3<f64>) -> Vector3<f64> {
    let vx = v.cross(x);
    x + vx * (2.0 * w) + v.cross(&vx) * 2.0
}

/// The segment parameter where `|v(s)|` (the sine of half the angular distance to the reference)
/// is smallest, and that smallest value: the best of [`SIGN_CHANGE_SAMPLES`] samples, refined by
/// golden-section search between its neighbours.
fn nearest_to_reference(vn: impl Fn(f64) -> f64) -> (f64, f64) {
    let h = 1.0 / SIGN_CHANGE_SAMPLES as f64;
    let best = (0..=SIGN_CHANGE_SAMPLES).map(|k| k as f64 * h).min_by(|a, b| vn(*a).total_cmp(&vn(*b))).unwrap_or(0.0);
    let (mut a, mut b) = ((best - h).max(0.0), (best + h).min(1.0));
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - ratio * (b - a), a + ratio * (b - a));
    for _ in 0..SIGN_CHANGE_ITERATIONS {
        if vn(c) < vn(d) {
            (b, d) = (d, c);
            c = b - ratio * (b - a);
        } else {
            (a, c) = (c, d);
            d = a + ratio * (b - a);
        }
    }
    let s = 0.5 * (a + b);
    (s, vn(s))
}
