"""``dronesearch bench``: throughput benchmarks, printed as a table or as JSON.

Suites are looked up in ``SUITES`` by name and imported only when run, so a suite can live in
the layer it measures (``train.bench:run`` for the trainer). A suite is a function
``run(options: BenchOptions) -> list[dict]``: one dict per measurement, with any keys; the
table prints the union of the keys as columns.

The ``world`` suite measures the batched core (``envs.core``): drone-steps per second for
B = 1, 64, 1024, 4096 worlds of the paper's team (3 drones, 3 targets), with the ``paper``
features and with ``paper,time,coverage``, on pre-drawn random actions; and joint steps per
second of the PettingZoo env (one world). Each figure is the best of ``--repeat`` timings of
at least ``--seconds`` each; other processes on the machine lower it (the load average is
printed with the results).
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import platform
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from dronesearch.errors import UserError

SUITES: dict[str, str] = {
    "world": "dronesearch.bench:run_world",
    "train": "train.bench:run",
}
"""Suite name -> ``module:function``, imported only when the suite runs."""

DEFAULT_WORLDS = (1, 64, 1024, 4096)
FEATURE_SETS = (("paper",), ("paper", "time", "coverage"))


@dataclass(frozen=True)
class BenchOptions:
    """What every suite gets from the command line."""

    seconds: float = 0.25
    """Minimum duration of one timing, seconds."""
    repeat: int = 5
    """Timings per figure; the best is reported (short timings, many of them: the best one
    is the least disturbed by other processes)."""
    worlds: tuple[int, ...] = DEFAULT_WORLDS
    """Numbers of parallel worlds B to measure."""
    seed: int = 0
    """Seed of the worlds and of the pre-drawn actions."""


def best_rate(
    step: Callable[[int], object], units_per_call: float, opts: BenchOptions
) -> tuple[float, float]:
    """Best of ``opts.repeat`` rates (units per second) of calling ``step(i)`` for i = 0, 1, ...

    Each timing calls ``step`` in chunks until at least ``opts.seconds`` have passed. Returns
    the best rate per wall-clock second and per second of this process's CPU time (the
    second is less disturbed by other processes on a busy machine).
    """
    best_wall = best_cpu = 0.0
    i = 0
    for _ in range(opts.repeat):
        calls, start, cpu_start = 0, time.perf_counter(), time.process_time()
        elapsed = 0.0
        chunk = 1
        while elapsed < opts.seconds:
            for _ in range(chunk):
                step(i)
                i += 1
            calls += chunk
            chunk = min(chunk * 2, 256)
            elapsed = time.perf_counter() - start
        cpu = max(time.process_time() - cpu_start, 1e-9)
        best_wall = max(best_wall, calls * units_per_call / elapsed)
        best_cpu = max(best_cpu, calls * units_per_call / cpu)
    return best_wall, best_cpu


def bench_core(features: tuple[str, ...], n_worlds: int, opts: BenchOptions) -> dict[str, Any]:
    """Drone-steps per second of ``BatchedSearchWorld`` with random actions (auto-reset on)."""
    from envs.config import WorldConfig
    from envs.core import N_ACTIONS, BatchedSearchWorld

    cfg = WorldConfig(n_drones=3, n_targets=3, observation={"features": list(features)})
    world = BatchedSearchWorld(cfg, n_worlds, seed=opts.seed)
    n_draws = 64  # actions are drawn before timing and cycled
    rng = np.random.default_rng(opts.seed)
    actions = rng.integers(0, N_ACTIONS, size=(n_draws, n_worlds, cfg.n_drones))
    for i in range(8):  # warm-up
        world.step(actions[i])
    n = cfg.n_drones
    rate, cpu_rate = best_rate(lambda i: world.step(actions[i % n_draws]), n_worlds * n, opts)
    return {
        "bench": "core",
        "features": ",".join(features),
        "worlds": n_worlds,
        "drone_steps_per_s": round(rate),
        "world_steps_per_s": round(rate / n),
        "drone_steps_per_cpu_s": round(cpu_rate),
    }


def bench_pettingzoo(opts: BenchOptions) -> dict[str, Any]:
    """Joint steps per second of the PettingZoo ``ParallelEnv`` (random actions, one world)."""
    row: dict[str, Any] = {"bench": "pettingzoo", "features": "paper", "worlds": 1}
    try:
        from envs.pettingzoo_env import parallel_env
    except ImportError as exc:
        row["note"] = f"skipped: envs.pettingzoo_env not importable ({exc})"
        return row
    env = parallel_env()
    env.reset(seed=opts.seed)
    rng = np.random.default_rng(opts.seed)
    draws = rng.integers(0, 6, size=(1024, len(env.possible_agents))).tolist()

    def step(i: int) -> None:
        if not env.agents:
            env.reset()
        acts = draws[i % len(draws)]
        env.step({a: acts[k] for k, a in enumerate(env.agents)})

    rate, cpu_rate = best_rate(step, 1.0, opts)
    n = len(env.possible_agents)
    row["drone_steps_per_s"] = round(rate * n)
    row["env_steps_per_s"] = round(rate)
    row["drone_steps_per_cpu_s"] = round(cpu_rate * n)
    return row


def run_world(opts: BenchOptions) -> list[dict[str, Any]]:
    """The ``world`` suite: the batched core for every B and feature set, then PettingZoo."""
    rows = [bench_core(f, b, opts) for f in FEATURE_SETS for b in opts.worlds]
    rows.append(bench_pettingzoo(opts))
    return rows


def machine() -> dict[str, Any]:
    """What the figures depend on: CPUs, load, versions."""
    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    return {
        "cpus": os.cpu_count(),
        "cpu": platform.processor() or platform.machine(),
        "load_avg_1_5_15": [round(x, 2) for x in load],
        "python": platform.python_version(),
        "numpy": np.__version__,
    }


def load_suite(name: str) -> Callable[[BenchOptions], list[dict[str, Any]]]:
    """Import the function of a suite named in ``SUITES``."""
    module_name, func = SUITES[name].split(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise UserError(f"benchmark suite {name!r} is not available: {exc}") from None
    fn: Callable[[BenchOptions], list[dict[str, Any]]] = getattr(module, func)
    return fn


def format_table(rows: list[dict[str, Any]]) -> str:
    """Rows as an aligned text table; numbers get thousands separators."""
    cols: list[str] = []
    for row in rows:
        cols += [k for k in row if k not in cols]

    def cell(v: Any) -> str:
        if isinstance(v, bool) or v is None:
            return "" if v is None else str(v)
        if isinstance(v, int):
            return f"{v:,}"
        if isinstance(v, float):
            return f"{v:,.3g}" if abs(v) < 1000 else f"{v:,.0f}"
        return str(v)

    cells = [[cell(row.get(c)) for c in cols] for row in rows]
    widths = [max(len(c), *(len(r[i]) for r in cells)) for i, c in enumerate(cols)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(cols, widths, strict=True))]
    lines += ["  ".join(v.rjust(w) for v, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join(lines)


def main(argv: list[str] | None = None, prog: str = "dronesearch bench") -> int:
    """Run one benchmark suite and print its figures."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    parser.add_argument("--suite", choices=sorted(SUITES), default="world", help="what to time")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--seconds", type=float, default=BenchOptions.seconds, help="per timing")
    parser.add_argument("--repeat", type=int, default=BenchOptions.repeat, help="best of N")
    parser.add_argument(
        "--worlds",
        default=",".join(map(str, DEFAULT_WORLDS)),
        help="comma-separated numbers of parallel worlds (default: %(default)s)",
    )
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--quick", action="store_true", help="one short timing per figure at B = 1, 4 (smoke test)"
    )
    args = parser.parse_args(argv)
    try:
        worlds = tuple(int(b) for b in args.worlds.split(","))
    except ValueError:
        raise UserError(f"--worlds must be comma-separated integers, got {args.worlds!r}") from None
    if args.seconds <= 0 or args.repeat < 1 or min(worlds) < 1:
        raise UserError("--seconds must be > 0, --repeat >= 1 and every --worlds entry >= 1")
    opts = BenchOptions(seconds=args.seconds, repeat=args.repeat, worlds=worlds, seed=args.seed)
    if args.quick:
        opts = BenchOptions(seconds=0.02, repeat=1, worlds=(1, 4), seed=args.seed)
    rows = load_suite(args.suite)(opts)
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
