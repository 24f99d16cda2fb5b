//! The second stage of a build: what the options make of each part of the spline (the spacing
//! its curves are built on, the translation curve's order, the end conditions of the rotation
//! and of the translation), and the combinations of options no curve supports.

use std::borrow::Cow;

use crate::hermite::Order;
use crate::options::{RotationMode, SplineOptions, TranslationMode, TranslationSpline};
use crate::tangents::EndCondition;
use crate::Error;

/// How each part of the spline is built.
pub(super) struct Plan<'k> {
    /// The spacing the rotation curve and an unsynchronised translation are built on: the knot
    /// spacings, or unit spacing for [`RotationMode::Shoemake`] (C¹ in the key index).
    pub spacing: Cow<'k, [f64]>,
    /// The translation curve's order (Catmull–Rom or C² cubic; the screw path is Catmull–Rom).
    pub order: Order,
    /// The rotation curve's end condition.
    pub rotation_ends: EndCondition,
    /// The translation curve's end condition.
    pub translation_ends: EndCondition,
    /// Whether the curve is closed.
    pub closed: bool,
}

impl<'k> Plan<'k> {
    /// The plan for keys with knot spacings `dt`. Not-a-knot ends belong to the C² parts (the C¹
    /// parts of the same spline take reflected ends), and two keys take reflected ends.
    pub fn new(dt: &'k [f64], closed: bool, options: &SplineOptions) -> Result<Self, Error> {
        let n = dt.len();
        let spacing =
            if options.rotation == RotationMode::Shoemake { Cow::Owned(vec![1.0; n]) } else { Cow::Borrowed(dt) };
        let order = match options.translation_spline {
            _ if options.translation == TranslationMode::ScrewPath => Order::CatmullRom(options.translation_tangents),
            TranslationSpline::Matching if options.rotation == RotationMode::C2 => Order::Cubic,
            TranslationSpline::Matching | TranslationSpline::CatmullRom => {
                Order::CatmullRom(options.translation_tangents)
            }
            TranslationSpline::Cubic => Order::Cubic,
        };
        let has_c2_part = options.rotation == RotationMode::C2
            || (options.translation != TranslationMode::Screw && order == Order::Cubic);
        if options.ends == EndCondition::NotAKnot && !has_c2_part {
            return Err(Error::Unsupported("not-a-knot ends need a C² rotation or translation"));
        }
        if closed && options.rotation == RotationMode::C2 {
            return Err(Error::Unsupported("closed curves with the C² rotation mode"));
        }
        if options.translation == TranslationMode::Screw && options.rotation == RotationMode::C2 {
            return Err(Error::Unsupported("the screw mode with the C² rotation mode"));
        }
        let two_keys = n == 1;
        let ends = if two_keys { EndCondition::Reflect } else { options.ends };
        let c1_ends = if ends == EndCondition::NotAKnot { EndCondition::Reflect } else { ends };
        let rotation_ends = if options.rotation == RotationMode::C2 { ends } else { c1_ends };
        let translation_ends = if order == Order::Cubic { ends } else { c1_ends };
        Ok(Plan { spacing, order, rotation_ends, translation_ends, closed })
    }
}
