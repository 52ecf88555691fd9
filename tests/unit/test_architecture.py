"""The package's import contract (docs/design.md#architecture), read from the source with ``ast``.

Every import counts, including those inside functions: a lower layer that
imports a higher one only when called is still tied to it.
"""

from __future__ import annotations

import ast
import graphlib
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "src" / "ambcontact"

#: Which layers (first part of the module path below ``ambcontact``) each layer may import.
ALLOWED = {
    "errors": set(),
    "_version": set(),
    "_numba_cache": set(),
    "_lazy": set(),
    "physics": {"_numba_cache"},
    "engine": {"physics", "errors"},
    # numpy and scipy only: the TDB's thermal models, below machine, which will couple them
    "thermal": {"errors"},
    "machine": {"engine", "physics", "thermal", "errors", "_lazy"},
    # a coast-down: the machine's windows and the TDBs' networks between them
    "coastdown": {"engine", "physics", "machine", "thermal", "errors"},
    "presets": {"engine", "machine", "errors"},
    "theory": {"engine", "machine", "errors", "_lazy"},
    "crosscheck": {"engine", "physics", "machine", "errors"},
    "files": {"engine", "machine", "coastdown", "errors", "_version"},
    "sweep": {"engine", "physics", "machine", "theory", "files", "presets", "coastdown", "errors",
              "_version"},
    "control": {"engine", "physics", "machine", "theory", "presets", "sweep", "errors",
                "_version", "_lazy"},
    "report": {"engine", "physics", "machine", "theory", "presets", "files", "sweep",
               "control", "errors", "_version"},
    "cli": {"engine", "machine", "theory", "presets", "files", "sweep", "control", "report",
            "coastdown", "errors", "_version"},
    "__init__": {"engine", "machine", "presets", "_version", "_lazy"},
}

#: The only layers that may draw.
DRAWING = {"report"}


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(name: str, path: Path) -> list[tuple[str, list[str], int]]:
    """``(module imported, names taken from it, line)`` for every import in the file."""
    is_package = path.name == "__init__.py"
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found += [(a.name, [], node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".") if is_package else name.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            found.append((target, [a.name for a in node.names], node.lineno))
    return found


def _layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _internal_targets(target: str, names: list[str]) -> list[str]:
    """The package's modules an import reaches (``from pkg import module`` counts the module)."""
    out = [target] if target in MODULES else []
    out += [f"{target}.{n}" for n in names if f"{target}.{n}" in MODULES]
    return out


def test_the_layers_are_known():
    assert {_layer(m) for m in MODULES} <= set(ALLOWED)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_follow_the_layers(module):
    layer = _layer(module)
    bad = []
    for target, names, line in _imports(module, MODULES[module]):
        for reached in _internal_targets(target, names):
            other = _layer(reached)
            if other != layer and reached != "ambcontact" and other not in ALLOWED[layer]:
                bad.append(f"line {line}: {reached}")
    assert not bad, f"{module} ({layer}) imports above its layer: {bad}"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_private_names_across_modules(module):
    bad = []
    for target, names, line in _imports(module, MODULES[module]):
        if target.startswith("ambcontact") and target != module:
            bad += [f"line {line}: {target}.{n}" for n in names
                    if n.startswith("_") and not n.startswith("__")
                    and f"{target}.{n}" not in MODULES]
    assert not bad, f"{module} takes private names: {bad}"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_only_the_report_layer_draws(module):
    if _layer(module) in DRAWING:
        return
    drawn = [line for target, _, line in _imports(module, MODULES[module])
             if target.split(".")[0] == "matplotlib"]
    assert not drawn, f"{module} imports matplotlib (lines {drawn}); figures live in report/"


def test_no_import_cycles():
    graph = {m: set() for m in MODULES}
    for module, path in MODULES.items():
        for target, names, _ in _imports(module, path):
            for reached in _internal_targets(target, names):
                # a module importing its own package (or the root facade) is not a cycle
                if reached != module and not module.startswith(reached + "."):
                    graph[module].add(reached)
    try:
        tuple(graphlib.TopologicalSorter(graph).static_order())
    except graphlib.CycleError as err:
        pytest.fail(f"import cycle: {' -> '.join(err.args[1])}")


def test_the_contract_catches_a_violation(tmp_path, monkeypatch):
    """The checks above can fail: an engine module that imports the report layer is caught."""
    fake = tmp_path / "ambcontact" / "engine" / "leak.py"
    fake.parent.mkdir(parents=True)
    fake.write_text("def f():\n    from ..report import figures\n")
    monkeypatch.setitem(MODULES, "ambcontact.engine.leak", fake)
    with pytest.raises(AssertionError, match="imports above its layer"):
        test_imports_follow_the_layers("ambcontact.engine.leak")
