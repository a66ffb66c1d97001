"""Bad input gets a clear one-line error, exit status 2 and no traceback, and changes nothing.

Table-driven: each row is a command line (run in-process through the ``dronesearch``
dispatcher, as the console script does), the text the error must contain, and the exit
status. Every row also checks that the output folder given to the command stays untouched.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from dronesearch.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
SMOKE = str(ROOT / "configs" / "smoke.yaml")
FIG5 = str(ROOT / "configs" / "sweeps" / "paper" / "fig5_training.yaml")
STUDY = str(ROOT / "configs" / "studies" / "fast_a2c.yaml")

# (id, argv with {out} and {cfg} placeholders, expected text in stderr)
CASES: list[tuple[str, list[str], str]] = [
    # --- config values, through --set (validated before any folder is made)
    ("bool-as-int", ["train", SMOKE, "--set", "world.n_drones=true"], "world.n_drones: True"),
    ("bool-as-float", ["train", SMOKE, "--set", "learner.ent_coef=false"], "learner.ent_coef"),
    ("inf-area", ["train", SMOKE, "--set", "world.area_width_m=.inf"], "world.area_width_m: inf"),
    (
        "nan-camera",
        ["train", SMOKE, "--set", "world.camera.range_m=.nan"],
        "world.camera.range_m: nan",
    ),
    ("inf-budget", ["train", SMOKE, "--set", "train.time_budget_s=.inf"], "must be finite"),
    ("negative-seed", ["train", SMOKE, "--seed", "-3"], "--seed: must be in [0, "),
    ("huge-seed", ["train", SMOKE, "--seed", str(2**40)], "--seed: must be in [0, "),
    ("name-escapes", ["train", SMOKE, "--set", "name=../escaped"], "name: '../escaped'"),
    ("name-with-slash", ["train", SMOKE, "--set", "name=a/b"], "name: 'a/b'"),
    ("name-too-long", ["train", SMOKE, "--set", "name=" + "x" * 300], "String should match"),
    ("name-hidden", ["train", SMOKE, "--set", "name=.hidden"], "name: '.hidden'"),
    ("unknown-key", ["train", SMOKE, "--set", "world.n_drone=3"], "did you mean 'n_drones'"),
    ("bad-override", ["train", SMOKE, "--set", "world"], "must look like key.path=value"),
    ("eval-seed-bool", ["eval", "--config", SMOKE, "--set", "eval.seed=true"], "eval.seed: True"),
    ("duplicate-key", ["train", "{dup}"], "duplicate key 'n_drones'"),
    ("non-utf8", ["train", "{latin1}"], "cannot read the config"),
    ("missing-config", ["train", "{out}/nope.yaml"], "config file not found"),
    ("missing-base", ["train", "{nobase}"], "base: 'nope.yaml' not found"),
    ("base-loop", ["eval", "--config", "{loop}"], "makes a loop of base files"),
    ("resume-print", ["train", "--resume", "{out}", "--print-config"], "takes no --print-config"),
    # --- command-line numbers
    (
        "render-scale",
        ["render", "--config", SMOKE, "--scale", "1e9", "--out", "{out}/a.gif"],
        "--scale: must be a number in",
    ),
    (
        "render-fps-nan",
        ["render", "--config", SMOKE, "--fps", "nan", "--out", "{out}/a.gif"],
        "--fps: must be a number in",
    ),
    (
        "render-seed",
        ["render", "--config", SMOKE, "--seed", "-1", "--out", "{out}/a.gif"],
        "--seed: must be in",
    ),
    (
        "render-episode",
        ["render", "--config", SMOKE, "--episode", "-2", "--out", "{out}/a.gif"],
        "--episode: must be in",
    ),
    ("bench-seconds-nan", ["bench", "--seconds", "nan"], "--seconds: must be a number"),
    ("bench-seconds-zero", ["bench", "--seconds", "0"], "--seconds: must be a number"),
    ("bench-worlds-huge", ["bench", "--worlds", "1000000000000"], "every --worlds entry"),
    ("bench-worlds-text", ["bench", "--worlds", "1,x"], "--worlds must be comma-separated"),
    ("bench-seed", ["bench", "--seed", "-5"], "--seed: must be in"),
    (
        "eval-n-worlds",
        ["eval", "--config", SMOKE, "--n-worlds", "1000000000"],
        "--n-worlds: must be in",
    ),
    ("eval-episodes-zero", ["eval", "--config", SMOKE, "--episodes", "0"], "--episodes: must be"),
    ("eval-seed", ["eval", "--config", SMOKE, "--seed", "-1"], "--seed: must be in"),
    ("eval-policy", ["eval", "--config", SMOKE, "--policies", "bogus"], "unknown policy 'bogus'"),
    (
        "sweep-cpus-nan",
        ["sweep", FIG5, "--cpus-per-trial", "nan", "--out", "{out}"],
        "--cpus-per-trial: must be a number",
    ),
    ("sweep-workers", ["sweep", FIG5, "--workers", "0", "--out", "{out}"], "--workers: must be"),
    ("plot-window", ["plot", "{out}", "--window", "0"], "--window: must be in"),
    ("demo-steps", ["demo", "--steps", "0", "--out", "{out}/demo"], "--steps: must be in"),
    ("unknown-command", ["trian"], "unknown command 'trian'"),
]


BIG = [
    (
        "huge-buffers",
        ["train", SMOKE, "--set", "train.n_worlds=65536", "--set", "learner.n_steps=8192"],
        "GiB",
    ),
    (
        "tiny-cells",
        [
            "train",
            SMOKE,
            "--set",
            "world.area_width_m=10000",
            "--set",
            "world.area_height_m=10000",
            "--set",
            "world.observation.coverage_cell_m=0.5",
        ],
        "coverage cells",
    ),
    (
        "negative-width",
        ["train", SMOKE, "--set", "learner.policy_kwargs.net_arch.pi=[-5]"],
        "net_arch.pi.0",
    ),
    ("too-many-drones", ["train", SMOKE, "--set", "world.n_drones=100000"], "world.n_drones"),
    ("huge-threads", ["train", SMOKE, "--set", "train.torch_threads=100000"], "torch_threads"),
    ("huge-n-steps", ["train", SMOKE, "--set", "learner.n_steps=100000000"], "learner.n_steps"),
    ("huge-area", ["train", SMOKE, "--set", "world.area_width_m=1e12"], "area_width_m"),
    ("huge-camera", ["train", SMOKE, "--set", "world.camera.range_m=1e9"], "range_m"),
]
CASES += BIG

FILES = [
    ("render-out-is-a-folder", ["render", "--config", SMOKE, "--out", "{out}"], "is a folder"),
    ("plot-out-is-a-folder", ["plot", "{out}", "--out", "{out}"], "is a folder"),
    ("eval-out-is-a-file", ["eval", "--config", SMOKE, "--out", "{out}/keep.txt"], "is a file"),
    ("train-out-is-a-file", ["train", SMOKE, "--out", "{out}/keep.txt"], "is a file"),
    (
        "eval-out-read-only",
        ["eval", "--config", SMOKE, "--episodes", "2", "--out", "{ro}/e"],
        "cannot write into",
    ),
    ("train-out-read-only", ["train", SMOKE, "--out", "{ro}/runs"], "cannot create"),
    ("resume-not-a-run", ["train", "--resume", "{out}"], "is not a run folder"),
    ("eval-not-a-run", ["eval", "{out}"], "is not a run folder"),
    ("plot-not-a-run", ["plot", "{out}"], "is not a run folder"),
]
CASES += FILES

RANGES = [
    ("zero-n-steps", ["train", SMOKE, "--set", "learner.n_steps=0"], "learner.n_steps: 0"),
    ("zero-worlds", ["train", SMOKE, "--set", "train.n_worlds=0"], "train.n_worlds: 0"),
    ("negative-max-steps", ["train", SMOKE, "--set", "world.max_steps=-1"], "world.max_steps"),
    ("gamma-above-one", ["train", SMOKE, "--set", "learner.gamma=1.5"], "learner.gamma: 1.5"),
    ("no-targets", ["train", SMOKE, "--set", "world.n_targets=0"], "world.n_targets: 0"),
    (
        "teammate-out-of-team",
        ["train", SMOKE, "--set", "train.teammates={{5: random}}"],
        "train.teammates names drones [5]",
    ),
    ("unknown-algo", ["train", SMOKE, "--set", "learner.algo=DQN"], "learner.algo: 'DQN'"),
    (
        "unknown-feature",
        ["train", SMOKE, "--set", "world.observation.features=[bogus]"],
        "world.observation.features.0",
    ),
    (
        "unknown-coverage-probe",
        ["train", SMOKE, "--set", "world.observation.coverage_probe=corner"],
        "world.observation.coverage_probe: 'corner'",
    ),
    (
        "inset-without-wall-probes",
        ["train", SMOKE, "--set", "world.observation.coverage_wall_inset_m=1.0"],
        "coverage_wall_inset_m = 1.0 moves the wall probes, but coverage_probe is 'centre'",
    ),
    (
        "inset-beyond-half-a-cell",
        [
            "train",
            SMOKE,
            "--set",
            "world.observation.coverage_probe=wall",
            "--set",
            "world.observation.coverage_wall_inset_m=2.5",
        ],
        "coverage_wall_inset_m = 2.5 must be below half a coverage cell (2.5 m",
    ),
    (
        "unknown-frontier-target",
        ["train", SMOKE, "--set", "world.observation.frontier_target=wall"],
        "world.observation.frontier_target: 'wall'",
    ),
    (
        "stagnation-steps-zero",
        ["train", SMOKE, "--set", "world.observation.stagnation_steps=0"],
        "world.observation.stagnation_steps: 0",
    ),
    (
        "entropy-penalty-too-strong",
        ["train", SMOKE, "--set", "learner.ent_coef_final=-2"],
        "learner.ent_coef_final: -2",
    ),
    ("negative-config-seed", ["train", SMOKE, "--set", "seed=-1"], "seed: -1"),
    (
        "eval-episodes-set-zero",
        ["eval", "--config", SMOKE, "--set", "eval.episodes=0"],
        "eval.episodes: 0",
    ),
]
CASES += RANGES

# The world options beyond the paper: units in the names, bounds, clear rules.
BEYOND = [  # braces doubled: the rows go through str.format
    (
        "targets-speed-static",
        ["train", SMOKE, "--set", "world.targets_motion.speed_mps=0.2"],
        "world.targets_motion: speed_mps = 0.2 needs a moving model",
    ),
    (
        "targets-model",
        ["train", SMOKE, "--set", "world.targets_motion.model=teleport"],
        "'static', 'random_walk' or 'bounce'",
    ),
    (
        "targets-speed-huge",
        ["train", SMOKE, "--set", "world.targets_motion={{model: bounce, speed_mps: 1000}}"],
        "world.targets_motion.speed_mps: 1000 is not allowed",
    ),
    (
        "wind-one-number",
        ["train", SMOKE, "--set", "world.wind.velocity_mps=0.3"],
        "world.wind.velocity_mps: 0.3",
    ),
    (
        "wind-three-numbers",
        ["eval", "--config", SMOKE, "--set", "world.wind.velocity_mps=[1, 2, 3]"],
        "a pair of numbers [east, north] in m/s is expected, got 3 values",
    ),
    (
        "wind-bool",
        ["train", SMOKE, "--set", "world.wind.velocity_mps=[true, 0]"],
        "not booleans",
    ),
    (
        "wind-gust-negative",
        ["train", SMOKE, "--set", "world.wind.gust_std_mps=-0.1"],
        "world.wind.gust_std_mps: -0.1",
    ),
    (
        "wind-time-constant-zero",
        ["train", SMOKE, "--set", "world.wind.gust_time_constant_s=0"],
        "world.wind.gust_time_constant_s: 0",
    ),
    (
        "failure-probability",
        ["train", SMOKE, "--set", "world.failures.probability_per_step=1.5"],
        "world.failures.probability_per_step: 1.5",
    ),
    (
        "failure-unknown-drone",
        ["train", SMOKE, "--set", "world.failures.scheduled=[{{drone: 7, step: 50}}]"],
        "failures.scheduled.0.drone = 7, but n_drones",
    ),
    (
        "failure-step-beyond",
        ["train", SMOKE, "--set", "world.failures.scheduled=[{{drone: 0, step: 99999}}]"],
        "beyond max_steps",
    ),
    (
        "failure-step-bool",
        ["train", SMOKE, "--set", "world.failures.scheduled=[{{drone: 0, step: true}}]"],
        "world.failures.scheduled.0.step: True",
    ),
    (
        "failure-misspelt",
        ["train", SMOKE, "--set", "world.failures.scheduled=[{{drone: 0, stp: 5}}]"],
        "did you mean 'step'",
    ),
    (
        "failure-penalty",
        ["train", SMOKE, "--set", "world.failures.crash_penalty=sometimes"],
        "world.failures.crash_penalty: 'sometimes'",
    ),
    (
        "failure-twice",
        [
            "train",
            SMOKE,
            "--set",
            "world.failures.scheduled=[{{drone: 0, step: 5}}, {{drone: 0, step: 9}}]",
        ],
        "scheduled names a drone twice",
    ),
    (
        "prior-spot-outside",
        [
            "train",
            SMOKE,
            "--set",
            "world.targets_prior={{hot_spots: [{{centre_m: [25, 5], sigma_m: 2}}]}}",
        ],
        "targets_prior.hot_spots.0.centre_m = [25, 5] lies outside the 20 x 15 m area",
    ),
    (
        "prior-file-missing",
        ["eval", "--config", SMOKE, "--set", "world.targets_prior.file={out}/nope.npy"],
        "/nope.npy' is not allowed: no such file (looked for ",
    ),
    (
        "prior-eval-policy",
        ["eval", "--config", SMOKE, "--policies", "prior_lawnmover"],
        "unknown policy 'prior_lawnmover'",
    ),
]
DRAW = "world.episode_draws."  # per-episode draws (envs/draws.py)
BEYOND += [
    (f"draw-{name}", ["train", SMOKE, *(x for k in sets for x in ("--set", k))], needle)
    for name, sets, needle in [
        ("order", [f"{DRAW}failures.probability_per_step=[0.5, 0.1]"], "low 0.5 is above high"),
        ("bounds", [f"{DRAW}failures.probability_per_step=[0, 1.5]"], "lie in [0, 1]"),
        ("pair", [f"{DRAW}wind.speed_mps=0.3"], "speed_mps: 0.3 is not allowed: a range"),
        ("speed", [f"{DRAW}targets_motion.speed_mps=[0, 0.2]"], "must lie in (0, 100]"),
        ("static", [f"{DRAW}targets_motion={{{{models: [static], speed_mps: [1, 2]}}}}"],
         "static is not drawn as a model (allowed: random_walk, bounce)"),
        ("key", [f"{DRAW}wnd.speed_mps=[0, 1]"], "did you mean 'wind'"),
        ("fixed", ["world.wind.velocity_mps=[0.3, 0]", f"{DRAW}wind.speed_mps=[0, 0.3]"],
         "world: wind.velocity_mps = [0.3, 0.0], and episode_draws.wind draws it per episode"),
    ]
]  # fmt: skip
CASES += BEYOND

# A Ray address is checked before Ray starts: no cluster, no traceback (skipped without Ray).
RAY_FORMS = "is not a Ray address; give auto, HOST:PORT or ray://HOST:PORT"
RAY = [
    (
        "sweep-ray-address",
        ["sweep", FIG5, "--backend", "ray", "--address", "not a host", "--out", "{out}"],
        f"--address: 'not a host' {RAY_FORMS}",
    ),
    (
        "sweep-ray-port",
        ["sweep", FIG5, "--backend", "ray", "--address", "ray://head:70000", "--out", "{out}"],
        f"'ray://head:70000' {RAY_FORMS}",
    ),
    (
        "tune-ray-address",
        ["tune", STUDY, "--backend", "ray", "--address", "not a host", "--out", "{out}"],
        f"--address: 'not a host' {RAY_FORMS}",
    ),
]
CASES += RAY


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


@pytest.mark.parametrize(("argv", "needle"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_is_refused_cleanly(argv, needle, tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("already here")
    ro = tmp_path / "read_only"
    ro.mkdir()
    ro.chmod(0o555)  # root ignores modes: the tests run as root here, so mount-like checks
    dup = tmp_path / "dup.yaml"
    dup.write_text("world:\n  n_drones: 3\n  n_drones: 4\n")
    nobase = tmp_path / "nobase.yaml"
    nobase.write_text("base: nope.yaml\nname: x\n")
    loop = tmp_path / "loop.yaml"
    loop.write_text("base: loop.yaml\n")
    latin1 = tmp_path / "latin1.yaml"
    latin1.write_bytes("name: caf\xe9\n".encode("latin-1"))
    monkeypatch.chdir(tmp_path)  # anything written by mistake lands here, and is checked
    before = _files(tmp_path)
    if "{ro}" in " ".join(argv) and os.access(ro, os.W_OK):
        pytest.skip("the file mode does not stop this user (root) from writing")
    if "ray" in argv:
        ray = pytest.importorskip("ray", reason="Ray is not installed (the ray extra)")

        def no_cluster(*args: object, **kwargs: object) -> None:
            raise AssertionError("a bad --address must be refused before ray.init")

        monkeypatch.setattr(ray, "init", no_cluster)
    args = [
        a.format(out=out, dup=dup, latin1=latin1, ro=ro, nobase=nobase, loop=loop) for a in argv
    ]
    try:
        status = main(args)
    except SystemExit as exc:  # argparse's usage errors exit 2 from inside the command
        status = exc.code
    err = capsys.readouterr().err
    assert status == 2, err
    assert needle in err
    assert "Traceback" not in err
    assert _files(tmp_path) == before
    assert sum("error" in line for line in err.splitlines()) == 1  # one message, not a dump


def test_an_address_ray_refuses_at_init_is_one_line(tmp_path, capsys, monkeypatch):
    ray = pytest.importorskip("ray", reason="Ray is not installed (the ray extra)")
    from dronesearch.sweeps import backends

    def refuse(*args: object, **kwargs: object) -> None:
        raise ValueError("Invalid address format")

    monkeypatch.setattr(backends, "check_reachable", lambda address: None)
    monkeypatch.setattr(ray, "init", refuse)  # what Ray does with an address it cannot parse
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(f"name: ray\nbase: {SMOKE}\nseeds: [0]\neval:\n  enabled: false\n")
    status = main(["sweep", str(sweep), "--backend", "ray", "--address", "head:6379",
                   "--out", str(tmp_path / "out")])  # fmt: skip
    err = capsys.readouterr().err
    assert status == 2, err
    assert "cannot connect to Ray at head:6379: Invalid address format" in err
    assert "Traceback" not in err


def test_there_are_many_cases():
    assert len(CASES) >= 60  # with tests/test_faults.py: signals, locks, damaged runs
