//! The default spline: the configuration [`crate::selection`] chooses for the keys, built. Kept
//! apart from the spline itself, which the choice builds for each of its candidates.

use nalgebra::Isometry3;

use crate::spline::check_keys;
use crate::{Error, KinematicSpline};

impl KinematicSpline {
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
}
