"""The experiment's own config sections: how a run trains and how it is evaluated.

They live in the experiment layer (not in ``train``/``eval``) because the composed
``ExperimentConfig`` below the commands needs them.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from dronesearch.agents.baselines import AcceptsFormerNames, BaselineName
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.strict import StrictModel
from dronesearch.experiment.schema import MergeAs

TeammateName = Annotated[BaselineName, AcceptsFormerNames]
"""A fixed teammate is one of the baselines (``agents.baselines``; a former name is read as
today's)."""


class TrainConfig(StrictModel):
    """How a run trains: budget, parallel worlds, checkpoints, threads."""

    n_worlds: int = Field(1, ge=1, le=65_536)
    """Parallel worlds B stepped in lockstep (the paper used one)."""
    total_episodes: int | None = Field(500, ge=1, le=10**9)
    """Stop after this many finished episodes over all worlds (the paper: 500)."""
    total_steps: int | None = Field(None, ge=1, le=10**12)
    """Stop after this many joint steps of all worlds (world-steps = ticks x n_worlds)."""
    total_steps_by_team_size: dict[
        Annotated[int, Field(ge=1, le=64)], Annotated[int, Field(ge=1, le=10**12)]
    ] = Field(default_factory=dict)
    """A step budget that grows with the team, e.g. ``{4: 8000000, 5: 10000000}``: when
    ``world.n_drones`` is a key, its value replaces ``total_steps`` (and the schedules run
    over it). A larger team has more of the area's late, rare states to learn per drone."""
    time_budget_s: float | None = Field(None, gt=0.0)
    """Stop after this much wall time."""
    checkpoint_every_steps: int = Field(100_000, ge=1, le=10**12)
    """World-steps between checkpoints."""
    keep_checkpoints: int = Field(3, ge=1, le=1000)
    """How many recent checkpoints to keep."""
    torch_threads: int = Field(1, ge=1, le=256)
    """``torch.set_num_threads`` for this run. Each count is its own run bit for bit (torch
    splits an update's products by thread). Alone on 2 cores, 2 threads trained ``fast.yaml``
    1.08-1.16x faster than 1 (the update's products are large, the rollout's are not); runs
    side by side want 1 each: two 2-thread runs on 2 cores spin-wait for each other, about
    9x slower (docs/LOCKSTEP.md, "Torch threads"). A sweep or study caps each trial's count
    at its CPU reservation."""
    teammates: dict[int, TeammateName] = Field(default_factory=dict)
    """Drones driven by a fixed baseline instead of learning, e.g. ``{1: wall_avoiding}``;
    the other drones learn (at least one must). Evaluation plays the same mixed team."""
    final_eval_episodes: int = Field(100, ge=0, le=100_000)
    """Episodes of the quick evaluation printed at the end of training (seeded from
    ``eval.seed``, fresh layouts), played deterministically and stochastically."""
    tensorboard: bool = True
    """Write TensorBoard logs to ``RUN/tb`` (each drone's SB3 scalars and team scalars)."""
    world: Annotated[dict[str, Any], MergeAs(WorldConfig)] = Field(default_factory=dict)
    """World keys that differ while training only, merged over ``world`` (sections key by
    key); every evaluation plays ``world`` itself. E.g. ``{geofence_m: 1.6, reward:
    {geofence_penalty: 500}}``: a fence that charges a crash's penalty but keeps the drone
    flying, in training only. The team and the observation layout must stay ``world``'s.
    A training-time change of the world: label such a config as a variant."""

    @model_validator(mode="after")
    def _has_budget(self) -> TrainConfig:
        if self.total_episodes is None and self.total_steps is None and self.time_budget_s is None:
            raise ValueError("set at least one of total_episodes, total_steps, time_budget_s")
        return self


PolicyName = Literal["learned", BaselineName]
"""A policy ``dronesearch eval`` plays: the run's learned team or a baseline (a nested
``Literal`` flattens, so a bad name gets one error listing every name)."""

PolicyField = Annotated[PolicyName, AcceptsFormerNames]
"""A config field holding a policy name: a baseline's former name is read as today's."""

DEFAULT_POLICIES: tuple[PolicyName, ...] = ("learned", "random", "wall_avoiding", "lawnmower")
"""What ``dronesearch eval`` plays unless told: the paper's three and our ``lawnmower``
(``wall_avoiding_safe`` on request, e.g. ``--policies``)."""


class EvalConfig(StrictModel):
    """How ``dronesearch eval`` plays its paired episodes."""

    episodes: int = Field(500, ge=1, le=1_000_000)
    """Episodes per policy (the paper: 500)."""
    n_worlds: int = Field(100, ge=1, le=10_000)
    """Episodes played at once in one batched world."""
    deterministic: bool = True
    """Learned policies act greedily by default (see README for why)."""
    seed: int = Field(12345, ge=0, le=2**32 - 1)
    """Seed of the evaluation episodes (separate from the training seed)."""
    policies: list[PolicyField] = Field(default_factory=lambda: list(DEFAULT_POLICIES))
    """Policies played, in order (``learned`` only with a run folder)."""
