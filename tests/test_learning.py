"""One honest learning test: a short DA2C run beats the random policy by a clear margin.

A small world (one drone, one target, 15 x 15 m, 60-step episodes, the default noise): the
uniformly random drone often leaves the area (-500) and finds the target in about half the
episodes (mean team return about 440 on these evaluation seeds). About 36k world-steps of
training (a few seconds) teach the drone not to crash and to look around.

Margins measured with training seeds 0-5 (same evaluation seeds): stochastic team return
862-890 (random + 426..454), deterministic 623-709 (random + 187..273). The thresholds below
are about half of the smallest margin seen.
"""

from __future__ import annotations

import torch as th

from dronesearch.agents.baselines import baseline_team
from dronesearch.agents.config import BaselinesConfig, LearnerConfig
from dronesearch.agents.coordinator import Coordinator
from dronesearch.agents.rollout import play_episodes
from dronesearch.envs.config import WorldConfig

WORLD = WorldConfig(area_width_m=15, area_height_m=15, max_steps=60, n_drones=1, n_targets=1)
LEARNER = LearnerConfig(
    n_steps=16,
    learning_rate=1e-3,
    ent_coef=0.01,
    reward_scale=0.01,
    policy_kwargs={"net_arch": {"pi": [64, 64], "vf": [64, 64]}},
)
EVAL_SEED, EPISODES = 2024, 200


def test_short_training_beats_random():
    threads = th.get_num_threads()
    th.set_num_threads(1)
    try:
        coord = Coordinator(WORLD, LEARNER, n_worlds=16, seed=0)
        for _ in range(150):
            coord.train_iteration()
    finally:
        th.set_num_threads(threads)
    random_team = baseline_team("random", WORLD, BaselinesConfig(), seed=0)
    rand = play_episodes(WORLD, random_team, EPISODES, 100, seed=EVAL_SEED)["team_return"].mean()
    stoch = play_episodes(WORLD, coord.team(), EPISODES, 100, seed=EVAL_SEED, deterministic=False)
    det = play_episodes(WORLD, coord.team(), EPISODES, 100, seed=EVAL_SEED, deterministic=True)
    assert stoch["team_return"].mean() > rand + 200, (stoch["team_return"].mean(), rand)
    assert det["team_return"].mean() > rand + 90, (det["team_return"].mean(), rand)
    assert stoch["crashes"].mean() < 0.1 and det["crashes"].mean() < 0.1
