"""The Python API: input forms, shapes, derivatives, the choice, pickling, threads."""

from __future__ import annotations

import pickle
import threading

import numpy as np
import pytest

import kinspline
from conftest import quat_to_matrix, random_keys


@pytest.fixture
def keys():
    return random_keys(20, seed=11)


def test_quaternions_matrices_and_scipy_rotations_give_the_same_spline(keys):
    from scipy.spatial.transform import Rotation

    times, q, d = keys
    t = np.linspace(times[0], times[-1], 57)
    a = kinspline.Spline(times, q, d)(t)
    b = kinspline.Spline(times, quat_to_matrix(q), d)(t)
    c = kinspline.Spline(times, Rotation.from_quat(q[:, [1, 2, 3, 0]]), d)(t)
    e = kinspline.Spline(list(times), q.tolist(), d.tolist())(t)  # plain lists
    for other in (b, c, e):
        # Same rotations up to the sign of the quaternion and rounding of the conversions.
        dots = np.abs(np.sum(a[0] * other[0], axis=-1))
        assert np.all(dots > 1 - 1e-14)
        np.testing.assert_allclose(other[1], a[1], rtol=0, atol=1e-9)
    assert np.array_equal(a[0], e[0]) and np.array_equal(a[1], e[1])


def test_sign_flipped_and_nearly_unit_quaternions_are_accepted(keys):
    times, q, d = keys
    flipped = q.copy()
    flipped[::3] *= -1
    t = np.linspace(times[0], times[-1], 33)
    a, _ = kinspline.Spline(times, q, d, preset="c2")(t)
    b, _ = kinspline.Spline(times, flipped * (1 + 1e-5), d, preset="c2")(t)
    np.testing.assert_allclose(np.abs(np.sum(a * b, -1)), 1.0, atol=1e-12)


def test_evaluation_keeps_the_query_shape(keys):
    times, q, d = keys
    s = kinspline.Spline(times, q, d)
    quat, trans = s(0.5)
    assert quat.shape == (4,) and trans.shape == (3,)
    quat0, _ = s(np.float64(0.5))
    assert quat0.shape == (4,) and np.array_equal(quat0, quat)
    grid = np.linspace(times[0], times[-1], 30).reshape(2, 3, 5)
    quat, trans = s(grid)
    assert quat.shape == (2, 3, 5, 4) and trans.shape == (2, 3, 5, 3)
    flat_q, flat_d = s(grid.ravel())
    assert np.array_equal(quat.reshape(-1, 4), flat_q) and np.array_equal(trans.reshape(-1, 3), flat_d)
    # A non-contiguous view and float32 queries give the same numbers as contiguous float64.
    wide = np.linspace(times[0], times[-1], 61)
    assert np.array_equal(s(wide[::2])[0], s(np.ascontiguousarray(wide[::2]))[0])
    f32 = wide.astype(np.float32)
    assert np.array_equal(s(f32)[0], s(f32.astype(np.float64))[0])
    w, wb, v = s.velocities(grid)
    assert w.shape == wb.shape == v.shape == (2, 3, 5, 3)
    assert np.array_equal(s(wide, parallel=True)[0], s(wide)[0])


def test_results_are_fresh_arrays_of_every_shape_filled_in_place(keys):
    # The results are written straight into new numpy arrays: C-ordered float64 arrays that own
    # their memory, for empty queries, for more dimensions than ndarray keeps inline, and on all
    # cores (several of the library's parallel chunks) the same numbers as one by one.
    times, q, d = keys
    s = kinspline.Spline(times, q, d)
    for shape in [(0,), (2, 0), (1, 1, 1, 1, 1, 3)]:
        t = np.linspace(times[0], times[-1], int(np.prod(shape))).reshape(shape)
        quat, trans = s(t)
        assert quat.shape == shape + (4,) and trans.shape == shape + (3,)
        for a in (quat, trans):
            assert a.dtype == np.float64 and a.flags.c_contiguous and a.flags.owndata and a.flags.writeable
        if t.size:
            single = [s(float(x)) for x in t.ravel()]
            assert np.array_equal(quat.reshape(-1, 4), np.array([p[0] for p in single]))
            assert np.array_equal(trans.reshape(-1, 3), np.array([p[1] for p in single]))
    many = np.linspace(times[0], times[-1], 20_000)
    quat, trans = s(many, parallel=True)
    seq_q, seq_d = s(many)
    assert np.array_equal(quat, seq_q) and np.array_equal(trans, seq_d)
    picks = [0, 8191, 8192, 16_500, 19_999]
    assert np.array_equal(seq_q[picks], np.array([s(float(many[k]))[0] for k in picks]))
    # A bad query in a later parallel chunk is named by its index in the whole array.
    many[12_345] = np.nan
    with pytest.raises(kinspline.NanQueryError) as e:
        s(many, parallel=True)
    assert e.value.index == 12_345


def test_the_spline_passes_through_its_keys(keys):
    times, q, d = keys
    for preset in ("default", "paper", "time-aware", "c2", "screw"):
        quat, trans = kinspline.Spline(times, q, d, preset=preset)(times)
        np.testing.assert_allclose(np.abs(np.sum(quat * q, -1)), 1.0, atol=1e-12)
        np.testing.assert_allclose(trans, d, atol=1e-9)


def test_velocities_are_the_derivatives_of_the_poses(keys):
    times, q, d = keys
    s = kinspline.Spline(times, q, d, preset="c2")
    t = np.linspace(times[1] + 0.01, times[-2] - 0.01, 40)
    h = 1e-6
    w, wb, v = s.velocities(t)
    (qp, dp), (qm, dm) = s(t + h), s(t - h)
    np.testing.assert_allclose(v, (dp - dm) / (2 * h), rtol=1e-5, atol=1e-5)
    # ω = 2 q̇ q⁻¹ (vector part), space frame.
    qd = (qp - qm) / (2 * h)
    quat, _ = s(t)
    conj = quat * np.array([1, -1, -1, -1])
    from conftest import quat_mul

    omega = np.array([2 * quat_mul(a, b)[1:] for a, b in zip(qd, conj)])
    np.testing.assert_allclose(w, omega, rtol=1e-5, atol=1e-6)
    rot = s.rotation(t)
    np.testing.assert_allclose(rot.inv().apply(w), wb, atol=1e-12)


def test_accelerations_where_defined(keys):
    times, q, d = keys
    s = kinspline.Spline(times, q, d, preset="c2")
    t = np.linspace(times[1] + 0.01, times[-2] - 0.01, 25)
    h = 1e-5
    alpha, a = s.accelerations(t)
    wp, _, vp = s.velocities(t + h)
    wm, _, vm = s.velocities(t - h)
    np.testing.assert_allclose(alpha, (wp - wm) / (2 * h), rtol=1e-4, atol=1e-4)
    np.testing.assert_allclose(a, (vp - vm) / (2 * h), rtol=1e-4, atol=1e-3)
    # Every mode has them (issue 15, item 7): a C¹ one inside its segments (its acceleration
    # jumps at the keys, so the differences are taken away from them).
    t = t[np.min(np.abs(t[:, None] - np.asarray(times)[None, :]), axis=1) > 10 * h]
    for preset in ("time-aware", "default", "paper", "screw"):
        c1 = kinspline.Spline(times, q, d, preset=preset)
        alpha1, a1 = c1.accelerations(t)
        wp, _, vp = c1.velocities(t + h)
        wm, _, vm = c1.velocities(t - h)
        np.testing.assert_allclose(alpha1, (wp - wm) / (2 * h), rtol=1e-4, atol=1e-4, err_msg=preset)
        np.testing.assert_allclose(a1, (vp - vm) / (2 * h), rtol=1e-4, atol=1e-3, err_msg=preset)
    helical = kinspline.Spline(times, q, d, preset="c2", translation="helical")
    alpha_h, linear = helical.accelerations(t)
    _, _, vp = helical.velocities(t + h)
    _, _, vm = helical.velocities(t - h)
    assert alpha_h.shape == (len(t), 3)
    np.testing.assert_allclose(linear, (vp - vm) / (2 * h), rtol=1e-4, atol=1e-3)


def test_rotation_returns_scipy_rotations(keys):
    from scipy.spatial.transform import Rotation

    times, q, d = keys
    s = kinspline.Spline(times, q, d)
    r = s.rotation(np.array([0.1, 0.2]))
    assert isinstance(r, Rotation) and len(r) == 2
    quat, _ = s(np.array([0.1, 0.2]))
    np.testing.assert_allclose(np.abs(np.sum(r.as_quat()[:, [3, 0, 1, 2]] * quat, -1)), 1.0, atol=1e-14)
    assert r.as_quat().shape == (2, 4) and s.rotation(0.1).single


def test_choice_knots_range_len_and_options(keys):
    times, q, d = keys
    s = kinspline.Spline(times, q, d)
    c = s.choice
    # The choice names its rotation and translation parts (chosen separately, issue 12).
    assert isinstance(c["name"], str) and c["name"].count("+") == 1
    names = {row["name"] for row in c["table"]}
    # Twenty keys: eighteen left out, enough for the screw-path candidate (ten or more).
    assert names == {"robust", "rounded", "time-aware", "shoemake", "time-aware+cubic", "c2+catmull-rom", "c2", "screw-path"}
    combined = [row["combined"] for row in c["table"]]
    assert combined == sorted(combined)
    # One candidate gives each part, and its name is in the choice's name.
    assert sum(row["rotation_chosen"] for row in c["table"]) == 1
    assert sum(row["translation_chosen"] for row in c["table"]) == 1
    assert all(row["rotation_excursion"] >= 0 and row["translation_excursion"] >= 0 for row in c["table"])
    assert s.options["rotation"] in {"c2", "time-aware"}
    paper = kinspline.Spline(times, q, d, preset="paper")
    assert paper.choice["name"] == "paper" and paper.choice["table"] is None
    assert paper.options["sync"] == "eq6" and paper.options["translation"] == "helical"
    assert np.array_equal(s.knots, times)
    assert s.range == (times[0], times[-1])
    assert len(s) == len(times)
    closed = kinspline.Spline(times, q, d, preset="time-aware", closed=True, period=times[-1] + 0.5)
    assert len(closed.knots) == len(times) + 1 and closed.range[1] == times[-1] + 0.5
    assert "20 keys" in repr(s)


@pytest.mark.parametrize("keywords", [{}, {"preset": "paper", "sync": "cumulative"}, {"preset": "c2", "clamp": True}])
def test_pickling_rebuilds_the_same_spline(keys, keywords):
    times, q, d = keys
    s = kinspline.Spline(times, quat_to_matrix(q), d, **keywords)
    r = pickle.loads(pickle.dumps(s))
    t = np.linspace(times[0], times[-1], 99)
    assert np.array_equal(s(t)[0], r(t)[0]) and np.array_equal(s(t)[1], r(t)[1])
    assert np.array_equal(s.velocities(t)[0], r.velocities(t)[0])
    assert s.options == r.options and s.choice["name"] == r.choice["name"]


def test_choice_refuses_a_candidate_that_strays_around_near_repeated_values():
    # Scans against a measured angle: a near-repeated pair 0.4 apart whose postures differ by
    # 10°, long segments around it. The C² spline strays far between the keys there.
    # Five scans away from the pairs, so that more left-out keys test the curve inside a
    # segment than sit next to a twin.
    times = np.array([-34.0, -27.0, -20.0, -10.0, -0.2, 0.2, 11.2, 11.6, 23.0, 29.0, 35.1])
    deg = np.array([-30.0, -25.0, -18.0, -8.0, 2.0, -8.0, 14.0, 6.0, 22.0, 26.0, 30.0])
    half = np.radians(deg) / 2
    q = np.stack([np.cos(half), 0 * half, 0 * half, np.sin(half)], -1)
    d = np.stack([10 * np.radians(deg), 0 * deg, 0 * deg], -1)
    c = kinspline.Spline(times, q, d).choice
    rows = {row["name"]: row for row in c["table"]}
    assert rows["c2"]["rotation_excursion"] > 0.5 and not rows["c2"]["rotation_chosen"]
    assert rows["rounded"]["rotation_excursion"] < 0.5
    assert not c["segments_untested"] and (c["folds"], c["segment_folds"]) == (9, 5)
    # Eleven keys are too few for leave-one-out to overrule the check.
    assert c["excursion_overruled"] == {"rotation": False, "translation": False}
    assert c["c1_at_the_keys_spacing"] is False


def test_choice_overrules_the_excursion_check_where_many_left_out_keys_vouch_for_a_spline():
    # Heavy-tailed timing jitter (intervals x exp(0.5 t2)) with marker noise: a short interval
    # of noisy keys imitates a near-repeated pair and the excursion check excludes the splines,
    # but 38 left-out keys test the segments and the time-aware spline wins there clearly.
    from scipy.spatial.transform import Rotation, Slerp

    rng = np.random.default_rng(0)
    dt = np.exp(0.5 * np.clip(rng.standard_t(2, 39), -5, 5)) / 30
    t = np.concatenate([[0], np.cumsum(dt)])

    def quat(a, b):
        q = np.stack([np.cos(a / 2) * np.cos(b / 2), np.sin(b / 2) * np.cos(a / 2), 0 * a, np.sin(a / 2) * np.cos(b / 2)], -1)
        return q / np.linalg.norm(q, axis=1)[:, None]

    noise = np.radians(0.3)
    q = quat(0.8 * np.sin(2 * np.pi * t) + noise * rng.normal(size=40), 0.3 * np.cos(3 * np.pi * t) + noise * rng.normal(size=40))
    d = np.stack([100 * np.sin(2 * np.pi * t), 20 * t, 0 * t], -1) + 0.1 * rng.normal(size=(40, 3))
    s = kinspline.Spline(t, q, d)
    c = s.choice
    assert c["excursion_overruled"]["rotation"], c["name"]
    chosen = [row for row in c["table"] if row["rotation_chosen"]]
    assert len(chosen) == 1 and chosen[0]["rotation_excursion"] > 0.5
    # Against the noise-free motion between the keys, the overruled spline is far closer than
    # plain slerp and the paper's preset (about 4x; measured 1.29 against 5.23 and 5.07 degrees).
    tt = np.linspace(t[0], t[-1], 4000)
    truth = Rotation.from_quat(quat(0.8 * np.sin(2 * np.pi * tt), 0.3 * np.cos(3 * np.pi * tt))[:, [1, 2, 3, 0]])

    def error(quaternions):
        return (Rotation.from_quat(quaternions[:, [1, 2, 3, 0]]) * truth.inv()).magnitude().mean()

    slerp = Slerp(t, Rotation.from_quat(q[:, [1, 2, 3, 0]]))(tt)
    default = error(s(tt)[0])
    assert 2 * default < (slerp * truth.inv()).magnitude().mean()
    assert 2 * default < error(kinspline.Spline(t, q, d, preset="paper")(tt)[0])


def test_choice_keeps_plain_interpolation_of_noisy_dense_capture():
    # A 240 Hz thigh-like cluster kept at every 5th frame, with marker noise large against one
    # frame's motion: a spline's win at doubled spacing (leave-one-out) is lost at the keys' own.
    rng = np.random.default_rng(90002)
    t = np.arange(0, 721, 5) / 240.0
    flex = 0.44 * np.sin(2 * np.pi * t) + 0.1 * np.sin(4 * np.pi * t + 0.5)
    half = flex / 2
    q = np.stack([np.cos(half), 0 * half, 0 * half, np.sin(half)], -1)
    hip = np.stack([1200 * t, 20 * np.sin(4 * np.pi * t), 900 + 25 * np.cos(4 * np.pi * t)], -1)
    d = hip + rng.normal(0.0, 0.5, hip.shape)
    c = kinspline.Spline(t, q, d).choice
    assert c["plain_at_the_keys_spacing"]["translation"], c["name"]
    assert c["name"].endswith("+rounded-linear")
    chosen = [row["name"] for row in c["table"] if row["translation_chosen"]]
    assert chosen == ["rounded"]


def test_choice_is_plain_interpolation_when_every_left_out_key_has_a_twin():
    # Four scans, a near-repeated pair at each end of one long segment: no left-out key tests
    # the long segment, so the choice takes plain interpolation (with rounded corners).
    times = np.array([-19.6, -18.0, 32.5, 33.7])
    deg = np.array([-12.0, -9.0, 20.0, 24.0])
    half = np.radians(deg) / 2
    q = np.stack([np.cos(half), 0 * half, 0 * half, np.sin(half)], -1)
    d = np.stack([10 * np.radians(deg), 0 * deg, 0 * deg], -1)
    c = kinspline.Spline(times, q, d).choice
    assert c["segments_untested"]
    assert (c["folds"], c["segment_folds"]) == (2, 0)
    assert c["name"] == "rounded-slerp+rounded-screw"
    chosen = [row["name"] for row in c["table"] if row["rotation_chosen"] and row["translation_chosen"]]
    assert chosen == ["rounded"]


def test_threads_evaluating_one_spline_get_the_serial_results(keys):
    times, q, d = keys
    s = kinspline.Spline(times, q, d)
    queries = [np.random.default_rng(k).uniform(times[0], times[-1], 20000) for k in range(8)]
    serial = [s(t) for t in queries]
    results = [None] * len(queries)

    def work(k):
        for _ in range(3):
            results[k] = s(queries[k])

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(queries))]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for (a, b), (c, e) in zip(serial, results):
        assert np.array_equal(a, c) and np.array_equal(b, e)


def test_the_gil_is_released_while_evaluating(keys):
    """Another Python thread runs while one thread evaluates a long batch."""
    times, q, d = keys
    s = kinspline.Spline(times, q, d)
    t = np.linspace(times[0], times[-1], 3_000_000)
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    th = threading.Thread(target=ticker)
    th.start()
    before = len(ticks)
    s(t)
    during = len(ticks) - before
    done.set()
    th.join()
    assert during >= 3, f"the other thread ran {during} times during the evaluation"


def test_helical_axes(keys):
    times, q, d = keys
    h = kinspline.helical_axes(times, q, d)
    assert set(h) == {"phi", "n", "t_ham", "q_l", "well_conditioned", "residual"}
    assert h["phi"][0] == 0.0 and h["n"].shape == (20, 3)
    np.testing.assert_allclose(np.linalg.norm(h["n"], axis=1), 1.0)
    # The first key is the identity here, so "identity" is the first key's reference.
    ident = kinspline.helical_axes(times, q, d, reference="identity")
    assert np.array_equal(ident["phi"], h["phi"])
    third = kinspline.helical_axes(times, q, d, reference=3)
    assert third["phi"][3] == 0.0 and h["phi"][3] != 0.0
    assert np.array_equal(kinspline.helical_axes(times, q, d, reference=3)["phi"],
                          kinspline.helical_axes(times, q, d, reference="index:3")["phi"])


def test_validate_gives_a_dict_and_a_frame():
    times, q, d = random_keys(61, seed=5, uneven=False, step_angle=0.1)
    study = kinspline.validate(times, q, d, decimate=5)
    assert {"paper", "time-aware", "c2", "screw"} <= set(study)
    assert any(name.startswith("auto:") for name in study)
    paper = study["paper"]
    assert paper["rotation_deg"]["n"] == 61 - 13 and paper["rotation_deg"]["mean"] > 0
    frame = study.frame
    assert frame.loc["paper", ("rotation_deg", "mean")] == paper["rotation_deg"]["mean"]
    only = kinspline.validate(times, q, d, decimate=5, only=["paper"])
    assert list(only) == ["paper"] and only["paper"] == paper
    with pytest.raises(kinspline.OptionError):
        kinspline.validate(times, q, d, only=["nope"])


def test_tables_round_trip(tmp_path, keys):
    times, q, d = keys
    path = tmp_path / "poses.csv"
    s = kinspline.Spline(times, q, d)
    w, _, v = s.velocities(times)
    kinspline.write_table(path, times, q, d, velocities=(w, v))
    (track,) = kinspline.read_table(path)
    assert track["body"] is None and np.array_equal(track["times"], times)
    assert np.array_equal(track["translations"], d)
    np.testing.assert_allclose(track["rotations"], q, atol=1e-15)
    assert list(track["rows"][:2]) == [2, 3]
    header = path.read_text().splitlines()[0]
    assert header == "time,qw,qx,qy,qz,x,y,z,wx,wy,wz,vx,vy,vz"
    kinspline.write_table(path, times, q, d, form="matrix", by="angle")
    assert path.read_text().startswith("angle,r11")
    (m,) = kinspline.read_table(path, by="angle")
    np.testing.assert_allclose(np.abs(np.sum(m["rotations"] * q, -1)), 1.0, atol=1e-14)


def _thrown_spin(seed):
    """A body thrown spinning 1–2 turns per second about an axis 20° off vertical that precesses,
    sampled at 100 Hz for 1.5 s with 0.02° of orientation noise and 0.1 mm on the origin; the
    keys are every fifth frame (18–36° apart). Returns the frame times, the noise-free
    quaternions (w, x, y, z), the noisy ones and the noisy origins."""
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    t = np.arange(151) / 100.0
    rate = 2 * np.pi * rng.uniform(1.0, 2.0)
    precession = rng.uniform(0.5, 1.5)
    tilt = np.radians(20.0)
    axis = np.stack(
        [np.sin(tilt) * np.cos(precession * t), np.sin(tilt) * np.sin(precession * t), np.full_like(t, np.cos(tilt))],
        -1,
    )
    rotations = [Rotation.identity()]
    for a in axis[1:]:
        rotations.append(Rotation.from_rotvec(a * rate / 100.0) * rotations[-1])
    truth = Rotation.concatenate(rotations)
    noisy = Rotation.from_rotvec(rng.normal(0.0, np.radians(0.02), (len(t), 3))) * truth
    origin = np.stack([300 * t, 0 * t, 1000 + 500 * t - 4905 * t * t], -1) + rng.normal(0.0, 0.1, (len(t), 3))
    def wxyz(r):
        return np.roll(r.as_quat(), 1, axis=-1)

    return t, wxyz(truth), wxyz(noisy), origin


def test_choice_takes_a_c1_rotation_where_it_predicts_better_between_the_keys():
    # With one key left out the C² rotation wins on its lower bias; at the keys' own spacing the
    # keys' noise, which the C² spline amplifies most, outweighs it. At these seeds the choice
    # moves the rotation to its C¹ rival, which is closer to the noise-free spin at every frame
    # between the keys than the C² rotation is.
    for seed in [1, 4, 5, 7, 9]:
        t, truth, noisy, origin = _thrown_spin(seed)
        keys = np.arange(0, len(t), 5)
        between = np.setdiff1d(np.arange(len(t)), keys)
        default = kinspline.Spline(t[keys], noisy[keys], origin[keys])
        c = default.choice
        assert c["c1_at_the_keys_spacing"], (seed, c["name"])
        assert not c["name"].startswith("c2"), (seed, c["name"])

        def error(spline):
            q, _ = spline(t[between])
            return np.degrees(2 * np.arccos(np.abs(np.sum(q * truth[between], -1)).clip(0, 1))).mean()

        c2 = kinspline.Spline(t[keys], noisy[keys], origin[keys], preset="c2")
        assert error(default) < error(c2), (seed, error(default), error(c2))
