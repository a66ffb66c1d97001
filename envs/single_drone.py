"""Gymnasium face of the search world for one drone: ``gymnasium.make("DroneSearch-v0")``."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Protocol

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS, BatchedSearchWorld
from dronesearch.envs.faces import (
    RENDER_FPS,
    RENDER_MODES,
    check_action,
    check_render_mode,
    fill_shared_docs,
    lost_info,
    resolve_teammates,
    resolve_world_config,
    team_stats,
)
from dronesearch.envs.render.viewer import EnvRenderer

if TYPE_CHECKING:  # envs.vec_env imports SB3 (and torch); this env must not need them
    from dronesearch.envs.vec_env import TeammatePolicy


class HasRandom(Protocol):
    """An env (single or vector) with Gymnasium's seeded ``np_random`` generator."""

    @property
    def np_random(self) -> np.random.Generator:
        """The generator ``reset(seed=...)`` seeds."""
        ...


class RandomTeammate:
    """Uniform random actions drawn from an env's ``np_random`` (so seeded resets replay it)."""

    def __init__(self, env: HasRandom) -> None:
        self.env = env

    def __call__(self, obs: np.ndarray, episode_start: np.ndarray) -> np.ndarray:
        """One random action per world: (B, D), (B,) -> (B,)."""
        return np.asarray(self.env.np_random.integers(0, N_ACTIONS, size=obs.shape[0]))


@fill_shared_docs
class SingleDroneEnv(gym.Env[np.ndarray, np.int64]):
    """One drone of the search team; its teammates are driven by given policies.

    ## Description
    The multi-target search of Yehoshua et al. (DA2C) seen by one drone (index ``drone``):
    N drones fly over a 60 m x 45 m area and look for T static targets with a downward
    camera whose footprint is a 60 degree, 10 m sector around its yaw. The other drones act
    through ``TeammatePolicy`` callables, (obs (1, D), episode_start (1,)) -> actions (1,),
    by default uniformly random actions drawn from this env's ``np_random`` (so a seeded
    ``reset`` replays them). One ``envs.core.BatchedSearchWorld`` with ``n_worlds=1`` and
    ``autoreset=False`` runs it; the env is for SB3 baselines, checks and tutorials (training
    at scale uses ``envs.vec_env`` over many worlds).

    ## Action Space
    `Discrete(6)`:

    {action_table}

    ## Observation Space
    `Box(low, high, (12,), float32)` with the default ``features: [paper]``:

    {observation_table}

    ## Rewards
    The shared reward, +900 for each target the team newly detects (by any drone), plus the
    drone's individual reward: -0.1 per step while operative and -500 on the step it crashes.

    ## Starting State
    {starting_state}

    ## Episode End
    1. Termination: the controlled drone leaves the area (crash), ``info["crashed"]`` True,
       or fails in flight (``world.failures``, off by default), ``info["failed"]`` True.
    2. Termination: the team has found every target.
    3. Termination: every drone has crashed.
    4. Truncation: the episode reaches ``max_steps`` (900) steps; on that step the drone is
       truncated even if it also terminates (a crash or the last target): terminated and
       truncated, as Gymnasium's ``TimeLimit`` would say.

    ``gymnasium.make`` adds ``TimeLimit(max_episode_steps=900)`` (the registered spec): it
    agrees with the env's own limit as long as ``max_steps`` <= 900; with a longer world,
    pass ``max_episode_steps`` too (or -1 for no ``TimeLimit``).

    When the team's episode ends (2-4), ``info["team"]`` holds its ``team_return``,
    ``targets_found``, ``success``, ``steps``, ``crashes``, ``area_covered`` (NaN unless
    coverage is tracked) and ``localisation_error_m``.

    ## Arguments
    ```python
    import gymnasium, envs
    env = gymnasium.make("DroneSearch-v0", config=None, drone=0, teammates=None,
                         render_mode=None, show_coverage=False, **overrides)
    ```
    * ``config``: an ``envs.config.WorldConfig`` or a dict of its fields (default: paper).
    * ``drone``: index of the controlled drone.
    * ``teammates``: one ``TeammatePolicy`` for all other drones, or a dict drone index ->
      policy (drones left out act at random); None: random teammates.
    * ``render_mode``: ``"rgb_array"`` (``render()`` returns a frame) or ``"human"``.
    * ``show_coverage``: track and shade the team's swept cells in rendered frames.
    * ``scale_px_per_m``: drawing scale of rendered frames (None: 480 px on the long side).
    * ``**overrides``: world fields, e.g. ``n_drones=2, camera={"fov_deg": 90}``.

    ``state()`` is the global state of the world (``envs.state``), e.g. for a critic.
    ``gymnasium.make_vec("DroneSearch-v0", num_envs=B)`` builds ``envs.vector``'s batched
    version of this env.

    ## Version History
    * v0: initial version (paper's world, ``paper``/``time``/``coverage`` features).
    """

    metadata: dict[str, Any] = {"render_modes": RENDER_MODES, "render_fps": RENDER_FPS}  # noqa: RUF012

    def __init__(
        self,
        config: WorldConfig | Mapping[str, Any] | None = None,
        drone: int = 0,
        teammates: TeammatePolicy | Mapping[int, TeammatePolicy] | None = None,
        render_mode: str | None = None,
        show_coverage: bool = False,
        scale_px_per_m: float | None = None,
        **overrides: Any,
    ) -> None:
        check_render_mode(render_mode)
        self.cfg = resolve_world_config(config, overrides)
        n = self.cfg.n_drones
        if not 0 <= drone < n:
            raise ValueError(f"drone must be in [0, {n - 1}] (n_drones={n}), got {drone}")
        self.drone = drone
        self.render_mode = render_mode
        self.show_coverage = show_coverage
        self.teammates: dict[int, TeammatePolicy] = resolve_teammates(
            teammates, drone, n, RandomTeammate(self)
        )
        self.world = BatchedSearchWorld(
            self.cfg, n_worlds=1, seed=None, autoreset=False, track_coverage=show_coverage
        )
        self.observation_space = spaces.Box(
            self.world.obs_low, self.world.obs_high, dtype=np.float32
        )
        self.action_space = spaces.Discrete(N_ACTIONS)
        self._obs = np.zeros((1, n, self.world.obs_dim), dtype=np.float32)
        self._start = np.ones(1, dtype=bool)
        self._renderer = EnvRenderer(
            render_mode,
            self.metadata["render_fps"],
            "DroneSearch-v0",
            scale_px_per_m,
            show_coverage,
        )

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode; a seed reseeds the world and the random teammates."""
        super().reset(seed=seed)
        self._obs = self.world.reset(seed=seed)
        self._start = np.ones(1, dtype=bool)
        if self.render_mode == "human":
            self.render()
        return self._obs[0, self.drone].copy(), {}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """One step of the team: this drone's action, the teammates' policies' actions.

        :raises ValueError: the action is out of range, not an integer or NaN.
        """
        joint = np.zeros((1, self.cfg.n_drones), dtype=np.int64)
        joint[0, self.drone] = check_action(f"drone_{self.drone}", action)
        for i, policy in self.teammates.items():
            a = np.asarray(policy(self._obs[:, i], self._start)).reshape(-1)
            if a.shape != (1,):
                raise ValueError(f"teammate policy of drone_{i} must return 1 action, got {a!r}")
            joint[0, i] = check_action(f"drone_{i} (teammate)", a[0])
        res = self.world.step(joint)
        self._obs = res.obs
        self._start = np.zeros(1, dtype=bool)
        lost = bool(res.lost[0, self.drone])  # crashed or failed
        terminated = lost or bool(res.terminated[0])
        truncated = bool(self.world.t[0] >= self.cfg.max_steps)
        info: dict[str, Any] = lost_info(res, 0, self.drone) if lost else {}
        if res.episodes:
            info["team"] = team_stats(res.episodes)
        if self.render_mode == "human":
            self.render()
        return (
            res.final_obs[0, self.drone].copy(),
            float(res.rewards[0, self.drone]),
            terminated,
            truncated,
            info,
        )

    def state(self) -> np.ndarray:
        """The global state of the world (``envs.state``): every drone, found flags, time."""
        return self.world.state()[0]

    def render(self) -> np.ndarray | None:
        """A frame (``rgb_array``), a window update (``human``), or None without a mode."""
        return self._renderer.render(self.world)

    def close(self) -> None:
        """Close the human-mode window, if any."""
        self._renderer.close()
