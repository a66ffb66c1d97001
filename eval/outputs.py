"""The files of an evaluation: ``eval.json``, ``episodes.csv``, ``returns.png``, ``coverage.png``.

File names are the run-folder format's (``experiment.rundir``); JSON is written by
``experiment.records.write_json``; the figures are drawn by ``eval.plots``.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import EPISODE_KEYS
from dronesearch.experiment import records, rundir

CSV_COLUMNS = ("policy", "episode", *EPISODE_KEYS)
"""The first columns of ``episodes.csv``; one ``drone_{i}_return`` column per drone follows."""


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
    """One row per policy and episode: ``CSV_COLUMNS`` then each drone's return (NaN empty)."""
    with path.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow([*CSV_COLUMNS, *(f"drone_{i}_return" for i in range(n_drones))])
        for name, ep in per_episode.items():
            for k in range(ep["team_return"].size):
                row: list[Any] = [name, int(ep["episode"][k])]
                for key in EPISODE_KEYS:
                    v = ep[key][k].item()
                    row.append("" if isinstance(v, float) and np.isnan(v) else _fmt(v))
                row += [_fmt(float(r)) for r in ep["drone_returns"][k]]
                writer.writerow(row)


def _fmt(v: Any) -> Any:
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, float):
        return round(v, 4)
    return v
