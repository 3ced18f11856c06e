"""No command-line flag is spelled outside cli/: the core, the studies, the plugins and
the tasks name a user's settings with ``aurora_core.errors.setting`` (`batch_size`),
and the CLI prints each as its flag (--batch-size)."""

from __future__ import annotations

import io
import re
import tokenize
from pathlib import Path

import pytest

from aurora_cli.app import as_flags
from aurora_core.errors import setting

ROOT = Path(__file__).resolve().parents[1]
OUTSIDE_THE_CLI = ("aurora_core", "aurora_studies", "plugins", "tasks", "examples")
# A string literal (any prefix, any quotes) that starts with a flag: "--out", f"--{key}".
FLAG_STRING = re.compile(r"""^[rRbBuUfF]*("{3}|'{3}|"|')--[a-z{]""")


def flag_strings(source: str) -> list[tuple[int, str]]:
    """The line and text of each string literal of ``source`` that starts with a flag."""
    return [
        (token.start[0], token.string)
        for token in tokenize.generate_tokens(io.StringIO(source).readline)
        if token.type == tokenize.STRING and FLAG_STRING.match(token.string)
    ]


@pytest.mark.parametrize("folder", OUTSIDE_THE_CLI)
def test_no_string_outside_the_cli_starts_with_a_flag(folder):
    files = sorted((ROOT / folder).rglob("*.py"))
    assert files, f"no Python files under {folder}/"
    found = {
        f"{path.relative_to(ROOT)}:{line}": text for path in files for line, text in flag_strings(path.read_text())
    }
    assert found == {}


def test_the_check_finds_a_planted_flag_string_in_each_form():
    planted = 'a = "--out"\nb = f"--{key}"\nc = "the --out flag"\nd = "---"\n'
    assert [line for line, _ in flag_strings(planted)] == [1, 2]


def test_the_cli_spells_each_named_setting_as_its_flag():
    message = f"{setting('batch_size')} must be a positive integer; {setting('options')} sim.x=1; `aurora run`"
    assert as_flags(message) == "--batch-size must be a positive integer; -o sim.x=1; `aurora run`"
