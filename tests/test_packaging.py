"""The installed package: one top-level import name that a user's own files cannot shadow."""

from __future__ import annotations

import importlib.metadata
import importlib.util
import os
import shutil
import subprocess
import sys
import sysconfig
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


def _build_tools_missing() -> str | None:
    """Why a wheel cannot be built offline here (no pip, no setuptools >= 68), or None."""
    for tool in ("pip", "setuptools"):
        if importlib.util.find_spec(tool) is None:
            return f"{tool} is not installed in {sys.prefix}: cannot build the wheel offline"
    version = importlib.metadata.version("setuptools")
    if int(version.split(".")[0]) < 68:
        return f"setuptools {version} is older than the 68 that pyproject.toml asks for"
    return None


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The project's wheel, built offline from a clean copy of the tree (once per module)."""
    reason = _build_tools_missing()
    if reason is not None:
        pytest.skip(reason)
    tmp = tmp_path_factory.mktemp("wheel")
    # A clean copy of the tracked-looking tree: an in-tree build/ could hold stale files.
    src = tmp / "src"
    skip = shutil.ignore_patterns(".git", ".venv", "build", "runs", "*.egg-info", "__pycache__")
    shutil.copytree(ROOT, src, symlinks=True, ignore=skip)
    proc = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index",
         "-q", "-w", str(tmp), str(src)],
        capture_output=True, text=True, timeout=300, cwd=tmp,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    (built,) = tmp.glob("dronesearch-*.whl")
    return built


def test_the_wheel_holds_only_the_dronesearch_package(wheel: Path) -> None:
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert {t for t in tops if not t.endswith(".dist-info")} == {"dronesearch"}
    for module in ("envs/core.py", "agents/coordinator.py", "experiment/rundir.py", "cli/main.py"):
        assert f"dronesearch/{module}" in names
    assert not any("/tests/" in n or n.startswith("tests/") for n in names)


def test_the_wheel_carries_every_config_at_every_depth(wheel: Path) -> None:
    names = set(zipfile.ZipFile(wheel).namelist())
    tracked = {p.relative_to(ROOT).as_posix() for p in (ROOT / "configs").rglob("*.yaml")}
    assert {f"dronesearch/{n}" for n in tracked} <= names
    assert any(n.count("/") >= 3 for n in tracked)  # a subfolder's subfolder is in it too
    for name in ("fast", "paper", "smoke"):
        assert f"dronesearch/configs/{name}.yaml" in names


def _venv_with_the_wheel(wheel: Path, tmp_path: Path) -> Path:
    """A fresh venv holding the wheel; the project venv's dependencies, not its dronesearch.

    The new venv's ``.pth`` file lists the project's site-packages folder: Python adds it to
    ``sys.path`` but does not read the ``.pth`` files inside it, so the editable install's
    finder stays off and ``dronesearch`` can only come from the wheel.
    """
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    purelib = "import sysconfig; print(sysconfig.get_paths()['purelib'])"
    site = Path(subprocess.check_output([python, "-c", purelib], text=True).strip())
    (site / "project_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    # --ignore-installed: pip sees the project's editable dronesearch through the .pth and
    # must neither count it as installed nor touch it.
    proc = subprocess.run(
        [python, "-m", "pip", "install", "--no-deps", "--no-index", "--ignore-installed",
         "--no-compile", "-q", str(wheel)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    return venv


def test_the_wheel_works_outside_a_clone(wheel: Path, tmp_path: Path) -> None:
    """From an empty folder: the built-in configs are listed and the demo runs on them."""
    venv = _venv_with_the_wheel(wheel, tmp_path)
    empty = tmp_path / "empty"
    empty.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}

    def run(*argv: str | Path, timeout: float = 60) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [str(a) for a in argv], cwd=empty, env=env, capture_output=True, text=True,
            timeout=timeout,
        )  # fmt: skip

    where = run(venv / "bin" / "python", "-c", "import dronesearch; print(dronesearch.__file__)")
    assert where.returncode == 0, where.stderr
    package = Path(where.stdout.strip()).parent
    assert package.is_relative_to(venv) and not package.resolve().is_relative_to(ROOT)

    exe = venv / "bin" / "dronesearch"
    listing = run(exe, "configs")
    assert listing.returncode == 0, listing.stderr
    rows = {line.split()[0] for line in listing.stdout.splitlines() if line.startswith("  ")}
    assert {"fast", "paper", "smoke"} <= rows and len(rows) > 3
    fast = run(exe, "configs", "--path", "fast")
    assert Path(fast.stdout.strip()) == (package / "configs" / "fast.yaml").resolve()

    demo = run(exe, "demo", "--steps", "1", "--episodes", "2", "--no-gif", timeout=180)
    assert demo.returncode == 0, demo.stderr
    assert f"train {package / 'configs' / 'fast.yaml'}" in demo.stdout  # the packaged config
    out = empty / "runs" / "demo"
    (run_dir,) = [p for p in out.iterdir() if p.is_dir()]
    assert (run_dir / "models").is_dir() and (run_dir / "eval" / "eval.json").is_file()
    assert (out / "training.png").stat().st_size > 0 and not (out / "episode.gif").exists()
    assert "\r" not in demo.stderr + demo.stdout  # captured: plain progress lines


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
