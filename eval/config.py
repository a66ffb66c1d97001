"""Typed configuration of an evaluation (episodes, batching, which policies)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

PolicyName = Literal["learned", "random", "wall_avoiding", "sweep"]


class EvalConfig(BaseModel):
    """How ``dronesearch eval`` plays its paired episodes."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True)

    episodes: int = Field(500, ge=1)
    """Episodes per policy (the paper: 500)."""
    n_worlds: int = Field(100, ge=1)
    """Episodes played at once in one batched world."""
    deterministic: bool = True
    """Learned policies act greedily by default (see README for why)."""
    seed: int = 12345
    """Seed of the evaluation episodes (separate from the training seed)."""
    policies: list[PolicyName] = Field(
        default_factory=lambda: list[PolicyName](["learned", "random", "wall_avoiding", "sweep"])
    )
