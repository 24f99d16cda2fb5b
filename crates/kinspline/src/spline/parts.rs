//! Evaluation into the caller's separate quaternion and translation buffers: the layout of
//! array libraries (numpy's `(…, 4)` and `(…, 3)` arrays), filled by the sorted walk of
//! [`KinematicSpline::poses_into`] without an intermediate buffer of poses.

use std::mem::MaybeUninit;

use nalgebra::Isometry3;

use super::KinematicSpline;
use crate::Error;

/// A pose as its two parts: the unit quaternion scalar first, `[w, x, y, z]`, with the sign
/// the evaluation gives it (the one [`KinematicSpline::poses`] returns), and the translation.
#[inline(always)]
fn parts(p: &Isometry3<f64>) -> ([f64; 4], [f64; 3]) {
    let (q, d) = (&p.rotation, &p.translation.vector);
    ([q.w, q.i, q.j, q.k], [d.x, d.y, d.z])
}

/// The length error of a parts call: the first buffer without one place per query.
fn check_lengths(queries: usize, quaternions: usize, translations: usize) -> Result<(), Error> {
    match [quaternions, translations].into_iter().find(|&n| n != queries) {
        Some(outputs) => Err(Error::OutputLength { queries, outputs }),
        None => Ok(()),
    }
}

impl KinematicSpline {
    /// [`KinematicSpline::poses_into`] with each pose written as its parts: query `k`'s unit
    /// quaternion, scalar first (`[w, x, y, z]`), into `quaternions[k]` and its translation into
    /// `translations[k]`. The values are the bits of [`KinematicSpline::poses_into`]'s poses
    /// (the same walk and lanes). It is for callers that keep rotations and translations in two
    /// arrays, such as the Python package's `(…, 4)` and `(…, 3)` results, so that they need no
    /// buffer of poses and no copy out of it.
    ///
    /// An error if either buffer does not have one place per query, or for a query the spline
    /// cannot evaluate (the error names it; what the buffers then hold is unspecified).
    ///
    /// ```
    /// use kinspline::{KinematicSpline, SplineOptions};
    /// use nalgebra::{Isometry3, Vector3};
    /// let times = [0.0, 1.0, 2.0];
    /// let poses = times.map(|t| Isometry3::new(Vector3::new(t, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.4 * t)));
    /// let spline = KinematicSpline::new(&times, &poses, &SplineOptions::default())?;
    /// let (mut q, mut d) = ([[0.0; 4]; 3], [[0.0; 3]; 3]);
    /// spline.poses_into_parts(&[0.5, 1.0, 1.5], &mut q, &mut d)?;
    /// let p = spline.pose(1.0)?;
    /// assert_eq!(q[1], [p.rotation.w, p.rotation.i, p.rotation.j, p.rotation.k]);
    /// assert_eq!(d[1], [p.translation.x, p.translation.y, p.translation.z]);
    /// # Ok::<(), kinspline::Error>(())
    /// ```
    pub fn poses_into_parts(
        &self,
        ts: &[f64],
        quaternions: &mut [[f64; 4]],
        translations: &mut [[f64; 3]],
    ) -> Result<(), Error> {
        check_lengths(ts.len(), quaternions.len(), translations.len())?;
        self.emit_poses(ts, |k, p| (quaternions[k], translations[k]) = parts(&p))
    }

    /// [`KinematicSpline::poses_into_parts`] into uninitialised buffers (memory just allocated,
    /// such as a numpy array made without filling it), so that nothing is written twice. On
    /// `Ok` every element of both buffers has been written, once; on an error some may not
    /// have been.
    pub fn poses_into_parts_uninit(
        &self,
        ts: &[f64],
        quaternions: &mut [MaybeUninit<[f64; 4]>],
        translations: &mut [MaybeUninit<[f64; 3]>],
    ) -> Result<(), Error> {
        check_lengths(ts.len(), quaternions.len(), translations.len())?;
        let mut written = 0;
        self.emit_poses(ts, |k, p| {
            let (q, d) = parts(&p);
            quaternions[k].write(q);
            translations[k].write(d);
            written += 1;
        })?;
        // The walk gives every query once, in order (what the documentation promises).
        assert_eq!(written, ts.len(), "every query evaluated once");
        Ok(())
    }

    /// [`KinematicSpline::poses_into_parts`] on all threads (rayon), chunk by chunk: the same
    /// values as the sequential call.
    #[cfg(feature = "parallel")]
    pub fn poses_into_parts_par(
        &self,
        ts: &[f64],
        quaternions: &mut [[f64; 4]],
        translations: &mut [[f64; 3]],
    ) -> Result<(), Error> {
        check_lengths(ts.len(), quaternions.len(), translations.len())?;
        par_chunks(ts, quaternions, translations, |t, q, d| self.poses_into_parts(t, q, d))
    }

    /// [`KinematicSpline::poses_into_parts_uninit`] on all threads, as
    /// [`KinematicSpline::poses_into_parts_par`]: on `Ok` every element has been written.
    #[cfg(feature = "parallel")]
    pub fn poses_into_parts_uninit_par(
        &self,
        ts: &[f64],
        quaternions: &mut [MaybeUninit<[f64; 4]>],
        translations: &mut [MaybeUninit<[f64; 3]>],
    ) -> Result<(), Error> {
        check_lengths(ts.len(), quaternions.len(), translations.len())?;
        par_chunks(ts, quaternions, translations, |t, q, d| self.poses_into_parts_uninit(t, q, d))
    }
}

/// `fill(queries, quaternions, translations)` on matching chunks of [`super::batch::PAR_CHUNK`]
/// queries, on all threads; a query error has its index made absolute. The buffers' lengths
/// are checked by the caller.
#[cfg(feature = "parallel")]
fn par_chunks<Q: Send, D: Send>(
    ts: &[f64],
    quaternions: &mut [Q],
    translations: &mut [D],
    fill: impl Fn(&[f64], &mut [Q], &mut [D]) -> Result<(), Error> + Sync,
) -> Result<(), Error> {
    use super::batch::{offset_query, PAR_CHUNK};
    use rayon::prelude::*;
    ts.par_chunks(PAR_CHUNK)
        .zip(quaternions.par_chunks_mut(PAR_CHUNK))
        .zip(translations.par_chunks_mut(PAR_CHUNK))
        .enumerate()
        .try_for_each(|(k, ((t, q), d))| fill(t, q, d).map_err(|e| offset_query(e, k * PAR_CHUNK)))
}
