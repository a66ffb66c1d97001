"""``dronesearch train`` as a user runs it: subprocesses on the smoke config, good and bad input."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml
from stable_baselines3 import A2C
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from dronesearch.experiment.config import load_config
from dronesearch.experiment.rundir import read_metrics

ROOT = Path(__file__).resolve().parent.parent
SMOKE = ROOT / "configs" / "smoke.yaml"
TEAM_TAGS = ["team/return", "team/targets_found", "team/success", "team/steps", "team/crashes"]


def dronesearch(*args: str, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "dronesearch", *args],
        capture_output=True, text=True, timeout=timeout, cwd=ROOT,
    )  # fmt: skip


def only_run(out: Path) -> Path:
    runs = list(out.iterdir())
    assert len(runs) == 1, runs
    return runs[0]


@pytest.fixture(scope="module")
def smoke_run(
    tmp_path_factory: pytest.TempPathFactory,
) -> tuple[Path, subprocess.CompletedProcess[str]]:
    out = tmp_path_factory.mktemp("runs")
    proc = dronesearch("train", str(SMOKE), "--out", str(out), "--seed", "3", "--no-progress")
    return only_run(out), proc


def test_train_writes_the_run_folder(
    smoke_run: tuple[Path, subprocess.CompletedProcess[str]],
) -> None:
    run, proc = smoke_run
    assert proc.returncode == 0, proc.stderr
    assert run.name.startswith("smoke__seed3__")
    cfg = load_config(run / "config.yaml")
    assert cfg == load_config(SMOKE, ["seed=3"])
    assert "--seed 3" in (run / "command.txt").read_text()
    meta = json.loads((run / "meta.json").read_text())
    assert meta["seed"] == 3 and meta["version"] and meta["stable_baselines3"]
    assert meta["git_revision"] is None or len(meta["git_revision"]) == 40
    assert isinstance(meta["torch_cpu_capability"], str) and meta["torch_cpu_capability"]
    assert "cpu" in meta  # the model name where the system tells it (None otherwise)
    assert "numpy_cpu_level" in meta  # the target of numpy's float32 sin kernel: X86_V3 is AVX2

    records = read_metrics(run)
    assert records and [r["episode"] for r in records] == list(range(len(records)))
    for key in (
        "tick",
        "world_steps",
        "wall_time_s",
        "team_return",
        "targets_found",
        "success",
        "steps",
        "crashes",
    ):
        assert key in records[0]
    assert all(r["world_steps"] == r["tick"] * cfg.train.n_worlds for r in records)

    zips = sorted((run / "models").glob("*.zip"))
    assert [z.name for z in zips] == ["drone_0.zip", "drone_1.zip"]
    models = [A2C.load(z, device="cpu") for z in zips]
    assert models[0].policy.action_net.out_features == 6
    assert list((run / "checkpoints").glob("ckpt_*.pkl"))

    summary = json.loads((run / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["world_steps"] >= cfg.train.total_steps
    assert summary["episodes"] == len(records)
    for mode in ("deterministic", "stochastic"):
        assert summary["final_eval"][mode]["episodes"] == cfg.train.final_eval_episodes
    assert "eval deterministic" in proc.stdout and "world-steps/s" in proc.stdout


def test_tensorboard_has_team_and_drone_scalars(
    smoke_run: tuple[Path, subprocess.CompletedProcess[str]],
) -> None:
    run, _ = smoke_run
    acc = EventAccumulator(str(run / "tb"))
    acc.Reload()
    tags = set(acc.Tags()["scalars"])
    missing = [t for t in [*TEAM_TAGS, "time/world_steps_per_s"] if t not in tags]
    assert not missing, sorted(tags)
    assert {"drone_0/train/value_loss", "drone_1/train/policy_loss"} <= tags
    records = read_metrics(run)
    steps = [e.step for e in acc.Scalars("team/return")]
    assert steps == [r["world_steps"] for r in records]
    assert [e.value for e in acc.Scalars("team/return")] == pytest.approx(
        [r["team_return"] for r in records], rel=1e-6
    )


def _bad_yaml(tmp_path: Path) -> str:
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"name": "x", "train": {"n_wrlds": 3, "total_steps": 10}}))
    return str(path)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (lambda t: ["train", _bad_yaml(t)], "train.n_wrlds"),
        (lambda t: ["train", str(t / "missing.yaml")], "not found"),
        (lambda t: ["train", str(SMOKE), "--set", "train.n_worlds=many"], "train.n_worlds"),
        (lambda t: ["train", str(SMOKE), "--set", "learner.gamma"], "key.path=value"),
        (lambda t: ["train", "--resume", str(t)], "not a run folder"),
        (lambda t: ["train", "--resume", str(t), "--set", "seed=2"], "--resume"),
        (lambda t: ["train"], "CONFIG"),
    ],
    ids=[
        "unknown-key",
        "missing-file",
        "bad-set-value",
        "bad-set-syntax",
        "resume-non-run",
        "resume-with-set",
        "no-config",
    ],
)
def test_bad_input_exits_2_without_traceback(
    tmp_path: Path, args: Callable[[Path], list[str]], needle: str
) -> None:
    proc = dronesearch(*args(tmp_path))
    assert proc.returncode == 2, proc.stderr
    assert needle in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "runs").exists()


def test_print_config_shows_the_resolved_config_and_trains_nothing(tmp_path: Path) -> None:
    inset = ROOT / "configs" / "ablations" / "centre_probe.yaml"  # a base: chain
    proc = dronesearch(
        "train", str(inset), "--seed", "4", "--set", "world.n_drones=5", "--print-config",
        "--out", str(tmp_path / "runs"),
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"# {inset}, resolved --set world.n_drones=5 --seed 4\n")
    printed = tmp_path / "printed.yaml"
    printed.write_text(proc.stdout)
    expected = load_config(inset, ["world.n_drones=5", "seed=4"])
    assert load_config(printed) == expected  # the printout trains the same run
    assert not (tmp_path / "runs").exists()


def test_a_budget_by_team_size_is_trained_and_an_ignored_total_steps_refused(
    tmp_path: Path,
) -> None:
    budgets = "train.total_steps_by_team_size={2: 320, 3: 999}"
    proc = dronesearch(
        "train", str(SMOKE), "--out", str(tmp_path), "--no-progress",
        "--set", "train.final_eval_episodes=0", "--set", budgets,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    run = only_run(tmp_path)
    saved = load_config(run / "config.yaml")
    assert saved.train.total_steps == 320 and saved.train.total_steps_by_team_size == {}
    assert json.loads((run / "summary.json").read_text())["world_steps"] == 320  # not 400
    # A budget set on purpose that the map would replace is refused, saying how.
    proc = dronesearch(
        "train", str(SMOKE), "--out", str(tmp_path / "no"), "--set", budgets,
        "--set", "train.total_steps=100",
    )  # fmt: skip
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "train.total_steps = 100 would be ignored" in proc.stderr
    assert "train.total_steps_by_team_size gives 2 drones 320" in proc.stderr
    assert not (tmp_path / "no").exists()


def test_python_m_dronesearch_train_works(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "dronesearch", "train", "--help"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=60,
    )
    assert proc.returncode == 0 and "--resume" in proc.stdout


def test_ctrl_c_checkpoints_says_how_to_resume_and_resumes(tmp_path: Path) -> None:
    out = tmp_path / "runs"
    # About 2.5 s of training at the smoke config's speed; Ctrl-C comes after ~0.2 s.
    cmd = [sys.executable, "-m", "dronesearch", "train", str(SMOKE), "--out", str(out),
           "--no-progress", "--set", "train.total_steps=6000",
           "--set", "train.checkpoint_every_steps=100000"]  # fmt: skip
    proc = subprocess.Popen(
        cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:  # wait until it trains (a metrics line exists)
            runs = list(out.iterdir()) if out.exists() else []
            if (
                runs
                and (runs[0] / "metrics.jsonl").exists()
                and (runs[0] / "metrics.jsonl").stat().st_size
            ):
                break
            time.sleep(0.1)
        proc.send_signal(signal.SIGINT)
        _, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.kill(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr
    run = only_run(out)
    assert f"dronesearch train --resume {run}" in stderr
    assert len(list((run / "checkpoints").glob("ckpt_*.pkl"))) == 1
    assert not (run / "summary.json").exists()
    lines_at_stop = len(read_metrics(run))

    proc2 = dronesearch("train", "--resume", str(run), "--no-progress")
    assert proc2.returncode == 0, proc2.stderr
    records = read_metrics(run)
    assert len(records) > lines_at_stop
    assert [r["episode"] for r in records] == list(range(len(records)))
    assert json.loads((run / "summary.json").read_text())["world_steps"] >= 6000
    assert len((run / "command.txt").read_text().splitlines()) == 2
    assert len(json.loads((run / "meta.json").read_text())["resumed_utc"]) == 1
    again = dronesearch("train", "--resume", str(run))
    assert again.returncode == 2 and "already finished" in again.stderr


def test_nan_stops_with_a_clear_error(tmp_path: Path) -> None:
    out = tmp_path / "runs"
    proc = dronesearch(
        "train", str(SMOKE), "--out", str(out), "--no-progress",
        "--set", "learner.learning_rate=1e6", "--set", "train.total_steps=4000",
        "--set", "train.checkpoint_every_steps=32",
    )  # fmt: skip
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    assert "non-finite" in proc.stderr.lower() or "nan" in proc.stderr.lower()
    run = only_run(out)
    summary = json.loads((run / "summary.json").read_text())
    assert summary["status"] == "diverged"
    # The first update may already blow the weights up (then there is no checkpoint yet).
    assert "last good checkpoint" in proc.stderr or "no checkpoint had been written" in proc.stderr
    assert not (run / "models").exists()
