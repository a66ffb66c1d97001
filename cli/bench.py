"""``dronesearch bench``: throughput benchmarks, printed as a table or as JSON.

``--suite world`` times the batched simulator core (``bench.world_suite``), ``--suite train``
the independent learners against stock SB3 (``bench.train_suite``).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from typing import Any

from dronesearch.bench import train_suite, world_suite
from dronesearch.bench.harness import DEFAULT_WORLDS, BenchOptions, format_table, machine
from dronesearch.cli.args import bounded_float, bounded_int, seed_int
from dronesearch.experiment.errors import UserError

SUITES: dict[str, Callable[[BenchOptions], list[dict[str, Any]]]] = {
    "world": world_suite.run,
    "train": train_suite.run,
}
"""Suite name -> the function that runs it."""
MAX_BENCH_WORLDS = 65_536
"""Beyond this the batched core's arrays outgrow a small machine's memory."""


def main(argv: list[str] | None = None, prog: str = "dronesearch bench") -> int:
    """Run one benchmark suite and print its figures."""
    parser = argparse.ArgumentParser(prog=prog, description=(__doc__ or "").split("\n\n")[0])
    parser.add_argument("--suite", choices=sorted(SUITES), default="world", help="what to time")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument(
        "--seconds",
        type=bounded_float(0.001, 3600.0),
        default=BenchOptions.seconds,
        help="per timing",
    )
    parser.add_argument(
        "--repeat", type=bounded_int(1, 1000), default=BenchOptions.repeat, help="best of N"
    )
    parser.add_argument(
        "--worlds",
        default=",".join(map(str, DEFAULT_WORLDS)),
        help="comma-separated numbers of parallel worlds (default: %(default)s)",
    )
    parser.add_argument("--seed", type=seed_int, default=0)
    parser.add_argument(
        "--threads",
        default="1",
        help="--suite train: comma-separated torch thread counts, each timed in turn "
        "(train.torch_threads; default: %(default)s)",
    )
    parser.add_argument(
        "--quick", action="store_true", help="one short timing per figure at B = 1, 4 (smoke test)"
    )
    args = parser.parse_args(argv)
    try:
        worlds = tuple(int(b) for b in args.worlds.split(","))
    except ValueError:
        raise UserError(f"--worlds must be comma-separated integers, got {args.worlds!r}") from None
    if not all(1 <= b <= MAX_BENCH_WORLDS for b in worlds):
        raise UserError(f"every --worlds entry must be in [1, {MAX_BENCH_WORLDS}]")
    if args.seconds <= 0 or args.repeat < 1 or min(worlds) < 1:
        raise UserError("--seconds must be > 0, --repeat >= 1 and every --worlds entry >= 1")
    threads = _threads(args.threads)
    opts = BenchOptions(
        seconds=args.seconds, repeat=args.repeat, worlds=worlds, seed=args.seed, threads=threads
    )
    if args.quick:
        opts = BenchOptions(seconds=0.02, repeat=1, worlds=(1, 4), seed=args.seed, threads=threads)
    rows = SUITES[args.suite](opts)
    info = machine()
    if args.json:
        json.dump({"suite": args.suite, "machine": info, "results": rows}, sys.stdout, indent=2)
        print()
    else:
        print(format_table(rows))
        print(
            f"\nbest of {opts.repeat} timings of >= {opts.seconds} s; {info['cpus']} CPUs, "
            f"load average {info['load_avg_1_5_15']} (other processes lower the figures)"
        )
    return 0


def _threads(text: str) -> tuple[int, ...]:
    """``--threads``: comma-separated thread counts, each in [1, 256] (train.torch_threads)."""
    try:
        threads = tuple(int(t) for t in text.split(","))
    except ValueError:
        raise UserError(f"--threads must be comma-separated integers, got {text!r}") from None
    if not all(1 <= t <= 256 for t in threads):
        raise UserError(f"every --threads entry must be in [1, 256], got {text!r}")
    return threads
