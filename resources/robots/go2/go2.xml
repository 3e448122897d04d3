<!-- Unitree Go2: collision primitives, and Unitree's visual meshes (meshes/, BSD-3-Clause, simplified). Kinematics
     and inertials from Unitree's go2 URDF
     (unitreerobotics/unitree_ros go2_description; legged_gym/unitree_rl_gym go2.urdf for the collision set).
     No floor and no contacts here: every collision geom has contype=conaffinity=0 and the task adds the
     terrain and explicit <pair>s at load time. -->
<mujoco model="go2">
  <compiler angle="radian" autolimits="true" meshdir="meshes"/>

  <option timestep="0.005" integrator="implicitfast" cone="pyramidal" impratio="1" iterations="4" ls_iterations="8">
    <flag island="disable"/>
  </option>

  <!-- The default arena (~14 MB per MjData) matters with thousands of simulations. -->
  <size memory="256K"/>

  <default>
    <default class="go2">
      <!-- armature: reflected rotor inertia, as in common Go2 MJCF models; it also keeps the light calves
           stable at dt = 0.005. Damping is kept small: the torque-based actuator model provides damping. -->
      <!-- stiff joint limits, close to a hard stop: MuJoCo's default soft limits let a joint sink ~0.1 rad
           into its limit under 9 N m, which trips the task's 0.05 rad limit termination constantly -->
      <joint type="hinge" axis="0 1 0" armature="0.01" damping="0.01" frictionloss="0"
             solreflimit="0.01 1" solimplimit="0.95 0.99 0.001"/>
      <motor gear="1" ctrlrange="-23.7 23.7"/>
      <geom contype="0" conaffinity="0" mass="0"/>
      <default class="hip">
        <joint axis="1 0 0" range="-1.0472 1.0472"/>
      </default>
      <default class="thigh_front">
        <joint range="-1.5708 3.4907"/>
      </default>
      <default class="thigh_rear">
        <joint range="-0.5236 4.5379"/>
      </default>
      <default class="calf">
        <joint range="-2.7227 -0.83776"/>
        <motor ctrlrange="-35.55 35.55"/>
      </default>
      <default class="collision">
        <geom group="3" rgba="0.8 0.2 0.2 0.4"/>
      </default>
      <!-- seen, never touched and weightless: the bodies' explicit inertials are the mass model -->
      <default class="visual">
        <geom type="mesh" group="2"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="black" rgba="0.06 0.06 0.07 1" specular="0.3" shininess="0.4"/>
    <material name="white" rgba="0.92 0.92 0.92 1" specular="0.3" shininess="0.4"/>
    <material name="gray" rgba="0.67 0.69 0.77 1" specular="0.4" shininess="0.5"/>
    <material name="metal" rgba="0.88 0.9 0.9 1" specular="0.6" shininess="0.7"/>
    <mesh file="base_0.obj"/>
    <mesh file="base_1.obj"/>
    <mesh file="base_2.obj"/>
    <mesh file="base_3.obj"/>
    <mesh file="base_4.obj"/>
    <mesh file="hip_0.obj"/>
    <mesh file="hip_1.obj"/>
    <mesh file="thigh_0.obj"/>
    <mesh file="thigh_1.obj"/>
    <mesh file="thigh_mirror_0.obj"/>
    <mesh file="thigh_mirror_1.obj"/>
    <mesh file="calf_0.obj"/>
    <mesh file="calf_1.obj"/>
    <mesh file="calf_mirror_0.obj"/>
    <mesh file="calf_mirror_1.obj"/>
    <mesh file="foot.obj"/>
  </asset>

  <worldbody>
    <body name="base" pos="0 0 0.35" childclass="go2">
      <freejoint name="root"/>
      <inertial pos="0.021112 0 -0.005366" mass="6.921"
        fullinertia="0.02448 0.098077 0.107 0.00012166 0.0014849 -3.12e-05"/>
      <geom name="base_collision" class="collision" type="box" size="0.1881 0.04675 0.057"/>
      <!-- One capsule spans the URDF head cylinder (0.285 0 0.01, r 0.05) and chin sphere (0.293 0 -0.06, r 0.047). -->
      <geom name="head_collision" class="collision" type="capsule" size="0.047" fromto="0.293 0 -0.06 0.285 0 0.008"/>
      <geom class="visual" mesh="base_0" material="black"/>
      <geom class="visual" mesh="base_1" material="black"/>
      <geom class="visual" mesh="base_2" material="black"/>
      <geom class="visual" mesh="base_3" material="white"/>
      <geom class="visual" mesh="base_4" material="gray"/>
      <site name="imu" pos="-0.02557 0 0.04232" size="0.01"/>
      <camera name="track" mode="trackcom" pos="0 -2 0.8" xyaxes="1 0 0 0 0.4 1"/>
      <body name="FL_hip" pos="0.1934 0.0465 0">
        <inertial pos="-0.0054 0.00194 -0.000105" mass="0.678" fullinertia="0.00048 0.000884 0.000596 -3.01e-06 1.11e-06 -1.42e-06"/>
        <joint name="FL_hip_joint" class="hip"/>
        <geom name="FL_hip_collision" class="collision" type="cylinder" size="0.046 0.02" pos="0 0.08 0" zaxis="0 1 0"/>
        <geom class="visual" mesh="hip_0" material="metal"/>
        <geom class="visual" mesh="hip_1" material="gray"/>
        <body name="FL_thigh" pos="0 0.0955 0">
          <inertial pos="-0.00374 -0.0223 -0.0327" mass="1.152" fullinertia="0.00584 0.0058 0.00103 8.72e-05 -0.000289 0.000808"/>
          <joint name="FL_thigh_joint" class="thigh_front"/>
          <geom name="FL_thigh_collision" class="collision" type="box" size="0.017 0.01225 0.055" pos="0 0 -0.1065"/>
          <geom class="visual" mesh="thigh_0" material="metal"/>
          <geom class="visual" mesh="thigh_1" material="gray"/>
          <body name="FL_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 -0.000975 -0.115" mass="0.154" fullinertia="0.00108 0.0011 3.29e-05 3.4e-07 1.72e-05 8.28e-06"/>
            <joint name="FL_calf_joint" class="calf"/>
            <geom name="FL_calf_collision" class="collision" type="capsule" size="0.013" fromto="-0.002 0 -0.001 0.019 0 -0.18"/>
            <geom class="visual" mesh="calf_0" material="gray"/>
            <geom class="visual" mesh="calf_1" material="black"/>
            <body name="FL_foot" pos="0 0 -0.213">
              <inertial pos="0 0 0" mass="0.04" diaginertia="9.6e-06 9.6e-06 9.6e-06"/>
              <geom name="FL_foot_collision" class="collision" type="sphere" size="0.022"/>
              <geom class="visual" mesh="foot" material="black"/>
            </body>
          </body>
        </body>
      </body>
      <body name="FR_hip" pos="0.1934 -0.0465 0">
        <inertial pos="-0.0054 -0.00194 -0.000105" mass="0.678" fullinertia="0.00048 0.000884 0.000596 3.01e-06 1.11e-06 1.42e-06"/>
        <joint name="FR_hip_joint" class="hip"/>
        <geom name="FR_hip_collision" class="collision" type="cylinder" size="0.046 0.02" pos="0 -0.08 0" zaxis="0 1 0"/>
        <geom class="visual" mesh="hip_0" material="metal" quat="0 1 0 0"/>
        <geom class="visual" mesh="hip_1" material="gray" quat="0 1 0 0"/>
        <body name="FR_thigh" pos="0 -0.0955 0">
          <inertial pos="-0.00374 0.0223 -0.0327" mass="1.152" fullinertia="0.00584 0.0058 0.00103 -8.72e-05 -0.000289 -0.000808"/>
          <joint name="FR_thigh_joint" class="thigh_front"/>
          <geom name="FR_thigh_collision" class="collision" type="box" size="0.017 0.01225 0.055" pos="0 0 -0.1065"/>
          <geom class="visual" mesh="thigh_mirror_0" material="metal"/>
          <geom class="visual" mesh="thigh_mirror_1" material="gray"/>
          <body name="FR_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 0.000975 -0.115" mass="0.154" fullinertia="0.00108 0.0011 3.29e-05 -3.4e-07 1.72e-05 -8.28e-06"/>
            <joint name="FR_calf_joint" class="calf"/>
            <geom name="FR_calf_collision" class="collision" type="capsule" size="0.013" fromto="-0.002 0 -0.001 0.019 0 -0.18"/>
            <geom class="visual" mesh="calf_mirror_0" material="gray"/>
            <geom class="visual" mesh="calf_mirror_1" material="black"/>
            <body name="FR_foot" pos="0 0 -0.213">
              <inertial pos="0 0 0" mass="0.04" diaginertia="9.6e-06 9.6e-06 9.6e-06"/>
              <geom name="FR_foot_collision" class="collision" type="sphere" size="0.022"/>
              <geom class="visual" mesh="foot" material="black"/>
            </body>
          </body>
        </body>
      </body>
      <body name="RL_hip" pos="-0.1934 0.0465 0">
        <inertial pos="0.0054 0.00194 -0.000105" mass="0.678" fullinertia="0.00048 0.000884 0.000596 3.01e-06 -1.11e-06 -1.42e-06"/>
        <joint name="RL_hip_joint" class="hip"/>
        <geom name="RL_hip_collision" class="collision" type="cylinder" size="0.046 0.02" pos="0 0.08 0" zaxis="0 1 0"/>
        <geom class="visual" mesh="hip_0" material="metal" quat="0 0 1 0"/>
        <geom class="visual" mesh="hip_1" material="gray" quat="0 0 1 0"/>
        <body name="RL_thigh" pos="0 0.0955 0">
          <inertial pos="-0.00374 -0.0223 -0.0327" mass="1.152" fullinertia="0.00584 0.0058 0.00103 8.72e-05 -0.000289 0.000808"/>
          <joint name="RL_thigh_joint" class="thigh_rear"/>
          <geom name="RL_thigh_collision" class="collision" type="box" size="0.017 0.01225 0.055" pos="0 0 -0.1065"/>
          <geom class="visual" mesh="thigh_0" material="metal"/>
          <geom class="visual" mesh="thigh_1" material="gray"/>
          <body name="RL_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 -0.000975 -0.115" mass="0.154" fullinertia="0.00108 0.0011 3.29e-05 3.4e-07 1.72e-05 8.28e-06"/>
            <joint name="RL_calf_joint" class="calf"/>
            <geom name="RL_calf_collision" class="collision" type="capsule" size="0.013" fromto="-0.002 0 -0.001 0.019 0 -0.18"/>
            <geom class="visual" mesh="calf_0" material="gray"/>
            <geom class="visual" mesh="calf_1" material="black"/>
            <body name="RL_foot" pos="0 0 -0.213">
              <inertial pos="0 0 0" mass="0.04" diaginertia="9.6e-06 9.6e-06 9.6e-06"/>
              <geom name="RL_foot_collision" class="collision" type="sphere" size="0.022"/>
              <geom class="visual" mesh="foot" material="black"/>
            </body>
          </body>
        </body>
      </body>
      <body name="RR_hip" pos="-0.1934 -0.0465 0">
        <inertial pos="0.0054 -0.00194 -0.000105" mass="0.678" fullinertia="0.00048 0.000884 0.000596 -3.01e-06 -1.11e-06 1.42e-06"/>
        <joint name="RR_hip_joint" class="hip"/>
        <geom name="RR_hip_collision" class="collision" type="cylinder" size="0.046 0.02" pos="0 -0.08 0" zaxis="0 1 0"/>
        <geom class="visual" mesh="hip_0" material="metal" quat="0 0 0 1"/>
        <geom class="visual" mesh="hip_1" material="gray" quat="0 0 0 1"/>
        <body name="RR_thigh" pos="0 -0.0955 0">
          <inertial pos="-0.00374 0.0223 -0.0327" mass="1.152" fullinertia="0.00584 0.0058 0.00103 -8.72e-05 -0.000289 -0.000808"/>
          <joint name="RR_thigh_joint" class="thigh_rear"/>
          <geom name="RR_thigh_collision" class="collision" type="box" size="0.017 0.01225 0.055" pos="0 0 -0.1065"/>
          <geom class="visual" mesh="thigh_mirror_0" material="metal"/>
          <geom class="visual" mesh="thigh_mirror_1" material="gray"/>
          <body name="RR_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 0.000975 -0.115" mass="0.154" fullinertia="0.00108 0.0011 3.29e-05 -3.4e-07 1.72e-05 -8.28e-06"/>
            <joint name="RR_calf_joint" class="calf"/>
            <geom name="RR_calf_collision" class="collision" type="capsule" size="0.013" fromto="-0.002 0 -0.001 0.019 0 -0.18"/>
            <geom class="visual" mesh="calf_mirror_0" material="gray"/>
            <geom class="visual" mesh="calf_mirror_1" material="black"/>
            <body name="RR_foot" pos="0 0 -0.213">
              <inertial pos="0 0 0" mass="0.04" diaginertia="9.6e-06 9.6e-06 9.6e-06"/>
              <geom name="RR_foot_collision" class="collision" type="sphere" size="0.022"/>
              <geom class="visual" mesh="foot" material="black"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="FL_hip" joint="FL_hip_joint" class="hip"/>
    <motor name="FL_thigh" joint="FL_thigh_joint" class="hip"/>
    <motor name="FL_calf" joint="FL_calf_joint" class="calf"/>
    <motor name="FR_hip" joint="FR_hip_joint" class="hip"/>
    <motor name="FR_thigh" joint="FR_thigh_joint" class="hip"/>
    <motor name="FR_calf" joint="FR_calf_joint" class="calf"/>
    <motor name="RL_hip" joint="RL_hip_joint" class="hip"/>
    <motor name="RL_thigh" joint="RL_thigh_joint" class="hip"/>
    <motor name="RL_calf" joint="RL_calf_joint" class="calf"/>
    <motor name="RR_hip" joint="RR_hip_joint" class="hip"/>
    <motor name="RR_thigh" joint="RR_thigh_joint" class="hip"/>
    <motor name="RR_calf" joint="RR_calf_joint" class="calf"/>
  </actuator>

  <sensor>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_acc" site="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
  </sensor>
</mujoco>
