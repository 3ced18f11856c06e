"""The three QD tasks of the paper (installed as ``aurora_tasks``)."""

from aurora_core import hookimpl


@hookimpl
def register_task(registry):
    registry.add("nav", "aurora_tasks.nav:NavigationTask", summary="Final (x, y); fitness: orientation error")
    registry.add("forw", "aurora_tasks.forw:ForwardTask", summary="Duty factor of each foot; fitness: final x")
    registry.add("roll", "aurora_tasks.roll:HalfRollTask", summary="Final (yaw, roll); fitness: -|pitch + pi/2|")
