"""Entry-point loading, tested with real installed packages."""

import json

import jax
import pytest

from aurora_core.host.registry import load_registry
from aurora_core.runs import rundir
from aurora_core.testing import check_encoder
from tests.helpers import aurora

from .conftest import ROOT


def plugins_list_json():
    result = aurora("plugins", "list", "--json", timeout=120, warnings_as_errors=True)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def encoders(listing):
    return {(c["name"], c["distribution"]) for c in listing["components"] if c["kind"] == "encoder"}


@pytest.mark.slow
def test_pca_example_appears_after_install_and_disappears_after_uninstall(install_package, tmp_path):
    assert ("pca", "aurora-pca-encoder") not in encoders(plugins_list_json())
    install_package.install(ROOT / "examples" / "aurora-pca-encoder", "aurora-pca-encoder")
    assert ("pca", "aurora-pca-encoder") in encoders(plugins_list_json())
    entry = load_registry().get("encoder", "pca")
    assert entry.provider.distribution == "aurora-pca-encoder"
    encoder = load_registry().create("encoder", "pca", latent_dim=3)
    assert type(encoder).__name__ == "PCAEncoder"
    check_encoder(encoder, jax.random.normal(jax.random.PRNGKey(0), (32, 30, 18)))
    run_with_pca(tmp_path)  # the same folder install_package built in: one per test
    install_package.uninstall("aurora-pca-encoder")
    assert ("pca", "aurora-pca-encoder") not in encoders(plugins_list_json())


def run_with_pca(tmp_path):
    """A tiny AURORA run whose descriptor is the third-party PCA encoder's latent code."""
    config = tmp_path / "tiny.toml"
    config.write_text(
        "iterations = 12\nbatch_size = 8\nlog_every = 5\ntarget_size = 20\nlatent_dim = 4\n"
        "[options.sim]\nepisode_steps = 10\n"
    )
    out = tmp_path / "pca-run"
    result = aurora(
        *("run", "--config", str(config), "--sim", "mujoco", "--descriptor", "ae", "--encoder", "pca"),
        *("--out", str(out)),
        warnings_as_errors=True,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    assert rundir.read_archive(out)["descriptor"].shape[1] == 4
    assert rundir.read_config(out)["components"]["encoder"]["distribution"] == "aurora-pca-encoder"
    assert any("encoder_loss" in record for record in rundir.read_metrics(out))


def test_plugin_whose_import_raises_is_listed_as_broken(install_package):
    install_package.install(ROOT / "tests" / "data" / "broken-plugin", "aurora-broken-plugin")
    listing = plugins_list_json()
    broken = {b["plugin"]: b for b in listing["broken"]}
    assert "this plugin is broken on purpose" in broken["broken"]["error"]
    assert broken["broken"]["distribution"] == "aurora-broken-plugin"
    assert ("unstructured", "aurora-qd") in {(c["name"], c["distribution"]) for c in listing["components"]}
    table = aurora("plugins", "list", timeout=120, warnings_as_errors=True)
    assert table.returncode == 0
    assert "broken" in table.stdout and "ImportError" in table.stdout
