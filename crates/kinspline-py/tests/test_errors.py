"""Every kind of error is its own ValueError subclass, with the Rust message and the index."""

from __future__ import annotations

import numpy as np
import pytest

import kinspline
from conftest import random_keys


def rot_z(angle):
    return [np.cos(angle / 2), 0.0, 0.0, np.sin(angle / 2)]


def build(times, q, d=None, **kw):
    d = np.zeros((len(times), 3)) if d is None else d
    return kinspline.Spline(np.asarray(times, float), np.asarray(q, float), np.asarray(d, float), **kw)


def raises(cls, fn, index=None, match=None):
    with pytest.raises(cls, match=match) as info:
        fn()
    e = info.value
    assert isinstance(e, kinspline.KinsplineError) and isinstance(e, ValueError)
    assert e.index == index
    return e


def test_every_error_class_is_a_value_error():
    classes = [getattr(kinspline, n) for n in kinspline.__all__ if n.endswith("Error")]
    assert len(classes) == 22
    for cls in classes:
        assert issubclass(cls, kinspline.KinsplineError) and issubclass(cls, ValueError)


def test_key_errors_name_the_key():
    t, q, d = random_keys(6, seed=2)
    raises(kinspline.TooFewKeysError, lambda: build(t[:1], q[:1]), match="at least 2 keys")
    raises(kinspline.LengthMismatchError, lambda: build(t, q[:5], d), match="6 parameter values but 5 poses")
    bad = t.copy()
    bad[3] = np.nan
    raises(kinspline.NonFiniteError, lambda: build(bad, q, d), index=3, match="key 3: parameter is not finite")
    bad_q = q.copy()
    bad_q[2, 1] = np.inf
    raises(kinspline.NonFiniteError, lambda: build(t, bad_q, d), index=2, match="rotation is not finite")
    bad_d = d.copy()
    bad_d[4, 0] = 1e200
    raises(kinspline.TooLargeError, lambda: build(t, q, bad_d), index=4)
    bad = t.copy()
    bad[4] = bad[3]
    raises(kinspline.NotIncreasingError, lambda: build(t * 0 + bad, q, d), index=4, match="does not increase")
    zero = q.copy()
    zero[1] = 0
    raises(kinspline.ZeroQuaternionError, lambda: build(t, zero, d), index=1, match="zero quaternion")
    long = q.copy()
    long[5] *= 1.1
    raises(kinspline.NotUnitQuaternionError, lambda: build(t, long, d), index=5, match="norm")
    m = np.tile(np.eye(3), (6, 1, 1))
    m[2] = np.diag([1.0, 1.0, -1.0])
    raises(kinspline.NotRotationError, lambda: build(t, m, d), index=2, match="key 2: rotation matrix has determinant")
    m[2] = np.eye(3) * 1.1
    raises(kinspline.NotRotationError, lambda: build(t, m, d), index=2, match="not a rotation")


def test_construction_errors():
    raises(kinspline.HalfTurnError, lambda: build([0, 1, 2], [rot_z(0), rot_z(np.pi), rot_z(0.1)]), index=0,
           match="keys 0 and 1 are 180")
    q = [rot_z(a) for a in (0, 0.3, 0.6, 0.9)]
    raises(kinspline.NotClosingError, lambda: build([0, 1, 2, 3], q, preset="time-aware", closed=True))
    raises(kinspline.InvalidPeriodError, lambda: build([0, 1, 2, 3], q, preset="time-aware", closed=True, period=2.0),
           match="period 2 must exceed")
    raises(kinspline.ReferenceOutOfRangeError, lambda: build([0, 1, 2, 3], q, preset="paper", reference=9), index=9)
    raises(kinspline.UnsupportedError, lambda: build([0, 1, 2, 3], q, preset="c2", closed=True, period=5.0),
           match="closed curves")


def test_errors_valid_input_cannot_reach_map_to_their_classes():
    # Shoemake's Bisect(Double(q[i-1], q[i]), q[i+1]) is undefined only for antipodal
    # arguments, which the hemisphere-continuity step rules out; a singular C² system needs
    # non-finite input, rejected before. Their mapping is checked directly.
    from kinspline import _kinspline

    for kind, cls, index in [
        ("DegenerateTangent", kinspline.DegenerateTangentError, 4),
        ("SingularSystem", kinspline.SingularSystemError, None),
        ("OutputLength", kinspline.ShapeError, None),
    ]:
        e = _kinspline._library_error(kind, 4)
        assert isinstance(e, cls) and e.index == index and e.kind == kind
    assert "Shoemake tangent is undefined" in str(_kinspline._library_error("DegenerateTangent", 4))


def test_c2_not_converged():
    # Steps of 2.5-3.13 rad about random axes at uneven times (found by a search over seeds):
    # the C² fixed-point iteration does not converge.
    from conftest import quat_mul

    rng = np.random.default_rng(21)
    n = rng.integers(4, 12)
    q = [np.array([1.0, 0, 0, 0])]
    for _ in range(n - 1):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(2.5, 3.13)
        q.append(quat_mul(q[-1], np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])))
    t = np.cumsum(rng.uniform(0.01, 1, n))
    raises(kinspline.C2NotConvergedError, lambda: build(t, q, preset="c2"), match="did not converge")


def test_query_errors():
    t, q, d = random_keys(6, seed=2)
    s = build(t, q, d)
    raises(kinspline.OutOfRangeError, lambda: s(t[-1] + 1.0), match="outside the range")
    queries = np.linspace(t[0], t[-1], 10)
    queries[7] = np.nan
    raises(kinspline.NanQueryError, lambda: s(queries), index=7, match="query 7 is NaN")
    clamped = build(t, q, d, clamp=True)
    assert np.array_equal(clamped(t[-1] + 1.0)[1], clamped(t[-1])[1])


def test_option_and_shape_errors():
    t, q, d = random_keys(6, seed=2)
    raises(kinspline.OptionError, lambda: build(t, q, d, preset="fast"), match="preset")
    raises(kinspline.OptionError, lambda: build(t, q, d, rotation="spline"), match="'shoemake', 'time-aware', 'c2'")
    raises(kinspline.OptionError, lambda: build(t, q, d, period=1.0), match="closed=True")
    with pytest.raises(TypeError, match="unexpected keyword argument 'rotaton'"):
        build(t, q, d, rotaton="c2")
    raises(kinspline.ShapeError, lambda: build(t, q[:, :3], d), match=r"\(N, 4\)")
    raises(kinspline.ShapeError, lambda: build(t, q, d[:, :2]), match=r"\(N, 3\)")
    raises(kinspline.ShapeError, lambda: kinspline.Spline(t.reshape(2, 3), q, d), match="one-dimensional")


def test_read_errors_name_file_row_and_column(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,1,0,zero,0,0,0,0\n")
    e = raises(kinspline.ReadError, lambda: kinspline.read_table(p), index=3)
    assert e.file == str(p) and e.row == 3 and e.column == "qy"
    assert str(e).startswith(f"{p}:3:4: column 'qy'")
    with pytest.raises(OSError):
        kinspline.read_table(tmp_path / "missing.csv")
    with pytest.raises(kinspline.ReadError, match="no joint"):
        bvh = tmp_path / "a.bvh"
        bvh.write_text(BVH)
        kinspline.read_bvh(bvh, joint="Nope")


BVH = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  End Site
  {
    OFFSET 0 1 0
  }
}
MOTION
Frames: 3
Frame Time: 0.1
0 0 0 0 0 0
1 0 0 10 0 0
2 0 0 20 0 0
"""


def test_read_bvh(tmp_path):
    bvh = tmp_path / "a.bvh"
    bvh.write_text(BVH)
    b = kinspline.read_bvh(bvh)
    assert b["joint"] == "Hips" and b["joints"] == ["Hips"]
    np.testing.assert_allclose(b["times"], [0, 0.1, 0.2])
    np.testing.assert_allclose(b["translations"][:, 0], [0, 1, 2])
    angle = 2 * np.arccos(np.clip(np.abs(b["rotations"][:, 0]), 0, 1))
    np.testing.assert_allclose(np.degrees(angle), [0, 10, 20], atol=1e-9)
