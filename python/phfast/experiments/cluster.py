"""Where a study runs: a local pool of spawned processes, or a Dask cluster.

Every study (:func:`~.sweeps.sweep`, :func:`~.paper.run_paper`,
:func:`~.sensitivity.sensitivity`, :func:`~.continuity.continuity_study`,
:func:`~.swarm_study.swarm_study`) takes any ``concurrent.futures.Executor``
and gives the same numbers whichever runs it: its tasks are independent
plans of picklable values, gathered in their submission order.
:func:`dask_executor` connects to a Dask scheduler (the optional extra
``phfast[dask]``)."""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Executor, ProcessPoolExecutor
from contextlib import contextmanager
from typing import Any

from .. import args as v
from ..errors import InvalidInputError

__all__ = ["DASK_HINT", "CONNECT_TIMEOUT", "dask_executor", "process_pool", "abort_pool", "check_where", "task_map"]

#: ``map(fn, *iterables)``: results in the order of the tasks.
Mapper = Callable[..., Iterable[Any]]

#: How to install the Dask extra.
DASK_HINT = "pip install 'phfast[dask]'"
#: Seconds to wait for a Dask scheduler before giving up on its address.
CONNECT_TIMEOUT = 10.0


@contextmanager
def dask_executor(address: str, timeout: float | None = None) -> Iterator[Executor]:
    """A ``concurrent.futures.Executor`` on the Dask cluster whose scheduler
    listens at ``address`` (e.g. ``"tcp://host:8786"``):
    ``distributed.Client(address).get_executor()``, the client closed on
    exit. The workers need phfast installed. ``ImportError`` naming the
    extra ``phfast[dask]`` without ``distributed``; ``InvalidInputError``
    (a ``ValueError``) when no scheduler answers at ``address`` within
    ``timeout`` seconds (default :data:`CONNECT_TIMEOUT`)."""
    if not isinstance(address, str) or not address.strip():
        raise TypeError(f"address must be a Dask scheduler address such as 'tcp://host:8786', got {v.describe(address)}")
    wait = v.real(CONNECT_TIMEOUT if timeout is None else timeout, "timeout", lo=0.0, lo_open=True, hi=3600.0, unit="s")
    try:
        import distributed
    except ImportError:
        raise ImportError(f"running on a Dask cluster needs Dask's distributed package: {DASK_HINT}") from None
    try:
        client = distributed.Client(address, timeout=wait, set_as_default=False)
    except Exception as e:  # OSError, TimeoutError, ValueError (a malformed address), ...
        why = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise InvalidInputError(f"no Dask scheduler answers at {address!r}: {why}") from None
    try:
        yield client.get_executor()
    finally:
        client.close()


def _worker_init() -> None:
    """Workers leave Ctrl-C to the parent (which cancels the study): no
    traceback from every worker."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def process_pool(workers: int) -> ProcessPoolExecutor:
    """A pool of ``workers`` spawned processes for studies (spawned, not
    forked: a fork would copy the Rust thread pool's state, not its threads)."""
    n = int(v.check_count(workers, "workers", 1, maximum=v.MAX_WORKERS) or 1)
    return ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"), initializer=_worker_init)


def abort_pool(pool: Executor) -> None:
    """Stops a pool at once (an interrupt or an error): pending tasks are
    cancelled and a process pool's workers are terminated, not waited for."""
    # The workers first: the pool's manager thread then sees them gone,
    # fails what was left and ends, so the shutdown below returns at once.
    # Called while an exception (Ctrl-C) is in flight: it never raises.
    for proc in list((getattr(pool, "_processes", None) or {}).values()):
        try:
            proc.terminate()
        except Exception:  # already gone
            pass
    try:
        pool.shutdown(wait=True, cancel_futures=True)
    except Exception:
        pass


def check_where(workers: Any, executor: Any) -> int:
    """A study's ``workers`` (1 to :data:`~phfast.args.MAX_WORKERS`) and
    ``executor`` (a ``concurrent.futures.Executor`` or None), validated."""
    n = int(v.check_count(workers, "workers", 1, maximum=v.MAX_WORKERS) or 1)
    if executor is not None and not isinstance(executor, Executor):
        raise TypeError(f"executor must be a concurrent.futures.Executor or None, got {v.describe(executor)}")
    return n


@contextmanager
def task_map(workers: int, executor: Executor | None, tasks: int) -> Iterator[Mapper]:
    """The ``map`` a study runs its ``tasks`` independent tasks with:
    ``executor.map`` if given (left open), else a pool of ``workers``
    spawned processes (shut down after; stopped at once on an error or
    Ctrl-C), else (``workers=1`` or one task) the built-in ``map`` in this
    process. Results come in task order whichever runs them."""
    own = None
    if executor is None and workers > 1 and tasks > 1:
        own = executor = process_pool(workers)
    try:
        yield map if executor is None else executor.map
    except BaseException:  # Ctrl-C, an error in a task: stop the own pool at once
        if own is not None:
            abort_pool(own)
            own = None
        raise
    finally:
        if own is not None:
            own.shutdown(cancel_futures=True)
