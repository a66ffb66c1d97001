"""The Ray backend's answers to cluster faults, with a stand-in for Ray (fast, no cluster).

A trial whose node (or worker process) died is submitted again and only then yielded; one
that keeps losing its node fails after ``NODE_RETRIES``; an error of the trial itself is not
retried; a head that stops answering ends the run with ``ClusterLostError``, which the CLI
reports in one line with exit status 1. The same faults on a real two-node cluster:
``tests/test_ray_cluster.py`` (slow).
"""

from __future__ import annotations

import socket
import sys
import types
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from dronesearch.cli.main import main
from dronesearch.sweeps import cluster
from dronesearch.sweeps.backends import RayBackend
from dronesearch.sweeps.cluster import ClusterLostError

SMOKE = Path(__file__).resolve().parents[1] / "configs" / "smoke.yaml"


class NodeDiedError(Exception):
    pass


class WorkerCrashedError(Exception):
    pass


class FakeRay(types.ModuleType):
    """``ray`` as the backend uses it: ``script[task]`` is each attempt's outcome in turn.

    An outcome that is an exception is raised by ``get``; ``None`` never finishes.
    """

    def __init__(self, script: dict[str, list[Any]], gcs: str) -> None:
        super().__init__("ray")
        self.script, self.gcs = script, gcs
        self.exceptions = types.SimpleNamespace(
            NodeDiedError=NodeDiedError, WorkerCrashedError=WorkerCrashedError
        )
        self.submitted: list[str] = []
        self.cancelled: list[str] = []
        self.outcome: dict[int, Any] = {}

    def is_initialized(self) -> bool:
        return True

    def get_runtime_context(self) -> Any:
        return types.SimpleNamespace(gcs_address=self.gcs)

    def remote(self, **options: Any) -> Any:
        def submit(fn: Any, task: Any, threads: int) -> int:
            name = getattr(task, "trial_id", task)  # a sweep's TrialTask, or a name
            attempt = self.submitted.count(name)
            self.submitted.append(name)
            self.outcome[len(self.submitted)] = self.script[name][attempt]
            return len(self.submitted)

        return lambda fn: types.SimpleNamespace(remote=submit)

    def wait(self, refs: list[int], num_returns: int, timeout: float) -> tuple[list[int], Any]:
        done = [r for r in refs if self.outcome[r] is not None][:num_returns]
        return done, None

    def get(self, ref: int) -> Any:
        if isinstance(self.outcome[ref], Exception):
            raise self.outcome[ref]
        return self.outcome[ref]

    def cancel(self, ref: int, force: bool) -> None:
        self.cancelled.append(ref)


@pytest.fixture
def listening() -> Iterator[str]:
    """The address of a head that answers."""
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen()
        yield f"127.0.0.1:{server.getsockname()[1]}"


@pytest.fixture
def silent() -> str:
    """The address of a head that is gone: nothing listens there."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return f"127.0.0.1:{s.getsockname()[1]}"


def fake(monkeypatch: pytest.MonkeyPatch, script: dict[str, list[Any]], gcs: str) -> FakeRay:
    ray = FakeRay(script, gcs)
    monkeypatch.setitem(sys.modules, "ray", ray)
    monkeypatch.setattr(cluster, "HEAD_LOST_S", 0.3)
    monkeypatch.setattr(cluster, "PROBE_EVERY_S", 0.05)
    return ray


def run(tasks: list[str], log: list[str] | None = None) -> list[tuple[str, Any]]:
    backend = RayBackend(log=(log if log is not None else []).append)
    return list(backend.run(lambda task: {}, tasks))


def test_a_trial_whose_node_died_is_submitted_again(monkeypatch, listening):
    died = NodeDiedError("Task failed because the node it was running on is dead. Node IP: x")
    ray = fake(monkeypatch, {"a": [died, {"ok": "a"}], "b": [{"ok": "b"}]}, listening)
    log: list[str] = []
    assert sorted(run(["a", "b"], log), key=str) == [("a", {"ok": "a"}), ("b", {"ok": "b"})]
    assert ray.submitted == ["a", "b", "a"]
    assert log == [
        "a: NodeDiedError (the node it was running on is dead); submitted again (retry 1 of 3)"
    ]


def test_a_trial_that_keeps_losing_its_worker_fails_after_the_retries(monkeypatch, listening):
    crashes = [WorkerCrashedError(f"crash {i}") for i in range(5)]
    ray = fake(monkeypatch, {"a": crashes}, listening)
    ((task, outcome),) = run(["a"])
    assert task == "a" and outcome is crashes[3]
    assert ray.submitted == ["a"] * 4


def test_an_error_of_the_trial_itself_is_not_retried(monkeypatch, listening):
    error = ValueError("the task could not be unpickled")
    ray = fake(monkeypatch, {"a": [error]}, listening)
    assert run(["a"]) == [("a", error)]
    assert ray.submitted == ["a"]


def test_a_silent_head_ends_the_run_and_holds_a_lost_trial(monkeypatch, silent):
    ray = fake(monkeypatch, {"a": [NodeDiedError("node died")], "b": [None]}, silent)
    with pytest.raises(ClusterLostError, match=f"its head at {silent} has not answered"):
        run(["a", "b"])
    assert ray.submitted == ["a", "b"]  # a is not submitted to a cluster without a head
    assert ray.cancelled == []  # cancelling would wait for the lost head


def test_the_cli_reports_a_lost_cluster_in_one_line_with_status_1(
    monkeypatch, silent, tmp_path, capsys
):
    fake(monkeypatch, {"seed=0": [None]}, silent)
    reports: list[dict[str, Any]] = []  # the real report imports matplotlib: seconds
    report = types.SimpleNamespace(
        write_report=lambda sweep, folder, results: reports.append(results)
    )
    monkeypatch.setitem(sys.modules, "dronesearch.sweeps.report", report)
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(f"name: lost\nbase: {SMOKE}\nseeds: [0]\neval:\n  enabled: false\n")
    status = main(["sweep", str(sweep), "--backend", "ray", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert status == 1, err
    assert err.splitlines() == [
        f"dronesearch sweep: error: lost the Ray cluster: its head at {silent} has not "
        "answered for 0 s; 1 unfinished trial(s) keep their checkpoints, start a cluster and "
        "rerun the same command (--address of its head) to resume them"
    ]
    assert reports == [{}]  # the summary is written (of no finished trial) before the exit


@pytest.mark.parametrize("address", [None, "127.0.0.2:6379"])
def test_a_local_instance_gets_a_patient_health_check(address: str | None) -> None:
    seen: dict[str, Any] = {}
    fake = types.SimpleNamespace(init=lambda **kw: seen.update(kw))
    backend = RayBackend(workers=1)
    backend.address = address  # as if checked reachable: nothing listens here
    backend._init(fake, None)
    assert seen["address"] == address
    if address is None:  # the machine is the only node: a loaded machine is not a dead one
        config = seen["_system_config"]
        beats = config["health_check_failure_threshold"]
        assert beats * 3 >= 60 and config["health_check_timeout_ms"] >= 10_000
    else:  # a cluster's settings are its own (Ray refuses _system_config when connecting)
        assert "_system_config" not in seen
