env:
  num_envs: 4096
  episode_length_s: 10.0
  seed: 1
  clip_actions: 100.0
sim:
  dt: 0.005
  threads: 0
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
  file: "{LEGGED_GYM_ROOT_DIR}/resources/robots/go2/go2.xml"
  base_body: base
  hip_range:
  - -1.0472
  - 1.0472
  front_thigh_range:
  - -1.5708
  - 3.4907
  rear_thigh_range:
  - -0.5236
  - 4.5379
  calf_range:
  - -2.7227
  - -0.83776
  termination_margin: 0.05
  termination_hold_s: 0.05
  soft_limit_fraction: 0.9
  foot_bodies:
  - FL_foot
  - FR_foot
  - RL_foot
  - RR_foot
  penalize_contacts_on:
  - thigh
  - calf
  terminate_after_contacts_on:
  - base
init_state:
  base_height: 0.1
  hip: 0.1
  thigh: 1.45
  calf: -2.5
  joint_scale_range:
  - 0.95
  - 1.05
  standing_fraction: 1.0
  stand_thigh: 0.8
  stand_calf: -1.5
  rear_stand_thigh: 1.0
actuator:
  stiffness: 20.0
  damping: 0.5
  action_scale: 0.25
growth:
  k: 3.0e-05
  t0: 24000.0
  tau_start: 7.05
  tau_end: 23.5
  f_start: 50.0
  f_end: 50.0
  fixed_G: 1.0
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
  - 0.5
  - 1.25
  push_robots: true
  push_interval_s: 4.0
  max_push_lin_vel: 1.5
  max_push_ang_vel: 1.0
  init_fatigue: 0.0
  action_loss_prob: 0.0
  obs_loss_prob: 0.0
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
  noise_level: 1.0
  lin_vel: 0.1
  ang_vel: 0.2
  gravity: 0.05
  dof_pos: 0.01
  dof_vel: 1.5
  fatigue: 0.0
rewards:
  scales:
    tracking_lin_vel: 1.0
    tracking_ang_vel: 0.5
    lin_vel_z: -2.0
    ang_vel_xy: -0.05
    torques: -0.0002
    dof_acc: -2.5e-07
    feet_air_time: 1.0
    collision: -1.0
    action_rate: -0.01
    dof_pos_limits: -10.0
  dt: 0.02
  form: paper
  base_height_target: 0.3
  tracking_sharpness: 4.0
  only_positive: true
  tracking_sigma: 0.25
  feet_air_time_target: 0.5
estimator:
  history_length: 11
name: go2_position
