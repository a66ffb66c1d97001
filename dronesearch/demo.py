"""``dronesearch demo``: the README's main job (for now): play one episode, write a GIF.

Steps one world of the configured team with a baseline policy and writes the rendered
episode with ``envs.render.write_episode_video``. Later issues make the demo train and
evaluate first; the policy registry below is where trained or scripted teams plug in.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

import numpy as np

from dronesearch.config import load_config
from dronesearch.errors import UserError
from envs.core import N_ACTIONS
from envs.render import JointPolicy, write_episode_video

DEFAULT_CONFIG = Path(__file__).resolve().parents[1] / "configs" / "smoke.yaml"
DEFAULT_OUT = Path("runs/demo/episode.gif")


def random_policy(seed: int | None) -> JointPolicy:
    """Uniform random actions for every drone, from its own seeded generator."""
    rng = np.random.default_rng(seed)

    def act(obs: np.ndarray, episode_start: np.ndarray) -> np.ndarray:
        return rng.integers(0, N_ACTIONS, size=obs.shape[:2])

    return act


POLICIES: dict[str, Callable[[int | None], JointPolicy]] = {"random": random_policy}
"""Demo policies by name: a factory taking the run seed and returning a team policy."""


def main(argv: list[str], prog: str = "dronesearch demo") -> int:
    """Parse the demo's arguments, play one episode and write its video."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    parser.add_argument(
        "--config", type=Path, default=DEFAULT_CONFIG, help="experiment YAML (default: %(default)s)"
    )
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a config value, e.g. --set world.n_drones=3 (repeatable)",
    )
    parser.add_argument("--policy", choices=sorted(POLICIES), default="random")
    parser.add_argument(
        "--out", type=Path, default=DEFAULT_OUT, help="video path, .gif or .mp4 (%(default)s)"
    )
    parser.add_argument("--seed", type=int, default=None, help="world seed (default: config seed)")
    parser.add_argument("--fps", type=float, default=10.0, help="frames per second")
    args = parser.parse_args(argv)

    cfg = load_config(args.config, args.overrides)
    seed = cfg.seed if args.seed is None else args.seed
    policy = POLICIES[args.policy](seed)
    try:
        stats = write_episode_video(cfg.world, policy, args.out, seed=seed, fps=args.fps)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    print(
        f"wrote {stats['path']} ({stats['frames']} frames): {args.policy} team, "
        f"{stats['targets_found']}/{cfg.world.n_targets} targets in {stats['steps']} steps, "
        f"{stats['crashes']} crashes, team return {stats['team_return']:.1f}"
    )
    return 0
