"""Statistics of evaluation episodes: per-policy summaries and paired comparisons.

The policies play the same episodes (``agents.rollout.play_episodes``), so a comparison uses
the per-episode differences: a paired bootstrap confidence interval of the mean difference
(``scipy.stats.bootstrap``) and the Wilcoxon signed-rank test (``scipy.stats.wilcoxon``).
Both are exact about what they assume: the bootstrap resamples episodes, the Wilcoxon test
assumes nothing about the shape of the return distribution (team returns are far from
normal: clusters at 2700 - 0.3 n, 1800 - ..., and -1500 for a team that crashed). Per-policy
intervals are scipy's too: Student-t for means, Wilson for the success rate.
"""

from __future__ import annotations

from typing import Any

import numpy as np

CONFIDENCE = 0.95


def mean_ci(values: np.ndarray, confidence: float = CONFIDENCE) -> dict[str, float]:
    """Mean, sample std and Student-t confidence interval of the mean (NaNs dropped).

    The interval is ``scipy.stats.ttest_1samp(...).confidence_interval``.

    :returns: ``mean``, ``std``, ``ci_low``, ``ci_high``, ``n``; NaN where undefined (no
        values, or one value for the std and interval).
    """
    from scipy import stats as sps

    v = np.asarray(values, dtype=np.float64)
    v = v[~np.isnan(v)]
    n = int(v.size)
    if n == 0:
        nan = float("nan")
        return {"mean": nan, "std": nan, "ci_low": nan, "ci_high": nan, "n": 0}
    mean = float(v.mean())
    if n == 1:
        return {"mean": mean, "std": float("nan"), "ci_low": mean, "ci_high": mean, "n": 1}
    std = float(v.std(ddof=1))
    if std == 0.0:  # e.g. no crashes in any episode; scipy would warn of precision loss
        return {"mean": mean, "std": 0.0, "ci_low": mean, "ci_high": mean, "n": n}
    ci = sps.ttest_1samp(v, 0.0).confidence_interval(confidence)
    return {"mean": mean, "std": std, "ci_low": float(ci.low), "ci_high": float(ci.high), "n": n}


def wilson_ci(successes: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Wilson score interval of a proportion (sensible at 0 % and 100 %); NaNs if ``n == 0``.

    ``scipy.stats.binomtest(...).proportion_ci(method="wilson")``, without continuity
    correction.
    """
    from scipy import stats as sps

    if n == 0:
        return float("nan"), float("nan")
    ci = sps.binomtest(successes, n).proportion_ci(confidence, method="wilson")
    return float(ci.low), float(ci.high)


def _mean_diff(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
    """The statistic of ``paired_bootstrap``: ``mean(a - b)`` along ``axis`` (vectorised)."""
    return np.asarray(np.mean(a - b, axis=axis))


def paired_bootstrap(
    a: np.ndarray,
    b: np.ndarray,
    n_boot: int = 10_000,
    seed: int = 0,
    confidence: float = CONFIDENCE,
) -> dict[str, float]:
    """Percentile bootstrap CI of ``mean(a - b)`` resampling episodes (pairs kept together).

    ``scipy.stats.bootstrap(paired=True, method="percentile")`` from a generator seeded with
    ``seed``, so the interval is reproducible.
    """
    from scipy import stats as sps

    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.shape != b.shape or a.ndim != 1 or a.size == 0:
        raise ValueError(f"paired samples must be 1-D of one length, got {a.shape}, {b.shape}")
    mean_diff = float(np.mean(a - b))
    if a.size == 1:  # one pair: every resample is that pair (scipy needs two observations)
        return {"mean_diff": mean_diff, "ci_low": mean_diff, "ci_high": mean_diff}
    res = sps.bootstrap(
        (a, b),
        _mean_diff,
        paired=True,
        vectorized=True,
        n_resamples=n_boot,
        batch=1000,  # bounds memory to 1000 x n indices; same draws as one big batch
        confidence_level=confidence,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    ci = res.confidence_interval
    return {"mean_diff": mean_diff, "ci_low": float(ci.low), "ci_high": float(ci.high)}


def wilcoxon_p(a: np.ndarray, b: np.ndarray) -> float:
    """Two-sided Wilcoxon signed-rank p-value of ``a - b``; 1.0 if all differences are 0."""
    from scipy import stats as sps

    diff = np.asarray(a, dtype=np.float64) - np.asarray(b, dtype=np.float64)
    if not np.any(diff != 0):
        return 1.0
    return float(sps.wilcoxon(diff, zero_method="wilcox", alternative="two-sided").pvalue)


def compare(
    a: np.ndarray, b: np.ndarray, seed: int = 0, alpha: float = 1 - CONFIDENCE
) -> dict[str, Any]:
    """Paired comparison of per-episode values of policy A against policy B.

    ``a_better`` is True when the bootstrap interval of the mean difference lies above 0 and
    the Wilcoxon test rejects equality at ``alpha``; ``b_better`` the mirror case.
    """
    boot = paired_bootstrap(a, b, seed=seed)
    p = wilcoxon_p(a, b)
    return {
        **boot,
        "wilcoxon_p": p,
        "a_better": bool(boot["ci_low"] > 0 and p < alpha),
        "b_better": bool(boot["ci_high"] < 0 and p < alpha),
    }


def summarize(episodes: dict[str, np.ndarray]) -> dict[str, Any]:
    """Summary of one policy's episodes (the per-episode arrays of ``play_episodes``)."""
    ret = mean_ci(episodes["team_return"])
    success = np.asarray(episodes["success"], dtype=bool)
    n = int(success.size)
    s_low, s_high = wilson_ci(int(success.sum()), n)
    steps = np.asarray(episodes["steps"], dtype=np.float64)
    return {
        "episodes": n,
        "team_return": ret,
        "success_rate": float(success.mean()) if n else float("nan"),
        "success_ci": [s_low, s_high],
        "targets_found": mean_ci(episodes["targets_found"])["mean"],
        "steps_to_find_all": mean_ci(steps[success]),
        "crashes_per_episode": mean_ci(episodes["crashes"])["mean"],
        "area_covered": mean_ci(episodes["area_covered"])["mean"],
        "localisation_error_m": mean_ci(episodes["localisation_error_m"])["mean"],
        # Beyond the paper (envs.dynamics): drones lost in flight, counted apart from crashes;
        # the estimates against the moving targets' true positions at the episode's end.
        "failures_per_episode": _mean_of(episodes, "failures"),
        "localisation_error_end_m": _mean_of(episodes, "localisation_error_end_m"),
    }


def _mean_of(episodes: dict[str, np.ndarray], key: str) -> float:
    """The mean of an episode key, NaN if the episodes do not have it (older results)."""
    return mean_ci(episodes[key])["mean"] if key in episodes else float("nan")
