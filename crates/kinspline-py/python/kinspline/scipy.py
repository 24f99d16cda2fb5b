"""Drop-in replacements for ``scipy.spatial.transform.RotationSpline`` and ``Slerp``.

Switch by changing one import line::

    # from scipy.spatial.transform import RotationSpline, Slerp
    from kinspline.scipy import RotationSpline, Slerp

The constructors and calls take the same arguments, return the same types and shapes
(``Rotation`` objects for orientations, ``(n, 3)`` or ``(3,)`` arrays for derivatives), raise
the same errors (``ValueError``, ``TypeError``) with the same messages, and behave the same
outside the keys' range (``RotationSpline`` extrapolates its end polynomials, ``Slerp`` raises).

By default the results are scipy's own construction — the rotation vector of each segment in
the chart of its first key, interior angular rates from the continuity of the angular
acceleration (iterated as scipy does), end rates equal to the first and last segments' mean
rates — to rounding (the tests hold them to 1e-9 rad in the rotation and 1e-7 relative in the
first and second derivatives), so that published numbers do not move. ``chart="midpoint"``
selects kinspline's own C² rotation spline instead: the chart of each segment's geodesic
midpoint and not-a-knot ends, which gives the same curve for reversed keys (scipy's does not;
docs/python.md measures by how much). The work is done in compiled code without the GIL.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _kinspline

__all__ = ["RotationSpline", "Slerp"]


def _rotation_class() -> Any:
    from scipy.spatial.transform import Rotation

    return Rotation


class RotationSpline:
    """Interpolate rotations with continuous angular rate and acceleration (scipy's API).

    Parameters
    ----------
    times : array_like, shape (N,)
        Times of the known rotations, strictly increasing; at least 2.
    rotations : scipy.spatial.transform.Rotation
        N rotations.
    chart : {"scipy", "midpoint"}, default "scipy"
        ``"scipy"``: scipy's construction (the chart of each segment's first key), equal to
        scipy's results to rounding. ``"midpoint"``: kinspline's direction-independent C²
        spline (midpoint chart, not-a-knot ends); queries outside the range then raise
        :class:`kinspline.OutOfRangeError` (a ``ValueError``) instead of extrapolating.

    Attributes
    ----------
    times : ndarray, shape (N,)
    rotations : scipy.spatial.transform.Rotation
    interpolator : scipy.interpolate.PPoly
        As scipy's (``chart="scipy"`` only): per segment, the cubic in ``t - times[i]`` of the
        rotation vector from ``rotations[i]`` (the chart of the segment's first key), whose
        value at the segment's end is the rotation vector of the next key and whose
        derivatives at the ends match the angular rates at the keys. Built on first access.

    Examples
    --------
    >>> from scipy.spatial.transform import Rotation               # doctest: +SKIP
    >>> from kinspline.scipy import RotationSpline                 # doctest: +SKIP
    >>> spline = RotationSpline([0, 1, 3], Rotation.random(3))     # doctest: +SKIP
    >>> spline([0.5, 2.0], order=1).shape                          # doctest: +SKIP
    (2, 3)
    """

    def __init__(self, times: Any, rotations: Any, *, chart: str = "scipy") -> None:
        if rotations.single:
            raise ValueError("`rotations` must be a sequence of rotations.")
        if len(rotations) == 1:
            raise ValueError("`rotations` must contain at least 2 rotations.")
        times = np.asarray(times, dtype=float)
        if times.ndim != 1:
            raise ValueError("`times` must be 1-dimensional.")
        if len(times) != len(rotations):
            raise ValueError(
                "Expected number of rotations to be equal to "
                "number of timestamps given, got {} rotations "
                "and {} timestamps.".format(len(rotations), len(times))
            )
        if np.any(np.diff(times) <= 0):
            raise ValueError("Values in `times` must be in a strictly increasing order.")
        if chart == "scipy":
            core = _kinspline.StartChart
        elif chart == "midpoint":
            core = _kinspline.MidpointChart
        else:
            raise ValueError(f"chart={chart!r}: expected 'scipy' or 'midpoint'")
        self.times = times
        self.rotations = rotations
        self.chart = chart
        self._core = core(times, np.ascontiguousarray(rotations.as_quat(), dtype=float))

    @property
    def interpolator(self) -> Any:
        """scipy's ``PPoly`` of the segments' rotation vectors (see the class docstring)."""
        if self.chart != "scipy":
            raise AttributeError("interpolator: only chart='scipy' has scipy's piecewise polynomial")
        if getattr(self, "_interpolator", None) is None:
            self._interpolator = _start_chart_ppoly(self.times, self.rotations, self(self.times, 1))
        return self._interpolator

    def __call__(self, times: Any, order: int = 0) -> Any:
        """Compute interpolated values.

        Parameters
        ----------
        times : float or array_like, at most one-dimensional
            Times of interest.
        order : {0, 1, 2}, optional
            0 (default): the ``Rotation``; 1: the angular rate (rad per unit time);
            2: the angular acceleration. Frames as scipy's.

        Returns
        -------
        Rotation or ndarray, shape (3,) or (n, 3)
        """
        if order not in [0, 1, 2]:
            raise ValueError("`order` must be 0, 1 or 2.")
        times = np.asarray(times, dtype=float)
        if times.ndim > 1:
            raise ValueError("`times` must be at most 1-dimensional.")
        single_time = times.ndim == 0
        times = np.atleast_1d(times)
        if order == 0:
            result = _rotation_class().from_quat(self._core.rotations(times))
        else:
            result = self._core.derivatives(times, order)
        if single_time:
            result = result[0]
        return result


def _rate_to_rotvec_rate(rotvecs: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """``d/dt r = J_r(r)⁻¹ ω`` for rotation vectors ``r`` and body angular rates ``ω`` (rows):
    ``J_r⁻¹(r) = I + ½ [r]× + (1 − (θ/2) cot(θ/2))/θ² [r]×²`` (Barfoot 2017, §7.1.3), the
    series ``1/12 + θ²/720`` for small ``θ``."""
    theta = np.linalg.norm(rotvecs, axis=1)
    small = theta < 1e-3
    safe = np.where(small, 1.0, theta)
    k = np.where(small, 1.0 / 12.0 + theta**2 / 720.0, (1.0 - 0.5 * safe / np.tan(0.5 * safe)) / safe**2)
    cross = np.cross(rotvecs, rates)
    return rates + 0.5 * cross + k[:, None] * np.cross(rotvecs, cross)


def _start_chart_ppoly(times: np.ndarray, rotations: Any, rates: np.ndarray) -> Any:
    """The Hermite cubic per segment of the rotation vector in the chart of its first key, from
    the key rates: ``r(0) = 0``, ``r'(0) = ω_i``, ``r(h) = log(R_i⁻¹ R_{i+1})``,
    ``r'(h) = J_r(r(h))⁻¹ ω_{i+1}``; as a ``PPoly`` (coefficients highest power first)."""
    from scipy.interpolate import PPoly

    dt = np.diff(times)[:, None]
    rotvecs = (rotations[:-1].inv() * rotations[1:]).as_rotvec()
    end_rates = _rate_to_rotvec_rate(rotvecs, rates[1:])
    coeff = np.zeros((4, len(times) - 1, 3))
    coeff[0] = (-2.0 * rotvecs + dt * rates[:-1] + dt * end_rates) / dt**3
    coeff[1] = (3.0 * rotvecs - 2.0 * dt * rates[:-1] - dt * end_rates) / dt**2
    coeff[2] = rates[:-1]
    return PPoly(coeff, times)


class Slerp:
    """Spherical linear interpolation of rotations (scipy's API and construction).

    Parameters
    ----------
    times : array_like, shape (N,)
        Times of the known rotations, strictly increasing; at least 2.
    rotations : scipy.spatial.transform.Rotation
        N rotations.

    Attributes
    ----------
    times : ndarray, shape (N,)
    timedelta : ndarray, shape (N - 1,)
    rotations : scipy.spatial.transform.Rotation
        The first N - 1 rotations (as scipy keeps them).
    rotvecs : ndarray, shape (N - 1, 3)
        Rotation vectors from each key to the next.
    """

    def __init__(self, times: Any, rotations: Any) -> None:
        Rotation = _rotation_class()
        if not isinstance(rotations, Rotation):
            raise TypeError("`rotations` must be a `Rotation` instance.")
        if rotations.single or len(rotations) <= 1:
            raise ValueError("`rotations` must be a sequence of at least 2 rotations.")
        times = np.asarray(times)
        if times.ndim != 1:
            raise ValueError(
                "Expected times to be specified in a 1 dimensional array, got {} dimensions.".format(times.ndim)
            )
        if times.shape[0] != len(rotations):
            raise ValueError(
                "Expected number of rotations to be equal to number of timestamps given, "
                "got {} rotations and {} timestamps.".format(len(rotations), times.shape[0])
            )
        self.times = times
        self.timedelta = np.diff(times)
        if np.any(self.timedelta <= 0):
            raise ValueError("Times must be in strictly increasing order.")
        self.rotations = rotations[:-1]
        self.rotvecs = (self.rotations.inv() * rotations[1:]).as_rotvec()
        self._core = _kinspline.SlerpCore(
            np.asarray(times, dtype=float), np.ascontiguousarray(rotations.as_quat(), dtype=float)
        )

    def __call__(self, times: Any) -> Any:
        """Interpolate rotations.

        Parameters
        ----------
        times : float or array_like, at most one-dimensional
            Times to compute the interpolations at; within ``[times[0], times[-1]]``.

        Returns
        -------
        Rotation
            A single rotation for a scalar time.
        """
        compute_times = np.asarray(times)
        if compute_times.ndim > 1:
            raise ValueError("`times` must be at most 1-dimensional.")
        single_time = compute_times.ndim == 0
        compute_times = np.atleast_1d(compute_times)
        quats = self._core.rotations(np.asarray(compute_times, dtype=float))
        if quats is None:
            raise ValueError(
                "Interpolation times must be within the range [{}, {}], both inclusive.".format(
                    self.times[0], self.times[-1]
                )
            )
        result = _rotation_class().from_quat(quats)
        if single_time:
            result = result[0]
        return result
