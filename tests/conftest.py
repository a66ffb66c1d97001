"""Fixtures shared by several test modules."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from stable_baselines3 import A2C

from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.vec_env import LockstepWorld
from dronesearch.experiment.config import load_config

SMOKE = Path(__file__).resolve().parents[1] / "configs" / "smoke.yaml"


@pytest.fixture(scope="session")
def untrained_team_run(tmp_path_factory) -> Path:
    """A run folder of ``configs/smoke.yaml`` with untrained models saved as a run saves them."""
    cfg = load_config(SMOKE)
    run = tmp_path_factory.mktemp("team") / "run"
    (run / "models").mkdir(parents=True)
    (run / "config.yaml").write_text(yaml.safe_dump(cfg.to_dict()))
    joint = LockstepWorld(BatchedSearchWorld(cfg.world, n_worlds=1, seed=0))
    for i, view in enumerate(joint.views):
        kw = {"net_arch": {"pi": [16], "vf": [16]}}
        A2C("MlpPolicy", view, policy_kwargs=kw, seed=i).save(run / "models" / f"drone_{i}.zip")
    return run
