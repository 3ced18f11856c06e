"""What aurora reads off a robot's MJCF file, and the one-line refusals of a bad one."""

# mujoco's compiled bindings ship without complete type stubs; forw's legs are its own.
# pyright: reportAttributeAccessIssue=false

import mujoco
import numpy as np
import pytest

from aurora_core.errors import ConfigError
from aurora_plugins.mjcf_robot.model import load_robot
from aurora_plugins.mujoco_hexapod.factory import mujoco as mujoco_simulator


def test_the_ant_is_read_from_gymnasium_s_own_file(ant_xml):
    robot = load_robot(ant_xml, None, None)
    assert robot.root == "torso"
    assert robot.joint_names == ("hip_1", "ankle_1", "hip_2", "ankle_2", "hip_3", "ankle_3", "hip_4", "ankle_4")
    # Its lower legs have no names in the file: they are named by index.
    assert robot.feet == ("body_4", "body_7", "body_10", "body_13")
    simulator = mujoco_simulator(model=ant_xml)
    assert simulator.action_scale == (1.0,) * 8  # ctrlrange -1 1 of every motor
    assert simulator.substeps == 2  # the file's timestep is 0.01 s; the control period 0.02 s
    assert simulator.controller_input_size == 16
    assert simulator.observation_shape == (30, 8 + 6)


def test_the_feet_found_at_rest_are_the_bodies_mujoco_reports_touching_the_floor(ant_xml, quadruped_xml):
    for path in (ant_xml, quadruped_xml):
        robot = load_robot(path, None, None)
        spec = mujoco.MjSpec.from_file(path)
        model = spec.compile()
        data = mujoco.MjData(model)
        data.ctrl[:] = robot.control_centre
        for _ in range(round(1.0 / model.opt.timestep)):
            mujoco.mj_step(model, data)
        floor = {0}
        touching = set()
        for contact in data.contact[: data.ncon]:
            bodies = {int(model.geom_bodyid[contact.geom1]), int(model.geom_bodyid[contact.geom2])}
            if bodies & floor:
                touching |= bodies - floor
        names = {model.body(b).name or f"body_{b}" for b in touching}
        assert set(robot.feet) == names


def test_a_second_free_body_is_not_part_of_the_robot(quadruped_xml):
    robot = load_robot(quadruped_xml, None, None)
    assert robot.root == "torso"
    assert robot.feet == ("toe_front_left", "toe_front_right", "toe_back_right", "toe_back_left")
    assert len(robot.joint_qpos) == 16  # 4 legs of 4 hinges; the ball's free joint is not the robot's
    assert robot.model.nu == 12


def test_a_planar_robot_s_root_joints_are_its_pose_not_its_inputs(walker_xml):
    robot = load_robot(walker_xml, None, None)
    assert robot.root == "torso"
    assert not {"rootz", "rootx", "rooty"} & set(robot.joint_names)
    assert robot.feet == ("right_foot", "left_foot")


def test_named_feet_and_root_are_used_as_given(ant_xml):
    robot = load_robot(ant_xml, "torso", ("body_4", "body_10"))
    assert robot.feet == ("body_4", "body_10")


NO_ACTUATORS = '<mujoco><worldbody><body name="b"><freejoint/><geom size="0.1"/></body></worldbody></mujoco>'
UNLIMITED = (
    '<mujoco><worldbody><body name="b"><freejoint/><geom size="0.1"/><body name="arm"><joint name="j"/>'
    '<geom size="0.05"/></body></body></worldbody><actuator><motor joint="j"/></actuator></mujoco>'
)
NOTHING_MOVES = (
    '<mujoco><worldbody><body name="b"><geom size="0.1"/><site name="s"/></body></worldbody>'
    '<actuator><motor site="s" ctrlrange="-1 1"/></actuator></mujoco>'
)


@pytest.mark.parametrize(
    ("text", "options", "says"),
    [
        (None, {}, "no such file; pass the path of a robot's MJCF file"),
        ("<mujoco><worldbody>", {}, "MuJoCo cannot load it (XML parse error"),
        (NO_ACTUATORS, {}, "has no actuators: aurora drives a robot through its model's own <actuator> elements"),
        (UNLIMITED, {}, "actuators actuator 0 have no ctrlrange"),
        (NOTHING_MOVES, {}, "has no body that moves in the world"),
        ("ANT", {"root": "torsoo"}, "sim.root 'torsoo' (did you mean 'torso'?) is no body of"),
        ("ANT", {"feet": ("foot",)}, "sim.feet names 'foot'"),
        ("ANT", {"amplitudes": "original"}, "option sim.amplitudes applies to the pexod hexapod"),
    ],
    ids=[
        "missing",
        "unparsable",
        "no actuators",
        "no ctrlrange",
        "no root",
        "unknown root",
        "unknown foot",
        "hexapod option",
    ],
)
def test_a_bad_model_is_refused_in_one_line_naming_the_file_and_the_fix(tmp_path, ant_xml, text, options, says):
    if text == "ANT":
        path = ant_xml
    else:
        path = str(tmp_path / "robot.xml")
        if text is not None:
            (tmp_path / "robot.xml").write_text(text)
    with pytest.raises(ConfigError) as refused:
        mujoco_simulator(model=path, **options)
    message = str(refused.value)
    assert says in message and "\n" not in message
    assert path in message or "sim.amplitudes" in message


def test_the_hexapod_refuses_an_option_of_a_robot_file():
    with pytest.raises(ConfigError, match="sim.feet applies to a robot from its own file"):
        mujoco_simulator(feet=("a",))


def test_a_cylinder_and_an_ellipsoid_keep_their_sizes_and_a_mesh_takes_its_bounding_box(tmp_path):
    from aurora_plugins.hexapod.shapes import _half_sizes

    path = tmp_path / "shapes.xml"
    path.write_text(
        '<mujoco><asset><mesh name="m" vertex="0 0 0  0.2 0 0  0 0.4 0  0 0 0.6"/></asset><worldbody>'
        '<body name="b"><freejoint/><geom type="cylinder" size="0.1 0.3"/><geom type="ellipsoid" size="0.1 0.2 0.3"/>'
        '<geom type="mesh" mesh="m"/></body></worldbody></mujoco>'
    )
    model = mujoco.MjModel.from_xml_path(str(path))
    chosen = np.arange(3)
    half = _half_sizes(model, chosen, np.asarray(model.geom_type), np.asarray(model.geom_size))
    np.testing.assert_allclose(half[0][:2], (0.1, 0.3))  # radius, half-length
    np.testing.assert_allclose(half[1], (0.1, 0.2, 0.3))
    np.testing.assert_allclose(half[2], model.geom_aabb[2, 3:])
