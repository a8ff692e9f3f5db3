<!--
  VBot, a 12-DOF quadruped, hand-written from primitive geoms after the figures in
  shared/spec/competition.md §1 (masses, COMs, inertias, offsets, joint axes and ranges,
  damping, armature, friction loss, torque limits, collision boxes, foot spheres).

  The robot only: the scene builder (starter_kit/scene.py) adds terrain, lights and the
  physics options (timestep, cone, impratio) from the env config.

  Collision filtering: robot geoms have contype=1 conaffinity=0 so they never collide with
  each other; terrain uses contype=0 conaffinity=1; dynamic obstacles use 1/1.
  Explicit <inertial> everywhere, so geoms add no mass (feet are massless).
-->
<mujoco model="vbot">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="vbot">
      <joint damping="0.1" armature="0.0043" frictionloss="0.2"/>
      <geom contype="1" conaffinity="0" friction="0.4" condim="3" group="3"/>
      <motor ctrllimited="true"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="1" mass="0" density="0"/>
      </default>
      <default class="hip">
        <joint axis="1 0 0" range="-0.733 0.733"/>
        <motor ctrlrange="-17 17"/>
      </default>
      <default class="front_thigh">
        <joint axis="0 1 0" range="-1.559 3.130"/>
        <motor ctrlrange="-17 17"/>
      </default>
      <default class="rear_thigh">
        <joint axis="0 1 0" range="-0.512 4.177"/>
        <motor ctrlrange="-17 17"/>
      </default>
      <default class="calf">
        <joint axis="0 1 0" range="-2.639 -0.785" armature="0.04"/>
        <motor ctrlrange="-34 34"/>
      </default>
      <default class="foot">
        <!-- stiffer than MuJoCo's default contact (timeconst 0.02): 0.01 is 2 × the 5 ms physics
             step, the stiffest that stays stable; it halves foot sinking (bench timestep) -->
        <geom type="sphere" size="0.021" pos="0 0 -0.214" condim="3" solref="0.01 1" solimp="0.95 0.99 0.001"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="body" rgba="0.85 0.55 0.15 1"/>
    <material name="leg" rgba="0.2 0.2 0.22 1"/>
    <material name="foot" rgba="0.1 0.1 0.1 1"/>
  </asset>

  <worldbody>
    <body name="base" pos="0 0 0.30" childclass="vbot">
      <freejoint name="root"/>
      <inertial pos="0.026 0 0.025" mass="9.016" fullinertia="0.0606 0.1443 0.1258 0 -0.0333 0"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <!-- the "body": contact of these two boxes with terrain is a fall -->
      <geom name="base_main" type="box" size="0.133 0.101 0.069" pos="0 0 0.005"/>
      <geom name="base_head" type="box" size="0.085 0.079 0.042" pos="0.184 0 0.166"/>
      <geom class="visual" type="box" size="0.133 0.101 0.069" pos="0 0 0.005" material="body"/>
      <geom class="visual" type="box" size="0.085 0.079 0.042" pos="0.184 0 0.166" material="body"/>
      <geom class="visual" type="box" size="0.03 0.05 0.03" pos="0.16 0 0.095" material="leg"/>

      <!-- FR -->
      <body name="FR_hip" pos="0.1845 -0.051 0">
        <inertial pos="-0.028 -0.015 0" mass="0.0796" diaginertia="8.7e-5 7.8e-5 2.3e-5"/>
        <joint name="FR_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.035 0.02" quat="0.7071068 0.7071068 0 0" material="leg"/>
        <body name="FR_thigh" pos="0 -0.0975 0">
          <inertial pos="-0.0005 -0.038 -0.0245" mass="1.550" diaginertia="6.8e-3 5.9e-3 2.1e-3"/>
          <joint name="FR_thigh_joint" class="front_thigh"/>
          <geom name="FR_thigh" type="box" size="0.013 0.013 0.063" pos="0 0 -0.103"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.1985" material="leg"/>
          <body name="FR_calf" pos="0 0 -0.1985">
            <inertial pos="0.003 0 -0.125" mass="0.184" diaginertia="1.25e-3 1.24e-3 3.6e-5"/>
            <joint name="FR_calf_joint" class="calf"/>
            <geom name="FR_calf" type="box" size="0.010 0.009 0.060" pos="0 0 -0.100"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.2" material="leg"/>
            <geom name="FR_foot" class="foot"/>
            <geom class="visual" type="sphere" size="0.021" pos="0 0 -0.214" material="foot"/>
          </body>
        </body>
      </body>

      <!-- FL -->
      <body name="FL_hip" pos="0.1845 0.051 0">
        <inertial pos="-0.028 0.015 0" mass="0.0796" diaginertia="8.7e-5 7.8e-5 2.3e-5"/>
        <joint name="FL_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.035 0.02" quat="0.7071068 0.7071068 0 0" material="leg"/>
        <body name="FL_thigh" pos="0 0.0975 0">
          <inertial pos="-0.0005 0.038 -0.0245" mass="1.550" diaginertia="6.8e-3 5.9e-3 2.1e-3"/>
          <joint name="FL_thigh_joint" class="front_thigh"/>
          <geom name="FL_thigh" type="box" size="0.013 0.013 0.063" pos="0 0 -0.103"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.1985" material="leg"/>
          <body name="FL_calf" pos="0 0 -0.1985">
            <inertial pos="0.003 0 -0.125" mass="0.184" diaginertia="1.25e-3 1.24e-3 3.6e-5"/>
            <joint name="FL_calf_joint" class="calf"/>
            <geom name="FL_calf" type="box" size="0.010 0.009 0.060" pos="0 0 -0.100"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.2" material="leg"/>
            <geom name="FL_foot" class="foot"/>
            <geom class="visual" type="sphere" size="0.021" pos="0 0 -0.214" material="foot"/>
          </body>
        </body>
      </body>

      <!-- RR -->
      <body name="RR_hip" pos="-0.1845 -0.051 0">
        <inertial pos="0.028 -0.015 0" mass="0.0796" diaginertia="8.7e-5 7.8e-5 2.3e-5"/>
        <joint name="RR_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.035 0.02" quat="0.7071068 0.7071068 0 0" material="leg"/>
        <body name="RR_thigh" pos="0 -0.0975 0">
          <inertial pos="-0.0005 -0.038 -0.0245" mass="1.550" diaginertia="6.8e-3 5.9e-3 2.1e-3"/>
          <joint name="RR_thigh_joint" class="rear_thigh"/>
          <geom name="RR_thigh" type="box" size="0.013 0.013 0.063" pos="0 0 -0.103"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.1985" material="leg"/>
          <body name="RR_calf" pos="0 0 -0.1985">
            <inertial pos="0.003 0 -0.125" mass="0.184" diaginertia="1.25e-3 1.24e-3 3.6e-5"/>
            <joint name="RR_calf_joint" class="calf"/>
            <geom name="RR_calf" type="box" size="0.010 0.009 0.060" pos="0 0 -0.100"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.2" material="leg"/>
            <geom name="RR_foot" class="foot"/>
            <geom class="visual" type="sphere" size="0.021" pos="0 0 -0.214" material="foot"/>
          </body>
        </body>
      </body>

      <!-- RL -->
      <body name="RL_hip" pos="-0.1845 0.051 0">
        <inertial pos="0.028 0.015 0" mass="0.0796" diaginertia="8.7e-5 7.8e-5 2.3e-5"/>
        <joint name="RL_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.035 0.02" quat="0.7071068 0.7071068 0 0" material="leg"/>
        <body name="RL_thigh" pos="0 0.0975 0">
          <inertial pos="-0.0005 0.038 -0.0245" mass="1.550" diaginertia="6.8e-3 5.9e-3 2.1e-3"/>
          <joint name="RL_thigh_joint" class="rear_thigh"/>
          <geom name="RL_thigh" type="box" size="0.013 0.013 0.063" pos="0 0 -0.103"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.1985" material="leg"/>
          <body name="RL_calf" pos="0 0 -0.1985">
            <inertial pos="0.003 0 -0.125" mass="0.184" diaginertia="1.25e-3 1.24e-3 3.6e-5"/>
            <joint name="RL_calf_joint" class="calf"/>
            <geom name="RL_calf" type="box" size="0.010 0.009 0.060" pos="0 0 -0.100"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.2" material="leg"/>
            <geom name="RL_foot" class="foot"/>
            <geom class="visual" type="sphere" size="0.021" pos="0 0 -0.214" material="foot"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- torque motors in the official order FR, FL, RR, RL × (hip, thigh, calf) -->
  <actuator>
    <motor name="FR_hip" joint="FR_hip_joint" class="hip"/>
    <motor name="FR_thigh" joint="FR_thigh_joint" class="front_thigh"/>
    <motor name="FR_calf" joint="FR_calf_joint" class="calf"/>
    <motor name="FL_hip" joint="FL_hip_joint" class="hip"/>
    <motor name="FL_thigh" joint="FL_thigh_joint" class="front_thigh"/>
    <motor name="FL_calf" joint="FL_calf_joint" class="calf"/>
    <motor name="RR_hip" joint="RR_hip_joint" class="hip"/>
    <motor name="RR_thigh" joint="RR_thigh_joint" class="rear_thigh"/>
    <motor name="RR_calf" joint="RR_calf_joint" class="calf"/>
    <motor name="RL_hip" joint="RL_hip_joint" class="hip"/>
    <motor name="RL_thigh" joint="RL_thigh_joint" class="rear_thigh"/>
    <motor name="RL_calf" joint="RL_calf_joint" class="calf"/>
  </actuator>

  <sensor>
    <velocimeter name="imu_linvel" site="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_acc" site="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <!-- net contact force on each foot, and whether the body boxes touch the world -->
    <contact name="FR_foot_contact" geom1="FR_foot" data="force" reduce="netforce"/>
    <contact name="FL_foot_contact" geom1="FL_foot" data="force" reduce="netforce"/>
    <contact name="RR_foot_contact" geom1="RR_foot" data="force" reduce="netforce"/>
    <contact name="RL_foot_contact" geom1="RL_foot" data="force" reduce="netforce"/>
    <contact name="body_contact" body1="base" body2="world" data="found" reduce="mindist"/>
    <!-- thigh and calf boxes touching the world: not a fall, but a gait fault -->
    <contact name="FR_thigh_contact" geom1="FR_thigh" body2="world" data="found" reduce="mindist"/>
    <contact name="FR_calf_contact" geom1="FR_calf" body2="world" data="found" reduce="mindist"/>
    <contact name="FL_thigh_contact" geom1="FL_thigh" body2="world" data="found" reduce="mindist"/>
    <contact name="FL_calf_contact" geom1="FL_calf" body2="world" data="found" reduce="mindist"/>
    <contact name="RR_thigh_contact" geom1="RR_thigh" body2="world" data="found" reduce="mindist"/>
    <contact name="RR_calf_contact" geom1="RR_calf" body2="world" data="found" reduce="mindist"/>
    <contact name="RL_thigh_contact" geom1="RL_thigh" body2="world" data="found" reduce="mindist"/>
    <contact name="RL_calf_contact" geom1="RL_calf" body2="world" data="found" reduce="mindist"/>
  </sensor>
</mujoco>
