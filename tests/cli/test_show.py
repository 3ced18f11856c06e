"""aurora show: a policy's episode as an interactive HTML page, and its errors."""

import base64
import json
import re
import zlib

import numpy as np
import pytest
from typer.testing import CliRunner

from aurora_cli.app import app

runner = CliRunner()


@pytest.fixture
def genotype_file(tmp_path):
    path = tmp_path / "genotypes.npy"
    np.save(path, np.random.default_rng(0).uniform(size=(3, 308)).astype(np.float32))
    return path


@pytest.mark.slow
def test_show_renders_a_genotype_file_to_html(genotype_file, tmp_path):
    out = tmp_path / "policy.html"
    result = runner.invoke(app, ["show", str(genotype_file), "--index", "2", "--out", str(out)])
    assert result.exit_code == 0, result.output
    page = out.read_text()
    assert "Brax visualizer" in page
    encoded = max(re.findall(r"[A-Za-z0-9+/=]{1000,}", page), key=len)
    scene = json.loads(zlib.decompress(base64.b64decode(encoded)))
    assert "front_right_tibia" in scene["link_names"]
    assert len(scene["states"]["x"]) == 150  # one frame per control step


def test_show_rejects_an_index_out_of_range(genotype_file, tmp_path):
    result = runner.invoke(app, ["show", str(genotype_file), "--index", "7", "--out", str(tmp_path / "x.html")])
    assert result.exit_code == 2
    assert "out of range" in result.output and "0-2" in result.output


def test_show_never_overwrites(genotype_file, tmp_path):
    out = tmp_path / "exists.html"
    out.write_text("keep me")
    result = runner.invoke(app, ["show", str(genotype_file), "--out", str(out)])
    assert result.exit_code == 2 and out.read_text() == "keep me"


def test_show_best_needs_a_run_directory(genotype_file, tmp_path):
    result = runner.invoke(app, ["show", str(genotype_file), "--best", "--out", str(tmp_path / "y.html")])
    assert result.exit_code == 2 and "needs a run directory" in result.output


def test_show_rejects_what_is_not_a_run(tmp_path):
    result = runner.invoke(app, ["show", str(tmp_path), "--out", str(tmp_path / "z.html")])
    assert result.exit_code == 2 and "not a run directory" in result.output
