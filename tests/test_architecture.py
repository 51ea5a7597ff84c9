"""Every module imports only from its own layer and the layers below it.

The layers and what each may import are the table in ``docs/architecture.md``; this test
reads that table, so the page and the check cannot drift apart. Every ``import`` statement
counts, at module level or inside a function.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "flexloads"
ARCHITECTURE = ROOT / "docs" / "architecture.md"


def read_layers(text: str) -> tuple[dict[str, str], dict[str, set[str]]]:
    """The layer table of ``docs/architecture.md``.

    Parameters
    ----------
    text : str
        The page's text; the table lies between ``<!-- layers`` and ``<!-- end layers -->``.

    Returns
    -------
    members : dict of str to str
        Module or package name relative to ``flexloads`` (``""`` for the package itself) to
        the name of its layer.
    allowed : dict of str to set of str
        Layer name to the layers its modules may import, its own included.
    """
    match = re.search(r"<!-- layers.*?-->\n(.*?)<!-- end layers -->", text, flags=re.DOTALL)
    assert match, "docs/architecture.md has no layer table between its markers"
    members: dict[str, str] = {}
    allowed: dict[str, set[str]] = {}
    for line in match.group(1).splitlines()[2:]:
        layer, modules, may_import = (cell.strip() for cell in line.strip().strip("|").split("|"))
        for name in re.findall(r"`([^`]+)`", modules):
            assert name not in members, f"{name} is in two layers"
            members["" if name == "flexloads" else name] = layer
        allowed[layer] = {layer} | {x.strip() for x in may_import.split(",") if x.strip()}
    for layer, others in allowed.items():
        unknown = others - set(allowed)
        assert not unknown, f"layer {layer} may import unknown layers {sorted(unknown)}"
    return members, allowed


def module_name(path: Path, package: Path = PACKAGE) -> str:
    """Dotted name of a module file of the package directory ``package``, ``__init__`` dropped."""
    parts = path.relative_to(package.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def is_module(dotted: str) -> bool:
    """Whether a dotted ``flexloads`` name is a module or package of the source tree."""
    path = PACKAGE.parent.joinpath(*dotted.split("."))
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def imported_modules(path: Path, package_dir: Path = PACKAGE) -> list[tuple[int, str]]:
    """The ``flexloads`` modules a file imports, with the line of each import.

    ``from flexloads import x`` counts as importing ``flexloads.x``; a relative import is
    resolved against the file's package.
    """
    name = module_name(path, package_dir)
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                source = ".".join([*base, node.module] if node.module else base)
            else:
                source = node.module or ""
            # "from package import name": the module package.name if there is one, else
            # a name defined in the package itself
            found += [
                (node.lineno, f"{source}.{alias.name}")
                if is_module(f"{source}.{alias.name}")
                else (node.lineno, source)
                for alias in node.names
            ]
    ours = {(line, m) for line, m in found if m == "flexloads" or m.startswith("flexloads.")}
    return sorted(ours)


def layer_of(module: str, members: dict[str, str]) -> str | None:
    """The layer of a dotted module name: its longest prefix in the table, or None."""
    parts = module.split(".")[1:]
    # "" (the package's __init__) names that module alone, not everything below it
    for end in range(len(parts), 0 if parts else -1, -1):
        key = ".".join(parts[:end])
        if key in members:
            return members[key]
    return None


MEMBERS, ALLOWED = read_layers(ARCHITECTURE.read_text(encoding="utf-8"))
SOURCES = sorted(PACKAGE.rglob("*.py"))


def violations(
    sources: list[Path],
    members: dict[str, str],
    allowed: dict[str, set[str]],
    package: Path = PACKAGE,
) -> list[str]:
    """One line per import that goes up the layers, or per module in no layer."""
    found = []
    for path in sources:
        name = module_name(path, package)
        layer = layer_of(name, members)
        where = path.relative_to(package.parents[1])
        if layer is None:
            found.append(f"{where}: {name} is in no layer of docs/architecture.md")
            continue
        for line, target in imported_modules(path, package):
            target_layer = layer_of(target, members)
            if target_layer not in allowed[layer]:
                found.append(f"{where}:{line}: {name} ({layer}) imports {target} ({target_layer})")
    return found


def test_the_table_covers_the_layers_named_in_it():
    assert {"cli", "io", "analysis", "dynamics", "aero", "model", "base"} <= set(ALLOWED)
    assert len(SOURCES) > 40


def test_no_module_imports_from_a_layer_above_it():
    assert violations(SOURCES, MEMBERS, ALLOWED) == []


def test_only_the_command_line_imports_the_command_line():
    for path in SOURCES:
        if layer_of(module_name(path), MEMBERS) != "cli":
            assert all(layer_of(m, MEMBERS) != "cli" for _, m in imported_modules(path)), path


@pytest.mark.parametrize(
    ("module", "source", "target"),
    [
        # the cycles and leaks the layers exist to prevent
        ("flexloads.dynamics.eom", "from flexloads.stability.roots import x\n", "stability"),
        ("flexloads.aero.strips", "from flexloads.dynamics import eom\n", "dynamics"),
        ("flexloads.modes", "def f():\n    from flexloads.cli import main\n", "cli"),
        ("flexloads.dynamics.linearize", "from flexloads import files\n", "files"),
        ("flexloads.stability.flutter", "import flexloads.results\n", "results"),
        ("flexloads.structure.beams", "from ..aero import strips\n", "aero"),
    ],
)
def test_an_upward_import_is_caught(tmp_path, module, source, target):
    # the same check on a planted file: the test is not vacuous
    parts = module.split(".")
    path = tmp_path / "src" / Path(*parts).with_suffix(".py")
    path.parent.mkdir(parents=True)
    path.write_text(source, encoding="utf-8")
    found = violations([path], MEMBERS, ALLOWED, tmp_path / "src" / "flexloads")
    assert len(found) == 1 and target in found[0], found


def test_a_module_in_no_layer_is_caught(tmp_path):
    path = tmp_path / "src" / "flexloads" / "newthing.py"
    path.parent.mkdir(parents=True)
    path.write_text("", encoding="utf-8")
    found = violations([path], MEMBERS, ALLOWED, tmp_path / "src" / "flexloads")
    assert found == [
        "src/flexloads/newthing.py: flexloads.newthing is in no layer of docs/architecture.md"
    ]


# Files a user of the package does not have: the project's working notes outside the
# repository. A comment or a page cites the fact itself or a page of docs/ instead.
OUTSIDE_FILES = ("DESIGN.md", "NOTES.md", "shared/")


def test_code_and_docs_cite_only_files_in_the_repository():
    texts = [ROOT / "README.md"]
    for folder in ("src", "docs", "tests", "benchmarks", "examples"):
        texts += [p for p in (ROOT / folder).rglob("*") if p.suffix in {".py", ".md", ".toml"}]
    found = [
        f"{path.relative_to(ROOT)}:{number}: {line.strip()}"
        for path in texts
        if path != Path(__file__).resolve()
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if any(name in line for name in OUTSIDE_FILES)
    ]
    assert found == []
