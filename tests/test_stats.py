"""Statistics of the evaluation on inputs with known answers."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from dronesearch.eval.stats import (
    compare,
    mean_ci,
    paired_bootstrap,
    summarize,
    wilcoxon_p,
    wilson_ci,
)
from dronesearch.experiment.records import jsonable


def test_mean_ci_known_values():
    r = mean_ci(np.array([1.0, 2.0, 3.0, 4.0, 5.0]))
    assert r["mean"] == 3.0 and r["n"] == 5
    assert r["std"] == pytest.approx(math.sqrt(2.5))
    half = 2.7764451051977987 * math.sqrt(2.5) / math.sqrt(5)  # t(0.975, 4)
    assert r["ci_low"] == pytest.approx(3.0 - half) and r["ci_high"] == pytest.approx(3.0 + half)


def test_mean_ci_drops_nan_and_handles_tiny_samples():
    assert mean_ci(np.array([np.nan, 2.0, 4.0]))["mean"] == 3.0
    one = mean_ci(np.array([7.0]))
    assert one["mean"] == 7.0 and math.isnan(one["std"]) and one["n"] == 1
    assert math.isnan(mean_ci(np.array([np.nan]))["mean"])
    zero = mean_ci(np.zeros(20))  # e.g. no crashes: a zero-width interval, no scipy warning
    assert zero == {"mean": 0.0, "std": 0.0, "ci_low": 0.0, "ci_high": 0.0, "n": 20}


def test_mean_ci_is_the_student_t_interval():
    v = np.random.default_rng(2).normal(50.0, 20.0, 300)
    r = mean_ci(v)
    half = 1.967929669 * v.std(ddof=1) / math.sqrt(v.size)  # t(0.975, 299)
    assert r["ci_low"] == pytest.approx(v.mean() - half) and r["ci_high"] == pytest.approx(
        v.mean() + half
    )


def test_wilson_interval_known_values():
    lo, hi = wilson_ci(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)
    lo, hi = wilson_ci(10, 10)
    assert hi == pytest.approx(1.0) and lo == pytest.approx(0.7225, abs=1e-4)
    assert all(math.isnan(x) for x in wilson_ci(0, 0))


@pytest.mark.parametrize(("k", "n"), [(0, 10), (3, 7), (37, 500), (499, 500)])
def test_wilson_interval_is_the_score_formula(k, n):
    z = 1.959963984540054  # norm.ppf(0.975)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    lo, hi = wilson_ci(k, n)
    assert lo == pytest.approx(max(0.0, centre - half), abs=1e-12)
    assert hi == pytest.approx(min(1.0, centre + half), abs=1e-12)


def test_paired_bootstrap():
    a = np.arange(50, dtype=float)
    const = paired_bootstrap(a + 3.0, a)
    assert const == {"mean_diff": 3.0, "ci_low": 3.0, "ci_high": 3.0}
    rng = np.random.default_rng(0)
    noise = rng.normal(0, 1, 400)
    r = paired_bootstrap(a.repeat(8) + 0.5 + noise, a.repeat(8))
    # the mean difference is 0.5 + mean(noise); its standard error is about 1 / sqrt(400)
    assert r["ci_low"] < r["mean_diff"] < r["ci_high"]
    assert r["ci_high"] - r["ci_low"] == pytest.approx(2 * 1.96 / 20, rel=0.15)
    # the percentile interval of a mean is close to mean +/- 1.96 sd / sqrt(n) (sd with ddof=0)
    half = 1.96 * noise.std() / math.sqrt(noise.size)
    assert r["ci_low"] == pytest.approx(r["mean_diff"] - half, abs=0.1 * half)
    assert r["ci_high"] == pytest.approx(r["mean_diff"] + half, abs=0.1 * half)
    assert paired_bootstrap(a.repeat(8) + noise, a.repeat(8), seed=3) == paired_bootstrap(
        a.repeat(8) + noise, a.repeat(8), seed=3
    )  # seeded: the same interval every time
    assert paired_bootstrap(np.array([2.0]), np.array([1.0])) == {
        "mean_diff": 1.0,
        "ci_low": 1.0,
        "ci_high": 1.0,
    }
    with pytest.raises(ValueError):
        paired_bootstrap(np.zeros(3), np.zeros(4))


def test_wilcoxon_known_values():
    d = np.arange(1.0, 11.0)
    assert wilcoxon_p(d, np.zeros(10)) == pytest.approx(2 / 1024)  # exact: all ranks positive
    assert wilcoxon_p(np.ones(5), np.ones(5)) == 1.0


def test_compare_says_which_is_better():
    rng = np.random.default_rng(1)
    b = rng.normal(0, 100, 300)
    better = compare(b + 50 + rng.normal(0, 5, 300), b)
    assert better["a_better"] and not better["b_better"] and better["wilcoxon_p"] < 1e-6
    worse = compare(b - 50, b)
    assert worse["b_better"] and not worse["a_better"]
    same = compare(b + rng.normal(0, 1, 300), b)
    assert not same["a_better"] and not same["b_better"]


def test_summarize_counts_steps_of_successes_only():
    ep = {
        "team_return": np.array([2600.0, 900.0, -1500.0, 2500.0]),
        "success": np.array([True, False, False, True]),
        "targets_found": np.array([3, 1, 0, 3]),
        "steps": np.array([100, 900, 50, 200]),
        "crashes": np.array([0, 0, 3, 1]),
        "area_covered": np.array([0.5, 0.7, 0.1, 0.6]),
        "localisation_error_m": np.array([0.2, 0.4, np.nan, 0.3]),
    }
    s = summarize(ep)
    assert s["episodes"] == 4 and s["success_rate"] == 0.5
    assert s["steps_to_find_all"]["mean"] == 150.0
    assert s["targets_found"] == 1.75 and s["crashes_per_episode"] == 1.0
    assert s["localisation_error_m"] == pytest.approx(0.3)
    assert s["team_return"]["mean"] == 1125.0
    text = json.dumps(jsonable({"x": float("nan"), "y": [np.float32(1.5), np.int64(2)]}))
    assert json.loads(text) == {"x": None, "y": [1.5, 2]}
