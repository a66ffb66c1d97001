"""Gymnasium ``VectorEnv`` over the batched core: ``gymnasium.make_vec("DroneSearch-v0", B)``.

``DroneSearchVectorEnv`` is ``SingleDroneEnv`` for B worlds at once: one drone's view (index
``drone``), its teammates driven by ``TeammatePolicy`` callables (uniformly random by
default, drawn from this env's ``np_random``), every world one ``BatchedSearchWorld`` row, no
Python loop over worlds. It is the spec's ``vector_entry_point``, so ``gymnasium.make_vec``
builds it unless ``vectorization_mode="sync"`` or ``"async"`` asks for B single envs.

Autoreset: ``AutoresetMode.SAME_STEP``, what the core does. On the step a world's episode
ends for this drone (its crash, the team's termination, the time limit), the world is reset
at once: the returned observation is the new episode's first, and the last one is in
``infos["final_obs"]`` (an object array, with the mask ``infos["_final_obs"]``); the single
env's step info is in ``infos["final_info"]`` (``crashed``; ``team`` when the team's episode
ended there). A crash of this drone ends its world's episode (its teammates' remaining
flight is dropped), exactly as ``SingleDroneEnv`` is reset after its drone's crash.

Time limit: a world is truncated on the step it reaches ``min(max_steps,
max_episode_steps)``, the same step at which ``gymnasium.make``'s ``TimeLimit`` truncates
the single env (``make_vec`` passes the spec's ``max_episode_steps``, 900). Truncated and
terminated may both be True on that step, as with ``TimeLimit``. With the same seed and
teammates, B = 1 replays ``gymnasium.make("DroneSearch-v0")`` step for step (tested).

Seeding: ``reset(seed=s)`` seeds all B worlds together (one set of random streams, as
``BatchedSearchWorld``); a list of seeds is folded into one. ``state()`` is every world's
global state (``envs.state``). There is no rendering: render one world with the single env.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS, BatchedSearchWorld
from dronesearch.envs.faces import (
    lost_info,
    resolve_teammates,
    resolve_world_config,
    team_stats,
)
from dronesearch.envs.single_drone import RandomTeammate

if TYPE_CHECKING:  # envs.vec_env imports SB3 (and torch); this env must not need them
    from dronesearch.envs.vec_env import TeammatePolicy


def fold_seed(seed: int | Sequence[int | None] | None) -> int | None:
    """One seed for the shared random streams: an int as is, a list folded into one int."""
    if seed is None or isinstance(seed, int | np.integer):
        return None if seed is None else int(seed)
    given = [s for s in seed if s is not None]
    if not given:
        return None
    return int(np.random.SeedSequence(given).generate_state(1)[0])


class DroneSearchVectorEnv(VectorEnv[np.ndarray, np.ndarray, np.ndarray]):
    """B worlds seen by one drone, teammates scripted: ``SingleDroneEnv`` batched.

    :param num_envs: number of worlds B.
    :param config: an ``envs.config.WorldConfig`` or a dict of its fields (default: paper).
    :param drone: index of the controlled drone.
    :param teammates: one ``TeammatePolicy`` (obs (B, D), episode_start (B,)) -> (B,) for
        all other drones, or a dict drone index -> policy (drones left out act at random).
    :param max_episode_steps: an outer step limit (``TimeLimit``'s); the episode is truncated
        at ``min(max_steps, max_episode_steps)``. ``make_vec`` passes the spec's; -1: none.
    :param overrides: world fields, e.g. ``n_drones=2``.
    """

    metadata: dict[str, Any] = {  # noqa: RUF012 (Gymnasium's convention: a class attribute)
        "autoreset_mode": AutoresetMode.SAME_STEP,
        "render_modes": [],
    }

    def __init__(
        self,
        num_envs: int = 1,
        config: WorldConfig | Mapping[str, Any] | None = None,
        drone: int = 0,
        teammates: TeammatePolicy | Mapping[int, TeammatePolicy] | None = None,
        max_episode_steps: int | None = None,
        render_mode: str | None = None,
        **overrides: Any,
    ) -> None:
        if render_mode is not None:
            raise ValueError(
                "DroneSearchVectorEnv does not render; use gymnasium.make('DroneSearch-v0', "
                f"render_mode={render_mode!r}) for pictures of one world"
            )
        self.cfg = resolve_world_config(config, overrides)
        n = self.cfg.n_drones
        if not 0 <= drone < n:
            raise ValueError(f"drone must be in [0, {n - 1}] (n_drones={n}), got {drone}")
        if max_episode_steps == -1:  # gymnasium.make's "no TimeLimit"
            max_episode_steps = None
        if max_episode_steps is not None and max_episode_steps < 1:
            raise ValueError(f"max_episode_steps must be >= 1 or -1, got {max_episode_steps}")
        self.drone = drone
        self.num_envs = num_envs
        self.max_episode_steps = max_episode_steps
        self.limit = min(self.cfg.max_steps, max_episode_steps or self.cfg.max_steps)
        """The step at which an episode is truncated."""
        self.teammates: dict[int, TeammatePolicy] = resolve_teammates(
            teammates, drone, n, RandomTeammate(self)
        )
        self.world = BatchedSearchWorld(self.cfg, n_worlds=num_envs, seed=None, autoreset=True)
        self.single_observation_space = spaces.Box(
            self.world.obs_low, self.world.obs_high, dtype=np.float32
        )
        self.single_action_space = spaces.Discrete(N_ACTIONS)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._obs = self.world.reset()
        self._start = np.ones(num_envs, dtype=bool)

    def reset(
        self,
        *,
        seed: int | Sequence[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode in every world (or, with ``options["reset_mask"]``, in some).

        A seed reseeds the world and the random teammates.
        """
        one = fold_seed(seed)
        super().reset(seed=one)
        mask = None if options is None else options.get("reset_mask")
        if mask is None:
            self._obs = self.world.reset(seed=one)
            self._start[:] = True
        else:
            idx = np.flatnonzero(np.asarray(mask, dtype=bool))
            self._obs = self._obs.copy()
            self._obs[idx] = self.world.reset_worlds(idx)
            self._start[idx] = True
        return self._obs[:, self.drone].copy(), {}

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """One step of every world: this drone's actions (B,), the teammates' policies'.

        :raises ValueError: an action is out of range, not an integer or NaN (naming the
            drone and the world), or a teammate policy returns the wrong shape.
        """
        b, d = self.num_envs, self.drone
        a = np.asarray(actions)
        if a.shape != (b,):
            raise ValueError(f"actions must have shape ({b},) (one per world), got {a.shape}")
        # Checked with the teammates' actions by the core, which names a bad drone and world.
        joint = np.zeros((b, self.cfg.n_drones), dtype=a.dtype if a.dtype.kind in "iuf" else object)
        joint[:, d] = a
        for i, policy in self.teammates.items():
            t = np.asarray(policy(self._obs[:, i], self._start)).reshape(-1)
            if t.shape != (b,):
                raise ValueError(
                    f"teammate policy of drone_{i} must return {b} actions, got shape {t.shape}"
                )
            joint[:, i] = t
        res = self.world.step(self.world.validate_actions(joint))
        steps = self.world.t.copy()  # before a reset of the worlds ended by this drone only
        ep = res.episodes
        if ep:
            steps[ep["world"]] = ep["steps"]
        crashed = res.lost[:, d]  # crashed or failed
        terminated = crashed | res.terminated
        truncated = steps >= self.limit
        ended = terminated | truncated
        obs = res.obs
        mine = np.flatnonzero(ended & ~res.done)  # the world goes on without this drone
        if mine.size:
            obs = obs.copy()
            obs[mine] = self.world.reset_worlds(mine)
        self._obs, self._start = obs, ended
        infos: dict[str, Any] = {}
        if ended.any():
            team_row = {int(w): j for j, w in enumerate(ep.get("world", ()))}
            for w in np.flatnonzero(ended).tolist():
                info: dict[str, Any] = lost_info(res, w, d) if crashed[w] else {}
                if w in team_row:
                    info["team"] = team_stats(ep, team_row[w])
                final = {"final_obs": res.final_obs[w, d].copy(), "final_info": info}
                infos = self._add_info(infos, final, w)
        return (
            obs[:, d].copy(),
            res.rewards[:, d].copy(),
            terminated,
            truncated,
            infos,
        )

    def state(self) -> np.ndarray:
        """Global state of every world, (B, D_state) float32 (``envs.state``)."""
        return self.world.state()
