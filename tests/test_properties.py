"""Invariants of the batched core over random action sequences (hypothesis)."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import N_ACTIONS, BatchedSearchWorld

B, N = 3, 2
CFG = WorldConfig(
    area_width_m=20.0,
    area_height_m=15.0,
    max_steps=40,
    n_drones=N,
    n_targets=3,
    camera={"range_m": 6.0, "fov_deg": 90.0},
    observation={"features": ["paper", "time", "coverage"], "coverage_cell_m": 2.5},
)

joint_actions = st.lists(
    st.lists(
        st.lists(st.integers(0, N_ACTIONS - 1), min_size=N, max_size=N), min_size=B, max_size=B
    ),
    min_size=1,
    max_size=80,
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    actions=joint_actions,
    seed=st.integers(0, 2**16),
    start=st.sampled_from(["corner", "random", "edge"]),
)
def test_invariants_hold_over_random_action_sequences(actions, seed, start):
    cfg = CFG.model_copy(update={"start": start})
    w = BatchedSearchWorld(cfg, B, seed=seed)
    obs = w.reset(seed=seed)
    assert np.all((obs >= w.obs_low) & (obs <= w.obs_high))
    found_before = w.found.copy()
    for a in actions:
        r = w.step(np.array(a))
        for o in (r.obs, r.final_obs):
            assert o.dtype == np.float32 and np.all((o >= w.obs_low) & (o <= w.obs_high))
        x, y = w.pos[..., 0], w.pos[..., 1]
        inside = (x >= 0) & (x <= cfg.area_width_m) & (y >= 0) & (y <= cfg.area_height_m)
        assert np.all(inside[w.operative])
        # Targets found never decrease within an episode, and found implies an estimate.
        cont = ~r.done
        assert np.all(w.found[cont] >= found_before[cont])
        assert np.all(np.isfinite(w.estimates[w.found]))
        assert np.all(np.isnan(w.estimates[~w.found]))
        # Rewards: inoperative drones earn nothing; a crash is exactly on the crash step.
        assert np.all(r.rewards[~r.acted] == 0.0)
        assert np.all(r.crashed <= r.acted)
        assert np.all(r.terminated & r.truncated == 0)
        assert np.all(w.t <= cfg.max_steps)
        found_before = w.found.copy()


DRAWS = {
    "failures": {"probability_per_step": [0.0, 0.05], "off_share": 0.3},
    "wind": {"speed_mps": [0.0, 3.0], "gust_ratio": [0.0, 1.0], "off_share": 0.3},
    "targets_motion": {"speed_mps": [0.1, 2.0], "off_share": 0.3},
    "targets_prior": {"hot_spots": [1, 4], "sigma_m": [0.5, 5.0], "mass_in_spots": [0, 1]},
}
FEATURES = ["paper", "time", "coverage", "frontier", "wind", "prior"]
DRAWN = WorldConfig(
    **{**CFG.model_dump(exclude={"observation"}), "episode_draws": DRAWS},
    observation={**CFG.observation.model_dump(), "features": FEATURES},
)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(actions=joint_actions, seed=st.integers(0, 2**16))
def test_bounds_hold_in_worlds_drawn_per_episode(actions, seed):
    w = BatchedSearchWorld(DRAWN, B, seed=seed)
    obs = w.reset(seed=seed)
    assert np.all((obs >= w.obs_low) & (obs <= w.obs_high))
    for a in actions:
        r = w.step(np.array(a))
        for o in (r.obs, r.final_obs):
            assert np.all(np.isfinite(o)) and np.all((o >= w.obs_low) & (o <= w.obs_high))
        inside = (w.pos >= 0).all(-1) & (w.pos <= [DRAWN.area_width_m, DRAWN.area_height_m]).all(-1)
        assert np.all(inside[w.operative])
        assert np.all((w.targets >= 0) & (w.targets <= [20.0, 15.0]))
        assert w.prior_cells is not None and np.allclose(w.prior_cells.sum(axis=1), 1.0)
