"""The scripted baselines: random, wall-avoiding (all four walls right), coordinated lawnmower."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dronesearch.agents.baselines import (
    BASELINES,
    LawnmowerPolicy,
    baseline_team,
    make_baseline,
    safe_wall_margin_m,
)
from dronesearch.agents.config import BaselinesConfig
from dronesearch.agents.rollout import play_episodes
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.observation import build_observations

PAPER = WorldConfig()
NOISELESS = {"noise": {"direction_std_rad": 0.0, "speed_std_mps": 0.0, "yaw_std_rad": 0.0}}
PARAMS = BaselinesConfig()


def obs_at(cfg: WorldConfig, positions: list[tuple[float, float]]) -> np.ndarray:
    """Observations (B, D) of drone 0 placed at each position in its own world."""
    world = BatchedSearchWorld(cfg, n_worlds=len(positions), seed=0)
    world.pos[:, 0] = positions
    return build_observations(world)[:, 0]


def test_random_is_uniform_and_seeded():
    policy = make_baseline("random", PAPER, PARAMS, drone=0, seed=1)
    obs = obs_at(PAPER, [(30.0, 20.0)] * 6000)
    counts = np.bincount(policy(obs, np.ones(6000, dtype=bool)), minlength=6)
    assert counts.size == 6 and np.all(np.abs(counts - 1000) < 150), counts
    again = make_baseline("random", PAPER, PARAMS, drone=0, seed=1)
    other = make_baseline("random", PAPER, PARAMS, drone=1, seed=1)
    first = make_baseline("random", PAPER, PARAMS, drone=0, seed=1)(obs[:50], np.ones(50, bool))
    assert np.array_equal(first, again(obs[:50], np.ones(50, bool)))
    assert not np.array_equal(first, other(obs[:50], np.ones(50, bool)))


@pytest.mark.parametrize(
    ("position", "away"),
    [((0.4, 20.0), 1), ((59.6, 20.0), 3), ((30.0, 0.4), 0), ((30.0, 44.6), 2)],
    ids=["west->east", "east->west", "south->north", "north->south"],
)
def test_wall_avoiding_moves_away_from_each_wall(position, away):
    policy = make_baseline("wall_avoiding", PAPER, PARAMS, drone=0, seed=0)
    acts = policy(obs_at(PAPER, [position] * 200), np.ones(200, dtype=bool))
    assert np.all(acts == away)


def test_wall_avoiding_picks_the_nearest_wall_and_is_random_elsewhere():
    policy = make_baseline("wall_avoiding", PAPER, PARAMS, drone=0, seed=0)
    corner = policy(obs_at(PAPER, [(0.3, 0.8)] * 50), np.ones(50, bool))
    assert np.all(corner == 1)  # west wall (0.3 m) is nearer than the south wall (0.8 m)
    free = policy(obs_at(PAPER, [(30.0, 20.0)] * 600), np.ones(600, bool))
    assert set(np.unique(free)) == set(range(6))
    margin = BaselinesConfig(wall_margin_m=3.0)
    wide = make_baseline("wall_avoiding", PAPER, margin, drone=0, seed=0)
    assert np.all(wide(obs_at(PAPER, [(2.5, 20.0)] * 50), np.ones(50, bool)) == 1)


def test_wall_avoiding_never_crashes_without_noise():
    cfg = WorldConfig(**NOISELESS)
    out = play_episodes(cfg, baseline_team("wall_avoiding", cfg, PARAMS, seed=0), 200, 100, seed=3)
    assert out["crashes"].sum() == 0
    # The same episodes with the random baseline do crash: the test can fail.
    rand = play_episodes(cfg, baseline_team("random", cfg, PARAMS, seed=0), 200, 100, seed=3)
    assert rand["crashes"].sum() > 100


def plan_bound(policy: LawnmowerPolicy, cfg: WorldConfig) -> float:
    """Steps of one round of a drone's plan, from its waypoints: Manhattan distance between
    them plus the yaw steps of each turn (taken the long way when over 90 degrees), plus one
    step of rounding per leg."""
    x, y, yaw = (
        cfg.start_margin_m,
        cfg.start_margin_m,
        math.atan2(cfg.area_height_m, cfg.area_width_m),
    )
    steps = 0.0
    for wx, wy, wyaw in policy.waypoints:
        steps += abs(wx - x) + abs(wy - y) + 1
        turn = abs((wyaw - yaw + math.pi) % (2 * math.pi) - math.pi)
        steps += math.ceil((turn if turn <= math.pi / 2 else 2 * math.pi - turn) / math.radians(30))
        x, y, yaw = wx, wy, wyaw
    return steps


@pytest.mark.parametrize(
    "world",
    [
        {},
        {"n_drones": 2},
        {"n_drones": 5},
        {"area_width_m": 20, "area_height_m": 30, "max_steps": 200},
    ],
    ids=["paper", "2 drones", "5 drones", "tall area"],
)
def test_sweep_finds_every_target_in_a_noiseless_world_in_the_planned_time(world):
    cfg = WorldConfig(**world, **NOISELESS, camera={"p_miss": 0.0}, n_targets=10)
    team = baseline_team("lawnmower", cfg, PARAMS, seed=0)
    bound = max(plan_bound(p, cfg) for p in team.policies)
    out = play_episodes(cfg, team, 100, 100, seed=7)
    assert out["success"].all()
    assert out["crashes"].sum() == 0
    assert out["steps"].max() <= bound, (out["steps"].max(), bound)


@pytest.mark.parametrize("n_drones", [1, 2, 3, 4, 6])
@pytest.mark.parametrize("shape", [(60.0, 45.0), (30.0, 50.0)])
def test_sweep_strips_cover_the_whole_area(n_drones, shape):
    w, h = shape
    cfg = WorldConfig(area_width_m=w, area_height_m=h, n_drones=n_drones)
    tol, r = PARAMS.sweep_lateral_tolerance_m, cfg.camera.range_m
    intervals = []
    for i in range(n_drones):
        p = LawnmowerPolicy(cfg, PARAMS, i, n_drones)
        for v, facing in p.lines:
            assert PARAMS.sweep_wall_margin_m <= v <= p.v_len - PARAMS.sweep_wall_margin_m
            # what the pass sees for sure, with lateral drift up to the tolerance
            intervals.append((v + tol, v + r - tol) if facing > 0 else (v - r + tol, v - tol))
    reach = 0.0
    for lo, hi in sorted(intervals):
        assert lo <= reach + 1e-9, f"gap at {reach:.2f} m across the bands"
        reach = max(reach, hi)
    assert reach >= min(w, h)  # the bands run along the long side


def test_safe_margin_follows_the_world():
    assert safe_wall_margin_m(PAPER, PARAMS.safe_wall_sigmas) == pytest.approx(1.6)
    assert safe_wall_margin_m(WorldConfig(**NOISELESS), 6.0) == pytest.approx(1.0)  # one step
    fast = WorldConfig(speed_mps=2.0, dt_s=0.5, noise={"speed_std_mps": 0.5})
    assert safe_wall_margin_m(fast, 4.0) == pytest.approx(0.5 * (2.0 + 4 * 0.5))
    safe = make_baseline("wall_avoiding_safe", PAPER, PARAMS, drone=0, seed=0)
    assert np.all(safe(obs_at(PAPER, [(1.5, 20.0)] * 50), np.ones(50, bool)) == 1)  # 1.5 < 1.6
    wide = BaselinesConfig(safe_wall_sigmas=100.0)  # 11 m: beyond the 10 m observation cap
    with pytest.raises(ValueError, match="wall_distance_cap_m"):
        make_baseline("wall_avoiding_safe", PAPER, wide, drone=0, seed=0)


def test_wall_avoiding_safe_never_crashes_where_wall_avoiding_does():
    """200 episodes of the paper's world (noise on): the safe margin (6 sigmas) never crashes;
    the original 1 m margin crashes about 1.1 times per episode on the same episodes. (A
    one-off check of 10,000 episodes: no crash at 4 or 6 sigmas, 12 at 3 sigmas.)"""
    safe = play_episodes(PAPER, baseline_team("wall_avoiding_safe", PAPER, PARAMS, 0), 200, 100, 1)
    assert safe["crashes"].sum() == 0
    orig = play_episodes(PAPER, baseline_team("wall_avoiding", PAPER, PARAMS, 0), 200, 100, 1)
    assert orig["crashes"].mean() > 0.5


def test_sweep_is_near_optimal_with_noise():
    out = play_episodes(PAPER, baseline_team("lawnmower", PAPER, PARAMS, seed=0), 100, 100, seed=11)
    assert out["crashes"].sum() == 0
    assert out["success"].mean() >= 0.98
    assert out["team_return"].mean() >= 2600  # the bound is 2700 - 0.3 n


def test_sweep_plans_inside_a_geofence():
    # With its 1 m margin the lawnmower would wait for ever at a pass end the fence refuses.
    fenced = PAPER.model_copy(update={"geofence_m": 1.6})
    out = play_episodes(
        fenced, baseline_team("lawnmower", fenced, PARAMS, seed=0), 100, 100, seed=11
    )
    assert out["success"].mean() >= 0.98
    assert out["team_return"].mean() >= 2600


@pytest.mark.parametrize("name", BASELINES)
def test_baselines_need_the_paper_features(name):
    cfg = WorldConfig(observation={"features": ["coverage"]})
    with pytest.raises(ValueError, match="paper"):
        make_baseline(name, cfg, PARAMS, drone=0, seed=0)


def test_unknown_baseline():
    with pytest.raises(ValueError, match="unknown baseline 'greedy'"):
        make_baseline("greedy", PAPER, PARAMS, drone=0, seed=0)
