"""Frames in the paper's legend, video files and the demo command."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.render import drawing
from dronesearch.envs.render.drawing import render_world, status_line
from dronesearch.envs.render.episode import record_episode, write_episode_video
from dronesearch.envs.render.video import write_video

ROOT = Path(__file__).resolve().parents[1]
S = 10.0  # px per metre in these tests
PAD = 12


def make_world(**kw) -> BatchedSearchWorld:
    cfg = WorldConfig(**kw)
    return BatchedSearchWorld(cfg, n_worlds=1, seed=0, autoreset=False, track_coverage=True)


def pixel(world: BatchedSearchWorld, x: float, y: float) -> tuple[int, int]:
    """(row, col) of a world point, north up."""
    return round(PAD + (world.cfg.area_height_m - y) * S), round(PAD + x * S)


def count(frame: np.ndarray, colour: tuple[int, int, int]) -> int:
    return int(np.all(frame == colour, axis=-1).sum())


def near(frame: np.ndarray, rc: tuple[int, int], colour: tuple[int, int, int], r: int = 3) -> bool:
    patch = frame[rc[0] - r : rc[0] + r + 1, rc[1] - r : rc[1] + r + 1]
    return bool(np.all(patch == colour, axis=-1).any())


def test_frame_shape_dtype_and_caption_row():
    world = make_world()
    frame = render_world(world, scale_px_per_m=S)
    assert frame.dtype == np.uint8
    assert frame.shape == (450 + 2 * PAD, 600 + 2 * PAD, 3)
    captioned = render_world(world, scale_px_per_m=S, caption=status_line(world))
    assert captioned.shape[1] == frame.shape[1] and captioned.shape[0] > frame.shape[0]
    assert render_world(world).shape[1] == drawing.FIT_PX + 2 * PAD  # default: fit 480 px
    with pytest.raises(ValueError, match="index"):
        render_world(world, index=1)


def test_legend_colours_and_north_up():
    world = make_world(n_drones=2, n_targets=2)
    world.pos[0] = [[30.0, 20.0], [10.0, 20.0]]
    world.targets[0] = [[5.0, 40.0], [50.0, 5.0]]  # north-west and south-east
    frame = render_world(world, scale_px_per_m=S)
    assert near(frame, pixel(world, 30.0, 20.0), drawing.GREEN)
    assert near(frame, pixel(world, 5.0, 40.0), drawing.BLUE)
    assert near(frame, pixel(world, 50.0, 5.0), drawing.BLUE)
    assert pixel(world, 5.0, 40.0)[0] < frame.shape[0] / 2  # north is up
    assert count(frame, drawing.RED) == 0 and count(frame, drawing.BLACK) > 0  # boundary only

    world.found[0, 0] = True
    frame = render_world(world, scale_px_per_m=S)
    assert near(frame, pixel(world, 5.0, 40.0), drawing.RED)
    assert not near(frame, pixel(world, 5.0, 40.0), drawing.BLUE)
    assert near(frame, pixel(world, 50.0, 5.0), drawing.BLUE)


def test_crashed_drone_is_a_black_square_and_loses_its_cross_and_camera():
    world = make_world(n_drones=2, start="edge")
    world.targets[0] = [[55.0, 40.0]] * 3
    flying = render_world(world, scale_px_per_m=S)
    world.step(np.array([[2, 4]]))  # drone_0 flies south out of the area (starts 3 m in)
    world.step(np.array([[2, 4]]))
    world.step(np.array([[2, 4]]))
    world.step(np.array([[2, 4]]))
    assert not world.operative[0, 0] and world.operative[0, 1]
    crashed = render_world(world, scale_px_per_m=S)
    assert count(crashed, drawing.GREEN) < count(flying, drawing.GREEN)
    assert count(crashed, drawing.GREEN) > 0  # drone_1 still flies
    row, col = pixel(world, *np.clip(world.pos[0, 0], 0.0, [60.0, 45.0]))
    assert near(crashed, (row, col), drawing.BLACK, r=1)
    yellowish = lambda f: int(((f[..., 0] > 240) & (f[..., 2] < 200)).sum())  # noqa: E731
    assert 0 < yellowish(crashed) < yellowish(flying)


def test_coverage_overlay_and_its_requirement():
    world = make_world()
    plain = render_world(world, scale_px_per_m=S)
    shaded = render_world(world, scale_px_per_m=S, show_coverage=True)
    assert shaded.shape == plain.shape and np.any(shaded != plain)
    no_memory = BatchedSearchWorld(WorldConfig(), n_worlds=1, seed=0)
    with pytest.raises(ValueError, match="track_coverage"):
        render_world(no_memory, show_coverage=True)


def test_motion_arrow_drawn_only_while_moving():
    world = make_world(n_drones=1)
    world.targets[0] = [[55.0, 40.0]] * 3
    hovering = render_world(world, scale_px_per_m=S)
    world.step(np.array([[1]]))  # east
    moving = render_world(world, scale_px_per_m=S)
    assert count(hovering, drawing.ARROW) == 0 < count(moving, drawing.ARROW)


def test_gif_written_with_every_frame(tmp_path):
    world = make_world(max_steps=12)
    frames = [render_world(world, caption=status_line(world))]
    for _ in range(12):
        world.step(np.full((1, 3), 4))
        frames.append(render_world(world, caption=status_line(world)))
    path = write_video(frames, tmp_path / "sub" / "ep.gif", fps=5)
    read = iio.imread(path, index=None)
    assert read.shape[0] == 13 and read.shape[1:3] == frames[0].shape[:2]
    assert iio.immeta(path)["duration"] == 200


def test_video_errors(tmp_path):
    frame = np.zeros((8, 8, 3), np.uint8)
    with pytest.raises(ValueError, match=r"\.gif or \.mp4"):
        write_video([frame], tmp_path / "x.png")
    with pytest.raises(ValueError, match="frame"):
        write_video([], tmp_path / "x.gif")
    if importlib.util.find_spec("imageio_ffmpeg") is None:
        with pytest.raises(ValueError, match="imageio-ffmpeg"):
            write_video([frame], tmp_path / "x.mp4")
    else:
        assert write_video([frame] * 3, tmp_path / "x.mp4").stat().st_size > 0


def test_write_episode_video_matches_the_episode(tmp_path):
    cfg = WorldConfig(max_steps=25, area_width_m=20.0, area_height_m=15.0)
    hover = lambda obs, start: np.full(obs.shape[:2], 4)  # noqa: E731
    stats = write_episode_video(cfg, hover, tmp_path / "ep.gif", seed=0)
    assert stats["frames"] == stats["steps"] + 1
    assert iio.imread(stats["path"], index=None).shape[0] == stats["frames"]
    again = write_episode_video(cfg, hover, tmp_path / "ep2.gif", seed=0)
    assert again["team_return"] == stats["team_return"]


def test_record_episode_stops_at_max_steps_and_needs_frozen_worlds():
    world = make_world(max_steps=25)
    starts = []

    def hover(obs, start):
        starts.append(start.copy())
        return np.full(obs.shape[:2], 4)

    rec = record_episode(world, world.reset(seed=0), hover, max_steps=3)
    assert len(rec.frames) == 4 and not rec.ended and rec.stats["steps"] == 3
    assert [s.tolist() for s in starts] == [[True], [False], [False]]
    with pytest.raises(ValueError, match="autoreset"):
        record_episode(BatchedSearchWorld(WorldConfig()), np.zeros(1), hover)


def demo(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-m", "dronesearch", "demo", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_demo_trains_evaluates_plots_and_renders(tmp_path):
    out = tmp_path / "demo"
    proc = demo(
        "--config",
        str(ROOT / "configs" / "smoke.yaml"),
        "--out",
        str(out),
        "--steps",
        "300",
        "--episodes",
        "4",
        "--no-progress",
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    (run_dir,) = [p for p in out.iterdir() if p.is_dir()]
    assert (run_dir / "models").is_dir() and (run_dir / "eval" / "eval.json").is_file()
    assert "learned" in proc.stdout and "lawnmower" in proc.stdout  # the comparison table
    assert iio.imread(out / "training.png").ndim == 3
    frames = iio.imread(out / "episode.gif", index=None)
    assert frames.ndim == 4 and frames.shape[0] >= 2


def test_demo_bad_budget_is_a_user_error(tmp_path):
    proc = demo("--steps", "0", "--out", str(tmp_path / "d"), cwd=tmp_path)
    assert proc.returncode == 2
    assert "--steps" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.parametrize(
    ("args", "budget"),
    [
        ([], "train.total_steps=4500000"),  # the packaged fast.yaml: the demo's budget
        (["--config", "fast"], "train.total_steps=4500000"),  # the same, by its name
        (["--config", "smoke"], None),  # a built-in name: its own budget
        (["--config", str(ROOT / "configs" / "smoke.yaml")], None),  # its own budget
        (
            ["--config", str(ROOT / "configs" / "smoke.yaml"), "--steps", "300"],
            "train.total_steps=300",
        ),
    ],
)
def test_demo_trains_fast_yaml_for_the_demo_budget_and_another_config_for_its_own(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args: list[str], budget: str | None
) -> None:
    from dronesearch.cli import demo as demo_cli

    seen: list[list[str]] = []

    def fake_train(argv: list[str], prog: str) -> int:
        seen.append(argv)
        return 1  # the demo stops after a failed step

    monkeypatch.setitem(demo_cli.STEPS, "train", fake_train)
    with pytest.raises(SystemExit):
        demo_cli.main([*args, "--out", str(tmp_path / "demo")])
    (argv,) = seen
    steps = [a for a in argv if a.startswith("train.total_steps=")]
    assert steps == ([] if budget is None else [budget])
