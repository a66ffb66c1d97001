"""Long learning checks on the paper's world (``make test-slow``; CI skips them).

They train ``configs/fast.yaml`` for its whole budget (6 M world-steps) and check the greedy
learned team against the baselines on fixed paired evaluation episodes. About 5 minutes on
2 cores (the README's timings), about 15 on cores 3x slower.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from dronesearch.eval.evaluate import evaluate_run
from dronesearch.experiment.config import load_config
from dronesearch.train.run import train_run

FAST = Path(__file__).resolve().parent.parent / "configs" / "fast.yaml"


@pytest.mark.slow
def test_fast_config_learns_to_search_the_paper_world(tmp_path: Path) -> None:
    # Seed 0 of today's fast.yaml (the learning rate ramped in) scored 2638.5 greedy on 500
    # episodes (98.8% finding every target, no crash) and 2631.2 with 98% on the 100 episodes
    # this test plays (`dronesearch eval RUN --episodes 100`). On those 100, seeds 1-4
    # scored 2663.6, 2640.9, 2661.5, 2655.8 (99-100%), so another CPU's floating point,
    # which makes another run, still passes. Before the ramp (ablations/fast_no_warmup.yaml)
    # seed 0 scored 2658.5 there; the inset memory without the stagnation feature has seeds
    # whose greedy teams loop (2566.3 on 500 episodes), and an earlier fast.yaml scored 2278
    # on 500.
    cfg = load_config(FAST, ["train.final_eval_episodes=0"])
    run = train_run(cfg, tmp_path, progress=False)
    summary = evaluate_run(run, ["learned", "wall_avoiding"], episodes=100, write=False)
    learned = summary["policies"]["learned"]
    baseline = summary["policies"]["wall_avoiding"]
    assert learned["team_return"]["mean"] > 2615
    assert learned["success_rate"] >= 0.96
    assert learned["team_return"]["mean"] > baseline["team_return"]["mean"] + 1500
    assert learned["crashes_per_episode"] < 0.02
