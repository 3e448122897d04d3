"""fit_estimator.py's stages: roll the deployed policy out, regress its estimator on the simulator's velocity
over those rollouts, and save the fitted checkpoint or export. Only the estimator's weights change."""

import math
import shutil
from pathlib import Path

import torch
from tqdm import tqdm

from legged_gym.envs import task_registry
from legged_gym.evaluation.policies import EnvSettings, PolicySource, deployment_runner, load_exported
from legged_gym.learning.estimator import regress, velocity_error
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import fresh_dir, resolve_device

BATCH = 4096  # samples per regression step
STRIDE = 4  # keep every 4th policy step: neighbouring histories overlap in 10 of 11 frames


def collect(env, policy, seconds: float):
    """Histories and simulator velocities along the deployed policy's own rollouts."""
    obs = env.get_observations()
    history, target = [], []
    steps = int(round(seconds / env.step_dt))
    for step in tqdm(range(steps), desc=f"collect, {env.num_envs} robots", unit="step", disable=None, leave=False):
        with torch.no_grad():
            obs, _, _, _ = env.step(policy(obs))
        if step % STRIDE == 0:
            history.append(obs["estimator_history"].clone())
            target.append(obs["estimator_target"].clone())
    return torch.cat(history), torch.cat(target)


def describe(actor, history, target) -> str:
    error = velocity_error(actor, history, target)
    fast = target[:, 0] > 1.0
    bias = f", vx bias above 1 m/s {error[fast, 0].mean():+.3f}" if fast.any() else ""
    return f"|v_est - v| {error.norm(dim=1).mean():.3f} m/s, vx bias {error[:, 0].mean():+.3f}{bias}"


def fit(actor, history, target, epochs: int, lr: float, mixed_precision: bool) -> float:
    optimizer = torch.optim.Adam(actor.estimator.parameters(), lr=lr)
    mini_batches = max(history.shape[0] // BATCH, 1)
    for epoch in tqdm(range(epochs), desc="fit", unit="epoch", disable=None, leave=False):
        for group in optimizer.param_groups:
            group["lr"] = lr * 0.5 * (1 + math.cos(math.pi * epoch / epochs))
        loss = regress(actor, optimizer, history, target, 1, mini_batches, mixed_precision)
    return loss


def load_export(source: PolicySource, settings: EnvSettings):
    """Env at deployment conditions with the latency the policy was trained for, and a runner whose actor holds an
    export's networks (critic untrained)."""
    env, exported = load_exported(source, settings, trained_latency=True)
    train_cfg = task_registry.get_train_cfg(env.cfg.name)
    settings.apply(task_registry.get_env_cfg(env.cfg.name), train_cfg)  # load_exported set the env's
    runner = deployment_runner(env, train_cfg, resolve_device(settings.rl_device))
    if not load_export_weights(runner.alg._raw_actor, exported.graph):
        raise ConfigError(f"The export in {source.export} does not fit the networks of task '{env.cfg.name}'; "
                          "export it again with play.py from a run of this task.")
    return env, runner, source.export


def load_export_weights(actor, graph) -> bool:
    """Copy an export's estimator and actor weights into `actor`; False if they do not fit."""
    try:
        missing, unexpected = actor.load_state_dict(graph.state_dict(), strict=False)
    except RuntimeError:  # size mismatch
        return False
    return not unexpected and all(key.startswith("distribution.") for key in missing)  # the action noise is not exported


def save(runner, source: Path) -> Path:
    """The source checkpoint with the fitted estimator, in a new folder beside its run."""
    out = fresh_dir(source.parent.with_name(f"{source.parent.name}_estimator"))
    checkpoint = torch.load(source, map_location="cpu", weights_only=False)
    for key, value in runner.alg._raw_actor.estimator.state_dict().items():
        checkpoint["actor_state_dict"][f"estimator.{key}"] = value.cpu()
    torch.save(checkpoint, out / source.name)
    for name in ("env.yaml", "train.yaml"):
        if (source.parent / name).is_file():
            shutil.copy(source.parent / name, out / name)
    return out / source.name
