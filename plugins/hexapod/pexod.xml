<!-- The "pexod" hexapod of the AURORA experiments, rebuilt from the dimensions of its
public URDF (see docs/robot.md). Generated once by hand; edit it here directly.
The foot sites and their position sensors are for the mujoco simulator; Brax ignores them. -->
<mujoco model="pexod">
  <compiler angle="radian"/>
  <option timestep="0.005" iterations="4" ls_iterations="6"/>
  <default>
    <joint damping="0.05" armature="0.005" limited="true"/>
    <geom friction="1.0 0.005 0.0001" condim="3" solref="0.01 1"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" contype="0" conaffinity="1"/>
    <body name="torso" pos="0 0 0.15">
      <freejoint name="root"/>
      <geom name="torso_geom" type="box" size="0.114 0.0905 0.021" mass="0.679" contype="1" conaffinity="0"/>
      <body name="front_right_coxa" pos="0.093 -0.053 0" euler="0 0 -0.785398">
        <joint name="front_right_hip" axis="0 0 1" range="-1.5708 1.5708"/>
        <geom name="front_right_coxa_geom" type="capsule" fromto="0 0 0 0.056 0 0" size="0.01" mass="0.020" contype="0" conaffinity="0"/>
        <body name="front_right_femur" pos="0.056 0 0">
          <joint name="front_right_knee" axis="0 1 0" range="-1.5708 1.5708"/>
          <geom name="front_right_femur_geom" type="capsule" fromto="0 0 0 0.07108 0 0.03883" size="0.01" mass="0.187" contype="0" conaffinity="0"/>
          <body name="front_right_tibia" pos="0.07108 0 0.03883">
            <joint name="front_right_ankle" axis="0 -1 0" range="-1.5708 1.5708"/>
            <geom name="front_right_tibia_geom" type="capsule" fromto="0 0 0 0.05000 0 -0.14988" size="0.01" mass="0.066" contype="0" conaffinity="0"/>
            <geom name="front_right_foot" type="sphere" pos="0.05000 0 -0.14988" size="0.025" mass="0.025" contype="1" conaffinity="0"/>
            <site name="front_right_foot_site" type="sphere" pos="0.05000 0 -0.14988" size="0.025"/>
          </body>
        </body>
      </body>
      <body name="middle_right_coxa" pos="0.0 -0.075 0" euler="0 0 -1.570796">
        <joint name="middle_right_hip" axis="0 0 1" range="-1.5708 1.5708"/>
        <geom name="middle_right_coxa_geom" type="capsule" fromto="0 0 0 0.056 0 0" size="0.01" mass="0.020" contype="0" conaffinity="0"/>
        <body name="middle_right_femur" pos="0.056 0 0">
          <joint name="middle_right_knee" axis="0 1 0" range="-1.5708 1.5708"/>
          <geom name="middle_right_femur_geom" type="capsule" fromto="0 0 0 0.07108 0 0.03883" size="0.01" mass="0.187" contype="0" conaffinity="0"/>
          <body name="middle_right_tibia" pos="0.07108 0 0.03883">
            <joint name="middle_right_ankle" axis="0 -1 0" range="-1.5708 1.5708"/>
            <geom name="middle_right_tibia_geom" type="capsule" fromto="0 0 0 0.05000 0 -0.14988" size="0.01" mass="0.066" contype="0" conaffinity="0"/>
            <geom name="middle_right_foot" type="sphere" pos="0.05000 0 -0.14988" size="0.025" mass="0.025" contype="1" conaffinity="0"/>
            <site name="middle_right_foot_site" type="sphere" pos="0.05000 0 -0.14988" size="0.025"/>
          </body>
        </body>
      </body>
      <body name="rear_right_coxa" pos="-0.093 -0.053 0" euler="0 0 -2.356194">
        <joint name="rear_right_hip" axis="0 0 1" range="-1.5708 1.5708"/>
        <geom name="rear_right_coxa_geom" type="capsule" fromto="0 0 0 0.056 0 0" size="0.01" mass="0.020" contype="0" conaffinity="0"/>
        <body name="rear_right_femur" pos="0.056 0 0">
          <joint name="rear_right_knee" axis="0 1 0" range="-1.5708 1.5708"/>
          <geom name="rear_right_femur_geom" type="capsule" fromto="0 0 0 0.07108 0 0.03883" size="0.01" mass="0.187" contype="0" conaffinity="0"/>
          <body name="rear_right_tibia" pos="0.07108 0 0.03883">
            <joint name="rear_right_ankle" axis="0 -1 0" range="-1.5708 1.5708"/>
            <geom name="rear_right_tibia_geom" type="capsule" fromto="0 0 0 0.05000 0 -0.14988" size="0.01" mass="0.066" contype="0" conaffinity="0"/>
            <geom name="rear_right_foot" type="sphere" pos="0.05000 0 -0.14988" size="0.025" mass="0.025" contype="1" conaffinity="0"/>
            <site name="rear_right_foot_site" type="sphere" pos="0.05000 0 -0.14988" size="0.025"/>
          </body>
        </body>
      </body>
      <body name="rear_left_coxa" pos="-0.093 0.053 0" euler="0 0 2.356194">
        <joint name="rear_left_hip" axis="0 0 1" range="-1.5708 1.5708"/>
        <geom name="rear_left_coxa_geom" type="capsule" fromto="0 0 0 0.056 0 0" size="0.01" mass="0.020" contype="0" conaffinity="0"/>
        <body name="rear_left_femur" pos="0.056 0 0">
          <joint name="rear_left_knee" axis="0 1 0" range="-1.5708 1.5708"/>
          <geom name="rear_left_femur_geom" type="capsule" fromto="0 0 0 0.07108 0 0.03883" size="0.01" mass="0.187" contype="0" conaffinity="0"/>
          <body name="rear_left_tibia" pos="0.07108 0 0.03883">
            <joint name="rear_left_ankle" axis="0 -1 0" range="-1.5708 1.5708"/>
            <geom name="rear_left_tibia_geom" type="capsule" fromto="0 0 0 0.05000 0 -0.14988" size="0.01" mass="0.066" contype="0" conaffinity="0"/>
            <geom name="rear_left_foot" type="sphere" pos="0.05000 0 -0.14988" size="0.025" mass="0.025" contype="1" conaffinity="0"/>
            <site name="rear_left_foot_site" type="sphere" pos="0.05000 0 -0.14988" size="0.025"/>
          </body>
        </body>
      </body>
      <body name="middle_left_coxa" pos="0.0 0.075 0" euler="0 0 1.570796">
        <joint name="middle_left_hip" axis="0 0 1" range="-1.5708 1.5708"/>
        <geom name="middle_left_coxa_geom" type="capsule" fromto="0 0 0 0.056 0 0" size="0.01" mass="0.020" contype="0" conaffinity="0"/>
        <body name="middle_left_femur" pos="0.056 0 0">
          <joint name="middle_left_knee" axis="0 1 0" range="-1.5708 1.5708"/>
          <geom name="middle_left_femur_geom" type="capsule" fromto="0 0 0 0.07108 0 0.03883" size="0.01" mass="0.187" contype="0" conaffinity="0"/>
          <body name="middle_left_tibia" pos="0.07108 0 0.03883">
            <joint name="middle_left_ankle" axis="0 -1 0" range="-1.5708 1.5708"/>
            <geom name="middle_left_tibia_geom" type="capsule" fromto="0 0 0 0.05000 0 -0.14988" size="0.01" mass="0.066" contype="0" conaffinity="0"/>
            <geom name="middle_left_foot" type="sphere" pos="0.05000 0 -0.14988" size="0.025" mass="0.025" contype="1" conaffinity="0"/>
            <site name="middle_left_foot_site" type="sphere" pos="0.05000 0 -0.14988" size="0.025"/>
          </body>
        </body>
      </body>
      <body name="front_left_coxa" pos="0.093 0.053 0" euler="0 0 0.785398">
        <joint name="front_left_hip" axis="0 0 1" range="-1.5708 1.5708"/>
        <geom name="front_left_coxa_geom" type="capsule" fromto="0 0 0 0.056 0 0" size="0.01" mass="0.020" contype="0" conaffinity="0"/>
        <body name="front_left_femur" pos="0.056 0 0">
          <joint name="front_left_knee" axis="0 1 0" range="-1.5708 1.5708"/>
          <geom name="front_left_femur_geom" type="capsule" fromto="0 0 0 0.07108 0 0.03883" size="0.01" mass="0.187" contype="0" conaffinity="0"/>
          <body name="front_left_tibia" pos="0.07108 0 0.03883">
            <joint name="front_left_ankle" axis="0 -1 0" range="-1.5708 1.5708"/>
            <geom name="front_left_tibia_geom" type="capsule" fromto="0 0 0 0.05000 0 -0.14988" size="0.01" mass="0.066" contype="0" conaffinity="0"/>
            <geom name="front_left_foot" type="sphere" pos="0.05000 0 -0.14988" size="0.025" mass="0.025" contype="1" conaffinity="0"/>
            <site name="front_left_foot_site" type="sphere" pos="0.05000 0 -0.14988" size="0.025"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <velocity name="front_right_hip_servo" joint="front_right_hip" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="front_right_knee_servo" joint="front_right_knee" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="front_right_ankle_servo" joint="front_right_ankle" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="middle_right_hip_servo" joint="middle_right_hip" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="middle_right_knee_servo" joint="middle_right_knee" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="middle_right_ankle_servo" joint="middle_right_ankle" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="rear_right_hip_servo" joint="rear_right_hip" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="rear_right_knee_servo" joint="rear_right_knee" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="rear_right_ankle_servo" joint="rear_right_ankle" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="rear_left_hip_servo" joint="rear_left_hip" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="rear_left_knee_servo" joint="rear_left_knee" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="rear_left_ankle_servo" joint="rear_left_ankle" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="middle_left_hip_servo" joint="middle_left_hip" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="middle_left_knee_servo" joint="middle_left_knee" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="middle_left_ankle_servo" joint="middle_left_ankle" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="front_left_hip_servo" joint="front_left_hip" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="front_left_knee_servo" joint="front_left_knee" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
    <velocity name="front_left_ankle_servo" joint="front_left_ankle" kv="0.5" forcerange="-4 4" forcelimited="true" ctrlrange="-5 5" ctrllimited="true"/>
  </actuator>
  <sensor>
    <framepos name="front_right_foot_position" objtype="site" objname="front_right_foot_site"/>
    <framepos name="middle_right_foot_position" objtype="site" objname="middle_right_foot_site"/>
    <framepos name="rear_right_foot_position" objtype="site" objname="rear_right_foot_site"/>
    <framepos name="rear_left_foot_position" objtype="site" objname="rear_left_foot_site"/>
    <framepos name="middle_left_foot_position" objtype="site" objname="middle_left_foot_site"/>
    <framepos name="front_left_foot_position" objtype="site" objname="front_left_foot_site"/>
  </sensor>
</mujoco>
