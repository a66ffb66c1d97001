"""``dronesearch bench --suite train``: training throughput of the independent learners.

For teams of 3, 5 and 6 drones with 3 targets, at B = 1, 16 and 64 parallel worlds, it
times two worlds and learners:

* ``paper,time``: the paper's world with the ``time`` feature and a ``fast.yaml``-style
  learner (A2C, n_steps 32, separate 200-100 ReLU actor and critic), three ways:

  * ``batched``: ``agents.coordinator.Coordinator.train_iteration()`` as configured by
    default, i.e. one SB3 model per drone, each with its own rollout buffer, optimizer,
    clip and zip, run as one batched network (``agents.batched``: one forward for the team
    in the rollout, one forward and one backward in the update);
  * ``per_model``: the same with ``learner.batched_team: false`` (each model called in
    turn; the same numbers, bit for bit);
  * ``sb3_reference``: one stock ``stable_baselines3.A2C.learn()`` over a ``TeamVecEnv`` of
    N x B single-drone slots of the same batched world, i.e. the cost of SB3 itself for the
    same number of agent-transitions (one model, one update per rollout);

* ``fast.yaml``: the headline config itself (its ``frontier`` and ``stagnation`` features
  and its learner), ``batched`` only, the team size replaced.

Each row reports world-steps/s (joint steps of all worlds; one tick of B worlds = B
world-steps), agent-transitions/s (N per world-step) and, for the coordinator's rows, where
a world-step's time goes (``agents.phases``): ``act_us``, ``world_us``, ``store_us`` and
``update_us``, microseconds per world-step in the policies' forward, the world's step and
the views, the rollout buffers, and the update (they add up to the row's rate). Also
``paper_budget_s``, the projected wall time of the paper's whole training budget (500
episodes x 900 steps = 450k world-steps), ``vs_reference``, the rate over the reference's
for the same team and B, and, for 5 and 6 drones, ``slowdown_vs_3``, how many times longer a
world-step takes than with 3 drones (the aim: at most 1.3 for 5). Each figure is the best
of ``--repeat`` timings of at least ``--seconds`` (x4: one update is a coarse unit) after a
warm-up, all timers of a B taking turns, so that a change of machine load hits them alike;
other processes on the machine lower the figures, and more so with ``--threads 2`` on 2
cores (torch's threads spin-wait for each other: a busy core stalls both). ``--threads
1,2`` times every row at each torch thread count (``train.torch_threads``; a ``threads``
column). On 2 cores 2 threads speed up the update's large products; two runs side by side
want 1 thread each. ``--quick`` (one short timing at B = 1, 4) is a smoke test of the suite.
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
from dronesearch.agents.phases import PHASES
from dronesearch.bench.harness import DEFAULT_WORLDS, BenchOptions
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.team_vec_env import TeamVecEnv
from dronesearch.envs.vec_env import LockstepWorld
from dronesearch.experiment.builtin import require_builtin
from dronesearch.experiment.config import load_config

TRAIN_WORLDS = (1, 16, 64)
"""Parallel worlds measured unless ``--worlds`` says otherwise."""
TEAMS = (3, 5, 6)
"""Team sizes measured (the paper's 3 drones, and 5 and 6 for the cost of a larger team)."""
FEATURE_SETS = ("paper,time", "fast.yaml")
"""The worlds and learners measured: the paper's features, and the headline config."""
LEARNERS = ("batched", "per_model", "sb3_reference")
"""The rows of each team size and B with the ``paper,time`` features, in this order."""
HEADLINE = "fast"
"""The built-in config of the ``fast.yaml`` rows."""
PAPER_BUDGET_WORLD_STEPS = 500 * 900
"""The paper's training budget: 500 episodes of 900 steps."""
SECONDS_FACTOR = 4.0
"""A timing lasts at least ``opts.seconds`` times this (an update is a coarse unit)."""


def bench_world(n_drones: int = 3) -> WorldConfig:
    """The paper's area and targets, with the ``time`` feature."""
    return WorldConfig(n_drones=n_drones, n_targets=3, observation={"features": ["paper", "time"]})


def bench_learner() -> LearnerConfig:
    """A ``fast.yaml``-style learner: n_steps 32, 200-100 ReLU nets, scaled rewards."""
    return LearnerConfig(
        learning_rate=7e-4, n_steps=32, ent_coef=0.01, reward_scale=0.01, vf_coef=1.0
    )


def headline(n_drones: int) -> tuple[WorldConfig, LearnerConfig]:
    """``fast.yaml``'s world (with ``n_drones``) and learner."""
    cfg = load_config(require_builtin(HEADLINE))
    return cfg.world.model_copy(update={"n_drones": n_drones}), cfg.learner


def learners_of(features: str) -> tuple[str, ...]:
    """The rows timed for a feature set: all three for the paper's, the batched team else."""
    return LEARNERS if features == FEATURE_SETS[0] else LEARNERS[:1]


Timing = tuple[float, float, dict[str, float] | None]
"""``(world_steps, elapsed_s, seconds per phase or None)`` of one timing."""
Timer = Callable[[float], Timing]
"""``timer(seconds) -> Timing``: trains for at least ``seconds``."""


def independent_timer(
    world: WorldConfig, learner: LearnerConfig, n_worlds: int, seed: int
) -> Timer:
    """Times the coordinator's ``train_iteration`` (rollout + every model's update).

    ``learner.batched_team`` chooses the batched team or the per-model calls. The phases are
    the coordinator's ``PhaseClock`` over the timing.
    """
    coord = Coordinator(world, learner, n_worlds=n_worlds, seed=seed)
    coord.train_iteration()  # warm-up: first-call allocations

    def run_for(seconds: float) -> Timing:
        start_steps, t0 = coord.world_steps, time.perf_counter()
        coord.phases.reset()
        while time.perf_counter() - t0 < seconds:
            coord.train_iteration()
        elapsed = time.perf_counter() - t0
        return coord.world_steps - start_steps, elapsed, coord.phases.snapshot()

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

    def run_for(seconds: float) -> Timing:
        updates = max(1, math.ceil(seconds / max(per_update, 1e-6)))
        t = time.perf_counter()
        model.learn(total_timesteps=updates * rollout, reset_num_timesteps=False)
        return updates * rollout / world.n_drones, time.perf_counter() - t, None

    return run_for


def best_timings(timers: list[Timer], opts: BenchOptions) -> list[tuple[float, dict[str, float]]]:
    """Each timer's best world-steps/s over ``opts.repeat`` rounds, with that timing's split.

    The split is microseconds per world-step in each phase (empty for the reference). The
    timers take turns in every round, so a change of machine load hits them alike.
    """
    seconds = opts.seconds * SECONDS_FACTOR
    best: list[tuple[float, dict[str, float]]] = [(0.0, {})] * len(timers)
    for _ in range(opts.repeat):
        for k, timer in enumerate(timers):
            steps, elapsed, phases = timer(seconds)
            if steps / elapsed > best[k][0]:
                split = {p: 1e6 * phases[p] / steps for p in PHASES} if phases else {}
                best[k] = (steps / elapsed, split)
    return best


def run(opts: BenchOptions) -> list[dict[str, Any]]:
    """The ``train`` suite at each of ``opts.threads`` torch threads (put back after).

    Every feature set, team size, learner and B.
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


def _timers(features: str, n: int, b: int, seed: int) -> list[Timer]:
    """The timers of one feature set, team size and B, in ``learners_of`` order."""
    if features != FEATURE_SETS[0]:
        world, learner = headline(n)
        return [independent_timer(world, learner, b, seed)]
    world, learner = bench_world(n), bench_learner()
    per_model = learner.model_copy(update={"batched_team": False})
    return [
        independent_timer(world, learner, b, seed),
        independent_timer(world, per_model, b, seed),
        reference_timer(world, learner, b, seed),
    ]


def _rows(opts: BenchOptions) -> list[dict[str, Any]]:
    """The suite's rows at the current torch thread count."""
    worlds = TRAIN_WORLDS if opts.worlds == DEFAULT_WORLDS else opts.worlds
    keys = [(f, n, lrn) for f in FEATURE_SETS for n in TEAMS for lrn in learners_of(f)]
    rows: list[dict[str, Any]] = []
    for b in worlds:
        timers = [t for f in FEATURE_SETS for n in TEAMS for t in _timers(f, n, b, opts.seed)]
        best = dict(zip(keys, best_timings(timers, opts), strict=True))
        for f, n, lrn in keys:
            rate, split = best[f, n, lrn]
            row: dict[str, Any] = {
                "bench": "train", "features": f, "learner": lrn, "drones": n, "worlds": b,
                "world_steps_per_s": round(rate), "agent_transitions_per_s": round(rate * n),
            }  # fmt: skip
            row.update({f"{p}_us": round(us, 2) for p, us in split.items()})
            if lrn != "sb3_reference":
                row["paper_budget_s"] = round(PAPER_BUDGET_WORLD_STEPS / rate, 1)
                if (f, n, "sb3_reference") in best:
                    row["vs_reference"] = round(rate / best[f, n, "sb3_reference"][0], 3)
                if n != TEAMS[0]:
                    row["slowdown_vs_3"] = round(best[f, TEAMS[0], lrn][0] / rate, 3)
            rows.append(row)
    return rows
