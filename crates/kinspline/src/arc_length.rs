//! Rotational arc length along a segment and the paper's synchronisation of the translation
//! curve with it (Eq. 6 of Coburn & Crisco).
//!
//! The paper samples the quaternion curve at a constant increment and sets the Hermite parameter
//! to `tₙ = Σθₙ / S`, the fraction of the segment's rotational arc length `S` covered so far. That
//! sum is a Riemann sum of the exact fraction `A(s)/S` with `A(s) = ∫₀ˢ |ω(σ)| dσ`; this module
//! computes the exact fraction, to within [`ARC_FRACTION_ACCURACY`], at any `s`.
//!
//! Each segment starts as one interval (a five-point Gauss–Legendre rule over the whole segment
//! meets the tolerance on smooth segments; the tests compare with a 20 000-panel integration).
//! On an interval `|ω|` is sampled at the five Gauss–Legendre nodes and replaced by its degree-4
//! interpolating polynomial, whose integral is `A` (so the tabulated total is five-point
//! Gauss–Legendre quadrature, exact for speeds of degree 9).
//! `A(s)` is then a degree-5 polynomial on the interval. The interval is accepted when its
//! polynomial reproduces the exact speed at both of its ends to within [`ARC_REFINE_TOLERANCE`]
//! of the segment's arc (per unit parameter), and halved otherwise: where `|ω|` varies fast, or
//! has a kink (where the angular velocity passes through zero). The caller supplies the exact end
//! speeds of the segment (for a Bézier segment they are three times its first and last control
//! legs, so they cost nothing), and a smooth segment costs five speed evaluations.

use nalgebra::SVector;

/// Refinement threshold, relative to the segment's arc: an order of magnitude below
/// [`ARC_FRACTION_ACCURACY`] so that the table's error stays within it, and well above the
/// rounding noise of `|ω|` itself (~1e-12 relative on segments that rotate by milliradians,
/// where chasing a smaller tolerance would refine without end).
pub const ARC_REFINE_TOLERANCE: f64 = 1e-10;

/// Deepest halving of a segment (to 2⁻¹² of it): a kink of `|ω|` (the angular velocity passing
/// through zero, where the rotation reverses) is then confined to 1/4096 of the segment, where
/// the polynomial's error in the fraction, which falls with the square of the piece's width, is
/// ~1e-10 for a speed that reverses at unit rate (the kink test), below
/// [`ARC_FRACTION_ACCURACY`]. Only the pieces around the kink are refined, about two per level.
const MAX_REFINE_DEPTH: u32 = 12;

/// The accuracy promised for the arc-length fraction `A(s)/S` (checked by tests against a fine
/// numerical integration).
pub const ARC_FRACTION_ACCURACY: f64 = 1e-9;

/// A segment whose rotation is below this arc (rad) is treated as not rotating: Eq. 6 falls back
/// to the plain segment parameter there, since the fraction `A(s)/S` would be 0/0 or dominated by
/// rounding. 1e-9 rad is far below the resolution of any kinematic measurement.
pub const MIN_SEGMENT_ARC: f64 = 1e-9;

/// Gauss–Legendre points per interval: the speed is sampled there, so `NODES` speed evaluations
/// are what a smooth segment costs. Five, because with four (a cubic interpolant) a third of
/// the segments of a smooth 200 Hz motion miss [`ARC_REFINE_TOLERANCE`] and are halved, which
/// costs more than the fifth point (measured with `examples/build_profile.rs`: 1.38 intervals
/// per segment with four points, 1.03 with five).
pub(crate) const NODES: usize = 5;

/// Five-point Gauss–Legendre nodes on [0, 1] and weights (Abramowitz & Stegun, Table 25.4).
const GAUSS: [(f64, f64); NODES] = [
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
    f: SVector<f64, NODES>,
    integral: f64,
    sa: f64,
    sb: f64,
    depth: u32,
}

/// Segments per block of [`ArcTables`]: each block is tabulated by one thread and stored as
/// it comes (a power of two, so that finding a segment's block is a shift).
const BLOCK: usize = 4096;

/// Cumulative arc length of every segment of a spline as a function of the segment parameter
/// `s ∈ [0, 1]`, stored flat in blocks of [`BLOCK`] segments (one allocation per array and
/// block, not per segment: a smooth segment takes 68 bytes). The blocks are kept as they were
/// tabulated, not copied into one array.
#[derive(Clone, Debug, Default)]
pub(crate) struct ArcTables {
    blocks: Vec<ArcBlock>,
}

/// The tables of one block of segments.
#[derive(Clone, Debug, Default)]
struct ArcBlock {
    /// Per segment of the block, the index of its first interval; then the total count.
    offsets: Vec<u32>,
    /// Per interval: its start (the end is the next interval's start, or 1.0 for a segment's
    /// last one).
    breaks: Vec<f64>,
    /// Per interval: `A` at its start and the coefficients `c₀..c₄` of `|ω|` in the local
    /// variable `x ∈ [0, 1]`.
    data: Vec<[f64; NODES + 1]>,
    /// Per segment: the arc length `S`.
    totals: Vec<f64>,
}

/// The inverse of the 5×5 Vandermonde matrix of the Gauss nodes: maps node values to monomial
/// coefficients of the interpolating polynomial.
fn vandermonde_inverse() -> nalgebra::SMatrix<f64, NODES, NODES> {
    let v = nalgebra::SMatrix::<f64, NODES, NODES>::from_fn(|r, c| GAUSS[r].0.powi(c as i32));
    v.try_inverse().expect("distinct Gauss nodes")
}

/// Node values and Gauss integral on `[a, b]` of the speed, evaluated at all five nodes at once
/// by `speeds`.
fn gauss(speeds: &impl Fn(&[f64; NODES]) -> [f64; NODES], a: f64, b: f64) -> (SVector<f64, NODES>, f64) {
    let h = b - a;
    let f = speeds(&GAUSS.map(|(x, _)| a + x * h));
    (SVector::from(f), gauss_rule(&f) * h)
}

/// The Gauss–Legendre rule on `[0, 1]` applied to the node values `f`.
fn gauss_rule(f: &[f64; NODES]) -> f64 {
    GAUSS.iter().zip(f).map(|(&(_, w), fm)| w * fm).sum()
}

impl ArcTables {
    /// Tabulates `segments` segments, segment `i` having angular speed `speed(i, s)` (rad per unit
    /// `s`), evaluated at the [`NODES`] parameters of an interval at once by `speeds(i, &s)`
    /// (which a batch evaluation computes faster), for segments `i` and `i + 1` at once by
    /// `pairs(i, &s)` (the first interval of every segment has the same nodes), and exact end
    /// speeds `ends(i)`. Blocks of segments are tabulated on all threads (each segment's table
    /// is its own).
    pub fn new(
        segments: usize,
        speeds: impl Fn(usize, &[f64; NODES]) -> [f64; NODES] + Sync + Send,
        pairs: impl Fn(usize, &[f64; NODES]) -> [[f64; NODES]; 2] + Sync + Send,
        speed: impl Fn(usize, f64) -> f64 + Sync + Send,
        ends: impl Fn(usize) -> (f64, f64) + Sync + Send,
    ) -> Self {
        let blocks = crate::parallel::map_blocks(segments.div_ceil(BLOCK), 2, |k| {
            ArcBlock::tabulate(k * BLOCK..segments.min((k + 1) * BLOCK), &speeds, &pairs, &speed, &ends)
        });
        ArcTables { blocks }
    }

    /// The arc length `S` of segment `i`.
    #[inline(always)]
    pub fn total(&self, i: usize) -> f64 {
        self.blocks[i / BLOCK].totals[i % BLOCK]
    }

    /// The arc lengths `S` of the segments, in order.
    pub fn totals(&self) -> impl Iterator<Item = f64> + '_ {
        self.blocks.iter().flat_map(|b| b.totals.iter().copied())
    }

    /// The interval of segment `i` holding `s` (clamped to `[0, 1]`): its row (`A` at its start
    /// and the speed's coefficients), the local coordinate `x ∈ [0, 1]` and its width.
    #[inline(always)]
    fn interval(&self, i: usize, s: f64) -> (&[f64; NODES + 1], f64, f64) {
        let block = &self.blocks[i / BLOCK];
        let i = i % BLOCK;
        let s = s.clamp(0.0, 1.0);
        let (first, end) = (block.offsets[i] as usize, block.offsets[i + 1] as usize);
        let j = if end - first == 1 {
            first
        } else {
            first + block.breaks[first..end].partition_point(|&b| b <= s).saturating_sub(1)
        };
        let a = block.breaks[j];
        let b = if j + 1 < end { block.breaks[j + 1] } else { 1.0 };
        let h = b - a;
        let x = (s - a) / h;
        let row = &block.data[j];
        (row, x, h)
    }

    /// `A(s)` and `dA/ds` on segment `i`.
    #[inline(always)]
    pub fn at(&self, i: usize, s: f64) -> (f64, f64) {
        let (row, x, h) = self.interval(i, s);
        // |ω| = Σ cₘ xᵐ and ∫₀ˣ |ω| dξ = Σ cₘ x^{m+1}/(m+1), by Horner.
        let (mut speed, mut integral) = (0.0, 0.0);
        for m in (0..NODES).rev() {
            speed = speed * x + row[m + 1];
            integral = integral * x + row[m + 1] / (m + 1) as f64;
        }
        let (a0, integral) = (row[0], integral * x);
        (a0 + h * integral, speed)
    }

    /// [`ArcTables::at`] with the derivative of the tabulated speed in `s` (the second
    /// derivative of the arc length), for the re-timed translation's acceleration. At a break
    /// of a refined segment it is the one-sided value of the interval the break starts; clamped
    /// like `at` (its slope is then the end interval's, not zero).
    pub fn at2(&self, i: usize, s: f64) -> (f64, f64, f64) {
        let (row, x, h) = self.interval(i, s);
        // |ω| = Σ cₘ xᵐ and ∫₀ˣ |ω| dξ = Σ cₘ x^{m+1}/(m+1), by Horner.
        // and d|ω|/dx = Σ m cₘ x^{m−1}.
        let (mut speed, mut integral, mut slope) = (0.0, 0.0, 0.0);
        for m in (0..NODES).rev() {
            slope = slope * x + speed;
            speed = speed * x + row[m + 1];
            integral = integral * x + row[m + 1] / (m + 1) as f64;
        }
        let (a0, integral) = (row[0], integral * x);
        (a0 + h * integral, speed, slope / h)
    }

    /// The number of intervals of segment `i` (1 unless refined).
    #[cfg(test)]
    pub fn intervals(&self, i: usize) -> usize {
        let block = &self.blocks[i / BLOCK];
        (block.offsets[i % BLOCK + 1] - block.offsets[i % BLOCK]) as usize
    }
}

impl ArcBlock {
    /// The tables of the segments in `range` (at most [`BLOCK`] of them; offsets relative to
    /// this block).
    fn tabulate(
        range: std::ops::Range<usize>,
        speeds: &impl Fn(usize, &[f64; NODES]) -> [f64; NODES],
        pairs: &impl Fn(usize, &[f64; NODES]) -> [[f64; NODES]; 2],
        speed: &impl Fn(usize, f64) -> f64,
        ends: &impl Fn(usize) -> (f64, f64),
    ) -> Self {
        let nodes = GAUSS.map(|(x, _)| x);
        let end = range.end;
        // The first interval's node values of the next segment, when computed with this one's.
        let mut next: Option<[f64; NODES]> = None;
        let vinv = vandermonde_inverse();
        let segments = range.len();
        let mut t = ArcBlock {
            offsets: Vec::with_capacity(segments + 1),
            breaks: Vec::with_capacity(segments),
            data: Vec::with_capacity(segments),
            totals: Vec::with_capacity(segments),
        };
        let mut stack: Vec<Piece> = Vec::new();
        // At most 2^MAX_REFINE_DEPTH intervals per segment, 2²⁴ per block: the count fits u32.
        let offset = |t: &ArcBlock| u32::try_from(t.data.len()).expect("a block has fewer than 2³² intervals");
        for i in range {
            t.offsets.push(offset(&t));
            let speed = |s: f64| speed(i, s);
            let speeds = |s: &[f64; NODES]| speeds(i, s);
            let (first, last) = ends(i);
            // The whole segment is the first interval (module doc); it carries the exact speeds
            // at its ends, which its degree-4 polynomial (fitted at the interior Gauss nodes)
            // must reproduce. Pieces are refined depth-first, left to right, so intervals come
            // out in order.
            let f = match next.take() {
                Some(f) => f,
                None if i + 1 < end => {
                    let [f, g] = pairs(i, &nodes);
                    next = Some(g);
                    f
                }
                None => speeds(&nodes),
            };
            let (f, estimate) = (SVector::<f64, NODES>::from(f), gauss_rule(&f));
            stack.push(Piece { a: 0.0, b: 1.0, f, integral: estimate, sa: first, sb: last, depth: 0 });
            // Speed error allowed: its integral over the segment stays below the tolerance of S.
            let tol = ARC_REFINE_TOLERANCE * f64::max(estimate, f64::MIN_POSITIVE);
            let mut acc = 0.0;
            while let Some(p) = stack.pop() {
                let c = vinv * p.f;
                let at_end = c.sum();
                if p.depth < MAX_REFINE_DEPTH && ((c[0] - p.sa).abs() > tol || (at_end - p.sb).abs() > tol) {
                    let m = 0.5 * (p.a + p.b);
                    let sm = speed(m);
                    let (fl, il) = gauss(&speeds, p.a, m);
                    let (fr, ir) = gauss(&speeds, m, p.b);
                    stack.push(Piece { a: m, b: p.b, f: fr, integral: ir, sa: sm, sb: p.sb, depth: p.depth + 1 });
                    stack.push(Piece { a: p.a, b: m, f: fl, integral: il, sa: p.sa, sb: sm, depth: p.depth + 1 });
                    continue;
                }
                t.breaks.push(p.a);
                let mut row = [acc; NODES + 1];
                row[1..].copy_from_slice(c.as_slice());
                t.data.push(row);
                acc += p.integral;
            }
            t.totals.push(acc);
        }
        t.offsets.push(offset(&t));
        // Refined segments grew the interval arrays past their first capacity (by doubling):
        // give the excess back.
        t.breaks.shrink_to_fit();
        t.data.shrink_to_fit();
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quartic_speed_takes_one_interval_and_curvier_ones_are_refined() {
        // A quartic speed is reproduced exactly by one interval: integral 1 + 0.15 + 0.04.
        let quartic = |s: f64| 1.0 + 0.3 * s + 0.2 * s.powi(4);
        // A fast-varying smooth speed, 1 + 0.3 sin(2s): integral 1 + 0.15 (1 − cos 2).
        let wavy = |s: f64| 1.0 + 0.3 * (2.0 * s).sin();
        // A kink (the angular velocity passing through zero): |s − 0.3|, integral 0.29.
        let kink = |s: f64| (s - 0.3f64).abs();
        let speed = |i: usize, s: f64| [quartic, wavy, kink][i](s);
        let t = ArcTables::new(
            3,
            |i, s| s.map(|s| speed(i, s)),
            |i, s| [s.map(|s| speed(i, s)), s.map(|s| speed(i + 1, s))],
            speed,
            |i| (speed(i, 0.0), speed(i, 1.0)),
        );
        assert_eq!(t.intervals(0), 1);
        assert!(t.intervals(1) > 1 && t.intervals(2) > 1, "{} {}", t.intervals(1), t.intervals(2));
        let totals: Vec<f64> = t.totals().collect();
        assert!((totals[0] - 1.19).abs() < 1e-14);
        assert!((totals[1] - (1.0 + 0.15 * (1.0 - 2f64.cos()))).abs() < 1e-12);
        assert!((totals[2] - 0.29).abs() < ARC_FRACTION_ACCURACY * 0.29, "{}", totals[2]);
        // Along the kinked segment: A(s) = 0.3 s − s²/2 below 0.3.
        let (a, da) = t.at(2, 0.2);
        assert!((a - (0.06 - 0.02)).abs() < 1e-9 && (da - 0.1).abs() < 1e-6, "{a} {da}");
        assert!((t.at(2, 1.0).0 - totals[2]).abs() < 1e-15);
        // The second derivative: the quartic's exactly, 0.3 + 0.8 s³; elsewhere the central
        // difference of the tabulated speed (inside an interval, away from breaks).
        for (i, s) in [(0, 0.37), (0, 0.9), (1, 0.41), (2, 0.71)] {
            let (a, da, dda) = t.at2(i, s);
            assert_eq!((a, da), t.at(i, s));
            let h = 1e-6;
            let fd = (t.at(i, s + h).1 - t.at(i, s - h).1) / (2.0 * h);
            assert!((dda - fd).abs() < 1e-6 * fd.abs().max(1.0), "segment {i} at {s}: {dda} vs {fd}");
        }
        assert!((t.at2(0, 0.5).2 - (0.3 + 0.8 * 0.125)).abs() < 1e-12);
    }
}
