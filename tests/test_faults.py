"""Faults at run time: two writers, signals, divergence, damaged files, file-system errors.

Each test checks the exit status, a message that names the problem, no traceback, and what
the run folder holds afterwards.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import pytest

from dronesearch.cli.main import main
from dronesearch.experiment import checkpoint as ckpt
from dronesearch.experiment import rundir
from dronesearch.experiment.lock import FolderLockedError, folder_lock

ROOT = Path(__file__).resolve().parents[1]
SMOKE = str(ROOT / "configs" / "smoke.yaml")
QUICK = ["--set", "train.final_eval_episodes=2", "--set", "train.tensorboard=false"]


def _cli(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    try:
        status = main(args)
    except SystemExit as exc:
        status = int(exc.code or 0)
    return status, capsys.readouterr().err


def _snapshot(folder: Path) -> dict[str, bytes]:
    """Every file's bytes, but the lock file's (it records the latest holder)."""
    return {
        str(p.relative_to(folder)): p.read_bytes()
        for p in folder.rglob("*")
        if p.is_file() and p.name != ".lock"
    }


@pytest.fixture
def stopped_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> Path:
    """A smoke run that stopped after its checkpoints (its summary removed, as after a kill)."""
    run = tmp_path / "run"
    status, err = _cli(["train", SMOKE, "--out", str(tmp_path), "--no-progress", *QUICK], capsys)
    assert status == 0, err
    (produced,) = [p for p in tmp_path.iterdir() if rundir.is_run_dir(p)]
    produced.rename(run)
    (run / rundir.SUMMARY).unlink()
    return run


# ------------------------------------------------------------------ one writer per folder
def test_a_second_writer_is_refused_and_named():
    import tempfile

    with tempfile.TemporaryDirectory() as d, folder_lock(Path(d), "run folder"):  # noqa: SIM117
        with pytest.raises(FolderLockedError, match=r"in use by process \d+ on .* since"):
            with folder_lock(Path(d), "run folder"):
                pass


def test_resume_while_another_process_holds_the_run(stopped_run, capsys):
    holder = subprocess.Popen(
        [sys.executable, "-c",
         "import sys, time; from pathlib import Path;"
         "from dronesearch.experiment.lock import folder_lock\n"
         f"with folder_lock(Path({str(stopped_run)!r})):\n"
         "    print('locked', flush=True); time.sleep(60)"],
        stdout=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "locked"
        before = _snapshot(stopped_run)
        status, err = _cli(["train", "--resume", str(stopped_run), "--no-progress"], capsys)
        assert status == 2 and f"in use by process {holder.pid}" in err
        assert "Traceback" not in err and _snapshot(stopped_run) == before
    finally:
        holder.kill()
        holder.wait()
    # The holder died with the lock held (kill -9): the lock is simply taken over.
    status, err = _cli(["train", "--resume", str(stopped_run), "--no-progress"], capsys)
    assert status == 0, err


# ----------------------------------------------------------------------- divergence
def test_a_diverged_policy_stops_with_a_summary_and_no_bad_checkpoint(tmp_path, capsys):
    args = ["train", SMOKE, "--out", str(tmp_path), "--no-progress", *QUICK,
            "--set", "learner.learning_rate=1e30"]  # fmt: skip
    status, err = _cli(args, capsys)
    assert status == 2 and "diverged" in err and "Traceback" not in err
    (run,) = [p for p in tmp_path.iterdir() if rundir.is_run_dir(p)]
    assert rundir.run_status(run) == "diverged"
    assert not rundir.has_checkpoint(run)  # the first update diverged: nothing to keep


# --------------------------------------------------------------------- damaged files
def test_a_garbage_newest_checkpoint_falls_back_with_a_warning(stopped_run, capsys):
    newest = ckpt.list_checkpoints(stopped_run / rundir.CHECKPOINTS)[-1]
    newest.write_bytes(b"\x80\x05this is not a pickle")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        path, _ = ckpt.load_latest(stopped_run / rundir.CHECKPOINTS)
    assert path != newest and any("unreadable" in str(w.message) for w in caught)


@pytest.mark.parametrize("damage", ["delete", "truncate"])
def test_damaged_metrics_refuse_resume_and_change_nothing(stopped_run, capsys, damage):
    metrics = stopped_run / rundir.METRICS
    if damage == "delete":
        metrics.unlink()
    else:
        metrics.write_text("".join(metrics.read_text().splitlines(keepends=True)[:1]))
    before = _snapshot(stopped_run)
    status, err = _cli(["train", "--resume", str(stopped_run), "--no-progress"], capsys)
    assert status == 2 and "metrics.jsonl has" in err and "Restore" in err
    assert "Traceback" not in err and _snapshot(stopped_run) == before


def test_every_checkpoint_unreadable_is_said_so(stopped_run, capsys):
    for path in ckpt.list_checkpoints(stopped_run / rundir.CHECKPOINTS):
        path.write_bytes(b"garbage")
    status, err = _cli(["train", "--resume", str(stopped_run), "--no-progress"], capsys)
    assert status == 2 and "every checkpoint is unreadable" in err
    assert "before its first checkpoint" not in err


def test_a_killed_writers_temporary_checkpoint_is_cleaned(stopped_run, capsys):
    stale = stopped_run / rundir.CHECKPOINTS / ".tmp-ckpt_abc.pkl"
    stale.write_bytes(b"half")
    (stopped_run / rundir.META).write_text("{not json")
    with pytest.warns(UserWarning, match="meta.json was unreadable; kept as meta.json.damaged"):
        status, err = _cli(["train", "--resume", str(stopped_run), "--no-progress"], capsys)
    assert status == 0, err
    assert not stale.exists()
    assert (stopped_run / "meta.json.damaged").read_text() == "{not json"
    assert json.loads((stopped_run / rundir.META).read_text())["resumed_utc"]


def test_out_is_a_file(tmp_path, capsys):
    target = tmp_path / "a_file"
    target.write_text("x")
    status, err = _cli(["train", SMOKE, "--out", str(target), "--no-progress"], capsys)
    assert status == 2 and "is a file" in err and target.read_text() == "x"


# ------------------------------------------------------------------------- signals
# (signal, exit status): 128 + the signal's number, the convention schedulers read.
STOPS = [
    (signal.SIGINT, 130),
    (signal.SIGTERM, 143),
    (signal.SIGHUP, 129),
]


@pytest.mark.parametrize(("sig", "status"), STOPS, ids=[s.name for s, _ in STOPS])
def test_train_checkpoints_exits_128_plus_the_signal_and_resumes(tmp_path, sig, status):
    # The time budget ends the resumed run soon; the step budget is out of reach.
    cmd = [sys.executable, "-m", "dronesearch", "train", SMOKE, "--out", str(tmp_path),
           "--no-progress", "--set", "train.total_steps=2000000",
           "--set", "train.time_budget_s=8", *QUICK]  # fmt: skip
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and not any(tmp_path.glob("*/checkpoints/ckpt_*.pkl")):
        time.sleep(0.2)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == status, err
    assert "--resume" in err and "Traceback" not in err
    (run,) = [p for p in tmp_path.iterdir() if rundir.is_run_dir(p)]
    resumed = subprocess.run(
        [sys.executable, "-m", "dronesearch", "train", "--resume", str(run), "--no-progress"],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert resumed.returncode == 0, resumed.stderr
    assert rundir.run_status(run) == "completed"


def _session_processes(sid: int) -> list[str]:
    """The live processes of session ``sid`` (the driver's, its workers', their children's).

    The workers lead process groups of their own, so the session is what holds all of them.
    Zombies are left out (a container's init may not reap an orphan's exit status).
    """
    try:
        import psutil
    except ImportError:
        psutil = None
    if psutil is not None:
        found = []
        for proc in psutil.process_iter(["pid", "status", "cmdline"]):
            with contextlib.suppress(psutil.Error):
                if os.getsid(proc.pid) == sid and proc.info["status"] != psutil.STATUS_ZOMBIE:
                    found.append(f"{proc.pid} {' '.join(proc.info['cmdline'] or [])}")
        return found
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rpartition(")")[2].split()
            cmd = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:  # it ended meanwhile
            continue
        state, session = fields[0], int(fields[3])
        if session == sid and state != "Z":
            found.append(f"{entry.name} {cmd}")
    return found


# (workers, signal, exit status): the driver stops every worker it started before it exits.
SWEEP_STOPS = [
    (1, signal.SIGTERM, 143),
    (2, signal.SIGTERM, 143),
]


@pytest.mark.parametrize(
    ("workers", "sig", "status"),
    SWEEP_STOPS,
    ids=[f"{w}-workers-{s.name}" for w, s, _ in SWEEP_STOPS],
)
def test_a_stopped_sweep_leaves_no_process_and_resumes(tmp_path, workers, sig, status):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(  # the time budget ends the rerun's trials soon; the steps are out of reach
        f"name: stop\nbase: {SMOKE}\noverrides:\n  train.total_steps: 4000000\n"
        "  train.time_budget_s: 20\n  train.final_eval_episodes: 0\n"
        "  train.tensorboard: false\nseeds: [0, 1, 2]\neval:\n  enabled: false\n"
    )
    cmd = [sys.executable, "-m", "dronesearch", "sweep", str(sweep), "--workers", str(workers),
           "--out", str(tmp_path / "out")]  # fmt: skip
    proc = subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True
    )
    trials = tmp_path / "out" / "stop" / "trials"
    try:
        deadline = time.time() + 180
        while time.time() < deadline and (
            len({p.parents[2] for p in trials.glob("*/run/checkpoints/ckpt_*.pkl")}) < workers
        ):  # every worker trains
            time.sleep(0.2)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=180)
        deadline = time.time() + 10  # the pool's helper process ends with the driver's pipe
        while _session_processes(proc.pid) and time.time() < deadline:
            time.sleep(0.2)
        left = _session_processes(proc.pid)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        for line in _session_processes(proc.pid):  # the workers' own groups
            with contextlib.suppress(ProcessLookupError):
                os.kill(int(line.split()[0]), signal.SIGKILL)
    assert proc.returncode == status, err
    assert left == [], f"processes of the sweep survived it: {left}"
    results = {p.parent.name: json.loads(p.read_text()) for p in trials.glob("*/result.json")}
    assert results and all(r["status"] == "interrupted" for r in results.values())
    stopped = [t for t, r in results.items() if r.get("wall_time_s") is not None]
    assert 1 <= len(stopped) <= workers
    rerun = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert rerun.returncode == 0, rerun.stderr
    for trial in stopped:  # resumed from the checkpoint it saved when stopped
        meta = json.loads((trials / trial / "run" / rundir.META).read_text())
        assert meta.get("resumed_utc"), trial


STUBBORN = """
import os, signal, time
from dronesearch.experiment.errors import raise_on_stop_signals
from dronesearch.sweeps import backends


def stubborn(task):
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # as a worker still starting up does
    print(os.getpid(), flush=True)
    time.sleep(600)
    return {}


if __name__ == "__main__":
    backends.STOP_GRACE_S = 1.0
    with raise_on_stop_signals():
        for _ in backends.LocalBackend(workers=1).run(stubborn, [0]):
            pass
"""


def test_a_worker_that_ignores_the_stop_is_killed_with_the_driver(tmp_path):
    script = tmp_path / "stubborn.py"
    script.write_text(STUBBORN)
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True,
                            start_new_session=True)  # fmt: skip
    try:
        assert proc.stdout is not None
        worker = int(proc.stdout.readline())
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=60)  # before: the driver waited for the worker's 600 s
        deadline = time.time() + 10
        while _session_processes(proc.pid) and time.time() < deadline:
            time.sleep(0.2)
        left = _session_processes(proc.pid)
    finally:
        for line in _session_processes(proc.pid):
            with contextlib.suppress(ProcessLookupError):
                os.kill(int(line.split()[0]), signal.SIGKILL)
    assert left == [], f"processes of the driver survived it: {left} (worker {worker})"
