"""Paired episodes, learned teams, ``evaluate_*`` and the ``dronesearch eval`` CLI."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image
from stable_baselines3 import A2C

from dronesearch.agents.baselines import baseline_team
from dronesearch.agents.config import BaselinesConfig
from dronesearch.agents.rollout import play_episodes
from dronesearch.agents.team import LearnedTeam
from dronesearch.cli.main import run_command
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import EPISODE_KEYS, BatchedSearchWorld
from dronesearch.envs.vec_env import LockstepWorld
from dronesearch.eval.evaluate import evaluate_config, evaluate_run
from dronesearch.eval.report import format_table
from dronesearch.experiment.config import load_config
from dronesearch.experiment.errors import UserError

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ROOT / "configs" / "smoke.yaml"
PARAMS = BaselinesConfig()


def save_models(cfg: WorldConfig, models: Path, shared: bool = False) -> list[A2C]:
    """Untrained SB3 A2C models built against the DroneVecEnv views, saved as a run does."""
    joint = LockstepWorld(BatchedSearchWorld(cfg, n_worlds=2, seed=0))
    kw = {"net_arch": {"pi": [16], "vf": [16]}}
    out = []
    models.mkdir(parents=True, exist_ok=True)
    for i, view in enumerate(joint.views):
        model = A2C("MlpPolicy", view, policy_kwargs=kw, seed=i, device="cpu")
        out.append(model)
        if shared:
            model.save(models / "shared.zip")
            break
        model.save(models / f"drone_{i}.zip")
    return out


def make_run(
    root: Path, overrides: list[str] | None = None, model_world: WorldConfig | None = None
) -> Path:
    cfg = load_config(SMOKE, overrides)
    run = root / "run"
    run.mkdir(parents=True)
    (run / "config.yaml").write_text(yaml.safe_dump(cfg.to_dict()))
    save_models(model_world or cfg.world, run / "models")
    return run


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory) -> Path:
    return make_run(tmp_path_factory.mktemp("eval"))


def test_identical_policies_give_identical_episodes():
    cfg = WorldConfig(n_drones=3, max_steps=200)
    a = play_episodes(cfg, baseline_team("random", cfg, PARAMS, seed=4), 30, 8, seed=1)
    b = play_episodes(cfg, baseline_team("random", cfg, PARAMS, seed=4), 30, 8, seed=1)
    for key in (*EPISODE_KEYS, "targets", "found", "drone_returns", "coverage_grid"):
        assert np.array_equal(a[key], b[key], equal_nan=True), key
    assert a["team_return"].size == 30 and np.array_equal(a["episode"], np.arange(30))
    other = play_episodes(cfg, baseline_team("random", cfg, PARAMS, seed=5), 30, 8, seed=1)
    assert not np.array_equal(a["team_return"], other["team_return"])


def test_every_policy_meets_the_same_target_layouts():
    cfg = WorldConfig(max_steps=200)
    layouts = [
        play_episodes(cfg, baseline_team(name, cfg, PARAMS, seed=0), 20, 8, seed=2)["targets"]
        for name in ("random", "wall_avoiding", "lawnmower")
    ]
    assert np.array_equal(layouts[0], layouts[1]) and np.array_equal(layouts[0], layouts[2])
    assert len({tuple(t.ravel()) for t in layouts[0]}) == 20  # a new layout every episode
    shifted = play_episodes(cfg, baseline_team("random", cfg, PARAMS, seed=0), 20, 8, seed=3)
    assert not np.array_equal(shifted["targets"], layouts[0])


def test_a_shorter_evaluation_is_a_prefix_of_a_longer_one():
    cfg = WorldConfig(max_steps=100)
    team = baseline_team("wall_avoiding", cfg, PARAMS, seed=0)
    short = play_episodes(cfg, team, 5, 8, seed=9)
    long = play_episodes(cfg, team, 19, 8, seed=9)
    assert np.array_equal(short["team_return"], long["team_return"][:5])


def test_play_episodes_rejects_bad_arguments():
    cfg = WorldConfig()
    with pytest.raises(ValueError, match="episodes"):
        play_episodes(cfg, baseline_team("random", cfg, PARAMS, seed=0), 0, 8, seed=0)
    with pytest.raises(ValueError, match="drones"):
        play_episodes(WorldConfig(n_drones=2), baseline_team("random", cfg, PARAMS, 0), 4, 4, 0)


def test_learned_team_acts_like_its_models(tmp_path):
    cfg = load_config(SMOKE).world
    models = save_models(cfg, tmp_path / "models")
    team = LearnedTeam.load(tmp_path / "models", cfg.n_drones)
    obs = BatchedSearchWorld(cfg, n_worlds=16, seed=3).reset()
    acts = team.act(obs, np.ones(16, bool), deterministic=True)
    for i, model in enumerate(models):
        expected, _ = model.predict(obs[:, i], deterministic=True)
        assert np.array_equal(acts[:, i], expected)
    s1 = play_episodes(cfg, team, 10, 5, seed=0, deterministic=False)
    s2 = play_episodes(cfg, team, 10, 5, seed=0, deterministic=False)
    assert np.array_equal(s1["team_return"], s2["team_return"])  # sampling is seeded
    save_models(cfg, tmp_path / "shared", shared=True)
    shared = LearnedTeam.load(tmp_path / "shared", cfg.n_drones)
    assert shared.policies[0] is shared.policies[1]
    with pytest.raises(FileNotFoundError, match=r"drone_2\.zip"):
        LearnedTeam.load(tmp_path / "models", 3)


def test_evaluate_run_writes_its_files(smoke_run):
    summary = evaluate_run(smoke_run, episodes=6)
    out = smoke_run / "eval"
    data = json.loads((out / "eval.json").read_text())
    assert list(data["policies"]) == ["learned", "random", "wall_avoiding", "lawnmower"]
    assert data["episodes"] == 6 and data["deterministic"] is True
    assert {c["b"] for c in data["comparisons"]} == {"random", "wall_avoiding", "lawnmower"}
    assert data["policies"]["lawnmower"]["team_return"]["mean"] == pytest.approx(
        summary["policies"]["lawnmower"]["team_return"]["mean"]
    )
    with (out / "episodes.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4 * 6 and {"policy", "episode", "team_return", "drone_1_return"} <= set(
        rows[0]
    )
    lawnmower_rows = [r for r in rows if r["policy"] == "lawnmower"]
    assert [float(r["team_return"]) for r in lawnmower_rows] == pytest.approx(
        summary["per_episode"]["lawnmower"]["team_return"], abs=1e-3
    )
    for png in ("returns.png", "coverage.png"):
        with Image.open(out / png) as im:
            assert im.format == "PNG" and im.size[0] > 300


def test_evaluate_config_baselines_only(tmp_path):
    cfg = load_config(SMOKE)
    s = evaluate_config(cfg, None, 4, seed=0, deterministic=None, out_dir=None)
    assert list(s["policies"]) == ["random", "wall_avoiding", "lawnmower"]
    assert not (tmp_path / "eval.json").exists()
    paper = evaluate_config(
        load_config(ROOT / "configs" / "paper.yaml"), ["random"], 2, 0, None, None
    )
    assert paper["paper"]["random"] == -1314.72


def test_wall_avoiding_safe_is_a_policy_on_request():
    """Accepted by eval, configs and train.teammates; the default set stays the paper's."""
    cfg = load_config(SMOKE, ["eval.policies=[wall_avoiding, wall_avoiding_safe]"])
    s = evaluate_config(cfg, None, 4, seed=0, deterministic=None, out_dir=None)
    assert list(s["policies"]) == ["wall_avoiding", "wall_avoiding_safe"]
    assert "wall_avoiding_safe" in format_table(s)
    mixed = load_config(SMOKE, ["train.teammates={1: wall_avoiding_safe}"])
    assert mixed.train.teammates == {1: "wall_avoiding_safe"}
    assert "wall_avoiding_safe" not in load_config(SMOKE).eval.policies


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"policies": ["greedy"]}, "unknown policy 'greedy'"),
        ({"episodes": 0}, "at least 1"),
    ],
)
def test_evaluate_rejects_bad_arguments(smoke_run, kwargs, message):
    with pytest.raises(UserError, match=message):
        evaluate_run(smoke_run, write=False, **{"episodes": 2, **kwargs})


def test_learned_needs_a_run():
    with pytest.raises(UserError, match="needs a run folder"):
        evaluate_config(load_config(SMOKE), ["learned"], 2, 0, None, None)


def test_bad_run_folders(tmp_path):
    no_models = make_run(tmp_path / "a")
    for p in (no_models / "models").iterdir():
        p.unlink()
    with pytest.raises(UserError, match="no trained models"):
        evaluate_run(no_models, episodes=2, write=False)
    three = make_run(
        tmp_path / "b", model_world=WorldConfig(area_width_m=20, area_height_m=15, n_drones=3)
    )
    with pytest.raises(UserError, match="models for 3 drones"):
        evaluate_run(three, episodes=2, write=False)
    layout = make_run(tmp_path / "c", overrides=["world.observation.features=[paper, time]"])
    (layout / "config.yaml").write_text(yaml.safe_dump(load_config(SMOKE).to_dict()))
    with pytest.raises(UserError, match="another observation layout"):
        evaluate_run(layout, episodes=2, write=False)
    with pytest.raises(UserError, match="not a run folder"):
        evaluate_run(tmp_path, episodes=2, write=False)


def test_cli_exit_status_and_messages(smoke_run, capsys):
    assert run_command("eval", ["--config", str(SMOKE), "--policies", "bogus"]) == 2
    assert "unknown policy 'bogus'" in capsys.readouterr().err
    assert run_command("eval", [str(smoke_run), "--config", str(SMOKE)]) == 2
    assert "not both" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:  # argparse: usage error, status 2
        run_command("eval", ["--config", str(SMOKE), "--episodes", "0"])
    assert exc.value.code == 2 and "must be in [1, " in capsys.readouterr().err


def test_cli_subprocess_good_and_bad(smoke_run, tmp_path):
    out = tmp_path / "out"
    good = subprocess.run(
        [
            sys.executable,
            "-m",
            "dronesearch",
            "eval",
            str(smoke_run),
            "--episodes",
            "4",
            "--out",
            str(out),
            "--quiet",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert good.returncode == 0, good.stderr
    assert "learned" in good.stdout and "lawnmower" in good.stdout and (out / "eval.json").is_file()
    empty = tmp_path / "empty"
    empty.mkdir()
    bad = subprocess.run(
        [sys.executable, "-m", "dronesearch", "eval", str(empty)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert bad.returncode == 2 and "not a run folder" in bad.stderr
    assert "Traceback" not in bad.stderr


# -------------------------------------------------------------- a trained run in a changed world
def test_a_run_is_evaluated_in_a_changed_world_only_with_its_own_out(smoke_run, tmp_path):
    base = evaluate_run(smoke_run, episodes=6, write=False, n_worlds=3)
    fail = ["world.failures.scheduled=[{drone: 0, step: 5}]"]
    changed = evaluate_run(
        smoke_run, episodes=6, out_dir=tmp_path / "fail", n_worlds=3, world_overrides=fail
    )
    assert changed["world_overrides"] == fail and "world_overrides" not in base
    for name, s in changed["policies"].items():
        assert base["policies"][name]["failures_per_episode"] == 0.0
        assert 0.0 < s["failures_per_episode"] <= 1.0, name  # unless drone 0 crashed before 5
    header = (tmp_path / "fail" / "episodes.csv").read_text().splitlines()[0]
    assert "failures" in header and "localisation_error_end_m" in header
    with pytest.raises(UserError, match="give --out"):
        evaluate_run(smoke_run, episodes=2, world_overrides=fail)
    with pytest.raises(UserError, match=r"allowed keys: world\.targets_motion"):
        evaluate_run(smoke_run, episodes=2, write=False, world_overrides=["world.n_drones=2"])
    with pytest.raises(UserError, match=r"world\.wind\.gust_std_mps: -1"):
        evaluate_run(
            smoke_run, episodes=2, write=False, world_overrides=["world.wind.gust_std_mps=-1"]
        )


def test_cli_evaluates_a_run_with_wind(smoke_run, tmp_path, capsys):
    out = tmp_path / "wind"
    argv = [str(smoke_run), "--episodes", "3", "--set", "world.wind.velocity_mps=[0.3, 0]"]
    assert run_command("eval", [*argv, "--out", str(out), "--quiet"]) == 0
    assert "failed" in capsys.readouterr().out and (out / "eval.json").is_file()
    assert run_command("eval", argv) == 2
    assert "give --out" in capsys.readouterr().err
