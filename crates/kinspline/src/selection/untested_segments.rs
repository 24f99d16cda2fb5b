//! When too few left-out keys test the curve inside a segment (the others sit beside a
//! near-repeated twin) for the scores to choose at all.

use super::clear_win::FEW_FOLDS;
use super::cross_validation::folds;

/// Fewest left-out keys that must test the curve inside a segment (`folds_inside_segments`) for the
/// scores to choose: two, the fewest from which the noise of a win can be judged
/// ([`wins_clearly`](super::clear_win::wins_clearly) compares a mean difference with its standard
/// error, which one fold cannot give). Below it the choice is plain interpolation. On the CT-like
/// families at 30 fresh seeds (`families seeds 6 90000 | 95000 | 97000 | 99000 | 101000`),
/// requiring one such key instead of two left `ct-like-7` up to 13 % behind slerp + linear, chosen
/// from one fold.
pub const MIN_SEGMENT_FOLDS: usize = 2;

/// Whether too few left-out keys test the curve inside a segment for the scores to choose: `inside`
/// of them do, `beside_twins` sit next to a near-repeated twin ([`folds_inside_segments`]). Fewer
/// than [`MIN_SEGMENT_FOLDS`] never suffice. Below [`FEW_FOLDS`], neither do as many as the twins'
/// folds or fewer: a twin's fold is predicted from its twin, where every candidate is alike, so
/// those folds dilute the mean and shrink the paired differences' standard error, and the clear-win
/// test ([`wins_clearly`](super::clear_win::wins_clearly)) then passes on the noise of the few
/// folds that test a segment. The CT-like series decide it: at 15 sets of fresh seeds (`families
/// seeds 6 90000` … `121000`) the guarded or Shoemake parts won clearly at two to four such folds
/// and lost at the left-out scan, `ct-like-11` 17 of 90 instances and `ct-like-7` 7 of 90 more than
/// 2 % behind slerp + linear or the paper's rotation (up to 1.10); with this rule 0 and 5 (up to
/// 1.08), and on three sets run only after it was fixed (123000, 125000, 127000) 8 → 3 of 180
/// instances, worst 1.052 → 1.041. Series of smooth motion are not affected: a short last interval
/// of evenly spaced keys (`few-keys-6`) is one twin's fold among four. What it gives up: where the
/// guarded rotation was truly better between the scans (`ct-like-7` at 117002: 14.5 % better than
/// slerp + linear, 7.5 % better than the paper's rotation), plain interpolation (then 7.9 % behind
/// the paper's rotation).
pub(super) fn too_few_test_segments(inside: usize, beside_twins: usize) -> bool {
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
pub(super) fn folds_inside_segments(times: &[f64]) -> usize {
    let c = crate::excursion::SPACING_CONTRAST;
    folds(times.len(), 1)
        .into_iter()
        .filter(|&j| {
            let (a, b) = (times[j] - times[j - 1], times[j + 1] - times[j]);
            a.max(b) <= c * a.min(b)
        })
        .count()
}
