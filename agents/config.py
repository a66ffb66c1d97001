"""Typed configuration of the learners: one SB3 on-policy model per drone.

Keys are SB3's own argument names (``learning_rate``, ``n_steps``, ``ent_coef`` ...), so a
YAML file maps to the ``A2C``/``PPO`` constructor with no translation table. Only the keys
set in the YAML (or given a default here) are passed on.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, TypeAdapter, ValidationError, model_validator
from stable_baselines3.common.type_aliases import Schedule
from stable_baselines3.common.utils import LinearSchedule

from dronesearch.envs.strict import StrictModel

OptimizerName = Literal["rmsprop", "adam", "sgd"]
"""A2C's optimizer choices (``LearnerConfig.optimizer``)."""
LossReduction = Literal["mean", "sum"]
"""How A2C's update reduces its per-sample loss terms (``LearnerConfig.loss_reduction``)."""

_BOOL = TypeAdapter(bool)


LayerWidth = Annotated[int, Field(ge=1, le=4096)]
"""Units in one hidden layer."""


class NetArch(StrictModel):
    """Separate actor (``pi``) and critic (``vf``) hidden layers."""

    pi: list[LayerWidth] = Field(default_factory=lambda: [200, 100], max_length=16)
    """Widths of the actor's (policy's) hidden layers, from the input on."""
    vf: list[LayerWidth] = Field(default_factory=lambda: [200, 100], max_length=16)
    """Widths of the critic's (value function's) hidden layers, from the input on."""


class PolicyKwargs(StrictModel):
    """The subset of SB3 ``policy_kwargs`` the config exposes."""

    net_arch: NetArch = Field(default_factory=NetArch)
    activation_fn: Literal["relu", "tanh"] = "relu"
    """Hidden activation; the paper uses ReLU (SB3's default is Tanh)."""
    ortho_init: bool = True
    """SB3's orthogonal initialisation (gain sqrt(2) in the hidden layers, 0.01 for the policy
    head, 1 for the value head); false keeps torch's default initialisation. The paper does
    not say (SB3's default: true)."""


class WarmedUp:
    """A learning rate ramped in: ``rate(p) x min(1, (1 - p) / fraction)``.

    At SB3's progress remaining ``p`` (1 -> 0). A class, as SB3's ``LinearSchedule`` is, so
    that a model zip pickles and loads it plainly.
    """

    def __init__(self, rate: float | Schedule, fraction: float) -> None:
        self.rate, self.fraction = rate, fraction

    def __call__(self, progress_remaining: float) -> float:
        """The rate at ``progress_remaining``."""
        rate = self.rate(progress_remaining) if callable(self.rate) else self.rate
        return float(rate) * min(1.0, (1.0 - progress_remaining) / self.fraction)

    def __repr__(self) -> str:
        return f"WarmedUp(rate={self.rate!r}, fraction={self.fraction})"


class LearnerConfig(StrictModel):
    """How each drone learns. Defaults are the paper's Table I."""

    algo: Literal["A2C", "PPO"] = "A2C"
    """SB3 on-policy algorithm; A2C is the paper's (DA2C)."""
    sharing: Literal["independent", "shared"] = "independent"
    """``independent``: one model per drone (the paper). ``shared``: one model for all drones
    (parameter sharing, a comparison)."""
    reward_scale: float = Field(1.0, gt=0.0)
    """Multiplies each drone's *training* reward; reported team returns stay in paper units.
    The paper trains on raw rewards (1.0); ``fast.yaml`` uses 0.01."""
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
    learning_rate_warmup_fraction: float = Field(0.0, ge=0.0, lt=1.0)
    """Ramp the learning rate in: over this share of ``train.total_steps`` it rises linearly
    from 0 to the schedule's value, which it then follows (0: no warm-up; needs a step
    budget). Smaller first updates, while the critic still knows nothing."""
    n_steps: int = Field(32, ge=1, le=8192)
    """Rollout length: steps of each world between two updates of a model (SB3's)."""
    gamma: float = Field(0.99, ge=0.0, le=1.0)
    """Discount factor of the returns."""
    gae_lambda: float = Field(1.0, ge=0.0, le=1.0)
    """GAE's lambda; 1.0: the advantage is the bootstrapped n-step return minus the value."""
    ent_coef: float = Field(0.001, ge=0.0)
    """Entropy bonus weight (at the start of training, if ``ent_coef_final`` is set)."""
    ent_coef_final: float | None = Field(None, ge=-1.0)
    """If set, the entropy weight goes linearly from ``ent_coef`` to this over the run's
    ``train.total_steps`` (or its first ``ent_coef_end_fraction``): a sharper policy at the
    end; set by the coordinator before each update, as SB3 has no entropy schedule. Below 0
    the bonus turns into a penalty late in the run, pushing each policy toward its greedy
    action (what greedy evaluation plays)."""
    ent_coef_end_fraction: float = Field(1.0, gt=0.0, le=1.0)
    """The share of ``train.total_steps`` after which the entropy weight has reached
    ``ent_coef_final`` and stays there (1.0: at the end of the run)."""
    vf_coef: float = Field(1.0, ge=0.0)
    """Weight of the value loss in each update's loss."""
    max_grad_norm: float | None = Field(0.5, gt=0.0)
    """Clip the gradient of each update to this global L2 norm (SB3's default, 0.5). ``null``:
    no clipping, as the paper names none (SB3 is given ``inf``: its clip is then a no-op,
    and the masked update skips it). The paper: not stated."""
    normalize_advantage: bool = False
    """Normalise each rollout's advantages to zero mean and unit std (SB3's A2C: off)."""
    use_rms_prop: bool = True
    """A2C only, the older key of ``optimizer``: true is RMSprop (SB3's default, as in the A3C
    paper), false Adam. Used when ``optimizer`` is unset; if both are set they must agree."""
    optimizer: OptimizerName | None = None
    """A2C only: ``rmsprop`` (SB3's, alpha 0.99, eps ``rms_prop_eps``), ``adam`` (eps
    ``adam_eps``) or ``sgd`` (plain gradient steps of ``learning_rate``, no momentum: no
    per-parameter step sizes at all). ``null``: from ``use_rms_prop`` (today's behaviour).
    The paper does not name its optimizer."""
    rms_prop_eps: float = Field(1e-5, gt=0.0)
    """RMSprop's eps (SB3's default)."""
    adam_eps: float = Field(1e-5, gt=0.0)
    """``optimizer: adam`` only: Adam's eps. 1e-5 is SB3's default for its actor-critic
    policies, which ``use_rms_prop: false`` has always used (torch's own default is 1e-8);
    the paper names no optimizer."""
    loss_reduction: LossReduction = "mean"
    """A2C only: ``mean`` (SB3): each loss term is averaged over the rollout's unmasked
    samples. ``sum``: summed over them instead, the paper's Algorithm 2, which accumulates the
    gradients of its m samples (m = ``n_steps`` with one world) and whose value gradient is
    2 (G - V) grad V per sample. SB3's value loss is the mean of (G - V)^2, whose gradient is
    2 (G - V) grad V / n, so the factor 2 is in both and ``sum`` multiplies the policy, value
    and entropy terms alike by n, the number of unmasked samples (``n_steps x n_worlds``
    without crashes): n times the gradient, before clipping. Logged losses stay means."""
    batched_team: bool = True
    """A2C with independent learners: run the drones' models as one batched network (one
    forward for all drones in the rollout, one forward and one backward in the update;
    ``agents.batched``). Each drone keeps its own parameters, optimizer, gradient clip and
    saved zip, and the results equal the per-model path's (``tests/test_batched.py``); false
    calls each model in turn (for debugging and comparison). PPO and ``sharing: shared``
    always use the per-model path."""
    n_epochs: int = Field(10, ge=1, le=1000)
    """PPO only."""
    batch_size: int = Field(64, ge=1, le=1_000_000)
    """PPO only."""
    clip_range: float = Field(0.2, gt=0.0)
    """PPO only."""
    policy_kwargs: PolicyKwargs = Field(default_factory=PolicyKwargs)

    @model_validator(mode="before")
    @classmethod
    def _optimizer_keys_agree(cls, data: Any) -> Any:
        """``optimizer`` and the older ``use_rms_prop``: one fills the other, both must agree.

        Given ``optimizer`` alone, ``use_rms_prop`` follows it (so the resolved config says
        the same thing twice and loads again); given both, they must agree.
        """
        if not isinstance(data, dict) or data.get("optimizer") is None:
            return data
        rmsprop = data["optimizer"] == "rmsprop"
        if "use_rms_prop" not in data:
            return {**data, "use_rms_prop": rmsprop}
        try:
            flag = _BOOL.validate_python(data["use_rms_prop"])
        except ValidationError:
            return data  # the field's own error names it
        if flag != rmsprop:
            raise ValueError(
                f"optimizer = {data['optimizer']!r} and use_rms_prop = {str(flag).lower()} "
                "disagree (use_rms_prop: true means RMSprop, false Adam); set only optimizer "
                "(use_rms_prop is its older form)"
            )
        return data

    @model_validator(mode="after")
    def _a2c_only_options(self) -> LearnerConfig:
        if self.algo != "A2C":
            if self.optimizer is not None:
                raise ValueError(
                    f"optimizer is an A2C option; {self.algo} uses SB3's Adam (leave it unset)"
                )
            if self.loss_reduction != "mean":
                raise ValueError(f"loss_reduction: {self.loss_reduction} is an A2C option")
        return self

    @model_validator(mode="after")
    def _end_fraction_needs_a_schedule(self) -> LearnerConfig:
        if self.ent_coef_end_fraction != 1.0 and self.ent_coef_final is None:
            raise ValueError(
                f"ent_coef_end_fraction = {self.ent_coef_end_fraction} ends an entropy schedule, "
                "but ent_coef_final is unset (a constant weight): set ent_coef_final too"
            )
        return self

    @property
    def optimizer_name(self) -> OptimizerName:
        """A2C's optimizer: ``optimizer``, or ``rmsprop``/``adam`` from ``use_rms_prop``."""
        if self.optimizer is not None:
            return self.optimizer
        return "rmsprop" if self.use_rms_prop else "adam"

    def sb3_max_grad_norm(self) -> float:
        """SB3's ``max_grad_norm``: ``inf`` (no clipping) for ``null``."""
        return float("inf") if self.max_grad_norm is None else self.max_grad_norm

    def learning_rate_fn(self) -> float | Schedule:
        """SB3's ``learning_rate`` argument: a number, or a schedule of the progress left."""
        rate: float | Schedule = self.learning_rate
        if self.learning_rate_schedule == "linear":
            end = self.learning_rate * self.learning_rate_final_fraction
            rate = LinearSchedule(self.learning_rate, end, end_fraction=1.0)
        if self.learning_rate_warmup_fraction > 0:
            return WarmedUp(rate, self.learning_rate_warmup_fraction)
        return rate

    def ent_coef_at(self, progress_remaining: float) -> float:
        """The entropy weight when ``progress_remaining`` (SB3's, 1 -> 0) of training is left."""
        if self.ent_coef_final is None:
            return self.ent_coef
        done = min(1.0, (1.0 - progress_remaining) / self.ent_coef_end_fraction)
        return self.ent_coef + (self.ent_coef_final - self.ent_coef) * done

    def sb3_kwargs(self) -> dict[str, Any]:
        """Constructor keyword arguments for the chosen SB3 algorithm (policy_kwargs aside).

        ``loss_reduction`` is not among them: it is an argument of ``agents.masked.MaskedA2C``
        only (``agents.factory.make_model`` passes it).
        """
        common = dict(
            learning_rate=self.learning_rate_fn(),
            n_steps=self.n_steps,
            gamma=self.gamma,
            gae_lambda=self.gae_lambda,
            ent_coef=self.ent_coef,
            vf_coef=self.vf_coef,
            max_grad_norm=self.sb3_max_grad_norm(),
            normalize_advantage=self.normalize_advantage,
        )
        if self.algo == "A2C":
            # Adam and SGD reach SB3 through policy_kwargs (agents.factory.policy_kwargs).
            rmsprop = self.optimizer_name == "rmsprop"
            common.update(use_rms_prop=rmsprop, rms_prop_eps=self.rms_prop_eps)
        else:
            common.update(
                n_epochs=self.n_epochs, batch_size=self.batch_size, clip_range=self.clip_range
            )
        return common


class BaselinesConfig(StrictModel):
    """Parameters of the scripted policies (``agents.baselines``)."""

    wall_margin_m: float = Field(1.0, ge=0.0)
    """``wall_avoiding``: closer than this to a wall, the drone heads away from it (the
    original used about 1 m)."""
    safe_wall_sigmas: float = Field(6.0, gt=0.0)
    """``wall_avoiding_safe``: its margin is ``dt x (speed + this x speed noise std)``, the
    longest step a drone takes unless its speed noise exceeds this many standard deviations
    (1.6 m in the paper's world; ``agents.baselines.safe_wall_margin_m``)."""
    sweep_wall_margin_m: float = Field(1.0, gt=0.0)
    """``lawnmower``: distance from the walls of the pass ends and of the outermost pass lines."""
    sweep_lateral_tolerance_m: float = Field(0.6, gt=0.0)
    """``lawnmower``: lateral drift from the pass line tolerated before a correcting move; each
    pass is planned ``range - 2 x tolerance`` wide so drift never opens a gap."""
    sweep_yaw_tolerance_deg: float = Field(20.0, gt=0.0, le=180.0)
    """``lawnmower``: camera drift from perpendicular tolerated before a correcting turn (at
    least 0.55 yaw steps, so a turn always lands inside the tolerance)."""
    sweep_corner_looks: bool = True
    """``lawnmower``: at each pass end turn the camera toward the end wall and back, to see the
    corner a perpendicular camera misses (a few hover steps per pass)."""
