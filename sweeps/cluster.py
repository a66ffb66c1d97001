"""What the Ray backend (``backends.RayBackend``) does when a node of its cluster dies.

On a multi-node cluster the sweep folder must be on a filesystem every node shares (a
trial's checkpoints are how it survives its node). Imports no Ray: the backend passes its
``ray`` module in.

What a cluster fault does to a sweep (``docs/RELIABILITY.md``, "Cluster faults"):

* **A worker node dies** (or the worker process running a trial): Ray reports the task as
  ``NodeDiedError`` or ``WorkerCrashedError``. The trial did not fail, its machine did, so
  the driver submits it again (at most ``NODE_RETRIES`` times per trial) and the new attempt
  resumes from the trial's last checkpoint on a node that is alive (``complete_run``);
  training is deterministic, so the trial ends as if it had never been cut.
* **The head dies**: the driver probes the head's GCS port about once a second; once it has
  not answered for ``HEAD_LOST_S`` seconds, ``ClusterLostError`` (a ``ConnectionError``: the
  CLI prints one line and exits 1) ends the run. Trials that finished meanwhile, on nodes
  still running, are recorded; the others keep their checkpoints and resume on a rerun
  against a new cluster. ``HEAD_LOST_S`` is below Ray's own limit
  (``gcs_rpc_server_reconnect_timeout_s``, 60 s by default), after which Ray ends a process
  that lost its head without a word of this command's.
"""

from __future__ import annotations

import socket
import time
from typing import Any

NODE_RETRIES = 3
"""How often one trial is submitted again after its node or its worker process died."""
HEAD_LOST_S = 20.0
"""How long the head may not answer before the driver gives the cluster up."""
PROBE_EVERY_S = 1.0
"""How often the driver probes the head while trials run."""


class ClusterLostError(ConnectionError):
    """The Ray cluster's head stopped answering: the sweep cannot go on (exit status 1)."""


class HeadWatch:
    """Whether the head's GCS port still takes connections, probed at most every second.

    Why a socket probe: Ray's driver notices a dead head only when a call to it fails, and
    then retries for a minute; a refused connection says at once that nothing listens.
    """

    def __init__(self, address: str, lost_after_s: float | None = None) -> None:
        host, _, port = address.removeprefix("ray://").rpartition(":")
        self.address = address
        self.target = (host.strip("[]"), int(port))
        self.lost_after_s = HEAD_LOST_S if lost_after_s is None else lost_after_s
        self.silent_since: float | None = None
        self.last_probe = float("-inf")

    def answers(self, now: float | None = None, force: bool = False) -> bool:
        """Probe the head (if a second has passed, or ``force``); False while it is silent."""
        now = time.monotonic() if now is None else now
        if force or now - self.last_probe >= PROBE_EVERY_S:
            self.last_probe = now
            try:
                socket.create_connection(self.target, timeout=1.0).close()
                self.silent_since = None
            except OSError:
                if self.silent_since is None:
                    self.silent_since = now
        return self.silent_since is None

    def check(self, running: int, now: float | None = None) -> None:
        """Raise ``ClusterLostError`` once the head has been silent for ``lost_after_s``."""
        now = time.monotonic() if now is None else now
        answers, since = self.answers(now), self.silent_since
        if answers or since is None or now - since < self.lost_after_s:
            return
        raise ClusterLostError(
            f"lost the Ray cluster: its head at {self.address} has not answered for "
            f"{self.lost_after_s:.0f} s; {running} unfinished trial(s) keep their checkpoints, "
            "start a cluster and rerun the same command (--address of its head) to resume them"
        )


def head_address(ray: Any, address: str | None) -> str:
    """Where the head listens: the ``ray://`` address given, else the cluster's GCS."""
    if address is not None and address.startswith("ray://"):
        return address  # a Ray Client: its server on the head is what this process talks to
    return str(ray.get_runtime_context().gcs_address)


def retry_line(task: Any, exc: BaseException, attempt: int) -> str:
    """One line saying that a task (a sweep's trial, a study's worker) lost its node."""
    label = getattr(task, "trial_id", None)
    if label is None:
        label = f"worker {task.worker}" if hasattr(task, "worker") else str(task)
    why = str(exc).split(". ")[0].removeprefix("Task failed because ")
    retry = f"retry {attempt} of {NODE_RETRIES}"
    return f"{label}: {type(exc).__name__} ({why}); submitted again ({retry})"
