"""No import circle in aurora_core or aurora_studies, counting every import statement:
module level, inside functions (where a cycle hides) and under TYPE_CHECKING.

import-linter's layers see module-level imports only; this walks each file's syntax
tree, so an import that a function defers to dodge a cycle is still an edge.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("aurora_core", "aurora_studies")


def module_files(package: str) -> dict[str, Path]:
    """Every module of ``package`` by dotted name (a package by its own name)."""
    modules = {}
    for path in sorted((ROOT / package).rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        modules[".".join(parts)] = path
    return modules


def imported_modules(module: str, path: Path, known: set[str]) -> set[str]:
    """The modules of ``known`` that ``module``'s file imports anywhere in its body.

    ``from a.b import c`` is an edge to ``a.b.c`` when that is a module, else to ``a.b``."""
    is_package = path.name == "__init__.py"
    edges = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = module.split(".") if is_package else module.split(".")[:-1]
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join([*anchor, *([base] if base else [])])
            targets = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in known else base for alias in node.names]
        else:
            continue
        for target in targets:
            # `import a.b.c` names a.b.c; the longest known prefix is the module.
            while target and target not in known:
                target = target.rpartition(".")[0]
            if target and target != module:
                edges.add(target)
    return edges


def import_graph(packages: tuple[str, ...]) -> dict[str, set[str]]:
    files = {name: path for package in packages for name, path in module_files(package).items()}
    known = set(files)
    return {name: imported_modules(name, path, known) for name, path in files.items()}


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for successor in sorted(graph.get(node, ())):
            if successor not in index:
                visit(successor)
                low[node] = min(low[node], low[successor])
            elif successor in on_stack:
                low[node] = min(low[node], index[successor])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found


@pytest.mark.parametrize("package", PACKAGES)
def test_no_module_of_the_package_imports_itself_round_a_circle(package):
    graph = import_graph((package,))
    assert graph, f"found no modules of {package}"
    assert circles(graph) == []


def test_the_walk_sees_an_import_inside_a_function(tmp_path):
    package = tmp_path / "pkg"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "a.py").write_text("from pkg.b import thing\n")
    (package / "b.py").write_text("def thing():\n    from pkg import a\n    return a\n")
    known = {"pkg", "pkg.a", "pkg.b"}
    graph = {name: imported_modules(name, package / f"{name.split('.')[-1]}.py", known) for name in ("pkg.a", "pkg.b")}
    assert graph == {"pkg.a": {"pkg.b"}, "pkg.b": {"pkg.a"}}
    assert circles(graph) == [["pkg.a", "pkg.b"]]


def test_relative_imports_resolve_against_the_module_and_its_package(tmp_path):
    package = tmp_path / "pkg"
    (package / "sub").mkdir(parents=True)
    (package / "sub" / "__init__.py").write_text("from .c import x\n")
    (package / "sub" / "c.py").write_text("from .. import a\nfrom . import d\n")
    known = {"pkg", "pkg.a", "pkg.sub", "pkg.sub.c", "pkg.sub.d"}
    assert imported_modules("pkg.sub", package / "sub" / "__init__.py", known) == {"pkg.sub.c"}
    assert imported_modules("pkg.sub.c", package / "sub" / "c.py", known) == {"pkg.a", "pkg.sub.d"}
