//! Automatic choice of a configuration by cross-validation on the keys themselves: each
//! candidate predicts keys it was not given (leave one out), and the candidate with the
//! smallest combined error is chosen. No gold standard is needed.
//!
//! To stay O(N) the left-out keys are at most [`CV_FOLDS`], evenly spread over the interior,
//! and each prediction uses the [`CV_WINDOW`] keys on either side of the left-out one.

use nalgebra::Isometry3;

use crate::options::{SplineOptions, Synchronisation, TranslationMode, TranslationSpline};
use crate::slerp::angle_between;
use crate::{EndCondition, Error, KinematicSpline};

/// Largest number of left-out keys.
pub const CV_FOLDS: usize = 60;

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

/// The parts the automatic choice picks from: rotation C¹ time-aware or C², translation of the
/// body origin by Catmull–Rom or the cubic spline; not-a-knot ends for the C² parts. All of
/// them are direction-independent and invariant to the global frame, so the choice is too.
pub fn auto_candidates() -> Vec<(&'static str, SplineOptions)> {
    let c1 = SplineOptions::time_aware();
    vec![
        ("time-aware", c1),
        ("time-aware+cubic", time_aware_cubic()),
        ("c2+catmull-rom", SplineOptions { translation_spline: TranslationSpline::CatmullRom, ..SplineOptions::c2() }),
        ("c2", SplineOptions::c2()),
    ]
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
}

/// The left-out keys: every interior key, or [`CV_FOLDS`] of them spread symmetrically (the
/// set is its own mirror image, so reversed keys are scored alike).
fn folds(n: usize) -> Vec<usize> {
    if n - 2 <= CV_FOLDS {
        return (1..n - 1).collect();
    }
    let half = CV_FOLDS / 2;
    let mut f: Vec<usize> = (0..half)
        .flat_map(|k| {
            let j = 1 + k * (n - 3) / (2 * half - 1);
            [j, n - 1 - j]
        })
        .collect();
    f.sort_unstable();
    f.dedup();
    f
}

/// Scores every candidate on the keys and returns the scores, best first. Candidates that fail
/// to build on a fold (e.g. the C² iteration on huge steps) are dropped.
pub fn cross_validate(
    times: &[f64],
    poses: &[Isometry3<f64>],
    candidates: &[(&'static str, SplineOptions)],
) -> Result<Vec<Score>, Error> {
    let n = times.len();
    if n < 4 {
        return Err(Error::TooFewKeys { found: n });
    }
    let folds = folds(n);
    let mut raw: Vec<(&'static str, f64, f64)> = Vec::new();
    'candidates: for (name, o) in candidates {
        let (mut er, mut et) = (0.0, 0.0);
        for &j in &folds {
            let lo = j.saturating_sub(CV_WINDOW);
            let hi = (j + CV_WINDOW + 1).min(n);
            let (t, p): (Vec<f64>, Vec<Isometry3<f64>>) =
                (lo..hi).filter(|&i| i != j).map(|i| (times[i], poses[i])).unzip();
            let Ok(s) = KinematicSpline::new(&t, &p, o) else { continue 'candidates };
            let q = s.pose(times[j])?;
            er += angle_between(&q.rotation, &poses[j].rotation);
            et += (q.translation.vector - poses[j].translation.vector).norm();
        }
        let k = folds.len() as f64;
        raw.push((name, er / k, et / k));
    }
    let best_r = raw.iter().map(|r| r.1).fold(f64::INFINITY, f64::min).max(f64::MIN_POSITIVE);
    let best_t = raw.iter().map(|r| r.2).fold(f64::INFINITY, f64::min).max(f64::MIN_POSITIVE);
    let mut scores: Vec<Score> = raw
        .into_iter()
        .map(|(name, r, t)| Score { name, rotation: r, translation: t, combined: r / best_r + t / best_t })
        .collect();
    scores.sort_by(|a, b| a.combined.total_cmp(&b.combined));
    Ok(scores)
}

/// The automatic choice: the rotation of the [`auto_candidates`] entry with the smallest
/// cross-validated rotation error, combined with the translation of the one with the smallest
/// translation error (the parts are independent: the body origin's curve does not depend on
/// the rotation). With fewer than four keys: [`SplineOptions::default`].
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
    if closure != crate::Closure::Open {
        return Ok(("time-aware (closed curve)".into(), SplineOptions { closure, ..SplineOptions::time_aware() }));
    }
    if times.len() < 4 {
        return Ok(("default".into(), SplineOptions::default()));
    }
    let c = auto_candidates();
    let scores = cross_validate(times, poses, &c)?;
    let by = |f: fn(&Score) -> f64| scores.iter().min_by(|a, b| f(a).total_cmp(&f(b))).map(|s| s.name);
    let (Some(r), Some(t)) = (by(|s| s.rotation), by(|s| s.translation)) else {
        return Ok(("default".into(), SplineOptions::default()));
    };
    let get = |n: &str| c.iter().find(|x| x.0 == n).map(|x| x.1).expect("a scored candidate");
    let (ro, to) = (get(r), get(t));
    let rotation_c2 = ro.rotation == crate::RotationMode::C2;
    let translation_cubic = to.translation_spline == TranslationSpline::Cubic
        || (to.translation_spline == TranslationSpline::Matching && to.rotation == crate::RotationMode::C2);
    let options = SplineOptions {
        rotation: ro.rotation,
        translation_spline: if translation_cubic { TranslationSpline::Cubic } else { TranslationSpline::CatmullRom },
        ends: if rotation_c2 || translation_cubic { EndCondition::NotAKnot } else { EndCondition::Reflect },
        ..SplineOptions::time_aware()
    };
    let name = format!(
        "{}+{}",
        if rotation_c2 { "c2" } else { "time-aware" },
        if translation_cubic { "cubic" } else { "catmull-rom" }
    );
    Ok((name, options))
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
        assert_eq!(s.len(), auto_candidates().len());
        assert!(s.iter().all(|x| x.rotation.is_finite() && x.translation.is_finite()));
        let (name, o) = choose(&times, &poses).unwrap();
        // Smooth noise-free data: the cubic translation predicts best.
        assert!(name.ends_with("+cubic"), "{name}");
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
    fn folds_are_symmetric() {
        for n in [10, 61, 62, 200, 1001] {
            let f = folds(n);
            let mirrored: Vec<usize> = f.iter().rev().map(|j| n - 1 - j).collect();
            assert_eq!(f, mirrored, "n = {n}");
            assert!(f.len() <= CV_FOLDS && f.iter().all(|&j| j >= 1 && j <= n - 2));
        }
    }
}
