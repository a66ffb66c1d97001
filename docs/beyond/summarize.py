"""Tables and plots of docs/BEYOND.md from the evaluation files (issue 13).

Reads the robustness evaluations (``ROBUST/<condition>/seed<k>/eval.json``: the headline
fast.yaml teams, trained in the static paper world, evaluated with ``dronesearch eval RUN
--set ...``) and the teams trained in a dynamic world (``SWEEPS/beyond_<option>/trials/
seed=<k>/run/eval/eval.json``), prints the markdown tables and draws ``docs/beyond/*.png``.

    python docs/beyond/summarize.py /work/expsweeps/beyond_robust /work/expsweeps
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

OPTIONS = {
    "failures": (
        "Drone failures",
        [
            ("static", "none"),
            ("fail_d0_s50", "drone 0 at step 50"),
            ("fail_d01_s50", "drones 0, 1 at step 50"),
            ("fail_p0.001", "p = 0.001 / step"),
        ],
        "fail_d0_s50",
        "beyond_failure",
    ),
    "targets": (
        "Moving targets (bounce)",
        [
            ("static", "0"),
            ("targets_bounce_0.1", "0.1 m/s"),
            ("targets_bounce_0.2", "0.2 m/s"),
            ("targets_bounce_0.5", "0.5 m/s"),
            ("targets_walk_0.2", "walk 0.2 m/s"),
        ],
        "targets_bounce_0.2",
        "beyond_targets",
    ),
    "wind": (
        "Wind (blowing west)",
        [
            ("static", "0"),
            ("wind_w0.1", "0.1 m/s"),
            ("wind_w0.3", "0.3 m/s"),
            ("wind_w0.5", "0.5 m/s"),
            ("wind_w0.3_gust0.2", "0.3 + gusts 0.2"),
        ],
        "wind_w0.3",
        "beyond_wind",
    ),
}
POLICIES = ("learned", "sweep", "wall_avoiding", "random")
SEEDS = (0, 1, 2)


def load(path: Path) -> dict | None:
    """An eval.json, or None if it is not there (yet)."""
    return json.loads(path.read_text()) if path.is_file() else None


def per_seed(evals: list[dict | None], policy: str, key: str) -> list[float]:
    """One figure per seed's evaluation: the mean team return or a summary value."""
    out = []
    for e in evals:
        if e is None:
            continue
        s = e["policies"][policy]
        out.append(s["team_return"]["mean"] if key == "return" else s[key])
    return out


def cell(values: list[float], fmt: str = ".0f") -> str:
    """Mean over seeds, with the spread (min..max) when there are several."""
    if not values:
        return "-"
    mean = format(float(np.mean(values)), fmt)
    if len(values) == 1:
        return mean
    return f"{mean} ({format(min(values), fmt)}..{format(max(values), fmt)})"


def main(robust: Path, sweeps: Path, out: Path) -> None:
    """Print the tables, draw the figure."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8), constrained_layout=True)
    for ax, (_option, (title, conditions, trained_at, sweep)) in zip(
        axes, OPTIONS.items(), strict=True
    ):
        trained = [
            load(sweeps / sweep / "trials" / f"seed={k}" / "run" / "eval" / "eval.json")
            for k in SEEDS
        ]
        print(f"\n### {title}\n")
        print(
            "| world | learned, trained static | learned, trained in it | sweep | "
            "wall_avoiding | random | success: static-trained / trained-in / sweep | "
            "crashes / failures per ep. (static-trained) |"
        )
        print("|---|---:|---:|---:|---:|---:|---:|---:|")
        xs = np.arange(len(conditions))
        for policy, style in zip(POLICIES, ("o-", "s--", "^:", "v:"), strict=True):
            means = []
            for cond, _ in conditions:
                evals = [load(robust / cond / f"seed{k}" / "eval.json") for k in SEEDS]
                vals = per_seed(evals, policy, "return")
                means.append(np.mean(vals) if vals else np.nan)
            label = "learned (trained static)" if policy == "learned" else policy
            ax.plot(xs, means, style, label=label)
        for i, (cond, name) in enumerate(conditions):
            evals = [load(robust / cond / f"seed{k}" / "eval.json") for k in SEEDS]
            tr = trained if cond == trained_at else []
            tr_ret = per_seed(tr, "learned", "return")
            if tr_ret:
                ax.errorbar(
                    [i],
                    [np.mean(tr_ret)],
                    yerr=[[np.mean(tr_ret) - min(tr_ret)], [max(tr_ret) - np.mean(tr_ret)]],
                    fmt="*",
                    ms=14,
                    color="crimson",
                    label=f"learned, trained in it ({len(tr_ret)} seeds)",
                )
            success = " / ".join(
                cell([100 * v for v in per_seed(e, p, "success_rate")], ".0f")
                for e, p in ((evals, "learned"), (tr, "learned"), (evals, "sweep"))
            )
            lost = (
                f"{cell(per_seed(evals, 'learned', 'crashes_per_episode'), '.2f')} / "
                f"{cell(per_seed(evals, 'learned', 'failures_per_episode'), '.2f')}"
            )
            print(
                f"| {name} | {cell(per_seed(evals, 'learned', 'return'))} | {cell(tr_ret)} | "
                f"{cell(per_seed(evals, 'sweep', 'return'))} | "
                f"{cell(per_seed(evals, 'wall_avoiding', 'return'))} | "
                f"{cell(per_seed(evals, 'random', 'return'))} | {success} % | {lost} |"
            )
        ax.set_xticks(xs, [name for _, name in conditions], rotation=20, fontsize=8)
        ax.set_title(title)
        ax.set_ylabel("team return (mean of 3 seeds, 500 ep. each)")
        ax.axhline(0, color="grey", lw=0.5)
        ax.grid(alpha=0.3)
    handles, labels = axes[2].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=5, fontsize=8, bbox_to_anchor=(0.5, -0.1))
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "returns_by_strength.png", dpi=72, bbox_inches="tight")
    print(f"\nwrote {out / 'returns_by_strength.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]), Path(__file__).resolve().parent)
