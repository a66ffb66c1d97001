"""The run folder: where a training run keeps its config, provenance and outputs.

```
RUN/config.yaml      resolved ExperimentConfig (every default spelled out)
RUN/command.txt      the command line (one line per start or resume)
RUN/meta.json        package version, git revision, seed, library versions, start time
RUN/models/          final SB3 zips: drone_{i}.zip (or shared.zip)
RUN/checkpoints/     ckpt_{world_steps}.pkl, the newest K (see train.checkpoint)
RUN/tb/              TensorBoard: drone_{i}/... (SB3 loggers) and team/ (team scalars)
RUN/metrics.jsonl    one JSON object per finished training episode
RUN/summary.json     end of training: totals, throughput, quick evaluation
RUN/eval/            dronesearch eval: eval.json, episodes.csv, returns.png, coverage.png
```

This module owns the format: every other module names these files through its constants and
reads or writes them through its functions. No hostname or user name is recorded. Run
folders belong under ``runs/`` (gitignored).
"""

from __future__ import annotations

import datetime as dt
import json
import platform
import shlex
import subprocess
import warnings
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import yaml

import dronesearch
from dronesearch.experiment import checkpoint as ckpt
from dronesearch.experiment.config import (
    ExperimentConfig,
    diff_key_paths,
    load_config,
    validate_config,
)
from dronesearch.experiment.errors import ConfigError, UserError
from dronesearch.experiment.records import (
    MetricsLog,
    read_json,
    read_jsonl,
    write_json,
)

CONFIG = "config.yaml"
COMMAND = "command.txt"
META = "meta.json"
METRICS = "metrics.jsonl"
SUMMARY = "summary.json"
MODELS = "models"
CHECKPOINTS = "checkpoints"
TB = "tb"
EVAL = "eval"
"""Default output folder of ``dronesearch eval`` inside the run folder, holding:"""
EVAL_JSON = "eval.json"
EPISODES_CSV = "episodes.csv"
RETURNS_PNG = "returns.png"
COVERAGE_PNG = "coverage.png"


def is_run_dir(path: Path) -> bool:
    """``path`` holds a run (its resolved config)."""
    return (path / CONFIG).is_file()


def read_config(run_dir: Path) -> ExperimentConfig:
    """The resolved config of a run folder; a clear ``UserError`` if it is not one."""
    if not run_dir.is_dir():
        raise UserError(f"run folder not found: {run_dir}")
    if not is_run_dir(run_dir):
        raise UserError(f"{run_dir} is not a run folder: it has no {CONFIG}")
    return load_config(run_dir / CONFIG)


def utc_now() -> str:
    """Current UTC time, ISO 8601 to the second."""
    return dt.datetime.now(dt.timezone.utc).replace(microsecond=0).isoformat()


def new_run_dir(cfg: ExperimentConfig, out: Path) -> Path:
    """Create ``out/{name}__seed{seed}__{YYYYmmdd-HHMMSS}`` (suffixed if it exists)."""
    stamp = dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    base = f"{cfg.name}__seed{cfg.seed}__{stamp}"
    if out.exists() and not out.is_dir():
        raise UserError(f"--out {out} is a file, not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
        for k in range(1000):
            path = out / (base if k == 0 else f"{base}-{k}")
            try:
                path.mkdir()
            except FileExistsError:
                continue
            return path
    except OSError as exc:
        raise UserError(f"cannot create a run folder under {out}: {exc.strerror or exc}") from None
    raise UserError(f"could not create a fresh run folder under {out}")


def prepare_run_dir(path: Path) -> Path:
    """Use a given folder for a new run: it may exist but must not hold a run already."""
    if (path / CONFIG).exists():
        raise UserError(
            f"{path} already holds a run; continue it with `dronesearch train --resume {path}` "
            "or choose another folder"
        )
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"cannot create the run folder {path}: {exc.strerror or exc}") from None
    return path


def write_config(run_dir: Path, cfg: ExperimentConfig) -> None:
    """The resolved config, as YAML that ``load_config`` reads back to the same config."""
    (run_dir / CONFIG).write_text(yaml.safe_dump(cfg.to_dict(), sort_keys=False))


def append_command(run_dir: Path, command: Sequence[str] | None) -> None:
    """Append the shell-quoted command line (or a note for API calls) to ``command.txt``."""
    line = shlex.join(command) if command is not None else "(started from Python: train.run)"
    with (run_dir / COMMAND).open("a") as fh:
        fh.write(line + "\n")


def git_revision() -> tuple[str | None, bool | None]:
    """``git rev-parse HEAD`` of the source tree of this package, and whether it is dirty."""
    root = Path(dronesearch.__file__).resolve().parent.parent

    def git(*args: str) -> str | None:
        try:
            res = subprocess.run(
                ["git", *args], cwd=root, capture_output=True, text=True, timeout=10, check=False
            )
        except (OSError, subprocess.SubprocessError):
            return None
        return res.stdout.strip() if res.returncode == 0 else None

    rev = git("rev-parse", "HEAD")
    if rev is None:
        return None, None
    status = git("status", "--porcelain", "--untracked-files=no")
    return rev, (bool(status) if status is not None else None)


def _version(dist: str) -> str | None:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def cpu_name() -> str | None:
    """The CPU's model name (``/proc/cpuinfo``; else ``platform.processor()``, else None)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or None


def torch_cpu_capability() -> str | None:
    """The vector instruction set torch's kernels use here (``AVX2``, ``AVX512``, ...).

    Two machines with different ones run different kernels, whose float results differ in
    the last bits; a training run, chaotic over millions of updates, then differs too.
    """
    try:
        import torch  # the run has it loaded already; the experiment layer does not need it

        return str(torch.backends.cpu.get_cpu_capability())
    except (ImportError, AttributeError):
        return None


def numpy_cpu_level() -> str | None:
    """The SIMD target of numpy's float32 ``sin`` kernel here (``X86_V3``: AVX2).

    ``X86_V4`` is AVX-512. The world's float32 trigonometry rounds differently per target, so
    a seed's world differs in the last bits between machines whose kernels differ
    (``tests/test_paper_world_fingerprint``).
    Read through numpy's public ``numpy.lib.introspect.opt_func_info``, which names the kernel
    a function dispatches to (``baseline(X86_V2)`` when none above the build's baseline runs);
    None where numpy reports none.
    """
    try:
        from numpy.lib.introspect import opt_func_info
    except ImportError:  # numpy < 2.0
        return None
    info = opt_func_info(func_name="^sin$", signature="float32")
    current = info.get("sin", {}).get("ff", {}).get("current")
    if not current:
        return None
    return str(current).removeprefix("baseline(").removesuffix(")")


def write_meta(run_dir: Path, cfg: ExperimentConfig) -> dict[str, Any]:
    """Provenance of the run: what code and libraries produced it, and when."""
    rev, dirty = git_revision()
    meta: dict[str, Any] = {
        "package": "dronesearch",
        "version": dronesearch.__version__,
        "git_revision": rev,
        "git_dirty": dirty,
        "seed": cfg.seed,
        "python": platform.python_version(),
        "torch": _version("torch"),
        "stable_baselines3": _version("stable-baselines3"),
        "gymnasium": _version("gymnasium"),
        "numpy": _version("numpy"),
        "platform": f"{platform.system()}-{platform.machine()}",
        "cpu": cpu_name(),
        "torch_cpu_capability": torch_cpu_capability(),
        "numpy_cpu_level": numpy_cpu_level(),
        "started_utc": utc_now(),
        "resumed_utc": [],
    }
    (run_dir / META).write_text(json.dumps(meta, indent=2) + "\n")
    return meta


def note_resume(run_dir: Path) -> None:
    """Record a resume in ``meta.json``.

    A damaged ``meta.json`` is kept beside the new one as ``meta.json.damaged`` (with a
    warning), never silently replaced.
    """
    path = run_dir / META
    meta = read_json(path)
    if meta is None:
        if path.exists():
            damaged = path.with_name(META + ".damaged")
            path.replace(damaged)
            warnings.warn(f"{path} was unreadable; kept as {damaged.name}", stacklevel=2)
        meta = {"package": "dronesearch", "note": "provenance lost before this resume"}
    meta.setdefault("resumed_utc", []).append(utc_now())
    write_json(path, meta)


def read_summary(run_dir: Path) -> dict[str, Any] | None:
    """The run's ``summary.json`` (``None`` before the run has written one)."""
    return read_json(run_dir / SUMMARY)


def run_status(run_dir: Path) -> str | None:
    """``status`` of the run's summary: ``completed``, ``diverged``, or None (none yet)."""
    summary = read_summary(run_dir)
    return None if summary is None else str(summary.get("status"))


def has_checkpoint(run_dir: Path) -> bool:
    """The run left at least one checkpoint to resume from."""
    return bool(ckpt.list_checkpoints(run_dir / CHECKPOINTS))


def read_metrics(run_dir: Path) -> list[dict[str, Any]]:
    """The per-episode records of ``run_dir/metrics.jsonl`` (empty if there is none yet).

    See ``records.read_jsonl`` for how damaged lines are handled.
    """
    return read_jsonl(run_dir / METRICS)


def metrics_log(run_dir: Path, keep_lines: int | None = None) -> MetricsLog:
    """The writer of ``run_dir/metrics.jsonl``: new, or cut back to ``keep_lines`` on resume."""
    return MetricsLog(run_dir / METRICS, keep_lines)


def check_resumable(run_dir: Path) -> tuple[ExperimentConfig, Path, dict[str, Any]]:
    """Config, checkpoint path and state of a run that can resume; else a clear ``UserError``."""
    cfg_path = run_dir / CONFIG
    if not run_dir.is_dir() or not cfg_path.is_file():
        raise UserError(f"{run_dir} is not a run folder (no {CONFIG}); nothing to resume")
    try:
        data = yaml.safe_load(cfg_path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"{cfg_path}: not valid YAML: {exc}") from None
    cfg = validate_config(data if isinstance(data, dict) else {}, source=str(cfg_path))
    try:
        path, state = ckpt.load_latest(run_dir / CHECKPOINTS)
    except ckpt.CheckpointError as exc:
        why = (
            "every checkpoint is unreadable; start a new run"
            if ckpt.list_checkpoints(run_dir / CHECKPOINTS)
            else "it stopped before its first checkpoint"
        )
        raise UserError(f"cannot resume {run_dir}: {exc} ({why})") from None
    # Both sides through today's config types, so a key added since (with its default)
    # is no change.
    stored = state.get("config")
    stored = (
        validate_config(stored, source=f"{path} (its stored config)").to_dict()
        if isinstance(stored, dict)
        else None
    )
    if stored != cfg.to_dict():
        diff = (
            ", ".join(diff_key_paths(stored or {}, cfg.to_dict())) or "(unreadable stored config)"
        )
        raise UserError(
            f"cannot resume {run_dir}: its {CONFIG} differs from the config the run was "
            f"trained with (changed: {diff}). A resumed run keeps its config; to train with "
            "another config start a new run."
        )
    need = int(state["loop"].get("metrics_lines", 0))
    have = _count_lines(run_dir / METRICS)
    if have < need:
        raise UserError(
            f"cannot resume {run_dir}: {METRICS} has {have} of the {need} episode lines its "
            f"checkpoint {path.name} covers (deleted or cut after the run stopped). Restore "
            "the file, or start a new run; nothing was changed."
        )
    if state["loop"].get("finished") and _completed(run_dir):
        raise UserError(
            f"{run_dir} already finished its budget; nothing to resume (a resumed run keeps "
            "its config and budget: to train longer, start a new run)"
        )
    return cfg, path, state


def _count_lines(path: Path) -> int:
    """Complete lines of a text file (0 if it is missing)."""
    try:
        with path.open("rb") as fh:
            return sum(1 for line in fh if line.endswith(b"\n"))
    except FileNotFoundError:
        return 0


def _completed(run_dir: Path) -> bool:
    """The run wrote its final summary.

    A finished run that crashed in its final evaluation has not: resuming it just saves the
    models and evaluates.
    """
    return run_status(run_dir) == "completed"
