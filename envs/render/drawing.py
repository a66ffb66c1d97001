"""Draw a frame of the search world in the paper's legend.

Legend (as the figures of Yehoshua et al.): a flying drone is a green cross, a crashed one
(it left the area) a black square, one that failed in flight an orange X; its camera
footprint is a semi-transparent yellow sector (field of view and range around the yaw); a
blue arrow shows its direction and speed of motion; targets are blue circles until the team
detects them, then red, moving ones with a light blue trail of their last steps; a purple
arrow in the north-east corner shows the wind (with its speed); the area boundary is a black
frame. An optional overlay shades the cells the team's cameras have swept, and an optional
text line under the area shows the step, targets found and team return. North is up.

Frames are drawn with Pillow (about a millisecond each at the default scale), so recording
an episode costs little next to stepping it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from PIL import Image, ImageDraw, ImageFont

if TYPE_CHECKING:
    from dronesearch.envs.core import BatchedSearchWorld

FIT_PX = 480
"""With no explicit scale, the longer side of the area is drawn this many pixels long (the
paper's 60 x 45 m area at 8 px/m)."""

# Colours of the legend (RGB). Tests look for these exact values, so keep them pure.
WHITE = (255, 255, 255)
BLACK = (0, 0, 0)
GREEN = (0, 170, 0)
BLUE = (0, 70, 255)
RED = (230, 0, 0)
YELLOW_RGBA = (255, 215, 0, 110)
COVERAGE_RGBA = (120, 120, 120, 60)
ARROW = (30, 90, 230)
ORANGE = (255, 130, 0)
TRAIL = (140, 190, 255)
WIND = (130, 0, 170)

_PAD_PX = 12


def status_line(world: BatchedSearchWorld, index: int = 0) -> str:
    """The default caption: step, targets found and team return of one world."""
    found = int(world.found[index].sum())
    return (
        f"step {int(world.t[index])}/{world.cfg.max_steps}   "
        f"targets {found}/{world.n_targets}   team return {float(world.team_return[index]):.1f}"
    )


def _font(size_px: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    """Pillow's default font at ``size_px`` pixels (its fixed bitmap font without FreeType)."""
    try:
        return ImageFont.load_default(size=size_px)
    except (TypeError, OSError):  # Pillow built without FreeType: fixed bitmap font
        return ImageFont.load_default()


def render_world(
    world: BatchedSearchWorld,
    index: int = 0,
    scale_px_per_m: float | None = None,
    show_coverage: bool = False,
    caption: str | None = None,
) -> np.ndarray:
    """Draw world ``index`` of a batched world as an RGB image, north up.

    :param world: the batched world (any ``n_worlds``; only world ``index`` is drawn).
    :param index: which world to draw.
    :param scale_px_per_m: pixels per metre of the area; None fits the longer side of the
        area to ``FIT_PX`` pixels.
    :param show_coverage: shade the cells swept by any drone's camera this episode; needs a
        world built with coverage memory (``track_coverage=True`` or the ``coverage`` feature).
    :param caption: a text line drawn under the area (e.g. ``status_line(world)``), or None.
    :returns: (H, W, 3) uint8 array.
    """
    cfg = world.cfg
    if scale_px_per_m is None:
        scale_px_per_m = FIT_PX / max(cfg.area_width_m, cfg.area_height_m)
    if not scale_px_per_m > 0:
        raise ValueError(f"scale_px_per_m must be > 0, got {scale_px_per_m}")
    if not 0 <= index < world.n_worlds:
        raise ValueError(f"index must be in [0, {world.n_worlds - 1}], got {index}")
    s = float(scale_px_per_m)
    area_w, area_h = cfg.area_width_m * s, cfg.area_height_m * s
    unit = max(area_w, area_h) / 100  # marker sizes follow the frame, not the metres
    font_px = max(8, min(16, round(3 * unit)))
    text_h = font_px + 8 if caption is not None else 0
    width = math.ceil(area_w) + 2 * _PAD_PX
    height = math.ceil(area_h) + 2 * _PAD_PX + text_h

    def px(x: float, y: float) -> tuple[float, float]:
        """Image coordinates of a world point (metres, y north)."""
        return _PAD_PX + x * s, _PAD_PX + (cfg.area_height_m - y) * s

    base = Image.new("RGB", (width, height), WHITE)
    overlay = Image.new("RGBA", (width, height), (0, 0, 0, 0))
    over = ImageDraw.Draw(overlay)

    if show_coverage:
        if world.coverage is None:
            raise ValueError(
                "show_coverage needs a world with coverage memory: build it with "
                "track_coverage=True or add 'coverage' to observation.features"
            )
        rows, cols = cfg.grid_shape
        swept = world.coverage[index].any(axis=0).reshape(rows, cols)
        cw, ch = cfg.area_width_m / cols, cfg.area_height_m / rows
        for r, c in zip(*np.nonzero(swept), strict=True):
            x0, y1 = px(c * cw, r * ch)
            x1, y0 = px((c + 1) * cw, (r + 1) * ch)
            over.rectangle((x0, y0, x1, y1), fill=COVERAGE_RGBA)

    pos, yaw, operative = world.pos[index], world.yaw[index], world.operative[index]
    rng_px = cfg.camera.range_m * s
    half_fov = cfg.camera.fov_deg / 2
    for d in np.nonzero(operative)[0]:
        cx, cy = px(*pos[d])
        box = (cx - rng_px, cy - rng_px, cx + rng_px, cy + rng_px)
        if half_fov >= 180:
            over.ellipse(box, fill=YELLOW_RGBA)
        else:
            # Pillow measures angles clockwise from east in image coordinates (y down), so a
            # world angle (counterclockwise, y up) is negated.
            centre = -math.degrees(float(yaw[d]))
            over.pieslice(box, centre - half_fov, centre + half_fov, fill=YELLOW_RGBA)
    # The camera sees past the walls, but the frame shows only the area.
    inside = (_PAD_PX, _PAD_PX, _PAD_PX + math.ceil(area_w), _PAD_PX + math.ceil(area_h))
    clip = overlay.crop(inside)
    base.paste(clip, inside[:2], clip)

    draw = ImageDraw.Draw(base)
    x0, y0 = px(0.0, cfg.area_height_m)
    x1, y1 = px(cfg.area_width_m, 0.0)
    draw.rectangle((x0, y0, x1, y1), outline=BLACK, width=2)

    motion = None if world.dynamics is None else world.dynamics.motion
    if motion is not None:
        trail = motion.trail_of(world, index)  # (L, T, 2), oldest first
        for k in range(world.n_targets):
            if len(trail) > 1:
                points = [px(float(x), float(y)) for x, y in trail[:, k]]
                draw.line(points, fill=TRAIL, width=max(1, round(unit / 3)))
    if world.dynamics is not None and world.dynamics.wind is not None:  # set or drawn
        _wind(draw, world.wind_mps[index], px(cfg.area_width_m, cfg.area_height_m), s, unit)

    target_r = max(3.0, unit)
    for (tx, ty), found in zip(world.targets[index], world.found[index], strict=True):
        cx, cy = px(tx, ty)
        draw.ellipse(
            (cx - target_r, cy - target_r, cx + target_r, cy + target_r),
            fill=RED if found else BLUE,
        )

    mark = max(4.0, 1.2 * unit)
    for i in range(world.n_drones):
        cx, cy = px(*pos[i])
        if world.failed[index, i]:  # failed in flight: an orange X
            w = max(2, round(unit / 2))
            draw.line((cx - mark, cy - mark, cx + mark, cy + mark), fill=ORANGE, width=w)
            draw.line((cx - mark, cy + mark, cx + mark, cy - mark), fill=ORANGE, width=w)
            continue
        if not operative[i]:  # crashed: a black square on the wall it crossed
            draw.rectangle((cx - mark, cy - mark, cx + mark, cy + mark), fill=BLACK)
            continue
        speed = float(world.speed[index, i])
        if speed > 1e-6:
            _arrow(draw, (cx, cy), float(world.heading[index, i]), 2.5 * speed * s, ARROW)
        w = max(2, round(unit / 2))
        draw.line((cx - mark, cy, cx + mark, cy), fill=GREEN, width=w)
        draw.line((cx, cy - mark, cx, cy + mark), fill=GREEN, width=w)

    if caption is not None:
        font = _font(font_px)
        while font_px > 6 and draw.textlength(caption, font=font) > width - 2 * _PAD_PX:
            font_px -= 1  # shrink to fit small frames
            font = _font(font_px)
        draw.text((_PAD_PX, height - text_h + 2), caption, fill=BLACK, font=font)
    return np.asarray(base, dtype=np.uint8)


def _wind(
    draw: ImageDraw.ImageDraw,
    wind_mps: np.ndarray,
    corner: tuple[float, float],
    scale_px_per_m: float,
    unit: float,
) -> None:
    """The wind as an arrow (10 s of drift, at most 10 m) and its speed, near ``corner``."""
    speed = float(np.hypot(*wind_mps))
    font = _font(max(8, min(14, round(2.5 * unit))))
    origin = (corner[0] - 14 * unit, corner[1] + 6 * unit)
    if speed > 1e-6:
        length = max(6.0, min(10.0, 10.0 * speed) * scale_px_per_m)
        angle = math.atan2(float(wind_mps[1]), float(wind_mps[0]))
        _arrow(draw, origin, angle, length, WIND)
    label = f"wind {speed:.2f} m/s"
    draw.text((origin[0] - 6 * unit, corner[1] + unit), label, fill=WIND, font=font)


def _arrow(
    draw: ImageDraw.ImageDraw,
    start: tuple[float, float],
    angle_rad: float,
    length_px: float,
    colour: tuple[int, int, int],
) -> None:
    """A line with a triangular head from ``start`` along a world angle (ccw from east)."""
    dx, dy = math.cos(angle_rad), -math.sin(angle_rad)  # image y points down
    end = (start[0] + dx * length_px, start[1] + dy * length_px)
    head = max(4.0, 0.35 * length_px)
    draw.line((start, end), fill=colour, width=max(1, round(head / 3)))
    left = (end[0] - head * (dx + 0.5 * dy), end[1] - head * (dy - 0.5 * dx))
    right = (end[0] - head * (dx - 0.5 * dy), end[1] - head * (dy + 0.5 * dx))
    draw.polygon((end, left, right), fill=colour)
