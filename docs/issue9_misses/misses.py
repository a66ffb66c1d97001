"""Where does a trained team miss targets? Plays its greedy policy and lists every target
still unfound when an episode hits the step limit: its position, its distance to the nearest
wall, and whether its coverage cell was marked swept in some drone's own memory.

    python docs/issue9_misses/misses.py RUN_DIR [--episodes 500] [--worlds 100] [--seed 1000]

RUN_DIR is a `dronesearch train` run folder (or a sweep trial's `run/`). The episodes are
drawn from --seed (not the evaluation's paired episodes): this looks for a pattern, the
evaluation measures the return.
"""

from __future__ import annotations

import argparse

import numpy as np
import torch

from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.eval.policies import load_team


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--episodes", type=int, default=500)
    parser.add_argument("--worlds", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1000)
    args = parser.parse_args()
    torch.set_num_threads(1)
    loaded = load_team(args.run_dir)
    cfg = loaded.world
    rows, cols = cfg.grid_shape
    cell_w, cell_h = cfg.area_width_m / cols, cfg.area_height_m / rows
    world = BatchedSearchWorld(cfg, n_worlds=args.worlds, autoreset=False, track_coverage=True)
    missed, episodes = [], 0
    for chunk in range(max(1, args.episodes // args.worlds)):
        obs = world.reset(seed=args.seed + chunk)
        start, done = np.ones(args.worlds, bool), np.zeros(args.worlds, bool)
        while not done.all():
            result = world.step(loaded.team.act(obs, start, True))
            obs, start = result.obs, np.zeros(args.worlds, bool)
            done |= result.done
        episodes += args.worlds
        assert world.coverage is not None
        for b, k in zip(*np.nonzero(~world.found), strict=True):
            x, y = (float(v) for v in world.targets[b, k])
            cell = min(int(y // cell_h), rows - 1) * cols + min(int(x // cell_w), cols - 1)
            wall = min(x, y, cfg.area_width_m - x, cfg.area_height_m - y)
            swept_by = np.nonzero(world.coverage[b, :, cell])[0].tolist()
            missed.append((x, y, wall, swept_by, int(world.crashes[b])))
    print(f"{episodes} episodes, {len(missed)} targets missed")
    print("     x      y  to wall  cell swept by drones  crashes")
    for x, y, wall, swept_by, crashes in missed:
        print(f"{x:6.1f} {y:6.1f} {wall:8.2f}  {str(swept_by):20s}  {crashes}")
    if missed:
        walls = np.array([m[2] for m in missed])
        swept = np.mean([bool(m[3]) for m in missed])
        print(f"within 2 m of a wall: {np.mean(walls < 2.0):.0%}; in a cell some drone's "
              f"memory marks swept: {swept:.0%}")


if __name__ == "__main__":
    main()
