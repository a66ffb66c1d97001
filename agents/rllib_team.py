"""An RLlib-trained team as a ``TeamPolicy``, so the project's evaluation can play it.

RLlib (its new API stack) keeps one ``RLModule`` per policy id; a multi-agent algorithm maps
each drone (``drone_0`` ... of ``envs.drone_search_v0``) to one of them, its own or a shared
one. ``RLlibTeam`` runs those modules on the drones' own observations, as
``agents.team.LearnedTeam`` runs SB3 policies: each module once per step on the stacked
observations of the drones it drives, greedy (the logits' argmax) or sampled from its own
generator (``agents.team.actions_from_logits``), so ``eval.evaluate.evaluate_config`` plays
it on the same paired episodes as DA2C and the baselines (its ``teams`` argument).

Only the modules' inference forward is used (``forward_inference``, whose
``action_dist_inputs`` are a ``Discrete`` action's logits): no env runner, no Ray worker.

``ppo_config`` is the RLlib PPO set-up of docs/ECOSYSTEM.md on a given world: the parallel
PettingZoo env in RLlib's ``ParallelPettingZooEnv``, one policy per drone (``per_drone``, the
paper's independent learners) or one for all (``shared``). RLlib needs the ``rllib`` extra
(``pip install -e ".[rllib]"``: RLlib's requirements without ``ray[rllib]``'s gymnasium pin);
Ray and torch are imported when called, not with this module.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from dronesearch.agents.team import DroneGroupTeam, actions_from_logits
from dronesearch.envs.config import WorldConfig

__all__ = ["ENV_NAME", "SHARING", "RLlibTeam", "policy_mapping", "ppo_config"]

ENV_NAME = "dronesearch_parallel_v0"
"""The name ``ppo_config`` registers the parallel env under in Ray's registry."""
SHARING = ("per_drone", "shared")
"""One RLlib policy per drone, or one shared by all."""


def policy_mapping(sharing: str) -> Callable[[str], str]:
    """Agent id -> module id: the drone's own (``per_drone``) or ``shared``."""
    if sharing not in SHARING:
        raise ValueError(f"sharing must be one of {SHARING}, got {sharing!r}")
    return (lambda agent: agent) if sharing == "per_drone" else (lambda agent: "shared")


def _make_env(env_config: dict[str, Any]) -> Any:
    from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv

    from dronesearch.envs.drone_search_v0 import parallel_env

    return ParallelPettingZooEnv(parallel_env(config=dict(env_config)))


def ppo_config(
    world: WorldConfig,
    sharing: str = "per_drone",
    seed: int = 0,
    hidden: Sequence[int] = (200, 100),
    rollout_fragment_length: int = 900,
    train_batch_size: int = 4500,
    minibatch_size: int = 900,
    num_epochs: int = 4,
    lr: float = 3e-4,
) -> Any:
    """An RLlib ``PPOConfig`` on ``world``: one env runner in the driver, torch on the CPU.

    ``hidden``: the sizes of the policy's and the value function's hidden layers (RLlib's
    ``fcnet_hiddens``; the default as DA2C's 200-100). Registers the env as ``ENV_NAME``.
    """
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.multi_rl_module import MultiRLModuleSpec
    from ray.rllib.core.rl_module.rl_module import RLModuleSpec
    from ray.tune.registry import register_env

    register_env(ENV_NAME, _make_env)
    mapping = policy_mapping(sharing)
    modules = sorted({mapping(f"drone_{i}") for i in range(world.n_drones)})
    spec = RLModuleSpec(model_config={"fcnet_hiddens": list(hidden), "fcnet_activation": "relu"})
    return (
        PPOConfig()
        .environment(ENV_NAME, env_config=world.model_dump(mode="json"))
        .env_runners(num_env_runners=0, rollout_fragment_length=rollout_fragment_length)
        .multi_agent(
            policies=set(modules),
            policy_mapping_fn=lambda agent_id, episode, **kw: mapping(agent_id),
        )
        .rl_module(rl_module_spec=MultiRLModuleSpec(rl_module_specs=dict.fromkeys(modules, spec)))
        .training(
            train_batch_size_per_learner=train_batch_size,
            minibatch_size=minibatch_size,
            num_epochs=num_epochs,
            lr=lr,
        )
        .debugging(seed=seed)
    )


class RLlibTeam(DroneGroupTeam):
    """Drones driven by RLlib ``RLModule`` objects, one per drone (the same object for shared).

    :param modules: drone i's module at index i; pass one module N times for a shared policy
        (it then runs once per step on all its drones' observations).
    :param seed: seed of the generator of sampled actions (``deterministic=False``).
    """

    def __init__(self, modules: Sequence[Any], seed: int = 0) -> None:
        self.modules = list(modules)
        super().__init__(self.modules, seed)

    @classmethod
    def from_algorithm(
        cls,
        algo: Any,
        n_drones: int,
        sharing: str = "per_drone",
        seed: int = 0,
    ) -> RLlibTeam:
        """The team of a trained RLlib ``Algorithm``: drone ``drone_{i}``'s module by its id.

        ``sharing`` maps an agent id to its module id as ``ppo_config`` did.
        """
        mapping = policy_mapping(sharing)
        return cls([algo.get_module(mapping(f"drone_{i}")) for i in range(n_drones)], seed=seed)

    def _group_actions(self, module: Any, obs: np.ndarray, deterministic: bool) -> np.ndarray:
        """One module's actions on its drones' stacked observations: argmax or a sample."""
        import torch
        from ray.rllib.core.columns import Columns

        with torch.no_grad():
            out = module.forward_inference({Columns.OBS: torch.from_numpy(obs).float()})
        logits = out[Columns.ACTION_DIST_INPUTS].cpu().numpy()
        return actions_from_logits(logits, self.rng, deterministic)
