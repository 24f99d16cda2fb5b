//! Rotational arc length along a segment and the paper's synchronisation of the translation
//! curve with it (Eq. 6 of Coburn & Crisco).
//!
//! The paper samples the quaternion curve at a constant increment and sets the Hermite parameter
//! to `tₙ = Σθₙ / S`, the fraction of the segment's rotational arc length `S` covered so far. That
//! sum is a Riemann sum of the exact fraction `A(s)/S` with `A(s) = ∫₀ˢ |ω(σ)| dσ`; this module
//! computes the exact fraction, to within [`ARC_FRACTION_ACCURACY`], at any `s`.
//!
//! Each segment stores `A` and `|ω|` at [`ARC_TABLE_INTERVALS`]` + 1` equally spaced nodes
//! (`A` by Gauss–Legendre quadrature on each interval) and evaluates `A(s)` by the cubic Hermite
//! interpolant of those values and slopes, which is C¹ in `s` and exact at the nodes.

use nalgebra::SVector;

/// Sub-intervals of the arc-length table of one segment. With cubic Hermite interpolation the
/// error is `h⁴/384 · max|A⁗|`; at 24 intervals it stays under 1e-10 of the segment's arc for
/// the key spacings of real data (measured by the test `eq6_matches_fine_integration`).
pub const ARC_TABLE_INTERVALS: usize = 24;

/// The accuracy promised for the arc-length fraction `A(s)/S` (checked by tests against a fine
/// numerical integration).
pub const ARC_FRACTION_ACCURACY: f64 = 1e-9;

/// A segment whose rotation is below this arc (rad) is treated as not rotating: Eq. 6 falls back
/// to the plain segment parameter there, since the fraction `A(s)/S` would be 0/0 or dominated by
/// rounding. 1e-9 rad is far below the resolution of any kinematic measurement.
pub const MIN_SEGMENT_ARC: f64 = 1e-9;

/// Five-point Gauss–Legendre nodes on [0, 1] and weights (Abramowitz & Stegun, Table 25.4).
const GAUSS5: [(f64, f64); 5] = [
    (0.046_910_077_030_668_004, 0.118_463_442_528_094_54),
    (0.230_765_344_947_158_45, 0.239_314_335_249_683_23),
    (0.5, 0.284_444_444_444_444_44),
    (0.769_234_655_052_841_6, 0.239_314_335_249_683_23),
    (0.953_089_922_969_332, 0.118_463_442_528_094_54),
];

/// Cumulative arc length of one segment as a function of its parameter `s ∈ [0, 1]`.
#[derive(Clone, Debug)]
pub(crate) struct ArcTable {
    /// `(A(s_k), |ω(s_k)|)` at `s_k = k / ARC_TABLE_INTERVALS`.
    nodes: SVector<f64, { 2 * (ARC_TABLE_INTERVALS + 1) }>,
}

impl ArcTable {
    /// Tabulates the arc length of a segment with angular speed `speed(s)` (rad per unit `s`).
    pub fn new(speed: impl Fn(f64) -> f64) -> Self {
        let k = ARC_TABLE_INTERVALS;
        let h = 1.0 / k as f64;
        let mut nodes = SVector::<f64, { 2 * (ARC_TABLE_INTERVALS + 1) }>::zeros();
        let mut acc = 0.0;
        nodes[1] = speed(0.0);
        for j in 0..k {
            let s0 = j as f64 * h;
            acc += GAUSS5.iter().map(|&(x, w)| w * speed(s0 + x * h)).sum::<f64>() * h;
            nodes[2 * (j + 1)] = acc;
            nodes[2 * (j + 1) + 1] = speed(s0 + h);
        }
        ArcTable { nodes }
    }

    /// The whole segment's arc length `S`.
    pub fn total(&self) -> f64 {
        self.nodes[2 * ARC_TABLE_INTERVALS]
    }

    /// `A(s)` and `dA/ds`.
    #[inline]
    pub fn at(&self, s: f64) -> (f64, f64) {
        let k = ARC_TABLE_INTERVALS;
        let x = (s.clamp(0.0, 1.0)) * k as f64;
        let j = (x as usize).min(k - 1);
        let u = x - j as f64;
        let h = 1.0 / k as f64;
        let (a0, v0, a1, v1) = (self.nodes[2 * j], self.nodes[2 * j + 1], self.nodes[2 * j + 2], self.nodes[2 * j + 3]);
        let (m0, m1) = (v0 * h, v1 * h);
        let u2 = u * u;
        let u3 = u2 * u;
        let a = a0 * (2.0 * u3 - 3.0 * u2 + 1.0) + m0 * (u3 - 2.0 * u2 + u) + a1 * (3.0 * u2 - 2.0 * u3) + m1 * (u3 - u2);
        let da = (a0 * (6.0 * u2 - 6.0 * u) + m0 * (3.0 * u2 - 4.0 * u + 1.0) + a1 * (6.0 * u - 6.0 * u2) + m1 * (3.0 * u2 - 2.0 * u)) / h;
        (a, da)
    }
}
