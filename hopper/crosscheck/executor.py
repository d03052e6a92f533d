"""Where a sweep's DEM runs go: a pool of local worker processes (the default) or a Dask cluster.

Both are `concurrent.futures` executors, so the sweep submits its points and collects them as they finish in the
same way: a point that raises a HopperError comes back as that error, Ctrl-C cancels what has not started.
On the local pool it also interrupts the running points, which save their checkpoints.

* local: `jobs` spawned processes (numba's kernels are not fork-safe), each ending itself when the sweep process
  is gone, and interrupting its point when the sweep stops (hopper.crosscheck.points.watch_sweep);
* Dask (`--scheduler ADDRESS`, the optional extra `hopper[dask]`): the points run on the workers of an existing
  `dask.distributed` cluster, through `Client.get_executor`. The workers write each point's checkpoint where the
  sweep's output directory is, so on several machines that directory must be on a file system they share; a
  worker must have the same hopper version installed. Ctrl-C cancels the points not yet started; one already
  running on a worker may run on there (Dask does not interrupt a running task), and a rerun resumes it from its
  checkpoint.
"""
from __future__ import annotations

import concurrent.futures as cf
import contextlib
import multiprocessing
import os
from collections.abc import Iterator

from hopper.crosscheck import points
from hopper.errors import InvalidInput

#: seconds to wait for a Dask scheduler to answer before the address is refused
CONNECT_TIMEOUT = 10.0


@contextlib.contextmanager
def local_pool(jobs: int, tasks: int) -> Iterator[cf.Executor]:
    """min(jobs, tasks) spawned worker processes. On an exception (Ctrl-C included) the running points are
    interrupted and save their checkpoints, the waiting ones are cancelled or, if already handed to a worker, not
    started (points.watch_sweep), and then it is raised."""
    context = multiprocessing.get_context("spawn")
    stop = context.Event()
    with cf.ProcessPoolExecutor(max_workers=max(1, min(jobs, tasks)), mp_context=context,
                                initializer=points.watch_sweep, initargs=(os.getpid(), stop)) as pool:
        try:
            yield pool
        except BaseException:
            stop.set()
            pool.shutdown(wait=True, cancel_futures=True)
            raise


@contextlib.contextmanager
def dask_pool(scheduler) -> Iterator[cf.Executor]:
    """The executor of a Dask cluster at `scheduler` (an address such as tcp://host:8786, or a cluster object);
    InvalidInput if dask.distributed is not installed or the scheduler does not answer. On an exception the points
    not yet finished are cancelled."""
    try:
        from distributed import Client
    except ImportError:
        raise InvalidInput("--scheduler needs dask.distributed (pip install 'hopper[dask]')") from None
    try:
        client = Client(scheduler, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InvalidInput(f"--scheduler {scheduler!r}: no Dask scheduler answers there ({exc})") from None
    pool = client.get_executor(pure=False)
    try:
        yield pool
    except BaseException:
        pool.shutdown(wait=False)
        raise
    finally:
        client.close()


def pool_for(jobs: int, tasks: int, scheduler=None) -> contextlib.AbstractContextManager[cf.Executor]:
    """The Dask cluster at `scheduler` if one is given, else the local pool of `jobs` processes."""
    return dask_pool(scheduler) if scheduler is not None else local_pool(jobs, tasks)
