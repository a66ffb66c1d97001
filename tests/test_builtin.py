"""Built-in names: every command takes a path relative to the packaged configs folder.

The tests name no packaged file but fast, paper and smoke (the folder's layout changes);
the others are made in a temporary folder or picked from the listing.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from dronesearch.cli.main import main
from dronesearch.experiment import builtin
from dronesearch.experiment.builtin import (
    CONFIGS_DIR,
    builtin_configs,
    builtin_names,
    describe,
    resolve_config,
)
from dronesearch.experiment.errors import UserError


@pytest.fixture
def root(tmp_path: Path) -> Path:
    """A configs folder of a config, a based one in a subfolder, a sweep and a study."""
    root = tmp_path / "pkg_configs"
    (root / "ablations").mkdir(parents=True)
    (root / "sweeps" / "paper").mkdir(parents=True)
    (root / "studies").mkdir()
    (root / "fast.yaml").write_text("# The fast one.\nname: fast\n")
    (root / "ablations" / "no_frontier.yaml").write_text(
        "# fast.yaml without the frontier.\n# More words.\nbase: ../fast.yaml\nname: nf\n"
    )
    (root / "sweeps" / "paper" / "fig7.yaml").write_text(
        '# A header.\nname: fig7\ndescription: "Team sizes"\nbase: ../../fast.yaml\n'
        "grid: {world.n_drones: [2, 3]}\n"
    )
    (root / "studies" / "s.yaml").write_text("name: s\nspace: {learner.gamma: {type: float}}\n")
    return root


def test_a_name_is_a_path_in_the_folder_with_yaml_optional(root: Path, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    nf = root / "ablations" / "no_frontier.yaml"
    for given in (
        "ablations/no_frontier",
        "ablations/no_frontier.yaml",
        "configs/ablations/no_frontier",
    ):
        assert resolve_config(given, root=root) == nf
    assert resolve_config("sweeps/paper/fig7", "sweep", root=root).name == "fig7.yaml"
    assert builtin_names(root) == [
        "fast",
        "ablations/no_frontier",
        "studies/s",
        "sweeps/paper/fig7",
    ]


def test_an_existing_file_wins_over_a_name(root: Path, tmp_path, monkeypatch):
    work = tmp_path / "work"
    work.mkdir()
    (work / "fast.yaml").write_text("name: mine\n")
    monkeypatch.chdir(work)
    assert resolve_config("fast.yaml", root=root) == Path("fast.yaml")
    assert resolve_config("fast", root=root) == root / "fast.yaml"  # no file named "fast"


@pytest.mark.parametrize(
    ("given", "needles"),
    [
        ("fats", ["fats", "did you mean 'fast'?"]),
        ("no_frontier", ["did you mean 'ablations/no_frontier'?"]),
        ("sweeps/paper/fig8", ["'sweeps/paper/fig7'"]),
        ("../pkg_configs/fast", ["not found"]),  # a name never leaves the folder
        ("zzzzzz", ["zzzzzz", "dronesearch configs"]),
    ],
)
def test_an_unknown_name_is_one_line_with_a_did_you_mean(
    root, tmp_path, monkeypatch, given, needles
):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(UserError) as info:
        resolve_config(given, root=root)
    text = str(info.value)
    assert "\n" not in text and "dronesearch configs" in text
    for needle in needles:
        assert needle in text


def test_kind_and_description(root: Path):
    assert describe(root / "fast.yaml") == ("config", "The fast one.")
    assert describe(root / "ablations" / "no_frontier.yaml") == (
        "config",
        "fast.yaml without the frontier.",
    )
    assert describe(root / "sweeps" / "paper" / "fig7.yaml") == ("sweep", "Team sizes")
    assert describe(root / "studies" / "s.yaml") == ("study", "")
    folders = [e.folder for e in builtin_configs(root)]
    assert folders == ["", "ablations", "studies", "sweeps/paper"]


def test_the_packaged_folder_holds_the_three_named_configs():
    names = builtin_names()
    assert {"fast", "paper", "smoke"} <= set(names)
    assert CONFIGS_DIR.is_dir() and (CONFIGS_DIR / "fast.yaml").is_file()


def test_configs_command_lists_every_builtin_once(capsys):
    assert main(["configs"]) == 0
    out = capsys.readouterr().out
    rows = [line.split() for line in out.splitlines() if line.startswith("  ")]
    assert sorted(row[0] for row in rows) == sorted(builtin_names())
    assert all(row[1] in ("config", "sweep", "study") for row in rows)
    kinds = {entry.kind for entry in builtin_configs()}
    assert {"config", "sweep", "study"} <= kinds


def test_configs_path_prints_the_absolute_file(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "fast.yaml").write_text("name: mine\n")  # --path asks about names only
    assert main(["configs", "--path", "fast"]) == 0
    printed = Path(capsys.readouterr().out.strip())
    assert printed.is_absolute() and printed == (CONFIGS_DIR / "fast.yaml").resolve()
    assert main(["configs", "--path", "fsat"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "'fast'" in err


def test_configs_help_says_how_to_copy_and_edit(capsys):
    with pytest.raises(SystemExit):
        main(["configs", "--help"])
    out = capsys.readouterr().out
    assert "--path" in out and "cp " in out


def test_every_command_takes_a_name(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no configs/ here: the names are the package's
    nested = next(e.name for e in builtin_configs() if e.folder and e.kind == "config")
    for name in ("smoke", "smoke.yaml", nested):
        assert main(["train", name, "--print-config"]) == 0, name  # its base: resolved
    assert "name:" in capsys.readouterr().out
    sweep = next(e.name for e in builtin_configs() if e.kind == "sweep")
    assert main(["sweep", sweep, "--dry-run", "--out", str(tmp_path / "s")]) == 0
    study = next(e.name for e in builtin_configs() if e.kind == "study")
    assert main(["tune", study, "--dry-run", "--out", str(tmp_path / "t")]) == 0
    capsys.readouterr()
    for argv in (["train", "fsat"], ["eval", "--config", "fsat"], ["sweep", "fsat"],
                 ["tune", "fsat"], ["demo", "--config", "fsat"],
                 ["render", "--config", "fsat", "--out", str(tmp_path / "a.gif")]):  # fmt: skip
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1 and "'fast'" in err, argv
    assert not (tmp_path / "runs").exists()


def test_resolution_lives_in_one_function():
    """Every command module resolves through ``experiment.builtin.resolve_config``."""
    cli = Path(builtin.__file__).resolve().parents[1] / "cli"
    for module in ("train", "eval", "render", "sweep", "tune", "demo"):
        assert "resolve_config(" in (cli / f"{module}.py").read_text(), module
