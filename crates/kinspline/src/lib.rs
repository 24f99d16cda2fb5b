//! # kinspline
//!
//! Interpolation of three-dimensional rigid-body kinematics: poses (rotation + translation)
//! known at a few, possibly irregular, parameter values, turned into a smooth motion that
//! passes through every key, with analytic velocities.
//!
//! It implements Coburn & Crisco, *Interpolating three dimensional kinematic data using
//! quaternions* (the source paper of this project; journal version J Biomech Eng
//! 127(2):311–317, 2005, [doi:10.1115/1.1865195](https://doi.org/10.1115/1.1865195)), exactly in
//! [`SplineOptions::paper`], and the fixes for the paper's own limitations as options.
//!
//! ## Conventions (stated once, used everywhere)
//!
//! * A pose is an `nalgebra::Isometry3<f64>` mapping body coordinates to global ones:
//!   **`x_global = R · x_body + d`**. `R` is the rotation (a unit quaternion `[w, x, y, z]`,
//!   scalar first in every text form), `d` the position of the body origin.
//! * The parameter (time, or any independent variable such as a flexion angle) must increase
//!   strictly; derivatives are per unit of it. Lengths keep the caller's units.
//! * Angles are radians; rotation vectors (`φ n`) carry the full angle.
//! * Quaternions are made hemisphere-continuous before anything else
//!   ([`slerp::make_hemisphere_continuous`]); no result depends on their signs.
//!
//! ## Example
//!
//! ```
//! use kinspline::{KinematicSpline, SplineOptions};
//! use nalgebra::{Isometry3, Vector3};
//!
//! let times = [0.0, 0.4, 1.0, 1.5];
//! let poses: Vec<Isometry3<f64>> = times
//!     .iter()
//!     .map(|&t| Isometry3::new(Vector3::new(10.0 * t, 2.0 * t * t, 0.0), Vector3::new(0.0, 0.0, 0.8 * t)))
//!     .collect();
//! let spline = KinematicSpline::new(&times, &poses, &SplineOptions::default())?;
//! let s = spline.sample(0.7)?;            // pose + angular and linear velocity
//! assert!((s.angular_velocity.z - 0.8).abs() < 1e-3);
//! let paper = KinematicSpline::new(&times, &poses, &SplineOptions::paper())?;
//! let p = paper.pose(0.4)?;              // passes through the keys
//! assert!((p.translation.vector - poses[1].translation.vector).norm() < 1e-12);
//! # Ok::<(), kinspline::Error>(())
//! ```
//!
//! ## What implements what
//!
//! | Module | Implements | Source |
//! |---|---|---|
//! | [`slerp`] | slerp `q₀(q₀⁻¹q₁)ᵗ`, `Double`, `Bisect`, hemisphere continuity | Eq. 3; Shoemake (1985) §3, §4.2 |
//! | `bezier` | de Casteljau over six slerps (or ScLERPs), exact derivatives | Eq. 5; Shoemake (1985) §4.2 |
//! | `tangents` | Shoemake tangents + ⅓ rule; non-uniform Catmull–Rom; phantom (reflected), natural and cyclic ends | Shoemake (1985); Catmull & Rom (1974); Kim et al. (1995) |
//! | `spline::rotation` | the rotation curve per kind; Shoemake's tangents with Kochanek–Bartels' spacing adjustment (`TangentRule::Bisect`, C¹ in time) | Shoemake (1985) §4.2; Kochanek & Bartels (1984) §4 |
//! | `rotation_c2` | C² rotation spline (block-tridiagonal, O(N)) | after scipy `RotationSpline`; Barfoot (2017) Jacobians |
//! | `hermite` | Catmull–Rom / Hermite and C² cubic curves for `Q_L`, `t_ham`, body origin | the paper; de Boor (1978) |
//! | [`helical_axis`] | HAM `(φ, n, t_ham, Q_L)`, the paper's `Q_L` rule, conditioning rule | Eq. 2; Spoor & Veldpaus (1980); Woltring et al. (1985) |
//! | `helical_curve` | the helical translation curve: axis sign from the interpolated quaternion, small-rotation blend | the paper's Cartesian spline; Woltring et al. (1985) |
//! | [`rounded`] | piecewise slerp / linear with rounded corners (C¹ through the keys) | Craig (2005) §7.3, made to interpolate |
//! | `rounded_screw` | piecewise ScLERP with the same rounded corners on SE(3): the screw path's piecewise and rounded forms | Eq. 1–2 between consecutive poses; Barfoot (2017) §7.1 |
//! | [`arc_length`] | arc-length re-timing of the translation | Eq. 6 |
//! | [`lie`] | SO(3)/SE(3) exponential Jacobians | Barfoot (2017) §7.1 |
//! | [`continuity`] | C⁰/C¹/C² jumps at every knot; position and velocity jumps inside segments (dense sampling) | the paper's "C¹-continuity was verified" |
//! | [`selection`] | automatic choice of configuration by leave-one-out cross-validation on the keys | — |
//! | [`registration`] | marker cluster → pose (least squares, SVD, reflection guard) | Söderkvist & Wedin (1993) |
//!
//! ## Direction dependence and invariance
//!
//! [`RotationMode::TimeAware`], [`RotationMode::C2`] (with symmetric ends) and
//! [`TranslationMode::Screw`] give the same curve for reversed keys. The paper's configuration
//! is direction-dependent through its `Q_L` rule (`Q_L1` is taken at the first key) and, with
//! uneven spacing, through Eq. 6. Moving all keys by one rigid transform moves the curve by it
//! in every mode except [`TranslationMode::Helical`]: its `Q_L1` is the axis point nearest the
//! global origin, so the rotation follows the transform but the interpolated translation moves
//! by a small, measured amount (test `helical_translation_depends_on_the_origin`). Only
//! [`TranslationMode::Screw`] is also invariant to a change of body frame, and so is
//! [`TranslationMode::Helical`] (with a reference that moves with the keys: a key or the first
//! key) wherever the rotation is at least twice `axis_min_angle` from the reference; closer to it
//! the helical curve blends into the body origin's direct curve, which is not (see the
//! `helical_curve` module).
//!
//! ## Known breaks of continuity (kept on purpose, measured by tests)
//!
//! * [`RotationMode::Shoemake`] is C¹ in the key index; with uneven spacing the velocity in the
//!   real parameter jumps by the ratio of neighbouring intervals (the paper's "large changes in
//!   data point increments cause artifacts").
//! * [`Synchronisation::ArcFraction`] (Eq. 6) multiplies the translation velocity by `|ω|/Sₙ`,
//!   which differs on both sides of a knot when consecutive segments rotate by different
//!   amounts. [`Synchronisation::CumulativeArc`] is the C¹ fix.
//! * C² at a resting knot: where a repeated key makes the body rest, [`RotationMode::C2`] gives
//!   the resting segment zero velocity and acceleration, and the acceleration on the other side
//!   of the knot is not held to zero, so the angular acceleration jumps there (C¹ holds; test
//!   `c2_rotation_is_c1_not_c2_where_the_body_comes_to_rest`). Elsewhere the C² modes are C².
//!
//! ## References
//!
//! * J. C. Coburn, J. J. Crisco, *Interpolating three dimensional kinematic data using
//!   quaternions* (and J Biomech Eng 127:311–317, 2005).
//! * K. Shoemake, *Animating rotation with quaternion curves*, SIGGRAPH '85, 19(3):245–254.
//! * M.-J. Kim, M.-S. Kim, S. Y. Shin, *A C²-continuous B-spline quaternion curve interpolating a
//!   given sequence of solid orientations*, Computer Animation '95, 72–81.
//! * E. Catmull, R. Rom, *A class of local interpolating splines*, Computer Aided Geometric
//!   Design, 1974.
//! * C. W. Spoor, F. E. Veldpaus, *Rigid body motion calculated from spatial co-ordinates of
//!   markers*, J Biomech 13:391–393, 1980.
//! * H. J. Woltring et al., *Finite centroid and helical axis estimation from noisy landmark
//!   measurements*, J Biomech 18:379–389, 1985.
//! * I. Söderkvist, P.-Å. Wedin, *Determining the movements of the skeleton using
//!   well-configured markers*, J Biomech 26:1473–1477, 1993.
//! * T. D. Barfoot, *State Estimation for Robotics*, Cambridge University Press, 2017.
//! * L. Kavan et al., *Geometric skinning with approximate dual quaternion blending*, ACM TOG
//!   27(4), 2008 (ScLERP).
//! * C. de Boor, *A Practical Guide to Splines*, Springer, 1978.

#![warn(missing_docs)]

pub mod arc_length;
mod auto;
mod banded;
mod bezier;
pub mod continuity;
mod error;
pub mod excursion;
pub mod helical_axis;
mod helical_curve;
mod hermite;
pub mod kernels;
pub mod lie;
mod options;
mod parallel;
pub mod registration;
mod rotation_c2;
pub mod rounded;
mod rounded_screw;
pub mod selection;
mod series;
pub mod slerp;
mod spline;
mod tangents;

pub use bezier::sclerp;
pub use error::{Error, MAX_MAGNITUDE};
pub use helical_axis::{
    helical_axes, helical_series, relative_motion, HamReference, HelicalAxis, KeyAxis, AXIS_MIN_ANGLE,
};
pub use options::{
    Closure, OutOfRange, RotationMode, SplineOptions, Synchronisation, TranslationMode, TranslationSpline,
    DEFAULT_TIME_WEIGHT,
};
pub use rotation_c2::{C2_ITERATION_TOLERANCE, C2_MAX_ITERATIONS};
pub use spline::{
    Acceleration, KinematicSpline, Sample, CLOSING_TOLERANCE, HALF_TURN_TOLERANCE, STATIONARY_ANGLE,
    UNIT_NORM_TOLERANCE,
};
pub use tangents::{EndCondition, TangentRule, Tangents, SPACING_GUARD};
