"""The learner's speed-ups keep rsl-rl's math: the same mini-batches, the same update, the same rollouts."""

import torch
from rsl_rl.algorithms import PPO
from rsl_rl.models import MLPModel
from rsl_rl.storage import RolloutStorage

from legged_gym.learning.floors import matmul_flops, record_matmuls, replay_matmuls
from tests.learning.test_estimator import make_runner


def fill_rollout(runner, steps=None):
    """One rollout of the runner's policy into its storage, returns computed (as `learn` does)."""
    alg, env = runner.alg, runner.env
    obs = env.get_observations()
    with torch.inference_mode():
        for _ in range(steps or alg.storage.num_transitions_per_env):
            obs, rewards, dones, extras = env.step(alg.act(obs))
            alg.process_env_step(obs, rewards, dones, extras)
        alg.compute_returns(obs)


def stock_copy(alg):
    """rsl-rl's own PPO, modules and storage, holding the same weights and rollout as `alg`."""
    storage = alg.storage
    stock_storage = RolloutStorage("rl", storage.num_envs, storage.num_transitions_per_env,
                                   storage.observations[0], [storage.actions.shape[-1]], "cpu")
    for name in ("observations", "actions", "rewards", "dones", "values", "actions_log_prob", "returns",
                 "advantages"):
        getattr(stock_storage, name).copy_(getattr(storage, name))
    stock_storage.distribution_params = tuple(p.clone() for p in storage.distribution_params)
    obs = storage.observations[0]
    groups = {"actor": ["policy"], "critic": ["critic"]}
    actor = MLPModel(obs, groups, "actor", 12, hidden_dims=[512, 256, 128],
                     distribution_cfg={"class_name": "rsl_rl.modules:GaussianDistribution"})
    critic = MLPModel(obs, groups, "critic", 1, hidden_dims=[512, 256, 128])
    actor.load_state_dict({k: v for k, v in alg.actor.state_dict().items() if not k.startswith("estimator.")})
    critic.load_state_dict(alg.critic.state_dict())
    assert not any(m.inplace for m in actor.modules() if isinstance(m, torch.nn.ELU))
    return PPO(actor, critic, stock_storage, use_mixed_precision=alg.use_mixed_precision)


def ppo_parameters(alg):
    return torch.cat([p.detach().flatten() for name, p in chain_named(alg) if not name.startswith("estimator.")])


def chain_named(alg):
    return [*alg.actor.named_parameters(), *(("critic." + n, p) for n, p in alg.critic.named_parameters())]


def test_gather_once_storage_yields_rsl_rls_mini_batches(make_env):
    runner = make_runner(make_env)
    fill_rollout(runner)
    ours = runner.alg.storage
    stock = stock_copy(runner.alg).storage
    torch.manual_seed(3)
    batches = list(ours.mini_batch_generator(4, 2))
    torch.manual_seed(3)
    for got, want in zip(batches, stock.mini_batch_generator(4, 2), strict=True):
        assert set(got.observations.keys()) == {"policy", "critic"}  # the estimator's history stays out
        for group in got.observations.keys():
            assert torch.equal(got.observations[group], want.observations[group])
        for name in ("actions", "values", "advantages", "returns", "old_actions_log_prob"):
            assert torch.equal(getattr(got, name), getattr(want, name)), name
        for p, q in zip(got.old_distribution_params, want.old_distribution_params, strict=True):
            assert torch.equal(p, q)


def test_one_update_moves_the_parameters_as_rsl_rls_stock_modules_do(make_env):
    runner = make_runner(make_env)  # bf16 autocast, in-place ELUs, gather-once storage
    alg = runner.alg
    assert all(m.inplace for m in alg.actor.mlp.modules() if isinstance(m, torch.nn.ELU))
    fill_rollout(runner)
    stock = stock_copy(alg)
    before = ppo_parameters(alg)
    assert torch.equal(before, ppo_parameters(stock))
    torch.manual_seed(5)
    PPO.update(alg)  # the PPO step alone: the estimator's regression draws its own permutation first
    torch.manual_seed(5)
    stock.update()
    ours, theirs = ppo_parameters(alg) - before, ppo_parameters(stock) - before
    assert theirs.norm() > 0
    assert (ours - theirs).norm() < 0.05 * theirs.norm()
    assert alg.learning_rate == stock.learning_rate


def test_bf16_rollout_log_probs_agree_with_the_updates_recomputation(make_env):
    runner = make_runner(make_env)
    alg = runner.alg
    fill_rollout(runner, steps=1)
    obs = alg.storage.observations[0]
    with torch.autocast("cpu", torch.bfloat16):
        alg.actor(obs, stochastic_output=True)
        log_prob = alg.actor.get_output_log_prob(alg.storage.actions[0])
    stored = alg.storage.actions_log_prob[0, :, 0]
    assert alg.storage.actions_log_prob.dtype == torch.float32
    assert torch.allclose(log_prob.float(), stored, rtol=4e-3)  # bf16 carries 3 significant digits


def test_matmul_floor_replays_what_it_recorded():
    layer = torch.nn.Linear(64, 32)
    x = torch.randn(128, 64)
    calls = record_matmuls(lambda: layer(x).sum().backward())
    assert [c[0].__name__ for c in calls].count("addmm.default") == 1 and len(calls) == 2  # forward, grad-weight
    assert matmul_flops(calls) == 2 * (2.0 * 128 * 64 * 32)
    assert 0 < replay_matmuls(calls) < 1.0
