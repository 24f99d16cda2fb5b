use super::c2_against_c1::even_folds;
use super::candidates::*;
use super::choice::*;
use super::clear_win::*;
use super::cross_validation::*;
use super::keys_spacing::*;
use crate::excursion::Excursion;
use crate::options::{SplineOptions, TranslationSpline};
use crate::slerp::angle_between;
use crate::{EndCondition, KinematicSpline};
use nalgebra::Isometry3;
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
    assert!(at_the_keys_spacing(1.0, 2.0) >= 0.0);
    // Noisy keys: plain interpolation amplifies the noise less (a constant −0.3) and its
    // bias costs 0.4 per unit: 0.1 ahead at one left out, 0.5 at two, −0.2 mid-segment.
    assert!(at_the_keys_spacing(0.1, 0.5) < 0.0);
    // Plain interpolation already better at one key left out stays better.
    assert!(at_the_keys_spacing(-0.1, -0.05) < 0.0);
    // The break-even: d₁ = ¾ (d₂ − d₁).
    assert!(at_the_keys_spacing(0.3, 0.7 - 1e-9) >= 0.0);
    assert!(at_the_keys_spacing(0.3, 0.7 + 1e-9) < 0.0);
}

#[test]
fn the_fit_over_the_folds_is_the_extrapolation_with_even_spacing_and_weighs_long_intervals() {
    // Even spacing: every left-out key has the bias factor h², every run of two 2h², and the
    // line through the two means gives the extrapolation of the means exactly.
    let even: Vec<f64> = (0..40).map(|i| i as f64 * 0.5).collect();
    let one: Vec<f64> = (0..38).map(|j| 0.3 + 0.01 * ((j * 7) % 5) as f64).collect();
    let two: Vec<f64> = (0..37).map(|j| 0.7 - 0.02 * ((j * 3) % 4) as f64).collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let fit = advantage_at_the_keys_spacing(&even, &one, &two);
    assert!((fit - at_the_keys_spacing(mean(&one), mean(&two))).abs() < 1e-12, "{fit}");
    // One long interval among short ones: the advantage of the folds across it (large bias
    // factor) carries the target, which the long interval's share of the range sets; a
    // candidate ahead only across long intervals keeps a positive advantage there, where the
    // two means alone extrapolate to a negative one.
    let mut times: Vec<f64> = (0..40).map(|i| i as f64).collect();
    for t in times.iter_mut().skip(20) {
        *t += 30.0;
    }
    let (b_one, b_two): (Vec<f64>, Vec<f64>) = (
        (1..39).map(|j| (times[j] - times[j - 1]) * (times[j + 1] - times[j])).collect(),
        (1..38)
            .map(|j| {
                let (a, b) = (times[j - 1], times[j + 2]);
                ((times[j] - a) * (b - times[j]) + (times[j + 1] - a) * (b - times[j + 1])) / 2.0
            })
            .collect(),
    );
    let d = |b: &f64| -0.05 + 0.01 * b;
    let (one, two): (Vec<f64>, Vec<f64>) = (b_one.iter().map(d).collect(), b_two.iter().map(d).collect());
    assert!(at_the_keys_spacing(mean(&one), mean(&two)) < 0.0);
    let fit = advantage_at_the_keys_spacing(&times, &one, &two);
    // The exact line evaluated at the range's mean mid-segment factor: (38·1/4 + 31³/4)/69.
    let own = (38.0 * 0.25 + 31f64.powi(3) / 4.0) / 69.0;
    assert!((fit - d(&own)).abs() < 1e-9, "{fit} vs {}", d(&own));
    assert!(fit > 0.0);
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
    let lucky = many("c2", noisy.iter().enumerate().map(|(i, x)| x + if i % 4 == 0 { -0.2 } else { 0.062 }).collect());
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

/// Poses on a smooth curve in the parameter `t` (degrees of flexion, say): a turn of 0.6 t° about
/// x with a quadratic bend about y, and an origin moving with them.
fn bending_poses(times: &[f64]) -> Vec<Isometry3<f64>> {
    times
        .iter()
        .map(|&t| {
            let bend = 0.01 * t * t;
            Isometry3::new(
                Vector3::new(0.3 * t, bend, 0.0),
                Vector3::new((0.6 * t).to_radians(), (0.5 * bend).to_radians(), 0.0),
            )
        })
        .collect()
}

#[test]
fn twins_at_both_ends_of_one_long_segment_give_plain_interpolation() {
    // Four scans: a near-repeated pair at each end of one long segment. Both left-out keys
    // are predicted from their twins, so no fold tests the long segment.
    // The poses follow a smooth curve, on which a C² spline predicts each twin best; the
    // rule gives that up, as the folds cannot tell a smooth curve from the CT-like scans
    // whose long segment the C² spline misses (`families seeds`, docs/validation.md).
    let times = [-19.6, -18.0, 32.5, 33.7];
    let poses = bending_poses(&times);
    let c = choose_explained(&times, &poses, crate::Closure::Open).unwrap();
    assert!(c.segments_untested, "{c:?}");
    assert_eq!(
        (c.rotation_from, c.translation_from, c.name.as_str()),
        ("rounded", "rounded", "rounded-slerp+rounded-screw")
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
    let poses_at = bending_poses;
    let scans = [-34.0, -20.0, -0.2, 0.2, 11.2, 11.6, 23.0, 35.1];
    let c = choose_explained(&scans, &poses_at(&scans), crate::Closure::Open).unwrap();
    assert_eq!((c.folds, c.segment_folds), (6, 2), "{c:?}");
    assert!(c.segments_untested, "{c:?}");
    assert_eq!(c.name, "rounded-slerp+rounded-screw");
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
        .map(|&t| Isometry3::new(Vector3::new(t.sin(), 2.0 * t, t * t), Vector3::new((3.0 * t).sin(), 0.4 * t, 0.1)))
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

#[test]
fn noise_power_of_every_candidate_is_within_the_bound() {
    // The weights each candidate gives the keys, by finite differences on keys of a steady screw
    // motion (an interpolant is linear in small key noise; keys at rest would be stationary
    // segments, held): the noise power of a prediction is `σ²(1 + Σ wᵢ²)`, the held-out pose's
    // own noise included, averaged over a segment.
    let n = 31;
    let times: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let steady = |t: f64| Isometry3::new(Vector3::new(1.0, 0.5, 0.0) * t, Vector3::new(0.0, 0.0, 0.1 * t));
    let keys: Vec<Isometry3<f64>> = times.iter().map(|&t| steady(t)).collect();
    let queries: Vec<f64> = (12..18).flat_map(|k| (0..20).map(move |j| k as f64 + (j as f64 + 0.5) / 20.0)).collect();
    let step = 1e-6;
    let gain = |o: &SplineOptions, rotation: bool| -> f64 {
        let base = KinematicSpline::new(&times, &keys, o).unwrap().poses(&queries).unwrap();
        let mut sum = 0.0;
        for i in 0..n {
            for axis in 0..3 {
                let mut moved = keys.clone();
                let mut e = Vector3::zeros();
                e[axis] = step;
                let noise =
                    if rotation { Isometry3::new(Vector3::zeros(), e) } else { Isometry3::new(e, Vector3::zeros()) };
                moved[i] = noise * keys[i];
                let got = KinematicSpline::new(&times, &moved, o).unwrap().poses(&queries).unwrap();
                for (p, b) in got.iter().zip(&base) {
                    let r = if rotation {
                        crate::slerp::rotvec(&(p.rotation * b.rotation.inverse()))
                    } else {
                        p.translation.vector - b.translation.vector
                    };
                    sum += (r / step).norm_squared();
                }
            }
        }
        sum / (3.0 * queries.len() as f64)
    };
    let c = auto_candidates();
    let plain = &c.iter().find(|x| x.0 == PLAIN).unwrap().1;
    for rotation in [true, false] {
        let g_plain = gain(plain, rotation);
        // `(1 − u)² + u²` over a segment: 2/3 (by the midpoint rule over 20 steps: 0.6675), and
        // a little more with the corners rounded.
        assert!((g_plain - 2.0 / 3.0).abs() < 0.02, "plain interpolation's noise gain {g_plain}");
        for (name, o) in &c {
            let ratio = (1.0 + gain(o, rotation)) / (1.0 + g_plain);
            let part = if rotation { "rotation" } else { "translation" };
            println!("{name:18} {part}: noise power / plain interpolation's {ratio:.4}");
            assert!((1.0 - 1e-6..=NOISE_POWER_RATIO).contains(&ratio), "{name}: {ratio}");
        }
    }
}

/// The C²/C¹ comparison extrapolates only from evenly spaced folds away from the ends: on keys at
/// 50 ms with one gap of 180 ms (the Vicon box's kind), the two left-out keys beside the gap and
/// the three left-out pairs across it are taken as measured, the gap's share of the range is
/// counted apart, and the folds among the first and last three keys are left out; on jittered
/// keys (intervals alternating 40 and 60 ms) nothing is extrapolated.
#[test]
fn the_c1_comparison_extrapolates_from_even_folds_only() {
    let gap_after = 20;
    let mut times = vec![0.0];
    for i in 0..40 {
        let h = if i == gap_after { 0.18 } else { 0.05 };
        times.push(times[i] + h);
    }
    let n = times.len();
    let one = even_folds(&times, 1).expect("evenly spaced but for one gap");
    let firsts = folds(n, 1);
    for (k, &j) in firsts.iter().enumerate() {
        let inside = (3..=n - 4).contains(&j);
        let beside_the_gap = j == gap_after || j == gap_after + 1;
        assert_eq!(one.kept[k], inside && !beside_the_gap, "left-out key {j}");
        assert_eq!(one.uneven[k], inside && beside_the_gap, "left-out key {j}");
    }
    let range = times[n - 1] - times[0];
    assert!((one.uneven_share - 0.18 / range).abs() < 1e-12, "{}", one.uneven_share);
    let two = even_folds(&times, 2).expect("pairs too");
    let across = (0..two.uneven.len()).filter(|&k| two.uneven[k]).count();
    assert_eq!(across, 3, "the pairs whose three intervals include the gap");
    let jittered: Vec<f64> = (0..=40).map(|i| 0.05 * i as f64 + if i % 2 == 1 { 0.01 } else { 0.0 }).collect();
    assert!(even_folds(&jittered, 1).is_none());
}
