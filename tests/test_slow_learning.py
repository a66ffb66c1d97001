"""Long learning checks on the paper's world (``make test-slow``; CI skips them).

They train ``configs/fast.yaml`` for part of its budget and check the learned team against
the baselines on fixed paired evaluation episodes. About 5 minutes on 2 cores.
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
    # 5 M world-steps: about 40% of fast.yaml's budget. On seed 0 the training return had
    # passed 2400 (90% of episodes finding every target) by then.
    cfg = load_config(FAST, ["train.total_steps=5000000", "train.final_eval_episodes=0"])
    run = train_run(cfg, tmp_path, progress=False)
    summary = evaluate_run(run, ["learned", "wall_avoiding"], episodes=100, write=False)
    learned = summary["policies"]["learned"]
    baseline = summary["policies"]["wall_avoiding"]
    assert learned["team_return"]["mean"] > 1500
    assert learned["team_return"]["mean"] > baseline["team_return"]["mean"] + 1000
    assert learned["crashes_per_episode"] < 0.1
