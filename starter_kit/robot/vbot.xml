<!--
  VBot, a 12-DOF quadruped, after the organisers' MJCF as tabulated in shared/spec/competition.md §1
  (corrected hip/thigh COM signs): every body's mass, centre of mass and principal inertia with its
  orientation; the feet as bodies whose mass comes from their sphere at the default density; the
  collision primitives of the table; joint axes, ranges, damping, armature, friction loss, torque
  limits. Generated once from those tables; tests/test_robot.py checks it body by body against the
  spec's figures.

  The robot only: the scene builder (starter_kit/scene.py) adds terrain, lights and the physics
  options (timestep, cone, impratio) from the env config.

  Contacts as in the organisers' file: every robot geom friction 0.4, condim 3, margin 0.001,
  MuJoCo's default solref/solimp, contype = conaffinity = 1 (the robot collides with the world and
  with itself, except a body with its parent, MuJoCo's default filter). Terrain uses contype=0
  conaffinity=1. Visual geoms (group 1) have no contacts and no mass.
-->
<mujoco model="vbot">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="vbot">
      <joint damping="0.1" armature="0.0043" frictionloss="0.2"/>
      <geom contype="1" conaffinity="1" friction="0.4" condim="3" margin="0.001" group="3"/>
      <motor ctrllimited="true"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="1" mass="0" density="0" margin="0"/>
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
        <geom type="sphere" size="0.021"/>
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
      <inertial pos="0.026103 0.000278 0.024686" mass="9.016326"
                fullinertia="0.060632 0.144345 0.125819 -0.0002 -0.033265 -4.4e-05"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <!-- the "body": contact of these two boxes with the terrain is a fall -->
      <geom name="collision_middle_box" type="box" size="0.133329 0.101205 0.068913" pos="0 0 0.004583"/>
      <geom name="collision_head_box" type="box" size="0.084602 0.078997 0.041873" pos="0.18389 0 0.16552"/>
      <geom name="front_bumper" type="box" size="0.0058255 0.029011 0.029011" pos="0.247938 0 0.006492"/>
      <geom name="back_bumper" type="box" size="0.0058255 0.029011 0.023818" pos="-0.249278 0 0.006492"/>
      <geom name="low_bar_FR" type="box" size="0.008 0.008 0.0065" pos="0.083 -0.042 -0.086"/>
      <geom name="low_bar_FL" type="box" size="0.008 0.008 0.0065" pos="0.083 0.042 -0.086"/>
      <geom name="low_bar_RR" type="box" size="0.008 0.008 0.0065" pos="-0.108 -0.042 -0.086"/>
      <geom name="low_bar_RL" type="box" size="0.008 0.008 0.0065" pos="-0.108 0.042 -0.086"/>
      <geom class="visual" type="box" size="0.133 0.101 0.069" pos="0 0 0.005" material="body"/>
      <geom class="visual" type="box" size="0.085 0.079 0.042" pos="0.184 0 0.166" material="body"/>
      <geom class="visual" type="box" size="0.03 0.05 0.03" pos="0.16 0 0.095" material="leg"/>
      <!-- FR -->
      <body name="FR_hip" pos="0.18453 -0.051 0">
        <inertial pos="-0.027882 0.015355 0" quat="-0.137609 0.678417 0.233155 0.682973" mass="0.079643"
                  diaginertia="8.72171e-05 7.7874e-05 2.29089e-05"/>
        <joint name="FR_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.035 0.02" quat="0.7071068 0.7071068 0 0" material="leg"/>
        <body name="FR_thigh" pos="0 -0.0975 0">
          <inertial pos="-0.000498 0.038065 -0.024467" quat="0.975282 -0.219111 0.024734 0.0142991" mass="1.55038"
                    diaginertia="0.00679074 0.00586921 0.00204705"/>
          <joint name="FR_thigh_joint" class="front_thigh"/>
          <geom name="FR_thigh" type="box" size="0.0129095 0.013 0.06282" pos="-0.029488 -0.000724 -0.10287" quat="0.999071 0 -0.0430946 0"/>
          <geom name="FR_thigh_plate" type="box" size="0.00126 0.013 0.0627725" pos="0.01289 -0.000372 -0.102949" quat="0.997989 0 0.063395 0"/>
          <geom name="FR_knee_motor" type="cylinder" size="0.044 0.038455" pos="0 0.02351 -0.000177" quat="-0.707107 0.707107 0 0"/>
          <geom name="FR_knee_plate_in" type="box" size="0.015 0.002 0.02" pos="-0.00614 0.014268 -0.188644" quat="0.995396 0 -0.0958456 0"/>
          <geom name="FR_knee_plate_out" type="box" size="0.015 0.002 0.02" pos="-0.00614 -0.014448 -0.188644" quat="0.995396 0 -0.0958456 0"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.1985" material="leg"/>
          <body name="FR_calf" pos="0 0 -0.1985">
            <inertial pos="0.00261631 0 -0.125302" quat="0.706944 -0.0151852 -0.0151852 0.706944" mass="0.183986"
                      diaginertia="0.00125035 0.0012368 3.55485e-05"/>
            <joint name="FR_calf_joint" class="calf"/>
            <geom name="FR_calf_upper" type="box" size="0.012 0.007644 0.0242675" pos="0.018049 0 -0.186508" quat="0.998889 0 0.047125 0"/>
            <geom name="FR_calf" type="box" size="0.01 0.009 0.06" pos="0.00376 0 -0.099894" quat="0.994686 0 -0.102956 0"/>
            <geom name="FR_calf_lower" type="box" size="0.014 0.007644 0.02" pos="-0.005451 0 -0.017378" quat="0.999978 0 0.00661145 0"/>
            <geom name="FR_calf_guard" type="box" size="0.002 0.007644 0.02" pos="-0.001309 0 -0.175631" quat="0.981769 0 0.19008 0"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.2" material="leg"/>
            <body name="FR_foot" pos="0 0 -0.214">
              <!-- no inertial: the sphere's mass at the default density (0.0388 kg), as in the organisers' file -->
              <geom name="FR_foot" class="foot"/>
              <geom class="visual" type="sphere" size="0.021" material="foot"/>
            </body>
          </body>
        </body>
      </body>
      <!-- FL -->
      <body name="FL_hip" pos="0.18453 0.051 0">
        <inertial pos="-0.027882 -0.015355 0" quat="0.137609 0.678417 -0.233155 0.682973" mass="0.079643"
                  diaginertia="8.72171e-05 7.7874e-05 2.29089e-05"/>
        <joint name="FL_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.035 0.02" quat="0.7071068 0.7071068 0 0" material="leg"/>
        <body name="FL_thigh" pos="0 0.0975 0">
          <inertial pos="-0.000498 -0.038065 -0.024467" quat="0.975282 0.219111 0.024734 -0.0142991" mass="1.55038"
                    diaginertia="0.00679074 0.00586921 0.00204705"/>
          <joint name="FL_thigh_joint" class="front_thigh"/>
          <geom name="FL_thigh" type="box" size="0.0129095 0.013 0.06282" pos="-0.029488 0.000724 -0.10287" quat="0.999071 0 -0.0430946 0"/>
          <geom name="FL_thigh_plate" type="box" size="0.00126 0.013 0.0627725" pos="0.01289 0.000372 -0.102949" quat="0.997989 0 0.063395 0"/>
          <geom name="FL_knee_motor" type="cylinder" size="0.044 0.038455" pos="0 -0.02351 -0.000177" quat="-0.707107 0.707107 0 0"/>
          <geom name="FL_knee_plate_in" type="box" size="0.015 0.002 0.02" pos="-0.00614 -0.014268 -0.188644" quat="0.995396 0 -0.0958456 0"/>
          <geom name="FL_knee_plate_out" type="box" size="0.015 0.002 0.02" pos="-0.00614 0.014448 -0.188644" quat="0.995396 0 -0.0958456 0"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.1985" material="leg"/>
          <body name="FL_calf" pos="0 0 -0.1985">
            <inertial pos="0.00261631 0 -0.125302" quat="0.706944 -0.0151852 -0.0151852 0.706944" mass="0.183986"
                      diaginertia="0.00125035 0.0012368 3.55485e-05"/>
            <joint name="FL_calf_joint" class="calf"/>
            <geom name="FL_calf_upper" type="box" size="0.012 0.007644 0.0242675" pos="0.018049 0 -0.186508" quat="0.998889 0 0.047125 0"/>
            <geom name="FL_calf" type="box" size="0.01 0.009 0.06" pos="0.00376 0 -0.099894" quat="0.994686 0 -0.102956 0"/>
            <geom name="FL_calf_lower" type="box" size="0.014 0.007644 0.02" pos="-0.005451 0 -0.017378" quat="0.999978 0 0.00661145 0"/>
            <geom name="FL_calf_guard" type="box" size="0.002 0.007644 0.02" pos="-0.001309 0 -0.175631" quat="0.981769 0 0.19008 0"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.2" material="leg"/>
            <body name="FL_foot" pos="0 0 -0.214">
              <!-- no inertial: the sphere's mass at the default density (0.0388 kg), as in the organisers' file -->
              <geom name="FL_foot" class="foot"/>
              <geom class="visual" type="sphere" size="0.021" material="foot"/>
            </body>
          </body>
        </body>
      </body>
      <!-- RR -->
      <body name="RR_hip" pos="-0.18453 -0.051 0">
        <inertial pos="0.027882 0.015355 0" quat="0.233155 0.682973 -0.137609 0.678417" mass="0.079643"
                  diaginertia="8.72171e-05 7.7874e-05 2.29089e-05"/>
        <joint name="RR_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.035 0.02" quat="0.7071068 0.7071068 0 0" material="leg"/>
        <body name="RR_thigh" pos="0 -0.0975 0">
          <inertial pos="-0.000498 0.038065 -0.024467" quat="0.975282 -0.219111 0.024734 0.0142991" mass="1.55038"
                    diaginertia="0.00679074 0.00586921 0.00204705"/>
          <joint name="RR_thigh_joint" class="rear_thigh"/>
          <geom name="RR_thigh" type="box" size="0.0129095 0.013 0.06282" pos="-0.029488 -0.000724 -0.10287" quat="0.999071 0 -0.0430946 0"/>
          <geom name="RR_thigh_plate" type="box" size="0.00126 0.013 0.0627725" pos="0.01289 -0.000372 -0.102949" quat="0.997989 0 0.063395 0"/>
          <geom name="RR_knee_motor" type="cylinder" size="0.044 0.038455" pos="0 0.02351 -0.000177" quat="-0.707107 0.707107 0 0"/>
          <geom name="RR_knee_plate_in" type="box" size="0.015 0.002 0.02" pos="-0.00614 0.014268 -0.188644" quat="0.995396 0 -0.0958456 0"/>
          <geom name="RR_knee_plate_out" type="box" size="0.015 0.002 0.02" pos="-0.00614 -0.014448 -0.188644" quat="0.995396 0 -0.0958456 0"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.1985" material="leg"/>
          <body name="RR_calf" pos="0 0 -0.1985">
            <inertial pos="0.00261631 0 -0.125302" quat="0.706944 -0.0151852 -0.0151852 0.706944" mass="0.183986"
                      diaginertia="0.00125035 0.0012368 3.55485e-05"/>
            <joint name="RR_calf_joint" class="calf"/>
            <geom name="RR_calf_upper" type="box" size="0.012 0.007644 0.0242675" pos="0.018049 0 -0.186508" quat="0.998889 0 0.047125 0"/>
            <geom name="RR_calf" type="box" size="0.01 0.009 0.06" pos="0.00376 0 -0.099894" quat="0.994686 0 -0.102956 0"/>
            <geom name="RR_calf_lower" type="box" size="0.014 0.007644 0.02" pos="-0.005451 0 -0.017378" quat="0.999978 0 0.00661145 0"/>
            <geom name="RR_calf_guard" type="box" size="0.002 0.007644 0.02" pos="-0.001309 0 -0.175631" quat="0.981769 0 0.19008 0"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.2" material="leg"/>
            <body name="RR_foot" pos="0 0 -0.214">
              <!-- no inertial: the sphere's mass at the default density (0.0388 kg), as in the organisers' file -->
              <geom name="RR_foot" class="foot"/>
              <geom class="visual" type="sphere" size="0.021" material="foot"/>
            </body>
          </body>
        </body>
      </body>
      <!-- RL -->
      <body name="RL_hip" pos="-0.18453 0.051 0">
        <inertial pos="0.027882 -0.015355 0" quat="-0.233155 0.682973 0.137609 0.678417" mass="0.079643"
                  diaginertia="8.72171e-05 7.7874e-05 2.29089e-05"/>
        <joint name="RL_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.035 0.02" quat="0.7071068 0.7071068 0 0" material="leg"/>
        <body name="RL_thigh" pos="0 0.0975 0">
          <inertial pos="-0.000498 -0.038065 -0.024467" quat="0.975282 0.219111 0.024734 -0.0142991" mass="1.55038"
                    diaginertia="0.00679074 0.00586921 0.00204705"/>
          <joint name="RL_thigh_joint" class="rear_thigh"/>
          <geom name="RL_thigh" type="box" size="0.0129095 0.013 0.06282" pos="-0.029488 0.000724 -0.10287" quat="0.999071 0 -0.0430946 0"/>
          <geom name="RL_thigh_plate" type="box" size="0.00126 0.013 0.0627725" pos="0.01289 0.000372 -0.102949" quat="0.997989 0 0.063395 0"/>
          <geom name="RL_knee_motor" type="cylinder" size="0.044 0.038455" pos="0 -0.02351 -0.000177" quat="-0.707107 0.707107 0 0"/>
          <geom name="RL_knee_plate_in" type="box" size="0.015 0.002 0.02" pos="-0.00614 -0.014268 -0.188644" quat="0.995396 0 -0.0958456 0"/>
          <geom name="RL_knee_plate_out" type="box" size="0.015 0.002 0.02" pos="-0.00614 0.014448 -0.188644" quat="0.995396 0 -0.0958456 0"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.1985" material="leg"/>
          <body name="RL_calf" pos="0 0 -0.1985">
            <inertial pos="0.00261631 0 -0.125302" quat="0.706944 -0.0151852 -0.0151852 0.706944" mass="0.183986"
                      diaginertia="0.00125035 0.0012368 3.55485e-05"/>
            <joint name="RL_calf_joint" class="calf"/>
            <geom name="RL_calf_upper" type="box" size="0.012 0.007644 0.0242675" pos="0.018049 0 -0.186508" quat="0.998889 0 0.047125 0"/>
            <geom name="RL_calf" type="box" size="0.01 0.009 0.06" pos="0.00376 0 -0.099894" quat="0.994686 0 -0.102956 0"/>
            <geom name="RL_calf_lower" type="box" size="0.014 0.007644 0.02" pos="-0.005451 0 -0.017378" quat="0.999978 0 0.00661145 0"/>
            <geom name="RL_calf_guard" type="box" size="0.002 0.007644 0.02" pos="-0.001309 0 -0.175631" quat="0.981769 0 0.19008 0"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.2" material="leg"/>
            <body name="RL_foot" pos="0 0 -0.214">
              <!-- no inertial: the sphere's mass at the default density (0.0388 kg), as in the organisers' file -->
              <geom name="RL_foot" class="foot"/>
              <geom class="visual" type="sphere" size="0.021" material="foot"/>
            </body>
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
    <!-- net contact force on each foot, and whether a fall box or a leg touches the world -->
    <contact name="FR_foot_contact" geom1="FR_foot" data="force" reduce="netforce"/>
    <contact name="FL_foot_contact" geom1="FL_foot" data="force" reduce="netforce"/>
    <contact name="RR_foot_contact" geom1="RR_foot" data="force" reduce="netforce"/>
    <contact name="RL_foot_contact" geom1="RL_foot" data="force" reduce="netforce"/>
    <contact name="collision_middle_box_contact" geom1="collision_middle_box" body2="world" data="found" reduce="mindist"/>
    <contact name="collision_head_box_contact" geom1="collision_head_box" body2="world" data="found" reduce="mindist"/>
    <!-- thigh and calf touching the world: not a fall, but a gait fault -->
    <contact name="FR_thigh_contact" body1="FR_thigh" body2="world" data="found" reduce="mindist"/>
    <contact name="FR_calf_contact" body1="FR_calf" body2="world" data="found" reduce="mindist"/>
    <contact name="FL_thigh_contact" body1="FL_thigh" body2="world" data="found" reduce="mindist"/>
    <contact name="FL_calf_contact" body1="FL_calf" body2="world" data="found" reduce="mindist"/>
    <contact name="RR_thigh_contact" body1="RR_thigh" body2="world" data="found" reduce="mindist"/>
    <contact name="RR_calf_contact" body1="RR_calf" body2="world" data="found" reduce="mindist"/>
    <contact name="RL_thigh_contact" body1="RL_thigh" body2="world" data="found" reduce="mindist"/>
    <contact name="RL_calf_contact" body1="RL_calf" body2="world" data="found" reduce="mindist"/>
  </sensor>
</mujoco>
