"""``dronesearch tune``: the study file, a real tiny study on the smoke world, resume, pruning.

Every training here is the smoke world for a few hundred world-steps (about a second).
"""

from __future__ import annotations

import csv
import os
import signal
import textwrap
from pathlib import Path

import optuna
import pytest
import yaml

from dronesearch.cli import main as cli
from dronesearch.experiment.config import load_config
from dronesearch.experiment.errors import ConfigError, TrainingInterruptedError, UserError
from dronesearch.experiment.rundir import has_checkpoint, read_metrics, run_status
from dronesearch.sweeps.study_spec import load_study, trial_config
from dronesearch.sweeps.tune import run_study
from dronesearch.sweeps.tune_storage import FINGERPRINT, check_fingerprint, fingerprint, open_study
from dronesearch.sweeps.tune_trial import PruningHook, suggest, trial_dir
from dronesearch.train.complete import adopt_run, complete_run
from dronesearch.train.run import train_run

ROOT = Path(__file__).resolve().parent.parent
SMOKE = ROOT / "configs" / "smoke.yaml"

SPACE = """\
    space:
      learner.learning_rate: {type: float, low: 3.0e-4, high: 3.0e-3, log: true}
      learner.n_steps: {type: int, low: 4, high: 8}
      world.observation.features:
        {type: categorical, choices: [[paper, time], [paper, time, coverage]]}
      learner.policy_kwargs.net_arch:
        type: categorical
        choices: [{pi: [16], vf: [16]}, {pi: [32, 32], vf: [32, 32]}]
    """


NO_PRUNING = "{evaluations: 2, episodes: 4, startup_trials: 100}"
"""Intermediate evaluations reported, but no trial pruned (100 startup trials)."""


def write_study(
    tmp_path: Path, space: str = SPACE, trials: int = 3, pruning: str = NO_PRUNING, body: str = ""
) -> Path:
    head = f"""\
        name: tiny
        base: {SMOKE}
        overrides:
          train.total_steps: 320
          train.checkpoint_every_steps: 160
          train.final_eval_episodes: 0
          train.tensorboard: false
        trials: {trials}
        objective: {{episodes: 4, seed: 777}}
        pruning: {pruning}
        sampler: {{type: tpe, seed: 0}}
        """
    path = tmp_path / "tiny.yaml"
    path.write_text(textwrap.dedent(head) + textwrap.dedent(space) + textwrap.dedent(body))
    return path


# ------------------------------------------------------------------------ the study file
@pytest.mark.parametrize(
    ("space", "expected"),
    [
        ("learner.learnin_rate: {type: float, low: 1.0e-4, high: 1.0e-3}", "learner.learnin_rate"),
        ("learner.learning_rate: {type: floaty, low: 1.0e-4, high: 1.0e-3}", "float, int"),
        ("learner.learning_rate: {type: float, low: 1.0e-2, high: 1.0e-3}", "must not exceed"),
        ("learner.learning_rate: {type: float, low: 0.0, high: 1.0e-3, log: true}", "low > 0"),
        ("learner.learning_rate: {type: float, low: 1.0e-4, high: 1.0e-3, lg: true}", "'log'"),
        ("learner.n_steps: {type: int, low: 0, high: 8}", "learner.n_steps"),
        (
            "learner.learning_rate_schedule: {type: categorical, choices: [constant, cosine]}",
            "'cosine' is not allowed",
        ),
        ("learner.ent_coef: {type: categorical, choices: [0.0, 0.0]}", "choices repeat"),
        ("seed: {type: int, low: 0, high: 3}", "cannot be tuned"),
    ],
)
def test_a_bad_study_file_names_the_key_path(tmp_path, space, expected):
    path = write_study(tmp_path, space=f"space:\n  {space}\n")
    with pytest.raises(ConfigError) as err:
        load_study(path)
    text = str(err.value)
    assert expected in text
    key = space.split(":")[0]
    assert f"space.{key}" in text or f"space: '{key}'" in text, text


def test_bad_top_level_keys_and_a_missing_step_budget(tmp_path):
    with pytest.raises(ConfigError, match=r"objectiv: unknown key; did you mean 'objective'"):
        load_study(write_study(tmp_path, body="objectiv: {episodes: 3}\n"))
    with pytest.raises(ConfigError, match=r"pruning.evals: unknown key"):
        load_study(write_study(tmp_path, pruning="{evals: 3}"))
    path = write_study(tmp_path)  # pruning spaces its evaluations over train.total_steps
    data = yaml.safe_load(path.read_text())
    data["overrides"].update({"train.total_steps": None, "train.total_episodes": 10})
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match="pruning: needs a step budget"):
        load_study(path)


def test_the_headline_study_file_is_valid():
    study = load_study(ROOT / "configs" / "studies" / "fast_a2c.yaml")
    assert study.spec.trials == 30 and study.spec.objective.episodes == 200
    cfg = trial_config(study, {}, 0)
    assert (cfg.world.n_drones, cfg.world.n_targets, cfg.train.total_steps) == (3, 3, 3_000_000)
    assert {"learner.policy_kwargs.net_arch", "train.n_worlds"} <= set(study.spec.space)


def test_list_choices_go_to_optuna_encoded_and_come_back_decoded(tmp_path):
    study = load_study(write_study(tmp_path))
    opt = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=1))
    trial = opt.ask()
    params = suggest(trial, study)
    assert isinstance(trial.params["world.observation.features"], str)  # JSON for Optuna
    features = params["world.observation.features"]
    assert features in (["paper", "time"], ["paper", "time", "coverage"])
    cfg = trial_config(study, params, seed=0)
    assert cfg.learner.policy_kwargs.net_arch.pi in ([16], [32, 32])


# ------------------------------------------------------------------------ a real study
def test_a_tiny_study_writes_its_folder_and_resumes(tmp_path, capsys):
    path = write_study(tmp_path)
    out = tmp_path / "studies"
    outcome = run_study(load_study(path), out, progress=False)
    study_dir = out / "tiny"
    assert outcome.ran == 3 and outcome.counts["COMPLETE"] == 3
    for name in ("study.db", "best.yaml", "trials.csv", "history.png", "importances.png"):
        assert (study_dir / name).is_file(), name
    rows = list(csv.DictReader((study_dir / "trials.csv").open()))
    assert [r["state"] for r in rows] == ["COMPLETE"] * 3

    opt = optuna.load_study(study_name="tiny", storage=f"sqlite:///{study_dir / 'study.db'}")
    best = opt.best_trial
    cfg = load_config(study_dir / "best.yaml")  # loadable by `dronesearch train`
    assert cfg.to_dict() == best.user_attrs["config"]
    assert cfg.learner.learning_rate == best.params["learner.learning_rate"]
    assert outcome.best_value == pytest.approx(best.value)
    for trial in opt.trials:  # intermediate values at evaluations 1 and 2 of the run
        assert sorted(trial.intermediate_values) == [1, 2]
        run = trial_dir(study_dir, trial.number, 0)
        assert (run / "models").is_dir() and (run / "objective.json").is_file()

    # Rerun: nothing new; a larger --trials continues (through the CLI).
    assert run_study(load_study(path), out, progress=False).ran == 0
    argv = ["tune", str(path), "--out", str(out), "--trials", "4", "--workers", "1"]
    assert cli.main([*argv, "--no-progress"]) == 0
    assert len(optuna.load_study(study_name="tiny", storage=opt._storage).trials) == 4
    capsys.readouterr()
    assert cli.main(["tune", str(path), "--out", str(out), "--dry-run"]) == 0
    printed = capsys.readouterr().out
    assert "space learner.learning_rate" in printed and "4 complete" in printed

    # The same folder with another study file is refused, naming what changed.
    other = write_study(tmp_path, pruning=NO_PRUNING.replace("episodes: 4", "episodes: 5"))
    assert cli.main(["tune", str(other), "--out", str(out), "--no-progress"]) == 2
    assert "pruning.episodes" in capsys.readouterr().err


def test_a_base_written_another_way_is_the_same_study(tmp_path):
    study = load_study(write_study(tmp_path))
    opt = optuna.create_study(direction="maximize")  # in memory
    stored = fingerprint(study)
    stored["base"] = {k: v for k, v in stored["base"].items() if k != "seed"}  # a default left out
    stored["base"]["learner"] = {**stored["base"].get("learner", {}), "ent_coef": 0.001}  # default
    opt.set_user_attr(FINGERPRINT, stored)
    check_fingerprint(opt, study, tmp_path)  # the same resolved base: accepted
    stored["base"]["learner"]["ent_coef"] = 0.5
    opt.set_user_attr(FINGERPRINT, stored)
    with pytest.raises(UserError, match=r"base\.learner\.ent_coef"):
        check_fingerprint(opt, study, tmp_path)


def test_an_invalid_combination_is_a_failed_trial_not_a_crash(tmp_path, capsys):
    # Each value fits the smoke world alone (start margin 3 m); together they do not.
    space = """\
        space:
          world.area_height_m: {type: categorical, choices: [7.0]}
          world.start_margin_m: {type: categorical, choices: [4.0]}
        """
    path = write_study(tmp_path, space=space, trials=2, pruning="null")
    out = tmp_path / "studies"
    assert cli.main(["tune", str(path), "--out", str(out), "--workers", "1", "--no-progress"]) == 1
    opt = optuna.load_study(study_name="tiny", storage=f"sqlite:///{out / 'tiny' / 'study.db'}")
    assert [t.state for t in opt.trials] == [optuna.trial.TrialState.FAIL] * 2
    assert "start_margin_m" in opt.trials[0].user_attrs["error"]
    assert not (out / "tiny" / "best.yaml").exists()
    assert "stopped after 2 failed trials" in capsys.readouterr().out


def test_a_trial_left_running_is_queued_again(tmp_path):
    study = load_study(write_study(tmp_path, pruning="null"))
    study_dir = tmp_path / "studies" / "tiny"
    study_dir.mkdir(parents=True)
    opt = open_study(study, study_dir)
    killed = opt.ask()  # a command killed mid-trial leaves it RUNNING
    params = suggest(killed, study)
    outcome = run_study(study, tmp_path / "studies", trials=1, progress=False)
    assert outcome.counts == {"COMPLETE": 1, "PRUNED": 0, "FAIL": 1, "RUNNING": 0, "WAITING": 0}
    retry = opt.trials[1]
    assert retry.user_attrs["retry_of"] == killed.number
    assert retry.user_attrs["params"] == params


def test_an_interrupted_trial_resumes_from_its_checkpoint(tmp_path):
    """The retry of a trial interrupted mid-run goes on from its checkpoint, and ends where
    an uninterrupted run of the same point ends (metrics equal, wall times aside)."""
    space = "space:\n  learner.learning_rate: {type: float, low: 3.0e-4, high: 3.0e-3}\n"
    study = load_study(write_study(tmp_path, space=space, pruning="null"))
    study_dir = tmp_path / "studies" / "tiny"
    study_dir.mkdir(parents=True)
    opt = open_study(study, study_dir)
    killed = opt.ask()  # the command is killed mid-trial: the trial stays RUNNING
    cfg = trial_config(study, suggest(killed, study), 0, "test")
    first = trial_dir(study_dir, killed.number, 0)

    def ctrl_c(progress):
        if progress.world_steps >= 160 and not progress.finished:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(TrainingInterruptedError):
        train_run(cfg, run_dir=first, progress=False, on_iteration=ctrl_c)
    assert has_checkpoint(first) and run_status(first) is None

    outcome = run_study(study, tmp_path / "studies", trials=1, progress=False)
    assert outcome.counts["COMPLETE"] == 1 and outcome.counts["FAIL"] == 1
    retry = opt.trials[1]
    assert retry.user_attrs["retry_of"] == killed.number
    resumed = trial_dir(study_dir, retry.number, 0)
    assert not first.exists() and run_status(resumed) == "completed"
    assert len(yaml.safe_load((resumed / "meta.json").read_text())["resumed_utc"]) == 1
    reference = train_run(cfg, run_dir=tmp_path / "reference", progress=False)
    assert metrics(resumed) == metrics(reference)


def test_a_run_of_another_config_is_not_adopted(tmp_path):
    cfg = load_config(SMOKE, ["train.total_steps=64", "train.final_eval_episodes=0"])
    old = train_run(cfg, run_dir=tmp_path / "old", progress=False)
    other = cfg.model_copy(update={"seed": cfg.seed + 1})
    assert not adopt_run(old, tmp_path / "new", other)
    assert not adopt_run(tmp_path / "missing", tmp_path / "new", cfg)
    assert old.exists() and not (tmp_path / "new").exists()
    assert adopt_run(old, tmp_path / "new", cfg)
    assert not old.exists() and run_status(tmp_path / "new") == "completed"
    assert complete_run(cfg, tmp_path / "new") == "reused"
    with pytest.raises(UserError, match="holds a run of another config"):
        complete_run(other, tmp_path / "new")  # a leftover is never scored as another point


# ------------------------------------------------------------------------ pruning
def metrics(run_dir: Path) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in read_metrics(run_dir)]


class FakeTrial:
    """Records reports; prunes at the evaluation ``prune_at``."""

    def __init__(self, prune_at: int | None) -> None:
        self.reports: list[tuple[float, int]] = []
        self.prune_at = prune_at

    def report(self, value: float, step: int) -> None:
        self.reports.append((value, step))

    def should_prune(self) -> bool:
        return self.prune_at is not None and len(self.reports) >= self.prune_at


def test_the_pruning_hook_stops_training_and_leaves_the_run_unchanged_until_then(tmp_path):
    study = load_study(write_study(tmp_path, pruning="{evaluations: 3, episodes: 4}"))
    cfg = trial_config(study, {}, seed=0)
    spec = study.spec
    assert spec.pruning is not None

    watcher = FakeTrial(prune_at=None)
    hook = PruningHook(watcher, cfg, spec.pruning, spec.objective, seed_index=1)  # type: ignore[arg-type]
    assert hook.points == [80, 160, 240]
    train_run(cfg, run_dir=tmp_path / "watched", progress=False, on_iteration=hook)
    assert [step for _, step in watcher.reports] == [4, 5, 6]  # seed 1: after seed 0's 1..3
    train_run(cfg, run_dir=tmp_path / "plain", progress=False)
    # The evaluations in the hook do not change training (the coordinator keeps its RNG).
    assert metrics(tmp_path / "watched") == metrics(tmp_path / "plain")

    pruner = FakeTrial(prune_at=2)
    hook = PruningHook(pruner, cfg, spec.pruning, spec.objective, seed_index=0)  # type: ignore[arg-type]
    with pytest.raises(optuna.TrialPruned, match="evaluation 2"):
        train_run(cfg, run_dir=tmp_path / "pruned", progress=False, on_iteration=hook)
    assert [step for _, step in pruner.reports] == [1, 2]
    assert not (tmp_path / "pruned" / "models").exists()  # stopped before the end
    assert any((tmp_path / "pruned" / "checkpoints").iterdir())


def test_median_pruning_in_a_real_study(tmp_path):
    """With one startup trial, a later trial below the first's intermediate value is pruned."""
    pruning = "{evaluations: 3, episodes: 4, startup_trials: 1}"
    study = load_study(write_study(tmp_path, pruning=pruning))
    outcome = run_study(study, tmp_path, progress=False)
    opt = optuna.load_study(study_name="tiny", storage=f"sqlite:///{tmp_path / 'tiny/study.db'}")
    assert outcome.counts["COMPLETE"] + outcome.counts["PRUNED"] == 3
    for trial in opt.trials:
        assert trial.intermediate_values, trial.number
        if trial.state == optuna.trial.TrialState.PRUNED:
            assert "pruned at world-step" in trial.user_attrs["pruned"]
            assert not (trial_dir(tmp_path / "tiny", trial.number, 0) / "models").exists()


@pytest.mark.slow
def test_two_worker_processes_share_the_storage(tmp_path):
    """The process pool: two spawned workers, one trial each, never more than ``trials``."""
    path = write_study(tmp_path, trials=2, pruning="null")
    outcome = run_study(load_study(path), tmp_path, workers=2, progress=False)
    assert outcome.ran == 2 and outcome.counts["COMPLETE"] == 2
    assert sorted(p.name for p in (tmp_path / "tiny" / "trials").iterdir()) == [
        "0__seed0",
        "1__seed0",
    ]
    assert (tmp_path / "tiny" / "best.yaml").is_file()


def test_the_command_is_registered_and_refuses_bad_flags(tmp_path, capsys):
    assert "tune" in cli.COMMANDS
    path = write_study(tmp_path)
    out = tmp_path / "studies"
    for flags in (["--workers", "0"], ["--trials", "0", "--workers", "1"]):
        with pytest.raises(SystemExit) as exit_:  # argparse's usage error
            cli.main(["tune", str(path), "--out", str(out), *flags])
        assert exit_.value.code == 2
    assert cli.main(["tune", str(path), "--out", str(out), "--address", "auto"]) == 2
    err = capsys.readouterr().err
    assert "argument --workers: must be in [1, 1024], got 0" in err
    assert "argument --trials: must be in [1, 100000], got 0" in err
    assert "--address is for --backend ray" in err
    assert "Traceback" not in err


def test_a_second_driver_of_one_study_is_refused(tmp_path, capsys):
    from dronesearch.cli.main import main
    from dronesearch.experiment.lock import folder_lock

    path = write_study(tmp_path)
    out = tmp_path / "out"
    with folder_lock(out / "tiny", "study folder"):
        status = main(["tune", str(path), "--out", str(out), "--no-progress"])
    err = capsys.readouterr().err
    assert status == 2 and "study folder is in use by process" in err
    assert not (out / "tiny" / "study.db").exists()


def test_a_pool_trial_runs_with_at_most_its_reserved_threads(tmp_path):
    """As in a sweep: two 2-thread trials on 2 cores spin-wait each other (about 9x slower)."""
    path = write_study(tmp_path)
    data = yaml.safe_load(path.read_text())
    data["overrides"]["train.torch_threads"] = 2
    path.write_text(yaml.safe_dump(data))
    study = load_study(path)
    assert trial_config(study, {}, 0).train.torch_threads == 2  # in-process: the config's
    assert trial_config(study, {}, 0, threads=1).train.torch_threads == 1
    assert trial_config(study, {}, 0, threads=4).train.torch_threads == 2
