"""The installed package: one top-level import name that a user's own files cannot shadow."""

from __future__ import annotations

import shutil
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _python(code: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    """Run ``python -c code`` in ``cwd`` (which Python puts first on ``sys.path``)."""
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


@pytest.fixture
def user_folder(tmp_path: Path) -> Path:
    """A user's project folder full of this field's most common script and folder names."""
    for name in ("train.py", "eval.py", "agents.py", "experiment.py", "cli.py"):
        (tmp_path / name).write_text('raise SystemExit("the user\'s own module was imported")\n')
    envs = tmp_path / "envs"
    envs.mkdir()
    (envs / "__init__.py").write_text('raise SystemExit("the user\'s envs/ was imported")\n')
    return tmp_path


def test_cli_and_gymnasium_work_beside_the_users_own_files(user_folder: Path) -> None:
    proc = _python(
        """
        import sys
        sys.argv = ["dronesearch", "train", "--help"]
        from dronesearch.cli.main import main
        try:
            main()
        except SystemExit as exc:
            assert exc.code in (0, None), exc.code
        import gymnasium
        env = gymnasium.make("DroneSearch-v0")
        obs, _ = env.reset(seed=0)
        print("ok", obs.shape)
        """,
        user_folder,
    )
    assert proc.returncode == 0, proc.stderr
    assert "--resume" in proc.stdout and "ok (12,)" in proc.stdout


def test_console_script_runs_beside_the_users_own_files(user_folder: Path) -> None:
    exe = Path(sys.executable).with_name("dronesearch")
    proc = subprocess.run(
        [str(exe), "eval", "--help"], cwd=user_folder, capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 0, proc.stderr
    assert "--episodes" in proc.stdout


def test_module_qualified_gymnasium_id_in_a_fresh_process(tmp_path: Path) -> None:
    proc = _python(
        """
        import gymnasium
        env = gymnasium.make("dronesearch.envs:DroneSearch-v0", n_drones=2)
        obs, _ = env.reset(seed=1)
        print(env.spec.id, obs.shape)
        """,
        tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert "DroneSearch-v0 (12,)" in proc.stdout


def test_pettingzoo_module_reads_as_pettingzoos_own(tmp_path: Path) -> None:
    proc = _python(
        """
        from dronesearch.envs import drone_search_v0
        env = drone_search_v0.parallel_env()
        obs, _ = env.reset(seed=0)
        print(env.metadata["name"], sorted(obs))
        """,
        tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert "drone_search_v0 ['drone_0', 'drone_1', 'drone_2']" in proc.stdout


def test_nothing_else_is_importable_at_top_level(tmp_path: Path) -> None:
    proc = _python(
        """
        import importlib.util
        names = ["envs", "agents", "experiment", "train", "eval", "bench", "sweeps", "cli"]
        print([n for n in names if importlib.util.find_spec(n) is not None])
        """,
        tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"


def test_subproc_vec_env_makes_the_env_by_id(tmp_path: Path) -> None:
    """SB3's SubprocVecEnv with its default start method (forkserver on Linux)."""
    proc = _python(
        """
        from stable_baselines3.common.env_util import make_vec_env
        from stable_baselines3.common.vec_env import SubprocVecEnv

        if __name__ == "__main__":
            venv = make_vec_env(
                "dronesearch.envs:DroneSearch-v0", n_envs=2, vec_env_cls=SubprocVecEnv, seed=0
            )
            obs = venv.reset()
            obs, rew, done, info = venv.step([0, 1])
            venv.close()
            print("ok", obs.shape)
        """,
        tmp_path,
        timeout=180,
    )
    assert proc.returncode == 0, proc.stderr
    assert "ok (2, 12)" in proc.stdout


def test_the_wheel_holds_only_the_dronesearch_package(tmp_path: Path) -> None:
    # A clean copy of the tracked-looking tree: an in-tree build/ could hold stale files.
    src = tmp_path / "src"
    skip = shutil.ignore_patterns(".git", ".venv", "build", "runs", "*.egg-info", "__pycache__")
    shutil.copytree(ROOT, src, symlinks=True, ignore=skip)
    proc = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
         "-w", str(tmp_path), str(src)],
        capture_output=True, text=True, timeout=300, cwd=tmp_path,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    (wheel,) = tmp_path.glob("dronesearch-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert {t for t in tops if not t.endswith(".dist-info")} == {"dronesearch"}
    for module in ("envs/core.py", "agents/coordinator.py", "experiment/rundir.py", "cli/main.py"):
        assert f"dronesearch/{module}" in names
    assert not any("/tests/" in n or n.startswith("tests/") for n in names)


def test_every_subcommand_imports_and_help_loads_no_heavy_library(tmp_path: Path) -> None:
    # The subcommands are imported only when they run (cli/main.py): a typo in a module name
    # would show only then, so import each one here; and the top-level help must stay quick.
    from dronesearch.cli.main import COMMANDS

    assert all(callable(command.main) for command in COMMANDS.values())
    probe = (
        "import sys\nfrom dronesearch.cli.main import main\nmain(['--help'])\n"
        "print(sorted(m for m in ('torch', 'matplotlib', 'stable_baselines3') if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, cwd=tmp_path
    ).stdout
    assert out.strip().splitlines()[-1] == "[]"
