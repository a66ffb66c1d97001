"""Videos of an episode (``dronesearch render``) and training curves (``dronesearch plot``)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
import yaml
from PIL import Image

from dronesearch.agents.baselines import baseline_team
from dronesearch.agents.rollout import play_episodes
from dronesearch.cli.main import run_command
from dronesearch.cli.plot import read_returns
from dronesearch.eval.plots import plot_training, smooth
from dronesearch.experiment.config import load_config

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ROOT / "configs" / "smoke.yaml"


def fake_run(root: Path, returns: list[float]) -> Path:
    """A run folder with the config and metrics.jsonl that dronesearch train writes."""
    root.mkdir(parents=True)
    (root / "config.yaml").write_text(yaml.safe_dump(load_config(SMOKE).to_dict()))
    lines = [
        json.dumps({"episode": i, "team_return": float(r), "success": bool(r > 0)})
        for i, r in enumerate(returns)
    ]
    (root / "metrics.jsonl").write_text("\n".join(lines) + "\n")
    return root


def test_render_writes_the_same_episode_eval_plays(tmp_path, capsys):
    out = tmp_path / "lawnmower.gif"
    args = [
        "--config",
        str(SMOKE),
        "--policy",
        "lawnmower",
        "--out",
        str(out),
        "--episode",
        "3",
        "--coverage",
    ]
    assert run_command("render", args) == 0
    frames = iio.imread(out, index=None)
    cfg = load_config(SMOKE)
    ref = play_episodes(
        cfg.world,
        baseline_team("lawnmower", cfg.world, cfg.baselines, cfg.seed),
        4,
        cfg.eval.n_worlds,
        cfg.eval.seed,
    )
    # one frame for the start and one per step of episode 3
    assert frames.shape[0] == ref["steps"][3] + 1 and frames.shape[-1] == 3
    assert f"team return {ref['team_return'][3]:.1f}" in capsys.readouterr().out
    assert not np.array_equal(frames[0], frames[-1])


@pytest.mark.skipif(
    importlib.util.find_spec("imageio_ffmpeg") is None, reason="needs imageio-ffmpeg"
)
def test_render_mp4(tmp_path):
    out = tmp_path / "random.mp4"
    args = ["--config", str(SMOKE), "--policy", "random", "--out", str(out), "--max-steps", "5"]
    assert run_command("render", args) == 0
    frames = iio.imread(out, plugin="FFMPEG")
    assert 2 <= frames.shape[0] <= 6 and frames.shape[-1] == 3


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--policy", "greedy", "--out", "x.gif"], "unknown policy 'greedy'"),
        (["--policy", "learned", "--out", "x.gif"], "needs a run folder"),
        (["--policy", "lawnmower", "--out", "x.avi"], ".gif or .mp4"),
    ],
)
def test_render_bad_input(tmp_path, capsys, args, message):
    assert run_command("render", ["--config", str(SMOKE), *args]) == 2
    assert message in capsys.readouterr().err


def test_plot_writes_a_training_curve(tmp_path):
    rng = np.random.default_rng(0)
    runs = [
        fake_run(tmp_path / f"r{i}", list(np.linspace(-500, 1700, 40) + rng.normal(0, 200, 40)))
        for i in range(3)
    ]
    out = tmp_path / "curve.png"
    args = [*map(str, runs), "--out", str(out), "--window", "5"]
    assert run_command("plot", args) == 0
    with Image.open(out) as im:
        assert im.format == "PNG" and im.size[0] > 400 and im.size[1] > 250
        pixels = np.asarray(im.convert("RGB"))
    assert pixels.std() > 10  # something was drawn
    assert run_command("plot", [str(runs[0])]) == 0
    assert (runs[0] / "training.png").is_file()


def test_plot_bad_input(tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    assert run_command("plot", [str(empty)]) == 2
    assert "not a run folder" in capsys.readouterr().err
    run = fake_run(tmp_path / "run", [])
    assert run_command("plot", [str(run)]) == 2
    assert "no finished training episodes" in capsys.readouterr().err
    (run / "metrics.jsonl").write_text("{not json\n")
    assert run_command("plot", [str(run)]) == 2
    assert "metrics.jsonl:1" in capsys.readouterr().err


def test_read_returns_and_smoothing(tmp_path):
    run = fake_run(tmp_path / "run", [1.0, 2.0, 3.0, 4.0])
    assert np.array_equal(read_returns(run), [1.0, 2.0, 3.0, 4.0])
    assert np.allclose(smooth(np.array([1.0, 2.0, 3.0, 4.0]), 2), [1.0, 1.5, 2.5, 3.5])
    assert np.array_equal(smooth(np.array([1.0, 5.0]), 1), [1.0, 5.0])


def test_plot_training_marks_the_maximum(tmp_path):
    cfg = load_config(ROOT / "configs" / "paper.yaml").world
    bound = (cfg.max_team_return(cfg.max_steps), cfg.max_team_return(0))
    assert bound == pytest.approx((2430.0, 2700.0))
    path = plot_training(
        [np.zeros(20), np.ones(25)], ["a", "b"], tmp_path / "c.png", max_return=bound
    )
    with Image.open(path) as im:
        assert im.format == "PNG"
