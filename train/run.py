"""Training runs: ``train_run`` starts one from a config, ``resume_run`` continues one.

The loop is the coordinator's (``agents.coordinator``): one ``train_iteration()`` is
``n_steps`` lockstep ticks of all worlds plus one update of every drone's model. Around it
this module keeps the run folder (``experiment.rundir``): per-episode metrics and TensorBoard
scalars, atomic checkpoints every ``train.checkpoint_every_steps`` world-steps, the final
models, and a summary with a quick evaluation.

Exactness of resume: a checkpoint is taken only between iterations, holds the coordinator's
whole ``state_dict()`` (models with optimizers, worlds, views, RNG states) and the loop state
(episodes, metrics lines, elapsed time), so a resumed run writes the same ``metrics.jsonl``
as an uninterrupted one (wall times aside). A stop signal (Ctrl-C, SIGTERM, SIGHUP) therefore
only raises a flag; the loop finishes its iteration, checkpoints and stops with a
``TrainingInterruptedError`` naming the signal (a second signal aborts at once, leaving the
previous checkpoint).

Hook: ``train_run(..., on_iteration=fn)`` (and ``resume_run``) calls ``fn(TrainProgress)``
after every training iteration, once any checkpoint of that iteration is written. It can
look at the current team (``progress.team()``, e.g. for a quick evaluation: the coordinator
keeps its own random-generator states, so an evaluation there does not change the run) and
stop the run by raising: the exception propagates out of ``train_run`` after the loop closes
its files, the run folder keeping its last checkpoint (no final models, no summary). The
tuner (``sweeps.tune``) uses it for pruning. Without a hook the run is unchanged.
"""

from __future__ import annotations

import signal
import sys
import time
from collections import deque
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from pathlib import Path
from types import FrameType
from typing import Any

import torch
from tqdm import tqdm

from dronesearch.agents.baselines import make_teammates
from dronesearch.agents.coordinator import Coordinator
from dronesearch.agents.masked import NonFiniteError
from dronesearch.agents.team import TeamPolicy
from dronesearch.experiment import checkpoint as ckpt
from dronesearch.experiment import records, rundir
from dronesearch.experiment.config import ExperimentConfig
from dronesearch.experiment.errors import (
    STOP_SIGNALS,
    StopSignal,
    TrainingDivergedError,
    TrainingInterruptedError,
    signal_of,
)
from dronesearch.experiment.lock import folder_lock
from dronesearch.experiment.progress import Progress
from dronesearch.experiment.records import MetricsLog
from dronesearch.train.metrics import METRIC_KEYS, TeamBoard
from dronesearch.train.summary import quick_eval


@dataclass
class LoopState:
    """What the trainer itself must remember across a resume."""

    episodes: int = 0
    """Training episodes finished so far (all worlds)."""
    metrics_lines: int = 0
    """Lines of ``metrics.jsonl`` covered by this state."""
    elapsed_s: float = 0.0
    """Training wall time so far, summed over every start and resume."""
    finished: bool = False
    """The budget was reached (a finished run cannot be resumed)."""


BAR_FORMAT = (
    "{desc}: {percentage:3.0f}%|{bar}| {n_fmt}/{total_fmt} {unit} [{elapsed}<{remaining}{postfix}]"
)
"""tqdm's layout without its own rate (the postfix gives world-steps/s whatever the unit)."""

_clock = time.perf_counter
"""The trainer's clock (tests substitute a fake one to test time budgets exactly)."""


@dataclass(frozen=True)
class TrainProgress:
    """What an ``on_iteration`` hook is told after each training iteration."""

    run_dir: Path
    world_steps: int
    """Joint steps of all worlds so far."""
    episodes: int
    """Training episodes finished so far."""
    elapsed_s: float
    """Training wall time so far (over every start and resume)."""
    finished: bool
    """The budget is met: this is the last iteration (the final models come next)."""
    checkpoint: Path | None
    """The checkpoint written after this iteration, or None if none was."""
    team: Callable[[], TeamPolicy]
    """The current policies as a team (``Coordinator.team()``), built on call."""


IterationHook = Callable[[TrainProgress], None]
"""Called after every training iteration; raise to stop the run (see the module docstring)."""


CoordinatorFactory = Callable[..., Coordinator]
"""Builds the coordinator: ``Coordinator`` itself, or anything called with its arguments
that gives an object with its interface (tests pass a fake; a subclass changes behaviour)."""


def train_run(
    cfg: ExperimentConfig,
    out: Path = Path("runs"),
    *,
    run_dir: Path | None = None,
    progress: bool = True,
    command: list[str] | None = None,
    coordinator: CoordinatorFactory = Coordinator,
    on_iteration: IterationHook | None = None,
) -> Path:
    """Train a team from ``cfg`` in a new run folder (under ``out`` or exactly ``run_dir``).

    Returns the run folder. Raises ``TrainingInterruptedError`` on a stop signal (after
    checkpointing) and ``TrainingDivergedError`` (a ``UserError``) on NaN/inf.
    ``on_iteration`` is called after every iteration (see the module docstring); whatever it
    raises stops the run.
    """
    run_dir = run_dir if run_dir is not None else rundir.new_run_dir(cfg, out)
    with folder_lock(run_dir, "run folder"):
        rundir.prepare_run_dir(run_dir)
        rundir.write_config(run_dir, cfg)
        rundir.append_command(run_dir, command)
        rundir.write_meta(run_dir, cfg)
        if progress:
            tqdm.write(f"run folder: {run_dir}", file=sys.stderr)
        _Trainer(cfg, run_dir, progress, coordinator, on_iteration).run(None)
    return run_dir


def resume_run(
    run_dir: Path,
    progress: bool = True,
    command: list[str] | None = None,
    coordinator: CoordinatorFactory = Coordinator,
    on_iteration: IterationHook | None = None,
) -> Path:
    """Continue the run in ``run_dir`` from its newest checkpoint, with its own config.

    ``on_iteration`` as for ``train_run``.
    """
    if not rundir.is_run_dir(run_dir):
        rundir.check_resumable(run_dir)  # the clear "not a run folder" error, before locking
    with folder_lock(run_dir, "run folder"):
        cfg, path, state = rundir.check_resumable(run_dir)
        rundir.append_command(run_dir, command if command is not None else ["(resume from Python)"])
        rundir.note_resume(run_dir)
        if progress:
            tqdm.write(f"resuming {run_dir} from {path.name}", file=sys.stderr)
        _Trainer(cfg, run_dir, progress, coordinator, on_iteration).run(state)
    return run_dir


@contextmanager
def _sigint_flag() -> Iterator[list[int]]:
    """Turn the first stop signal into a flag (checked between iterations); a second raises.

    The flag is the number of the first signal (0 until one came), for the exit status.
    """
    flag = [0]

    def handler(signum: int, frame: FrameType | None) -> None:
        if flag[0]:
            raise StopSignal(flag[0])
        flag[0] = signum

    try:
        previous = {s: signal.signal(s, handler) for s in STOP_SIGNALS}
    except ValueError:  # not the main thread: no signal can reach us here anyway
        yield flag
        return
    try:
        yield flag
    finally:
        for s, old in previous.items():
            signal.signal(s, old)


class _Trainer:
    """One start or resume of a run: builds the coordinator and drives it to the budget."""

    def __init__(
        self,
        cfg: ExperimentConfig,
        run_dir: Path,
        progress: bool,
        coordinator: CoordinatorFactory,
        on_iteration: IterationHook | None = None,
    ) -> None:
        self.cfg, self.run_dir, self.progress = cfg, run_dir, progress
        self.make_coordinator = coordinator
        self.on_iteration = on_iteration
        self.tc = cfg.train
        self.loop = LoopState()
        self.last_ckpt: Path | None = None
        self.returns: deque[float] = deque(maxlen=100)

    def run(self, state: dict[str, Any] | None) -> None:
        torch.set_num_threads(self.tc.torch_threads)
        ckpt.remove_temporaries(self.run_dir / rundir.CHECKPOINTS)  # a killed writer's
        tb = self.run_dir / rundir.TB
        world = self.cfg.training_world  # ``world`` unless ``train.world`` changes it
        teammates = make_teammates(self.tc.teammates, world, self.cfg.baselines, self.cfg.seed)
        coord = self.make_coordinator(
            world, self.cfg.learner, n_worlds=self.tc.n_worlds, seed=self.cfg.seed,
            teammates=teammates or None,
            tensorboard_dir=str(tb) if self.tc.tensorboard else None,
            total_world_steps=self.tc.total_steps,
        )  # fmt: skip
        if state is not None:
            coord.load_state_dict(state["coordinator"])
            self.loop = LoopState(**state["loop"])
            self.returns.extend(state.get("recent_returns", []))
            self.last_ckpt = ckpt.checkpoint_path(
                self.run_dir / rundir.CHECKPOINTS, coord.world_steps
            )
        self.coord = coord
        metrics = rundir.metrics_log(
            self.run_dir, keep_lines=self.loop.metrics_lines if state else None
        )
        board = None
        if self.tc.tensorboard:
            # After a crash the old event file may hold steps past the checkpoint: purge them
            # (not with a shared model, whose SB3 step axis counts N x world-steps).
            purge = state is not None and self.cfg.learner.sharing == "independent"
            board = TeamBoard(
                tb, coord.summary_writer,
                purge_step=coord.world_steps + 1 if purge else None,
            )  # fmt: skip
        try:
            self._loop(metrics, board)
            try:
                self._finish()
            except KeyboardInterrupt as exc:  # the budget's checkpoint is written: resume ends
                raise self._stopped(False, signal_of(exc)) from None
        finally:
            metrics.close()
            if board is not None:
                board.close()
            coord.close()

    # ------------------------------------------------------------------------ the loop
    def _loop(self, metrics: MetricsLog, board: TeamBoard | None) -> None:
        coord, tc, loop = self.coord, self.tc, self.loop
        every = tc.checkpoint_every_steps
        next_ckpt = (coord.world_steps // every + 1) * every
        n_agents = self.cfg.world.n_drones
        base, t0 = loop.elapsed_s, _clock()
        session_steps0 = coord.world_steps
        bar = self._bar()
        with _sigint_flag() as interrupted:
            try:
                while not self._budget_met():
                    it0 = _clock()
                    try:
                        res = coord.train_iteration()
                    except NonFiniteError as exc:
                        self._diverged(exc)
                    now = _clock()
                    loop.elapsed_s = base + now - t0
                    for ep in res.episodes:
                        record = self._record(ep)
                        metrics.write(record)
                        if board is not None:
                            board.episode(record, record["world_steps"])
                    loop.metrics_lines = metrics.lines
                    if res.episodes:
                        metrics.flush()  # readable while training (tail -f, plots)
                    dt_it = max(now - it0, 1e-9)
                    if board is not None:
                        ws = res.world_steps / dt_it
                        board.throughput(ws, ws * n_agents, coord.world_steps)
                    finished = self._budget_met()
                    checkpointed = False
                    if coord.world_steps >= next_ckpt or finished or interrupted[0]:
                        loop.finished = finished
                        metrics.flush()
                        if board is not None:
                            board.flush()
                        self._checkpoint()
                        checkpointed = True
                        next_ckpt = (coord.world_steps // every + 1) * every
                    session_rate = (coord.world_steps - session_steps0) / max(now - t0, 1e-9)
                    self._update_bar(bar, res, session_rate)
                    if interrupted[0] and not finished:
                        raise self._stopped(True, interrupted[0])
                    if self.on_iteration is not None:  # its time is not training time
                        t0 += self._call_hook(finished, self.last_ckpt if checkpointed else None)
            except KeyboardInterrupt as exc:  # a second signal: abort now, keep the last one
                raise self._stopped(False, signal_of(exc)) from None
            finally:
                bar.close()

    def _stopped(self, saved: bool, signum: int) -> TrainingInterruptedError:
        """The error that ends a run stopped by ``signum`` (``saved``: a checkpoint now)."""
        return TrainingInterruptedError(self.run_dir, self.last_ckpt, saved, signum)

    def _call_hook(self, finished: bool, checkpoint: Path | None) -> float:
        """Tell ``on_iteration`` where training stands (it may raise); returns its duration."""
        assert self.on_iteration is not None
        start = _clock()
        self.on_iteration(
            TrainProgress(
                run_dir=self.run_dir, world_steps=self.coord.world_steps,
                episodes=self.loop.episodes, elapsed_s=self.loop.elapsed_s, finished=finished,
                checkpoint=checkpoint, team=self.coord.team,
            )
        )  # fmt: skip
        return _clock() - start

    def _budget_met(self) -> bool:
        tc, loop = self.tc, self.loop
        return (
            (tc.total_episodes is not None and loop.episodes >= tc.total_episodes)
            or (tc.total_steps is not None and self.coord.world_steps >= tc.total_steps)
            or (tc.time_budget_s is not None and loop.elapsed_s >= tc.time_budget_s)
        )

    def _record(self, ep: dict[str, Any]) -> dict[str, Any]:
        """One ``metrics.jsonl`` line for a finished episode."""
        tick = int(ep["tick"])
        record: dict[str, Any] = {
            "episode": self.loop.episodes,
            "tick": tick,
            "world_steps": tick * self.tc.n_worlds,
            "wall_time_s": round(self.loop.elapsed_s, 3),
            "world": int(ep["world"]),
        }
        record.update({k: ep[k] for k in METRIC_KEYS})
        record["drone_returns"] = [round(float(r), 6) for r in ep["drone_returns"]]
        self.loop.episodes += 1
        self.returns.append(float(ep["team_return"]))
        return record

    def _checkpoint(self) -> None:
        state = {
            "config": self.cfg.to_dict(),
            "coordinator": self.coord.state_dict(),
            "loop": asdict(self.loop),
            "recent_returns": list(self.returns),
            "world_steps": self.coord.world_steps,
        }
        self.last_ckpt = ckpt.save_checkpoint(
            self.run_dir / rundir.CHECKPOINTS,
            self.coord.world_steps,
            state,
            self.tc.keep_checkpoints,
        )

    def _diverged(self, exc: Exception) -> None:
        where = (
            f"the last good checkpoint is {self.last_ckpt}"
            if self.last_ckpt is not None
            else "no checkpoint had been written yet"
        )
        records.write_json(
            self.run_dir / rundir.SUMMARY,
            {"status": "diverged", "error": str(exc), "run_dir": str(self.run_dir),
             "last_checkpoint": str(self.last_ckpt) if self.last_ckpt else None},
        )  # fmt: skip
        raise TrainingDivergedError(
            f"training stopped at world-step {self.coord.world_steps}: {exc}\n"
            f"  {where}. Try a smaller learner.learning_rate or learner.reward_scale "
            "(a resume would diverge again with the same config)."
        ) from None

    # ------------------------------------------------------------------- progress bar
    def _bar(self) -> Progress:
        """A bar on a terminal; in a file or a pipe a line every 5% (``experiment.progress``)."""
        tc, loop, coord = self.tc, self.loop, self.coord
        if tc.total_steps is not None:
            total, unit, n = tc.total_steps, "world-step", coord.world_steps
        elif tc.total_episodes is not None:
            total, unit, n = tc.total_episodes, "episode", loop.episodes
        else:
            total, unit, n = int(tc.time_budget_s or 0), "s", int(loop.elapsed_s)
        self._bar_unit = unit
        return Progress(
            total, initial=n, unit=unit, desc=self.cfg.name, enabled=self.progress,
            file=sys.stderr, dynamic_ncols=True, leave=True, bar_format=BAR_FORMAT,
        )  # fmt: skip

    def _update_bar(self, bar: Progress, res: Any, rate: float) -> None:
        if not self.progress:
            return
        unit = self._bar_unit
        value = {"world-step": self.coord.world_steps, "episode": self.loop.episodes}.get(
            unit, int(self.loop.elapsed_s)
        )
        recent = list(self.returns)[-20:]
        ret = f"{sum(recent) / len(recent):.1f}" if recent else "-"
        bar.update_to(value, f"team return {ret}, {rate:,.0f} world-steps/s")

    # ------------------------------------------------------------------------ the end
    def _finish(self) -> None:
        coord, loop = self.coord, self.loop
        coord.save_models(self.run_dir / rundir.MODELS)
        final_eval = quick_eval(self.cfg, coord.team())
        wall = loop.elapsed_s
        recent = list(self.returns)
        summary = {
            "status": "completed",
            "run_dir": str(self.run_dir),
            "episodes": loop.episodes,
            "ticks": coord.ticks,
            "n_worlds": self.tc.n_worlds,
            "world_steps": coord.world_steps,
            "agent_transitions": coord.world_steps * self.cfg.world.n_drones,
            "wall_time_s": wall,
            "world_steps_per_s": coord.world_steps / wall if wall > 0 else 0.0,
            "agent_transitions_per_s": coord.world_steps * self.cfg.world.n_drones / wall
            if wall > 0
            else 0.0,
            "train_return_last_100": sum(recent) / len(recent) if recent else None,
            "final_eval": final_eval,
            "last_checkpoint": str(self.last_ckpt) if self.last_ckpt else None,
        }
        records.write_json(self.run_dir / rundir.SUMMARY, summary)
