//! Evaluation at one parameter: the segment and segment parameter of a query, the pose, the
//! pose with its first derivatives (a [`Sample`]) and the second derivatives where the mode
//! has them, and the pose of `L` parameters of one segment lane by lane (for the batches).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::rotation::RotationCurve;
use super::translation::TranslationCurve;
use super::{Acceleration, KinematicSpline, Sample};
use crate::bezier::{self, Jet};
use crate::kernels::Vecs;
use crate::options::OutOfRange;
use crate::Error;

impl KinematicSpline {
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

    /// Angular acceleration (global frame) and the body origin's linear acceleration at `t`, in
    /// every mode (re-timed or not), per parameter unit squared. Within a segment it is the exact
    /// second derivative; at a knot it is the one-sided value of the segment the knot starts
    /// (the C¹ modes' accelerations jump at knots: [`crate::continuity`] reports by how much;
    /// the C² modes' do not). Always `Some`: the `Option` is kept for compatibility.
    pub fn acceleration(&self, t: f64) -> Result<Option<Acceleration>, Error> {
        let (i, s) = self.locate(t)?;
        Ok(self.acceleration_on_segment(i, s))
    }

    /// [`KinematicSpline::acceleration`] on segment `i` at `s ∈ [0, 1]` (one-sided at knots).
    pub fn acceleration_on_segment(&self, i: usize, s: f64) -> Option<Acceleration> {
        let dt = self.knots[i + 1] - self.knots[i];
        let per_time = |x: Vector3<f64>| x / (dt * dt);
        if let RotationCurve::Screw(c) = &self.rotation {
            let j = bezier::screw_jet2(&c[i], s);
            let linear = Some(per_time(j.a));
            return Some(Acceleration { angular: per_time(j.rotation.q * j.rotation.wd), linear });
        }
        let (q, w, wd) = match &self.rotation {
            RotationCurve::Cubic(c) => {
                let j = c[i].jet(s);
                (j.q, j.w, j.wd)
            }
            RotationCurve::Bezier(c) => {
                let j = c[i].rotation_jet2(s);
                (j.q, j.w, j.wd)
            }
            RotationCurve::Rounded(c) => c.jet2(i, s),
            RotationCurve::Screw(_) => unreachable!("evaluated above"),
        };
        // Space-frame rates per unit s: ω = R w, and ω̇ = R ẇ (since d(R w)/ds = R (w × w) + R ẇ).
        let (omega, alpha) = (q * w, q * wd);
        // The body origin's curve D(u(s)) at the re-timed parameter (u = s without re-timing):
        // d²/ds² = D''(u) u'² + D'(u) u''; the helical curve differentiates its reconstruction
        // from the rotation in the same way (HelicalCurve::acceleration).
        let linear = match &self.translation {
            TranslationCurve::Direct(curve) => {
                let (u, du, ddu) = self.retime2(i, s);
                let (_, xu, xuu) = curve.eval(i, u);
                xuu * (du * du) + xu * ddu
            }
            TranslationCurve::Helical(curve) => curve.acceleration(&q, (&omega, &alpha), i, s, self.retime2(i, s)),
            TranslationCurve::ScrewPath(c) => {
                let (u, du, ddu) = self.retime2(i, s);
                let (_, xu) = TranslationCurve::screw_path_jet(c, i, u);
                bezier::screw_jet2(&c[i], u).a * (du * du) + xu * ddu
            }
            TranslationCurve::RoundedScrew(c) => {
                let (u, du, ddu) = self.retime2(i, s);
                let (_, xu, xuu) = c.jet2(i, u);
                xuu * (du * du) + xu * ddu
            }
            TranslationCurve::Screw => unreachable!("the screw rotation carries it"),
        };
        Some(Acceleration { angular: per_time(alpha), linear: Some(per_time(linear)) })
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
                    TranslationCurve::ScrewPath(c) => {
                        let (x, xu) = TranslationCurve::screw_path_jet(c, i, u);
                        (x, xu * du)
                    }
                    TranslationCurve::RoundedScrew(c) => {
                        let (x, xu, _) = c.jet2(i, u);
                        (x, xu * du)
                    }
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

    /// Maps a query to (segment, segment parameter s ∈ [0, 1]).
    pub(super) fn locate(&self, t: f64) -> Result<(usize, f64), Error> {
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
    pub(super) fn segment_parameter(&self, i: usize, t: f64) -> f64 {
        ((t - self.knots[i]) / (self.knots[i + 1] - self.knots[i])).clamp(0.0, 1.0)
    }

    /// Orientation and body angular velocity per unit `s` on segment `i`.
    pub(super) fn rotation_jet(&self, i: usize, s: f64) -> (UnitQuaternion<f64>, Vector3<f64>) {
        match &self.rotation {
            RotationCurve::Bezier(c) => c[i].rotation_jet(s),
            RotationCurve::Cubic(c) => {
                let j = c[i].jet(s);
                (j.q, j.w)
            }
            RotationCurve::Rounded(c) => c.jet(i, s),
            RotationCurve::Screw(c) => {
                let j = bezier::jet(&c[i], s, false);
                (j.q, j.w)
            }
        }
    }

    /// The pose at segment `i`, parameter `s` (value only).
    #[inline(always)]
    pub(super) fn pose_on_segment(&self, i: usize, s: f64) -> Isometry3<f64> {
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
            TranslationCurve::ScrewPath(c) => bezier::screw_value(&c[i], u).translation.vector,
            TranslationCurve::RoundedScrew(c) => c.value(i, u),
            TranslationCurve::Screw => unreachable!(),
        }
    }

    /// The poses at `L` parameters of segment `i` into `out`, lane by lane: the rotation
    /// ([`bezier::BezierSegment::value_lanes`], [`CubicSegment::value_lanes`]), the re-timing,
    /// the translation curve and the helical reconstruction each written for `L` lanes with the
    /// arithmetic of one, so a batch gives the bits of single evaluations.
    #[inline(always)]
    pub(super) fn poses_on_segment<const L: usize>(&self, i: usize, s: &[f64; L], out: &mut [Isometry3<f64>]) {
        let q = match &self.rotation {
            RotationCurve::Bezier(c) => c[i].value_lanes(s),
            RotationCurve::Cubic(c) => c[i].value_lanes(s),
            RotationCurve::Rounded(c) => c.value_lanes(i, s),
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
            TranslationCurve::ScrewPath(c) => {
                let mut d = Vecs { x: [0.0; L], y: [0.0; L], z: [0.0; L] };
                for (l, &ul) in u.iter().enumerate() {
                    let p = bezier::screw_value(&c[i], ul).translation.vector;
                    (d.x[l], d.y[l], d.z[l]) = (p.x, p.y, p.z);
                }
                d
            }
            TranslationCurve::RoundedScrew(c) => {
                let mut d = Vecs { x: [0.0; L], y: [0.0; L], z: [0.0; L] };
                for (l, &ul) in u.iter().enumerate() {
                    let p = c.value(i, ul);
                    (d.x[l], d.y[l], d.z[l]) = (p.x, p.y, p.z);
                }
                d
            }
            TranslationCurve::Screw => unreachable!(),
        };
        for (l, o) in out.iter_mut().enumerate().take(L) {
            *o = Isometry3::from_parts(Translation3::from(d.lane(l)), q.lane(l));
        }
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
            RotationCurve::Cubic(c) => c[i].value_reference(s),
            RotationCurve::Rounded(c) => c.value(i, s),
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
