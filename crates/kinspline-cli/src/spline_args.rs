//! The spline options shared by every subcommand that builds a spline.

use clap::{Args, ValueEnum};
use kinspline::{
    Closure, EndCondition, HamReference, OutOfRange, RotationMode, SplineOptions, Synchronisation, TranslationMode,
};

use crate::errors::CliError;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Preset {
    /// The validated default: rotation (time-aware C¹ or C²) and translation (Catmull–Rom or cubic) chosen per body by cross-validation on the keys.
    Default,
    /// The automatic choice (same as default).
    Auto,
    /// The paper exactly: Shoemake tangents, reflected ends, helical translation, Eq. 6.
    Paper,
    /// Time-aware C¹: non-uniform Catmull–Rom tangents, body origin by Catmull–Rom.
    TimeAware,
    /// C² rotation (as scipy's RotationSpline) and C² cubic translation.
    C2,
    /// Screw (dual-quaternion ScLERP) Bézier: independent of global and body frames.
    Screw,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Rotation {
    /// Shoemake's Double/Bisect tangents on a uniform per-segment parameter (the paper).
    Shoemake,
    /// Non-uniform Catmull–Rom tangents: C¹ in real time with uneven spacing.
    TimeAware,
    /// C² rotation spline.
    C2,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Translation {
    /// Catmull–Rom over the helical-axis location Q_L and t_ham (the paper).
    Helical,
    /// The body origin directly.
    Direct,
    /// Rotation and translation together on SE(3).
    Screw,
    /// The body origin along a screw curve of its own, beside any rotation.
    ScrewPath,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Ends {
    /// Phantom end points by reflection (the paper's end tangent).
    Reflect,
    /// Zero second derivative at the ends.
    Natural,
    /// Not-a-knot (C² only).
    NotAKnot,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Sync {
    /// No re-timing.
    Off,
    /// Eq. 6: Hermite parameter = fraction of the segment's rotational arc length.
    Eq6,
    /// Translation knots at cumulative rotational arc length (C¹ fix of Eq. 6).
    Cumulative,
}

/// Spline options. A preset first, then any individual flag overrides it.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Spline options")]
pub struct SplineArgs {
    /// Configuration preset, e.g. `--preset paper` for the paper's method.
    #[arg(long, value_enum, default_value = "default")]
    pub preset: Preset,
    /// Rotation interpolation, e.g. `--rotation time-aware`.
    #[arg(long, value_enum)]
    pub rotation: Option<Rotation>,
    /// Translation interpolation, e.g. `--translation helical`.
    #[arg(long, value_enum)]
    pub translation: Option<Translation>,
    /// End conditions of an open motion, e.g. `--ends natural`.
    #[arg(long, value_enum)]
    pub ends: Option<Ends>,
    /// Cyclic motion: the last key repeats the first, or give `--period`. E.g. `--closed --period 1.2`.
    #[arg(long)]
    pub closed: bool,
    /// Period of a closed motion (parameter units); the closing segment runs to the first key.
    #[arg(long, requires = "closed")]
    pub period: Option<f64>,
    /// Translation re-timing by rotational arc length, e.g. `--sync eq6`.
    #[arg(long, value_enum)]
    pub sync: Option<Sync>,
    /// Time weight of `--sync cumulative` (fraction of the mean angular speed).
    #[arg(long, default_value_t = kinspline::DEFAULT_TIME_WEIGHT)]
    pub time_weight: f64,
    /// Reference pose of the helical axes: first, ends (the mean of the curves relative to the first and to the last key), identity, or index:N (0-based), e.g. `--reference identity`.
    #[arg(long, value_parser = parse_reference)]
    pub reference: Option<HamReference>,
    /// Helical-axis conditioning threshold in degrees (keys below it have no trusted axis location).
    #[arg(long, default_value_t = kinspline::AXIS_MIN_ANGLE.to_degrees())]
    pub axis_min_angle: f64,
    /// Queries outside the keys' range: clamp to the ends instead of an error.
    #[arg(long)]
    pub clamp: bool,
}

/// `first`, `ends`, `identity` or `index:N`.
pub fn parse_reference(s: &str) -> Result<HamReference, String> {
    match s {
        "first" => Ok(HamReference::FirstKey),
        "ends" => Ok(HamReference::Ends),
        "identity" => Ok(HamReference::Identity),
        _ => s
            .strip_prefix("index:")
            .and_then(|n| n.parse().ok())
            .map(HamReference::Key)
            .ok_or_else(|| format!("'{s}' is not first, ends, identity or index:N")),
    }
}

impl SplineArgs {
    /// The library options for these keys: the preset (the automatic choice for `default`),
    /// then the individual flags. Returns the options and a name for the automatic choice.
    pub fn resolve(
        &self,
        times: &[f64],
        poses: &[nalgebra::Isometry3<f64>],
    ) -> Result<(SplineOptions, Option<String>), kinspline::Error> {
        let (o, c) = self.resolve_explained(times, poses)?;
        Ok((o, c.map(|c| c.name)))
    }

    /// [`SplineArgs::resolve`] for a spline that bridges gaps of `run` missing keys
    /// (`fill-markers`): the automatic choice compares the candidates on left-out runs of that
    /// length ([`kinspline::selection::choose_for_gaps`]).
    pub fn resolve_for_gaps(
        &self,
        times: &[f64],
        poses: &[nalgebra::Isometry3<f64>],
        run: usize,
    ) -> Result<(SplineOptions, Option<String>), kinspline::Error> {
        match self.preset {
            Preset::Default | Preset::Auto if !self.closed => {
                let choice = kinspline::selection::choose_for_gaps(times, poses, run)?;
                Ok((self.apply(choice.options), Some(choice.name)))
            }
            _ => self.resolve(times, poses),
        }
    }

    /// [`SplineArgs::resolve`] with the automatic choice's cross-validation table.
    pub fn resolve_explained(
        &self,
        times: &[f64],
        poses: &[nalgebra::Isometry3<f64>],
    ) -> Result<(SplineOptions, Option<kinspline::selection::Choice>), kinspline::Error> {
        match self.preset {
            Preset::Default | Preset::Auto => {
                let closure = if self.closed { Closure::Closed { period: self.period } } else { Closure::Open };
                let choice = kinspline::selection::choose_explained(times, poses, closure)?;
                Ok((self.apply(choice.options), Some(choice)))
            }
            _ => Ok((self.apply(self.base()), None)),
        }
    }

    /// The options without keys (the automatic choice becomes the best fixed configuration,
    /// [`SplineOptions::default`]); validates the flags.
    pub fn options(&self) -> Result<SplineOptions, CliError> {
        if !(self.axis_min_angle.is_finite() && self.axis_min_angle >= 0.0) {
            return Err(CliError::Usage(format!(
                "--axis-min-angle {} must be a non-negative number of degrees",
                self.axis_min_angle
            )));
        }
        if let Some(p) = self.period {
            if !(p.is_finite() && p > 0.0) {
                return Err(CliError::Usage(format!("--period {p} must be a positive number")));
            }
        }
        Ok(self.apply(self.base()))
    }

    fn base(&self) -> SplineOptions {
        match self.preset {
            Preset::Default | Preset::Auto => SplineOptions::default(),
            Preset::Paper => SplineOptions::paper(),
            Preset::TimeAware => SplineOptions::time_aware(),
            Preset::C2 => SplineOptions::c2(),
            Preset::Screw => SplineOptions::screw(),
        }
    }

    fn apply(&self, mut o: SplineOptions) -> SplineOptions {
        if let Some(r) = self.rotation {
            o.rotation = match r {
                Rotation::Shoemake => RotationMode::Shoemake,
                Rotation::TimeAware => RotationMode::TimeAware,
                Rotation::C2 => RotationMode::C2,
            };
            // Not-a-knot belongs to C²; a C¹ rotation asked for on top of a C² preset gets the
            // reflected ends unless ends are given too.
            if o.rotation != RotationMode::C2
                && o.ends == EndCondition::NotAKnot
                && self.ends.is_none()
                && o.translation_spline != kinspline::TranslationSpline::Cubic
            {
                o.ends = EndCondition::Reflect;
            }
        }
        if let Some(t) = self.translation {
            o.translation = match t {
                Translation::Helical => TranslationMode::Helical,
                Translation::Direct => TranslationMode::Direct,
                Translation::Screw => TranslationMode::Screw,
                Translation::ScrewPath => TranslationMode::ScrewPath,
            };
        }
        if let Some(e) = self.ends {
            o.ends = match e {
                Ends::Reflect => EndCondition::Reflect,
                Ends::Natural => EndCondition::Natural,
                Ends::NotAKnot => EndCondition::NotAKnot,
            };
        }
        if self.closed {
            o.closure = Closure::Closed { period: self.period };
        }
        if let Some(s) = self.sync {
            o.synchronisation = match s {
                Sync::Off => Synchronisation::Off,
                Sync::Eq6 => Synchronisation::ArcFraction,
                Sync::Cumulative => Synchronisation::CumulativeArc { time_weight: self.time_weight },
            };
        }
        if let Some(r) = self.reference {
            o.reference = r;
        }
        o.axis_min_angle = self.axis_min_angle.to_radians();
        if self.clamp {
            o.outside = OutOfRange::Clamp;
        }
        o
    }
}
