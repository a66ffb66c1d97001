"""One batched forward and backward for a team of same-shaped A2C models.

Why: the drones' networks are small (two 200-100 MLPs), so a per-model call costs more in
Python, autograd and distribution objects than in arithmetic. ``BatchedTeam`` runs the N
models of the independent learners as one: every layer's N weight matrices are one
``(N, out, in)`` tensor; in the rollout a layer of all N models is one ``torch.baddbmm`` over
``(N, B, in)`` observations; in the update the N losses are one ``(N,)`` vector of one
autograd graph, summed for one ``backward()``. The graphs of the models share nothing, so
each model's gradient is the gradient of its own loss. (The update's layers run one model at
a time inside that graph, ``F.linear`` as ``nn.Linear`` does: at ``n_steps x B`` rows the
products dominate and one large ``baddbmm`` was no faster.)

What stays per model: its SB3 model object, its ``nn.Parameter`` objects, its rollout buffer,
its optimizer (state and step), its gradient clip, its logger and its saved zip. The trick
is that each model's parameters become *views* into the stacked tensors (``param.data =
stacked[k]``): optimizers update them in place, so the stacked tensors are always current
and the batched path copies no weights; gradients of the batched backward are handed to each
parameter as a view of the stacked gradient. A ``state_dict`` post-hook clones the views, so
a saved zip holds its own model only (a view would save the whole stacked storage) and loads
with stock ``stable_baselines3.A2C.load``.

Exactness: every operation is the one SB3 and ``agents.masked.MaskedA2C.train`` make, in the
same order, batched along a leading model axis. A ``baddbmm`` equals the per-model
``nn.Linear`` bit for bit where torch uses the same matrix kernel for both, which is not so
for a layer with one output (the value head: a matrix-vector product for ``nn.Linear``) or a
tiny one (a plain loop for ``baddbmm``); ``_bmm_matches`` probes each layer's shapes when the
team is built, and a layer that would differ is one ``F.linear`` per model. Actions are
sampled as ``torch.multinomial`` samples one draw (an exponential race: ``argmax(probs /
Exp(1))``), the exponentials of all models in one call from torch's global generator, which
consumes it exactly as N calls in model order do; the update's sample permutations are drawn
from numpy's global generator per model, in model order, by each model's own
``RolloutBuffer.get``. ``tests/test_batched.py`` checks actions, values, log-probabilities,
parameters and optimizer states after several updates for equality with the per-model path.

Scope: SB3's ``MlpPolicy`` for A2C with a ``Discrete`` action space, a flat ``Box``
observation, separate actor and critic layers and the same architecture for every model
(``why_not_batchable`` says why not otherwise). PPO and ``sharing: shared`` use the
per-model path.
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Any

import numpy as np
import torch as th
import torch.nn.functional as F  # noqa: N812 - torch's own spelling
from gymnasium import spaces
from stable_baselines3.common.distributions import CategoricalDistribution
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.torch_layers import FlattenExtractor

from dronesearch.agents.lockstep import MAX_PARAMETER
from dronesearch.agents.masked import (
    MaskedA2C,
    NonFiniteError,
    _check_finite,
    _explained_variance,
)

__all__ = ["BatchedTeam", "ModelNonFiniteError", "why_not_batchable"]


class ModelNonFiniteError(NonFiniteError):
    """A ``NonFiniteError`` of model ``index`` of the team (the caller names the model)."""

    def __init__(self, index: int, message: str) -> None:
        super().__init__(message)
        self.index = index


_ACTIVATIONS = {th.nn.ReLU: th.relu, th.nn.Tanh: th.tanh}
Layer = tuple[str, str, Any]
"""(weight name, bias name, activation or None) of one linear layer."""


def _mlp_layers(seq: th.nn.Module, prefix: str) -> list[Layer] | None:
    """The (Linear, activation) pairs of an SB3 ``MlpExtractor`` branch, or None."""
    mods = list(seq.children())
    if len(mods) % 2:
        return None
    layers: list[Layer] = []
    for j in range(0, len(mods), 2):
        lin, act = mods[j], mods[j + 1]
        if not isinstance(lin, th.nn.Linear) or lin.bias is None:
            return None
        fn = _ACTIVATIONS.get(type(act))
        if fn is None:
            return None
        layers.append((f"{prefix}.{j}.weight", f"{prefix}.{j}.bias", fn))
    return layers


def why_not_batchable(models: list[OnPolicyAlgorithm]) -> str | None:
    """Why these models cannot share one batched forward (None: they can)."""
    if not models:
        return "no models"
    first = models[0]
    for m in models:
        if not isinstance(m, MaskedA2C):
            return f"{type(m).__name__} is not the masked A2C"
        pol = m.policy
        if type(pol) is not ActorCriticPolicy:
            return f"policy {type(pol).__name__} is not SB3's MlpPolicy"
        if not isinstance(m.action_space, spaces.Discrete):
            return "the action space is not Discrete"
        if not isinstance(pol.action_dist, CategoricalDistribution):
            return "the action distribution is not categorical"
        obs = m.observation_space
        if not isinstance(obs, spaces.Box) or len(obs.shape) != 1:
            return "the observation space is not a flat Box"
        if not all(
            isinstance(fe, FlattenExtractor)
            for fe in (pol.features_extractor, pol.pi_features_extractor, pol.vf_features_extractor)
        ):
            return "a features extractor is not SB3's FlattenExtractor"
        ext = pol.mlp_extractor
        if _mlp_layers(ext.policy_net, "p") is None or _mlp_layers(ext.value_net, "v") is None:
            return "the actor or critic is not Linear layers with ReLU/Tanh"
        if any(p.dtype != th.float32 or p.device.type != "cpu" for p in pol.parameters()):
            return "parameters are not float32 on the CPU"
        shapes = [(n, p.shape) for n, p in pol.named_parameters()]
        if shapes != [(n, p.shape) for n, p in first.policy.named_parameters()]:
            return "the models' architectures differ"
        if str(pol.mlp_extractor) != str(first.policy.mlp_extractor):
            return "the models' activations differ"
        if m.rollout_buffer.buffer_size != first.rollout_buffer.buffer_size:
            return "the models' n_steps differ"
        if m.n_envs != first.n_envs:
            return "the models' numbers of envs differ"
    return None


def _bmm_matches(n: int, rows: int, weight: th.Tensor) -> bool:
    """Whether one ``baddbmm`` over ``n`` models equals ``n`` ``nn.Linear`` calls bit for bit.

    For inputs of ``rows`` rows and weights shaped as ``weight`` ``(n, out, in)``. It depends
    on the shapes only (which kernel torch picks): a layer with one output is a matrix-vector
    product for ``nn.Linear``, a tiny one a plain loop for ``baddbmm``; so random data of the
    shape tells (its own generator: the global ones do not move), with enough draws that a
    different summation order cannot pass by chance (a short dot product rounds the same in
    either order about half the time).
    """
    gen = th.Generator().manual_seed(0)
    for _ in range(32):
        x = th.randn(n, rows, weight.shape[2], generator=gen)
        w = th.randn(weight.shape, generator=gen)
        b = th.randn(weight.shape[:2], generator=gen)
        each = th.stack([F.linear(x[k], w[k], b[k]) for k in range(n)])
        if not th.equal(each, th.baddbmm(b.unsqueeze(1), x, w.transpose(1, 2))):
            return False
    return True


def _clone_views(
    module: th.nn.Module, state: dict[str, Any], prefix: str, local_metadata: Any
) -> None:
    """``state_dict`` post-hook: own copies of tensors that are views into a stacked one."""
    for key, value in state.items():
        if isinstance(value, th.Tensor) and value.untyped_storage().nbytes() > value.nbytes:
            state[key] = value.clone()


class BatchedTeam:
    """N A2C models run as one batched network; see the module docstring.

    Building it makes every model's parameters views into stacked ``(N, ...)`` tensors
    (values unchanged). ``act`` is the rollout's ``policy(obs)`` of all models, ``values``
    their ``predict_values``, ``train`` their ``MaskedA2C.train()``.
    """

    def __init__(self, models: list[OnPolicyAlgorithm]) -> None:
        why = why_not_batchable(models)
        if why is not None:
            raise ValueError(f"models cannot be batched: {why}")
        self.models = models
        self.n = len(models)
        per_model = [OrderedDict(m.policy.named_parameters()) for m in models]
        self.names = list(per_model[0])
        self.stacked: dict[str, th.Tensor] = {}
        with th.no_grad():
            for name in self.names:
                stacked = th.stack([params[name].detach() for params in per_model])
                for k, params in enumerate(per_model):
                    params[name].data = stacked[k]
                self.stacked[name] = stacked
        self._params = per_model
        for m in models:
            m.policy.register_state_dict_post_hook(_clone_views)
        ext = models[0].policy.mlp_extractor
        pi, vf = _mlp_layers(ext.policy_net, "mlp_extractor.policy_net"), None
        vf = _mlp_layers(ext.value_net, "mlp_extractor.value_net")
        assert pi is not None and vf is not None
        self.pi: list[Layer] = [*pi, ("action_net.weight", "action_net.bias", None)]
        self.vf: list[Layer] = [*vf, ("value_net.weight", "value_net.bias", None)]
        rows = models[0].n_envs  # the rollout's batch
        self.bmm = {
            wname: _bmm_matches(self.n, rows, self.stacked[wname])
            for wname, _, _ in (*self.pi, *self.vf)
        }

    # --------------------------------------------------------------------------- forward
    @staticmethod
    def stack_obs(obs: list[Any]) -> th.Tensor:
        """The models' observations (each (B, D)) as one float32 ``(N, B, D)`` tensor."""
        return th.from_numpy(np.stack(obs)).float()

    def _mlp(
        self, x: th.Tensor, layers: list[Layer], w: dict[str, th.Tensor], each: bool = False
    ) -> th.Tensor:
        """The layers of all models on ``x`` ``(N, B, in)``.

        A layer is one ``baddbmm`` where that equals ``nn.Linear`` bit for bit (``self.bmm``),
        else one ``F.linear`` per model. ``each``: every layer per model (the update's large
        batches: one model's activations stay in cache, which is faster than one large
        ``baddbmm``).
        """
        if each:
            return th.stack([self._chain(x[k], k, layers, w) for k in range(self.n)])
        for wname, bname, act in layers:
            if self.bmm[wname]:
                x = th.baddbmm(w[bname].unsqueeze(1), x, w[wname].transpose(1, 2))
            else:
                x = th.stack([F.linear(x[k], w[wname][k], w[bname][k]) for k in range(self.n)])
            if act is not None:
                x = act(x)
        return x

    @staticmethod
    def _chain(x: th.Tensor, k: int, layers: list[Layer], w: dict[str, th.Tensor]) -> th.Tensor:
        """Model ``k``'s layers on its ``(B, in)`` input, as its ``nn.Linear`` modules do."""
        for wname, bname, act in layers:
            x = F.linear(x, w[wname][k], w[bname][k])
            if act is not None:
                x = act(x)
        return x

    def _heads(
        self, x: th.Tensor, w: dict[str, th.Tensor], each: bool = False
    ) -> tuple[th.Tensor, th.Tensor]:
        """Normalised logits ``(N, B, A)`` (as ``Categorical`` keeps them), values ``(N, B)``."""
        logits = self._mlp(x, self.pi, w, each)
        logits = logits - logits.logsumexp(dim=-1, keepdim=True)
        return logits, self._mlp(x, self.vf, w, each).squeeze(-1)

    def act(self, obs: list[Any]) -> list[tuple[np.ndarray, th.Tensor, th.Tensor]]:
        """Each model's sampled actions, values and log-probabilities on its ``obs[k]``.

        What N calls of ``policy(obs[k])`` return, from the same draws of torch's global
        generator (``torch.multinomial`` of one sample: an exponential race).
        """
        with th.no_grad():
            logits, values = self._heads(self.stack_obs(obs), self.stacked)
            probs = th.softmax(logits, dim=-1)
            race = th.empty_like(probs).exponential_(1)
            actions = (probs / race).argmax(dim=-1)
            log_prob = logits.gather(-1, actions.unsqueeze(-1)).squeeze(-1)
        a = actions.numpy()
        return [(a[k], values[k], log_prob[k]) for k in range(self.n)]

    def values(self, obs: list[Any]) -> th.Tensor:
        """Every model's ``predict_values`` on its own observations ``obs[k]``, ``(N, B)``."""
        with th.no_grad():
            return self._mlp(self.stack_obs(obs), self.vf, self.stacked).squeeze(-1)

    # ---------------------------------------------------------------------------- update
    def train(self) -> None:
        """Every model's ``MaskedA2C.train()``: one batched forward, one backward.

        Each model keeps its own learning-rate update, minibatch permutation (its buffer's
        ``get``), loss, finite check, gradient clip, optimizer step and logged scalars. A
        model with every slot masked makes no update (its optimizer does not step).
        """
        models: list[MaskedA2C] = self.models  # type: ignore[assignment]
        batches = []
        for m in models:
            m.policy.set_training_mode(True)
            m._update_learning_rate(m.policy.optimizer)
            batches.append(next(m.rollout_buffer.get(batch_size=None)))
        obs = th.stack([d.observations for d in batches])
        actions = th.stack([d.actions.long().flatten() for d in batches])
        adv = th.stack([d.advantages for d in batches])
        returns = th.stack([d.returns for d in batches])
        mask = th.stack([d.masks for d in batches])
        n_valid = [float(row.sum()) for row in mask]
        total = mask.sum(dim=1).clamp(min=1.0)

        leaves = {k: v.detach().requires_grad_() for k, v in self.stacked.items()}
        logits, values = self._heads(obs, leaves, each=True)
        log_prob = logits.gather(-1, actions.unsqueeze(-1)).squeeze(-1)
        probs = th.softmax(logits, dim=-1)
        clamped = th.clamp(logits, min=th.finfo(logits.dtype).min)
        entropy = -(clamped * probs).sum(-1)
        normed = [m.normalize_advantage and nv > 1 for m, nv in zip(models, n_valid, strict=True)]
        if any(normed):
            mean = (adv * mask).sum(dim=1, keepdim=True) / total.unsqueeze(1)
            var = ((adv - mean) ** 2 * mask).sum(dim=1, keepdim=True) / (total.unsqueeze(1) - 1)
            adv_n = (adv - mean) / (var.sqrt() + 1e-8)
            adv = th.where(th.tensor(normed).unsqueeze(1), adv_n, adv)
        # agents.masked._mean, row by row: (x * m).sum() / total
        policy_loss = -((adv * log_prob * mask).sum(dim=1) / total)
        value_loss = ((returns - values) ** 2 * mask).sum(dim=1) / total
        entropy_loss = -((entropy * mask).sum(dim=1) / total)
        ent = th.tensor([m.ent_coef for m in models], dtype=th.float32)
        vf = th.tensor([m.vf_coef for m in models], dtype=th.float32)
        loss = policy_loss + ent * entropy_loss + vf * value_loss
        sums = [m.loss_reduction == "sum" for m in models]
        if any(sums):
            factor = th.tensor([nv if s else 1.0 for nv, s in zip(n_valid, sums, strict=True)])
            loss = loss * factor
        for k in range(self.n):  # before any model's step, as each model's train() checks
            try:
                _check_finite(
                    loss[k],
                    {"policy": policy_loss[k], "value": value_loss[k], "entropy": entropy_loss[k]},
                )
            except NonFiniteError as exc:
                raise ModelNonFiniteError(k, str(exc)) from exc
        loss.sum().backward()
        for k, m in enumerate(models):
            if n_valid[k] > 0:  # a rollout with every slot masked makes no update at all
                m.policy.optimizer.zero_grad()
                for name, param in self._params[k].items():
                    grad = leaves[name].grad
                    assert grad is not None
                    param.grad = grad[k]
                m._clip_gradients()
                m.policy.optimizer.step()
        for k, m in enumerate(models):
            m._n_updates += 1
            m.logger.record("train/n_updates", m._n_updates, exclude="tensorboard")
            m.logger.record("train/explained_variance", _explained_variance(m))
            m.logger.record("train/entropy_loss", entropy_loss[k].item())
            m.logger.record("train/policy_loss", policy_loss[k].item())
            m.logger.record("train/value_loss", value_loss[k].item())
            m.logger.record("train/masked_fraction", 1.0 - n_valid[k] / max(mask[k].numel(), 1))

    # ----------------------------------------------------------------------------- check
    def check_usable(self, obs: list[Any]) -> None:
        """``lockstep.check_policy_is_finite`` of every model at once.

        Raises ``ModelNonFiniteError`` for the first model whose parameters, or action
        probabilities on its observations ``obs``, are non-finite or diverged.
        """
        with th.no_grad():
            bad: dict[int, str] = {}
            for name in reversed(self.names):  # the first parameter's reason wins
                flat = self.stacked[name].reshape(self.n, -1)
                top = flat.abs().amax(dim=1)
                for k in th.nonzero(~(th.isfinite(flat).all(dim=1) & (top <= MAX_PARAMETER))):
                    i = int(k)
                    bad[i] = (
                        f"parameter {name} is non-finite or diverged (max |w| {float(top[i]):.3g})"
                    )
            probs = th.softmax(self._heads(self.stack_obs(obs), self.stacked)[0], dim=-1)
            for k in th.nonzero(~th.isfinite(probs).reshape(self.n, -1).all(dim=1)):
                bad.setdefault(int(k), "action probabilities are not finite after the update")
        if bad:
            k = min(bad)
            raise ModelNonFiniteError(k, bad[k])
