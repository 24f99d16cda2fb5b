//! Scoring the candidates on the keys themselves: each predicts keys (or runs of keys) it was
//! not given, from the [`CV_WINDOW`] keys on either side, at most [`CV_FOLDS`] (or
//! [`GAP_FOLDS`]) folds spread symmetrically over the interior.

use nalgebra::Isometry3;

use crate::excursion::{excursion, uneven_segments, Excursion};
use crate::options::SplineOptions;
use crate::slerp::angle_between;
use crate::{Error, KinematicSpline};

/// Largest number of left-out keys.
pub const CV_FOLDS: usize = 60;

/// Largest number of left-out runs of more than one key
/// ([`choose_for_gaps`](super::choice::choose_for_gaps)). Across a run of many missing samples the
/// errors spread over two orders of magnitude (fast hand motion, 10–20 frames at 70 Hz: the 95th
/// percentile three times the mean), so the candidates' means differ by less than their standard
/// errors with [`CV_FOLDS`] runs; four times as many halve those. On the fill study
/// (docs/validation.md), 60 runs chose worse than the C² spline at the Optotrak 10- and 20-frame
/// gaps of the whole cluster; 240 and 480 both chose better than it, and agreed with each other to
/// 8 % on every cell of the study. The cost stays bounded: each run is predicted from its
/// [`CV_WINDOW`] neighbours.
pub const GAP_FOLDS: usize = 240;

/// Keys on each side of a left-out key used to predict it: the influence of a key on a cubic
/// spline decays by a factor ~3.7 per knot (the C² spline; less for the local C¹ ones), so eight
/// neighbours make the window's prediction equal to the whole spline's to ~1e-4 relative.
pub const CV_WINDOW: usize = 8;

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
pub(super) fn folds(n: usize, run: usize) -> Vec<usize> {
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
pub(super) fn score_runs(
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

/// The score of the candidate `name` in `scores`.
pub(super) fn score_of<'a>(scores: &'a [Score], name: &str) -> Option<&'a Score> {
    scores.iter().find(|s| s.name == name)
}

/// Fills in each score's [`Excursion`] over the keys' uneven segments.
pub(super) fn check_excursions(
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
