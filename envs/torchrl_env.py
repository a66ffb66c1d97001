"""TorchRL face of the search world: B worlds as one batched ``EnvBase``, the drones as a group.

``DroneSearchTorchRLEnv(num_worlds=B)`` is a thin adapter over one
``envs.core.BatchedSearchWorld`` (``autoreset=False``): a TorchRL step is one core step of
all B worlds, with no Python loop over worlds or drones; TorchRL resets the worlds that
ended through ``_reset`` (its partial-reset mask), as for its other batched envs. The
numbers are those of the PettingZoo env ``drone_search_v0`` (tested): the same
observations, per-drone rewards and global state for the same seed and actions.

Layout (TorchRL's multi-agent convention, as its VMAS and PettingZoo wrappers), batch
size ``[B]``, N drones, D observation features, every tensor on the CPU:

| key                           | shape      | what                                            |
|-------------------------------|------------|-------------------------------------------------|
| ``("drones", "observation")`` | (B, N, D)  | each drone's observation; zeros once it is lost |
| ``("drones", "mask")``        | (B, N)     | True while the drone flies (False: crashed or   |
|                               |            | failed, until its world is reset)               |
| ``("drones", "action")``      | (B, N)     | Discrete(6) per drone; a lost drone's is ignored|
| ``("drones", "reward")``      | (B, N, 1)  | the shared reward (+900 per target found) plus  |
|                               |            | the drone's individual reward (-0.1 per step    |
|                               |            | while it flies, -500 on its crash); 0 once lost |
| ``("drones", "terminated")``  | (B, N, 1)  | lost (sticky), or the world terminated          |
| ``("drones", "truncated")``   | (B, N, 1)  | the time limit, for the drones in play          |
| ``("drones", "done")``        | (B, N, 1)  | terminated or truncated                         |
| ``"state"``                   | (B, S)     | the global state (``envs.state``), as           |
|                               |            | ``drone_search_v0``'s ``state()``               |
| ``"terminated"``              | (B, 1)     | every target found, or every drone lost         |
| ``"truncated"``               | (B, 1)     | the world reached ``max_steps`` (also when it   |
|                               |            | terminates on that step, as ``TimeLimit``)      |
| ``"done"``                    | (B, 1)     | the world's episode ended: TorchRL resets it    |

A drone's own done comes before its world's (a crash mid-episode); TorchRL reads the root
``done`` to reset, so the world goes on without it, masked, as the PettingZoo wrapper's
``use_mask=True, done_on_any=False``. A lost drone reports terminated (not truncated) until
its world is reset. Only the root ``"_reset"`` is read: a drone cannot restart alone.

Seeding: ``DroneSearchTorchRLEnv(seed=s)`` or ``env.set_seed(s)`` reseeds the world's
random streams and starts every world's episode, so the next ``reset()`` returns those
episodes' first observations: ``set_seed(s); reset()`` is ``parallel_env().reset(seed=s)``
for one world. All B worlds share the streams, as in the core. No rendering (render one
world with the PettingZoo env) and no infos: the PettingZoo env's end-of-episode ``team``
statistics are ``env.world.episode_stats(idx)`` for the worlds ``idx`` after the step that
ended them and before their reset (``env.step``, not ``step_and_maybe_reset``).

TorchRL is an optional dependency (``pip install -e ".[interop]"``); ``dronesearch.envs``
does not import this module.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any, cast

import numpy as np

try:
    import torch
    from tensordict import TensorDict, TensorDictBase
    from torchrl.data import Bounded, Categorical, Composite, Unbounded
    from torchrl.envs import EnvBase
except ImportError as exc:  # tests/test_torchrl_env.py hides torchrl to check this message
    raise ImportError(
        'dronesearch.envs.torchrl_env needs TorchRL and tensordict: pip install -e ".[interop]"'
    ) from exc

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS, BatchedSearchWorld
from dronesearch.envs.faces import resolve_world_config
from dronesearch.envs.state import StateArrays, StateBuilder, state_bounds

__all__ = ["GROUP", "DroneSearchTorchRLEnv"]

GROUP = "drones"
"""The agent group's key: every drone of a world is one agent of it."""


@dataclass
class _Latest:
    """What the env last returned, for partial resets.

    A plain object: ``EnvBase`` is an ``nn.Module``, whose attribute writes are slow.
    """

    obs: np.ndarray
    """(B, N, D) the latest observations (lost drones zeroed)."""
    state: np.ndarray
    """(B, S) the latest global state."""
    fresh: bool = True
    """Every world is at the start of an episode (built or seeded, not stepped since)."""


class DroneSearchTorchRLEnv(EnvBase):
    """B search worlds as one TorchRL env, the drones as the agent group ``"drones"``.

    :param num_worlds: number of worlds B (the env's ``batch_size`` is ``[B]``).
    :param config: an ``envs.config.WorldConfig`` or a dict of its fields (default: paper).
    :param seed: seed of the world's random streams; None draws fresh entropy.
    :param oracle_state: put the target positions into ``"state"`` (as ``drone_search_v0``).
    :param overrides: world fields, e.g. ``n_drones=2, max_steps=200``.

    The module docstring has the keys, their shapes and the episode rules.
    """

    def __init__(
        self,
        num_worlds: int = 1,
        config: WorldConfig | Mapping[str, Any] | None = None,
        *,
        seed: int | None = None,
        oracle_state: bool = False,
        **overrides: Any,
    ) -> None:
        if num_worlds < 1:
            raise ValueError(f"num_worlds must be >= 1, got {num_worlds}")
        super().__init__(device="cpu", batch_size=torch.Size([num_worlds]))
        self.cfg = resolve_world_config(config, overrides)
        self.oracle_state = oracle_state
        self.world = BatchedSearchWorld(self.cfg, n_worlds=num_worlds, seed=seed, autoreset=False)
        """The batched core (``autoreset=False``: an ended world waits for ``_reset``)."""
        self.n_drones = self.cfg.n_drones
        self._state_builder = StateBuilder(self.cfg)
        obs = self.world.reset(seed=seed)  # (the core's own first reset, seeded again)
        self._now = _Latest(obs, self.world.state(oracle_state))
        self._make_specs()

    # ------------------------------------------------------------------------------ specs
    def _make_specs(self) -> None:
        b, n = self.num_worlds, self.n_drones
        group, flags = (b, n), (b, n, 1)
        low = torch.as_tensor(self.world.obs_low).expand(b, n, -1)
        high = torch.as_tensor(self.world.obs_high).expand(b, n, -1)
        s_low, s_high = (
            torch.as_tensor(x).expand(b, -1) for x in state_bounds(self.cfg, self.oracle_state)
        )

        def flag(shape: tuple[int, ...]) -> Categorical:
            return Categorical(2, shape=shape, dtype=torch.bool)

        self.observation_spec = Composite(
            {
                GROUP: Composite(
                    observation=Bounded(low, high, shape=low.shape, dtype=torch.float32),
                    mask=flag(group),
                    shape=group,
                ),
                "state": Bounded(s_low, s_high, shape=s_low.shape, dtype=torch.float32),
            },
            shape=(b,),
        )
        self.action_spec = Composite(
            {GROUP: Composite(action=Categorical(N_ACTIONS, shape=group), shape=group)},
            shape=(b,),
        )
        self.reward_spec = Composite(
            {GROUP: Composite(reward=Unbounded(shape=flags, dtype=torch.float32), shape=group)},
            shape=(b,),
        )
        ends = ("done", "terminated", "truncated")
        self.done_spec = Composite(
            {
                **{k: flag((b, 1)) for k in ends},
                GROUP: Composite({k: flag(flags) for k in ends}, shape=group),
            },
            shape=(b,),
        )

    @property
    def num_worlds(self) -> int:
        """B, the number of worlds."""
        return int(self.batch_size[0])

    # ------------------------------------------------------------------------------ steps
    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        """One core step of every world with the group's actions (B, N)."""
        world = self.world
        res = world.step(tensordict.get((GROUP, "action")).numpy())  # a view: no copy
        self._now.fresh = False
        flying = world.operative.copy()
        obs = res.final_obs  # autoreset=False: the observation after the step, a new array
        if not flying.all():
            obs[~flying] = 0.0  # a lost drone observes zeros (drone_search_v0's black_death)
        self._now.obs, self._now.state = obs, world.state(self.oracle_state)
        terminated = res.terminated
        truncated = res.done & (world.t >= self.cfg.max_steps)  # the time limit, as TimeLimit
        drone_term = ~flying | terminated[:, None]
        drone_trunc = truncated[:, None] & res.acted  # the drones in play on this step
        group = {
            "observation": obs,
            "mask": flying,
            "reward": res.rewards.astype(np.float32)[..., None],
        }
        return self._output(
            group,
            self._flags(drone_term | drone_trunc, drone_term, drone_trunc),
            self._flags(res.done, terminated, truncated),
        )

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs: Any) -> TensorDictBase:
        """Start a new episode in every world, or in those whose root ``"_reset"`` is True."""
        mask = None if tensordict is None else tensordict.get("_reset", None)
        self._restart(None if mask is None else np.flatnonzero(mask.reshape(-1).numpy()))
        flying = self.world.operative.copy()
        lost = ~flying  # in the worlds not reset, a lost drone stays terminated
        no = np.zeros(self.num_worlds, dtype=bool)
        return self._output(
            {"observation": self._now.obs, "mask": flying},
            self._flags(lost, lost, np.zeros_like(lost)),
            self._flags(no, no, no),
        )

    def maybe_reset(self, tensordict: TensorDictBase) -> TensorDictBase:
        """``EnvBase.maybe_reset``'s result, without its generic merge (tested equal).

        Resets the worlds whose root ``"done"`` is True (the root prevails, as in TorchRL)
        and writes their new observations, mask and state into those rows; every other
        entry gets zeros there (so the done flags are False), as TorchRL's partial reset
        pads. The entries are new tensors: the step's ``"next"`` keeps the old ones.
        """
        done = tensordict.get("done", None)
        if done is None:
            return super().maybe_reset(tensordict)
        idx = np.flatnonzero(done.reshape(-1).numpy())
        if not idx.size:
            return tensordict
        self._restart(idx)
        rows = torch.from_numpy(idx)
        new: dict[str | tuple[str, str], np.ndarray] = {
            (GROUP, "observation"): self._now.obs,
            (GROUP, "mask"): self.world.operative.copy(),
            "state": self._now.state,
        }
        others = tensordict.exclude(*new)
        others.apply(lambda value: value.index_fill(0, rows, 0), out=tensordict)
        for key, value in new.items():
            tensordict.set(key, torch.from_numpy(value))
        return tensordict

    def _restart(self, idx: np.ndarray | None) -> None:
        """New episodes in every world (``idx`` None) or in the worlds ``idx``.

        Updates ``_now.obs`` and ``_now.state`` out of place: the last step's tensors share them.
        Right after construction or ``set_seed`` every world is at its start: nothing to do.
        """
        if self._now.fresh:
            return
        if idx is None:
            self._now.obs = self.world.reset()
            self._now.state = self.world.state(self.oracle_state)
            return
        obs, state = self._now.obs.copy(), self._now.state.copy()
        obs[idx] = self.world.reset_worlds(idx)
        state[idx] = self._state_rows(idx)
        self._now.obs, self._now.state = obs, state

    def _state_rows(self, idx: np.ndarray) -> np.ndarray:
        """The global state of the worlds ``idx`` only (``envs.state``'s builder on them)."""
        w = self.world
        rows = SimpleNamespace(
            cfg=w.cfg,
            pos=w.pos[idx],
            speed=w.speed[idx],
            heading_cs=w.heading_cs[:, idx],
            yaw_cs=w.yaw_cs[:, idx],
            operative=w.operative[idx],
            found=w.found[idx],
            t=w.t[idx],
            targets=w.targets[idx],
        )
        return self._state_builder(cast("StateArrays", rows), self.oracle_state)

    @staticmethod
    def _flags(
        done: np.ndarray, terminated: np.ndarray, truncated: np.ndarray
    ) -> dict[str, np.ndarray]:
        """The three end flags by their TorchRL names."""
        return {"done": done, "terminated": terminated, "truncated": truncated}

    def _output(
        self,
        group: dict[str, np.ndarray],
        drone_flags: dict[str, np.ndarray],
        world_flags: dict[str, np.ndarray],
    ) -> TensorDictBase:
        """The step's (or reset's) TensorDict from numpy arrays, as tensors without copies.

        ``group`` holds the drones' other entries, ``drone_flags`` their (B, N) done flags,
        ``world_flags`` the worlds' (B,) ones.
        """
        b, n = self._now.obs.shape[:2]
        t = torch.from_numpy
        drones = {k: t(v) for k, v in group.items()}
        drones.update((k, t(v.reshape(b, n, 1))) for k, v in drone_flags.items())
        out: dict[str, Any] = {k: t(v.reshape(b, 1)) for k, v in world_flags.items()}
        out[GROUP] = TensorDict(drones, batch_size=(b, n), device=self.device)
        out["state"] = t(self._now.state)
        return TensorDict(out, batch_size=(b,), device=self.device)

    def _set_seed(self, seed: int | None) -> None:
        """Reseed the world's streams and start every world's episode (see the docstring)."""
        if seed is None:
            return  # TorchRL's "no seed": keep the streams
        self._now.obs = self.world.reset(seed=seed)
        self._now.state = self.world.state(self.oracle_state)
        self._now.fresh = True
