"""The envs' docstrings (Gymnasium's sections) agree with their spaces and the layout."""

from __future__ import annotations

import re

import pytest

from dronesearch.envs.config import WorldConfig
from dronesearch.envs.core import ACTION_NAMES
from dronesearch.envs.drone_search_v0 import DroneSearchParallelEnv
from dronesearch.envs.observation import observation_layout
from dronesearch.envs.single_drone import SingleDroneEnv

SECTIONS = [
    "## Description",
    "## Action Space",
    "## Observation Space",
    "## Rewards",
    "## Starting State",
    "## Episode End",
    "## Arguments",
    "## Version History",
]


def spaces_of(cls):
    e = cls()
    if isinstance(e, DroneSearchParallelEnv):
        return e.observation_space("drone_0"), e.action_space("drone_0")
    return e.observation_space, e.action_space


def section(doc: str, name: str) -> str:
    start = doc.index(f"## {name}")
    end = doc.find("\n    ## ", start + 1)
    return doc[start : end if end >= 0 else None]


def table_rows(text: str) -> list[list[str]]:
    """Cells of the body rows of the first markdown table in ``text``."""
    rows = [line.strip() for line in text.splitlines() if line.strip().startswith("|")]
    return [[c.strip() for c in r.strip("|").split("|")] for r in rows[2:]]


@pytest.fixture(params=[SingleDroneEnv, DroneSearchParallelEnv], ids=["single", "parallel"])
def env_cls(request):
    return request.param


def test_sections_in_gymnasium_order(env_cls):
    doc = env_cls.__doc__
    positions = [doc.index(s) for s in SECTIONS]
    assert positions == sorted(positions)


def test_documented_action_space_matches(env_cls):
    _, act_space = spaces_of(env_cls)
    text = section(env_cls.__doc__, "Action Space")
    n = int(re.search(r"Discrete\((\d+)\)", text).group(1))
    assert n == act_space.n
    rows = table_rows(text)
    assert [int(r[0]) for r in rows] == list(range(act_space.n))
    assert tuple(r[1] for r in rows) == ACTION_NAMES


def test_documented_observation_space_matches(env_cls):
    obs_space, _ = spaces_of(env_cls)
    text = section(env_cls.__doc__, "Observation Space")
    shape = re.search(r"Box\(low, high, \((\d+),\), (\w+)\)", text)
    assert (int(shape.group(1)),) == obs_space.shape
    assert shape.group(2) == obs_space.dtype.name
    layout = observation_layout(WorldConfig())
    rows = table_rows(text)
    assert len(rows) == len(layout)
    for row, slot in zip(rows, layout, strict=True):
        assert (int(row[0]), row[1], float(row[2]), float(row[3])) == (
            slot.index,
            slot.name,
            slot.low,
            slot.high,
        )
        assert obs_space.low[slot.index] == slot.low and obs_space.high[slot.index] == slot.high


def test_episode_end_items_are_marked(env_cls):
    text = section(env_cls.__doc__, "Episode End")
    items = re.findall(r"^\s*\d+\. (\w+):", text, flags=re.MULTILINE)
    assert items and set(items) <= {"Termination", "Truncation"}
    assert "Truncation" in items and "Termination" in items
