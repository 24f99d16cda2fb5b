//! scipy's own constructions, reproduced for the drop-in `kinspline.scipy`: `RotationSpline`
//! (a cubic rotation vector per segment in the chart of the segment's *first* key, angular
//! rates at the interior keys from the continuity of the angular acceleration, the end rates
//! fixed at the first and last segments' mean rates) and `Slerp`.
//!
//! Source: scipy.spatial.transform `_rotation_spline.py` (scipy 1.14; the construction is that
//! of Barfoot, *State Estimation for Robotics*, 2017, §7.1 Jacobians), re-derived here: on
//! segment i, `R(τ) = Rᵢ exp(r(τ))`, `r(0) = 0`, `r(Δᵢ) = ρᵢ = log(Rᵢ⁻¹Rᵢ₊₁)`, `ṙ(0) = ωᵢ`,
//! `ṙ(Δᵢ) = A(ρᵢ) ωᵢ₊₁` with `A = J_r⁻¹`; `ω̇` continuous at key i+1 gives
//! `(2/Δᵢ) A⁻¹(ρᵢ) ωᵢ + 4(1/Δᵢ + 1/Δᵢ₊₁) ωᵢ₊₁ + (2/Δᵢ₊₁) A(ρᵢ₊₁) ωᵢ₊₂ = 6(ρᵢ/Δᵢ² + ρᵢ₊₁/Δᵢ₊₁²) − β(ρᵢ, ṙᵢ(Δᵢ))`,
//! whose non-linear term β is iterated as scipy does (same start, same stopping rule, same
//! iteration limit), so the result equals scipy's to rounding. The block-tridiagonal system is
//! solved by block elimination (diagonally dominant: `4(1/Δᵢ + 1/Δᵢ₊₁)` against `2/Δ` blocks of
//! norm ≈ 1), where scipy uses a banded LU; the two agree to rounding.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// scipy's `RotationSpline.MAX_ITER`: the iteration limit of the non-linear term.
pub const SCIPY_MAX_ITER: usize = 10;
/// scipy's `RotationSpline.TOL`: the iteration stops when every rate component changes by less
/// than `TOL (1 + |ω|)`.
pub const SCIPY_TOL: f64 = 1e-9;
/// Below this rotation-vector norm scipy switches its Jacobian coefficients to their Taylor
/// series (`_rotation_spline.py`); the same threshold keeps the results equal to scipy's.
const SCIPY_SERIES_NORM: f64 = 1e-4;
/// Below this angle scipy's `as_rotvec`/`from_rotvec` use Taylor series (`_rotation.pyx`).
const SCIPY_ROTVEC_SERIES_ANGLE: f64 = 1e-3;

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// scipy's `as_rotvec` of a quaternion (the shorter way round).
pub fn as_rotvec(q: &Quaternion<f64>) -> Vector3<f64> {
    let q = if q.w < 0.0 { -q } else { *q };
    let v = q.imag();
    let angle = 2.0 * v.norm().atan2(q.w);
    let scale = if angle <= SCIPY_ROTVEC_SERIES_ANGLE {
        2.0 + angle * angle / 12.0 + 7.0 * angle.powi(4) / 2880.0
    } else {
        angle / (angle / 2.0).sin()
    };
    v * scale
}

/// scipy's `from_rotvec`.
pub fn from_rotvec(r: &Vector3<f64>) -> UnitQuaternion<f64> {
    let angle = r.norm();
    let scale = if angle <= SCIPY_ROTVEC_SERIES_ANGLE {
        0.5 - angle * angle / 48.0 + angle.powi(4) / 3840.0
    } else {
        (angle / 2.0).sin() / angle
    };
    UnitQuaternion::new_unchecked(Quaternion::from_parts((angle / 2.0).cos(), r * scale))
}

/// `A(r) = J_r⁻¹(r)`: angular rate → rotation-vector derivative (scipy's
/// `_angular_rate_to_rotvec_dot_matrix`).
fn rate_to_rotvec_dot(r: &Vector3<f64>) -> Matrix3<f64> {
    let n = r.norm();
    let k =
        if n > SCIPY_SERIES_NORM { (1.0 - 0.5 * n / (0.5 * n).tan()) / (n * n) } else { 1.0 / 12.0 + n * n / 720.0 };
    let s = skew(r);
    Matrix3::identity() + s * 0.5 + s * s * k
}

/// `J_r(r)`: rotation-vector derivative → angular rate (scipy's
/// `_rotvec_dot_to_angular_rate_matrix`).
fn rotvec_dot_to_rate(r: &Vector3<f64>) -> Matrix3<f64> {
    let n = r.norm();
    let (k1, k2) = if n > SCIPY_SERIES_NORM {
        ((1.0 - n.cos()) / (n * n), (n - n.sin()) / (n * n * n))
    } else {
        (0.5 - n * n / 24.0, 1.0 / 6.0 - n * n / 120.0)
    };
    let s = skew(r);
    Matrix3::identity() - s * k1 + s * s * k2
}

/// `dJ_r(r)[ṙ] ṙ`, the non-linear part of the angular acceleration (scipy's
/// `_angular_acceleration_nonlinear_term`).
fn nonlinear_term(r: &Vector3<f64>, rd: &Vector3<f64>) -> Vector3<f64> {
    let n = r.norm();
    let dp = r.dot(rd);
    let cp = r.cross(rd);
    let ccp = r.cross(&cp);
    let dccp = rd.cross(&cp);
    let (k1, k2, k3) = if n > SCIPY_SERIES_NORM {
        (
            (-n * n.sin() - 2.0 * (n.cos() - 1.0)) / n.powi(4),
            (-2.0 * n + 3.0 * n.sin() - n * n.cos()) / n.powi(5),
            (n - n.sin()) / n.powi(3),
        )
    } else {
        (1.0 / 12.0 - n * n / 180.0, -1.0 / 60.0 + n * n / 12604.0, 1.0 / 6.0 - n * n / 120.0)
    };
    (cp * k1 + ccp * k2) * dp + dccp * k3
}

/// Why a drop-in construction failed (the Python layer raises scipy's `ValueError` for the
/// argument checks before it gets here).
#[derive(Debug)]
pub enum ChartError {
    /// A block of the linear system has no inverse (only with degenerate input).
    Singular,
}

/// scipy's `searchsorted(times, t, side='right') - 1`, clipped to the segments: PPoly's
/// interval, with extrapolation by the first and last polynomials.
fn segment_right(times: &[f64], t: f64) -> usize {
    let k = times.partition_point(|&x| x <= t);
    k.saturating_sub(1).min(times.len() - 2)
}

/// The rotation spline in scipy's construction.
pub struct StartChartSpline {
    times: Vec<f64>,
    keys: Vec<UnitQuaternion<f64>>,
    /// Per segment: the cubic `c₀τ³ + c₁τ² + c₂τ` (PPoly's coefficient order, `τ = t − tᵢ`).
    coeff: Vec<[Vector3<f64>; 3]>,
}

impl StartChartSpline {
    /// Builds from strictly increasing `times` (≥ 2) and unit `keys` (checked by the caller).
    pub fn new(times: &[f64], keys: &[UnitQuaternion<f64>]) -> Result<Self, ChartError> {
        let n = times.len();
        let dt: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        let rho: Vec<Vector3<f64>> =
            keys.windows(2).map(|k| as_rotvec(&(k[0].inverse().into_inner() * k[1].into_inner()))).collect();
        let mut rates: Vec<Vector3<f64>> = rho.iter().zip(&dt).map(|(r, d)| r / *d).collect();
        let (start_rates, end_dots) =
            if n == 2 { (rates.clone(), rates.clone()) } else { solve_rates(&dt, &mut rates, &rho)? };
        let coeff = (0..n - 1)
            .map(|i| {
                let (d, r, w0, v1) = (dt[i], rho[i], start_rates[i], end_dots[i]);
                [(-r * 2.0 + w0 * d + v1 * d) / (d * d * d), (r * 3.0 - w0 * (2.0 * d) - v1 * d) / (d * d), w0]
            })
            .collect();
        Ok(StartChartSpline { times: times.to_vec(), keys: keys.to_vec(), coeff })
    }

    /// `(r, ṙ, r̈)` of the segment of `t` (extrapolating beyond the ends, as scipy's PPoly).
    fn jet(&self, t: f64) -> (usize, Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let i = segment_right(&self.times, t);
        let [a, b, c] = self.coeff[i];
        let x = t - self.times[i];
        let r = ((a * x + b) * x + c) * x;
        let rd = (a * (3.0 * x) + b * 2.0) * x + c;
        let rdd = a * (6.0 * x) + b * 2.0;
        (i, r, rd, rdd)
    }

    /// The orientation at `t`: `Rᵢ exp(r)`.
    pub fn rotation(&self, t: f64) -> UnitQuaternion<f64> {
        let (i, r, _, _) = self.jet(t);
        self.keys[i] * from_rotvec(&r)
    }

    /// scipy's angular rate (order 1): `J_r(r) ṙ`.
    pub fn rate(&self, t: f64) -> Vector3<f64> {
        let (_, r, rd, _) = self.jet(t);
        rotvec_dot_to_rate(&r) * rd
    }

    /// scipy's angular acceleration (order 2): `J_r(r) r̈ + dJ_r(r)[ṙ] ṙ`.
    pub fn acceleration(&self, t: f64) -> Vector3<f64> {
        let (_, r, rd, rdd) = self.jet(t);
        rotvec_dot_to_rate(&r) * rdd + nonlinear_term(&r, &rd)
    }
}

/// The rates at the segments' starts and the rotation-vector derivatives at their ends.
type RatesAndDots = (Vec<Vector3<f64>>, Vec<Vector3<f64>>);

/// scipy's `_solve_for_angular_rates`: returns the rates at the segments' starts and the
/// rotation-vector derivatives at their ends. `rates[k]` holds the current `ω_{k+1}`; its last
/// entry is the fixed end rate.
fn solve_rates(dt: &[f64], rates: &mut [Vector3<f64>], rho: &[Vector3<f64>]) -> Result<RatesAndDots, ChartError> {
    let segments = dt.len();
    let m = segments - 1; // interior keys
    let first = rates[0];
    let a: Vec<Matrix3<f64>> = rho.iter().map(rate_to_rotvec_dot).collect();
    let a_inv: Vec<Matrix3<f64>> = rho.iter().map(rotvec_dot_to_rate).collect();
    let lower = |k: usize| a_inv[k] * (2.0 / dt[k]);
    let upper = |k: usize| a[k + 1] * (2.0 / dt[k + 1]);
    let diag = |k: usize| 4.0 * (1.0 / dt[k] + 1.0 / dt[k + 1]);
    let mut b0: Vec<Vector3<f64>> =
        (0..m).map(|k| (rho[k] / (dt[k] * dt[k]) + rho[k + 1] / (dt[k + 1] * dt[k + 1])) * 6.0).collect();
    b0[0] -= a_inv[0] * first * (2.0 / dt[0]);
    b0[m - 1] -= a[segments - 1] * rates[segments - 1] * (2.0 / dt[segments - 1]);
    // Block elimination of the constant matrix, once: D'ₖ⁻¹ and Wₖ = Lₖ D'ₖ₋₁⁻¹.
    let mut d_inv = Vec::with_capacity(m);
    let mut w = Vec::with_capacity(m);
    for k in 0..m {
        let mut d = Matrix3::identity() * diag(k);
        if k > 0 {
            let wk: Matrix3<f64> = lower(k) * d_inv[k - 1];
            d -= wk * upper(k - 1);
            w.push(wk);
        } else {
            w.push(Matrix3::zeros());
        }
        d_inv.push(d.try_inverse().ok_or(ChartError::Singular)?);
    }
    let solve = |b: &[Vector3<f64>]| -> Vec<Vector3<f64>> {
        let mut y = b.to_vec();
        for k in 1..m {
            y[k] = y[k] - w[k] * y[k - 1];
        }
        let mut x = vec![Vector3::zeros(); m];
        x[m - 1] = d_inv[m - 1] * y[m - 1];
        for k in (0..m - 1).rev() {
            x[k] = d_inv[k] * (y[k] - upper(k) * x[k + 1]);
        }
        x
    };
    for _ in 0..SCIPY_MAX_ITER {
        let b: Vec<Vector3<f64>> = (0..m).map(|k| b0[k] - nonlinear_term(&rho[k], &(a[k] * rates[k]))).collect();
        let new = solve(&b);
        let converged = new
            .iter()
            .zip(rates.iter())
            .all(|(x, old)| (0..3).all(|c| (x[c] - old[c]).abs() < SCIPY_TOL * (1.0 + x[c].abs())));
        rates[..m].copy_from_slice(&new);
        if converged {
            break;
        }
    }
    let end_dots = (0..segments).map(|k| a[k] * rates[k]).collect();
    let start_rates = std::iter::once(first).chain(rates[..m].iter().copied()).collect();
    Ok((start_rates, end_dots))
}

/// scipy's `Slerp`: `Rᵢ exp(α ρᵢ)` with `α = (t − tᵢ)/Δᵢ`, the segment by
/// `searchsorted(side='left') − 1` (the first key's time in the first segment).
pub struct ScipySlerp {
    times: Vec<f64>,
    keys: Vec<UnitQuaternion<f64>>,
    rho: Vec<Vector3<f64>>,
}

impl ScipySlerp {
    pub fn new(times: &[f64], keys: &[UnitQuaternion<f64>]) -> Self {
        let rho = keys.windows(2).map(|k| as_rotvec(&(k[0].inverse().into_inner() * k[1].into_inner()))).collect();
        ScipySlerp { times: times.to_vec(), keys: keys.to_vec(), rho }
    }

    /// The orientation at `t`, or `None` outside `[t₀, t_last]` (or NaN).
    pub fn rotation(&self, t: f64) -> Option<UnitQuaternion<f64>> {
        let k = self.times.partition_point(|&x| x < t);
        let i = if t == self.times[0] { 0 } else { k.checked_sub(1)? };
        if i >= self.rho.len() {
            return None;
        }
        let alpha = (t - self.times[i]) / (self.times[i + 1] - self.times[i]);
        Some(self.keys[i] * from_rotvec(&(self.rho[i] * alpha)))
    }
}
