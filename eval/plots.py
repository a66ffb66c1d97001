"""Figures: evaluation bars (paper Fig. 6), coverage heatmaps, training curves (Fig. 5).

Built on ``matplotlib.figure.Figure`` directly (no pyplot, no GUI backend, no global state),
so they are written on a headless machine; every function writes one PNG and returns its path.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from dronesearch.envs.config import WorldConfig

LABELS = {
    "learned": "learned (ours)",
    "random": "random",
    "wall_avoiding": "wall-avoiding\n(collision-free)",
    "wall_avoiding_safe": "wall-avoiding\n(safe margin)",
    "lawnmower": "lawnmower (scripted)",
    "prior_lawnmower": "prior lawnmower\n(scripted)",
}


def plot_returns(summary: dict[str, Any], path: Path) -> Path:
    """Bar chart of mean team return and std per policy, the paper's figure beside ours.

    An old ``eval.json`` read with ``eval.outputs.read_eval_json`` shows today's names.
    """
    names = list(summary["policies"])
    paper = summary.get("paper", {})
    means = [summary["policies"][n]["team_return"]["mean"] for n in names]
    stds = [np.nan_to_num(summary["policies"][n]["team_return"]["std"]) for n in names]
    x = np.arange(len(names))
    width = 0.38 if paper else 0.6
    fig = Figure(figsize=(1.8 + 1.7 * len(names), 4.2))
    ax = fig.subplots()
    bars = ax.bar(
        x, means, width, yerr=stds, capsize=4, color="tab:blue", label="ours (mean ± std)"
    )
    for rect, m in zip(bars, means, strict=True):
        ax.annotate(
            f"{m:.0f}",
            (rect.get_x() + rect.get_width() / 2, m),
            ha="center",
            va="bottom" if m >= 0 else "top",
            fontsize=8,
            xytext=(0, 2 if m >= 0 else -2),
            textcoords="offset points",
        )
    if paper:
        px = [i + width for i, n in enumerate(names) if n in paper]
        pv = [paper[n] for n in names if n in paper]
        ax.bar(px, pv, width, color="tab:gray", label="paper (mean)")
        for xi, v in zip(px, pv, strict=True):
            ax.annotate(
                f"{v:.0f}",
                (xi, v),
                ha="center",
                va="bottom" if v >= 0 else "top",
                fontsize=8,
                xytext=(0, 2 if v >= 0 else -2),
                textcoords="offset points",
            )
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_xticks(x + (width / 2 if paper else 0), [LABELS.get(n, n) for n in names], fontsize=9)
    ax.set_ylabel("team return per episode")
    ax.set_title(
        f"{summary['episodes']} evaluation episodes, {summary['n_drones']} drones, "
        f"{summary['n_targets']} targets"
    )
    # Below the axes: inside, it hid the tallest bar's label (the learned team's, on the left).
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def plot_coverage(grids: dict[str, np.ndarray], world: WorldConfig, path: Path) -> Path:
    """Heatmap per policy: fraction of episodes in which the team's cameras swept each cell.

    Row 0 of a grid is at the south wall (drawn at the bottom).
    """
    names = list(grids)
    fig = Figure(figsize=(0.4 + 3.4 * len(names), 3.0))
    axes = fig.subplots(1, len(names), squeeze=False)
    extent = (0.0, world.area_width_m, 0.0, world.area_height_m)
    image = None
    for ax, name in zip(axes[0], names, strict=True):
        image = ax.imshow(
            grids[name], origin="lower", extent=extent, vmin=0, vmax=1, cmap="viridis"
        )
        ax.set_title(
            f"{LABELS.get(name, name).splitlines()[0]}: {grids[name].mean():.0%}", fontsize=9
        )
        ax.set_xlabel("x (m)")
    axes[0][0].set_ylabel("y (m)")
    if image is not None:
        fig.colorbar(image, ax=axes[0].tolist(), label="fraction of episodes swept", shrink=0.9)
    fig.savefig(path, dpi=110)
    return path


def smooth(values: np.ndarray, window: int) -> np.ndarray:
    """Trailing moving average (shorter windows at the start), same length as ``values``."""
    v = np.asarray(values, dtype=np.float64)
    if window <= 1 or v.size == 0:
        return v
    c = np.cumsum(np.insert(v, 0, 0.0))
    idx = np.arange(1, v.size + 1)
    lo = np.maximum(0, idx - window)
    return (c[idx] - c[lo]) / (idx - lo)


def plot_training(
    curves: Sequence[np.ndarray],
    labels: Sequence[str],
    path: Path,
    max_return: tuple[float, float] | None = None,
    window: int = 10,
    title: str = "",
) -> Path:
    """Team return per training episode: mean over runs with a +/- std band (paper Fig. 5).

    Each run's smoothed curve is drawn faintly; ``max_return`` = (low, high) shades the
    maximum possible return (all targets found, no crash: ``2700 - 0.3 n`` for the paper's
    team, from n = max_steps to n = 0).
    """
    fig = Figure(figsize=(7.0, 4.2))
    ax = fig.subplots()
    smoothed = [smooth(c, window) for c in curves]
    single = len(curves) == 1
    for raw, s, label in zip(curves, smoothed, labels, strict=True):
        ep = np.arange(1, s.size + 1)
        if single and window > 1:
            ax.plot(ep, raw, color="tab:blue", linewidth=0.6, alpha=0.25, label="per episode")
        ax.plot(
            ep,
            s,
            color="tab:blue" if single else None,
            linewidth=2 if single else 0.8,
            alpha=1.0 if single else 0.4,
            label=label if len(curves) <= 6 else None,
        )
    n = min(s.size for s in smoothed)
    if n and not single:
        stack = np.stack([s[:n] for s in smoothed])
        mean, std = stack.mean(axis=0), stack.std(axis=0)
        ep = np.arange(1, n + 1)
        ax.plot(ep, mean, color="tab:blue", linewidth=2, label=f"mean of {len(curves)} runs")
        ax.fill_between(ep, mean - std, mean + std, color="tab:blue", alpha=0.2, label="± std")
    if max_return is not None:
        low, high = max_return
        ax.axhspan(low, high, color="tab:red", alpha=0.08)
        ax.axhline(
            high,
            color="tab:red",
            linestyle="--",
            linewidth=1,
            label=f"max possible: {high:.0f} - cost of steps (>= {low:.0f})",
        )
    ax.set_xlabel("training episode")
    ax.set_ylabel(
        f"team return (moving average, {window} episodes)" if window > 1 else "team return"
    )
    ax.set_title(title or "training curve")
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path
