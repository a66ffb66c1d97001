"""The order of a lawnmower's passes under a target prior (the ``prior_lawnmower`` baseline).

A drone of the lawnmower (``agents.lawnmower.LawnmowerPolicy``) sweeps its band in passes,
each responsible for one strip of the band the whole length of the area. ``order_passes``
puts the heaviest strips (by the prior's mass, ``world.targets_prior``) first, but only if
that finds a target of the band sooner on average than the lawnmower's own order (nearest
strip first): a heavy strip whose mass lies at the far end of a pass flown the other way can
be reached later by flying it first. The average is over the prior mass of the band's
coverage cells, each reached when the drone passes it, travel between passes and half-turns
of the camera included (``expected_steps``). Equal masses keep the lawnmower's order, so on a
uniform prior the plan is the lawnmower's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dronesearch.envs.config import WorldConfig


@dataclass(frozen=True)
class Pass:
    """One pass of a drone's band, in the band's frame (u along the passes, v across)."""

    line: float
    """v of the pass line, metres."""
    facing: int
    """+1: the camera looks to +v, -1: to -v."""
    strip: tuple[float, float]
    """The strip of the band the pass is responsible for, [low, high] in v, metres."""


@dataclass(frozen=True)
class Geometry:
    """What the time of a plan depends on: the band's frame and the drone's speed."""

    masses_vu: np.ndarray
    """(v cells, u cells) prior mass of the coverage cells, in the band's frame."""
    u_len: float
    v_len: float
    ends: tuple[float, float]
    """u of the pass ends (the first pass runs from ``ends[0]`` to ``ends[1]``)."""
    start_uv: tuple[float, float]
    """Where the drone starts, metres."""
    step_m: float
    """Distance flown in one step, metres."""
    half_turn_steps: float
    """Hover steps of a 180 degree camera turn (between passes looking opposite ways)."""


def strip_masses(geo: Geometry, strip: tuple[float, float]) -> np.ndarray:
    """(u cells,) the prior mass of the strip ``strip`` (in v) along u."""
    n_v = geo.masses_vu.shape[0]
    edges = np.linspace(0.0, geo.v_len, n_v + 1)
    overlap = np.minimum(edges[1:], strip[1]) - np.maximum(edges[:-1], strip[0])
    share = np.clip(overlap, 0.0, None) / (geo.v_len / n_v)
    return np.asarray(share @ geo.masses_vu)


def expected_steps(geo: Geometry, passes: list[Pass], order: list[int]) -> float:
    """Mass-weighted steps until the band's coverage cells are passed, flying ``order``.

    Passes alternate direction from ``ends[0]``; a cell is reached when the drone passes its
    centre's u on the pass of its strip. Unnormalised (a sum over the band's mass).
    """
    n_u = geo.masses_vu.shape[1]
    centres = (np.arange(n_u) + 0.5) * geo.u_len / n_u
    (u, v), t, total, facing = geo.start_uv, 0.0, 0.0, None
    for k, j in enumerate(order):
        p = passes[j]
        start, end = (geo.ends[0], geo.ends[1]) if k % 2 == 0 else (geo.ends[1], geo.ends[0])
        t += (abs(start - u) + abs(p.line - v)) / geo.step_m
        if facing is not None and p.facing != facing:
            t += geo.half_turn_steps
        along = np.abs(np.clip(centres, min(start, end), max(start, end)) - start)
        total += float(strip_masses(geo, p.strip) @ (t + along / geo.step_m))
        t += abs(end - start) / geo.step_m
        u, v, facing = end, p.line, p.facing
    return total


def order_passes(geo: Geometry, passes: list[Pass]) -> list[int]:
    """Indices of ``passes`` (in the lawnmower's order) in the order to fly them.

    Heaviest strip first (masses rounded, so equal strips keep their order), if that finds
    a target sooner on average than the lawnmower's order; else the lawnmower's.
    """
    own = list(range(len(passes)))
    mass = [round(float(strip_masses(geo, p.strip).sum()), 9) for p in passes]
    heavy = sorted(own, key=lambda j: -mass[j])
    if heavy == own:
        return own
    better = expected_steps(geo, passes, heavy) < expected_steps(geo, passes, own) * (1 - 1e-9)
    return heavy if better else own


def band_geometry(
    world: WorldConfig, drone: int, ends: tuple[float, float], masses: np.ndarray | None = None
) -> Geometry:
    """The lawnmower's frame for ``order_passes``: u along the long side of the area.

    The drone's start is the world's (``start``: corner or edge); a ``random`` start is
    taken at the middle of the area, where it is on average. ``masses``: the (rows, cols)
    prior of one world (drawn per episode, ``world.episode_draws``); by default the config's.
    """
    w, h, n = world.area_width_m, world.area_height_m, world.n_drones
    margin, transposed = world.start_margin_m, h > w
    x, y = w / 2, h / 2
    if world.start == "corner":
        x, y = margin, margin
    elif world.start == "edge":
        x = float(np.linspace(margin, w - margin, n + 2)[1:-1][drone]) if n > 1 else w / 2
        y = margin
    masses = world.prior_masses() if masses is None else masses  # rows along y
    return Geometry(
        masses_vu=masses.T if transposed else masses,
        u_len=h if transposed else w,
        v_len=w if transposed else h,
        ends=ends,
        start_uv=(y, x) if transposed else (x, y),
        step_m=world.speed_mps * world.dt_s,
        half_turn_steps=float(math.ceil(180.0 / world.yaw_step_deg - 1e-9)),
    )
