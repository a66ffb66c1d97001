"""The policies an evaluation plays: names to teams, and a run's learned team loaded and checked.

A policy is ``learned`` (a run folder's final models, ``load_learned``) or one of the
baselines of ``agents.baselines``; ``experiment.sections.PolicyName`` is the one list of
names. ``build_teams`` turns names into ``TeamPolicy`` objects for ``agents.rollout``.
``load_team`` is the same learned team for a user's own code: the run's world, its team and
a ready PettingZoo env of that world.
"""

from __future__ import annotations

import contextlib
import zipfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any, NamedTuple, get_args

import numpy as np

from dronesearch.agents.baselines import baseline_team, current_name, make_teammates
from dronesearch.agents.team import LearnedTeam, MixedTeam, TeamPolicy
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS, BatchedSearchWorld
from dronesearch.envs.drone_search_v0 import DroneSearchParallelEnv
from dronesearch.experiment import rundir
from dronesearch.experiment.config import ExperimentConfig
from dronesearch.experiment.errors import UserError
from dronesearch.experiment.sections import PolicyName

POLICIES: tuple[PolicyName, ...] = get_args(PolicyName)
"""Every policy name ``dronesearch eval`` accepts: ``learned`` then the baselines."""


def check_policies(
    policies: Sequence[str] | None, have_run: bool, default: Sequence[str]
) -> list[str]:
    """Validate policy names; ``learned`` needs a run folder.

    A baseline's former name (``--policies sweep``) is read as today's, with a one-line note.
    """
    names = [str(current_name(p)) for p in (default if policies is None else policies)]
    if not have_run and policies is None:
        names = [p for p in names if p != "learned"]
    if not names:
        raise UserError(f"no policies to evaluate; choose among {', '.join(POLICIES)}")
    unknown = [p for p in names if p not in POLICIES]
    if unknown:
        raise UserError(f"unknown policy {unknown[0]!r}; choose among {', '.join(POLICIES)}")
    if "learned" in names and not have_run:
        raise UserError("policy 'learned' needs a run folder: `dronesearch eval RUN_DIR`")
    return list(dict.fromkeys(names))  # drop repeats, keep order


def build_teams(
    names: Sequence[str], cfg: ExperimentConfig, run_dir: Path | None
) -> dict[str, TeamPolicy]:
    """One team per checked policy name (``check_policies``), in order.

    ``learned`` is loaded from ``run_dir`` (``load_learned``); a baseline is built from the
    config's ``baselines`` section, seeded with the config's seed.
    """
    teams: dict[str, TeamPolicy] = {}
    for name in names:
        if name == "learned":
            assert run_dir is not None
            teams[name] = load_learned(run_dir, cfg)
        else:
            try:
                teams[name] = baseline_team(name, cfg.world, cfg.baselines, seed=cfg.seed)
            except ValueError as exc:
                raise UserError(f"baseline {name!r}: {exc}") from None
    return teams


def load_learned(run_dir: Path, cfg: ExperimentConfig) -> TeamPolicy:
    """Load a run's final models and check them against the run's config.

    With ``train.teammates`` the team is the learned drones plus the same fixed baselines
    they trained with.
    """
    models = run_dir / rundir.MODELS
    n = cfg.world.n_drones
    learners = cfg.learner_drones
    if not models.is_dir() or not any(models.glob("*.zip")):
        hint = (
            " (checkpoints exist: resume the run to finish it)"
            if rundir.has_checkpoint(run_dir)
            else ""
        )
        raise UserError(
            f"{run_dir}: no trained models in {models}; expected models/shared.zip or "
            f"models/drone_{{i}}.zip for drones {learners}{hint}"
        )
    per_drone = sorted(models.glob("drone_*.zip"))
    if not (models / "shared.zip").is_file() and len(per_drone) != len(learners):
        raise UserError(
            f"{models}: models for {len(per_drone)} drones "
            f"({', '.join(p.name for p in per_drone)}) but the config has n_drones={n}"
            + (f" of which {len(learners)} learn" if cfg.train.teammates else "")
        )
    try:
        team = LearnedTeam.load(
            models, n, algo=cfg.learner.algo, seed=cfg.eval.seed, drones=learners
        )
    except FileNotFoundError as exc:
        raise UserError(str(exc)) from None
    except (ValueError, KeyError, zipfile.BadZipFile, RuntimeError, EOFError) as exc:
        raise UserError(f"{models}: cannot load the {cfg.learner.algo} models: {exc}") from None
    obs_dim = BatchedSearchWorld(cfg.world, n_worlds=1, seed=0).obs_dim
    for i, shape in enumerate(team.obs_shapes()):
        if shape != (obs_dim,):
            raise UserError(
                f"{models}: drone_{i}'s model observes {shape} but the config's observation "
                f"({', '.join(cfg.world.observation.features)}) has {obs_dim} features; the "
                "models were trained with another observation layout"
            )
    for i, p in enumerate(team.policies):
        n_act = getattr(p.action_space, "n", None)
        if n_act != N_ACTIONS:
            raise UserError(f"{models}: drone_{i}'s model has action space {p.action_space}")
    if not cfg.train.teammates:
        return team
    fixed = make_teammates(cfg.train.teammates, cfg.world, cfg.baselines, cfg.seed)
    return MixedTeam(team, learners, fixed, n)


class LoadedTeam(NamedTuple):
    """A trained run ready to play: ``world, team, env = load_team(run_dir)``."""

    world: WorldConfig
    """The run's world config (``config.yaml``'s ``world`` section)."""
    team: TeamPolicy
    """The learned team (with the run's fixed teammates, if it had any): ``team.act(obs
    (B, N, D), episode_start (B,), deterministic)`` -> actions (B, N), for any number of
    worlds, e.g. of an ``envs.core.BatchedSearchWorld`` of ``world``."""
    env: DroneSearchParallelEnv
    """A PettingZoo env of ``world`` (``envs.drone_search_v0``), not yet reset."""

    def act(self, obs: Mapping[str, np.ndarray], deterministic: bool = True) -> dict[str, int]:
        """Actions for ``env.agents`` from ``env``'s observations (its ``reset``/``step`` dict).

        The episode start the team sees is ``env``'s first step; crashed drones (absent from
        ``obs``) are left out. ``deterministic=False`` samples, reproducibly from the run's
        ``eval.seed``.
        """
        agents = self.env.possible_agents
        batch = np.zeros((1, len(agents), self.env.world.obs_dim), dtype=np.float32)
        for i, agent in enumerate(agents):
            if agent in obs:
                batch[0, i] = obs[agent]
        start = self.env.world.t[:1] == 0
        actions = self.team.act(batch, start, deterministic)[0]
        live = set(self.env.agents)
        return {a: int(actions[i]) for i, a in enumerate(agents) if a in live}


def load_team(run_dir: str | Path, render_mode: str | None = None, **env_kwargs: Any) -> LoadedTeam:
    """A trained run's world config, its learned team and a ready env of its world.

    ``run_dir`` is a ``dronesearch train`` run folder with its final models; ``render_mode``
    and ``env_kwargs`` (``black_death``, ``oracle_state``, ``show_coverage``, ...) go to the
    env. The models are checked against the run's config as ``dronesearch eval`` does::

        loaded = load_team("runs/fast__seed0__...")  # or: world, team, env = load_team(...)
        obs, _ = loaded.env.reset(seed=0)
        while loaded.env.agents:
            obs, rewards, term, trunc, infos = loaded.env.step(loaded.act(obs))

    :raises UserError: not a run folder, no final models, or models that do not fit.
    """
    run = Path(run_dir)
    cfg = rundir.read_config(run)
    team = load_learned(run, cfg)
    env = DroneSearchParallelEnv(config=cfg.world, render_mode=render_mode, **env_kwargs)
    return LoadedTeam(cfg.world, team, env)


@contextlib.contextmanager
def single_torch_thread(active: bool = True) -> Iterator[None]:
    """Run torch on one thread inside the block (restored after).

    The policies are small MLPs on batches of a few hundred observations: torch's
    intra-op threads only add synchronisation, and on a busy machine they made a step
    30 times slower (12 ms instead of 0.4 ms per batched step of three drones).
    """
    if not active:
        yield
        return
    import torch

    before = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(before)
