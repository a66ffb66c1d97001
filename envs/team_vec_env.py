"""One SB3 ``VecEnv`` over several drone views of a ``LockstepWorld`` (parameter sharing).

``TeamVecEnv`` concatenates drone views (``envs.vec_env.DroneVecEnv``) into one ``VecEnv`` of
B x K slots, drone-major: slot ``k * B + b`` is the k-th view's drone in world b, so a single
model can act for and learn from every drone (parameter sharing, a comparison to the
paper's independent learners). What a crashed drone's slot shows is its views' (the joint
world's ``masked`` choice); ``indices`` select slots, which map to worlds as in
``envs.vec_slots``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices, VecEnvStepReturn

from dronesearch.envs.vec_env import DroneVecEnv
from dronesearch.envs.vec_slots import call_world_method, get_world_attr, set_world_attr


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
        self._reset_seeds()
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

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seed the shared world at the next ``reset`` (as ``DroneVecEnv.seed``)."""
        seeds = super().seed(seed)
        self.views[0].joint.request_seed(seeds[0])
        return seeds

    def discard_seed(self) -> None:
        """Forget a seed given since the last reset (as ``DroneVecEnv.discard_seed``)."""
        self._reset_seeds()
        for view in self.views:
            view.discard_seed()

    def state(self) -> np.ndarray:
        """Global state of every world, (B, D_state) float32 (one row per world, not slot)."""
        return self.views[0].state()

    def close(self) -> None:
        """Nothing to release."""

    def _slots(self, indices: VecEnvIndices) -> tuple[list[int], list[int]]:
        """World and drone of each selected slot (slot ``k * B + b``)."""
        slots = list(self._get_indices(indices))
        return [s % self.n_worlds for s in slots], [self.drones[s // self.n_worlds] for s in slots]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """Attribute of each selected slot's world (``envs.vec_slots``)."""
        worlds, _ = self._slots(indices)
        return get_world_attr(self.views[0].joint.world, attr_name, worlds)

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set an attribute of the selected slots' worlds (``envs.vec_slots``)."""
        worlds, _ = self._slots(indices)
        set_world_attr(self.views[0].joint.world, attr_name, value, worlds)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        """Call a method for the selected slots' worlds: ``reset`` resets those worlds.

        Resetting world b restarts it for every drone, so for all of its slots.
        """
        worlds, drones = self._slots(indices)
        joint = self.views[0].joint
        return call_world_method(joint, method_name, method_args, method_kwargs, worlds, drones)

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None
    ) -> list[bool]:
        """Return False for every slot: the worlds are not gymnasium envs."""
        return [False] * len(list(self._get_indices(indices)))
