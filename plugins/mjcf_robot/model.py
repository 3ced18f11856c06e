"""A robot from its own MJCF file: what aurora reads off the model before any rollout.

The file is loaded as a ``mujoco.MjSpec``. aurora adds a ``contact`` sensor per foot,
against the world body, so that ``mujoco.rollout`` returns whether each foot touches the
floor (or anything fixed to the world) at every physics step. MuJoCo computes sensors
at the start of a step, from the state before it, so a contact is the state's one
physics step earlier; the root's pose, read from the state itself, has no such lag.

Every check raises a ConfigError of one line that names the file and the fix, before
anything compiles.
"""

# mujoco's compiled bindings ship without complete type stubs.
# pyright: reportAttributeAccessIssue=false

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aurora_core.plugin_api import ConfigError, did_you_mean

# A robot's own joints: what the controller reads and the encoder sees.
JOINT_FREE, JOINT_BALL, JOINT_SLIDE, JOINT_HINGE = 0, 1, 2, 3  # mujoco.mjtJoint
QPOS_WIDTH = {JOINT_FREE: 7, JOINT_BALL: 4, JOINT_SLIDE: 1, JOINT_HINGE: 1}
QVEL_WIDTH = {JOINT_FREE: 6, JOINT_BALL: 3, JOINT_SLIDE: 1, JOINT_HINGE: 1}
# Feet found by themselves: the robot's bodies that touch the floor after this long at
# rest (every actuator at the centre of its range), from the model's initial pose.
SETTLING_SECONDS = 1.0


@dataclass(frozen=True)
class RobotModel:
    """The compiled model with aurora's sensors, and where its parts are in the state.

    ``joint_qpos`` and ``joint_qvel`` index the robot's own joints (those of the root
    body's subtree, the root's own left out) in qpos and qvel; ``feet`` are body names;
    ``free_root_qpos`` is where the root's free joint is in qpos (its pose, as it is),
    or None for a root carried by other joints, whose pose forward kinematics gives.
    """

    path: Path
    model: object  # mujoco.MjModel, with aurora's contact sensors
    plain_model: object  # mujoco.MjModel, as the file has it (mjx has no contact sensors)
    root: str
    feet: tuple[str, ...]
    joint_names: tuple[str, ...]
    joint_qpos: tuple[int, ...]
    joint_qvel: tuple[int, ...]
    control_centre: tuple[float, ...]
    control_half_range: tuple[float, ...]
    root_body: int
    free_root_qpos: int | None


def _body_names(spec) -> list[str]:
    return [body.name for body in spec.bodies]


def _name_unnamed_bodies(spec) -> None:
    """Give every unnamed body a name (``body_3``: its index), so sensors can name it
    and errors and ``sim.feet`` can refer to it."""
    for index, body in enumerate(spec.bodies):
        if not body.name:
            body.name = f"body_{index}"


def _load_spec(path: Path):
    import mujoco

    if not path.is_file():
        raise ConfigError(f"sim.model {str(path)!r}: no such file; pass the path of a robot's MJCF file (.xml)")
    try:
        spec = mujoco.MjSpec.from_file(str(path))
        spec.compile()
    except ValueError as error:
        reason = " ".join(str(error).split())
        raise ConfigError(
            f"sim.model {str(path)!r}: MuJoCo cannot load it ({reason}); pass a valid MJCF file"
        ) from None
    _name_unnamed_bodies(spec)
    return spec


def _default_root(model, path: Path) -> str:
    """The first body with a free joint; else the first child of the world with a joint."""
    for joint in range(model.njnt):
        if model.jnt_type[joint] == JOINT_FREE:
            return model.body(model.jnt_bodyid[joint]).name
    for body in range(1, model.nbody):
        if model.body_parentid[body] == 0 and model.body_jntnum[body] > 0:
            return model.body(body).name
    raise ConfigError(
        f"sim.model {str(path)!r} has no body that moves in the world (no free joint, and no child of the "
        "worldbody with a joint): give the robot's root body a <freejoint/>, or name it with -o sim.root=BODY"
    )


def _subtree(model, root: int) -> list[int]:
    """The root's body and every body below it, in model order."""
    inside = {root}
    for body in range(root + 1, model.nbody):
        if model.body_parentid[body] in inside:
            inside.add(body)
    return sorted(inside)


def _contact_sensor(spec, body: str) -> None:
    import mujoco

    sensor = spec.add_sensor()
    sensor.name = f"aurora_contact_{body}"
    sensor.type = mujoco.mjtSensor.mjSENS_CONTACT
    sensor.objtype, sensor.objname = mujoco.mjtObj.mjOBJ_BODY, body
    sensor.reftype, sensor.refname = mujoco.mjtObj.mjOBJ_BODY, "world"
    sensor.intprm[0], sensor.intprm[1], sensor.intprm[2] = 1, 0, 1  # data "found", no reduction, one contact


def _compiled(spec, feet: tuple[str, ...]):
    """A copy of ``spec`` with a contact sensor per foot, compiled."""
    spec = spec.copy()
    for foot in feet:
        _contact_sensor(spec, foot)
    return spec.compile()


def _settled_feet(spec, candidates: list[str], centre: np.ndarray) -> tuple[str, ...]:
    """The candidate bodies that touch the world after SETTLING_SECONDS at rest."""
    import mujoco

    model = _compiled(spec, tuple(candidates))
    data = mujoco.MjData(model)
    data.ctrl[:] = centre
    for _ in range(max(1, round(SETTLING_SECONDS / model.opt.timestep))):
        mujoco.mj_step(model, data)
    touching = data.sensordata[contact_addresses(model, tuple(candidates))] > 0
    return tuple(body for body, touches in zip(candidates, touching, strict=True) if touches)


def contact_addresses(model, feet: tuple[str, ...]) -> list[int]:
    """Where each foot's contact sensor is in sensordata."""
    return [int(model.sensor(f"aurora_contact_{foot}").adr[0]) for foot in feet]


@functools.cache
def load_robot(path: str, root: str | None, feet: tuple[str, ...] | None) -> RobotModel:
    """The robot of the MJCF file at ``path``, checked, with aurora's sensors."""
    file = Path(path).expanduser()
    spec = _load_spec(file)
    plain = spec.compile()
    bodies = _body_names(spec)
    if plain.nu == 0:
        raise ConfigError(
            f"sim.model {str(file)!r} has no actuators: aurora drives a robot through its model's own "
            "<actuator> elements; add a motor or position actuator for each joint to control"
        )
    if root is None:
        root = _default_root(plain, file)
    elif root not in bodies[1:]:
        raise ConfigError(
            f"sim.root {root!r}{did_you_mean(root, bodies[1:])} is no body of {str(file)!r}; "
            f"its bodies: {', '.join(bodies[1:])}"
        )
    root_id = bodies.index(root)
    robot_bodies = _subtree(plain, root_id)
    limited = plain.actuator_ctrllimited.astype(bool)
    if not limited.all():
        unlimited = [plain.actuator(i).name or f"actuator {i}" for i in np.flatnonzero(~limited)]
        raise ConfigError(
            f"sim.model {str(file)!r}: actuators {', '.join(unlimited)} have no ctrlrange; aurora scales its "
            'controller to each actuator\'s range: give each ctrlrange="LOW HIGH"'
        )
    low, high = plain.actuator_ctrlrange[:, 0], plain.actuator_ctrlrange[:, 1]
    centre, half_range = (low + high) / 2, (high - low) / 2
    names = [bodies[b] for b in robot_bodies]
    if feet is None:
        found = _settled_feet(spec, names, centre)
    else:
        unknown = [foot for foot in feet if foot not in names]
        if unknown:
            raise ConfigError(
                f"sim.feet names {', '.join(map(repr, unknown))}{did_you_mean(unknown[0], names)}, which is no "
                f"body of the robot in "
                f"{str(file)!r}; its bodies: {', '.join(names)}"
            )
        found = tuple(feet)
    joints = [j for j in range(plain.njnt) if plain.jnt_bodyid[j] in robot_bodies and plain.jnt_bodyid[j] != root_id]
    qpos = [plain.jnt_qposadr[j] + k for j in joints for k in range(QPOS_WIDTH[int(plain.jnt_type[j])])]
    qvel = [plain.jnt_dofadr[j] + k for j in joints for k in range(QVEL_WIDTH[int(plain.jnt_type[j])])]
    root_joints = [j for j in range(plain.njnt) if plain.jnt_bodyid[j] == root_id]
    free = len(root_joints) == 1 and plain.jnt_type[root_joints[0]] == JOINT_FREE
    return RobotModel(
        path=file,
        model=_compiled(spec, found),
        plain_model=plain,
        root=root,
        feet=found,
        joint_names=tuple(plain.joint(j).name or f"joint_{j}" for j in joints),
        joint_qpos=tuple(int(i) for i in qpos),
        joint_qvel=tuple(int(i) for i in qvel),
        control_centre=tuple(float(c) for c in centre),
        control_half_range=tuple(float(h) for h in half_range),
        root_body=root_id,
        free_root_qpos=int(plain.jnt_qposadr[root_joints[0]]) if free else None,
    )
