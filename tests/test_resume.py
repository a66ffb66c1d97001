"""Reproducibility and exact resume of training runs, with the real learners (smoke config).

A run stopped by Ctrl-C (a real SIGINT, sent by the process to itself after a chosen
iteration, so the stop point is deterministic) and resumed must write the same
``metrics.jsonl`` (wall times aside) and end with the same parameters as an uninterrupted run.
"""

from __future__ import annotations

import os
import signal
from pathlib import Path
from typing import Any

import pytest
import torch
import yaml
from stable_baselines3 import A2C

from dronesearch.agents.coordinator import Coordinator
from dronesearch.experiment import checkpoint as ckpt
from dronesearch.experiment.config import load_config
from dronesearch.experiment.errors import TrainingInterruptedError, UserError
from dronesearch.experiment.rundir import read_metrics
from dronesearch.train import run as run_mod

SMOKE = Path(__file__).resolve().parent.parent / "configs" / "smoke.yaml"
SETS = ["train.total_steps=640", "train.tensorboard=false", "train.final_eval_episodes=4"]


def _strip(path: Path) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in read_metrics(path)]


def _params(models_dir: Path) -> dict[str, torch.Tensor]:
    out = {}
    for zip_path in sorted(models_dir.glob("*.zip")):
        model = A2C.load(zip_path, device="cpu")
        for key, value in model.policy.state_dict().items():
            out[f"{zip_path.stem}.{key}"] = value
    return out


def _interrupt_after(iterations: int, crash: bool = False) -> type[Coordinator]:
    """A coordinator that sends SIGINT to this process (or raises, with ``crash``) after its
    ``iterations``-th update."""

    class Interrupting(Coordinator):
        calls = 0

        def train_iteration(self) -> Any:
            res = super().train_iteration()
            Interrupting.calls += 1
            if Interrupting.calls == iterations:
                if crash:
                    raise RuntimeError("simulated crash")
                os.kill(os.getpid(), signal.SIGINT)
            return res

    return Interrupting


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One uninterrupted smoke run (640 world-steps, checkpoints every 200)."""
    cfg = load_config(SMOKE, SETS)
    return run_mod.train_run(cfg, run_dir=tmp_path_factory.mktemp("ref") / "run", progress=False)


def test_same_seed_same_metrics(reference: Path, tmp_path: Path) -> None:
    again = run_mod.train_run(load_config(SMOKE, SETS), run_dir=tmp_path / "again", progress=False)
    assert len(read_metrics(reference)) >= 10
    assert _strip(again) == _strip(reference)
    other = run_mod.train_run(
        load_config(SMOKE, [*SETS, "seed=1"]), run_dir=tmp_path / "seed1", progress=False
    )
    assert _strip(other) != _strip(reference)


def test_interrupt_then_resume_equals_uninterrupted(
    reference: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    run_dir = tmp_path / "run"
    assert load_config(SMOKE, SETS).learner.batched_team  # the batched team's path resumes
    interrupting = _interrupt_after(9)  # 9 x 32 = 288 world-steps: past the checkpoint at 224
    with pytest.raises(TrainingInterruptedError, match="--resume") as info:
        run_mod.train_run(
            load_config(SMOKE, SETS), run_dir=run_dir, progress=False, coordinator=interrupting
        )
    assert info.value.saved and info.value.checkpoint is not None
    assert info.value.checkpoint.name == "ckpt_000000000288.pkl"
    assert not (run_dir / "summary.json").exists()

    run_mod.resume_run(run_dir, progress=False)
    assert _strip(run_dir) == _strip(reference)
    mine, ref = _params(run_dir / "models"), _params(reference / "models")
    assert mine.keys() == ref.keys() and len(mine) > 0
    assert all(torch.equal(mine[k], ref[k]) for k in ref)
    s_mine = yaml.safe_load((run_dir / "summary.json").read_text())
    s_ref = yaml.safe_load((reference / "summary.json").read_text())
    assert s_mine["final_eval"] == s_ref["final_eval"]
    assert s_mine["episodes"] == s_ref["episodes"]


def test_resume_from_periodic_checkpoint_after_a_crash(
    reference: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A crash (not Ctrl-C) after the checkpoint at 224: later metrics are cut back, redone."""
    run_dir = tmp_path / "run"
    interrupting = _interrupt_after(9, crash=True)
    with pytest.raises(RuntimeError, match="simulated crash"):
        run_mod.train_run(
            load_config(SMOKE, SETS), run_dir=run_dir, progress=False, coordinator=interrupting
        )
    latest, state = ckpt.load_latest(run_dir / "checkpoints")
    assert latest.name == "ckpt_000000000224.pkl"
    assert len(read_metrics(run_dir)) > state["loop"]["metrics_lines"]
    run_mod.resume_run(run_dir, progress=False)
    assert _strip(run_dir) == _strip(reference)


def test_resume_refuses_an_edited_config(reference: Path, tmp_path: Path) -> None:
    run_dir = tmp_path / "edited"
    run_mod.train_run(load_config(SMOKE, SETS), run_dir=run_dir, progress=False)
    (run_dir / "summary.json").unlink()  # not finished, as if it had crashed
    data = yaml.safe_load((run_dir / "config.yaml").read_text())
    data["learner"]["learning_rate"] = 0.1
    (run_dir / "config.yaml").write_text(yaml.safe_dump(data))
    with pytest.raises(UserError, match=r"learner\.learning_rate"):
        run_mod.resume_run(run_dir, progress=False)
    with pytest.raises(UserError, match="not a run folder"):
        run_mod.resume_run(tmp_path, progress=False)


def test_tensorboard_after_crash_and_resume_has_no_duplicates(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Events the crashed session logged after its last checkpoint are purged on resume."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    run_dir = tmp_path / "run"
    sets = [s for s in SETS if not s.startswith("train.tensorboard")]
    interrupting = _interrupt_after(9, crash=True)
    with pytest.raises(RuntimeError, match="simulated crash"):
        run_mod.train_run(
            load_config(SMOKE, sets), run_dir=run_dir, progress=False, coordinator=interrupting
        )
    run_mod.resume_run(run_dir, progress=False)
    acc = EventAccumulator(str(run_dir / "tb"))
    acc.Reload()
    steps = [e.step for e in acc.Scalars("team/return")]
    assert steps == [r["world_steps"] for r in read_metrics(run_dir)]
    throughput = [e.step for e in acc.Scalars("time/world_steps_per_s")]
    assert throughput == sorted(set(throughput)) and throughput[-1] >= 640


def test_train_world_is_the_world_the_learners_train_in(tmp_path: Path) -> None:
    seen = []

    class Spy(Coordinator):
        def __init__(self, world: Any, *args: Any, **kwargs: Any) -> None:
            seen.append(world)
            super().__init__(world, *args, **kwargs)

    sets = [*SETS, "train.world.geofence_m=1.6", "train.world.reward.geofence_penalty=500"]
    cfg = load_config(SMOKE, sets)
    run_dir = run_mod.train_run(cfg, tmp_path, progress=False, coordinator=Spy)
    assert [w.geofence_m for w in seen] == [1.6]
    assert seen[0].reward.geofence_penalty == 500.0
    saved = yaml.safe_load((run_dir / "config.yaml").read_text())
    assert saved["world"]["geofence_m"] is None  # evaluations play the world itself
    assert saved["train"]["world"] == {"geofence_m": 1.6, "reward": {"geofence_penalty": 500}}
