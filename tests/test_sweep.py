"""Sweeps with a fake trial function: expansion, validation, bookkeeping, resume, failures.

The fake trial is a module-level function so spawned pool workers can import it. Its
metrics are a known function of the trial's config, so the summary's aggregation over seeds
is checked against values computed here.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from dronesearch.cli import main as cli
from dronesearch.experiment.errors import ConfigError, UserError
from dronesearch.sweeps.backends import LocalBackend, SerialBackend, make_backend
from dronesearch.sweeps.layout import ERROR_FILE, RESULT_FILE, TRIALS_DIR
from dronesearch.sweeps.spec import load_sweep
from dronesearch.sweeps.sweep import TrialTask, run_sweep

SMOKE = Path(__file__).resolve().parent.parent / "configs" / "smoke.yaml"
LOG = "executions.log"


def fake_metrics(config: dict, seed: int) -> tuple[float, float]:
    """(final training return, learned eval return) the fake trial reports."""
    n = config["world"]["n_drones"]
    return 100.0 * n + seed, 10.0 * n - seed


def fake_trial(task: TrialTask) -> dict:
    """Counts its executions, fails for a learning rate >= 0.5, writes a learning curve."""
    sweep_dir = task.trial_dir.parent.parent
    with (sweep_dir / LOG).open("a") as fh:
        fh.write(task.trial_id + "\n")
    if task.config["learner"]["learning_rate"] >= 0.5:
        raise FloatingPointError(f"loss became nan at lr {task.config['learner']['learning_rate']}")
    final, learned = fake_metrics(task.config, task.seed)
    run = task.trial_dir / "run"
    run.mkdir(exist_ok=True)
    rows = [{"episode": i, "team_return": final * i / 9, "wall_time_s": 0.1 * i} for i in range(10)]
    (run / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    return {
        "final_train_return": final,
        "train_episodes": 10,
        "eval": {  # the layout of eval.stats.summarize
            "learned": {"team_return": {"mean": learned, "std": 1.0}, "success_rate": 0.5},
            "random": {"team_return": {"mean": -100.0, "std": 2.0}, "success_rate": 0.0},
        },
        "paper": {"learned": 1388.36},
    }


def dying_trial(task: TrialTask) -> dict:
    """Kills its worker process outright for 3 drones (as the OOM killer would)."""
    if task.config["world"]["n_drones"] == 3:
        os._exit(1)
    return fake_trial(task)


def write_sweep(tmp_path: Path, body: str, name: str = "sweep.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(body).replace("SMOKE", str(SMOKE)))
    return path


def executions(sweep_dir: Path) -> list[str]:
    log = sweep_dir / LOG
    return log.read_text().split() if log.exists() else []


TINY = """\
    name: tiny
    base: SMOKE
    grid:
      world.n_drones: [2, 3]
    overrides:
      train.total_steps: 100
    seeds: [0, 1]
    """


def test_expansion_ids_and_configs(tmp_path):
    sweep = load_sweep(
        write_sweep(
            tmp_path,
            """\
            name: expand
            base: SMOKE
            grid:
              world.n_drones: [2, 4]
              world.observation.features: [[paper], [paper, time, coverage]]
            overrides:
              train.total_steps: 123
            seeds: [5, 7]
            """,
        )
    )
    ids = [t.trial_id for t in sweep.trials]
    assert len(ids) == 8 == len(set(ids))
    assert ids[0] == "n_drones=2__features=paper__seed=5"
    assert ids[3] == "n_drones=2__features=paper+time+coverage__seed=7"
    for trial in sweep.trials:
        cfg = trial.config
        assert cfg.world.n_drones == trial.params["world.n_drones"]
        assert cfg.world.observation.features == trial.params["world.observation.features"]
        assert cfg.seed == trial.seed
        assert cfg.train.total_steps == 123
        assert cfg.name == "expand"
        assert cfg.world.area_width_m == 20.0  # from the base (smoke) config


def test_base_is_relative_to_the_sweep_file_as_a_configs_is(tmp_path, monkeypatch):
    (tmp_path / "sub").mkdir()
    shutil.copy(SMOKE, tmp_path / "base.yaml")
    path = write_sweep(tmp_path / "sub", "name: rel\nbase: ../base.yaml\n")
    assert load_sweep(path).trials[0].config.world.area_width_m == 20.0
    # A path that only the working directory makes right is refused, with the path to write.
    monkeypatch.chdir(tmp_path)
    path = write_sweep(tmp_path / "sub", "name: cwd\nbase: base.yaml\n", name="cwd.yaml")
    with pytest.raises(ConfigError) as err:
        load_sweep(path)
    message = str(err.value)
    assert (
        f"{path}: base: 'base.yaml' not found (looked for {tmp_path / 'sub' / 'base.yaml'})"
        in message
    )
    assert "relative to the working directory" in message
    assert message.endswith("write base: ../base.yaml")


def test_grid_over_base_files(tmp_path):
    shutil.copy(SMOKE, tmp_path / "small.yaml")
    (tmp_path / "other.yaml").write_text(SMOKE.read_text().replace("n_targets: 2", "n_targets: 4"))
    path = write_sweep(tmp_path, "name: bases\ngrid:\n  base: [small.yaml, other.yaml]\n")
    trials = load_sweep(path).trials
    assert [t.trial_id for t in trials] == ["base=small__seed=0", "base=other__seed=0"]
    assert [t.config.world.n_targets for t in trials] == [2, 4]


def test_a_base_config_may_itself_be_based_on_another(tmp_path):
    (tmp_path / "four.yaml").write_text(f"base: {SMOKE}\nworld:\n  n_targets: 4\n")
    path = write_sweep(tmp_path, "name: chain\nbase: four.yaml\ngrid:\n  world.n_drones: [1]\n")
    config = load_sweep(path).trials[0].config
    assert config.world.n_targets == 4  # from four.yaml
    assert config.world.area_width_m == 20.0  # from smoke.yaml, four.yaml's base


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        ("name: x\nbase: SMOKE\nsedes: [0]\n", "sedes: unknown key; did you mean 'seeds'"),
        ("name: x\nbase: SMOKE\ngrid:\n  world.n_drone: [2]\n", "world.n_drone: unknown key"),
        ("name: x\nbase: SMOKE\ngrid:\n  world.n_drones: [0, 2]\n", "world.n_drones: 0"),
        ("name: x\nbase: SMOKE\noverrides:\n  learner.algo: DQN\n", "learner.algo: 'DQN'"),
        ("name: x\nbase: SMOKE\ngrid:\n  world.n_drones: 3\n", "grid.world.n_drones"),
        ("name: x\nbase: SMOKE\ngrid:\n  world.n_drones: []\n", "world.n_drones: give at least"),
        ("name: x\nbase: SMOKE\nseeds: [1, 1]\n", "seeds repeat"),
        ("name: x\nbase: SMOKE\ngrid:\n  seed: [1, 2]\n", "'seed' cannot be swept"),
        ("name: x\nbase: SMOKE\ngrid:\n  world..x: [1]\n", "'world..x' is not a key path"),
        ("name: x\nbase: nowhere.yaml\n", "base: 'nowhere.yaml' not found"),
        ("name: x\nbase: SMOKE\neval:\n  policies: [learned, greedy]\n", "eval.policies.1"),
        ("name: x\nbase: SMOKE\neval:\n  episode: 5\n", "eval.episode: unknown key"),
        ("name: 'a b'\nbase: SMOKE\n", "name: 'a b' is not allowed"),
        ("base: SMOKE\n", "name: Field required"),
        (
            "name: x\nbase: SMOKE\ngrid:\n  world.n_drones: [2]\noverrides:\n  world.n_drones: 3\n",
            "both in grid and overrides: world.n_drones",
        ),
        ("name: x\nbase: SMOKE\ngrid:\n  world.n_drones.x: [2]\n", "'world.n_drones' is a value"),
        (
            "name: x\nbase: SMOKE\noverrides:\n  train.total_steps_by_team_size: {2: 320}\n"
            "grid:\n  train.total_steps: [100, 200]\n",
            "train.total_steps = 100 would be ignored",
        ),
    ],
)
def test_bad_sweep_files_exit_2_with_key_path(tmp_path, capsys, body, expected):
    path = write_sweep(tmp_path, body)
    with pytest.raises(ConfigError) as info:
        load_sweep(path)
    assert expected in str(info.value)
    assert cli.main(["sweep", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert expected in err
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()  # nothing ran, nothing was written


def test_local_pool_failing_trial_is_recorded_and_others_finish(tmp_path):
    path = write_sweep(
        tmp_path,
        """\
        name: fails
        base: SMOKE
        grid:
          learner.learning_rate: [0.001, 0.9]
        seeds: [0, 1]
        """,
    )
    outcome = run_sweep(
        load_sweep(path), tmp_path / "out", LocalBackend(workers=2), fake_trial, log=lambda _: None
    )
    sweep_dir = tmp_path / "out" / "fails"
    assert sorted(outcome.failed) == ["learning_rate=0.9__seed=0", "learning_rate=0.9__seed=1"]
    assert sorted(executions(sweep_dir)) == sorted(outcome.results)
    error = (sweep_dir / TRIALS_DIR / "learning_rate=0.9__seed=1" / ERROR_FILE).read_text()
    assert error.startswith("FloatingPointError: loss became nan at lr 0.9")
    assert "Traceback" in error and "fake_trial" in error
    rows = {r["trial_id"]: r for r in csv.DictReader((sweep_dir / "summary.csv").open())}
    assert len(rows) == 4
    assert rows["learning_rate=0.9__seed=0"]["status"] == "failed"
    assert "loss became nan" in rows["learning_rate=0.9__seed=0"]["error"]
    ok = rows["learning_rate=0.001__seed=1"]
    assert ok["status"] == "ok" and ok["learner.learning_rate"] == "0.001"
    assert float(ok["final_train_return"]) == fake_metrics({"world": {"n_drones": 2}}, 1)[0]
    assert float(ok["wall_time_s"]) >= 0.0


def test_dead_worker_is_recorded_and_retried_on_rerun(tmp_path):
    path = write_sweep(tmp_path, TINY.replace("[0, 1]", "[0]"))
    out = tmp_path / "out"
    quiet = {"log": lambda _: None}
    first = run_sweep(load_sweep(path), out, LocalBackend(workers=1), dying_trial, **quiet)
    assert "n_drones=3__seed=0" in first.failed  # (others queued behind it may fail too)
    assert "terminated abruptly" in first.results["n_drones=3__seed=0"]["error"]
    assert (out / "tiny" / "summary.csv").is_file()
    again = run_sweep(load_sweep(path), out, LocalBackend(workers=1), fake_trial, **quiet)
    assert again.failed == [] and "n_drones=3__seed=0" in again.ran


def test_summary_aggregates_over_seeds_and_plots(tmp_path):
    path = write_sweep(tmp_path, TINY)
    run_sweep(load_sweep(path), tmp_path / "out", SerialBackend(), fake_trial, log=lambda _: None)
    sweep_dir = tmp_path / "out" / "tiny"
    summary = json.loads((sweep_dir / "summary.json").read_text())
    assert [r["trial_id"] for r in summary["trials"]] == [
        "n_drones=2__seed=0",
        "n_drones=2__seed=1",
        "n_drones=3__seed=0",
        "n_drones=3__seed=1",
    ]
    assert summary["trials"][2]["eval.learned.team_return.mean"] == 30.0
    assert summary["trials"][2]["paper.learned"] == 1388.36
    for group in summary["groups"]:
        n = group["params"]["world.n_drones"]
        cfg = {"world": {"n_drones": n}}
        finals, learned = zip(*(fake_metrics(cfg, s) for s in (0, 1)), strict=True)
        assert group["n"] == 2
        assert group["final_train_return"]["mean"] == pytest.approx(np.mean(finals))
        assert group["final_train_return"]["std"] == pytest.approx(np.std(finals, ddof=1))
        assert group["eval.learned.team_return.mean"]["mean"] == pytest.approx(np.mean(learned))
        assert group["eval.learned.team_return.mean"]["iqm"] == pytest.approx(np.mean(learned))
    assert (sweep_dir / "sweep.yaml").read_text() == path.read_text()
    for png in ("returns.png", "learning_curves.png"):
        assert (sweep_dir / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_rerun_skips_done_and_reruns_only_the_deleted_trial(tmp_path):
    path = write_sweep(tmp_path, TINY)
    out = tmp_path / "out"
    quiet = {"log": lambda _: None}
    run_sweep(load_sweep(path), out, SerialBackend(), fake_trial, **quiet)
    sweep_dir = out / "tiny"
    assert executions(sweep_dir) == [  # seed-major: the whole grid once, then again
        "n_drones=2__seed=0",
        "n_drones=3__seed=0",
        "n_drones=2__seed=1",
        "n_drones=3__seed=1",
    ]
    again = run_sweep(load_sweep(path), out, SerialBackend(), fake_trial, **quiet)
    assert len(executions(sweep_dir)) == 4 and again.ran == [] and len(again.skipped) == 4
    shutil.rmtree(sweep_dir / TRIALS_DIR / "n_drones=3__seed=0")
    third = run_sweep(load_sweep(path), out, LocalBackend(workers=1), fake_trial, **quiet)
    assert third.ran == ["n_drones=3__seed=0"]
    assert executions(sweep_dir)[4:] == ["n_drones=3__seed=0"]
    rows = json.loads((sweep_dir / "summary.json").read_text())["trials"]
    assert [r["status"] for r in rows] == ["ok"] * 4


def test_failed_and_unfinished_trials_rerun(tmp_path):
    path = write_sweep(tmp_path, TINY)
    out = tmp_path / "out"
    run_sweep(load_sweep(path), out, SerialBackend(), fake_trial, log=lambda _: None)
    trials = out / "tiny" / TRIALS_DIR
    result = json.loads((trials / "n_drones=2__seed=1" / RESULT_FILE).read_text())
    result["status"] = "failed"
    (trials / "n_drones=2__seed=1" / RESULT_FILE).write_text(json.dumps(result))
    (trials / "n_drones=3__seed=1" / RESULT_FILE).unlink()  # killed before it finished
    again = run_sweep(load_sweep(path), out, SerialBackend(), fake_trial, log=lambda _: None)
    assert sorted(again.ran) == ["n_drones=2__seed=1", "n_drones=3__seed=1"]


def test_changed_config_with_existing_results_is_refused(tmp_path):
    path = write_sweep(tmp_path, TINY)
    run_sweep(load_sweep(path), tmp_path / "out", SerialBackend(), fake_trial, log=lambda _: None)
    path.write_text(path.read_text().replace("total_steps: 100", "total_steps: 200"))
    with pytest.raises(UserError, match=r"another config.*train\.total_steps"):
        run_sweep(load_sweep(path), tmp_path / "out", SerialBackend(), fake_trial)


def test_results_from_before_a_new_config_key_are_kept(tmp_path):
    path = write_sweep(tmp_path, TINY)
    out = tmp_path / "out"
    run_sweep(load_sweep(path), out, SerialBackend(), fake_trial, log=lambda _: None)
    trial = out / "tiny" / TRIALS_DIR / "n_drones=2__seed=0" / "trial.json"
    info = json.loads(trial.read_text())
    del info["config"]["learner"]["ent_coef"]  # as if written before the key existed
    trial.write_text(json.dumps(info))
    again = run_sweep(load_sweep(path), out, SerialBackend(), fake_trial, log=lambda _: None)
    assert again.ran == [] and len(again.skipped) == 4


def test_dry_run_lists_states_and_runs_nothing(tmp_path, capsys):
    path = write_sweep(tmp_path, TINY)
    out = tmp_path / "out"
    assert cli.main(["sweep", str(path), "--out", str(out), "--dry-run"]) == 0
    assert "4 new, 0 resume, 0 failed, 0 done" in capsys.readouterr().out
    assert not out.exists()
    run_sweep(load_sweep(path), out, SerialBackend(), fake_trial, log=lambda _: None)
    shutil.rmtree(out / "tiny" / TRIALS_DIR / "n_drones=2__seed=0")
    args = ["sweep", str(path), "--out", str(out), "--dry-run", "--only", "n_drones=2__*"]
    assert cli.main(args) == 0
    text = capsys.readouterr().out
    assert "n_drones=2__seed=0  new" in text and "n_drones=2__seed=1  done" in text
    assert "n_drones=3" not in text.split("trials (all configs valid)")[1]


def test_dry_run_names_a_trial_run_with_another_config_and_exits_2(tmp_path, capsys):
    path = write_sweep(tmp_path, TINY)
    out = tmp_path / "out"
    run_sweep(load_sweep(path), out, SerialBackend(), fake_trial, log=lambda _: None)
    path.write_text(path.read_text().replace("total_steps: 100", "total_steps: 200"))
    assert cli.main(["sweep", str(path), "--out", str(out), "--dry-run"]) == 2
    captured = capsys.readouterr()
    assert "n_drones=2__seed=0  stale" in captured.out and "0 done" in captured.out
    assert "run with another config" in captured.err and "train.total_steps" in captured.err
    assert "Traceback" not in captured.err


def test_ray_missing_says_how_to_install(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # makes `import ray` raise ImportError
    path = write_sweep(tmp_path, TINY)
    assert cli.main(["sweep", str(path), "--backend", "ray", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "pip install 'dronesearch[ray]'" in err and "pip install .[ray]" in err


def test_unreachable_ray_address_fails_fast(tmp_path, capsys):
    pytest.importorskip("ray")
    path = write_sweep(tmp_path, TINY)
    out = tmp_path / "out"
    args = ["sweep", str(path), "--backend", "ray", "--address", "127.0.0.1:1", "--out", str(out)]
    assert cli.main(args) == 2
    assert "cannot reach the Ray cluster at 127.0.0.1:1" in capsys.readouterr().err
    assert not out.exists()


def test_backend_flags_are_checked():
    with pytest.raises(UserError, match="--address is for --backend ray"):
        make_backend("local", address="auto")
    with pytest.raises(UserError, match="--workers must be at least 1"):
        make_backend("local", workers=0)


SWEEPS = Path(__file__).resolve().parent.parent / "configs" / "sweeps"


@pytest.mark.parametrize(
    "path", sorted(SWEEPS.rglob("*.yaml")), ids=lambda p: str(p.relative_to(SWEEPS))
)
def test_shipped_sweep_files_validate_and_state_their_runtime(path, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # bases resolve relative to the sweep file, not the cwd
    sweep = load_sweep(path)
    assert sweep.spec.name == path.stem
    header = " ".join(path.read_text().replace("#", " ").split())
    assert "Expected runtime on 2 cores" in header
    assert len(sweep.trials) == len(sweep.spec.seeds) * int(
        np.prod([len(v) for v in sweep.spec.grid.values()])
    )


def test_paper_figure_sweeps_match_the_paper_set_up():
    def worlds(name: str) -> list[tuple[int, int]]:
        trials = load_sweep(SWEEPS / "paper" / f"{name}.yaml").trials
        return sorted({(t.config.world.n_drones, t.config.world.n_targets) for t in trials})

    fig5 = load_sweep(SWEEPS / "paper" / "fig5_training.yaml")
    assert fig5.spec.seeds == [0, 1, 2, 3, 4] and worlds("fig5_training") == [(3, 3)]
    assert fig5.spec.eval.episodes == 500
    assert set(fig5.spec.eval.policies or []) >= {"learned", "random", "wall_avoiding"}
    assert worlds("fig7_team_size") == [(n, 3) for n in range(2, 7)]
    assert worlds("fig8_targets") == [(3, t) for t in range(2, 7)]
    bases = {
        t.config.train.n_worlds
        for t in load_sweep(SWEEPS / "paper" / "paper_vs_batched.yaml").trials
    }
    assert bases == {1, 64}
    feats = {
        tuple(t.config.world.observation.features)
        for t in load_sweep(SWEEPS / "comparisons" / "observation_features.yaml").trials
    }
    assert feats == {("paper",), ("paper", "time"), ("paper", "time", "coverage")}


def test_fig7_trains_each_team_size_for_its_budget():
    # fast.yaml's budget grows with the team from 4 drones on; the sweep resolves it per trial.
    fig7 = load_sweep(SWEEPS / "paper" / "fig7_team_size.yaml").trials
    budgets = {t.config.world.n_drones: t.config.train.total_steps for t in fig7}
    assert budgets == {2: 6_000_000, 3: 6_000_000, 4: 8_000_000, 5: 10_000_000, 6: 12_000_000}


def test_the_ablation_sweep_runs_fast_yaml_and_each_ablation_on_five_seeds():
    sweep = load_sweep(SWEEPS / "ablations" / "fast_ingredients.yaml")
    shipped = sorted((SWEEPS.parent / "ablations").glob("*.yaml"))
    assert len(sweep.trials) == 5 * (1 + len(shipped))
    rows = {t.trial_id.split("__")[0] for t in sweep.trials}
    assert rows == {f"base={name}" for name in ["fast", *(p.stem for p in shipped)]}


def test_iqm_over_seeds_drops_the_outlying_quarters():
    from dronesearch.sweeps.report import iqm_with_ci

    seeds = [2600.0, 2650.0, 1400.0, 2655.0, 2640.0, 2630.0, 2645.0, 2000.0]
    out = iqm_with_ci(np.array(seeds))
    middle = sorted(seeds)[2:6]
    assert out["iqm"] == pytest.approx(np.mean(middle))
    assert out["iqm_ci_low"] <= out["iqm"] <= out["iqm_ci_high"]
    assert out == iqm_with_ci(
        np.array([2600.0, 2650.0, 1400.0, 2655.0, 2640.0, 2630.0, 2645.0, 2000.0])
    )
    assert iqm_with_ci(np.array([np.nan]))["iqm"] is None


def test_a_sweep_run_piece_by_piece_with_only_summarises_every_finished_trial(tmp_path):
    path = write_sweep(tmp_path, TINY)
    out = tmp_path / "out"
    quiet = {"log": lambda _: None}
    run_sweep(
        load_sweep(path), out, SerialBackend(), fake_trial, only=lambda t: "=2_" in t, **quiet
    )
    first = json.loads((out / "tiny" / "summary.json").read_text())["trials"]
    assert [r["trial_id"] for r in first] == ["n_drones=2__seed=0", "n_drones=2__seed=1"]
    second = run_sweep(
        load_sweep(path), out, SerialBackend(), fake_trial, only=lambda t: "=3_" in t, **quiet
    )
    assert second.ran == ["n_drones=3__seed=0", "n_drones=3__seed=1"]
    rows = json.loads((out / "tiny" / "summary.json").read_text())["trials"]
    assert [r["trial_id"] for r in rows] == [  # the grid's order, not the order run
        "n_drones=2__seed=0",
        "n_drones=2__seed=1",
        "n_drones=3__seed=0",
        "n_drones=3__seed=1",
    ]
    with (out / "tiny" / "summary.csv").open() as fh:
        assert len(list(csv.DictReader(fh))) == 4


class _ReservingBackend(SerialBackend):
    """In-process trials, but each reserving one thread, as a pool of 1-CPU workers does."""

    threads = 1


def test_trials_torch_threads_are_capped_at_the_reservation(tmp_path):
    """Two 2-thread trials on 2 cores spin-wait each other (about 9x slower): a trial runs
    with at most the threads it reserves, and its recorded config says so."""
    path = write_sweep(
        tmp_path, TINY.replace("total_steps: 100", "total_steps: 100\n      train.torch_threads: 2")
    )
    logged: list[str] = []
    run_sweep(
        load_sweep(path), tmp_path / "out", _ReservingBackend(), fake_trial, log=logged.append
    )
    trial = json.loads(
        (tmp_path / "out" / "tiny" / TRIALS_DIR / "n_drones=2__seed=0" / "trial.json").read_text()
    )
    assert trial["config"]["train"]["torch_threads"] == 1
    assert any("4 trial(s) run with train.torch_threads = 1" in line for line in logged)
    # in-process (no reservation): the config's own
    run_sweep(load_sweep(path), tmp_path / "serial", SerialBackend(), fake_trial, log=logged.append)
    trial = json.loads(
        (
            tmp_path / "serial" / "tiny" / TRIALS_DIR / "n_drones=2__seed=0" / "trial.json"
        ).read_text()
    )
    assert trial["config"]["train"]["torch_threads"] == 2


def test_cap_torch_threads_never_raises_threads():
    from dronesearch.sweeps.backends import cap_torch_threads

    two = {"train": {"torch_threads": 2, "n_worlds": 4}}
    assert cap_torch_threads(two, 1) == {"train": {"torch_threads": 1, "n_worlds": 4}}
    assert two["train"]["torch_threads"] == 2  # not modified in place
    assert cap_torch_threads(two, 4) is two
    assert cap_torch_threads(two, None) is two
    assert make_backend("local", workers=2, cpus_per_trial=2).threads == 2
    assert SerialBackend().threads is None
