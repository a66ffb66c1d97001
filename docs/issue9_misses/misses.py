"""Where a trained team misses targets, or finds them late.

Plays its greedy policy and lists every target still unfound when an episode ends (at the
step limit, or with every drone crashed): its position, its distance to the nearest wall,
and which drones' own coverage memory marks its cell swept, and how much of its own memory
each drone had swept by the end of those episodes. Then it summarises the targets
found late (on step --late or after, counting steps from 1) the same way, and the steps to
find every target. The episodes are played in batches of --worlds, so --episodes is rounded
down to a multiple of it.

    python docs/issue9_misses/misses.py RUN_DIR [--episodes 500] [--worlds 100] [--seed 1000]

RUN_DIR is a `dronesearch train` run folder (or a sweep trial's `run/`). The episodes are
drawn from --seed (not the evaluation's paired episodes): this looks for a pattern, the
evaluation measures the return.
"""

from __future__ import annotations

import argparse

import numpy as np
import torch

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.eval.policies import load_team


def cell_of(cfg: WorldConfig, x: float, y: float) -> int:
    """Index of the coverage cell holding (x, y)."""
    rows, cols = cfg.grid_shape
    row = min(int(y // (cfg.area_height_m / rows)), rows - 1)
    return row * cols + min(int(x // (cfg.area_width_m / cols)), cols - 1)


def to_wall(cfg: WorldConfig, x: float, y: float) -> float:
    """Distance from (x, y) to the nearest wall, metres."""
    return min(x, y, cfg.area_width_m - x, cfg.area_height_m - y)


def main() -> None:
    """Play the episodes, then print the missed targets and the summaries."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--episodes", type=int, default=500)
    parser.add_argument("--worlds", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1000)
    parser.add_argument("--late", type=int, default=200, help="a find at this step or later")
    args = parser.parse_args()
    torch.set_num_threads(1)
    loaded = load_team(args.run_dir)
    cfg = loaded.world
    world = BatchedSearchWorld(cfg, n_worlds=args.worlds, autoreset=False, track_coverage=True)
    missed: list[tuple[float, float, float, list[int]]] = []
    shares: list[float] = []  # at the end of an episode with a miss: each drone's swept share
    late: list[tuple[float, bool]] = []  # (distance to wall, cell already swept when found)
    steps: list[int] = []
    for chunk in range(max(1, args.episodes // args.worlds)):
        obs = world.reset(seed=args.seed + chunk)
        start, done = np.ones(args.worlds, bool), np.zeros(args.worlds, bool)
        while not done.all():
            assert world.coverage is not None
            found, t = world.found.copy(), world.t.copy()
            swept = np.logical_or.reduce(world.coverage, axis=1)  # (B, cells): by any drone
            result = world.step(loaded.team.act(obs, start, True))
            obs, start = result.obs, np.zeros(args.worlds, bool)
            for b, k in zip(*np.nonzero(world.found & ~found), strict=True):
                if t[b] + 1 >= args.late:  # t counts the steps before this one
                    x, y = (float(v) for v in world.targets[b, k])
                    late.append((to_wall(cfg, x, y), bool(swept[b, cell_of(cfg, x, y)])))
            if result.episodes:
                ok = result.episodes["success"].astype(bool)
                steps += result.episodes["steps"][ok].astype(int).tolist()
            done |= result.done
        assert world.coverage is not None
        for b, k in zip(*np.nonzero(~world.found), strict=True):
            x, y = (float(v) for v in world.targets[b, k])
            swept_by = np.nonzero(world.coverage[b, :, cell_of(cfg, x, y)])[0].tolist()
            missed.append((x, y, to_wall(cfg, x, y), swept_by))
        for b in np.nonzero((~world.found).any(axis=1))[0]:
            shares += world.coverage[b].mean(axis=1).tolist()
    episodes = max(1, args.episodes // args.worlds) * args.worlds
    print(f"{episodes} episodes, {len(missed)} targets missed")
    print("     x      y  to wall  cell swept by drones")
    for x, y, wall, swept_by in missed:
        print(f"{x:6.1f} {y:6.1f} {wall:8.2f}  {swept_by}")
    if missed:
        walls = np.array([m[2] for m in missed])
        print(
            f"missed: within 2 m of a wall {np.mean(walls < 2.0):.0%}; in a cell some "
            f"drone's memory marks swept {np.mean([bool(m[3]) for m in missed]):.0%}"
        )
    if shares:
        share = np.array(shares)
        print(
            f"episodes with a miss: each drone's own memory at the end {share.min():.0%}-"
            f"{share.max():.0%} swept (mean {share.mean():.0%}), complete for "
            f"{np.mean(share == 1.0):.0%} of the drones"
        )
    if late:
        walls, swept = np.array([m[0] for m in late]), np.array([m[1] for m in late])
        print(
            f"found at step {args.late} or later: {len(late)} targets; within 2 m of a wall "
            f"{np.mean(walls < 2.0):.0%}; in a cell already swept {np.mean(swept):.0%}"
        )
    if steps:
        s = np.array(steps)
        print(
            f"steps to find all ({s.size} episodes): mean {s.mean():.1f}, median "
            f"{np.median(s):.0f}, 90th percentile {np.percentile(s, 90):.0f}, "
            f"over {args.late}: {np.mean(s > args.late):.0%}"
        )
    area_in_strip = 1 - (cfg.area_width_m - 4) * (cfg.area_height_m - 4) / (
        cfg.area_width_m * cfg.area_height_m
    )
    print(f"(the 2 m strip along the walls is {area_in_strip:.0%} of the area)")


if __name__ == "__main__":
    main()
