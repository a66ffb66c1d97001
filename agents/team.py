"""Team policies: one object that acts for all N drones of B worlds at once.

The evaluation (``agents.rollout.play_episodes``) and the renderer only need "observations of
every drone in, one action per drone out". A team is either learned (one SB3 policy per drone,
or one shared policy) or scripted (one ``DronePolicy`` callable per drone, the baselines).

Each drone still acts on its *own* observation only: a team is a convenience for batching,
not a centralised controller.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:  # torch and SB3 load only with a learned team (baseline CLIs start fast)
    from stable_baselines3.common.base_class import BaseAlgorithm
    from stable_baselines3.common.policies import BasePolicy

DronePolicy = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""One drone in every world: (obs (B, D), episode_start (B,)) -> actions (B,).

The same signature as ``envs.vec_env.TeammatePolicy``, so a baseline can be a fixed teammate
of learners during training."""

ALGOS = ("A2C", "PPO")
"""SB3 algorithms whose saved models ``LearnedTeam.load`` reads."""


def _algo_class(name: str) -> type[BaseAlgorithm]:
    from stable_baselines3 import A2C, PPO

    classes: dict[str, type[BaseAlgorithm]] = {"A2C": A2C, "PPO": PPO}
    return classes[name]


@runtime_checkable
class TeamPolicy(Protocol):
    """Acts for every drone of a batch of worlds.

    Optionally a team has ``reseed(key: int)``; ``play_episodes`` calls it at the start of each
    chunk of episodes so that stochastic actions are reproducible and paired. It may also have
    ``bind_world(world)``, called with each chunk's batched world, for drones that read the
    world's current target prior (``prior_lawnmower`` under ``world.episode_draws``).
    """

    n_drones: int

    def act(
        self, obs: np.ndarray, episode_start: np.ndarray, deterministic: bool = True
    ) -> np.ndarray:
        """Actions (B, N) int64 for observations (B, N, D) float32."""
        ...


def child_rng(seed: int, key: int) -> np.random.Generator:
    """A generator determined by the policy's own seed and a key given by the caller."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence([seed, key])))


def actions_from_logits(
    logits: np.ndarray, rng: np.random.Generator, deterministic: bool
) -> np.ndarray:
    """Actions (M,) int64 of a categorical policy from its logits (M, A).

    Greedy: the most probable action. Sampled: inverse-CDF sampling with ``rng`` (one uniform
    per row), so a team's stochastic actions depend on its own generator, never on torch's.
    """
    z = np.asarray(logits, dtype=np.float64)
    if deterministic:
        return np.argmax(z, axis=1).astype(np.int64)
    probs = np.exp(z - z.max(axis=1, keepdims=True))
    probs /= probs.sum(axis=1, keepdims=True)
    u = rng.random(size=(probs.shape[0], 1))
    cdf = np.cumsum(probs, axis=1)
    return np.minimum((u > cdf).sum(axis=1), probs.shape[1] - 1).astype(np.int64)


class DroneGroupTeam:
    """A team of per-drone networks, some shared: each runs once per step on its drones.

    The common part of ``LearnedTeam`` and ``agents.rllib_team.RLlibTeam``: ``members[i]`` is
    drone i's network (the same object for drones that share one); ``act`` stacks the
    observations of each network's drones and asks ``_group_actions`` for their actions, with
    the team's own generator for sampled actions (``reseed``).
    """

    def __init__(self, members: Sequence[Any], seed: int = 0) -> None:
        if not members:
            raise ValueError(f"{type(self).__name__} needs at least one policy")
        self.n_drones = len(members)
        self.seed = seed
        self.rng = child_rng(seed, 0)
        groups: dict[int, list[int]] = {}
        for i, member in enumerate(members):
            groups.setdefault(id(member), []).append(i)
        self._groups = [(members[idx[0]], idx) for idx in groups.values()]

    def reseed(self, key: int) -> None:
        """Restart the sampling generator from (seed, key)."""
        self.rng = child_rng(self.seed, key)

    def act(
        self, obs: np.ndarray, episode_start: np.ndarray, deterministic: bool = True
    ) -> np.ndarray:
        """Actions (B, N) of every drone; greedy (mode) or sampled from the policy."""
        b, n = obs.shape[:2]
        actions = np.zeros((b, n), dtype=np.int64)
        for member, idx in self._groups:
            flat = obs[:, idx].reshape(b * len(idx), *obs.shape[2:])
            out = self._group_actions(member, flat, deterministic)
            actions[:, idx] = out.reshape(b, len(idx))
        return actions

    def _group_actions(self, member: Any, obs: np.ndarray, deterministic: bool) -> np.ndarray:
        """Actions (M,) of one network on the stacked observations (M, D) of its drones."""
        raise NotImplementedError


class LearnedTeam(DroneGroupTeam):
    """Per-drone SB3 policies acting greedily or by sampling.

    :param policies: one ``BasePolicy`` (or SB3 model, whose ``.policy`` is used) per drone;
        for a shared model pass the same policy N times (it then runs once per step on all
        drones' observations stacked).
    :param seed: seed of the numpy generator used for stochastic actions (so evaluations are
        reproducible without touching torch's global RNG).
    """

    def __init__(self, policies: Sequence[BasePolicy | BaseAlgorithm], seed: int = 0) -> None:
        from stable_baselines3.common.base_class import BaseAlgorithm

        self.policies: list[BasePolicy] = [
            p.policy if isinstance(p, BaseAlgorithm) else p for p in policies
        ]
        super().__init__(self.policies, seed)
        for p in self.policies:
            p.set_training_mode(False)  # evaluation mode (no dropout / batch-norm updates)

    @property
    def obs_shape(self) -> tuple[int, ...]:
        """Observation shape the policies were built for (checked against a config)."""
        shape = self.policies[0].observation_space.shape
        assert shape is not None
        return tuple(shape)

    def obs_shapes(self) -> list[tuple[int, ...]]:
        """Observation shape of every drone's policy."""
        return [tuple(p.observation_space.shape or ()) for p in self.policies]

    def _group_actions(self, policy: Any, obs: np.ndarray, deterministic: bool) -> np.ndarray:
        import torch
        from stable_baselines3.common.distributions import CategoricalDistribution
        from stable_baselines3.common.policies import ActorCriticPolicy

        if not isinstance(policy, ActorCriticPolicy):
            acts, _ = policy.predict(obs, deterministic=deterministic)
            return np.asarray(acts, dtype=np.int64)
        if not isinstance(policy.action_dist, CategoricalDistribution):
            acts, _ = policy.predict(obs, deterministic=deterministic)
            return np.asarray(acts, dtype=np.int64)
        # The actor's forward pass of ``get_distribution`` without building a torch
        # Categorical (its argument checks cost more than the small MLP).
        with torch.no_grad():
            tensor, _ = policy.obs_to_tensor(obs)
            features = policy.extract_features(tensor, policy.pi_features_extractor)
            if isinstance(features, tuple):  # separate actor/critic extractors
                features = features[0]
            logits = policy.action_net(policy.mlp_extractor.forward_actor(features))
        return actions_from_logits(logits.cpu().numpy(), self.rng, deterministic)

    @classmethod
    def load(
        cls,
        models_dir: Path,
        n_drones: int,
        algo: str = "A2C",
        seed: int = 0,
        drones: Sequence[int] | None = None,
    ) -> LearnedTeam:
        """Load ``models_dir/shared.zip`` (one model for all) or ``models_dir/drone_{i}.zip``.

        ``drones`` picks the learning drones of a team with fixed teammates (default: all
        ``n_drones``); the team then acts for those drones only, in that order.

        Raises ``FileNotFoundError`` naming the missing files, ``ValueError`` for an unknown
        algorithm.
        """
        if algo not in ALGOS:
            raise ValueError(f"unknown algorithm {algo!r}; expected one of {sorted(ALGOS)}")
        models_dir = Path(models_dir)
        learners = list(range(n_drones)) if drones is None else list(drones)
        loader = _algo_class(algo)
        shared = models_dir / "shared.zip"
        if shared.is_file():
            model = loader.load(shared, device="cpu")
            return cls([model.policy] * len(learners), seed=seed)
        paths = [models_dir / f"drone_{i}.zip" for i in learners]
        missing = [p.name for p in paths if not p.is_file()]
        if missing:
            found = sorted(p.name for p in models_dir.glob("*.zip")) if models_dir.is_dir() else []
            raise FileNotFoundError(
                f"{models_dir}: no shared.zip and missing {', '.join(missing)} for a team of "
                f"{n_drones} drones (found: {', '.join(found) or 'no models'})"
            )
        return cls([loader.load(p, device="cpu").policy for p in paths], seed=seed)


def bind_world(policy: object, world: object) -> None:
    """``policy.bind_world(world)`` if the policy has it (one that reads the world's prior)."""
    bind: Any = getattr(policy, "bind_world", None)
    if callable(bind):
        bind(world)


class ScriptedTeam:
    """A team of per-drone callables (the baselines), each given its own drone's observation.

    :param policies: one ``DronePolicy`` per drone; one with a ``reseed(key)`` method gets it
        called by ``reseed``.
    """

    def __init__(self, policies: Sequence[DronePolicy]) -> None:
        if not policies:
            raise ValueError("ScriptedTeam needs at least one policy")
        self.policies = list(policies)
        self.n_drones = len(self.policies)

    def reseed(self, key: int) -> None:
        """Pass a reseed key on to every drone policy that has a generator."""
        for p in self.policies:
            reseed: Any = getattr(p, "reseed", None)
            if callable(reseed):
                reseed(key)

    def bind_world(self, world: object) -> None:
        """Pass the batched world on to every drone policy that reads it (``bind_world``)."""
        for p in self.policies:
            bind_world(p, world)

    def act(
        self, obs: np.ndarray, episode_start: np.ndarray, deterministic: bool = True
    ) -> np.ndarray:
        """Actions (B, N): drone i's policy on ``obs[:, i]``.

        ``deterministic`` is ignored: the baselines are random or scripted by nature.
        """
        cols = [np.asarray(p(obs[:, i], episode_start)) for i, p in enumerate(self.policies)]
        return np.stack(cols, axis=1).astype(np.int64)


class MixedTeam:
    """Learned drones plus fixed teammates, acting as one team."""

    def __init__(
        self,
        learned: LearnedTeam,
        learners: list[int],
        fixed: dict[int, DronePolicy],
        n_drones: int,
    ) -> None:
        self.learned, self.learners, self.fixed, self.n_drones = learned, learners, fixed, n_drones

    def reseed(self, key: int) -> None:
        """Reseed the learned policies' sampler."""
        self.learned.reseed(key)

    def bind_world(self, world: object) -> None:
        """Pass the batched world on to the fixed teammates that read it (``bind_world``)."""
        for p in self.fixed.values():
            bind_world(p, world)

    def act(
        self, obs: np.ndarray, episode_start: np.ndarray, deterministic: bool = True
    ) -> np.ndarray:
        """Actions (B, N): learned drones from their policies, the others from theirs."""
        out = np.zeros(obs.shape[:2], dtype=np.int64)
        out[:, self.learners] = self.learned.act(
            obs[:, self.learners], episode_start, deterministic
        )
        for i, policy in self.fixed.items():
            out[:, i] = np.asarray(policy(obs[:, i], episode_start))
        return out
