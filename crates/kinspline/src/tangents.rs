//! Tangents of the interpolating splines: knot velocities from chords, for any group whose
//! tangent space is a vector space (rotations: `Vector3`, rigid motions: `Vector6`, points).
//!
//! * Non-uniform Catmull–Rom (time-aware): the velocity at key `i` is the spacing-weighted mean of
//!   the two chord rates, `v_i = (Δ_i d_{i−1} + Δ_{i−1} d_i)/(Δ_{i−1} + Δ_i)` with
//!   `d_i = log(x_{i+1} x_i⁻¹)/Δ_i` (Catmull & Rom 1974; the non-uniform form as in the notes §1.4
//!   and §1.5). With uniform spacing it is the uniform Catmull–Rom tangent.
//! * Shoemake's quaternion construction (`Double`/`Bisect` and the 1/3 rule, Shoemake 1985 §4.2)
//!   lives in [`shoemake_controls`].
//! * End conditions: phantom end points by reflection, `x_{−1} = x_0 x_1⁻¹ x_0`, which makes the
//!   end velocity the first chord's rate (the paper's "simple end-point tangent", Kim et al. 1995;
//!   the same rule as numpy-quaternion's squad); natural ends, whose end control point is the
//!   midpoint of the key and the neighbouring control point (zero second derivative); cyclic
//!   wrap-around.
//! * Spacing-robust tangents ([`TangentRule::Span`]): the chord over the two neighbouring
//!   intervals, `v_i = (log(x_{i+1} x_i⁻¹) + log(x_i x_{i−1}⁻¹))/(Δ_{i−1} + Δ_i)` (the
//!   finite-difference tangent of Catmull & Rom's family, Kochanek & Bartels 1984 Eq. 5 with
//!   their parameter adjustment), and a Kochanek–Bartels tension `τ` scaling every velocity by
//!   `1 − τ` (Kochanek & Bartels 1984, Eq. 8–9 with continuity and bias zero).

use std::ops::{Add, Mul};

use nalgebra::UnitQuaternion;

use crate::kernels::slerp;
use crate::slerp::{bisect, double, same_hemisphere};
use crate::Error;

/// How the two ends of an open curve are closed off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EndCondition {
    /// Phantom end points by reflection, `q₋₁ = q₀ q̄₁ q₀` (and `x₋₁ = 2x₀ − x₁`): the end
    /// velocity equals the first (last) chord's rate. The paper's "simple end-point tangent
    /// (Kim 1995)".
    #[default]
    Reflect,
    /// Zero second derivative at the ends ("natural" spline).
    Natural,
    /// Not-a-knot: the first two and the last two segments share one cubic (C² splines only;
    /// needs at least four keys, otherwise natural ends are used).
    NotAKnot,
}

/// How the knot velocities of the C¹ (Catmull–Rom-type) curves are estimated from the chords.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TangentRule {
    /// Non-uniform Catmull–Rom: each chord rate weighted by the *other* interval,
    /// `v_i = (Δ_i d_{i−1} + Δ_{i−1} d_i)/(Δ_{i−1} + Δ_i)`. Exact for quadratics at any spacing,
    /// but a short interval's rate dominates: two keys close in the parameter with different
    /// poses give a huge velocity that the long neighbouring segments then carry.
    #[default]
    Weighted,
    /// Spacing-robust: each chord rate weighted by its *own* interval,
    /// `v_i = (Δ_{i−1} d_{i−1} + Δ_i d_i)/(Δ_{i−1} + Δ_i)`, i.e. the displacement over the two
    /// intervals divided by their length. Bounded by the neighbouring displacements whatever the
    /// spacing (the control points stay within a third of the chords, as with the paper's
    /// uniform tangents), and C¹ in the real parameter.
    Span,
    /// [`TangentRule::Weighted`] while the two intervals' ratio `r = max/min` is at most
    /// [`SPACING_GUARD`] (uneven but smooth sampling: a missing frame, timing jitter), blended
    /// towards [`TangentRule::Span`] beyond: `v = b·v_weighted + (1 − b)·v_span` with
    /// `b = min(1, SPACING_GUARD/r)`. The weighted part then contributes at most
    /// `SPACING_GUARD · Δ_short / Δt_long`, so the velocity stays bounded by the neighbouring
    /// displacements at near-repeated parameter values, and is continuous in the data.
    Guarded,
    /// Each segment takes its own chord at both ends: piecewise slerp for a rotation, piecewise
    /// linear for a vector curve. Only C⁰ (the velocity jumps at the keys), but the least
    /// amplification of noise in the keys of any interpolant: the floor the other candidates
    /// are held to (issue 12). The curves handle it themselves (one velocity per key cannot
    /// express it); `velocities_with` treats it as [`TangentRule::Span`].
    Chord,
    /// [`TangentRule::Chord`] with the corner at every interior key rounded over an eighth of
    /// the shorter neighbouring interval ([`crate::rounded`]): C¹ through every key, and plain
    /// interpolation elsewhere. Like [`TangentRule::Chord`] the curves handle it themselves.
    Rounded,
    /// Rotations: Shoemake's tangent direction (`Bisect(Double(qᵢ₋₁, qᵢ), qᵢ₊₁)`, the paper's
    /// construction on the sphere, Shoemake 1985 §4.2) with Kochanek & Bartels' parameter
    /// adjustment of its length on either side (1984, §4), so that the curve is C¹ in the real
    /// parameter whatever the spacing; with even spacing it is the paper's rotation exactly.
    /// The rotation curve handles it itself; for vector curves (the body origin) it is
    /// [`TangentRule::Span`], the same adjustment of the uniform tangent.
    Bisect,
}

/// Spacing ratio up to which [`TangentRule::Guarded`] is the exact-for-quadratics weighted rule:
/// three covers one or two missing frames between regular ones; a pair of keys three times
/// closer than its neighbour's interval is treated as near-repeated.
pub const SPACING_GUARD: f64 = 3.0;

/// The tangent estimate of the C¹ curves: a rule and a Kochanek–Bartels tension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangents {
    /// How the chords are combined.
    pub rule: TangentRule,
    /// Kochanek–Bartels tension `τ ∈ [0, 1]`: every velocity is scaled by `1 − τ` (`τ = 1` rests
    /// at every key). Shrinking the tangents damps the overshoot that noisy keys cause.
    pub tension: f64,
}

impl Tangents {
    /// Non-uniform Catmull–Rom without tension (the time-aware tangents).
    pub const CATMULL_ROM: Tangents = Tangents { rule: TangentRule::Weighted, tension: 0.0 };

    /// Piecewise slerp / linear interpolation ([`TangentRule::Chord`]).
    pub const CHORD: Tangents = Tangents { rule: TangentRule::Chord, tension: 0.0 };

    /// Piecewise slerp / linear interpolation with rounded corners ([`TangentRule::Rounded`]).
    pub const ROUNDED: Tangents = Tangents { rule: TangentRule::Rounded, tension: 0.0 };

    /// Spacing-robust tangents with the given tension.
    pub const fn span(tension: f64) -> Tangents {
        Tangents { rule: TangentRule::Span, tension }
    }

    /// Guarded tangents ([`TangentRule::Guarded`]) with the given tension.
    pub const fn guarded(tension: f64) -> Tangents {
        Tangents { rule: TangentRule::Guarded, tension }
    }

    /// Shoemake's tangent directions, adjusted to the spacing ([`TangentRule::Bisect`]).
    pub const BISECT: Tangents = Tangents { rule: TangentRule::Bisect, tension: 0.0 };
}

impl Default for Tangents {
    fn default() -> Self {
        Self::CATMULL_ROM
    }
}

/// The time-aware Catmull–Rom velocities ([`velocities_with`] and [`Tangents::CATMULL_ROM`]).
#[cfg(test)]
pub(crate) fn catmull_rom_velocities<T>(
    chord: impl Fn(usize) -> T,
    h: &[f64],
    closed: bool,
    stationary: &[bool],
    zero: T,
) -> Vec<T>
where
    T: Copy + Add<Output = T> + Mul<f64, Output = T>,
{
    velocities_with(chord, h, closed, stationary, zero, Tangents::CATMULL_ROM)
}

/// Velocities at the knots from the chord rates `chord(i) = log(x_{i+1} x_i⁻¹)/h_i` of the
/// `h.len()` segments (a function, so that no array of them need be stored).
///
/// `closed` wraps around (the last key repeats the first); `stationary[i]` marks segment `i` as
/// a stationary one: the velocity at both its ends is set to zero, so the curve rests there.
/// Natural ends are not handled here (they are a property of the control points, see
/// [`natural_end_controls`]); for them the reflected velocity is returned at the ends.
/// The tangent estimate is `tangents` (rule and tension).
pub(crate) fn velocities_with<T>(
    chord: impl Fn(usize) -> T,
    h: &[f64],
    closed: bool,
    stationary: &[bool],
    zero: T,
    tangents: Tangents,
) -> Vec<T>
where
    T: Copy + Add<Output = T> + Mul<f64, Output = T>,
{
    let n = h.len(); // segments; knots 0..=n
    let mut v = Vec::with_capacity(n + 1);
    let scale = 1.0 - tangents.tension;
    let weighted = |dl: T, hl: f64, dr: T, hr: f64| match tangents.rule {
        TangentRule::Weighted => (dl * hr + dr * hl) * (scale / (hl + hr)),
        TangentRule::Span | TangentRule::Chord | TangentRule::Rounded | TangentRule::Bisect => {
            (dl * hl + dr * hr) * (scale / (hl + hr))
        }
        TangentRule::Guarded => {
            let b = (SPACING_GUARD * hl.min(hr) / hl.max(hr)).min(1.0);
            (dl * (b * hr + (1.0 - b) * hl) + dr * (b * hl + (1.0 - b) * hr)) * (scale / (hl + hr))
        }
    };
    // Each chord is needed by two knots: carried from one to the next.
    let mut left = chord(0);
    for i in 0..=n {
        let vi = if i > 0 && i < n {
            let right = chord(i);
            let vi = weighted(left, h[i - 1], right, h[i]);
            left = right;
            vi
        } else if closed && n >= 2 {
            weighted(chord(n - 1), h[n - 1], chord(0), h[0])
        } else {
            // The first (last) chord's rate: `left` is chord 0 at the first knot and chord
            // n − 1 at the last.
            left * scale
        };
        v.push(vi);
    }
    for (i, &still) in stationary.iter().enumerate() {
        if still {
            v[i] = zero;
            v[i + 1] = zero;
            if closed && i == 0 {
                v[n] = zero;
            }
            if closed && i + 1 == n {
                v[0] = zero;
            }
        }
    }
    v
}

/// The inner control quaternions of a Bézier rotation spline, per key `i`: `(aᵢ, bᵢ)`, so that
/// segment `i` has the controls `[qᵢ, aᵢ, bᵢ₊₁, qᵢ₊₁]` (half the memory of storing the four per
/// segment).
pub(crate) type KeyControls = Vec<(UnitQuaternion<f64>, UnitQuaternion<f64>)>;

/// Natural end controls for a quaternion Bézier spline through the keys `q`: `a₀ = (q₀ : b₁)_{½}`
/// and `b_N = (q_N : a_{N−1})_{½}` (zero second derivative at the ends; `splines` documentation,
/// "end-conditions-natural").
pub(crate) fn natural_end_controls(q: &[UnitQuaternion<f64>], controls: &mut KeyControls) {
    let n = controls.len() - 1;
    if n < 2 {
        return;
    }
    controls[0].0 = slerp(&q[0], &controls[1].1, 0.5);
    controls[n].1 = slerp(&q[n], &controls[n - 1].0, 0.5);
}

/// Shoemake's control quaternions (Shoemake 1985 §4.2, as used by Coburn & Crisco, Fig. 1):
/// `aₙ = Bisect(Double(qₙ₋₁, qₙ), qₙ₊₁)`, `bₙ = Double(aₙ, qₙ)`, then the 1/3 rule
/// `aₙ ← (qₙ : aₙ)_{⅓}`, `bₙ ← (qₙ : bₙ)_{⅓}`. Returns, per key, `(aₙ, bₙ)` ([`KeyControls`]).
/// Ends: reflection (`a₀ = (q₀ : q₁)_{⅓}`) unless `closed`; the caller applies natural ends.
pub(crate) fn shoemake_controls(
    q: &[UnitQuaternion<f64>],
    closed: bool,
    stationary: &[bool],
) -> Result<KeyControls, Error> {
    let n = q.len() - 1;
    let third = 1.0 / 3.0;
    // The keys are independent (on all threads when long); the first degenerate one is reported.
    let degenerate = std::sync::atomic::AtomicUsize::new(usize::MAX);
    let mut c = crate::parallel::map_indices(n + 1, |i| {
        let prev = if i > 0 {
            Some(q[i - 1])
        } else if closed && n >= 2 {
            Some(same_hemisphere(&q[n - 1], &q[0]))
        } else {
            None
        };
        let next = if i < n {
            Some(q[i + 1])
        } else if closed && n >= 2 {
            Some(same_hemisphere(&q[1], &q[n]))
        } else {
            None
        };
        match (prev, next) {
            (Some(p), Some(nx)) => match bisect(&double(&p, &q[i]), &nx) {
                Some(full) => {
                    let back = double(&full, &q[i]);
                    (slerp(&q[i], &full, third), slerp(&q[i], &back, third))
                }
                None => {
                    degenerate.fetch_min(i, std::sync::atomic::Ordering::Relaxed);
                    (q[i], q[i])
                }
            },
            // Reflected phantom point: a₀ = (q₀ : q₁)_{⅓}, b_N = (q_N : q_{N−1})_{⅓}.
            (None, Some(nx)) => (slerp(&q[i], &nx, third), q[i]),
            (Some(p), None) => (q[i], slerp(&q[i], &p, third)),
            (None, None) => (q[i], q[i]),
        }
    });
    let first = degenerate.into_inner();
    if first != usize::MAX {
        return Err(Error::DegenerateTangent { index: first });
    }
    for (i, &still) in stationary.iter().enumerate() {
        if still {
            c[i] = (q[i], q[i]);
            c[i + 1] = (q[i + 1], q[i + 1]);
        }
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn uniform_catmull_rom_is_central_difference() {
        let chords = [Vector3::new(1.0, 0.0, 0.0), Vector3::new(3.0, 0.0, 0.0)];
        let v = catmull_rom_velocities(|i| chords[i], &[1.0, 1.0], false, &[false, false], Vector3::zeros());
        assert_eq!(v[1], Vector3::new(2.0, 0.0, 0.0));
        assert_eq!(v[0], chords[0]);
        assert_eq!(v[2], chords[1]);
    }

    #[test]
    fn non_uniform_weights_favour_the_shorter_interval() {
        // x = t² sampled at 0, 1, 3: exact derivative at t = 1 is 2; the weighted mean is exact
        // for quadratics.
        let chords = [1.0f64, (9.0 - 1.0) / 2.0];
        let v = catmull_rom_velocities(|i| chords[i], &[1.0, 2.0], false, &[false, false], 0.0);
        assert!((v[1] - 2.0).abs() < 1e-15);
    }

    #[test]
    fn span_tangents_stay_bounded_at_a_near_repeated_key() {
        // Keys at 0, 0.01, 1 with displacements 1 and 1: the short interval's rate is 100.
        let chords = [100.0f64, 1.0 / 0.99];
        let h = [0.01, 0.99];
        let still = [false, false];
        let weighted = catmull_rom_velocities(|i| chords[i], &h, false, &still, 0.0);
        let span = velocities_with(|i| chords[i], &h, false, &still, 0.0, Tangents::span(0.0));
        assert!(weighted[1] > 98.0, "the weighted rule takes the short interval's rate");
        assert!((span[1] - 2.0).abs() < 1e-12, "displacement 2 over length 1");
        // Guarded: the weighted rule at a modest ratio, bounded at a near-repeated key.
        let guarded = velocities_with(|i| chords[i], &h, false, &still, 0.0, Tangents::guarded(0.0));
        assert!(guarded[1] < 2.0 + SPACING_GUARD * 1.0 / 0.99 * 1.01, "{}", guarded[1]);
        let even = [1.0f64, 4.0 / 2.0];
        let g = velocities_with(|i| even[i], &[1.0, 2.0], false, &still, 0.0, Tangents::guarded(0.0));
        let w = catmull_rom_velocities(|i| even[i], &[1.0, 2.0], false, &still, 0.0);
        assert_eq!(g, w);
        // Tension scales every velocity, the ends included.
        let tense = velocities_with(|i| chords[i], &h, false, &still, 0.0, Tangents::span(0.6));
        for (a, b) in tense.iter().zip(&span) {
            assert!((a - 0.4 * b).abs() < 1e-12);
        }
    }

    #[test]
    fn stationary_segment_has_zero_end_velocities() {
        let chords = [1.0f64, 0.0, 2.0];
        let v = catmull_rom_velocities(|i| chords[i], &[1.0, 1.0, 1.0], false, &[false, true, false], 0.0);
        assert_eq!((v[1], v[2]), (0.0, 0.0));
        // A stationary first (last) segment of an open curve rests at its own ends only; on a
        // closed curve its outer end is the key shared by the first and the last segment.
        let h = [1.0, 1.0, 1.0];
        let first = [0.0f64, 2.0, 1.0];
        let v = catmull_rom_velocities(|i| first[i], &h, false, &[true, false, false], 0.0);
        assert_eq!(v, [0.0, 0.0, 1.5, 1.0]);
        let last = [1.0f64, 2.0, 0.0];
        let v = catmull_rom_velocities(|i| last[i], &h, false, &[false, false, true], 0.0);
        assert_eq!(v, [1.0, 1.5, 0.0, 0.0]);
        let v = catmull_rom_velocities(|i| last[i], &h, true, &[false, false, true], 0.0);
        assert_eq!((v[0], v[1], v[2], v[3]), (0.0, 1.5, 0.0, 0.0));
    }
}
