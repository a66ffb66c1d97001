"""DA2C in lockstep: one SB3 model per drone, one loop driving SB3's internals.

``model.learn()`` owns its environment loop, so independent learners in one shared world need
a loop of their own. ``Coordinator`` replaces ``OnPolicyAlgorithm.collect_rollouts`` with
the same call sequence (docs/LOCKSTEP.md) run for every model at once:

1. every model proposes actions from its own observations (``policy(obs)`` under
   ``no_grad``, as SB3 does), submitted to its ``DroneVecEnv`` view;
2. the joint world steps once (teammate drones are driven by fixed policies);
3. each model takes its own reward (individual + shared, paper units) times
   ``reward_scale``, optionally divided by a running return std (``normalize_reward``, as
   SB3's ``VecNormalize``); a time-limit truncation adds ``gamma * V(terminal_obs)`` (SB3
   issue #633), a termination or a crash does not; the transition goes to the model's own
   ``MaskedRolloutBuffer`` with mask = "the drone was operative when it acted";
4. after ``n_steps`` ticks every model computes returns and advantages and trains on its own
   data only (``agents.masked``: masked slots carry no gradient).

Crashed drones' slots until their world resets are masked: no gradient, no episode in the
model's info buffer (the view reports the crash as the drone's episode end, and the world's
later reset as a silent ``done``), no entry in reward-normaliser statistics. SB3's
``num_timesteps``, ``_n_updates``, progress (learning-rate schedules) and ``ep_info_buffer``
advance as in ``learn()``; callbacks are not called (none is needed).

With one drone nothing is ever masked (its crash ends its world), and the loop reproduces
``A2C.learn()`` on the drone's view (``tests/test_coordinator.py``).

``sharing: shared`` trains one model on every drone's data (a ``TeamVecEnv`` over B x N
slots): parameter sharing, a comparison to the paper's independent learners.

Reproducibility: the run seed derives the world seed and each model's seed
(``np.random.SeedSequence``); SB3 seeds the global python/numpy/torch generators when a model
is built, so models are built in drone order, and the loop calls them in a fixed order in one
thread. The coordinator then keeps those generators' states as its own, gives the caller's
states back, and swaps its own in only while it works: code run between iterations (an
evaluation, another coordinator) does not change the run, and the run leaves the process's
generators as it found them. ``torch.set_num_threads`` is the caller's choice.

TensorBoard: with ``tensorboard_dir``, each model's SB3 logger writes its scalars under its
own prefix (``drone_{i}/train/...``, ``drone_{i}/rollout/...``; ``shared/...``) into one
event file; ``summary_writer`` is that file's ``SummaryWriter``, for team scalars. The step
axis is the model's ``num_timesteps`` (= world steps for independent learners).
"""

from __future__ import annotations

import contextlib
import copy
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.logger import KVWriter, Logger, TensorBoardOutputFormat
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.utils import obs_as_tensor

from dronesearch.agents.batched import BatchedTeam, ModelNonFiniteError, why_not_batchable
from dronesearch.agents.config import LearnerConfig
from dronesearch.agents.factory import make_model
from dronesearch.agents.lockstep import (
    PrefixedWriter,
    ReturnNormalizer,
    check_policy_is_finite,
    check_step,
    episode_dicts,
    global_rng_state,
    no_distribution_validation,
    set_global_rng_state,
)
from dronesearch.agents.masked import MaskedRolloutBuffer, NonFiniteError
from dronesearch.agents.phases import PhaseClock
from dronesearch.agents.resume import identity_today, model_counters, restore_model, save_model
from dronesearch.agents.team import DronePolicy, LearnedTeam, MixedTeam, TeamPolicy
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.team_vec_env import TeamVecEnv
from dronesearch.envs.vec_env import DroneVecEnv, LockstepWorld

__all__ = ["Coordinator", "IterationResult", "NonFiniteError", "ReturnNormalizer"]

STATE_VERSION = 1


@dataclass
class IterationResult:
    """What one ``train_iteration`` did.

    ``episodes``: one dict per world episode that ended in this iteration, in paper units,
    with the keys of ``envs.core.EPISODE_KEYS`` plus ``world``, ``tick`` (the coordinator
    tick it ended on, 1-based), ``world_steps`` (= tick x n_worlds) and ``drone_returns``.
    ``ticks``/``world_steps``: counts of this iteration; ``total_ticks``/``total_world_steps``:
    since the start. ``losses``: the last update's SB3 loss scalars, keyed
    ``drone_{i}/train/value_loss`` etc.
    """

    episodes: list[dict[str, Any]]
    ticks: int
    world_steps: int
    total_ticks: int
    total_world_steps: int
    losses: dict[str, float] = field(default_factory=dict)


@dataclass
class _Learner:
    name: str
    model: OnPolicyAlgorithm
    env: DroneVecEnv | TeamVecEnv
    drones: list[int]
    normalizer: ReturnNormalizer | None


class Coordinator:
    """Independent SB3 learners (one per drone) trained in lockstep; see the module docstring.

    :param world: the world configuration.
    :param learner: the learners' configuration (SB3 argument names).
    :param n_worlds: parallel worlds B.
    :param seed: run seed; world and model seeds derive from it.
    :param teammates: fixed policies for some drones (they do not learn).
    :param tensorboard_dir: where the SB3 loggers write TensorBoard scalars (None: nowhere).
    :param log_interval: dump each model's logger every this many iterations.
    :param total_world_steps: planned training length, for SB3's progress (schedules); None
        keeps the progress at the start.

    Attributes: ``models`` (SB3 models, one per learning drone in drone order, or the one
    shared model), ``names`` (``drone_{i}`` or ``shared``: file and TensorBoard prefixes),
    ``learner_drones``, ``ticks``, ``world_steps``, ``iteration``, ``n_worlds``,
    ``model_seeds``, ``world_seed``, ``joint`` (the ``LockstepWorld``), ``summary_writer``,
    ``phases`` (an ``agents.phases.PhaseClock``: the wall time of act, world, store, update).
    ``state_dict``/``load_state_dict`` are meant to be called between iterations.
    """

    def __init__(
        self,
        world: WorldConfig,
        learner: LearnerConfig,
        n_worlds: int,
        seed: int,
        teammates: dict[int, DronePolicy] | None = None,
        tensorboard_dir: str | None = None,
        *,
        log_interval: int = 10,
        total_world_steps: int | None = None,
    ) -> None:
        self.world_cfg, self.learner, self.n_worlds, self.seed = world, learner, n_worlds, seed
        self.log_interval = log_interval
        self.total_world_steps = total_world_steps
        outside = global_rng_state()  # SB3 reseeds the global generators: restored below
        teammates = self._setup_team(teammates)
        model_seq = self._setup_seeds()
        self._setup_world(teammates)
        envs, groups = self._setup_views()
        self._setup_logging(tensorboard_dir)
        self._setup_models(envs, groups, model_seq)
        self._setup_rng(outside)
        self.ticks = 0
        self.iteration = 0
        self.phases = PhaseClock()

    # ------------------------------------------------------------------------------ set-up
    def _setup_team(self, teammates: dict[int, DronePolicy] | None) -> dict[int, DronePolicy]:
        """Check the fixed teammates against the world; the other drones learn."""
        teammates = dict(teammates or {})
        n_drones = self.world_cfg.n_drones
        bad = sorted(set(teammates) - set(range(n_drones)))
        if bad:
            raise ValueError(f"teammates for drones {bad} but the world has {n_drones} drones")
        self.learner_drones = [i for i in range(n_drones) if i not in teammates]
        if not self.learner_drones:
            raise ValueError("every drone is a fixed teammate: nothing to train")
        return teammates

    def _setup_seeds(self) -> np.random.SeedSequence:
        """Derive the world seed from the run seed; returns the models' seed sequence."""
        world_seq, model_seq = np.random.SeedSequence(self.seed).spawn(2)
        self.world_seed = int(world_seq.generate_state(1)[0])
        return model_seq

    def _setup_world(self, teammates: dict[int, DronePolicy]) -> None:
        """Build the B batched worlds and the lockstep joint world over them."""
        sim = BatchedSearchWorld(self.world_cfg, self.n_worlds, seed=self.world_seed)
        self.joint = LockstepWorld(sim, self.learner_drones, teammates, masked=True)

    def _setup_views(self) -> tuple[list[DroneVecEnv | TeamVecEnv], list[list[int]]]:
        """One env per model (a drone's view, or one team env when shared) and its drones."""
        envs: list[DroneVecEnv | TeamVecEnv]
        if self.learner.sharing == "shared":
            envs = [TeamVecEnv(self.joint.views)]
            self.names, groups = ["shared"], [list(self.learner_drones)]
        else:
            envs = list(self.joint.views)
            self.names = [f"drone_{i}" for i in self.learner_drones]
            groups = [[i] for i in self.learner_drones]
        return envs, groups

    def _setup_logging(self, tensorboard_dir: str | None) -> None:
        """Open the TensorBoard event file the models' loggers and the team scalars share."""
        self._tb = TensorBoardOutputFormat(tensorboard_dir) if tensorboard_dir else None
        self.summary_writer = self._tb.writer if self._tb else None

    def _setup_models(
        self,
        envs: list[DroneVecEnv | TeamVecEnv],
        groups: list[list[int]],
        model_seq: np.random.SeedSequence,
    ) -> None:
        """Build the SB3 models in drone order (each seeds the global generators), set them up."""
        self.model_seeds = [int(s) for s in model_seq.generate_state(len(envs))]
        self._learners: list[_Learner] = []
        learner = self.learner
        for name, env, drones, mseed in zip(
            self.names, envs, groups, self.model_seeds, strict=True
        ):
            model = make_model(learner, env, mseed)  # seeds SB3's global generators first
            outputs: list[KVWriter] = [PrefixedWriter(self._tb, name + "/")] if self._tb else []
            model.set_logger(Logger(folder=None, output_formats=outputs))
            norm = (
                ReturnNormalizer(env.num_envs, learner.gamma) if learner.normalize_reward else None
            )
            self._learners.append(_Learner(name, model, env, drones, norm))
        for lrn in self._learners:
            total = self._total_timesteps(lrn)
            lrn.model._setup_learn(total, None, reset_num_timesteps=True, tb_log_name=lrn.name)
        self.models: list[OnPolicyAlgorithm] = [lrn.model for lrn in self._learners]
        self.batched = self._batched_team()

    def _setup_rng(self, outside: dict[str, Any]) -> None:
        """Keep the generator states the set-up left as the run's own; give back ``outside``.

        SB3 samples actions from torch's global generator and minibatches from numpy's: the
        run's states are swapped in while the coordinator works and out again afterwards, so
        other code in the process (an evaluation, a second coordinator) never shifts this
        run's random numbers.
        """
        self._rng = global_rng_state()
        self._rng_depth = 0
        set_global_rng_state(outside)

    # ---------------------------------------------------------------------------- counters
    @property
    def world_steps(self) -> int:
        """Joint steps of all worlds so far (ticks x n_worlds)."""
        return self.ticks * self.n_worlds

    def _batched_team(self) -> BatchedTeam | None:
        """The models as one batched network (``agents.batched``), or None.

        Batched when the config asks for it and the models allow it (A2C, independent
        learners); None: one call per model.
        """
        lc = self.learner
        if not lc.batched_team or lc.sharing != "independent" or why_not_batchable(self.models):
            return None
        return BatchedTeam(self.models)

    def _total_timesteps(self, lrn: _Learner) -> int:
        if self.total_world_steps is None:
            return 2**62
        return max(1, self.total_world_steps * lrn.env.num_envs // self.n_worlds)

    # -------------------------------------------------------------------------------- loop
    def train_iteration(self) -> IterationResult:
        """One rollout of ``n_steps`` lockstep ticks, then one update of every model."""
        with self._own_rng(), no_distribution_validation():
            episodes = self.collect_rollout()
            losses = self.update()
        n = self.learner.n_steps
        return IterationResult(episodes, n, n * self.n_worlds, self.ticks, self.world_steps, losses)

    def collect_rollout(self) -> list[dict[str, Any]]:
        """Fill every model's rollout buffer (``n_steps`` ticks); returns ended episodes."""
        episodes: list[dict[str, Any]] = []
        with self._own_rng():
            for lrn in self._learners:
                lrn.model.policy.set_training_mode(False)
                lrn.model.rollout_buffer.reset()
            for _ in range(self.learner.n_steps):
                self._tick(episodes)
        return episodes

    @contextlib.contextmanager
    def _own_rng(self) -> Iterator[None]:
        """Run with this coordinator's generator states in the global generators."""
        if self._rng_depth:
            yield
            return
        outside = global_rng_state()
        set_global_rng_state(self._rng)
        self._rng_depth += 1
        try:
            yield
        finally:
            self._rng_depth -= 1
            self._rng = global_rng_state()
            set_global_rng_state(outside)

    def _act(self) -> list[tuple[np.ndarray, th.Tensor, th.Tensor]]:
        """Each model's (actions, values, log-probs) on its last observations."""
        if self.batched is not None:
            return self.batched.act([lrn.model._last_obs for lrn in self._learners])
        out = []
        for lrn in self._learners:
            with th.no_grad():
                obs = obs_as_tensor(lrn.model._last_obs, lrn.model.device)  # type: ignore[arg-type]
                actions, values, log_probs = lrn.model.policy(obs)
            out.append((actions.cpu().numpy(), values, log_probs))
        return out

    def _tick(self, episodes: list[dict[str, Any]]) -> None:
        clock, t = self.phases, time.perf_counter()
        proposals = []
        for lrn, (a, values, log_probs) in zip(self._learners, self._act(), strict=True):
            mask = lrn.env.active  # operative at the start of the step: the transition counts
            lrn.env.step_async(a)
            proposals.append((a, values, log_probs, mask))
        t = clock.lap("act", t)
        for k, (lrn, (a, values, log_probs, mask)) in enumerate(
            zip(self._learners, proposals, strict=True)
        ):
            new_obs, rewards, dones, infos = lrn.env.step_wait()
            assert isinstance(new_obs, np.ndarray)
            if k == 0:
                self._after_world_step(episodes)
            t = clock.lap("world", t)
            self._store(lrn, a, values, log_probs, mask, new_obs, rewards, dones, infos)
            t = clock.lap("store", t)

    def _after_world_step(self, episodes: list[dict[str, Any]]) -> None:
        res = self.joint.last
        assert res is not None
        self.ticks += 1
        check_step(res)
        if res.episodes:
            episodes.extend(episode_dicts(res, self.ticks, self.n_worlds))

    def _store(
        self,
        lrn: _Learner,
        actions: np.ndarray,
        values: th.Tensor,
        log_probs: th.Tensor,
        mask: np.ndarray,
        new_obs: np.ndarray,
        rewards: np.ndarray,
        dones: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:
        model = lrn.model
        model.num_timesteps += lrn.env.num_envs
        r = rewards * np.float32(self.learner.reward_scale)
        if lrn.normalizer is not None:
            r = lrn.normalizer(r, dones, mask)
        truncated = []
        for idx in np.flatnonzero(dones):
            info = infos[idx]
            ep = info.get("episode")
            if ep is not None:
                model.ep_info_buffer.append(ep)  # type: ignore[union-attr]
            if info.get("TimeLimit.truncated", False):
                truncated.append(idx)
        if truncated:  # time limit: bootstrap from the final observation (SB3 issue #633)
            term = np.stack([infos[i]["terminal_observation"] for i in truncated])
            with th.no_grad():
                v = model.policy.predict_values(obs_as_tensor(term, model.device))
            r[truncated] += model.gamma * v.cpu().numpy().reshape(-1)
        buf = model.rollout_buffer
        assert isinstance(buf, MaskedRolloutBuffer)
        buf.add(
            model._last_obs,  # type: ignore[arg-type]
            actions.reshape(-1, 1),
            r,
            model._last_episode_starts,  # type: ignore[arg-type]
            values,
            log_probs,
            mask=mask,
        )
        model._last_obs = new_obs
        model._last_episode_starts = dones

    def update(self, names: list[str] | None = None) -> dict[str, float]:
        """Returns/advantages and one ``train()`` of each model (of ``names`` only if given)."""
        start = time.perf_counter()
        with self._own_rng():
            losses = self._update(names)
        self.phases.lap("update", start)
        return losses

    def _update(self, names: list[str] | None) -> dict[str, float]:
        self.iteration += 1
        losses: dict[str, float] = {}
        chosen = [lrn for lrn in self._learners if names is None or lrn.name in names]
        batched = self.batched if len(chosen) == len(self._learners) else None
        last_obs = [lrn.model._last_obs for lrn in chosen]
        last = batched.values(last_obs) if batched is not None else None
        for k, lrn in enumerate(chosen):
            model = lrn.model
            if last is not None:
                last_values = last[k]
            else:
                with th.no_grad():
                    last_values = model.policy.predict_values(
                        obs_as_tensor(model._last_obs, model.device)  # type: ignore[arg-type]
                    )
            model.rollout_buffer.compute_returns_and_advantage(
                last_values=last_values,
                dones=model._last_episode_starts,  # type: ignore[arg-type]
            )
            model._update_current_progress_remaining(model.num_timesteps, model._total_timesteps)
            # SB3 schedules the learning rate itself but has no entropy schedule: set it here.
            model.ent_coef = self.learner.ent_coef_at(model._current_progress_remaining)
            if self.log_interval and self.iteration % self.log_interval == 0:
                model.dump_logs(self.iteration)
            if batched is not None:
                continue  # every model trains at once below
            try:
                model.train()
                check_policy_is_finite(model)
            except NonFiniteError as exc:
                raise NonFiniteError(f"{lrn.name} at tick {self.ticks}: {exc}") from exc
        if batched is not None:
            try:
                batched.train()
                batched.check_usable(last_obs)
            except ModelNonFiniteError as exc:
                name = chosen[exc.index].name
                raise NonFiniteError(f"{name} at tick {self.ticks}: {exc}") from exc
        for lrn in chosen:
            model = lrn.model
            for key, value in model.logger.name_to_value.items():
                if key.startswith("train/") and "loss" in key:
                    losses[f"{lrn.name}/{key}"] = float(value)
        return losses

    # ------------------------------------------------------------------------ models, team
    def save_models(self, models_dir: Path) -> list[Path]:
        """Write ``drone_{i}.zip`` per learning drone, or ``shared.zip`` (stock SB3 zips)."""
        models_dir = Path(models_dir)
        models_dir.mkdir(parents=True, exist_ok=True)
        paths = [models_dir / f"{lrn.name}.zip" for lrn in self._learners]
        for lrn, path in zip(self._learners, paths, strict=True):
            lrn.model.save(path)
        return paths

    def team(self, seed: int = 0) -> TeamPolicy:
        """The current policies as a team (fixed teammates included) for evaluation."""
        policy_of = {d: lrn.model.policy for lrn in self._learners for d in lrn.drones}
        learned = LearnedTeam([policy_of[d] for d in self.learner_drones], seed=seed)
        if not self.joint.teammates:
            return learned
        return MixedTeam(
            learned, self.learner_drones, self.joint.teammates, self.world_cfg.n_drones
        )

    def close(self) -> None:
        """Close the TensorBoard writer."""
        if self._tb is not None:
            self._tb.close()

    # ------------------------------------------------------------------------------ resume
    def _identity(self) -> dict[str, Any]:
        return {
            "world": self.world_cfg.model_dump(mode="json"),
            "learner": self.learner.model_dump(mode="json"),
            "n_worlds": self.n_worlds,
            "seed": self.seed,
            "learner_drones": self.learner_drones,
        }

    def state_dict(self) -> dict[str, Any]:
        """Everything for an exact resume, picklable.

        Models as SB3 zips with optimizers, their counters and last observations, world and
        views, normalisers, RNG states of numpy, torch and python.
        """
        return {
            "version": STATE_VERSION,
            "identity": self._identity(),
            "models": [save_model(lrn.model) for lrn in self._learners],
            "counters": [model_counters(lrn.model) for lrn in self._learners],
            "normalizers": [
                lrn.normalizer.state_dict() if lrn.normalizer else None for lrn in self._learners
            ],
            "joint": self.joint.state_dict(),
            "ticks": self.ticks,
            "iteration": self.iteration,
            "rng": copy.deepcopy(self._rng),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a ``state_dict`` into this coordinator (built with the same arguments)."""
        if state.get("version") != STATE_VERSION:
            raise ValueError(f"unsupported coordinator state version {state.get('version')!r}")
        mine, theirs = self._identity(), identity_today(state["identity"])
        if mine != theirs:
            diff = sorted(k for k in mine if mine[k] != theirs.get(k))
            raise ValueError(f"state was saved by a coordinator with different {', '.join(diff)}")
        for lrn, blob, c in zip(self._learners, state["models"], state["counters"], strict=True):
            restore_model(lrn.model, blob, c)
        for lrn, ns in zip(self._learners, state["normalizers"], strict=True):
            if lrn.normalizer is not None and ns is not None:
                lrn.normalizer.load_state_dict(ns)
        self.joint.load_state_dict(state["joint"])
        self.ticks, self.iteration = state["ticks"], state["iteration"]
        self._rng = copy.deepcopy(state["rng"])
