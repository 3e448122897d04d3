runner:
  num_steps_per_env: 24
  max_iterations: 150
  save_interval: 50
  experiment_name: robot_ft
  run_name: lat30b
  dist_timeout_s: 300.0
  torch_compile_mode: default
  logger: tensorboard
algorithm:
  num_learning_epochs: 5
  num_mini_batches: 4
  clip_param: 0.2
  entropy_coef: 0.01
  entropy_decay: none
  entropy_off_from_steps: 28800
  value_loss_coef: 1.0
  use_clipped_value_loss: true
  learning_rate: 0.001
  schedule: adaptive
  desired_kl: 0.01
  gamma: 0.99
  lam: 0.95
  max_grad_norm: 1.0
  use_mixed_precision: true
policy:
  actor_hidden_dims:
  - 512
  - 256
  - 128
  critic_hidden_dims:
  - 512
  - 256
  - 128
  activation: elu
  init_noise_std: 1.0
  std_range:
  - 1.0e-06
  - 1000000.0
  obs_normalization: false
estimator:
  hidden_dims:
  - 256
  - 128
  learning_rate: 0.001
  num_epochs: 1
  num_mini_batches: 4
  train_velocity_source: simulator
symmetry:
  mode: none
  mirror_loss_coeff: 1.0
seed: 1
