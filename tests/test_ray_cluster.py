"""Sweeps on a real multi-node Ray cluster whose nodes die: a worker node, then the head.

The cluster runs on this machine: a head (``ray start --head``, on 127.0.0.2) and a second
node (``ray start --address``, on 127.0.0.3, its own resource ``node_b``), each ``ray start
--block`` in a process group of its own, so killing a group with SIGKILL is that node's
machine dying. The sweep's driver is ``dronesearch sweep --backend ray --address HEAD``.

* A worker node killed mid-trial: the trial goes on from its last checkpoint on the head,
  the sweep ends with status 0, and every trial's metrics (``metrics.jsonl``, ``result.json``
  and its evaluation) equal those of an uninterrupted sweep bit for bit.
* The head killed mid-sweep: the driver exits 1 with one line, the sweep folder stays
  readable, and a rerun on a new cluster resumes and ends with the same results.

Both are ``slow``: on two cores shared with other work they took 67 s and 126 s, plus 102 s
once for the uninterrupted reference sweep (Ray takes some 15 s to start a node). The retry
and head-watch logic has fast tests of its own with a stand-in for Ray
(``tests/test_ray_backend.py``).
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import textwrap
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from dronesearch.experiment import checkpoint as ckpt
from dronesearch.experiment import rundir
from dronesearch.sweeps.backends import SerialBackend
from dronesearch.sweeps.layout import RESULT_FILE, RUN_DIR, TRIALS_DIR
from dronesearch.sweeps.spec import load_sweep
from dronesearch.sweeps.sweep import run_sweep, tasks_for, trial_state

pytest.importorskip("ray", reason="Ray is not installed (the ray extra)")
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
RAY = Path(sys.executable).parent / "ray"
HEAD_IP, NODE_IP = "127.0.0.2", "127.0.0.3"  # loopback addresses Ray does not rewrite
IDS = ["seed=0", "seed=1"]
SWEEP = f"""\
    name: nodes
    base: {ROOT / "configs" / "smoke.yaml"}
    overrides:
      train.total_steps: 1600
      train.checkpoint_every_steps: 64
      train.final_eval_episodes: 2
      train.tensorboard: false
    seeds: [0, 1]
    eval:
      episodes: 4
      policies: [learned]
    """
"""Two trials of about 10 s each, a checkpoint every two updates."""


def free_port(host: str) -> int:
    with socket.socket() as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])


class RayNode:
    """One ``ray start --block`` under ``nice -n 19``, leading a process group of its own."""

    def __init__(self, args: list[str], log: Path) -> None:
        self.log = log
        env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0"}
        with log.open("w") as out:
            self.proc = subprocess.Popen(
                ["nice", "-n", "19", str(RAY), "start", *args, "--block"],
                stdout=out, stderr=subprocess.STDOUT, start_new_session=True, env=env,
            )  # fmt: skip

    def wait_started(self, timeout_s: float = 180.0) -> None:
        deadline = time.monotonic() + timeout_s
        while "Ray runtime started" not in self.log.read_text():
            if self.proc.poll() is not None or time.monotonic() > deadline:
                self.kill()
                raise RuntimeError(f"ray start did not come up:\n{self.log.read_text()[-3000:]}")
            time.sleep(0.5)

    def descendants(self) -> set[int]:
        """Every live process this node started, the Ray workers that left its group too."""
        children: dict[int, list[int]] = {}
        for stat in Path("/proc").glob("[0-9]*/stat"):
            with contextlib.suppress(OSError, IndexError, ValueError):
                fields = stat.read_text().rsplit(")", 1)[1].split()
                children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
        found, todo = set(), [self.proc.pid]
        while todo:
            pid = todo.pop()
            found.add(pid)
            todo.extend(children.get(pid, []))
        return found

    def kill(self) -> set[int]:
        """SIGKILL the node's process group (its machine dies); the pids it had."""
        pids = self.descendants()
        with contextlib.suppress(ProcessLookupError):
            os.killpg(self.proc.pid, signal.SIGKILL)
        self.proc.wait()
        return pids


@pytest.fixture
def cluster() -> Iterator[dict[str, Any]]:
    """Starts nodes on request (``start_head``, ``start_node``); kills all of them after."""
    temp = Path(tempfile.mkdtemp(prefix="ray", dir="/tmp"))  # Ray's socket paths are short
    nodes: list[RayNode] = []

    def start_head() -> str:
        port = free_port(HEAD_IP)
        ports = {p: free_port(HEAD_IP) for p in ("ray-client-server", "dashboard")}
        args = [
            "--head", f"--node-ip-address={HEAD_IP}", f"--port={port}", "--num-cpus=1",
            f"--temp-dir={temp / str(len(nodes))}", "--include-dashboard=false",
            "--disable-usage-stats", '--resources={"head": 1}',
            f"--dashboard-agent-listen-port={free_port(HEAD_IP)}",
            *(f"--{name}-port={p}" for name, p in ports.items()),
        ]  # fmt: skip
        nodes.append(RayNode(args, temp / f"head{len(nodes)}.log"))
        nodes[-1].wait_started()
        return f"{HEAD_IP}:{port}"

    def start_node(address: str) -> RayNode:
        args = [
            f"--address={address}", f"--node-ip-address={NODE_IP}", "--num-cpus=1",
            '--resources={"node_b": 1}', f"--dashboard-agent-listen-port={free_port(NODE_IP)}",
        ]  # fmt: skip
        nodes.append(RayNode(args, temp / f"node{len(nodes)}.log"))
        nodes[-1].wait_started()
        return nodes[-1]

    drivers: list[subprocess.Popen[str]] = []

    def sweep(path: Path, address: str, out: Path) -> subprocess.Popen[str]:
        drivers.append(sweep_driver(path, address, out))
        return drivers[-1]

    try:
        yield {"start_head": start_head, "start_node": start_node, "nodes": nodes, "sweep": sweep}
    finally:
        for driver in drivers:
            if driver.poll() is None:  # a failed assertion left it running
                os.killpg(driver.pid, signal.SIGKILL)
                driver.communicate()
        for node in nodes:
            for pid in node.kill():  # workers that left the group die with their raylet;
                with contextlib.suppress(ProcessLookupError):  # do not wait for that
                    os.kill(pid, signal.SIGKILL)


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """The same sweep uninterrupted, in this process: each trial's metrics to compare."""
    folder = tmp_path_factory.mktemp("reference")
    sweep = load_sweep(write_sweep(folder))
    outcome = run_sweep(sweep, folder / "out", SerialBackend(), log=lambda _: None)
    assert outcome.failed == []
    return metrics_of(folder / "out" / "nodes")


def write_sweep(folder: Path) -> Path:
    path = folder / "nodes.yaml"
    path.write_text(textwrap.dedent(SWEEP))
    return path


def _without_times(value: Any) -> Any:
    """``value`` less wall times and paths: what must repeat bit for bit."""
    if isinstance(value, dict):
        skip = ("wall_time_s", "train_wall_time_s", "run_dir")
        return {k: _without_times(v) for k, v in value.items() if k not in skip}
    if isinstance(value, list):
        return [_without_times(v) for v in value]
    return value


def metrics_of(sweep_dir: Path) -> dict[str, Any]:
    """Per trial: its ``result.json`` and every ``metrics.jsonl`` line, less wall times."""
    out = {}
    for trial in IDS:
        folder = sweep_dir / TRIALS_DIR / trial
        result = json.loads((folder / RESULT_FILE).read_text())
        assert result["status"] == "ok", result
        lines = rundir.read_metrics(folder / RUN_DIR)
        out[trial] = _without_times({"result": result, "metrics": lines})
    return out


def sweep_driver(sweep: Path, address: str, out: Path) -> subprocess.Popen[str]:
    cmd = ["nice", "-n", "19", sys.executable, "-m", "dronesearch", "sweep", str(sweep),
           "--backend", "ray", "--address", address, "--out", str(out)]  # fmt: skip
    return subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True
    )


def finish(driver: subprocess.Popen[str], timeout_s: float = 900.0) -> tuple[int, str, str]:
    try:
        out, err = driver.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(driver.pid, signal.SIGKILL)
        out, err = driver.communicate()
        raise AssertionError(f"the sweep did not end:\n{out}\n{err}") from None
    return driver.returncode, out, err


def trial_mid_training(sweep_dir: Path, on: set[int] | None = None) -> str | None:
    """A trial that has a checkpoint but has not finished, run by a process in ``on``."""
    for trial in IDS:
        run = sweep_dir / TRIALS_DIR / trial / RUN_DIR
        try:
            holder = json.loads((run / ".lock").read_text())["pid"]
        except (OSError, ValueError, KeyError):
            continue
        if (
            len(ckpt.list_checkpoints(run / rundir.CHECKPOINTS)) >= 1
            and rundir.run_status(run) is None
            and (on is None or holder in on)
        ):
            return trial
    return None


def alive(pid: int) -> bool:
    """Whether ``pid`` runs (a zombie, killed but not yet reaped, does not)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return False


def wait_for(probe: Any, timeout_s: float, what: str) -> Any:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        found = probe()
        if found:
            return found
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


def test_a_worker_node_killed_mid_trial_resumes_on_the_head(cluster, reference, tmp_path):
    address = cluster["start_head"]()
    node_b = cluster["start_node"](address)
    out = tmp_path / "out"
    driver = cluster["sweep"](write_sweep(tmp_path), address, out)
    victim = wait_for(
        lambda: trial_mid_training(out / "nodes", on=node_b.descendants()),
        600.0,
        "a trial to checkpoint on the second node",
    )
    node_b.kill()
    status, stdout, err = finish(driver)
    assert status == 0, stdout + err
    assert f"{victim}: NodeDiedError" in stdout or f"{victim}: WorkerCrashedError" in stdout
    assert "submitted again (retry 1 of 3)" in stdout
    assert "Traceback" not in err
    run = out / "nodes" / TRIALS_DIR / victim / RUN_DIR
    meta = json.loads((run / rundir.META).read_text())
    assert len(meta["resumed_utc"]) == 1  # went on from its checkpoint, not started again
    assert metrics_of(out / "nodes") == reference


def check_readable(sweep_dir: Path) -> None:
    """Every JSON file parses, every checkpoint loads, every run's metrics read."""
    for path in sweep_dir.rglob("*.json"):
        json.loads(path.read_text())
    for folder in sweep_dir.glob(f"{TRIALS_DIR}/*/{RUN_DIR}/{rundir.CHECKPOINTS}"):
        for path in ckpt.list_checkpoints(folder):
            assert ckpt.load_checkpoint(path)["world_steps"] > 0
    for run in sweep_dir.glob(f"{TRIALS_DIR}/*/{RUN_DIR}"):
        rundir.read_metrics(run)


def test_a_lost_head_exits_1_in_one_line_and_a_new_cluster_resumes(cluster, reference, tmp_path):
    address = cluster["start_head"]()  # one CPU: the trials run one after the other
    head = cluster["nodes"][-1]
    sweep, out = write_sweep(tmp_path), tmp_path / "out"
    driver = cluster["sweep"](sweep, address, out)
    victim = wait_for(lambda: trial_mid_training(out / "nodes"), 600.0, "a trial's checkpoint")
    ray_pids = head.kill()
    status, stdout, err = finish(driver)
    assert status == 1, stdout + err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "lost the Ray cluster: its head at" in lines[0], err
    assert "rerun the same command" in lines[0]
    wait_for(lambda: not any(map(alive, ray_pids)), 90.0, "the head's workers to die with it")
    sweep_dir = out / "nodes"
    check_readable(sweep_dir)
    assert (sweep_dir / "summary.csv").exists()
    tasks = {t.trial_id: t for t in tasks_for(load_sweep(sweep), sweep_dir)}
    assert trial_state(tasks[victim]) == "resume"

    rerun = cluster["sweep"](sweep, cluster["start_head"](), out)
    status, stdout, err = finish(rerun)
    assert status == 0, stdout + err
    meta = json.loads((sweep_dir / TRIALS_DIR / victim / RUN_DIR / rundir.META).read_text())
    assert len(meta["resumed_utc"]) == 1
    assert metrics_of(sweep_dir) == reference
