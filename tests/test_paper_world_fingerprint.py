"""The paper's world stays bit for bit what it was before the dynamic options were added.

The fingerprints below were recorded from the code BEFORE moving targets, wind and drone
failures were added (commit 92fca19), by running this file's ``fingerprint_*`` functions
against that checkout. With every new option off (the default), the same seeds must give the
same positions, found flags, estimates, rewards, observations and episode statistics: a
sha256 over a few hundred random-action steps of a few seeds and configs, in the batched
core and in the PettingZoo env.

The world's float32 trigonometry is numpy's, whose SIMD kernels round differently on CPUs of
different x86-64 levels (AVX-512, AVX2, SSE4.2), so the same code and seed give other bits
there. Hence one recorded set per level, each from that same commit: the first labelled
AVX-512 (it is neither of the other two, the only level above them), the AVX2 set on an
X86_V3 CPU, the SSE4.2 set there with ``NPY_DISABLE_CPU_FEATURES=X86_V3``. A fingerprint
must be one of them; off x86-64 nothing is recorded and the tests skip.

To re-record (only if the paper's world is meant to change, or for another CPU level):
``python -c "from tests.test_paper_world_fingerprint import main; main()"``.
"""

from __future__ import annotations

import hashlib
import os
import platform
import subprocess
import sys
from typing import Any

import numpy as np
import pytest

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS, BatchedSearchWorld
from dronesearch.envs.drone_search_v0 import parallel_env
from dronesearch.experiment.rundir import numpy_cpu_level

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

RECORDED_CORE: dict[str, dict[str, str]] = {
    "AVX-512": {
        "paper_b1": "cf1e9237615c08353d0df23070a6204b60179a23003147fd06a353d2622f3a48",
        "paper_b8_short": "a99be038751577af2b5b8f205a52b214f1b434529d7dd8d5ed2e58d34a854155",
        "all_features_random_start": "8b810360777b44d828880223f3cc07546979eb268dc7a61150e37283d9f35484",  # noqa: E501
        "edge_wide_camera": "0e6d7de8cf7b26ec67882b2595d8cc8fa3d03c7e4c11965cd97684dfbabab5df",
    },
    "AVX2 (X86_V3)": {
        "paper_b1": "b5e19256db9de939c8883fc738dec53c6476ac434c5089bb5bbe26d7e08e2487",
        "paper_b8_short": "ef63e467ef85b58a6f0eb24dd7d890a865951bffd425c9a3fa47ca0dfdfee433",
        "all_features_random_start": "13de03d09d564828fde7ad5bddb853a712093bca432dd31067a97d612313ca67",  # noqa: E501
        "edge_wide_camera": "23b07b91f2c3f131264e7ed8e5c693ab3d9f21ae2ab1e377b9c425a31a8b00c1",
    },
    "SSE4.2 (X86_V2)": {
        "paper_b1": "8a2c8fc4c212bbf6e0c232e800b312542be7d0279f3d9a38edb59784fc383786",
        "paper_b8_short": "6727ba0e613178d05f104d343f9f612e4755a1dca0a7e45d2976ca4d00ef33c3",
        "all_features_random_start": "4f047fbfe906de031bdbfc0d32db1dbda6e6ceae35b32c882a8c83ac0ab62678",  # noqa: E501
        "edge_wide_camera": "d9b7904624a734dc91a7681dc9d011dca1973e8b99b46859f544c902006a88d2",
    },
}
"""sha256 of each core case, per CPU level of numpy's kernels."""
RECORDED_PETTINGZOO: dict[str, str] = {
    "AVX-512": "ded5b0136e271da728f064a549af9d186d6841e9758ebaa22c87cfa7d4d400e3",
    "AVX2 (X86_V3)": "1ea3524495bcf329138208f8924dea15d52373e1c6e280fdeedf7ff0c26f1ca3",
    "SSE4.2 (X86_V2)": "fe4a5647ecf390d2c9e0b6d313b79b0931ddba49647be924b84daff33ee2befc",
}
"""sha256 of the PettingZoo env's run, per CPU level of numpy's kernels."""
pytestmark = pytest.mark.skipif(
    platform.machine().lower() not in ("x86_64", "amd64"),
    reason="fingerprints are recorded for x86-64 CPUs only (numpy's kernels round per CPU)",
)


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
def test_default_world_core_matches_the_recorded_fingerprint(case):
    got = fingerprint_core(case)
    recorded = {level: cases[case] for level, cases in RECORDED_CORE.items()}
    assert got in recorded.values(), (
        f"{case}: {got} is none of the recorded fingerprints {recorded}; numpy here: "
        f"{numpy_cpu_level()}. If the code did not change the world, this CPU level is new: record "
        "its set from commit 92fca19 (module docstring)."
    )


def test_default_world_pettingzoo_matches_the_recorded_fingerprint():
    got = fingerprint_pettingzoo()
    assert got in RECORDED_PETTINGZOO.values(), (
        f"{got} is none of {RECORDED_PETTINGZOO}; numpy here: {numpy_cpu_level()}"
    )


def test_numpy_cpu_level_names_the_kernel_numpy_dispatches_to():
    """meta.json's ``numpy_cpu_level`` follows numpy's own dispatch: with its AVX2 and AVX-512
    kernels switched off, numpy runs its baseline (X86_V2) kernels, and the level says so."""
    here = numpy_cpu_level()
    assert here in ("X86_V2", "X86_V3", "X86_V4"), here
    env = {**os.environ, "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4"}
    probe = "from dronesearch.experiment.rundir import numpy_cpu_level; print(numpy_cpu_level())"
    out = subprocess.run(
        [sys.executable, "-c", probe], env=env, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "X86_V2"


def main() -> None:
    """Print the fingerprints of the code on the path (to record them)."""
    for case in sorted(CORE_CASES):
        print(f'    "{case}": "{fingerprint_core(case)}",')
    print(f'RECORDED_PETTINGZOO = "{fingerprint_pettingzoo()}"')
