"""Sweeps on a Dask cluster (dask.distributed): the points of a Grid (or a list of Gait) cut into
batches of whole warm-start chains, solved by whatever workers the scheduler has, and gathered
back in grid order (docs/distributed.md).

    import bopbop, bopbop.distributed
    table = bopbop.distributed.sweep(grid)                     # a local cluster of this machine's cores
    table = bopbop.distributed.sweep(grid, "tcp://host:8786")  # the workers of that scheduler
    table = bopbop.distributed.sweep(grid, client)             # a dask.distributed.Client of yours

The result equals bopbop.sweep(grid) point by point: a batch is a whole number of the engine's
warm-start chains (WARM_CHAIN gaits), so every gait is solved from the same neighbour on any
number of workers. A worker lost in the middle costs only the batches it held: the scheduler
gives them to another worker.
"""
import contextlib
import functools
import os

import distributed

from . import _bopbop
from ._sweep import Sweep, gaits_of

BATCH = 2 * _bopbop.WARM_CHAIN
"""Gaits per task by default: about 0.1 s of solving on one core (3 to 6 ms a gait), against
Dask's cost per task of about a millisecond (scheduling, sending 32 gaits and their summaries):
about 1 % (docs/performance.md measures it)."""


def batch_size(batch=None):
    """`batch` (None: BATCH) rounded up to a whole number of warm-start chains."""
    chain = _bopbop.WARM_CHAIN
    if batch is None:
        return BATCH
    if not isinstance(batch, int) or isinstance(batch, bool) or batch < 1:
        error = _bopbop.ParameterError("batch must be a whole number of gaits, at least 1, got %r" % (batch,))
        error.field = "batch"
        raise error
    return -(-batch // chain) * chain


def model_path(model):
    """What a worker loads: None for the reference robot (each worker has its own copy, in its
    package), else the path of a models folder or a URDF as the workers see it."""
    if model is None or isinstance(model, str):
        return model
    return None if model.path == _bopbop.Model().path else model.path


@contextlib.contextmanager
def connect(scheduler=None):
    """A Client: of a new local cluster of this machine's cores (None: one single-threaded worker
    process per core, closed at the end), of the scheduler at an address ("tcp://host:8786"), or
    the Client given (left open)."""
    if isinstance(scheduler, distributed.Client):
        yield scheduler
        return
    if scheduler is not None:
        with distributed.Client(scheduler, timeout="30s") as client:
            yield client
        return
    package_parent = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    path = os.pathsep.join(p for p in (package_parent, os.environ.get("PYTHONPATH")) if p)
    with distributed.LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                                  dashboard_address=None, env={"PYTHONPATH": path}) as cluster:
        with distributed.Client(cluster) as client:
            yield client


@functools.lru_cache(maxsize=4)
def worker_model(path):
    """The robot a worker solves on, loaded once per worker process."""
    return _bopbop.Model(path)


def solve_batch(gaits, rate, model):
    """A task, on a worker: one batch on one thread (a worker's other threads take other batches,
    the GIL released)."""
    return _bopbop.solve_many(gaits, jobs=1, rate=rate, model=worker_model(model))


def sweep(gaits, scheduler=None, *, batch=None, rate=250.0, model=None, progress=None):
    """Solves a Grid (or a list of Gait) on a Dask cluster: `scheduler` None (a local cluster of
    this machine's cores), an address or a Client (see connect()). `batch` gaits per task (None:
    BATCH; rounded up to whole warm-start chains), samples at `rate` Hz (the summaries come back,
    not the samples), on `model` (None: the reference robot; else a bopbop.Model or a path that
    the workers can read). `progress(done, total)` is called as batches come back. Returns the
    Sweep bopbop.sweep() would."""
    points, grid = gaits_of(gaits)
    _bopbop.solve_many([], rate=rate)  # a bad rate is refused here, not by every worker
    size = batch_size(batch)
    batches = [points[i:i + size] for i in range(0, len(points), size)]
    solved = [None] * len(batches)
    with connect(scheduler) as client:
        futures = client.map(solve_batch, batches, rate=rate, model=model_path(model), pure=False)
        where = {future.key: i for i, future in enumerate(futures)}
        done = 0
        for future in distributed.as_completed(futures):
            i = where[future.key]
            solved[i] = future.result()
            done += len(batches[i])
            if progress:
                progress(done, len(points))
    return Sweep([p for batch_points in solved for p in batch_points], grid)
