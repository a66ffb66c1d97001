"""Atomic, rotating checkpoints (train.checkpoint) and the trainer's use of them.

The trainer-level tests drive ``train.run`` with a tiny deterministic stand-in for the
coordinator (same API as ``agents.coordinator.Coordinator``), so they test the checkpoint
logic alone, in milliseconds; tests/test_resume.py does the same with the real learners.
"""

from __future__ import annotations

import functools
import json
import os
import pickle
import signal
import types
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from dronesearch.agents.masked import NonFiniteError
from dronesearch.experiment import checkpoint as ckpt
from dronesearch.experiment.config import load_config
from dronesearch.experiment.errors import TrainingDivergedError, TrainingInterruptedError, UserError
from dronesearch.experiment.rundir import read_metrics
from dronesearch.train import run as run_mod

SMOKE = Path(__file__).resolve().parent.parent / "configs" / "smoke.yaml"


def test_save_load_and_keep_last_k(tmp_path: Path) -> None:
    for steps in (10, 20, 30, 40):
        ckpt.save_checkpoint(tmp_path, steps, {"value": steps}, keep=2)
    names = [p.name for p in ckpt.list_checkpoints(tmp_path)]
    assert names == ["ckpt_000000000030.pkl", "ckpt_000000000040.pkl"]
    path, state = ckpt.load_latest(tmp_path)
    assert path.name == names[-1] and state["value"] == 40
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".tmp")]


def test_crash_mid_write_keeps_previous_latest(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    ckpt.save_checkpoint(tmp_path, 100, {"value": "good"}, keep=3)

    def dump_half_then_die(state: dict[str, Any], fh: Any) -> None:
        data = pickle.dumps(state)
        fh.write(data[: len(data) // 2])
        fh.flush()
        raise OSError("disk full (simulated)")

    monkeypatch.setattr(ckpt, "_dump", dump_half_then_die)
    with pytest.raises(OSError, match="simulated"):
        ckpt.save_checkpoint(tmp_path, 200, {"value": "new", "big": np.zeros(1000)}, keep=3)
    path, state = ckpt.load_latest(tmp_path)
    assert path.name == "ckpt_000000000100.pkl" and state["value"] == "good"
    assert [p.name for p in tmp_path.iterdir()] == ["ckpt_000000000100.pkl"]


def test_unreadable_newest_falls_back(tmp_path: Path) -> None:
    ckpt.save_checkpoint(tmp_path, 1, {"value": 1}, keep=3)
    ckpt.checkpoint_path(tmp_path, 2).write_bytes(b"\x80\x05garbage")
    with pytest.warns(UserWarning, match="skipped 1 unreadable newer checkpoint"):
        _, state = ckpt.load_latest(tmp_path)
    assert state["value"] == 1
    with pytest.raises(ckpt.CheckpointError):
        ckpt.load_latest(tmp_path / "missing")


# ----------------------------------------------------------------- trainer, with a fake
class _FakeTeam:
    def __init__(self, n: int) -> None:
        self.n_drones = n

    def act(
        self, obs: np.ndarray, episode_start: np.ndarray, deterministic: bool = True
    ) -> np.ndarray:
        return np.ones(obs.shape[:2], dtype=np.int64)


class _FakeCoordinator:
    """Deterministic random episodes from a seeded generator whose state is checkpointed."""

    def __init__(self, world: Any, learner: Any, n_worlds: int, seed: int, **_: Any) -> None:
        self.n_drones, self.n_worlds, self.n_steps = world.n_drones, n_worlds, learner.n_steps
        self.rng = np.random.default_rng(seed)
        self.ticks = 0
        self.models: list[Any] = []
        self.resumed = False
        self.summary_writer = None

    @property
    def world_steps(self) -> int:
        return self.ticks * self.n_worlds

    def train_iteration(self) -> Any:
        self.ticks += self.n_steps
        eps = [
            {"team_return": float(self.rng.normal()), "targets_found": 1, "success": True,
             "steps": int(self.rng.integers(1, 60)), "crashes": 0, "area_covered": 0.5,
             "localisation_error_m": 0.0, "failures": 0, "localisation_error_end_m": 0.0,
             "tick": self.ticks, "world": 0,
             "drone_returns": [0.0] * self.n_drones}
            for _ in range(int(self.rng.integers(0, 3)))
        ]  # fmt: skip
        return types.SimpleNamespace(episodes=eps, world_steps=self.n_steps * self.n_worlds)

    def state_dict(self) -> dict[str, Any]:
        return {"rng": self.rng.bit_generator.state, "ticks": self.ticks}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.rng.bit_generator.state = state["rng"]
        self.ticks = state["ticks"]

    def save_models(self, models_dir: Path) -> None:
        models_dir.mkdir(parents=True, exist_ok=True)

    def team(self) -> _FakeTeam:
        return _FakeTeam(self.n_drones)

    def close(self) -> None:
        pass


@pytest.fixture
def fake() -> types.SimpleNamespace:
    """``train_run`` and ``resume_run`` with the fake coordinator injected."""
    return types.SimpleNamespace(
        train_run=functools.partial(run_mod.train_run, coordinator=_FakeCoordinator),
        resume_run=functools.partial(run_mod.resume_run, coordinator=_FakeCoordinator),
    )


def _cfg(**train: Any) -> Any:
    sets = [f"train.{k}={v}" for k, v in train.items()] + [
        "train.final_eval_episodes=2",
        "train.tensorboard=false",
    ]
    return load_config(SMOKE, sets)


def _strip(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in records]


def test_crash_while_checkpointing_then_resume_matches(
    tmp_path: Path, fake: types.SimpleNamespace, monkeypatch: pytest.MonkeyPatch
) -> None:
    cfg = _cfg(total_steps=2000, checkpoint_every_steps=256, keep_checkpoints=2)
    ref = fake.train_run(cfg, run_dir=tmp_path / "ref", progress=False)

    calls = {"n": 0}
    real_dump = ckpt._dump

    def dump_or_crash(state: dict[str, Any], fh: Any) -> None:
        calls["n"] += 1
        if calls["n"] == 3:
            fh.write(b"partial")
            raise OSError("power cut (simulated)")
        real_dump(state, fh)

    monkeypatch.setattr(ckpt, "_dump", dump_or_crash)
    run_dir = tmp_path / "crashy"
    with pytest.raises(OSError, match="power cut"):
        fake.train_run(cfg, run_dir=run_dir, progress=False)
    monkeypatch.setattr(ckpt, "_dump", real_dump)
    _, state = ckpt.load_latest(run_dir / "checkpoints")
    assert state["world_steps"] == 512  # the second checkpoint; the third never appeared
    assert len(read_metrics(run_dir)) > state["loop"]["metrics_lines"]

    fake.resume_run(run_dir, progress=False)
    assert _strip(read_metrics(run_dir)) == _strip(read_metrics(ref))
    assert len(ckpt.list_checkpoints(run_dir / "checkpoints")) == 2
    with pytest.raises(UserError, match="already finished"):
        fake.resume_run(run_dir, progress=False)


def test_nonfinite_stops_and_keeps_last_good_checkpoint(
    tmp_path: Path, fake: types.SimpleNamespace, monkeypatch: pytest.MonkeyPatch
) -> None:
    healthy = _FakeCoordinator.train_iteration

    def poisoned(self: _FakeCoordinator) -> Any:
        if self.ticks >= 150:
            raise NonFiniteError("drone_1: value loss is nan")
        return healthy(self)

    monkeypatch.setattr(_FakeCoordinator, "train_iteration", poisoned)
    cfg = _cfg(total_steps=2000, checkpoint_every_steps=256)
    with pytest.raises(TrainingDivergedError, match="drone_1: value loss is nan") as info:
        fake.train_run(cfg, run_dir=tmp_path / "nan", progress=False)
    assert "ckpt_000000000512.pkl" in str(info.value)
    names = [p.name for p in ckpt.list_checkpoints(tmp_path / "nan" / "checkpoints")]
    assert names[-1] == "ckpt_000000000512.pkl"
    assert not (tmp_path / "nan" / "models").exists()


def test_time_budget_counts_across_resumes(
    tmp_path: Path, fake: types.SimpleNamespace, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A fake clock: every update takes exactly 1 s, the budget is 10 s over both sessions."""
    clock = [0.0]
    healthy = _FakeCoordinator.train_iteration

    def one_second(self: _FakeCoordinator) -> Any:
        clock[0] += 1.0
        if self.ticks == 4 * self.n_steps and not self.resumed:
            os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C during the 5th update
        return healthy(self)

    def load(self: _FakeCoordinator, state: dict[str, Any]) -> None:
        self.rng.bit_generator.state, self.ticks = state["rng"], state["ticks"]
        self.resumed = True

    monkeypatch.setattr(run_mod, "_clock", lambda: clock[0])
    monkeypatch.setattr(_FakeCoordinator, "train_iteration", one_second)
    monkeypatch.setattr(_FakeCoordinator, "load_state_dict", load)
    cfg = load_config(
        SMOKE, ["train.total_steps=null", "train.time_budget_s=10", "train.tensorboard=false",
                "train.final_eval_episodes=1"],
    )  # fmt: skip
    run_dir = tmp_path / "timed"
    with pytest.raises(TrainingInterruptedError):
        fake.train_run(cfg, run_dir=run_dir, progress=False)
    _, state = ckpt.load_latest(run_dir / "checkpoints")
    assert state["loop"]["elapsed_s"] == 5.0
    fake.resume_run(run_dir, progress=False)
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["wall_time_s"] == 10.0
    assert summary["ticks"] == 10 * cfg.learner.n_steps  # not 5 + 10 updates


def test_resume_tolerates_keys_added_since_but_not_edits(
    tmp_path: Path, fake: types.SimpleNamespace, monkeypatch: pytest.MonkeyPatch
) -> None:
    healthy = _FakeCoordinator.train_iteration

    def interrupt_once(self: _FakeCoordinator) -> Any:
        if self.ticks == 3 * self.n_steps and not self.resumed:
            os.kill(os.getpid(), signal.SIGINT)
        return healthy(self)

    def load(self: _FakeCoordinator, state: dict[str, Any]) -> None:
        self.rng.bit_generator.state, self.ticks = state["rng"], state["ticks"]
        self.resumed = True

    monkeypatch.setattr(_FakeCoordinator, "train_iteration", interrupt_once)
    monkeypatch.setattr(_FakeCoordinator, "load_state_dict", load)
    run_dir = tmp_path / "old"
    with pytest.raises(TrainingInterruptedError):
        fake.train_run(_cfg(total_steps=400), run_dir=run_dir, progress=False)
    # As if written by an older version, before train.keep_checkpoints existed (default 3).
    path, state = ckpt.load_latest(run_dir / "checkpoints")
    del state["config"]["train"]["keep_checkpoints"]
    del state["format"]
    ckpt.save_checkpoint(path.parent, state["world_steps"], state, keep=3)
    data = yaml.safe_load((run_dir / "config.yaml").read_text())
    del data["train"]["keep_checkpoints"]
    data["learner"]["gamma"] = 0.5
    (run_dir / "config.yaml").write_text(yaml.safe_dump(data))
    with pytest.raises(UserError, match=r"\(changed: learner\.gamma\)"):
        fake.resume_run(run_dir, progress=False)
    data["learner"]["gamma"] = 0.99
    (run_dir / "config.yaml").write_text(yaml.safe_dump(data))
    fake.resume_run(run_dir, progress=False)
    assert json.loads((run_dir / "summary.json").read_text())["status"] == "completed"
