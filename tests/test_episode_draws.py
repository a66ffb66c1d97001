"""Per-episode draws of the world's options (``world.episode_draws``, ``envs.draws``)."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from dronesearch.agents.baselines import LawnmowerPolicy
from dronesearch.agents.config import BaselinesConfig
from dronesearch.agents.rollout import play_episodes
from dronesearch.agents.team import ScriptedTeam
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import EPISODE_KEYS, N_ACTIONS, BatchedSearchWorld
from dronesearch.envs.draws import ALL_DRAW_KEYS, DRAW_KEYS, MOTION_MODELS
from dronesearch.envs.prior import prior_features
from dronesearch.experiment.config import load_config

ROOT = Path(__file__).resolve().parents[1]
SMALL = {"area_width_m": 20.0, "area_height_m": 15.0, "max_steps": 30, "n_drones": 2}
DRAWS = {
    "failures": {"probability_per_step": [0.01, 0.05], "off_share": 0.25},
    "wind": {"speed_mps": [0.1, 0.3], "gust_ratio": [0.2, 0.5], "off_share": 0.25},
    "targets_motion": {"speed_mps": [0.05, 0.2], "off_share": 0.25},
    "targets_prior": {
        "hot_spots": [1, 3],
        "sigma_m": [2.0, 4.0],
        "mass_in_spots": [0.5, 0.9],
        "off_share": 0.25,
    },
}


def drawn_world(n_worlds: int = 8, seed: int = 3, **world: object) -> BatchedSearchWorld:
    cfg = WorldConfig(**{**SMALL, "episode_draws": DRAWS, **world})
    return BatchedSearchWorld(cfg, n_worlds, seed=seed)


def snapshot(world: BatchedSearchWorld) -> dict[str, np.ndarray]:
    assert world.draws is not None
    out = {k: getattr(world.draws, k).copy() for k in ALL_DRAW_KEYS}
    assert world.prior_cells is not None
    out["prior_cells"] = world.prior_cells.copy()
    return out


def trajectory(cfg: WorldConfig, seed: int = 5, steps: int = 60) -> list[np.ndarray]:
    world = BatchedSearchWorld(cfg, 4, seed=seed)
    actions = np.random.default_rng(seed).integers(0, N_ACTIONS, (steps, 4, cfg.n_drones))
    out = [world.pos.copy(), world.targets.copy()]
    for a in actions:
        res = world.step(a)
        out += [res.obs, res.rewards, world.operative.copy(), world.targets.copy()]
    return out


def test_absent_or_empty_draws_change_nothing():
    assert WorldConfig().episode_draws is None
    plain = WorldConfig(**SMALL, failures={"probability_per_step": 0.02})
    empty = WorldConfig(**SMALL, failures={"probability_per_step": 0.02}, episode_draws={})
    assert BatchedSearchWorld(empty).draws is None
    for a, b in zip(trajectory(plain), trajectory(empty), strict=True):
        assert np.array_equal(a, b)


def test_a_draw_of_one_value_is_that_value_fixed_and_shifts_no_other_stream():
    # A failure probability drawn from [p, p] (never off) is the fixed option, bit for bit:
    # the draws come from a stream of their own, the failures' stream is the same.
    fixed = WorldConfig(**SMALL, failures={"probability_per_step": 0.03})
    one = {"failures": {"probability_per_step": [0.03, 0.03]}}
    drawn = WorldConfig(**SMALL, episode_draws=one)
    for a, b in zip(trajectory(fixed), trajectory(drawn), strict=True):
        assert np.array_equal(a, b)
    walk = WorldConfig(**SMALL, targets_motion={"model": "random_walk", "speed_mps": 0.1})
    walk_drawn = {"targets_motion": {"models": ["random_walk"], "speed_mps": [0.1, 0.1]}}
    drawn = WorldConfig(**SMALL, episode_draws=walk_drawn)
    for a, b in zip(trajectory(walk), trajectory(drawn), strict=True):
        assert np.allclose(a, b, atol=1e-6)


def test_draws_stay_in_their_ranges_with_each_option_off_in_its_share():
    world = drawn_world(n_worlds=2000, seed=0)
    d = world.draws
    assert d is not None
    p = d.failure_probability
    on = p > 0
    assert 0.2 < 1 - on.mean() < 0.3
    assert p[on].min() >= 0.01 and p[on].max() <= 0.05
    wind = d.wind_speed_mps > 0
    assert 0.2 < 1 - wind.mean() < 0.3
    assert d.wind_speed_mps[wind].min() >= 0.1 and d.wind_speed_mps.max() <= 0.3
    ratio = d.gust_std_mps[wind] / d.wind_speed_mps[wind]
    assert ratio.min() >= 0.2 - 1e-12 and ratio.max() <= 0.5 + 1e-12
    assert np.all(np.abs(d.wind_direction_rad) <= np.pi)
    codes = np.bincount(d.target_motion, minlength=3) / d.target_motion.size
    assert 0.2 < codes[0] < 0.3 and abs(codes[1] - codes[2]) < 0.06  # static, walk, bounce
    moving = d.target_motion > 0
    assert np.all(d.target_speed_mps[~moving] == 0)
    assert d.target_speed_mps[moving].min() >= 0.05 and d.target_speed_mps.max() <= 0.2
    spots = d.prior_spots > 0
    assert 0.2 < 1 - spots.mean() < 0.3 and set(d.prior_spots[spots]) == {1, 2, 3}
    share = d.prior_mass_in_spots
    assert np.all(share[~spots] == 0) and 0.5 <= share[spots].min() <= share.max() <= 0.9
    assert world.prior_cells is not None
    assert np.allclose(world.prior_cells.sum(axis=1), 1.0)
    uniform = np.full(world.prior_cells.shape[1], 1 / world.prior_cells.shape[1])
    assert np.allclose(world.prior_cells[~spots], uniform)


def test_targets_follow_each_world_its_own_prior():
    world = drawn_world(n_worlds=3, seed=2, n_targets=1024)
    assert world.prior_cells is not None
    rows, cols = world.cfg.grid_shape
    cell = np.array([20.0 / cols, 15.0 / rows])
    for b in range(3):
        col, row = (world.targets[b] // cell).astype(int).T
        seen = np.bincount(np.minimum(row, rows - 1) * cols + np.minimum(col, cols - 1),
                           minlength=rows * cols) / 1024  # fmt: skip
        assert 0.5 * np.abs(seen - world.prior_cells[b]).sum() < 0.1  # total variation
    assert not np.allclose(world.prior_cells[0], world.prior_cells[1])


def test_the_options_hold_each_world_its_own_values():
    world = drawn_world(n_worlds=16)
    dyn, d = world.dynamics, world.draws
    assert dyn is not None and d is not None
    assert dyn.failures is not None and dyn.wind is not None and dyn.motion is not None
    assert np.array_equal(dyn.failures.p, d.failure_probability)
    assert np.allclose(np.hypot(*dyn.wind.mean.T), d.wind_speed_mps, atol=1e-6)
    assert np.allclose(dyn.wind.gust_std[:, 0], d.gust_std_mps)
    assert np.allclose(dyn.motion.step_m, d.target_speed_mps * world.cfg.dt_s)
    assert np.array_equal(dyn.motion.bounce, d.target_motion == MOTION_MODELS.index("bounce"))
    for values in (dyn.failures.p, dyn.wind.mean[:, 0], dyn.motion.step_m, d.prior_spots):
        assert len(np.unique(values)) > 2
    assert world.prior_cells is not None and len(np.unique(world.prior_cells[:, 0])) > 2
    # the wind blows each world its own way: calm worlds stay calm, windy ones drift
    world.step(np.full((16, 2), 4))  # every drone turns its camera: a hover
    calm = d.wind_speed_mps == 0
    assert np.all(world.wind_mps[calm] == 0) and np.all(np.abs(world.wind_mps[~calm]) > 0)


def test_the_same_seed_draws_the_same_and_another_seed_does_not():
    a, b, c = drawn_world(seed=11), drawn_world(seed=11), drawn_world(seed=12)
    sa, sb, sc = snapshot(a), snapshot(b), snapshot(c)
    assert all(np.array_equal(sa[k], sb[k]) for k in sa)
    assert not np.array_equal(sa["wind_speed_mps"], sc["wind_speed_mps"])
    c.reset(seed=11)
    assert all(np.array_equal(sa[k], v) for k, v in snapshot(c).items())
    assert np.array_equal(a.targets, c.targets)


def test_a_partial_reset_redraws_only_its_worlds():
    world = drawn_world(n_worlds=6)
    before = snapshot(world)
    world.reset_worlds(np.array([2, 4]))
    after = snapshot(world)
    others = np.array([0, 1, 3, 5])
    for key, old in before.items():
        assert np.array_equal(after[key][others], old[others]), key
    for key in ("failure_probability", "wind_direction_rad", "prior_mass_in_spots"):
        changed = after[key][[2, 4]] != before[key][[2, 4]]
        both_off = (after[key][[2, 4]] == 0) & (before[key][[2, 4]] == 0)
        assert np.all(changed | both_off), key


def test_the_episode_statistics_carry_the_values_drawn_for_the_episode():
    world = drawn_world(n_worlds=4, max_steps=5)
    drawn = snapshot(world)
    res = world.step(np.zeros((4, 2), dtype=np.int64))
    for _ in range(4):
        res = world.step(np.zeros((4, 2), dtype=np.int64))
    assert res.episodes and set(ALL_DRAW_KEYS) <= set(res.episodes)
    idx = res.episodes["world"]
    for key in ALL_DRAW_KEYS:
        assert np.array_equal(res.episodes[key], drawn[key][idx]), key
    # autoreset drew the next episodes' values
    assert not np.array_equal(world.draws.failure_probability[idx], drawn["failure_probability"])  # type: ignore[union-attr]
    only_wind = WorldConfig(**SMALL, episode_draws={"wind": DRAWS["wind"]})
    sim = BatchedSearchWorld(only_wind, 2, seed=0)
    keys = set(sim.episode_stats(np.arange(2)))
    assert keys & set(ALL_DRAW_KEYS) == set(DRAW_KEYS["wind"])
    assert not set(BatchedSearchWorld(WorldConfig(**SMALL)).episode_stats(np.arange(1))) & set(
        ALL_DRAW_KEYS
    )


def test_evaluation_reports_the_drawn_values_per_episode():
    cfg = WorldConfig(**{**SMALL, "max_steps": 8}, episode_draws=DRAWS)
    team = ScriptedTeam([lambda o, s: np.zeros(o.shape[0], dtype=np.int64)] * 2)
    out = play_episodes(cfg, team, episodes=6, n_worlds=4, seed=0)
    assert all(out[k].shape == (6,) for k in (*EPISODE_KEYS, *ALL_DRAW_KEYS))
    assert len(np.unique(out["wind_direction_rad"])) > 2


def test_the_prior_feature_reads_each_world_its_own_prior():
    features = ["paper", "coverage", "prior"]
    world = drawn_world(n_worlds=6, observation={"features": features})
    obs = world.reset(seed=4)
    assert world.prior_cells is not None and world.coverage is not None
    for b in range(6):
        cov, pos = world.coverage[b : b + 1], world.pos[b : b + 1]
        want = prior_features(world.prior_cells[b], world._observe.prior_centres, cov, pos)
        assert np.allclose(obs[b, :, -5:], want[0], atol=1e-6)
    # the same drone at the same place with the same memory reads another prior elsewhere
    assert len(np.unique(obs[:, 0, -5:].round(4), axis=0)) > 1


def test_a_bound_prior_lawnmower_replans_each_world_from_its_prior(tmp_path):
    cfg = WorldConfig(
        n_drones=2,
        observation={"features": ["paper", "prior"]},
        episode_draws={"targets_prior": {**DRAWS["targets_prior"], "off_share": 0.0}},
    )
    params = BaselinesConfig()
    world = BatchedSearchWorld(cfg, 12, seed=1)
    policy = LawnmowerPolicy(cfg, params, 0, 2, prior_order=True)
    unbound = LawnmowerPolicy(cfg, params, 0, 2, prior_order=True)
    policy.bind_world(world)
    obs = world.reset(seed=1)[:, 0]
    start = np.ones(12, dtype=bool)
    policy(obs, start)
    unbound(obs, start)
    assert len(np.unique(policy.plan_of)) > 1 and len(policy.plans) > 1
    assert len(unbound.plans) == 1  # unbound: the config's prior, uniform: the lawnmower's
    assert unbound.plan_uv == LawnmowerPolicy(cfg, params, 0, 2).plan_uv
    # each world's plan is what the prior lawnmower plans for that prior given as a file
    for b in np.flatnonzero(policy.plan_of > 0)[:2]:
        path = tmp_path / f"prior_{b}.npy"
        np.save(path, world.target_prior(np.array([b]))[0])
        fixed = WorldConfig(n_drones=2, targets_prior={"file": str(path)})
        plan = LawnmowerPolicy(fixed, params, 0, 2, prior_order=True).plan_uv
        assert np.allclose(policy.plans[policy.plan_of[b]][:3], np.array(plan).T)
    # a checkpoint pickles the policy without its world
    assert pickle.loads(pickle.dumps(policy)).source is None


def test_robust_yaml_loads_and_one_batched_reset_draws_a_mix():
    cfg = load_config(ROOT / "configs" / "robust.yaml")
    fast = load_config(ROOT / "configs" / "fast.yaml")
    assert cfg.learner == fast.learner and cfg.train == fast.train
    assert "prior" in cfg.world.observation.features
    world = BatchedSearchWorld(cfg.world, 64, seed=0)
    d = world.draws
    assert d is not None
    for values in (d.failure_probability, d.wind_speed_mps, d.target_speed_mps):
        assert (values == 0).any() and (values > 0).any()
    assert set(d.target_motion) == {0, 1, 2} and set(d.prior_spots) == {0, 1, 2, 3}
    assert cfg.world.episode_draws is not None and cfg.world.episode_draws.failures is not None
    mid = 0.5 * sum(cfg.world.episode_draws.failures.probability_per_step)
    assert 0.4 < 1 - (1 - mid) ** (900 * 3) < 0.6  # the midpoint loses a drone in ~half


@pytest.mark.parametrize(
    ("world", "needle"),
    [
        (
            {"failures": {"probability_per_step": 0.1}, "episode_draws": DRAWS},
            "failures.probability_per_step = 0.1, and episode_draws.failures draws it",
        ),
        (
            {"targets_motion": {"model": "bounce", "speed_mps": 0.1}, "episode_draws": DRAWS},
            "targets_motion.model = 'bounce', and episode_draws.targets_motion draws it",
        ),
        (
            {"wind": {"gust_std_mps": 0.1}, "episode_draws": {"wind": DRAWS["wind"]}},
            "wind.gust_std_mps = 0.1, and episode_draws.wind draws it",
        ),
        (
            {"episode_draws": {"targets_prior": {**DRAWS["targets_prior"], "hot_spots": [3, 1]}}},
            "low 3 is above high 1",
        ),
        (
            {"episode_draws": {"targets_prior": {**DRAWS["targets_prior"], "hot_spots": [1, 65]}}},
            "both ends must lie in [1, 64]",
        ),
        (
            {"episode_draws": {"wind": {"speed_mps": [0, 0.3], "gust_ratio": [0, 11]}}},
            "both ends must lie in [0, 10]",
        ),
        (
            {
                "episode_draws": {
                    "targets_motion": {"models": ["bounce", "bounce"], "speed_mps": [0.1, 0.2]}
                }
            },
            "models must not repeat",
        ),
    ],
)
def test_bad_draws_are_refused_with_what_is_allowed(world, needle):
    with pytest.raises(ValidationError) as err:
        WorldConfig(**world)
    assert needle in str(err.value)


def test_a_checkpoint_from_before_per_world_parameters_resumes_the_same():
    cfg = WorldConfig(
        **SMALL,
        targets_motion={"model": "bounce", "speed_mps": 0.3},
        wind={"velocity_mps": [0.1, 0.0], "gust_std_mps": 0.1},
        failures={"probability_per_step": 0.02},
    )
    world, old = BatchedSearchWorld(cfg, 3, seed=0), BatchedSearchWorld(cfg, 3, seed=0)
    assert old.dynamics is not None and old.dynamics.motion is not None
    motion, wind, failures = old.dynamics.motion, old.dynamics.wind, old.dynamics.failures
    assert wind is not None and failures is not None
    # the state as the code before per-world parameters pickled it: one scalar per run
    old_states = [
        {**vars(motion), "bounce": True, "step_m": motion.step_m[0]},
        {**vars(wind), "mean": wind.mean[0], "gust_std": 0.1, "kick": float(wind.kick[0, 0])},
        {**vars(failures), "p": 0.02},
    ]
    new_keys = [("bounces", "walks", "dt"), ("gusty",), ("random",)]
    for state, keys in zip(old_states, new_keys, strict=True):
        for key in keys:
            del state[key]
    for part, state in zip((motion, wind, failures), old_states, strict=True):
        part.__setstate__(state)
    actions = np.random.default_rng(0).integers(0, N_ACTIONS, (40, 3, 2))
    for a in actions:
        assert np.array_equal(world.step(a).obs, old.step(a).obs)
