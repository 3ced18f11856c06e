"""How `aurora run` stops: the first signal at the end of the current chunk, a second at
once, and a run a sweep started also when that sweep process is gone."""

import io
import os
import signal
import time

import pytest
from rich.console import Console

from aurora_cli.running import StopOnSignal
from aurora_core.runs.watchdog import PARENT_PID_VARIABLE


@pytest.fixture
def handlers():
    """Put back the signal handlers that StopOnSignal replaces."""
    saved = {number: signal.getsignal(number) for number in (signal.SIGINT, signal.SIGTERM)}
    yield
    for number, handler in saved.items():
        signal.signal(number, handler)


def wait_for_the_handler():
    time.sleep(0.05)  # Python runs a signal's handler between two bytecodes of the main thread


def test_the_first_signal_asks_for_a_stop_and_a_second_stops_at_once(handlers, monkeypatch):
    monkeypatch.delenv(PARENT_PID_VARIABLE, raising=False)
    said = io.StringIO()
    stop = StopOnSignal(Console(file=said))
    assert not stop()
    os.kill(os.getpid(), signal.SIGTERM)
    wait_for_the_handler()
    assert stop() and "stopping after the current iterations" in said.getvalue()
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        wait_for_the_handler()


def test_a_run_whose_sweep_process_is_gone_asks_for_a_stop(handlers, monkeypatch):
    monkeypatch.setenv(PARENT_PID_VARIABLE, str(os.getppid()))
    assert not StopOnSignal(Console(file=io.StringIO()))()
    said = io.StringIO()
    monkeypatch.setenv(PARENT_PID_VARIABLE, str(os.getppid() + 100_000))  # not this process's parent
    assert StopOnSignal(Console(file=said))()
    assert "that started this run is gone" in " ".join(said.getvalue().split())
