"""The import direction of DESIGN.md holds (import-linter layers contract in pyproject)."""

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
    assert "1 kept, 0 broken" in out.stdout


def test_an_upward_import_breaks_the_contract(tmp_path):
    shutil.copytree(ROOT / "suspopt", tmp_path / "suspopt",
                    ignore=shutil.ignore_patterns("__pycache__"))
    frames = tmp_path / "suspopt" / "geometry" / "frames.py"
    frames.write_text(frames.read_text() + "\nfrom ..optimise import quantities  # noqa\n")
    out = lint(tmp_path)
    assert out.returncode != 0
    assert "suspopt.geometry.frames -> suspopt.optimise.quantities" in out.stdout


def _imports(root: Path) -> dict[str, set[str]]:
    """Module -> the suspopt modules it imports, anywhere in it (lazy imports inside
    functions too): the named module, or the submodule where a name is one."""
    import ast

    files = {".".join(p.relative_to(root).with_suffix("").parts).removesuffix(".__init__"): p
             for p in (root / "suspopt").rglob("*.py")}
    graph = {m: set() for m in files}
    for mod, path in files.items():
        pkg = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = pkg.split(".")[:len(pkg.split(".")) - node.level + 1]
                    base = ".".join(up + ([base] if base else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in files else base
                           for a in node.names]
            else:
                continue
            graph[mod] |= {t for t in targets if t in files and t != mod}
    return graph


def _circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected groups of more than one module (Tarjan)."""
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
            group = []
            while True:
                w = stack.pop()
                on.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                out.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_module_imports_in_a_circle():
    assert _circles(_imports(ROOT)) == []


def test_a_lazy_import_back_is_a_circle(tmp_path):
    """The check sees an import inside a function (the kind that hid the hardpoints <->
    io circle)."""
    shutil.copytree(ROOT / "suspopt", tmp_path / "suspopt",
                    ignore=shutil.ignore_patterns("__pycache__"))
    names = tmp_path / "suspopt" / "geometry" / "names.py"
    names.write_text(names.read_text() + "\n\ndef _late():\n    from . import io  # noqa\n")
    circles = _circles(_imports(tmp_path))
    assert any({"suspopt.geometry.io", "suspopt.geometry.names"} <= set(c) for c in circles)
