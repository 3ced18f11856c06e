import time

from aurora_core.runs.watchdog import Watchdog


def test_watchdog_names_what_it_waits_for(tmp_path):
    with open(tmp_path / "stderr.txt", "w+") as stream:
        watchdog = Watchdog(warn_after_s=0.2, stream=stream)
        with watchdog.waiting("iterations 11-20"):
            time.sleep(0.7)
        watchdog.close()
        stream.seek(0)
        text = stream.read()
    assert watchdog.warnings and "still waiting for iterations 11-20" in watchdog.warnings[0]
    assert "iterations 11-20" in text and "test_watchdog" in text  # the stacks follow


def test_watchdog_is_quiet_when_steps_are_quick(tmp_path):
    with open(tmp_path / "stderr.txt", "w") as stream:
        watchdog = Watchdog(warn_after_s=0.5, stream=stream)
        for _ in range(3):
            with watchdog.waiting("a quick step"):
                time.sleep(0.05)
        time.sleep(0.6)
        watchdog.close()
    assert watchdog.warnings == []
