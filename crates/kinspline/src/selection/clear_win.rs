//! The rule of one part (rotation or translation) on noisy scores: with few folds the robust
//! family unless another candidate wins clearly, and plain interpolation unless a spline beats
//! it clearly, by a paired test on the per-fold errors.

use super::candidates::{is_robust, PLAIN};
use super::cross_validation::Score;
use crate::excursion::Excursion;

/// Below this many left-out keys the leave-one-out means are too uncertain to be compared
/// directly (one fold sways the mean: with ten folds its standard error is already a third of
/// the per-fold spread), so the robust family is preferred unless another candidate wins
/// clearly ([`CLEAR_WIN`]); from this many on, the best mean is taken.
pub const FEW_FOLDS: usize = 10;

/// With fewer than [`FEW_FOLDS`] left-out keys, a candidate outside the robust family replaces
/// the robust choice only if its mean leave-one-out error is lower by more than this many
/// standard errors of the paired per-fold differences (a one-sided ~69 % confidence for a
/// normal difference): a candidate better on every fold passes, a win that one lucky fold
/// makes against the others does not.
pub const CLEAR_WIN: f64 = 0.5;

/// Whether `a`'s per-fold errors are lower than `b`'s by more than [`CLEAR_WIN`] standard errors
/// of the paired differences (a paired one-sided test).
pub fn wins_clearly(a: &[f64], b: &[f64]) -> bool {
    let k = a.len();
    if k == 0 || k != b.len() {
        return false;
    }
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let (mean, var) = mean_and_variance(&d);
    mean < 0.0 && -mean > CLEAR_WIN * (var / k as f64).sqrt()
}

/// The mean of `d` and its sample variance (zero with one value); `d` not empty.
pub(super) fn mean_and_variance(d: &[f64]) -> (f64, f64) {
    let k = d.len() as f64;
    let mean = d.iter().sum::<f64>() / k;
    let var = if d.len() > 1 { d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (k - 1.0) } else { 0.0 };
    (mean, var)
}

/// The rule of one part (rotation or translation): the best mean; with fewer than
/// [`FEW_FOLDS`] folds, the robust family's best mean unless a candidate outside the family beats
/// it clearly ([`wins_clearly`]), and among those the best mean.
///
/// Only candidates whose curve stays near the geodesic between the keys for that part (`eligible`,
/// [`crate::excursion`]) compete; if none does, all do. When `tested` (at least [`FEW_FOLDS`]
/// left-out keys test the curve inside a segment,
/// [`folds_inside_segments`](super::untested_segments::folds_inside_segments)), a candidate the
/// check excluded competes again if the best of all beats the best eligible one clearly
/// ([`overrules_the_excursion`]).
///
/// Whatever the number of folds, the pick replaces plain interpolation (`rounded`, the floor's
/// C¹ stand-in) only if it beats it clearly ([`wins_clearly`]): a mean lower by less than the
/// noise of the folds is no evidence that a spline predicts better between the keys, where the
/// spacing is half the left-out keys' (on noisy capture the ranking at doubled spacing can flip
/// at the keys' own). A stricter margin, two standard errors, was tried: it kept plain
/// interpolation on more noisy-capture seeds but also on the gappy OptiTrack arm, whose rotation
/// it made 2.7 % worse (0.9306° against 0.9063°), so the margin is [`CLEAR_WIN`]'s.
pub(super) fn pick(
    scores: &[Score],
    part: fn(&Score) -> (f64, &[f64]),
    eligible: fn(&Excursion) -> bool,
    tested: bool,
) -> Option<&Score> {
    let best = pick_among(scores, part, eligible, tested)?;
    let plain = scores.iter().find(|s| s.name == PLAIN);
    match plain {
        Some(p) if best.name != p.name && !wins_clearly(part(best).1, part(p).1) => Some(p),
        _ => Some(best),
    }
}

/// [`pick`] before the comparison with plain interpolation.
fn pick_among(
    scores: &[Score],
    part: fn(&Score) -> (f64, &[f64]),
    eligible: fn(&Excursion) -> bool,
    tested: bool,
) -> Option<&Score> {
    let by_mean = |a: &&Score, b: &&Score| part(a).0.total_cmp(&part(b).0);
    let mut pool: Vec<&Score> = scores.iter().filter(|s| eligible(&s.excursion)).collect();
    if pool.is_empty() {
        pool = scores.iter().collect();
    }
    if tested && overrules_the_excursion(scores, &pool, part) {
        pool = scores.iter().collect();
    }
    let few = pool.first().is_some_and(|s| s.rotation_folds.len() < FEW_FOLDS);
    if !few {
        return pool.into_iter().min_by(by_mean);
    }
    let base = pool.iter().copied().filter(|s| is_robust(s.name)).min_by(by_mean);
    let Some(base) = base else { return pool.into_iter().min_by(by_mean) };
    pool.into_iter()
        .filter(|s| !is_robust(s.name) && wins_clearly(part(s).1, part(base).1))
        .min_by(by_mean)
        .or(Some(base))
}

/// Whether leave-one-out's evidence overrules the excursion check ([`crate::excursion`]): the
/// best mean of all candidates beats the best of those the check kept (`kept`) clearly
/// ([`wins_clearly`]). The check guards what leave-one-out cannot see, the long segments around
/// a near-repeated pair when the left-out keys are the pair's members; it flags a short interval
/// whose pose changes fast against its neighbours', which measurement noise over a short
/// interval of a continuous motion imitates. When many left-out keys test segments' insides
/// ([`pick`]'s `tested`), a clear win is evidence the check cannot outweigh. Heavy-tailed
/// timing jitter of noisy capture (`families seeds`: `heavy-tailed-jitter` at 103000, 107004,
/// 107005, 109003 and 115005, 47 left-out keys) had the C² and time-aware rotations excluded
/// (excursions 0.90–0.93 of the step nearby) while leave-one-out had them 2–3× better than the
/// Shoemake or guarded rotation left, which were then 1.8–4.2× behind the best fixed
/// configuration at the held-out frames; overruled, 1.00–1.12×. No CT-like instance of the 13
/// fresh seed sets changed: their series have at most ten left-out keys, most beside a twin.
fn overrules_the_excursion(scores: &[Score], kept: &[&Score], part: fn(&Score) -> (f64, &[f64])) -> bool {
    let by_mean = |a: &&Score, b: &&Score| part(a).0.total_cmp(&part(b).0);
    match (scores.iter().min_by(by_mean), kept.iter().copied().min_by(by_mean)) {
        (Some(a), Some(k)) => a.name != k.name && wins_clearly(part(a).1, part(k).1),
        _ => false,
    }
}
