//! Cubic Hermite curves through points in ℝᴰ: the Catmull–Rom curve the paper uses for the
//! helical-axis location `Q_L` and the translation `t_ham`, the same for the body origin, and
//! the C² cubic spline that pairs with the C² rotation spline.
//!
//! Segment `i` runs over `u ∈ [0, 1]` with knot spacing `h_i`:
//! `x(u) = h00 xᵢ + h10 m0ᵢ + h01 xᵢ₊₁ + h11 m1ᵢ` with `h00 = 2u³ − 3u² + 1`,
//! `h10 = u³ − 2u² + u`, `h01 = −2u³ + 3u²`, `h11 = u³ − u²` (the cubic Hermite basis), and end
//! tangents `m0ᵢ = hᵢ vᵢ`, `m1ᵢ = hᵢ vᵢ₊₁` from knot velocities `v`. The spacing is 1 for the
//! paper's uniform (index) parameterisation, the time step for the time-aware curves, or the
//! rotational arc length for the arc-synchronised translation.

use nalgebra::SVector;

use crate::banded::{self, Row, System};
use crate::rounded::{corner, corner_extents, place, Extent, Place};
use crate::tangents::{velocities_with, EndCondition, Tangents};
use crate::Error;

/// Two consecutive points closer than this, relative to the larger of 1 and their magnitude,
/// are taken as identical (a stationary segment): that is a few units of f64 rounding, so only
/// repeated keys qualify.
pub(crate) const STATIONARY_RELATIVE_DISTANCE: f64 = 1e-13;

/// The order of a vector curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Order {
    /// C¹ Catmull–Rom (uniform or non-uniform by the spacing), with the given tangent estimate.
    CatmullRom(Tangents),
    /// C² cubic spline (global solve).
    Cubic,
}

/// A piecewise cubic Hermite curve in ℝᴰ.
#[derive(Clone, Debug)]
pub(crate) struct VectorCurve<const D: usize> {
    x: Vec<SVector<f64, D>>,
    /// Per key: the velocity (units per unit knot spacing).
    v: Vec<SVector<f64, D>>,
    /// Per segment: the knot spacing, which turns the velocities into the Hermite tangents
    /// `m = v h` (units per unit segment parameter). Stored per key rather than as tangent pairs
    /// per segment: half the memory.
    h: Vec<f64>,
    /// [`crate::TangentRule::Chord`]: each segment's tangents are its own chord at both ends,
    /// which makes the Hermite cubic the straight line (piecewise linear, C⁰).
    chord: bool,
    /// [`crate::TangentRule::Rounded`]: the extents of the rounded corners per key
    /// ([`crate::rounded`]); the curve is the chords between them.
    corners: Option<Vec<Extent>>,
}

/// Value, first and second derivative in the segment parameter.
pub(crate) type Hermite3<const D: usize> = (SVector<f64, D>, SVector<f64, D>, SVector<f64, D>);

impl<const D: usize> VectorCurve<D> {
    /// Builds the curve through `x` (knots `0..=N`) with spacing `h` (N values).
    pub fn new(
        x: Vec<SVector<f64, D>>,
        h: &[f64],
        order: Order,
        ends: EndCondition,
        closed: bool,
        detect_stationary: bool,
    ) -> Result<Self, Error> {
        let n = h.len();
        debug_assert_eq!(x.len(), n + 1);
        let chord = |i: usize| (x[i + 1] - x[i]) / h[i];
        let stationary: Vec<bool> = (0..n)
            .map(|i| {
                detect_stationary
                    && (x[i + 1] - x[i]).norm()
                        <= STATIONARY_RELATIVE_DISTANCE * x[i].norm().max(x[i + 1].norm()).max(1.0)
            })
            .collect();
        let v = match order {
            Order::CatmullRom(tangents) => {
                let mut v = velocities_with(chord, h, closed, &stationary, SVector::zeros(), tangents);
                if !closed && ends == EndCondition::Natural && n >= 2 {
                    // Zero second derivative: v₀ = 3d₀/2 − v₁/2 (and mirrored).
                    if !stationary[0] {
                        v[0] = chord(0) * 1.5 - v[1] * 0.5;
                    }
                    if !stationary[n - 1] {
                        v[n] = chord(n - 1) * 1.5 - v[n - 1] * 0.5;
                    }
                }
                v
            }
            Order::Cubic => cubic_velocities(&x, h, ends, closed, &stationary)?,
        };
        let rule = match order {
            Order::CatmullRom(t) => Some(t.rule),
            Order::Cubic => None,
        };
        let chord = rule == Some(crate::TangentRule::Chord);
        let corners = (rule == Some(crate::TangentRule::Rounded)).then(|| corner_extents(h, closed, &stationary));
        Ok(VectorCurve { x, v, h: h.to_vec(), chord, corners })
    }

    /// The chord rate `(xⱼ₊₁ − xⱼ)/hⱼ` of segment `j`.
    #[inline]
    fn rate(&self, j: usize) -> SVector<f64, D> {
        (self.x[j + 1] - self.x[j]) / self.h[j]
    }

    /// Value and derivatives of segment `i` at `u` for [`crate::TangentRule::Rounded`]: the
    /// chord, or the corner of the nearer key ([`crate::rounded::corner`]). Inlined, so that
    /// a caller taking the value alone does not compute the derivatives.
    #[inline(always)]
    fn rounded(&self, i: usize, u: f64, extents: &[Extent]) -> Hermite3<D> {
        let (n, h) = (self.h.len(), self.h[i]);
        let (k, tau) = match place(u, h, extents[i].1, extents[i + 1].0) {
            Place::Chord { from_end, tau } => {
                let w = self.rate(i);
                return (self.x[i + usize::from(from_end)] + w * tau, w * h, SVector::zeros());
            }
            Place::Start(tau) => (i, tau),
            Place::End(tau) => (i + 1, tau),
        };
        let w_in = self.rate(if k == 0 { n - 1 } else { k - 1 });
        let w_out = self.rate(if k == n { 0 } else { k });
        let (r, r1, r2) = corner(tau, extents[k], &w_in, &w_out);
        (self.x[k] + r, r1 * h, r2 * (h * h))
    }

    /// The Hermite tangents `(m0, m1)` of segment `i` (units per unit segment parameter).
    #[inline(always)]
    fn tangents(&self, i: usize) -> (SVector<f64, D>, SVector<f64, D>) {
        if self.chord {
            let c = self.x[i + 1] - self.x[i];
            (c, c)
        } else {
            (self.v[i] * self.h[i], self.v[i + 1] * self.h[i])
        }
    }

    /// Value of segment `i` at `u` (the same arithmetic as the value of [`VectorCurve::eval`]).
    #[inline(always)]
    pub fn value(&self, i: usize, u: f64) -> SVector<f64, D> {
        if let Some(half) = &self.corners {
            return self.rounded(i, u, half).0;
        }
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        let (m0, m1) = self.tangents(i);
        let u2 = u * u;
        let u3 = u2 * u;
        x0 * (2.0 * u3 - 3.0 * u2 + 1.0) + m0 * (u3 - 2.0 * u2 + u) + x1 * (3.0 * u2 - 2.0 * u3) + m1 * (u3 - u2)
    }

    /// Values of segment `i` at `L` parameters, coordinate by coordinate (`[coordinate][lane]`),
    /// each lane with the arithmetic of [`VectorCurve::value`].
    #[inline(always)]
    pub fn value_lanes<const L: usize>(&self, i: usize, u: &[f64; L]) -> [[f64; L]; D] {
        if self.corners.is_some() {
            let mut out = [[0.0; L]; D];
            for (l, &u) in u.iter().enumerate() {
                let x = self.value(i, u);
                for d in 0..D {
                    out[d][l] = x[d];
                }
            }
            return out;
        }
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        let (m0, m1) = self.tangents(i);
        let mut out = [[0.0; L]; D];
        for (l, &u) in u.iter().enumerate() {
            let u2 = u * u;
            let u3 = u2 * u;
            let b = [2.0 * u3 - 3.0 * u2 + 1.0, u3 - 2.0 * u2 + u, 3.0 * u2 - 2.0 * u3, u3 - u2];
            for d in 0..D {
                out[d][l] = x0[d] * b[0] + m0[d] * b[1] + x1[d] * b[2] + m1[d] * b[3];
            }
        }
        out
    }

    /// Value and derivatives of segment `i` at `u`.
    #[inline]
    pub fn eval(&self, i: usize, u: f64) -> Hermite3<D> {
        if let Some(half) = &self.corners {
            return self.rounded(i, u, half);
        }
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        let (m0, m1) = self.tangents(i);
        let u2 = u * u;
        let u3 = u2 * u;
        let value =
            x0 * (2.0 * u3 - 3.0 * u2 + 1.0) + m0 * (u3 - 2.0 * u2 + u) + x1 * (3.0 * u2 - 2.0 * u3) + m1 * (u3 - u2);
        let d1 = x0 * (6.0 * u2 - 6.0 * u)
            + m0 * (3.0 * u2 - 4.0 * u + 1.0)
            + x1 * (6.0 * u - 6.0 * u2)
            + m1 * (3.0 * u2 - 2.0 * u);
        let d2 = x0 * (12.0 * u - 6.0) + m0 * (6.0 * u - 4.0) + x1 * (6.0 - 12.0 * u) + m1 * (6.0 * u - 2.0);
        (value, d1, d2)
    }
}

/// Knot velocities of the C² cubic spline (continuous second derivative at interior knots):
/// `vₖ₋₁/hₖ₋₁ + 2(1/hₖ₋₁ + 1/hₖ) vₖ + vₖ₊₁/hₖ = 3(dₖ₋₁/hₖ₋₁ + dₖ/hₖ)` (de Boor, *A Practical
/// Guide to Splines*, 1978, ch. IV), with natural, not-a-knot or chord-rate (reflect) ends.
fn cubic_velocities<const D: usize>(
    x: &[SVector<f64, D>],
    h: &[f64],
    ends: EndCondition,
    closed: bool,
    stationary: &[bool],
) -> Result<Vec<SVector<f64, D>>, Error> {
    if closed {
        return Err(Error::Unsupported("closed curves with the C² spline"));
    }
    let n = h.len();
    // Position chords ρᵢ = xᵢ₊₁ − xᵢ; with identity blocks the rotation equations reduce to the
    // Euclidean cubic spline.
    let rho: Vec<SVector<f64, D>> = (0..n).map(|i| x[i + 1] - x[i]).collect();
    let system = c2_rows(&rho, h, |_| 1.0, |_| 1.0, ends, stationary);
    banded::solve(system).ok_or(Error::SingularSystem)
}

/// The end conditions [`c2_rows`] applies at the first and the last knot: not-a-knot couples the
/// first (last) three knots; it needs three segments and falls back to natural at an end where
/// one of the first (last) two segments is stationary.
pub(crate) fn effective_ends(ends: EndCondition, stationary: &[bool]) -> (EndCondition, EndCondition) {
    let n = stationary.len();
    let not_a_knot = ends == EndCondition::NotAKnot && n >= 3;
    let start = if ends == EndCondition::NotAKnot && !(not_a_knot && !stationary[0] && !stationary[1]) {
        EndCondition::Natural
    } else {
        ends
    };
    let finish = if ends == EndCondition::NotAKnot && !(not_a_knot && !stationary[n - 1] && !stationary[n - 2]) {
        EndCondition::Natural
    } else {
        ends
    };
    (start, finish)
}

/// Whether knot `k` ends or starts a stationary segment: its velocity is zero (its row of
/// [`c2_rows`] is `vₖ = 0`).
#[inline]
fn rests(k: usize, stationary: &[bool]) -> bool {
    (k > 0 && stationary[k - 1]) || stationary.get(k).copied().unwrap_or(false)
}

/// The right-hand side of row `k` of [`c2_rows`] for new velocity-dependent terms: `base` (the
/// right-hand side with zero terms) plus the terms' part, `−Nᵉₖ₋₁ + Nˢₖ` with `Nᵉᵢ = nl_end(i)`
/// and `Nˢᵢ = nl_start(i)` the terms at the end and the start of segment `i` (none in reflected,
/// not-a-knot or stationary rows). `ends` are [`effective_ends`]; `n` is the segment count.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn c2_nonlinear_rhs<V>(
    k: usize,
    n: usize,
    base: V,
    nl_end: impl Fn(usize) -> V,
    nl_start: impl Fn(usize) -> V,
    (start, finish): (EndCondition, EndCondition),
    stationary: &[bool],
) -> V
where
    V: Copy + std::ops::Add<Output = V> + std::ops::Sub<Output = V>,
{
    if rests(k, stationary) {
        base
    } else if k == 0 {
        if start == EndCondition::Natural {
            base + nl_start(0)
        } else {
            base
        }
    } else if k == n {
        if finish == EndCondition::Natural {
            base - nl_end(n - 1)
        } else {
            base
        }
    } else {
        base + nl_start(k) - nl_end(k - 1)
    }
}

/// The rows of the C² knot-velocity system, shared by the Euclidean spline (`J = M = 1`) and
/// the rotation spline of [`crate::rotation_c2`], with zero velocity-dependent terms (those enter
/// the right-hand side through [`c2_nonlinear_rhs`]).
///
/// Segment `i` carries the chord `ρᵢ`, spacing `Δᵢ` and the blocks `Pᵢ = jac(i)` (carries the
/// start velocity `vᵢ` into the frame of key `i + 1`) and `Qᵢ = jinv(i) = Pᵢ⁻¹` (the end
/// velocity into the frame of key `i`), computed here, row by row, so that no array of them is
/// stored. Interior row `k`:
/// `(2/Δₖ₋₁) Pₖ₋₁ vₖ₋₁ + (4/Δₖ₋₁ + 4/Δₖ) vₖ + (2/Δₖ) Qₖ vₖ₊₁ = 6ρₖ₋₁/Δₖ₋₁² + 6ρₖ/Δₖ² − Nᵉₖ₋₁ + Nˢₖ`.
/// Rows are built on all threads when there are many.
pub(crate) fn c2_rows<B, V>(
    rho: &[V],
    h: &[f64],
    jac: impl Fn(usize) -> B + Sync + Send,
    jinv: impl Fn(usize) -> B + Sync + Send,
    ends: EndCondition,
    stationary: &[bool],
) -> System<B, V>
where
    B: banded::Block<V> + Send + Sync,
    V: RowVector,
{
    let n = rho.len();
    let zero_b = B::zero();
    let zero_v = rho[0] * 0.0;
    let (start, finish) = effective_ends(ends, stationary);
    let (mut first_extra, mut last_extra) = (zero_b, zero_b);
    if start == EndCondition::NotAKnot && !stationary[0] {
        first_extra = jinv(1).scale(-6.0 / (h[1] * h[1]));
    }
    if finish == EndCondition::NotAKnot && !stationary[n - 1] {
        let a = n - 2;
        last_extra = jac(a).scale(6.0 / (h[a] * h[a]));
    }
    let rows = crate::parallel::map_indices(n + 1, |k| {
        // Stationary segments rest: zero velocity at both of their knots.
        if rests(k, stationary) {
            return Row { lower: zero_b, diag: B::identity(), upper: zero_b, rhs: zero_v };
        }
        if k == 0 {
            return end_row(start, true, rho, h, &jac, &jinv, zero_b);
        }
        if k == n {
            return end_row(finish, false, rho, h, &jac, &jinv, zero_b);
        }
        let (hl, hr) = (h[k - 1], h[k]);
        Row {
            lower: jac(k - 1).scale(2.0 / hl),
            diag: B::identity().scale(4.0 / hl + 4.0 / hr),
            upper: jinv(k).scale(2.0 / hr),
            rhs: rho[k - 1] * (6.0 / (hl * hl)) + rho[k] * (6.0 / (hr * hr)),
        }
    });
    System { rows, first_extra, last_extra }
}

/// The vector operations the rows of the C² system need.
pub(crate) trait RowVector:
    Copy + Send + Sync + std::ops::Add<Output = Self> + std::ops::Sub<Output = Self> + std::ops::Mul<f64, Output = Self>
{
}

impl<V> RowVector for V where
    V: Copy + Send + Sync + std::ops::Add<Output = V> + std::ops::Sub<Output = V> + std::ops::Mul<f64, Output = V>
{
}

/// The first row (`first`) or the last row of [`c2_rows`]: its end condition.
fn end_row<B: banded::Block<V>, V: RowVector>(
    condition: EndCondition,
    first: bool,
    rho: &[V],
    h: &[f64],
    jac: &impl Fn(usize) -> B,
    jinv: &impl Fn(usize) -> B,
    zero_b: B,
) -> Row<B, V> {
    if first {
        match condition {
            EndCondition::Natural => Row {
                lower: zero_b,
                diag: B::identity().scale(4.0 / h[0]),
                upper: jinv(0).scale(2.0 / h[0]),
                rhs: rho[0] * (6.0 / (h[0] * h[0])),
            },
            EndCondition::Reflect => {
                Row { lower: zero_b, diag: B::identity(), upper: zero_b, rhs: rho[0] * (1.0 / h[0]) }
            }
            EndCondition::NotAKnot => {
                let (a2, b2) = (h[0] * h[0], h[1] * h[1]);
                Row {
                    lower: zero_b,
                    diag: jac(0).scale(6.0 / a2),
                    upper: B::identity().scale(6.0 / a2 - 6.0 / b2),
                    rhs: rho[0] * (12.0 / (a2 * h[0])) - rho[1] * (12.0 / (b2 * h[1])),
                }
            }
        }
    } else {
        let l = rho.len() - 1;
        match condition {
            EndCondition::Natural => Row {
                lower: jac(l).scale(2.0 / h[l]),
                diag: B::identity().scale(4.0 / h[l]),
                upper: zero_b,
                rhs: rho[l] * (6.0 / (h[l] * h[l])),
            },
            EndCondition::Reflect => {
                Row { lower: zero_b, diag: B::identity(), upper: zero_b, rhs: rho[l] * (1.0 / h[l]) }
            }
            EndCondition::NotAKnot => {
                let (a, b) = (l - 1, l);
                let (a2, b2) = (h[a] * h[a], h[b] * h[b]);
                Row {
                    lower: B::identity().scale(6.0 / a2 - 6.0 / b2),
                    diag: jinv(b).scale(-6.0 / b2),
                    upper: zero_b,
                    rhs: rho[a] * (12.0 / (a2 * h[a])) - rho[b] * (12.0 / (b2 * h[b])),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    fn curve(order: Order, ends: EndCondition, t: &[f64], f: impl Fn(f64) -> f64) -> VectorCurve<1> {
        let x = t.iter().map(|&s| Vector1::new(f(s))).collect();
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        VectorCurve::new(x, &h, order, ends, false, true).unwrap()
    }

    #[test]
    fn not_a_knot_cubic_reproduces_a_cubic() {
        let t = [0.0, 0.7, 1.5, 2.0, 3.1, 4.0];
        let f = |s: f64| 0.3 * s * s * s - s * s + 2.0 * s - 1.0;
        let c = curve(Order::Cubic, EndCondition::NotAKnot, &t, f);
        for i in 0..t.len() - 1 {
            let (x, _, _) = c.eval(i, 0.37);
            let s = t[i] + 0.37 * (t[i + 1] - t[i]);
            assert!((x.x - f(s)).abs() < 1e-12, "segment {i}");
        }
    }

    #[test]
    fn natural_cubic_has_zero_end_curvature_and_c2_interior() {
        let t = [0.0, 1.0, 1.3, 2.5, 4.0];
        let c = curve(Order::Cubic, EndCondition::Natural, &t, |s| s.sin());
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(c.eval(0, 0.0).2.x.abs() < 1e-12);
        assert!(c.eval(3, 1.0).2.x.abs() < 1e-12);
        for k in 1..4 {
            let left = c.eval(k - 1, 1.0).2.x / (h[k - 1] * h[k - 1]);
            let right = c.eval(k, 0.0).2.x / (h[k] * h[k]);
            assert!((left - right).abs() < 1e-12, "knot {k}");
        }
    }

    #[test]
    fn catmull_rom_natural_end_has_zero_curvature() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let c = curve(Order::CatmullRom(Tangents::CATMULL_ROM), EndCondition::Natural, &t, |s| s * s);
        assert!(c.eval(0, 0.0).2.x.abs() < 1e-12);
        assert!(c.eval(2, 1.0).2.x.abs() < 1e-12);
    }
}
