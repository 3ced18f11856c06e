"""Every Python block of docs/python-api.md, docs/quickstart.md, the README and docs/plugins.md
(but its protocol listings) runs, at tiny sizes.

The blocks are the docs' own text; SHRINK turns their sizes down (fewer iterations, a
smaller batch, 10-step episodes) and each of its replacements must still apply, so a
block cannot grow out of the test's reach unnoticed."""

import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FILES = ("docs/python-api.md", "docs/quickstart.md", "README.md", "docs/plugins.md")
TINY = {"sim": {"episode_steps": 10}, "encoder": {"max_epochs": 2}}
SHRINK = {
    "iterations=100": "iterations=4",
    "batch_size=64": "batch_size=8",
    "log_every=10": "log_every=2",
    'build_components(sim="mujoco", ': 'build_components(sim="mujoco", options=TINY, batch_size=8, target_size=20, ',
    'MujocoHexapod(amplitudes="original")': 'MujocoHexapod(amplitudes="original", episode_steps=10)',
    "ConvAutoEncoder(latent_dim=10)": "ConvAutoEncoder(latent_dim=10, max_epochs=2)",
    "target_size=1000": "target_size=20",
}


def blocks(name):
    """The file's Python blocks; a block that lists a protocol (tests/docs/test_protocol_docs.py) is not code to run."""
    text = (ROOT / name).read_text()
    return [block for block in re.findall(r"```python\n(.*?)```", text, re.DOTALL) if "(Protocol)" not in block]


def shrunk(code):
    for large, small in SHRINK.items():
        code = code.replace(large, small)
    return code


def test_every_replacement_still_applies():
    code = "".join(block for name in FILES for block in blocks(name))
    assert [large for large in SHRINK if large not in code] == []


def test_the_first_run_takes_at_most_ten_lines():
    first = blocks("docs/python-api.md")[0]
    assert len([line for line in first.splitlines() if line.strip()]) <= 10


@pytest.mark.slow
@pytest.mark.filterwarnings("error")  # aurora's own code warns of nothing on ordinary use
@pytest.mark.parametrize(("name", "index"), [(name, index) for name in FILES for index in range(len(blocks(name)))])
def test_the_block_runs(name, index, tiny_ae_run, tmp_path, monkeypatch):
    (tmp_path / "runs").mkdir()
    os.symlink(tiny_ae_run.run_dir, tmp_path / "runs" / "roll-ae")  # what the quickstart's run writes
    monkeypatch.chdir(tmp_path)
    exec(compile(shrunk(blocks(name)[index]), f"{name} block {index + 1}", "exec"), {"TINY": TINY})
