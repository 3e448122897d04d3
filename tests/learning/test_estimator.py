"""The estimator actor's velocity switch and EstimatorPPO's supervised estimator update."""

import torch
from rsl_rl.runners import OnPolicyRunner

from legged_gym.envs import task_registry


def make_runner(make_env, velocity_source=None, **algorithm):
    env = make_env(num_envs=16)
    cfg = task_registry.get_train_cfg("go2_sata")
    cfg.runner.torch_compile_mode = None
    for key, value in algorithm.items():
        setattr(cfg.algorithm, key, value)
    return OnPolicyRunner(env, cfg.to_rsl_rl(2.0, velocity_source), None, "cpu")


def test_actor_sees_the_estimate_only_when_asked(make_env):
    runner = make_runner(make_env)
    actor = runner.alg.actor
    obs = runner.env.get_observations()
    latent = actor.get_latent(obs)
    assert torch.equal(latent[:, :3], obs["policy"][:, :3])
    actor.velocity_source = "estimate"
    latent = actor.get_latent(obs)
    with torch.no_grad():
        expected = actor.estimate_velocity(obs["estimator_history"]) * 2.0
    assert torch.allclose(latent[:, :3], expected) and torch.equal(latent[:, 3:], obs["policy"][:, 3:])


def test_ppo_optimizer_leaves_the_estimator_to_its_own(make_env):
    alg = make_runner(make_env).alg
    ppo_params = {id(p) for group in alg.optimizer.param_groups for p in group["params"]}
    estimator_params = {id(p) for p in alg.actor.estimator.parameters()}
    assert not ppo_params & estimator_params
    assert {id(p) for g in alg.estimator_optimizer.param_groups for p in g["params"]} == estimator_params


def test_estimator_regression_reduces_its_loss(make_env):
    runner = make_runner(make_env, use_mixed_precision=False)
    alg = runner.alg
    alg.estimator_num_epochs = 20
    storage = alg.storage
    history = torch.randn(storage.num_transitions_per_env, 16, storage.observations["estimator_history"].shape[-1])
    storage.observations["estimator_history"].copy_(history)
    storage.observations["estimator_target"].copy_(history[..., :3] * 0.5)  # a learnable map
    first = alg._update_estimator()["estimator"]
    for _ in range(5):
        last = alg._update_estimator()["estimator"]
    assert last < 0.5 * first
