"""Many independent evaluations: in this process, on local processes, or on a Dask cluster.

Every design study (sweep, DOE, optimisation population) is a map of one
function over design points. :func:`evaluate_all` runs that map on

- ``"serial"`` (or ``1``): this process, one point after the other;
- ``None`` / ``"processes"`` (the default) or an ``int`` n: a
  :class:`concurrent.futures.ProcessPoolExecutor` with one worker per core
  (or n), created for the call and shut down after it; the workers are
  spawned interpreters with single-threaded BLAS (a worker's start-up costs
  about a second: for a handful of points ``"serial"`` is faster);
- a :class:`concurrent.futures.Executor` the caller owns (kept open);
- a Dask ``distributed.Client`` (anything with ``submit``, ``gather`` and
  ``scatter``): the points go to its workers; dask is not a dependency,
  only duck-typed here.

The function and the points must pickle for the parallel executors: use
module-level functions, or instances of module-level classes such as
:class:`spindlekit.design.sweep.Evaluation`.
"""

from __future__ import annotations

import math
import multiprocessing
import os
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from typing import Any, Callable, Iterator, Sequence

from spindlekit.errors import ParameterError
from spindlekit.progress import Progress, ProgressArgument, reporting

#: Chunks per worker: enough to balance the load, few enough to keep the messaging cheap.
CHUNKS_PER_WORKER = 8
#: Workers are fresh interpreters: forking a process whose OpenMP runtime (numba's
#: compiled kernels) is running is unsafe.
_SPAWN = multiprocessing.get_context("spawn")
_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def is_dask_client(executor: Any) -> bool:
    """Whether ``executor`` looks like a Dask distributed client."""
    return all(hasattr(executor, name) for name in ("submit", "gather", "scatter"))


def worker_count(executor: Any) -> int:
    """How many evaluations the executor runs at once (1 for serial)."""
    if executor == "serial":
        return 1
    if executor is None or executor == "processes":
        return os.cpu_count() or 1
    if isinstance(executor, int) and not isinstance(executor, bool):
        return executor
    if is_dask_client(executor):
        workers = executor.scheduler_info().get("workers", {})
        return max(1, sum(w.get("nthreads", 1) for w in workers.values()))
    return getattr(executor, "_max_workers", os.cpu_count() or 1)


def _check(executor: Any) -> None:
    if executor is None or executor in ("serial", "processes"):
        return
    if isinstance(executor, int) and not isinstance(executor, bool):
        if executor < 1:
            raise ParameterError(f"evaluate_all: parameter 'executor' as a process count must be >= 1, got {executor}")
        return
    if isinstance(executor, Executor) or is_dask_client(executor):
        return
    raise ParameterError("evaluate_all: parameter 'executor' must be None, 'serial', 'processes', a process count, a "
                         f"concurrent.futures.Executor or a dask.distributed Client, got {executor!r}")


def _run_chunk(function: Callable[[Any], Any], chunk: Sequence[Any]) -> list:
    return [function(item) for item in chunk]


def _chunks(items: Sequence[Any], workers: int) -> list[tuple[int, Sequence[Any]]]:
    size = max(1, math.ceil(len(items) / (workers * CHUNKS_PER_WORKER)))
    return [(start, items[start:start + size]) for start in range(0, len(items), size)]


def _on_futures(executor: Executor, function, items, workers: int, progress: Progress | None) -> list:
    results: list = [None] * len(items)
    futures = {executor.submit(_run_chunk, function, chunk): (start, len(chunk))
               for start, chunk in _chunks(items, workers)}
    done = 0
    for future in as_completed(futures):
        start, n = futures[future]
        results[start:start + n] = future.result()
        done += n
        if progress is not None:
            progress(done, len(items))
    return results


def _on_dask(client, function, items, workers: int, progress: Progress | None) -> list:
    from distributed import as_completed as dask_completed  # the client's own package

    chunks = _chunks(items, workers)
    futures = [client.submit(_run_chunk, function, chunk, pure=False) for _, chunk in chunks]
    where = {f.key: (start, len(chunk)) for f, (start, chunk) in zip(futures, chunks)}
    results: list = [None] * len(items)
    done = 0
    for future in dask_completed(futures):
        start, n = where[future.key]
        results[start:start + n] = future.result()
        done += n
        if progress is not None:
            progress(done, len(items))
    return results


@contextmanager
def opened(executor: Any = None, n_items: int | None = None) -> Iterator[Any]:
    """The executor to submit to: ``"serial"``, the caller's ``Executor``/client, or a process pool opened here.

    A pool opened here is shut down when the block ends. With one worker, or
    a single item, it is ``"serial"``: a process pool would only add its
    start-up time.
    """
    _check(executor)
    if executor == "serial" or isinstance(executor, Executor) or is_dask_client(executor):
        yield executor
        return
    workers = worker_count(executor)
    if workers == 1 or n_items == 1:
        yield "serial"
        return
    with _single_threaded_children(), ProcessPoolExecutor(max_workers=workers, mp_context=_SPAWN) as pool:
        yield pool


@contextmanager
def _single_threaded_children() -> Iterator[None]:
    """Start the workers with one BLAS/OpenMP thread each (unless the user chose a count).

    The evaluations are small dense problems: they gain nothing from
    threaded BLAS, and threads of several workers would fight over the cores.
    """
    saved = {name: os.environ.get(name) for name in _THREAD_VARIABLES}
    for name in _THREAD_VARIABLES:
        os.environ.setdefault(name, "1")
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def _serial(function, items, progress: Progress | None) -> list:
    out = []
    for k, item in enumerate(items, 1):
        out.append(function(item))
        if progress is not None:
            progress(k, len(items))
    return out


def _submit(executor: Any, function, items: list, progress: Progress | None) -> list:
    if executor == "serial":
        return _serial(function, items, progress)
    workers = worker_count(executor)
    if is_dask_client(executor):
        return _on_dask(executor, function, items, workers, progress)
    return _on_futures(executor, function, items, workers, progress)


def evaluate_all(function: Callable[[Any], Any], items: Sequence[Any], executor: Any = None,
                 progress: ProgressArgument = None) -> list:
    """``[function(item) for item in items]``, in order, on the chosen executor.

    Parameters
    ----------
    function
        A picklable callable of one argument.
    items
        The arguments.
    executor
        Where to run (see the module notes): ``None``/``"processes"``,
        ``"serial"``, a process count, an ``Executor`` or a Dask ``Client``.
    progress
        ``True`` for a progress bar, or a callable called as
        ``progress(done, total)`` as results come in (:mod:`spindlekit.progress`).

    Examples
    --------
    >>> import math
    >>> from spindlekit.design import evaluate_all
    >>> calls = []
    >>> evaluate_all(math.sqrt, [1.0, 4.0, 9.0], "serial", progress=lambda done, total: calls.append((done, total)))
    [1.0, 2.0, 3.0]
    >>> calls
    [(1, 3), (2, 3), (3, 3)]
    """
    items = list(items)
    if not items:
        _check(executor)
        return []
    with reporting("evaluate_all", progress, "designs") as report, opened(executor, len(items)) as where:
        return _submit(where, function, items, report)


class ParallelMap:
    """A map-like callable over one executor kept open between calls.

    For ``scipy.optimize.differential_evolution(workers=...)``: each
    generation is one call. Use it as a context manager; a process pool it
    opened is shut down on exit.
    """

    def __init__(self, executor: Any = None):
        self._context = opened(executor)
        self.executor = None

    def __enter__(self) -> "ParallelMap":
        self.executor = self._context.__enter__()
        return self

    def __exit__(self, *exc) -> None:
        self._context.__exit__(*exc)
        self.executor = None

    @property
    def serial(self) -> bool:
        return self.executor == "serial"

    def __call__(self, function: Callable[[Any], Any], items) -> list:
        if self.executor is None:
            raise ParameterError("ParallelMap: use it inside a 'with' block")
        return _submit(self.executor, function, list(items), None)
