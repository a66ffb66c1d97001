"""What each drone is doing at the end of a greedy episode that misses a target.

Plays a trained team's greedy policy on --worlds episodes at once (seed --seed) and, for the
first --show episodes that end with a target unfound, prints where each drone is, the point
its own ``frontier`` features point at and how far, the share of its memory it has swept,
its camera yaw and its last --last actions (N, E, S, W: moves; l, r: turn the camera left,
right). A loop shows as a repeating action string; a spin as ``rrrr...``. A last line counts
the misses in which some drone is *parked*: it only turned its camera in its last --last
steps and is still operative (with ``--show 0``, that line alone).

    python scripts/parked_drones.py RUN_DIR [--worlds 100] [--seed 1000] [--show 4]

RUN_DIR is a `dronesearch train` run folder (or a sweep trial's `run/`) whose observation
has the ``frontier`` group.
"""

from __future__ import annotations

import argparse

import numpy as np
import torch

from dronesearch.cli.args import bounded_int
from dronesearch.envs.actions import ACTION_NAMES
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.observation import observation_layout
from dronesearch.eval.policies import load_team

LETTERS = "".join("lr"[i - 4] if i >= 4 else n[0].upper() for i, n in enumerate(ACTION_NAMES))


def main() -> None:
    """Play the episodes, then print the end state of each drone in the first misses."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--worlds", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1000)
    parser.add_argument("--show", type=int, default=4)
    parser.add_argument("--last", type=bounded_int(1, 10**6), default=24)
    args = parser.parse_args()
    torch.set_num_threads(1)
    loaded = load_team(args.run_dir)
    cfg = loaded.world
    index = {s.name: s.index for s in observation_layout(cfg)}
    world = BatchedSearchWorld(cfg, n_worlds=args.worlds, autoreset=False, track_coverage=True)
    obs = world.reset(seed=args.seed)
    start, done = np.ones(args.worlds, bool), np.zeros(args.worlds, bool)
    actions: list[np.ndarray] = []
    while not done.all():
        act = loaded.team.act(obs, start, True)
        actions.append(act.copy())
        result = world.step(act)
        obs, start = result.obs, np.zeros(args.worlds, bool)
        done |= result.done
    diag = float(np.hypot(cfg.area_width_m, cfg.area_height_m))
    missed = np.nonzero((~world.found).any(axis=1))[0]
    print(f"{missed.size} of {args.worlds} episodes miss a target")
    tail = np.stack(actions[-args.last :])  # (last, worlds, drones)
    turning = (tail >= ACTION_NAMES.index("yaw_left")).all(axis=0)
    parked = (turning & world.operative)[missed]  # (missed, drones); a crashed drone is not
    for b in missed[: args.show]:
        left = np.round(world.targets[b][~world.found[b]], 1).tolist()
        print(f"episode {b}: targets left {left}")
        for d in range(cfg.n_drones):
            o, p = obs[b, d], world.pos[b, d]
            dist = float(o[index["frontier_distance"]]) * diag
            aim = p + dist * np.array([o[index["frontier_cos"]], o[index["frontier_sin"]]])
            yaw = np.round(o[[index["yaw_cos"], index["yaw_sin"]]], 2).tolist()
            last = "".join(LETTERS[a[b, d]] for a in actions[-args.last :])
            print(
                f"  drone {d} at {np.round(p, 1).tolist()}: frontier -> "
                f"{np.round(aim, 1).tolist()} ({dist:.1f} m), swept "
                f"{float(o[index['swept_fraction']]):.0%}, yaw (cos, sin) {yaw}, last {last}"
            )
    print(
        f"parked (operative, only turning the camera in the last {args.last} steps): a drone in "
        f"{int(parked.any(axis=1).sum())} of {missed.size} misses, "
        f"{int(parked.sum())} of {parked.size} drones"
    )


if __name__ == "__main__":
    main()
