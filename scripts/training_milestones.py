"""Time to quality: each trial's training return at every million world-steps.

For every trial of a sweep folder, the mean team return (and the share of episodes that found
every target) over the last 500 training episodes that ended by 1 M, 2 M, ... world-steps,
read from the trial's ``run/metrics.jsonl`` (the last mark counts when the run's last
episode ended within 1% of it).

    python scripts/training_milestones.py runs/sweeps/fig5_training
    python scripts/training_milestones.py runs/sweeps/fig5_training --window 500 --step 1000000
"""

from __future__ import annotations

import argparse
from pathlib import Path

from dronesearch.experiment.records import read_jsonl


def milestones(metrics: Path, step: int, window: int) -> list[str]:
    """``"<M>M: <mean return> / <share found all>"`` at every ``step`` world-steps reached."""
    rows = read_jsonl(metrics)
    if not rows:
        return []
    out = []
    mark = step
    end = rows[-1]["world_steps"] + step // 100  # a run's last episode ends just short of it
    while mark <= end:
        last = [r for r in rows if r["world_steps"] <= mark][-window:]
        mean = sum(r["team_return"] for r in last) / len(last)
        found = sum(bool(r["success"]) for r in last) / len(last)
        out.append(f"{mark / 1e6:g}M: {mean:.0f} / {found:.0%}")
        mark += step
    return out


def main() -> None:
    """Print one line per trial of the sweep folder."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_dir", type=Path)
    parser.add_argument("--step", type=int, default=1_000_000, help="world-steps between marks")
    parser.add_argument("--window", type=int, default=500, help="training episodes averaged")
    args = parser.parse_args()
    for trial in sorted((args.sweep_dir / "trials").iterdir()):
        metrics = trial / "run" / "metrics.jsonl"
        if metrics.exists():
            marks = milestones(metrics, args.step, args.window)
            print(f"{trial.name:<40} " + "  ".join(marks))


if __name__ == "__main__":
    main()
