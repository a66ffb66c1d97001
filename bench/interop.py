"""Throughput of each way another RL library can step the world (docs/ECOSYSTEM.md).

``python -m dronesearch.bench.interop [--seconds S] [--repeat R]`` prints, for every path
whose library is installed, steps per second on uniformly random actions (no learner):

* ``world_steps_per_s``: steps of one world (the whole team moves once);
* ``learner_steps_per_s``: transitions a learner receives, i.e. world-steps x 3 for the
  multi-agent paths (every drone is an agent) and world-steps for the single-drone paths
  (the teammates are scripted);
* ``cpu_vs_core`` (the rows at a number of worlds the core is timed at): the row's
  world-steps per second of this process's CPU time over the core's, timed in the same
  run. CPU time is what a busy machine disturbs least (a wall-clock ratio of two rows
  timed a minute apart also measures how the machine's load changed in between).

The paths: the batched core itself (``BatchedSearchWorld.step``, what the batched rows are
compared with), the PettingZoo ``ParallelEnv`` (plain and ``black_death``), SuperSuit's SB3
vectorization, TorchRL's native batched env (``envs.torchrl_env``, stepped by
``step_and_maybe_reset`` as a rollout does) and its ``PettingZooWrapper``, RLlib's env
runner over ``ParallelPettingZooEnv``, ``gymnasium.make_vec`` in its three modes, SB3's
``DummyVecEnv``/``SubprocVecEnv`` of the single-drone env, and the lockstep SB3 views
(``envs.team_vec_env``). Each figure is the best of ``--repeat`` timings of at least
``--seconds`` (``bench.harness.best_rate``); other processes on the machine lower it.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import json
import warnings
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from dronesearch.bench.harness import BenchOptions, best_rate, format_table, machine
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS, BatchedSearchWorld
from dronesearch.envs.drone_search_v0 import parallel_env
from dronesearch.envs.team_vec_env import TeamVecEnv
from dronesearch.envs.vec_env import LockstepWorld

N_DRONES = 3
SINGLE_ID = "dronesearch.envs:DroneSearch-v0"
Setup = Callable[[], tuple[Callable[[int], object], Callable[[], None]]]
"""Builds a path: returns ``step(i)`` (one call) and ``close()``."""
VEP = "vector_entry_point"


def _random(n: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, N_ACTIONS, size=(256, n))


def pettingzoo(
    black_death: bool,
) -> Setup:
    """The parallel env stepped with a dict of actions; reset when the episode ends."""

    def setup() -> tuple[Callable[[int], object], Callable[[], None]]:
        env = parallel_env(black_death=black_death)
        env.reset(seed=0)
        draws = _random(N_DRONES).tolist()

        def step(i: int) -> None:
            if not env.agents:
                env.reset()
            acts = draws[i % 256]
            env.step({a: acts[int(a[-1])] for a in env.agents})

        return step, env.close

    return setup


def supersuit(n_envs: int) -> Setup:
    """``pettingzoo_env_to_vec_env_v1`` + ``concat_vec_envs_v1`` (SB3 base class)."""

    def setup() -> tuple[Callable[[int], object], Callable[[], None]]:
        import supersuit as ss

        vec = ss.pettingzoo_env_to_vec_env_v1(parallel_env(black_death=True))
        venv = ss.concat_vec_envs_v1(vec, n_envs, num_cpus=0, base_class="stable_baselines3")
        venv.reset()
        draws = _random(venv.num_envs)
        return (lambda i: venv.step(draws[i % 256])), venv.close

    return setup


def core(n_worlds: int) -> Setup:
    """The batched core's own step (autoreset on), B worlds, pre-drawn joint actions."""

    def setup() -> tuple[Callable[[int], object], Callable[[], None]]:
        world = BatchedSearchWorld(WorldConfig(), n_worlds, seed=0)
        draws = _random(n_worlds * N_DRONES).reshape(256, n_worlds, N_DRONES)
        return (lambda i: world.step(draws[i % 256])), lambda: None

    return setup


def torchrl_native(n_worlds: int) -> Setup:
    """``envs.torchrl_env`` over B worlds: ``step_and_maybe_reset`` (a rollout's step)."""

    def setup() -> tuple[Callable[[int], object], Callable[[], None]]:
        import torch

        from dronesearch.envs.torchrl_env import GROUP, DroneSearchTorchRLEnv

        env = DroneSearchTorchRLEnv(n_worlds, seed=0)
        draws = _random(n_worlds * N_DRONES).reshape(256, n_worlds, N_DRONES)
        actions = torch.from_numpy(draws)
        box = {"td": env.reset()}

        def step(i: int) -> None:
            td = box["td"]
            td.set((GROUP, "action"), actions[i % 256])
            box["td"] = env.step_and_maybe_reset(td)[1]

        return step, env.close

    return setup


def torchrl() -> tuple[Callable[[int], object], Callable[[], None]]:
    """TorchRL's ``PettingZooWrapper`` (mask, all-done, state), random ``rand_step`` loop."""
    from torchrl.envs.libs.pettingzoo import PettingZooWrapper
    from torchrl.envs.utils import step_mdp

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = PettingZooWrapper(
            parallel_env(), use_mask=True, done_on_any=False, return_state=True, seed=0
        )
    box = {"td": env.reset()}

    def step(i: int) -> None:
        td = env.rand_step(box["td"])
        nxt = step_mdp(td)
        box["td"] = env.reset() if bool(td["next", "done"]) else nxt

    return step, env.close


def rllib() -> tuple[Callable[[int], object], Callable[[], None]]:
    """RLlib's multi-agent env runner sampling 100 env steps with random actions."""
    import ray
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv
    from ray.tune.registry import register_env

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    register_env("drone_search_v0", lambda cfg: ParallelPettingZooEnv(parallel_env(**cfg)))
    config = (
        PPOConfig()
        .environment("drone_search_v0")
        .env_runners(num_env_runners=0)
        .multi_agent(policies={"shared"}, policy_mapping_fn=lambda aid, ep, **kw: "shared")
    )
    algo = config.build_algo()
    runner = algo.env_runner

    def close() -> None:
        algo.stop()
        ray.shutdown()

    return (lambda i: runner.sample(num_timesteps=100, random_actions=True)), close


def make_vec(mode: str, n: int) -> Setup:
    """``gymnasium.make_vec("DroneSearch-v0", n, vectorization_mode=mode)``."""

    def setup() -> tuple[Callable[[int], object], Callable[[], None]]:
        import gymnasium

        v = gymnasium.make_vec(SINGLE_ID, num_envs=n, vectorization_mode=mode)
        v.reset(seed=0)
        draws = _random(n)
        return (lambda i: v.step(draws[i % 256])), v.close

    return setup


def sb3_vec(cls_name: str, n: int) -> Setup:
    """SB3's ``make_vec_env`` of the single-drone env (``DummyVecEnv``/``SubprocVecEnv``)."""

    def setup() -> tuple[Callable[[int], object], Callable[[], None]]:
        from stable_baselines3.common import vec_env
        from stable_baselines3.common.env_util import make_vec_env

        venv = make_vec_env(SINGLE_ID, n_envs=n, seed=0, vec_env_cls=getattr(vec_env, cls_name))
        venv.reset()
        draws = _random(n)
        return (lambda i: venv.step(draws[i % 256])), venv.close

    return setup


def lockstep(n_worlds: int) -> Setup:
    """The SB3 lockstep views of every drone as one ``TeamVecEnv`` (stock-SB3 semantics)."""

    def setup() -> tuple[Callable[[int], object], Callable[[], None]]:
        joint = LockstepWorld(BatchedSearchWorld(WorldConfig(), n_worlds, seed=0))
        env = TeamVecEnv(joint.views)
        env.reset()
        draws = _random(env.num_envs)
        return (lambda i: env.step(draws[i % 256])), env.close

    return setup


def paths() -> list[tuple[str, str, str | None, int, int, Any]]:
    """(path, detail, module needed, worlds per call, learner transitions per world-step, setup)."""
    return [
        ("core", "BatchedSearchWorld.step, 16 worlds", None, 16, N_DRONES, core(16)),
        ("core", "BatchedSearchWorld.step, 1024 worlds", None, 1024, N_DRONES, core(1024)),
        ("pettingzoo", "parallel_env()", None, 1, N_DRONES, pettingzoo(False)),
        ("pettingzoo", "parallel_env(black_death=True)", None, 1, N_DRONES, pettingzoo(True)),
        ("supersuit", "8 envs, num_cpus=0, SB3", "supersuit", 8, N_DRONES, supersuit(8)),
        ("torchrl", "native env, 16 worlds", "torchrl", 16, N_DRONES, torchrl_native(16)),
        ("torchrl", "native env, 1024 worlds", "torchrl", 1024, N_DRONES, torchrl_native(1024)),
        ("torchrl", "PettingZooWrapper, 1 env", "torchrl", 1, N_DRONES, torchrl),
        ("rllib", "env runner, 100 steps/call", "ray.rllib", 100, N_DRONES, rllib),
        ("gymnasium", "make_vec sync, 16", None, 16, 1, make_vec("sync", 16)),
        ("gymnasium", "make_vec async, 2", None, 2, 1, make_vec("async", 2)),
        ("gymnasium", "make_vec vector_entry_point, 16", None, 16, 1, make_vec(VEP, 16)),
        ("gymnasium", "make_vec vector_entry_point, 1024", None, 1024, 1, make_vec(VEP, 1024)),
        ("sb3", "DummyVecEnv, 16", None, 16, 1, sb3_vec("DummyVecEnv", 16)),
        ("sb3", "SubprocVecEnv, 2", None, 2, 1, sb3_vec("SubprocVecEnv", 2)),
        ("lockstep views", "TeamVecEnv, 64 worlds", None, 64, N_DRONES, lockstep(64)),
    ]  # fmt: skip


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        yield


def run(opts: BenchOptions, only: str | None = None) -> list[dict[str, Any]]:
    """One row for every installed path, or for those whose name contains a word of ``only``.

    ``only`` is comma-separated (``"core,torchrl"``). A row at a number of worlds the core
    was timed at (earlier in the same run) gets ``cpu_vs_core``, its CPU-time rate over the
    core's.
    """
    rows: list[dict[str, Any]] = []
    core_rates: dict[int, float] = {}
    wanted = [w for w in (only or "").split(",") if w]
    for name, detail, module, worlds, per_step, setup in paths():
        if wanted and not any(w in name for w in wanted):
            continue
        if module is not None and importlib.util.find_spec(module.split(".")[0]) is None:
            rows.append({"path": name, "detail": detail, "world_steps_per_s": "not installed"})
            continue
        with _quiet():
            step, close = setup()
            try:
                rate, cpu_rate = best_rate(step, worlds, opts)
            finally:
                close()
        row = {
            "path": name,
            "detail": detail,
            "world_steps_per_s": round(rate),
            "learner_steps_per_s": round(rate * per_step),
        }
        if name == "core":
            core_rates[worlds] = cpu_rate
        elif worlds in core_rates:
            row["cpu_vs_core"] = round(cpu_rate / core_rates[worlds], 2)
        rows.append(row)
    return rows


def main(argv: list[str] | None = None) -> None:
    """Print the table (or JSON with ``--json``)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument(
        "--only", help="run the paths whose name contains one of these comma-separated words"
    )
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    rows = run(BenchOptions(seconds=args.seconds, repeat=args.repeat), args.only)
    if args.json:
        print(json.dumps({"machine": machine(), "rows": rows}, indent=2))
    else:
        print(format_table(rows))
        print(f"machine: {machine()}")


if __name__ == "__main__":
    main()
