<mujoco model="go2">
  <compiler angle="radian"/>

  <option timestep="0.005" integrator="implicitfast" iterations="4" ls_iterations="8">
    <flag island="disable"/>
  </option>

  <size memory="256K" nkey="1"/>

  <visual>
    <headlight ambient="0.4 0.4 0.4"/>
  </visual>

  <default>
    <default class="go2">
      <joint solreflimit="0.01" solimplimit="0.95 0.99" armature="0.01" damping="0.01" axis="0 1 0"/>
      <geom contype="0" conaffinity="0"/>
      <general ctrlrange="-23.7 23.7"/>
      <default class="hip">
        <joint range="-1.0472 1.0472" axis="1 0 0"/>
      </default>
      <default class="thigh_front">
        <joint range="-1.5708 3.4907"/>
      </default>
      <default class="thigh_rear">
        <joint range="-0.5236 4.5379"/>
      </default>
      <default class="calf">
        <joint range="-2.7227 -0.83776"/>
        <general ctrlrange="-35.55 35.55"/>
      </default>
      <default class="collision">
        <geom group="3" rgba="0.8 0.2 0.2 0.4"/>
      </default>
      <default class="visual">
        <geom type="mesh" group="2"/>
      </default>
    </default>
  </default>

  <asset>
    <texture type="skybox" colorspace="auto" name="sky" builtin="gradient" rgb1="0.62 0.78 0.94" rgb2="0.95 0.97 1" width="256" height="1536"/>
    <texture type="2d" colorspace="auto" name="grid" builtin="checker" rgb1="0.55 0.6 0.65" rgb2="0.42 0.47 0.52" width="64" height="64"/>
    <material name="black" specular="0.3" shininess="0.4" rgba="0.06 0.06 0.07 1"/>
    <material name="white" specular="0.3" shininess="0.4" rgba="0.92 0.92 0.92 1"/>
    <material name="gray" specular="0.4" rgba="0.67 0.69 0.77 1"/>
    <material name="metal" specular="0.6" shininess="0.7" rgba="0.88 0.9 0.9 1"/>
    <material name="grid" texture="grid" texuniform="true"/>
  </asset>

  <worldbody>
    <geom name="floor" size="0 0 0.05" type="plane" contype="0" conaffinity="0" material="grid"/>
    <light name="sun" castshadow="false" pos="0 0 5" dir="0.276172 0.276172 -0.920575" diffuse="0.8 0.8 0.8" type="directional"/>
    <body name="base" childclass="go2" pos="0 0 0.35">
      <inertial pos="0.021112 0 -0.005366" quat="-0.000543471 0.713435 -0.00173769 0.700719" mass="6.921" diaginertia="0.107027 0.0980771 0.0244531"/>
      <joint name="root" type="free" solreflimit="0.02" solimplimit="0.9 0.95" armature="0" damping="0"/>
      <geom name="base_collision" class="collision" size="0.1881 0.04675 0.057" type="box" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
      <geom name="head_collision" class="collision" size="0.047 0.0342345" pos="0.289 0 -0.026" quat="0.0585209 0 0.998286 0" type="capsule" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
      <site name="imu" size="0.01" pos="-0.02557 0 0.04232"/>
      <camera name="track" quat="0.828067 0.560629 0 0" pos="0 -2 0.8" mode="trackcom"/>
      <body name="FL_hip" pos="0.1934 0.0465 0">
        <inertial pos="-0.0054 0.00194 -0.000105" quat="0.497014 0.499245 0.505462 0.498237" mass="0.678" diaginertia="0.00088403 0.000596003 0.000479967"/>
        <joint name="FL_hip_joint" class="hip"/>
        <geom name="FL_hip_collision" class="collision" size="0.046 0.02" pos="0 0.08 0" quat="0.707107 -0.707107 0 0" type="cylinder" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
        <body name="FL_thigh" pos="0 0.0955 0">
          <inertial pos="-0.00374 -0.0223 -0.0327" quat="0.829533 0.0847635 -0.0200632 0.551623" mass="1.152" diaginertia="0.00594973 0.00584149 0.000878787"/>
          <joint name="FL_thigh_joint" class="thigh_front"/>
          <geom name="FL_thigh_collision" class="collision" size="0.017 0.01225 0.055" pos="0 0 -0.1065" type="box" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
          <body name="FL_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 -0.000975 -0.115" quat="0.715503 -0.00296114 -0.00858043 0.698551" mass="0.154" diaginertia="0.00110008 0.00108027 3.25534e-05"/>
            <joint name="FL_calf_joint" class="calf"/>
            <geom name="FL_calf_collision" class="collision" size="0.013 0.0901138" pos="0.0085 0 -0.0905" quat="0.998296 0 -0.0583591 0" type="capsule" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
            <body name="FL_foot" pos="0 0 -0.213">
              <inertial pos="0 0 0" mass="0.04" diaginertia="9.6e-06 9.6e-06 9.6e-06"/>
              <geom name="FL_foot_collision" class="collision" size="0.022" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
            </body>
          </body>
        </body>
      </body>
      <body name="FR_hip" pos="0.1934 -0.0465 0">
        <inertial pos="-0.0054 -0.00194 -0.000105" quat="0.498237 0.505462 0.499245 0.497014" mass="0.678" diaginertia="0.00088403 0.000596003 0.000479967"/>
        <joint name="FR_hip_joint" class="hip"/>
        <geom name="FR_hip_collision" class="collision" size="0.046 0.02" pos="0 -0.08 0" quat="0.707107 -0.707107 0 0" type="cylinder" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
        <body name="FR_thigh" pos="0 -0.0955 0">
          <inertial pos="-0.00374 0.0223 -0.0327" quat="0.551623 -0.0200632 0.0847635 0.829533" mass="1.152" diaginertia="0.00594973 0.00584149 0.000878787"/>
          <joint name="FR_thigh_joint" class="thigh_front"/>
          <geom name="FR_thigh_collision" class="collision" size="0.017 0.01225 0.055" pos="0 0 -0.1065" type="box" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
          <body name="FR_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 0.000975 -0.115" quat="0.698551 -0.00858043 -0.00296114 0.715503" mass="0.154" diaginertia="0.00110008 0.00108027 3.25534e-05"/>
            <joint name="FR_calf_joint" class="calf"/>
            <geom name="FR_calf_collision" class="collision" size="0.013 0.0901138" pos="0.0085 0 -0.0905" quat="0.998296 0 -0.0583591 0" type="capsule" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
            <body name="FR_foot" pos="0 0 -0.213">
              <inertial pos="0 0 0" mass="0.04" diaginertia="9.6e-06 9.6e-06 9.6e-06"/>
              <geom name="FR_foot_collision" class="collision" size="0.022" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
            </body>
          </body>
        </body>
      </body>
      <body name="RL_hip" pos="-0.1934 0.0465 0">
        <inertial pos="0.0054 0.00194 -0.000105" quat="0.505462 0.498237 0.497014 0.499245" mass="0.678" diaginertia="0.00088403 0.000596003 0.000479967"/>
        <joint name="RL_hip_joint" class="hip"/>
        <geom name="RL_hip_collision" class="collision" size="0.046 0.02" pos="0 0.08 0" quat="0.707107 -0.707107 0 0" type="cylinder" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
        <body name="RL_thigh" pos="0 0.0955 0">
          <inertial pos="-0.00374 -0.0223 -0.0327" quat="0.829533 0.0847635 -0.0200632 0.551623" mass="1.152" diaginertia="0.00594973 0.00584149 0.000878787"/>
          <joint name="RL_thigh_joint" class="thigh_rear"/>
          <geom name="RL_thigh_collision" class="collision" size="0.017 0.01225 0.055" pos="0 0 -0.1065" type="box" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
          <body name="RL_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 -0.000975 -0.115" quat="0.715503 -0.00296114 -0.00858043 0.698551" mass="0.154" diaginertia="0.00110008 0.00108027 3.25534e-05"/>
            <joint name="RL_calf_joint" class="calf"/>
            <geom name="RL_calf_collision" class="collision" size="0.013 0.0901138" pos="0.0085 0 -0.0905" quat="0.998296 0 -0.0583591 0" type="capsule" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
            <body name="RL_foot" pos="0 0 -0.213">
              <inertial pos="0 0 0" mass="0.04" diaginertia="9.6e-06 9.6e-06 9.6e-06"/>
              <geom name="RL_foot_collision" class="collision" size="0.022" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
            </body>
          </body>
        </body>
      </body>
      <body name="RR_hip" pos="-0.1934 -0.0465 0">
        <inertial pos="0.0054 -0.00194 -0.000105" quat="0.499245 0.497014 0.498237 0.505462" mass="0.678" diaginertia="0.00088403 0.000596003 0.000479967"/>
        <joint name="RR_hip_joint" class="hip"/>
        <geom name="RR_hip_collision" class="collision" size="0.046 0.02" pos="0 -0.08 0" quat="0.707107 -0.707107 0 0" type="cylinder" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
        <body name="RR_thigh" pos="0 -0.0955 0">
          <inertial pos="-0.00374 0.0223 -0.0327" quat="0.551623 -0.0200632 0.0847635 0.829533" mass="1.152" diaginertia="0.00594973 0.00584149 0.000878787"/>
          <joint name="RR_thigh_joint" class="thigh_rear"/>
          <geom name="RR_thigh_collision" class="collision" size="0.017 0.01225 0.055" pos="0 0 -0.1065" type="box" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
          <body name="RR_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 0.000975 -0.115" quat="0.698551 -0.00858043 -0.00296114 0.715503" mass="0.154" diaginertia="0.00110008 0.00108027 3.25534e-05"/>
            <joint name="RR_calf_joint" class="calf"/>
            <geom name="RR_calf_collision" class="collision" size="0.013 0.0901138" pos="0.0085 0 -0.0905" quat="0.998296 0 -0.0583591 0" type="capsule" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
            <body name="RR_foot" pos="0 0 -0.213">
              <inertial pos="0 0 0" mass="0.04" diaginertia="9.6e-06 9.6e-06 9.6e-06"/>
              <geom name="RR_foot_collision" class="collision" size="0.022" group="2" rgba="0.7 0.72 0.78 1" mass="0"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <pair geom1="floor" geom2="base_collision"/>
    <pair geom1="floor" geom2="head_collision"/>
    <pair geom1="floor" geom2="FL_hip_collision"/>
    <pair geom1="floor" geom2="FL_thigh_collision"/>
    <pair geom1="floor" geom2="FL_calf_collision"/>
    <pair geom1="floor" geom2="FL_foot_collision"/>
    <pair geom1="floor" geom2="FR_hip_collision"/>
    <pair geom1="floor" geom2="FR_thigh_collision"/>
    <pair geom1="floor" geom2="FR_calf_collision"/>
    <pair geom1="floor" geom2="FR_foot_collision"/>
    <pair geom1="floor" geom2="RL_hip_collision"/>
    <pair geom1="floor" geom2="RL_thigh_collision"/>
    <pair geom1="floor" geom2="RL_calf_collision"/>
    <pair geom1="floor" geom2="RL_foot_collision"/>
    <pair geom1="floor" geom2="RR_hip_collision"/>
    <pair geom1="floor" geom2="RR_thigh_collision"/>
    <pair geom1="floor" geom2="RR_calf_collision"/>
    <pair geom1="floor" geom2="RR_foot_collision"/>
  </contact>

  <actuator>
    <general name="FL_hip" class="hip" joint="FL_hip_joint"/>
    <general name="FL_thigh" class="hip" joint="FL_thigh_joint"/>
    <general name="FL_calf" class="calf" joint="FL_calf_joint"/>
    <general name="FR_hip" class="hip" joint="FR_hip_joint"/>
    <general name="FR_thigh" class="hip" joint="FR_thigh_joint"/>
    <general name="FR_calf" class="calf" joint="FR_calf_joint"/>
    <general name="RL_hip" class="hip" joint="RL_hip_joint"/>
    <general name="RL_thigh" class="hip" joint="RL_thigh_joint"/>
    <general name="RL_calf" class="calf" joint="RL_calf_joint"/>
    <general name="RR_hip" class="hip" joint="RR_hip_joint"/>
    <general name="RR_thigh" class="hip" joint="RR_thigh_joint"/>
    <general name="RR_calf" class="calf" joint="RR_calf_joint"/>
  </actuator>

  <sensor>
    <gyro site="imu" name="imu_gyro"/>
    <accelerometer site="imu" name="imu_acc"/>
    <framequat objtype="site" objname="imu" name="imu_quat"/>
  </sensor>

  <keyframe>
    <key name="start" qpos="0 0 0.144 1 0 0 0 0.1 1.45 -2.5 -0.1 1.45 -2.5 0.1 1.45 -2.5 -0.1 1.45 -2.5"/>
  </keyframe>
</mujoco>
