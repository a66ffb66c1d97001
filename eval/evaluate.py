"""Evaluate a run's learned team and the baselines on the same episodes (paper, Fig. 6).

``evaluate_run`` reads a run folder (``RUN/config.yaml``, ``RUN/models``); ``evaluate_config``
evaluates the baselines of a config alone. Both play every policy on the same paired
episodes (``eval.episodes.play_episodes``), summarise them (``eval.stats``) and, when asked,
write ``eval.json`` (summary), ``episodes.csv`` (one row per policy and episode), the
Fig. 6-style bar chart ``returns.png`` and the coverage heatmaps ``coverage.png``.
"""

from __future__ import annotations

import contextlib
import csv
import time
import zipfile
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from dronesearch.agents.baselines import BASELINES, baseline_team, make_teammates
from dronesearch.agents.rollout import play_episodes
from dronesearch.agents.team import LearnedTeam, MixedTeam, TeamPolicy
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import EPISODE_KEYS, BatchedSearchWorld
from dronesearch.eval.stats import compare, summarize
from dronesearch.experiment import records, rundir
from dronesearch.experiment.config import ExperimentConfig
from dronesearch.experiment.errors import UserError

POLICIES = ("learned", *BASELINES)
"""Every policy name ``dronesearch eval`` accepts."""

PAPER_TABLE = {"learned": 1388.36, "random": -1314.72, "wall_avoiding": -247.56}
"""Mean team returns over 500 evaluation episodes reported by Yehoshua et al. (section VI)
for 3 drones and 3 targets; the paper calls ``wall_avoiding`` "collision-free"."""

PAPER_FIVE_DRONES = {"learned": 1827.0}
"""The paper's team of five drones with three targets (500 evaluation runs)."""


def paper_figures(world: WorldConfig) -> dict[str, float]:
    """The paper's reported mean returns for this world, if it is the paper's set-up."""
    paper_like = (
        world.area_width_m == 60.0
        and world.area_height_m == 45.0
        and world.max_steps == 900
        and world.n_targets == 3
    )
    if not paper_like:
        return {}
    if world.n_drones == 3:
        return dict(PAPER_TABLE)
    if world.n_drones == 5:
        return dict(PAPER_FIVE_DRONES)
    return {}


def check_policies(
    policies: Sequence[str] | None, have_run: bool, default: Sequence[str]
) -> list[str]:
    """Validate policy names; ``learned`` needs a run folder."""
    names = list(default if policies is None else policies)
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
        if n_act != 6:
            raise UserError(f"{models}: drone_{i}'s model has action space {p.action_space}")
    if not cfg.train.teammates:
        return team
    fixed = make_teammates(cfg.train.teammates, cfg.world, cfg.baselines, cfg.seed)
    return MixedTeam(team, learners, fixed, n)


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


CSV_COLUMNS = ("policy", "episode", *EPISODE_KEYS)


def write_outputs(
    out_dir: Path,
    summary: dict[str, Any],
    per_episode: dict[str, dict[str, np.ndarray]],
    world: WorldConfig,
) -> None:
    """Write eval.json, episodes.csv, returns.png and coverage.png into ``out_dir``."""
    from dronesearch.eval.plots import plot_coverage, plot_returns

    out_dir.mkdir(parents=True, exist_ok=True)
    records.write_json(out_dir / rundir.EVAL_JSON, summary)
    n = world.n_drones
    with (out_dir / rundir.EPISODES_CSV).open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow([*CSV_COLUMNS, *(f"drone_{i}_return" for i in range(n))])
        for name, ep in per_episode.items():
            for k in range(ep["team_return"].size):
                row: list[Any] = [name, int(ep["episode"][k])]
                for key in EPISODE_KEYS:
                    v = ep[key][k].item()
                    row.append("" if isinstance(v, float) and np.isnan(v) else _fmt(v))
                row += [_fmt(float(r)) for r in ep["drone_returns"][k]]
                writer.writerow(row)
    plot_returns(summary, out_dir / rundir.RETURNS_PNG)
    grids = {name: ep["coverage_grid"].mean(axis=0) for name, ep in per_episode.items()}
    plot_coverage(grids, world, out_dir / rundir.COVERAGE_PNG)


def _fmt(v: Any) -> Any:
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, float):
        return round(v, 4)
    return v


def format_table(summary: dict[str, Any]) -> str:
    """The terminal table: one row per policy, the paper's mean beside ours, then the tests."""
    paper = summary.get("paper", {})
    head = (
        f"{'policy':<14} {'return mean ± std':>19} {'95% CI':>20} {'paper':>9} {'success':>8} "
        f"{'targets':>7} {'steps*':>7} {'crashes':>7} {'area':>6} {'loc.err':>7}"
    )
    lines = [head, "-" * len(head)]
    for name, s in summary["policies"].items():
        r = s["team_return"]
        steps = s["steps_to_find_all"]["mean"]
        lines.append(
            f"{name:<14} {r['mean']:>9.1f} ± {_num(r['std'], 7, 1)} "
            f"{'[' + format(r['ci_low'], '.1f') + ', ' + format(r['ci_high'], '.1f') + ']':>20} "
            f"{_num(paper.get(name), 9, 2)} {s['success_rate']:>8.1%} {s['targets_found']:>7.2f} "
            f"{_num(steps, 7, 1)} {s['crashes_per_episode']:>7.3f} {s['area_covered']:>6.1%} "
            f"{_num(s['localisation_error_m'], 7, 2)}"
        )
    lines.append(
        f"{summary['episodes']} paired episodes per policy, seed {summary['seed']}, "
        f"{'greedy' if summary['deterministic'] else 'sampled'} learned actions. "
        "steps* = steps to find all targets (successes only); area = team coverage of the "
        "grid cells; loc.err in m."
    )
    if paper:
        lines.append("paper = Yehoshua et al., section VI (wall_avoiding = 'collision-free').")
    for c in summary["comparisons"]:
        verdict = (
            f"{c['a']} better"
            if c["a_better"]
            else f"{c['b']} better"
            if c["b_better"]
            else "no significant difference"
        )
        lines.append(
            f"{c['a']} - {c['b']}: {c['mean_diff']:+.1f} [{c['ci_low']:+.1f}, {c['ci_high']:+.1f}] "
            f"(paired bootstrap 95% CI), Wilcoxon p = {c['wilcoxon_p']:.2g}: {verdict}"
        )
    return "\n".join(lines)


def _num(value: float | None, width: int, digits: int) -> str:
    if value is None or not np.isfinite(value):
        return f"{'-':>{width}}"
    return f"{value:>{width}.{digits}f}"
