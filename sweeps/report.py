"""The sweep's summary table (CSV + JSON) and plots (matplotlib PNG).

``summary.csv`` has one row per trial: trial id, one column per grid key path, seed, status,
wall time of the trial's last attempt, training wall time and world-steps (over every start
and resume), episodes trained, final training return, then every scalar of the evaluation
summary as ``eval.<policy>.<metric>``, and the error of a failed trial. ``summary.json``
holds the same rows plus ``groups``: mean, std (sample, ddof=1), interquartile mean with its
bootstrap CI (``iqm_with_ci``) and count over the seeds of each grid point, for every
numeric column, over the trials with status ok.

``returns.png``: per grid point, mean +/- std over seeds of the learned team's evaluation
return, the baselines' and the final training return; crosses mark the paper's figures
where the set-up is the paper's. ``learning_curves.png``: per grid point, the team return
per training episode and over training wall time (moving average), mean +/- std over seeds.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from dronesearch.agents.baselines import with_current_keys
from dronesearch.experiment.records import write_json
from dronesearch.experiment.rundir import read_metrics
from dronesearch.sweeps.layout import (
    CURVES_PNG,
    RETURNS_PNG,
    RUN_DIR,
    SUMMARY_CSV,
    SUMMARY_JSON,
    TRIALS_DIR,
)
from dronesearch.sweeps.spec import Sweep

FIXED_COLUMNS = (
    "trial_id",
    "seed",
    "status",
    "wall_time_s",
    "train_wall_time_s",
    "world_steps",
    "train_episodes",
    "final_train_return",
)
RETURN_METRIC = "team_return.mean"
"""Where ``eval.stats.summarize`` puts a policy's mean team return."""
CURVE_WINDOW = 20
"""Episodes in the moving average of the learning curves."""


def write_report(sweep: Sweep, sweep_dir: Path, results: dict[str, dict[str, Any]]) -> None:
    """Write summary.csv, summary.json and the plots for the trials in ``results``."""
    keys = list(sweep.spec.grid)
    rows = [summary_row(r, keys) for r in results.values()]
    columns = _columns(rows, keys)
    with (sweep_dir / SUMMARY_CSV).open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: _cell(row.get(k)) for k in columns})
    groups = group_rows(rows, keys)
    summary = {
        "sweep": sweep.spec.name,
        "description": sweep.spec.description,
        "grid": keys,
        "seeds": sweep.spec.seeds,
        "columns": columns,
        "trials": rows,
        "groups": groups,
    }
    write_json(sweep_dir / SUMMARY_JSON, summary)
    if any(r["status"] == "ok" for r in rows):
        plot_returns(groups, keys, sweep_dir / RETURNS_PNG, title=sweep.spec.name)
        plot_learning_curves(sweep, sweep_dir, results, sweep_dir / CURVES_PNG)


def summary_row(result: dict[str, Any], keys: list[str]) -> dict[str, Any]:
    """One flat row of the summary table from a trial's result.

    A result written before a baseline was renamed gives today's columns (``eval.sweep.*``
    of an old trial is ``eval.lawnmower.*``).
    """
    params = result.get("params") or {}
    row: dict[str, Any] = {k: result.get(k) for k in FIXED_COLUMNS}
    row.update({k: params.get(k) for k in keys})
    row.update(_flatten(with_current_keys(result.get("eval") or {}), "eval"))
    row.update(_flatten(with_current_keys(result.get("paper") or {}), "paper"))
    row["error"] = result.get("error")
    return row


def group_rows(rows: list[dict[str, Any]], keys: list[str]) -> list[dict[str, Any]]:
    """Mean, std and count over seeds of every numeric column, per grid point (ok trials)."""
    by_point: dict[str, list[dict[str, Any]]] = {}
    for row in rows:
        if row["status"] == "ok":
            point = json.dumps({k: row.get(k) for k in keys}, sort_keys=True)
            by_point.setdefault(point, []).append(row)
    groups = []
    skip = {"seed", *keys}
    for point, members in by_point.items():
        group: dict[str, Any] = {"params": json.loads(point), "n": len(members)}
        names = [k for k in members[0] if k not in skip]
        for name in names:
            values = [m.get(name) for m in members]
            if all(_is_number(v) for v in values):
                arr = np.asarray(values, dtype=float)
                std = float(arr.std(ddof=1)) if len(arr) > 1 else 0.0
                group[name] = {"mean": float(arr.mean()), "std": std, **iqm_with_ci(arr)}
        groups.append(group)
    return groups


def iqm_with_ci(values: np.ndarray, seed: int = 0) -> dict[str, float | None]:
    """Interquartile mean over seeds and its 95% bootstrap CI (as rliable reports them).

    The IQM (mean of the middle 50%, ``scipy.stats.trim_mean(x, 0.25)``) is robust to one
    outlying seed, as Agarwal et al. (2021) recommend for few runs. With one task the
    stratified bootstrap over runs is the plain percentile bootstrap. rliable itself is not
    used: its pinned ``arch<8`` fails to import beside current pandas.
    """
    values = values[np.isfinite(values)]
    if values.size == 0:
        return {"iqm": None, "iqm_ci_low": None, "iqm_ci_high": None}
    iqm = float(stats.trim_mean(values, 0.25))
    if values.size < 2 or np.ptp(values) == 0:
        return {"iqm": iqm, "iqm_ci_low": iqm, "iqm_ci_high": iqm}
    res = stats.bootstrap(
        (values,),
        lambda x, axis: stats.trim_mean(x, 0.25, axis=axis),
        n_resamples=2000,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    ci = res.confidence_interval
    return {"iqm": iqm, "iqm_ci_low": float(ci.low), "iqm_ci_high": float(ci.high)}


def return_metric(flat: dict[str, Any], policy: str) -> str | None:
    """The column holding ``policy``'s mean evaluation team return, if any."""
    name = f"eval.{policy}.{RETURN_METRIC}"
    return name if name in flat else None


def plot_returns(groups: list[dict[str, Any]], keys: list[str], path: Path, title: str) -> None:
    """Mean +/- std over seeds of the team return per grid point, one series per policy."""
    from matplotlib.figure import Figure

    if not groups:
        return
    policies = _policies(groups)
    series: list[tuple[str, str]] = []
    for policy in policies:
        col = return_metric(groups[0], policy)
        if col is not None:
            series.append((f"{policy} (eval)", col))
    series.append(("learned (training, final)", "final_train_return"))
    numeric = len(keys) == 1 and all(_is_number(g["params"][keys[0]]) for g in groups)
    if numeric:
        groups = sorted(groups, key=lambda g: float(g["params"][keys[0]]))
        xs = np.array([float(g["params"][keys[0]]) for g in groups])
    else:
        xs = np.arange(len(groups), dtype=float)
    fig = Figure(figsize=(max(6.0, 1.2 * len(groups) + 3), 4.2), tight_layout=True)
    ax = fig.subplots()
    width = 0.0 if numeric else 0.8 / max(1, len(series))
    for i, (label, col) in enumerate(series):
        stats = [g.get(col) for g in groups]
        if all(s is None for s in stats):
            continue
        mean = np.array([s["mean"] if s else np.nan for s in stats])
        std = np.array([s["std"] if s else np.nan for s in stats])
        offset = (i - (len(series) - 1) / 2) * width
        bars = ax.errorbar(xs + offset, mean, yerr=std, marker="o", capsize=3, label=label,
                           linestyle="-" if numeric else "none")  # fmt: skip
        policy = label.split(" ")[0]
        paper = np.array([(g.get(f"paper.{policy}") or {}).get("mean", np.nan) for g in groups])
        if label.endswith("(eval)") and np.isfinite(paper).any():
            ax.plot(xs + offset, paper, marker="x", markersize=9, linestyle="none",
                    color=bars[0].get_color(), label=f"{policy}: paper")  # fmt: skip
    if numeric:
        ax.set_xlabel(keys[0])
        ax.set_xticks(xs)
    else:
        ax.set_xticks(xs, [_point_label(g["params"]) or "all" for g in groups], fontsize=8)
    n = max(g["n"] for g in groups)
    ax.set_ylabel(f"team return (mean +/- std over up to {n} seeds)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=110)


def plot_learning_curves(
    sweep: Sweep, sweep_dir: Path, results: dict[str, dict[str, Any]], path: Path
) -> None:
    """Team return per training episode and over wall time, mean +/- std over seeds.

    One curve per grid point (moving average). The wall-time panel compares settings that
    finish episodes at very different rates, e.g. one world against 64.
    """
    from matplotlib.figure import Figure

    runs: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
    for trial_id, result in results.items():
        if result.get("status") != "ok":
            continue
        rows = read_metrics(sweep_dir / TRIALS_DIR / trial_id / RUN_DIR)
        rows = [r for r in rows if "team_return" in r and "wall_time_s" in r]
        if rows:
            label = _point_label(result.get("params") or {}) or sweep.spec.name
            returns = np.array([r["team_return"] for r in rows], dtype=float)
            times = np.array([r["wall_time_s"] for r in rows], dtype=float)
            runs.setdefault(label, []).append((returns, times))
    if not runs:
        return
    shortest = min(len(r) for seeds in runs.values() for r, _ in seeds)
    window = max(CURVE_WINDOW, shortest // 50)
    fig = Figure(figsize=(12.0, 4.2), tight_layout=True)
    by_episode, by_time = fig.subplots(1, 2, sharey=True)
    for label, seeds in runs.items():
        smooth = [(_moving_average(r, window), t) for r, t in seeds]
        length = min(len(y) for y, _ in smooth)  # episodes reached by every seed
        episodes = np.arange(1, length + 1)
        stack = np.stack([y[:length] for y, _ in smooth])
        name = f"{label} ({len(seeds)} seeds)"
        color = _band(by_episode, episodes, stack, name)
        end = min(t[-1] for _, t in smooth)  # wall time reached by every seed
        grid = np.linspace(min(t[0] for _, t in smooth), end, 200)
        _band(by_time, grid, np.stack([np.interp(grid, t, y) for y, t in smooth]), name, color)
    by_episode.set_xlabel("training episode (any world's, in the order they end)")
    by_episode.set_ylabel(f"team return ({window}-episode moving average)")
    by_time.set_xlabel("training wall time (s)")
    for ax in (by_episode, by_time):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{sweep.spec.name}: learning curves, mean +/- std over seeds")
    fig.savefig(path, dpi=110)


def _band(ax: Any, x: np.ndarray, stack: np.ndarray, label: str, color: Any = None) -> Any:
    """Plot the mean of ``stack`` (seeds x points) with a +/- std band; returns the colour."""
    mean, std = stack.mean(axis=0), stack.std(axis=0)
    (line,) = ax.plot(x, mean, label=label, color=color)
    ax.fill_between(x, mean - std, mean + std, color=line.get_color(), alpha=0.2)
    return line.get_color()


def _moving_average(x: np.ndarray, window: int) -> np.ndarray:
    """Trailing mean over up to ``window`` values (shorter at the start)."""
    csum = np.cumsum(np.insert(x, 0, 0.0))
    idx = np.arange(1, len(x) + 1)
    lo = np.maximum(0, idx - window)
    return np.asarray((csum[idx] - csum[lo]) / (idx - lo))


def _policies(groups: list[dict[str, Any]]) -> list[str]:
    names: list[str] = []
    for col in groups[0]:
        if col.startswith("eval."):
            policy = col.split(".")[1]
            if policy not in names:
                names.append(policy)
    return names


def _point_label(params: dict[str, Any]) -> str:
    return ", ".join(f"{k.rsplit('.', 1)[-1]}={_cell(v)}" for k, v in params.items())


def _flatten(data: Any, prefix: str) -> dict[str, Any]:
    """Scalars of a nested dict as ``prefix.a.b`` (lists and strings are left out)."""
    out: dict[str, Any] = {}
    if isinstance(data, dict):
        for key, value in data.items():
            out.update(_flatten(value, f"{prefix}.{key}"))
    elif _is_number(data):
        out[prefix] = data
    return out


def _columns(rows: list[dict[str, Any]], keys: list[str]) -> list[str]:
    columns = ["trial_id", *keys, *FIXED_COLUMNS[1:]]
    for row in rows:
        columns += [k for k in row if k.startswith(("eval.", "paper.")) and k not in columns]
    return [*columns, "error"]


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _cell(value: Any) -> Any:
    if isinstance(value, list):
        return "+".join(str(v) for v in value)
    if isinstance(value, dict):
        return json.dumps(value, sort_keys=True)
    return value
