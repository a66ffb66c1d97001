"""How sure a greedy team is of its actions: early in episodes, and where it loops.

Plays a trained team's greedy policy on --worlds episodes (seed --seed) and records, for
every drone and step, its policy's most probable action's probability and its margin over
the second (p1 - p2). It prints both for the first --early steps of every episode, and for
the steps from --late on in the episodes that end with a target unfound (where the drones
loop: ``loops.py``). A small margin is a near tie that greedy play breaks the same way every
time.

    python docs/issue9_tail/margins.py RUN_DIR [--worlds 100] [--seed 1000]

RUN_DIR is a `dronesearch train` run folder (or a sweep trial's `run/`) of independent
learners.
"""

from __future__ import annotations

import argparse

import numpy as np
import torch
from stable_baselines3.common.utils import obs_as_tensor

from dronesearch.agents.team import LearnedTeam
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.eval.policies import load_team


def action_probs(team: LearnedTeam, obs: np.ndarray) -> np.ndarray:
    """(B, N, actions) each drone's action probabilities for observations (B, N, D)."""
    out = []
    with torch.no_grad():
        for d, policy in enumerate(team.policies):
            dist = policy.get_distribution(obs_as_tensor(obs[:, d], policy.device))
            out.append(dist.distribution.probs.cpu().numpy())  # type: ignore[union-attr]
    return np.stack(out, axis=1)


def summary(name: str, top: np.ndarray, margin: np.ndarray) -> None:
    """One line: medians and the share of near ties."""
    print(
        f"{name}: {top.size} drone-steps; most probable action p1 median {np.median(top):.2f}, "
        f"margin p1 - p2 median {np.median(margin):.2f}, "
        f"margin < 0.1 in {np.mean(margin < 0.1):.0%}, < 0.2 in {np.mean(margin < 0.2):.0%}"
    )


def main() -> None:
    """Play the episodes, then print the two summaries."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--worlds", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1000)
    parser.add_argument("--early", type=int, default=100, help="the first steps of episodes")
    parser.add_argument("--late", type=int, default=300, help="from this step, in misses")
    args = parser.parse_args()
    torch.set_num_threads(1)
    loaded = load_team(args.run_dir)
    team = loaded.team
    assert isinstance(team, LearnedTeam), "a team of learned policies"
    world = BatchedSearchWorld(loaded.world, n_worlds=args.worlds, autoreset=False)
    obs = world.reset(seed=args.seed)
    start, done = np.ones(args.worlds, bool), np.zeros(args.worlds, bool)
    tops, margins, steps, alive = [], [], [], []
    while not done.all():
        probs = np.sort(action_probs(team, obs), axis=2)
        tops.append(probs[..., -1])
        margins.append(probs[..., -1] - probs[..., -2])
        steps.append(world.t.copy())
        alive.append(~done[:, None] & world.operative)
        result = world.step(team.act(obs, start, True))
        obs, start = result.obs, np.zeros(args.worlds, bool)
        done |= result.done
    top, margin = np.stack(tops), np.stack(margins)  # (T, B, N)
    t = np.stack(steps)[..., None].repeat(top.shape[2], axis=2)
    live = np.stack(alive)
    missed = (~world.found).any(axis=1)[None, :, None]
    early = live & (t < args.early)
    late = live & missed & (t >= args.late)
    print(f"{int(missed.sum())} of {args.worlds} episodes miss a target")
    summary(f"steps before {args.early}, all episodes", top[early], margin[early])
    if late.any():
        summary(f"steps from {args.late} on, episodes that miss", top[late], margin[late])


if __name__ == "__main__":
    main()
