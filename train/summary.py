"""End-of-training summary: totals, throughput and a quick evaluation of the trained team.

The quick evaluation plays ``train.final_eval_episodes`` fresh episodes (seeded from
``eval.seed``, so never the training layouts) with ``agents.rollout.play_episodes``, once
with greedy (deterministic) and once with sampled (stochastic) actions. The full
comparison against the baselines is ``dronesearch eval RUN``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dronesearch.experiment.config import ExperimentConfig


def describe_episodes(stats: dict[str, np.ndarray]) -> dict[str, float]:
    """Means of the per-episode arrays of ``play_episodes`` (success as a rate)."""
    ret = np.asarray(stats["team_return"], dtype=float)
    out = {
        "episodes": int(ret.size),
        "team_return_mean": float(ret.mean()) if ret.size else float("nan"),
        "team_return_std": float(ret.std()) if ret.size else float("nan"),
    }
    for key in ("success", "targets_found", "steps", "crashes"):
        if key in stats:
            out[f"{key}_mean"] = float(np.mean(np.asarray(stats[key], dtype=float)))
    return out


def quick_eval(cfg: ExperimentConfig, team: Any) -> dict[str, Any]:
    """Deterministic and stochastic evaluation of ``team`` on fresh paired episodes."""
    from dronesearch.agents.rollout import play_episodes

    episodes = cfg.train.final_eval_episodes
    result: dict[str, Any] = {"episodes": episodes, "seed": cfg.eval.seed}
    if episodes == 0:
        return result
    n_worlds = min(cfg.eval.n_worlds, episodes)
    for mode, deterministic in (("deterministic", True), ("stochastic", False)):
        stats = play_episodes(
            cfg.world, team, episodes=episodes, n_worlds=n_worlds, seed=cfg.eval.seed,
            deterministic=deterministic,
        )  # fmt: skip
        result[mode] = describe_episodes(stats)
    return result


def format_summary(summary: dict[str, Any]) -> str:
    """Human-readable end-of-training report (printed by ``dronesearch train``)."""
    lines = [
        f"run {summary.get('status', '?')}: {summary['run_dir']}",
        f"  episodes      {summary['episodes']}",
        f"  world-steps   {summary['world_steps']}  ({summary['ticks']} ticks x "
        f"{summary['n_worlds']} worlds)",
        f"  wall time     {summary['wall_time_s']:.1f} s",
        f"  throughput    {summary['world_steps_per_s']:.0f} world-steps/s, "
        f"{summary['agent_transitions_per_s']:.0f} agent-transitions/s",
    ]
    if summary.get("train_return_last_100") is not None:
        lines.append(f"  training      mean team return of the last 100 episodes "
                     f"{summary['train_return_last_100']:.1f}")  # fmt: skip
    ev = summary.get("final_eval") or {}
    for mode in ("deterministic", "stochastic"):
        if mode in ev:
            m = ev[mode]
            lines.append(
                f"  eval {mode:<13} team return {m['team_return_mean']:8.1f} "
                f"+- {m['team_return_std']:.1f}, "
                f"success {m.get('success_mean', float('nan')):.0%}, "
                f"targets {m.get('targets_found_mean', float('nan')):.2f}, "
                f"steps {m.get('steps_mean', float('nan')):.0f}, "
                f"crashes {m.get('crashes_mean', float('nan')):.2f}"
            )
    if ev.get("deterministic"):
        lines.append(f"  (quick eval: {ev['episodes']} fresh episodes, seed {ev['seed']}; "
                     f"full comparison: dronesearch eval {summary['run_dir']})")  # fmt: skip
    return "\n".join(lines)
