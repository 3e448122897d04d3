env:
  num_envs: 4096
  episode_length_s: 10.0
  seed: 1
  clip_actions: 100.0
sim:
  dt: 0.005
  threads: 2
  solver_iterations: null
  ls_iterations: null
terrain:
  mesh_type: heightfield
  tile_size: 8.0
  num_rows: 8
  num_cols: 8
  border_size: 4.0
  horizontal_scale: 0.1
  roughness: 0.12
  roughness_cell: 0.2
  max_slope: 0.3
  platform_size: 2.0
  smooth_slope_fraction: 0.2
  spawn_spread: 0.8
  layout: random
  spawn: random
  seed: null
  friction: 1.0
  contact_solref:
  - 0.02
  - 1.0
  ceiling_height: null
  ceiling_x:
  - 1.0
  - 3.0
  ceiling_friction: 0.1
asset:
  file: '{LEGGED_GYM_ROOT_DIR}/resources/robots/go2/go2.xml'
  base_body: base
  hip_range:
  - -1.0472
  - 1.0472
  front_thigh_range:
  - 0.0
  - 1.5
  rear_thigh_range:
  - 0.0
  - 2.0
  calf_range:
  - -2.7227
  - -0.83776
  termination_margin: null
  termination_hold_s: 0.05
  termination_margin_grows: false
  termination_from_steps: 0
  soft_limit_fraction: 0.9
  mechanical_stops: true
  mechanical_stops_from_steps: 14400
init_state:
  base_height: 0.1
  hip: 0.1
  thigh: 1.45
  calf: -2.5
  joint_scale_range:
  - 0.95
  - 1.05
  standing_fraction: 0.0
  stand_thigh: 0.8
  stand_calf: -1.5
actuator:
  class_name: BiomechanicalActuator
  kappa: 5.0
  gamma: 0.6
  beta: 0.9
  qdot_limit:
  - 30.1
  - 30.1
  - 20.07
  activation: true
  smoothing: true
  hill: true
  fatigue: true
  hill_on_motor: true
latency:
  substeps:
  - 0
  - 6
  ramp_steps: 7200
  ramp_start_steps: 14400
  trained: null
growth:
  k: 0.00012
  t0: 6000.0
  tau_start: 7.05
  tau_end: 23.5
  f_start: 100.0
  f_end: 200.0
  fixed_G: null
turning:
  from_steps: 14400
  tracking_yaw: 25.0
  walking_tracking_yaw: 25.0
  tracking_x: 20.0
  tracking_y: 10.0
  joint_limits: -20.0
  max_turn_accel: 1.0
  min_lin_vel_norm: 0.25
  pure_turn_share: 0.0
commands:
  resampling_time_s: 5.0
  lin_vel_x:
  - -0.5
  - 1.5
  lin_vel_y:
  - -0.5
  - 0.5
  ang_vel_yaw:
  - -1.5
  - 1.5
  min_lin_vel_norm: 0.0
  pure_turn_share: 0.0
  max_turn_accel: 0.0
domain_rand:
  added_mass_range:
  - -1.0
  - 5.0
  com_offset_x:
  - -0.2
  - 0.2
  com_offset_y:
  - -0.1
  - 0.1
  com_offset_z:
  - -0.1
  - 0.1
  link_mass_range:
  - -0.0625
  - 0.3125
  friction_range:
  - 0.4
  - 1.25
  push_robots: true
  push_interval_s: 4.0
  max_push_lin_vel: 1.5
  max_push_ang_vel: 1.0
  init_fatigue: 0.2
  action_loss_prob: 0.1
  obs_loss_prob: 0.1
  joint_dynamics:
    randomize: true
    profile: null
    profile_spread: 0.2
    damping_range:
    - 0.01
    - 2.5
    log_damping: true
    friction_range:
    - 0.0
    - 0.3
    armature_range:
    - 0.005
    - 0.02
    motor_strength_range:
    - 0.9
    - 1.1
    nominal_share: 0.0
    ramp_start_steps: 21600
    ramp_steps: 7200
obs_scales:
  lin_vel: 2.0
  ang_vel: 0.25
  dof_pos: 1.0
  dof_vel: 0.05
  commands:
  - 2.0
  - 2.0
  - 0.25
  clip_observations: 100.0
noise:
  add_noise: true
  noise_level: 1.5
  lin_vel: 0.1
  ang_vel: 0.2
  gravity: 0.2
  dof_pos: 0.01
  dof_vel: 1.5
  fatigue: 0.05
rewards:
  scales:
    tracking_x: 10.0
    tracking_y: 5.0
    tracking_yaw: 5.0
    base_height: 5.0
    roll: -5.0
    vertical_vel: -5.0
    joint_limits: -5.0
    fatigue: -0.05
    joint_acc: -1.0e-06
  dt: 0.005
  form: paper
  base_height_target: 0.3
  tracking_sharpness: 4.0
  only_positive: false
  pure_turn_tracking_yaw: 0.0
estimator:
  history_length: 11
name: go2_sata_robot
