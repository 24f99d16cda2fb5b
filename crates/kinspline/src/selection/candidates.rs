//! The candidates of the automatic choice and the fixed configurations of the validation study,
//! and what each guards against.

use crate::options::{SplineOptions, Synchronisation, TranslationMode, TranslationSpline};
use crate::EndCondition;

use super::clear_win::FEW_FOLDS;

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

/// The robust candidate: time-aware C¹ rotation with the guarded tangents
/// ([`TangentRule::Guarded`](crate::TangentRule::Guarded)) and tension `tension`, and the body
/// origin by C¹ Catmull–Rom, reflected ends. With even spacing and no tension it
/// is the paper's uniform Catmull–Rom construction (in the tangent space), with moderately
/// uneven spacing the time-aware one; at near-repeated parameter values its velocities stay
/// bounded by the neighbouring displacements.
///
/// The body origin takes the pure spacing-robust rule
/// ([`TangentRule::Span`](crate::TangentRule::Span)): on gappy capture the guarded rule's
/// translation scored better on the keys than it predicted the held-out frames (OptiTrack ArmL, 16
/// % worse than the cubic spline it displaced), while the cubic and time-aware candidates already
/// cover smooth uneven translation.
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

/// [`rounded`] with the body origin along the screw motion between consecutive poses, its
/// corners rounded alike ([`TranslationMode::ScrewPath`] with
/// [`TangentRule::Rounded`](crate::TangentRule::Rounded), `crate::rounded_screw`): with the
/// rounded rotation, which it shares, the pose is piecewise ScLERP with rounded corners, plain
/// interpolation on SE(3). It is what the automatic choice falls back to where too few left-out
/// keys test the curve inside a segment ([`Choice::segments_untested`](super::Choice)): the keys
/// cannot judge any curve there, and of the two plain interpolations this one does not depend on
/// which body point is the origin (straight-line interpolation of the origin does: the screw
/// path of every body point is the same motion), and it carries an origin that turns about a
/// remote joint on its arc, where the straight line cuts the chord (the paper's point about the
/// helical axis, Eq. 1 and 2, taken between consecutive poses). Measured on the CT-like series
/// of 56 fresh seed sets (`families seeds 6 90000` … `200000`, step 2000; 1008 instances): the
/// default's translation 2.7 % better than with the straight line (geometric mean), more than
/// 0.5 % better at 676 and more than 0.5 % worse at 10 (at most 1.019× slerp + linear); nothing
/// else changed. With 1 mm noise on the origins and a joint centre drifting 3 mm per scan
/// (30 seeds, a scratch variant of the generator), piecewise ScLERP predicted the left-out scans'
/// origins as well as the straight line did (geometric mean of the ratio 0.998, the worst 1.026
/// of 90); without them, 0.974.
/// It is not a candidate of the scores: offered to leave-one-out in place of [`rounded`], it
/// won at the four keys of `few-keys-4` and was up to 2.4× behind the C² spline chosen before,
/// and on `noisy-dense` (an origin noisier than its rotation) it lost to the splines clearly more
/// often than the straight line, which left four more instances more than 2 % behind slerp +
/// linear.
pub fn rounded_screw() -> SplineOptions {
    screw_path(rounded())
}

/// The paper's rotation made C¹ in the real parameter: Shoemake's tangent directions with the
/// spacing adjustment ([`TangentRule::Bisect`](crate::TangentRule::Bisect)), equal to the
/// paper's rotation on evenly spaced keys; the body origin by time-aware Catmull–Rom.
pub fn shoemake() -> SplineOptions {
    SplineOptions { rotation_tangents: crate::Tangents::BISECT, ..SplineOptions::time_aware() }
}

/// Name of plain interpolation among [`auto_candidates`] ([`rounded`]): the floor's C¹ stand-in,
/// which the choice leaves only for a clear win and falls back to where the scores cannot judge.
pub(super) const PLAIN: &str = "rounded";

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

/// Name of the screw-path candidate (`candidates_for`).
pub const SCREW_PATH: &str = "screw-path";

/// The candidates [`choose_explained`](super::choice::choose_explained) scores for `n` keys:
/// [`auto_candidates`], and with at least [`FEW_FOLDS`] left-out keys the body origin along the
/// time-aware screw path ([`screw_path`] of [`SplineOptions::time_aware`], C¹,
/// direction-independent and invariant to the global frame like the screw mode), a translation
/// candidate for a body carried on arcs by its rotation (a hand about the wrist, sampled with long
/// intervals: `heavy-tailed-jitter`, where it is the best translation at 76 of 90 fresh seeds, by
/// up to 1.6×). With fewer folds it is left out: with four keys each left-out key is predicted from
/// three, where the screw path beats the cubic, which loses its not-a-knot ends, and loses to it
/// with all four (`few-keys-4`, 75 % worse; docs/validation.md). Best by leave-one-out, it refines
/// the choice made without it: it replaces that choice's translation where that is a spline (not
/// plain interpolation), beaten clearly, and beaten at the keys' own spacing too
/// ([`screw_path_refines`](super::keys_spacing::screw_path_refines)).
pub(super) fn candidates_for(n: usize) -> Vec<(&'static str, SplineOptions)> {
    let mut c = auto_candidates();
    if n >= FEW_FOLDS + 2 {
        c.push((SCREW_PATH, screw_path(SplineOptions::time_aware())));
    }
    c
}

/// `base` with the body origin along the screw path ([`TranslationMode::ScrewPath`]) built with its
/// translation tangents: for a body that turns about a remote axis (a joint), the screw motion
/// carries the origin on an arc where the origin's own curve cuts the chord. The three-key fallback
/// of the automatic choice ([`choose`](super::choice::choose)) takes it with the C² rotation.
pub fn screw_path(base: SplineOptions) -> SplineOptions {
    SplineOptions { translation: TranslationMode::ScrewPath, ..base }
}

/// Whether a candidate of [`auto_candidates`] belongs to the robust family (preferred unless
/// another wins clearly): the spacing-robust tangents with their tensions, and plain
/// interpolation with rounded corners, the least sensitive to scattered keys.
pub(super) fn is_robust(name: &str) -> bool {
    name.starts_with("robust") || name == PLAIN
}
