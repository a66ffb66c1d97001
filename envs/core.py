"""The batched simulator core: B independent search worlds stepped at once with numpy.

One step is a handful of array operations over (worlds, drones[, targets]) with no Python
loop over worlds, drones or targets. Random numbers come from seeded
``numpy.random.Generator`` streams with fixed-size draws per step, so two runs with one seed
are identical and two policies played on one seed meet the same target layouts and the same
noise (the evaluation pairs policies this way).

Rules (paper sections III-IV; see ``docs/SIMULATOR.md`` for every choice the paper leaves
open):

* Actions 0-3 move north, east, south, west at ``speed_mps`` for one step with Gaussian noise
  on direction and speed; 4 and 5 turn the camera by +/- ``yaw_step_deg`` while the drone
  hovers (speed 0), as in the authors' simulator. The camera yaw gets noise every step.
* A target inside the camera sector of an operative drone is detected with probability
  ``1 - p_miss`` per step and counts once. Its position is then estimated from the drone's
  GPS position and a noisy range and bearing.
* Beyond the paper, off by default: with ``geofence_m`` a move toward a wall nearer than that
  is refused and the drone hovers instead (a flight controller's geofence).
* A drone that leaves the area pays ``crash_penalty`` on that step and is inoperative for the
  rest of the episode: no moves, no camera, no step cost.
* Episodes terminate when all targets are found or every drone is inoperative, and are
  truncated at ``max_steps``.
* Beyond the paper, off by default: targets drawn from ``targets_prior`` (``envs.prior``: hot
  spots or a file of cell masses) instead of uniformly over the area.
* Beyond the paper, off by default: moving targets, wind and drone failures
  (``envs.dynamics``; the core builds them only for an option that is on).
* Beyond the paper, off by default: ``episode_draws`` draws those options and the prior
  afresh for every world at every reset (``envs.draws``; ``draws`` holds each world's).

Speed notes: the kinematic state is float32 (SIMD trigonometry is ~10x faster than float64,
and float32 resolves 4 micrometres at 60 m); rewards and returns stay float64. The cos and
sin of heading and yaw are computed once per step (``heading_cs``, ``yaw_cs``) and reused by
the position update, the camera, the coverage sweep and the observations. Per-target work
runs drone-major (N, B, T) so that reductions over drones run over the leading axis. Small
arrays (B = 1) are dominated by numpy's per-call overhead, hence the early exits when no
drone crashed or saw anything, and ``count``/``any_true`` instead of ``sum``/``any``.
"""

from __future__ import annotations

import numpy as np

from dronesearch.envs.actions import ACTION_NAMES, N_ACTIONS, check_actions
from dronesearch.envs.camera import CoverageStencil, Sector
from dronesearch.envs.config import WorldConfig
from dronesearch.envs.draws import EpisodeDraws
from dronesearch.envs.dynamics import WorldDynamics
from dronesearch.envs.observation import ObservationBuilder, needs_coverage, observation_bounds
from dronesearch.envs.prior import TargetSampler, sample_cells
from dronesearch.envs.results import EPISODE_KEYS, StepResult, episode_stats
from dronesearch.envs.state import StateBuilder, state_bounds

__all__ = [
    "ACTION_NAMES",
    "EPISODE_KEYS",
    "FLOAT",
    "MOVE_DIRECTIONS",
    "N_ACTIONS",
    "BatchedSearchWorld",
    "StepResult",
    "state_bounds",
]

# Direction of motion of the four move actions, radians from east, counterclockwise.
MOVE_DIRECTIONS = np.array([np.pi / 2, 0.0, -np.pi / 2, np.pi])
FLOAT = np.float32
"""dtype of the kinematic state, the targets and the estimates."""
_SNAP, _ZERO = FLOAT(1e-7), FLOAT(0)  # numpy scalars: cheaper than Python ones in ufuncs


def count(mask: np.ndarray) -> np.ndarray:
    """Number of True entries along the last axis, as float64.

    A product with a vector of ones: numpy's ``sum``/``any`` over a 2-3 long last axis of a
    large array are about 5x slower.
    """
    return mask @ np.ones(mask.shape[-1])


def any_true(mask: np.ndarray) -> bool:
    """``mask.any()``, but about 3x faster on small arrays (``count_nonzero`` is lean)."""
    return bool(np.count_nonzero(mask))


class BatchedSearchWorld:
    """B independent copies of the search world, stepped together.

    :param cfg: the world configuration.
    :param n_worlds: number of independent worlds B.
    :param seed: seed of the random streams; ``None`` draws fresh entropy.
    :param autoreset: reset a world as soon as its episode ends (SB3 and Gymnasium vector
        convention; the end-of-episode observation stays in ``StepResult.final_obs``). When
        False, an ended world stays frozen until ``reset`` and ignores actions.
    :param track_coverage: keep each drone's swept-cell memory even when the ``coverage``
        feature is off (for the evaluation's area-covered metric).

    The config is read once, here: change it by building a new world.
    """

    REBUILT_FROM_CONFIG = ("cfg", "_stencil", "_camera", "_observe", "_state", "_targets_prior")
    """Attributes that are functions of the config alone (the camera test, the stencil, the
    observation and state builders): a checkpoint (``LockstepWorld.state_dict``) leaves them
    out and a resumed world keeps its own, so that a run saved by older code resumes with
    today's (a rename inside them would otherwise break the resume)."""

    def __init__(
        self,
        cfg: WorldConfig,
        n_worlds: int = 1,
        seed: int | None = None,
        autoreset: bool = True,
        track_coverage: bool = False,
    ) -> None:
        if n_worlds < 1:
            raise ValueError(f"n_worlds must be >= 1, got {n_worlds}")
        self.cfg = cfg
        self.n_worlds = n_worlds
        self.n_drones = cfg.n_drones
        self.n_targets = cfg.n_targets
        self.autoreset = autoreset
        self.obs_low, self.obs_high = observation_bounds(cfg)
        self.obs_dim = int(self.obs_low.shape[0])
        self.track_coverage = track_coverage or needs_coverage(cfg)
        self._stencil = CoverageStencil(cfg) if self.track_coverage else None
        # Per-action table: the commanded direction of motion (rad), speed (m/s) and camera
        # turn (rad) of each action, before noise; indexed [quantity, action].
        yaw_step = np.deg2rad(cfg.yaw_step_deg)
        self._is_move = np.arange(N_ACTIONS) < 4
        self._commands = np.zeros((3, N_ACTIONS), dtype=FLOAT)
        self._commands[0, :4] = MOVE_DIRECTIONS
        self._commands[1, :4] = cfg.speed_mps
        self._commands[2, 4:] = [yaw_step, -yaw_step]
        noise = cfg.noise
        stds = [noise.direction_std_rad, noise.speed_std_mps, noise.yaw_std_rad]
        self._noise_std = np.array(stds, dtype=FLOAT)[:, None, None]
        self._dt = FLOAT(cfg.dt_s)
        self._p_miss = FLOAT(cfg.camera.p_miss)
        # np.where is twice as fast with array branches as with scalar ones on small arrays.
        self._zeros = np.zeros((n_worlds, cfg.n_drones), dtype=FLOAT)
        self._zeros64 = np.zeros((n_worlds, cfg.n_drones))
        self._step_costs = np.full((n_worlds, cfg.n_drones), -cfg.reward.step_cost)
        self._area = np.array([cfg.area_width_m, cfg.area_height_m], dtype=FLOAT)
        self._geofence = None if cfg.geofence_m is None else FLOAT(cfg.geofence_m)
        self._camera = Sector(cfg)
        self._ones_n = np.ones(cfg.n_drones)
        self._observe = ObservationBuilder(cfg)
        self._state = StateBuilder(cfg)
        self._targets_prior = (
            None
            if cfg.targets_prior is None
            else TargetSampler(cfg.prior_masses(), cfg.area_width_m, cfg.area_height_m)
        )
        spec = cfg.episode_draws
        self.draws = None
        """Each world's drawn options (``world.episode_draws``, ``envs.draws``), or None."""
        if spec is not None and spec.any:
            area = (cfg.area_width_m, cfg.area_height_m)
            self.draws = EpisodeDraws(spec, n_worlds, area, cfg.grid_shape)
        self.dynamics = WorldDynamics(cfg, n_worlds) if cfg.dynamic else None
        """Moving targets, wind, failures (``envs.dynamics``); None in the paper's world."""
        self._wind = None if self.dynamics is None else self.dynamics.wind
        self._seed(seed)
        self._allocate()
        self.reset(seed=seed)

    # ----------------------------------------------------------------------------- set-up
    def _seed(self, seed: int | None) -> None:
        # Three streams: dynamics draws have a fixed size per step (noise, misdetection),
        # layouts only happen at resets, localisation noise only at detections. Keeping them
        # apart means one policy's detections never shift another policy's noise.
        # A fourth child seeds the options of envs.dynamics, a fifth the per-episode draws
        # (envs.draws); a SeedSequence's first children do not depend on how many are spawned.
        seq = np.random.SeedSequence(seed)
        dyn, layout, estimate, events, draws = seq.spawn(5)
        self.rng = np.random.Generator(np.random.PCG64(dyn))
        self.layout_rng = np.random.Generator(np.random.PCG64(layout))
        self.estimate_rng = np.random.Generator(np.random.PCG64(estimate))
        if self.dynamics is not None:
            self.dynamics.seed(events)
        if self.draws is not None:
            self.draws.seed(draws)

    def _allocate(self) -> None:
        b, n, k = self.n_worlds, self.n_drones, self.n_targets
        self.pos = np.zeros((b, n, 2), dtype=FLOAT)
        self.heading = np.zeros((b, n), dtype=FLOAT)
        self.speed = np.zeros((b, n), dtype=FLOAT)
        self.yaw = np.zeros((b, n), dtype=FLOAT)
        self.heading_cs = np.zeros((2, b, n), dtype=FLOAT)
        """(2, B, N) cos and sin of ``heading``, updated with it by ``step`` and ``reset``."""
        self.yaw_cs = np.zeros((2, b, n), dtype=FLOAT)
        """(2, B, N) cos and sin of ``yaw``, updated with it by ``step`` and ``reset``."""
        self.operative = np.ones((b, n), dtype=bool)
        self.targets = np.zeros((b, k, 2), dtype=FLOAT)
        self.found = np.zeros((b, k), dtype=bool)
        self.estimates = np.full((b, k, 2), np.nan, dtype=FLOAT)
        self.t = np.zeros(b, dtype=np.int64)
        self.ended = np.zeros(b, dtype=bool)
        self.team_return = np.zeros(b)
        self.drone_returns = np.zeros((b, n))
        self.crashes = np.zeros(b, dtype=np.int64)
        self.failed = np.zeros((b, n), dtype=bool)
        """(B, N) drone failed in flight this episode (inoperative, but not crashed)."""
        self.failures = np.zeros(b, dtype=np.int64)
        self.wind_mps = np.zeros((b, 2), dtype=FLOAT)
        """(B, 2) the wind (east, north) of the last step, m/s; zero without ``wind``."""
        moving = self.dynamics is not None and self.dynamics.motion is not None
        self.targets_at_detection = np.full((b, k, 2), np.nan, dtype=FLOAT) if moving else None
        """(B, T, 2) true target positions when they were found; None for static targets."""
        self.coverage: np.ndarray | None = None
        if self._stencil is not None:
            self.coverage = np.zeros((b, n, self._stencil.n_cells), dtype=bool)
        self.steps_since_new_cell: np.ndarray | None = None
        """(B, N) steps since each drone's memory last gained a cell (``stagnation`` only)."""
        if "stagnation" in self.cfg.observation.features:
            self.steps_since_new_cell = np.zeros((b, n), dtype=FLOAT)

    def reset(self, seed: int | None = None) -> np.ndarray:
        """Start a new episode in every world; returns observations (B, N, D)."""
        if seed is not None:
            self._seed(seed)
        self._reset_worlds(np.arange(self.n_worlds))
        return self._observe(self)

    def reset_worlds(self, idx: np.ndarray) -> np.ndarray:
        """Start a new episode in the worlds ``idx`` only; returns their observations (M, N, D).

        The other worlds go on untouched; the random streams are not reseeded.
        """
        idx = np.asarray(idx, dtype=np.intp).reshape(-1)
        self._reset_worlds(idx)
        return self._observe(self, idx)

    def state(self, oracle: bool = False) -> np.ndarray:
        """Global state of every world, (B, D_state) float32, for centralized critics.

        Every drone's kinematics and operative flag, the found flags, the time left;
        ``oracle`` appends the target positions. Layout and bounds: ``envs.state``.
        """
        return self._state(self, oracle)

    @property
    def prior_cells(self) -> np.ndarray | None:
        """(B, cells) each world's drawn target prior per coverage cell, or None (not drawn)."""
        return None if self.draws is None else self.draws.prior_cells

    def target_prior(self, idx: np.ndarray) -> np.ndarray:
        """(M, rows, cols) the target prior of the worlds ``idx`` in their current episodes.

        Each world's drawn prior (``episode_draws.targets_prior``), else the config's
        (``WorldConfig.prior_masses``: ``targets_prior``, or uniform) in every world.
        """
        rows, cols = self.cfg.grid_shape
        cells = self.prior_cells
        if cells is None:
            return np.broadcast_to(self.cfg.prior_masses(), (len(idx), rows, cols)).copy()
        return cells[idx].reshape(-1, rows, cols)

    def _reset_worlds(self, idx: np.ndarray) -> None:
        """Start a new episode in the worlds ``idx`` (an index array)."""
        cfg = self.cfg
        if self.draws is not None:
            self.draws.draw(idx)
        m, n = idx.size, self.n_drones
        w, h, margin = cfg.area_width_m, cfg.area_height_m, cfg.start_margin_m
        if cfg.start == "corner":
            pos = np.broadcast_to([margin, margin], (m, n, 2))
            yaw = np.full((m, n), np.arctan2(h, w))  # facing into the area, along the diagonal
        elif cfg.start == "edge":
            xs = np.linspace(margin, w - margin, n + 2)[1:-1] if n > 1 else np.array([w / 2])
            pos = np.stack(np.broadcast_arrays(xs, margin), axis=-1)[None].repeat(m, 0)
            yaw = np.full((m, n), np.pi / 2)
        else:
            low, high = [margin, margin], [w - margin, h - margin]
            pos = self.layout_rng.uniform(low, high, size=(m, n, 2))
            yaw = self.layout_rng.uniform(-np.pi, np.pi, size=(m, n))
        self.pos[idx] = pos
        self.yaw[idx] = yaw
        self.heading[idx] = yaw
        cs = np.stack([np.cos(yaw), np.sin(yaw)])
        self.yaw_cs[:, idx] = cs
        self.heading_cs[:, idx] = cs
        self.speed[idx] = 0.0
        self.operative[idx] = True
        cells = self.prior_cells
        if cells is not None:  # each world's own drawn prior
            cols = cfg.grid_shape[1]
            self.targets[idx] = sample_cells(
                self.layout_rng, cells[idx], self.n_targets, (w, h), cols
            )
        elif self._targets_prior is None:  # uniform: the same draw as before priors existed
            size = (m, self.n_targets, 2)
            self.targets[idx] = self.layout_rng.uniform([0.0, 0.0], [w, h], size=size)
        else:
            self.targets[idx] = self._targets_prior(self.layout_rng, (m, self.n_targets))
        self.found[idx] = False
        self.estimates[idx] = np.nan
        self.t[idx] = 0
        self.ended[idx] = False
        self.team_return[idx] = 0.0
        self.drone_returns[idx] = 0.0
        self.crashes[idx] = 0
        if self.targets_at_detection is not None:
            self.targets_at_detection[idx] = np.nan
        if self.dynamics is not None:
            self.dynamics.reset(self, idx)
        if self.coverage is not None:
            self.coverage[idx] = False
            self._sweep_coverage(np.ones((m, n), dtype=bool), idx)
        if self.steps_since_new_cell is not None:
            self.steps_since_new_cell[idx] = 0.0

    # ------------------------------------------------------------------------------- step
    def validate_actions(self, actions: np.ndarray) -> np.ndarray:
        """Check a (B, N) integer action array; raise ``ValueError`` naming the bad drone."""
        a, shape = np.asarray(actions), (self.n_worlds, self.n_drones)
        if a.shape == shape and a.dtype == np.int64 and a.view(np.uint64).max() < N_ACTIONS:
            return a  # the common case, inline: a call fewer per step (``check_actions``)
        return check_actions(a, shape)

    def step(self, actions: np.ndarray) -> StepResult:
        """Apply one joint action (B, N) to every world and return the outcome."""
        a = self.validate_actions(actions)
        live = ~self.ended
        acted = self.operative & live[:, None]
        fenced = None if self._geofence is None else acted & self._fenced(a)
        crashed = self._fly(a, acted, fenced)
        any_crash = crashed is not None
        looking = acted
        if crashed is None:
            crashed = np.zeros(acted.shape, dtype=bool)
        else:
            self.operative &= ~crashed
            self.speed[crashed] = 0.0
            looking = acted & ~crashed
        failed = None if self.dynamics is None else self.dynamics.step(self, live, looking)
        if failed is not None:
            looking = looking & ~failed
        newly = self._detect(looking)
        if self.coverage is not None:
            self._sweep_coverage(looking)

        # Rewards: each drone gets the shared reward plus its individual reward while it is
        # operative; a drone's episode ends at its crash, it earns nothing afterwards.
        r = self.cfg.reward
        individual = np.where(acted, self._step_costs, self._zeros64)
        if fenced is not None and r.geofence_penalty:
            individual -= r.geofence_penalty * fenced
        if any_crash:
            individual -= r.crash_penalty * crashed
            self.crashes += count(crashed).astype(np.int64)
        if failed is not None:
            individual -= self.dynamics.failures.penalty * failed  # type: ignore[union-attr]
            self.failures += count(failed).astype(np.int64)
        self.team_return += individual @ self._ones_n
        if newly is None:
            shared, rewards = np.zeros(self.n_worlds), individual
        else:
            shared = r.target_found * count(newly)
            rewards = individual + shared[:, None] * acted
            self.team_return += shared
        self.drone_returns += rewards
        self.t += live

        # Finding targets and crashing are the only ways to terminate.
        terminated = np.zeros(self.n_worlds, dtype=bool)
        if newly is not None:
            terminated |= count(self.found) == self.n_targets
        if any_crash or failed is not None:
            terminated |= count(self.operative) == 0
        terminated &= live
        truncated = live & ~terminated & (self.t >= self.cfg.max_steps)
        final_obs = self._observe(self)
        result = StepResult(
            final_obs, final_obs, rewards, shared, acted, crashed, terminated, truncated, failed
        )
        done = terminated | truncated
        if any_true(done):
            idx = np.flatnonzero(done)
            result.episodes = self.episode_stats(idx)
            if self.autoreset:
                self._reset_worlds(idx)
                result.obs = final_obs.copy()
                result.obs[idx] = self._observe(self, idx)
            else:
                self.ended[idx] = True
        return result

    def _fly(
        self, a: np.ndarray, acted: np.ndarray, fenced: np.ndarray | None
    ) -> np.ndarray | None:
        """Move and turn the drones that act; a ``fenced`` (B, N) move is not made: a hover.

        Returns (B, N) the drones that left the area on this step, or None if none did.
        """
        # A fixed-size draw every step, whatever the actions: noise on direction, speed and
        # yaw, scaled by their stds and added to the commands of the actions.
        noise = self.rng.standard_normal((3, *a.shape), dtype=FLOAT)
        noise *= self._noise_std
        command = noise + np.take(self._commands, a, axis=1)  # perturbed direction, speed, turn
        move = acted & self._is_move[a]
        if fenced is not None:
            move &= ~fenced
        self.heading = np.where(move, command[0], self.heading)
        self.speed = np.where(move, np.maximum(command[1], _ZERO), self._zeros)
        # A turn action rotates the camera while the drone hovers; the yaw is perturbed on
        # every step of an operative drone, then wrapped to (-pi, pi] by arctan2.
        yaw = self.yaw + np.where(acted, command[2], self._zeros)
        np.cos(yaw, out=self.yaw_cs[0])
        np.sin(yaw, out=self.yaw_cs[1])
        self.yaw = np.arctan2(self.yaw_cs[1], self.yaw_cs[0])
        np.cos(self.heading, out=self.heading_cs[0])
        np.sin(self.heading, out=self.heading_cs[1])
        # float32 cos(pi/2) is -4e-8, not 0: snap such components so that noise-free moves
        # are exact and a drone flying along a wall does not drift out of the area.
        np.copyto(self.heading_cs, _ZERO, where=np.abs(self.heading_cs) < _SNAP)
        self.pos += (self.speed * self._dt)[..., None] * self.heading_cs.transpose(1, 2, 0)
        if self._wind is not None:
            self._wind.drift(self, acted)
        outside = (self.pos < _ZERO) | (self.pos > self._area)
        if not any_true(outside):
            return None
        crashed: np.ndarray = acted & (outside[..., 0] | outside[..., 1])
        return crashed if any_true(crashed) else None

    def _fenced(self, a: np.ndarray) -> np.ndarray:
        """(B, N) the move actions the geofence refuses: toward a wall nearer than the fence."""
        x, y = self.pos[..., 0], self.pos[..., 1]
        width, height = self._area
        # the room ahead of each move action, in MOVE_DIRECTIONS order: north, east, south, west
        ahead = np.choose(np.minimum(a, 3), (height - y, width - x, y, x))
        fenced: np.ndarray = self._is_move[a] & (ahead < self._geofence)
        return fenced

    def _detect(self, looking: np.ndarray) -> np.ndarray | None:
        """Mark targets in an operative drone's camera sector as found.

        Returns the (B, T) newly found targets, or None if no world found one.
        """
        # (x, y) offsets from every drone to every target, (2, N, B, T): drone-major, so that
        # the "any drone saw it" reduction runs over the leading axis (fast in numpy), and
        # order="C" makes the memory layout drone-major too.
        targets = self.targets.transpose(2, 0, 1)[:, None]  # (2, 1, B, T)
        drones = self.pos.transpose(2, 1, 0)[..., None]  # (2, N, B, 1)
        dx, dy = np.subtract(targets, drones, order="C")
        yaw_cos, yaw_sin = self.yaw_cs.transpose(0, 2, 1)[..., None]  # (2, N, B, 1)
        in_view = self._camera.contains(dx, dy, yaw_cos, yaw_sin)
        hit = self.rng.random(in_view.shape, dtype=FLOAT) >= self._p_miss  # drawn every step
        if not any_true(in_view):
            return None
        in_view &= hit
        in_view &= looking.T[..., None]
        seen = in_view & ~self.found
        newly = np.logical_or.reduce(seen, axis=0)
        if not any_true(newly):
            return None
        self._estimate(newly, seen, dx, dy)
        if self.targets_at_detection is not None:
            self.targets_at_detection[newly] = self.targets[newly]
        self.found |= newly
        return newly

    def _estimate(
        self, newly: np.ndarray, seen: np.ndarray, dx: np.ndarray, dy: np.ndarray
    ) -> None:
        """Estimate newly found targets' positions from GPS plus noisy range and bearing.

        ``seen``, ``dx`` and ``dy`` are drone-major (N, B, T), as in ``_detect``.
        """
        cam = self.cfg.camera
        wi, ti = np.nonzero(newly)
        di = np.argmax(seen[:, wi, ti], axis=0)  # the lowest-index drone that saw it
        ex, ey = dx[di, wi, ti].astype(np.float64), dy[di, wi, ti].astype(np.float64)
        noise = self.estimate_rng.standard_normal((2, wi.size))
        rng_m = np.hypot(ex, ey) + cam.range_noise_std_m * noise[0]
        bearing = np.arctan2(ey, ex) + np.deg2rad(cam.bearing_noise_std_deg) * noise[1]
        origin = self.pos[wi, di]
        self.estimates[wi, ti, 0] = origin[:, 0] + rng_m * np.cos(bearing)
        self.estimates[wi, ti, 1] = origin[:, 1] + rng_m * np.sin(bearing)

    def _sweep_coverage(self, looking: np.ndarray, idx: np.ndarray | None = None) -> None:
        """Add the cells whose probe point lies in each looking drone's camera sector.

        With ``stagnation``, a step of the whole batch (``idx`` None) also counts the steps
        since each looking drone's memory last gained a cell.
        """
        assert self.coverage is not None and self._stencil is not None
        sel = slice(None) if idx is None else idx
        world, drone, cell = self._stencil.swept(self.pos[sel], self.yaw_cs[:, sel], looking)
        if idx is not None:
            world = idx[world]
        since = self.steps_since_new_cell
        if since is not None and idx is None:
            new = ~self.coverage[world, drone, cell]
            since += looking
            since[world[new], drone[new]] = 0.0
        self.coverage[world, drone, cell] = True

    def episode_stats(self, idx: np.ndarray) -> dict[str, np.ndarray]:
        """Statistics of the episodes of worlds ``idx`` so far (``StepResult.episodes``)."""
        return episode_stats(self, idx)
