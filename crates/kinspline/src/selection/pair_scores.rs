//! The candidates scored with runs of two consecutive keys left out: the second spacing from
//! which the choice's rules extrapolate to the keys' own ([`at_the_keys_spacing`]), each
//! candidate scored at most once per choice whichever rules ask for it.
//!
//! [`at_the_keys_spacing`]: super::keys_spacing::at_the_keys_spacing

use nalgebra::Isometry3;

use super::cross_validation::{score_runs, spread, Score, CV_FOLDS};
use crate::options::SplineOptions;
use crate::Error;

/// The first keys of the runs of two that [`PairScores`] leaves out: at most [`CV_FOLDS`] runs
/// spread over the interior.
pub(super) fn pair_firsts(n: usize) -> Vec<usize> {
    spread(&(1..n - 2).collect::<Vec<_>>(), CV_FOLDS)
}

/// The pair scores of one choice's keys, filled as the rules ask for candidates: the
/// keys'-spacing check of plain interpolation (the chosen parts and plain interpolation), the C²
/// rotation against its C¹ rival (the C² rotation, which that check has usually scored already,
/// and the rival) and the screw path's refinement (the screw path and the translation without
/// it). Each candidate's pair scores depend on it and the keys alone (a candidate that cannot be
/// built on a run is left out of the table, as [`score_runs`] does), so scoring them together or
/// one by one gives the same folds; scoring each once saves [`CV_FOLDS`] builds per candidate
/// that two rules share (the C² rotation, examined by the first two; a spline translation, by the
/// first and the third).
pub(super) struct PairScores<'a> {
    times: &'a [f64],
    poses: &'a [Isometry3<f64>],
    candidates: &'a [(&'static str, SplineOptions)],
    /// The candidates asked for so far, whether or not they could be built.
    asked: Vec<&'static str>,
    scores: Vec<Score>,
}

impl<'a> PairScores<'a> {
    /// No candidate scored yet, on these keys, among these candidates.
    pub(super) fn new(
        times: &'a [f64],
        poses: &'a [Isometry3<f64>],
        candidates: &'a [(&'static str, SplineOptions)],
    ) -> Self {
        PairScores { times, poses, candidates, asked: Vec::new(), scores: Vec::new() }
    }

    /// The keys' parameter values.
    pub(super) fn times(&self) -> &'a [f64] {
        self.times
    }

    /// The candidates the scores are taken among.
    pub(super) fn candidates(&self) -> &'a [(&'static str, SplineOptions)] {
        self.candidates
    }

    /// The scores of the candidates named in `names` (those that could be built), each scored
    /// the first time it is asked for. Their `combined` score is relative to the candidates
    /// scored with them; the rules read the folds only.
    pub(super) fn of(&mut self, names: &[&'static str]) -> Result<Vec<Score>, Error> {
        let new: Vec<(&'static str, SplineOptions)> =
            self.candidates.iter().filter(|c| names.contains(&c.0) && !self.asked.contains(&c.0)).cloned().collect();
        if !new.is_empty() {
            let firsts = pair_firsts(self.times.len());
            self.scores.extend(score_runs(self.times, self.poses, &new, 2, &firsts)?);
            self.asked.extend(new.iter().map(|c| c.0));
        }
        Ok(self.scores.iter().filter(|s| names.contains(&s.name)).cloned().collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::selection::auto_candidates;
    use nalgebra::Vector3;

    /// Asked for by three rules in turn, overlapping, each candidate is scored once, and its
    /// folds are those of all the names scored together.
    #[test]
    fn each_candidate_is_scored_once_with_the_folds_of_a_joint_scoring() {
        let times: Vec<f64> = (0..40).map(|i| i as f64 * 0.05).collect();
        let poses: Vec<_> = times
            .iter()
            .map(|&t| {
                Isometry3::new(Vector3::new(10.0 * t.sin(), t * t, 0.0), Vector3::new(0.3 * t, (2.0 * t).sin(), 0.1))
            })
            .collect();
        let candidates = auto_candidates();
        let names: Vec<&'static str> = candidates.iter().map(|c| c.0).take(3).collect();
        let mut pairs = PairScores::new(&times, &poses, &candidates);
        let first = pairs.of(&[names[0], names[1]]).unwrap();
        let second = pairs.of(&[names[1], names[2]]).unwrap();
        let third = pairs.of(&[names[0], names[2], names[1]]).unwrap();
        assert_eq!((first.len(), second.len(), third.len()), (2, 2, 3));
        assert_eq!(pairs.scores.len(), 3, "no candidate scored twice");
        let named: Vec<_> = candidates.iter().filter(|c| names.contains(&c.0)).cloned().collect();
        let joint = score_runs(&times, &poses, &named, 2, &pair_firsts(times.len())).unwrap();
        for s in &joint {
            let shared = third.iter().find(|x| x.name == s.name).expect("scored");
            assert_eq!(shared.rotation_folds, s.rotation_folds, "{}", s.name);
            assert_eq!(shared.translation_folds, s.translation_folds, "{}", s.name);
            assert_eq!(shared.rotation_folds.len(), pair_firsts(times.len()).len());
        }
    }
}
