"""``dronesearch eval``: the learned team of a run against the baselines, on paired episodes.

Thin: argument parsing and printing; the work is ``eval.evaluate``, the table ``eval.report``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from dronesearch.cli.args import bounded_int, output_folder, positive_int, seed_int
from dronesearch.eval.evaluate import evaluate_config, evaluate_run
from dronesearch.eval.policies import POLICIES
from dronesearch.eval.report import format_table
from dronesearch.experiment.builtin import resolve_config
from dronesearch.experiment.config import add_set_argument, load_config
from dronesearch.experiment.errors import UserError
from dronesearch.experiment.sections import DEFAULT_POLICIES

DESCRIPTION = """\
Evaluate a run's learned team (RUN_DIR, reading RUN/config.yaml and RUN/models) or, with
--config, the baselines of a config alone. Every policy plays the same episodes (same target
layouts and noise), so the comparison is paired. Writes eval.json, episodes.csv, returns.png
(as the paper's Fig. 6) and coverage.png into RUN/eval/ (or --out).
"""


def build_parser(prog: str) -> argparse.ArgumentParser:
    """The argument parser of ``dronesearch eval``."""
    p = argparse.ArgumentParser(prog=prog, description=DESCRIPTION)
    p.add_argument("run_dir", nargs="?", type=Path, help="a run folder (from dronesearch train)")
    p.add_argument(
        "--config",
        type=Path,
        help="evaluate the baselines of this YAML config (or built-in name: dronesearch configs)",
    )
    add_set_argument(
        p,
        "; with a run, only the dynamics beyond the paper (world.targets_motion, world.wind, "
        "world.failures), the target prior (world.targets_prior) and their per-episode draws "
        "(world.episode_draws): a team trained in one world, evaluated in another; and --out",
    )
    p.add_argument(
        "--policies",
        nargs="+",
        metavar="NAME",
        help=(
            f"policies among {', '.join(POLICIES)} (default: the config's eval.policies, "
            f"{', '.join(DEFAULT_POLICIES)}; learned only with a run)"
        ),
    )
    p.add_argument(
        "--episodes",
        type=positive_int,
        help="episodes per policy (default: the config's eval.episodes, 500 as the paper)",
    )
    p.add_argument("--seed", type=seed_int, help="seed of the episodes (default: eval.seed)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument(
        "--deterministic",
        dest="deterministic",
        action="store_true",
        default=None,
        help=(
            "learned policies take their most probable action (the default, eval.deterministic): "
            "policies trained on scaled rewards act best greedily, and greedy runs are "
            "comparable across seeds and runs. The baselines are random or scripted by nature "
            "either way."
        ),
    )
    mode.add_argument(
        "--stochastic",
        dest="deterministic",
        action="store_false",
        help="learned policies sample their actions (seeded, so still reproducible)",
    )
    p.add_argument(
        "--n-worlds", type=bounded_int(1, 10_000), help="episodes played at once (eval.n_worlds)"
    )
    p.add_argument(
        "--out", type=output_folder, help="output folder (default: RUN/eval; none with --config)"
    )
    p.add_argument("--quiet", action="store_true", help="print only the table")
    return p


def main(argv: list[str], prog: str = "dronesearch eval") -> int:
    """Run ``dronesearch eval``; returns the exit status."""
    args = build_parser(prog).parse_args(argv)
    if (args.run_dir is None) == (args.config is None):
        raise UserError("give a run folder (dronesearch eval RUN_DIR) or --config CONFIG, not both")
    progress = not args.quiet
    if args.run_dir is not None:
        summary = evaluate_run(
            args.run_dir,
            args.policies,
            args.episodes,
            args.seed,
            args.deterministic,
            out_dir=args.out,
            n_worlds=args.n_worlds,
            progress=progress,
            world_overrides=args.overrides,
        )
    else:
        cfg = load_config(resolve_config(args.config), args.overrides)
        summary = evaluate_config(
            cfg,
            args.policies,
            args.episodes,
            args.seed,
            args.deterministic,
            args.out,
            n_worlds=args.n_worlds,
            progress=progress,
        )
    print(format_table(summary))
    if "out_dir" in summary:
        print(f"wrote eval.json, episodes.csv, returns.png, coverage.png in {summary['out_dir']}")
    return 0
