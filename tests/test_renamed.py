"""A baseline's former name (``sweep``, now ``lawnmower``) on input and in old output files.

On input (a config, a sweep file, ``--policies``, ``--policy``) it is read as today's name
with one note on stderr; in a file written before the rename it is read as today's silently.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest

from dronesearch.agents import baselines
from dronesearch.agents.baselines import LawnmowerPolicy, make_baseline
from dronesearch.cli.main import run_command
from dronesearch.eval.evaluate import evaluate_config
from dronesearch.eval.outputs import read_episodes_csv, read_eval_json
from dronesearch.eval.report import format_table
from dronesearch.experiment.config import as_resolved, load_config
from dronesearch.experiment.errors import ConfigError
from dronesearch.sweeps.report import summary_row
from dronesearch.sweeps.spec import load_sweep

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ROOT / "configs" / "smoke.yaml"
NOTE = "note: policy 'sweep' is now called 'lawnmower'"


@pytest.fixture(autouse=True)
def fresh_notes(monkeypatch: pytest.MonkeyPatch) -> None:
    """Each test starts as a new process would: no former name noted yet."""
    monkeypatch.setattr(baselines, "_NOTED", set())


def notes(err: str) -> list[str]:
    """The rename notes among the lines on stderr."""
    return [line for line in err.splitlines() if line.startswith("note: policy")]


def test_a_config_with_the_former_name_loads_as_today_with_one_note(tmp_path, capsys):
    (tmp_path / "c.yaml").write_text(
        "world: {n_drones: 3}\n"
        "train: {teammates: {1: sweep, 2: sweep}}\n"
        "eval: {policies: [learned, random, sweep]}\n"
    )
    cfg = load_config(tmp_path / "c.yaml")
    assert cfg.eval.policies == ["learned", "random", "lawnmower"]
    assert cfg.train.teammates == {1: "lawnmower", 2: "lawnmower"}
    assert load_config(tmp_path / "c.yaml").eval.policies[-1] == "lawnmower"
    assert notes(capsys.readouterr().err) == [NOTE]  # once, not per field nor per load


def test_a_config_with_today_s_name_gets_no_note(tmp_path, capsys):
    (tmp_path / "c.yaml").write_text("eval: {policies: [random, lawnmower]}\n")
    assert load_config(tmp_path / "c.yaml").eval.policies == ["random", "lawnmower"]
    assert notes(capsys.readouterr().err) == []


def test_an_unknown_policy_is_still_refused_naming_today_s_names(tmp_path):
    (tmp_path / "c.yaml").write_text("eval: {policies: [mower]}\n")
    with pytest.raises(ConfigError, match=r"eval\.policies\.0.*'lawnmower'"):
        load_config(tmp_path / "c.yaml")


def test_a_stored_config_with_the_former_name_is_the_same_config():
    # A run folder's or a sweep trial's config.yaml written before the rename: resuming it,
    # or rerunning its sweep, finds no change.
    new = load_config(SMOKE).to_dict()
    new["eval"]["policies"] = ["learned", "lawnmower"]
    old = copy.deepcopy(new)
    old["eval"]["policies"] = ["learned", "sweep"]
    assert old != new and as_resolved(old) == as_resolved(new)


def test_the_factory_builds_today_s_baseline_for_the_former_name(capsys):
    world = load_config(SMOKE).world
    policy = make_baseline("sweep", world, load_config(SMOKE).baselines, drone=0, seed=0)
    assert isinstance(policy, LawnmowerPolicy)
    assert notes(capsys.readouterr().err) == [NOTE]


def test_eval_policies_takes_the_former_name(capsys):
    args = ["--config", str(SMOKE), "--policies", "random", "sweep", "--episodes", "2"]
    assert run_command("eval", [*args, "--quiet"]) == 0
    out, err = capsys.readouterr()
    assert "lawnmower" in out and "sweep" not in out
    assert notes(err) == [NOTE]


def test_render_policy_takes_the_former_name(tmp_path, capsys):
    args = ["--config", str(SMOKE), "--policy", "sweep", "--max-steps", "2"]
    assert run_command("render", [*args, "--out", str(tmp_path / "a.gif")]) == 0
    out, err = capsys.readouterr()
    assert out.startswith("lawnmower, episode 0") and notes(err) == [NOTE]


def test_a_sweep_file_with_the_former_name_notes_it_once(tmp_path, capsys):
    (tmp_path / "s.yaml").write_text(
        f"name: s\nbase: {SMOKE}\ngrid: {{world.n_drones: [2, 3]}}\nseeds: [0, 1]\n"
        "eval: {policies: [learned, sweep]}\n"
    )
    sweep = load_sweep(tmp_path / "s.yaml")
    assert sweep.spec.eval.policies == ["learned", "lawnmower"] and len(sweep.trials) == 4
    assert notes(capsys.readouterr().err) == [NOTE]


@pytest.fixture
def old_eval(tmp_path: Path) -> Path:
    """An evaluation folder as written before the rename (``sweep`` keys and rows)."""
    cfg = load_config(SMOKE)
    out = tmp_path / "eval"
    evaluate_config(cfg, ["random", "lawnmower"], 2, None, None, out)
    for name in ("eval.json", "episodes.csv"):
        path = out / name
        path.write_text(path.read_text().replace("lawnmower", "sweep"))
    return out


def test_an_old_eval_json_is_read_with_today_s_names(old_eval, capsys):
    raw = json.loads((old_eval / "eval.json").read_text())
    assert "sweep" in raw["policies"]  # the old file as it is
    summary = read_eval_json(old_eval / "eval.json")
    assert list(summary["policies"]) == ["random", "lawnmower"]
    assert {c["b"] for c in summary["comparisons"]} == {"lawnmower"}
    table = format_table(raw)  # the eval report, given the old file's contents
    assert "lawnmower" in table and "sweep" not in table
    rows = read_episodes_csv(old_eval / "episodes.csv")
    assert {r["policy"] for r in rows} == {"random", "lawnmower"} and len(rows) == 4
    assert notes(capsys.readouterr().err) == []  # our own old files: no note


def test_an_old_sweep_trial_result_gives_today_s_columns():
    result = {
        "trial_id": "t",
        "status": "ok",
        "eval": {"sweep": {"team_return": {"mean": 2665.9}}, "learned": {"success_rate": 1.0}},
        "paper": {"learned": 1388.36},
    }
    row = summary_row(result, [])
    assert row["eval.lawnmower.team_return.mean"] == 2665.9
    assert not any(".sweep." in key for key in row)
