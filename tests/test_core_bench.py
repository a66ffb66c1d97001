"""``dronesearch bench``: the world suite runs, prints a table or JSON, and rejects bad flags."""

from __future__ import annotations

import json

import pytest

from dronesearch.cli import bench
from dronesearch.experiment.errors import UserError

QUICK = ["--seconds", "0.01", "--repeat", "1", "--worlds", "1,3"]


def test_world_suite_json(capsys):
    assert bench.main(["--json", *QUICK]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["suite"] == "world" and out["machine"]["cpus"] >= 1
    core = [r for r in out["results"] if r["bench"] == "core"]
    assert [(r["features"], r["worlds"]) for r in core] == [
        ("paper", 1),
        ("paper", 3),
        ("paper,time,coverage", 1),
        ("paper,time,coverage", 3),
    ]
    assert all(r["drone_steps_per_s"] > 0 for r in core)
    assert all(
        r["drone_steps_per_s"] == pytest.approx(3 * r["world_steps_per_s"], abs=2) for r in core
    )
    pz = out["results"][-1]
    assert pz["bench"] == "pettingzoo" and (
        pz.get("env_steps_per_s", 0) > 0 or "skipped" in pz["note"]
    )


def test_world_suite_table(capsys):
    assert bench.main(QUICK) == 0
    text = capsys.readouterr().out
    assert text.splitlines()[0].split()[:4] == ["bench", "features", "worlds", "drone_steps_per_s"]
    assert "load average" in text


def test_suites_are_the_suite_functions():
    from dronesearch.bench import train_suite, world_suite

    assert {"world": world_suite.run, "train": train_suite.run} == bench.SUITES


@pytest.mark.parametrize(
    "bad", [["--worlds", "1,x"], ["--worlds", "0"], ["--worlds", "1000000000000"]]
)
def test_bad_worlds_are_user_errors(bad):
    with pytest.raises(UserError, match="--worlds"):
        bench.main(bad)


@pytest.mark.parametrize("bad", [["--seconds", "0"], ["--seconds", "nan"], ["--seed", "-1"]])
def test_bad_numbers_are_usage_errors(bad, capsys):
    with pytest.raises(SystemExit) as exc:
        bench.main(bad)
    assert exc.value.code == 2 and bad[0] in capsys.readouterr().err
