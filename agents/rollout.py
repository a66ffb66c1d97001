"""Play evaluation episodes of a team, batched over many worlds and paired across policies.

Episodes are played in chunks of ``n_worlds`` worlds (``autoreset=False``: a world that ends
freezes and ignores actions until the whole chunk is done). Chunk ``c`` is seeded from
``(seed, c)``, and the simulator draws fixed-size random numbers per step from streams kept
apart (layouts, dynamics, localisation), so episode ``k`` has the same target layout and the
same noise whatever policy plays it: the comparison between policies is paired. Every chunk
has exactly ``n_worlds`` worlds (the surplus of the last one is discarded), so the first
``k`` episodes of a longer evaluation are the ``k`` episodes of a shorter one.
"""

from __future__ import annotations

import numpy as np

from dronesearch.agents.team import TeamPolicy, bind_world
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import EPISODE_KEYS, BatchedSearchWorld

EXTRA_KEYS = ("episode", "drone_returns", "targets", "found", "coverage_grid")
"""Keys returned besides ``EPISODE_KEYS``: the episode index, each drone's return (E, N),
the target layout (E, T, 2), which targets were found (E, T) and the team's coverage grid
(E, rows, cols) bool."""


def chunk_seed(seed: int, chunk: int) -> int:
    """Seed of chunk ``chunk`` of an evaluation seeded with ``seed``."""
    return int(np.random.SeedSequence([seed, chunk]).generate_state(1, np.uint64)[0])


def start_chunk(
    cfg: WorldConfig, team: TeamPolicy, n_worlds: int, seed: int
) -> tuple[BatchedSearchWorld, np.ndarray]:
    """The worlds of one chunk, reset with the chunk's seed, and the team reseeded with it.

    The team is also given the chunk's world (``TeamPolicy``'s ``bind_world``), if it reads it.

    :returns: the batched world (``autoreset=False``, coverage tracked) and its first
        observations.
    """
    sim = BatchedSearchWorld(
        cfg, n_worlds=n_worlds, seed=seed, autoreset=False, track_coverage=True
    )
    reseed = getattr(team, "reseed", None)
    if callable(reseed):
        reseed(seed)
    obs = sim.reset(seed=seed)
    bind_world(team, sim)
    return sim, obs


def start_episode(
    cfg: WorldConfig, team: TeamPolicy, episode: int, n_worlds: int, seed: int
) -> tuple[BatchedSearchWorld, np.ndarray, int]:
    """Set up the chunk that plays evaluation episode ``episode``, as ``play_episodes`` does.

    :returns: the chunk's world and first observations (see ``start_chunk``) and the index
        of the episode's world in the chunk.
    """
    if episode < 0:
        raise ValueError(f"episode must be >= 0, got {episode}")
    if n_worlds < 1:
        raise ValueError(f"n_worlds must be >= 1, got {n_worlds}")
    chunk, index = divmod(episode, n_worlds)
    sim, obs = start_chunk(cfg, team, n_worlds, chunk_seed(seed, chunk))
    return sim, obs, index


def play_episodes(
    world: WorldConfig,
    team: TeamPolicy,
    episodes: int,
    n_worlds: int,
    seed: int,
    deterministic: bool = True,
) -> dict[str, np.ndarray]:
    """Play ``episodes`` episodes of ``team`` and return per-episode arrays.

    :returns: ``EPISODE_KEYS`` arrays of length ``episodes`` plus ``EXTRA_KEYS``.
    """
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    if n_worlds < 1:
        raise ValueError(f"n_worlds must be >= 1, got {n_worlds}")
    if team.n_drones != world.n_drones:
        raise ValueError(
            f"the team has {team.n_drones} drones but the world config has {world.n_drones}"
        )
    parts: list[dict[str, np.ndarray]] = []
    n_chunks = -(-episodes // n_worlds)
    for c in range(n_chunks):
        keep = min(n_worlds, episodes - c * n_worlds)
        parts.append(_play_chunk(world, team, n_worlds, keep, chunk_seed(seed, c), deterministic))
    out = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    out["episode"] = np.arange(episodes)
    return out


def _play_chunk(
    cfg: WorldConfig,
    team: TeamPolicy,
    n_worlds: int,
    keep: int,
    seed: int,
    deterministic: bool,
) -> dict[str, np.ndarray]:
    """Play one chunk of ``n_worlds`` episodes and keep the first ``keep`` of them."""
    sim, obs = start_chunk(cfg, team, n_worlds, seed)
    targets = sim.targets[:keep].copy()
    stats: dict[str, np.ndarray] = {}
    episode_start = np.ones(n_worlds, dtype=bool)
    while not sim.ended[:keep].all():
        actions = team.act(obs, episode_start, deterministic=deterministic)
        res = sim.step(actions)
        obs = res.obs
        episode_start = np.zeros(n_worlds, dtype=bool)
        if res.episodes:
            idx = res.episodes["world"]
            for key, values in res.episodes.items():
                if key == "world":
                    continue
                if key not in stats:
                    stats[key] = np.zeros((n_worlds, *values.shape[1:]), dtype=values.dtype)
                stats[key][idx] = values
    out = {k: v[:keep] for k, v in stats.items()}
    assert all(k in out for k in EPISODE_KEYS)
    assert sim.coverage is not None
    rows, cols = cfg.grid_shape
    out["coverage_grid"] = sim.coverage[:keep].any(axis=1).reshape(keep, rows, cols)
    out["targets"] = targets
    out["found"] = sim.found[:keep].copy()
    return out
