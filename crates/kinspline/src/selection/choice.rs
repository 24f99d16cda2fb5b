//! The automatic choice: the candidates scored, each part picked by the rules, the parts
//! combined into one configuration, with the evidence ([`Choice`]).

use nalgebra::Isometry3;

use super::c2_against_c1::c1_at_the_keys_spacing;
use super::candidates::*;
use super::clear_win::{pick, FEW_FOLDS};
use super::cross_validation::{check_excursions, cross_validate_runs, Score};
use super::keys_spacing::{plain_at_the_keys_spacing, screw_path_refines};
use super::pair_scores::PairScores;
use super::untested_segments::{folds_inside_segments, too_few_test_segments};
use crate::excursion::Excursion;
use crate::options::{SplineOptions, TranslationMode, TranslationSpline};
use crate::{EndCondition, Error};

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
    /// near-repeated pairs, predicted from their twins: fewer than
    /// [`MIN_SEGMENT_FOLDS`](super::untested_segments::MIN_SEGMENT_FOLDS), or fewer than
    /// [`FEW_FOLDS`] and no more than the twins' folds), so both parts are plain interpolation
    /// (`rounded`, the body origin along the screw motion between consecutive poses:
    /// [`rounded_screw`](super::rounded_screw)) whatever the scores ([`choose_explained`]).
    pub segments_untested: bool,
    /// Number of left-out keys that tested the curve inside a segment (not beside a twin); 0
    /// for left-out runs and without cross-validation.
    pub segment_folds: usize,
    /// Whether the rotation, and the translation, were moved to plain interpolation because it
    /// predicts better at the keys' own spacing than the part the scores chose
    /// ([`MID_SEGMENT_BIAS`](super::keys_spacing::MID_SEGMENT_BIAS)).
    pub plain_at_the_keys_spacing: (bool, bool),
    /// Whether the rotation was moved from the C² spline the scores chose to its best C¹ rival,
    /// which predicts better at the keys' own spacing (`c2_against_c1::c1_at_the_keys_spacing`).
    pub c1_at_the_keys_spacing: bool,
    /// Whether the rotation, and the translation, were taken from a candidate the excursion
    /// check excluded, because enough left-out keys test the segments and it wins clearly
    /// (`clear_win::overrules_the_excursion`).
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
            c1_at_the_keys_spacing: false,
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
/// left-out keys ([`cross_validate`](super::cross_validation::cross_validate)); the rotation and
/// the translation are chosen separately (the body origin's curve does not depend on the rotation),
/// each by `pick`: the robust family's best unless another candidate wins clearly. The chosen parts
/// are combined into one configuration (not-a-knot ends for its C² parts). When too few left-out
/// keys test a segment's inside (the others are members of near-repeated pairs,
/// `untested_segments::too_few_test_segments`, [`Choice::segments_untested`]), both parts are plain
/// interpolation (`rounded`), the body origin along the screw motion between consecutive poses
/// ([`rounded_screw`](super::rounded_screw)). Otherwise a part gives way to plain interpolation
/// where that predicts better at the keys' own spacing ([`Choice::plain_at_the_keys_spacing`]),
/// and a C² rotation to its best C¹ rival where that does ([`Choice::c1_at_the_keys_spacing`]).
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
    let scores = scored(times, poses, &c, run)?;
    let folds = scores.first().map_or(0, |s| s.rotation_folds.len());
    // Runs of left-out keys test the curve across gaps of their own length; single left-out keys
    // that sit next to a twin test none inside a segment.
    let inside = if run == 1 { folds_inside_segments(times) } else { 0 };
    let segments_untested = run == 1 && too_few_test_segments(inside, folds.saturating_sub(inside));
    let Some((picked_r, picked_t, screw_picked)) = pick_parts(&scores, segments_untested, inside >= FEW_FOLDS) else {
        return Ok(Choice::fixed("robust (no candidate built)", robust(0.0)));
    };
    let judged = run == 1 && !segments_untested;
    // The rules after the scores share one table of pair scores, each candidate scored once.
    let mut pairs = PairScores::new(times, poses, &c);
    let (r_plain, t) =
        if judged { plain_at_the_keys_spacing(&mut pairs, &scores, picked_r, picked_t)? } else { (picked_r, picked_t) };
    let r = if judged { c1_at_the_keys_spacing(&mut pairs, &scores, r_plain)? } else { r_plain };
    let t = if screw_picked && screw_path_refines(&mut pairs, &scores, t)? { SCREW_PATH } else { t };
    let stray = |name: &str, ok: fn(&Excursion) -> bool| {
        let score = scores.iter().find(|s| s.name == name);
        score.is_some_and(|s| !ok(&s.excursion)) && scores.iter().any(|s| ok(&s.excursion))
    };
    let get = |n: &str| c.iter().find(|x| x.0 == n).map(|x| x.1).expect("a scored candidate");
    // Where the keys cannot judge, the origin follows the screw motion between the poses.
    let to = if segments_untested { rounded_screw() } else { get(t) };
    let options = combined(&get(r), &to);
    Ok(Choice {
        name: name_of(r, t, &options),
        options,
        rotation_from: r,
        translation_from: t,
        plain_at_the_keys_spacing: (r_plain != picked_r, t != picked_t && t == PLAIN),
        c1_at_the_keys_spacing: r != r_plain,
        excursion_overruled: (stray(r, Excursion::rotation_ok), stray(t, Excursion::translation_ok)),
        scores,
        folds,
        segments_untested,
        segment_folds: inside,
    })
}

/// The candidates scored by leaving runs of `run` keys out ([`cross_validate_runs`]), with, for
/// single left-out keys, each one's excursion ([`check_excursions`]): left-out runs test the
/// curve across gaps of their own length, single left-out keys leave untested segments, which
/// the excursion check covers.
fn scored(
    times: &[f64],
    poses: &[Isometry3<f64>],
    candidates: &[(&'static str, SplineOptions)],
    run: usize,
) -> Result<Vec<Score>, Error> {
    let mut scores = cross_validate_runs(times, poses, candidates, run)?;
    if run == 1 {
        check_excursions(times, poses, candidates, &mut scores)?;
    }
    Ok(scores)
}

/// The candidates the rotation and the translation are taken from by the scores alone
/// ([`pick`]; plain interpolation for both where the segments are untested), and whether the
/// screw path was the translation's pick. The screw path refines a spline translation: the
/// choice is first made without it, and it replaces that choice's translation only where it is
/// a spline, beaten clearly, and beaten at the keys' own spacing too (`candidates_for`,
/// `screw_path_refines`). `None` if no candidate was built.
fn pick_parts(scores: &[Score], segments_untested: bool, tested: bool) -> Option<(&'static str, &'static str, bool)> {
    fn rotation(s: &Score) -> (f64, &[f64]) {
        (s.rotation, &s.rotation_folds)
    }
    fn translation(s: &Score) -> (f64, &[f64]) {
        (s.translation, &s.translation_folds)
    }
    if segments_untested {
        let plain = scores.iter().find(|s| s.name == PLAIN)?.name;
        return Some((plain, plain, false));
    }
    let r = pick(scores, rotation, Excursion::rotation_ok, tested)?.name;
    let t = pick(scores, translation, Excursion::translation_ok, tested)?.name;
    if t != SCREW_PATH {
        return Some((r, t, false));
    }
    let others: Vec<Score> = scores.iter().filter(|s| s.name != SCREW_PATH).cloned().collect();
    let t = pick(&others, translation, Excursion::translation_ok, tested).map_or(t, |s| s.name);
    Some((r, t, true))
}

/// One configuration from the rotation of `ro` and the translation of `to`, with not-a-knot
/// ends where either part is a C² spline (the rotation, or a cubic translation: `Matching` on a
/// C² rotation is cubic) and reflected ends otherwise.
fn combined(ro: &SplineOptions, to: &SplineOptions) -> SplineOptions {
    let rotation_c2 = ro.rotation == crate::RotationMode::C2;
    let translation_cubic = is_cubic(to);
    SplineOptions {
        rotation: ro.rotation,
        rotation_tangents: ro.rotation_tangents,
        translation: to.translation,
        translation_spline: if translation_cubic { TranslationSpline::Cubic } else { TranslationSpline::CatmullRom },
        translation_tangents: to.translation_tangents,
        ends: if rotation_c2 || translation_cubic { EndCondition::NotAKnot } else { EndCondition::Reflect },
        ..SplineOptions::time_aware()
    }
}

/// Whether the translation of `o` is the C² cubic spline of the body origin.
fn is_cubic(o: &SplineOptions) -> bool {
    o.translation_spline == TranslationSpline::Cubic
        || (o.translation_spline == TranslationSpline::Matching && o.rotation == crate::RotationMode::C2)
}

/// The choice's name, `rotation part + translation part`, from the candidates the parts were
/// taken from (`r`, `t`) and the combined `options`.
fn name_of(r: &'static str, t: &'static str, options: &SplineOptions) -> String {
    let rotation_part = match r {
        _ if options.rotation == crate::RotationMode::C2 => "c2",
        PLAIN => "rounded-slerp",
        "shoemake" => "shoemake",
        _ if is_robust(r) => r,
        _ => "time-aware",
    };
    let translation_part = if options.translation_spline == TranslationSpline::Cubic {
        "cubic"
    } else if t == PLAIN && options.translation == TranslationMode::ScrewPath {
        "rounded-screw"
    } else if options.translation == TranslationMode::ScrewPath {
        t
    } else if t == PLAIN {
        "rounded-linear"
    } else if is_robust(t) {
        t
    } else {
        "catmull-rom"
    };
    format!("{rotation_part}+{translation_part}")
}
