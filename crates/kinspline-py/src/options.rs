//! The spline options as Python keywords, with the command line's names and values
//! (`crates/kinspline-cli/src/spline_args.rs`): a preset first, then each keyword overrides it,
//! resolved by the same rules as the command line so that the same options give the same spline.

use kinspline::{
    Closure, EndCondition, HamReference, KinematicSpline, OutOfRange, RotationMode, SplineOptions, Synchronisation,
    TranslationMode, TranslationSpline,
};
use nalgebra::Isometry3;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{input_error, OptionError};

/// The keyword names, as the command line's `--flags` with `_` for `-`.
pub const KEYWORDS: [&str; 10] = [
    "rotation",
    "translation",
    "ends",
    "closed",
    "period",
    "sync",
    "time_weight",
    "reference",
    "axis_min_angle",
    "clamp",
];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Preset {
    Default,
    Paper,
    TimeAware,
    C2,
    Screw,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Sync {
    Off,
    Eq6,
    Cumulative,
}

/// Parsed keywords (`None`: not given, the preset decides).
#[derive(Clone, Debug)]
pub struct SplineKeywords {
    preset: Preset,
    rotation: Option<RotationMode>,
    translation: Option<TranslationMode>,
    ends: Option<EndCondition>,
    closed: bool,
    period: Option<f64>,
    sync: Option<Sync>,
    time_weight: f64,
    reference: Option<HamReference>,
    axis_min_angle_deg: f64,
    clamp: bool,
}

/// `s` lower-cased with `_` as `-` (so `time_aware` and `time-aware` are the same value).
fn normalised(s: &str) -> String {
    s.trim().to_ascii_lowercase().replace('_', "-")
}

fn bad(key: &str, value: &str, allowed: &str) -> PyErr {
    input_error::<OptionError>(format!("{key}={value:?}: expected one of {allowed}"), None, "Option")
}

fn choice<T: Copy>(key: &str, value: &str, table: &[(&str, T)]) -> PyResult<T> {
    let v = normalised(value);
    table
        .iter()
        .find(|(n, _)| *n == v)
        .map(|(_, t)| *t)
        .ok_or_else(|| bad(key, value, &table.iter().map(|(n, _)| format!("'{n}'")).collect::<Vec<_>>().join(", ")))
}

/// The names of the presets and of each option's values, as Python passes them.
const PRESETS: &[(&str, Preset)] = &[
    ("default", Preset::Default),
    ("auto", Preset::Default),
    ("paper", Preset::Paper),
    ("time-aware", Preset::TimeAware),
    ("c2", Preset::C2),
    ("screw", Preset::Screw),
];
const ROTATIONS: &[(&str, RotationMode)] =
    &[("shoemake", RotationMode::Shoemake), ("time-aware", RotationMode::TimeAware), ("c2", RotationMode::C2)];
const TRANSLATIONS: &[(&str, TranslationMode)] = &[
    ("helical", TranslationMode::Helical),
    ("direct", TranslationMode::Direct),
    ("screw", TranslationMode::Screw),
    ("screw-path", TranslationMode::ScrewPath),
];
const ENDS: &[(&str, EndCondition)] =
    &[("reflect", EndCondition::Reflect), ("natural", EndCondition::Natural), ("not-a-knot", EndCondition::NotAKnot)];
const SYNCS: &[(&str, Sync)] = &[("off", Sync::Off), ("eq6", Sync::Eq6), ("cumulative", Sync::Cumulative)];

/// `axis_min_angle`: a finite number of degrees, zero or more.
fn degrees_at_least_zero(value: &Bound<'_, PyAny>) -> PyResult<f64> {
    let x: f64 = value.extract()?;
    if !(x.is_finite() && x >= 0.0) {
        return Err(input_error::<OptionError>(
            format!("axis_min_angle={x}: must be a non-negative number of degrees"),
            None,
            "Option",
        ));
    }
    Ok(x)
}

fn reference(value: &Bound<'_, PyAny>) -> PyResult<HamReference> {
    if let Ok(k) = value.extract::<usize>() {
        return Ok(HamReference::Key(k));
    }
    let s: String = value
        .extract()
        .map_err(|_| bad("reference", &value.to_string(), "'first', 'ends', 'identity', 'index:N' or an int"))?;
    match normalised(&s).as_str() {
        "first" => Ok(HamReference::FirstKey),
        "ends" => Ok(HamReference::Ends),
        "identity" => Ok(HamReference::Identity),
        v => v
            .strip_prefix("index:")
            .and_then(|n| n.parse().ok())
            .map(HamReference::Key)
            .ok_or_else(|| bad("reference", &s, "'first', 'ends', 'identity', 'index:N' or an int")),
    }
}

/// A positive finite number (or `None`).
fn positive(key: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    let x: f64 = value.extract()?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(input_error::<OptionError>(format!("{key}={x}: must be a positive number"), None, "Option"))
    }
}

impl SplineKeywords {
    /// From the preset name and the keyword dictionary; an unknown keyword is a `TypeError`
    /// (as Python's own), a bad value a `kinspline.OptionError`.
    pub fn parse(preset: &str, options: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut k = SplineKeywords::of_preset(choice("preset", preset, PRESETS)?);
        for (key, value) in options.into_iter().flat_map(|o| o.iter()) {
            let key: String = key.extract()?;
            if !value.is_none() {
                k.set(&key, &value)?;
            }
        }
        if k.period.is_some() && !k.closed {
            return Err(input_error::<OptionError>("period= requires closed=True".into(), None, "Option"));
        }
        Ok(k)
    }

    /// The preset's keywords, every option at its default.
    fn of_preset(preset: Preset) -> Self {
        SplineKeywords {
            preset,
            rotation: None,
            translation: None,
            ends: None,
            closed: false,
            period: None,
            sync: None,
            time_weight: kinspline::DEFAULT_TIME_WEIGHT,
            reference: None,
            axis_min_angle_deg: kinspline::AXIS_MIN_ANGLE.to_degrees(),
            clamp: false,
        }
    }

    /// One keyword argument (`None` values are skipped by the caller).
    fn set(&mut self, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let text = || value.extract::<String>().map_err(|_| bad(key, &value.to_string(), "a string"));
        match key {
            "rotation" => self.rotation = Some(choice(key, &text()?, ROTATIONS)?),
            "translation" => self.translation = Some(choice(key, &text()?, TRANSLATIONS)?),
            "ends" => self.ends = Some(choice(key, &text()?, ENDS)?),
            "closed" => self.closed = value.is_truthy()?,
            "period" => self.period = Some(positive(key, value)?),
            "sync" => self.sync = Some(choice(key, &text()?, SYNCS)?),
            "time_weight" => self.time_weight = positive(key, value)?,
            "reference" => self.reference = Some(reference(value)?),
            "axis_min_angle" => self.axis_min_angle_deg = degrees_at_least_zero(value)?,
            "clamp" => self.clamp = value.is_truthy()?,
            _ => {
                return Err(PyTypeError::new_err(format!(
                    "Spline() got an unexpected keyword argument '{key}' (spline options: {})",
                    KEYWORDS.join(", ")
                )))
            }
        }
        Ok(())
    }

    fn closure(&self) -> Closure {
        if self.closed {
            Closure::Closed { period: self.period }
        } else {
            Closure::Open
        }
    }

    /// The library options for these keys and the automatic choice's name (as the command
    /// line's `SplineArgs::resolve`).
    pub fn resolve(
        &self,
        times: &[f64],
        poses: &[Isometry3<f64>],
    ) -> Result<(SplineOptions, Option<String>), kinspline::Error> {
        let base = match self.preset {
            Preset::Default => {
                let (name, base) = kinspline::selection::choose_for(times, poses, self.closure())?;
                return Ok((self.apply(base), Some(name)));
            }
            Preset::Paper => SplineOptions::paper(),
            Preset::TimeAware => SplineOptions::time_aware(),
            Preset::C2 => SplineOptions::c2(),
            Preset::Screw => SplineOptions::screw(),
        };
        Ok((self.apply(base), None))
    }

    /// Resolves and builds.
    pub fn build(
        &self,
        times: &[f64],
        poses: &[Isometry3<f64>],
    ) -> Result<(KinematicSpline, Option<String>), kinspline::Error> {
        let (options, name) = self.resolve(times, poses)?;
        Ok((KinematicSpline::new(times, poses, &options)?, name))
    }

    /// The individual keywords over a preset's options, by the command line's rules.
    fn apply(&self, mut o: SplineOptions) -> SplineOptions {
        if let Some(r) = self.rotation {
            o.rotation = r;
            // Not-a-knot belongs to C²: a C¹ rotation asked for on top of a C² preset gets
            // reflected ends unless ends are given too (the command line's rule).
            if r != RotationMode::C2
                && o.ends == EndCondition::NotAKnot
                && self.ends.is_none()
                && o.translation_spline != TranslationSpline::Cubic
            {
                o.ends = EndCondition::Reflect;
            }
        }
        if let Some(t) = self.translation {
            o.translation = t;
        }
        if let Some(e) = self.ends {
            o.ends = e;
        }
        if self.closed {
            o.closure = self.closure();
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
        o.axis_min_angle = self.axis_min_angle_deg.to_radians();
        if self.clamp {
            o.outside = OutOfRange::Clamp;
        }
        o
    }
}

/// The resolved options as a dictionary of the keywords' values (what `Spline.options` shows).
pub fn describe<'py>(py: Python<'py>, o: &SplineOptions) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "rotation",
        match o.rotation {
            RotationMode::Shoemake => "shoemake",
            RotationMode::TimeAware => "time-aware",
            RotationMode::C2 => "c2",
        },
    )?;
    d.set_item(
        "translation",
        match o.translation {
            TranslationMode::Helical => "helical",
            TranslationMode::Direct => "direct",
            TranslationMode::Screw => "screw",
            TranslationMode::ScrewPath => "screw-path",
        },
    )?;
    d.set_item(
        "translation_spline",
        match o.translation_spline {
            TranslationSpline::Matching => "matching",
            TranslationSpline::CatmullRom => "catmull-rom",
            TranslationSpline::Cubic => "cubic",
        },
    )?;
    d.set_item(
        "ends",
        match o.ends {
            EndCondition::Reflect => "reflect",
            EndCondition::Natural => "natural",
            EndCondition::NotAKnot => "not-a-knot",
        },
    )?;
    let (closed, period) = match o.closure {
        Closure::Open => (false, None),
        Closure::Closed { period } => (true, period),
    };
    d.set_item("closed", closed)?;
    d.set_item("period", period)?;
    let (sync, weight) = match o.synchronisation {
        Synchronisation::Off => ("off", None),
        Synchronisation::ArcFraction => ("eq6", None),
        Synchronisation::CumulativeArc { time_weight } => ("cumulative", Some(time_weight)),
    };
    d.set_item("sync", sync)?;
    d.set_item("time_weight", weight)?;
    let reference: PyObject = match o.reference {
        HamReference::FirstKey => "first".into_pyobject(py)?.into_any().unbind(),
        HamReference::Identity => "identity".into_pyobject(py)?.into_any().unbind(),
        HamReference::Key(k) => format!("index:{k}").into_pyobject(py)?.into_any().unbind(),
        HamReference::Pose(_) => "pose".into_pyobject(py)?.into_any().unbind(),
        HamReference::Ends => "ends".into_pyobject(py)?.into_any().unbind(),
    };
    d.set_item("reference", reference)?;
    d.set_item("axis_min_angle", o.axis_min_angle.to_degrees())?;
    d.set_item("clamp", o.outside == OutOfRange::Clamp)?;
    Ok(d)
}
