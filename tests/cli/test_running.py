"""How `aurora run` stops: the first signal at the end of the current chunk, a second at
once, and a run a sweep started also when that sweep process is gone."""

import io
import os
import signal
from types import SimpleNamespace

import pytest
from rich.console import Console

from aurora_cli import running
from aurora_cli.running import StopOnSignal
from aurora_core.assembly.config import resolve_config
from aurora_core.host.registry import Registry
from aurora_core.runs.watchdog import PARENT_PID_VARIABLE
from tests.helpers import signal_self


def test_the_first_signal_asks_for_a_stop_and_a_second_stops_at_once(signal_handlers, monkeypatch):
    monkeypatch.delenv(PARENT_PID_VARIABLE, raising=False)
    said = io.StringIO()
    stop = StopOnSignal(Console(file=said))
    assert not stop()
    signal_self(signal.SIGTERM)
    assert stop() and "stopping after the current iterations" in said.getvalue()
    assert not stop.at_once
    with pytest.raises(KeyboardInterrupt):
        signal_self(signal.SIGINT)
    assert stop.at_once


def test_a_run_whose_sweep_process_is_gone_asks_for_a_stop(signal_handlers, monkeypatch):
    monkeypatch.setenv(PARENT_PID_VARIABLE, str(os.getppid()))
    assert not StopOnSignal(Console(file=io.StringIO()))()
    said = io.StringIO()
    monkeypatch.setenv(PARENT_PID_VARIABLE, str(os.getppid() + 100_000))  # not this process's parent
    assert StopOnSignal(Console(file=said))()
    assert "that started this run is gone" in " ".join(said.getvalue().split())


@pytest.mark.parametrize("signals, left_at_once", [(1, []), (2, [130])])
def test_a_run_stopped_at_once_leaves_without_waiting_for_its_chunk(
    signal_handlers, monkeypatch, tmp_path, signals, left_at_once
):
    """A run stopped by a second signal ends its process at once (its run saved), since
    the interpreter's own exit would wait for the chunk still in flight; one stopped
    between chunks exits as usual."""
    monkeypatch.delenv(PARENT_PID_VARIABLE, raising=False)
    monkeypatch.setattr(running, "assemble", lambda config, registry: SimpleNamespace(skipped=[]))
    monkeypatch.setattr(running, "build_reporters", lambda config, registry: [])
    monkeypatch.setattr(running, "reporter_owners", lambda config, registry: [])
    left = []
    monkeypatch.setattr(running, "leave_at_once", left.append)

    def signalled_run(*args, **kwargs):
        for _ in range(signals):
            signal_self(signal.SIGTERM)  # the second raises KeyboardInterrupt here
        raise KeyboardInterrupt  # what the driver raises where a first signal's stop is due

    monkeypatch.setattr(running, "run", signalled_run)
    with pytest.raises(SystemExit) as exit:
        running.run_from_terminal(resolve_config(None, {"out": str(tmp_path / "run")}), registry=Registry())
    assert exit.value.code == 130
    assert left == left_at_once


def test_leaving_on_signal_says_why_leaves_at_once_and_puts_the_handlers_back(signal_handlers, monkeypatch, capsys):
    before = signal.getsignal(signal.SIGINT)
    left = []

    def leave_at_once(code):
        left.append(code)
        raise SystemExit(code)  # as the process would end

    monkeypatch.setattr(running, "leave_at_once", leave_at_once)
    with pytest.raises(SystemExit), running.leaving_on_signal("interrupted: nothing is written"):
        signal_self(signal.SIGINT)
    assert left == [130]
    assert capsys.readouterr().err == "interrupted: nothing is written\n"
    assert signal.getsignal(signal.SIGINT) is before


def test_a_signal_while_the_run_is_assembled_leaves_at_once_writing_nothing(
    signal_handlers, monkeypatch, tmp_path, capsys
):
    def signalled_assembly(config, registry):
        signal_self(signal.SIGINT)
        raise AssertionError("the signal did not end the command")

    def leave_at_once(code):
        raise SystemExit(code)  # as the process would end

    monkeypatch.setattr(running, "assemble", signalled_assembly)
    monkeypatch.setattr(running, "leave_at_once", leave_at_once)
    out = tmp_path / "run"
    with pytest.raises(SystemExit) as exit:
        running.run_from_terminal(resolve_config(None, {"out": str(out)}), registry=Registry())
    assert exit.value.code == 130
    assert "interrupted before the run started: nothing is written" in capsys.readouterr().err
    assert not out.exists()
