"""The README's examples are what the code does: its snippets run, its YAML is the shipped file,
its error is the CLI's.

A README example that drifted from the code is the first thing a new user trips on, so each
one is run here as written (only a run folder's placeholder is replaced by a real run).
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def blocks(language: str) -> list[str]:
    """The README's fenced code blocks in ``language``, in order."""
    return re.findall(rf"```{language}\n(.*?)```", README, flags=re.S)


def block_with(language: str, marker: str) -> str:
    found = [b for b in blocks(language) if marker in b]
    assert len(found) == 1, f"expected one ```{language} block with {marker!r}, got {len(found)}"
    return found[0]


def test_the_env_snippet_runs_an_episode():
    namespace: dict[str, object] = {}
    exec(block_with("python", "drone_search_v0.parallel_env"), namespace)
    env = namespace["env"]
    assert not env.agents  # the loop ran the episode to its end
    assert namespace["vec"].num_envs == 1024


def test_the_load_team_snippet_plays_a_run(untrained_team_run, capsys):
    code = block_with("python", "load_team(").replace(
        '"runs/fast__seed0__..."', repr(str(untrained_team_run))
    )
    exec(code, {})
    assert "team_return" in capsys.readouterr().out


def test_the_config_example_is_the_shipped_file():
    example = block_with("yaml", "base: ../fast.yaml")
    path = re.match(r"# (configs/\S+\.yaml)\n", example)
    assert path, "the YAML example names its file on its first line"
    assert yaml.safe_load(example) == yaml.safe_load((ROOT / path.group(1)).read_text())


def test_the_error_example_is_what_the_cli_prints():
    example = block_with("text", "invalid config").strip().splitlines()
    command = example[0].removeprefix("$ ").split()
    assert command[0] == "dronesearch"
    done = subprocess.run(
        [sys.executable, "-m", "dronesearch", *command[1:]], capture_output=True, text=True
    )
    assert done.returncode == 2 and "Traceback" not in done.stderr
    printed = done.stderr.strip().splitlines()
    head, _, tail = example[1].partition("...")
    assert printed[0].startswith(head) and printed[0].endswith(tail)
    shown = example[2].removesuffix("...)")  # the README cuts the list of allowed keys
    assert printed[1].startswith(shown)
