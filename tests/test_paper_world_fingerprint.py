"""The paper's world stays bit for bit what it was before the dynamic options (issue 13).

The fingerprints below were recorded from the code BEFORE moving targets, wind and drone
failures were added (commit 92fca19), by running this file's ``fingerprint_*`` functions
against that checkout. With every new option off (the default), the same seeds must give the
same positions, found flags, estimates, rewards, observations and episode statistics: a
sha256 over a few hundred random-action steps of a few seeds and configs, in the batched
core and in the PettingZoo env.

To re-record (only if the paper's world is meant to change):
``python -c "from tests.test_paper_world_fingerprint import main; main()"``.
"""

from __future__ import annotations

import hashlib
from typing import Any

import numpy as np
import pytest

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS, BatchedSearchWorld
from dronesearch.envs.drone_search_v0 import parallel_env

STEPS = 300
PAPER_KEYS = (
    "area_covered",
    "crashes",
    "drone_returns",
    "localisation_error_m",
    "steps",
    "success",
    "targets_found",
    "team_return",
    "world",
)
"""The episode statistics of the paper's world (new keys may be added beside them)."""
SEEDS = (0, 1, 2)

CORE_CASES: dict[str, dict] = {
    "paper_b1": {"n_worlds": 1, "cfg": {}},
    "paper_b8_short": {"n_worlds": 8, "cfg": {"max_steps": 60}},
    "all_features_random_start": {
        "n_worlds": 4,
        "cfg": {
            "max_steps": 80,
            "start": "random",
            "n_targets": 5,
            "observation": {"features": ["paper", "time", "coverage"]},
        },
    },
    "edge_wide_camera": {
        "n_worlds": 3,
        "cfg": {"max_steps": 120, "start": "edge", "camera": {"fov_deg": 120.0}},
    },
}

RECORDED_CORE = {
    "paper_b1": "cf1e9237615c08353d0df23070a6204b60179a23003147fd06a353d2622f3a48",
    "paper_b8_short": "a99be038751577af2b5b8f205a52b214f1b434529d7dd8d5ed2e58d34a854155",
    "all_features_random_start": "8b810360777b44d828880223f3cc07546979eb268dc7a61150e37283d9f35484",
    "edge_wide_camera": "0e6d7de8cf7b26ec67882b2595d8cc8fa3d03c7e4c11965cd97684dfbabab5df",
}
RECORDED_PETTINGZOO = "ded5b0136e271da728f064a549af9d186d6841e9758ebaa22c87cfa7d4d400e3"


def _feed(h: Any, *arrays: object) -> None:
    for a in arrays:
        arr = np.ascontiguousarray(np.asarray(a))
        h.update(str(arr.dtype).encode() + str(arr.shape).encode())
        h.update(arr.tobytes())


def fingerprint_core(case: str) -> str:
    """sha256 of the batched core's trajectories for one case, over every seed."""
    spec = CORE_CASES[case]
    h = hashlib.sha256()
    for seed in SEEDS:
        cfg = WorldConfig(**spec["cfg"])
        world = BatchedSearchWorld(cfg, spec["n_worlds"], seed=seed, track_coverage=True)
        actions = np.random.default_rng(1000 + seed).integers(
            0, N_ACTIONS, size=(STEPS, spec["n_worlds"], cfg.n_drones)
        )
        _feed(h, world.reset(seed=seed))
        for a in actions:
            res = world.step(a)
            _feed(h, world.pos, world.heading, world.speed, world.yaw, world.operative)
            _feed(h, world.targets, world.found, world.estimates, world.t)
            _feed(h, res.obs, res.final_obs, res.rewards, res.shared, res.acted, res.crashed)
            _feed(h, res.terminated, res.truncated, world.team_return, world.drone_returns)
            if res.episodes:
                for key in PAPER_KEYS:
                    _feed(h, key.encode(), res.episodes[key])
        _feed(h, world.state(oracle=True))
    return h.hexdigest()


def fingerprint_pettingzoo() -> str:
    """sha256 of the PettingZoo env's observations, rewards, flags and team infos."""
    h = hashlib.sha256()
    for seed in SEEDS:
        env = parallel_env(max_cycles=150)
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(2000 + seed)
        for a in sorted(obs):
            _feed(h, obs[a])
        for _ in range(STEPS):
            if not env.agents:
                obs, _ = env.reset()
                for a in sorted(obs):
                    _feed(h, obs[a])
            acts = {a: int(rng.integers(0, N_ACTIONS)) for a in env.agents}
            obs, rew, term, trunc, infos = env.step(acts)
            for a in sorted(obs):
                _feed(h, a.encode(), obs[a], rew[a], term[a], trunc[a])
                team = infos[a].get("team")
                if team is not None:
                    old = sorted((k, team[k]) for k in PAPER_KEYS if k in team)
                    _feed(h, repr(old).encode())
                _feed(h, repr(infos[a].get("crashed")).encode())
            _feed(h, env.state())
    return h.hexdigest()


@pytest.mark.parametrize("case", sorted(CORE_CASES))
def test_default_world_core_matches_pre_issue13_fingerprint(case):
    assert fingerprint_core(case) == RECORDED_CORE[case]


def test_default_world_pettingzoo_matches_pre_issue13_fingerprint():
    assert fingerprint_pettingzoo() == RECORDED_PETTINGZOO


def main() -> None:
    """Print the fingerprints of the code on the path (to record them)."""
    for case in sorted(CORE_CASES):
        print(f'    "{case}": "{fingerprint_core(case)}",')
    print(f'RECORDED_PETTINGZOO = "{fingerprint_pettingzoo()}"')
