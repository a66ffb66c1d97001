"""Crashes, rewards, episode ends, auto-reset, freezing, determinism and action validation."""

from __future__ import annotations

import hashlib
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld

NORTH, EAST, SOUTH, WEST, YAW_LEFT, YAW_RIGHT = range(6)
QUIET = {
    "noise": {"direction_std_rad": 0.0, "speed_std_mps": 0.0, "yaw_std_rad": 0.0},
    "camera": {"p_miss": 0.0},
}


def quiet_world(b: int = 1, autoreset: bool = False, **fields) -> BatchedSearchWorld:
    cfg = WorldConfig(**QUIET, **fields)
    return BatchedSearchWorld(cfg, b, seed=0, autoreset=autoreset)


def put(w: BatchedSearchWorld, pos, yaw_deg=0.0, targets=None) -> None:
    w.pos[:] = np.asarray(pos, dtype=np.float32)
    w.yaw[:] = np.deg2rad(yaw_deg)
    w.targets[:] = np.asarray(targets if targets is not None else [[59.0, 44.0]] * w.n_targets)


# --------------------------------------------------------------------------------- crash
def test_crash_costs_500_on_the_crash_step_and_nothing_afterwards():
    w = quiet_world(n_drones=2, n_targets=1)
    put(w, [[[0.5, 20.0], [30.0, 20.0]]], 90.0)
    r = w.step(np.array([[WEST, YAW_LEFT]]))
    assert r.crashed.tolist() == [[True, False]]
    assert r.rewards[0].tolist() == pytest.approx([-500.1, -0.1])
    assert r.acted.tolist() == [[True, True]]
    assert not w.operative[0, 0] and w.speed[0, 0] == 0.0
    frozen = w.pos[0, 0].copy()
    for _ in range(3):
        r = w.step(np.array([[EAST, YAW_LEFT]]))
        assert r.rewards[0, 0] == 0.0 and not r.acted[0, 0] and not r.crashed[0, 0]
        assert r.rewards[0, 1] == pytest.approx(-0.1)
    assert np.array_equal(w.pos[0, 0], frozen)
    assert w.crashes[0] == 1
    assert w.team_return[0] == pytest.approx(-500 - 0.1 * 2 - 0.1 * 3)


def test_inoperative_drone_neither_moves_nor_detects_nor_shares():
    w = quiet_world(n_drones=2, n_targets=2)
    put(w, [[[0.5, 20.0], [50.0, 5.0]]], [[180.0, -90.0]])
    w.step(np.array([[WEST, YAW_LEFT]]))  # drone 0 crashes at x = -0.5
    w.yaw[0, 0] = 0.0
    w.targets[0, 0] = [5.0, 20.0]  # in front of the crashed drone's camera
    yaw = w.yaw[0, 0]
    r = w.step(np.array([[YAW_LEFT, YAW_LEFT]]))
    assert not w.found[0, 0] and w.yaw[0, 0] == yaw
    # Drone 1 then finds target 1: the shared +900 goes to drone 1 only.
    w.targets[0, 1] = [50.0, 8.0]
    w.yaw[0, 1] = np.deg2rad(60.0)
    r = w.step(np.array([[YAW_LEFT, YAW_LEFT]]))
    assert w.found[0, 1]
    assert r.shared[0] == 900.0
    assert r.rewards[0].tolist() == pytest.approx([0.0, 899.9])


# --------------------------------------------------------------------------- episode end
def test_all_targets_found_terminates():
    w = quiet_world(n_drones=1, n_targets=1)
    put(w, [[[20.0, 20.0]]], -30.0, [[25.0, 20.0]])
    r = w.step(np.array([[YAW_LEFT]]))
    assert r.terminated[0] and not r.truncated[0]
    assert r.episodes["success"].tolist() == [True]
    assert r.episodes["team_return"] == pytest.approx([900 - 0.1])


def test_all_drones_crashed_terminates():
    w = quiet_world(n_drones=2, n_targets=1)
    put(w, [[[0.5, 20.0], [59.5, 20.0]]])
    r = w.step(np.array([[WEST, YAW_LEFT]]))
    assert not r.done[0]
    r = w.step(np.array([[YAW_LEFT, EAST]]))
    assert r.terminated[0] and not r.truncated[0]
    assert r.episodes["crashes"].tolist() == [2]
    assert r.episodes["success"].tolist() == [False]


def test_step_limit_truncates_and_does_not_terminate():
    w = quiet_world(n_drones=2, n_targets=1, max_steps=5)
    for t in range(5):
        r = w.step(np.array([[YAW_LEFT, YAW_RIGHT]]))
        assert r.truncated[0] == (t == 4)
        assert not r.terminated[0]
    assert r.episodes["steps"].tolist() == [5]
    assert r.episodes["team_return"] == pytest.approx([-0.1 * 2 * 5])


# -------------------------------------------------------------------------------- return
def test_team_return_identity_over_random_episodes():
    cfg = WorldConfig(area_width_m=25.0, area_height_m=20.0, max_steps=120, camera={"range_m": 8.0})
    w = BatchedSearchWorld(cfg, 64, seed=1)
    rng = np.random.default_rng(1)
    acted_steps = np.zeros(64)
    shared_sum = np.zeros(64)
    individual_sum = np.zeros(64)
    drone_sum = np.zeros((64, cfg.n_drones))
    checked = 0
    for _ in range(400):
        r = w.step(rng.choice(6, size=(64, 3), p=[0.15] * 4 + [0.2, 0.2]))
        acted_steps += r.acted.sum(axis=1)
        shared_sum += r.shared
        individual_sum += (r.rewards - r.shared[:, None] * r.acted).sum(axis=1)
        drone_sum += r.rewards
        for k, wi in enumerate(r.episodes.get("world", [])):
            e = {key: v[k] for key, v in r.episodes.items()}
            paper = 900 * e["targets_found"] - 0.1 * acted_steps[wi] - 500 * e["crashes"]
            assert e["team_return"] == pytest.approx(paper, abs=1e-6)
            assert e["team_return"] == pytest.approx(individual_sum[wi] + shared_sum[wi])
            assert e["drone_returns"] == pytest.approx(drone_sum[wi])
            acted_steps[wi] = shared_sum[wi] = individual_sum[wi] = 0.0
            drone_sum[wi] = 0.0
            checked += 1
    assert checked > 100


# ---------------------------------------------------------------------------- auto-reset
def test_autoreset_keeps_the_final_observation_and_reports_the_episode():
    cfg = WorldConfig(max_steps=7, observation={"features": ["paper", "time"]})
    w = BatchedSearchWorld(cfg, 4, seed=2)
    for _ in range(6):
        r = w.step(np.full((4, 3), YAW_LEFT))
        assert not r.done.any()
    r = w.step(np.full((4, 3), EAST))
    assert r.truncated.all()
    assert r.episodes["world"].tolist() == [0, 1, 2, 3]
    assert r.episodes["steps"].tolist() == [7] * 4
    assert not np.array_equal(r.final_obs, r.obs)
    assert np.all(r.final_obs[..., -1] == 0.0)  # battery used up
    assert np.all(r.obs[..., -1] == 1.0)  # the fresh episode
    fresh = BatchedSearchWorld(cfg, 4, seed=2).reset(seed=2)
    assert np.allclose(r.obs[..., :2], fresh[..., :2])  # back at the start corner
    assert np.all(w.t == 0) and np.all(w.team_return == 0)


def test_without_autoreset_an_ended_world_freezes_until_reset():
    w = quiet_world(b=2, n_drones=1, n_targets=1, max_steps=50)
    put(w, [[[20.0, 20.0]], [[40.0, 20.0]]], -30.0, [[[25.0, 20.0]], [[1.0, 1.0]]])
    r = w.step(np.array([[YAW_LEFT], [YAW_LEFT]]))
    assert r.done.tolist() == [True, False] and w.ended.tolist() == [True, False]
    state = (w.pos.copy(), w.yaw.copy(), w.t.copy(), w.team_return.copy())
    for _ in range(3):
        r = w.step(np.array([[EAST], [EAST]]))
        assert not r.acted[0].any() and r.rewards[0, 0] == 0.0 and not r.done[0]
        assert r.episodes == {} or 0 not in r.episodes["world"]
    assert np.array_equal(w.pos[0], state[0][0]) and w.yaw[0, 0] == state[1][0, 0]
    assert w.t[0] == state[2][0] and w.team_return[0] == state[3][0]
    assert w.t[1] == 4
    w.reset()
    assert not w.ended.any() and np.all(w.t == 0)


# ------------------------------------------------------------------------- determinism
ROLLOUT = textwrap.dedent(
    """
    import hashlib, sys
    import numpy as np
    from dronesearch.envs.config import WorldConfig
    from dronesearch.envs.core import BatchedSearchWorld
    cfg = WorldConfig(observation={"features": ["paper", "time", "coverage"]})
    w = BatchedSearchWorld(cfg, 4, seed=int(sys.argv[1]))
    acts = np.random.default_rng(0).integers(0, 6, size=(1000, 4, 3))
    h = hashlib.sha256(w.reset(seed=int(sys.argv[1])).tobytes())
    for a in acts:
        r = w.step(a)
        h.update(r.obs.tobytes()); h.update(r.rewards.tobytes()); h.update(w.estimates.tobytes())
    print(h.hexdigest())
    """
)


def rollout_hash(seed: int) -> str:
    out = subprocess.run(
        [sys.executable, "-c", ROLLOUT, str(seed)], capture_output=True, text=True, check=True
    )
    return out.stdout.strip()


def test_same_seed_gives_identical_rollouts_in_two_processes():
    first, second = rollout_hash(7), rollout_hash(7)
    assert len(first) == 64 and first == second
    assert rollout_hash(8) != first


def test_reset_with_the_seed_replays_the_same_episode():
    w = BatchedSearchWorld(WorldConfig(), 3, seed=5)
    acts = np.random.default_rng(3).integers(0, 6, size=(50, 3, 3))
    runs = []
    for _ in range(2):
        h = hashlib.sha256(w.reset(seed=5).tobytes())
        for a in acts:
            h.update(w.step(a).obs.tobytes())
        runs.append(h.hexdigest())
    assert runs[0] == runs[1]


def test_noise_does_not_depend_on_the_actions():
    """Fixed-size draws: two policies on one seed meet the same targets and noise."""
    cfg = WorldConfig(n_drones=1, n_targets=1)
    a, b = BatchedSearchWorld(cfg, 8, seed=9), BatchedSearchWorld(cfg, 8, seed=9)
    a.step(np.full((8, 1), NORTH))
    b.step(np.full((8, 1), YAW_LEFT))
    assert np.array_equal(a.targets, b.targets)
    a.step(np.full((8, 1), EAST))
    b.step(np.full((8, 1), EAST))
    assert np.allclose(a.speed, b.speed) and np.allclose(a.heading, b.heading)


# --------------------------------------------------------------------- action validation
@pytest.mark.parametrize(
    ("actions", "fragment"),
    [
        ([[0, 6, 1]], "drone_1 in world 0 is 6"),
        ([[0, 1, -1]], "drone_2 in world 0 is -1"),
        ([[0, np.nan, 1]], "drone_1 in world 0 is nan"),
        ([[1.5, 0, 1]], "drone_0 in world 0 is 1.5"),
        ([["north", "east", "west"]], "drone_0 in world 0 is 'north'"),
        ([[True, False, True]], "drone_0 in world 0 is True"),
        (np.array([[0, None, 1]], dtype=object), "drone_1 in world 0 is None"),
        (np.array([[0, 9, 1]], dtype=object), "drone_1 in world 0 is 9"),
    ],
)
def test_bad_actions_raise_naming_the_drone_and_the_value(actions, fragment):
    w = BatchedSearchWorld(WorldConfig(), 1, seed=0)
    with pytest.raises(ValueError, match=r"allowed: integers 0\.\.5") as err:
        w.step(np.array(actions))
    assert fragment in str(err.value)


def test_wrong_shape_raises():
    w = BatchedSearchWorld(WorldConfig(), 2, seed=0)
    with pytest.raises(ValueError, match=r"shape \(2, 3\).*got \(3,\)"):
        w.step(np.zeros(3, dtype=int))


def test_integral_floats_and_other_int_dtypes_are_accepted():
    w = BatchedSearchWorld(WorldConfig(), 1, seed=0)
    w.step(np.array([[0.0, 4.0, 5.0]]))
    w.step(np.array([[1, 2, 3]], dtype=np.uint8))
    w.step(np.array([[1, 2, 3]], dtype=np.int32))


# ------------------------------------------------------------------------------ geofence
def test_geofence_refuses_moves_toward_a_near_wall_and_the_drone_hovers():
    w = quiet_world(n_drones=4, n_targets=1, geofence_m=1.6)
    # each drone 1.5 m from one wall, moving toward it: north, east, south, west
    put(w, [[[30.0, 43.5], [58.5, 20.0], [30.0, 1.5], [1.5, 20.0]]], 90.0)
    heading = w.heading.copy()
    start = w.pos.copy()
    r = w.step(np.array([[NORTH, EAST, SOUTH, WEST]]))
    assert not r.crashed.any() and w.operative.all()
    assert np.array_equal(w.pos, start) and np.array_equal(w.heading, heading)
    assert (w.speed == 0.0).all()
    assert r.rewards[0].tolist() == pytest.approx([-0.1] * 4)  # a hover pays the step cost
    # away from the wall, or along it, the fence lets the drone move
    w.step(np.array([[SOUTH, NORTH, EAST, NORTH]]))
    moved = [[30.0, 42.5], [58.5, 21.0], [31.0, 1.5], [1.5, 21.0]]
    np.testing.assert_allclose(w.pos[0], moved, atol=1e-5)


def test_geofence_lets_a_drone_close_in_to_the_fence_but_not_past_it():
    w = quiet_world(n_drones=1, n_targets=1, geofence_m=1.6)
    put(w, [[[55.0, 20.0]]])
    xs = []
    for _ in range(6):
        w.step(np.array([[EAST]]))
        xs.append(float(w.pos[0, 0, 0]))
    assert xs == pytest.approx([56.0, 57.0, 58.0, 59.0, 59.0, 59.0])  # 1 m short of the wall


def test_a_geofence_penalty_charges_a_refused_move_and_the_drone_lives_on():
    w = quiet_world(n_drones=2, n_targets=1, geofence_m=1.6, reward={"geofence_penalty": 500.0})
    put(w, [[[58.5, 20.0], [30.0, 20.0]]])
    r = w.step(np.array([[EAST, EAST]]))
    assert r.rewards[0].tolist() == pytest.approx([-500.1, -0.1])
    assert w.operative.all() and not r.crashed.any() and w.crashes[0] == 0
    assert w.team_return[0] == pytest.approx(-500.2)
    r = w.step(np.array([[NORTH, EAST]]))  # along the wall: no penalty
    assert r.rewards[0].tolist() == pytest.approx([-0.1, -0.1])


def test_a_geofence_penalty_without_a_geofence_is_refused():
    with pytest.raises(ValueError, match=r"geofence_penalty = 500\.0 needs a geofence"):
        WorldConfig(reward={"geofence_penalty": 500.0})


def test_without_a_geofence_the_same_move_crashes():
    w = quiet_world(n_drones=1, n_targets=1)
    put(w, [[[59.5, 20.0]]])
    assert w.step(np.array([[EAST]])).crashed.all()


@pytest.mark.parametrize("fence", [22.5, 30.0])
def test_a_geofence_that_leaves_no_room_is_refused(fence):
    with pytest.raises(ValueError, match="geofence_m"):
        WorldConfig(geofence_m=fence)
