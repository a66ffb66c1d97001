r"""Crashes and team return per training episode, per million world-steps, of training runs.

Reads each run folder's ``metrics.jsonl`` (one line per finished training episode) and
prints, for every million world-steps, the mean crashes and the mean team return of the
episodes that ended there; "late" is the last million of the run. The crash-locked trials
of docs/REPRODUCTION.md ("The crash-locked drone") keep crashing about once per episode to
the end; the others stop within the first million or two.

    python docs/goal2/crash_lock/training_crashes.py runs/sweeps/issue9_train_fence/trials/*/run
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path


def main() -> None:
    """Print one line per run."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    parser.add_argument("runs", type=Path, nargs="+", help="run folders")
    args = parser.parse_args()
    for run in args.runs:
        rows = [json.loads(line) for line in (run / "metrics.jsonl").open()]
        bins: dict[int, list[tuple[int, float]]] = defaultdict(list)
        for r in rows:
            bins[r["world_steps"] // 1_000_000].append((r["crashes"], r["team_return"]))
        end = max(r["world_steps"] for r in rows)
        late = [r["crashes"] for r in rows if r["world_steps"] > end - 1_000_000]
        cells = [
            f"{m}M: {sum(c for c, _ in v) / len(v):.2f} / {sum(t for _, t in v) / len(v):.0f}"
            for m, v in sorted(bins.items())
        ]
        print(f"{run}\n  crashes / return per episode: {'  '.join(cells)}")
        print(f"  late crashes per episode: {sum(late) / len(late):.3f}")


if __name__ == "__main__":
    main()
