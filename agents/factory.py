"""Build one SB3 model from a ``LearnerConfig``: the config's keys are SB3's own arguments.

The translations: ``policy_kwargs.activation_fn`` (a name in YAML, a torch class for SB3);
A2C's ``optimizer`` ``adam``/``sgd`` (SB3's ``use_rms_prop=False`` plus
``policy_kwargs["optimizer_class"]``/``["optimizer_kwargs"]``); ``max_grad_norm: null``
(``inf``); ``loss_reduction`` (an argument of the masked A2C). Models are built with the
masked algorithms of ``agents.masked`` for training; zips they save load with the stock
classes (``load_model``).
"""

from __future__ import annotations

from pathlib import Path
from typing import IO, Any

import torch as th
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.vec_env import VecEnv

from dronesearch.agents.config import LearnerConfig
from dronesearch.agents.masked import MASKED_ALGOS, PLAIN_ALGOS
from dronesearch.envs.team_vec_env import TeamVecEnv
from dronesearch.envs.vec_env import DroneVecEnv

ACTIVATIONS: dict[str, type[th.nn.Module]] = {"relu": th.nn.ReLU, "tanh": th.nn.Tanh}

OPTIMIZERS: dict[str, type[th.optim.Optimizer]] = {"adam": th.optim.Adam, "sgd": th.optim.SGD}
"""A2C optimizers passed through ``policy_kwargs`` (RMSprop is SB3's ``use_rms_prop``)."""


def policy_kwargs(learner: LearnerConfig) -> dict[str, Any]:
    """SB3 ``policy_kwargs``: separate actor and critic layers, the activation class.

    For A2C with Adam or SGD also the optimizer class and its arguments.
    """
    pk = learner.policy_kwargs
    out: dict[str, Any] = dict(
        net_arch=dict(pi=list(pk.net_arch.pi), vf=list(pk.net_arch.vf)),
        activation_fn=ACTIVATIONS[pk.activation_fn],
        ortho_init=pk.ortho_init,
    )
    if learner.algo == "A2C" and learner.optimizer_name != "rmsprop":
        name = learner.optimizer_name
        out["optimizer_class"] = OPTIMIZERS[name]
        out["optimizer_kwargs"] = {"eps": learner.adam_eps} if name == "adam" else {}
    return out


def make_model(
    learner: LearnerConfig, env: VecEnv, seed: int, masked: bool = True
) -> OnPolicyAlgorithm:
    """A fresh SB3 model of ``learner.algo`` for ``env`` on the CPU, seeded with ``seed``.

    ``seed`` seeds SB3's global python/numpy/torch generators before the networks are built
    (SB3 does that in its constructor), so distinct seeds give distinct initial parameters.
    SB3 also hands ``seed`` to the env (``VecEnv.seed``); a lockstep drone view forgets it
    (``discard_seed``): its world is shared by every drone's model and keeps its own seed.
    ``masked=False`` builds the stock class (for comparisons in tests), which knows no
    ``loss_reduction`` but SB3's mean.
    """
    cls = (MASKED_ALGOS if masked else PLAIN_ALGOS)[learner.algo]
    extra: dict[str, Any] = {}
    if learner.loss_reduction != "mean":
        if not masked:
            raise ValueError(f"stock SB3 {learner.algo} has no loss_reduction but 'mean'")
        extra["loss_reduction"] = learner.loss_reduction
    model = cls(
        "MlpPolicy",
        env,
        policy_kwargs=policy_kwargs(learner),
        seed=seed,
        device="cpu",
        verbose=0,
        **learner.sb3_kwargs(),
        **extra,
    )
    if isinstance(env, DroneVecEnv | TeamVecEnv):
        env.discard_seed()
    return model


def load_model(path: str | Path | IO[bytes], algo: str = "A2C") -> OnPolicyAlgorithm:
    """Load a saved zip with the stock SB3 class (no env: for acting or inspection)."""
    return PLAIN_ALGOS[algo].load(path, device="cpu")  # type: ignore[arg-type]
