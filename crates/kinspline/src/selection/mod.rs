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
//!
//! Where each part lives:
//! - [`candidates`](self::candidates()): the candidates and the fixed configurations, and what
//!   each guards against (`candidates.rs`);
//! - `cross_validation.rs`: the folds and the scores ([`cross_validate`], [`Score`]);
//! - `clear_win.rs`: the rule of one part on noisy scores ([`wins_clearly`], [`FEW_FOLDS`],
//!   [`CLEAR_WIN`]);
//! - `untested_segments.rs`: when too few left-out keys test a segment ([`MIN_SEGMENT_FOLDS`]);
//! - `keys_spacing.rs`: the extrapolation to the keys' own spacing ([`MID_SEGMENT_BIAS`],
//!   [`KEYS_SPACING_MARGIN`]);
//! - `pair_scores.rs`: the candidates scored with two consecutive keys left out, each once per
//!   choice, for the rules that extrapolate to the keys' own spacing;
//! - `c2_against_c1.rs`: the C² rotation against its best C¹ rival at the keys' own spacing
//!   ([`END_KEYS`], [`EVEN_SPACING`]);
//! - `choice.rs`: the choice itself, made of those ([`choose_explained`], [`Choice`]).
//!
//! A new candidate goes into `candidates.rs`; a new rule on the scores into a file of its own,
//! called from `choice.rs`.

mod c2_against_c1;
mod candidates;
mod choice;
mod clear_win;
mod cross_validation;
mod keys_spacing;
mod pair_scores;
mod untested_segments;

pub use c2_against_c1::{END_KEYS, EVEN_SPACING};
pub use candidates::{
    auto_candidates, candidates, linear, robust, rounded, rounded_screw, screw_path, shoemake, time_aware_cubic,
    SCREW_PATH,
};
pub use choice::{choose, choose_explained, choose_for, choose_for_gaps, Choice};
pub use clear_win::{wins_clearly, CLEAR_WIN, FEW_FOLDS};
pub(crate) use cross_validation::spread;
pub use cross_validation::{cross_validate, cross_validate_runs, Score, CV_FOLDS, CV_WINDOW, GAP_FOLDS};
pub use keys_spacing::{KEYS_SPACING_MARGIN, MID_SEGMENT_BIAS, SCATTER_GROWTH};
pub use untested_segments::MIN_SEGMENT_FOLDS;

#[cfg(test)]
mod tests;
