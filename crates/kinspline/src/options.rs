//! Spline options and presets.

use crate::helical_axis::{HamReference, AXIS_MIN_ANGLE};
use crate::tangents::{EndCondition, Tangents};

/// How the rotation is interpolated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RotationMode {
    /// Shoemake's tangents (`Double`/`Bisect`, 1/3 rule) on a uniform per-segment parameter,
    /// exactly as the paper. C¹ in the key index; not C¹ in time when the spacing is uneven.
    Shoemake,
    /// Non-uniform Catmull–Rom tangents in the tangent space (notes §1.4), evaluated by the same
    /// de Casteljau construction: C¹ in the real parameter for any spacing.
    TimeAware,
    /// A C² rotation spline (angular acceleration continuous), as scipy's `RotationSpline`.
    C2,
}

/// How the translation is interpolated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TranslationMode {
    /// The paper's: Catmull–Rom/Hermite curves over the helical-axis location `Q_L` and the
    /// translation along the axis `t_ham`, relative to the reference pose.
    Helical,
    /// The body origin `d` directly (Catmull–Rom for C¹ rotation modes, the C² cubic spline with
    /// [`RotationMode::C2`]). Invariant to the global frame, not to the body frame.
    Direct,
    /// Rotation and translation together as one Bézier curve on SE(3) with screw interpolation
    /// (ScLERP, unit dual quaternions): independent of both the global and the body frame.
    Screw,
    /// The body origin along the path of the screw curve through the keys (the same SE(3)
    /// Catmull–Rom construction as [`TranslationMode::Screw`], with the translation tangent
    /// rule), combined with any rotation mode: the screw motion's coupling of the origin to the
    /// rotation (an origin carried on an arc about a remote axis, straight at no rotation)
    /// without its rotation curve. C¹; invariant to the global frame.
    ScrewPath,
}

/// Which curve interpolates the translation parameters (body origin, or `Q_L` and `t_ham`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TranslationSpline {
    /// The one matching the rotation: the C² cubic spline with [`RotationMode::C2`], Catmull–Rom
    /// otherwise.
    #[default]
    Matching,
    /// C¹ Catmull–Rom (uniform with [`RotationMode::Shoemake`], time-aware otherwise).
    CatmullRom,
    /// The C² cubic spline.
    Cubic,
}

/// How the translation curve's parameter follows the rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Synchronisation {
    /// The translation curve uses the segment parameter itself.
    Off,
    /// Eq. 6 of the paper: the Hermite parameter is the fraction of the segment's rotational arc
    /// length covered. Not C¹ at knots between segments of different arc length (the paper's
    /// "artifacts from varied arc lengths").
    ArcFraction,
    /// The C¹ fix: the translation curve's knots sit at the cumulative rotational arc length plus
    /// `time_weight × (mean angular speed) × time`, so translation is a smooth function of
    /// rotational progress; the time term keeps the parameter increasing where the body barely
    /// rotates.
    CumulativeArc {
        /// Weight of the time term (0 < w); see [`DEFAULT_TIME_WEIGHT`].
        time_weight: f64,
    },
}

/// Default time weight of [`Synchronisation::CumulativeArc`]: 5 % of the mean angular speed is
/// enough to keep a non-rotating segment's knot spacing at a twentieth of a typical one, so the
/// Catmull–Rom weights stay bounded, while rotational progress still dominates the parameter.
pub const DEFAULT_TIME_WEIGHT: f64 = 0.05;

/// Open or closed (cyclic) motion.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Closure {
    /// An open motion with end conditions at both ends.
    #[default]
    Open,
    /// A cyclic motion. With a `period`, a closing segment runs from the last key to the first
    /// key at `t₀ + period`; without one, the last key must repeat the first. Evaluation wraps.
    Closed {
        /// The cycle's period in parameter units.
        period: Option<f64>,
    },
}

/// What a query outside the keys' range gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum OutOfRange {
    /// An [`crate::Error::OutOfRange`] error.
    #[default]
    Error,
    /// The pose at the nearest end (velocity zero is *not* implied: derivatives are those at the
    /// end).
    Clamp,
}

/// Everything that configures a [`crate::KinematicSpline`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplineOptions {
    /// Rotation interpolation.
    pub rotation: RotationMode,
    /// Translation interpolation.
    pub translation: TranslationMode,
    /// The curve of the translation parameters (ignored by [`TranslationMode::Screw`]).
    pub translation_spline: TranslationSpline,
    /// End conditions of open motions. [`EndCondition::NotAKnot`] applies to the C² parts; a C¹
    /// part of the same spline (e.g. a time-aware rotation with a cubic translation) takes
    /// reflected ends.
    pub ends: EndCondition,
    /// Open or closed.
    pub closure: Closure,
    /// Synchronisation of the translation with the rotation (Eq. 6). Ignored by
    /// [`TranslationMode::Screw`].
    pub synchronisation: Synchronisation,
    /// Reference pose of the helical axes ([`TranslationMode::Helical`]).
    pub reference: HamReference,
    /// Conditioning threshold of the helical-axis location (rad), see
    /// [`crate::helical_axis::AXIS_MIN_ANGLE`].
    pub axis_min_angle: f64,
    /// Queries outside the range.
    pub outside: OutOfRange,
    /// Tangent estimate of a [`RotationMode::TimeAware`] rotation (ignored by the other
    /// rotation modes and by [`TranslationMode::Screw`]).
    pub rotation_tangents: Tangents,
    /// Tangent estimate of a Catmull–Rom translation curve and of the
    /// [`TranslationMode::ScrewPath`] curve (ignored by the cubic spline and by
    /// [`TranslationMode::Screw`]).
    pub translation_tangents: Tangents,
}

impl SplineOptions {
    /// The paper's configuration: Shoemake tangents, reflected (phantom) ends, helical
    /// translation relative to the first key, Eq. 6 on.
    pub fn paper() -> Self {
        SplineOptions {
            rotation: RotationMode::Shoemake,
            translation: TranslationMode::Helical,
            translation_spline: TranslationSpline::Matching,
            ends: EndCondition::Reflect,
            closure: Closure::Open,
            synchronisation: Synchronisation::ArcFraction,
            reference: HamReference::FirstKey,
            axis_min_angle: AXIS_MIN_ANGLE,
            outside: OutOfRange::Error,
            rotation_tangents: Tangents::CATMULL_ROM,
            translation_tangents: Tangents::CATMULL_ROM,
        }
    }

    /// Time-aware C¹ rotation (non-uniform Catmull–Rom tangents) with the body origin by
    /// time-aware Catmull–Rom.
    pub fn time_aware() -> Self {
        SplineOptions {
            rotation: RotationMode::TimeAware,
            translation: TranslationMode::Direct,
            synchronisation: Synchronisation::Off,
            ..Self::paper()
        }
    }

    /// C² rotation and C² translation (cubic spline of the body origin), not-a-knot ends.
    pub fn c2() -> Self {
        SplineOptions {
            rotation: RotationMode::C2,
            translation: TranslationMode::Direct,
            ends: EndCondition::NotAKnot,
            synchronisation: Synchronisation::Off,
            ..Self::paper()
        }
    }

    /// The coordinate-free screw mode with time-aware tangents.
    pub fn screw() -> Self {
        SplineOptions {
            rotation: RotationMode::TimeAware,
            translation: TranslationMode::Screw,
            synchronisation: Synchronisation::Off,
            ..Self::paper()
        }
    }
}

impl Default for SplineOptions {
    /// The best *fixed* configuration: [`SplineOptions::c2`] (C² rotation and translation,
    /// not-a-knot ends), direction-independent and invariant to the global frame. The overall
    /// default, which the validation study on real recordings (`docs/validation.md`) found the
    /// most accurate, chooses per data set by cross-validation on the keys:
    /// [`crate::KinematicSpline::auto`] (the command line's `--preset default`).
    fn default() -> Self {
        Self::c2()
    }
}
