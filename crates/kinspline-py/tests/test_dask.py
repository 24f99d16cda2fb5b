"""`kinspline.map_trials` on a Dask LocalCluster: 240 generated trials, results equal to the
serial run bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

import kinspline
from conftest import random_keys

TRIALS = 240


def process(trial):
    """A typical trial: default spline, 100 Hz with velocities, the trial's seed returned."""
    seed, times, q, d = trial
    s = kinspline.Spline(times, q, d)
    grid = np.arange(times[0], times[-1], 0.01)
    quat, trans = s(grid)
    w, _, v = s.velocities(grid)
    return seed, s.choice["name"], quat, trans, w, v


def trials():
    out = []
    for seed in range(TRIALS):
        t, q, d = random_keys(8 + seed % 17, seed=seed)
        out.append((seed, t, q, d))
    return out


def test_map_trials_on_a_local_cluster_equals_the_serial_run():
    distributed = pytest.importorskip("dask.distributed")
    data = trials()
    serial = [process(x) for x in data]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            parallel = kinspline.map_trials(process, data, client, batch_size=16)
            one_by_one = kinspline.map_trials(process, data[:20])  # the current client
    assert len(parallel) == TRIALS
    for a, b in zip(serial, parallel):
        assert a[0] == b[0] and a[1] == b[1]
        for x, y in zip(a[2:], b[2:]):
            assert np.array_equal(x, y)
    assert [r[0] for r in one_by_one] == list(range(20))


def test_map_trials_needs_a_client():
    pytest.importorskip("dask.distributed")
    with pytest.raises(ValueError, match="Client"):
        kinspline.map_trials(process, trials()[:2])
    with pytest.raises(ValueError, match="batch_size"):
        kinspline.map_trials(process, [], client=object(), batch_size=0)


def test_splines_pickle_to_workers():
    distributed = pytest.importorskip("dask.distributed")
    t, q, d = random_keys(12, seed=1)
    s = kinspline.Spline(t, q, d, preset="paper")
    grid = np.linspace(t[0], t[-1], 50)
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None) as client:
        future = client.submit(lambda spline: spline(grid), s)
        quat, trans = future.result()
    assert np.array_equal(quat, s(grid)[0]) and np.array_equal(trans, s(grid)[1])
