//! The kinematic spline: one type built once from keys and [`SplineOptions`], evaluated at any
//! parameter value, with analytic first derivatives.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};

use crate::arc_length::{ArcTables, MIN_SEGMENT_ARC, NODES};
use crate::bezier::{self, Jet};
use crate::helical_axis::HamReference;
use crate::helical_curve::{HelicalCurve, Layout};
use crate::hermite::{Order, VectorCurve, STATIONARY_RELATIVE_DISTANCE};
use crate::kernels::Vecs;
use crate::lie::{se3_exp, se3_log};
use crate::options::{
    Closure, OutOfRange, RotationMode, SplineOptions, Synchronisation, TranslationMode, TranslationSpline,
};
use crate::rotation_c2::{self, CubicSegment};
use crate::slerp::{angle_between, from_rotvec, make_hemisphere_continuous, rotvec, same_hemisphere};
use crate::tangents::{catmull_rom_velocities, natural_end_controls, shoemake_controls, EndCondition, KeyControls};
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

/// Largest accepted magnitude of any input value (parameter, quaternion component,
/// translation): squares and products of two such values stay finite (1e300 < f64::MAX ≈
/// 1.8e308), so norms, determinants and spline coefficients cannot overflow.
pub const MAX_MAGNITUDE: f64 = 1e150;

/// A pose of the interpolated motion with its first derivatives, in units per unit of the
/// parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The pose: `x_global = R x_body + d`.
    pub pose: Isometry3<f64>,
    /// Angular velocity in the global (space) frame, `ω = 2 q̇ q⁻¹` (rad per parameter unit).
    pub angular_velocity: Vector3<f64>,
    /// Angular velocity in the body frame, `Rᵀ ω`.
    pub body_angular_velocity: Vector3<f64>,
    /// Velocity of the body origin, `ḋ`.
    pub linear_velocity: Vector3<f64>,
}

/// Second derivatives, where the mode has them analytically ([`RotationMode::C2`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Acceleration {
    /// Angular acceleration in the global frame, `ω̇`.
    pub angular: Vector3<f64>,
    /// Acceleration of the body origin (`None` unless the translation is the C² cubic spline of
    /// the body origin without re-timing).
    pub linear: Option<Vector3<f64>>,
}

#[derive(Clone, Debug)]
enum RotationCurve {
    Bezier(Vec<bezier::BezierSegment>),
    /// Piecewise slerp with rounded corners ([`crate::TangentRule::Rounded`]).
    Rounded(crate::rounded::RoundedRotation),
    Cubic(Vec<CubicSegment>),
    Screw(Vec<[Isometry3<f64>; 4]>),
}

#[derive(Clone, Debug)]
enum TranslationCurve {
    Direct(VectorCurve<3>),
    Helical(HelicalCurve),
    /// Carried by [`RotationCurve::Screw`].
    Screw,
}

/// Per-segment re-timing of the translation curve, `u(s) = (A(s) + c s)/den` with `A` the
/// rotational arc length of segment `i` so far, `S` its total and `Δ` its knot spacing:
/// Eq. 6 is `c = 0, den = S` (or the plain parameter when `S < MIN_SEGMENT_ARC`), the cumulative
/// arc `c = λΔ, den = S + λΔ`.
#[derive(Clone, Debug)]
struct Retiming {
    tables: ArcTables,
    /// `λ` (0 for Eq. 6).
    lambda: f64,
}

/// A smooth interpolated rigid-body motion through keys at strictly increasing parameters.
///
/// See the crate documentation for the conventions and an example.
#[derive(Clone, Debug)]
pub struct KinematicSpline {
    knots: Vec<f64>,
    period: Option<f64>,
    keys: Vec<Isometry3<f64>>,
    flipped: usize,
    rotation: RotationCurve,
    translation: TranslationCurve,
    retiming: Option<Retiming>,
    options: SplineOptions,
}

fn check_keys(times: &[f64], poses: &[Isometry3<f64>]) -> Result<(), Error> {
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

impl KinematicSpline {
    /// Builds the spline through `poses` at the strictly increasing parameters `times`.
    ///
    /// The quaternions are first made hemisphere-continuous
    /// ([`crate::slerp::make_hemisphere_continuous`]), so no result depends on their signs.
    pub fn new(times: &[f64], poses: &[Isometry3<f64>], options: &SplineOptions) -> Result<Self, Error> {
        check_keys(times, poses)?;
        let mut knots = times.to_vec();
        let mut keys = poses.to_vec();
        let mut period = None;
        let closed = matches!(options.closure, Closure::Closed { .. });
        if let Closure::Closed { period: p } = options.closure {
            let span = knots[knots.len() - 1] - knots[0];
            match p {
                Some(p) => {
                    if !(p.is_finite() && p > span) {
                        return Err(Error::InvalidPeriod { period: p, span });
                    }
                    knots.push(knots[0] + p);
                    keys.push(keys[0]);
                    period = Some(p);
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
                    period = Some(span);
                }
            }
        }
        let mut quats: Vec<UnitQuaternion<f64>> = keys.iter().map(|k| k.rotation).collect();
        let flipped = make_hemisphere_continuous(&mut quats);
        for (k, q) in keys.iter_mut().zip(&quats) {
            k.rotation = *q;
        }
        let n = knots.len() - 1;
        let angles = crate::map_indices(n, |i| angle_between(&quats[i], &quats[i + 1]));
        for (i, &angle) in angles.iter().enumerate() {
            if angle > std::f64::consts::PI - HALF_TURN_TOLERANCE {
                let wrap = |j: usize| if period.is_some() && j == n { 0 } else { j };
                return Err(Error::HalfTurn { first: wrap(i), second: wrap(i + 1), angle_deg: angle.to_degrees() });
            }
        }
        let dt: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let uniform = if options.rotation == RotationMode::Shoemake { vec![1.0; n] } else { Vec::new() };
        let spacing: &[f64] = if options.rotation == RotationMode::Shoemake { &uniform } else { &dt };
        let still_rotation: Vec<bool> = angles.iter().map(|&a| a < STATIONARY_ANGLE).collect();
        drop(angles);
        let order = match options.translation_spline {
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
        let two_keys = n == 1;
        let ends = if two_keys { EndCondition::Reflect } else { options.ends };
        // Not-a-knot belongs to the C² parts; C¹ parts of the same spline take reflected ends.
        let c1_ends = if ends == EndCondition::NotAKnot { EndCondition::Reflect } else { ends };
        let rotation_ends = if options.rotation == RotationMode::C2 { ends } else { c1_ends };
        let translation_ends = if order == Order::Cubic { ends } else { c1_ends };

        let build_rotation = || -> Result<RotationCurve, Error> {
            Ok(match (options.translation, options.rotation) {
                (TranslationMode::Screw, RotationMode::C2) => {
                    return Err(Error::Unsupported("the screw mode with the C² rotation mode"))
                }
                (TranslationMode::Screw, _) => {
                    RotationCurve::Screw(screw_controls(&keys, spacing, rotation_ends, closed, &still_rotation))
                }
                (_, RotationMode::TimeAware) if options.rotation_tangents.rule == crate::TangentRule::Rounded => {
                    RotationCurve::Rounded(crate::rounded::RoundedRotation::new(&quats, &dt, closed, &still_rotation))
                }
                (_, RotationMode::Shoemake | RotationMode::TimeAware) => {
                    let mut c = if options.rotation == RotationMode::Shoemake {
                        shoemake_controls(&quats, closed, &still_rotation)?
                    } else {
                        time_aware_controls(&quats, &dt, closed, &still_rotation, options.rotation_tangents)
                    };
                    if rotation_ends == EndCondition::Natural && !closed {
                        natural_end_controls(&quats, &mut c);
                    }
                    RotationCurve::Bezier(crate::map_indices(n, |i| {
                        bezier::BezierSegment::new([quats[i], c[i].0, c[i + 1].1, quats[i + 1]])
                    }))
                }
                (_, RotationMode::C2) => {
                    RotationCurve::Cubic(rotation_c2::build(&quats, &dt, rotation_ends, &still_rotation)?)
                }
            })
        };
        // A direct translation without re-timing does not depend on the rotation: the two are
        // built at once (each C² part has a sequential block solve).
        let independent =
            options.translation == TranslationMode::Direct && options.synchronisation == Synchronisation::Off;
        let (rotation, early_translation) = crate::join(build_rotation, || {
            independent.then(|| {
                let x = keys.iter().map(|k| k.translation.vector).collect();
                VectorCurve::new(x, spacing, order, translation_ends, closed, true)
            })
        });
        let rotation = rotation?;

        let mut spline = KinematicSpline {
            knots,
            period,
            keys,
            flipped,
            rotation,
            translation: TranslationCurve::Screw,
            retiming: None,
            options: *options,
        };
        if options.translation == TranslationMode::Screw {
            return Ok(spline);
        }

        // Re-timing by rotational arc length (Eq. 6 or cumulative).
        let mut knot_spacing = spacing.to_vec();
        if options.synchronisation != Synchronisation::Off {
            let tables = ArcTables::new(
                n,
                |i, s| spline.rotation_speeds(i, s),
                |i, s| spline.rotation_speeds_pair(i, s),
                |i, s| spline.rotation_jet(i, s).1.norm(),
                |i| spline.rotation_end_speeds(i),
            );
            let lambda = match options.synchronisation {
                Synchronisation::ArcFraction => 0.0,
                Synchronisation::CumulativeArc { time_weight } => {
                    if !(time_weight.is_finite() && time_weight > 0.0) {
                        return Err(Error::Unsupported("the cumulative-arc time weight must be positive and finite"));
                    }
                    let arc: f64 = tables.totals().sum();
                    let span: f64 = dt.iter().sum();
                    let lambda = if arc > MIN_SEGMENT_ARC { time_weight * arc / span } else { 1.0 };
                    knot_spacing = tables.totals().zip(&dt).map(|(t, d)| t + lambda * d).collect();
                    lambda
                }
                Synchronisation::Off => unreachable!(),
            };
            spline.retiming = Some(Retiming { tables, lambda });
        }

        spline.translation = match options.translation {
            TranslationMode::Direct => match early_translation {
                Some(curve) => TranslationCurve::Direct(curve?),
                None => {
                    let x = spline.keys.iter().map(|k| k.translation.vector).collect();
                    TranslationCurve::Direct(VectorCurve::new(x, &knot_spacing, order, translation_ends, closed, true)?)
                }
            },
            TranslationMode::Helical => {
                let reference = match options.reference {
                    HamReference::FirstKey => spline.keys[0],
                    HamReference::Key(k) => {
                        let count = times.len();
                        *poses.get(k).ok_or(Error::ReferenceOutOfRange { index: k, keys: count })?
                    }
                    HamReference::Identity => Isometry3::identity(),
                    HamReference::Pose(p) => p,
                };
                let layout = Layout { spacing: &knot_spacing, order, ends: translation_ends, closed };
                let rotation = |i: usize, s: f64| spline.rotation_jet(i, s).0;
                let curve = HelicalCurve::new(
                    &spline.keys,
                    &spline.knots,
                    reference,
                    options.axis_min_angle,
                    layout,
                    rotation,
                )?;
                TranslationCurve::Helical(curve)
            }
            TranslationMode::Screw => unreachable!(),
        };
        Ok(spline)
    }

    /// The default spline: the configuration chosen for these keys by cross-validation on the
    /// keys themselves ([`crate::selection::choose`]), which the validation study on real
    /// recordings found the most accurate overall (`docs/validation.md`). Returns the spline and
    /// the name of the choice.
    ///
    /// ```
    /// use kinspline::KinematicSpline;
    /// use nalgebra::{Isometry3, Vector3};
    /// let times: Vec<f64> = (0..12).map(|i| i as f64 * 0.1).collect();
    /// let poses: Vec<_> = times.iter().map(|&t| Isometry3::new(Vector3::new(t, t * t, 0.0), Vector3::new(0.0, 0.3 * t, 0.0))).collect();
    /// let (spline, choice) = KinematicSpline::auto(&times, &poses)?;
    /// assert!(choice.contains('+'));
    /// assert!((spline.pose(0.3)?.translation.vector - poses[3].translation.vector).norm() < 1e-12);
    /// # Ok::<(), kinspline::Error>(())
    /// ```
    pub fn auto(times: &[f64], poses: &[Isometry3<f64>]) -> Result<(Self, String), Error> {
        check_keys(times, poses)?;
        let (name, options) = crate::selection::choose(times, poses)?;
        Ok((Self::new(times, poses, &options)?, name))
    }

    /// The options the spline was built with.
    pub fn options(&self) -> &SplineOptions {
        &self.options
    }

    /// The parameter range `[t_first, t_last]` (a closed curve's range includes its closing
    /// segment).
    pub fn range(&self) -> (f64, f64) {
        (self.knots[0], self.knots[self.knots.len() - 1])
    }

    /// The knot parameters (a closed curve with a period has its closing knot appended).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The keys after the hemisphere-continuity step.
    pub fn keys(&self) -> &[Isometry3<f64>] {
        &self.keys
    }

    /// How many input quaternions the hemisphere-continuity step negated.
    pub fn flipped_quaternions(&self) -> usize {
        self.flipped
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.knots.len() - 1
    }

    /// Maps a query to (segment, segment parameter s ∈ [0, 1]).
    fn locate(&self, t: f64) -> Result<(usize, f64), Error> {
        if t.is_nan() {
            return Err(Error::NanQuery { index: 0 });
        }
        let (start, end) = self.range();
        let t = match self.period {
            Some(p) if !(start..=end).contains(&t) => start + (t - start).rem_euclid(p),
            _ => match self.options.outside {
                OutOfRange::Error if t < start || t > end => return Err(Error::OutOfRange { t, start, end }),
                _ => t.clamp(start, end),
            },
        };
        let i = self.knots.partition_point(|&k| k <= t).saturating_sub(1).min(self.segments() - 1);
        Ok((i, self.segment_parameter(i, t)))
    }

    #[inline]
    fn segment_parameter(&self, i: usize, t: f64) -> f64 {
        ((t - self.knots[i]) / (self.knots[i + 1] - self.knots[i])).clamp(0.0, 1.0)
    }

    /// Orientation and body angular velocity per unit `s` on segment `i`.
    fn rotation_jet(&self, i: usize, s: f64) -> (UnitQuaternion<f64>, Vector3<f64>) {
        match &self.rotation {
            RotationCurve::Bezier(c) => c[i].rotation_jet(s),
            RotationCurve::Rounded(c) => c.jet(i, s),
            RotationCurve::Cubic(c) => {
                let j = c[i].jet(s);
                (j.q, j.w)
            }
            RotationCurve::Screw(c) => {
                let j = bezier::jet(&c[i], s, false);
                (j.q, j.w)
            }
        }
    }

    /// The angular speeds (per unit `s`) at the [`NODES`] parameters of segment `i`, the Bézier
    /// ones evaluated together, lane by lane.
    fn rotation_speeds(&self, i: usize, s: &[f64; NODES]) -> [f64; NODES] {
        match &self.rotation {
            RotationCurve::Bezier(c) => {
                #[cfg(target_arch = "x86_64")]
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the processor supports AVX2, checked on the line above.
                    return unsafe { bezier_speeds_avx2(&c[i], s) };
                }
                bezier_speeds(&c[i], s)
            }
            _ => s.map(|s| self.rotation_jet(i, s).1.norm()),
        }
    }

    /// [`Self::rotation_speeds`] of segments `i` and `i + 1` at the same parameters (the Bézier
    /// ones in one batch).
    fn rotation_speeds_pair(&self, i: usize, s: &[f64; NODES]) -> [[f64; NODES]; 2] {
        match &self.rotation {
            RotationCurve::Bezier(c) => {
                #[cfg(target_arch = "x86_64")]
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the processor supports AVX2, checked on the line above.
                    return unsafe { bezier_speeds_pair_avx2(&c[i], &c[i + 1], s) };
                }
                bezier_speeds_pair(&c[i], &c[i + 1], s)
            }
            _ => [self.rotation_speeds(i, s), self.rotation_speeds(i + 1, s)],
        }
    }

    /// The exact angular speeds (per unit `s`) at the two ends of segment `i`: for a Bézier
    /// segment three times its first and last control legs (the end derivative of Eq. 5).
    fn rotation_end_speeds(&self, i: usize) -> (f64, f64) {
        match &self.rotation {
            RotationCurve::Bezier(c) => c[i].end_speeds(),
            _ => (self.rotation_jet(i, 0.0).1.norm(), self.rotation_jet(i, 1.0).1.norm()),
        }
    }

    /// `u(s)` and `du/ds` of the translation curve on segment `i`.
    #[inline(always)]
    fn retime(&self, i: usize, s: f64) -> (f64, f64) {
        match self.retiming_of(i) {
            None => (s, 1.0),
            Some((tables, c, den)) => {
                let (a, da) = tables.at(i, s);
                ((a + c * s) / den, (da + c) / den)
            }
        }
    }

    /// Segment `i`'s re-timing `u(s) = (A(s) + c s)/den` as `(tables of A, c, den)`; `None`
    /// where `u = s` (no synchronisation, or Eq. 6 on a segment that does not rotate).
    #[inline(always)]
    fn retiming_of(&self, i: usize) -> Option<(&ArcTables, f64, f64)> {
        let r = self.retiming.as_ref()?;
        let total = r.tables.total(i);
        if r.lambda == 0.0 && total < MIN_SEGMENT_ARC {
            return None;
        }
        let c = r.lambda * (self.knots[i + 1] - self.knots[i]);
        Some((&r.tables, c, total + c))
    }

    /// The pose at segment `i`, parameter `s` (value only).
    #[inline(always)]
    fn pose_on_segment(&self, i: usize, s: f64) -> Isometry3<f64> {
        if let RotationCurve::Screw(c) = &self.rotation {
            return bezier::screw_value(&c[i], s);
        }
        let mut out = [Isometry3::identity()];
        self.poses_on_segment(i, &[s], &mut out);
        out[0]
    }

    /// The body origin at segment `i`, parameter `s`, given the orientation `q` there (the
    /// helical translation is reconstructed with it).
    #[inline(always)]
    fn translation_on_segment(&self, i: usize, s: f64, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        let (u, _) = self.retime(i, s);
        match &self.translation {
            TranslationCurve::Direct(curve) => curve.value(i, u),
            TranslationCurve::Helical(curve) => curve.value(q, i, s, u),
            TranslationCurve::Screw => unreachable!(),
        }
    }

    /// The poses at `L` parameters of segment `i` into `out`, lane by lane: the rotation
    /// ([`bezier::BezierSegment::value_lanes`], [`CubicSegment::value_lanes`]), the re-timing,
    /// the translation curve and the helical reconstruction each written for `L` lanes with the
    /// arithmetic of one, so a batch gives the bits of single evaluations.
    #[inline(always)]
    fn poses_on_segment<const L: usize>(&self, i: usize, s: &[f64; L], out: &mut [Isometry3<f64>]) {
        let q = match &self.rotation {
            RotationCurve::Bezier(c) => c[i].value_lanes(s),
            RotationCurve::Rounded(c) => c.value_lanes(i, s),
            RotationCurve::Cubic(c) => c[i].value_lanes(s),
            RotationCurve::Screw(c) => {
                for (o, &sl) in out.iter_mut().zip(s) {
                    *o = bezier::screw_value(&c[i], sl);
                }
                return;
            }
        };
        let u = self.retime_lanes(i, s);
        let d: Vecs<L> = match &self.translation {
            TranslationCurve::Direct(curve) => {
                let [x, y, z] = curve.value_lanes(i, &u);
                Vecs { x, y, z }
            }
            TranslationCurve::Helical(curve) => curve.value_lanes(&q, i, s, &u),
            TranslationCurve::Screw => unreachable!(),
        };
        for (l, o) in out.iter_mut().enumerate().take(L) {
            *o = Isometry3::from_parts(Translation3::from(d.lane(l)), q.lane(l));
        }
    }

    /// `u(s)` of the translation curve on segment `i` at `L` parameters (the value of
    /// [`KinematicSpline::retime`], lane by lane).
    #[inline(always)]
    fn retime_lanes<const L: usize>(&self, i: usize, s: &[f64; L]) -> [f64; L] {
        let Some((tables, c, den)) = self.retiming_of(i) else {
            return *s;
        };
        s.map(|sl| (tables.at(i, sl).0 + c * sl) / den)
    }

    /// Poses at the queries `ts`, walked in order, given to `emit(query index, pose)` in order,
    /// and evaluated [`POSE_LANES`] at a time where consecutive queries share a segment. On x86-64 processors
    /// with AVX2 the same code runs compiled for AVX2 (four lanes per vector instead of two);
    /// the results are the same bits, since neither build contracts multiplications and
    /// additions into fused ones.
    fn emit_poses(&self, ts: &[f64], emit: impl FnMut(usize, Isometry3<f64>)) -> Result<(), Error> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor supports AVX2, checked on the line above.
            return unsafe { self.emit_poses_avx2(ts, emit) };
        }
        self.emit_poses_portable(ts, emit)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn emit_poses_avx2(&self, ts: &[f64], emit: impl FnMut(usize, Isometry3<f64>)) -> Result<(), Error> {
        self.emit_poses_portable(ts, emit)
    }

    /// The walk of [`KinematicSpline::emit_poses`]: every query's pose, in order, to `emit`.
    #[inline(always)]
    fn emit_poses_portable(&self, ts: &[f64], mut emit: impl FnMut(usize, Isometry3<f64>)) -> Result<(), Error> {
        let mut cursor = Cursor { seg: None, last: f64::NEG_INFINITY };
        let mut first = 0;
        let mut s = [0.0; POSE_LANES];
        let mut pending = 0;
        let mut seg = 0;
        for (k, &t) in ts.iter().enumerate() {
            let (i, sk) = self.step(&mut cursor, k, t)?;
            if pending > 0 && i != seg {
                self.emit_batch(seg, &s[..pending], first, &mut emit);
                pending = 0;
            }
            if pending == 0 {
                first = k;
                seg = i;
            }
            s[pending] = sk;
            pending += 1;
            if pending == POSE_LANES {
                self.emit_batch(i, &s, first, &mut emit);
                pending = 0;
            }
        }
        if pending > 0 {
            self.emit_batch(seg, &s[..pending], first, &mut emit);
        }
        Ok(())
    }

    /// The poses of up to [`POSE_LANES`] queries on segment `seg` (queries `first..` of the
    /// walk): one alone by the single evaluation, more in four or eight lanes, a partial batch
    /// with the unused lanes repeating its last parameter (their results are dropped). Lanes do
    /// not interact, so the results are the bits of single evaluations; with a few queries per
    /// segment (the command's `--per-segment 5`) this keeps the evaluation in lanes.
    #[inline(always)]
    fn emit_batch(&self, seg: usize, s: &[f64], first: usize, emit: &mut impl FnMut(usize, Isometry3<f64>)) {
        fn padded<const L: usize>(s: &[f64]) -> [f64; L] {
            let mut p = [s[s.len() - 1]; L];
            p[..s.len()].copy_from_slice(s);
            p
        }
        let mut out = [Isometry3::identity(); POSE_LANES];
        match s.len() {
            1 => out[0] = self.pose_on_segment(seg, s[0]),
            2..=4 => self.poses_on_segment(seg, &padded::<4>(s), &mut out[..4]),
            _ => self.poses_on_segment(seg, &padded::<POSE_LANES>(s), &mut out),
        }
        for (l, p) in out.iter().take(s.len()).enumerate() {
            emit(first + l, *p);
        }
    }

    /// The pose and its first derivatives at segment `i`, parameter `s ∈ [0, 1]`: the one-sided
    /// value at a knot (`s = 1` of segment `i − 1` or `s = 0` of segment `i`), used by the
    /// continuity report.
    pub fn sample_on_segment(&self, i: usize, s: f64) -> Sample {
        let dt = self.knots[i + 1] - self.knots[i];
        let (q, w, p, v) = match &self.rotation {
            RotationCurve::Screw(c) => {
                let Jet { q, w, p, v } = bezier::jet(&c[i], s, true);
                (q, w, p, v)
            }
            _ => {
                let (q, w) = self.rotation_jet(i, s);
                let (u, du) = self.retime(i, s);
                let (p, v) = match &self.translation {
                    TranslationCurve::Direct(curve) => {
                        let (x, xu, _) = curve.eval(i, u);
                        (x, xu * du)
                    }
                    TranslationCurve::Helical(curve) => curve.value_and_rate(&q, &(q * w), i, s, u, du),
                    TranslationCurve::Screw => unreachable!(),
                };
                (q, w, p, v)
            }
        };
        let wb = w / dt;
        Sample {
            pose: Isometry3::from_parts(Translation3::from(p), q),
            angular_velocity: q * wb,
            body_angular_velocity: wb,
            linear_velocity: v / dt,
        }
    }

    /// The pose at parameter `t`.
    ///
    /// ```
    /// use kinspline::{KinematicSpline, SplineOptions};
    /// use nalgebra::{Isometry3, Vector3};
    /// let keys = [Isometry3::identity(), Isometry3::new(Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.5))];
    /// let spline = KinematicSpline::new(&[0.0, 1.0], &keys, &SplineOptions::default()).unwrap();
    /// let mid = spline.pose(0.5).unwrap();
    /// assert!((mid.rotation.angle() - 0.25).abs() < 1e-12);
    /// assert!(spline.pose(2.0).is_err());
    /// ```
    pub fn pose(&self, t: f64) -> Result<Isometry3<f64>, Error> {
        let (i, s) = self.locate(t)?;
        Ok(self.pose_on_segment(i, s))
    }

    /// The pose and its first derivatives at parameter `t`.
    pub fn sample(&self, t: f64) -> Result<Sample, Error> {
        let (i, s) = self.locate(t)?;
        Ok(self.sample_on_segment(i, s))
    }

    /// Angular (and, for the C² cubic body-origin spline, linear) acceleration at `t`, for
    /// [`RotationMode::C2`]; `None` for the C¹ modes.
    pub fn acceleration(&self, t: f64) -> Result<Option<Acceleration>, Error> {
        let (i, s) = self.locate(t)?;
        Ok(self.acceleration_on_segment(i, s))
    }

    /// [`KinematicSpline::acceleration`] on segment `i` at `s ∈ [0, 1]` (one-sided at knots).
    pub fn acceleration_on_segment(&self, i: usize, s: f64) -> Option<Acceleration> {
        let RotationCurve::Cubic(c) = &self.rotation else {
            return None;
        };
        let dt = self.knots[i + 1] - self.knots[i];
        let j = c[i].jet(s);
        let linear = match (&self.translation, &self.retiming) {
            (TranslationCurve::Direct(curve), None) => Some(curve.eval(i, s).2 / (dt * dt)),
            _ => None,
        };
        Some(Acceleration { angular: j.q * j.wd / (dt * dt), linear })
    }

    /// Poses at many parameters. Sorted queries are walked segment by segment (no search per
    /// query); unsorted ones are located one by one. The error names the query's index.
    pub fn poses(&self, ts: &[f64]) -> Result<Vec<Isometry3<f64>>, Error> {
        let mut out = Vec::with_capacity(ts.len());
        self.emit_poses(ts, |_, p| out.push(p))?;
        Ok(out)
    }

    /// [`KinematicSpline::poses`] written into `out` (one place per query), so that a caller
    /// evaluating batch after batch reuses one buffer instead of allocating each time.
    ///
    /// ```
    /// use kinspline::{KinematicSpline, SplineOptions};
    /// use nalgebra::{Isometry3, Vector3};
    /// let times = [0.0, 1.0, 2.0];
    /// let poses = times.map(|t| Isometry3::new(Vector3::new(t, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.4 * t)));
    /// let spline = KinematicSpline::new(&times, &poses, &SplineOptions::default())?;
    /// let mut out = vec![Isometry3::identity(); 3];
    /// spline.poses_into(&[0.5, 1.0, 1.5], &mut out)?;
    /// assert_eq!(out[1], spline.pose(1.0)?);
    /// # Ok::<(), kinspline::Error>(())
    /// ```
    pub fn poses_into(&self, ts: &[f64], out: &mut [Isometry3<f64>]) -> Result<(), Error> {
        if ts.len() != out.len() {
            return Err(Error::OutputLength { queries: ts.len(), outputs: out.len() });
        }
        self.emit_poses(ts, |k, p| out[k] = p)
    }

    /// Samples (poses with derivatives) at many parameters, as [`KinematicSpline::poses`].
    pub fn samples(&self, ts: &[f64]) -> Result<Vec<Sample>, Error> {
        self.map_queries(ts, |i, s| self.sample_on_segment(i, s))
    }

    fn map_queries<T>(&self, ts: &[f64], f: impl Fn(usize, f64) -> T) -> Result<Vec<T>, Error> {
        let mut out = Vec::with_capacity(ts.len());
        self.walk(ts, |_, i, s| out.push(f(i, s)))?;
        Ok(out)
    }

    /// Visits every query as (query index, segment, segment parameter). The first query inside
    /// the range is located by binary search; each later one that does not go backwards walks
    /// forward from the previous one's segment, so a sorted batch costs no search per query.
    #[inline(always)]
    fn walk(&self, ts: &[f64], mut visit: impl FnMut(usize, usize, f64)) -> Result<(), Error> {
        let mut cursor = Cursor { seg: None, last: f64::NEG_INFINITY };
        for (k, &t) in ts.iter().enumerate() {
            let (i, s) = self.step(&mut cursor, k, t)?;
            visit(k, i, s);
        }
        Ok(())
    }

    /// One step of [`KinematicSpline::walk`]: query `k` at `t`.
    #[inline(always)]
    fn step(&self, cursor: &mut Cursor, k: usize, t: f64) -> Result<(usize, f64), Error> {
        if t.is_nan() {
            return Err(Error::NanQuery { index: k });
        }
        let (start, end) = self.range();
        let inside = (start..=end).contains(&t);
        match cursor.seg {
            Some(mut i) if inside && t >= cursor.last => {
                while i + 1 < self.segments() && self.knots[i + 1] <= t {
                    i += 1;
                }
                cursor.seg = Some(i);
                cursor.last = t;
                Ok((i, self.segment_parameter(i, t)))
            }
            _ => {
                let (i, s) = self.locate(t)?;
                if inside {
                    cursor.seg = Some(i);
                    cursor.last = t;
                }
                Ok((i, s))
            }
        }
    }
}

/// Angular speeds of a Bézier segment at [`NODES`] parameters, lane by lane.
#[inline(always)]
fn bezier_speeds(c: &bezier::BezierSegment, s: &[f64; NODES]) -> [f64; NODES] {
    bezier::speeds_gathered(&[c; NODES], s)
}

/// [`bezier_speeds`] of two segments at the same parameters, in one batch of twice the lanes.
#[inline(always)]
fn bezier_speeds_pair(a: &bezier::BezierSegment, b: &bezier::BezierSegment, s: &[f64; NODES]) -> [[f64; NODES]; 2] {
    let segs: [&bezier::BezierSegment; 2 * NODES] = std::array::from_fn(|l| if l < NODES { a } else { b });
    let both = bezier::speeds_gathered(&segs, &std::array::from_fn(|l| s[l % NODES]));
    [std::array::from_fn(|l| both[l]), std::array::from_fn(|l| both[NODES + l])]
}

/// [`bezier_speeds_pair`] compiled for AVX2 (the same bits; see `emit_poses`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn bezier_speeds_pair_avx2(
    a: &bezier::BezierSegment,
    b: &bezier::BezierSegment,
    s: &[f64; NODES],
) -> [[f64; NODES]; 2] {
    bezier_speeds_pair(a, b, s)
}

/// [`bezier_speeds`] compiled for AVX2 (the same bits; see `emit_poses`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn bezier_speeds_avx2(c: &bezier::BezierSegment, s: &[f64; NODES]) -> [f64; NODES] {
    bezier_speeds(c, s)
}

/// Where a walk over sorted queries stands: the last query's segment (once one fell inside the
/// range) and parameter.
struct Cursor {
    seg: Option<usize>,
    last: f64,
}

/// Where a parallel chunk's values go: its slice of the result's uninitialised capacity and
/// how many of them are written.
#[cfg(feature = "parallel")]
struct ChunkWriter<'a, T> {
    out: &'a mut [std::mem::MaybeUninit<T>],
    count: usize,
}

#[cfg(feature = "parallel")]
impl<T> ChunkWriter<'_, T> {
    /// Writes the value of query `j` of the chunk; queries come in order, once each (what makes
    /// the count a proof of initialisation).
    #[inline(always)]
    fn put(&mut self, j: usize, value: T) {
        assert_eq!(j, self.count, "values are given in query order");
        self.out[j].write(value);
        self.count += 1;
    }
}

/// A query error from a chunk, with the index made absolute.
#[cfg(feature = "parallel")]
fn offset_query(e: Error, offset: usize) -> Error {
    match e {
        Error::NanQuery { index } => Error::NanQuery { index: index + offset },
        other => other,
    }
}

/// Time-aware (non-uniform Catmull–Rom) quaternion controls, notes §1.4: `aᵢ = exp(Δᵢ ω̃ᵢ/3) qᵢ`,
/// `bᵢ = exp(−Δᵢ₋₁ ω̃ᵢ/3) qᵢ`, with `ω̃ᵢ` the spacing-weighted mean of the space-frame chord rates
/// `log(qᵢ₊₁ qᵢ⁻¹)/Δᵢ` (or the spacing-robust rule and a tension, [`crate::tangents::Tangents`]).
/// Returned per key as `(aᵢ, bᵢ)`, as [`shoemake_controls`] does (`b₀` and `a_N` are not used
/// and are the keys).
fn time_aware_controls(
    q: &[UnitQuaternion<f64>],
    dt: &[f64],
    closed: bool,
    still: &[bool],
    tangents: crate::tangents::Tangents,
) -> KeyControls {
    let n = dt.len();
    let chords: Vec<Vector3<f64>> = (0..n)
        .map(|i| rotvec(&same_hemisphere(&(q[i + 1] * q[i].inverse()), &UnitQuaternion::identity())) / dt[i])
        .collect();
    if tangents.rule == crate::TangentRule::Chord {
        // Controls at a third and two thirds of each geodesic: the Bézier curve is the slerp.
        return (0..=n)
            .map(|i| {
                let a = if i < n { from_rotvec(&(chords[i] * (dt[i] / 3.0))) * q[i] } else { q[i] };
                let b = if i > 0 { from_rotvec(&(chords[i - 1] * (-dt[i - 1] / 3.0))) * q[i] } else { q[i] };
                (a, b)
            })
            .collect();
    }
    let v = crate::tangents::velocities_with(|i| chords[i], dt, closed, still, Vector3::zeros(), tangents);
    (0..=n)
        .map(|i| {
            let a = if i < n { from_rotvec(&(v[i] * (dt[i] / 3.0))) * q[i] } else { q[i] };
            let b = if i > 0 { from_rotvec(&(v[i] * (-dt[i - 1] / 3.0))) * q[i] } else { q[i] };
            (a, b)
        })
        .collect()
}

/// Screw controls: the same Catmull–Rom construction in the tangent space of SE(3),
/// `aᵢ = exp(hᵢ ξᵢ/3) Xᵢ`, `bᵢ = exp(−hᵢ₋₁ ξᵢ/3) Xᵢ`, chords `log(Xᵢ₊₁ Xᵢ⁻¹)/hᵢ`.
fn screw_controls(
    keys: &[Isometry3<f64>],
    h: &[f64],
    ends: EndCondition,
    closed: bool,
    still_rotation: &[bool],
) -> Vec<[Isometry3<f64>; 4]> {
    let n = h.len();
    let chords: Vec<Vector6<f64>> = (0..n).map(|i| se3_log(&(keys[i + 1] * keys[i].inverse())) / h[i]).collect();
    let still: Vec<bool> = (0..n)
        .map(|i| {
            let (a, b) = (keys[i].translation.vector, keys[i + 1].translation.vector);
            still_rotation[i] && (b - a).norm() <= STATIONARY_RELATIVE_DISTANCE * a.norm().max(b.norm()).max(1.0)
        })
        .collect();
    let v = catmull_rom_velocities(|i| chords[i], h, closed, &still, Vector6::zeros());
    let mut c: Vec<[Isometry3<f64>; 4]> = (0..n)
        .map(|i| {
            let a = se3_exp(&(v[i] * (h[i] / 3.0))) * keys[i];
            let b = se3_exp(&(v[i + 1] * (-h[i] / 3.0))) * keys[i + 1];
            [keys[i], a, b, keys[i + 1]]
        })
        .collect();
    if ends == EndCondition::Natural && !closed && n >= 2 {
        c[0][1] = bezier::sclerp(&c[0][0], &c[0][2], 0.5);
        c[n - 1][2] = bezier::sclerp(&c[n - 1][3], &c[n - 1][1], 0.5);
    }
    c
}

/// Queries evaluated together, lane by lane, when they fall on one segment: eight independent
/// chains through the de Casteljau levels keep the floating-point units busy where one chain
/// waits on its own results (measured with `examples/eval_profile.rs`: two and four lanes are
/// slower, sixteen no faster).
const POSE_LANES: usize = 8;

/// Queries per parallel work item: large enough that the walk's per-chunk binary search and
/// the scheduling cost are negligible, small enough to balance two or more threads.
#[cfg(feature = "parallel")]
const PAR_CHUNK: usize = 8192;

impl KinematicSpline {
    /// [`KinematicSpline::poses`] on all threads (rayon), chunk by chunk: the results are
    /// identical to the sequential call, in the same order.
    #[cfg(feature = "parallel")]
    pub fn poses_par(&self, ts: &[f64]) -> Result<Vec<Isometry3<f64>>, Error> {
        self.collect_par(ts, |q, w| self.emit_poses(q, |j, p| w.put(j, p)))
    }

    /// [`KinematicSpline::samples`] on all threads, as [`KinematicSpline::poses_par`].
    #[cfg(feature = "parallel")]
    pub fn samples_par(&self, ts: &[f64]) -> Result<Vec<Sample>, Error> {
        self.collect_par(ts, |q, w| self.walk(q, |j, i, s| w.put(j, self.sample_on_segment(i, s))))
    }

    /// One value per query, chunk by chunk on all threads, each written once, in place, into
    /// uninitialised capacity (no initialising pass over the 56 MB that 10⁶ poses take):
    /// `fill(chunk, writer)` gives the writer its chunk's values in query order.
    #[cfg(feature = "parallel")]
    fn collect_par<T: Send>(
        &self,
        ts: &[f64],
        fill: impl Fn(&[f64], &mut ChunkWriter<'_, T>) -> Result<(), Error> + Sync,
    ) -> Result<Vec<T>, Error> {
        use rayon::prelude::*;
        let mut out: Vec<T> = Vec::with_capacity(ts.len());
        let written: usize = out.spare_capacity_mut()[..ts.len()]
            .par_chunks_mut(PAR_CHUNK)
            .zip(ts.par_chunks(PAR_CHUNK))
            .enumerate()
            .map(|(k, (o, q))| {
                let mut w = ChunkWriter { out: o, count: 0 };
                fill(q, &mut w).map_err(|e| offset_query(e, k * PAR_CHUNK))?;
                Ok(w.count)
            })
            .sum::<Result<usize, Error>>()?;
        // Each chunk's values came in order, once each (checked by `put`), so all are written.
        assert_eq!(written, ts.len(), "every query evaluated once");
        // SAFETY: the first `ts.len()` elements were initialised above (counted).
        unsafe { out.set_len(ts.len()) };
        Ok(out)
    }

    /// The pose at `t` by the straightforward construction: a binary search for the segment,
    /// the full six-slerp de Casteljau (Eq. 5) without precomputed legs, and the C library's
    /// trigonometric functions instead of [`crate::kernels`]. Slower; it exists so that tests
    /// can check the fast paths against it.
    #[doc(hidden)]
    pub fn pose_straightforward(&self, t: f64) -> Result<Isometry3<f64>, Error> {
        let (i, s) = self.locate(t)?;
        let q = match &self.rotation {
            RotationCurve::Bezier(c) => {
                let [c0, c1, c2] = c[i].c;
                bezier::rotation_value(&[c0, c1, c2, self.keys[i + 1].rotation], s)
            }
            RotationCurve::Rounded(c) => c.value(i, s),
            RotationCurve::Cubic(c) => c[i].value_reference(s),
            RotationCurve::Screw(c) => return Ok(bezier::screw_value(&c[i], s)),
        };
        Ok(Isometry3::from_parts(Translation3::from(self.translation_on_segment(i, s, &q)), q))
    }

    /// Parameters from the first knot to the last at a constant increment `step` (the last knot
    /// included when it falls on the grid to within a millionth of a step). Empty for a
    /// non-positive or non-finite step.
    pub fn uniform_parameters(&self, step: f64) -> Vec<f64> {
        let (start, end) = self.range();
        if !(step.is_finite() && step > 0.0) {
            return Vec::new();
        }
        /// Grid points within this fraction of a step past the end still count (rounding).
        const GRID_SLACK: f64 = 1e-6;
        let count = ((end - start) / step + GRID_SLACK).floor() as usize;
        (0..=count).map(|k| (start + k as f64 * step).min(end)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arc_length::ARC_FRACTION_ACCURACY;

    fn keys() -> (Vec<f64>, Vec<Isometry3<f64>>) {
        let times = vec![0.0, 0.3, 0.5, 1.2, 1.5, 2.3];
        let poses = times
            .iter()
            .map(|&t: &f64| {
                let r = Vector3::new(0.9 * (1.3 * t).sin(), 0.4 * (0.7 * t + 0.3).cos(), 0.25 * t);
                Isometry3::from_parts(Translation3::new(30.0 * t, t * t, 0.0), UnitQuaternion::from_scaled_axis(r))
            })
            .collect();
        (times, poses)
    }

    /// The cumulative integral of `speed` over `[0, 1]` by composite Simpson with `panels` panels:
    /// entry `k` is the integral up to `k / panels`.
    fn simpson_cumulative(speed: impl Fn(f64) -> f64, panels: usize) -> Vec<f64> {
        let h = 1.0 / panels as f64;
        let mut cumulative = vec![0.0; panels + 1];
        for k in 0..panels {
            let a = k as f64 * h;
            cumulative[k + 1] = cumulative[k] + h / 6.0 * (speed(a) + 4.0 * speed(a + 0.5 * h) + speed(a + h));
        }
        cumulative
    }

    /// Eq. 6 on segments whose rotation reverses inside them (|ω| has a kink where ω passes
    /// through zero): the fraction still agrees with a fine Simpson integration (200 000 panels
    /// per segment) to the promised accuracy (measured: ≤ 2.7e-12 here and on 40 random reversing
    /// key sets; the review's 2.15e-9 case was not reproduced).
    #[test]
    fn eq6_holds_its_accuracy_where_the_rotation_reverses() {
        let times = [0.0, 0.7, 1.0, 2.1, 2.4, 3.6];
        let angles = [0.0, 0.5, 0.05, 0.6, -0.3, 0.4];
        let poses: Vec<_> = angles
            .iter()
            .zip(&times)
            .map(|(&a, &t)| {
                let axis = Vector3::new(1.0, 0.2 * t, 0.05).normalize();
                Isometry3::from_parts(Translation3::new(t, 0.0, 0.0), UnitQuaternion::from_scaled_axis(axis * a))
            })
            .collect();
        let mut worst: f64 = 0.0;
        for rotation in [RotationMode::Shoemake, RotationMode::TimeAware, RotationMode::C2] {
            let s =
                KinematicSpline::new(&times, &poses, &SplineOptions { rotation, ..SplineOptions::paper() }).unwrap();
            for i in 0..s.segments() {
                let panels = 200_000;
                let h = 1.0 / panels as f64;
                let cumulative = simpson_cumulative(|x| s.rotation_jet(i, x).1.norm(), panels);
                let total = cumulative[panels];
                for k in (0..=panels).step_by(50) {
                    worst = worst.max((s.retime(i, k as f64 * h).0 - cumulative[k] / total).abs());
                }
            }
        }
        assert!(worst < ARC_FRACTION_ACCURACY, "worst fraction error {worst:e}");
    }

    /// Eq. 6: the tabulated arc-length fraction agrees with a fine composite Simpson integration
    /// of |ω| (20 000 panels per segment) to the promised accuracy, and with the paper's own
    /// constant-increment sum Σθₙ/S to the latter's discretisation error.
    #[test]
    fn eq6_matches_fine_integration() {
        let (times, poses) = keys();
        for rotation in [RotationMode::Shoemake, RotationMode::TimeAware, RotationMode::C2] {
            let s =
                KinematicSpline::new(&times, &poses, &SplineOptions { rotation, ..SplineOptions::paper() }).unwrap();
            let r = s.retiming.as_ref().unwrap();
            for i in 0..s.segments() {
                let panels = 20_000;
                let h = 1.0 / panels as f64;
                let cumulative = simpson_cumulative(|x| s.rotation_jet(i, x).1.norm(), panels);
                let total = cumulative[panels];
                assert!((r.tables.total(i) - total).abs() < 1e-11 * total.max(1.0));
                let mut worst: f64 = 0.0;
                for k in (0..=panels).step_by(100) {
                    let (u, _) = s.retime(i, k as f64 * h);
                    let e = (u - cumulative[k] / total).abs();
                    worst = worst.max(e);
                }
                assert!(worst < ARC_FRACTION_ACCURACY, "{rotation:?} segment {i}: {worst}");
                // The paper's discrete form: sample at a constant increment, sum the angles.
                let m = 2000;
                let q: Vec<_> = (0..=m).map(|k| s.pose_on_segment(i, k as f64 / m as f64).rotation).collect();
                let mut sum = 0.0;
                for k in 1..=m {
                    sum += angle_between(&q[k - 1], &q[k]);
                    if k % 200 == 0 {
                        let (u, _) = s.retime(i, k as f64 / m as f64);
                        assert!((u - sum / total).abs() < 1e-5, "discrete Eq. 6 at {k}");
                    }
                }
            }
        }
    }

    #[test]
    fn eq6_falls_back_to_the_plain_parameter_without_rotation() {
        let times = [0.0, 1.0, 2.0];
        let poses = [0.0, 1.0, 3.0].map(|x| Isometry3::translation(x, 0.0, 0.0));
        let s = KinematicSpline::new(&times, &poses, &SplineOptions::paper()).unwrap();
        assert_eq!(s.retime(0, 0.37), (0.37, 1.0));
        let p = s.pose(0.5).unwrap();
        assert!(p.translation.vector.iter().all(|c| c.is_finite()));
    }

    /// The AVX2 build of the batch evaluation and the portable one give the same bits.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn vector_and_portable_batches_agree_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            println!("skipped: this processor has no AVX2");
            return;
        }
        let (times, poses) = keys();
        let ts: Vec<f64> = (0..=1000).map(|k| 2.3 * k as f64 / 1000.0).collect();
        for o in [SplineOptions::paper(), SplineOptions::time_aware(), SplineOptions::c2(), SplineOptions::screw()] {
            let s = KinematicSpline::new(&times, &poses, &o).unwrap();
            let mut a = vec![Isometry3::identity(); ts.len()];
            let mut b = a.clone();
            // SAFETY: AVX2 is present (checked above).
            unsafe { s.emit_poses_avx2(&ts, |k, p| a[k] = p).unwrap() };
            s.emit_poses_portable(&ts, |k, p| b[k] = p).unwrap();
            assert_eq!(a, b, "{o:?}");
        }
    }

    #[test]
    fn uniform_parameters_cover_the_range() {
        let (times, poses) = keys();
        let s = KinematicSpline::new(&times, &poses, &SplineOptions::default()).unwrap();
        let g = s.uniform_parameters(0.1);
        assert_eq!(g.len(), 24);
        assert_eq!(g[0], 0.0);
        assert!((g[23] - 2.3).abs() < 1e-12);
        assert!(s.uniform_parameters(0.0).is_empty());
    }
}
