//! The re-timing of the translation curve by the rotation curve's arc length (Eq. 6 of Coburn &
//! Crisco, or the cumulative arc): built from the rotation curve's angular speeds
//! ([`crate::arc_length`]), evaluated as `u(s)` per segment.

use super::rotation::RotationCurve;
use super::KinematicSpline;
use crate::arc_length::{ArcTables, MIN_SEGMENT_ARC, NODES};
use crate::bezier;
use crate::options::Synchronisation;
use crate::Error;

/// Per-segment re-timing of the translation curve, `u(s) = (A(s) + c s)/den` with `A` the
/// rotational arc length of segment `i` so far, `S` its total and `Δ` its knot spacing:
/// Eq. 6 is `c = 0, den = S` (or the plain parameter when `S < MIN_SEGMENT_ARC`), the cumulative
/// arc `c = λΔ, den = S + λΔ`.
#[derive(Clone, Debug)]
pub(super) struct Retiming {
    /// The arc length `A` of each segment, tabulated.
    pub tables: ArcTables,
    /// `λ` (0 for Eq. 6).
    pub lambda: f64,
}

impl KinematicSpline {
    /// The re-timing the options ask for (not [`Synchronisation::Off`]), from the rotation curve
    /// already built, with the knot spacing the translation curve is then built on where it
    /// changes: `Sᵢ + λΔᵢ` for the cumulative arc (`dt` are the knot spacings `Δᵢ`).
    pub(super) fn arc_retiming(&self, dt: &[f64]) -> Result<(Retiming, Option<Vec<f64>>), Error> {
        let tables = ArcTables::new(
            self.segments(),
            |i, s| self.rotation_speeds(i, s),
            |i, s| self.rotation_speeds_pair(i, s),
            |i, s| self.rotation_jet(i, s).1.norm(),
            |i| self.rotation_end_speeds(i),
        );
        let (lambda, spacing) = match self.options.synchronisation {
            Synchronisation::ArcFraction => (0.0, None),
            Synchronisation::CumulativeArc { time_weight } => {
                if !(time_weight.is_finite() && time_weight > 0.0) {
                    return Err(Error::Unsupported("the cumulative-arc time weight must be positive and finite"));
                }
                let arc: f64 = tables.totals().sum();
                let span: f64 = dt.iter().sum();
                let lambda = if arc > MIN_SEGMENT_ARC { time_weight * arc / span } else { 1.0 };
                (lambda, Some(tables.totals().zip(dt).map(|(t, d)| t + lambda * d).collect()))
            }
            Synchronisation::Off => unreachable!(),
        };
        Ok((Retiming { tables, lambda }, spacing))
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
    pub(super) fn retime(&self, i: usize, s: f64) -> (f64, f64) {
        match self.retiming_of(i) {
            None => (s, 1.0),
            Some((tables, c, den)) => {
                let (a, da) = tables.at(i, s);
                ((a + c * s) / den, (da + c) / den)
            }
        }
    }

    /// [`KinematicSpline::retime`] with the second derivative: `(u, du/ds, d²u/ds²)`.
    pub(super) fn retime2(&self, i: usize, s: f64) -> (f64, f64, f64) {
        match self.retiming_of(i) {
            None => (s, 1.0, 0.0),
            Some((tables, c, den)) => {
                let (a, da, dda) = tables.at2(i, s);
                ((a + c * s) / den, (da + c) / den, dda / den)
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

    /// `u(s)` of the translation curve on segment `i` at `L` parameters (the value of
    /// [`KinematicSpline::retime`], lane by lane).
    #[inline(always)]
    pub(super) fn retime_lanes<const L: usize>(&self, i: usize, s: &[f64; L]) -> [f64; L] {
        let Some((tables, c, den)) = self.retiming_of(i) else {
            return *s;
        };
        s.map(|sl| (tables.at(i, sl).0 + c * sl) / den)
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
