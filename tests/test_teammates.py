"""Baselines as fixed teammates in a training config (``train.teammates``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dronesearch.agents.team import MixedTeam
from dronesearch.eval.evaluate import evaluate_run
from dronesearch.eval.policies import load_learned
from dronesearch.experiment.config import load_config
from dronesearch.experiment.errors import ConfigError
from dronesearch.train.run import train_run

SMOKE = Path(__file__).resolve().parent.parent / "configs" / "smoke.yaml"


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("train.teammates={5: random}", "names drones [5], but world.n_drones=2"),
        ("train.teammates={0: random, 1: sweep}", "leave at least one learner"),
        ("train.teammates={1: greedy}", "train.teammates.1: 'greedy' is not allowed"),
    ],
)
def test_bad_teammates_fail_at_load(override: str, message: str) -> None:
    with pytest.raises(ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        load_config(SMOKE, [override])


def test_a_run_with_a_fixed_teammate_trains_only_the_learner(tmp_path: Path) -> None:
    cfg = load_config(SMOKE, ["train.teammates={1: wall_avoiding}", "train.final_eval_episodes=0"])
    assert cfg.learner_drones == [0]
    run = train_run(cfg, tmp_path, progress=False)
    assert sorted(p.name for p in (run / "models").glob("*.zip")) == ["drone_0.zip"]

    team = load_learned(run, load_config(run / "config.yaml"))
    assert isinstance(team, MixedTeam) and team.learners == [0] and list(team.fixed) == [1]
    obs = np.zeros((4, 2, team.learned.obs_shape[0]), dtype=np.float32)
    obs[:, :, 7:11] = 0.01  # every wall distance tiny: the wall-avoiding drone must move
    actions = team.act(obs, np.ones(4, dtype=bool))
    assert actions.shape == (4, 2) and np.all(actions[:, 1] < 4)

    summary = evaluate_run(run, ["learned", "random"], episodes=4, write=False)
    assert summary["policies"]["learned"]["episodes"] == 4
