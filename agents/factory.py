"""Build one SB3 model from a ``LearnerConfig``: the config's keys are SB3's own arguments.

The only translation is ``policy_kwargs.activation_fn`` (a name in YAML, a torch class for
SB3). Models are built with the masked algorithms of ``agents.masked`` for training; zips
they save load with the stock classes (``load_model``).
"""

from __future__ import annotations

from pathlib import Path
from typing import IO, Any

import torch as th
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.vec_env import VecEnv

from dronesearch.agents.config import LearnerConfig
from dronesearch.agents.masked import MASKED_ALGOS, PLAIN_ALGOS

ACTIVATIONS: dict[str, type[th.nn.Module]] = {"relu": th.nn.ReLU, "tanh": th.nn.Tanh}


def policy_kwargs(learner: LearnerConfig) -> dict[str, Any]:
    """SB3 ``policy_kwargs``: separate actor and critic layers, the activation class."""
    pk = learner.policy_kwargs
    return dict(
        net_arch=dict(pi=list(pk.net_arch.pi), vf=list(pk.net_arch.vf)),
        activation_fn=ACTIVATIONS[pk.activation_fn],
        ortho_init=pk.ortho_init,
    )


def make_model(
    learner: LearnerConfig, env: VecEnv, seed: int, masked: bool = True
) -> OnPolicyAlgorithm:
    """A fresh SB3 model of ``learner.algo`` for ``env`` on the CPU, seeded with ``seed``.

    ``seed`` seeds SB3's global python/numpy/torch generators before the networks are built
    (SB3 does that in its constructor), so distinct seeds give distinct initial parameters.
    ``masked=False`` builds the stock class (for comparisons in tests).
    """
    cls = (MASKED_ALGOS if masked else PLAIN_ALGOS)[learner.algo]
    return cls(
        "MlpPolicy",
        env,
        policy_kwargs=policy_kwargs(learner),
        seed=seed,
        device="cpu",
        verbose=0,
        **learner.sb3_kwargs(),
    )


def load_model(path: str | Path | IO[bytes], algo: str = "A2C") -> OnPolicyAlgorithm:
    """Load a saved zip with the stock SB3 class (no env: for acting or inspection)."""
    return PLAIN_ALGOS[algo].load(path, device="cpu")  # type: ignore[arg-type]
