//! The first stage of a build: the keys checked, closed (for a closed curve) and made
//! hemisphere-continuous, with what every curve needs from them (knot spacings, which
//! segments do not rotate).

use nalgebra::{Isometry3, UnitQuaternion};

use crate::error::MAX_MAGNITUDE;
use crate::options::Closure;
use crate::parallel::map_indices;
use crate::slerp::{angle_between, make_hemisphere_continuous};
use crate::Error;

/// Input quaternions must have a norm within this of 1: nalgebra's `UnitQuaternion` is unit by
/// construction up to rounding (~1e-16); a larger deviation means it was built unchecked from
/// raw data, which the reader should normalise first.
pub const UNIT_NORM_TOLERANCE: f64 = 1e-9;

/// Consecutive keys whose relative rotation is within this (rad) of a half turn are rejected:
/// the two ways round are then equally short, and an input perturbation of this size (the
/// precision of single-precision exports is ~1e-7) could reverse the direction of travel.
pub const HALF_TURN_TOLERANCE: f64 = 1e-6;

/// Consecutive keys closer than this in orientation (rad) are the same orientation (a
/// stationary rotation segment): about the resolution of an f64 unit quaternion, with margin
/// for the rounding of a matrix-to-quaternion conversion.
pub const STATIONARY_ANGLE: f64 = 1e-13;

/// A closed curve without a period closes only if its last key is within this of the first
/// (rad in orientation; relative distance in position, as [`STATIONARY_ANGLE`]). Looser than
/// rounding so that a cycle written to CSV with ~12 significant digits still closes.
pub const CLOSING_TOLERANCE: f64 = 1e-9;

/// The keys as the curves are built from them.
pub(super) struct Keys {
    /// The knot parameters (a closed curve with a period has its closing knot appended).
    pub knots: Vec<f64>,
    /// The poses, hemisphere-continuous (and closed as the knots are).
    pub poses: Vec<Isometry3<f64>>,
    /// Their rotations.
    pub quats: Vec<UnitQuaternion<f64>>,
    /// The period of a closed curve.
    pub period: Option<f64>,
    /// Whether the curve is closed.
    pub closed: bool,
    /// How many input quaternions the hemisphere-continuity step negated.
    pub flipped: usize,
    /// The knot spacings `Δᵢ`.
    pub dt: Vec<f64>,
    /// Per segment: whether it does not rotate ([`STATIONARY_ANGLE`]).
    pub still_rotation: Vec<bool>,
}

/// Rejects what no curve can be built from: mismatched lengths, fewer than two keys, values
/// that are not finite or too large, quaternions that are not unit, parameters that do not
/// increase.
pub(crate) fn check_keys(times: &[f64], poses: &[Isometry3<f64>]) -> Result<(), Error> {
    if times.len() != poses.len() {
        return Err(Error::LengthMismatch { times: times.len(), poses: poses.len() });
    }
    if times.len() < 2 {
        return Err(Error::TooFewKeys { found: times.len() });
    }
    for (i, (t, p)) in times.iter().zip(poses).enumerate() {
        if !t.is_finite() {
            return Err(Error::NonFinite { index: i, what: "parameter" });
        }
        if !p.rotation.coords.iter().all(|c| c.is_finite()) {
            return Err(Error::NonFinite { index: i, what: "rotation" });
        }
        if !p.translation.vector.iter().all(|c| c.is_finite()) {
            return Err(Error::NonFinite { index: i, what: "translation" });
        }
        let largest =
            p.rotation.coords.iter().chain(p.translation.vector.iter()).chain([t]).fold(0.0f64, |m, v| m.max(v.abs()));
        if largest > MAX_MAGNITUDE {
            return Err(Error::TooLarge { index: i });
        }
        let norm = p.rotation.coords.norm();
        if norm == 0.0 {
            return Err(Error::ZeroQuaternion { index: i });
        }
        if (norm - 1.0).abs() > UNIT_NORM_TOLERANCE {
            return Err(Error::NotUnitQuaternion { index: i, norm });
        }
        if i > 0 && *t <= times[i - 1] {
            return Err(Error::NotIncreasing { index: i, previous: times[i - 1], value: *t });
        }
    }
    Ok(())
}

impl Keys {
    /// Checks the keys ([`check_keys`]), closes them as `closure` asks (a period appends the
    /// first key one period on; without one, the last key must repeat the first), makes the
    /// quaternions hemisphere-continuous and rejects consecutive keys a half turn apart.
    pub fn prepare(times: &[f64], poses: &[Isometry3<f64>], closure: Closure) -> Result<Self, Error> {
        check_keys(times, poses)?;
        let mut knots = times.to_vec();
        let mut keys = poses.to_vec();
        let period = match closure {
            Closure::Open => None,
            Closure::Closed { period } => Some(close(&mut knots, &mut keys, period)?),
        };
        let mut quats: Vec<UnitQuaternion<f64>> = keys.iter().map(|k| k.rotation).collect();
        let flipped = make_hemisphere_continuous(&mut quats);
        for (k, q) in keys.iter_mut().zip(&quats) {
            k.rotation = *q;
        }
        let n = knots.len() - 1;
        let angles = map_indices(n, |i| angle_between(&quats[i], &quats[i + 1]));
        for (i, &angle) in angles.iter().enumerate() {
            if angle > std::f64::consts::PI - HALF_TURN_TOLERANCE {
                let wrap = |j: usize| if period.is_some() && j == n { 0 } else { j };
                return Err(Error::HalfTurn { first: wrap(i), second: wrap(i + 1), angle_deg: angle.to_degrees() });
            }
        }
        let dt: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let still_rotation: Vec<bool> = angles.iter().map(|&a| a < STATIONARY_ANGLE).collect();
        Ok(Keys { knots, poses: keys, quats, period, closed: period.is_some(), flipped, dt, still_rotation })
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.knots.len() - 1
    }
}

/// Closes the keys of a closed curve and returns its period: with `period` given, the first key
/// is appended one period after the first knot; without, the last key must repeat the first
/// (within [`CLOSING_TOLERANCE`]) and the period is the span.
fn close(knots: &mut Vec<f64>, keys: &mut Vec<Isometry3<f64>>, period: Option<f64>) -> Result<f64, Error> {
    let span = knots[knots.len() - 1] - knots[0];
    match period {
        Some(p) => {
            if !(p.is_finite() && p > span) {
                return Err(Error::InvalidPeriod { period: p, span });
            }
            knots.push(knots[0] + p);
            keys.push(keys[0]);
            Ok(p)
        }
        None => {
            let (a, b) = (keys[0], keys[keys.len() - 1]);
            let dist = (a.translation.vector - b.translation.vector).norm();
            let scale = a.translation.vector.norm().max(1.0);
            if angle_between(&a.rotation, &b.rotation) > CLOSING_TOLERANCE || dist > CLOSING_TOLERANCE * scale {
                return Err(Error::NotClosing);
            }
            if keys.len() < 3 {
                return Err(Error::TooFewKeys { found: keys.len() });
            }
            Ok(span)
        }
    }
}
