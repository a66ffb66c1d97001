"""The tables and figure of docs/results/uncertain-worlds.md from the evaluation files.

Reads the robustness evaluations (``ROBUST/<condition>/seed<k>/eval.json``: teams of
configs/variants/paper_time_features.yaml trained in the static paper world, evaluated with
``dronesearch eval RUN --set ...``), the teams trained in a dynamic world (the
configs/sweeps/uncertain_worlds/ sweeps: ``SWEEPS/<sweep name>/trials/seed=<k>/run/eval/
eval.json``) and those teams evaluated at every strength of their option
(``SWEEPS/uncertain_cross/<option>/<condition>/seed<k>/eval.json``), prints the Markdown
tables and draws ``returns_by_strength.png`` into --out.

    python scripts/uncertain_worlds_summary.py runs/sweeps/uncertain_robust runs/sweeps
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from PIL import Image

from dronesearch.eval.stats import compare

OPTIONS = {
    "failure": (
        "Drone failures",
        [
            ("static", "none"),
            ("fail_d0_s50", "drone 0 at step 50"),
            ("fail_d01_s50", "drones 0, 1 at step 50"),
            ("fail_p0.001", "p = 0.001 / step"),
        ],
        "fail_d0_s50",
        "drone_failure",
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
        "moving_targets",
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
        "wind",
    ),
}
POLICIES = ("learned", "lawnmower", "wall_avoiding", "random")
OLD_NAMES = {"lawnmower": "sweep"}
"""The lawnmower baseline's name in evaluation files written before it was renamed."""
OUT = Path(__file__).resolve().parent.parent / "docs" / "results" / "uncertain-worlds"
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
        policies = e["policies"]
        s = policies[policy] if policy in policies else policies[OLD_NAMES[policy]]
        out.append(s["team_return"]["mean"] if key == "return" else s[key])
    return out


def returns(folder: Path, policy: str) -> np.ndarray | None:
    """Per-episode team returns of one policy from an evaluation's episodes.csv."""
    path = folder / "episodes.csv"
    if not path.is_file():
        return None
    with path.open() as f:
        names = {policy, OLD_NAMES.get(policy, policy)}
        rows = [r for r in csv.DictReader(f) if r["policy"] in names]
    return np.array([float(r["team_return"]) for r in rows])


def verdicts(pairs: list[tuple[np.ndarray | None, np.ndarray | None]]) -> str:
    """Per seed, learned minus lawnmower on the same 500 episodes, with a verdict.

    ``+`` / ``-``: learned better / worse by the paired bootstrap CI and the Wilcoxon test
    together (``eval.stats.compare``); ``=`` otherwise.
    """
    out = []
    for a, b in pairs:
        if a is None or b is None:
            continue
        c = compare(a, b, seed=12345)
        sign = "+" if c["a_better"] else "-" if c["b_better"] else "="
        out.append(f"{c['mean_diff']:+.0f}{sign}")
    return " ".join(out) or "-"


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
    for ax, (option, (title, conditions, trained_at, sweep)) in zip(
        axes, OPTIONS.items(), strict=True
    ):
        trained = [
            load(sweeps / sweep / "trials" / f"seed={k}" / "run" / "eval" / "eval.json")
            for k in SEEDS
        ]
        print(f"\n### {title}\n")
        print(
            f"| world | learned, trained static | learned, trained at {trained_at} | lawnmower | "
            "wall_avoiding | random | success: static-trained / dynamic-trained / lawnmower | "
            "crashes / failures per ep. (static-trained) | learned - lawnmower per seed: "
            "static-trained; dynamic-trained |"
        )
        print("|---|---:|---:|---:|---:|---:|---:|---:|---|")
        xs = np.arange(len(conditions))
        for policy, style in zip(POLICIES, ("o-", "s--", "^:", "v:"), strict=True):
            means = []
            for cond, _ in conditions:
                evals = [load(robust / cond / f"seed{k}" / "eval.json") for k in SEEDS]
                vals = per_seed(evals, policy, "return")
                means.append(np.mean(vals) if vals else np.nan)
            label = "learned (trained static)" if policy == "learned" else policy
            ax.plot(xs, means, style, label=label)
        cross_means = []
        for i, (cond, name) in enumerate(conditions):
            evals = [load(robust / cond / f"seed{k}" / "eval.json") for k in SEEDS]
            cross = sweeps / "uncertain_cross" / option / cond
            tr = [load(cross / f"seed{k}" / "eval.json") for k in SEEDS]
            if cond == trained_at and not any(tr):
                tr = trained  # the sweep's own evaluation: the same episodes
            tr_ret = per_seed(tr, "learned", "return")
            cross_means.append(np.mean(tr_ret) if tr_ret else np.nan)
            if cond == trained_at and tr_ret:
                ax.plot([i], [np.mean(tr_ret)], "*", ms=16, color="crimson", label="trained here")
            success = " / ".join(
                cell([100 * v for v in per_seed(e, p, "success_rate")], ".0f")
                for e, p in ((evals, "learned"), (tr, "learned"), (evals, "lawnmower"))
            )
            lost = (
                f"{cell(per_seed(evals, 'learned', 'crashes_per_episode'), '.2f')} / "
                f"{cell(per_seed(evals, 'learned', 'failures_per_episode'), '.2f')}"
            )
            folders = [robust / cond / f"seed{k}" for k in SEEDS]
            sweep_ret = [returns(f, "lawnmower") for f in folders]
            if cond == trained_at and not (cross / "seed0").is_dir():
                tr_dirs = [sweeps / sweep / "trials" / f"seed={k}" / "run" / "eval" for k in SEEDS]
            else:
                tr_dirs = [cross / f"seed{k}" for k in SEEDS]
            static_v = verdicts(
                [(returns(f, "learned"), b) for f, b in zip(folders, sweep_ret, strict=True)]
            )
            dyn_v = verdicts(
                [(returns(f, "learned"), b) for f, b in zip(tr_dirs, sweep_ret, strict=True)]
            )
            print(
                f"| {name} | {cell(per_seed(evals, 'learned', 'return'))} | {cell(tr_ret)} | "
                f"{cell(per_seed(evals, 'lawnmower', 'return'))} | "
                f"{cell(per_seed(evals, 'wall_avoiding', 'return'))} | "
                f"{cell(per_seed(evals, 'random', 'return'))} | {success} % | {lost} | "
                f"{static_v}; {dyn_v} |"
            )
        ax.plot(xs, cross_means, "D-", color="crimson", label="learned (trained dynamic)")
        ax.set_xticks(xs, [name for _, name in conditions], rotation=20, fontsize=8)
        ax.set_title(title)
        ax.set_ylabel("team return (mean of 3 seeds, 500 ep. each)")
        ax.axhline(0, color="grey", lw=0.5)
        ax.grid(alpha=0.3)
    handles, labels = axes[2].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=5, fontsize=8, bbox_to_anchor=(0.5, -0.1))
    out.mkdir(parents=True, exist_ok=True)
    path = out / "returns_by_strength.png"
    fig.savefig(path, dpi=72, bbox_inches="tight")
    # A 64-colour palette keeps the committed file at a few tens of kB.
    Image.open(path).convert("RGB").quantize(64).save(path, optimize=True)
    print(f"\nwrote {path}")


def cli() -> None:
    """Parse the command line and run ``main``."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("robust", type=Path, help="folder of the static teams' evaluations")
    parser.add_argument("sweeps", type=Path, help="folder of the uncertain_worlds sweeps")
    parser.add_argument("--out", type=Path, default=OUT, help="folder of the figure")
    args = parser.parse_args()
    main(args.robust, args.sweeps, args.out)


if __name__ == "__main__":
    cli()
