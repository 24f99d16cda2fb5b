"""``kinspline.validate``: the gold-standard study as a dict, and as a pandas DataFrame."""

from __future__ import annotations

from typing import Any, Optional, Sequence

from . import _kinspline


class Study(dict):
    """The study's results: ``{configuration: {measure: {n, mean, sd, median, max}}}``.

    ``measure`` is one of ``rotation_deg``, ``translation``, ``phi_deg``, ``t_ham``,
    ``axis_orientation_deg``, ``axis_location`` (each a summary dict) or ``ham_skipped`` (an
    int: held-out poses below the helical-axis conditioning threshold).
    """

    @property
    def frame(self) -> Any:
        """The results as a pandas DataFrame, one row per configuration, columns
        ``(measure, statistic)`` (imports pandas)."""
        import pandas as pd

        rows = {}
        for config, measures in self.items():
            row = {}
            for measure, value in measures.items():
                if isinstance(value, dict):
                    for stat, x in value.items():
                        row[(measure, stat)] = x
                else:
                    row[(measure, "")] = value
            rows[config] = row
        frame = pd.DataFrame.from_dict(rows, orient="index")
        frame.columns = pd.MultiIndex.from_tuples(frame.columns)
        frame.index.name = "configuration"
        return frame


def validate(
    times: Any,
    rotations: Any,
    translations: Any,
    decimate: int = 5,
    only: Optional[Sequence[str]] = None,
    axis_min_angle: Optional[float] = None,
) -> Study:
    """The paper's gold-standard study on a densely sampled recording (``kinspline validate``).

    Keeps every ``decimate``-th pose (and the last), interpolates the others with every
    standard configuration and compares with the recording: rotation error (geodesic angle),
    translation error (distance of the body origins), and the paper's helical-axis
    differences relative to the first pose.

    Parameters
    ----------
    times : array_like, shape (N,)
    rotations : array_like or scipy Rotation
        (N, 4) scalar-first quaternions, (N, 3, 3) matrices or a scipy ``Rotation``.
    translations : array_like, shape (N, 3)
    decimate : int, default 5
        Keep every K-th pose (the paper: 30 Hz → 6 Hz, K = 5).
    only : sequence of str, optional
        Compare only these configurations (``paper``, ``time-aware``, ``c2``, ``auto``, ...).
    axis_min_angle : float, optional
        Degrees; held-out poses whose gold φ is below it are left out of the HAM rows.

    Returns
    -------
    Study
        A dict (see :class:`Study`); ``.frame`` gives a pandas DataFrame.

    Examples
    --------
    >>> study = kinspline.validate(t, q, d, decimate=5)        # doctest: +SKIP
    >>> study.frame[("rotation_deg", "mean")]                  # doctest: +SKIP
    """
    result = _kinspline.validate_study(
        times, rotations, translations, decimate, None if only is None else list(only), axis_min_angle
    )
    return Study(result)
