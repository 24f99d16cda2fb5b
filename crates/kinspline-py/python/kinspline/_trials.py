"""``kinspline.map_trials``: one function over many independent trials on Dask.

A lab study is thousands of independent trials. Dask's distributed scheduler
(``dask.distributed``) runs the same code on a ``LocalCluster`` on a laptop and on a real
multi-machine cluster (``Client("tcp://scheduler:8786")``); kinspline adds no scheduler of its
own, only the batching of small trials into tasks and the ordering of the results.
"""

from __future__ import annotations

from typing import Any, Callable, Iterable, List, Optional, Sequence, TypeVar

T = TypeVar("T")
R = TypeVar("R")


def _run_batch(function: Callable[[Any], Any], batch: Sequence[Any]) -> List[Any]:
    return [function(trial) for trial in batch]


def map_trials(
    function: Callable[[T], R],
    trials: Iterable[T],
    client: Optional[Any] = None,
    batch_size: int = 1,
) -> List[R]:
    """Run ``function`` over every trial on a Dask cluster; the results in the trials' order.

    Parameters
    ----------
    function : callable
        Called once per trial, on a worker: e.g. read a file, build a :class:`kinspline.Spline`,
        evaluate it and return arrays or a small summary. It and the trials must pickle
        (``kinspline.Spline`` does, as its keys and options).
    trials : iterable
        The trials: file paths (readable by every worker) or in-memory keys.
    client : dask.distributed.Client, optional
        The cluster to use; by default the current client (``dask.distributed.get_client()``),
        e.g. the one made by ``Client(LocalCluster())`` or ``Client("tcp://host:8786")``.
    batch_size : int, default 1
        Trials per Dask task: small trials (milliseconds each) run faster in batches of tens
        to hundreds, which spare the scheduler one task per trial.

    Returns
    -------
    list
        ``[function(trial) for trial in trials]``, computed on the cluster. The first
        exception raised by ``function`` is re-raised here (with Dask's remote traceback).

    Examples
    --------
    >>> from dask.distributed import Client, LocalCluster          # doctest: +SKIP
    >>> with Client(LocalCluster(n_workers=4)) as client:           # doctest: +SKIP
    ...     results = kinspline.map_trials(process, paths, client, batch_size=50)
    """
    if batch_size < 1:
        raise ValueError(f"batch_size={batch_size}: must be at least 1")
    if client is None:
        from dask.distributed import get_client

        try:
            client = get_client()
        except ValueError as e:
            raise ValueError(
                "map_trials needs a dask.distributed Client: pass client=, or create one first "
                "(e.g. Client(LocalCluster()))"
            ) from e
    trials = list(trials)
    batches = [trials[i : i + batch_size] for i in range(0, len(trials), batch_size)]
    futures = client.map(_run_batch, [function] * len(batches), batches, pure=False)
    results: List[R] = []
    for part in client.gather(futures):
        results.extend(part)
    return results
