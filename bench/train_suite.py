"""``dronesearch bench --suite train``: training throughput of the independent learners.

For teams of 3 and 5 drones with 3 targets (the paper's world, ``paper,time`` features) and
a ``fast.yaml``-style learner (A2C, n_steps 32, separate 200-100 ReLU actor and critic), at
B = 1, 16 and 64 parallel worlds, it times

* ``batched``: ``agents.coordinator.Coordinator.train_iteration()`` as configured by
  default, i.e. one SB3 model per drone, each with its own rollout buffer, optimizer, clip
  and zip, run as one batched network (``agents.batched``: one forward for the team in the
  rollout, one forward and one backward in the update);
* ``per_model``: the same with ``learner.batched_team: false`` (each model called in turn;
  the same numbers, bit for bit);
* ``sb3_reference``: one stock ``stable_baselines3.A2C.learn()`` over a ``TeamVecEnv`` of
  N x B single-drone slots of the same batched world, i.e. the cost of SB3 itself for the
  same number of agent-transitions (one model, one update per rollout).

and reports world-steps/s (joint steps of all worlds; one tick of B worlds = B world-steps)
and agent-transitions/s (N per world-step). For the coordinator's rows, ``paper_budget_s``
is the projected wall time of the paper's whole training budget (500 episodes x 900 steps =
450k world-steps), ``vs_reference`` its rate over the reference's for the same team and B,
and, for 5 drones, ``slowdown_vs_3`` how many times longer a world-step takes than with 3
drones (the aim: at most 1.3). Each figure is the best of ``--repeat`` timings of at
least ``--seconds`` (x4: one update is a coarse unit) after a warm-up, all six timers of a B
taking turns, so that a change of machine load hits them alike; other processes on the
machine lower the figures, and more so with ``--threads 2`` on 2 cores (torch's threads
spin-wait for each other: a busy core stalls both). ``--threads 1,2`` times every row at each
torch thread count (``train.torch_threads``; a ``threads`` column). On 2 cores 2 threads
speed up the update's large products; two runs side by side want 1 thread each.
``--quick`` (one short timing at B = 1, 4) is a smoke test of the suite.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import torch
from stable_baselines3 import A2C

from dronesearch.agents.config import LearnerConfig
from dronesearch.agents.coordinator import Coordinator
from dronesearch.agents.factory import policy_kwargs
from dronesearch.bench.harness import DEFAULT_WORLDS, BenchOptions
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.team_vec_env import TeamVecEnv
from dronesearch.envs.vec_env import LockstepWorld

TRAIN_WORLDS = (1, 16, 64)
"""Parallel worlds measured unless ``--worlds`` says otherwise."""
TEAMS = (3, 5)
"""Team sizes measured (the paper's 3 drones, and 5 for the cost of a larger team)."""
LEARNERS = ("batched", "per_model", "sb3_reference")
"""The rows of each team size and B, in this order."""
PAPER_BUDGET_WORLD_STEPS = 500 * 900
"""The paper's training budget: 500 episodes of 900 steps."""
SECONDS_FACTOR = 4.0
"""A timing lasts at least ``opts.seconds`` times this (an update is a coarse unit)."""


def bench_world(n_drones: int = 3) -> WorldConfig:
    """The paper's area and targets, with the ``time`` feature as in ``fast.yaml``."""
    return WorldConfig(n_drones=n_drones, n_targets=3, observation={"features": ["paper", "time"]})


def bench_learner() -> LearnerConfig:
    """A ``fast.yaml``-style learner: n_steps 32, 200-100 ReLU nets, scaled rewards."""
    return LearnerConfig(
        learning_rate=7e-4, n_steps=32, ent_coef=0.01, reward_scale=0.01, vf_coef=1.0
    )


Timer = Callable[[float], tuple[float, float]]
"""``timer(seconds) -> (world_steps, elapsed)``: trains for at least ``seconds``."""


def independent_timer(
    world: WorldConfig, learner: LearnerConfig, n_worlds: int, seed: int
) -> Timer:
    """Times the coordinator's ``train_iteration`` (rollout + every model's update).

    ``learner.batched_team`` chooses the batched team or the per-model calls.
    """
    coord = Coordinator(world, learner, n_worlds=n_worlds, seed=seed)
    coord.train_iteration()  # warm-up: first-call allocations

    def run_for(seconds: float) -> tuple[float, float]:
        start_steps, t0 = coord.world_steps, time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            coord.train_iteration()
        return coord.world_steps - start_steps, time.perf_counter() - t0

    return run_for


def reference_timer(world: WorldConfig, learner: LearnerConfig, n_worlds: int, seed: int) -> Timer:
    """Times one stock SB3 ``A2C.learn()`` over N x B single-drone slots of the same world."""
    joint = LockstepWorld(BatchedSearchWorld(world, n_worlds, seed=seed))
    env = TeamVecEnv(joint.views)
    model = A2C(
        "MlpPolicy", env, policy_kwargs=policy_kwargs(learner), seed=seed, device="cpu",
        verbose=0, **learner.sb3_kwargs(),
    )  # fmt: skip
    rollout = learner.n_steps * env.num_envs  # agent-transitions per update
    t0 = time.perf_counter()
    model.learn(total_timesteps=rollout, reset_num_timesteps=False)  # warm-up
    per_update = time.perf_counter() - t0

    def run_for(seconds: float) -> tuple[float, float]:
        updates = max(1, math.ceil(seconds / max(per_update, 1e-6)))
        t = time.perf_counter()
        model.learn(total_timesteps=updates * rollout, reset_num_timesteps=False)
        return updates * rollout / world.n_drones, time.perf_counter() - t

    return run_for


def best_rates(timers: list[Timer], opts: BenchOptions) -> list[float]:
    """Best world-steps/s of each timer over ``opts.repeat`` rounds.

    The timers take turns in every round, so a change of machine load hits them alike.
    """
    seconds = opts.seconds * SECONDS_FACTOR
    best = [0.0] * len(timers)
    for _ in range(opts.repeat):
        for k, timer in enumerate(timers):
            steps, elapsed = timer(seconds)
            best[k] = max(best[k], steps / elapsed)
    return best


def run(opts: BenchOptions) -> list[dict[str, Any]]:
    """The ``train`` suite at each of ``opts.threads`` torch threads (put back after).

    Batched, per-model and SB3 reference, 3 and 5 drones, each B.
    """
    before = torch.get_num_threads()
    try:
        rows: list[dict[str, Any]] = []
        for threads in opts.threads:
            torch.set_num_threads(threads)
            rows += [{**row, "threads": threads} for row in _rows(opts)]
        return rows
    finally:
        torch.set_num_threads(before)


def _rows(opts: BenchOptions) -> list[dict[str, Any]]:
    """The suite's rows at the current torch thread count."""
    worlds = TRAIN_WORLDS if opts.worlds == DEFAULT_WORLDS else opts.worlds
    learner = bench_learner()
    per_model = learner.model_copy(update={"batched_team": False})
    rows: list[dict[str, Any]] = []
    for b in worlds:
        timers: list[Timer] = []
        for n in TEAMS:
            world = bench_world(n)
            timers += [
                independent_timer(world, learner, b, opts.seed),
                independent_timer(world, per_model, b, opts.seed),
                reference_timer(world, learner, b, opts.seed),
            ]
        rates = dict(
            zip(
                [(n, lrn) for n in TEAMS for lrn in LEARNERS], best_rates(timers, opts), strict=True
            )
        )
        for n in TEAMS:
            ref = rates[n, "sb3_reference"]
            for lrn in LEARNERS:
                rate = rates[n, lrn]
                row: dict[str, Any] = {
                    "bench": "train", "learner": lrn, "drones": n, "worlds": b,
                    "world_steps_per_s": round(rate), "agent_transitions_per_s": round(rate * n),
                }  # fmt: skip
                if lrn != "sb3_reference":
                    row["paper_budget_s"] = round(PAPER_BUDGET_WORLD_STEPS / rate, 1)
                    row["vs_reference"] = round(rate / ref, 3)
                    if n != TEAMS[0]:
                        row["slowdown_vs_3"] = round(rates[TEAMS[0], lrn] / rate, 3)
                rows.append(row)
    return rows
