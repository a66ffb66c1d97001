"""The text ``dronesearch eval`` prints: one row per policy, then the paired comparisons."""

from __future__ import annotations

from typing import Any

import numpy as np

from dronesearch.eval.outputs import with_current_names


def format_table(summary: dict[str, Any]) -> str:
    """The terminal table: one row per policy, the paper's mean beside ours, then the tests.

    ``summary`` may be an old ``eval.json``: a baseline's former name shows as today's.
    """
    summary = with_current_names(summary)
    paper = summary.get("paper", {})
    w = max([14, *(len(name) for name in summary["policies"])])
    head = (
        f"{'policy':<{w}} {'return mean ± std':>19} {'95% CI':>20} {'paper':>9} {'success':>8} "
        f"{'targets':>7} {'steps*':>7} {'crashes':>7} {'failed':>6} {'area':>6} {'loc.err':>7}"
    )
    lines = [head, "-" * len(head)]
    for name, s in summary["policies"].items():
        r = s["team_return"]
        steps = s["steps_to_find_all"]["mean"]
        lines.append(
            f"{name:<{w}} {r['mean']:>9.1f} ± {_num(r['std'], 7, 1)} "
            f"{'[' + format(r['ci_low'], '.1f') + ', ' + format(r['ci_high'], '.1f') + ']':>20} "
            f"{_num(paper.get(name), 9, 2)} {s['success_rate']:>8.1%} {s['targets_found']:>7.2f} "
            f"{_num(steps, 7, 1)} {s['crashes_per_episode']:>7.3f} "
            f"{_num(s.get('failures_per_episode'), 6, 3)} {s['area_covered']:>6.1%} "
            f"{_num(s['localisation_error_m'], 7, 2)}"
        )
    lines.append(
        f"{summary['episodes']} paired episodes per policy, seed {summary['seed']}, "
        f"{'greedy' if summary['deterministic'] else 'sampled'} learned actions. "
        "steps* = steps to find all targets (successes only); failed = drones failed in "
        "flight (world.failures); area = team coverage of the grid cells; loc.err in m."
    )
    if paper:
        lines.append("paper = Yehoshua et al., section VI (wall_avoiding = 'collision-free').")
    for c in summary["comparisons"]:
        verdict = (
            f"{c['a']} better"
            if c["a_better"]
            else f"{c['b']} better"
            if c["b_better"]
            else "no significant difference"
        )
        lines.append(
            f"{c['a']} - {c['b']}: {c['mean_diff']:+.1f} [{c['ci_low']:+.1f}, {c['ci_high']:+.1f}] "
            f"(paired bootstrap 95% CI), Wilcoxon p = {c['wilcoxon_p']:.2g}: {verdict}"
        )
    return "\n".join(lines)


def _num(value: float | None, width: int, digits: int) -> str:
    if value is None or not np.isfinite(value):
        return f"{'-':>{width}}"
    return f"{value:>{width}.{digits}f}"
