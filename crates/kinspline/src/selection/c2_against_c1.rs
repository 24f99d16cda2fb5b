//! The C² rotation against its best C¹ rival at the keys' own spacing: leave-one-out favours the
//! spline with the lowest bias across twice the spacing, the C² one, while at the keys' spacing
//! the keys' noise, which the C² spline amplifies most, can outweigh that bias.

use super::candidates::PLAIN;
use super::clear_win::FEW_FOLDS;
use super::cross_validation::{folds, score_of, Score};
use super::pair_scores::{pair_firsts, PairScores};
use crate::{Error, RotationMode};

/// Keys at each end whose folds the comparison leaves out. The extrapolation assumes each
/// curve's interior order of accuracy; the not-a-knot ends of the C² spline join its first two
/// segments into one cubic, so a key left out among the first three (or two left out together
/// with one of them) is predicted by that end cubic, not by the interior spline; and so at the
/// other end.
pub const END_KEYS: usize = 3;

/// Largest relative difference between a fold's intervals (the two around a left-out key, the
/// three around a left-out pair) and the keys' median interval for the fold to count as evenly
/// spaced. The extrapolation's factors (`at_the_keys_spacing`) are even spacing's: a C¹ curve's
/// squared bias goes as the sixth power of the spacing, so a fold 5 % longer than the rest carries
/// a third more of it (`1.05⁶ = 1.34`), about what the factors `8` and `1/64` can absorb. Keys of
/// a clock-driven capture are evenly spaced to the clock's precision, except around a gap; 10 %
/// gave the same choice on every fresh instance and shared recording measured
/// (docs/validation.md).
pub const EVEN_SPACING: f64 = 0.05;

/// Ratio of a C¹ curve's squared bias with two keys left out together to its squared bias with
/// one left out (`PAIR_SQUARED_BIAS`), and at the keys' own spacing mid-segment
/// (`OWN_SQUARED_BIAS`), on evenly spaced keys. A C¹ Catmull–Rom curve's error in the interior is
/// `O(s³)`, so its square goes as the cube of plain interpolation's bias factor `u(1 − u) s²`
/// ([`MID_SEGMENT_BIAS`](super::MID_SEGMENT_BIAS)): `2³` and `(¼)³`. The C² spline's squared
/// bias, `O(s⁸)`, is neglected against it.
const PAIR_SQUARED_BIAS: f64 = 8.0;
const OWN_SQUARED_BIAS: f64 = 1.0 / 64.0;

/// The advantage in mean square error of a C¹ rotation over the C² one at the keys' own
/// spacing, from its mean advantage with one key left out (`one`) and with two (`two`). Each mean
/// square error is a noise power, the same key noise amplified by weights that do not depend on
/// the spacing ([`NOISE_POWER_RATIO`](super::keys_spacing::NOISE_POWER_RATIO)), plus a squared
/// bias; so the advantage is a constant (the C² spline amplifies the noise most) minus the C¹
/// curve's squared bias, a straight line in it: `d₀ = d₁ − (1 − 1/64)(d₂ − d₁)/(8 − 1)`. Mean
/// squares, not means of absolute errors: noise and bias add in quadrature (`plain_cannot_win`),
/// and the straight line holds for their squares only.
fn at_the_keys_spacing(one: f64, two: f64) -> f64 {
    one - SLOPE * (two - one)
}

/// The weight of `d₂ − d₁` in [`at_the_keys_spacing`].
const SLOPE: f64 = (1.0 - OWN_SQUARED_BIAS) / (PAIR_SQUARED_BIAS - 1.0);

/// The rotation of a choice, `r`, replaced by its best C¹ rival where `r` is a C² rotation and
/// the rival predicts better at the keys' own spacing. Leave-one-out predicts across twice the
/// spacing, where the C² spline's lower bias wins; at the keys' own spacing the keys' noise can
/// dominate, and the C² spline amplifies it most (1.12 against 1.085,
/// [`NOISE_POWER_RATIO`](super::keys_spacing::NOISE_POWER_RATIO)). The recipe:
/// - the rival: the C¹ candidate with the best leave-one-out mean among those the excursion check
///   keeps for the rotation (not plain interpolation, which `plain_at_the_keys_spacing` has
///   already weighed);
/// - the evenly spaced part: over the folds away from the ends ([`END_KEYS`]) whose intervals are
///   even ([`EVEN_SPACING`]), the rival's advantage in mean square error with one key and with two
///   keys left out, extrapolated to the keys' spacing ([`at_the_keys_spacing`]), weighted by the
///   share of the keys' range in even segments;
/// - the rest: the rival's advantage at the other folds away from the ends, as leave-one-out
///   measured it (no extrapolation holds there: across a gap, the long interval, where the C¹
///   curve's bias is largest, dominates the error), weighted by the share of the range in uneven
///   segments;
/// - the rival replaces the C² rotation where the sum is positive: with [`FEW_FOLDS`] folds or
///   more the choice takes the better mean (`pick`).
///
/// Needs [`FEW_FOLDS`] evenly spaced folds, and at least half of the folds away from the ends
/// evenly spaced: on
/// jittered keys (`heavy-tailed-jitter`) neither part's model holds, and with the even folds' model
/// applied to every fold the rival replaced the C² rotation at 7 of 336 fresh instances where it
/// was 1.4–2× behind it at the held-out frames. On the Vicon box at K = 5 (the shared recordings,
/// two gaps covering 5 % of its range) the C² rotation was 5.2 % behind the time-aware one at the
/// held-out frames, and on `fast-spin` (a thrown body turning 18–36° between keys) 2–5 % behind a
/// C¹ rotation at 38 of 336 fresh instances; both now take the C¹ rotation (docs/validation.md,
/// "The C² rotation against its C¹ rival").
pub(super) fn c1_at_the_keys_spacing(
    pairs: &mut PairScores,
    scores: &[Score],
    r: &'static str,
) -> Result<&'static str, Error> {
    let (times, candidates) = (pairs.times(), pairs.candidates());
    let n = times.len();
    let rotation_of = |name: &str| candidates.iter().find(|c| c.0 == name).map(|c| c.1.rotation);
    if folds(n, 1).len() < FEW_FOLDS || rotation_of(r) != Some(RotationMode::C2) {
        return Ok(r);
    }
    let Some(rival) = rival(scores, |name| rotation_of(name) != Some(RotationMode::C2)) else {
        return Ok(r);
    };
    let (Some(one), Some(two)) = (even_folds(times, 1), even_folds(times, 2)) else {
        return Ok(r);
    };
    let two_out = pairs.of(&[r, rival])?;
    let lead = |s: &[Score], kept: &[bool]| -> Option<Vec<f64>> {
        let (c2, c1) = (score_of(s, r)?, score_of(s, rival)?);
        Some(squared_lead(kept, &c2.rotation_folds, &c1.rotation_folds))
    };
    let (Some(d_one), Some(d_two), Some(d_uneven)) =
        (lead(scores, &one.kept), lead(&two_out, &two.kept), lead(scores, &one.uneven))
    else {
        return Ok(r);
    };
    // The even part's verdict, weighted by the share of the range it speaks for, against the C²
    // spline's lead where the keys are not evenly spaced, as leave-one-out measured it there.
    let even = (1.0 - one.uneven_share) * at_the_keys_spacing(mean(&d_one), mean(&d_two));
    Ok(if even + one.uneven_share * mean(&d_uneven) > 0.0 { rival } else { r })
}

/// Mean of `x` (0 if empty).
fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

/// The C¹ candidate with the best leave-one-out rotation among those the excursion check keeps
/// for the rotation, plain interpolation aside; `None` if there is none.
fn rival(scores: &[Score], c1: impl Fn(&str) -> bool) -> Option<&'static str> {
    scores
        .iter()
        .filter(|s| s.name != PLAIN && c1(s.name) && s.excursion.rotation_ok())
        .min_by(|a, b| a.rotation.total_cmp(&b.rotation))
        .map(|s| s.name)
}

/// The folds of runs of `run` keys (1: leave-one-out's, [`folds`]; 2: the pairs of
/// [`PairScores`]) the comparison extrapolates from, those it takes as they are, and the share of
/// the keys' range they cannot speak for.
pub(super) struct EvenFolds {
    /// Away from the ends ([`END_KEYS`]) and evenly spaced ([`EVEN_SPACING`]).
    pub(super) kept: Vec<bool>,
    /// Away from the ends and not evenly spaced.
    pub(super) uneven: Vec<bool>,
    /// The share of the keys' range in segments not evenly spaced.
    pub(super) uneven_share: f64,
}

/// [`EvenFolds`] for runs of `run` keys; `None` where fewer than [`FEW_FOLDS`] are kept, or where
/// the kept are fewer than half of the folds away from the ends.
pub(super) fn even_folds(times: &[f64], run: usize) -> Option<EvenFolds> {
    let n = times.len();
    let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let mut sorted = h.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    let even_segment = |x: &f64| (x / median - 1.0).abs() <= EVEN_SPACING;
    let even = |j: usize| h[j - 1..=j + run - 1].iter().all(even_segment);
    let firsts = if run == 1 { folds(n, 1) } else { pair_firsts(n) };
    let inside: Vec<bool> = firsts.iter().map(|&j| j >= END_KEYS && j + run + END_KEYS <= n).collect();
    let kept: Vec<bool> = firsts.iter().zip(&inside).map(|(&j, &inside)| inside && even(j)).collect();
    let uneven: Vec<bool> = firsts.iter().zip(&inside).map(|(&j, &inside)| inside && !even(j)).collect();
    let count = |v: &[bool]| v.iter().filter(|&&k| k).count();
    let uneven_share = h.iter().filter(|x| !even_segment(x)).sum::<f64>() / h.iter().sum::<f64>();
    (count(&kept) >= FEW_FOLDS && 2 * count(&kept) >= count(&inside)).then_some(EvenFolds {
        kept,
        uneven,
        uneven_share,
    })
}

/// Per fold that is `kept`: the C² curve's squared error (`c2`) minus the C¹ curve's (`c1`).
fn squared_lead(kept: &[bool], c2: &[f64], c1: &[f64]) -> Vec<f64> {
    kept.iter().zip(c2.iter().zip(c1)).filter(|(&k, _)| k).map(|(_, (a, b))| a * a - b * b).collect()
}
