"""`kinspline.scipy` against scipy itself on random key sets: values, first and second
derivatives, shapes, errors, and the behaviour outside the range."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from scipy.spatial.transform import RotationSpline as ScipyRotationSpline
from scipy.spatial.transform import Slerp as ScipySlerp

import kinspline
from kinspline.scipy import RotationSpline, Slerp

# The bounds: the drop-in reproduces scipy's rotations to this (rad) ...
ROTATION_TOLERANCE = 1e-9
# ... and its angular rates and accelerations to this, relative to their scale.
DERIVATIVE_RELATIVE_TOLERANCE = 1e-7
# With two keys the rate is constant and both accelerations are zero up to rounding (~1e-16):
# below this scale (rad/s or rad/s², far under any measured motion) errors count absolutely.
DERIVATIVE_SCALE_FLOOR = 1e-6


def angle_between(a, b):
    return (a.inv() * b).magnitude()


def random_case(seed, n):
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(0.05, 1.0, n))
    if seed % 3 == 0:
        rotations = Rotation.random(n, random_state=seed)  # large, arbitrary steps
    else:
        rotvecs = np.cumsum(rng.normal(scale=0.3, size=(n, 3)), axis=0)
        rotations = Rotation.from_rotvec(rotvecs)
    return times, rotations


def assert_relative(actual, expected, what):
    scale = max(np.max(np.abs(expected)), DERIVATIVE_SCALE_FLOOR)
    err = np.max(np.abs(actual - expected)) / scale
    assert err <= DERIVATIVE_RELATIVE_TOLERANCE, f"{what}: relative error {err:.3e}"


@pytest.mark.parametrize("seed", range(30))
def test_rotation_spline_reproduces_scipy(seed):
    n = [2, 3, 4, 7, 20, 60][seed % 6]
    times, rotations = random_case(seed, n)
    rng = np.random.default_rng(100 + seed)
    span = times[-1] - times[0]
    # Inside, at the keys, and beyond both ends (scipy extrapolates).
    t = np.concatenate([rng.uniform(times[0], times[-1], 200), times, [times[0] - 0.1 * span, times[-1] + 0.1 * span]])
    ours, theirs = RotationSpline(times, rotations), ScipyRotationSpline(times, rotations)
    assert np.max(angle_between(ours(t), theirs(t))) <= ROTATION_TOLERANCE
    assert_relative(ours(t, 1), theirs(t, 1), "angular rate")
    assert_relative(ours(t, 2), theirs(t, 2), "angular acceleration")
    # scipy's piecewise polynomial of the segments' rotation vectors, attribute for attribute.
    np.testing.assert_array_equal(ours.interpolator.x, theirs.interpolator.x)
    assert ours.interpolator.c.shape == theirs.interpolator.c.shape
    for k in range(4):
        assert_relative(ours.interpolator.c[k], theirs.interpolator.c[k], f"interpolator coefficient {k}")
    assert_relative(ours.interpolator(t, 1), theirs.interpolator(t, 1), "interpolator derivative")


def test_slerp_reproduces_scipy():
    for seed in range(10):
        times, rotations = random_case(seed, 3 + seed)
        t = np.concatenate([np.random.default_rng(seed).uniform(times[0], times[-1], 300), times])
        assert np.max(angle_between(Slerp(times, rotations)(t), ScipySlerp(times, rotations)(t))) <= ROTATION_TOLERANCE


def test_same_shapes_and_types_as_scipy():
    times, rotations = random_case(1, 6)
    for ours, theirs in ((RotationSpline(times, rotations), ScipyRotationSpline(times, rotations)),):
        for t in (times[2], [times[1], times[2]], np.array(times[3])):
            for order in (0, 1, 2):
                a, b = ours(t, order), theirs(t, order)
                assert type(a) is type(b)
                if order:
                    assert a.shape == b.shape
                else:
                    assert a.single == b.single and len(a.as_quat().reshape(-1, 4)) == len(b.as_quat().reshape(-1, 4))
    s, r = Slerp(times, rotations), ScipySlerp(times, rotations)
    assert s(times[1]).single and len(s(times[:3])) == 3 and r(times[1]).single
    assert s.rotvecs.shape == r.rotvecs.shape and np.array_equal(s.timedelta, r.timedelta)


def same_error(make_ours, make_theirs, exception=ValueError):
    with pytest.raises(exception) as ours:
        make_ours()
    with pytest.raises(exception) as theirs:
        make_theirs()
    assert str(ours.value) == str(theirs.value)


def test_same_errors_as_scipy():
    times, rotations = random_case(2, 5)
    for cls_ours, cls_theirs in ((RotationSpline, ScipyRotationSpline),):
        same_error(lambda: cls_ours(times, rotations[0]), lambda: cls_theirs(times, rotations[0]))
        same_error(lambda: cls_ours(times[:1], rotations[:1]), lambda: cls_theirs(times[:1], rotations[:1]))
        same_error(lambda: cls_ours(times[:4], rotations), lambda: cls_theirs(times[:4], rotations))
        same_error(lambda: cls_ours(times[::-1], rotations), lambda: cls_theirs(times[::-1], rotations))
        same_error(lambda: cls_ours(times.reshape(5, 1), rotations), lambda: cls_theirs(times.reshape(5, 1), rotations))
        same_error(lambda: cls_ours(times, rotations)(times, 3), lambda: cls_theirs(times, rotations)(times, 3))
        same_error(lambda: cls_ours(times, rotations)(np.ones((2, 2))), lambda: cls_theirs(times, rotations)(np.ones((2, 2))))
    same_error(lambda: Slerp(times, rotations)(times[-1] + 1), lambda: ScipySlerp(times, rotations)(times[-1] + 1))
    same_error(lambda: Slerp(times, rotations)(times[0] - 1), lambda: ScipySlerp(times, rotations)(times[0] - 1))
    same_error(lambda: Slerp(times[::-1], rotations), lambda: ScipySlerp(times[::-1], rotations))
    same_error(lambda: Slerp(times[:3], rotations), lambda: ScipySlerp(times[:3], rotations))
    same_error(lambda: Slerp(times, rotations[:1]), lambda: ScipySlerp(times, rotations[:1]))
    same_error(lambda: Slerp(times, rotations.as_quat()), lambda: ScipySlerp(times, rotations.as_quat()), TypeError)


def test_midpoint_chart_is_direction_independent_and_close_to_scipy():
    times, rotations = random_case(4, 30)
    t = np.linspace(times[0], times[-1], 500)
    mirrored = times[0] + times[-1] - times[::-1]
    rev = rotations[::-1]
    mid, mid_rev = RotationSpline(times, rotations, chart="midpoint"), RotationSpline(mirrored, rev, chart="midpoint")
    t_rev = times[0] + times[-1] - t
    # Reversed keys, reversed time: the same curve (to rounding) ...
    assert np.max(angle_between(mid(t), mid_rev(t_rev))) < 1e-12
    # ... scipy's own is not (the chart at each segment's start depends on the direction).
    sc, sc_rev = RotationSpline(times, rotations), RotationSpline(mirrored, rev)
    assert np.max(angle_between(sc(t), sc_rev(t_rev))) > 1e-6
    # Both interpolate the keys. Between them they differ most near the ends (scipy fixes the
    # end rates at the end segments' mean rates, kinspline uses not-a-knot ends); away from
    # the ends by far less (these keys step ~0.5 rad, so the curves' charts differ visibly).
    assert np.max(angle_between(mid(times), rotations)) < 1e-12
    diff = angle_between(mid(t), sc(t))
    inner = (t >= times[5]) & (t <= times[-6])
    assert np.max(diff[inner]) < 0.01 < np.max(diff)
    # Derivatives: body-frame rates as scipy's (checked by finite differences).
    h = 1e-6
    inner = t[5:-5]
    fd = ((mid(inner - h).inv() * mid(inner + h)).as_rotvec()) / (2 * h)
    np.testing.assert_allclose(mid(inner, 1), fd, rtol=1e-5, atol=1e-6)
    fd2 = (mid(inner + h, 1) - mid(inner - h, 1)) / (2 * h)
    np.testing.assert_allclose(mid(inner, 2), fd2, rtol=1e-4, atol=1e-4)
    with pytest.raises(kinspline.OutOfRangeError):
        mid(times[-1] + 1.0)
    with pytest.raises(ValueError, match="chart"):
        RotationSpline(times, rotations, chart="end")
