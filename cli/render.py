"""``dronesearch render``: a video of one evaluation episode of a policy, in the paper's legend.

Episode ``K`` is the same episode ``dronesearch eval`` plays as episode ``K`` (same seed,
same batch size), so a row of ``episodes.csv`` can be watched. Frames come from
``envs.render.drawing`` (drones, camera sectors, targets blue until found then red), with the
step, the targets found and the team return written under the area.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from dronesearch.agents.baselines import baseline_team
from dronesearch.agents.rollout import start_episode
from dronesearch.agents.team import TeamPolicy
from dronesearch.cli.args import bounded_float, bounded_int, output_file, positive_int, seed_int
from dronesearch.envs.render.episode import record_episode
from dronesearch.envs.render.video import write_video
from dronesearch.eval.policies import (
    POLICIES,
    check_policies,
    load_learned,
    single_torch_thread,
)
from dronesearch.experiment import rundir
from dronesearch.experiment.builtin import resolve_config
from dronesearch.experiment.config import ExperimentConfig, add_set_argument, load_config
from dronesearch.experiment.errors import UserError


def build_parser(prog: str) -> argparse.ArgumentParser:
    """The argument parser of ``dronesearch render``."""
    p = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0] if __doc__ else "")
    p.add_argument("run_dir", nargs="?", type=Path, help="a run folder (for --policy learned)")
    p.add_argument("--config", type=Path, help="a YAML config or built-in name (baselines only)")
    add_set_argument(p, " (with --config)")
    p.add_argument(
        "--policy",
        default=None,
        metavar="NAME",
        help=f"one of {', '.join(POLICIES)} (default: learned with a run, lawnmower with --config)",
    )
    p.add_argument(
        "--out", type=output_file, required=True, help="video file: .gif, or .mp4 (imageio-ffmpeg)"
    )
    p.add_argument(
        "--episode",
        type=bounded_int(0, 10**6),
        default=0,
        help="evaluation episode index (default 0)",
    )
    p.add_argument(
        "--seed", type=seed_int, help="evaluation seed (default: the config's eval.seed)"
    )
    p.add_argument("--coverage", action="store_true", help="shade the cells the team has swept")
    p.add_argument("--stochastic", action="store_true", help="learned policy samples its actions")
    p.add_argument(
        "--fps", type=bounded_float(0.1, 120.0), default=10.0, help="frames per second (default 10)"
    )
    p.add_argument(
        "--scale", type=bounded_float(0.5, 100.0), help="pixels per metre (default: fit 480 px)"
    )
    p.add_argument(
        "--n-worlds",
        type=positive_int,
        help="batch size the evaluation used (default eval.n_worlds; episode k depends on it)",
    )
    p.add_argument("--max-steps", type=positive_int, help="stop the video after this many steps")
    return p


def main(argv: list[str], prog: str = "dronesearch render") -> int:
    """Run ``dronesearch render``; returns the exit status."""
    args = build_parser(prog).parse_args(argv)
    if (args.run_dir is None) == (args.config is None):
        raise UserError(
            "give a run folder (dronesearch render RUN_DIR) or --config CONFIG, not both"
        )
    if args.out.suffix.lower() not in (".gif", ".mp4"):
        raise UserError(f"--out must end in .gif or .mp4, got {str(args.out)!r}")
    if args.fps <= 0 or (args.scale is not None and args.scale <= 0):
        raise UserError("--fps and --scale must be positive")
    if args.run_dir is not None:
        cfg = rundir.read_config(args.run_dir)
        name = args.policy or "learned"
    else:
        cfg = load_config(resolve_config(args.config), args.overrides)
        name = args.policy or "lawnmower"
    (name,) = check_policies([name], args.run_dir is not None, [name])
    team: TeamPolicy
    if name == "learned":
        team = load_learned(args.run_dir, cfg)
    else:
        try:
            team = baseline_team(name, cfg.world, cfg.baselines, seed=cfg.seed)
        except ValueError as exc:
            raise UserError(str(exc)) from None
    if args.episode < 0:
        raise UserError(f"--episode must be >= 0, got {args.episode}")
    seed = cfg.eval.seed if args.seed is None else args.seed
    with single_torch_thread(name == "learned"):
        stats = render_episode(
            cfg,
            team,
            args.out,
            args.episode,
            seed,
            not args.stochastic,
            args.coverage,
            args.fps,
            args.scale,
            args.max_steps,
            args.n_worlds,
        )
    print(
        f"{name}, episode {args.episode}: team return {stats['team_return']:.1f}, targets "
        f"{stats['targets_found']}/{cfg.world.n_targets}, {stats['steps']} steps, "
        f"{stats['crashes']} crashes -> {stats['path']} ({stats['frames']} frames)"
    )
    return 0


def render_episode(
    cfg: ExperimentConfig,
    team: TeamPolicy,
    out: Path,
    episode: int,
    seed: int,
    deterministic: bool = True,
    coverage: bool = False,
    fps: float = 10.0,
    scale: float | None = None,
    max_steps: int | None = None,
    n_worlds: int | None = None,
) -> dict[str, object]:
    """Replay evaluation episode ``episode`` of ``team`` and write its video to ``out``.

    The episode's chunk is seeded and the team reseeded by ``agents.rollout.start_episode``,
    as the evaluation does, so the video shows the episode ``dronesearch eval`` scored.
    """
    world, obs, index = start_episode(cfg.world, team, episode, n_worlds or cfg.eval.n_worlds, seed)

    def act(obs: np.ndarray, start: np.ndarray) -> np.ndarray:
        """The team's joint action, deterministic unless sampling was asked for."""
        return team.act(obs, start, deterministic=deterministic)

    rec = record_episode(world, obs, act, index, scale, coverage, max_steps)
    try:
        path = write_video(rec.frames, out, fps)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    return {**rec.stats, "frames": len(rec.frames), "path": str(path)}
