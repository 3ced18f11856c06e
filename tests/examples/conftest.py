"""Install real packages into the test environment, and always uninstall them."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def pip(*args):
    subprocess.run([sys.executable, "-m", "pip", "--disable-pip-version-check", "-q", *args], check=True, timeout=240)


@pytest.fixture
def install_package(tmp_path):
    installed = []

    def install(source: Path, distribution: str):
        # Build from a copy so the tree gains no build/ or egg-info folders.
        copy = tmp_path / source.name
        shutil.copytree(source, copy)
        pip("install", "--no-deps", "--no-build-isolation", str(copy))
        installed.append(distribution)

    yield install
    for distribution in installed:
        pip("uninstall", "-y", distribution)


def uninstall(distribution):
    pip("uninstall", "-y", distribution)
