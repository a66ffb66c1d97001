"""Real sweeps: the smoke config trained and evaluated, on the local pool and on local Ray.

A tiny sweep (2 team sizes x 2 seeds, a few hundred world-steps each). Checks the summary
rows against each trial's own files, that the backends agree (same config and seed, same
result), and that a trial cut off mid-training resumes from its checkpoint.
"""

from __future__ import annotations

import csv
import json
import math
import textwrap
from pathlib import Path

import pytest

import dronesearch.train.run
from dronesearch.cli import main as cli
from dronesearch.experiment.rundir import read_metrics
from dronesearch.sweeps.backends import RayBackend, SerialBackend
from dronesearch.sweeps.layout import RUN_DIR, TRIALS_DIR
from dronesearch.sweeps.report import return_metric
from dronesearch.sweeps.spec import load_sweep
from dronesearch.sweeps.sweep import FINAL_FRACTION, run_sweep

SMOKE = Path(__file__).resolve().parent.parent / "configs" / "smoke.yaml"
IDS = ["n_drones=2__seed=0", "n_drones=2__seed=1", "n_drones=3__seed=0", "n_drones=3__seed=1"]


def tiny_sweep(tmp_path: Path, name: str = "tiny", eval_block: str = "") -> Path:
    body = f"""\
        name: {name}
        base: {SMOKE}
        grid:
          world.n_drones: [2, 3]
        overrides:
          train.total_steps: 320
          train.checkpoint_every_steps: 160
          train.final_eval_episodes: 4
        seeds: [0, 1]
        """
    path = tmp_path / f"{name}.yaml"
    path.write_text(textwrap.dedent(body) + textwrap.dedent(eval_block))
    return path


EVAL = """\
    eval:
      episodes: 8
      policies: [learned, random]
    """


def check_rows(sweep_dir: Path) -> dict[str, dict[str, str]]:
    """Every trial ok, and each row consistent with the trial's run folder."""
    rows = {r["trial_id"]: r for r in csv.DictReader((sweep_dir / "summary.csv").open())}
    assert sorted(rows) == sorted(IDS)
    for trial_id, row in rows.items():
        assert row["status"] == "ok", row["error"]
        assert row["world.n_drones"] == trial_id.split("__")[0].split("=")[1]
        run = sweep_dir / TRIALS_DIR / trial_id / RUN_DIR
        returns = [m["team_return"] for m in read_metrics(run)]
        k = max(1, round(len(returns) * FINAL_FRACTION))
        assert int(row["train_episodes"]) == len(returns) > 0
        assert float(row["final_train_return"]) == pytest.approx(sum(returns[-k:]) / k)
        assert any((run / "models").iterdir())
        assert int(row["world_steps"]) >= 320  # the overridden budget, train.total_steps
        assert float(row["train_wall_time_s"]) > 0
    return rows


def test_local_pool_sweep_trains_and_evaluates(tmp_path):
    path = tiny_sweep(tmp_path, eval_block=EVAL)
    out = tmp_path / "out"
    assert cli.main(["sweep", str(path), "--out", str(out), "--workers", "2"]) == 0
    rows = check_rows(out / "tiny")
    for policy in ("learned", "random"):
        column = return_metric(rows[IDS[0]], policy)
        assert column is not None, f"no mean team return of {policy} in {list(rows[IDS[0]])}"
        assert all(math.isfinite(float(r[column])) for r in rows.values())
    summary = json.loads((out / "tiny" / "summary.json").read_text())
    assert [g["n"] for g in summary["groups"]] == [2, 2]
    assert (out / "tiny" / "returns.png").stat().st_size > 0
    assert (out / "tiny" / "learning_curves.png").stat().st_size > 0


def test_ray_sweep_matches_a_serial_rerun(tmp_path):
    pytest.importorskip("ray")
    sweep = load_sweep(tiny_sweep(tmp_path, eval_block="eval:\n  enabled: false\n"))
    ray_out = run_sweep(sweep, tmp_path / "ray", RayBackend(workers=2), log=lambda _: None)
    assert sorted(ray_out.ran) == sorted(IDS)
    check_rows(tmp_path / "ray" / "tiny")
    # Same config and seed in another process and backend: the same training.
    serial = run_sweep(
        sweep, tmp_path / "serial", SerialBackend(), only=lambda t: t == IDS[3], log=lambda _: None
    )
    for key in ("final_train_return", "train_episodes"):
        assert serial.results[IDS[3]][key] == ray_out.results[IDS[3]][key]


def test_interrupted_trial_resumes_from_its_checkpoint(tmp_path, monkeypatch):
    sweep = load_sweep(tiny_sweep(tmp_path, eval_block="eval:\n  enabled: false\n"))
    only = {"only": lambda t: t == IDS[0], "log": lambda _: None}
    real_save = dronesearch.train.run.ckpt.save_checkpoint

    def save_then_crash(*args, **kwargs):
        real_save(*args, **kwargs)
        raise RuntimeError("power cut after the first checkpoint")

    monkeypatch.setattr(dronesearch.train.run.ckpt, "save_checkpoint", save_then_crash)
    first = run_sweep(sweep, tmp_path / "out", SerialBackend(), **only)
    assert first.failed == [IDS[0]]
    assert "power cut" in first.results[IDS[0]]["error"]
    monkeypatch.setattr(dronesearch.train.run.ckpt, "save_checkpoint", real_save)
    second = run_sweep(sweep, tmp_path / "out", SerialBackend(), **only)
    assert second.failed == [] and second.ran == [IDS[0]]
    run = tmp_path / "out" / "tiny" / TRIALS_DIR / IDS[0] / RUN_DIR
    assert len(json.loads((run / "meta.json").read_text())["resumed_utc"]) == 1
    # The resumed run ends where an uninterrupted one ends.
    fresh = run_sweep(sweep, tmp_path / "fresh", SerialBackend(), **only)
    assert (
        fresh.results[IDS[0]]["final_train_return"] == second.results[IDS[0]]["final_train_return"]
    )
    strip = [{k: v for k, v in m.items() if k != "wall_time_s"} for m in read_metrics(run)]
    fresh_run = tmp_path / "fresh" / "tiny" / TRIALS_DIR / IDS[0] / RUN_DIR
    assert strip == [
        {k: v for k, v in m.items() if k != "wall_time_s"} for m in read_metrics(fresh_run)
    ]
