"""mujoco.rollout's thread pool as the host callbacks of the MuJoCo simulators share it
(the pexod hexapod's and any MJCF robot's)."""

# mujoco's compiled bindings ship without complete type stubs.
# pyright: reportAttributeAccessIssue=false

from __future__ import annotations

import atexit
import threading


class RolloutPool:
    """A persistent mujoco.rollout pool of ``threads`` threads (``runner``) and ``datas``
    MjData of ``model``, closed at exit. ``lock`` is held for each physics call.

    Devices evaluating their shards of a batch call the physics at the same time, from
    their own threads. They share the pool's MjData, which already use every core, so
    the calls take turns: two at once corrupted the heap.
    """

    def __init__(self, model, threads: int, datas: int):
        import mujoco
        from mujoco import rollout

        self.runner = rollout.Rollout(nthread=threads)
        self.datas = [mujoco.MjData(model) for _ in range(datas)]
        self.lock = threading.Lock()
        atexit.register(self.runner.close)
