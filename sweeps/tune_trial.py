"""One trial of a study: sample a point, train it once per seed, score the trained teams.

A trial's folder per seed is ``OUT/<name>/trials/<number>__seed<s>/``: a plain training run
folder (``dronesearch eval`` reads it) plus ``objective.json``, the learned team's scores.

* Sampling: every space key is suggested to Optuna under its key path; categorical choices
  that are lists or mappings go to Optuna as JSON strings (it takes only scalars) and are
  decoded here, so ``trial.params`` shows the JSON and the config gets the value itself.
  The decoded point is kept in the trial's user attributes (``params``) with its resolved
  config (``config``, the first seed's) for ``best.yaml``.
* Retries: a trial that a killed command left running is queued again under a new number
  with ``retry_of`` (``sweeps.tune_storage.recover_stale``); the retry adopts that trial's
  run folders (``train.complete.adopt_run``) and resumes each from its last checkpoint, or
  reuses it if it had finished (``train.complete.complete_run``), so an interrupted trial
  keeps what it had learned.
* Objective: the mean over seeds of the learned team's mean team return on the study's
  ``objective`` episodes (``eval.evaluate.evaluate_config`` on the run's final models).
* Pruning: ``PruningHook`` is the training run's ``on_iteration`` hook. At ``evaluations``
  evenly spaced world-steps inside each run it plays ``pruning.episodes`` greedy (or as the
  objective says) episodes of the current team, reports the mean team return to Optuna at
  step ``seed_index x evaluations + k`` (k = 1..evaluations, so every trial's step means the
  same point of the same seed's run) and raises ``optuna.TrialPruned`` when the pruner says.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import optuna

from dronesearch.agents.rollout import play_episodes
from dronesearch.experiment import records
from dronesearch.experiment.config import ExperimentConfig
from dronesearch.sweeps.layout import TRIALS_DIR
from dronesearch.sweeps.study_spec import (
    CategoricalDist,
    FloatDist,
    IntDist,
    Objective,
    Pruning,
    Study,
    trial_config,
)

if TYPE_CHECKING:
    from dronesearch.train.run import TrainProgress

OBJECTIVE_FILE = "objective.json"
"""The learned team's evaluation summary, in each trial run folder."""


def trial_dir(study_dir: Path, number: int, seed: int) -> Path:
    """The training run folder of trial ``number`` with ``seed``."""
    return study_dir / TRIALS_DIR / f"{number}__seed{seed}"


def suggest(trial: optuna.Trial, study: Study) -> dict[str, Any]:
    """Sample every space key; returns key path -> the decoded value."""
    params: dict[str, Any] = {}
    for key, dist in study.spec.space.items():
        if isinstance(dist, FloatDist):
            params[key] = trial.suggest_float(
                key, dist.low, dist.high, log=dist.log, step=dist.step
            )
        elif isinstance(dist, IntDist):
            params[key] = trial.suggest_int(key, dist.low, dist.high, log=dist.log, step=dist.step)
        else:
            params[key] = dist.decode(trial.suggest_categorical(key, dist.optuna_choices()))
    return params


def decode_params(study: Study, params: dict[str, Any]) -> dict[str, Any]:
    """Optuna's ``trial.params`` back as config values (JSON-encoded choices decoded)."""
    out: dict[str, Any] = {}
    for key, value in params.items():
        dist = study.spec.space.get(key)
        out[key] = dist.decode(value) if isinstance(dist, CategoricalDist) else value
    return out


def objective(
    trial: optuna.Trial, study: Study, study_dir: Path, threads: int | None = None
) -> float:
    """Train and score one trial (see the module docstring); raises ``TrialPruned`` to prune.

    An invalid combination of sampled values raises ``ConfigError`` before any training.
    ``threads``: the trial's CPU reservation, the cap on its ``train.torch_threads``.
    """
    from dronesearch.train.complete import adopt_run, complete_run  # lazy: worker only

    spec = study.spec
    params = suggest(trial, study)
    trial.set_user_attr("params", records.jsonable(params))
    source = f"{study.path}: trial {trial.number}"
    configs = [trial_config(study, params, seed, source, threads) for seed in spec.seeds]
    trial.set_user_attr("config", configs[0].to_dict())
    retry_of = trial.user_attrs.get("retry_of")
    if retry_of is not None:  # an interrupted trial's point: every seed goes on from its run
        for seed, cfg in zip(spec.seeds, configs, strict=True):
            adopt_run(
                trial_dir(study_dir, int(retry_of), seed),
                trial_dir(study_dir, trial.number, seed),
                cfg,
            )
    values = []
    for index, (seed, cfg) in enumerate(zip(spec.seeds, configs, strict=True)):
        run_dir = trial_dir(study_dir, trial.number, seed)
        hook = None
        if spec.prunes:
            assert spec.pruning is not None
            hook = PruningHook(trial, cfg, spec.pruning, spec.objective, index)
        command = ["dronesearch", "tune", str(study.path), f"(trial {trial.number}, seed {seed})"]
        complete_run(cfg, run_dir, command=command, on_iteration=hook)
        value = score(cfg, run_dir, spec.objective)
        trial.set_user_attr(f"value_seed{seed}", value)
        values.append(value)
    return float(np.mean(values))


def score(cfg: ExperimentConfig, run_dir: Path, obj: Objective) -> float:
    """The learned team's mean team return on the objective's episodes; writes objective.json."""
    from dronesearch.eval.evaluate import evaluate_config  # lazy: worker only

    summary = evaluate_config(
        cfg,
        policies=["learned"],
        episodes=obj.episodes,
        seed=obj.seed,
        deterministic=obj.deterministic,
        run_dir=run_dir,
        n_worlds=obj.n_worlds,
    )
    learned = summary["policies"]["learned"]
    records.write_json(
        run_dir / OBJECTIVE_FILE,
        {k: summary.get(k) for k in ("episodes", "seed", "deterministic", "n_worlds")}
        | {"learned": learned},
    )
    return float(learned["team_return"]["mean"])


class PruningHook:
    """A training run's ``on_iteration`` hook: intermediate evaluations, report, prune."""

    def __init__(
        self,
        trial: optuna.Trial,
        cfg: ExperimentConfig,
        pruning: Pruning,
        obj: Objective,
        seed_index: int,
    ) -> None:
        total = cfg.train.total_steps
        if total is None:
            raise ValueError("pruning needs train.total_steps")
        n = pruning.evaluations
        self.trial, self.cfg, self.pruning, self.obj = trial, cfg, pruning, obj
        self.points = [total * k // (n + 1) for k in range(1, n + 1)]
        """World-steps at which to evaluate, evenly spaced inside the run."""
        self.offset = seed_index * n
        self.done = 0
        """Points passed so far."""

    def __call__(self, progress: TrainProgress) -> None:
        """Evaluate when training has passed the next point; prune if the pruner says so."""
        if progress.finished or self.done >= len(self.points):
            return
        if progress.world_steps < self.points[self.done]:
            return
        while self.done < len(self.points) and progress.world_steps >= self.points[self.done]:
            self.done += 1  # a long iteration may pass several points: evaluate once
        value = self.evaluate(progress.team())
        step = self.offset + self.done
        self.trial.report(value, step)
        if self.trial.should_prune():
            raise optuna.TrialPruned(
                f"pruned at world-step {progress.world_steps} (evaluation {step}): "
                f"team return {value:.1f}"
            )

    def evaluate(self, team: Any) -> float:
        """Mean team return of ``team`` on the pruning episodes."""
        from dronesearch.eval.policies import single_torch_thread  # lazy: worker only

        episodes = self.pruning.episodes
        seed = self.obj.seed if self.pruning.seed is None else self.pruning.seed
        n_worlds = min(self.obj.n_worlds or self.cfg.eval.n_worlds, episodes)
        with single_torch_thread():
            stats = play_episodes(
                self.cfg.world, team, episodes, n_worlds, seed, deterministic=self.obj.deterministic
            )
        return float(np.mean(stats["team_return"]))
