//! Issue 12: the default on data it was not tuned to. For each generated family
//! (`kinspline_validate::families`), the default (automatic choice) is compared with every
//! fixed kinspline configuration, plain slerp + linear, and the Python peers whose pooled errors
//! `scripts/peers.py` recorded in the committed ledger `tests/data/families_peers.csv`
//! (regenerate with `scripts/families.sh`; scipy 1.14.1, numpy-quaternion 2024.0.3,
//! splines 0.3.3).
//!
//! Margins: the 2 % (`MARGIN`). The floor (item 1) holds on every family without
//! exception, and so does "within 2 % of the best" (item 2), against every fixed configuration,
//! the helical ones among them, and every peer. Until the plain fallback's origin followed the
//! screw motion between the poses (`kinspline::selection::rounded_screw`), `ct-like-11`'s
//! translation was 3.5 % behind the paper's helical one, listed here as an exception.

use kinspline_validate::families::{
    all, ct_like, evaluate, fast_spin, few_keys, fixed_configurations, fresh, heavy_tailed_jitter, move_hold,
    noisy_dense, Family, Method, Outcome, FRESH_SEED,
};
use kinspline_validate::ledger::{parse, PeerRow};
use kinspline_validate::Configuration;

/// The tolerance: 2 %.
const MARGIN: f64 = 1.02;

/// Agreement of the Rust and Python slerp + linear on the same data: both are exact
/// formulas, so they differ by rounding only (relative).
const SAME_DATA: f64 = 1e-6;

fn ledger() -> Vec<PeerRow> {
    parse(include_str!("data/families_peers.csv")).expect("the committed ledger parses")
}

#[test]
fn the_default_holds_on_every_generated_family() {
    let peers = ledger();
    let mut failures = Vec::new();
    for f in all() {
        let auto = evaluate(&f, &Method::Spline(Configuration::auto())).unwrap();
        let floor = evaluate(&f, &Method::SlerpLinear).unwrap();
        let mut rows: Vec<(String, Outcome)> = Vec::new();
        for c in fixed_configurations() {
            let o = evaluate(&f, &Method::Spline(c.clone())).unwrap();
            rows.push((c.name.clone(), o));
        }
        let mine: Vec<&PeerRow> = peers.iter().filter(|p| p.family == f.name).collect();
        assert_eq!(mine.len(), 4, "{}: four peers in the ledger (rerun scripts/families.sh)", f.name);
        for p in &mine {
            assert_eq!(p.count, auto.count, "{}: {} predicted the same poses", f.name, p.method);
        }
        // The ledger was made from the same data: the two slerp + linear agree to rounding.
        let py = mine.iter().find(|p| p.method == "slerp + linear").expect("slerp + linear in the ledger");
        assert!(
            (py.rotation_deg / floor.rotation_deg - 1.0).abs() < SAME_DATA
                && (py.translation / floor.translation - 1.0).abs() < SAME_DATA,
            "{}: ledger's slerp + linear {} / {} vs {} / {}: the generator changed, rerun scripts/families.sh",
            f.name,
            py.rotation_deg,
            py.translation,
            floor.rotation_deg,
            floor.translation
        );
        let paper = &rows.iter().find(|r| r.0 == "paper").expect("the paper preset").1;
        let best_r = rows
            .iter()
            .map(|r| r.1.rotation_deg)
            .chain(mine.iter().map(|p| p.rotation_deg))
            .fold(floor.rotation_deg, f64::min);
        let best_t = rows
            .iter()
            .map(|r| r.1.translation)
            .chain(mine.iter().map(|p| p.translation))
            .fold(floor.translation, f64::min);
        println!(
            "{}: default {:?} rotation {:.4}° (best {best_r:.4}, slerp {:.4}, paper {:.4}) translation {:.4} \
             (best {best_t:.4}, slerp {:.4})",
            f.name,
            auto.choices,
            auto.rotation_deg,
            floor.rotation_deg,
            paper.rotation_deg,
            auto.translation,
            floor.translation
        );
        // Item 1, the floor: never, on any family.
        if auto.rotation_deg > MARGIN * floor.rotation_deg || auto.translation > MARGIN * floor.translation {
            failures.push(format!("{}: worse than slerp + linear", f.name));
        }
        if auto.rotation_deg > MARGIN * paper.rotation_deg {
            failures.push(format!("{}: rotation worse than the paper preset's", f.name));
        }
        // Item 2: within 2 % of the best (the helical configurations among them).
        if auto.rotation_deg > MARGIN * best_r {
            failures.push(format!("{}: rotation {} vs best {best_r}", f.name, auto.rotation_deg));
        }
        if auto.translation > MARGIN * best_t {
            failures.push(format!("{}: translation {} vs best {best_t}", f.name, auto.translation));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Seeds of every generator the default was not tuned on: six from each first seed. The first
/// set (`FRESH_SEED`) found the CT-like failure of stop 26 (8×); 95000 and 97000, run after
/// that fix, found the five-scan failures (up to 2.3×) fixed in stop 27 and stay here to keep
/// them fixed. 99000 and 101000 judged that fix unseen (docs/validation.md).
const FRESH_SEEDS: u64 = 6;
const FRESH_SETS: [u64; 3] = [FRESH_SEED, 95_000, 97_000];

/// Bound on the default against the floor at the fresh seeds. The 2 % holds on the
/// committed seeds; at these fresh ones it is missed once, by 2.4 % (`ct-like-7` at 95000,
/// against the paper's rotation; docs/validation.md lists every set), and this bound keeps a
/// failure of the
/// kind these seeds found, a default 8× (seven scans) or 2.3× (five) worse than slerp + linear
/// on CT-like scans, from coming back unnoticed.
const FRESH_MARGIN: f64 = 1.10;

/// The default's ratios to issue 12's floor on `f`: rotation and translation against slerp +
/// linear, rotation against the paper's preset; and the default's outcome.
fn floor_ratios(f: &Family) -> ([f64; 3], Outcome) {
    let auto = evaluate(f, &Method::Spline(Configuration::auto())).unwrap();
    let floor = evaluate(f, &Method::SlerpLinear).unwrap();
    let paper = evaluate(f, &Method::Spline(Configuration::fixed("paper", kinspline::SplineOptions::paper()))).unwrap();
    let ratios = [
        auto.rotation_deg / floor.rotation_deg,
        auto.translation / floor.translation,
        auto.rotation_deg / paper.rotation_deg,
    ];
    (ratios, auto)
}

#[test]
fn the_default_holds_its_floor_on_seeds_it_was_not_tuned_on() {
    let mut failures = Vec::new();
    for seed in FRESH_SETS.into_iter().flat_map(|first| first..first + FRESH_SEEDS) {
        for f in fresh(seed) {
            let (ratios, auto) = floor_ratios(&f);
            println!(
                "{} seed {}: default / floor {:.3} {:.3}, / paper {:.3}",
                f.name, seed, ratios[0], ratios[1], ratios[2]
            );
            if ratios.iter().any(|&r| r > FRESH_MARGIN) {
                failures.push(format!("{} seed {seed}: {ratios:?} ({:?})", f.name, auto.choices));
            }
        }
    }
    assert!(failures.is_empty(), "the default far behind its floor on unseen seeds:\n{}", failures.join("\n"));
}

/// Noisy dense capture at every fresh seed: the default's body origin within issue 12's 2 % of
/// plain interpolation. Chosen by leave-one-out alone, the Catmull–Rom origin won at doubled
/// spacing and was 4–5.5 % behind at the keys' own (`noisy-dense` at 90002, 90004, 90005,
/// 95000, 95002); the extrapolation to the keys' spacing (`selection::MID_SEGMENT_BIAS`) keeps
/// plain interpolation there.
#[test]
fn noisy_capture_keeps_plain_interpolation_of_the_origin() {
    let mut failures = Vec::new();
    for seed in FRESH_SETS.into_iter().flat_map(|first| first..first + FRESH_SEEDS) {
        let f = noisy_dense(seed);
        let auto = evaluate(&f, &Method::Spline(Configuration::auto())).unwrap();
        let floor = evaluate(&f, &Method::SlerpLinear).unwrap();
        let ratio = auto.translation / floor.translation;
        if ratio > MARGIN {
            failures.push(format!("seed {seed}: translation {ratio:.4} × slerp + linear ({:?})", auto.choices));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Noisy dense capture where the extrapolation to the keys' spacing alone kept a spline, both
/// parts within 2 % of slerp + linear: at these fresh seeds the body origin's Catmull–Rom or
/// guarded curve (the Shoemake rotation at 140002) came out ahead by 0.02–0.25 of a standard
/// error of the extrapolation and was 4.4–5.3 % behind plain
/// interpolation. Where plain interpolation's error hardly grows with the spacing the part must
/// win by `selection::KEYS_SPACING_MARGIN` standard errors (`selection::SCATTER_GROWTH`);
/// without that margin the test fails at every one of these seeds.
#[test]
fn noisy_capture_needs_a_clear_win_at_the_keys_spacing() {
    let mut failures = Vec::new();
    for seed in [92_005, 94_001, 106_000, 108_002, 111_004, 128_003, 140_002, 146_005] {
        let (ratios, auto) = floor_ratios(&noisy_dense(seed));
        if ratios[..2].iter().any(|&r| r > MARGIN) {
            failures.push(format!("seed {seed}: {ratios:.3?} ({:?})", auto.choices));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Key-framed moves with holds (`move-hold`, a robot's track) at every fresh seed: the default
/// within issue 12's 2 % of slerp + linear (both parts) and of the paper's rotation. The
/// straight-line extrapolation to the keys' spacing (`selection::MID_SEGMENT_BIAS`) took the
/// rotation to plain interpolation where plain interpolation was 2–3× behind the C² and
/// time-aware rotations with one key left out, and it was then 10–30 % behind the paper's
/// rotation (90001, 90005, 95004, 95005, 97003); where its root-mean-square error there exceeds
/// what noise and bias allow (`selection::plain_cannot_win`), the part stays a spline.
#[test]
fn plain_interpolation_stays_out_where_it_cannot_predict_better() {
    let mut failures = Vec::new();
    for seed in FRESH_SETS.into_iter().flat_map(|first| first..first + FRESH_SEEDS) {
        let (ratios, auto) = floor_ratios(&move_hold(seed));
        if ratios.iter().any(|&r| r > MARGIN) {
            failures.push(format!("seed {seed}: {ratios:.3?} ({:?})", auto.choices));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// A thrown body spinning 18–36° between keys (`fast-spin`) at fresh seeds where leave-one-out
/// chose the C² rotation: the default within issue 12's 2 % of slerp + linear (both parts) and of
/// the paper's rotation. With one key left out the C² spline's lower bias won; at the keys' own
/// spacing the keys' noise, which it amplifies most, outweighed it, and it was 2–5 % behind a C¹
/// rotation and up to 3 % behind the paper's (found on the 56 fresh sets of docs/validation.md).
/// Where the C¹ rival's advantage in mean square error, extrapolated to the keys' spacing, is
/// positive, the rotation is the rival (`selection::END_KEYS`, `selection::EVEN_SPACING`);
/// without that the test fails at every one of these seeds.
#[test]
fn the_c2_rotation_gives_way_where_a_c1_one_predicts_better_between_the_keys() {
    let mut failures = Vec::new();
    for seed in [92_005, 94_001, 96_004, 98_003, 100_001, 100_002, 104_000, 112_001] {
        let (ratios, auto) = floor_ratios(&fast_spin(seed));
        if ratios.iter().any(|&r| r > MARGIN) {
            failures.push(format!("seed {seed}: {ratios:.3?} ({:?})", auto.choices));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Eleven CT-like scans with three near-repeated pairs at fresh seeds: the default within
/// issue 12's 2 % of slerp + linear (both parts) and of the paper's rotation. Each left-out
/// scan leaves ten, whose leave-one-out has eight folds, four to six of them beside a twin: the
/// guarded or Shoemake parts won clearly at the two to four others and lost at the left-out
/// scan, up to 6.9 % behind (`ct-like-11` at 90001, 90003, 99003, 101003, 101005, 105000, where
/// it was found); with no more folds inside segments than beside twins the choice is now plain
/// interpolation (`selection::too_few_test_segments`).
#[test]
fn scans_with_many_twins_keep_plain_interpolation() {
    let mut failures = Vec::new();
    for seed in [FRESH_SEED, 99_000, 101_000, 105_000].into_iter().flat_map(|first| first..first + FRESH_SEEDS) {
        let (ratios, auto) = floor_ratios(&ct_like("ct-like-11", 11, 3, 8, seed));
        if ratios.iter().any(|&r| r > MARGIN) {
            failures.push(format!("seed {seed}: {ratios:.3?} ({:?})", auto.choices));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// CT-like scans at fresh seeds, where too few left-out keys test a segment and the choice is
/// plain interpolation: the body origin follows the screw motion between consecutive poses
/// (`selection::rounded_screw`), which carries a bone turning about the joint on its arc. Over
/// the three CT-like generators at twelve seeds its translation is better than slerp + linear's
/// by more than [`SCREW_FALLBACK_GAIN`] (geometric mean of the ratio, 0.976 here) and never
/// worse by more than 2 %; with the straight line of `rounded` the mean ratio is 1.004 and the
/// test fails.
#[test]
fn scans_the_keys_cannot_judge_move_the_origin_on_the_screw() {
    let (mut log_sum, mut count, mut failures) = (0.0, 0, Vec::new());
    for seed in [FRESH_SEED, 95_000].into_iter().flat_map(|first| first..first + FRESH_SEEDS) {
        for f in [
            ct_like("ct-like-5", 5, 2, 8, seed),
            ct_like("ct-like-7", 7, 2, 8, seed),
            ct_like("ct-like-11", 11, 3, 8, seed),
        ] {
            let (ratios, auto) = floor_ratios(&f);
            if ratios[1] > MARGIN {
                failures.push(format!("{} at {seed}: translation {:.3} ({:?})", f.name, ratios[1], auto.choices));
            }
            log_sum += ratios[1].ln();
            count += 1;
        }
    }
    let mean = (log_sum / count as f64).exp();
    assert!(mean < SCREW_FALLBACK_GAIN, "geometric mean of the translation ratio {mean:.4}");
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The CT-like translation ratio to slerp + linear the screw fallback must beat on average: 1 %
/// better, against 0.976 measured and 1.004 with the straight line.
const SCREW_FALLBACK_GAIN: f64 = 0.99;

/// The best rotation of every fixed configuration on `f` (degrees), and its name.
fn best_fixed_rotation(f: &Family) -> (f64, String) {
    fixed_configurations()
        .into_iter()
        .filter_map(|c| evaluate(f, &Method::Spline(c.clone())).ok().map(|o| (o.rotation_deg, c.name)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("a fixed configuration builds")
}

/// Bound on the default's rotation against the best fixed configuration's where the scores
/// vouch for a spline: at fresh seeds the C² rotation's end condition alone (not-a-knot, the
/// default's, against natural) makes up to 19 % of difference on heavy-tailed jitter
/// (`families seeds`), which the automatic choice does not try to settle; the failures below
/// were 1.8–5.7×.
const VOUCHED_MARGIN: f64 = 1.25;

/// Heavy-tailed timing jitter of noisy capture at fresh seeds: the default's rotation within
/// [`VOUCHED_MARGIN`] of the best fixed configuration's. Noise over a short interval made the
/// excursion check exclude the C² and time-aware rotations, which leave-one-out had 2–3× better
/// (47 left-out keys), and left the Shoemake or guarded rotation, 1.8–4.2× behind (seeds 103000,
/// 107004, 107005, 109003, 115005, where it was found); leave-one-out now overrules the check
/// (`selection::overrules_the_excursion`).
#[test]
fn jittered_capture_keeps_the_rotation_leave_one_out_vouches_for() {
    let (mut failures, mut overruled) = (Vec::new(), 0);
    for seed in [103_000, 107_000, 109_000, 115_000].into_iter().flat_map(|first| first..first + FRESH_SEEDS) {
        let f = heavy_tailed_jitter(seed);
        // The choice says when it overruled the check (`--explain`, Python's `choice`).
        let body = &f.bodies[0];
        let d = kinspline_validate::decimate(body.times.len(), 5);
        let times: Vec<f64> = d.keys.iter().map(|&i| body.times[i]).collect();
        let poses: Vec<_> = d.keys.iter().map(|&i| body.poses[i]).collect();
        let c = kinspline::selection::choose_explained(&times, &poses, kinspline::Closure::Open).unwrap();
        overruled += usize::from(c.excursion_overruled.0);
        let auto = evaluate(&f, &Method::Spline(Configuration::auto())).unwrap();
        let (best, name) = best_fixed_rotation(&f);
        if auto.rotation_deg > VOUCHED_MARGIN * best {
            failures.push(format!("seed {seed}: {:.3} × {name} ({:?})", auto.rotation_deg / best, auto.choices));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
    assert!(overruled >= 5, "the check overruled at {overruled} seeds, five before");
}

/// Heavy-tailed timing jitter at fresh seeds: the median of the default's translation against
/// the best fixed configuration's within issue 12's 2 %. The hand is carried on arcs about the
/// wrist, which the screw path follows and a cubic through the origins cuts across the jitter's
/// long intervals: without the screw-path candidate the median was 1.180 (13 of these 18 seeds
/// beyond 10 %), with it 1.000 (`selection::candidates_for`). The best fixed translation is not
/// the default's at every seed (the screw path is taken only where it also holds at the keys'
/// own spacing), hence the median, and a count of the seeds left behind ([`JITTER_BEHIND`]).
#[test]
fn jittered_capture_follows_the_screw_path_where_it_holds() {
    let mut ratios = Vec::new();
    for seed in [99_000, 101_000, 103_000].into_iter().flat_map(|first| first..first + FRESH_SEEDS) {
        let f = heavy_tailed_jitter(seed);
        let auto = evaluate(&f, &Method::Spline(Configuration::auto())).unwrap();
        let best = fixed_configurations()
            .into_iter()
            .filter_map(|c| evaluate(&f, &Method::Spline(c)).ok().map(|o| o.translation))
            .fold(f64::INFINITY, f64::min);
        ratios.push(auto.translation / best);
    }
    ratios.sort_by(f64::total_cmp);
    let median = 0.5 * (ratios[ratios.len() / 2 - 1] + ratios[ratios.len() / 2]);
    assert!(median <= MARGIN, "median {median:.3} of {ratios:.3?}");
    let behind = ratios.iter().filter(|&&r| r > MARGIN).count();
    assert!(behind <= JITTER_BEHIND, "{behind} seeds beyond 2 %: {ratios:.3?}");
}

/// At most this many of the 18 `heavy-tailed-jitter` seeds may leave the default's translation
/// more than 2 % behind the best fixed one: 3 since stop 32, when the check at the keys' own
/// spacing fitted each fold at its own spacing (`selection::screw_path_refines`); with the two
/// means it was 6 (four of them beyond 10 %).
const JITTER_BEHIND: usize = 3;

/// Very few keys of a smooth motion at fresh seeds: the default's rotation within
/// [`VOUCHED_MARGIN`] of the best fixed configuration's. With six keys (four left-out keys) the
/// extrapolation to the keys' own spacing once moved a C² rotation that leave-one-out had 2.4×
/// better than plain interpolation to plain interpolation, 5.7× behind at the held-out frames
/// (`few-keys-6` at seed 115003, where it was found); the extrapolation now needs
/// `selection::FEW_FOLDS` left-out keys.
#[test]
fn few_keys_keep_the_rotation_leave_one_out_vouches_for() {
    let mut failures = Vec::new();
    for seed in [FRESH_SEED, 115_000].into_iter().flat_map(|first| first..first + FRESH_SEEDS) {
        for (name, keys) in [("few-keys-4", 4), ("few-keys-5", 5), ("few-keys-6", 6)] {
            let f = few_keys(name, keys, seed);
            let auto = evaluate(&f, &Method::Spline(Configuration::auto())).unwrap();
            let (best, best_name) = best_fixed_rotation(&f);
            if auto.rotation_deg > VOUCHED_MARGIN * best {
                failures.push(format!(
                    "{name} seed {seed}: {:.3} × {best_name} ({:?})",
                    auto.rotation_deg / best,
                    auto.choices
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
