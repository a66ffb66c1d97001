"""Helpers shared by the Gymnasium and PettingZoo faces of the world."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, TypeVar

import numpy as np

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import EPISODE_KEYS, N_ACTIONS, StepResult
from dronesearch.envs.draws import ALL_DRAW_KEYS

RENDER_MODES = ["rgb_array", "human"]
RENDER_FPS = 10


def resolve_world_config(
    config: WorldConfig | Mapping[str, Any] | None, overrides: Mapping[str, Any]
) -> WorldConfig:
    """A ``WorldConfig`` from a config (object or dict) plus keyword overrides.

    Overrides are world keys (``n_drones=2``); a dict value merges into its section
    (``camera={"fov_deg": 90}`` keeps the other camera fields).

    :raises ValueError: (pydantic's ``ValidationError``) naming the bad key and value.
    """
    if isinstance(config, WorldConfig):
        data: dict[str, Any] = config.model_dump()
    elif config is None:
        data = {}
    elif isinstance(config, Mapping):
        data = dict(config)
    else:
        raise TypeError(f"config must be a WorldConfig, a mapping or None, got {type(config)}")
    for key, value in overrides.items():
        if isinstance(value, Mapping) and isinstance(data.get(key), Mapping):
            data[key] = {**data[key], **value}
        else:
            data[key] = value
    if not overrides and isinstance(config, WorldConfig):
        return config
    return WorldConfig.model_validate(data)


def check_render_mode(render_mode: str | None) -> None:
    """Raise ``ValueError`` unless ``render_mode`` is None or one of ``RENDER_MODES``."""
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode must be one of {RENDER_MODES} or None, got {render_mode!r}")


def check_render_call(render_mode: str | None, mode: str | None) -> None:
    """Validate the legacy ``render(mode)`` argument (RLlib's PettingZoo wrapper passes one).

    None or the env's own ``render_mode`` is accepted (and ignored); any other value raises
    ``ValueError``: the mode is chosen once, when the env is built.
    """
    if mode is None or mode == render_mode:
        return
    check_render_mode(mode)
    raise ValueError(
        f"render(mode={mode!r}) but this env was built with render_mode={render_mode!r}; "
        "the render mode is fixed at construction: build the env with render_mode=..."
    )


def step_limit(overrides: dict[str, Any], name: str, value: int | None) -> dict[str, Any]:
    """``overrides`` with ``max_steps`` set from a client's own name for it (``max_cycles``).

    :raises ValueError: both names are given with different values.
    """
    if value is None:
        return overrides
    given = overrides.get("max_steps")
    if given is not None and given != value:
        raise ValueError(f"{name}={value} and max_steps={given} disagree; give one of them")
    return {**overrides, "max_steps": value}


def check_action(agent: str, action: Any) -> int:
    """One drone's action as an int, or ``ValueError`` naming the drone and the value."""
    a = np.asarray(action)
    ok = a.size == 1 and (
        a.dtype.kind in "iu" or (a.dtype.kind == "f" and bool(np.isfinite(a)) and a == np.round(a))
    )
    if ok and 0 <= int(a.reshape(())) < N_ACTIONS:
        return int(a.reshape(()))
    raise ValueError(
        f"action of {agent} must be an integer in [0, {N_ACTIONS - 1}], got {action!r}"
        f" (dtype {a.dtype}, shape {a.shape})"
    )


def lost_info(res: StepResult, world: int | np.integer, drone: int) -> dict[str, bool]:
    """The info of a drone lost on this step: ``{"crashed": True}`` or ``{"failed": True}``."""
    if res.failed is not None and res.failed[world, drone]:
        return {"failed": True}
    return {"crashed": True}


def team_stats(episodes: Mapping[str, np.ndarray], row: int = 0) -> dict[str, Any]:
    """Plain-Python team statistics of one ended episode (``envs.core.EPISODE_KEYS``).

    With ``world.episode_draws``, the values drawn for it too (``envs.draws.DRAW_KEYS``).
    """
    keys = [*EPISODE_KEYS, *(k for k in ALL_DRAW_KEYS if k in episodes)]
    return {key: episodes[key][row].item() for key in keys}


T = TypeVar("T")

# Docstring sections the PettingZoo and Gymnasium envs share, written once and filled into
# both by ``fill_shared_docs`` (tests/test_env_docs.py checks them against the spaces).
SHARED_DOCS = {
    "action_table": """\
| action | name      | effect                                                 |
    |--------|-----------|--------------------------------------------------------|
    | 0      | north     | move north at 1 m/s for one step                       |
    | 1      | east      | move east                                              |
    | 2      | south     | move south                                             |
    | 3      | west      | move west                                              |
    | 4      | yaw_left  | hover and turn the camera +30 degrees (counterclockwise)|
    | 5      | yaw_right | hover and turn the camera -30 degrees (clockwise)      |

    Direction, speed and yaw get zero-mean Gaussian noise (std 0.1 rad, 0.1 m/s, 0.1 rad).""",
    "observation_table": """\
| index | name           | min  | max | meaning                                     |
    |-------|----------------|------|-----|---------------------------------------------|
    | 0     | x              | 0.0  | 1.0 | east position / area width                  |
    | 1     | y              | 0.0  | 1.0 | north position / area height                |
    | 2     | motion_cos     | -1.0 | 1.0 | cos of the direction of motion (0 = east)   |
    | 3     | motion_sin     | -1.0 | 1.0 | sin of the direction of motion              |
    | 4     | speed          | 0.0  | 2.0 | speed / commanded speed (0 while hovering)  |
    | 5     | yaw_cos        | -1.0 | 1.0 | cos of the camera yaw                       |
    | 6     | yaw_sin        | -1.0 | 1.0 | sin of the camera yaw                       |
    | 7     | wall_west      | 0.0  | 1.0 | distance to the west wall, capped, / cap    |
    | 8     | wall_east      | 0.0  | 1.0 | distance to the east wall, capped, / cap    |
    | 9     | wall_south     | 0.0  | 1.0 | distance to the south wall, capped, / cap   |
    | 10    | wall_north     | 0.0  | 1.0 | distance to the north wall, capped, / cap   |
    | 11    | found_fraction | 0.0  | 1.0 | targets the team has found / targets        |

    The ``time`` feature adds ``battery_left`` in [0, 1]; ``coverage`` adds the drone's own
    swept-cell grid (rows x cols values in {0, 1}); ``wind`` adds ``wind_east`` and
    ``wind_north`` (the wind / commanded speed, in [-2, 2]). ``envs.observation.observation_layout``
    lists every index of any configuration.""",
    "starting_state": """\
Targets are placed uniformly at random in the area. The drones start together about 3 m
    from the south and west walls, hovering, with the camera facing along the diagonal into
    the area (``start: random`` or ``edge`` change this).""",
}


def fill_shared_docs(cls: type[T]) -> type[T]:
    """Class decorator: replace ``{name}`` placeholders in the docstring with ``SHARED_DOCS``."""
    doc = cls.__doc__ or ""
    for key, text in SHARED_DOCS.items():
        doc = doc.replace("{" + key + "}", text)
    cls.__doc__ = doc
    return cls


Teammate = TypeVar("Teammate", bound=Callable[..., Any])


def resolve_teammates(
    teammates: Teammate | Mapping[int, Teammate] | None, drone: int, n: int, default: Teammate
) -> dict[int, Teammate]:
    """The policy of every drone but ``drone``: one for all, one per drone, or ``default``."""
    others = [i for i in range(n) if i != drone]
    given: Mapping[int, Teammate]
    if teammates is None:
        given = {}
    elif callable(teammates):
        given = dict.fromkeys(others, teammates)
    else:
        given = teammates
    bad = sorted(set(given) - set(others))
    if bad:
        raise ValueError(f"teammates must be keyed by the other drones {others}, got {bad}")
    return {i: given.get(i, default) for i in others}
