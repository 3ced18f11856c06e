"""A self-contained HTML page of an episode in the Brax viewer: every script inlined,
no network request (a Content-Security-Policy forbids them), so it plays offline and
behind a lab's firewall.

The modules reach each other through an import map whose entries are data: URLs.
A data: URL cannot resolve a relative import, so the viewer's ``./animator.js`` and
the like are renamed to bare names of the map.
"""

from __future__ import annotations

import base64
import html
import json
import re
import zlib
from importlib import resources

from aurora_core.plugin_api import CONTENT_SECURITY_POLICY

BRAX_MODULES = ("animator", "selector", "system")


def _bundled(name: str) -> str:
    return (resources.files("aurora_plugins.brax_hexapod") / "viewer" / name).read_text()


def _brax_script(name: str) -> str:
    """One of the viewer's scripts from the installed brax, its relative imports made bare."""
    source = (resources.files("brax") / "visualizer" / "js" / f"{name}.js").read_text()
    return re.sub(r"""from\s+(['"])\./([a-z]+)\.js\1""", r"from 'brax-\2'", source)


def _data_url(source: str) -> str:
    return "data:text/javascript;base64," + base64.b64encode(source.encode()).decode("ascii")


# Where the camera starts, relative to the robot's start, and how far it follows it (m):
# Brax's own viewer opens 10 m away, where the 0.3 m hexapod is a few dozen pixels.
CAMERA_START, FOLLOW_DISTANCE = (0.9, -0.9, 0.55), 1.3


def episode_page(system_json: str, frame_dt: float, title: str = "aurora show") -> str:
    """The page for ``system_json``, what ``brax.io.json.dumps(sys, states)`` returns,
    with states ``frame_dt`` seconds apart (brax's viewer would play them one physics
    step apart)."""
    imports = {
        "three": _data_url(_bundled("three.module.js")),
        "three/addons/controls/OrbitControls.js": _data_url(_bundled("OrbitControls.js")),
        "lilgui": _data_url(_bundled("lil-gui.esm.min.js")),
        "viewer": _data_url(_brax_script("viewer")),
        **{f"brax-{name}": _data_url(_brax_script(name)) for name in BRAX_MODULES},
    }
    system = base64.b64encode(zlib.compress(system_json.encode())).decode("ascii")
    return f"""<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="{CONTENT_SECURITY_POLICY}">
<title>{html.escape(title)}</title>
<link rel="icon" href="data:,">
<style>
  body {{ margin: 0; padding: 0; }}
  #brax-viewer {{ height: 100vh; width: 100vw; overflow: hidden; }}
</style>
<script>{_bundled("es-module-shims.js")}</script>
<script type="importmap">{json.dumps({"imports": imports})}</script>
<script>{_bundled("pako.min.js")}</script>
<script>
  var system = JSON.parse(new TextDecoder("utf-8").decode(
    pako.inflate(Uint8Array.from(atob("{system}"), function (c) {{ return c.charCodeAt(0); }}))));
  system.opt.timestep = {frame_dt!r};
</script>
</head>
<body>
<div id="brax-viewer"></div>
<script type="module">
  import {{Viewer}} from 'viewer';
  window.viewer = new Viewer(document.getElementById("brax-viewer"), system);
  window.viewer.camera.position.set({", ".join(map(str, CAMERA_START))});
  window.viewer.camera.followDistance = {FOLLOW_DISTANCE};
  window.viewer.controls.target.set(0, 0, 0.1);
</script>
</body>
</html>
"""
