"""Evaluate a run's learned team and the baselines on the same episodes (paper, Fig. 6).

``evaluate_run`` reads a run folder (``RUN/config.yaml``, ``RUN/models``); ``evaluate_config``
evaluates the baselines of a config alone. Both build the teams (``eval.policies``), play
every policy on the same paired episodes (``agents.rollout.play_episodes``), summarise them
(``eval.stats``) and, when asked, write the files of ``eval.outputs``. ``eval.report``
formats the summary for the terminal.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from dronesearch.agents.rollout import play_episodes
from dronesearch.eval.outputs import write_outputs
from dronesearch.eval.paper import paper_figures
from dronesearch.eval.policies import build_teams, check_policies, single_torch_thread
from dronesearch.eval.stats import compare, summarize
from dronesearch.experiment import records, rundir
from dronesearch.experiment.config import ExperimentConfig
from dronesearch.experiment.errors import UserError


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
) -> dict[str, Any]:
    """Play every policy on the same episodes and summarise; write files if ``out_dir``.

    :returns: the summary written to ``eval.json``, with ``per_episode`` (policy -> arrays)
        added (not written to JSON).
    """
    names = check_policies(policies, run_dir is not None, cfg.eval.policies)
    episodes = cfg.eval.episodes if episodes is None else episodes
    if episodes < 1:
        raise UserError(f"--episodes must be at least 1, got {episodes}")
    seed = cfg.eval.seed if seed is None else seed
    deterministic = cfg.eval.deterministic if deterministic is None else deterministic
    # Not clipped to ``episodes``: with one batch size, episode k is the same episode in any
    # evaluation (and in ``dronesearch render --episode k``) whatever the number of episodes.
    n_worlds = cfg.eval.n_worlds if n_worlds is None else n_worlds
    teams = build_teams(names, cfg, run_dir)
    if out_dir is not None:
        records.check_writable(out_dir)  # before the episodes, not after
    per_episode: dict[str, dict[str, np.ndarray]] = {}
    timing: dict[str, float] = {}
    with single_torch_thread("learned" in teams):
        for name, team in teams.items():
            start = time.perf_counter()
            if progress:
                print(f"  playing {episodes} episodes of {name} ...", flush=True)
            per_episode[name] = play_episodes(
                cfg.world, team, episodes, n_worlds, seed, deterministic=deterministic
            )
            timing[name] = time.perf_counter() - start
    summary = summarize_all(cfg, per_episode, seed, deterministic, n_worlds, timing)
    if run_dir is not None:
        summary["run_dir"] = str(run_dir)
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
) -> dict[str, Any]:
    """Per-policy summaries, paired comparisons and the paper's figures."""
    names = list(per_episode)
    comparisons = []
    # Learned against every baseline; without a learned team, every pair of baselines.
    pairs = (
        [("learned", b) for b in names if b != "learned"]
        if "learned" in names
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
) -> dict[str, Any]:
    """Evaluate a run folder's learned team and baselines; writes ``RUN/eval/`` by default."""
    run_dir = Path(run_dir)
    cfg = rundir.read_config(run_dir)
    target = (out_dir or run_dir / rundir.EVAL) if write else None
    return evaluate_config(
        cfg,
        policies,
        episodes,
        seed,
        deterministic,
        target,
        run_dir=run_dir,
        n_worlds=n_worlds,
        progress=progress,
    )
