"""The import direction holds (import-linter layers contracts in pyproject) and no module
imports in a circle, lazy imports inside functions included."""

import ast
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LINT = Path(sys.executable).with_name("lint-imports")


def lint(root: Path):
    env = dict(os.environ, PYTHONPATH=str(root))
    return subprocess.run([str(LINT), "--config", str(ROOT / "pyproject.toml")], cwd=root,
                          capture_output=True, text=True, env=env)


def test_data_flows_one_way():
    out = lint(ROOT)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "2 kept, 0 broken" in out.stdout


def test_an_upward_import_breaks_the_contract(tmp_path):
    shutil.copytree(ROOT / "suspopt", tmp_path / "suspopt",
                    ignore=shutil.ignore_patterns("__pycache__"))
    frames = tmp_path / "suspopt" / "geometry" / "frames.py"
    frames.write_text(frames.read_text() + "\nfrom ..optimise import quantities  # noqa\n")
    out = lint(tmp_path)
    assert out.returncode != 0
    assert "suspopt.geometry.frames -> suspopt.optimise.quantities" in out.stdout


def import_graph(package: Path) -> dict[str, set[str]]:
    """Module -> the suspopt modules it imports, read from the source (every import
    statement, those inside functions and under ``TYPE_CHECKING`` too)."""
    modules = {}
    for f in package.rglob("*.py"):
        parts = f.relative_to(package.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        modules[name] = (f, parts[-1] == "__init__")
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for name, (f, is_init) in modules.items():
        here = name.split(".") if is_init else name.split(".")[:-1]
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = (here[:len(here) - node.level + 1] if node.level else [])
                mod = ".".join(base + (node.module.split(".") if node.module else []))
                # ``from pkg import sub`` imports the submodule, else the module itself
                targets = [f"{mod}.{a.name}" if f"{mod}.{a.name}" in modules else mod
                           for a in node.names]
            else:
                continue
            graph[name] |= {t for t in targets if t in modules and t != name}
    return graph


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_module_imports_in_a_circle():
    assert circles(import_graph(ROOT / "suspopt")) == []


def test_a_lazy_import_back_up_is_a_circle(tmp_path):
    shutil.copytree(ROOT / "suspopt", tmp_path / "suspopt",
                    ignore=shutil.ignore_patterns("__pycache__"))
    errors = tmp_path / "suspopt" / "errors.py"
    errors.write_text(errors.read_text()
                      + "\n\ndef _late():\n    from .validation import Strict  # noqa\n")
    found = circles(import_graph(tmp_path / "suspopt"))
    assert any("suspopt.errors" in c and "suspopt.validation" in c for c in found), found


def test_no_module_is_over_500_lines():
    long = {str(f.relative_to(ROOT)): n for f in (ROOT / "suspopt").rglob("*.py")
            if (n := len(f.read_text().splitlines())) > 500}
    assert long == {}
