"""Run a study: Optuna samples points of the space, each trial trains and scores them.

Layout of a study folder ``OUT/<name>/``::

    study.yaml                   the study file as given
    study.db                     Optuna's storage (SQLite): every trial, its state and values
    best.yaml, trials.csv, summary.json, history.png, importances.png   (``sweeps.tune_report``)
    trials/<number>__seed<s>/    each trial's training run folder (``sweeps.tune_trial``)

Resuming: the storage is opened with ``load_if_exists``, so rerunning the same command goes
on where the study stopped: the study is done when ``trials`` trials are complete or pruned
(a larger ``--trials`` continues it). A trial left running by a killed command is marked
failed and its point is queued again: the retry resumes its runs from their last
checkpoints (``sweeps.tune_trial``). A rerun with another study file
(space, base, overrides, seeds, objective or pruning changed) is refused.

Parallel trials: ``workers`` processes (the ``sweeps.backends`` process pool, or Ray on this
machine) each ask the shared storage for trials until the study is done; a file lock makes
"count the trials, then ask for one" atomic across them, so no more than ``trials`` are
started. One worker runs in this process. Failed trials (an invalid combination of sampled
values, a diverged run) are recorded with their message; after as many failures as
``trials`` in one command, the study stops. Run one ``tune`` command per study at a time.
"""

from __future__ import annotations

import contextlib
import threading
import traceback
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import optuna
from optuna.trial import TrialState

from dronesearch.experiment.errors import (
    StopSignal,
    TrainingInterruptedError,
    UserError,
    raise_on_stop_signals,
    signal_of,
)
from dronesearch.experiment.lock import folder_lock
from dronesearch.experiment.progress import Progress
from dronesearch.sweeps.backends import BACKENDS, check_address, make_backend
from dronesearch.sweeps.study_spec import Study
from dronesearch.sweeps.tune_report import best_trial, counts, write_report
from dronesearch.sweeps.tune_storage import check_fingerprint, open_study, recover_stale
from dronesearch.sweeps.tune_trial import objective

STUDY_FILE = "study.yaml"


@dataclass(frozen=True)
class WorkerTask:
    """What one worker needs (plain data, picklable)."""

    study: Study
    study_dir: Path
    target: int
    """Complete + pruned trials at which the study is done."""
    fail_limit: int
    """Failed trials at which the workers give up."""
    worker: int
    sampler_key: int
    threads: int | None = None
    """Threads each trial may use (the pool's reservation); None: the config's own."""


@dataclass
class TuneOutcome:
    """What ``run_study`` did."""

    study_dir: Path
    ran: int
    """Trials run by this command."""
    counts: dict[str, int]
    best_value: float | None
    best_params: dict[str, Any] | None


def run_study(
    study: Study,
    out: Path,
    workers: int = 1,
    trials: int | None = None,
    backend: str = "local",
    address: str | None = None,
    progress: bool = True,
    log: Callable[[str], None] = print,
) -> TuneOutcome:
    """Run (or resume) ``study`` into ``out/<name>`` until ``trials`` trials are done."""
    if workers < 1:
        raise UserError(f"--workers must be at least 1, got {workers}")
    if backend not in BACKENDS:
        raise UserError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    if address is not None and backend != "ray":
        raise UserError("--address is for --backend ray")
    if address is not None:
        check_address(address)  # before the study folder is made
    workers = 1 if backend == "serial" else workers
    target = study.spec.trials if trials is None else trials
    if target < 1:
        raise UserError(f"--trials must be at least 1, got {target}")
    study_dir = Path(out) / study.spec.name
    with folder_lock(study_dir, "study folder"):  # one driver per study
        study_dir.mkdir(parents=True, exist_ok=True)
        opt = open_study(study, study_dir)
        check_fingerprint(opt, study, study_dir)
        (study_dir / STUDY_FILE).write_text(study.text)
        requeued = recover_stale(opt)
        before = counts(opt)
        done = before["COMPLETE"] + before["PRUNED"]
        n = min(workers, max(0, target - done))
        todo = f"{target - done} to run on {n} worker(s)" if n else "nothing to run"
        again = f", {requeued} interrupted ones queued again" if requeued else ""
        log(f"study {study.spec.name}: {target} trials, {done} done{again}; {todo} -> {study_dir}")
        total = len(opt.get_trials(deepcopy=False))
        tasks = [
            WorkerTask(study, study_dir, target, before["FAIL"] + target, i, total + i)
            for i in range(n)
        ]
        # A bar on a terminal; in a file or a pipe, a line every 5% of the trials.
        bar = Progress(target, initial=done, unit="trial", enabled=progress,
                       desc=study.spec.name, dynamic_ncols=True)  # fmt: skip
        refresh = _refresher(opt, bar, target)
        try:  # a stop signal becomes StopSignal here too (the CLI exits 128 + its number)
            with raise_on_stop_signals():
                if n == 1 and backend != "ray":
                    run_worker(tasks[0], after_trial=refresh)
                elif n > 0:
                    _run_pool(tasks, backend, address, refresh, log)
        finally:
            refresh()
            bar.close()
            summary = write_report(opt, study_dir)
        after = counts(opt)
        best = best_trial(opt)
        if after["FAIL"] - before["FAIL"] >= target:
            log(f"study {study.spec.name}: stopped after {target} failed trials (see trials.csv)")
        ended = ("COMPLETE", "PRUNED", "FAIL")
        ran = sum(after[k] for k in ended) - sum(before[k] for k in ended)
        value = (
            f"{best.value:.1f} (trial {best.number}): {study_dir / 'best.yaml'}" if best else "none"
        )
        log(f"study {study.spec.name}: {ran} trials run, best {value}")
        return TuneOutcome(
            study_dir=study_dir, ran=ran, counts=after,
            best_value=best.value if best is not None else None,
            best_params=(summary.get("best") or {}).get("params"),
        )  # fmt: skip


def run_worker(task: WorkerTask, after_trial: Callable[[], None] | None = None) -> dict[str, Any]:
    """Ask for and run trials until the study is done (the body of one worker)."""
    opt = open_study(task.study, task.study_dir, task.sampler_key)
    ran = 0
    while True:
        with _locked(task.study_dir):
            now = counts(opt)
            started = now["COMPLETE"] + now["PRUNED"] + now["RUNNING"]
            if started >= task.target or now["FAIL"] >= task.fail_limit:
                break
            trial = opt.ask()
        run_trial(opt, trial, task.study, task.study_dir, task.threads)
        ran += 1
        with _locked(task.study_dir):
            write_report(opt, task.study_dir)
        if after_trial is not None:
            after_trial()
    return {"worker": task.worker, "ran": ran}


def run_trial(
    opt: optuna.Study,
    trial: optuna.Trial,
    study: Study,
    study_dir: Path,
    threads: int | None = None,
) -> None:
    """Run one trial and tell the storage how it ended (complete, pruned or failed)."""
    try:
        value = objective(trial, study, study_dir, threads)
    except optuna.TrialPruned as exc:
        trial.set_user_attr("pruned", str(exc))
        opt.tell(trial, state=TrialState.PRUNED)
    except (KeyboardInterrupt, TrainingInterruptedError) as exc:
        trial.set_user_attr("error", "interrupted; queued again")
        opt.tell(trial, state=TrialState.FAIL)
        opt.enqueue_trial(trial.params, user_attrs={"retry_of": trial.number})
        raise StopSignal(signal_of(exc)) from None  # (picklable, unlike the training error)
    except Exception as exc:  # a failing trial must not stop the study
        trial.set_user_attr("error", f"{type(exc).__name__}: {exc}")
        trial.set_user_attr("traceback", traceback.format_exc()[-4000:])
        opt.tell(trial, state=TrialState.FAIL)
    else:
        opt.tell(trial, value)


def _run_pool(
    tasks: list[WorkerTask],
    backend: str,
    address: str | None,
    refresh: Callable[[], None],
    log: Callable[[str], None],
) -> None:
    """Run the workers on the process pool (or Ray), refreshing the bar meanwhile."""
    pool = make_backend(backend, len(tasks), address)
    tasks = [replace(t, threads=pool.threads) for t in tasks]
    stop = threading.Event()

    def poll() -> None:
        while not stop.wait(2.0):
            refresh()

    thread = threading.Thread(target=poll, daemon=True)
    thread.start()
    interrupted: KeyboardInterrupt | None = None
    try:
        for task, outcome in pool.run(run_worker, tasks):
            if isinstance(outcome, KeyboardInterrupt):
                interrupted = outcome
            elif isinstance(outcome, BaseException):
                log(f"worker {task.worker} died: {type(outcome).__name__}: {outcome}")
    finally:
        stop.set()
        thread.join()
    if interrupted is not None:  # a signal reached the workers (and maybe not this process)
        raise StopSignal(signal_of(interrupted))


def _refresher(opt: optuna.Study, bar: Progress, target: int) -> Callable[[], None]:
    """A function that sets the bar to the trials done and the best value so far."""

    def refresh() -> None:
        if not bar.shown:
            return
        now = counts(opt)
        best = best_trial(opt)
        best_text = f"{best.value:.1f} (#{best.number})" if best is not None else "-"
        bar.update_to(
            min(now["COMPLETE"] + now["PRUNED"], target),
            f"best {best_text}, pruned {now['PRUNED']}, failed {now['FAIL']}",
        )

    return refresh


@contextlib.contextmanager
def _locked(study_dir: Path) -> Iterator[None]:
    """An exclusive lock across the workers of one study (a lock file in its folder)."""
    try:
        import fcntl
    except ImportError:  # not POSIX: the trial count may overshoot by a worker or two
        yield
        return
    with (study_dir / ".workers.lock").open("a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
