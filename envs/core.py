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
* A drone that leaves the area pays ``crash_penalty`` on that step and is inoperative for the
  rest of the episode: no moves, no camera, no step cost.
* Episodes terminate when all targets are found or every drone is inoperative, and are
  truncated at ``max_steps``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from envs.config import WorldConfig
from envs.observation import build_observations, observation_bounds

N_ACTIONS = 6
ACTION_NAMES = ("north", "east", "south", "west", "yaw_left", "yaw_right")
# Direction of motion of the four move actions, radians from east, counterclockwise.
MOVE_DIRECTIONS = np.array([np.pi / 2, 0.0, -np.pi / 2, np.pi])

EPISODE_KEYS = (
    "team_return",
    "targets_found",
    "success",
    "steps",
    "crashes",
    "area_covered",
    "localisation_error_m",
)


@dataclass
class StepResult:
    """What one batched step returns. B worlds, N drones, D observation features."""

    obs: np.ndarray
    """(B, N, D) observations after the step; worlds that just ended show their new episode."""
    final_obs: np.ndarray
    """(B, N, D) observations at the end of the step, before any automatic reset."""
    rewards: np.ndarray
    """(B, N) each drone's reward: the shared reward plus its individual reward (0 for a drone
    that was already inoperative)."""
    shared: np.ndarray
    """(B,) shared team reward of the step (target rewards)."""
    acted: np.ndarray
    """(B, N) drone was operative at the start of the step, so its transition counts."""
    crashed: np.ndarray
    """(B, N) drone crashed on this step."""
    terminated: np.ndarray
    """(B,) all targets found or every drone inoperative."""
    truncated: np.ndarray
    """(B,) step limit reached (and not terminated)."""
    episodes: dict[str, np.ndarray] = field(default_factory=dict)
    """Statistics of the episodes that ended on this step, keyed by ``EPISODE_KEYS`` plus
    ``world`` (their world index) and ``drone_returns`` (E, N); empty if none ended."""

    @property
    def done(self) -> np.ndarray:
        """(B,) the world's episode ended on this step."""
        return self.terminated | self.truncated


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
    """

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
        self.track_coverage = track_coverage or "coverage" in cfg.observation.features
        self._cells = _cell_centres(cfg) if self.track_coverage else None
        self._half_fov = np.deg2rad(cfg.camera.fov_deg) / 2
        self._cos_half_fov = np.cos(self._half_fov)
        self._yaw_step = np.deg2rad(cfg.yaw_step_deg)
        self._seed(seed)
        self._allocate()
        self.reset(seed=seed)

    # ----------------------------------------------------------------------------- set-up
    def _seed(self, seed: int | None) -> None:
        # Three streams: dynamics draws have a fixed size per step (noise, misdetection),
        # layouts only happen at resets, localisation noise only at detections. Keeping them
        # apart means one policy's detections never shift another policy's noise.
        seq = np.random.SeedSequence(seed)
        dyn, layout, estimate = seq.spawn(3)
        self.rng = np.random.Generator(np.random.PCG64(dyn))
        self.layout_rng = np.random.Generator(np.random.PCG64(layout))
        self.estimate_rng = np.random.Generator(np.random.PCG64(estimate))

    def _allocate(self) -> None:
        b, n, k = self.n_worlds, self.n_drones, self.n_targets
        self.pos = np.zeros((b, n, 2))
        self.heading = np.zeros((b, n))
        self.speed = np.zeros((b, n))
        self.yaw = np.zeros((b, n))
        self.operative = np.ones((b, n), dtype=bool)
        self.targets = np.zeros((b, k, 2))
        self.found = np.zeros((b, k), dtype=bool)
        self.estimates = np.full((b, k, 2), np.nan)
        self.t = np.zeros(b, dtype=np.int64)
        self.ended = np.zeros(b, dtype=bool)
        self.team_return = np.zeros(b)
        self.drone_returns = np.zeros((b, n))
        self.crashes = np.zeros(b, dtype=np.int64)
        self.coverage: np.ndarray | None = None
        if self._cells is not None:
            self.coverage = np.zeros((b, n, self._cells.shape[0]), dtype=bool)

    def reset(self, seed: int | None = None) -> np.ndarray:
        """Start a new episode in every world; returns observations (B, N, D)."""
        if seed is not None:
            self._seed(seed)
        self._reset_worlds(np.ones(self.n_worlds, dtype=bool))
        return build_observations(self)

    def _reset_worlds(self, mask: np.ndarray) -> None:
        cfg = self.cfg
        m = int(mask.sum())
        if m == 0:
            return
        w, h, margin = cfg.area_width_m, cfg.area_height_m, cfg.start_margin_m
        n = self.n_drones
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
        self.pos[mask] = pos
        self.yaw[mask] = yaw
        self.heading[mask] = yaw
        self.speed[mask] = 0.0
        self.operative[mask] = True
        self.targets[mask] = self.layout_rng.uniform([0.0, 0.0], [w, h], size=(m, self.n_targets, 2))
        self.found[mask] = False
        self.estimates[mask] = np.nan
        self.t[mask] = 0
        self.ended[mask] = False
        self.team_return[mask] = 0.0
        self.drone_returns[mask] = 0.0
        self.crashes[mask] = 0
        if self.coverage is not None:
            self.coverage[mask] = False
            self._sweep_coverage(mask[:, None] & self.operative)

    # ------------------------------------------------------------------------------- step
    def validate_actions(self, actions: np.ndarray) -> np.ndarray:
        """Check a (B, N) integer action array; raise ``ValueError`` naming the bad drone."""
        a = np.asarray(actions)
        expected = (self.n_worlds, self.n_drones)
        if a.shape != expected:
            raise ValueError(f"actions must have shape {expected} (worlds, drones), got {a.shape}")
        if a.dtype.kind not in "iu":
            if a.dtype.kind != "f" or not np.all(np.isfinite(a)) or np.any(a != np.round(a)):
                bad = np.argwhere(~np.isfinite(a) | (a != np.round(a))) if a.dtype.kind == "f" else []
                where = f" (world {bad[0][0]}, drone_{bad[0][1]}: {a[tuple(bad[0])]!r})" if len(bad) else ""
                raise ValueError(f"actions must be integers in [0, {N_ACTIONS - 1}], got dtype {a.dtype}{where}")
        out = np.where((a < 0) | (a >= N_ACTIONS))
        if out[0].size:
            wi, di = int(out[0][0]), int(out[1][0])
            raise ValueError(
                f"action of drone_{di} in world {wi} is {a[wi, di]!r}; allowed: 0..{N_ACTIONS - 1} "
                f"({', '.join(ACTION_NAMES)})"
            )
        return a.astype(np.int64, copy=False)

    def step(self, actions: np.ndarray) -> StepResult:
        """Apply one joint action (B, N) to every world and return the outcome."""
        a = self.validate_actions(actions)
        cfg = self.cfg
        live = ~self.ended
        acted = self.operative & live[:, None]
        b, n = a.shape

        # Dynamics: fixed-size draws every step, whatever the actions.
        noise = self.rng.standard_normal((3, b, n))
        move = acted & (a < 4)
        turn = acted & (a >= 4)
        desired = MOVE_DIRECTIONS[np.minimum(a, 3)]
        self.heading = np.where(move, desired + cfg.noise.direction_std_rad * noise[0], self.heading)
        speed = np.maximum(cfg.speed_mps + cfg.noise.speed_std_mps * noise[1], 0.0)
        self.speed = np.where(move, speed, 0.0)
        turn_by = np.where(a == 4, self._yaw_step, -self._yaw_step)
        yaw = self.yaw + np.where(turn, turn_by, 0.0) + np.where(acted, cfg.noise.yaw_std_rad * noise[2], 0.0)
        self.yaw = (yaw + np.pi) % (2 * np.pi) - np.pi
        step_len = self.speed * cfg.dt_s
        self.pos[..., 0] += step_len * np.cos(self.heading)
        self.pos[..., 1] += step_len * np.sin(self.heading)

        x, y = self.pos[..., 0], self.pos[..., 1]
        crashed = acted & ((x < 0.0) | (x > cfg.area_width_m) | (y < 0.0) | (y > cfg.area_height_m))
        self.operative &= ~crashed
        self.speed[crashed] = 0.0
        looking = acted & ~crashed

        newly = self._detect(looking)
        if self.coverage is not None:
            self._sweep_coverage(looking)

        r = cfg.reward
        shared = r.target_found * newly.sum(axis=1)
        individual = -r.step_cost * acted - r.crash_penalty * crashed
        # A drone's episode ends at its crash: it earns nothing (shared or not) afterwards.
        rewards = np.where(acted, shared[:, None] + individual, 0.0)
        self.t += live
        self.team_return += shared + individual.sum(axis=1)
        self.drone_returns += rewards
        self.crashes += crashed.sum(axis=1)

        terminated = live & (self.found.all(axis=1) | ~self.operative.any(axis=1))
        truncated = live & ~terminated & (self.t >= cfg.max_steps)
        done = terminated | truncated
        final_obs = build_observations(self)
        result = StepResult(
            obs=final_obs,
            final_obs=final_obs,
            rewards=rewards,
            shared=shared,
            acted=acted,
            crashed=crashed,
            terminated=terminated,
            truncated=truncated,
        )
        if done.any():
            result.episodes = self._episode_stats(done)
            if self.autoreset:
                self._reset_worlds(done)
                result.obs = final_obs.copy()
                result.obs[done] = build_observations(self)[done]
            else:
                self.ended |= done
        return result

    def _detect(self, looking: np.ndarray) -> np.ndarray:
        """Mark targets inside an operative drone's camera sector as found; (B, T) new ones."""
        cam = self.cfg.camera
        rel = self.targets[:, None, :, :] - self.pos[:, :, None, :]  # (B, N, T, 2)
        dist = np.sqrt(rel[..., 0] ** 2 + rel[..., 1] ** 2)
        along = rel[..., 0] * np.cos(self.yaw)[..., None] + rel[..., 1] * np.sin(self.yaw)[..., None]
        in_view = (dist <= cam.range_m) & (along >= dist * self._cos_half_fov - 1e-12)
        if self._half_fov >= np.pi:
            in_view = dist <= cam.range_m
        hit = self.rng.random(in_view.shape) >= cam.p_miss
        seen = in_view & hit & looking[:, :, None] & ~self.found[:, None, :]
        newly = seen.any(axis=1)
        if newly.any():
            self._estimate(newly, seen, rel, dist)
            self.found |= newly
        return newly

    def _estimate(self, newly: np.ndarray, seen: np.ndarray, rel: np.ndarray, dist: np.ndarray) -> None:
        """Estimate newly found targets' positions from GPS plus noisy range and bearing."""
        cam = self.cfg.camera
        wi, ti = np.nonzero(newly)
        di = np.argmax(seen[wi, :, ti], axis=1)  # the lowest-index drone that saw it
        d = rel[wi, di, ti]
        rng_m = dist[wi, di, ti] + cam.range_noise_std_m * self.estimate_rng.standard_normal(wi.size)
        bearing = np.arctan2(d[:, 1], d[:, 0]) + np.deg2rad(
            cam.bearing_noise_std_deg
        ) * self.estimate_rng.standard_normal(wi.size)
        origin = self.pos[wi, di]
        self.estimates[wi, ti, 0] = origin[:, 0] + rng_m * np.cos(bearing)
        self.estimates[wi, ti, 1] = origin[:, 1] + rng_m * np.sin(bearing)

    def _sweep_coverage(self, looking: np.ndarray) -> None:
        """Add the cells whose centre lies in each looking drone's camera sector."""
        assert self.coverage is not None and self._cells is not None
        cells = self._cells
        rel_x = cells[None, None, :, 0] - self.pos[..., 0:1]
        rel_y = cells[None, None, :, 1] - self.pos[..., 1:2]
        dist = np.sqrt(rel_x**2 + rel_y**2)
        along = rel_x * np.cos(self.yaw)[..., None] + rel_y * np.sin(self.yaw)[..., None]
        inside = dist <= self.cfg.camera.range_m
        if self._half_fov < np.pi:
            inside &= along >= dist * self._cos_half_fov - 1e-12
        self.coverage |= inside & looking[..., None]

    def _episode_stats(self, done: np.ndarray) -> dict[str, np.ndarray]:
        idx = np.nonzero(done)[0]
        found = self.found[idx]
        err = np.linalg.norm(self.estimates[idx] - self.targets[idx], axis=-1)
        n_found = found.sum(axis=1)
        with np.errstate(invalid="ignore"):
            loc_err = np.where(n_found > 0, np.nansum(err, axis=1) / np.maximum(n_found, 1), np.nan)
        covered = (
            self.coverage[idx].any(axis=1).mean(axis=1)
            if self.coverage is not None
            else np.full(idx.size, np.nan)
        )
        return {
            "world": idx,
            "team_return": self.team_return[idx].copy(),
            "targets_found": n_found,
            "success": found.all(axis=1),
            "steps": self.t[idx].copy(),
            "crashes": self.crashes[idx].copy(),
            "area_covered": covered,
            "localisation_error_m": loc_err,
            "drone_returns": self.drone_returns[idx].copy(),
        }


def _cell_centres(cfg: WorldConfig) -> np.ndarray:
    """(rows * cols, 2) centres of the coverage grid, row-major from the south-west corner."""
    rows, cols = cfg.grid_shape
    xs = (np.arange(cols) + 0.5) * cfg.area_width_m / cols
    ys = (np.arange(rows) + 0.5) * cfg.area_height_m / rows
    gx, gy = np.meshgrid(xs, ys)
    return np.stack([gx.ravel(), gy.ravel()], axis=1)
