//! Block-tridiagonal linear systems, solved in O(N) by block Gaussian elimination without
//! pivoting (the block Thomas algorithm; Golub & Van Loan, *Matrix Computations*, 4th ed.,
//! §4.5.1). The C² splines reduce to such systems: 3×3 blocks for the rotation spline, scalar
//! blocks (one matrix for every coordinate) for the Euclidean cubic spline.

use std::ops::{Add, Mul, Sub};

use nalgebra::{Matrix3, SVector, Vector3};

/// A block of the system acting on a vector `V`.
pub(crate) trait Block<V>: Copy {
    fn identity() -> Self;
    fn zero() -> Self;
    fn scale(&self, s: f64) -> Self;
    fn apply(&self, v: &V) -> V;
    fn compose(&self, other: &Self) -> Self;
    fn minus(&self, other: &Self) -> Self;
    fn try_inverse(&self) -> Option<Self>;
    fn is_zero(&self) -> bool;
}

/// Smallest pivot magnitude accepted: a block whose determinant (or value) is below this is
/// treated as singular. The systems here are diagonally dominant with pivots of order `1/Δ`,
/// so a pivot this small only arises from non-finite or absurd input.
const MIN_PIVOT: f64 = 1e-300;

impl Block<Vector3<f64>> for Matrix3<f64> {
    fn identity() -> Self {
        Matrix3::identity()
    }
    fn zero() -> Self {
        Matrix3::zeros()
    }
    fn scale(&self, s: f64) -> Self {
        self * s
    }
    fn apply(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self * v
    }
    fn compose(&self, other: &Self) -> Self {
        self * other
    }
    fn minus(&self, other: &Self) -> Self {
        self - other
    }
    fn try_inverse(&self) -> Option<Self> {
        if self.determinant().abs() < MIN_PIVOT {
            return None;
        }
        nalgebra::Matrix3::try_inverse(*self)
    }
    fn is_zero(&self) -> bool {
        self.iter().all(|&x| x == 0.0)
    }
}

impl<const D: usize> Block<SVector<f64, D>> for f64 {
    fn identity() -> Self {
        1.0
    }
    fn zero() -> Self {
        0.0
    }
    fn scale(&self, s: f64) -> Self {
        self * s
    }
    fn apply(&self, v: &SVector<f64, D>) -> SVector<f64, D> {
        v * *self
    }
    fn compose(&self, other: &Self) -> Self {
        self * other
    }
    fn minus(&self, other: &Self) -> Self {
        self - other
    }
    fn try_inverse(&self) -> Option<Self> {
        (self.abs() >= MIN_PIVOT && self.is_finite()).then(|| 1.0 / self)
    }
    fn is_zero(&self) -> bool {
        *self == 0.0
    }
}

/// One row `lower x_{k−1} + diag x_k + upper x_{k+1} = rhs`.
#[derive(Clone, Copy)]
pub(crate) struct Row<B, V> {
    pub lower: B,
    pub diag: B,
    pub upper: B,
    pub rhs: V,
}

/// A block-tridiagonal system with the two corner entries that not-a-knot ends add:
/// `first_extra` is the coefficient of `x₂` in row 0, `last_extra` that of `x_{N−2}` in row N
/// (zero for other ends; kept outside the rows, which would otherwise carry a zero block each).
pub(crate) struct System<B, V> {
    pub rows: Vec<Row<B, V>>,
    pub first_extra: B,
    pub last_extra: B,
}

/// The block elimination of a block-tridiagonal system, kept so that systems with the same
/// matrix and new right-hand sides are solved with matrix–vector products only (the C² rotation
/// spline's fixed-point iteration changes only the right-hand side). Stored in the rows it was
/// made from: `diag` holds the inverse of the eliminated diagonal block, `lower` the elimination
/// multiplier `Lₖ D'ₖ₋₁⁻¹`, `rhs` the original right-hand side.
pub(crate) struct Factored<B, V> {
    rows: Vec<Row<B, V>>,
    /// The multipliers that removed the `extra` entries of the first and last rows.
    first: Option<B>,
    last: Option<B>,
}

impl<B, V> Factored<B, V>
where
    B: Block<V>,
    V: Copy + Add<Output = V> + Sub<Output = V> + Mul<f64, Output = V>,
{
    /// Eliminates the matrix of `system`, its corner entries first. Returns `None` on a singular
    /// pivot.
    pub fn new(system: System<B, V>) -> Option<Self> {
        let System { mut rows, first_extra, last_extra } = system;
        let n = rows.len();
        let (mut first, mut last) = (None, None);
        if n >= 3 && !first_extra.is_zero() {
            // Row 0 has `extra · x₂`; row 1 is `L₁x₀ + D₁x₁ + U₁x₂ = r₁`: subtract E₀U₁⁻¹·row 1.
            let f = first_extra.compose(&rows[1].upper.try_inverse()?);
            let r1 = rows[1];
            rows[0].diag = rows[0].diag.minus(&f.compose(&r1.lower));
            rows[0].upper = rows[0].upper.minus(&f.compose(&r1.diag));
            first = Some(f);
        }
        if n >= 3 && !last_extra.is_zero() {
            // Row N has `extra · x_{N−2}`; row N−1 is `L x_{N−2} + D x_{N−1} + U x_N`.
            let f = last_extra.compose(&rows[n - 2].lower.try_inverse()?);
            let rm = rows[n - 2];
            rows[n - 1].diag = rows[n - 1].diag.minus(&f.compose(&rm.upper));
            rows[n - 1].lower = rows[n - 1].lower.minus(&f.compose(&rm.diag));
            last = Some(f);
        }
        if n > 0 {
            rows[0].diag = rows[0].diag.try_inverse()?;
            rows[0].lower = B::zero();
        }
        for k in 1..n {
            let m = rows[k].lower.compose(&rows[k - 1].diag);
            let d = rows[k].diag.minus(&m.compose(&rows[k - 1].upper));
            rows[k].diag = d.try_inverse()?;
            rows[k].lower = m;
        }
        Some(Factored { rows, first, last })
    }

    /// The right-hand side of row `k` of the system it was made from.
    #[inline]
    pub fn rhs(&self, k: usize) -> V {
        self.rows[k].rhs
    }

    /// The solution for right-hand sides `rhs` (one per row), written into `x`.
    pub fn solve_into(&self, rhs: &[V], x: &mut Vec<V>) {
        let n = rhs.len();
        x.clear();
        x.extend_from_slice(rhs);
        if n == 0 {
            return;
        }
        if let Some(f) = &self.first {
            x[0] = x[0] - f.apply(&rhs[1]);
        }
        if let Some(f) = &self.last {
            x[n - 1] = x[n - 1] - f.apply(&rhs[n - 2]);
        }
        for k in 1..n {
            x[k] = x[k] - self.rows[k].lower.apply(&x[k - 1]);
        }
        x[n - 1] = self.rows[n - 1].diag.apply(&x[n - 1]);
        for k in (0..n - 1).rev() {
            x[k] = self.rows[k].diag.apply(&(x[k] - self.rows[k].upper.apply(&x[k + 1])));
        }
    }
}

/// Solves the block-tridiagonal system (its corner entries eliminated first). Returns `None` on
/// a singular pivot.
pub(crate) fn solve<B, V>(system: System<B, V>) -> Option<Vec<V>>
where
    B: Block<V>,
    V: Copy + Add<Output = V> + Sub<Output = V> + Mul<f64, Output = V>,
{
    let rhs: Vec<V> = system.rows.iter().map(|r| r.rhs).collect();
    let mut x = Vec::with_capacity(rhs.len());
    Factored::new(system)?.solve_into(&rhs, &mut x);
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    #[test]
    fn solves_a_scalar_system_with_extra_entries() {
        // Dense check of a 5×5 system with not-a-knot-style corner entries.
        let a = [
            [4.0, 1.0, 0.5, 0.0, 0.0],
            [1.0, 4.0, 1.0, 0.0, 0.0],
            [0.0, 1.0, 4.0, 1.0, 0.0],
            [0.0, 0.0, 1.0, 4.0, 1.0],
            [0.0, 0.0, -0.3, 2.0, 5.0],
        ];
        let x_true = [1.0, -2.0, 0.5, 3.0, -1.0];
        let b: Vec<f64> = a.iter().map(|r| r.iter().zip(&x_true).map(|(p, q)| p * q).sum()).collect();
        let rows: Vec<Row<f64, Vector1<f64>>> = (0..5)
            .map(|k| Row {
                lower: if k > 0 { a[k][k - 1] } else { 0.0 },
                diag: a[k][k],
                upper: if k < 4 { a[k][k + 1] } else { 0.0 },
                rhs: Vector1::new(b[k]),
            })
            .collect();
        let rows = System { rows, first_extra: a[0][2], last_extra: a[4][2] };
        let x = solve(rows).unwrap();
        for (got, want) in x.iter().zip(x_true) {
            assert!((got.x - want).abs() < 1e-13);
        }
    }
}
