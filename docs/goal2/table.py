r"""The issue-9 goal-2 table: each grid point's learned team against the scripted sweep.

Reads the ``summary.json`` of finished sweeps (``dronesearch sweep``), or the summary CSVs
committed from them, and prints one Markdown row per grid point: the greedy return per seed,
their mean and std, the share of episodes finding every target, crashes, the sweep's return
on the same episodes, learned / sweep, and the training times. Several sources of one grid
are merged (a seed found twice counts once). A grid point can be taken from another sweep
that trained the same config and seeds (the 3 x 3 point is fast.yaml itself) with --extra
VALUE=SWEEP_DIR: its trials join those of VALUE (a sweep that has KEY in its grid gives its
VALUE trials only). --where KEY=VALUE keeps only the trials with that grid value, of every
source (repeatable; a source without KEY passes): a sweep shaped as a cross of two keys
gives one table per key. Failed trials are left out; the seeds column says how many each
row has. The learned teams' returns are greedy, or sampled for the summaries that
docs/goal2/sampled.py writes (the header says which; a mix is refused).

    python docs/goal2/table.py runs/sweeps/fig8_targets world.n_targets \
        --extra 3=runs/sweeps/issue9_entropy_decay --seeds 0 1 2
    python docs/goal2/table.py runs/sweeps/issue9_fence50_goal2 world.n_drones \
        --where world.n_targets=3
"""

from __future__ import annotations

import argparse
import csv
import json
import statistics
from pathlib import Path
from typing import Any

SAMPLED_COLUMN = "eval.learned.sampled"
"""1 in the rows of docs/goal2/sampled.py's summaries: the learned team sampled its actions."""


def trials(source: Path) -> list[dict[str, Any]]:
    """The finished (status ok) trials of a sweep folder's summary.json, or of a summary CSV."""
    if source.suffix == ".csv":
        with source.open(newline="") as f:
            rows = [{k: _number(v) for k, v in r.items()} for r in csv.DictReader(f)]
    else:
        rows = json.loads((source / "summary.json").read_text())["trials"]
    return [t for t in rows if t["status"] == "ok"]


def _number(text: str) -> Any:
    """A CSV cell as the number it spells, else the text."""
    try:
        return json.loads(text)
    except ValueError:
        return text


def row(value: Any, rows: list[dict[str, Any]]) -> str:
    """One Markdown row for the trials ``rows`` of one grid point."""
    learned = [t["eval.learned.team_return.mean"] for t in rows]
    sweep = statistics.mean(t["eval.sweep.team_return.mean"] for t in rows)
    found = statistics.mean(t["eval.learned.success_rate"] for t in rows)
    crashes = statistics.mean(t["eval.learned.crashes_per_episode"] for t in rows)
    times = [t["train_wall_time_s"] for t in rows]
    mean = statistics.mean(learned)
    std = statistics.stdev(learned) if len(learned) > 1 else 0.0
    seeds = ", ".join(f"{v:.1f}" for v in learned)
    return (
        f"| {value} | {len(rows)} | {seeds} | **{mean:.1f} +- {std:.1f}** | {found:.1%} | "
        f"{crashes:.3f} | {sweep:.1f} | {mean / sweep:.1%} | {min(times):.0f}-{max(times):.0f} s |"
    )


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    parser.add_argument(
        "sweeps", type=Path, nargs="+", help="sweep folders or summary CSVs of the same grid"
    )
    parser.add_argument("key", help="the grid key, e.g. world.n_targets")
    parser.add_argument("--extra", action="append", default=[], help="VALUE=SWEEP_DIR")
    parser.add_argument("--where", action="append", default=[], help="KEY=VALUE")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    args = parser.parse_args()
    args.seeds = set(args.seeds)
    where = [(k, json.loads(v)) for k, v in (w.split("=", 1) for w in args.where)]
    points: dict[Any, list[dict[str, Any]]] = {}
    for sweep in args.sweeps:
        for t in trials(sweep):
            if not all(t.get(k, v) == v for k, v in where):
                continue
            rows = points.setdefault(t[args.key], [])
            if t["seed"] in args.seeds and t["seed"] not in {r["seed"] for r in rows}:
                rows.append(t)
    for extra in args.extra:
        text, folder = extra.split("=", 1)
        value = json.loads(text)  # "3" -> 3, "0.5" -> 0.5
        rows = points.setdefault(value, [])
        keep = [*where, (args.key, value)]  # a sweep with the key gives its VALUE trials only
        have = {t["seed"] for t in rows}
        rows += [
            t
            for t in trials(Path(folder))
            if t["seed"] in args.seeds - have and all(t.get(k, v) == v for k, v in keep)
        ]
    modes = {bool(t.get(SAMPLED_COLUMN)) for rows in points.values() for t in rows}
    if len(modes) > 1:
        raise SystemExit("the sources mix greedy and sampled evaluations (docs/goal2/sampled.py)")
    mode = "sampled" if modes == {True} else "greedy"
    print(
        f"| {args.key.split('.')[-1]} | seeds | {mode} per seed | mean +- std | all found | "
        "crashes / ep. | sweep | learned / sweep | training time |"
    )
    print("| ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for value in sorted(points):
        print(row(value, sorted(points[value], key=lambda t: t["seed"])))


if __name__ == "__main__":
    main()
