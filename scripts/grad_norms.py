"""How the gradient norm of one A2C update splits between actor and critic.

SB3 clips the *joint* gradient norm of actor and critic at ``max_grad_norm`` (0.5). This
script trains a config for a few episodes, records every drone's gradient norms just before
each clip, and prints medians over the first 10 %, the next 40 % and the last half of the
updates: the actor's norm, the critic's, the joint one, and the actor's norm after the clip.

    python scripts/grad_norms.py configs/paper.yaml
    python scripts/grad_norms.py configs/paper.yaml learner.max_grad_norm=null
    python scripts/grad_norms.py configs/paper.yaml learner.reward_scale=0.01

Extra arguments are ``key.path=value`` overrides; ``train.total_episodes`` is 40 unless one
of them says otherwise. The run folder goes to a temporary directory.
"""

from __future__ import annotations

import math
import statistics
import sys
import tempfile
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import torch as th

from dronesearch.agents import masked
from dronesearch.experiment.config import load_config
from dronesearch.train.run import train_run


def _norm(modules: Iterable[th.nn.Module]) -> float:
    grads = [p.grad for m in modules for p in m.parameters() if p.grad is not None]
    return math.sqrt(sum(float((g * g).sum()) for g in grads))


def main(argv: list[str]) -> None:
    """Train ``argv[0]`` with overrides ``argv[1:]`` and print the gradient-norm medians."""
    rows: list[dict[str, float]] = []
    clip = masked._MaskedSetup._clip_gradients

    def recording_clip(self: Any) -> None:
        policy = self.policy
        actor = _norm([policy.mlp_extractor.policy_net, policy.action_net])
        critic = _norm([policy.mlp_extractor.value_net, policy.value_net])
        joint = math.hypot(actor, critic)
        limit = self.max_grad_norm
        scale = min(1.0, limit / (joint + 1e-6)) if math.isfinite(limit) else 1.0
        rows.append(
            {"actor": actor, "critic": critic, "joint": joint, "actor_after_clip": actor * scale}
        )
        clip(self)

    masked._MaskedSetup._clip_gradients = recording_clip  # type: ignore[method-assign]
    path, overrides = argv[0], argv[1:]
    if not any(o.startswith("train.total_episodes=") for o in overrides):
        overrides = ["train.total_episodes=40", *overrides]
    cfg = load_config(path, overrides)
    with tempfile.TemporaryDirectory() as tmp:
        train_run(cfg, Path(tmp), progress=False)
    n = len(rows)
    print(f"{path} {' '.join(overrides)}: {n} updates (all drones)")
    for lo, hi in ((0, n // 10), (n // 10, n // 2), (n // 2, n)):
        part = rows[lo:hi]
        medians = ", ".join(f"{k} {statistics.median(r[k] for r in part):.3g}" for k in part[0])
        print(f"  updates {lo}-{hi}: median {medians}")


if __name__ == "__main__":
    main(sys.argv[1:])
