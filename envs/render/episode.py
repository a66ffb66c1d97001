"""The recording loop: play one episode of a team in a batched world and draw every step.

``dronesearch render`` (an evaluation episode, seeded as the evaluation seeds it) and
``write_episode_video`` (a fresh one-world episode) both record through ``record_episode``.
The policy comes in as a callable, so this layer needs nothing from ``agents``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import EPISODE_KEYS, BatchedSearchWorld
from dronesearch.envs.render.drawing import render_world, status_line
from dronesearch.envs.render.video import write_video

JointPolicy = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""A policy for the whole team: (obs (B, N, D), episode_start (B,)) -> actions (B, N)."""


@dataclass(slots=True)
class Recording:
    """The frames of one recorded episode and its statistics."""

    frames: list[np.ndarray] = field(default_factory=list)
    """(H, W, 3) uint8 frames: the start, then one per step."""
    stats: dict[str, Any] = field(default_factory=dict)
    """``EPISODE_KEYS`` of the recorded world as Python scalars, at its end (or at the cut)."""
    ended: bool = False
    """The episode ended (terminated or truncated), rather than being cut at ``max_steps``."""


def record_episode(
    world: BatchedSearchWorld,
    obs: np.ndarray,
    act: JointPolicy,
    index: int = 0,
    scale_px_per_m: float | None = None,
    show_coverage: bool = False,
    max_steps: int | None = None,
) -> Recording:
    """Play the episode a world has just been reset to, drawing world ``index`` after each step.

    Every world of the batch is stepped (a team acts on the whole batch), until world
    ``index`` ends; the caller builds, seeds and resets the world (and reseeds the team).

    :param world: a batched world built with ``autoreset=False``, just reset.
    :param obs: the observations ``world.reset`` returned, (B, N, D).
    :param act: the team's policy; ``episode_start`` is True on the first step only.
    :param index: the world to draw.
    :param scale_px_per_m: drawing scale (None: fit to ``drawing.FIT_PX``).
    :param show_coverage: shade the team's swept cells (needs coverage memory).
    :param max_steps: stop after this many steps even if the episode goes on.
    :returns: the frames (the start plus one per step) and the episode's statistics.
    """
    if world.autoreset:
        raise ValueError("record_episode needs a world built with autoreset=False")

    def draw() -> np.ndarray:
        """The current frame of world ``index``, captioned with its status line."""
        return render_world(world, index, scale_px_per_m, show_coverage, status_line(world, index))

    shape = (world.n_worlds, world.n_drones)
    start = np.ones(world.n_worlds, dtype=bool)
    frames = [draw()]
    steps = 0
    while not world.ended[index] and (max_steps is None or steps < max_steps):
        obs = world.step(np.asarray(act(obs, start)).reshape(shape)).obs
        start = np.zeros(world.n_worlds, dtype=bool)
        steps += 1
        frames.append(draw())
    report = world.episode_stats(np.array([index]))
    stats = {k: report[k][0].item() for k in EPISODE_KEYS}
    return Recording(frames, stats, bool(world.ended[index]))


def write_episode_video(
    cfg: WorldConfig,
    policy_fn: JointPolicy,
    out: str | Path,
    seed: int | None = 0,
    fps: float = 10.0,
    scale_px_per_m: float | None = None,
    show_coverage: bool = True,
) -> dict[str, Any]:
    """Play one episode of ``policy_fn`` in a fresh one-world batch and write it as a video.

    :param cfg: the world configuration.
    :param policy_fn: the team's policy, (obs (1, N, D), episode_start (1,)) -> actions (1, N).
    :param out: the video path (``.gif``, or ``.mp4`` with imageio-ffmpeg).
    :param seed: the world's seed (the same seed replays the same layout and noise).
    :param fps: frames per second of the video (one frame per step, plus the start).
    :param scale_px_per_m: drawing scale (None: fit to ``drawing.FIT_PX``).
    :param show_coverage: shade the team's swept cells.
    :returns: the episode's statistics (``envs.core.EPISODE_KEYS``), ``frames`` and ``path``.
    """
    world = BatchedSearchWorld(cfg, n_worlds=1, seed=seed, autoreset=False, track_coverage=True)
    obs = world.reset(seed=seed)
    rec = record_episode(world, obs, policy_fn, 0, scale_px_per_m, show_coverage)
    path = write_video(rec.frames, out, fps)
    return {**rec.stats, "frames": len(rec.frames), "path": str(path)}
