r"""A sweep's table: each grid point's learned team against the scripted lawnmower.

Reads the ``summary.json`` of finished sweeps (``dronesearch sweep``), or the summary CSVs
committed from them, and prints one Markdown row per grid point: the learned team's return
per seed, their mean and std, the share of episodes finding every target, crashes, the
lawnmower baseline's return on the same episodes, learned / lawnmower, and the training
times. Several sources of one grid are merged (a seed found twice counts once). A grid point
can be taken from another source that trained the same config and seeds with --extra
VALUE=SOURCE: its trials join those of VALUE (a source that has KEY in its grid gives its
VALUE trials only). --where KEY=VALUE keeps only the trials with that grid value, of every
source (repeatable; a source without KEY passes): a sweep shaped as a cross of two keys
gives one table per key. Failed trials are left out; the seeds column says how many each
row has. The learned teams' returns are greedy, or sampled for the summaries that
scripts/sampled_summary.py writes (the header says which; a mix is refused). --plot OUT.png
also draws the rows as the sweep's returns.png does (mean +/- std over the seeds).

    python scripts/sweep_table.py docs/results/fig7-team-size/four_to_six_drones.csv \
        world.n_drones --extra 2=docs/results/fig7-team-size/two_drones.csv \
        --extra 3=docs/results/fig5-training/summary.csv
    python scripts/sweep_table.py docs/results/fig8-targets/summary.csv world.n_targets \
        --where world.n_drones=3 --extra 3=docs/results/fig5-training/summary.csv
"""

from __future__ import annotations

import argparse
import csv
import json
import statistics
from pathlib import Path
from typing import Any

SAMPLED_COLUMN = "eval.learned.sampled"
"""1 in the rows of scripts/sampled_summary.py's summaries: the learned team sampled its actions."""
REFERENCES = ("lawnmower", "sweep")
"""The scripted baseline's policy name in a summary, new name first (older summaries: sweep)."""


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


def reference(trial: dict[str, Any]) -> float:
    """The scripted lawnmower's mean return on the trial's evaluation episodes."""
    for name in REFERENCES:
        value = trial.get(f"eval.{name}.team_return.mean")
        if value is not None and value != "":
            return float(value)
    raise SystemExit(f"trial {trial.get('trial_id')}: no lawnmower evaluation in its summary")


def _value(text: str) -> Any:
    """A command-line grid value: the number or list it spells as JSON, else the text."""
    try:
        return json.loads(text)
    except ValueError:
        return text


def row(value: Any, rows: list[dict[str, Any]]) -> str:
    """One Markdown row for the trials ``rows`` of one grid point."""
    learned = [t["eval.learned.team_return.mean"] for t in rows]
    lawnmower = statistics.mean(reference(t) for t in rows)
    found = statistics.mean(t["eval.learned.success_rate"] for t in rows)
    crashes = statistics.mean(t["eval.learned.crashes_per_episode"] for t in rows)
    times = [t["train_wall_time_s"] for t in rows]
    mean = statistics.mean(learned)
    std = statistics.stdev(learned) if len(learned) > 1 else 0.0
    seeds = ", ".join(f"{v:.1f}" for v in learned)
    return (
        f"| {value} | {len(rows)} | {seeds} | **{mean:.1f} +- {std:.1f}** | {found:.1%} | "
        f"{crashes:.3f} | {lawnmower:.1f} | {mean / lawnmower:.1%} | "
        f"{min(times):.0f}-{max(times):.0f} s |"
    )


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    parser.add_argument(
        "sweeps", type=Path, nargs="+", help="sweep folders or summary CSVs of the same grid"
    )
    parser.add_argument("key", help="the grid key, e.g. world.n_targets")
    parser.add_argument(
        "--extra", action="append", default=[], help="VALUE=SOURCE (a sweep folder or CSV)"
    )
    parser.add_argument("--where", action="append", default=[], help="KEY=VALUE")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--plot", type=Path, help="also draw the rows into this PNG")
    args = parser.parse_args()
    args.seeds = set(args.seeds)
    where = [(k, _value(v)) for k, v in (w.split("=", 1) for w in args.where)]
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
        value = _value(text)  # "3" -> 3, "0.5" -> 0.5, "shared" -> "shared"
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
        raise SystemExit(
            "the sources mix greedy and sampled evaluations (scripts/sampled_summary.py)"
        )
    mode = "sampled" if modes == {True} else "greedy"
    print(
        f"| {args.key.split('.')[-1]} | seeds | {mode} per seed | mean +- std | all found | "
        "crashes / ep. | lawnmower | learned / lawnmower | training time |"
    )
    print("| ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    # a grid of whole configs (`base: [...]`) keeps the sweep's order and shows each config's
    # file name without its folder; a grid of values is sorted by value
    values = list(points) if args.key == "base" else sorted(points)
    for value in values:
        label = Path(value).stem if args.key == "base" else value
        print(row(label, sorted(points[value], key=lambda t: t["seed"])))
    if args.plot:
        plot(points, args.key, mode, args.plot)


def plot(points: dict[Any, list[dict[str, Any]]], key: str, mode: str, path: Path) -> None:
    """The rows as the sweep's ``returns.png`` draws them: mean +/- std over each point's seeds."""
    from dronesearch.sweeps.report import group_rows, plot_returns

    rows = []
    for value, trials_ in points.items():
        for t in trials_:
            flat = {k: v for k, v in t.items() if not k.startswith("eval.")}
            flat[key] = value
            flat["eval.learned.team_return.mean"] = t["eval.learned.team_return.mean"]
            flat["eval.lawnmower.team_return.mean"] = reference(t)
            rows.append(flat)
    title = f"{key.split('.')[-1]}: learned ({mode}) against the lawnmower"
    plot_returns(group_rows(rows, [key]), [key], path, title=title)
    print(f"-> {path}")


if __name__ == "__main__":
    main()
