"""The native TorchRL env (``envs.torchrl_env``): specs, the PettingZoo env's numbers, partial
resets, seeding and lost drones. Marked ``interop``; skipped when TorchRL is not installed
(except the checks that it is optional)."""

from __future__ import annotations

import importlib
import importlib.util
import subprocess
import sys

import numpy as np
import pytest

from dronesearch.envs import drone_search_v0

pytestmark = pytest.mark.interop
needs_torchrl = pytest.mark.skipif(
    importlib.util.find_spec("torchrl") is None, reason="torchrl is not installed"
)

SMALL = {"max_steps": 60, "area_width_m": 20.0, "area_height_m": 15.0}
MODULE = "dronesearch.envs.torchrl_env"


def make(num_worlds: int = 1, **kw):
    from dronesearch.envs.torchrl_env import DroneSearchTorchRLEnv

    return DroneSearchTorchRLEnv(num_worlds, **{**SMALL, **kw})


def step(env, td, actions):
    """One env step with the (B, N) actions; returns (the step's td, the next root td)."""
    import torch

    td.set(("drones", "action"), torch.as_tensor(np.asarray(actions), dtype=torch.int64))
    return env.step_and_maybe_reset(td)


def test_without_torchrl_the_import_error_names_the_extra(monkeypatch):
    for name in ("torchrl", "tensordict"):  # "import torchrl" (and tensordict) now fail
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.delitem(sys.modules, MODULE, raising=False)
    with pytest.raises(ImportError, match=r'pip install -e "\.\[interop\]"'):
        importlib.import_module(MODULE)


def test_the_envs_package_does_not_import_torchrl():
    code = (
        f"import sys, dronesearch.envs; print({MODULE!r} in sys.modules, 'torchrl' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


@needs_torchrl
def test_check_env_specs_and_the_multi_agent_layout():
    from torchrl.envs.utils import check_env_specs

    env = make(3, seed=0)
    check_env_specs(env)
    assert env.batch_size == (3,)
    td = env.rollout(120, break_when_any_done=False)  # crosses episode ends (max_steps 60)
    assert td["next", "drones", "observation"].shape == (3, 120, 3, 12)
    assert td["next", "drones", "reward"].shape == (3, 120, 3, 1)
    assert td["next", "state"].shape == (3, 120, 28)
    assert env.observation_spec["state"].is_in(td["next", "state"][:, 0])
    assert int(td["next", "done"].sum()) >= 3
    assert not td["next", "drones", "mask"].all()  # drones crashed in the small area


@needs_torchrl
def test_observations_rewards_state_and_flags_match_the_pettingzoo_env():
    """One world, the same seed and actions: the numbers of ``parallel_env``."""
    seed = 4
    env = make(1, seed=seed)
    absorbing = drone_search_v0.parallel_env(black_death=True, **SMALL)  # every drone, always
    plain = drone_search_v0.parallel_env(**SMALL)  # the agents in play, their flags
    obs_a, _ = absorbing.reset(seed=seed)
    plain.reset(seed=seed)
    td = env.reset()
    drones = absorbing.possible_agents
    np.testing.assert_array_equal(
        td["drones", "observation"][0].numpy(), [obs_a[a] for a in drones]
    )
    np.testing.assert_array_equal(td["state"][0].numpy(), absorbing.state())
    rng = np.random.default_rng(0)
    crashed_mid_episode = False
    while absorbing.agents:
        acts = rng.integers(0, 6, 3)
        in_play = list(plain.agents)
        obs_a, rew_a, *_ = absorbing.step(dict(zip(drones, acts.tolist(), strict=True)))
        _, _, term_p, trunc_p, _ = plain.step({a: acts[int(a[-1])] for a in in_play})
        out, td = step(env, td, acts[None])
        nxt = out["next"]
        np.testing.assert_array_equal(
            nxt["drones", "observation"][0].numpy(), [obs_a[a] for a in drones]
        )
        np.testing.assert_array_equal(
            nxt["drones", "reward"][0, :, 0].numpy(), np.float32([rew_a[a] for a in drones])
        )
        np.testing.assert_array_equal(nxt["state"][0].numpy(), absorbing.state())
        for a in in_play:
            i = int(a[-1])
            assert bool(nxt["drones", "terminated"][0, i]) == term_p[a]
            assert bool(nxt["drones", "truncated"][0, i]) == trunc_p[a]
        assert bool(nxt["done"][0]) == (not absorbing.agents)
        crashed_mid_episode |= bool(absorbing.agents) and not nxt["drones", "mask"].all()
    assert crashed_mid_episode  # the seed exercises a lost drone


@needs_torchrl
def test_partial_reset_restarts_only_the_masked_worlds():
    import torch

    env = make(4, seed=1)
    td = env.reset()
    for _ in range(5):
        _, td = step(env, td, np.full((4, 3), 4))  # turn the camera: nobody ends
    assert not td["done"].any()
    before = td.clone()
    t_before = env.world.t.copy()
    td.set("_reset", torch.tensor([[True], [False], [True], [False]]))
    after = env.reset(td)
    np.testing.assert_array_equal(env.world.t, [0, t_before[1], 0, t_before[3]])
    for key in (("drones", "observation"), "state"):
        np.testing.assert_array_equal(after[key][[1, 3]].numpy(), before[key][[1, 3]].numpy())
        assert not torch.equal(after[key][[0, 2]], before[key][[0, 2]])
    np.testing.assert_array_equal(after["state"].numpy(), env.world.state())


@needs_torchrl
def test_the_fast_maybe_reset_equals_torchrl_own():
    """``maybe_reset`` is ``EnvBase.maybe_reset`` without its generic merge: same rollout."""
    import torch
    from torchrl.envs import EnvBase

    from dronesearch.envs.torchrl_env import DroneSearchTorchRLEnv

    class Generic(DroneSearchTorchRLEnv):
        maybe_reset = EnvBase.maybe_reset

    rollouts = []
    for cls in (DroneSearchTorchRLEnv, Generic):
        torch.manual_seed(0)  # the random policy's actions
        env = cls(4, seed=2, **SMALL)
        rollouts.append(env.rollout(150, break_when_any_done=False))
    fast, generic = rollouts
    assert int(fast["next", "done"].sum()) >= 4  # worlds were reset during the rollout
    assert set(fast.keys(True, True)) == set(generic.keys(True, True))
    for key in fast.keys(True, True):
        assert torch.equal(fast[key], generic[key]), key


@needs_torchrl
def test_seeding_is_reproducible():
    import torch

    def rollout(env):
        torch.manual_seed(0)
        return env.rollout(80, break_when_any_done=False)

    a, b = rollout(make(2, seed=7)), rollout(make(2, seed=7))
    assert torch.equal(a["next", "drones", "observation"], b["next", "drones", "observation"])
    assert torch.equal(a["next", "drones", "reward"], b["next", "drones", "reward"])
    c = make(2, seed=8)
    assert not torch.equal(
        rollout(c)["next", "drones", "observation"], a["next", "drones", "observation"]
    )
    c.set_seed(7)  # reseeds and starts seed 7's episodes, which the next reset returns
    again = rollout(c)
    assert torch.equal(again["next", "drones", "observation"], a["next", "drones", "observation"])
    assert torch.equal(again["next", "state"], a["next", "state"])


@needs_torchrl
@pytest.mark.parametrize("how", ["crash", "failure"])
def test_a_lost_drone_is_masked_terminated_and_ignored(how):
    """Drone 0 flies west into the wall (or fails at step 3); the world goes on without it."""
    kw = {"failures": {"scheduled": [{"drone": 0, "step": 3}]}} if how == "failure" else {}
    west, turn = 3, 4
    envs = [make(1, seed=0, **kw) for _ in range(2)]
    tds = [e.reset() for e in envs]
    lost_at = None
    for t in range(12):
        outs = []
        for k, (e, td) in enumerate(zip(envs, tds, strict=True)):
            first = west if how == "crash" else turn
            a0 = first if lost_at is None else (k + 1)  # after the loss the two envs differ
            out, tds[k] = step(e, td, [[a0, turn, turn]])
            outs.append(out["next"])
        nxt = outs[0]
        assert not nxt["done"].any()  # the teammates fly on
        for key in (("drones", "observation"), ("drones", "reward"), "state"):
            assert np.array_equal(outs[0][key].numpy(), outs[1][key].numpy())  # 0's action ignored
        if lost_at is None and not nxt["drones", "mask"][0, 0]:
            lost_at = t
            penalty = -500.1 if how == "crash" else -0.1  # its step cost, and the crash
            assert float(nxt["drones", "reward"][0, 0]) == pytest.approx(penalty)
        if lost_at is not None:
            assert not nxt["drones", "mask"][0, 0] and nxt["drones", "mask"][0, 1:].all()
            assert bool(nxt["drones", "terminated"][0, 0]) and bool(nxt["drones", "done"][0, 0])
            assert not nxt["drones", "done"][0, 1:].any()
            assert not nxt["drones", "observation"][0, 0].any()  # zeros, as black_death
            if t > lost_at:
                assert float(nxt["drones", "reward"][0, 0]) == 0.0
    assert lost_at is not None and lost_at < 10


@needs_torchrl
def test_torchrl_pettingzoo_wrapper_over_the_aec_form_is_refused_naming_the_parallel_form():
    """TorchRL's AEC path sends an action on a crashed drone's turn, where PettingZoo takes
    only None: the AEC form says so and names the parallel form (which works: test_interop)."""
    import warnings

    from torchrl.envs.libs.pettingzoo import PettingZooWrapper

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="PettingZoo in TorchRL is tested")
        wrapped = PettingZooWrapper(drone_search_v0.env(**SMALL), use_mask=True, seed=0)
    with pytest.raises(
        ValueError, match=r"step\(None\).*PettingZooWrapper\(drone_search_v0\.parallel_env"
    ):
        wrapped.rollout(600, break_when_any_done=False)
