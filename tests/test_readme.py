"""Every `flexloads` command in the README's ```bash blocks runs as written and exits 0, and
every ```python block runs and prints.

End to end, in-process (the console script is `flexloads.cli:main`), each in a fresh
working directory where `examples/` is the repository's, as it is from the repository
root where the README says to run them. The whole file takes about 45 s on one core: the
main job (bare `flexloads`, the full paper study) 13 s of it, the free-aircraft closed-loop
flutter sweep 10 s.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from flexloads.cli import main

ROOT = Path(__file__).resolve().parents[1]


def readme_commands(text: str) -> list[list[str]]:
    """The argument vectors of every `flexloads ...` command in the ```bash blocks.

    Parameters
    ----------
    text : str
        The README's text.

    Returns
    -------
    list of list of str
        Arguments after ``flexloads``, one list per command, in the README's order; of a
        line ``a && flexloads ...`` only the ``flexloads`` part (the install is done).
    """
    commands = []
    for block in re.findall(r"^```bash\n(.*?)^```", text, flags=re.DOTALL | re.MULTILINE):
        for line in block.splitlines():
            words = shlex.split(line, comments=True)
            # "a && b": each part on its own
            parts, part = [], []
            for word in words:
                if word == "&&":
                    parts.append(part)
                    part = []
                else:
                    part.append(word)
            parts.append(part)
            commands += [p[1:] for p in parts if p and p[0] == "flexloads"]
    return commands


COMMANDS = readme_commands((ROOT / "README.md").read_text(encoding="utf-8"))


def test_the_readme_has_commands_to_run():
    # the parser found the blocks: the quick start's bare `flexloads` and the tour
    assert [] in COMMANDS and len(COMMANDS) >= 15
    assert readme_commands("```bash\npip x && flexloads a --b 'c d'  # e\nbash y\n```\n") == [
        ["a", "--b", "c d"]
    ]


@pytest.mark.parametrize("argv", COMMANDS, ids=[" ".join(["flexloads", *c]) for c in COMMANDS])
def test_readme_command_runs_as_written(argv, tmp_path, monkeypatch, capsys):
    (tmp_path / "examples").symlink_to(ROOT / "examples", target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    status = main(list(argv))
    err = capsys.readouterr().err
    assert status == 0, err


PYTHON_BLOCKS = re.findall(
    r"^```python\n(.*?)^```", (ROOT / "README.md").read_text(encoding="utf-8"),
    flags=re.DOTALL | re.MULTILINE,
)  # fmt: skip


def test_the_readme_has_python_to_run():
    assert PYTHON_BLOCKS


@pytest.mark.parametrize(
    "code", PYTHON_BLOCKS, ids=[f"python-{i}" for i in range(len(PYTHON_BLOCKS))]
)
def test_readme_python_runs_as_written(code, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {"__name__": "__readme__"})
    assert capsys.readouterr().out  # each block prints what it shows
