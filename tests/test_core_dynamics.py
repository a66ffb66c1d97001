"""Movement, noise, the hover during a turn, the camera sector, misdetection, estimates,
start patterns and the coverage stencil of the batched core."""

from __future__ import annotations

import numpy as np
import pytest

from dronesearch.envs.camera import CoverageStencil, Sector, cell_centres, cell_probes
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld

NORTH, EAST, SOUTH, WEST, YAW_LEFT, YAW_RIGHT = range(6)
QUIET = {
    "noise": {"direction_std_rad": 0.0, "speed_std_mps": 0.0, "yaw_std_rad": 0.0},
    "camera": {"p_miss": 0.0, "range_noise_std_m": 0.0, "bearing_noise_std_deg": 0.0},
}


def world(b: int = 1, seed: int = 0, **fields) -> BatchedSearchWorld:
    return BatchedSearchWorld(WorldConfig(**fields), b, seed=seed, autoreset=False)


def quiet(**fields) -> dict:
    """Noise-free fields, merged with ``fields`` (sections are merged key by key)."""
    out = {k: dict(v) for k, v in QUIET.items()}
    for k, v in fields.items():
        if isinstance(v, dict):
            out.setdefault(k, {}).update(v)
        else:
            out[k] = v
    return out


def place(w: BatchedSearchWorld, pos, yaw_deg, targets=None) -> None:
    """Put drones (and targets) somewhere; yaw in degrees. Targets default far away."""
    w.pos[:] = np.asarray(pos, dtype=np.float32)
    w.yaw[:] = np.deg2rad(yaw_deg)
    if targets is None:
        targets = [[59.0, 44.0]] * w.n_targets
    w.targets[:] = np.asarray(targets, dtype=np.float32)


def act(w: BatchedSearchWorld, a) -> None:
    w.step(np.broadcast_to(np.asarray(a), (w.n_worlds, w.n_drones)))


# ------------------------------------------------------------------------------ movement
@pytest.mark.parametrize(
    ("action", "step"), [(NORTH, (0, 1)), (EAST, (1, 0)), (SOUTH, (0, -1)), (WEST, (-1, 0))]
)
def test_noise_free_moves_are_exact_one_metre_steps(action, step):
    w = world(**quiet(n_drones=1, n_targets=1))
    place(w, [[[20.0, 20.0]]], 0.0)
    for k in range(1, 4):
        act(w, action)
        expected = np.array([20.0, 20.0]) + k * np.array(step, dtype=float)
        assert np.array_equal(w.pos[0, 0], expected.astype(np.float32))
        assert w.speed[0, 0] == 1.0


def test_noise_free_flight_along_a_wall_stays_inside():
    w = world(**quiet(n_drones=1, n_targets=1))
    place(w, [[[0.0, 5.0]]], 0.0)  # exactly on the west wall
    for _ in range(30):
        act(w, NORTH)
    assert w.operative[0, 0]
    assert w.pos[0, 0, 0] == 0.0 and w.pos[0, 0, 1] == 35.0


def test_move_noise_matches_config_statistically():
    cfg = {"n_drones": 1, "n_targets": 1, "start": "random"}
    cfg["noise"] = {"direction_std_rad": 0.1, "speed_std_mps": 0.2, "yaw_std_rad": 0.05}
    w = world(b=4000, seed=1, **cfg)
    start, yaw0 = w.pos.copy(), w.yaw.copy()
    act(w, NORTH)
    d = (w.pos - start)[:, 0].astype(np.float64)
    heading = w.heading[:, 0].astype(np.float64)
    n = len(d)
    assert abs(np.mean(heading) - np.pi / 2) < 4 * 0.1 / np.sqrt(n)
    assert np.std(heading) == pytest.approx(0.1, rel=0.05)
    assert np.mean(w.speed) == pytest.approx(1.0, abs=4 * 0.2 / np.sqrt(n))
    assert np.std(w.speed) == pytest.approx(0.2, rel=0.05)
    # The displacement is speed * dt along the heading.
    assert np.allclose(np.hypot(d[:, 0], d[:, 1]), w.speed[:, 0], atol=1e-5)
    assert np.allclose(np.arctan2(d[:, 1], d[:, 0]), heading, atol=1e-4)
    turn = np.angle(np.exp(1j * (w.yaw - yaw0)[:, 0].astype(np.float64)))
    assert abs(np.mean(turn)) < 4 * 0.05 / np.sqrt(n)
    assert np.std(turn) == pytest.approx(0.05, rel=0.05)


@pytest.mark.parametrize(("action", "sign"), [(YAW_LEFT, 1), (YAW_RIGHT, -1)])
def test_turn_hovers_and_rotates_the_camera_by_30_degrees(action, sign):
    w = world(b=2000, seed=2, n_drones=1, n_targets=1, start="random")
    act(w, EAST)  # moving first, so the hover visibly sets the speed to 0
    pos, yaw, heading = w.pos.copy(), w.yaw.copy(), w.heading.copy()
    live = ~w.ended  # worlds that found their target on the first step are frozen
    assert live.mean() > 0.9
    act(w, action)
    assert np.all(w.speed == 0.0)
    assert np.array_equal(w.pos, pos)
    assert np.array_equal(w.heading, heading)
    turn = np.angle(np.exp(1j * (w.yaw - yaw)[live].astype(np.float64)))
    assert np.mean(turn) == pytest.approx(sign * np.pi / 6, abs=4 * 0.1 / np.sqrt(turn.size))
    assert np.std(turn) == pytest.approx(0.1, rel=0.06)


def test_noise_free_turn_is_exactly_30_degrees():
    w = world(**quiet(n_drones=1, n_targets=1))
    place(w, [[[20.0, 20.0]]], 10.0)
    act(w, YAW_LEFT)
    assert np.rad2deg(w.yaw[0, 0]) == pytest.approx(40.0, abs=1e-4)
    act(w, YAW_RIGHT)
    act(w, YAW_RIGHT)
    assert np.rad2deg(w.yaw[0, 0]) == pytest.approx(-20.0, abs=1e-4)


# -------------------------------------------------------------------------------- camera
SECTOR_CASES = [
    ("straight ahead", 5.0, 0.0, True),
    ("exactly at range", 10.0, 0.0, True),
    ("beyond range", 10.01, 0.0, False),
    ("exactly at +fov/2", 6.0, 30.0, True),
    ("exactly at -fov/2", 6.0, -30.0, True),
    ("at range and at fov/2", 10.0, 30.0, True),
    ("outside by angle", 6.0, 30.5, False),
    ("outside by angle, other side", 6.0, -31.0, False),
    ("behind", 3.0, 180.0, False),
    ("on the camera", 0.0, 0.0, True),
]


@pytest.mark.parametrize(("case", "dist", "angle_deg", "inside"), SECTOR_CASES)
@pytest.mark.parametrize("yaw_deg", [0.0, 73.0, -135.0])
def test_sector_geometry(case, dist, angle_deg, inside, yaw_deg):
    cfg = WorldConfig()  # 60 degree fov, 10 m range
    a = np.deg2rad(yaw_deg + angle_deg)
    origin = np.float32([20.0, 20.0])
    target = (origin + np.float32([dist * np.cos(a), dist * np.sin(a)])).astype(np.float32)
    dx, dy = np.float32(target - origin)
    yaw = np.deg2rad(yaw_deg)
    got = Sector(cfg).contains(dx, dy, np.float32(np.cos(yaw)), np.float32(np.sin(yaw)))
    assert bool(got) is inside, case


@pytest.mark.parametrize(("case", "dist", "angle_deg", "inside"), SECTOR_CASES[:8])
def test_detection_through_a_step_uses_the_sector(case, dist, angle_deg, inside):
    w = world(**quiet(n_drones=1, n_targets=1))
    a = np.deg2rad(angle_deg)
    target = [20.0 + dist * np.cos(a), 20.0 + dist * np.sin(a)]
    place(w, [[[20.0, 20.0]]], -30.0, [target])
    act(w, YAW_LEFT)  # hover and turn to yaw 0: the drone stays at (20, 20)
    assert bool(w.found[0, 0]) is inside, case


def test_wide_fov_sector():
    cfg = WorldConfig(camera={"fov_deg": 270.0})
    s = Sector(cfg)
    c, si = np.float32(1.0), np.float32(0.0)
    assert s.contains(np.float32(-1.0), np.float32(1.0), c, si)  # 135 degrees: inside
    assert not s.contains(np.float32(-1.0), np.float32(0.1), c, si)  # 174 degrees: outside


def test_misdetection_rate_is_p_miss():
    p_miss, b = 0.3, 4000
    w = world(b=b, seed=3, **quiet(n_drones=1, n_targets=1, camera={"p_miss": p_miss}))
    place(w, [[[20.0, 20.0]]] * b, -30.0, [[25.0, 21.0]])
    act(w, YAW_LEFT)
    rate = 1.0 - w.found.mean()
    assert abs(rate - p_miss) < 4 * np.sqrt(p_miss * (1 - p_miss) / b)


def test_a_target_counts_once():
    w = world(**quiet(n_drones=2, n_targets=1))
    place(w, [[[20.0, 20.0], [20.0, 20.0]]], -30.0, [[25.0, 20.0]])
    w.step(np.array([[YAW_LEFT, YAW_LEFT]]))
    assert w.found[0, 0] and w.team_return[0] == pytest.approx(900 - 0.2)


# ----------------------------------------------------------------------------- estimates
def test_noise_free_estimate_is_the_target():
    w = world(**quiet(n_drones=1, n_targets=1))
    place(w, [[[20.0, 20.0]]], -30.0, [[27.0, 23.0]])
    act(w, YAW_LEFT)
    assert w.found[0, 0]
    assert np.allclose(w.estimates[0, 0], [27.0, 23.0], atol=1e-4)


def test_estimate_error_is_small_with_noise_and_nan_before_detection():
    b = 2000
    noisy = {"range_noise_std_m": 0.3, "bearing_noise_std_deg": 2.0}
    w = world(b=b, seed=4, **quiet(n_drones=1, n_targets=2, camera=noisy))
    place(w, [[[20.0, 20.0]]] * b, -30.0, [[28.0, 20.0], [50.0, 40.0]])
    act(w, YAW_LEFT)
    err = np.linalg.norm(w.estimates[:, 0] - w.targets[:, 0], axis=-1)
    # range noise 0.3 m along the ray, bearing noise 2 deg * 8 m = 0.28 m across it
    assert 0.3 < np.sqrt(np.mean(err**2)) < 0.5
    assert np.all(np.isnan(w.estimates[:, 1]))


# -------------------------------------------------------------------------- start states
def test_corner_start_is_3m_in_and_faces_the_diagonal():
    w = world(b=3, n_drones=3)
    assert np.array_equal(w.pos, np.full((3, 3, 2), 3.0, dtype=np.float32))
    assert np.allclose(w.yaw, np.arctan2(45.0, 60.0))
    assert np.all(np.cos(w.yaw) > 0) and np.all(np.sin(w.yaw) > 0)  # into the area


def test_edge_start_spreads_along_the_south_edge_facing_north():
    w = world(b=2, n_drones=4, start="edge")
    x, y = w.pos[..., 0], w.pos[..., 1]
    assert np.all(y == 3.0) and np.all((x > 3.0) & (x < 57.0))
    assert len(np.unique(x[0])) == 4
    assert np.allclose(w.yaw, np.pi / 2)


def test_random_start_is_inside_the_margin():
    w = world(b=500, seed=5, start="random", start_margin_m=4.0)
    x, y = w.pos[..., 0], w.pos[..., 1]
    assert np.all((x >= 4.0) & (x <= 56.0) & (y >= 4.0) & (y <= 41.0))
    assert np.std(x) > 10 and np.std(w.yaw) > 1.0


def test_targets_are_uniform_over_the_whole_area():
    w = world(b=5000, seed=6)
    t = w.targets.reshape(-1, 2).astype(np.float64)
    assert t.min() >= 0 and np.all(t.max(axis=0) <= [60.0, 45.0])
    assert np.mean(t[:, 1] < 15.0) == pytest.approx(1 / 3, abs=0.02)  # not the original's bug
    assert np.mean(t, axis=0) == pytest.approx([30.0, 22.5], abs=0.5)


# ------------------------------------------------------------------------------ coverage
@pytest.mark.parametrize(("probe", "inset"), [("centre", 0.0), ("wall", 0.0), ("wall", 1.2)])
def test_coverage_stencil_equals_testing_every_cell(probe, inset):
    obs = {
        "features": ["paper", "coverage"],
        "coverage_cell_m": 3.0,
        "coverage_probe": probe,
        "coverage_wall_inset_m": inset,
    }
    cfg = WorldConfig(observation=obs)
    rng = np.random.default_rng(7)
    m, n = 300, 3
    pos = (rng.random((m, n, 2)) * [60.0, 45.0]).astype(np.float32)
    yaw = rng.uniform(-np.pi, np.pi, (m, n))
    yaw_cs = np.stack([np.cos(yaw), np.sin(yaw)]).astype(np.float32)
    looking = rng.random((m, n)) < 0.9
    stencil = CoverageStencil(cfg)
    got = np.zeros((m, n, stencil.n_cells), dtype=bool)
    got[stencil.swept(pos, yaw_cs, looking)] = True
    cells = cell_probes(cfg)
    dx = cells[None, None, :, 0] - pos[..., 0:1]
    dy = cells[None, None, :, 1] - pos[..., 1:2]
    brute = Sector(cfg).contains(dx, dy, yaw_cs[0][..., None], yaw_cs[1][..., None])
    brute &= looking[..., None]
    assert got.sum() > 1000
    assert np.array_equal(got, brute)


def test_wall_probes_lie_on_the_walls_and_centres_inside():
    cfg = WorldConfig(observation={"features": ["paper", "frontier"], "coverage_probe": "wall"})
    probes, centres = cell_probes(cfg).reshape(9, 12, 2), cell_centres(cfg).reshape(9, 12, 2)
    assert np.array_equal(probes[1:-1, 1:-1], centres[1:-1, 1:-1])
    assert np.all(probes[0, :, 1] == 0.0) and np.all(probes[-1, :, 1] == 45.0)
    assert np.all(probes[:, 0, 0] == 0.0) and np.all(probes[:, -1, 0] == 60.0)
    assert probes[0, 0].tolist() == [0.0, 0.0] and probes[-1, -1].tolist() == [60.0, 45.0]


def test_inset_wall_probes_lie_the_inset_inside_the_walls():
    obs = {"features": ["paper"], "coverage_probe": "wall", "coverage_wall_inset_m": 1.5}
    probes = cell_probes(WorldConfig(observation=obs)).reshape(9, 12, 2)
    centres = cell_centres(WorldConfig()).reshape(9, 12, 2)
    assert np.array_equal(probes[1:-1, 1:-1], centres[1:-1, 1:-1])
    assert np.all(probes[0, :, 1] == 1.5) and np.all(probes[-1, :, 1] == 43.5)
    assert np.all(probes[:, 0, 0] == 1.5) and np.all(probes[:, -1, 0] == 58.5)
    assert probes[0, 0].tolist() == [1.5, 1.5] and probes[0, 5].tolist() == [27.5, 1.5]


def test_the_inset_bound_ignores_a_one_cell_axis():
    # 60 x 3 m with 5 m cells: one 3 m row (its probes stay at its centre), 12 columns of 5 m
    obs = {"features": ["paper"], "coverage_probe": "wall", "coverage_wall_inset_m": 2.0}
    narrow = {"area_width_m": 60.0, "area_height_m": 3.0, "start": "random", "start_margin_m": 1.0}
    probes = cell_probes(WorldConfig(observation=obs, **narrow))
    assert probes[0].tolist() == [2.0, 1.5] and probes[-1].tolist() == [58.0, 1.5]
    with pytest.raises(ValueError, match="below half a coverage cell"):
        WorldConfig(observation={**obs, "coverage_wall_inset_m": 2.5}, **narrow)


def test_an_edge_cell_is_swept_only_once_the_camera_reaches_the_wall():
    # A drone 11 m north of the south wall, looking south: the bottom-row cell's centre
    # (2.5 m up, 8.5 m away) is in the camera's 10 m range, its point on the wall is not.
    pos = np.array([[[27.5, 11.0]]], dtype=np.float32)
    yaw_cs = np.array([[[0.0]], [[-1.0]]], dtype=np.float32)  # facing south
    looking = np.ones((1, 1), dtype=bool)
    swept = {}
    for probe in ("centre", "wall"):
        cfg = WorldConfig(observation={"features": ["paper", "frontier"], "coverage_probe": probe})
        stencil = CoverageStencil(cfg)
        swept[probe] = set(stencil.swept(pos, yaw_cs, looking)[2].tolist())
    bottom_cell = 5  # row 0, column 5: x in [25, 30)
    assert bottom_cell in swept["centre"] and bottom_cell not in swept["wall"]
