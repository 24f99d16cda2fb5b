//! Automatic choice of a configuration by cross-validation on the keys themselves: each
//! candidate predicts keys it was not given (leave one out), and the rotation and the
//! translation are each taken from the best candidate. No gold standard is needed. With few
//! keys (fewer than [`FEW_FOLDS`] left out) a leave-one-out mean is itself noisy, so the robust
//! family is preferred and a candidate outside it is taken only when it wins clearly
//! ([`CLEAR_WIN`]).
//!
//! Leave-one-out cannot see the segments it does not test; where the spacing is uneven a
//! candidate whose curve strays far from the geodesic between two keys is not chosen for that
//! part ([`crate::excursion`]); where too few left-out keys test a segment's inside (the others
//! sit next to a near-repeated twin: fewer than [`MIN_SEGMENT_FOLDS`], or with few keys no more
//! than sit next to a twin), the choice is plain interpolation.
//!
//! To stay O(N) the left-out keys are at most [`CV_FOLDS`], evenly spread over the interior,
//! and each prediction uses the [`CV_WINDOW`] keys on either side of the left-out one.

use nalgebra::Isometry3;

use crate::excursion::{excursion, uneven_segments, Excursion};
use crate::options::{SplineOptions, Synchronisation, TranslationMode, TranslationSpline};
use crate::slerp::angle_between;
use crate::{EndCondition, Error, KinematicSpline};

/// Largest number of left-out keys.
pub const CV_FOLDS: usize = 60;

/// Largest number of left-out runs of more than one key ([`choose_for_gaps`]). Across a run of
/// many missing samples the errors spread over two orders of magnitude (fast hand motion, 10–20
/// frames at 70 Hz: the 95th percentile three times the mean), so the candidates' means differ by
/// less than their standard errors with [`CV_FOLDS`] runs; four times as many halve those. On the
/// fill study (docs/validation.md), 60 runs chose worse than the C² spline at the Optotrak 10- and
/// 20-frame gaps of the whole cluster; 240 and 480 both chose better than it, and agreed with each
/// other to 8 % on every cell of the study. The cost stays bounded: each run is predicted from its
/// [`CV_WINDOW`] neighbours.
pub const GAP_FOLDS: usize = 240;

/// Keys on each side of a left-out key used to predict it: the influence of a key on a cubic
/// spline decays by a factor ~3.7 per knot (the C² spline; less for the local C¹ ones), so eight
/// neighbours make the window's prediction equal to the whole spline's to ~1e-4 relative.
pub const CV_WINDOW: usize = 8;

/// The fixed configurations compared by the validation study, with names.
pub fn candidates() -> Vec<(&'static str, SplineOptions)> {
    vec![
        ("paper", SplineOptions::paper()),
        ("time-aware", SplineOptions::time_aware()),
        (
            "time-aware-helical",
            SplineOptions {
                translation: TranslationMode::Helical,
                synchronisation: Synchronisation::CumulativeArc { time_weight: crate::DEFAULT_TIME_WEIGHT },
                ..SplineOptions::time_aware()
            },
        ),
        ("c2", SplineOptions::c2()),
        ("c2-natural", SplineOptions { ends: EndCondition::Natural, ..SplineOptions::c2() }),
        ("time-aware+cubic", time_aware_cubic()),
        ("screw", SplineOptions::screw()),
    ]
}

/// Time-aware C¹ rotation with the C² cubic (not-a-knot) translation of the body origin.
pub fn time_aware_cubic() -> SplineOptions {
    SplineOptions {
        translation_spline: TranslationSpline::Cubic,
        ends: EndCondition::NotAKnot,
        ..SplineOptions::time_aware()
    }
}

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

/// The robust candidate: time-aware C¹ rotation with the guarded tangents
/// ([`TangentRule::Guarded`](crate::TangentRule::Guarded)) and tension `tension`, and the body
/// origin by C¹ Catmull–Rom, reflected ends. With even spacing and no tension it
/// is the paper's uniform Catmull–Rom construction (in the tangent space), with moderately
/// uneven spacing the time-aware one; at near-repeated parameter values its velocities stay
/// bounded by the neighbouring displacements.
///
/// The body origin takes the pure spacing-robust rule ([`TangentRule::Span`](crate::TangentRule::Span)):
/// on gappy capture the guarded rule's translation scored better on the keys than it predicted
/// the held-out frames (OptiTrack ArmL, 16 % worse than the cubic spline it displaced), while
/// the cubic and time-aware candidates already cover smooth uneven translation.
pub fn robust(tension: f64) -> SplineOptions {
    SplineOptions {
        rotation_tangents: crate::Tangents::guarded(tension),
        translation_tangents: crate::Tangents::span(tension),
        ..SplineOptions::time_aware()
    }
}

/// Piecewise slerp of the rotation and linear interpolation of the body origin
/// ([`TangentRule::Chord`](crate::TangentRule::Chord)): C⁰. Not a candidate of the automatic
/// choice (which stays C¹); it is the floor the choice is measured against, and [`rounded`]
/// is its C¹ stand-in.
pub fn linear() -> SplineOptions {
    let t = crate::Tangents::CHORD;
    SplineOptions { rotation_tangents: t, translation_tangents: t, ..SplineOptions::time_aware() }
}

/// [`linear`] with the corner at every interior key rounded ([`crate::rounded`],
/// [`TangentRule::Rounded`](crate::TangentRule::Rounded)): C¹, and plain interpolation over
/// at least the middle half of every segment.
pub fn rounded() -> SplineOptions {
    let t = crate::Tangents::ROUNDED;
    SplineOptions { rotation_tangents: t, translation_tangents: t, ..SplineOptions::time_aware() }
}

/// The paper's rotation made C¹ in the real parameter: Shoemake's tangent directions with the
/// spacing adjustment ([`TangentRule::Bisect`](crate::TangentRule::Bisect)), equal to the
/// paper's rotation on evenly spaced keys; the body origin by time-aware Catmull–Rom.
pub fn shoemake() -> SplineOptions {
    SplineOptions { rotation_tangents: crate::Tangents::BISECT, ..SplineOptions::time_aware() }
}

/// Name of plain interpolation among [`auto_candidates`] ([`rounded`]): the floor's C¹ stand-in,
/// which the choice leaves only for a clear win and falls back to where the scores cannot judge.
const PLAIN: &str = "rounded";

/// The candidates of the automatic choice, the robust family first. Which guards against what:
///
/// | candidate | continuity | guards against |
/// |---|---|---|
/// | `robust` | C¹ | near-repeated parameter values (measured independent variable), few keys |
/// | `rounded` | C¹ (piecewise slerp + linear with rounded corners) | keys whose scatter (marker noise, a posture the parameter does not fix) dominates the motion between them |
/// | `time-aware` | C¹ | uneven but smooth sampling (timing jitter, gaps): exact for quadratics |
/// | `shoemake` | C¹ | large steps between keys: Shoemake's tangent direction on the sphere (the paper's) where the tangent space's mean of chords bends away from it; with a missing frame, the paper's rotation made C¹ |
/// | `time-aware+cubic` | C¹ rotation, C² translation | smooth translation with a sharp rotation |
/// | `c2+catmull-rom` | C² rotation, C¹ translation | smooth rotation, gappy translation |
/// | `c2` | C² | smooth, densely sampled motion |
///
/// All of them are direction-independent and invariant to the global frame, so the choice is
/// too, and every one is at least C¹ in the real parameter, so the default is. `rounded` is the
/// floor of issue 12 (plain slerp + linear, [`linear`]) made a C¹ candidate: where the
/// cross-validation finds plain interpolation the better predictor, the default follows it
/// except within an eighth interval of the keys.
pub fn auto_candidates() -> Vec<(&'static str, SplineOptions)> {
    vec![
        ("robust", robust(0.0)),
        (PLAIN, rounded()),
        ("time-aware", SplineOptions::time_aware()),
        ("shoemake", shoemake()),
        ("time-aware+cubic", time_aware_cubic()),
        ("c2+catmull-rom", SplineOptions { translation_spline: TranslationSpline::CatmullRom, ..SplineOptions::c2() }),
        ("c2", SplineOptions::c2()),
    ]
}

/// Name of the screw-path candidate ([`candidates_for`]).
pub const SCREW_PATH: &str = "screw-path";

/// The candidates [`choose_explained`] scores for `n` keys: [`auto_candidates`], and with at
/// least [`FEW_FOLDS`] left-out keys the body origin along the time-aware screw path
/// ([`screw_path`] of [`SplineOptions::time_aware`], C¹, direction-independent and invariant to
/// the global frame like the screw mode), a translation candidate for a body carried on arcs by
/// its rotation (a hand about the wrist, sampled with long intervals: `heavy-tailed-jitter`,
/// where it is the best translation at 76 of 90 fresh seeds, by up to 1.6×). With fewer folds
/// it is left out: with four keys each left-out key is predicted from three, where the screw
/// path beats the cubic, which loses its not-a-knot ends, and loses to it with all four
/// (`few-keys-4`, 75 % worse; docs/validation.md). Best by leave-one-out, it refines the
/// choice made without it: it replaces that choice's translation where that is a spline (not
/// plain interpolation), beaten clearly, and beaten at the keys' own spacing too
/// ([`screw_path_refines`]).
fn candidates_for(n: usize) -> Vec<(&'static str, SplineOptions)> {
    let mut c = auto_candidates();
    if n >= FEW_FOLDS + 2 {
        c.push((SCREW_PATH, screw_path(SplineOptions::time_aware())));
    }
    c
}

/// `base` with the body origin along the screw path ([`TranslationMode::ScrewPath`]) built with
/// its translation tangents: for a body that turns about a remote axis (a joint), the screw
/// motion carries the origin on an arc where the origin's own curve cuts the chord. The
/// three-key fallback of the automatic choice ([`choose`]) takes it with the C² rotation.
pub fn screw_path(base: SplineOptions) -> SplineOptions {
    SplineOptions { translation: TranslationMode::ScrewPath, ..base }
}

/// Whether a candidate of [`auto_candidates`] belongs to the robust family (preferred unless
/// another wins clearly): the spacing-robust tangents with their tensions, and plain
/// interpolation with rounded corners, the least sensitive to scattered keys.
fn is_robust(name: &str) -> bool {
    name.starts_with("robust") || name == PLAIN
}

/// The cross-validation score of one candidate.
#[derive(Clone, Debug, PartialEq)]
pub struct Score {
    /// Candidate name.
    pub name: &'static str,
    /// Mean rotation error at the left-out keys (rad).
    pub rotation: f64,
    /// Mean translation error at the left-out keys (length units).
    pub translation: f64,
    /// Combined score: each error divided by the best candidate's, summed (lower is better).
    pub combined: f64,
    /// Per fold (left-out key, or run of keys): the rotation error (rad).
    pub rotation_folds: Vec<f64>,
    /// Per fold: the translation error.
    pub translation_folds: Vec<f64>,
    /// How far the candidate's curve strays from the geodesic between keys at uneven spacing
    /// ([`crate::excursion`]); all zero where nothing was checked.
    pub excursion: Excursion,
}

/// The first keys of the left-out runs of `run` consecutive keys: every start whose run lies in
/// the interior, or [`CV_FOLDS`] of them ([`GAP_FOLDS`] for runs of more than one key) spread
/// symmetrically (the set is its own mirror image,
/// the run starting at `j` mirrored onto the one ending at `n − 1 − j`, so reversed keys are
/// scored alike). With `run = 1` these are the left-out keys of leave-one-out.
fn folds(n: usize, run: usize) -> Vec<usize> {
    let cap = if run > 1 { GAP_FOLDS } else { CV_FOLDS };
    spread(&(1..n - run).collect::<Vec<_>>(), cap)
}

/// At most `cap` of `items`, evenly spread and closed under the mirror `k ↦ len − 1 − k` of
/// their positions (so that reversed keys give the mirrored set); all of them if they are at
/// most `cap`.
pub(crate) fn spread(items: &[usize], cap: usize) -> Vec<usize> {
    let m = items.len();
    if m <= cap {
        return items.to_vec();
    }
    let half = cap / 2;
    let mut at: Vec<usize> =
        (0..half).flat_map(|k| [k * (m - 1) / (2 * half - 1), m - 1 - k * (m - 1) / (2 * half - 1)]).collect();
    at.sort_unstable();
    at.dedup();
    at.into_iter().map(|k| items[k]).collect()
}

/// Scores every candidate on the keys and returns the scores, best first: leave-one-out,
/// [`cross_validate_runs`] with runs of one key.
pub fn cross_validate(
    times: &[f64],
    poses: &[Isometry3<f64>],
    candidates: &[(&'static str, SplineOptions)],
) -> Result<Vec<Score>, Error> {
    cross_validate_runs(times, poses, candidates, 1)
}

/// Scores every candidate on runs of `run` consecutive keys left out together, each predicted
/// from the [`CV_WINDOW`] keys on either side of its run; a fold's error is the mean over its
/// run's keys. Returns the scores, best first. Candidates that fail to build on a fold (e.g. the
/// C² iteration on huge steps) are dropped.
///
/// A left-out run is the task of bridging a gap of `run` missing keys (marker gap filling):
/// leave-one-out measures a spline across two key spacings, and which spline is best there
/// (typically the smoothest) need not be best across a gap of many (where a spline that
/// overshoots less wins); the hold-out is made to match the gap.
pub fn cross_validate_runs(
    times: &[f64],
    poses: &[Isometry3<f64>],
    candidates: &[(&'static str, SplineOptions)],
    run: usize,
) -> Result<Vec<Score>, Error> {
    let n = times.len();
    let run = run.max(1);
    if n < run + 3 {
        return Err(Error::TooFewKeys { found: n });
    }
    score_runs(times, poses, candidates, run, &folds(n, run))
}

/// [`cross_validate_runs`] over the given first keys of the left-out runs.
fn score_runs(
    times: &[f64],
    poses: &[Isometry3<f64>],
    candidates: &[(&'static str, SplineOptions)],
    run: usize,
    folds: &[usize],
) -> Result<Vec<Score>, Error> {
    let n = times.len();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let mut raw: Vec<(&'static str, Vec<f64>, Vec<f64>)> = Vec::new();
    'candidates: for (name, o) in candidates {
        let (mut er, mut et) = (Vec::with_capacity(folds.len()), Vec::with_capacity(folds.len()));
        for &j in folds {
            let left_out = j..j + run;
            let lo = j.saturating_sub(CV_WINDOW);
            let hi = (j + run + CV_WINDOW).min(n);
            let (t, p): (Vec<f64>, Vec<Isometry3<f64>>) =
                (lo..hi).filter(|i| !left_out.contains(i)).map(|i| (times[i], poses[i])).unzip();
            let Ok(s) = KinematicSpline::new(&t, &p, o) else { continue 'candidates };
            let (mut r, mut d) = (Vec::with_capacity(run), Vec::with_capacity(run));
            for i in left_out {
                let q = s.pose(times[i])?;
                r.push(angle_between(&q.rotation, &poses[i].rotation));
                d.push((q.translation.vector - poses[i].translation.vector).norm());
            }
            er.push(mean(&r));
            et.push(mean(&d));
        }
        raw.push((name, er, et));
    }
    let best_r = raw.iter().map(|r| mean(&r.1)).fold(f64::INFINITY, f64::min).max(f64::MIN_POSITIVE);
    let best_t = raw.iter().map(|r| mean(&r.2)).fold(f64::INFINITY, f64::min).max(f64::MIN_POSITIVE);
    let mut scores: Vec<Score> = raw
        .into_iter()
        .map(|(name, er, et)| {
            let (r, t) = (mean(&er), mean(&et));
            Score {
                name,
                rotation: r,
                translation: t,
                combined: r / best_r + t / best_t,
                rotation_folds: er,
                translation_folds: et,
                excursion: Excursion::default(),
            }
        })
        .collect();
    scores.sort_by(|a, b| a.combined.total_cmp(&b.combined));
    Ok(scores)
}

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
fn mean_and_variance(d: &[f64]) -> (f64, f64) {
    let k = d.len() as f64;
    let mean = d.iter().sum::<f64>() / k;
    let var = if d.len() > 1 { d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (k - 1.0) } else { 0.0 };
    (mean, var)
}

/// The rule of one part (rotation or translation): the best mean; with fewer than
/// [`FEW_FOLDS`] folds, the robust family's best mean unless a candidate outside the family beats
/// it clearly ([`wins_clearly`]), and among those the best mean.
///
/// Only candidates whose curve stays near the geodesic between the keys for that part
/// (`eligible`, [`crate::excursion`]) compete; if none does, all do. When `tested` (at least
/// [`FEW_FOLDS`] left-out keys test the curve inside a segment, [`folds_inside_segments`]), a
/// candidate the check excluded competes again if the best of all beats the best eligible one
/// clearly ([`overrules_the_excursion`]).
///
/// Whatever the number of folds, the pick replaces plain interpolation (`rounded`, the floor's
/// C¹ stand-in) only if it beats it clearly ([`wins_clearly`]): a mean lower by less than the
/// noise of the folds is no evidence that a spline predicts better between the keys, where the
/// spacing is half the left-out keys' (on noisy capture the ranking at doubled spacing can flip
/// at the keys' own). A stricter margin, two standard errors, was tried: it kept plain
/// interpolation on more noisy-capture seeds but also on the gappy OptiTrack arm, whose rotation
/// it made 2.7 % worse (0.9306° against 0.9063°), so the margin is [`CLEAR_WIN`]'s.
fn pick(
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

/// Fewest left-out keys that must test the curve inside a segment ([`folds_inside_segments`])
/// for the scores to choose: two, the fewest from which the noise of a win can be judged
/// ([`wins_clearly`] compares a mean difference with its standard error, which one fold cannot
/// give). Below it the choice is plain interpolation. On the CT-like families at 30 fresh seeds
/// (`families seeds 6 90000 | 95000 | 97000 | 99000 | 101000`), requiring one such key instead
/// of two left `ct-like-7` up to 13 % behind slerp + linear, chosen from one fold.
pub const MIN_SEGMENT_FOLDS: usize = 2;

/// Whether too few left-out keys test the curve inside a segment for the scores to choose:
/// `inside` of them do, `beside_twins` sit next to a near-repeated twin
/// ([`folds_inside_segments`]). Fewer than [`MIN_SEGMENT_FOLDS`] never suffice. Below
/// [`FEW_FOLDS`], neither do as many as the twins' folds or fewer: a twin's fold is predicted
/// from its twin, where every candidate is alike, so those folds dilute the mean and shrink the
/// paired differences' standard error, and the clear-win test ([`wins_clearly`]) then passes on
/// the noise of the few folds that test a segment. The CT-like series decide it: at 15 sets of
/// fresh seeds (`families seeds 6 90000` … `121000`) the guarded or Shoemake parts won clearly
/// at two to four such folds and lost at the left-out scan, `ct-like-11` 17 of 90 instances and
/// `ct-like-7` 7 of 90 more than 2 % behind slerp + linear or the paper's rotation (up to 1.10);
/// with this rule 0 and 5 (up to 1.08), and on three sets run only after it was fixed (123000,
/// 125000, 127000) 8 → 3 of 180 instances, worst 1.052 → 1.041. Series of smooth motion are not
/// affected: a short last interval of evenly spaced keys (`few-keys-6`) is one twin's fold among
/// four. What it gives up: where the guarded rotation was truly better between the scans
/// (`ct-like-7` at 117002: 14.5 % better than slerp + linear, 7.5 % better than the paper's
/// rotation), plain interpolation (then 7.9 % behind the paper's rotation).
fn too_few_test_segments(inside: usize, beside_twins: usize) -> bool {
    inside < MIN_SEGMENT_FOLDS || (inside < FEW_FOLDS && beside_twins >= inside)
}

/// How many left-out keys of leave-one-out ([`folds`]) lie between neighbours whose spacings
/// differ by at most [`SPACING_CONTRAST`](crate::excursion::SPACING_CONTRAST): predicted from the
/// keys around it, such a key tests the curve inside a segment. A key whose one neighbour is far
/// closer than the other (a member of a near-repeated pair) is predicted from its twin, which
/// tests only the curve next to a key. When every left-out key is such a member (four CT-like
/// scans, a near-repeated pair at each end of one long segment: `families seeds`), the best
/// leave-one-out score says nothing of the long segment, where the C² spline missed held-out
/// scans by 20° against plain interpolation's 4°.
fn folds_inside_segments(times: &[f64]) -> usize {
    let c = crate::excursion::SPACING_CONTRAST;
    folds(times.len(), 1)
        .into_iter()
        .filter(|&j| {
            let (a, b) = (times[j] - times[j - 1], times[j + 1] - times[j]);
            a.max(b) <= c * a.min(b)
        })
        .count()
}

/// Plain interpolation's bias at the keys' own spacing, mid-segment, relative to its bias at a
/// key left out alone (the chord's error under curvature is `u(1 − u) s²` at the fraction `u` of
/// a segment of length `s`, Taylor's theorem: `¼ h²` there against `h²` for a key left out
/// alone, halfway across `2h`, and `2h²` for two left out together, at the thirds of `3h`).
/// [`plain_at_the_keys_spacing`] extrapolates with it from the two held-out spacings to the
/// keys' own.
pub const MID_SEGMENT_BIAS: f64 = 0.25;

/// Bias of plain interpolation at two keys left out together, relative to one key left out
/// ([`MID_SEGMENT_BIAS`]): `(1/3)(2/3)(3h)²` against `(1/2)(1/2)(2h)²`.
const PAIR_BIAS: f64 = 2.0;

/// Whether plain interpolation (`rounded`) predicts better than a candidate at the keys' own
/// spacing, which leave-one-out cannot test: it leaves out a key halfway across twice the
/// spacing, where plain interpolation's bias (`u(1 − u) s²`) is four times what it is
/// mid-segment. The advantage `d` of a candidate over plain interpolation (plain's mean error
/// minus its) is measured with one key left out (`one`) and with two consecutive keys left out
/// (`two`, [`CV_FOLDS`] runs), modelled as a constant (the two interpolants' noise
/// amplification, independent of the spacing) plus a part proportional to plain
/// interpolation's bias (a cubic spline's own bias, `O(s⁴)`, neglected), and extrapolated to
/// mid-segment at the keys' spacing:
/// `d(¼) = d₁ − (1 − ¼)(d₂ − d₁)/(2 − 1)` ([`MID_SEGMENT_BIAS`]). Where the keys' scatter
/// dominates the motion between them (noisy dense capture), `d₁` is small and positive and the
/// extrapolation negative: at the keys' spacing plain interpolation is the better predictor
/// (`noisy-dense`, fresh seeds: the body origin's Catmull–Rom 4–5 % behind it, chosen from a
/// 0.5–1.8 standard-error win at doubled spacing). On smooth motion `d` grows as plain
/// interpolation's bias and stays positive.
fn plain_wins_at_the_keys_spacing(one: f64, two: f64) -> bool {
    at_the_keys_spacing(one, two) < 0.0
}

/// The extrapolation of [`plain_wins_at_the_keys_spacing`]: `d(¼)` from `d₁` and `d₂`.
fn at_the_keys_spacing(one: f64, two: f64) -> f64 {
    one - (1.0 - MID_SEGMENT_BIAS) / (PAIR_BIAS - 1.0) * (two - one)
}

/// How many standard errors the extrapolated advantage over plain interpolation at the keys'
/// spacing must exceed for a part to stay a spline where the keys' scatter dominates plain
/// interpolation's error ([`SCATTER_GROWTH`], `wins_at_the_keys_spacing`). The extrapolation
/// `1.75 d₁ − 0.75 d₂` amplifies the folds' noise, so on noisy dense capture (`noisy-dense`) a
/// spline origin (once a rotation) came out ahead at 10 of 276 fresh seeds and was 4.4–5.5 % behind
/// plain interpolation at the held-out frames; at eight of them by 0.02–0.25 of the
/// extrapolation's standard error, at the other two by 0.7 and 1.2. A quarter of a standard
/// error fixed the eight; half of one ([`CLEAR_WIN`]), applied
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

/// Whether a part's advantage over plain interpolation, per fold with one key left out (`one`)
/// and with two (`two`), extrapolated to mid-segment at the keys' spacing
/// ([`plain_wins_at_the_keys_spacing`]), exceeds `margin` standard errors (the two sets of
/// folds taken as independent).
fn wins_at_the_keys_spacing(one: &[f64], two: &[f64], margin: f64) -> bool {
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
/// does not keep its lead at the keys' own spacing ([`plain_wins_at_the_keys_spacing`], with a
/// margin where the keys' scatter dominates: [`holds_against_plain`]). Needs
/// [`FEW_FOLDS`] left-out keys: below that the rule the choice already applies to few folds
/// (the robust family unless a clear win) is all the scores support, and an extrapolation from
/// a handful of runs is the ratio of noisy differences. With six keys of a smooth motion
/// (`few-keys-6` at seed 115003: four left-out keys, three runs of two) it moved a C² rotation
/// that leave-one-out had 2.4× better than plain interpolation to plain interpolation, 5.7×
/// behind the C² rotation at the held-out frames and 26 % behind the paper's.
fn plain_at_the_keys_spacing(
    times: &[f64],
    poses: &[Isometry3<f64>],
    candidates: &[(&'static str, SplineOptions)],
    scores: &[Score],
    r: &'static str,
    t: &'static str,
) -> Result<(&'static str, &'static str), Error> {
    let n = times.len();
    let folds = scores.first().map_or(0, |s| s.rotation_folds.len());
    if folds < FEW_FOLDS || n < 5 || (r == PLAIN && t == PLAIN) {
        return Ok((r, t));
    }
    let two = score_pairs(times, poses, candidates, &[r, t, PLAIN])?;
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

/// Whether a part keeps its lead over plain interpolation at the keys' own spacing: its
/// per-fold errors with one key left out (`one`) and with two (`two`) against plain
/// interpolation's (`plain_one`, `plain_two`), extrapolated ([`wins_at_the_keys_spacing`]),
/// with the margin [`KEYS_SPACING_MARGIN`] where the keys' scatter dominates plain
/// interpolation's error ([`SCATTER_GROWTH`]).
fn holds_against_plain(plain_one: &[f64], one: &[f64], plain_two: &[f64], two: &[f64]) -> bool {
    let diff = |p: &[f64], x: &[f64]| -> Vec<f64> { p.iter().zip(x).map(|(p, x)| p - x).collect() };
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len().max(1) as f64;
    let scatter = mean(plain_two) < SCATTER_GROWTH * mean(plain_one);
    let margin = if scatter { KEYS_SPACING_MARGIN } else { 0.0 };
    wins_at_the_keys_spacing(&diff(plain_one, one), &diff(plain_two, two), margin)
}

/// The score of the candidate `name` in `scores`.
fn score_of<'a>(scores: &'a [Score], name: &str) -> Option<&'a Score> {
    scores.iter().find(|s| s.name == name)
}

/// The candidates named in `names` scored with runs of two consecutive keys left out, at most
/// [`CV_FOLDS`] runs spread over the interior: the second spacing of the extrapolation to the
/// keys' own ([`plain_wins_at_the_keys_spacing`]).
fn score_pairs(
    times: &[f64],
    poses: &[Isometry3<f64>],
    candidates: &[(&'static str, SplineOptions)],
    names: &[&str],
) -> Result<Vec<Score>, Error> {
    let named: Vec<(&'static str, SplineOptions)> =
        candidates.iter().filter(|x| names.contains(&x.0)).cloned().collect();
    let firsts = spread(&(1..times.len() - 2).collect::<Vec<_>>(), CV_FOLDS);
    score_runs(times, poses, &named, 2, &firsts)
}

/// Whether the screw path, best by leave-one-out, replaces `other`, the translation chosen
/// without it: only where `other` is a spline (not plain interpolation), the screw path beats it
/// clearly at the left-out keys ([`wins_clearly`]), and it also beats it at the keys' own
/// spacing: their difference measured with
/// one key and with two consecutive keys left out, extrapolated to mid-segment at the keys'
/// spacing as for plain interpolation ([`plain_wins_at_the_keys_spacing`]). Where the motion is
/// a rotation about a remote axis the screw path's advantage is the chord's sagitta, which grows
/// as the square of the spacing like plain interpolation's bias; where it is not, its error from
/// coupling the origin to the rotation grows with the spacing too, and leave-one-out at doubled
/// spacing favours it more than the keys' own spacing does. Without this check the screw path
/// was chosen for the Optotrak arm (translation 7.60e-3 → 8.36e-3 m, 10 % worse) and the
/// embedded jittered motion (0.2339 → 0.2572 mm); with it neither changes, and the heavy-tailed
/// jitter keeps it (docs/validation.md). Where `other` is plain interpolation (the keys' noise
/// outweighs a spline's smoothness at their spacing) the screw path, a spline too, is not
/// offered; on a thigh-like cluster at
/// 48 Hz with 0.5 mm of noise on an origin that does not follow the rotation, the screw path's
/// own comparison with plain interpolation was a tie in the extrapolation and it was 9 % behind
/// plain interpolation at the frames between the keys.
fn screw_path_refines(
    times: &[f64],
    poses: &[Isometry3<f64>],
    candidates: &[(&'static str, SplineOptions)],
    scores: &[Score],
    other: &'static str,
) -> Result<bool, Error> {
    let (Some(screw), Some(o)) = (score_of(scores, SCREW_PATH), score_of(scores, other)) else {
        return Ok(false);
    };
    if other == PLAIN || other == SCREW_PATH || !wins_clearly(&screw.translation_folds, &o.translation_folds) {
        return Ok(false);
    }
    let two = score_pairs(times, poses, candidates, &[SCREW_PATH, other])?;
    Ok(match (score_of(&two, SCREW_PATH), score_of(&two, other)) {
        (Some(a2), Some(o2)) => {
            !plain_wins_at_the_keys_spacing(o.translation - screw.translation, o2.translation - a2.translation)
        }
        _ => true,
    })
}

/// Fills in each score's [`Excursion`] over the keys' uneven segments.
fn check_excursions(
    times: &[f64],
    poses: &[Isometry3<f64>],
    candidates: &[(&'static str, SplineOptions)],
    scores: &mut [Score],
) -> Result<(), Error> {
    let segments = uneven_segments(times, poses);
    if segments.is_empty() {
        return Ok(());
    }
    for s in scores.iter_mut() {
        let o = candidates.iter().find(|c| c.0 == s.name).map(|c| c.1).expect("a scored candidate");
        s.excursion = excursion(times, poses, &o, &segments)?;
    }
    Ok(())
}

/// The automatic choice with its evidence: the options, a name, the cross-validation table.
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    /// Name of the choice: `rotation part + translation part` (e.g. `robust+cubic`), or the
    /// fixed fallback's name.
    pub name: String,
    /// The options chosen.
    pub options: SplineOptions,
    /// The candidate the rotation was taken from (empty without cross-validation).
    pub rotation_from: &'static str,
    /// The candidate the translation was taken from.
    pub translation_from: &'static str,
    /// The cross-validation table (empty with fewer than four keys or a closed curve).
    pub scores: Vec<Score>,
    /// Number of left-out keys.
    pub folds: usize,
    /// Too few left-out keys tested the curve inside a segment (the others were members of
    /// near-repeated pairs, predicted from their twins: fewer than [`MIN_SEGMENT_FOLDS`], or
    /// fewer than [`FEW_FOLDS`] and no more than the twins' folds), so both parts are plain
    /// interpolation (`rounded`) whatever the scores ([`choose_explained`]).
    pub segments_untested: bool,
    /// Number of left-out keys that tested the curve inside a segment (not beside a twin); 0
    /// for left-out runs and without cross-validation.
    pub segment_folds: usize,
    /// Whether the rotation, and the translation, were moved to plain interpolation because it
    /// predicts better at the keys' own spacing than the part the scores chose
    /// ([`MID_SEGMENT_BIAS`]).
    pub plain_at_the_keys_spacing: (bool, bool),
    /// Whether the rotation, and the translation, were taken from a candidate the excursion
    /// check excluded, because enough left-out keys test the segments and it wins clearly
    /// ([`overrules_the_excursion`]).
    pub excursion_overruled: (bool, bool),
}

impl Choice {
    fn fixed(name: &str, options: SplineOptions) -> Self {
        Choice {
            name: name.into(),
            options,
            rotation_from: "",
            translation_from: "",
            scores: Vec::new(),
            folds: 0,
            segments_untested: false,
            segment_folds: 0,
            plain_at_the_keys_spacing: (false, false),
            excursion_overruled: (false, false),
        }
    }
}

/// The automatic choice ([`choose_explained`] for an open motion): the name and the options.
/// With fewer than four keys (nothing to cross-validate): the C² rotation of
/// [`SplineOptions::default`] (natural ends on three keys: the most accurate rotation of the
/// few-keys family with three keys) with the body origin along the screw path
/// ([`screw_path`]): with so few keys the origin's own curve (a parabola through three points)
/// knows nothing of the rotation, while the screw motion carries an origin that turns about a
/// remote axis on its arc, and follows the chord where the body does not turn (on two keys it is
/// ScLERP, the constant screw motion between the two poses).
pub fn choose(times: &[f64], poses: &[Isometry3<f64>]) -> Result<(String, SplineOptions), Error> {
    choose_for(times, poses, crate::Closure::Open)
}

/// [`choose`] for a motion with the given closure. A closed curve can only use the C¹ modes,
/// so its choice is [`SplineOptions::time_aware`], closed.
pub fn choose_for(
    times: &[f64],
    poses: &[Isometry3<f64>],
    closure: crate::Closure,
) -> Result<(String, SplineOptions), Error> {
    let c = choose_explained(times, poses, closure)?;
    Ok((c.name, c.options))
}

/// The automatic choice and its cross-validation table. Each [`auto_candidates`] entry predicts
/// left-out keys ([`cross_validate`]); the rotation and the translation are chosen separately
/// (the body origin's curve does not depend on the rotation), each by `pick`: the robust
/// family's best unless another candidate wins clearly. The chosen parts are combined into one
/// configuration (not-a-knot ends for its C² parts). When too few left-out keys test a
/// segment's inside (the others are members of near-repeated pairs, [`too_few_test_segments`],
/// [`Choice::segments_untested`]), both parts are plain interpolation (`rounded`).
pub fn choose_explained(times: &[f64], poses: &[Isometry3<f64>], closure: crate::Closure) -> Result<Choice, Error> {
    choose_with(times, poses, closure, 1)
}

/// The automatic choice for bridging gaps of `run` missing keys inside the keys (marker gap
/// filling: `run` frames without a pose): [`choose_explained`] with runs of `run` consecutive
/// keys left out together ([`cross_validate_runs`]) instead of single keys, so that the
/// candidates are compared on the task itself. With too few keys for such runs (fewer than
/// `run + 3`), the leave-one-out choice.
pub fn choose_for_gaps(times: &[f64], poses: &[Isometry3<f64>], run: usize) -> Result<Choice, Error> {
    let run = if times.len() < run + 3 { 1 } else { run.max(1) };
    choose_with(times, poses, crate::Closure::Open, run)
}

/// [`choose_explained`] with left-out runs of `run` keys.
fn choose_with(times: &[f64], poses: &[Isometry3<f64>], closure: crate::Closure, run: usize) -> Result<Choice, Error> {
    if closure != crate::Closure::Open {
        return Ok(Choice::fixed(
            "time-aware (closed curve)",
            SplineOptions { closure, ..SplineOptions::time_aware() },
        ));
    }
    if times.len() < 4 {
        return Ok(Choice::fixed(
            "c2+screw-path (too few keys to cross-validate)",
            screw_path(SplineOptions::default()),
        ));
    }
    // Left-out runs (gap filling) compare the candidates of the study that settled them.
    let c = if run == 1 { candidates_for(times.len()) } else { auto_candidates() };
    let mut scores = cross_validate_runs(times, poses, &c, run)?;
    if run == 1 {
        // Left-out runs test the curve across gaps of their own length; single left-out keys
        // leave untested segments, which the excursion check covers.
        check_excursions(times, poses, &c, &mut scores)?;
    }
    let folds = scores.first().map_or(0, |s| s.rotation_folds.len());
    // Runs of left-out keys test the curve across gaps of their own length; single left-out keys
    // that sit next to a twin test none inside a segment.
    let inside = if run == 1 { folds_inside_segments(times) } else { 0 };
    let segments_untested = run == 1 && too_few_test_segments(inside, folds.saturating_sub(inside));
    let tested = inside >= FEW_FOLDS;
    let (r, t) = if segments_untested {
        let plain = scores.iter().find(|s| s.name == PLAIN).map(|s| s.name);
        (plain, plain)
    } else {
        (
            pick(&scores, |s| (s.rotation, &s.rotation_folds), Excursion::rotation_ok, tested).map(|s| s.name),
            pick(&scores, |s| (s.translation, &s.translation_folds), Excursion::translation_ok, tested).map(|s| s.name),
        )
    };
    let (Some(r), Some(t)) = (r, t) else {
        return Ok(Choice::fixed("robust (no candidate built)", robust(0.0)));
    };
    // The screw path refines a spline translation: the choice is first made without it, and
    // it replaces that choice's translation only where it is a spline, beaten clearly, and
    // beaten at the keys' own spacing too (`candidates_for`).
    let screw_picked = t == SCREW_PATH;
    let t = if screw_picked {
        let others: Vec<Score> = scores.iter().filter(|s| s.name != SCREW_PATH).cloned().collect();
        pick(&others, |s| (s.translation, &s.translation_folds), Excursion::translation_ok, tested)
            .map_or(t, |s| s.name)
    } else {
        t
    };
    let (picked_r, picked_t) = (r, t);
    let (r, t) = if run == 1 && !segments_untested {
        plain_at_the_keys_spacing(times, poses, &c, &scores, r, t)?
    } else {
        (r, t)
    };
    let t = if screw_picked && screw_path_refines(times, poses, &c, &scores, t)? { SCREW_PATH } else { t };
    let plain_at_the_keys_spacing = (r != picked_r, t != picked_t && t == PLAIN);
    let stray = |name: &str, ok: fn(&Excursion) -> bool| {
        let score = scores.iter().find(|s| s.name == name);
        score.is_some_and(|s| !ok(&s.excursion)) && scores.iter().any(|s| ok(&s.excursion))
    };
    let excursion_overruled = (stray(r, Excursion::rotation_ok), stray(t, Excursion::translation_ok));
    let get = |n: &str| c.iter().find(|x| x.0 == n).map(|x| x.1).expect("a scored candidate");
    let (ro, to) = (get(r), get(t));
    let rotation_c2 = ro.rotation == crate::RotationMode::C2;
    let translation_cubic = to.translation_spline == TranslationSpline::Cubic
        || (to.translation_spline == TranslationSpline::Matching && to.rotation == crate::RotationMode::C2);
    let options = SplineOptions {
        rotation: ro.rotation,
        rotation_tangents: ro.rotation_tangents,
        translation: to.translation,
        translation_spline: if translation_cubic { TranslationSpline::Cubic } else { TranslationSpline::CatmullRom },
        translation_tangents: to.translation_tangents,
        ends: if rotation_c2 || translation_cubic { EndCondition::NotAKnot } else { EndCondition::Reflect },
        ..SplineOptions::time_aware()
    };
    let rotation_part = match r {
        _ if rotation_c2 => "c2",
        PLAIN => "rounded-slerp",
        "shoemake" => "shoemake",
        _ if is_robust(r) => r,
        _ => "time-aware",
    };
    let translation_part = if translation_cubic {
        "cubic"
    } else if to.translation == TranslationMode::ScrewPath {
        t
    } else if t == PLAIN {
        "rounded-linear"
    } else if is_robust(t) {
        t
    } else {
        "catmull-rom"
    };
    Ok(Choice {
        name: format!("{rotation_part}+{translation_part}"),
        options,
        rotation_from: r,
        translation_from: t,
        scores,
        folds,
        segments_untested,
        segment_folds: inside,
        plain_at_the_keys_spacing,
        excursion_overruled,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn scores_every_candidate_and_chooses_per_part() {
        let times: Vec<f64> = (0..30).map(|i| i as f64 * 0.1).collect();
        let poses: Vec<_> = times
            .iter()
            .map(|&t| {
                Isometry3::new(
                    Vector3::new(30.0 * t.sin(), 5.0 * t, 0.0),
                    Vector3::new(0.5 * (2.0 * t).sin(), 0.2 * t, 0.0),
                )
            })
            .collect();
        let s = cross_validate(&times, &poses, &auto_candidates()).unwrap();
        assert!(s.iter().all(|x| x.rotation_folds.len() == 28));
        assert_eq!(s.len(), auto_candidates().len());
        assert!(s.iter().all(|x| x.rotation.is_finite() && x.translation.is_finite()));
        // The combined score: each error relative to the best candidate's, summed; best first.
        let best_r = s.iter().map(|x| x.rotation).fold(f64::INFINITY, f64::min);
        let best_t = s.iter().map(|x| x.translation).fold(f64::INFINITY, f64::min);
        for x in &s {
            assert!((x.combined - (x.rotation / best_r + x.translation / best_t)).abs() < 1e-12, "{x:?}");
        }
        assert!(s.windows(2).all(|w| w[0].combined <= w[1].combined));
        let (name, o) = choose(&times, &poses).unwrap();
        // Smooth noise-free data: the cubic translation predicts best.
        assert!(name.ends_with("+cubic"), "{name}");
        // The name says what the rotation is: "c2+…" exactly when it is the C² one.
        assert_eq!(name.starts_with("c2+"), o.rotation == crate::RotationMode::C2, "{name}: {o:?}");
        // The C² part has not-a-knot ends.
        assert_eq!((o.translation_spline, o.ends), (TranslationSpline::Cubic, EndCondition::NotAKnot));
        assert!(KinematicSpline::new(&times, &poses, &o).is_ok());
    }

    #[test]
    fn closed_curves_get_a_c1_choice_that_builds() {
        let times: Vec<f64> = (0..8).map(|i| i as f64).collect();
        let poses: Vec<_> = times
            .iter()
            .map(|&t| Isometry3::new(Vector3::new(t.sin(), t.cos(), 0.0), Vector3::new(0.0, 0.0, 0.7 * t)))
            .collect();
        let closure = crate::Closure::Closed { period: Some(9.0) };
        let (name, o) = choose_for(&times, &poses, closure).unwrap();
        assert!(name.contains("closed") && o.closure == closure && o.rotation == crate::RotationMode::TimeAware);
        assert!(KinematicSpline::new(&times, &poses, &o).is_ok());
    }

    #[test]
    fn a_spline_must_win_clearly_at_the_keys_spacing_only_by_the_margin_asked() {
        // d(¼) = 1.75 d₁ − 0.75 d₂ = 1.75·0.2 − 0.75·0.4 = 0.05, with a spread that makes its
        // standard error about 0.5: ahead without a margin, not by a quarter of one.
        let one: Vec<f64> = (0..60).map(|i| if i % 2 == 0 { 2.2 } else { -1.8 }).collect();
        let two: Vec<f64> = (0..60).map(|i| if i % 2 == 0 { 2.4 } else { -1.6 }).collect();
        assert!(wins_at_the_keys_spacing(&one, &two, 0.0));
        assert!(!wins_at_the_keys_spacing(&one, &two, KEYS_SPACING_MARGIN));
        // The same means on folds that agree: a clear win.
        assert!(wins_at_the_keys_spacing(&[0.2; 60], &[0.4; 60], KEYS_SPACING_MARGIN));
        // A negative extrapolation loses whatever the margin.
        assert!(!wins_at_the_keys_spacing(&[0.1; 60], &[0.5; 60], 0.0));
    }

    #[test]
    fn plain_interpolation_wins_at_the_keys_spacing_when_its_deficit_is_noise() {
        // Smooth motion: the spline's advantage grows as plain interpolation's bias, twice as
        // large with two keys left out; at the keys' own spacing it is a quarter: still ahead.
        assert!(!plain_wins_at_the_keys_spacing(1.0, 2.0));
        // Noisy keys: plain interpolation amplifies the noise less (a constant −0.3) and its
        // bias costs 0.4 per unit: 0.1 ahead at one left out, 0.5 at two, −0.2 mid-segment.
        assert!(plain_wins_at_the_keys_spacing(0.1, 0.5));
        // Plain interpolation already better at one key left out stays better.
        assert!(plain_wins_at_the_keys_spacing(-0.1, -0.05));
        // The break-even: d₁ = ¾ (d₂ − d₁).
        assert!(!plain_wins_at_the_keys_spacing(0.3, 0.7 - 1e-9));
        assert!(plain_wins_at_the_keys_spacing(0.3, 0.7 + 1e-9));
    }

    #[test]
    fn a_candidate_must_win_clearly_over_the_robust_one() {
        // Lower on average but only by luck of one fold: not clear.
        assert!(!wins_clearly(&[1.0, 1.0, 1.0, 1.0, 0.1], &[0.9; 5]));
        // Lower on every fold: clear.
        assert!(wins_clearly(&[0.5, 0.6, 0.55], &[0.9, 0.9, 0.9]));
        assert!(!wins_clearly(&[0.9, 0.9], &[0.9, 0.9]), "a tie is no win");
        // Lower by 0.2 on average, paired differences −0.5, 0.1, −0.5, 0.1: their standard error
        // is √(0.12/4) = 0.17, so the win is clear at half of it (and would not be against the
        // spread itself, √0.12 = 0.35).
        assert!(wins_clearly(&[0.4, 1.0, 0.4, 1.0], &[0.9; 4]));
        // Differences −0.4, 0.2, −0.4, 0.2: lower by 0.1, more than half the standard error
        // (0.087) but less than half the spread (0.17): clear.
        assert!(wins_clearly(&[0.5, 1.1, 0.5, 1.1], &[0.9; 4]));
        // Differences −1.27, 0.73, −1.27, 0.73: lower by 0.27, their sample standard deviation
        // (divisor k − 1) 1.15, the standard error 0.577: 0.47 of it, just short of clear (with
        // the divisor k it would be 0.54).
        assert!(!wins_clearly(&[0.73, 2.73, 0.73, 2.73], &[2.0; 4]));
        // Unpaired lengths are no win.
        assert!(!wins_clearly(&[0.1, 0.1, 0.1], &[0.9, 0.9]));
        assert!(!wins_clearly(&[], &[]));
    }

    #[test]
    fn with_few_folds_a_clear_win_replaces_the_robust_choice() {
        let score = |name, folds: Vec<f64>| Score {
            name,
            rotation: folds.iter().sum::<f64>() / folds.len() as f64,
            translation: 1.0,
            combined: 0.0,
            rotation_folds: folds,
            translation_folds: vec![1.0; 5],
            excursion: Excursion::default(),
        };
        let scores = [
            score("robust", vec![0.9; 5]),
            score("rounded", vec![0.95; 5]),
            score("c2", vec![0.5, 0.6, 0.55, 0.5, 0.6]),
            score("time-aware", vec![1.0, 1.0, 1.0, 1.0, 0.1]),
        ];
        assert!(scores[0].rotation_folds.len() < FEW_FOLDS);
        fn rotation(s: &Score) -> (f64, &[f64]) {
            (s.rotation, &s.rotation_folds)
        }
        assert_eq!(pick(&scores, rotation, |_| true, false).unwrap().name, "c2", "lower on every fold: a clear win");
        // Without c2: time-aware's mean is lower than robust's, but only by one fold's luck.
        let rest = [scores[0].clone(), scores[1].clone(), scores[3].clone()];
        assert_eq!(pick(&rest, rotation, |_| true, false).unwrap().name, "robust");
        // With many folds the best mean leaves plain interpolation only by a clear win.
        let many = |name, folds: Vec<f64>| Score { rotation_folds: folds.clone(), ..score(name, folds) };
        let noisy: Vec<f64> = (0..40).map(|i| if i % 2 == 0 { 1.0 } else { 0.6 }).collect();
        let plain = many("rounded", noisy.clone());
        // Lower on a quarter of the folds, higher on the rest: a lower mean by 0.2 standard errors.
        let lucky =
            many("c2", noisy.iter().enumerate().map(|(i, x)| x + if i % 4 == 0 { -0.2 } else { 0.062 }).collect());
        assert!(lucky.rotation < plain.rotation);
        assert!(plain.rotation_folds.len() >= FEW_FOLDS);
        assert_eq!(pick(&[lucky.clone(), plain.clone()], rotation, |_| true, false).unwrap().name, "rounded");
        let better = many("c2", noisy.iter().map(|x| x - 0.05).collect());
        assert_eq!(pick(&[better, plain.clone()], rotation, |_| true, false).unwrap().name, "c2");
        // A clear winner whose curve strays between the keys is not chosen.
        let mut stray = scores.clone();
        stray[2].excursion.rotation = 2.0 * crate::excursion::EXCURSION_LIMIT;
        assert_eq!(pick(&stray, rotation, Excursion::rotation_ok, false).unwrap().name, "robust");
        // With many left-out keys testing segments, a clear win overrules the excursion check;
        // a win within the folds' noise does not.
        let mut strays = [better_than(&plain, "c2", 0.05), plain.clone()];
        strays[0].excursion.rotation = 2.0 * crate::excursion::EXCURSION_LIMIT;
        assert_eq!(pick(&strays, rotation, Excursion::rotation_ok, false).unwrap().name, "rounded");
        assert_eq!(pick(&strays, rotation, Excursion::rotation_ok, true).unwrap().name, "c2");
        let mut lucky_stray = [lucky, plain];
        lucky_stray[0].excursion.rotation = 2.0 * crate::excursion::EXCURSION_LIMIT;
        assert_eq!(pick(&lucky_stray, rotation, Excursion::rotation_ok, true).unwrap().name, "rounded");
    }

    /// `of` with every rotation fold lower by `by`, named `name`.
    fn better_than(of: &Score, name: &'static str, by: f64) -> Score {
        let folds: Vec<f64> = of.rotation_folds.iter().map(|x| x - by).collect();
        Score { name, rotation: folds.iter().sum::<f64>() / folds.len() as f64, rotation_folds: folds, ..of.clone() }
    }

    #[test]
    fn near_repeated_parameters_keep_the_robust_rotation() {
        // Static positions against a measured parameter: two pairs of keys almost on top of each
        // other in the parameter but 10° apart in the other rotation components.
        let times = [-25.1, -23.9, -20.1, 0.0, 25.4, 35.0, 35.6];
        let off = [0.0, 10.0, -4.0, 3.0, -2.0, 8.0, -9.0f64];
        let poses: Vec<_> = times
            .iter()
            .zip(off)
            .map(|(&t, o): (&f64, f64)| {
                Isometry3::new(
                    Vector3::new(0.3 * t, 0.1 * o, 0.0),
                    Vector3::new(0.6 * t.to_radians(), o.to_radians(), 0.3 * o.to_radians()),
                )
            })
            .collect();
        let c = choose_explained(&times, &poses, crate::Closure::Open).unwrap();
        assert!(is_robust(c.rotation_from), "{c:?}");
        // A robust rotation is not named C², and with it the ends are not-a-knot only for a
        // cubic translation.
        assert_eq!(c.name.starts_with("c2+"), c.options.rotation == crate::RotationMode::C2, "{c:?}");
        let cubic = c.options.translation_spline == TranslationSpline::Cubic;
        assert_eq!(c.options.ends == EndCondition::NotAKnot, cubic, "{c:?}");
        assert_eq!(c.scores.len(), auto_candidates().len());
        assert_eq!(c.folds, 5);
    }

    #[test]
    fn twins_at_both_ends_of_one_long_segment_give_plain_interpolation() {
        // Four scans: a near-repeated pair at each end of one long segment. Both left-out keys
        // are predicted from their twins, so no fold tests the long segment.
        // The poses follow a smooth curve, on which a C² spline predicts each twin best; the
        // rule gives that up, as the folds cannot tell a smooth curve from the CT-like scans
        // whose long segment the C² spline misses (`families seeds`, docs/validation.md).
        let times = [-19.6, -18.0, 32.5, 33.7];
        let poses: Vec<_> = times
            .iter()
            .map(|&t: &f64| {
                let bend = 0.01 * t * t;
                Isometry3::new(
                    Vector3::new(0.3 * t, bend, 0.0),
                    Vector3::new((0.6 * t).to_radians(), (0.5 * bend).to_radians(), 0.0),
                )
            })
            .collect();
        let c = choose_explained(&times, &poses, crate::Closure::Open).unwrap();
        assert!(c.segments_untested, "{c:?}");
        assert_eq!(
            (c.rotation_from, c.translation_from, c.name.as_str()),
            ("rounded", "rounded", "rounded-slerp+rounded-linear")
        );
        // The rule decides: the scores alone would take another rotation.
        let r = pick(&c.scores, |s| (s.rotation, &s.rotation_folds), Excursion::rotation_ok, false).unwrap();
        assert_ne!(r.name, "rounded", "{:?}", c.scores);
        // Evenly spread keys: both folds test a segment, and the rule is off.
        let spaced = [-19.6, 0.0, 20.0, 33.7];
        assert!(!choose_explained(&spaced, &poses, crate::Closure::Open).unwrap().segments_untested);
    }

    #[test]
    fn twins_outnumbering_the_folds_inside_segments_give_plain_interpolation() {
        // Eight scans with two near-repeated pairs in the middle (ct-like-7's shape): of the six
        // left-out keys four sit next to a twin and two test a segment, too few to choose by.
        let poses_at = |times: &[f64]| -> Vec<Isometry3<f64>> {
            times
                .iter()
                .map(|&t: &f64| {
                    let bend = 0.01 * t * t;
                    Isometry3::new(
                        Vector3::new(0.3 * t, bend, 0.0),
                        Vector3::new((0.6 * t).to_radians(), (0.5 * bend).to_radians(), 0.0),
                    )
                })
                .collect()
        };
        let scans = [-34.0, -20.0, -0.2, 0.2, 11.2, 11.6, 23.0, 35.1];
        let c = choose_explained(&scans, &poses_at(&scans), crate::Closure::Open).unwrap();
        assert_eq!((c.folds, c.segment_folds), (6, 2), "{c:?}");
        assert!(c.segments_untested, "{c:?}");
        assert_eq!(c.name, "rounded-slerp+rounded-linear");
        // Three more scans away from the pairs: five test a segment against four beside a twin.
        let more = [-34.0, -27.0, -20.0, -10.0, -0.2, 0.2, 11.2, 11.6, 23.0, 29.0, 35.1];
        let c = choose_explained(&more, &poses_at(&more), crate::Closure::Open).unwrap();
        assert_eq!((c.folds, c.segment_folds), (9, 5), "{c:?}");
        assert!(!c.segments_untested, "{c:?}");
        // Evenly spaced keys whose last interval is short (few-keys-6: frames 0, 7, …, 28, 30):
        // one fold beside a "twin" among four, and the scores choose.
        let even = [0.0, 7.0, 14.0, 21.0, 28.0, 30.0];
        let c = choose_explained(&even, &poses_at(&even), crate::Closure::Open).unwrap();
        assert_eq!((c.folds, c.segment_folds), (4, 3), "{c:?}");
        assert!(!c.segments_untested, "{c:?}");
    }

    #[test]
    fn linear_is_slerp_and_linear_and_the_candidates_are_c1() {
        let times = [0.0, 0.3, 1.0, 1.2, 2.0];
        let poses: Vec<_> = times
            .iter()
            .map(|&t: &f64| Isometry3::new(Vector3::new(t * t, t.sin(), 1.0), Vector3::new(0.4 * t, 0.1 * t * t, 0.0)))
            .collect();
        let s = KinematicSpline::new(&times, &poses, &linear()).unwrap();
        let u = 0.37;
        let t = times[1] + u * (times[2] - times[1]);
        let p = s.pose(t).unwrap();
        let want_r = crate::slerp::slerp(&poses[1].rotation, &poses[2].rotation, u);
        let want_d = poses[1].translation.vector * (1.0 - u) + poses[2].translation.vector * u;
        assert!(angle_between(&p.rotation, &want_r) < 1e-12);
        assert!((p.translation.vector - want_d).norm() < 1e-12);
        // The robust and the rounded candidates' velocities agree on both sides of every knot;
        // the rounded one is the slerp and the straight line in the middle of every segment.
        for o in [robust(0.0), rounded()] {
            let r = KinematicSpline::new(&times, &poses, &o).unwrap();
            // One-sided values at each interior knot: the end of segment k − 1, the start of k.
            for k in 1..4 {
                let (a, b) = (r.sample_on_segment(k - 1, 1.0), r.sample_on_segment(k, 0.0));
                assert!((a.angular_velocity - b.angular_velocity).norm() < 1e-12, "{k}");
                assert!((a.linear_velocity - b.linear_velocity).norm() < 1e-12, "{k}");
            }
        }
        let r = KinematicSpline::new(&times, &poses, &rounded()).unwrap();
        let p = r.pose(t).unwrap();
        assert!(angle_between(&p.rotation, &want_r) < 1e-12);
        assert!((p.translation.vector - want_d).norm() < 1e-12);
        let (a, b) = (r.sample(times[1] - 1e-7).unwrap(), s.sample(times[1] - 1e-7).unwrap());
        assert!((a.linear_velocity - b.linear_velocity).norm() > 1e-3, "rounded at the key, not linear");
    }

    #[test]
    fn the_candidates_are_distinct_and_named_for_their_rotation() {
        for list in [candidates(), auto_candidates()] {
            for (i, (a, oa)) in list.iter().enumerate() {
                for (b, ob) in &list[..i] {
                    assert!(a != b && oa != ob, "{a} and {b}: the same candidate twice");
                }
            }
        }
        // The robust candidate: guarded rotation tangents, the span rule for the body origin.
        let r = robust(0.3);
        assert_eq!(
            (r.rotation_tangents, r.translation_tangents),
            (crate::Tangents::guarded(0.3), crate::Tangents::span(0.3))
        );
        let o = time_aware_cubic();
        assert_eq!(
            (o.rotation, o.translation_spline, o.ends),
            (crate::RotationMode::TimeAware, TranslationSpline::Cubic, EndCondition::NotAKnot)
        );
    }

    #[test]
    fn runs_are_interior_and_symmetric() {
        for (n, run) in [(10, 3), (40, 20), (200, 5), (1001, 80), (23, 20)] {
            let f = folds(n, run);
            let mirrored: Vec<usize> = f.iter().rev().map(|j| n - run - j).collect();
            assert_eq!(f, mirrored, "n = {n}, run = {run}");
            let cap = if run > 1 { GAP_FOLDS } else { CV_FOLDS };
            assert!(!f.is_empty() && f.len() <= cap, "n = {n}, run = {run}");
            assert!(f.iter().all(|&j| j >= 1 && j + run < n), "n = {n}, run = {run}: {f:?}");
        }
    }

    #[test]
    fn a_left_out_run_is_predicted_by_the_spline_without_it() {
        let times: Vec<f64> = (0..40).map(|i| i as f64 * 0.05 + 0.001 * ((i * 7) % 5) as f64).collect();
        let poses: Vec<_> = times
            .iter()
            .map(|&t| {
                Isometry3::new(Vector3::new(t.sin(), 2.0 * t, t * t), Vector3::new((3.0 * t).sin(), 0.4 * t, 0.1))
            })
            .collect();
        let run = 6;
        let c = [("c2", SplineOptions::c2())];
        let s = cross_validate_runs(&times, &poses, &c, run).unwrap();
        let f = folds(times.len(), run);
        assert_eq!(s[0].rotation_folds.len(), f.len());
        // The fold starting at j: the spline through the window's keys without j..j + run.
        let (k, &j) = f.iter().enumerate().find(|(_, &j)| j > CV_WINDOW).unwrap();
        let keep: Vec<usize> = (j - CV_WINDOW..j + run + CV_WINDOW).filter(|i| !(j..j + run).contains(i)).collect();
        let t: Vec<f64> = keep.iter().map(|&i| times[i]).collect();
        let p: Vec<_> = keep.iter().map(|&i| poses[i]).collect();
        let spline = KinematicSpline::new(&t, &p, &SplineOptions::c2()).unwrap();
        let (mut r, mut d) = (0.0, 0.0);
        for i in j..j + run {
            let q = spline.pose(times[i]).unwrap();
            r += angle_between(&q.rotation, &poses[i].rotation) / run as f64;
            d += (q.translation.vector - poses[i].translation.vector).norm() / run as f64;
        }
        assert!((s[0].rotation_folds[k] - r).abs() < 1e-15 && (s[0].translation_folds[k] - d).abs() < 1e-15);
        // Runs of one key are leave-one-out; too few keys for the run is an error, and the gap
        // choice then falls back to leave-one-out.
        assert_eq!(cross_validate_runs(&times, &poses, &c, 1).unwrap(), cross_validate(&times, &poses, &c).unwrap());
        assert!(cross_validate_runs(&times[..8], &poses[..8], &c, 6).is_err());
        let short = choose_for_gaps(&times[..8], &poses[..8], 6).unwrap();
        assert_eq!(short, choose_explained(&times[..8], &poses[..8], crate::Closure::Open).unwrap());
        // One key more, run + 3, is enough: the two runs 1..7 and 2..8 are left out.
        assert_eq!(choose_for_gaps(&times[..9], &poses[..9], 6).unwrap().folds, 2);
    }

    #[test]
    fn many_keys_give_cv_folds_spread_from_end_to_end() {
        // More starts than the cap (CV_FOLDS for single keys, GAP_FOLDS for longer runs):
        // exactly that many runs, the first starting at key 1, the last ending at key n − 2, and
        // no two neighbouring starts further apart than the even spacing
        // (starts − 1) / (cap − 1), rounded, allows.
        for (n, run) in [(63, 1), (100, 1), (200, 1), (1001, 1), (500, 3), (800, 5), (1001, 80)] {
            let f = folds(n, run);
            let starts = n - 1 - run;
            let cap = if run > 1 { GAP_FOLDS } else { CV_FOLDS };
            assert_eq!(f.len(), cap, "n = {n}, run = {run}");
            assert_eq!((f[0], f[f.len() - 1]), (1, starts), "n = {n}, run = {run}");
            let gap = f.windows(2).map(|w| w[1] - w[0]).max().unwrap();
            assert!(gap <= (starts - 1) / (cap - 1) + 2, "n = {n}, run = {run}: gap {gap}");
        }
        // Fewer starts than GAP_FOLDS: every one.
        assert_eq!(folds(130, 3), (1..=126).collect::<Vec<_>>());
    }

    #[test]
    fn folds_are_symmetric() {
        for n in [10, 61, 62, 200, 1001] {
            let f = folds(n, 1);
            let mirrored: Vec<usize> = f.iter().rev().map(|j| n - 1 - j).collect();
            assert_eq!(f, mirrored, "n = {n}");
            assert!(f.len() <= CV_FOLDS && f.iter().all(|&j| j >= 1 && j <= n - 2));
        }
    }
}
