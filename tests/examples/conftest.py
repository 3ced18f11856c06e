"""Install real packages where only the installing test can see them.

Each package goes into a folder of its own (``pip install --target``), put on
``sys.path`` for this process and on ``PYTHONPATH`` for the commands it runs, and
taken off again after. Nothing is installed into the shared environment, so tests
running beside it in other processes (``pytest -n 2``) never meet these plugins."""

import contextlib
import importlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def pip(*args):
    subprocess.run([sys.executable, "-m", "pip", "--disable-pip-version-check", "-q", *args], check=True, timeout=240)


class PrivateSites:
    """Packages installed each into its own folder, seen by this process and its children."""

    def __init__(self, root: Path, patch: pytest.MonkeyPatch):
        self.root, self.patch, self.sites = root, patch, {}
        self.original_path = os.environ.get("PYTHONPATH")

    def install(self, source: Path, distribution: str) -> None:
        # Build from a copy so the tree gains no build/ or egg-info folders.
        copy = self.root / "sources" / source.name
        shutil.copytree(source, copy)
        site = self.root / f"site-{distribution}"
        pip("install", "--no-deps", "--no-build-isolation", "--target", str(site), str(copy))
        self.sites[distribution] = site
        sys.path.insert(0, str(site))
        self._expose()

    def uninstall(self, distribution: str) -> None:
        site = self.sites.pop(distribution)
        with contextlib.suppress(ValueError):
            sys.path.remove(str(site))
        for name, module in list(sys.modules.items()):
            if str(getattr(module, "__file__", None) or "").startswith(str(site)):
                del sys.modules[name]
        shutil.rmtree(site)
        self._expose()

    def close(self) -> None:
        for distribution in list(self.sites):
            self.uninstall(distribution)

    def _expose(self) -> None:
        paths = [str(site) for site in self.sites.values()]
        if self.original_path:
            paths.append(self.original_path)
        if paths:
            self.patch.setenv("PYTHONPATH", os.pathsep.join(paths))
        else:
            self.patch.delenv("PYTHONPATH", raising=False)
        importlib.invalidate_caches()


@contextlib.contextmanager
def private_sites(root: Path):
    with pytest.MonkeyPatch.context() as patch:
        sites = PrivateSites(root, patch)
        try:
            yield sites
        finally:
            sites.close()


@pytest.fixture
def install_package(tmp_path):
    with private_sites(tmp_path / "installed") as sites:
        yield sites
