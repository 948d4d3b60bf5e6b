"""Where the tasks of a study run: local worker processes or a Dask distributed cluster.

A *task* is a list of ``(key, params)``; :func:`run_chunk` computes it and
returns store rows. Only the coordinating process writes to the store.

Local workers never outlive the coordinator, however it ends (Ctrl-C, SIGTERM,
SIGKILL, a crash): each worker, when it starts, asks the Linux kernel to kill
it when its parent dies (``prctl(PR_SET_PDEATHSIG, SIGKILL)``) and, on every
platform, watches its parent from a thread (the ``multiprocessing`` parent
sentinel, a pipe that reads end-of-file when the coordinator is gone) and exits
then. The multiprocessing resource tracker ends by itself once the
coordinator and the workers are gone.
"""

from __future__ import annotations

import itertools
import os
import re
import signal
import socket
import sys
import threading
import time

from ...errors import InputError
from .kinds import run_case

CONNECT_TIMEOUT = 5.0
"""Seconds allowed to reach a Dask scheduler before the study is refused."""

_ADDRESS = re.compile(
    r"^(?:(?P<scheme>tcp|tls|ws|wss)://)?"
    r"(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):(?P<port>\d{1,5})$"
)


def run_chunk(kind: str, items: list, limits: dict | None = None) -> list:
    """Worker task: compute ``[(key, params), ...]`` within the cost ``limits``; returns
    store rows ``(key, params, results, elapsed, error)``.

    Failures are returned (not raised) so one bad case does not lose the chunk.
    """
    out = []
    for key, params in items:
        t0 = time.perf_counter()
        try:
            res = run_case(kind, params, limits)
            out.append((key, params, res, time.perf_counter() - t0, None))
        except Exception as exc:  # noqa: BLE001 - reported and stored as a failure
            out.append(
                (key, params, None, time.perf_counter() - t0, f"{type(exc).__name__}: {exc}")
            )
    return out


# ---------------------------------------------------------------------------
# local processes
# ---------------------------------------------------------------------------
def _kernel_death_signal() -> None:
    """Linux: SIGKILL this process when its parent dies (no-op where unavailable)."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):  # pragma: no cover - no prctl in this libc
        pass


def _exit_with_parent(parent_pid: int) -> None:
    import multiprocessing as mp

    parent = mp.parent_process()
    if parent is not None:
        parent.join()  # returns when the coordinator is gone
    else:  # pragma: no cover - not started by multiprocessing
        while os.getppid() == parent_pid:
            time.sleep(0.5)
    os._exit(1)


def guard_worker(parent_pid: int) -> None:
    """Initializer of each local worker: end it when the coordinator ``parent_pid`` ends."""
    if sys.platform.startswith("linux"):
        _kernel_death_signal()
    if os.getppid() != parent_pid:  # the coordinator died before the guard was set
        os._exit(1)
    threading.Thread(
        target=_exit_with_parent, args=(parent_pid,), name="parent-watch", daemon=True
    ).start()


def _stop_workers(pool, processes) -> None:
    """Cancel what is queued and end the workers now (not after their current case)."""
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        if p.is_alive():
            p.terminate()
    for p in processes:
        p.join(timeout=5.0)


def run_processes(kind, tasks, n_workers, finished, limits=None) -> str:
    """Run ``tasks`` on ``n_workers`` spawned local processes; ``finished(rows)`` per task."""
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    ctx = mp.get_context("spawn")  # no fork of a threaded parent (numba, dask)
    n = min(n_workers, len(tasks))
    pending = iter(tasks)
    pool = ProcessPoolExecutor(
        max_workers=n, mp_context=ctx, initializer=guard_worker, initargs=(os.getpid(),)
    )
    running = set()
    try:
        for t in itertools.islice(pending, 2 * n):
            running.add(pool.submit(run_chunk, kind, t, limits))
        while running:
            ready, running = wait(running, return_when=FIRST_COMPLETED)
            for f in ready:
                finished(f.result())
                nxt = next(pending, None)
                if nxt is not None:
                    running.add(pool.submit(run_chunk, kind, nxt, limits))
    except BaseException:
        for f in running:
            f.cancel()
        # the executor has no public list of its processes (Python < 3.14)
        _stop_workers(pool, list((getattr(pool, "_processes", None) or {}).values()))
        raise
    pool.shutdown(wait=True)
    return f"processes({n})"


# ---------------------------------------------------------------------------
# Dask distributed
# ---------------------------------------------------------------------------
def scheduler_address(address) -> str:
    """``address`` if it has the form of a scheduler address (``tcp://host:port``,
    ``host:port``, also ``tls://``, ``ws://``, ``wss://``, ``inproc://``), else InputError."""
    if not isinstance(address, str) or not address.strip():
        raise InputError(
            "scheduler", f"expected an address such as tcp://host:8786, got {address!r}"
        )
    a = address.strip()
    if a.startswith("inproc://"):
        return a
    if not _ADDRESS.match(a):
        raise InputError(
            "scheduler", f"{address!r} is not a scheduler address (expected tcp://host:port)"
        )
    _port(a)
    return a


def _port(address: str) -> tuple[str, int]:
    m = _ADDRESS.match(address)
    host, port = m["host"].strip("[]"), int(m["port"])
    if not 0 < port < 65536:
        raise InputError("scheduler", f"{address!r}: port {port} is not in 1..65535")
    return host, port


def _reachable(address: str, timeout: float) -> None:
    """Open and close a TCP connection to the scheduler, or InputError within ``timeout``."""
    host, port = _port(address)
    try:
        with socket.create_connection((host, port), timeout=timeout):
            pass
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        if isinstance(exc, TimeoutError):
            reason = f"no answer within {timeout:g} s"
        raise InputError("scheduler", f"cannot reach {address!r}: {reason}") from None


def _identify(address: str, timeout: float) -> None:
    """Ask the server at ``address`` who it is, all within ``timeout`` seconds; InputError
    unless a Dask scheduler answers (the client's own handshake waits without a bound)."""
    import asyncio

    async def identity():
        from distributed.comm import connect

        comm = await connect(address, timeout=timeout)
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            comm.abort()

    outcome = {}

    def ask():  # a thread of its own: no event loop of the caller is touched
        try:
            outcome["reply"] = asyncio.run(asyncio.wait_for(identity(), timeout))
        except BaseException as exc:  # noqa: BLE001 - turned into one line below
            outcome["error"] = exc

    t = threading.Thread(target=ask, name="scheduler-probe", daemon=True)
    t.start()
    t.join(timeout + 2.0)
    reply = outcome.get("reply")
    if isinstance(reply, dict) and reply.get("type") == "Scheduler":
        return
    exc = outcome.get("error")
    if t.is_alive() or isinstance(exc, (TimeoutError, asyncio.TimeoutError)):
        reason = f"no answer from a Dask scheduler within {timeout:g} s"
    elif exc is not None:
        reason = f"not a Dask scheduler ({type(exc).__name__}: {exc})"[:200]
    else:
        reason = "the server there is not a Dask scheduler"
    raise InputError("scheduler", f"cannot connect to {address!r}: {reason}")


def connect(scheduler, timeout: float = CONNECT_TIMEOUT):
    """``(client, own)``: a connected ``distributed.Client`` and whether this call made it.

    A bad address, a server that does not answer or one that is not a Dask
    scheduler is refused within about ``timeout`` seconds.
    """
    try:
        from distributed import Client
    except ImportError:
        raise InputError("scheduler", "a Dask cluster needs dask.distributed, which this installation "
                         "lacks: pip install 'trainbridge[cluster]'") from None
    if isinstance(scheduler, Client):
        return scheduler, False
    address = scheduler_address(scheduler)
    if not address.startswith("inproc://"):
        _reachable(address, timeout)
        _identify(address, timeout)
    try:
        client = Client(address, timeout=timeout, set_as_default=False)
    except Exception as exc:  # noqa: BLE001 - any failure to connect is one line
        raise InputError("scheduler", f"cannot connect to {address!r}: {exc}") from None
    return client, True


def run_dask(kind, tasks, scheduler, finished, limits=None) -> str:
    """Run ``tasks`` on a Dask cluster (address or client); ``finished(rows)`` per task."""
    client, own = connect(scheduler)  # first: it refuses an installation without Dask
    from distributed import as_completed

    try:
        futures = [client.submit(run_chunk, kind, t, limits, pure=False) for t in tasks]
        try:
            for fut in as_completed(futures, loop=client.loop):
                finished(fut.result())
        except BaseException:
            client.cancel(futures)
            raise
        address = client.scheduler.address if client.scheduler else str(scheduler)
    finally:
        if own:
            client.close()
    return f"dask({address})"
