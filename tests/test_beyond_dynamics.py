"""Beyond the paper: moving targets, wind and drone failures in the batched core."""

from __future__ import annotations

import numpy as np
import pytest

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.dynamics import TRAIL_STEPS, fold_into

NORTH, EAST, SOUTH, WEST, YAW_LEFT, YAW_RIGHT = range(6)
QUIET = {
    "noise": {"direction_std_rad": 0.0, "speed_std_mps": 0.0, "yaw_std_rad": 0.0},
    "camera": {"p_miss": 0.0, "range_noise_std_m": 0.0, "bearing_noise_std_deg": 0.0},
}


def world(b: int = 1, seed: int = 0, autoreset: bool = False, **fields) -> BatchedSearchWorld:
    return BatchedSearchWorld(WorldConfig(**fields), b, seed=seed, autoreset=autoreset)


def hover(w: BatchedSearchWorld, steps: int = 1):
    res = None
    for _ in range(steps):
        res = w.step(np.full((w.n_worlds, w.n_drones), YAW_LEFT))
    return res


# ------------------------------------------------------------------------------ defaults
def test_every_option_is_off_by_default_and_the_core_builds_nothing():
    cfg = WorldConfig()
    assert not cfg.targets_motion.enabled and not cfg.wind.enabled and not cfg.failures.enabled
    assert not cfg.dynamic
    w = BatchedSearchWorld(cfg, 2, seed=0)
    assert w.dynamics is None and w.targets_at_detection is None
    res = hover(w)
    assert res.failed is None and res.lost is res.crashed
    assert not w.failed.any() and np.array_equal(w.wind_mps, np.zeros((2, 2)))


def test_an_option_leaves_the_paper_streams_alone():
    """Moving targets do not shift the drones' noise: same actions, same drone flights."""
    rng = np.random.default_rng(0)
    actions = rng.integers(0, 4, size=(50, 8, 3))
    still = world(8, seed=3, max_steps=900)
    moving = world(8, seed=3, targets_motion={"model": "random_walk", "speed_mps": 0.5})
    assert np.array_equal(still.targets, moving.targets)  # the layout stream too
    for a in actions:
        still.step(a)
        moving.step(a)
        assert np.array_equal(still.pos, moving.pos) and np.array_equal(still.yaw, moving.yaw)
    assert not np.array_equal(still.targets, moving.targets)


@pytest.mark.parametrize(
    "option",
    [
        {"targets_motion": {"model": "random_walk", "speed_mps": 0.2}},
        {"targets_motion": {"model": "bounce", "speed_mps": 0.2}},
        {"wind": {"velocity_mps": [0.1, 0.2], "gust_std_mps": 0.3}},
        {"failures": {"probability_per_step": 0.01, "scheduled": [{"drone": 1, "step": 5}]}},
    ],
)
def test_dynamic_worlds_replay_with_a_seed_and_do_not_depend_on_the_actions(option):
    def run(seed: int, action_seed: int) -> list[np.ndarray]:
        w = world(16, seed=seed, autoreset=True, max_steps=60, **option)
        rng = np.random.default_rng(action_seed)
        out = []
        for _ in range(120):
            w.step(rng.integers(0, 6, size=(16, 3)))
            out += [w.pos.copy(), w.targets.copy(), w.wind_mps.copy(), w.failed.copy()]
        return out

    a, b = run(7, 0), run(7, 0)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not all(np.array_equal(x, y) for x, y in zip(a, run(8, 0), strict=True))


@pytest.mark.parametrize("model", ["random_walk", "bounce"])
def test_target_motion_is_the_same_whatever_the_team_does(model):
    def targets(action: int) -> list[np.ndarray]:
        w = world(16, seed=7, targets_motion={"model": model, "speed_mps": 0.3})
        out = []
        for _ in range(100):
            w.step(np.full((16, 3), action))  # turning in place: nobody crashes
            out.append(w.targets.copy())
        return out

    assert all(np.array_equal(x, y) for x, y in zip(targets(4), targets(5), strict=True))


# ------------------------------------------------------------------------- moving targets
def test_fold_reflects_at_the_walls_any_number_of_times():
    size = np.array([10.0, 5.0])
    x, flipped = fold_into(np.array([[11.0, -1.0], [25.0, 4.0]]), size)
    assert np.allclose(x, [[9.0, 1.0], [5.0, 4.0]])
    assert flipped.tolist() == [[True, True], [False, False]]


def test_bounce_keeps_its_velocity_and_reflects_at_the_wall():
    w = world(n_targets=1, targets_motion={"model": "bounce", "speed_mps": 1.0})
    w.targets[0, 0] = [58.5, 20.0]
    w.dynamics.motion.velocity[0, 0] = [1.0, 0.0]
    hover(w)
    assert np.allclose(w.targets[0, 0], [59.5, 20.0])
    hover(w)  # 60.5 reflects to 59.5, now heading west
    assert np.allclose(w.targets[0, 0], [59.5, 20.0])
    assert np.allclose(w.dynamics.motion.velocity[0, 0], [-1.0, 0.0])
    hover(w)
    assert np.allclose(w.targets[0, 0], [58.5, 20.0])


def test_random_walk_steps_at_its_speed_and_stays_in_the_area():
    w = world(64, n_targets=4, targets_motion={"model": "random_walk", "speed_mps": 0.7})
    w.targets[:] = np.array([30.0, 22.0], dtype=np.float32)
    before = w.targets.copy()
    hover(w)
    step = np.linalg.norm(w.targets - before, axis=-1)
    assert np.allclose(step, 0.7, atol=1e-5)
    headings = np.arctan2(*(w.targets - before).reshape(-1, 2).T[::-1])
    assert headings.std() > 1.5  # uniform directions (std pi / sqrt(3) = 1.81)
    for _ in range(300):
        hover(w)
        assert (w.targets >= 0).all() and (w.targets[..., 0] <= 60).all()
        assert (w.targets[..., 1] <= 45).all()


def test_a_moving_target_counts_once_and_both_localisation_errors_are_reported():
    cfg = {**QUIET, "n_drones": 1, "n_targets": 2, "max_steps": 30}
    cfg["targets_motion"] = {"model": "bounce", "speed_mps": 0.5}
    w = world(**cfg)
    w.pos[0, 0] = [10.0, 10.0]
    w.yaw[0, 0] = w.yaw_cs[0, 0, 0] = 0.0
    w.yaw_cs[:, 0, 0] = [1.0, 0.0]
    w.targets[0] = [[14.0, 10.0], [55.0, 40.0]]
    w.dynamics.motion.velocity[0] = [[0.0, 1.0], [0.0, -1.0]]
    total = 0.0
    for _ in range(30):
        res = hover(w)  # hovering with the camera east: the first target walks out of view
        total += res.shared[0]
    assert total == 900.0  # found once, although it stayed in view for a few steps
    stats = w.episode_stats(np.array([0]))
    assert stats["targets_found"][0] == 1
    assert stats["localisation_error_m"][0] == pytest.approx(0.0, abs=1e-4)
    # 0.5 m/s for 29 steps after its detection on the first step
    assert stats["localisation_error_end_m"][0] == pytest.approx(14.5, abs=1e-3)


def test_static_targets_report_one_localisation_error_twice():
    w = world(4, seed=2, autoreset=True, n_drones=3)
    rng = np.random.default_rng(0)
    for _ in range(900):
        res = w.step(rng.integers(0, 6, size=(4, 3)))
        if res.episodes:
            ep = res.episodes
            same = np.isnan(ep["localisation_error_m"]) == np.isnan(ep["localisation_error_end_m"])
            assert same.all()
            assert np.array_equal(
                np.nan_to_num(ep["localisation_error_m"]),
                np.nan_to_num(ep["localisation_error_end_m"]),
            )


def test_the_trail_keeps_the_last_positions_for_rendering():
    w = world(2, targets_motion={"model": "random_walk", "speed_mps": 1.0})
    seen = [w.targets[1].copy()]
    for _ in range(TRAIL_STEPS + 5):
        hover(w)
        seen.append(w.targets[1].copy())
    trail = w.dynamics.motion.trail_of(w, 1)
    assert trail.shape == (TRAIL_STEPS, w.n_targets, 2)
    assert np.array_equal(trail, np.array(seen[-TRAIL_STEPS:]))
    w.reset_worlds(np.array([1]))
    assert w.dynamics.motion.trail_of(w, 1).shape == (1, w.n_targets, 2)


# ------------------------------------------------------------------------------- wind
def test_wind_blows_a_hovering_drone_out_of_the_area_and_that_is_a_crash():
    w = world(**QUIET, n_drones=1, n_targets=1, wind={"velocity_mps": [-0.3, 0.1]})
    w.pos[0, 0] = [1.0, 20.0]
    start = w.pos[0, 0].copy()
    hover(w)
    assert np.allclose(w.pos[0, 0], start + np.array([-0.3, 0.1]), atol=1e-6)
    res = hover(w, 2)  # 0.1 m left: the next step takes it out
    assert w.operative[0, 0] and res.failed is None
    res = hover(w)
    assert res.crashed[0, 0] and not w.operative[0, 0] and not w.failed[0, 0]
    assert res.terminated[0] and res.episodes["crashes"][0] == 1
    assert res.episodes["failures"][0] == 0


def test_wind_adds_to_a_move_and_stops_with_the_drone():
    w = world(**QUIET, n_drones=2, n_targets=1, wind={"velocity_mps": [0.2, 0.0]})
    w.pos[0] = [[10.0, 10.0], [59.9, 10.0]]
    w.step(np.array([[NORTH, EAST]]))
    assert np.allclose(w.pos[0, 0], [10.2, 11.0], atol=1e-6)
    assert not w.operative[0, 1]  # blown through the east wall
    crashed_at = w.pos[0, 1].copy()
    w.step(np.array([[NORTH, EAST]]))
    assert np.array_equal(w.pos[0, 1], crashed_at)  # an inoperative drone does not drift


def test_gusts_are_an_ornstein_uhlenbeck_process_with_the_configured_statistics():
    tau, std = 5.0, 0.4
    w = world(
        4000,
        seed=1,
        wind={"velocity_mps": [0.3, 0.0], "gust_std_mps": std, "gust_time_constant_s": tau},
    )
    first = w.wind_mps.astype(np.float64) - [0.3, 0.0]
    assert abs(first.std() - std) < 0.03 and abs(first.mean()) < 0.03  # stationary at reset
    hover(w)
    second = w.wind_mps.astype(np.float64) - [0.3, 0.0]
    corr = np.corrcoef(first[:, 0], second[:, 0])[0, 1]
    assert corr == pytest.approx(np.exp(-1.0 / tau), abs=0.03)
    assert abs(second.std() - std) < 0.03


# ----------------------------------------------------------------------------- failures
@pytest.mark.parametrize("penalty", [False, True])
def test_a_scheduled_failure_takes_the_drone_down_on_its_step(penalty):
    cfg = {**QUIET, "n_drones": 2, "n_targets": 1, "max_steps": 100}
    cfg["failures"] = {"scheduled": [{"drone": 0, "step": 50}], "crash_penalty": penalty}
    w = world(**cfg)
    for _ in range(49):
        res = hover(w)
        assert res.failed is None and w.operative[0].all()
    before = w.drone_returns[0].copy()
    res = hover(w)
    assert res.failed is not None and res.failed[0].tolist() == [True, False]
    assert res.lost[0].tolist() == [True, False] and not res.crashed.any()
    assert w.failed[0].tolist() == [True, False] and not w.operative[0, 0]
    assert res.acted[0, 0]  # it flew this step: its transition counts, as a crash's does
    assert res.rewards[0, 0] == pytest.approx(-0.1 - (500.0 if penalty else 0.0))
    res = hover(w)
    assert res.rewards[0, 0] == 0.0 and not res.acted[0, 0]
    assert w.drone_returns[0, 1] == pytest.approx(before[1] - 0.2)
    stats = w.episode_stats(np.array([0]))
    assert stats["failures"][0] == 1 and stats["crashes"][0] == 0
    expected = -0.1 * 50 - 0.1 * 51 - (500.0 if penalty else 0.0)
    assert stats["team_return"][0] == pytest.approx(expected)


def test_a_failing_drone_does_not_see_on_its_failure_step():
    cfg = {**QUIET, "n_drones": 1, "n_targets": 1}
    cfg["failures"] = {"scheduled": [{"drone": 0, "step": 1}]}
    w = world(**cfg)
    w.pos[0, 0] = [10.0, 10.0]
    w.yaw_cs[:, 0, 0] = [1.0, 0.0]
    w.targets[0, 0] = [14.0, 10.0]  # in view
    res = hover(w)
    assert res.failed[0, 0] and not w.found.any()
    assert res.terminated[0]  # the whole team is down
    assert res.episodes["failures"][0] == 1 and res.episodes["targets_found"][0] == 0


def test_failures_per_step_happen_at_the_configured_rate_and_reset_with_the_episode():
    p = 0.02
    w = world(5000, seed=4, autoreset=True, failures={"probability_per_step": p})
    res = hover(w)
    rate = res.failed.mean()
    assert rate == pytest.approx(p, abs=4 * np.sqrt(p * (1 - p) / res.failed.size))
    assert (w.failures == res.failed.sum(axis=1)).all()
    w.reset_worlds(np.arange(10))
    assert not w.failed[:10].any() and (w.failures[:10] == 0).all()
    assert w.operative[:10].all()
