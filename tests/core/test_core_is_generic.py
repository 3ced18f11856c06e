"""The core knows no robot and imports no plugin: another robot is a plugin, not a patch."""

import ast
import re
from pathlib import Path

CORE = Path(__file__).resolve().parents[2] / "aurora_core"
ROBOT_WORDS = re.compile(
    r"torso|foot|feet|joint|hexapod|pexod|quaternion|euler|robot|\blegs?\b|servo|wheel", re.IGNORECASE
)


# The built-in tasks' names; the core names one only as the default task of a run.
TASK_NAMES = re.compile(r"\b(nav|forw|roll(?! out)|half-rolls?)\b")
DEFAULT_TASK_LINES = {
    "host/kinds.py": 'DEFAULT_TASK = "roll"',
    "assembly/config.py": 'task: str = "roll"',
}


def core_sources():
    """Every module of the core, its subpackages included."""
    return sorted(CORE.rglob("*.py"))


def lines_matching(pattern):
    return [
        (path.relative_to(CORE).as_posix(), number, line.strip())
        for path in core_sources()
        for number, line in enumerate(path.read_text().splitlines(), 1)
        if pattern.search(line)
    ]


def test_the_core_walks_its_subpackages():
    assert {path.parent.name for path in core_sources()} == {
        "aurora_core",
        "algorithm",
        "host",
        "assembly",
        "runs",
        "plugin_api",
    }


def test_the_core_holds_no_study_code():
    """Sweeps, reports, figures, explorer pages and pictures are aurora_studies'."""
    study_modules = {"sweep", "report", "figures", "claims", "explore", "show", "pictures", "statistics", "tables"}
    assert [path for path in core_sources() if path.stem in study_modules] == []
    assert not list(CORE.rglob("*.js")) and not list(CORE.rglob("*.html"))
    assert [line for line in lines_matching(re.compile(r"^\s*(import|from) matplotlib"))] == []


def test_the_core_has_no_robot_words():
    assert lines_matching(ROBOT_WORDS) == []


def test_the_core_names_no_task_but_the_default_one():
    found = [
        (path, line)
        for path, _, line in lines_matching(TASK_NAMES)
        if not line.startswith(DEFAULT_TASK_LINES.get(path, "\0"))
    ]
    assert found == []


def test_the_core_imports_no_plugin():
    imports = []
    for path in core_sources():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                imports.append((path.relative_to(CORE).as_posix(), node.module))
            elif isinstance(node, ast.Import):
                imports += [(path.relative_to(CORE).as_posix(), alias.name) for alias in node.names]
    offending = [
        (f, m)
        for f, m in imports
        if m.split(".")[0] in ("aurora_plugins", "aurora_tasks", "aurora_studies", "aurora_cli")
    ]
    assert offending == []
    assert len(core_sources()) > 10 and imports
