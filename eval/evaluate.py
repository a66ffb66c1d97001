"""Evaluate a run's learned team and the baselines on the same episodes (paper, Fig. 6).

``evaluate_run`` reads a run folder (``RUN/config.yaml``, ``RUN/models``); ``evaluate_config``
evaluates the baselines of a config alone. Both build the teams (``eval.policies``), play
every policy on the same paired episodes (``agents.rollout.play_episodes``), summarise them
(``eval.stats``) and, when asked, write the files of ``eval.outputs``. ``eval.report``
formats the summary for the terminal.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from dronesearch.agents.rollout import play_episodes
from dronesearch.agents.team import TeamPolicy
from dronesearch.eval.outputs import write_outputs
from dronesearch.eval.paper import paper_figures
from dronesearch.eval.policies import POLICIES, build_teams, check_policies, single_torch_thread
from dronesearch.eval.stats import compare, summarize
from dronesearch.experiment import records, rundir
from dronesearch.experiment.config import ExperimentConfig, apply_override, validate_config
from dronesearch.experiment.errors import UserError

RUN_WORLD_OPTIONS = (
    "world.targets_motion",
    "world.wind",
    "world.failures",
    "world.targets_prior",
    "world.episode_draws",
)
"""The sections ``--set`` may change when a trained run is evaluated (``evaluate_run``): the
dynamics beyond the paper and where targets are likely, which leave the team's observation
and action spaces as they were."""


def evaluate_config(
    cfg: ExperimentConfig,
    policies: list[str] | None = None,
    episodes: int | None = None,
    seed: int | None = None,
    deterministic: bool | None = None,
    out_dir: Path | None = None,
    *,
    run_dir: Path | None = None,
    n_worlds: int | None = None,
    progress: bool = False,
    world_overrides: list[str] | None = None,
    teams: Mapping[str, TeamPolicy] | None = None,
) -> dict[str, Any]:
    """Play every policy on the same episodes and summarise; write files if ``out_dir``.

    ``teams``: teams trained elsewhere (another library's, e.g. ``agents.rllib_team``), by
    name, played after the named policies and compared with every baseline as ``learned``
    is.

    :returns: the summary written to ``eval.json``, with ``per_episode`` (policy -> arrays)
        added (not written to JSON).
    """
    names = check_policies(policies, run_dir is not None, cfg.eval.policies)
    outside = dict(teams or {})
    clash = sorted(set(outside) & set(POLICIES))
    if clash:
        raise ValueError(f"team names {clash} are policy names; name the teams otherwise")
    episodes = cfg.eval.episodes if episodes is None else episodes
    if episodes < 1:
        raise UserError(f"--episodes must be at least 1, got {episodes}")
    seed = cfg.eval.seed if seed is None else seed
    deterministic = cfg.eval.deterministic if deterministic is None else deterministic
    # Not clipped to ``episodes``: with one batch size, episode k is the same episode in any
    # evaluation (and in ``dronesearch render --episode k``) whatever the number of episodes.
    n_worlds = cfg.eval.n_worlds if n_worlds is None else n_worlds
    played = {**build_teams(names, cfg, run_dir), **outside}
    if out_dir is not None:
        records.check_writable(out_dir)  # before the episodes, not after
    per_episode: dict[str, dict[str, np.ndarray]] = {}
    timing: dict[str, float] = {}
    with single_torch_thread("learned" in played or bool(outside)):
        for name, team in played.items():
            start = time.perf_counter()
            if progress:
                print(f"  playing {episodes} episodes of {name} ...", flush=True)
            per_episode[name] = play_episodes(
                cfg.world, team, episodes, n_worlds, seed, deterministic=deterministic
            )
            timing[name] = time.perf_counter() - start
    learners = ["learned", *outside]
    summary = summarize_all(cfg, per_episode, seed, deterministic, n_worlds, timing, learners)
    if run_dir is not None:
        summary["run_dir"] = str(run_dir)
    if world_overrides:
        summary["world_overrides"] = list(world_overrides)
    if out_dir is not None:
        write_outputs(out_dir, summary, per_episode, cfg.world)
        summary["out_dir"] = str(out_dir)
    summary["per_episode"] = per_episode
    return summary


def summarize_all(
    cfg: ExperimentConfig,
    per_episode: dict[str, dict[str, np.ndarray]],
    seed: int,
    deterministic: bool,
    n_worlds: int,
    timing: dict[str, float],
    learners: Sequence[str] = ("learned",),
) -> dict[str, Any]:
    """Per-policy summaries, paired comparisons and the paper's figures.

    ``learners``: the names of trained teams; each is compared with every other policy.
    """
    names = list(per_episode)
    comparisons = []
    # Each trained team against every baseline; without one, every pair of baselines.
    trained = [n for n in names if n in learners]
    pairs = (
        [(a, b) for a in trained for b in names if b not in trained]
        if trained
        else [(a, b) for i, a in enumerate(names) for b in names[i + 1 :]]
    )
    for a, b in pairs:
        res = compare(per_episode[a]["team_return"], per_episode[b]["team_return"], seed=seed)
        comparisons.append({"a": a, "b": b, **res})
    first = per_episode[names[0]]
    return {
        "config": cfg.name,
        "n_drones": cfg.world.n_drones,
        "n_targets": cfg.world.n_targets,
        "episodes": int(first["team_return"].size),
        "seed": seed,
        "n_worlds": n_worlds,
        "deterministic": deterministic,
        "max_team_return_bound": cfg.world.max_team_return(0),
        "policies": {n: summarize(per_episode[n]) for n in names},
        "comparisons": comparisons,
        "paper": paper_figures(cfg.world),
        "wall_time_s": timing,
    }


def evaluate_run(
    run_dir: Path,
    policies: list[str] | None = None,
    episodes: int | None = None,
    seed: int | None = None,
    deterministic: bool | None = None,
    write: bool = True,
    *,
    out_dir: Path | None = None,
    n_worlds: int | None = None,
    progress: bool = False,
    world_overrides: list[str] | None = None,
) -> dict[str, Any]:
    """Evaluate a run folder's learned team and baselines; writes ``RUN/eval/`` by default.

    ``world_overrides`` (``key.path=value``, under ``RUN_WORLD_OPTIONS`` only) evaluate the
    team in a changed world, e.g. with wind it never trained in; the results then need an
    ``out_dir`` of their own (``RUN/eval/`` is the evaluation in the run's own world).
    """
    run_dir = Path(run_dir)
    cfg = rundir.read_config(run_dir)
    if world_overrides:
        cfg = changed_world(cfg, world_overrides, f"{run_dir / rundir.CONFIG}")
        if write and out_dir is None:
            raise UserError(
                "--set changes the run's world: give --out for these results "
                f"({run_dir / rundir.EVAL} is the evaluation in the run's own world)"
            )
    target = (out_dir or run_dir / rundir.EVAL) if write else None
    summary = evaluate_config(
        cfg,
        policies,
        episodes,
        seed,
        deterministic,
        target,
        run_dir=run_dir,
        n_worlds=n_worlds,
        progress=progress,
        world_overrides=world_overrides,
    )
    return summary


def changed_world(cfg: ExperimentConfig, overrides: list[str], source: str) -> ExperimentConfig:
    """A run's config with ``--set`` overrides of its world's dynamics, validated.

    :raises UserError: an override outside ``RUN_WORLD_OPTIONS`` (it could change the
        spaces the models were trained on) or an invalid value (``ConfigError``).
    """
    for item in overrides:
        key = item.split("=", 1)[0].strip()
        if not any(key == p or key.startswith(p + ".") for p in RUN_WORLD_OPTIONS):
            raise UserError(
                f"--set {item!r}: a trained run is evaluated in its own world except for "
                "the dynamics beyond the paper and the target prior; allowed keys: "
                f"{', '.join(RUN_WORLD_OPTIONS)} and their fields"
            )
    data = cfg.to_dict()
    for item in overrides:
        apply_override(data, item)
    return validate_config(data, source=f"{source} with --set")
