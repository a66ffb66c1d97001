"""The study's Optuna storage: a SQLite file in the study folder, its sampler and pruner.

``open_study`` creates or loads the study (``load_if_exists``), so every worker and every
rerun of the command shares one record of the trials. ``check_fingerprint`` refuses a rerun
with a different study file; ``recover_stale`` queues again the points of trials a killed
command left running.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import optuna
from optuna.trial import TrialState

from dronesearch.experiment.config import as_resolved, diff_key_paths
from dronesearch.experiment.errors import UserError
from dronesearch.sweeps.study_spec import Study
from dronesearch.sweeps.tune_report import counts

STUDY_DB = "study.db"
FINGERPRINT = "fingerprint"
"""Study user attribute: what must not change between runs of one study."""


def storage_url(study_dir: Path) -> str:
    """The SQLite URL of the study's storage."""
    return f"sqlite:///{(study_dir / STUDY_DB).resolve()}"


def stored_counts(study_dir: Path, name: str) -> dict[str, int] | None:
    """Trials per state in an existing study folder's storage (None: no such study yet)."""
    if not (study_dir / STUDY_DB).is_file():
        return None
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        return counts(optuna.load_study(study_name=name, storage=storage_url(study_dir)))
    except KeyError:
        return None


def fingerprint(study: Study) -> dict[str, Any]:
    """The parts of a study file that make its trials comparable (``trials`` may change)."""
    spec = study.spec
    keep = ("space", "seeds", "objective", "pruning")
    return json.loads(
        json.dumps({"base": study.base_data, **spec.model_dump(mode="json", include=set(keep))})
    )


def open_study(study: Study, study_dir: Path, sampler_key: int = 0) -> optuna.Study:
    """Create or load the study's storage, with its sampler and pruner."""
    spec = study.spec
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = optuna.storages.RDBStorage(
        storage_url(study_dir), engine_kwargs={"connect_args": {"timeout": 60}}
    )
    # Each worker and each resume draws its own random points (the same seed would repeat them).
    seed = None
    if spec.sampler.seed is not None:
        seed = int(np.random.SeedSequence([spec.sampler.seed, sampler_key]).generate_state(1)[0])
    sampler: optuna.samplers.BaseSampler
    if spec.sampler.type == "tpe":
        sampler = optuna.samplers.TPESampler(
            seed=seed, n_startup_trials=spec.sampler.startup_trials, constant_liar=True
        )
    else:
        sampler = optuna.samplers.RandomSampler(seed=seed)
    pruner: optuna.pruners.BasePruner = optuna.pruners.NopPruner()
    if spec.prunes and spec.pruning is not None:
        pruner = optuna.pruners.MedianPruner(
            n_startup_trials=spec.pruning.startup_trials,
            n_warmup_steps=spec.pruning.warmup_evaluations,
        )
    return optuna.create_study(
        storage=storage, study_name=spec.name, direction="maximize", sampler=sampler,
        pruner=pruner, load_if_exists=True,
    )  # fmt: skip


def _comparable(print_: dict[str, Any]) -> dict[str, Any]:
    """A fingerprint with its base config resolved through today's types.

    The same config written another way (a key now given at its default, or inherited
    through a ``base:`` chain) is no change, as for a sweep's trials.
    """
    return {**print_, "base": as_resolved({**(print_.get("base") or {}), "name": "x", "seed": 0})}


def check_fingerprint(opt: optuna.Study, study: Study, study_dir: Path) -> None:
    """Record the study's fingerprint, or refuse a rerun with a different study file."""
    new = fingerprint(study)
    old = opt.user_attrs.get(FINGERPRINT)
    if old is None:
        opt.set_user_attr(FINGERPRINT, new)
    elif _comparable(old) != _comparable(new):
        diff = ", ".join(diff_key_paths(_comparable(old), _comparable(new))[:5])
        raise UserError(
            f"{study_dir / STUDY_DB} holds study {study.spec.name!r} run with another study file "
            f"(differs in {diff}); use another --out or name, or delete {study_dir}"
        )


def recover_stale(opt: optuna.Study) -> int:
    """Mark trials left RUNNING by a killed command failed and queue their points again."""
    stale = opt.get_trials(deepcopy=False, states=(TrialState.RUNNING,))
    for trial in stale:
        opt._storage.set_trial_user_attr(trial._trial_id, "error", "interrupted; queued again")
        opt._storage.set_trial_state_values(trial._trial_id, TrialState.FAIL)
        if trial.params:
            opt.enqueue_trial(trial.params, user_attrs={"retry_of": trial.number})
    return len(stale)
