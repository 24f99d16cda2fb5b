//! Rotational arc length along a segment and the paper's synchronisation of the translation
//! curve with it (Eq. 6 of Coburn & Crisco).
//!
//! The paper samples the quaternion curve at a constant increment and sets the Hermite parameter
//! to `tₙ = Σθₙ / S`, the fraction of the segment's rotational arc length `S` covered so far. That
//! sum is a Riemann sum of the exact fraction `A(s)/S` with `A(s) = ∫₀ˢ |ω(σ)| dσ`; this module
//! computes the exact fraction, to within [`ARC_FRACTION_ACCURACY`], at any `s`.
//!
//! Each segment is split into intervals; on each, `|ω|` is sampled at the five Gauss–Legendre
//! nodes and replaced by its degree-4 interpolating polynomial, whose integral is `A` (so the
//! tabulated total is five-point Gauss–Legendre quadrature). `A(s)` is then a degree-5
//! polynomial on each interval. The intervals start as [`ARC_TABLE_INTERVALS`] equal ones and are
//! halved where the interval's polynomial misses the exact speed at either end of the interval
//! by more than [`ARC_REFINE_TOLERANCE`] of the segment's arc (per unit parameter): where `|ω|`
//! varies fast, or has a kink (where the angular velocity passes through zero). A smooth segment
//! costs 4 × 5 + 5 speed evaluations.

use nalgebra::SVector;

/// Initial intervals of the arc-length table of one segment.
pub const ARC_TABLE_INTERVALS: usize = 4;

/// Refinement threshold, relative to the segment's arc: an order of magnitude below
/// [`ARC_FRACTION_ACCURACY`] so that the table's error stays within it, and well above the
/// rounding noise of `|ω|` itself (~1e-12 relative on segments that rotate by milliradians,
/// where chasing a smaller tolerance would refine without end).
pub const ARC_REFINE_TOLERANCE: f64 = 1e-10;

/// Deepest halving of an initial interval (2⁻⁸ of it, at most 2048 pieces per segment): a kink
/// of `|ω|` (angular velocity through zero) is then confined to 1/2048 of the segment, where its
/// contribution to the fraction is below the tolerance for any realistic segment.
const MAX_REFINE_DEPTH: u32 = 8;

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

/// An interval awaiting acceptance: its ends, the speeds at its Gauss nodes and its integral,
/// the exact speeds at its ends, and how often it was halved.
struct Piece {
    a: f64,
    b: f64,
    f: SVector<f64, 5>,
    integral: f64,
    sa: f64,
    sb: f64,
    depth: u32,
}

/// Cumulative arc length of one segment as a function of its parameter `s ∈ [0, 1]`.
#[derive(Clone, Debug)]
pub(crate) struct ArcTable {
    /// Interval starts, then 1.0.
    breaks: Vec<f64>,
    /// Per interval: `A` at its start and the coefficients `c₀..c₄` of `|ω|` in the local
    /// variable `x ∈ [0, 1]`.
    data: Vec<[f64; 6]>,
    total: f64,
}

/// The inverse of the 5×5 Vandermonde matrix of the Gauss nodes: maps node values to monomial
/// coefficients of the interpolating polynomial.
fn vandermonde_inverse() -> nalgebra::SMatrix<f64, 5, 5> {
    let v = nalgebra::SMatrix::<f64, 5, 5>::from_fn(|r, c| GAUSS5[r].0.powi(c as i32));
    v.try_inverse().expect("distinct Gauss nodes")
}

/// Node values and Gauss integral of `speed` on `[a, b]`.
fn gauss(speed: &impl Fn(f64) -> f64, a: f64, b: f64) -> (SVector<f64, 5>, f64) {
    let h = b - a;
    let f = SVector::<f64, 5>::from_fn(|m, _| speed(a + GAUSS5[m].0 * h));
    let integral = GAUSS5.iter().zip(f.iter()).map(|(&(_, w), fm)| w * fm).sum::<f64>() * h;
    (f, integral)
}

impl ArcTable {
    /// Tabulates the arc length of a segment with angular speed `speed(s)` (rad per unit `s`).
    pub fn new(speed: impl Fn(f64) -> f64) -> Self {
        let k = ARC_TABLE_INTERVALS;
        let vinv = vandermonde_inverse();
        // Exact speeds at the interval boundaries: the check of each interval's polynomial.
        let edges: Vec<f64> = (0..=k).map(|j| speed(j as f64 / k as f64)).collect();
        let base: Vec<(f64, f64, SVector<f64, 5>, f64)> = (0..k)
            .map(|j| {
                let (a, b) = (j as f64 / k as f64, (j + 1) as f64 / k as f64);
                let (f, i) = gauss(&speed, a, b);
                (a, b, f, i)
            })
            .collect();
        let estimate: f64 = base.iter().map(|x| x.3).sum();
        // Speed error allowed: its integral over the segment stays below the tolerance of S.
        let tol = ARC_REFINE_TOLERANCE * estimate.max(f64::MIN_POSITIVE);
        let mut breaks = Vec::new();
        let mut data = Vec::new();
        let mut acc = 0.0;
        // Depth-first, left to right, so intervals come out in order. Each entry carries the
        // exact speeds at its ends; the interval's degree-4 polynomial (fitted at the interior
        // Gauss nodes) must reproduce them, which bounds its error inside too.
        let mut stack: Vec<Piece> = base
            .into_iter()
            .enumerate()
            .rev()
            .map(|(j, (a, b, f, integral))| Piece { a, b, f, integral, sa: edges[j], sb: edges[j + 1], depth: 0 })
            .collect();
        while let Some(p) = stack.pop() {
            let c = vinv * p.f;
            let at_end = c[0] + c[1] + c[2] + c[3] + c[4];
            if p.depth < MAX_REFINE_DEPTH && ((c[0] - p.sa).abs() > tol || (at_end - p.sb).abs() > tol) {
                let m = 0.5 * (p.a + p.b);
                let sm = speed(m);
                let (fl, il) = gauss(&speed, p.a, m);
                let (fr, ir) = gauss(&speed, m, p.b);
                stack.push(Piece { a: m, b: p.b, f: fr, integral: ir, sa: sm, sb: p.sb, depth: p.depth + 1 });
                stack.push(Piece { a: p.a, b: m, f: fl, integral: il, sa: p.sa, sb: sm, depth: p.depth + 1 });
                continue;
            }
            breaks.push(p.a);
            data.push([acc, c[0], c[1], c[2], c[3], c[4]]);
            acc += p.integral;
        }
        breaks.push(1.0);
        ArcTable { breaks, data, total: acc }
    }

    /// The whole segment's arc length `S`.
    pub fn total(&self) -> f64 {
        self.total
    }

    /// `A(s)` and `dA/ds`.
    #[inline]
    pub fn at(&self, s: f64) -> (f64, f64) {
        let s = s.clamp(0.0, 1.0);
        let j = self.breaks.partition_point(|&b| b <= s).saturating_sub(1).min(self.data.len() - 1);
        let (a, b) = (self.breaks[j], self.breaks[j + 1]);
        let h = b - a;
        let x = (s - a) / h;
        let [a0, c0, c1, c2, c3, c4] = self.data[j];
        // ∫₀ˣ Σ cₘ ξᵐ dξ = Σ cₘ x^{m+1}/(m+1), by Horner.
        let speed = c0 + x * (c1 + x * (c2 + x * (c3 + x * c4)));
        let integral = x * (c0 + x * (c1 / 2.0 + x * (c2 / 3.0 + x * (c3 / 4.0 + x * c4 / 5.0))));
        (a0 + h * integral, speed)
    }
}
