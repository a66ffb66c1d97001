"""Typed configuration of the learners: one SB3 on-policy model per drone.

Keys are SB3's own argument names (``learning_rate``, ``n_steps``, ``ent_coef`` ...), so a
YAML file maps to the ``A2C``/``PPO`` constructor with no translation table. Only the keys
set in the YAML (or given a default here) are passed on.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field
from stable_baselines3.common.type_aliases import Schedule
from stable_baselines3.common.utils import LinearSchedule


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True)


class NetArch(_Strict):
    """Separate actor (``pi``) and critic (``vf``) hidden layers."""

    pi: list[int] = Field(default_factory=lambda: [200, 100])
    vf: list[int] = Field(default_factory=lambda: [200, 100])


class PolicyKwargs(_Strict):
    """The subset of SB3 ``policy_kwargs`` the config exposes."""

    net_arch: NetArch = Field(default_factory=NetArch)
    activation_fn: Literal["relu", "tanh"] = "relu"
    """Hidden activation; the paper uses ReLU (SB3's default is Tanh)."""
    ortho_init: bool = True


class LearnerConfig(_Strict):
    """How each drone learns. Defaults are the paper's Table I."""

    algo: Literal["A2C", "PPO"] = "A2C"
    """SB3 on-policy algorithm; A2C is the paper's (DA2C)."""
    sharing: Literal["independent", "shared"] = "independent"
    """``independent``: one model per drone (the paper). ``shared``: one model for all drones
    (parameter sharing, a comparison)."""
    reward_scale: float = Field(1.0, gt=0.0)
    """Multiplies each drone's *training* reward; reported team returns stay in paper units."""
    normalize_reward: bool = False
    """Also normalise training rewards by a running return std (as SB3's VecNormalize)."""
    learning_rate: float = Field(1e-4, gt=0.0)
    """Optimizer step size (at the start of training, with a schedule)."""
    learning_rate_schedule: Literal["constant", "linear"] = "constant"
    """``linear``: decays from ``learning_rate`` to ``learning_rate x
    learning_rate_final_fraction`` over the run's ``train.total_steps`` (SB3's
    ``LinearSchedule`` on its progress; without a step budget the rate stays constant)."""
    learning_rate_final_fraction: float = Field(0.0, ge=0.0, le=1.0)
    """The linear schedule's last learning rate, as a fraction of ``learning_rate``."""
    n_steps: int = Field(32, ge=1)
    gamma: float = Field(0.99, ge=0.0, le=1.0)
    gae_lambda: float = Field(1.0, ge=0.0, le=1.0)
    ent_coef: float = Field(0.001, ge=0.0)
    """Entropy bonus weight (at the start of training, if ``ent_coef_final`` is set)."""
    ent_coef_final: float | None = Field(None, ge=0.0)
    """If set, the entropy weight goes linearly from ``ent_coef`` to this over the run's
    ``train.total_steps`` (a sharper policy at the end; set by the coordinator before each
    update, as SB3 has no entropy schedule)."""
    vf_coef: float = Field(1.0, ge=0.0)
    max_grad_norm: float = Field(0.5, gt=0.0)
    normalize_advantage: bool = False
    use_rms_prop: bool = True
    """A2C only: RMSprop (SB3's default, as in the A3C paper) or Adam."""
    rms_prop_eps: float = Field(1e-5, gt=0.0)
    n_epochs: int = Field(10, ge=1)
    """PPO only."""
    batch_size: int = Field(64, ge=1)
    """PPO only."""
    clip_range: float = Field(0.2, gt=0.0)
    """PPO only."""
    policy_kwargs: PolicyKwargs = Field(default_factory=PolicyKwargs)

    def learning_rate_fn(self) -> float | Schedule:
        """SB3's ``learning_rate`` argument: a number, or a schedule of the progress left."""
        if self.learning_rate_schedule == "constant":
            return self.learning_rate
        end = self.learning_rate * self.learning_rate_final_fraction
        return LinearSchedule(self.learning_rate, end, end_fraction=1.0)

    def ent_coef_at(self, progress_remaining: float) -> float:
        """The entropy weight when ``progress_remaining`` (SB3's, 1 -> 0) of training is left."""
        if self.ent_coef_final is None:
            return self.ent_coef
        done = 1.0 - progress_remaining
        return self.ent_coef + (self.ent_coef_final - self.ent_coef) * done

    def sb3_kwargs(self) -> dict[str, Any]:
        """Constructor keyword arguments for the chosen SB3 algorithm (policy_kwargs aside)."""
        common = dict(
            learning_rate=self.learning_rate_fn(),
            n_steps=self.n_steps,
            gamma=self.gamma,
            gae_lambda=self.gae_lambda,
            ent_coef=self.ent_coef,
            vf_coef=self.vf_coef,
            max_grad_norm=self.max_grad_norm,
            normalize_advantage=self.normalize_advantage,
        )
        if self.algo == "A2C":
            common.update(use_rms_prop=self.use_rms_prop, rms_prop_eps=self.rms_prop_eps)
        else:
            common.update(
                n_epochs=self.n_epochs, batch_size=self.batch_size, clip_range=self.clip_range
            )
        return common


class BaselinesConfig(_Strict):
    """Parameters of the scripted policies (``agents.baselines``)."""

    wall_margin_m: float = Field(1.0, ge=0.0)
    """``wall_avoiding``: closer than this to a wall, the drone heads away from it (the
    original used about 1 m)."""
    sweep_wall_margin_m: float = Field(1.0, gt=0.0)
    """``sweep``: distance from the walls of the pass ends and of the outermost pass lines."""
    sweep_lateral_tolerance_m: float = Field(0.6, gt=0.0)
    """``sweep``: lateral drift from the pass line tolerated before a correcting move; each
    pass is planned ``range - 2 x tolerance`` wide so drift never opens a gap."""
    sweep_yaw_tolerance_deg: float = Field(20.0, gt=0.0, le=180.0)
    """``sweep``: camera drift from perpendicular tolerated before a correcting turn (at
    least 0.55 yaw steps, so a turn always lands inside the tolerance)."""
    sweep_corner_looks: bool = True
    """``sweep``: at each pass end turn the camera toward the end wall and back, to see the
    corner a perpendicular camera misses (a few hover steps per pass)."""
