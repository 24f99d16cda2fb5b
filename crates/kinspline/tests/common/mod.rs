//! Shared helpers for the integration tests: key sets and the list of modes.
#![allow(dead_code)]

use kinspline::{
    Closure, EndCondition, HamReference, KinematicSpline, RotationMode, SplineOptions, Synchronisation,
    TranslationMode, DEFAULT_TIME_WEIGHT,
};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// A smooth six-degree-of-freedom motion (a wrist-like flexion with a drifting axis) at time `t`.
pub fn motion(t: f64) -> Isometry3<f64> {
    let r = Vector3::new(0.9 * (1.3 * t).sin(), 0.4 * (0.7 * t + 0.3).cos(), 0.25 * t);
    let d = Vector3::new(30.0 * (0.8 * t).sin(), 12.0 * t - 3.0 * t * t, 5.0 * (1.7 * t).cos());
    Isometry3::from_parts(Translation3::from(d), UnitQuaternion::from_scaled_axis(r))
}

/// Unevenly spaced key times (ratios of neighbouring intervals up to ~3).
pub fn uneven_times() -> Vec<f64> {
    vec![0.0, 0.3, 0.5, 1.2, 1.5, 2.3, 2.6, 3.0]
}

pub fn keys(times: &[f64]) -> Vec<Isometry3<f64>> {
    times.iter().map(|&t| motion(t)).collect()
}

/// Every open-curve configuration, with a name.
pub fn open_modes() -> Vec<(&'static str, SplineOptions)> {
    let ta = SplineOptions::time_aware();
    let cum = Synchronisation::CumulativeArc { time_weight: DEFAULT_TIME_WEIGHT };
    vec![
        ("robust", kinspline::selection::robust(0.0)),
        ("robust-tension", kinspline::selection::robust(0.5)),
        ("linear", kinspline::selection::linear()),
        ("rounded", kinspline::selection::rounded()),
        ("shoemake-adjusted", kinspline::selection::shoemake()),
        (
            "shoemake-adjusted-natural",
            SplineOptions { ends: EndCondition::Natural, ..kinspline::selection::shoemake() },
        ),
        ("paper", SplineOptions::paper()),
        ("paper-natural", SplineOptions { ends: EndCondition::Natural, ..SplineOptions::paper() }),
        (
            "shoemake-direct",
            SplineOptions {
                translation: TranslationMode::Direct,
                synchronisation: Synchronisation::Off,
                ..SplineOptions::paper()
            },
        ),
        ("time-aware", ta),
        ("time-aware-natural", SplineOptions { ends: EndCondition::Natural, ..ta }),
        ("time-aware-helical", SplineOptions { translation: TranslationMode::Helical, ..ta }),
        (
            "time-aware-helical-eq6",
            SplineOptions {
                translation: TranslationMode::Helical,
                synchronisation: Synchronisation::ArcFraction,
                ..ta
            },
        ),
        (
            "time-aware-helical-cumulative",
            SplineOptions { translation: TranslationMode::Helical, synchronisation: cum, ..ta },
        ),
        ("time-aware-direct-cumulative", SplineOptions { synchronisation: cum, ..ta }),
        ("time-aware-direct-eq6", SplineOptions { synchronisation: Synchronisation::ArcFraction, ..ta }),
        ("c2-direct-cumulative", SplineOptions { synchronisation: cum, ..SplineOptions::c2() }),
        (
            "helical-both-ends",
            SplineOptions {
                translation: TranslationMode::Helical,
                synchronisation: cum,
                reference: HamReference::Ends,
                ..ta
            },
        ),
        (
            "helical-identity-reference",
            SplineOptions { translation: TranslationMode::Helical, reference: HamReference::Identity, ..ta },
        ),
        (
            "helical-key-reference",
            SplineOptions { translation: TranslationMode::Helical, reference: HamReference::Key(3), ..ta },
        ),
        ("c2-not-a-knot", SplineOptions::c2()),
        ("c2-natural", SplineOptions { ends: EndCondition::Natural, ..SplineOptions::c2() }),
        ("c2-reflect", SplineOptions { ends: EndCondition::Reflect, ..SplineOptions::c2() }),
        ("c2-helical", SplineOptions { translation: TranslationMode::Helical, ..SplineOptions::c2() }),
        ("screw", SplineOptions::screw()),
        ("screw-natural", SplineOptions { ends: EndCondition::Natural, ..SplineOptions::screw() }),
        ("screw-uniform", SplineOptions { rotation: RotationMode::Shoemake, ..SplineOptions::screw() }),
        ("c2-screw-path", kinspline::selection::screw_path(SplineOptions::c2())),
        ("time-aware-screw-path", kinspline::selection::screw_path(ta)),
        ("rounded-screw", kinspline::selection::rounded_screw()),
        ("linear-screw", kinspline::selection::screw_path(kinspline::selection::linear())),
        ("rounded-screw-synchronised", SplineOptions { synchronisation: cum, ..kinspline::selection::rounded_screw() }),
        (
            "robust-screw-path-synchronised",
            SplineOptions {
                synchronisation: cum,
                ..kinspline::selection::screw_path(kinspline::selection::robust(0.0))
            },
        ),
    ]
}

/// Closed configurations (the period closes the loop).
pub fn closed_modes(period: f64) -> Vec<(&'static str, SplineOptions)> {
    let closure = Closure::Closed { period: Some(period) };
    vec![
        ("closed-time-aware", SplineOptions { closure, ..SplineOptions::time_aware() }),
        (
            "closed-shoemake-direct",
            SplineOptions {
                closure,
                translation: TranslationMode::Direct,
                synchronisation: Synchronisation::Off,
                ..SplineOptions::paper()
            },
        ),
        ("closed-shoemake-adjusted", SplineOptions { closure, ..kinspline::selection::shoemake() }),
        ("closed-screw", SplineOptions { closure, ..SplineOptions::screw() }),
        (
            "closed-screw-path",
            SplineOptions { closure, ..kinspline::selection::screw_path(SplineOptions::time_aware()) },
        ),
        ("closed-rounded-screw", SplineOptions { closure, ..kinspline::selection::rounded_screw() }),
        (
            "closed-helical",
            SplineOptions { closure, translation: TranslationMode::Helical, ..SplineOptions::time_aware() },
        ),
    ]
}

/// Whether a mode is, by construction, C¹ in the real parameter on unevenly spaced keys.
pub fn c1_in_time(o: &SplineOptions) -> bool {
    o.rotation != RotationMode::Shoemake
        && o.synchronisation != Synchronisation::ArcFraction
        && o.rotation_tangents.rule != kinspline::TangentRule::Chord
}

pub fn build(times: &[f64], keys: &[Isometry3<f64>], o: &SplineOptions) -> KinematicSpline {
    KinematicSpline::new(times, keys, o).unwrap_or_else(|e| panic!("{o:?}: {e}"))
}

/// Rotation angle between two poses and the distance of their origins.
pub fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (kinspline::slerp::angle_between(&a.rotation, &b.rotation), (a.translation.vector - b.translation.vector).norm())
}

/// A cyclic motion: a closed loop with period `2π/ω`.
pub fn cyclic(t: f64) -> Isometry3<f64> {
    let r = Vector3::new(0.7 * t.sin(), 0.3 * (2.0 * t).cos(), 0.5 * t.cos());
    let d = Vector3::new(20.0 * t.cos(), 10.0 * t.sin(), 4.0 * (2.0 * t).sin());
    Isometry3::from_parts(Translation3::from(d), UnitQuaternion::from_scaled_axis(r))
}
