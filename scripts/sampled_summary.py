r"""A sweep's summary with its learned teams' *sampled* evaluation in place of the greedy one.

A sweep evaluates its learned teams greedily (``eval.deterministic``, the default). The same
trained team can play the same paired episodes sampling its actions:

    dronesearch eval TRIAL/run --policies learned --stochastic --out TRIAL/run/eval_sampled

This script writes the sweeps' summary CSV with every ``eval.learned.*`` column taken from
those evaluations; the other columns (the lawnmower baseline's return on the same episodes,
the training times) stay, and ``eval.learned.sampled`` is 1. ``scripts/sweep_table.py`` prints
the sampled table from it (its header says "sampled per seed"). A trial
without ``run/eval_sampled/eval.json`` is left out, and named on stderr.

    python scripts/sampled_summary.py runs/sweeps/fig8_targets --out fig8_sampled.csv
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path
from typing import Any

from sweep_table import SAMPLED_COLUMN  # scripts/sweep_table.py, beside this script

from dronesearch.sweeps.layout import RESULT_FILE, RUN_DIR, SUMMARY_JSON, TRIALS_DIR
from dronesearch.sweeps.report import summary_row

SAMPLED = Path(RUN_DIR) / "eval_sampled" / "eval.json"
"""Where a trial's sampled evaluation is, under its trial folder."""


def sampled_rows(sweep_dir: Path) -> list[dict[str, Any]]:
    """The summary rows of ``sweep_dir``'s finished trials that have a sampled evaluation."""
    summary = json.loads((sweep_dir / SUMMARY_JSON).read_text())
    keys: list[str] = summary["grid"]
    rows = []
    for trial in sorted((sweep_dir / TRIALS_DIR).iterdir()):
        result_file = trial / RESULT_FILE
        if not result_file.is_file():
            continue
        result = json.loads(result_file.read_text())
        if result.get("status") != "ok":
            continue
        sampled = trial / SAMPLED
        if not sampled.is_file():
            print(f"{trial.name}: no {SAMPLED}, left out", file=sys.stderr)
            continue
        evaluation = json.loads(sampled.read_text())
        if evaluation.get("deterministic", True):
            raise SystemExit(f"{sampled} is a greedy evaluation, not a sampled one")
        result["eval"] = {**result["eval"], "learned": evaluation["policies"]["learned"]}
        rows.append({**summary_row(result, keys), SAMPLED_COLUMN: 1})
    return rows


def main(argv: list[str] | None = None) -> None:
    """Write the sampled summary CSV of the sweeps on the command line."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweeps", nargs="+", type=Path, help="sweep folders")
    parser.add_argument("--out", type=Path, required=True, help="the summary CSV to write")
    args = parser.parse_args(argv)
    rows = [row for sweep_dir in args.sweeps for row in sampled_rows(sweep_dir)]
    columns: list[str] = []
    for row in rows:
        columns += [k for k in row if k not in columns]
    with args.out.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    print(f"{len(rows)} trials -> {args.out}")


if __name__ == "__main__":
    main()
