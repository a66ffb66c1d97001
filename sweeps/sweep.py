"""Run a sweep: every trial trains (``train.run``) then evaluates (``eval.evaluate``).

Layout of a sweep folder ``OUT/<name>/``::

    sweep.yaml                   the sweep file as given
    summary.csv, summary.json    one row per trial (+ mean/std over seeds per grid point)
    returns.png, learning_curves.png
    trials/<trial_id>/
        trial.json               the trial's grid values, seed, resolved config, eval settings
        run/                     the training run folder (config.yaml, models/, eval/ ...)
        result.json              status ok|failed, wall time, final training return, eval summary
        error.txt                message and traceback of a failed trial

Trials run seed-major (every grid point once before any point's second seed), so a sweep
stopped early already spans the grid. Rerunning the same sweep skips trials whose
``result.json`` says ``ok``, reruns failed and
missing ones, and resumes a trial interrupted mid-training from its run's checkpoint. A trial
that fails is recorded and does not stop the others. The trial function is injectable
(``trial_fn``) so the bookkeeping can be tested without training.
"""

from __future__ import annotations

import functools
import time
import traceback
from collections.abc import Callable
from contextlib import AbstractContextManager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from dronesearch.experiment import records, rundir
from dronesearch.experiment.config import ExperimentConfig, as_resolved, diff_key_paths
from dronesearch.experiment.errors import (
    TrainingInterruptedError,
    UserError,
    raise_on_stop_signals,
)
from dronesearch.experiment.lock import folder_lock
from dronesearch.sweeps.backends import Backend, cap_torch_threads
from dronesearch.sweeps.layout import (
    ERROR_FILE,
    RESULT_FILE,
    RUN_DIR,
    STOP_FILE,
    SWEEP_FILE,
    TRIAL_FILE,
    TRIALS_DIR,
)
from dronesearch.sweeps.spec import Sweep

FINAL_FRACTION = 0.1
"""``final_train_return`` averages the team return of the last 10% of training episodes."""


@dataclass(frozen=True)
class TrialTask:
    """What a worker needs to run one trial (plain data, picklable)."""

    trial_id: str
    trial_dir: Path
    config: dict[str, Any]
    """Resolved ``ExperimentConfig.to_dict()``."""
    params: dict[str, Any]
    seed: int
    eval: dict[str, Any]
    """``SweepEval`` as a dict: enabled, episodes, policies, seed, deterministic."""
    command: list[str] = field(default_factory=list)
    """A command line that reruns just this trial (written to the run's command.txt)."""


TrialFn = Callable[[TrialTask], dict[str, Any]]
"""Runs one trial and returns its metrics (``final_train_return``, ``eval``, ...); raises on
failure. ``execute_trial`` adds the bookkeeping around it."""


@dataclass
class SweepOutcome:
    """What ``run_sweep`` did."""

    sweep_dir: Path
    results: dict[str, dict[str, Any]]
    """Trial id -> result (the contents of its result.json), in trial order."""
    ran: list[str]
    skipped: list[str]

    @property
    def failed(self) -> list[str]:
        """Ids of trials whose status is not ok."""
        return [k for k, r in self.results.items() if r.get("status") != "ok"]


def tasks_for(sweep: Sweep, sweep_dir: Path, threads: int | None = None) -> list[TrialTask]:
    """One task per trial of ``sweep``, with its folder under ``sweep_dir/trials``.

    ``threads``: the backend's threads per trial; each trial's ``train.torch_threads`` is
    capped at it (``backends.cap_torch_threads``), in the config the trial records.
    """
    evaluation = sweep.spec.eval.model_dump()
    return [
        TrialTask(
            trial_id=t.trial_id,
            trial_dir=sweep_dir.resolve() / TRIALS_DIR / t.trial_id,
            config=cap_torch_threads(t.config.to_dict(), threads),
            params=t.params,
            seed=t.seed,
            eval=evaluation,
            command=["dronesearch", "sweep", str(sweep.path), "--only", t.trial_id],
        )
        for t in sweep.trials
    ]


def trial_state(task: TrialTask) -> str:
    """``done`` (result ok), ``failed``, ``resume`` (has a checkpoint) or ``new``.

    An interrupted trial without a checkpoint yet is ``new`` again.
    """
    result = records.read_json(task.trial_dir / RESULT_FILE)
    if result is not None and result.get("status") == "ok":
        return "done"
    if rundir.has_checkpoint(task.trial_dir / RUN_DIR):
        return "resume"
    if result is None or result.get("status") == "interrupted":
        return "new"
    return "failed"


def run_sweep(
    sweep: Sweep,
    out: Path,
    backend: Backend,
    trial_fn: TrialFn | None = None,
    only: Callable[[str], bool] | None = None,
    log: Callable[[str], None] = print,
) -> SweepOutcome:
    """Run the trials of ``sweep`` not yet done into ``out/<name>`` and write the summary.

    One driver per sweep folder (a lock). SIGINT, SIGTERM and SIGHUP stop the whole sweep:
    no new trial starts, running trials checkpoint and are recorded as interrupted, every
    worker process ends, and ``StopSignal`` (a ``KeyboardInterrupt`` naming the signal) is
    raised once the summary is written.
    """
    sweep_dir = Path(out) / sweep.spec.name
    every_task = tasks_for(sweep, sweep_dir, backend.threads)
    tasks = [t for t in every_task if only is None or only(t.trial_id)]
    if not tasks:
        raise UserError(f"no trial of {sweep.path} matches --only")
    check_stale(tasks)
    own = {t.trial_id: t.config.train.torch_threads for t in sweep.trials}
    capped = sum(t.config["train"]["torch_threads"] < own[t.trial_id] for t in tasks)
    if capped:
        log(
            f"sweep {sweep.spec.name}: {capped} trial(s) run with train.torch_threads = "
            f"{backend.threads}, the threads each trial reserves (--cpus-per-trial), below "
            "their config's; each trial's config.yaml records it"
        )
    with folder_lock(sweep_dir, "sweep folder"), _stop_on_signals(sweep_dir):
        return _run_locked(sweep, sweep_dir, tasks, every_task, backend, trial_fn, log)


def _run_locked(
    sweep: Sweep,
    sweep_dir: Path,
    tasks: list[TrialTask],
    every_task: list[TrialTask],
    backend: Backend,
    trial_fn: TrialFn | None,
    log: Callable[[str], None],
) -> SweepOutcome:
    """The body of ``run_sweep``, with the sweep folder's lock held.

    ``tasks`` are the trials to run (``--only``); the report covers ``every_task`` done so
    far, so a sweep run piece by piece still summarises all its finished trials.
    """
    from dronesearch.sweeps.report import write_report  # lazy import: matplotlib is slow to import

    (sweep_dir / STOP_FILE).unlink(missing_ok=True)  # left by an earlier, stopped driver
    (sweep_dir / TRIALS_DIR).mkdir(parents=True, exist_ok=True)
    (sweep_dir / SWEEP_FILE).write_text(sweep.text)

    results: dict[str, dict[str, Any]] = {}
    skipped = [t.trial_id for t in tasks if trial_state(t) == "done"]
    for trial_id in skipped:
        results[trial_id] = records.read_json(sweep_dir / TRIALS_DIR / trial_id / RESULT_FILE) or {}
    # Seed-major order: every grid point's first seed before any second seed, so a sweep
    # stopped halfway already covers the whole grid.
    pending = sorted(
        (t for t in tasks if t.trial_id not in results),
        key=lambda t: sweep.spec.seeds.index(t.seed),
    )
    log(
        f"sweep {sweep.spec.name}: {len(tasks)} trials, {len(skipped)} already done, "
        f"{len(pending)} to run on the {backend.name} backend -> {sweep_dir}"
    )
    fn = functools.partial(execute_trial, trial_fn=trial_fn or train_and_evaluate)
    ran: list[str] = []
    try:
        for task, outcome in backend.run(fn, pending):
            if isinstance(outcome, BaseException):  # the worker process itself died
                outcome = record_failure(task, outcome, wall_time_s=None)
            results[task.trial_id] = outcome
            ran.append(task.trial_id)
            log(f"[{len(ran)}/{len(pending)}] {_one_line(outcome)}")
    finally:
        ordered = {t.trial_id: results[t.trial_id] for t in tasks if t.trial_id in results}
        reported = {**_done_elsewhere(every_task, tasks), **ordered}
        write_report(
            sweep,
            sweep_dir,
            {t.trial_id: reported[t.trial_id] for t in every_task if t.trial_id in reported},
        )
    outcome_ = SweepOutcome(sweep_dir=sweep_dir, results=ordered, ran=ran, skipped=skipped)
    log(
        f"sweep {sweep.spec.name}: {len(ordered) - len(outcome_.failed)} ok, "
        f"{len(outcome_.failed)} failed; summary in {sweep_dir / 'summary.csv'}"
    )
    return outcome_


def _done_elsewhere(every_task: list[TrialTask], tasks: list[TrialTask]) -> dict[str, Any]:
    """Results of the finished trials outside ``tasks`` (run earlier, with another --only)."""
    selected = {t.trial_id for t in tasks}
    return {
        t.trial_id: records.read_json(t.trial_dir / RESULT_FILE) or {}
        for t in every_task
        if t.trial_id not in selected and trial_state(t) == "done"
    }


def _stop_on_signals(sweep_dir: Path) -> AbstractContextManager[None]:
    """Turn SIGINT, SIGTERM and SIGHUP into ``StopSignal`` (a ``KeyboardInterrupt``).

    The folder is first marked as stopping, so that no worker starts another trial.
    """
    return raise_on_stop_signals(lambda: (sweep_dir / STOP_FILE).touch())


def stale_trials(tasks: list[TrialTask]) -> dict[str, str]:
    """Trials whose existing folder was run with another config, with the first differences."""
    stale = {}
    for task in tasks:
        old = records.read_json(task.trial_dir / TRIAL_FILE)
        if old is None:
            continue
        new = records.jsonable(task.config)
        then = as_resolved(old.get("config") or {})  # a key added since is no change
        if then != new:
            stale[task.trial_id] = ", ".join(diff_key_paths(then, new)[:3]) or "config"
    return stale


def check_stale(tasks: list[TrialTask], stale: dict[str, str] | None = None) -> None:
    """Refuse to mix results: an existing trial folder must have been run with the same config.

    ``stale``: ``stale_trials(tasks)`` if the caller has it already (each trial's record is
    read once).
    """
    stale = stale_trials(tasks) if stale is None else stale
    if stale:
        listed = "; ".join(f"{t} (differs in {d})" for t, d in list(stale.items())[:5])
        raise UserError(
            f"{tasks[0].trial_dir.parent} holds trials run with another config: "
            f"{listed}. Use another --out, or delete those trial folders."
        )


def execute_trial(task: TrialTask, trial_fn: TrialFn) -> dict[str, Any]:
    """Run one trial in a worker: record its config, time it, catch and record any error."""
    task.trial_dir.mkdir(parents=True, exist_ok=True)
    for name in (RESULT_FILE, ERROR_FILE):
        (task.trial_dir / name).unlink(missing_ok=True)
    trial_info = {k: v for k, v in asdict(task).items() if k != "trial_dir"}
    records.write_json(task.trial_dir / TRIAL_FILE, trial_info)
    if (task.trial_dir.parent.parent / STOP_FILE).exists():  # the sweep is being stopped
        return _record(task, "interrupted", None, {"error": "the sweep was stopped first"})
    start = time.perf_counter()
    try:
        metrics = trial_fn(task)
    except TrainingInterruptedError as exc:  # stopped with the sweep: resumes on a rerun
        return _record(task, "interrupted", time.perf_counter() - start, {"error": str(exc)})
    except Exception as exc:  # a failing trial must not stop the sweep
        return record_failure(task, exc, wall_time_s=time.perf_counter() - start)
    result = _base_result(task, "ok", time.perf_counter() - start)
    result.update(metrics)
    records.write_json(task.trial_dir / RESULT_FILE, result)
    return result


def _record(
    task: TrialTask, status: str, wall_time_s: float | None, extra: dict[str, Any]
) -> dict[str, Any]:
    """Write a ``result.json`` with this status and extra fields."""
    result = _base_result(task, status, wall_time_s)
    result.update(extra)
    records.write_json(task.trial_dir / RESULT_FILE, result)
    return result


def record_failure(
    task: TrialTask, exc: BaseException, wall_time_s: float | None
) -> dict[str, Any]:
    """Write ``error.txt`` (message and traceback) and a failed ``result.json``."""
    task.trial_dir.mkdir(parents=True, exist_ok=True)
    message = f"{type(exc).__name__}: {exc}"
    trace = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    (task.trial_dir / ERROR_FILE).write_text(f"{message}\n\n{trace}")
    result = _base_result(task, "failed", wall_time_s)
    result["error"] = message
    records.write_json(task.trial_dir / RESULT_FILE, result)
    return result


def train_and_evaluate(task: TrialTask) -> dict[str, Any]:
    """The real trial: train (or resume, or reuse a finished run), then evaluate."""
    from dronesearch.train.complete import complete_run  # lazy: heavy imports, worker only

    cfg = ExperimentConfig.model_validate(task.config)
    run_dir = task.trial_dir / RUN_DIR
    complete_run(cfg, run_dir, command=task.command)
    metrics: dict[str, Any] = {"run_dir": str(run_dir), **training_summary(run_dir)}
    if task.eval.get("enabled", True):
        from dronesearch.eval.evaluate import evaluate_run  # lazy import: worker only

        summary = evaluate_run(
            run_dir,
            policies=task.eval.get("policies"),
            episodes=task.eval.get("episodes"),
            seed=task.eval.get("seed"),
            deterministic=task.eval.get("deterministic"),
            write=True,
        )
        metrics.update(eval_metrics(summary))
    return records.jsonable(metrics)


def eval_metrics(summary: dict[str, Any]) -> dict[str, Any]:
    """The parts of ``evaluate_run``'s summary a trial result keeps.

    ``eval``: policy -> its summary (team_return mean/std/CI, success_rate, ...), flattened
    into ``eval.<policy>.<metric>`` columns; ``paper``: the paper's reported mean for this
    set-up, per policy; ``eval_info``: episodes, seed, paired comparisons (not tabulated).
    The per-episode arrays stay in the run's ``eval/episodes.csv``.
    """
    info_keys = ("episodes", "seed", "deterministic", "n_worlds", "comparisons", "wall_time_s")
    return {
        "eval": summary.get("policies", {}),
        "paper": summary.get("paper", {}),
        "eval_info": {k: summary[k] for k in info_keys if k in summary},
    }


def training_summary(run_dir: Path) -> dict[str, Any]:
    """Episodes trained and the mean team return of the last 10% of them (metrics.jsonl).

    Also the training wall time and world-steps over every start and resume (summary.json).
    """
    returns = [
        float(row["team_return"]) for row in rundir.read_metrics(run_dir) if "team_return" in row
    ]
    k = max(1, round(len(returns) * FINAL_FRACTION))
    run = rundir.read_summary(run_dir) or {}
    return {
        "train_episodes": len(returns),
        "final_train_return": sum(returns[-k:]) / k if returns else None,
        "train_wall_time_s": run.get("wall_time_s"),
        "world_steps": run.get("world_steps"),
    }


def _base_result(task: TrialTask, status: str, wall_time_s: float | None) -> dict[str, Any]:
    return {
        "trial_id": task.trial_id,
        "params": task.params,
        "seed": task.seed,
        "status": status,
        "wall_time_s": wall_time_s,
    }


def _one_line(result: dict[str, Any]) -> str:
    wall = result.get("wall_time_s")
    took = f" in {wall:.1f} s" if isinstance(wall, int | float) else ""
    text = f"{result.get('trial_id')}: {result.get('status')}{took}"
    if result.get("status") != "ok":
        return f"{text} ({result.get('error')})"
    if result.get("final_train_return") is not None:
        text += f", final training return {result['final_train_return']:.1f}"
    learned = (result.get("eval") or {}).get("learned", {}).get("team_return", {}).get("mean")
    if isinstance(learned, int | float):
        text += f", evaluation (learned) {learned:.1f}"
    return text
