"""Single-drone ``VecEnv`` views of the batched world, stepped in lockstep.

Each drone gets an SB3 ``VecEnv`` whose ``num_envs`` is the number of parallel worlds B, so
an SB3 model can be built, saved and loaded against it as usual. The views share one
``LockstepWorld``: every view submits its drone's actions with ``step_async``; the first
``step_wait`` steps the joint world once (drones without a view are driven by teammate
policies) and every view then reads its own slice.

A drone's episode ends when it crashes (terminal, ``done`` True, Monitor-style ``episode``
info) or when its world's episode ends. Between its crash and its world's reset the drone is
*inactive*: ``view.active`` is False for that world, its rewards are 0 and the step is not
an episode of its own. A learner must mask those slots (``agents.masked`` does). When the
world then resets, the view reports a silent ``done`` (no ``episode`` info) so the next
observation starts a fresh episode.

``TeamVecEnv`` concatenates several drone views into one ``VecEnv`` of B x N slots
(drone-major: slot ``k * B + b`` is the k-th view's drone in world b), so a single model can
act for and learn from every drone (parameter sharing, a comparison to independent learners).

``LockstepWorld.state_dict()``/``load_state_dict()`` capture the world, its random streams and
every view's bookkeeping, for an exact resume.

This module uses SB3's ``VecEnv`` *interface* only; it knows nothing of learners.
"""

from __future__ import annotations

import copy
import pickle
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices, VecEnvStepReturn

from dronesearch.envs.core import N_ACTIONS, BatchedSearchWorld, StepResult

TeammatePolicy = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""A policy driving one drone in every world: (obs (B, D), episode_start (B,)) -> actions (B,)."""


def drone_spaces(world: BatchedSearchWorld) -> tuple[spaces.Box, spaces.Discrete]:
    """Observation and action space of one drone."""
    obs_space = spaces.Box(world.obs_low, world.obs_high, dtype=np.float32)
    return obs_space, spaces.Discrete(N_ACTIONS)


class LockstepWorld:
    """Joins per-drone actions into one step of a ``BatchedSearchWorld``.

    :param world: the batched world (its ``autoreset`` must be True).
    :param learners: indices of the drones that get a view and submit actions.
    :param teammates: policies for every other drone, keyed by drone index.
    """

    def __init__(
        self,
        world: BatchedSearchWorld,
        learners: Sequence[int] | None = None,
        teammates: dict[int, TeammatePolicy] | None = None,
    ) -> None:
        if not world.autoreset:
            raise ValueError("LockstepWorld needs a world with autoreset=True")
        n = world.n_drones
        self.world = world
        self.learners = list(range(n)) if learners is None else list(learners)
        self.teammates = dict(teammates or {})
        missing = set(range(n)) - set(self.learners) - set(self.teammates)
        if missing or set(self.learners) & set(self.teammates):
            raise ValueError(
                f"every drone needs exactly one controller: learners {self.learners}, "
                f"teammates {sorted(self.teammates)}, uncontrolled {sorted(missing)}"
            )
        self.obs = world.reset()
        self.episode_start = np.ones(world.n_worlds, dtype=bool)
        self.last: StepResult | None = None
        self._pending: dict[int, np.ndarray] = {}
        self._tick = 0
        self._generation = 0
        self.views = [DroneVecEnv(self, i) for i in self.learners]

    @property
    def tick(self) -> int:
        """Number of joint steps taken so far."""
        return self._tick

    def submit(self, drone: int, actions: np.ndarray) -> None:
        """Store one drone's actions (B,) for the next joint step (checked when stepping)."""
        a = np.asarray(actions).reshape(-1)
        if a.shape[0] != self.world.n_worlds:
            raise ValueError(
                f"drone_{drone}: expected {self.world.n_worlds} actions (one per world), "
                f"got shape {np.shape(actions)}"
            )
        self._pending[drone] = a

    def step_if_ready(self, tick: int) -> StepResult:
        """Return the result of joint step ``tick`` (1-based), stepping the world if needed."""
        if tick == self._tick and self.last is not None:
            return self.last
        if tick != self._tick + 1:
            raise RuntimeError(f"view out of lockstep: asked for step {tick} at step {self._tick}")
        waiting = set(self.learners) - set(self._pending)
        if waiting:
            names = ", ".join(f"drone_{i}" for i in sorted(waiting))
            raise RuntimeError(f"{names} have not submitted actions for this step; step every view")
        for i, policy in self.teammates.items():
            self._pending[i] = np.asarray(policy(self.obs[:, i], self.episode_start))
        joint = np.stack([self._pending[i] for i in range(self.world.n_drones)], axis=1)
        self.last = self.world.step(joint)
        self.obs = self.last.obs
        self.episode_start = self.last.done.copy()
        self._pending.clear()
        self._tick += 1
        return self.last

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to continue exactly, as a deep copy.

        The world's arrays and random streams, the last step, every view's counters, and the
        teammates if they pickle (a teammate with a generator of its own must pickle for an
        exact resume; a plain function needs none).
        """
        try:
            teammates: bytes | None = pickle.dumps(self.teammates)
        except (pickle.PicklingError, AttributeError, TypeError):
            teammates = None
        return copy.deepcopy(
            {
                "world": {k: v for k, v in vars(self.world).items() if k != "cfg"},
                "obs": self.obs,
                "episode_start": self.episode_start,
                "last": self.last,
                "pending": self._pending,
                "tick": self._tick,
                "generation": self._generation,
                "views": [v.state_dict() for v in self.views],
                "teammates": teammates,
            }
        )

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a ``state_dict`` taken from a joint world of the same shape."""
        state = copy.deepcopy(state)
        if len(state["views"]) != len(self.views):
            raise ValueError(
                f"state has {len(state['views'])} drone views, this world {len(self.views)}"
            )
        world = state["world"]
        if world["pos"].shape != self.world.pos.shape:
            raise ValueError(
                f"state is of (worlds, drones) {world['pos'].shape[:2]}, this world "
                f"{self.world.pos.shape[:2]}"
            )
        self.world.__dict__.update(world)
        self.obs = state["obs"]
        self.episode_start = state["episode_start"]
        self.last = state["last"]
        self._pending = state["pending"]
        self._tick = state["tick"]
        self._generation = state["generation"]
        for view, vs in zip(self.views, state["views"], strict=True):
            view.load_state_dict(vs)
        if state["teammates"] is not None:
            self.teammates = pickle.loads(state["teammates"])

    def reset_for(self, generation: int) -> int:
        """Reset all worlds unless another view already did in this round; returns the round."""
        if generation == self._generation:
            self.obs = self.world.reset()
            self.episode_start[:] = True
            self._generation += 1
        return self._generation


class DroneVecEnv(VecEnv):
    """SB3 ``VecEnv`` for one drone over the B worlds of a ``LockstepWorld``."""

    def __init__(self, joint: LockstepWorld, drone: int) -> None:
        self.joint = joint
        self.drone = drone
        world = joint.world
        obs_space, act_space = drone_spaces(world)
        super().__init__(world.n_worlds, obs_space, act_space)
        self._tick = joint.tick
        self._generation = 0
        self._ep_return = np.zeros(world.n_worlds)
        self._ep_length = np.zeros(world.n_worlds, dtype=np.int64)

    @property
    def active(self) -> np.ndarray:
        """(B,) this drone is operative in the current step of each world (not masked)."""
        return self.joint.world.operative[:, self.drone].copy()

    def state_dict(self) -> dict[str, Any]:
        """This view's counters (its episode return and length so far, its step)."""
        return {
            "tick": self._tick,
            "generation": self._generation,
            "ep_return": self._ep_return.copy(),
            "ep_length": self._ep_length.copy(),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore ``state_dict``."""
        self._tick = state["tick"]
        self._generation = state["generation"]
        self._ep_return = state["ep_return"].copy()
        self._ep_length = state["ep_length"].copy()

    def reset(self) -> np.ndarray:
        """Observations (B, D) of a fresh episode in every world."""
        self._generation = self.joint.reset_for(self._generation)
        self._tick = self.joint.tick
        self._ep_return[:] = 0.0
        self._ep_length[:] = 0
        return self.joint.obs[:, self.drone].copy()

    def step_async(self, actions: np.ndarray) -> None:
        """Submit this drone's actions (B,) for the next joint step."""
        self.joint.submit(self.drone, actions)

    def step_wait(self) -> VecEnvStepReturn:
        """This drone's slice of the joint step: obs, rewards, dones, infos."""
        self._tick += 1
        res = self.joint.step_if_ready(self._tick)
        i = self.drone
        acted, crashed, done = res.acted[:, i], res.crashed[:, i], res.done
        rewards = res.rewards[:, i]
        self._ep_return += rewards
        self._ep_length += acted
        ended = crashed | (done & acted)  # this drone's own episode ends here
        dones = crashed | done
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for b in np.nonzero(ended)[0]:
            infos[b] = {
                "terminal_observation": res.final_obs[b, i].copy(),
                "TimeLimit.truncated": bool(res.truncated[b] and not crashed[b]),
                "episode": {"r": float(self._ep_return[b]), "l": int(self._ep_length[b]), "t": 0.0},
            }
        for b in np.nonzero(done)[0]:
            if not ended[b]:
                infos[b] = {"terminal_observation": res.final_obs[b, i].copy()}
        reset = done | crashed
        self._ep_return[reset] = 0.0
        self._ep_length[reset] = 0
        return res.obs[:, i].copy(), rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        """Nothing to release: the world is plain numpy."""

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """Attribute of the shared world, once per selected world."""
        if attr_name == "render_mode":
            return [None] * len(list(self._get_indices(indices)))
        return [getattr(self.joint.world, attr_name)] * len(list(self._get_indices(indices)))

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set an attribute of the shared world."""
        setattr(self.joint.world, attr_name, value)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        """Call a method of the shared world once per selected world."""
        method = getattr(self.joint.world, method_name)
        return [method(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None
    ) -> list[bool]:
        """Return False for every world: the worlds are not gymnasium envs."""
        return [False] * len(list(self._get_indices(indices)))


class TeamVecEnv(VecEnv):
    """One ``VecEnv`` over several drone views: B x K slots, drone-major (parameter sharing).

    :param views: the drone views to concatenate (same joint world).
    """

    def __init__(self, views: Sequence[DroneVecEnv]) -> None:
        if not views:
            raise ValueError("TeamVecEnv needs at least one drone view")
        self.views = list(views)
        self.n_worlds = self.views[0].num_envs
        self.drones = [v.drone for v in self.views]
        super().__init__(
            self.n_worlds * len(self.views),
            self.views[0].observation_space,
            self.views[0].action_space,
        )

    @property
    def active(self) -> np.ndarray:
        """(B x K,) each slot's drone is operative in the current step of its world."""
        return np.concatenate([v.active for v in self.views])

    def reset(self) -> np.ndarray:
        """Observations (B x K, D) of a fresh episode in every world."""
        return np.concatenate([v.reset() for v in self.views])

    def step_async(self, actions: np.ndarray) -> None:
        """Split the (B x K,) actions over the views."""
        a = np.asarray(actions).reshape(-1)
        if a.shape[0] != self.num_envs:
            raise ValueError(f"expected {self.num_envs} actions, got shape {np.shape(actions)}")
        b = self.n_worlds
        for k, view in enumerate(self.views):
            view.step_async(a[k * b : (k + 1) * b])

    def step_wait(self) -> VecEnvStepReturn:
        """Every view's slice of the joint step, concatenated."""
        parts = [v.step_wait() for v in self.views]
        obs = np.concatenate([p[0] for p in parts])
        rewards = np.concatenate([p[1] for p in parts])
        dones = np.concatenate([p[2] for p in parts])
        infos: list[dict[str, Any]] = [info for p in parts for info in p[3]]
        return obs, rewards, dones, infos

    def close(self) -> None:
        """Nothing to release."""

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """Attribute of the shared world, once per selected slot."""
        if attr_name == "render_mode":
            return [None] * len(list(self._get_indices(indices)))
        return [getattr(self.views[0].joint.world, attr_name)] * len(
            list(self._get_indices(indices))
        )

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set an attribute of the shared world."""
        setattr(self.views[0].joint.world, attr_name, value)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        """Call a method of the shared world once per selected slot."""
        method = getattr(self.views[0].joint.world, method_name)
        return [method(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None
    ) -> list[bool]:
        """Return False for every slot: the worlds are not gymnasium envs."""
        return [False] * len(list(self._get_indices(indices)))
