"""The core knows no robot and imports no plugin: another robot is a plugin, not a patch."""

import ast
import re
from pathlib import Path

CORE = Path(__file__).resolve().parents[2] / "aurora_core"
ROBOT_WORDS = re.compile(
    r"torso|foot|feet|joint|hexapod|pexod|quaternion|euler|robot|\blegs?\b|servo|wheel", re.IGNORECASE
)


def core_sources():
    return sorted(CORE.glob("*.py"))


def test_the_core_has_no_robot_words():
    found = [
        f"{path.name}:{number}: {line.strip()}"
        for path in core_sources()
        for number, line in enumerate(path.read_text().splitlines(), 1)
        if ROBOT_WORDS.search(line)
    ]
    assert found == []


def test_the_core_imports_no_plugin():
    imports = []
    for path in core_sources():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                imports.append((path.name, node.module))
            elif isinstance(node, ast.Import):
                imports += [(path.name, alias.name) for alias in node.names]
    offending = [(f, m) for f, m in imports if m.split(".")[0] in ("aurora_plugins", "aurora_tasks", "aurora_cli")]
    assert offending == []
    assert len(core_sources()) > 10 and imports
