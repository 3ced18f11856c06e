<!-- A small robot of the solids a file may have beyond the hexapod's capsules, spheres
     and boxes: an ellipsoid torso with a mesh on its back, and two cylinder legs. -->
<mujoco model="solids">
  <asset>
    <mesh name="wedge" vertex="-0.05 -0.03 0  0.05 -0.03 0  0 0.03 0  0 0 0.04"/>
  </asset>
  <worldbody>
    <geom type="plane" size="2 2 0.1"/>
    <body name="torso" pos="0 0 0.13">
      <freejoint/>
      <geom type="ellipsoid" size="0.1 0.06 0.03"/>
      <geom type="mesh" mesh="wedge" pos="0 0 0.03"/>
      <body name="left" pos="0 0.08 0">
        <joint name="left_hip" type="hinge" axis="0 1 0"/>
        <geom type="cylinder" size="0.02 0.05" pos="0 0 -0.05"/>
      </body>
      <body name="right" pos="0 -0.08 0">
        <joint name="right_hip" type="hinge" axis="0 1 0"/>
        <geom type="cylinder" size="0.02 0.05" pos="0 0 -0.05"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="left_hip" ctrlrange="-1 1"/>
    <motor joint="right_hip" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
