//! The helical axis of motion (HAM, also finite helical axis or screw axis) of a rigid motion
//! `x' = R x + d`: rotation `φ` about the axis direction `n`, translation `t_ham` along it, and a
//! point `Q_L` on it (Coburn & Crisco, Eq. 2 and "C¹-continuous piecewise Cartesian spline").
//!
//! Closed forms (Spoor & Veldpaus 1980, "Rigid body motion calculated from spatial co-ordinates
//! of markers", *J Biomech* 13:391–393):
//!
//! ```text
//! q = [cos(φ/2), n sin(φ/2)]        t_ham = n · d
//! point nearest the origin:  s₀ = ½[d − (n·d) n] + ½ cot(φ/2) (n × d)
//! point nearest P:           s_P = s₀ + ((P − s₀)·n) n
//! inverse:                   R = R(n, φ),  d = (I − R) Q_L + t_ham n
//! ```
//!
//! **Conditioning.** The axis location's sensitivity to pose errors grows like `cot(φ/2)/2 ≈ 1/φ`
//! (Woltring et al. 1985, *J Biomech* 18:379–389). A key whose rotation from the reference is
//! below [`AXIS_MIN_ANGLE`] (or the caller's threshold) has no trusted axis location: its `Q_L`
//! is interpolated from the neighbouring well-conditioned keys, and the small part of its
//! translation that this `Q_L` no longer explains is kept as a residual, so that the pose is
//! still reproduced exactly (see [`helical_series`]).
//!
//! **Sign.** `(n, φ)` and `(−n, −φ)` are the same motion. A motion that passes through the
//! reference would flip `n` if `φ` were kept positive; [`helical_series`] keeps `n` continuous
//! from key to key and lets `φ` (and `t_ham`) change sign instead.

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::parallel::map_indices;
use crate::slerp::same_hemisphere;
use crate::Error;

/// Default threshold below which a key's axis location is treated as ill-conditioned: 1°, the
/// value used by Ancillao's `calcFHA` (finite helical axis) code and in the notes §1.6; at 1° a
/// pose error of 1 mm already moves the axis by ~57 mm.
pub const AXIS_MIN_ANGLE: f64 = std::f64::consts::PI / 180.0;

/// Below this rotation (rad) a motion's axis *direction* is rounding noise: the quaternion's
/// vector part is then within a few hundred units of f64 rounding of zero. Such a key (the
/// reference itself, typically) borrows the direction of its nearest key with a rotation.
pub const AXIS_DIRECTION_MIN_ANGLE: f64 = 1e-12;

/// `T_pose · T_ref⁻¹`: the motion `x' = R x + d` (global coordinates) that carries the
/// reference pose onto `pose`, the motion whose helical axis the paper reports.
pub fn relative_motion(pose: &Isometry3<f64>, reference: &Isometry3<f64>) -> Isometry3<f64> {
    let q = pose.rotation * reference.rotation.inverse();
    let d = pose.translation.vector - q * reference.translation.vector;
    Isometry3::from_parts(Translation3::from(d), q)
}

/// The helical axis of one rigid motion.
#[doc(alias = "HAM")]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HelicalAxis {
    /// Rotation angle `φ` about `direction` (rad, signed).
    pub angle: f64,
    /// Axis direction `n`.
    pub direction: Unit<Vector3<f64>>,
    /// Translation along the axis, `t_ham = n · d`.
    pub translation: f64,
    /// A point `Q_L` on the axis.
    pub location: Vector3<f64>,
}

impl HelicalAxis {
    /// The helical axis of the motion `x' = R x + d`, with `φ ∈ [0, 2π)` taken from the given
    /// quaternion's sign (`[w, v]` with `w < 0` gives `φ > π`) and `Q_L` the point nearest the
    /// origin. For a pure translation (`φ = 0`) the direction is `d/|d|` and `Q_L` is the
    /// origin; for the identity, the direction is `x` and everything else zero.
    pub fn of_motion(m: &Isometry3<f64>) -> Self {
        let q = m.rotation;
        let d = m.translation.vector;
        let v = q.imag();
        let s = v.norm();
        if s == 0.0 {
            let dn = d.norm();
            let direction = if dn > 0.0 { Unit::new_unchecked(d / dn) } else { Vector3::x_axis() };
            return HelicalAxis { angle: 0.0, direction, translation: dn, location: Vector3::zeros() };
        }
        let n = Unit::new_unchecked(v / s);
        let angle = 2.0 * s.atan2(q.w);
        let mut axis = HelicalAxis { angle, direction: n, translation: n.dot(&d), location: Vector3::zeros() };
        axis.location = axis.point_nearest_origin(&d);
        axis
    }

    /// `s₀ = ½[d − (n·d)n] + ½ cot(φ/2)(n × d)`, the point of the axis nearest the origin
    /// (Spoor & Veldpaus 1980), for the motion's translation `d`.
    fn point_nearest_origin(&self, d: &Vector3<f64>) -> Vector3<f64> {
        let n = self.direction.into_inner();
        let half = 0.5 * self.angle;
        let cot = half.cos() / half.sin();
        (d - n * n.dot(d)) * 0.5 + n.cross(d) * (0.5 * cot)
    }

    /// The helical axis of `pose` relative to `reference` ([`relative_motion`]), with
    /// `φ ∈ (−π, π]` whatever the quaternions' signs: the form to compare two poses' axes in.
    pub fn between(pose: &Isometry3<f64>, reference: &Isometry3<f64>) -> Self {
        let a = Self::of_motion(&relative_motion(pose, reference));
        if a.angle > std::f64::consts::PI {
            HelicalAxis { angle: a.angle - std::f64::consts::TAU, ..a }
        } else {
            a
        }
    }

    /// The same axis with `Q_L` moved along it to the point nearest `p` (the paper's rule for
    /// `Q_Ln`, with `p = Q_L1`).
    pub fn with_location_nearest(&self, p: &Vector3<f64>) -> Self {
        let n = self.direction.into_inner();
        let location = self.location + n * (p - self.location).dot(&n);
        HelicalAxis { location, ..*self }
    }

    /// The angular distance of the motion's rotation from the identity, `min(|φ|, 2π − |φ|)`
    /// (rad, in `[0, π]`): `φ` itself may lie anywhere in `(−2π, 2π)` by the sign conventions.
    pub fn angular_distance(&self) -> f64 {
        let a = self.angle.abs() % std::f64::consts::TAU;
        a.min(std::f64::consts::TAU - a)
    }

    /// The same motion described by `(−n, −φ, −t_ham)`.
    pub fn flipped(&self) -> Self {
        HelicalAxis {
            angle: -self.angle,
            direction: -self.direction,
            translation: -self.translation,
            location: self.location,
        }
    }

    /// The rotation `[cos(φ/2), n sin(φ/2)]`.
    pub fn rotation(&self) -> UnitQuaternion<f64> {
        let half = 0.5 * self.angle;
        let v = self.direction.into_inner() * half.sin();
        UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(half.cos(), v.x, v.y, v.z))
    }

    /// The motion: `R = R(n, φ)`, `d = (I − R) Q_L + t_ham n`.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let q = self.rotation();
        let r: Matrix3<f64> = q.to_rotation_matrix().into_inner();
        let d = (Matrix3::identity() - r) * self.location + self.direction.into_inner() * self.translation;
        Isometry3::from_parts(Translation3::from(d), q)
    }
}

/// The pose the helical axes are measured from.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum HamReference {
    /// The first key (the paper's choice).
    #[default]
    FirstKey,
    /// The key with this index.
    Key(usize),
    /// The identity: the poses are already relative motions (e.g. CT scans registered to a
    /// neutral scan).
    Identity,
    /// A pose given by the caller.
    Pose(Isometry3<f64>),
    /// Both end keys: the helical translation is the mean of the one relative to the first key
    /// and the one relative to the last. Independent of the keys' order (reversed keys give the
    /// same curve reversed; the first key alone becomes the last), while each reference stays at
    /// an end of the motion, where the paper's puts it: a reference in the middle (e.g. the mean
    /// pose) makes the middle keys' axis locations ill-conditioned, where the curve has to be
    /// most accurate. The helical axes themselves (`helical_axes`, `kinspline ham`, the viewer)
    /// are measured from the first key.
    Ends,
}

impl HamReference {
    /// The reference poses of the helical translation for the keys `poses`, each with the end
    /// its series of axes is anchored at ([`series_axes_anchored`]): one at the start, or for
    /// [`HamReference::Ends`] the first key anchored at the start and the last at the end, so
    /// that reversed keys swap the two.
    pub(crate) fn poses_among(&self, poses: &[Isometry3<f64>]) -> Result<Vec<(Isometry3<f64>, Anchor)>, Error> {
        match self {
            HamReference::Ends if poses.len() > 1 => {
                Ok(vec![(poses[0], Anchor::Start), (poses[poses.len() - 1], Anchor::End)])
            }
            _ => Ok(vec![(self.pose_among(poses)?, Anchor::Start)]),
        }
    }

    /// The reference pose of the helical axes for the keys `poses` (the first key for
    /// [`HamReference::Ends`]).
    pub fn pose_among(&self, poses: &[Isometry3<f64>]) -> Result<Isometry3<f64>, Error> {
        match self {
            HamReference::FirstKey => poses.first().copied().ok_or(Error::TooFewKeys { found: 0 }),
            HamReference::Key(k) => {
                poses.get(*k).copied().ok_or(Error::ReferenceOutOfRange { index: *k, keys: poses.len() })
            }
            HamReference::Identity => Ok(Isometry3::identity()),
            HamReference::Pose(p) => Ok(*p),
            HamReference::Ends => poses.first().copied().ok_or(Error::TooFewKeys { found: 0 }),
        }
    }
}

/// The helical axes of `poses` relative to `reference`, by the paper's rule (see
/// [`helical_series`]); the function behind the `kinspline ham` command.
pub fn helical_axes(
    times: &[f64],
    poses: &[Isometry3<f64>],
    reference: &HamReference,
    min_angle: f64,
) -> Result<Vec<KeyAxis>, Error> {
    if times.len() != poses.len() {
        return Err(Error::LengthMismatch { times: times.len(), poses: poses.len() });
    }
    let r = reference.pose_among(poses)?;
    let motions: Vec<_> = poses.iter().map(|p| relative_motion(p, &r)).collect();
    Ok(helical_series(&motions, times, min_angle))
}

/// The helical axis of one key of a series, relative to the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeyAxis {
    /// The axis, with the series' sign convention and `Q_L` rule applied.
    pub axis: HelicalAxis,
    /// Whether `|φ|` reached the conditioning threshold (the axis location is trusted).
    pub well_conditioned: bool,
    /// The part of the motion's translation `d` not explained by `(I − R) Q_L + t_ham n`:
    /// zero for well-conditioned keys, small (of the order of `φ · |ΔQ_L|`) for the others.
    pub residual: Vector3<f64>,
}

/// The helical axes of a series of motions `x' = Rₙ x + dₙ` (each already relative to the
/// reference) at parameters `times`, by the paper's rule and the conditioning rule above:
///
/// 1. `n` is kept continuous: each key's `(n, φ, t_ham)` is flipped when `n` would point away
///    from the previous key's `n` (signed `φ`).
/// 2. `Q_L1` is the point nearest the origin of the first key with `|φ| ≥ min_angle`; every
///    other well-conditioned key's `Q_Ln` is the point of its axis nearest `Q_L1`.
/// 3. A key whose angular distance from the reference, `min(|φ|, 2π − |φ|)`, is below
///    `min_angle` takes `Q_L` interpolated linearly in the parameter between
///    the nearest well-conditioned keys (held constant beyond them; the origin when there are
///    none), and the translation left unexplained is returned as its residual.
pub fn helical_series(motions: &[Isometry3<f64>], times: &[f64], min_angle: f64) -> Vec<KeyAxis> {
    let mut motions = motions.to_vec();
    let (axes, good) = series_axes(&mut motions, times, min_angle);
    map_indices(axes.len(), |i| KeyAxis {
        axis: axes[i],
        well_conditioned: good[i],
        residual: residual(&axes[i], good[i], &motions[i]),
    })
}

/// The part of the motion's translation that the axis leaves unexplained: zero for a
/// well-conditioned key, `d − (I − R) Q_L − t_ham n` otherwise (rule 3 of [`helical_series`]).
#[inline]
pub(crate) fn residual(axis: &HelicalAxis, well_conditioned: bool, motion: &Isometry3<f64>) -> Vector3<f64> {
    if well_conditioned {
        return Vector3::zeros();
    }
    let r = axis.rotation().to_rotation_matrix().into_inner();
    let explained = (Matrix3::identity() - r) * axis.location + axis.direction.into_inner() * axis.translation;
    motion.translation.vector - explained
}

/// Which end of the keys a series of axes starts from: the quaternion signs, the directions'
/// sign continuity and the paper's `Q_L1` are taken at the first well-defined key from that end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Anchor {
    /// From the first key (the paper's).
    Start,
    /// From the last key: the series of the reversed keys, reversed back.
    End,
}

/// [`series_axes`] anchored at either end: from the end, the axes of the reversed motions
/// (parameters negated, which the linear interpolation of rule 3 does not see), reversed back.
pub(crate) fn series_axes_anchored(
    motions: &mut [Isometry3<f64>],
    times: &[f64],
    min_angle: f64,
    anchor: Anchor,
) -> (Vec<HelicalAxis>, Vec<bool>) {
    if anchor == Anchor::Start {
        return series_axes(motions, times, min_angle);
    }
    motions.reverse();
    let reversed: Vec<f64> = times.iter().rev().map(|t| -t).collect();
    let (mut axes, mut good) = series_axes(motions, &reversed, min_angle);
    motions.reverse();
    axes.reverse();
    good.reverse();
    (axes, good)
}

/// The axes of [`helical_series`] and whether each is well conditioned, without the residuals
/// (see [`residual`]). The motions' quaternions are given their series signs in place (the
/// translations are not touched), so a large series is not copied.
pub(crate) fn series_axes(
    motions: &mut [Isometry3<f64>],
    times: &[f64],
    min_angle: f64,
) -> (Vec<HelicalAxis>, Vec<bool>) {
    series_signs(motions);
    let motions = &*motions;
    let mut axes: Vec<HelicalAxis> = map_indices(motions.len(), |i| HelicalAxis::of_motion(&motions[i]));
    continuous_directions(&mut axes, motions);
    // By angular distance to the reference: a key at 359.5° is 0.5° from it.
    let good: Vec<bool> = axes.iter().map(|a| a.angular_distance() >= min_angle).collect();
    paper_locations(&mut axes, &good);
    interpolated_locations(&mut axes, &good, times);
    (axes, good)
}

/// Whether a motion's axis direction is defined (it rotates by more than rounding noise).
fn defined(m: &Isometry3<f64>) -> bool {
    2.0 * m.rotation.imag().norm() > AXIS_DIRECTION_MIN_ANGLE
}

/// Quaternion sign: the one that puts the first key with a rotation at φ ∈ [0, π]; the others
/// follow by hemisphere continuity, so φ stays continuous.
fn series_signs(motions: &mut [Isometry3<f64>]) {
    for i in 1..motions.len() {
        let prev = motions[i - 1].rotation;
        motions[i].rotation = same_hemisphere(&motions[i].rotation, &prev);
    }
    if let Some(first) = motions.iter().find(|m| defined(m)) {
        if first.rotation.w < 0.0 {
            motions.iter_mut().for_each(|m| m.rotation = UnitQuaternion::new_unchecked(-m.rotation.into_inner()));
        }
    }
}

/// Rule (1) of [`helical_series`], sign continuity of `n`, starting from the first key with a
/// defined axis; keys without a rotation borrow the nearest defined key's direction.
fn continuous_directions(axes: &mut [HelicalAxis], motions: &[Isometry3<f64>]) {
    let Some(first) = motions.iter().position(defined) else {
        return;
    };
    let mut prev = axes[first].direction;
    for i in first + 1..axes.len() {
        if defined(&motions[i]) {
            if axes[i].direction.dot(&prev) < 0.0 {
                axes[i] = axes[i].flipped();
            }
            prev = axes[i].direction;
        }
    }
    // (No key before `first` has a defined direction.) Keys without a rotation borrow the
    // nearest defined key's direction (their rotation is the identity, so the direction only
    // carries t_ham = n·d).
    for i in 0..axes.len() {
        if !defined(&motions[i]) {
            let j = nearest(|k| defined(&motions[k]), axes.len(), i).unwrap_or(first);
            let n = axes[j].direction;
            let d = motions[i].translation.vector;
            axes[i] = HelicalAxis { angle: 0.0, direction: n, translation: n.dot(&d), location: Vector3::zeros() };
        }
    }
}

/// Rule (2) of [`helical_series`], the paper's `Q_L` rule: every well-conditioned key's
/// location is the point of its axis nearest the first well-conditioned key's `Q_L1`.
fn paper_locations(axes: &mut [HelicalAxis], good: &[bool]) {
    if let Some(first) = good.iter().position(|&g| g) {
        let ql1 = axes[first].location;
        for (a, &g) in axes.iter_mut().zip(good) {
            if g {
                *a = a.with_location_nearest(&ql1);
            }
        }
    }
}

/// Rule (3) of [`helical_series`]: ill-conditioned keys take `Q_L` interpolated between the
/// nearest well-conditioned keys (which this pass does not change), in one sweep with the
/// previous and the next of them at hand.
fn interpolated_locations(axes: &mut [HelicalAxis], good: &[bool], times: &[f64]) {
    // `after` is `None` until searched, `Some(None)` when no well-conditioned key follows.
    let (mut before, mut after) = (None, None::<Option<usize>>);
    for i in 0..axes.len() {
        if good[i] {
            before = Some(i);
            continue;
        }
        if after.map_or(true, |a| a.is_some_and(|a| a < i)) {
            after = Some((i + 1..axes.len()).find(|&k| good[k]));
        }
        axes[i].location = match (before, after.flatten()) {
            (Some(a), Some(b)) => {
                let w = (times[i] - times[a]) / (times[b] - times[a]);
                axes[a].location * (1.0 - w) + axes[b].location * w
            }
            (Some(a), None) => axes[a].location,
            (None, Some(b)) => axes[b].location,
            (None, None) => Vector3::zeros(),
        };
    }
}

/// The index nearest `i` (the lower one first at equal distance) of `0..len` where `flag` holds.
pub(crate) fn nearest(flag: impl Fn(usize) -> bool, len: usize, i: usize) -> Option<usize> {
    (1..len).find_map(|k| {
        if i >= k && flag(i - k) {
            Some(i - k)
        } else if i + k < len && flag(i + k) {
            Some(i + k)
        } else {
            None
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iso(r: [f64; 3], p: [f64; 3]) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), UnitQuaternion::from_scaled_axis(Vector3::from(r)))
    }

    /// `between` keeps `φ` in `(−π, π]`: a half turn (`w = 0` exactly) is `+π`, a turn past it
    /// comes back negative.
    #[test]
    fn a_half_turn_between_two_poses_is_plus_pi() {
        let half = Isometry3::from_parts(
            Translation3::new(1.0, 2.0, 0.0),
            UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(0.0, 0.0, 0.0, 1.0)),
        );
        assert_eq!(HelicalAxis::between(&half, &Isometry3::identity()).angle, std::f64::consts::PI);
        let past = HelicalAxis::between(&iso([0.0, 0.0, 3.5], [0.0; 3]), &Isometry3::identity());
        assert!((past.angle - (3.5 - std::f64::consts::TAU)).abs() < 1e-12, "{}", past.angle);
    }

    /// The two ends are two references only when there are two ends: one key is its own single
    /// reference, anchored at the start.
    #[test]
    fn both_ends_of_one_key_are_one_reference() {
        let k = iso([0.1, 0.2, 0.3], [1.0, 2.0, 3.0]);
        let one = HamReference::Ends.poses_among(&[k]).unwrap();
        assert_eq!(one.len(), 1);
        assert_eq!(one[0].1, Anchor::Start);
        let two = HamReference::Ends.poses_among(&[k, iso([0.0; 3], [0.0; 3])]).unwrap();
        assert_eq!(two.iter().map(|r| r.1).collect::<Vec<_>>(), [Anchor::Start, Anchor::End]);
    }

    /// `helical_axes` (`kinspline ham`): screw motions of a base pose about a fixed axis (`z`
    /// through `c`) report their angle, slide and axis for every key; the reference key and a
    /// key that only slides along the axis (the reference's orientation exactly) have no axis
    /// direction of their own and borrow the nearest key's, with `t_ham = n·d`; times and poses
    /// of different lengths are an error.
    #[test]
    fn helical_axes_report_every_key_from_the_reference() {
        let base = iso([0.4, -0.2, 0.9], [10.0, -5.0, 2.0]);
        let c = Vector3::new(1.0, 2.0, 0.0);
        let screw = |angle: f64, slide: f64| {
            let q = UnitQuaternion::from_scaled_axis(Vector3::z() * angle);
            Isometry3::from_parts(Translation3::from(c - q * c + Vector3::z() * slide), q)
        };
        let steps = [(0.0, 0.0), (0.3, 1.0), (0.7, 2.5), (0.0, 5.0), (-0.4, 3.0)];
        let poses: Vec<Isometry3<f64>> = steps.iter().map(|&(a, h)| screw(a, h) * base).collect();
        let times = [0.0, 1.0, 2.0, 3.0, 4.0];
        let axes = helical_axes(&times, &poses, &HamReference::FirstKey, AXIS_MIN_ANGLE).unwrap();
        assert_eq!(axes.len(), poses.len());
        // Rounding of composing and dividing the poses, at these magnitudes.
        const CLOSE: f64 = 1e-9;
        for (k, (&(angle, slide), a)) in steps.iter().zip(&axes).enumerate() {
            let a = a.axis;
            assert!((a.direction.into_inner() - Vector3::z()).norm() < CLOSE, "key {k}: {}", a.direction.into_inner());
            assert!((a.angle - angle).abs() < CLOSE && (a.translation - slide).abs() < CLOSE, "key {k}: {a:?}");
            if angle != 0.0 {
                assert!((a.location.xy() - c.xy()).norm() < CLOSE, "key {k}: {}", a.location);
            }
        }
        assert!(matches!(
            helical_axes(&times[..4], &poses, &HamReference::FirstKey, AXIS_MIN_ANGLE),
            Err(Error::LengthMismatch { times: 4, poses: 5 })
        ));
    }

    #[test]
    fn ill_conditioned_runs_take_the_location_between_their_own_neighbours() {
        // Rotations about z through points that move with the key; keys 1, 4 and 5 are below
        // the threshold, in two runs separated by well-conditioned keys.
        let angles = [0.5, 0.001, 0.6, 0.7, 0.002, 0.003, 0.8];
        let times = [0.0, 1.0, 2.0, 4.0, 5.0, 6.5, 8.0f64];
        let motions: Vec<Isometry3<f64>> = angles
            .iter()
            .zip(&times)
            .map(|(&a, &t)| {
                let q = UnitQuaternion::from_scaled_axis(Vector3::z() * a);
                // Not linear in the parameter: any stale neighbour would show.
                let c = Vector3::new(1.0 + t * t, 2.0 - 0.5 * t, 0.3 * t.sin());
                Isometry3::from_parts(Translation3::from(c - q * c), q)
            })
            .collect();
        let s = helical_series(&motions, &times, 0.01);
        // Rounding of one linear interpolation of coordinates up to ~65.
        const SAME_LOCATION: f64 = 1e-12;
        let good: Vec<bool> = s.iter().map(|k| k.well_conditioned).collect();
        assert_eq!(good, [true, false, true, true, false, false, true]);
        for (i, a, b) in [(1, 0, 2), (4, 3, 6), (5, 3, 6)] {
            let w = (times[i] - times[a]) / (times[b] - times[a]);
            let want = s[a].axis.location * (1.0 - w) + s[b].axis.location * w;
            assert!((s[i].axis.location - want).norm() < SAME_LOCATION, "key {i}: {} vs {want}", s[i].axis.location);
        }
    }

    #[test]
    fn the_identity_and_a_pure_translation_have_the_documented_axes() {
        let id = HelicalAxis::of_motion(&Isometry3::identity());
        assert_eq!(
            id,
            HelicalAxis { angle: 0.0, direction: Vector3::x_axis(), translation: 0.0, location: Vector3::zeros() }
        );
        let t = HelicalAxis::of_motion(&iso([0.0; 3], [0.0, 3.0, -4.0]));
        assert_eq!((t.angle, t.translation, t.location), (0.0, 5.0, Vector3::zeros()));
        assert!((t.direction.into_inner() - Vector3::new(0.0, 0.6, -0.8)).norm() < 1e-15);
    }

    #[test]
    fn between_gives_the_angle_in_minus_pi_to_pi_whatever_the_sign() {
        let reference = iso([0.1, 0.2, -0.3], [1.0, 0.0, 2.0]);
        for r in [[0.3, 0.0, 0.0], [0.0, -2.0, 0.5], [0.0, 0.0, 3.1]] {
            let m = iso(r, [1.0, 2.0, 3.0]);
            let negated = Isometry3::from_parts(m.translation, UnitQuaternion::new_unchecked(-m.rotation.into_inner()));
            let angle = Vector3::from(r).norm();
            for pose in [m, negated] {
                let a = HelicalAxis::between(&(pose * reference), &reference);
                assert!(a.angle > -std::f64::consts::PI && a.angle <= std::f64::consts::PI, "{r:?}: {a:?}");
                assert!((a.angle.abs() - angle).abs() < 1e-12, "{r:?}: {a:?}");
                let back = a.to_isometry();
                assert!(crate::slerp::angle_between(&back.rotation, &m.rotation) < 1e-12, "{r:?}");
                assert!((back.translation.vector - m.translation.vector).norm() < 1e-12, "{r:?}");
            }
        }
    }

    #[test]
    fn nearest_is_the_closest_flagged_index_the_lower_first() {
        assert_eq!(nearest(|k| k == 5, 10, 2), Some(5));
        assert_eq!(nearest(|k| k % 3 == 0 && k > 0, 10, 8), Some(9));
        assert_eq!(nearest(|k| k == 2 || k == 6, 10, 4), Some(2), "equal distance: the lower");
        assert_eq!(nearest(|k| k != 4, 10, 4), Some(3));
        assert_eq!(nearest(|_| false, 5, 2), None);
        // Only indices of 0..len are looked at, whatever the flag says beyond.
        assert_eq!(nearest(|k| k == 0 || k >= 8, 8, 7), Some(0));
    }

    #[test]
    fn pure_screw_about_an_offset_axis() {
        // Rotation of 90° about z through (1, 0, 0), with 5 along z.
        let q = UnitQuaternion::from_scaled_axis(Vector3::z() * std::f64::consts::FRAC_PI_2);
        let c = Vector3::new(1.0, 0.0, 0.0);
        let d = c - q * c + Vector3::z() * 5.0;
        let h = HelicalAxis::of_motion(&Isometry3::from_parts(Translation3::from(d), q));
        assert!((h.angle - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((h.direction.into_inner() - Vector3::z()).norm() < 1e-15);
        assert!((h.translation - 5.0).abs() < 1e-14);
        assert!((h.location - c).norm() < 1e-14);
    }

    #[test]
    fn pose_ham_pose_round_trip() {
        for (r, p) in [
            ([0.3, -0.2, 0.5], [10.0, -3.0, 2.0]),
            ([0.0, 2.9, 0.1], [0.0, 0.0, 1.0]),
            ([1e-3, 0.0, 0.0], [1.0, 2.0, 3.0]),
        ] {
            let m = iso(r, p);
            let back = HelicalAxis::of_motion(&m).to_isometry();
            assert!((back.translation.vector - m.translation.vector).norm() < 1e-12, "{r:?}");
            assert!((back.rotation.coords - m.rotation.coords).norm() < 1e-15);
            let moved = HelicalAxis::of_motion(&m).with_location_nearest(&Vector3::new(5.0, 5.0, 5.0)).to_isometry();
            assert!((moved.translation.vector - m.translation.vector).norm() < 1e-12);
        }
    }

    #[test]
    fn a_location_moved_twice_is_the_foot_of_the_last_point() {
        // From a Q_L that is not the point nearest the origin (the first move takes it away from
        // there): the moved Q_L is the foot of the perpendicular from p, on the same axis, and
        // the motion is unchanged.
        let m = iso([0.3, -0.2, 0.5], [10.0, -3.0, 2.0]);
        let (p1, p2) = (Vector3::new(5.0, 5.0, 5.0), Vector3::new(-2.0, 1.0, 7.0));
        let a = HelicalAxis::of_motion(&m);
        let n = a.direction.into_inner();
        let twice = a.with_location_nearest(&p1).with_location_nearest(&p2);
        let once = a.with_location_nearest(&p2);
        assert!((twice.location - once.location).norm() < 1e-12, "{twice:?} {once:?}");
        assert!((p2 - twice.location).dot(&n).abs() < 1e-12);
        assert!((twice.location - a.location).cross(&n).norm() < 1e-12, "Q_L stays on the axis");
        assert!((twice.to_isometry().translation.vector - m.translation.vector).norm() < 1e-12);
    }

    #[test]
    fn the_quaternions_signs_do_not_change_the_series() {
        let motions: Vec<_> =
            [-0.5, -0.25, 0.1, 0.25, 0.5].iter().map(|&a| iso([a, 0.2 * a, 0.0], [a, 1.0 - a, 2.0 * a])).collect();
        let mut flipped = motions.clone();
        for i in [0, 3] {
            flipped[i].rotation = UnitQuaternion::new_unchecked(-flipped[i].rotation.into_inner());
        }
        let times = [0.0, 1.0, 2.0, 3.0, 4.0];
        let (a, b) =
            (helical_series(&motions, &times, AXIS_MIN_ANGLE), helical_series(&flipped, &times, AXIS_MIN_ANGLE));
        assert!((0.0..=std::f64::consts::PI).contains(&b[0].axis.angle), "{:?}", b[0]);
        for (x, y) in a.iter().zip(&b) {
            assert!((x.axis.angle - y.axis.angle).abs() < 1e-12, "{x:?} {y:?}");
            assert!((x.axis.direction.into_inner() - y.axis.direction.into_inner()).norm() < 1e-12, "{x:?} {y:?}");
            assert!((x.axis.translation - y.axis.translation).abs() < 1e-12, "{x:?} {y:?}");
        }
    }

    #[test]
    fn series_keeps_axis_continuous_through_the_reference() {
        // Flexion from −30° to +30° about x: n stays +x, φ changes sign, t_ham stays continuous.
        let motions: Vec<_> = [-0.5, -0.25, 0.0, 0.25, 0.5]
            .iter()
            .map(|&a| {
                let q = UnitQuaternion::from_scaled_axis(Vector3::x() * a);
                let c = Vector3::new(0.0, 10.0, 0.0);
                Isometry3::from_parts(Translation3::from(c - q * c + Vector3::x() * (2.0 * a)), q)
            })
            .collect();
        let times = [0.0, 1.0, 2.0, 3.0, 4.0];
        let s = helical_series(&motions, &times, AXIS_MIN_ANGLE);
        let n0 = s[0].axis.direction;
        for k in &s {
            assert!(k.axis.direction.dot(&n0) > 0.999);
        }
        assert!(s[0].axis.angle * s[4].axis.angle < 0.0, "φ changes sign through the reference");
        assert!((s[0].axis.translation + 1.0 * n0.x.signum()).abs() < 1e-12);
        // Q_L1 is the point nearest the origin of the first axis; the others nearest to it.
        for k in &s {
            assert!((k.axis.location - Vector3::new(0.0, 10.0, 0.0)).norm() < 1e-9, "{:?}", k.axis.location);
        }
        assert!(!s[2].well_conditioned);
        // Every key is reproduced exactly, the ill-conditioned one through its residual.
        for (k, m) in s.iter().zip(&motions) {
            let back = k.axis.to_isometry().translation.vector + k.residual;
            assert!((back - m.translation.vector).norm() < 1e-12);
        }
    }
}
