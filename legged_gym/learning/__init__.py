"""rsl-rl plug-ins (resolved through `class_name` strings): the estimator actor and PPO with estimator training."""
