"""``dronesearch demo``: the README's main job, end to end in a few minutes.

1. trains the packaged ``fast.yaml`` (the built-in config ``fast``: independent A2C per drone,
   64 worlds) for 4.5 M world-steps,
   3/4 of the config's 6 M, or ``--steps``: the whole demo took 3 min 56 s on 2 cores
   (``time make demo``, nothing else running), and the config's learning-rate and
   entropy schedules run over that shorter budget (sampled, 2637.1 against the lawnmower's
   2665.0). Another ``--config`` trains for its own budget unless ``--steps`` is given;
2. evaluates the trained team against the random, wall-avoiding and lawnmower baselines on the
   same paired episodes and prints the table (beside the paper's figures). The learned team
   samples its actions here, as it was trained to act;
3. plots the training curve (as the paper's Fig. 5) and renders one episode of the learned
   team as a GIF (``--no-gif``: not).

``--steps``, ``--episodes`` and ``--no-gif`` make it a smoke test of an install: the
packaging test runs ``dronesearch demo --steps 1 --episodes 2 --no-gif`` (one training
iteration) from an empty folder.

Each step is the corresponding CLI command (``train``, ``eval``, ``plot``, ``render``), so
the demo does nothing a user could not do by hand; it prints the commands it runs.
"""

from __future__ import annotations

import argparse
import shlex
from pathlib import Path

from dronesearch.cli import eval as eval_cli
from dronesearch.cli import plot, render, train
from dronesearch.cli.args import bounded_int, seed_int
from dronesearch.experiment import rundir
from dronesearch.experiment.builtin import CONFIGS_DIR, resolve_config
from dronesearch.experiment.errors import UserError

FAST_CONFIG = CONFIGS_DIR / "fast.yaml"
"""The demo's config: the packaged ``fast.yaml`` (``dronesearch configs --path fast``)."""
DEMO_STEPS = 4_500_000
"""The demo's training budget for ``fast.yaml``: 3/4 of the config's, for a demo of minutes."""


def build_parser(prog: str) -> argparse.ArgumentParser:
    """Arguments of the demo."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    parser.add_argument(
        "--config",
        default="fast",
        help="config file or built-in name (default: fast, the packaged fast.yaml; "
        "dronesearch configs lists the names)",
    )
    parser.add_argument("--out", type=Path, default=Path("runs/demo"), help="%(default)s")
    parser.add_argument(
        "--steps",
        type=bounded_int(1, 10**10),
        default=None,
        help=f"training budget in world-steps (default: {DEMO_STEPS} for the packaged "
        "fast.yaml, else the config's own budget; training stops after the first iteration "
        "that reaches it, so --steps 1 trains one)",
    )
    parser.add_argument(
        "--episodes",
        type=bounded_int(1, 100_000),
        default=200,
        help="evaluation episodes per policy",
    )
    parser.add_argument("--seed", type=seed_int, default=0, help="run seed")
    parser.add_argument("--no-gif", action="store_true", help="do not render the episode GIF")
    parser.add_argument(
        "--no-progress", action="store_true", help="no progress bar (nor progress lines)"
    )
    return parser


def main(argv: list[str], prog: str = "dronesearch demo") -> int:
    """Train briefly, evaluate against the baselines, plot and render."""
    args = build_parser(prog).parse_args(argv)
    config = resolve_config(args.config)  # a bad name is reported before anything is made
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    before = set(out.iterdir())
    train_args = [
        str(config),
        "--seed",
        str(args.seed),
        "--out",
        str(out),
        "--set",
        "train.time_budget_s=null",
        "--set",
        "train.final_eval_episodes=0",
    ]
    steps = args.steps
    if steps is None and config.resolve() == FAST_CONFIG.resolve():
        steps = DEMO_STEPS
    if steps is not None:
        train_args += ["--set", f"train.total_steps={steps}"]
    if args.no_progress:
        train_args.append("--no-progress")
    _run("train", train_args)
    produced = [p for p in set(out.iterdir()) - before if rundir.is_run_dir(p)]
    if len(produced) != 1:
        raise UserError(f"expected one new run folder under {out}, found {len(produced)}")
    run_dir = produced[0]
    _run("eval", [str(run_dir), "--episodes", str(args.episodes), "--stochastic", "--quiet"])
    _run("plot", [str(run_dir), "--out", str(out / "training.png"), "--window", "50"])
    if not args.no_gif:
        _run(
            "render",
            [str(run_dir), "--out", str(out / "episode.gif"), "--coverage", "--stochastic"],
        )
    gif = "" if args.no_gif else "episode.gif (learned team), "
    print(
        f"\ndemo outputs in {out}/: training.png (curve), {gif}"
        f"{run_dir.name}/{rundir.EVAL}/ (eval.json, episodes.csv, returns.png, coverage.png); "
        f"curves: tensorboard --logdir {run_dir / rundir.TB}"
    )
    return 0


STEPS = {"train": train.main, "eval": eval_cli.main, "plot": plot.main, "render": render.main}
"""The commands the demo runs, by name."""


def _run(command: str, argv: list[str]) -> None:
    """Run one subcommand as the CLI does; stop the demo if it fails."""
    print(f"\n$ dronesearch {command} {shlex.join(argv)}", flush=True)
    status = STEPS[command](argv, f"dronesearch {command}")
    if status != 0:
        raise SystemExit(status)
