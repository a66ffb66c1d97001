"""Long learning checks on the paper's world (``make test-slow``; CI skips them).

They train ``configs/fast.yaml`` for its whole budget (6 M world-steps) and check the greedy
learned team against the baselines on fixed paired evaluation episodes. About 5 minutes on
2 cores.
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
    # Seed 0 of configs/sweeps/issue9_entropy_decay.yaml (today's fast.yaml) scored 2637.3
    # greedy on 500 episodes (98.2% finding every target, no crash), and 2624.3 with 97% on
    # the 100 episodes this test plays (`dronesearch eval RUN --episodes 100`); without the
    # frontier features the same seed scored 2255.1, with a constant entropy weight seed 3
    # scored 2363.8. The thresholds leave room for four more missed episodes in the 100
    # (another machine's floating point) and at most one crash.
    cfg = load_config(FAST, ["train.final_eval_episodes=0"])
    run = train_run(cfg, tmp_path, progress=False)
    summary = evaluate_run(run, ["learned", "wall_avoiding"], episodes=100, write=False)
    learned = summary["policies"]["learned"]
    baseline = summary["policies"]["wall_avoiding"]
    assert learned["team_return"]["mean"] > 2580
    assert learned["success_rate"] >= 0.93
    assert learned["team_return"]["mean"] > baseline["team_return"]["mean"] + 1500
    assert learned["crashes_per_episode"] < 0.02
