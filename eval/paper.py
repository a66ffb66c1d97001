"""The mean team returns Yehoshua et al. report, to print beside ours (section VI, Fig. 6)."""

from __future__ import annotations

from dronesearch.envs.config import WorldConfig

PAPER_TABLE = {"learned": 1388.36, "random": -1314.72, "wall_avoiding": -247.56}
"""Mean team returns over 500 evaluation episodes reported by Yehoshua et al. (section VI)
for 3 drones and 3 targets; the paper calls ``wall_avoiding`` "collision-free"."""

PAPER_FIVE_DRONES = {"learned": 1827.0}
"""The paper's team of five drones with three targets (500 evaluation runs)."""


def paper_figures(world: WorldConfig) -> dict[str, float]:
    """The paper's reported mean returns for this world, if it is the paper's set-up."""
    paper_like = (
        world.area_width_m == 60.0
        and world.area_height_m == 45.0
        and world.max_steps == 900
        and world.n_targets == 3
    )
    if not paper_like:
        return {}
    if world.n_drones == 3:
        return dict(PAPER_TABLE)
    if world.n_drones == 5:
        return dict(PAPER_FIVE_DRONES)
    return {}
