//! Leave-one-out predicts across twice the keys' spacing: a second spacing (two keys left out)
//! and an extrapolation to the keys' own, where plain interpolation or a spline may rank
//! otherwise (noisy dense capture), for the chosen parts and the screw path's refinement.

use super::candidates::{PLAIN, SCREW_PATH};
use super::clear_win::{mean_and_variance, wins_clearly, FEW_FOLDS};
use super::cross_validation::{folds, score_of, Score};
use super::pair_scores::{pair_firsts, PairScores};
use crate::Error;

/// Plain interpolation's bias at the keys' own spacing, mid-segment, relative to its bias at a
/// key left out alone (the chord's error under curvature is `u(1 − u) s²` at the fraction `u` of
/// a segment of length `s`, Taylor's theorem: `¼ h²` there against `h²` for a key left out
/// alone, halfway across `2h`, and `2h²` for two left out together, at the thirds of `3h`).
/// `plain_at_the_keys_spacing` extrapolates with it from the two held-out spacings to the
/// keys' own.
pub const MID_SEGMENT_BIAS: f64 = 0.25;

/// Bias of plain interpolation at two keys left out together, relative to one key left out
/// ([`MID_SEGMENT_BIAS`]): `(1/3)(2/3)(3h)²` against `(1/2)(1/2)(2h)²`.
const PAIR_BIAS: f64 = 2.0;

/// A candidate's advantage over plain interpolation (`rounded`) at the keys' own spacing, which
/// leave-one-out cannot test: it leaves out a key halfway across twice the
/// spacing, where plain interpolation's bias (`u(1 − u) s²`) is four times what it is
/// mid-segment. The advantage `d` of a candidate over plain interpolation (plain's mean error
/// minus its) is measured with one key left out (`one`) and with two consecutive keys left out
/// (`two`, [`CV_FOLDS`](super::CV_FOLDS) runs), modelled as a constant (the two interpolants' noise
/// amplification, independent of the spacing) plus a part proportional to plain
/// interpolation's bias (a cubic spline's own bias, `O(s⁴)`, neglected), and extrapolated to
/// mid-segment at the keys' spacing:
/// `d(¼) = d₁ − (1 − ¼)(d₂ − d₁)/(2 − 1)` ([`MID_SEGMENT_BIAS`]). Where the keys' scatter
/// dominates the motion between them (noisy dense capture), `d₁` is small and positive and the
/// extrapolation negative: at the keys' spacing plain interpolation is the better predictor
/// (`noisy-dense`, fresh seeds: the body origin's Catmull–Rom 4–5 % behind it, chosen from a
/// 0.5–1.8 standard-error win at doubled spacing). On smooth motion `d` grows as plain
/// interpolation's bias and stays positive. Plain interpolation wins where this is negative.
pub(super) fn at_the_keys_spacing(one: f64, two: f64) -> f64 {
    one - (1.0 - MID_SEGMENT_BIAS) / (PAIR_BIAS - 1.0) * (two - one)
}

/// How many standard errors the extrapolated advantage over plain interpolation at the keys'
/// spacing must exceed for a part to stay a spline where the keys' scatter dominates plain
/// interpolation's error ([`SCATTER_GROWTH`], `wins_at_the_keys_spacing`). The extrapolation
/// `1.75 d₁ − 0.75 d₂` amplifies the folds' noise, so on noisy dense capture (`noisy-dense`) a
/// spline origin (once a rotation) came out ahead at 10 of 276 fresh seeds and was 4.4–5.5 % behind
/// plain interpolation at the held-out frames; at eight of them by 0.02–0.25 of the
/// extrapolation's standard error, at the other two by 0.7 and 1.2. A quarter of a standard
/// error fixed the eight; half of one ([`CLEAR_WIN`](super::clear_win::CLEAR_WIN)), applied
/// everywhere, also took the C² rotation of a `long-gaps` seed (115002) to plain interpolation,
/// 2.7× behind, and the GloveR body origin's Catmull–Rom (49 % worse): on smooth motion the true
/// advantage mid-segment is a quarter of leave-one-out's, small against the folds' spread,
/// hence [`SCATTER_GROWTH`] (docs/validation.md).
pub const KEYS_SPACING_MARGIN: f64 = 0.25;

/// Where plain interpolation's mean error with two keys left out is less than this multiple of
/// its error with one left out, the keys' scatter dominates it, and [`KEYS_SPACING_MARGIN`]
/// applies. The multiple is `PAIR_BIAS` (2) where plain interpolation's bias dominates and 1
/// where the keys' scatter does; 1.5 is halfway. Measured: 1.16–1.40 on `noisy-dense`, 1.94–2.0
/// on the smooth families and the GloveR origin, 1.40–1.84 on the other shared recordings (where
/// the margin changes nothing).
pub const SCATTER_GROWTH: f64 = 1.5;

/// The largest ratio, over the candidates, of the noise power of a prediction between the keys to
/// plain interpolation's, the held-out pose's own noise included: with independent key noise of
/// variance `σ²` a prediction's error has the variance `σ²(1 + Σ wᵢ²)`, `wᵢ` the weights the
/// interpolant gives the keys (linear in the keys for small noise). Averaged over a segment,
/// `Σ wᵢ²` is 2/3 for plain interpolation (`(1 − u)² + u²`) and 0.81–0.87 for the splines: the
/// ratio is 1.085 for the Catmull–Rom curves and 1.1206 for the C² spline, the largest (the test
/// `noise_power_of_every_candidate_is_within_the_bound` measures every candidate's and holds
/// them to this bound, the largest rounded up). It bounds how much plain interpolation can gain
/// from amplifying the noise least ([`plain_cannot_win`]).
pub const NOISE_POWER_RATIO: f64 = 1.125;

/// Root mean square of the errors `e`.
fn rms(e: &[f64]) -> f64 {
    (e.iter().map(|x| x * x).sum::<f64>() / e.len().max(1) as f64).sqrt()
}

/// The root-mean-square error of plain interpolation at one key left out beyond which it cannot
/// predict better than a part at the keys' own spacing, as a multiple of the part's:
/// `√(1 + (NOISE_POWER_RATIO − 1)/MID_SEGMENT_BIAS²)` = √3. Each error's mean square is a noise
/// power `ν` (the same key noise, amplified: `ν_part ≤ NOISE_POWER_RATIO · ν_plain`) plus a mean
/// squared bias `β`. Plain interpolation's bias at the keys' spacing is [`MID_SEGMENT_BIAS`] of
/// its bias at one key left out (the chord's error, `u(1 − u) s²`); a part's falls at least as
/// fast (a spline's error is `O(s³)` or `O(s⁴)`), so for plain interpolation to win there,
/// `β_plain/16 < (NOISE_POWER_RATIO − 1) ν_plain + β_part/16` (the squares of the biases scale as
/// the squares of [`MID_SEGMENT_BIAS`]), which bounds its mean square error at one key left out,
/// `ν_plain + β_plain`, by `1 + 16 (NOISE_POWER_RATIO − 1)` times the part's, `ν_part + β_part ≥
/// ν_plain + β_part`. Where a part's bias falls more slowly than plain interpolation's, this does
/// not hold; a spline's does so only next to a discontinuity, where plain interpolation's error
/// falls as slowly.
fn plain_deficit_bound() -> f64 {
    (1.0 + (NOISE_POWER_RATIO - 1.0) / (MID_SEGMENT_BIAS * MID_SEGMENT_BIAS)).sqrt()
}

/// Whether plain interpolation cannot be the better predictor at the keys' own spacing: its
/// root-mean-square error with one key left out (`plain_one`) exceeds the part's (`one`) by more
/// than noise and bias together allow ([`plain_deficit_bound`]). The straight-line extrapolation
/// of [`at_the_keys_spacing`] says otherwise where the keys' noise, small against plain
/// interpolation's bias at one and two keys left out, is not small against it at the keys'
/// spacing: noise and bias add in quadrature, the straight line fitted where the bias dominates
/// runs below plain interpolation's error there and crosses zero. On key-framed moves with holds
/// (`move-hold`: a trapezoidal velocity profile, 0.02° of noise) and on a body spinning through
/// 18–36° between keys (`fast-spin`) the extrapolation took the rotation to plain interpolation
/// where plain interpolation was 2.4× and 3.1× behind at one key left out (root mean square, the
/// two instances looked at), and it was then up to 30 % behind the paper's rotation at the
/// held-out frames (docs/validation.md, "Plain interpolation where it cannot win").
pub(super) fn plain_cannot_win(plain_one: &[f64], one: &[f64]) -> bool {
    rms(plain_one) > plain_deficit_bound() * rms(one)
}

/// Whether a part's advantage over plain interpolation, per fold with one key left out (`one`)
/// and with two (`two`), extrapolated to mid-segment at the keys' spacing
/// ([`at_the_keys_spacing`]), exceeds `margin` standard errors (the two sets of
/// folds taken as independent).
pub(super) fn wins_at_the_keys_spacing(one: &[f64], two: &[f64], margin: f64) -> bool {
    if one.is_empty() || two.is_empty() {
        return true;
    }
    let ((m1, v1), (m2, v2)) = (mean_and_variance(one), mean_and_variance(two));
    // d(¼) = (1 + c) d₁ − c d₂.
    let c = (1.0 - MID_SEGMENT_BIAS) / (PAIR_BIAS - 1.0);
    let se = ((1.0 + c).powi(2) * v1 / one.len() as f64 + c * c * v2 / two.len() as f64).sqrt();
    at_the_keys_spacing(m1, m2) > margin * se
}

/// The parts `(r, t)` of a choice, each replaced by plain interpolation (`rounded`) where it
/// does not keep its lead at the keys' own spacing ([`at_the_keys_spacing`], with a
/// margin where the keys' scatter dominates: [`holds_against_plain`]). Needs
/// [`FEW_FOLDS`] left-out keys: below that the rule the choice already applies to few folds
/// (the robust family unless a clear win) is all the scores support, and an extrapolation from
/// a handful of runs is the ratio of noisy differences. With six keys of a smooth motion
/// (`few-keys-6` at seed 115003: four left-out keys, three runs of two) it moved a C² rotation
/// that leave-one-out had 2.4× better than plain interpolation to plain interpolation, 5.7×
/// behind the C² rotation at the held-out frames and 26 % behind the paper's.
pub(super) fn plain_at_the_keys_spacing(
    pairs: &mut PairScores,
    scores: &[Score],
    r: &'static str,
    t: &'static str,
) -> Result<(&'static str, &'static str), Error> {
    let n = pairs.times().len();
    let folds = scores.first().map_or(0, |s| s.rotation_folds.len());
    if folds < FEW_FOLDS || n < 5 || (r == PLAIN && t == PLAIN) {
        return Ok((r, t));
    }
    let two = pairs.of(&[r, t, PLAIN])?;
    let keep = |name: &'static str, part: fn(&Score) -> &[f64]| match (
        score_of(scores, name),
        score_of(scores, PLAIN),
        score_of(&two, name),
        score_of(&two, PLAIN),
    ) {
        (Some(a), Some(pa), Some(b), Some(pb))
            if name != PLAIN && !holds_against_plain(part(pa), part(a), part(pb), part(b)) =>
        {
            PLAIN
        }
        _ => name,
    };
    Ok((keep(r, |s| &s.rotation_folds), keep(t, |s| &s.translation_folds)))
}

/// Whether a part keeps its lead over plain interpolation at the keys' own spacing: always where
/// plain interpolation cannot win there ([`plain_cannot_win`]); otherwise its per-fold errors
/// with one key left out (`one`) and with two (`two`) against plain interpolation's
/// (`plain_one`, `plain_two`), extrapolated ([`wins_at_the_keys_spacing`]), with the margin
/// [`KEYS_SPACING_MARGIN`] where the keys' scatter dominates plain interpolation's error
/// ([`SCATTER_GROWTH`]).
fn holds_against_plain(plain_one: &[f64], one: &[f64], plain_two: &[f64], two: &[f64]) -> bool {
    if plain_cannot_win(plain_one, one) {
        return true;
    }
    let diff = |p: &[f64], x: &[f64]| -> Vec<f64> { p.iter().zip(x).map(|(p, x)| p - x).collect() };
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len().max(1) as f64;
    let scatter = mean(plain_two) < SCATTER_GROWTH * mean(plain_one);
    let margin = if scatter { KEYS_SPACING_MARGIN } else { 0.0 };
    wins_at_the_keys_spacing(&diff(plain_one, one), &diff(plain_two, two), margin)
}

/// Plain interpolation's bias factor `u(1 − u) s²` (the chord's error under curvature is it times
/// half the curvature, [`MID_SEGMENT_BIAS`]) at each left-out key of leave-one-out
/// (`(tⱼ − tⱼ₋₁)(tⱼ₊₁ − tⱼ)`) and, averaged over the run's two keys, at each run of two
/// ([`pair_firsts`]: `(tₖ − tⱼ₋₁)(tⱼ₊₂ − tₖ)` for `k = j, j + 1`), and its mean at the keys' own
/// spacing, mid-segment (`hᵢ²/4`), over the keys' range (each segment weighted by its length, as
/// frames or queries spread evenly in time fall in it). With even spacing `h` these are `h²`,
/// `2h²` and `h²/4`: [`MID_SEGMENT_BIAS`] and `PAIR_BIAS`.
fn bias_factors(times: &[f64]) -> (Vec<f64>, Vec<f64>, f64) {
    let n = times.len();
    let one = folds(n, 1).into_iter().map(|j| (times[j] - times[j - 1]) * (times[j + 1] - times[j])).collect();
    let two = pair_firsts(n)
        .into_iter()
        .map(|j| {
            let (a, b) = (times[j - 1], times[j + 2]);
            ((times[j] - a) * (b - times[j]) + (times[j + 1] - a) * (b - times[j + 1])) / 2.0
        })
        .collect();
    let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let own = h.iter().map(|h| h * h * h / 4.0).sum::<f64>() / h.iter().sum::<f64>();
    (one, two, own)
}

/// The advantage `d` of one curve over another (per fold, with one key left out and with two)
/// as a straight line in plain interpolation's bias factor ([`bias_factors`]), fitted by least
/// squares over every fold and evaluated at the keys' own spacing: the extrapolation of
/// [`at_the_keys_spacing`] with each fold at its own spacing. With even spacing the
/// folds take two bias factors only, the line goes through the two means, and this is that
/// extrapolation exactly; with uneven spacing the long intervals, where the bias is largest,
/// weigh in both the fit and the target as they do in the error between the keys.
pub(super) fn advantage_at_the_keys_spacing(times: &[f64], one: &[f64], two: &[f64]) -> f64 {
    let (b_one, b_two, own) = bias_factors(times);
    let points: Vec<(f64, f64)> = b_one.iter().zip(one).chain(b_two.iter().zip(two)).map(|(&b, &d)| (b, d)).collect();
    let k = points.len() as f64;
    let (mb, md) = (points.iter().map(|p| p.0).sum::<f64>() / k, points.iter().map(|p| p.1).sum::<f64>() / k);
    let sbb: f64 = points.iter().map(|p| (p.0 - mb).powi(2)).sum();
    let sbd: f64 = points.iter().map(|p| (p.0 - mb) * (p.1 - md)).sum();
    let slope = if sbb > 0.0 { sbd / sbb } else { 0.0 };
    md + slope * (own - mb)
}

/// Whether the screw path, best by leave-one-out, replaces `other`, the translation chosen
/// without it: only where `other` is a spline (not plain interpolation), the screw path beats it
/// clearly at the left-out keys ([`wins_clearly`]), and it also beats it at the keys' own
/// spacing: their difference per fold, with one key and with two consecutive keys left out,
/// fitted as a line in plain interpolation's bias factor and evaluated at the keys' own spacing
/// (`advantage_at_the_keys_spacing`; with even spacing the extrapolation of
/// [`at_the_keys_spacing`] exactly). Each fold at its own spacing matters where the spacing is
/// heavy-tailed: the error between the keys is then dominated by the long intervals, where the
/// screw path's arc helps most and whose bias factor the target carries (it is then more than the
/// quarter of the left-out keys' mean that even spacing gives). With the two means alone the screw
/// path was refused where leave-one-out had it clearly best and the difference grew from one key
/// left out to two (`heavy-tailed-jitter` at 90006, 90007 and 90011: the cubic kept was
/// 1.13–1.43× behind it at the held-out frames). Measured with `families seeds 6 FIRST` on 56
/// sets (90000–200000, step 2000): `heavy-tailed-jitter` within 2 % of the best fixed
/// translation at 191 → 255 of 336 instances, more than 25 % behind it at 31 → 9 (geometric mean
/// of the ratio 1.064 → 1.030; 93 instances better by more than 0.5 %, 25 worse, by up to 1.57×:
/// the fit decides on noisy folds either way); `long-gaps` 212 → 309 within 2 % (1.018 → 1.004;
/// 167 better, 13 worse, by at most 2.1 %); no other family changed. Where the motion is
/// a rotation about a remote axis the screw path's advantage is the chord's sagitta, which grows
/// as the square of the spacing like plain interpolation's bias; where it is not, its error from
/// coupling the origin to the rotation grows with the spacing too, and leave-one-out at doubled
/// spacing favours it more than the keys' own spacing does. Without this check the screw path
/// was chosen for the Optotrak arm (translation 7.60e-3 → 8.36e-3 m, 10 % worse) and the
/// embedded jittered motion (0.2339 → 0.2572 mm); with it neither changes, and the fresh
/// heavy-tailed seeds take it where it helps (docs/validation.md). Where `other` is plain interpolation (the keys' noise
/// outweighs a spline's smoothness at their spacing) the screw path, a spline too, is not
/// offered; on a thigh-like cluster at
/// 48 Hz with 0.5 mm of noise on an origin that does not follow the rotation, the screw path's
/// own comparison with plain interpolation was a tie in the extrapolation and it was 9 % behind
/// plain interpolation at the frames between the keys.
pub(super) fn screw_path_refines(pairs: &mut PairScores, scores: &[Score], other: &'static str) -> Result<bool, Error> {
    let (Some(screw), Some(o)) = (score_of(scores, SCREW_PATH), score_of(scores, other)) else {
        return Ok(false);
    };
    if other == PLAIN || other == SCREW_PATH || !wins_clearly(&screw.translation_folds, &o.translation_folds) {
        return Ok(false);
    }
    let two = pairs.of(&[SCREW_PATH, other])?;
    let diff = |a: &Score, b: &Score| -> Vec<f64> {
        a.translation_folds.iter().zip(&b.translation_folds).map(|(a, b)| a - b).collect()
    };
    Ok(match (score_of(&two, SCREW_PATH), score_of(&two, other)) {
        (Some(a2), Some(o2)) => advantage_at_the_keys_spacing(pairs.times(), &diff(o, screw), &diff(o2, a2)) >= 0.0,
        _ => true,
    })
}
