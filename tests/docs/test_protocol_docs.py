"""docs/plugins.md shows each protocol as aurora_core/protocols.py declares it.

The blocks are written from the source: `python tests/docs/test_protocol_docs.py`
rewrites them after a protocol changes, and this test fails until it has.
"""

import inspect
import re
import sys
from pathlib import Path
from typing import Protocol

from aurora_core import protocols

PLUGINS_MD = Path(__file__).resolve().parents[2] / "docs" / "plugins.md"
BLOCK = re.compile(r"```python\n(class (\w+)\(Protocol\):\n.*?)```", re.DOTALL)


def declared_protocols() -> dict[str, str]:
    """Each protocol's source, decorators left out."""
    found = {}
    for name, value in vars(protocols).items():
        if isinstance(value, type) and Protocol in value.__mro__[1:] and value.__module__ == protocols.__name__:
            source = inspect.getsource(value)
            found[name] = "".join(line for line in source.splitlines(keepends=True) if not line.startswith("@"))
    return found


def documented_protocols(text: str) -> dict[str, str]:
    return {match.group(2): match.group(1) for match in BLOCK.finditer(text)}


def rewritten(text: str) -> str:
    declared = declared_protocols()
    return BLOCK.sub(lambda m: f"```python\n{declared.get(m.group(2), m.group(1))}```", text)


def test_every_protocol_is_documented_as_declared():
    documented = documented_protocols(PLUGINS_MD.read_text())
    declared = declared_protocols()
    assert sorted(documented) == sorted(declared)
    for name, source in declared.items():
        assert documented[name] == source, f"{name} drifted: run `python {Path(__file__).relative_to(Path.cwd())}`"


def test_the_check_catches_a_drifted_block():
    text = PLUGINS_MD.read_text()
    drifted = text.replace(
        "def rebuild(self, state: PyTree, descriptors: Array, evaluation: Evaluation)",
        "def rebuild(self, state: PyTree, descriptors: Array)",
    )
    assert drifted != text
    assert documented_protocols(drifted)["Container"] != declared_protocols()["Container"]
    assert documented_protocols(rewritten(drifted)) == declared_protocols()


if __name__ == "__main__":
    PLUGINS_MD.write_text(rewritten(PLUGINS_MD.read_text()))
    sys.exit(0)


def test_every_member_of_every_protocol_has_a_docstring_for_the_reference():
    # mkdocstrings leaves out a member without a docstring: the reference page would
    # not show what a plugin must implement.
    missing = []
    for name in declared_protocols():
        protocol = getattr(protocols, name)
        for member, value in vars(protocol).items():
            if member.startswith("_"):
                continue
            function = value.fget if isinstance(value, property) else value
            if callable(function) and not (inspect.getdoc(function) or "").strip():
                missing.append(f"{name}.{member}")
    assert not missing, f"protocol members without a docstring: {', '.join(missing)}"
