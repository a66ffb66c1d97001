"""The ``world`` benchmark suite: throughput of the batched simulator core and PettingZoo env.

Drone-steps per second of ``envs.core.BatchedSearchWorld`` for B = 1, 64, 1024, 4096 worlds
of the paper's team (3 drones, 3 targets), with the ``paper`` features and with
``paper,time,coverage``, on pre-drawn random actions; and joint steps per second of the
PettingZoo env (one world).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dronesearch.bench.harness import BenchOptions, best_rate
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS, BatchedSearchWorld
from dronesearch.envs.drone_search_v0 import parallel_env

FEATURE_SETS = (("paper",), ("paper", "time", "coverage"))
"""The observation feature sets the suite times."""


def bench_core(features: tuple[str, ...], n_worlds: int, opts: BenchOptions) -> dict[str, Any]:
    """Drone-steps per second of ``BatchedSearchWorld`` with random actions (auto-reset on)."""
    cfg = WorldConfig(n_drones=3, n_targets=3, observation={"features": list(features)})
    world = BatchedSearchWorld(cfg, n_worlds, seed=opts.seed)
    n_draws = 64  # actions are drawn before timing and cycled
    rng = np.random.default_rng(opts.seed)
    actions = rng.integers(0, N_ACTIONS, size=(n_draws, n_worlds, cfg.n_drones))
    for i in range(8):  # warm-up
        world.step(actions[i])
    n = cfg.n_drones
    rate, cpu_rate = best_rate(lambda i: world.step(actions[i % n_draws]), n_worlds * n, opts)
    return {
        "bench": "core",
        "features": ",".join(features),
        "worlds": n_worlds,
        "drone_steps_per_s": round(rate),
        "world_steps_per_s": round(rate / n),
        "drone_steps_per_cpu_s": round(cpu_rate),
    }


def bench_pettingzoo(opts: BenchOptions) -> dict[str, Any]:
    """Joint steps per second of the PettingZoo ``ParallelEnv`` (random actions, one world)."""
    row: dict[str, Any] = {"bench": "pettingzoo", "features": "paper", "worlds": 1}
    env = parallel_env()
    env.reset(seed=opts.seed)
    rng = np.random.default_rng(opts.seed)
    draws = rng.integers(0, N_ACTIONS, size=(1024, len(env.possible_agents))).tolist()

    def step(i: int) -> None:
        if not env.agents:
            env.reset()
        acts = draws[i % len(draws)]
        env.step({a: acts[k] for k, a in enumerate(env.agents)})

    rate, cpu_rate = best_rate(step, 1.0, opts)
    n = len(env.possible_agents)
    row["drone_steps_per_s"] = round(rate * n)
    row["env_steps_per_s"] = round(rate)
    row["drone_steps_per_cpu_s"] = round(cpu_rate * n)
    return row


def run(opts: BenchOptions) -> list[dict[str, Any]]:
    """The ``world`` suite: the batched core for every B and feature set, then PettingZoo."""
    rows = [bench_core(f, b, opts) for f in FEATURE_SETS for b in opts.worlds]
    rows.append(bench_pettingzoo(opts))
    return rows
