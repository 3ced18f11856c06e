"""How large an `aurora explore` page is, how long it takes to build, and how fast it
opens and plays in headless Chromium.

    python benchmarks/explore_page.py RUN_DIR [--sim brax] [--loads 5]

RUN_DIR is a finished run (the README's quick run: `aurora run --sim brax --descriptor
ae --task roll`). The page is built as `aurora explore` builds it; then the system's
Chromium (Playwright, offline) opens it ``--loads`` times. "Open" is from the start of
navigation to the page's script having drawn the grids; "first frame" is from a click
on the fittest cell to the viewer's first drawn frame of that episode.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from common import RESULTS, header, write

from aurora_core.host.registry import load_registry
from aurora_studies.explore import write_explorer


def browser_timings(page_path: Path, loads: int) -> dict:
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    opens, firsts = [], []
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(
            executable_path=chromium, args=["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
        )
        for _ in range(loads):
            context = browser.new_context(offline=True, viewport={"width": 1400, "height": 1100})
            page = context.new_page()
            start = time.perf_counter()
            page.goto(page_path.as_uri())
            page.wait_for_function("window.explorer && window.explorer.ready", timeout=60_000)
            opens.append(time.perf_counter() - start)
            cell = page.evaluate("""(() => { const c = explorer.data.containers[0], t = explorer.state.task;
                const f = c.fitness[t], w = explorer.data.tasks[t].width; let best = -1;
                f.forEach((v, i) => { if (v !== null && c.cells[t][i] >= 0 && (best < 0 || v > f[best])) best = i; });
                return [c.cells[t][best] % w, Math.floor(c.cells[t][best] / w)]; })()""")
            x, y = page.evaluate(f"explorer.cellCentre('left', {cell[0]}, {cell[1]})")
            drawn = page.evaluate("explorer.framesDrawn")
            start = time.perf_counter()
            page.mouse.click(x, y)
            page.wait_for_function(f"window.explorer.framesDrawn > {drawn}", timeout=60_000)
            firsts.append(time.perf_counter() - start)
            context.close()
        version = browser.version
        browser.close()
    return {
        "chromium": version,
        "loads": loads,
        "open_s": opens,
        "open_median_s": statistics.median(opens),
        "click_to_first_frame_median_s": statistics.median(firsts),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--sim", default=None)
    parser.add_argument("--loads", type=int, default=5)
    arguments = parser.parse_args()
    with tempfile.TemporaryDirectory() as directory:
        page = Path(directory) / "page.html"
        start = time.perf_counter()
        data = write_explorer(arguments.run_dir, page, load_registry(), arguments.sim)
        build_s = time.perf_counter() - start
        container = data["containers"][0]
        results = {
            **header(),
            "run_dir": str(arguments.run_dir),
            "policies": container["size"],
            "episodes": len(container["episodes"]),
            "build_s": build_s,
            "page_mb": page.stat().st_size / 1e6,
            "replay": data["replay"],
            **browser_timings(page, arguments.loads),
        }
    write(RESULTS / "explore_page.json", results)
    print(results)


if __name__ == "__main__":
    main()
