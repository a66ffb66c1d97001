"""Where the trials of a sweep run: a local process pool, or Ray for more than one machine.

A backend takes a picklable function and a list of tasks and yields ``(task, outcome)`` as
trials finish, in any order; the outcome is the function's return value, or the exception
if the worker itself died (the trial function records its own errors and does not raise).

* ``LocalBackend``: ``concurrent.futures.ProcessPoolExecutor`` with the ``spawn`` start
  method (no inherited threads or locks from the driver), one trial per worker, each worker
  limited to ``threads`` BLAS/OpenMP/torch threads so parallel trials do not fight for cores.
  Stopped, it ends every worker and the processes they started (``stop_workers``).
* ``SerialBackend``: in this process, one trial after another (tests, debugging).
* ``RayBackend``: each trial is a Ray task with ``num_cpus=cpus_per_trial``; connects to a
  running cluster at ``address`` or starts a local Ray instance. Ray is an optional extra.
  On a multi-node cluster the sweep folder must be on a filesystem all nodes share, and
  every node needs dronesearch installed. A trial whose node died runs again from its
  checkpoint; a lost head ends the run in one line (``sweeps/cluster.py``).
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing
import os
import re
import signal
import socket
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from multiprocessing.connection import wait as mp_wait
from typing import Any, Protocol, TypeVar

from dronesearch.experiment.errors import UserError
from dronesearch.sweeps import cluster

T = TypeVar("T")
BACKENDS = ("local", "ray", "serial")
RAY_INSTALL_HINT = (
    "the ray backend needs Ray, an optional extra: pip install 'dronesearch[ray]' "
    "(or `pip install .[ray]` in a checkout)"
)
_THREAD_VARS = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS", "NUMEXPR_NUM_THREADS")


class Backend(Protocol):
    """Runs ``fn`` over tasks, yielding each task with its result (or the worker's error)."""

    name: str

    @property
    def threads(self) -> int | None:
        """Threads each trial may use (its CPU reservation); None: the process's own.

        None for in-process trials. A trial's ``train.torch_threads`` is capped at it
        (``cap_torch_threads``).
        """
        ...

    def run(
        self, fn: Callable[[T], dict[str, Any]], tasks: Sequence[T]
    ) -> Iterator[tuple[T, dict[str, Any] | BaseException]]:
        """Yield ``(task, fn(task))`` as trials finish; an exception if the worker died."""
        ...


def thread_env(threads: int) -> dict[str, str]:
    """Environment variables that cap the native thread pools of numpy and torch."""
    return dict.fromkeys(_THREAD_VARS, str(threads))


def cap_torch_threads(config: dict[str, Any], threads: int | None) -> dict[str, Any]:
    """``config`` (a resolved experiment config as a dict) with ``train.torch_threads`` capped.

    Why: torch spin-waits for its threads, so two trials of 2 threads each on 2 cores run
    about 9x slower than two of 1 thread each (``docs/LOCKSTEP.md``, "Torch threads").
    A trial gets at most the threads its CPU reservation allows; the cap is written into the
    trial's own config, so the trial's ``config.yaml`` says how it ran and repeats it (the
    thread count changes an update's last bits: a 1-thread trial of a 2-thread config is
    another run than ``dronesearch train`` of that config).
    """
    train = config.get("train") or {}
    if threads is None or train.get("torch_threads", 1) <= threads:
        return config
    return {**config, "train": {**train, "torch_threads": threads}}


def limit_threads(threads: int) -> None:
    """Start a pool worker: cap its native thread pools; keep terminal signals away.

    Torch reads the thread variables when imported; the trainer also calls
    ``torch.set_num_threads(train.torch_threads)``, and if torch is already imported here it
    is capped now too. The worker leaves the terminal's process group and ignores SIGINT
    while idle, so a Ctrl-C reaches only the sweep's driver, which then stops each worker
    exactly once (``stop_workers``); a training run installs its own handler meanwhile.
    """
    os.setpgrp()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.environ.update(thread_env(threads))
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.set_num_threads(threads)


STOP_GRACE_S = 60.0
"""How long a stopped driver waits for its workers to checkpoint and exit before killing them."""


def stop_workers(pool: ProcessPoolExecutor, grace_s: float | None = None) -> None:
    """Stop every worker of ``pool`` and whatever they started, before the driver goes on.

    Each live worker gets one SIGINT (a training run checkpoints on it and stops); the pool
    is told to shut down, and the workers get ``grace_s`` seconds (default
    ``STOP_GRACE_S``) to exit. Then each
    worker's process group (a worker leads its own, ``limit_threads``) is killed: a worker
    still running (it ignored the SIGINT while starting up, or hangs) and any process a
    worker started. A second stop signal meanwhile ends the wait at once. Why: the pool's
    own shutdown waits only for the trials it knows about, and a signal that lands in one
    of its threads can leave the driver gone and a worker behind.
    """
    procs = [p for p in list((getattr(pool, "_processes", None) or {}).values()) if p.pid]
    for proc in procs:  # no public API for the pool's processes
        if proc.is_alive():
            with contextlib.suppress(ProcessLookupError):
                os.kill(proc.pid, signal.SIGINT)
    manager = getattr(pool, "_executor_manager_thread", None)
    pool.shutdown(wait=False, cancel_futures=True)  # idle workers get their sentinel
    deadline = time.monotonic() + (STOP_GRACE_S if grace_s is None else grace_s)
    try:
        waiting = [p.sentinel for p in procs]
        while waiting and time.monotonic() < deadline:
            ready = mp_wait(waiting, timeout=min(0.5, max(0.0, deadline - time.monotonic())))
            waiting = [s for s in waiting if s not in ready]
    except KeyboardInterrupt:  # a second signal: no more waiting
        pass
    finally:
        for proc in procs:
            _kill_group(proc.pid)
    if manager is not None:  # it notices the killed workers and ends
        manager.join(timeout=10.0)


def _kill_group(pgid: int) -> None:
    """SIGKILL the process group ``pgid`` (a worker and its children), retried on a signal."""
    while True:
        try:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(pgid, signal.SIGKILL)
            return
        except KeyboardInterrupt:  # one more signal: the kill still has to happen
            continue


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


class SerialBackend:
    """Trials one after another in this process: for tests and for debugging with pdb."""

    name = "serial"
    threads: int | None = None

    def run(
        self, fn: Callable[[T], dict[str, Any]], tasks: Sequence[T]
    ) -> Iterator[tuple[T, dict[str, Any] | BaseException]]:
        """Run each task in turn."""
        for task in tasks:
            yield task, fn(task)


class LocalBackend:
    """A pool of ``workers`` spawned processes on this machine, one trial per process."""

    name = "local"

    def __init__(self, workers: int | None = None, threads: int = 1) -> None:
        if workers is not None and workers < 1:
            raise UserError(f"--workers must be at least 1, got {workers}")
        self.workers = workers or max(1, default_workers() // threads)
        self.threads = threads

    def run(
        self, fn: Callable[[T], dict[str, Any]], tasks: Sequence[T]
    ) -> Iterator[tuple[T, dict[str, Any] | BaseException]]:
        """Run the tasks in the pool, yielding them as they finish."""
        if not tasks:
            return
        pool = ProcessPoolExecutor(
            max_workers=min(self.workers, len(tasks)),
            mp_context=multiprocessing.get_context("spawn"),
            initializer=limit_threads,
            initargs=(self.threads,),
        )
        pending: dict[Future[dict[str, Any]], T] = {}
        try:
            pending = {pool.submit(fn, t): t for t in tasks}
            while pending:
                # A timeout, so that a signal that landed in one of the pool's threads is
                # handled here within a moment, not when the next trial ends.
                done, _ = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
                for future in done:
                    task = pending.pop(future)
                    error = future.exception()
                    yield task, (error if error is not None else future.result())
        except BaseException:
            # Stopping (Ctrl-C, SIGTERM, SIGHUP, a closed generator): queued trials are
            # dropped, running ones get one SIGINT (they checkpoint and stop), and every
            # worker ends (killed, with its process group, after a grace period), so no
            # process of the sweep outlives it.
            for future in pending:
                future.cancel()
            stop_workers(pool)
            raise
        finally:
            pool.shutdown(wait=True, cancel_futures=True)


class RayBackend:
    """Each trial a Ray task; a running cluster at ``address`` or a local Ray instance."""

    name = "ray"

    def __init__(
        self,
        address: str | None = None,
        cpus_per_trial: float = 1.0,
        workers: int | None = None,
        log: Callable[[str], None] = print,
    ) -> None:
        try:
            import ray  # noqa: F401 - optional dependency
        except ImportError:
            raise UserError(RAY_INSTALL_HINT) from None
        if cpus_per_trial <= 0:
            raise UserError(f"--cpus-per-trial must be positive, got {cpus_per_trial}")
        if address is not None:
            check_reachable(check_address(address))
        self.address = address
        self.cpus_per_trial = cpus_per_trial
        self.workers = workers
        self.threads = max(1, int(cpus_per_trial))
        self.log = log

    def run(
        self, fn: Callable[[T], dict[str, Any]], tasks: Sequence[T]
    ) -> Iterator[tuple[T, dict[str, Any] | BaseException]]:
        """Submit every task to Ray and yield them as they finish.

        A task whose node or worker died is submitted again (``cluster.NODE_RETRIES``),
        once the head answers; a head silent for ``cluster.HEAD_LOST_S`` raises
        ``cluster.ClusterLostError`` (``sweeps/cluster.py``).
        """
        import ray

        if not tasks:
            return
        started = not ray.is_initialized()
        if started:
            # A local instance gets --workers CPUs (default: all cores); a cluster has its own.
            num_cpus = None if self.address else (self.workers or default_workers())
            try:
                self._init(ray, num_cpus)
            except (ConnectionError, ValueError) as exc:  # no cluster there, an address Ray refuses
                where = self.address or "a local instance"
                raise UserError(f"cannot connect to Ray at {where}: {exc}") from None
        watch = cluster.HeadWatch(cluster.head_address(ray, self.address))
        remote: Any = ray.remote(num_cpus=self.cpus_per_trial, max_retries=0)(_ray_call)
        refs: dict[Any, int] = {}
        retries = [0] * len(tasks)
        held: list[int] = []  # lost their node: submitted again once the head answers
        lost = False
        try:
            refs = {remote.remote(fn, task, self.threads): i for i, task in enumerate(tasks)}
            while refs or held:
                watch.check(len(refs) + len(held))
                if held and watch.answers():
                    refs.update({remote.remote(fn, tasks[i], self.threads): i for i in held})
                    held.clear()
                if not refs:  # every trial left waits for the head
                    time.sleep(0.5)
                    continue
                # A timeout, so that the head is probed while trials run.
                done, _ = ray.wait(list(refs), num_returns=1, timeout=0.5)
                if not done:
                    continue
                i = refs.pop(done[0])
                try:
                    outcome: dict[str, Any] | BaseException = ray.get(done[0])
                except (ray.exceptions.NodeDiedError, ray.exceptions.WorkerCrashedError) as exc:
                    if retries[i] < cluster.NODE_RETRIES:
                        retries[i] += 1
                        held.append(i)
                        watch.answers(force=True)  # a dead head: hold it until the verdict
                        self.log(cluster.retry_line(tasks[i], exc, retries[i]))
                        continue
                    outcome = exc
                except Exception as exc:  # the worker could not unpickle the task, ...
                    outcome = exc
                yield tasks[i], outcome
        except cluster.ClusterLostError:
            lost = True
            raise
        finally:
            if not lost:  # cancelling asks the head; a lost one cannot answer
                for ref in refs:  # left over only on Ctrl-C or a closed generator
                    ray.cancel(ref, force=True)
            if started:
                ray.shutdown()

    def _init(self, ray: Any, num_cpus: int | None) -> None:
        # A local instance's only node is this machine: on a loaded machine Ray's default
        # health check (5 missed 3-second beats) can declare it dead and fail every trial,
        # and there is no other node to go on with. A cluster keeps its own settings.
        local = {"_system_config": LOCAL_HEALTH_CHECK} if self.address is None else {}
        ray.init(
            address=self.address,
            num_cpus=num_cpus,
            include_dashboard=False,
            log_to_driver=False,
            logging_level=logging.WARNING,
            configure_logging=True,
            runtime_env={"env_vars": thread_env(self.threads)},
            **local,
        )


LOCAL_HEALTH_CHECK = {"health_check_failure_threshold": 60, "health_check_timeout_ms": 30_000}
"""Ray's node health check for a local instance: about 3 minutes of missed beats, not 15 s."""
RAY_ADDRESS_FORMS = "auto, HOST:PORT or ray://HOST:PORT (e.g. 127.0.0.1:6379, ray://head:10001)"
_RAY_ADDRESS = re.compile(r"(ray://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):(\d{1,5})")


def check_address(address: str) -> str:
    """``address`` if Ray can take it (``auto``, ``HOST:PORT``, ``ray://HOST:PORT``).

    Checked before ``ray.init``, which answers a malformed address with a bare
    ``ValueError`` (or retries an unreachable one for minutes).
    """
    match = _RAY_ADDRESS.fullmatch(address)
    if address != "auto" and (match is None or not 0 < int(match.group(3)) < 65536):
        raise UserError(f"--address {address!r} is not a Ray address; give {RAY_ADDRESS_FORMS}")
    return address


def check_reachable(address: str, timeout_s: float = 5.0) -> None:
    """Fail fast on a ``host:port`` (or ``ray://host:port``) nobody listens on.

    Ray itself retries an unreachable address for minutes; ``auto`` is left to Ray, which
    says at once when no local cluster runs.
    """
    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if address == "auto" or not sep or not port.isdigit():
        return
    try:
        socket.create_connection((host, int(port)), timeout=timeout_s).close()
    except OSError as exc:
        raise UserError(
            f"cannot reach the Ray cluster at {address} ({exc}); start one with "
            "`ray start --head`, or leave out --address to start a local Ray instance"
        ) from None


def _ray_call(fn: Callable[[T], dict[str, Any]], task: T, threads: int) -> dict[str, Any]:
    """Body of a Ray task: cap threads to the task's CPU budget, then run the trial."""
    limit_threads(threads)
    return fn(task)


def make_backend(
    name: str,
    workers: int | None = None,
    address: str | None = None,
    cpus_per_trial: float = 1.0,
) -> Backend:
    """The backend called ``name`` (``local`` or ``ray``), checking its options."""
    if name == "local":
        if address is not None:
            raise UserError("--address is for --backend ray")
        return LocalBackend(workers=workers, threads=max(1, int(cpus_per_trial)))
    if name == "serial":
        return SerialBackend()
    if name == "ray":
        return RayBackend(address=address, cpus_per_trial=cpus_per_trial, workers=workers)
    raise UserError(f"unknown backend {name!r}; choose one of {', '.join(BACKENDS)}")
