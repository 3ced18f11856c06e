"""Watching over long runs: a watchdog that says what a run has been waiting for when
it stalls, and the variable through which a run knows the process that started it."""

from __future__ import annotations

import faulthandler
import sys
import threading
import time
from contextlib import contextmanager

# Set for each run a sweep starts to the pid of the process that started it: a run whose
# parent is gone (a killed sweep worker) stops at the end of its current chunk, with a
# checkpoint, instead of writing its directory unseen (aurora_cli.running).
PARENT_PID_VARIABLE = "AURORA_SWEEP_PARENT_PID"


class Watchdog:
    """Warns on stderr, with every thread's stack, when one step exceeds ``warn_after_s``.

    The warning names the step (``waiting("iterations 10-20")``), repeats every
    ``warn_after_s`` while it lasts, and never kills the run: a slow step is not a hang.
    """

    def __init__(self, warn_after_s: float = 600.0, stream=None):
        self.warn_after_s = warn_after_s
        self.stream = stream or sys.stderr
        self._lock = threading.Lock()
        self._what: str | None = None
        self._since = 0.0
        self._stop = threading.Event()
        self.warnings: list[str] = []
        self._thread = threading.Thread(target=self._watch, name="aurora-watchdog", daemon=True)
        self._thread.start()

    @contextmanager
    def waiting(self, what: str):
        with self._lock:
            self._what, self._since = what, time.monotonic()
        try:
            yield
        finally:
            with self._lock:
                self._what = None

    def close(self) -> None:
        self._stop.set()
        self._thread.join()

    def _watch(self) -> None:
        poll = min(1.0, self.warn_after_s / 4)
        last_warned = 0.0
        while not self._stop.wait(poll):
            with self._lock:
                what, since = self._what, self._since
            if what is None:
                continue
            waited = time.monotonic() - since
            if waited >= self.warn_after_s and time.monotonic() - last_warned >= self.warn_after_s:
                last_warned = time.monotonic()
                message = f"watchdog: still waiting for {what} after {waited:.0f} s"
                self.warnings.append(message)
                print(message + " (stacks follow; see docs/hang.md)", file=self.stream, flush=True)
                faulthandler.dump_traceback(file=self.stream, all_threads=True)
