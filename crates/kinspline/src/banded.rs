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

/// One row `lower x_{k−1} + diag x_k + upper x_{k+1} (+ extra x_{k±2}) = rhs`. `extra` is the
/// coefficient of `x₂` in row 0 or of `x_{N−2}` in row N (not-a-knot ends), zero elsewhere.
#[derive(Clone, Copy)]
pub(crate) struct Row<B, V> {
    pub lower: B,
    pub diag: B,
    pub upper: B,
    pub extra: B,
    pub rhs: V,
}

/// Solves the block-tridiagonal system (with the optional `extra` entries of the first and last
/// rows eliminated first). Returns `None` on a singular pivot.
pub(crate) fn solve<B, V>(mut rows: Vec<Row<B, V>>) -> Option<Vec<V>>
where
    B: Block<V>,
    V: Copy + Add<Output = V> + Sub<Output = V> + Mul<f64, Output = V>,
{
    let n = rows.len();
    if n == 0 {
        return Some(Vec::new());
    }
    if n >= 3 && !rows[0].extra.is_zero() {
        // Row 0 has `extra · x₂`; row 1 is `L₁x₀ + D₁x₁ + U₁x₂ = r₁`: subtract E₀U₁⁻¹·row 1.
        let e = rows[0].extra;
        let f = e.compose(&rows[1].upper.try_inverse()?);
        let r1 = rows[1];
        rows[0].diag = rows[0].diag.minus(&f.compose(&r1.lower));
        rows[0].upper = rows[0].upper.minus(&f.compose(&r1.diag));
        rows[0].rhs = rows[0].rhs - f.apply(&r1.rhs);
    }
    if n >= 3 && !rows[n - 1].extra.is_zero() {
        // Row N has `extra · x_{N−2}`; row N−1 is `L x_{N−2} + D x_{N−1} + U x_N`.
        let e = rows[n - 1].extra;
        let f = e.compose(&rows[n - 2].lower.try_inverse()?);
        let rm = rows[n - 2];
        rows[n - 1].diag = rows[n - 1].diag.minus(&f.compose(&rm.upper));
        rows[n - 1].lower = rows[n - 1].lower.minus(&f.compose(&rm.diag));
        rows[n - 1].rhs = rows[n - 1].rhs - f.apply(&rm.rhs);
    }
    // Forward elimination.
    for k in 1..n {
        let m = rows[k].lower.compose(&rows[k - 1].diag.try_inverse()?);
        let prev = rows[k - 1];
        rows[k].diag = rows[k].diag.minus(&m.compose(&prev.upper));
        rows[k].rhs = rows[k].rhs - m.apply(&prev.rhs);
    }
    // Back substitution.
    let mut x = vec![rows[n - 1].rhs; n];
    x[n - 1] = rows[n - 1].diag.try_inverse()?.apply(&rows[n - 1].rhs);
    for k in (0..n - 1).rev() {
        x[k] = rows[k].diag.try_inverse()?.apply(&(rows[k].rhs - rows[k].upper.apply(&x[k + 1])));
    }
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
                extra: if k == 0 {
                    a[0][2]
                } else if k == 4 {
                    a[4][2]
                } else {
                    0.0
                },
                rhs: Vector1::new(b[k]),
            })
            .collect();
        let x = solve(rows).unwrap();
        for (got, want) in x.iter().zip(x_true) {
            assert!((got.x - want).abs() < 1e-13);
        }
    }
}
