"""Single-drone ``VecEnv`` views of the batched world, stepped in lockstep.

Each drone gets an SB3 ``VecEnv`` whose ``num_envs`` is the number of parallel worlds B, so
an SB3 model can be built, saved and loaded against it as usual. The views share one
``LockstepWorld``: every view submits its drone's actions with ``step_async``; the first
``step_wait`` steps the joint world once (drones without a view are driven by teammate
policies) and every view then reads its own slice.

A drone that crashes while its teammates fly on has nothing to do until its world resets.
What a view shows in that time is the ``LockstepWorld``'s ``masked`` choice:

* ``masked=False`` (the default; for stock SB3: ``learn()``, ``VecMonitor``,
  ``evaluate_policy``): the crashed drone's slot is an absorbing state until the world's
  episode ends, as SuperSuit's ``black_death``: observation all zeros (no flying drone
  observes that: its motion and yaw cos/sin are never both 0), reward 0, actions ignored,
  no ``done``; ``info["crashed"]`` on the crash step. The slot's ``done`` comes with its
  world's, so every ``done`` is one real episode of the drone (its return includes the
  crash penalty, its length is the world's): no phantom episodes for a stock consumer.
* ``masked=True`` (``agents.coordinator``, which masks): the crash is the drone's episode
  end (terminal, ``done`` True, Monitor-style ``episode`` info). Between its crash and its
  world's reset the drone is *inactive*: ``view.active`` is False for that world, its
  observation is frozen, its rewards are 0 and the step is not an episode of its own. When
  the world then resets, the view reports a silent ``done`` (no ``episode`` info) so that
  the next observation starts a fresh episode. A learner must mask those slots
  (``agents.masked`` does); a stock consumer would count the silent ``done`` as an episode.

``view.seed(s)`` seeds the shared world at its next full reset (the worlds share one set of
random streams, so ``s`` seeds all B together; every view's seed reaches the same world).
``indices`` in ``get_attr``/``set_attr``/``env_method`` select worlds (``envs.vec_slots``):
``env_method("reset", indices=[0])`` resets world 0 only.

``envs.team_vec_env.TeamVecEnv`` concatenates several drone views into one ``VecEnv`` of
B x N slots (parameter sharing).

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
from dronesearch.envs.faces import lost_info
from dronesearch.envs.vec_slots import call_world_method, get_world_attr, set_world_attr

TeammatePolicy = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""A policy driving one drone in every world: (obs (B, D), episode_start (B,)) -> actions (B,).
One with a ``bind_world(world)`` method is given the batched world (it reads its prior)."""


def drone_spaces(world: BatchedSearchWorld) -> tuple[spaces.Box, spaces.Discrete]:
    """Observation and action space of one drone."""
    obs_space = spaces.Box(world.obs_low, world.obs_high, dtype=np.float32)
    return obs_space, spaces.Discrete(N_ACTIONS)


class LockstepWorld:
    """Joins per-drone actions into one step of a ``BatchedSearchWorld``.

    :param world: the batched world (its ``autoreset`` must be True).
    :param learners: indices of the drones that get a view and submit actions.
    :param teammates: policies for every other drone, keyed by drone index.
    :param masked: what a crashed drone's view shows until its world resets (module
        docstring): False, an absorbing state (stock SB3); True, frozen masked slots and a
        silent ``done`` at the reset (a masking learner, ``agents.coordinator``).
    """

    def __init__(
        self,
        world: BatchedSearchWorld,
        learners: Sequence[int] | None = None,
        teammates: dict[int, TeammatePolicy] | None = None,
        *,
        masked: bool = False,
    ) -> None:
        if not world.autoreset:
            raise ValueError("LockstepWorld needs a world with autoreset=True")
        n = world.n_drones
        self.world = world
        self.masked = masked
        self.learners = list(range(n)) if learners is None else list(learners)
        self.teammates = dict(teammates or {})
        missing = set(range(n)) - set(self.learners) - set(self.teammates)
        if missing or set(self.learners) & set(self.teammates):
            raise ValueError(
                f"every drone needs exactly one controller: learners {self.learners}, "
                f"teammates {sorted(self.teammates)}, uncontrolled {sorted(missing)}"
            )
        self.obs = world.reset()
        self._bind_teammates()
        self.episode_start = np.ones(world.n_worlds, dtype=bool)
        self.last: StepResult | None = None
        self._pending: dict[int, np.ndarray] = {}
        self._tick = 0
        self._generation = 0
        self._seed: int | None = None
        self.views = [DroneVecEnv(self, i) for i in self.learners]

    @property
    def tick(self) -> int:
        """Number of joint steps taken so far."""
        return self._tick

    def request_seed(self, seed: int | None) -> None:
        """Seed the world at its next full reset (None: keep its streams going)."""
        self._seed = None if seed is None else int(seed)

    @property
    def pending_seed(self) -> int | None:
        """The seed the next full reset will use (None: the world's streams go on)."""
        return self._seed

    def reset_worlds(self, worlds: Sequence[int]) -> np.ndarray:
        """Start new episodes in ``worlds`` only; returns their observations (M, N, D).

        Every view's episode counters of those worlds restart; teammates see an episode
        start. The other worlds go on.
        """
        idx = np.asarray(worlds, dtype=np.intp).reshape(-1)
        obs = self.world.reset_worlds(idx)
        self.obs = self.obs.copy()
        self.obs[idx] = obs
        self.episode_start = self.episode_start.copy()
        self.episode_start[idx] = True
        for view in self.views:
            view.restart(idx)
        return obs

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
                "world": {
                    k: v
                    for k, v in vars(self.world).items()
                    if k not in BatchedSearchWorld.REBUILT_FROM_CONFIG
                },
                "obs": self.obs,
                "episode_start": self.episode_start,
                "last": self.last,
                "pending": self._pending,
                "tick": self._tick,
                "generation": self._generation,
                "views": [v.state_dict() for v in self.views],
                "teammates": teammates,
                "seed": self._seed,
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
        # a checkpoint written before REBUILT_FROM_CONFIG existed still holds them: keep ours
        for key in BatchedSearchWorld.REBUILT_FROM_CONFIG:
            world.pop(key, None)
        self.world.__dict__.update(world)
        self.obs = state["obs"]
        self.episode_start = state["episode_start"]
        self.last = state["last"]
        self._pending = state["pending"]
        self._tick = state["tick"]
        self._generation = state["generation"]
        self._seed = state.get("seed")
        for view, vs in zip(self.views, state["views"], strict=True):
            view.load_state_dict(vs)
        if state["teammates"] is not None:
            self.teammates = pickle.loads(state["teammates"])
            self._bind_teammates()

    def _bind_teammates(self) -> None:
        """Give the world to every teammate that reads it (``TeammatePolicy``)."""
        for policy in self.teammates.values():
            bind = getattr(policy, "bind_world", None)
            if callable(bind):
                bind(self.world)

    def reset_for(self, generation: int) -> int:
        """Reset all worlds unless another view already did in this round; returns the round.

        A seed requested since the last reset (``request_seed``) reseeds the world.
        """
        if generation == self._generation:
            seed, self._seed = self._seed, None
            self.obs = self.world.reset(seed=seed)
            self.episode_start[:] = True
            self._generation += 1
        return self._generation


class DroneVecEnv(VecEnv):
    """SB3 ``VecEnv`` for one drone over the B worlds of a ``LockstepWorld``.

    What it shows after the drone's crash is the joint world's ``masked`` choice (module
    docstring). ``seed`` seeds the shared world at the next ``reset``.
    """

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
        self._zeros = np.zeros((world.n_worlds, world.obs_dim), dtype=np.float32)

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

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seed the shared world at the next ``reset`` (all B worlds, with ``seed``).

        Returns SB3's per-world list ``[seed, seed + 1, ...]``; the world takes the first.
        """
        seeds = super().seed(seed)
        self.joint.request_seed(seeds[0])
        return seeds

    def discard_seed(self) -> None:
        """Forget a seed given since the last reset (``agents.factory`` drops SB3's model seed).

        The world then keeps its own random streams at the next reset.
        """
        self._reset_seeds()
        self.joint.request_seed(None)

    def restart(self, worlds: np.ndarray) -> None:
        """Restart this view's episode counters in ``worlds`` (they were reset)."""
        self._ep_return[worlds] = 0.0
        self._ep_length[worlds] = 0

    def reset(self) -> np.ndarray:
        """Observations (B, D) of a fresh episode in every world."""
        self._generation = self.joint.reset_for(self._generation)
        self._reset_seeds()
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
        if self.joint.masked:
            return self._masked_step(res)
        return self._absorbing_step(res)

    def _masked_step(self, res: StepResult) -> VecEnvStepReturn:
        """``masked=True``: the crash ends the drone's episode; a silent done at the reset."""
        i = self.drone
        acted, crashed, done = res.acted[:, i], res.lost[:, i], res.done  # crashed or failed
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

    def _absorbing_step(self, res: StepResult) -> VecEnvStepReturn:
        """``masked=False``: a crashed drone is absorbed (zeros, reward 0) until its world ends."""
        i = self.drone
        acted, crashed, done = res.acted[:, i], res.lost[:, i], res.done  # crashed or failed
        rewards = res.rewards[:, i]
        self._ep_return += rewards
        self._ep_length += 1
        flying_at_end = acted & ~crashed
        obs = res.obs[:, i].copy()
        dead = ~(done | flying_at_end)  # not flying in the returned observation
        obs[dead] = 0.0
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for b in np.nonzero(crashed & ~done)[0]:
            infos[b] = lost_info(res, b, i)
        for b in np.nonzero(done)[0]:
            infos[b] = {
                "terminal_observation": (
                    res.final_obs[b, i].copy() if flying_at_end[b] else self._zeros[b].copy()
                ),
                "TimeLimit.truncated": bool(res.truncated[b] and flying_at_end[b]),
                "episode": {"r": float(self._ep_return[b]), "l": int(self._ep_length[b]), "t": 0.0},
            }
            if crashed[b]:
                infos[b].update(lost_info(res, b, i))
        self._ep_return[done] = 0.0
        self._ep_length[done] = 0
        return obs, rewards.astype(np.float32), done.copy(), infos

    def state(self) -> np.ndarray:
        """Global state of every world, (B, D_state) float32 (``envs.state``)."""
        return self.joint.world.state()

    def close(self) -> None:
        """Nothing to release: the world is plain numpy."""

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """Attribute of the selected worlds (``envs.vec_slots``)."""
        return get_world_attr(self.joint.world, attr_name, list(self._get_indices(indices)))

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set an attribute of the selected worlds (``envs.vec_slots``)."""
        set_world_attr(self.joint.world, attr_name, value, list(self._get_indices(indices)))

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        """Call a method for the selected worlds (``envs.vec_slots``): ``reset`` resets them."""
        worlds = list(self._get_indices(indices))
        return call_world_method(
            self.joint, method_name, method_args, method_kwargs, worlds, [self.drone] * len(worlds)
        )

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None
    ) -> list[bool]:
        """Return False for every world: the worlds are not gymnasium envs."""
        return [False] * len(list(self._get_indices(indices)))
