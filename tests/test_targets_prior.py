"""The target prior (``world.targets_prior``): placement, validation, the feature, the baseline.

The fixture values of ``test_no_prior_places_targets_exactly_as_before`` were recorded from
the code before the prior existed (commit 669a9fe): with no prior, a seed must give the same
targets bit for bit. Target positions are uniform draws of PCG64, the same on every CPU.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from dronesearch.agents.baselines import LawnmowerPolicy, baseline_team
from dronesearch.agents.config import BaselinesConfig
from dronesearch.agents.rollout import play_episodes
from dronesearch.envs import observation
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import BatchedSearchWorld
from dronesearch.envs.observation import build_observations, observation_bounds
from dronesearch.envs.prior import TargetSampler, prior_features
from dronesearch.eval.policies import check_policies
from dronesearch.experiment.config import load_config
from dronesearch.experiment.errors import ConfigError
from dronesearch.experiment.sections import EvalConfig
from dronesearch.sweeps.spec import load_sweep

ROOT = Path(__file__).resolve().parents[1]
TWO_HOT_SPOTS = ROOT / "configs" / "worlds" / "two_hot_spots.yaml"
BEFORE_FIRST = [
    [[7.428542613983154, 20.622102737426758], [6.7962565422058105, 29.223812103271484],
     [9.599190711975098, 42.21811294555664]],
    [[0.15890365839004517, 16.6591796875], [31.802570343017578, 17.05478286743164],
     [53.30831527709961, 0.2649645209312439]],
]  # fmt: skip
BEFORE_RESET_1 = [
    [55.277523040771484, 12.706473350524902], [4.671204090118408, 0.1898767054080963],
    [21.193830490112305, 1.7746217250823975],
]  # fmt: skip
BEFORE_HASH = "f380511e4cc9cfa3fcaf5af89acb71d9104a5eb9e24a17efe59f73a3255871ed"


def spots(*centres: tuple[float, float], sigma: float = 3.0, uniform: float = 0.0) -> dict:
    """A ``targets_prior`` of equal-weight hot spots."""
    hot = [{"centre_m": list(c), "sigma_m": sigma, "weight": 1.0} for c in centres]
    return {"hot_spots": hot, "uniform_weight": uniform}


def test_no_prior_places_targets_exactly_as_before():
    assert WorldConfig().targets_prior is None
    w = BatchedSearchWorld(WorldConfig(n_targets=3), n_worlds=2, seed=2024)
    assert w.targets.tolist() == BEFORE_FIRST
    w.reset_worlds(np.array([1]))
    assert w.targets[0].tolist() == BEFORE_FIRST[0] and w.targets[1].tolist() == BEFORE_RESET_1
    w = BatchedSearchWorld(WorldConfig(n_targets=5, start="random"), n_worlds=16, seed=7)
    h = hashlib.sha256()
    for _ in range(3):
        h.update(w.targets.tobytes())
        h.update(w.pos.tobytes())
        w.reset()
    assert h.hexdigest() == BEFORE_HASH
    assert np.allclose(WorldConfig().prior_masses(), 1 / 108)


def test_target_frequencies_follow_a_strong_prior():
    cfg = WorldConfig(n_targets=8, targets_prior=spots((10.0, 35.0), (50.0, 10.0), uniform=0.1))
    masses = cfg.prior_masses().ravel()
    w = BatchedSearchWorld(cfg, n_worlds=1000, seed=3)
    drawn = [w.targets.copy()]
    w.reset()
    drawn.append(w.targets.copy())
    xy = np.concatenate(drawn).reshape(-1, 2).astype(np.float64)  # 16,000 targets
    assert ((xy >= 0) & (xy <= [60.0, 45.0])).all()
    col, row = (xy[:, 0] // 5).astype(int), (xy[:, 1] // 5).astype(int)
    counts = np.bincount(row * 12 + col, minlength=108)
    expected = masses * len(xy)
    assert expected.min() >= 5  # the uniform share fills every cell: chi-square applies
    limit = stats.chi2.ppf(0.999, df=107)
    assert ((counts - expected) ** 2 / expected).sum() < limit
    uniform = np.full(108, len(xy) / 108)  # what the check says of uniform targets
    assert ((uniform - expected) ** 2 / expected).sum() > 100 * limit
    # mass in the hot spots: the 2 x 2 cells around each centre hold 2 x (1 / 2.1) x
    # erf(5 / (3 sqrt 2))^2 of the Gaussians plus 8 / 108 of the uniform 0.1 / 2.1: 0.7826
    # (a little more, as the walls truncate the Gaussians and each is renormalised)
    spot_cells = np.zeros((9, 12), dtype=bool)
    spot_cells[6:8, 1:3] = spot_cells[1:3, 9:11] = True
    mass = masses[spot_cells.ravel()].sum()
    assert mass == pytest.approx(0.7826, abs=1e-3)
    assert spot_cells.ravel()[row * 12 + col].mean() == pytest.approx(mass, abs=0.01)
    # the same seed, the same layouts; another seed, others
    again = BatchedSearchWorld(cfg, n_worlds=1000, seed=3)
    assert np.array_equal(again.targets, drawn[0])
    assert not np.array_equal(BatchedSearchWorld(cfg, n_worlds=1000, seed=4).targets, drawn[0])


def test_a_hot_spot_keeps_its_weight_inside_the_area_even_at_a_wall():
    corner = WorldConfig(targets_prior=spots((0.0, 0.0), sigma=6.0, uniform=1.0)).prior_masses()
    assert corner.sum() == pytest.approx(1.0)
    assert (corner - 0.5 / 108).sum() == pytest.approx(0.5)  # truncated and renormalised
    assert corner[0, 0] == corner.max() and corner[-1, -1] == pytest.approx(0.5 / 108)
    middle = WorldConfig(targets_prior=spots((30.0, 22.5))).prior_masses()
    assert np.allclose(middle, middle[::-1, ::-1])  # a centred spot is symmetric
    sampler = TargetSampler(np.array([[0.0, 1.0], [0.0, 0.0]]), 60.0, 45.0)
    xy = sampler(np.random.default_rng(0), (500,))
    assert (xy[:, 0] >= 30).all() and (xy[:, 1] <= 22.5).all()  # row 0 is the south


def write_prior(folder: Path, name: str, array: np.ndarray) -> Path:
    path = folder / name
    if name.endswith(".npy"):
        np.save(path, array)
    else:
        np.savetxt(path, array, delimiter=",")
    return path


def test_a_file_prior_is_read_relative_to_its_config_and_resampled(tmp_path, monkeypatch):
    (tmp_path / "priors").mkdir()
    fine = np.zeros((9, 12))
    fine[8, 0] = 2.0  # the north-west cell only
    write_prior(tmp_path / "priors", "nw.npy", fine)
    coarse = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 3.0], [0.0, 0.0, 0.0, 0.0]])
    write_prior(tmp_path / "priors", "coarse.csv", coarse)
    (tmp_path / "nw.yaml").write_text("world:\n  targets_prior: {file: priors/nw.npy}\n")
    (tmp_path / "sub").mkdir()
    monkeypatch.chdir(tmp_path / "sub")  # the path is the config file's, not the cwd's
    cfg = load_config(tmp_path / "nw.yaml")
    assert cfg.world.targets_prior is not None
    assert cfg.world.targets_prior.file == str((tmp_path / "priors" / "nw.npy").resolve())
    assert np.array_equal(cfg.world.prior_masses(), fine / 2)
    targets = BatchedSearchWorld(cfg.world, n_worlds=50, seed=0).targets
    assert (targets[..., 0] <= 5).all() and (targets[..., 1] >= 40).all()
    # a 3 x 4 array over the 9 x 12 grid: each value spread evenly over 3 x 3 cells
    csv = load_config(None, [f"world.targets_prior.file={tmp_path / 'priors' / 'coarse.csv'}"])
    masses = csv.world.prior_masses()
    assert np.allclose(masses[:3, :3], 0.25 / 9) and np.allclose(masses[3:6, 9:], 0.75 / 9)
    assert masses[6:].sum() == 0.0 and masses.sum() == pytest.approx(1.0)


def test_a_sweep_file_names_a_prior_file_relative_to_itself(tmp_path):
    write_prior(tmp_path, "p.npy", np.ones((3, 3)))
    (tmp_path / "s.yaml").write_text(
        f"name: s\nbase: {ROOT / 'configs' / 'smoke.yaml'}\n"
        "overrides: {world.targets_prior.file: p.npy}\nseeds: [0]\n"
    )
    (trial,) = load_sweep(tmp_path / "s.yaml").trials
    assert trial.config.world.targets_prior is not None
    assert trial.config.world.targets_prior.file == str((tmp_path / "p.npy").resolve())


BAD_FILES = {
    "neg.npy": (np.array([[1.0, -0.5]]), ["every mass must be >= 0", "-0.5 at row 0, column 1"]),
    "cube.npy": (np.ones((2, 2, 2)), ["a 2-D array", "(2, 2, 2)"]),
    "zero.csv": (np.zeros((2, 3)), ["positive sum"]),
    "nan.npy": (np.array([[1.0, np.nan]]), ["must be finite", "nan at row 0, column 1"]),
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_a_bad_prior_file_names_the_key_the_file_and_the_rule(tmp_path, name):
    array, fragments = BAD_FILES[name]
    path = write_prior(tmp_path, name, array)
    with pytest.raises(ConfigError) as err:
        load_config(None, [f"world.targets_prior.file={path}"])
    message = str(err.value)
    for fragment in ["world.targets_prior.file", repr(str(path)), *fragments]:
        assert fragment in message, (fragment, message)


@pytest.mark.parametrize(
    ("override", "fragments"),
    [
        (
            "world.targets_prior={hot_spots: [{centre_m: [5, 5], sigma_m: 2}, "
            "{centre_m: [70, 10], sigma_m: 3}]}",
            ["world", "targets_prior.hot_spots.1.centre_m = [70, 10]", "x must be in [0, 60]"],
        ),
        (
            "world.targets_prior={hot_spots: [{centre_m: [5, 5], sigma_m: 0}]}",
            ["world.targets_prior.hot_spots.0.sigma_m: 0", "greater than 0"],
        ),
        (
            "world.targets_prior={hot_spots: [{centre_m: [5, 5], sigma_m: 2, weight: -1}]}",
            ["world.targets_prior.hot_spots.0.weight: -1", "greater than 0"],
        ),
        (
            "world.targets_prior={hot_spots: [{centre_m: [5, 5], sigma_m: true}]}",
            ["world.targets_prior.hot_spots.0.sigma_m: True", "not a boolean"],
        ),
        (
            "world.targets_prior={hot_spots: [{centre_m: [5, 5, 1], sigma_m: 2}]}",
            ["world.targets_prior.hot_spots.0.centre_m", "got 3 values"],
        ),
        ("world.targets_prior={uniform_weight: 1}", ["world.targets_prior", "got neither"]),
        (
            "world.targets_prior={hot_spots: [{centre_m: [5, 5], sigma_m: 2}], file: a.npy}",
            ["world.targets_prior.file", "no such file"],
        ),
        ("world.targets_prior.file=prior.txt", ["world.targets_prior.file", ".npy or .csv"]),
        ("world.targets_prior.file=nowhere/p.npy", ["world.targets_prior.file", "no such file"]),
        (
            "world.targets_prior={hot_spots: [{centre_m: [5, 5], sigma_m: 2}], "
            "uniform_weight: -0.1}",
            ["world.targets_prior.uniform_weight: -0.1", "greater than or equal to 0"],
        ),
        (
            "world.targets_prior={hot_spots: [{centre_m: [5, 5], sigm_m: 2}]}",
            ["world.targets_prior.hot_spots.0.sigm_m", "did you mean 'sigma_m'"],
        ),
    ],
)
def test_bad_prior_values_name_their_key_path_value_and_rule(override, fragments):
    with pytest.raises(ConfigError) as err:
        load_config(None, [override])
    for fragment in fragments:
        assert fragment in str(err.value), (fragment, str(err.value))


def test_both_forms_at_once_and_a_uniform_weight_with_a_file_are_refused(tmp_path):
    path = write_prior(tmp_path, "p.npy", np.ones((2, 2)))
    both = f"world.targets_prior={{hot_spots: [{{centre_m: [5, 5], sigma_m: 2}}], file: {path}}}"
    with pytest.raises(ConfigError, match="got both"):
        load_config(None, [both])
    with pytest.raises(ConfigError, match=r"uniform_weight = 0\.5 goes with hot_spots"):
        load_config(None, [f"world.targets_prior={{file: {path}, uniform_weight: 0.5}}"])


def small_world(prior: dict | None) -> WorldConfig:
    """A 20 x 20 m world of 2 x 2 coverage cells (10 m), one drone, the prior feature on."""
    return WorldConfig(
        area_width_m=20.0,
        area_height_m=20.0,
        n_drones=1,
        start_margin_m=1.0,
        targets_prior=prior,
        observation={"features": ["paper", "prior"], "coverage_cell_m": 10.0},
    )


def test_the_prior_feature_on_a_hand_made_state(tmp_path):
    # masses: south-west 0.1, south-east 0.2, north-west 0.3, north-east 0.4 (row 0 south)
    path = write_prior(tmp_path, "p.npy", np.array([[0.1, 0.2], [0.3, 0.4]]))
    cfg = small_world({"file": str(path)})
    names = [n for n, *_ in observation.PRIOR_FEATURES]
    assert names == ["prior_north", "prior_east", "prior_south", "prior_west", "prior_unswept"]
    for name in names:
        assert f"``{name}``" in observation.__doc__
    low, high = observation_bounds(cfg)
    assert low[-5:].tolist() == [0.0] * 5 and high[-5:].tolist() == [1.0] * 5
    w = BatchedSearchWorld(cfg, n_worlds=2, seed=0)
    w.pos[:] = [[[5.0, 5.0]], [[15.0, 15.0]]]  # world 0 in the south-west cell, 1 north-east
    w.coverage[:] = False
    w.coverage[0, 0, 0] = True  # world 0's drone has swept its own cell
    f = build_observations(w)[:, 0, -5:]
    # world 0: north-west (0, +10) is north; south-east (+10, 0) and north-east (+10, +10,
    # a tie) east; 0.9 unswept
    assert f[0] == pytest.approx([0.3 / 0.9, 0.6 / 0.9, 0.0, 0.0, 0.9])
    # world 1: its own cell (a tie at 0) east; south-east south; north-west west;
    # south-west (-10, -10) a tie: west
    assert f[1] == pytest.approx([0.0, 0.4, 0.2, 0.4, 1.0])
    w.coverage[:] = True  # nothing left: every value 0
    assert np.array_equal(build_observations(w)[..., -5:], np.zeros((2, 1, 5), np.float32))


def test_without_a_prior_the_feature_reads_the_uniform_prior():
    cfg = small_world(None)
    coverage = np.zeros((1, 1, 4), dtype=bool)
    coverage[0, 0, 3] = True  # the north-east cell swept
    centres = np.array([[5.0, 5.0], [15.0, 5.0], [5.0, 15.0], [15.0, 15.0]])
    f = prior_features(cfg.prior_masses().ravel(), centres, coverage, np.array([[[5.0, 5.0]]]))
    assert f[0, 0] == pytest.approx([1 / 3, 2 / 3, 0.0, 0.0, 0.75])
    obs = BatchedSearchWorld(cfg, n_worlds=3, seed=1).reset(seed=1)
    assert ((obs[..., -5:] >= 0) & (obs[..., -5:] <= 1)).all()


def test_the_prior_lawnmower_flies_the_heavy_strip_of_its_band_first():
    # one hot spot at the south of drone 0's band (south third of the area): the lawnmower
    # flies that strip second (its first pass looks north), the prior lawnmower first; the
    # other bands weigh the same
    cfg = WorldConfig(targets_prior=spots((20.0, 3.0), sigma=2.0, uniform=0.1))
    params = BaselinesConfig()
    plain = LawnmowerPolicy(cfg, params, 0, 3)
    prior = LawnmowerPolicy(cfg, params, 0, 3, prior_order=True)
    assert prior.passes == plain.passes[::-1]
    assert prior.passes[0].strip == (0.0, 7.5) and prior.passes[0].facing == -1
    assert prior.waypoints[0][1] == 8.75 and plain.waypoints[0][1] == 6.25
    for drone in (1, 2):
        same = LawnmowerPolicy(cfg, params, drone, 3, prior_order=True).waypoints
        assert same == LawnmowerPolicy(cfg, params, drone, 3).waypoints


@pytest.mark.parametrize(("width", "height", "n"), [(60.0, 45.0, 3), (45.0, 60.0, 2), (80, 30, 5)])
def test_on_a_uniform_prior_the_prior_lawnmower_is_the_lawnmower(width, height, n):
    cfg = WorldConfig(area_width_m=width, area_height_m=height, n_drones=n, max_steps=300)
    params = BaselinesConfig()
    for drone in range(n):
        prior = LawnmowerPolicy(cfg, params, drone, n, prior_order=True)
        assert prior.waypoints == LawnmowerPolicy(cfg, params, drone, n).waypoints
    a = play_episodes(cfg, baseline_team("lawnmower", cfg, params, 0), 10, 10, 5)
    b = play_episodes(cfg, baseline_team("prior_lawnmower", cfg, params, 0), 10, 10, 5)
    assert np.array_equal(a["steps"], b["steps"]) and np.array_equal(a["found"], b["found"])


def test_the_prior_lawnmower_finds_every_target_sooner_in_the_two_hot_spot_world():
    """Measured, not assumed: 100 paired episodes of the shipped two-hot-spot world.

    The paired difference in steps to find every target is the prior lawnmower's gain (-7.2
    steps here, standard error 3.6; -13.5 on 500 episodes of the evaluation seed).
    """
    cfg = load_config(TWO_HOT_SPOTS, ["world.observation.features=[paper]"])  # faster, same world
    steps = {}
    for name in ("lawnmower", "prior_lawnmower"):
        team = baseline_team(name, cfg.world, cfg.baselines, seed=0)
        ep = play_episodes(cfg.world, team, 100, 100, 2024)
        assert ep["success"].all()
        steps[name] = ep["steps"].astype(float)
    gain = steps["prior_lawnmower"] - steps["lawnmower"]
    assert gain.mean() < -5.0, gain.mean()


def test_the_two_hot_spot_config_is_fast_yaml_with_its_prior_and_the_feature():
    cfg, fast = load_config(TWO_HOT_SPOTS), load_config(ROOT / "configs" / "fast.yaml")
    prior = cfg.world.targets_prior
    assert prior is not None and len(prior.hot_spots) == 2
    weights = [s.weight for s in prior.hot_spots]
    assert sum(weights) / (sum(weights) + prior.uniform_weight) == pytest.approx(0.8)
    assert cfg.world.observation.features == [*fast.world.observation.features, "prior"]
    assert cfg.learner == fast.learner and cfg.train == fast.train
    assert "prior_lawnmower" in check_policies(["prior_lawnmower"], False, [])
    assert EvalConfig(policies=["lawnmower", "prior_lawnmower"]).policies[1] == "prior_lawnmower"
