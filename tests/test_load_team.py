"""``load_team``: a run's world, team and a ready env, for a user's own loop."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from dronesearch.agents.rollout import play_episodes
from dronesearch.eval.policies import load_team
from dronesearch.experiment.config import load_config
from dronesearch.experiment.errors import UserError

SMOKE = Path(__file__).resolve().parents[1] / "configs" / "smoke.yaml"


@pytest.fixture(scope="module")
def run(untrained_team_run) -> Path:
    """A run folder with untrained models saved as a run saves them (tests/conftest.py)."""
    return untrained_team_run


def test_load_team_plays_the_env_it_returns(run):
    loaded = load_team(run)
    world, team, env = loaded  # a named tuple
    assert world == load_config(SMOKE).world and env.cfg == world
    assert team.n_drones == world.n_drones
    for seed in range(3):
        obs, _ = env.reset(seed=seed)
        steps = 0
        while env.agents:
            actions = loaded.act(obs)
            assert set(actions) == set(env.agents)
            obs, _, _, _, infos = env.step(actions)
            steps += 1
        last = next(iter(infos.values()))
        assert last["team"]["steps"] == steps
    # The same team, batched, on the core: greedy actions of the same observations.
    ep = play_episodes(world, team, 4, 2, seed=0)
    assert ep["team_return"].shape == (4,)
    black = load_team(run, black_death=True)
    obs, _ = black.env.reset(seed=0)
    assert black.env.black_death and set(black.act(obs)) == set(black.env.possible_agents)


def test_act_fills_crashed_drones_and_passes_episode_start(run):
    loaded = load_team(run)
    obs, _ = loaded.env.reset(seed=1)
    calls = []
    inner = loaded.team.act

    def spy(batch, start, deterministic=True):
        calls.append((batch.copy(), start.copy()))
        return inner(batch, start, deterministic)

    loaded.team.act = spy
    loaded.act(obs)
    loaded.env.step(loaded.act(obs))
    partial = dict(obs)
    partial.pop("drone_0")
    loaded.act(partial)
    assert calls[0][1].tolist() == [True] and calls[-1][1].tolist() == [False]
    assert not calls[-1][0][0, 0].any() and calls[-1][0][0, 1].any()
    assert calls[0][0].dtype == np.float32


def test_not_a_run_is_a_user_error(tmp_path):
    with pytest.raises(UserError, match="not a run folder"):
        load_team(tmp_path)
    empty = tmp_path / "empty"
    (empty / "models").mkdir(parents=True)
    (empty / "config.yaml").write_text(yaml.safe_dump(load_config(SMOKE).to_dict()))
    with pytest.raises(UserError, match="no trained models"):
        load_team(empty)
