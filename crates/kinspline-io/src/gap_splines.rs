//! The splines that bridge the gaps of a densely sampled series (pose gap filling,
//! `kinspline fill`, and marker gap filling, `kinspline fill-markers`): one configuration per gap
//! length, because which curve bridges a gap best depends on how long it is — the default
//! compares its candidates on left-out runs of that many samples
//! ([`kinspline::selection::choose_for_gaps`]) — and one spline per distinct configuration.

use std::collections::BTreeMap;

use kinspline::{KinematicSpline, SplineOptions};
use nalgebra::Isometry3;

/// The configuration (and its name) of the spline through the samples that bridges gaps of
/// `run` missing samples: the default ([`default_spline`]) or another.
pub type SplineBuilder<'a> =
    dyn Fn(&[f64], &[Isometry3<f64>], usize) -> Result<(SplineOptions, String), kinspline::Error> + 'a;

/// The default: the automatic choice made for the gap's length
/// ([`kinspline::selection::choose_for_gaps`]: the candidates compared on runs of `run`
/// samples left out together, the task of the fill, rather than on single samples).
pub fn default_spline(
    times: &[f64],
    poses: &[Isometry3<f64>],
    run: usize,
) -> Result<(SplineOptions, String), kinspline::Error> {
    let choice = kinspline::selection::choose_for_gaps(times, poses, run)?;
    Ok((choice.options, choice.name))
}

/// One spline per distinct configuration, and which one bridges each gap length.
pub struct GapSplines {
    /// Name, spline and the gap lengths it bridges (ascending).
    splines: Vec<(String, KinematicSpline, Vec<usize>)>,
    /// Gap length → index into `splines`.
    by_length: BTreeMap<usize, usize>,
}

impl GapSplines {
    /// The splines through `times`/`poses` for gaps of the given lengths (missing samples per
    /// gap; repeats allowed), each configuration from `build`.
    pub fn new(
        times: &[f64],
        poses: &[Isometry3<f64>],
        lengths: impl IntoIterator<Item = usize>,
        build: &SplineBuilder,
    ) -> Result<Self, kinspline::Error> {
        let mut s = GapSplines { splines: Vec::new(), by_length: BTreeMap::new() };
        let lengths: std::collections::BTreeSet<usize> = lengths.into_iter().collect();
        for length in lengths {
            let (options, name) = build(times, poses, length)?;
            let k = match s.splines.iter().position(|x| x.0 == name) {
                Some(k) => k,
                None => {
                    s.splines.push((name, KinematicSpline::new(times, poses, &options)?, Vec::new()));
                    s.splines.len() - 1
                }
            };
            s.splines[k].2.push(length);
            s.by_length.insert(length, k);
        }
        Ok(s)
    }

    /// The spline that bridges gaps of `length` missing samples (one of the lengths given).
    pub fn get(&self, length: usize) -> Option<&KinematicSpline> {
        self.by_length.get(&length).map(|&k| &self.splines[k].1)
    }

    /// The configuration's name; with several, each with its gap lengths, `; `-separated
    /// (`c2+cubic (gaps of 1–3, 5 frames); rounded-slerp+rounded-linear (gaps of 40 frames)`).
    /// Empty without gaps.
    pub fn name(&self) -> String {
        match self.splines.as_slice() {
            [(name, _, _)] => name.clone(),
            _ => self
                .splines
                .iter()
                .map(|(name, _, l)| format!("{name} (gaps of {} frames)", list(l)))
                .collect::<Vec<_>>()
                .join("; "),
        }
    }
}

/// Gap lengths as `1–3, 5, 8`: runs of consecutive lengths shortened.
fn list(lengths: &[usize]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < lengths.len() {
        let mut j = i;
        while j + 1 < lengths.len() && lengths[j + 1] == lengths[j] + 1 {
            j += 1;
        }
        parts.push(if j > i { format!("{}–{}", lengths[i], lengths[j]) } else { lengths[i].to_string() });
        i = j + 1;
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::list;

    #[test]
    fn gap_lengths_are_listed_with_ranges() {
        assert_eq!(list(&[1, 2, 3, 5, 8, 9]), "1–3, 5, 8–9");
        assert_eq!(list(&[12]), "12");
        assert_eq!(list(&[]), "");
    }
}
