r"""RLlib PPO on a config's world, its team evaluated beside the baselines by our evaluation.

Trains RLlib's PPO (``agents.rllib_team.ppo_config``: one policy per drone, or one shared;
200-100 ReLU layers as DA2C's) for a budget of world-steps, then plays the trained team
greedily on the config's paired evaluation episodes with the lawnmower and the random and
wall-avoiding baselines (``eval.evaluate.evaluate_config(teams=)``), and prints one Markdown
row per policy. ``--out FILE.json`` keeps the summary (without per-episode arrays).

    python scripts/rllib_ppo.py fast --sharing per_drone --world-steps 1000000 \
        --episodes 500 --out rllib_ppo_per_drone.json

Needs the ``rllib`` extra. Ray starts with one CPU (the env runner and the learner run in
this process); torch uses one thread.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import torch

from dronesearch.agents.rllib_team import SHARING, RLlibTeam, ppo_config
from dronesearch.eval.evaluate import evaluate_config
from dronesearch.experiment.builtin import resolve_config
from dronesearch.experiment.config import load_config

BASELINES = ["lawnmower", "wall_avoiding", "random"]


def train(cfg: Any, sharing: str, world_steps: int, seed: int) -> tuple[Any, dict[str, Any]]:
    """A PPO ``Algorithm`` trained for at least ``world_steps``, and what the training cost."""
    algo = ppo_config(cfg.world, sharing, seed=seed).build_algo()
    start, done, iterations = time.perf_counter(), 0, 0
    while done < world_steps:
        result = algo.train()
        done = int(result["env_runners"]["num_env_steps_sampled_lifetime"])
        iterations += 1
        mean = result["env_runners"].get("episode_return_mean", float("nan"))
        print(f"  iteration {iterations}: {done} world-steps, return {mean:.1f}", flush=True)
    cost = {"world_steps": done, "iterations": iterations, "train_s": time.perf_counter() - start}
    return algo, cost


def row(name: str, summary: dict[str, Any], ref: float) -> str:
    """One Markdown row: return, success, steps to find all, crashes, vs the lawnmower."""
    ret = summary["team_return"]
    steps = summary["steps_to_find_all"]["mean"]
    return (
        f"| {name} | {ret['mean']:.1f} ± {ret['std']:.1f} | {100 * summary['success_rate']:.1f}% "
        f"| {steps:.1f} | {summary['crashes_per_episode']:.3f} | {ret['mean'] / ref:.3f} |"
    )


def main() -> None:
    """Train, evaluate, print the rows (and write the JSON)."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    parser.add_argument("config", help="experiment config file or built-in name (its world)")
    parser.add_argument("--sharing", choices=SHARING, default="per_drone")
    parser.add_argument("--world-steps", type=int, default=1_000_000)
    parser.add_argument("--episodes", type=int, default=500)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, help="write the summary as JSON")
    args = parser.parse_args()
    torch.set_num_threads(1)
    import ray

    cfg = load_config(resolve_config(args.config))
    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
    try:
        algo, cost = train(cfg, args.sharing, args.world_steps, args.seed)
        team = RLlibTeam.from_algorithm(algo, cfg.world.n_drones, args.sharing)
        name = f"rllib_ppo_{args.sharing}"
        out = evaluate_config(cfg, BASELINES, episodes=args.episodes, teams={name: team})
        algo.stop()
    finally:
        ray.shutdown()
    out.pop("per_episode")
    out["rllib"] = {"sharing": args.sharing, "seed": args.seed, **cost}
    ref = out["policies"]["lawnmower"]["team_return"]["mean"]
    print(f"\n{cfg.name}: {cost['world_steps']} world-steps in {cost['train_s']:.0f} s\n")
    print("| policy | return | all found | steps to find all | crashes | vs lawnmower |")
    print("|---|---:|---:|---:|---:|---:|")
    for policy, summary in out["policies"].items():
        print(row(policy, summary, ref))
    if args.out is not None:
        args.out.write_text(json.dumps(out, indent=2, default=str) + "\n")


if __name__ == "__main__":
    main()
