"""RLlib beside this project: its extra keeps gymnasium, and its teams play in our evaluation.

``agents.rllib_team`` turns RLlib modules into a ``TeamPolicy``; ``evaluate_config(teams=)``
plays any outside team on the same paired episodes as the baselines. The training test is
``slow`` (Ray starts in seconds, PPO trains for a minute or more).
"""

from __future__ import annotations

import configparser
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from dronesearch.agents.baselines import baseline_team
from dronesearch.agents.rllib_team import RLlibTeam, policy_mapping
from dronesearch.envs.config import WorldConfig
from dronesearch.eval.evaluate import evaluate_config
from dronesearch.experiment.config import load_config

ROOT = Path(__file__).resolve().parent.parent


def extra(name: str) -> list[Requirement]:
    """The requirements of this project's extra ``name`` (setup.cfg)."""
    cfg = configparser.ConfigParser()
    cfg.read(ROOT / "setup.cfg")
    lines = cfg["options.extras_require"][name].strip().splitlines()
    return [Requirement(line) for line in lines if line.strip()]


def install_requires() -> list[Requirement]:
    cfg = configparser.ConfigParser()
    cfg.read(ROOT / "setup.cfg")
    lines = cfg["options"]["install_requires"].strip().splitlines()
    return [Requirement(line) for line in lines if line.strip()]


def test_rllib_extra_is_ray_s_own_list_without_its_gymnasium_pin() -> None:
    try:
        ray_requires = metadata.requires("ray") or []
    except metadata.PackageNotFoundError:
        pytest.skip("ray is not installed")
    theirs = {
        canonicalize_name(r.name)
        for r in map(Requirement, ray_requires)
        if r.marker is not None and r.marker.evaluate({"extra": "rllib"})
    }
    ours = {canonicalize_name(r.name) for r in extra("rllib")}
    ours |= {canonicalize_name(r.name) for r in install_requires()}
    assert "gymnasium" in theirs  # the pin this extra exists to leave out
    assert "gymnasium" not in {canonicalize_name(r.name) for r in extra("rllib")}
    assert theirs - ours == set(), "ray[rllib] needs packages the rllib extra lacks"


def test_rllib_imports_beside_this_project_s_gymnasium() -> None:
    pytest.importorskip("ray.rllib", exc_type=ImportError)
    (gym,) = [r for r in install_requires() if r.name == "gymnasium"]
    assert metadata.version("gymnasium") in gym.specifier  # not moved by RLlib


class FakeModule:
    """An RLModule's inference forward: logits = the first five observation values."""

    def __init__(self) -> None:
        self.batches: list[tuple[int, ...]] = []

    def forward_inference(self, batch: dict[str, Any]) -> dict[str, Any]:
        obs = batch["obs"]
        self.batches.append(tuple(obs.shape))
        return {"action_dist_inputs": obs[:, :5] * 10.0}


def test_team_acts_greedily_on_each_drone_s_own_logits() -> None:
    pytest.importorskip("ray.rllib", exc_type=ImportError)
    rng = np.random.default_rng(0)
    obs = rng.random((4, 3, 8)).astype(np.float32)
    shared = FakeModule()
    team = RLlibTeam([shared] * 3)
    actions = team.act(obs, np.zeros(4, dtype=bool))
    np.testing.assert_array_equal(actions, obs[:, :, :5].argmax(axis=-1))
    assert shared.batches == [(12, 8)]  # a shared module runs once on all drones
    own = [FakeModule() for _ in range(3)]
    np.testing.assert_array_equal(RLlibTeam(own).act(obs, np.zeros(4, dtype=bool)), actions)
    assert [m.batches for m in own] == [[(4, 8)]] * 3


def test_team_samples_from_its_own_generator() -> None:
    pytest.importorskip("ray.rllib", exc_type=ImportError)
    obs = np.zeros((64, 2, 8), dtype=np.float32)  # uniform logits: every action as likely
    team = RLlibTeam([FakeModule(), FakeModule()], seed=3)
    team.reseed(7)
    first = team.act(obs, np.zeros(64, dtype=bool), deterministic=False)
    team.reseed(7)
    np.testing.assert_array_equal(team.act(obs, np.zeros(64, dtype=bool), False), first)
    assert len(np.unique(first)) == 5  # sampled, not greedy


def test_policy_mapping_names_the_modules() -> None:
    assert policy_mapping("per_drone")("drone_2") == "drone_2"
    assert policy_mapping("shared")("drone_2") == "shared"
    with pytest.raises(ValueError, match="sharing must be one of"):
        policy_mapping("central")


def test_an_outside_team_plays_the_same_episodes_as_the_baselines() -> None:
    cfg = load_config(ROOT / "configs" / "smoke.yaml")
    outside = baseline_team("lawnmower", cfg.world, cfg.baselines, seed=cfg.seed)
    out = evaluate_config(
        cfg, ["lawnmower", "random"], episodes=8, n_worlds=4, teams={"mine": outside}
    )
    per = out["per_episode"]
    np.testing.assert_array_equal(per["mine"]["team_return"], per["lawnmower"]["team_return"])
    assert [(c["a"], c["b"]) for c in out["comparisons"]] == [
        ("mine", "lawnmower"),
        ("mine", "random"),
    ]
    with pytest.raises(ValueError, match="are policy names"):
        evaluate_config(cfg, ["random"], episodes=2, teams={"lawnmower": outside})


@pytest.mark.slow
@pytest.mark.interop
@pytest.mark.filterwarnings("ignore:.*Overriding environment")
@pytest.mark.parametrize("sharing", ["per_drone", "shared"])
def test_rllib_ppo_team_is_evaluated_beside_the_baselines(sharing: str) -> None:
    ray = pytest.importorskip("ray")
    pytest.importorskip("ray.rllib", exc_type=ImportError)
    from dronesearch.agents.rllib_team import ppo_config

    cfg = load_config(ROOT / "configs" / "smoke.yaml")  # 2 drones, 60 steps, 20 x 15 m
    world: WorldConfig = cfg.world
    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
    try:
        config = ppo_config(
            world, sharing, hidden=(32,), rollout_fragment_length=60, train_batch_size=360,
            minibatch_size=120, num_epochs=1,
        )  # fmt: skip
        algo = config.build_algo()
        try:
            for _ in range(2):
                algo.train()
            team = RLlibTeam.from_algorithm(algo, world.n_drones, sharing)
            out = evaluate_config(cfg, ["random"], episodes=8, n_worlds=4, teams={"ppo": team})
        finally:
            algo.stop()
    finally:
        ray.shutdown()
    summary = out["policies"]["ppo"]
    assert summary["episodes"] == 8
    assert np.isfinite(out["per_episode"]["ppo"]["team_return"]).all()
    assert [(c["a"], c["b"]) for c in out["comparisons"]] == [("ppo", "random")]
