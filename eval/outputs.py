"""The files of an evaluation: ``eval.json``, ``episodes.csv``, ``returns.png``, ``coverage.png``.

File names are the run-folder format's (``experiment.rundir``); JSON is written by
``experiment.records.write_json``; the figures are drawn by ``eval.plots``. Read back
(``read_eval_json``, ``read_episodes_csv``), a file written before a baseline was renamed
(``agents.baselines.RENAMED``: ``sweep`` is now ``lawnmower``) comes with today's names.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import numpy as np

from dronesearch.agents.baselines import RENAMED, with_current_keys
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import EPISODE_KEYS
from dronesearch.envs.draws import ALL_DRAW_KEYS
from dronesearch.experiment import records, rundir

CSV_COLUMNS = ("policy", "episode", *EPISODE_KEYS)
"""The first columns of ``episodes.csv``; one ``drone_{i}_return`` column per drone follows,
then, in a world with ``episode_draws``, one column per value drawn (``envs.draws.DRAW_KEYS``)."""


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
    write_episodes_csv(out_dir / rundir.EPISODES_CSV, per_episode, world.n_drones)
    plot_returns(summary, out_dir / rundir.RETURNS_PNG)
    grids = {name: ep["coverage_grid"].mean(axis=0) for name, ep in per_episode.items()}
    plot_coverage(grids, world, out_dir / rundir.COVERAGE_PNG)


def write_episodes_csv(
    path: Path, per_episode: dict[str, dict[str, np.ndarray]], n_drones: int
) -> None:
    """One row per policy and episode: ``CSV_COLUMNS``, each drone's return (NaN empty).

    Then the values drawn for the episode, if any (``episode_draws``; 6 significant digits).
    """
    drawn = [k for k in ALL_DRAW_KEYS if any(k in ep for ep in per_episode.values())]
    with path.open("w", newline="") as f:
        writer = csv.writer(f)
        returns = [f"drone_{i}_return" for i in range(n_drones)]
        writer.writerow([*CSV_COLUMNS, *returns, *drawn])
        for name, ep in per_episode.items():
            for k in range(ep["team_return"].size):
                row: list[Any] = [name, int(ep["episode"][k])]
                for key in EPISODE_KEYS:
                    v = ep[key][k].item()
                    row.append("" if isinstance(v, float) and np.isnan(v) else _fmt(v))
                row += [_fmt(float(r)) for r in ep["drone_returns"][k]]
                row += [f"{ep[key][k].item():.6g}" if key in ep else "" for key in drawn]
                writer.writerow(row)


def with_current_names(summary: dict[str, Any]) -> dict[str, Any]:
    """An evaluation summary (``eval.json``'s form) with today's policy names.

    Its ``policies``, ``paper`` and ``per_episode`` keys and the comparisons' ``a`` and ``b``;
    the rest as it is.
    """
    out = dict(summary)
    for key in ("policies", "paper", "per_episode"):
        if isinstance(out.get(key), dict):
            out[key] = with_current_keys(out[key])
    if isinstance(out.get("comparisons"), list):
        out["comparisons"] = [_compared_now(c) for c in out["comparisons"]]
    return out


def _compared_now(comparison: Any) -> Any:
    """A paired comparison with today's names for its policies ``a`` and ``b``."""
    if not isinstance(comparison, dict):
        return comparison
    names = {k: RENAMED.get(v, v) for k in ("a", "b") if isinstance(v := comparison.get(k), str)}
    return {**comparison, **names}


def read_eval_json(path: Path) -> dict[str, Any]:
    """An ``eval.json`` with today's policy names (``with_current_names``)."""
    summary: dict[str, Any] = json.loads(path.read_text())
    return with_current_names(summary)


def read_episodes_csv(path: Path) -> list[dict[str, str]]:
    """The rows of an ``episodes.csv`` as text, its ``policy`` column with today's names."""
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        row["policy"] = RENAMED.get(row.get("policy", ""), row.get("policy", ""))
    return rows


def _fmt(v: Any) -> Any:
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, float):
        return round(v, 4)
    return v
