"""PettingZoo face of the search world: ``drone_search_v0``, one world, every drone an agent.

| Import             | ``from dronesearch.envs import drone_search_v0``        |
|--------------------|---------------------------------------------------------|
| Actions            | Discrete(6)                                             |
| Parallel API       | Yes (``env()`` gives the AEC form)                      |
| Agents             | ``agents = ["drone_0", "drone_1", "drone_2"]`` (N = 3)  |
| Action shape       | ()                                                      |
| Observation shape  | (12,) with the default ``paper`` features               |
| Observation values | Box, float32, bounds per index (see the class docstring)|

Each drone observes ``[own_position, motion_direction, speed, camera_yaw, wall_distances,
found_fraction]`` (plus ``battery_left`` and its own coverage memory if configured).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import AECEnv, ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec_wrapper
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS, BatchedSearchWorld
from dronesearch.envs.faces import (
    RENDER_FPS,
    RENDER_MODES,
    check_action,
    check_render_call,
    check_render_mode,
    fill_shared_docs,
    lost_info,
    resolve_world_config,
    step_limit,
    team_stats,
)
from dronesearch.envs.render.viewer import EnvRenderer
from dronesearch.envs.state import state_bounds


@fill_shared_docs
class DroneSearchParallelEnv(ParallelEnv[str, np.ndarray, int]):
    """A team of drones searches a rectangular area for static targets (PettingZoo, parallel).

    ## Description
    The multi-target search of Yehoshua et al. (DA2C): N drones fly over a 60 m x 45 m area
    and look for T static targets with a downward camera whose footprint is a 60 degree,
    10 m sector around its yaw. The team is rewarded for every target it finds; a drone that
    leaves the area crashes. Each drone sees only itself and the team's progress. One
    ``envs.core.BatchedSearchWorld`` with ``n_worlds=1`` and ``autoreset=False`` runs it.

    ## Action Space
    `Discrete(6)` per drone:

    {action_table}

    ## Observation Space
    `Box(low, high, (12,), float32)` per drone with the default ``features: [paper]``:

    {observation_table}

    ## State
    ``state()`` is the global state for centralized critics, a float32 vector in the `Box`
    ``state_space`` (28 values for 3 drones and 3 targets): each drone's position, motion
    cos/sin, speed, yaw cos/sin and operative flag (8 values, drone-major), the found flag of
    each target and the time left, normalized as the observation; ``oracle_state=True``
    appends the target positions (2 per target). ``envs.state`` lists every index.

    ## Rewards
    Each drone gets the shared reward, +900 for each target the team newly detects, plus its
    individual reward: -0.1 per step while operative and -500 on the step it crashes. A
    crashed drone gets nothing afterwards. The paper's team return (900 per target minus 0.1
    per operative drone-step minus 500 per crash) is in the infos at the episode's end.

    ## Starting State
    {starting_state}

    ## Episode End
    For one drone:
    1. Termination: it leaves the area (crash), ``infos[agent]["crashed"]`` True, or it fails
       in flight (``world.failures``, off by default), ``infos[agent]["failed"]`` True. It
       leaves ``agents`` for good.
    2. Termination: the team has found every target.
    3. Termination: every drone has crashed.
    4. Truncation: the episode reaches ``max_steps`` (900) steps. On that step every drone
       still in ``agents`` is truncated, also one that terminates on it (a crash or the last
       target): it is then terminated and truncated, so that "all agents done" holds for
       every client (RLlib's ``__all__``, TorchRL's ``done_on_any=False``).

    With ``black_death=True`` a crashed drone stays in ``agents`` until the episode ends, as
    SuperSuit's vector envs need a constant agent set: from its crash step on it observes
    zeros (a point no flying drone reaches: its motion and yaw cos/sin are 0), gets reward 0,
    its actions are ignored (and may be left out) and it reports neither terminated nor
    truncated; when the episode ends every drone gets the end flags, the crashed ones
    ``terminated`` (SuperSuit's ``black_death`` convention: a done mid-episode would be an
    episode of its own to a single-agent learner).

    When the episode ends, every drone in ``agents`` gets ``infos[agent]["team"]``: the
    team's ``team_return``, ``targets_found``, ``success``, ``steps``, ``crashes``,
    ``area_covered`` (NaN unless coverage is tracked), ``localisation_error_m``, ``failures``
    and ``localisation_error_end_m`` (``envs.results``), and
    ``infos[agent]["drone_return"]``. ``agents`` is then empty until ``reset``.

    ## Arguments
    ```python
    from dronesearch.envs.drone_search_v0 import parallel_env
    env = parallel_env(config=None, render_mode=None, show_coverage=False,
                       black_death=False, oracle_state=False, max_cycles=None, **overrides)
    ```
    * ``config``: an ``envs.config.WorldConfig`` or a dict of its fields (default: paper).
    * ``render_mode``: ``"rgb_array"`` (``render()`` returns a frame) or ``"human"``.
    * ``show_coverage``: track and shade the team's swept cells in rendered frames.
    * ``scale_px_per_m``: drawing scale of rendered frames (None: 480 px on the long side).
    * ``black_death``: keep crashed drones in ``agents`` until the episode ends (SuperSuit).
    * ``oracle_state``: put the target positions into ``state()``.
    * ``max_cycles``: PettingZoo's name for the step limit ``max_steps``.
    * ``**overrides``: world fields, e.g. ``n_drones=2, camera={"fov_deg": 90}``.

    ``render()`` also takes a legacy ``mode`` argument (RLlib passes one): None or the
    env's own ``render_mode``.

    ## Version History
    * v0: initial version (paper's world, ``paper``/``time``/``coverage`` features); world
      options beyond the paper, off by default: ``targets_motion``, ``wind`` (and the ``wind``
      feature), ``failures``.
    """

    metadata: dict[str, Any] = {  # noqa: RUF012 (PettingZoo's convention: a class attribute)
        "name": "drone_search_v0",
        "render_modes": RENDER_MODES,
        "render_fps": RENDER_FPS,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        config: WorldConfig | Mapping[str, Any] | None = None,
        render_mode: str | None = None,
        show_coverage: bool = False,
        scale_px_per_m: float | None = None,
        *,
        black_death: bool = False,
        oracle_state: bool = False,
        max_cycles: int | None = None,
        **overrides: Any,
    ) -> None:
        check_render_mode(render_mode)
        self.cfg = resolve_world_config(config, step_limit(overrides, "max_cycles", max_cycles))
        self.render_mode = render_mode
        self.show_coverage = show_coverage
        self.black_death = black_death
        self.oracle_state = oracle_state
        self.world = BatchedSearchWorld(
            self.cfg, n_worlds=1, seed=None, autoreset=False, track_coverage=show_coverage
        )
        self.possible_agents = [f"drone_{i}" for i in range(self.cfg.n_drones)]
        self.agents = list(self.possible_agents)
        self._index = {agent: i for i, agent in enumerate(self.possible_agents)}
        low, high = self.world.obs_low, self.world.obs_high
        self.observation_spaces = {
            a: spaces.Box(low, high, dtype=np.float32) for a in self.possible_agents
        }
        self.action_spaces = {a: spaces.Discrete(N_ACTIONS) for a in self.possible_agents}
        self.state_space = spaces.Box(*state_bounds(self.cfg, oracle_state), dtype=np.float32)
        self._zero_obs = np.zeros(self.world.obs_dim, dtype=np.float32)
        self._renderer = EnvRenderer(
            render_mode,
            self.metadata["render_fps"],
            self.metadata["name"],
            scale_px_per_m,
            show_coverage,
        )

    def observation_space(self, agent: str) -> spaces.Box:
        """The (cached) observation space of one drone."""
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Discrete:
        """The (cached) action space of one drone."""
        return self.action_spaces[agent]

    def state(self) -> np.ndarray:
        """The global state (``state_space``), for centralized critics; see the docstring."""
        return self.world.state(self.oracle_state)[0]

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """Start an episode; a seed reseeds the world (and the action spaces' samplers)."""
        obs = self.world.reset(seed=seed)[0]
        if seed is not None:
            for i, agent in enumerate(self.possible_agents):
                self.action_spaces[agent].seed(seed + i)
        self.agents = list(self.possible_agents)
        if self.render_mode == "human":
            self.render()
        return {a: obs[i].copy() for a, i in self._index.items()}, {a: {} for a in self.agents}

    def step(
        self, actions: Mapping[str, Any]
    ) -> tuple[
        dict[str, np.ndarray],
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict[str, Any]],
    ]:
        """Advance every flying drone by one step; ``actions`` holds one per agent in ``agents``.

        Actions for drones that have crashed are ignored (as the world does); with
        ``black_death`` they may be left out.

        :raises ValueError: a flying drone has no action, an action names an unknown agent, or
            an action is out of range, not an integer or NaN.
        """
        live = self.agents
        if not live:
            raise ValueError("the episode has ended (no agents left); call reset() first")
        flying = self.world.operative[0].copy()
        missing = [a for a in live if a not in actions and flying[self._index[a]]]
        unknown = [a for a in actions if a not in self._index]
        if missing or unknown:
            raise ValueError(
                f"actions must be given for every agent in play {live}; "
                f"missing {missing}, unknown {unknown}"
            )
        joint = np.zeros((1, self.cfg.n_drones), dtype=np.int64)
        for agent in live:
            if flying[self._index[agent]]:
                joint[0, self._index[agent]] = check_action(agent, actions[agent])
        res = self.world.step(joint)

        pairs = [(a, self._index[a]) for a in live]
        ended = bool(res.done[0])
        time_up = bool(self.world.t[0] >= self.cfg.max_steps)
        gone = ~self.world.operative[0]  # crashed on this step or before
        over = gone | bool(res.terminated[0])  # this drone's episode is over
        obs = {a: res.final_obs[0, i].copy() for a, i in pairs}
        rewards = {a: float(res.rewards[0, i]) for a, i in pairs}
        if self.black_death:  # a crashed drone stays, zero and silent, until the end
            over &= ended
            obs.update({a: self._zero_obs.copy() for a, i in pairs if gone[i]})
        terminated = {a: bool(over[i]) for a, i in pairs}
        truncated = dict.fromkeys(live, time_up)  # every drone in play, also a terminated one
        infos: dict[str, dict[str, Any]] = {a: {} for a in live}
        lost = res.lost[0]
        for a, i in pairs:
            if lost[i]:
                infos[a].update(lost_info(res, 0, i))
        if ended:
            stats = team_stats(res.episodes)
            for a, i in pairs:
                infos[a]["team"] = dict(stats)
                infos[a]["drone_return"] = float(res.episodes["drone_returns"][0, i])
            self.agents = []
        elif not self.black_death:
            self.agents = [a for a in live if not terminated[a]]
        if self.render_mode == "human":
            self.render()
        return obs, rewards, terminated, truncated, infos

    def render(self, mode: str | None = None) -> np.ndarray | None:
        """A frame (``rgb_array``), a window update (``human``), or None without a mode.

        ``mode`` is the legacy argument (RLlib passes one): None or ``render_mode`` only.
        """
        check_render_call(self.render_mode, mode)
        return self._renderer.render(self.world)

    def close(self) -> None:
        """Close the human-mode window, if any."""
        self._renderer.close()


def parallel_env(**kwargs: Any) -> DroneSearchParallelEnv:
    """The parallel env, as PettingZoo's own ``parallel_env`` functions."""
    return DroneSearchParallelEnv(**kwargs)


DEAD_TURN_HINT = (
    "TorchRL's PettingZooWrapper sends an action on every turn of an AEC env; wrap the "
    "parallel form instead, PettingZooWrapper(drone_search_v0.parallel_env(), use_mask=True, "
    "done_on_any=False), or use the batched dronesearch.envs.torchrl_env.DroneSearchTorchRLEnv"
)
"""What the AEC form's error for an action on a done drone's turn suggests."""


class DroneSearchAECEnv(parallel_to_aec_wrapper[str, np.ndarray, int]):
    """The AEC form: PettingZoo's ``parallel_to_aec`` wrapper, with a clear dead-turn error.

    A drone that is done (crashed, failed, or at the episode's end) gets one more turn, on
    which PettingZoo's API takes only ``step(None)`` (``AECEnv._was_dead_step``); the
    wrapper's own check is a bare ``assert``. This one raises a ``ValueError`` that names
    the drone and the way out: TorchRL's ``PettingZooWrapper`` over the AEC form sends an
    action on that turn (it cannot step a crashed drone), the parallel form works.
    """

    def step(self, action: int | None) -> None:
        """One drone's turn; ``None`` on a done drone's turn, its action otherwise.

        :raises ValueError: an action on the turn of a drone that is done.
        """
        agent = self.agent_selection
        if action is not None and (self.terminations[agent] or self.truncations[agent]):
            raise ValueError(
                f"{agent} is done (crashed, failed or its episode ended): on its last turn "
                f"PettingZoo's AEC API takes only step(None), got {action!r}. {DEAD_TURN_HINT}"
            )
        super().step(action)


def env(**kwargs: Any) -> AECEnv[str, np.ndarray, int | None]:
    """The AEC form (``parallel_to_aec`` of the parallel env; see ``DroneSearchAECEnv``)."""
    return OrderEnforcingWrapper(DroneSearchAECEnv(parallel_env(**kwargs)))


raw_env = DroneSearchParallelEnv
